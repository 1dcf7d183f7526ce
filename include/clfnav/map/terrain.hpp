#pragma once
/// @file
/// Derived terrain layers of a grid (paper Secs. IV-B-3 and V-B-1), each a
/// documented function of the raw layers and TerrainParams:
///  - smoothed elevation: disc average of the known raw cells;
///  - slope C_s: magnitude of the elevation gradient;
///  - cell classes: free, unknown-but-walkable, obstacle, hole, shadow, outside;
///  - clearance: exact Euclidean distance to the nearest blocked cell;
///  - traversability integrand: C_e + k_s C_s + k_r (C_e - z_r) less a
///    per-cycle constant (+ unknown cost).

#include <cstdint>
#include <limits>
#include <span>
#include <string_view>

#include <clfnav/core/fields.hpp>
#include <clfnav/core/validate.hpp>
#include <clfnav/map/grid.hpp>

namespace clfnav::map {

/// Parameters of the derived layers (fields() gives units, ranges and meanings).
struct TerrainParams {
  double smoothing_radius{0.1};
  double min_known_fraction{0.2};
  double max_slope{1.0};  // rise over run, over +-smoothing_radius
  double max_step_height{0.3};
  double max_elevation{std::numeric_limits<double>::infinity()};
  /// Unknown regions (after smoothing) at least min_hole_radius wide are
  /// holes; smaller ones are walkable unknowns.
  double min_hole_radius{0.25};
  double k_s{1.0};
  double k_r{1.0};
  double unknown_cost{2.0};
  double blocked_cost{10.0};  // display only

  static constexpr std::string_view kSection = "map";
  template <class Self, class V>
  static void fields(Self& p, V&& v) {
    v.number("smoothing_radius", p.smoothing_radius, "m", closed(0, 2),
             "radius of the elevation smoothing disc");
    v.number("min_known_fraction", p.min_known_fraction, "1", closed(0, 1),
             "a cell stays known when at least this fraction of its disc is known");
    v.number("max_slope", p.max_slope, "1", positive(),
             "steeper cells are obstacles (rise over run)");
    v.number("max_step_height", p.max_step_height, "m", positive(),
             "a larger raw height jump to a neighbour is an obstacle");
    v.number("max_elevation", p.max_elevation, "m", any_number(),
             "higher cells are obstacles (inf: off; indoor worlds recommend one)");
    v.number("min_hole_radius", p.min_hole_radius, "m", closed(0, 10),
             "unknown regions at least this wide are holes");
    v.number("k_s", p.k_s, "m", non_negative(), "weight of slope in the traversability integrand");
    v.number("k_r", p.k_r, "1", non_negative(),
             "weight of the height relative to the robot, C_e - z_r");
    v.number("unknown_cost", p.unknown_cost, "m", non_negative(),
             "cost added on walkable cells of unknown raw elevation");
    v.number("blocked_cost", p.blocked_cost, "m", non_negative(),
             "cost shown on blocked cells (display only)");
  }

