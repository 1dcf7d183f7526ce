#pragma once
/// @file
/// The robot-centric local map (paper Sec. V-B-1): a square crop of the
/// global map around the robot with all derived layers. Only the local map
/// reaches the planner. Hot loops read its layers as plain arrays.

#include <cmath>
#include <limits>
#include <optional>
#include <span>
#include <vector>

#include <clfnav/core/fields.hpp>
#include <clfnav/core/pose.hpp>
#include <clfnav/core/validate.hpp>
#include <clfnav/map/grid.hpp>
#include <clfnav/map/terrain.hpp>

namespace clfnav::map {

/// Parameters of the local map (fields() gives units, ranges and meanings).
struct LocalMapParams {
  double side{8.0};  // paper: 8 m in simulation
  bool glass_wall_cleanup{false};
  /// Cells the planner needs at most: a world map with finer cells is
  /// coarsened (see coarsen()) by coarsening_factor() before cropping. 0: a
  /// third of the robot's footprint radius (resolved by the system).
  double cell_size{0.0};
  /// A build into a LocalMap that holds the previous build keeps the smoothed
  /// elevation and slope of the cells the two crops share (when the shared
  /// raw cells are bit-identical), computing only the rest: the layers are
  /// bit-identical to a fresh build either way.
  bool incremental{true};
  TerrainParams terrain;

  static constexpr std::string_view kSection = "map";
  template <class Self, class V>
  static void fields(Self& p, V&& v) {
    v.number("side", p.side, "m", open_closed(0, 100),
             "side of the robot-centric local map (the paper's 8 m; a benchmark's whole map)");
    v.boolean("glass_wall_cleanup", p.glass_wall_cleanup,
              "shadow cells behind obstacles seen from the robot (Bresenham rays)");
    v.number("cell_size", p.cell_size, "m", closed(0, 1),
             "a world with finer cells is coarsened by floor(cell_size / resolution) (blocked or "
             "unknown when any merged cell is; 0: footprint_radius / 3)");
    v.boolean("incremental", p.incremental,
              "keep the smoothed elevation and slope of the cells an overlapping previous crop "
              "shares (bit-identical to a full build; off: every build is a full one)");
    TerrainParams::fields(p.terrain, v);
  }

  /// Empty when valid; otherwise names the field and value.
  [[nodiscard]] ValidationError validate() const;
};

/// A robot-centric crop with its derived layers, all of geometry().cell_count() cells.
class LocalMap {
 public:
  LocalMap() = default;

  [[nodiscard]] const GridGeometry& geometry() const noexcept { return geometry_; }
  [[nodiscard]] const Pose2& center_pose() const noexcept { return pose_; }
  /// [m] elevation of the robot z_r used by the traversability terms.
  [[nodiscard]] double robot_elevation() const noexcept { return z_robot_; }
  [[nodiscard]] bool empty() const noexcept { return classes_.empty(); }

  [[nodiscard]] std::span<const float> raw_elevation() const noexcept { return raw_; }
  [[nodiscard]] std::span<const float> elevation() const noexcept { return smoothed_; }
  [[nodiscard]] std::span<const float> slope() const noexcept { return slope_; }
  [[nodiscard]] std::span<const CellClass> classes() const noexcept { return classes_; }
  [[nodiscard]] std::span<const float> clearance() const noexcept { return clearance_; }
  [[nodiscard]] std::span<const float> cost() const noexcept { return cost_; }

  // The look-ups are inline: the planner and the sub-goal finder call them
  // in their innermost loops.

  /// The class at @p p_W; kOutside outside the local map.
  [[nodiscard]] CellClass class_at(Vec2 p_W) const noexcept {
    const auto c = geometry_.cell_at(p_W);
    return c ? classes_[geometry_.linear(*c)] : CellClass::kOutside;
  }
  /// [m] clearance at @p p_W's cell; 0 outside the local map.
  [[nodiscard]] float clearance_at(Vec2 p_W) const noexcept {
    const auto c = geometry_.cell_at(p_W);
    return c ? clearance_[geometry_.linear(*c)] : 0.0f;
  }
  /// True when a disc of @p radius [m] at @p p_W overlaps no blocked cell's
  /// square (every one is farther than @p radius, measured to the square, not
  /// to its centre) and @p p_W lies inside the local map; cells beyond the
  /// map are not looked at. One look-up decides unless the cell's clearance
  /// d (centre to the nearest blocked centre) lies within about 1.6 cells of
  /// @p radius: every blocked square is farther than d - sqrt(2) s from
  /// p_W, and the nearest one nearer than d + (sqrt(2) - 1) s / 2. In that
  /// band the cells the disc can reach are scanned exactly.
  [[nodiscard]] bool is_free(Vec2 p_W, double radius) const noexcept {
    const auto c = geometry_.cell_at(p_W);
    if (!c) return false;
    const double s = geometry_.resolution;
    const double d = static_cast<double>(clearance_[geometry_.linear(*c)]);
    if (d > radius + std::sqrt(2.0) * s + 1e-6) return true;
    if (d + 0.5 * (std::sqrt(2.0) - 1.0) * s < radius - 1e-6) return false;
    return disc_clear_of_blocked_squares(p_W, radius);
  }
  /// Traversability integrand at @p p_W's cell; NaN outside.
  [[nodiscard]] float cost_at(Vec2 p_W) const noexcept {
    const auto c = geometry_.cell_at(p_W);
    return c ? cost_[geometry_.linear(*c)] : std::numeric_limits<float>::quiet_NaN();
  }

