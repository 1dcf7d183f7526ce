#pragma once
/// @file
/// The multi-layer 2.5D grid map: one geometry shared by named float layers,
/// NaN meaning unknown.
///
/// Cell convention (see docs/maps.md): cell (x, y) covers the half-open
/// square [origin.x + x res, origin.x + (x+1) res) x [origin.y + y res,
/// origin.y + (y+1) res) in the world frame; x grows along world +x, y along
/// world +y (so image row 0, the top, is y = height - 1). Storage is
/// row-major: linear index = y * width + x.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <clfnav/core/pose.hpp>
#include <clfnav/core/validate.hpp>

namespace clfnav::map {

/// A cell of a grid: column x and row y (not a position).
struct CellIndex {
  int x{0};
  int y{0};
  friend constexpr bool operator==(CellIndex, CellIndex) noexcept = default;
};

/// Size, resolution and placement of a grid in the world frame.
struct GridGeometry {
  double resolution{0.05};  ///< [m/cell], (0, 100].
  Vec2 origin{};  ///< [m] world position of the outer corner of cell (0, 0) (min x, min y).
  int width{0};   ///< cells along x, >= 1.
  int height{0};  ///< cells along y, >= 1.

  /// Empty when valid; otherwise names the field and value.
  [[nodiscard]] ValidationError validate() const;

  [[nodiscard]] std::size_t cell_count() const noexcept {
    return static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  }
  [[nodiscard]] bool contains(CellIndex c) const noexcept {
    return c.x >= 0 && c.y >= 0 && c.x < width && c.y < height;
  }
  /// The cell whose square holds @p p_W (floor, with positions within 1e-9
  /// cell below a boundary snapped onto it), whether or not it is inside the grid.
  /// Non-finite or astronomically far positions give a cell outside every grid.
  [[nodiscard]] CellIndex cell_of(Vec2 p_W) const noexcept {
    // A position within 1e-9 of a cell of a boundary counts as on it, so that
    // decimal coordinates such as origin + 0.1 m land where users expect.
    constexpr double kSnap = 1e-9;
    const double fx = std::floor((p_W.x - origin.x) / resolution + kSnap);
    const double fy = std::floor((p_W.y - origin.y) / resolution + kSnap);
    // Positions beyond int range (or NaN) map to a cell outside any grid.
    constexpr double kLimit = 1e9;
    if (!(std::abs(fx) < kLimit) || !(std::abs(fy) < kLimit)) return {-1, -1};
    return {static_cast<int>(fx), static_cast<int>(fy)};
  }
  /// The cell holding @p p_W, or nothing when it lies outside the grid.
  [[nodiscard]] std::optional<CellIndex> cell_at(Vec2 p_W) const noexcept {
    const CellIndex c = cell_of(p_W);
    if (!contains(c)) return std::nullopt;
    return c;
  }
  /// World position of the centre of cell @p c.
  [[nodiscard]] Vec2 center(CellIndex c) const noexcept {
    return {origin.x + (c.x + 0.5) * resolution, origin.y + (c.y + 0.5) * resolution};
  }
  [[nodiscard]] std::size_t linear(CellIndex c) const noexcept {
    return static_cast<std::size_t>(c.y) * static_cast<std::size_t>(width) +
           static_cast<std::size_t>(c.x);
  }
  [[nodiscard]] CellIndex cell(std::size_t linear_index) const noexcept {
    return {static_cast<int>(linear_index % static_cast<std::size_t>(width)),
            static_cast<int>(linear_index / static_cast<std::size_t>(width))};
  }
  /// [m] world size along x and y.
  [[nodiscard]] double size_x() const noexcept { return width * resolution; }
  [[nodiscard]] double size_y() const noexcept { return height * resolution; }
  /// True when @p p_W lies inside the grid's rectangle.
  [[nodiscard]] bool contains(Vec2 p_W) const noexcept { return cell_at(p_W).has_value(); }
};

/// Handle of a layer, obtained once by name and then used in hot loops.
struct LayerId {
  std::size_t index{0};
  friend constexpr bool operator==(LayerId, LayerId) noexcept = default;
};

/// Standard layer names: the input layers every map has, and the derived
/// layers compute_derived_layers() and LocalMap::to_grid_map() write.
namespace layers {
/// [m] the elevation as measured; NaN: unknown.
inline constexpr std::string_view kElevation = "elevation";
/// 1: explicit obstacle, 0: none, NaN: unknown.
inline constexpr std::string_view kObstacle = "obstacle";
/// [m] the elevation smoothed over TerrainParams::smoothing_radius.
inline constexpr std::string_view kElevationSmoothed = "elevation_smoothed";
/// [1] rise over run of the smoothed elevation.
inline constexpr std::string_view kSlope = "slope";
/// CellClass as a float.
inline constexpr std::string_view kClass = "class";
/// [m] distance to the nearest blocked cell.
inline constexpr std::string_view kClearance = "clearance";
/// [m] the traversability integrand (TerrainParams::blocked_cost on blocked cells).
inline constexpr std::string_view kCost = "cost";
}  // namespace layers

/// A grid geometry with named float layers of one value per cell.
class GridMap {
 public:
  /// An empty map (no layers). Throws ParameterError for an invalid geometry.
  explicit GridMap(const GridGeometry& geometry);

  [[nodiscard]] const GridGeometry& geometry() const noexcept { return geometry_; }

  /// Adds a layer filled with @p fill (NaN by default). Throws
  /// std::invalid_argument if the name exists or is empty.
  LayerId add_layer(std::string_view name, float fill = std::numeric_limits<float>::quiet_NaN());
  /// The layer called @p name, or nothing.
  [[nodiscard]] std::optional<LayerId> find_layer(std::string_view name) const noexcept;
  /// The layer called @p name; throws std::out_of_range naming it when missing.
  [[nodiscard]] LayerId layer_id(std::string_view name) const;
  /// The layer called @p name, added (filled with @p fill) if missing.
  LayerId ensure_layer(std::string_view name, float fill = std::numeric_limits<float>::quiet_NaN());
  [[nodiscard]] bool has_layer(std::string_view name) const noexcept {
    return find_layer(name).has_value();
  }

  [[nodiscard]] std::span<float> layer(LayerId id) noexcept { return data_[id.index]; }
  [[nodiscard]] std::span<const float> layer(LayerId id) const noexcept { return data_[id.index]; }
  [[nodiscard]] float& at(LayerId id, CellIndex c) noexcept {
    return data_[id.index][geometry_.linear(c)];
  }
  [[nodiscard]] float at(LayerId id, CellIndex c) const noexcept {
    return data_[id.index][geometry_.linear(c)];
  }
  [[nodiscard]] const std::vector<std::string>& layer_names() const noexcept { return names_; }

 private:
  GridGeometry geometry_;
  std::vector<std::string> names_;
  std::vector<std::vector<float>> data_;
};

}  // namespace clfnav::map