  /// Empty when valid; otherwise names the field and value.
  [[nodiscard]] ValidationError validate() const;
};

/// What a cell is, for walking.
enum class CellClass : std::uint8_t {
  kFree = 0,  ///< known and walkable.
  /// raw elevation unknown, but filled in by smoothing or in a patch narrower than
  /// min_hole_radius; walkable at a cost.
  kUnknown = 1,
  kObstacle = 2,  ///< explicit obstacle, too steep, too high or a step too tall.
  /// in an unknown region (after smoothing) at least min_hole_radius wide (an unknown pit): not
  /// walkable.
  kHole = 3,
  kShadow = 4,   ///< behind an obstacle from the robot (glass-wall cleanup): not walkable.
  kOutside = 5,  ///< outside the source map: not walkable.
};

/// Free and unknown-but-smoothed cells are walkable; the rest block.
[[nodiscard]] constexpr bool is_walkable(CellClass c) noexcept {
  return c == CellClass::kFree || c == CellClass::kUnknown;
}
/// Only obstacles stop the sensor's rays in the glass-wall cleanup.
[[nodiscard]] constexpr bool blocks_view(CellClass c) noexcept {
  return c == CellClass::kObstacle;
}

/// "free", "unknown", "obstacle", "hole", "shadow", "outside".
[[nodiscard]] std::string_view to_string(CellClass c) noexcept;

/// Disc average of the known (non-NaN) cells of @p raw within @p radius [m]
/// of each cell centre; NaN where fewer than @p min_known_fraction of the
/// disc's cells inside the grid are known. Cost O(cells x disc cells).
void smooth_elevation(const GridGeometry& g, std::span<const float> raw, double radius,
                      double min_known_fraction, std::span<float> out);

/// Magnitude of the gradient of @p elevation by central differences over
/// +-k cells, k = max(1, floor(half_baseline / resolution)) (one-sided when a
/// neighbour is unknown or outside; a component is 0 when both are); NaN on
/// unknown cells. A baseline of the smoothing radius keeps sensor noise from
/// looking like steep ground.
void compute_slope(const GridGeometry& g, std::span<const float> elevation, double half_baseline,
                   std::span<float> out);

/// Classifies every cell. @p explicit_obstacle may be empty (no such layer);
/// a value > 0.5 marks an obstacle. Order of precedence: explicit obstacle;
/// hole (smoothed unknown, in a 4-connected unknown region whose largest
/// distance to a known cell is >= min_hole_radius, grown over the raw-unknown
/// cells of its rim that smoothing filled in); obstacle by threshold
/// (slope > max_slope, raw jump to a 4-neighbour > max_step_height,
/// elevation > max_elevation); unknown (raw unknown, or a narrower unknown
/// patch); free. Cost O(cells).
void classify_cells(const GridGeometry& g, std::span<const float> raw,
                    std::span<const float> smoothed, std::span<const float> slope,
                    std::span<const float> explicit_obstacle, const TerrainParams& params,
                    std::span<CellClass> out);

/// The classification pipeline in one call: smooth_elevation of @p raw into
/// @p smoothed, compute_slope of it into @p slope (half-baseline
/// smoothing_radius) and classify_cells into @p classes; every span holds
/// one value per cell of @p g.
void classify_terrain(const GridGeometry& g, std::span<const float> raw,
                      std::span<const float> explicit_obstacle, const TerrainParams& params,
                      std::span<float> smoothed, std::span<float> slope,
                      std::span<CellClass> classes);

/// Exact Euclidean distance [m] from each cell centre to the nearest cell
/// with @p is_site != 0 (+inf when there is none), by the separable
/// lower-envelope transform of Felzenszwalb & Huttenlocher (O(cells)).
void distance_to_sites(const GridGeometry& g, std::span<const std::uint8_t> is_site,
                       std::span<float> out);

/// Exact Euclidean distance [m] from each cell centre to the nearest
/// non-walkable cell centre (0 on such cells, +inf when there is none), by
/// the separable lower-envelope transform of Felzenszwalb & Huttenlocher
/// (O(cells)).
void clearance_transform(const GridGeometry& g, std::span<const CellClass> classes,
                         std::span<float> out);

/// Per-cell integrand of the traversability T (paper Sec. IV-B-3, the sum
/// C_e + k_s C_s + k_r (C_e - z_r)) less a constant of the planning cycle,
/// (1 + k_r) e_ref - k_r z_r, with e_ref the lowest known smoothed elevation of
/// the grid: (1 + k_r)(C_e - e_ref) + k_s C_s (+ unknown_cost on kUnknown
/// cells). It keeps the paper's preference for low ground (a valley costs
/// less than a crest at the robot's height), does not depend on the map's
/// datum, and is never negative (RRT* needs non-negative edge costs); the
/// robot's elevation z_r cancels out. Blocked cells get blocked_cost. See
/// docs/maps.md.
void traversability_cost(const GridGeometry& g, std::span<const float> smoothed,
                         std::span<const float> slope, std::span<const CellClass> classes,
                         const TerrainParams& params, std::span<float> out);

}  // namespace clfnav::map