  /// Counts of walkable (free + unknown), blocked and unknown cells.
  struct Counts {
    std::size_t free{0};
    std::size_t unknown{0};
    std::size_t blocked{0};
  };
  [[nodiscard]] Counts counts() const noexcept;

  /// The layers as a GridMap with the names of compute_derived_layers()
  /// (layers::kElevation: the raw elevation, kElevationSmoothed, kSlope,
  /// kClass, kClearance, kCost), for drawing and export.
  [[nodiscard]] GridMap to_grid_map() const;

  /// What the last build kept from the one before it (LocalMapParams::incremental).
  struct Reused {
    std::size_t smoothed{0};  ///< cells whose smoothed elevation was kept.
    std::size_t slope{0};     ///< cells whose slope was kept.
  };
  [[nodiscard]] Reused reused() const noexcept { return reused_; }

 private:
  friend class LocalMapBuilder;
  /// Where the layers came from, so that the next build can tell what it may keep.
  struct Source {
    bool valid{false};
    Vec2 origin;  ///< of the source grid.
    double resolution{0.0};
    CellIndex first;  ///< the source cell of local cell (0, 0).
    double smoothing_radius{0.0};
    double min_known_fraction{0.0};
  };
  Source source_;
  Reused reused_;
  std::vector<float> previous_raw_, previous_smoothed_, previous_slope_;
  /// The exact test of is_free(): no blocked square within @p radius.
  [[nodiscard]] bool disc_clear_of_blocked_squares(Vec2 p_W, double radius) const noexcept;
  GridGeometry geometry_;
  Pose2 pose_;
  double z_robot_{0.0};
  std::vector<float> raw_, smoothed_, slope_, explicit_, clearance_, cost_;
  std::vector<CellClass> classes_;
};

/// A disc in the world frame, swept along a segment: a moving obstacle as
/// perception sees it, with where it goes next.
struct Disc {
  Vec2 center;
  double radius{0.0};  ///< [m]
  Vec2 sweep{};        ///< [m] it covers every disc centred on center + s sweep, s in [0, 1].
};

/// Builds local maps from a global map, reusing its buffers between cycles.
class LocalMapBuilder {
 public:
  /// Throws ParameterError for invalid params.
  explicit LocalMapBuilder(const LocalMapParams& params);

  /// Crops the square of side params.side centred on the cell of @p pose_W
  /// (aligned with the global grid), copies the "elevation" layer (required)
  /// and the optional "obstacle" layer, marks cells outside the global map
  /// kOutside, and computes every derived layer. @p z_robot [m] defaults to
  /// the smoothed elevation under the robot (or the median known elevation
  /// when that is unknown, 0 when nothing is known). Throws
  /// std::invalid_argument for a non-finite pose or a missing elevation layer.
  /// Cells whose centres lie within one of @p movers (moving obstacles at map
  /// time, seen by perception, swept over where they go next) are obstacles
  /// too, before anything is derived.
  void build(const GridMap& global, const Pose2& pose_W, LocalMap& out,
             std::optional<double> z_robot = std::nullopt, std::span<const Disc> movers = {}) const;

  /// Convenience: a new local map.
  [[nodiscard]] LocalMap build(const GridMap& global, const Pose2& pose_W,
                               std::optional<double> z_robot = std::nullopt) const;

  [[nodiscard]] const LocalMapParams& params() const noexcept { return params_; }

 private:
  LocalMapParams params_;
};

/// Cells of a world of @p world_resolution [m] per side of one cell of at
/// most @p cell_size [m]: max(1, floor(cell_size / world_resolution)) (1 for
/// a non-positive or NaN cell_size).
[[nodiscard]] int coarsening_factor(double world_resolution, double cell_size) noexcept;

/// The world map @p fine with @p factor x @p factor of its cells merged into
/// one, for a planner that needs no finer cells: same origin, resolution
/// factor times larger, ceil(width / factor) x ceil(height / factor) cells;
/// an "elevation" layer (required) and an "obstacle" layer, nothing else.
/// Conservative: a coarse cell's elevation is the highest of its cells, NaN
/// (unknown) when any of them is unknown; it is an obstacle when any of its
/// cells is, and so is a cell of the last row or column that reaches beyond
/// the fine map. Factor 1 copies those two layers. Throws
/// std::invalid_argument for factor < 1 or a missing elevation layer.
[[nodiscard]] GridMap coarsen(const GridMap& fine, int factor);

/// Computes the derived layers of a whole grid map (smoothed elevation,
/// slope, class, clearance, cost) in place, adding them as layers named
/// layers::kElevationSmoothed, kSlope, kClass (CellClass as float), kClearance
/// and kCost. Used for drawing and statistics of global maps.
void compute_derived_layers(GridMap& map, const TerrainParams& params);

}  // namespace clfnav::map
