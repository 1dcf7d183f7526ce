#pragma once
/// @file
/// A copy of a local map's clearance layer that outlives the map: the planner
/// rebuilds its local map in place every cycle, while the reactive loop's
/// safety filter (reactive/safety.hpp) reads the clearance of the map its
/// plan was made on between cycles, from another thread in real time.

#include <optional>
#include <vector>

#include <clfnav/core/pose.hpp>
#include <clfnav/map/grid.hpp>
#include <clfnav/map/local_map.hpp>

namespace clfnav::map {

/// The clearance at a point and its gradient.
struct ClearanceSample {
  /// [m] the cells' distance to the nearest blocked cell centre, interpolated
  /// bilinearly between the four cell centres around the point.
  double clearance{0.0};
  /// [1] the interpolant's gradient (unit length near a straight wall,
  /// pointing away from it).
  Vec2 gradient;
};

/// The clearance layer of one local map, immutable once built.
class ClearanceGrid {
 public:
  /// Copies @p local's geometry and clearance layer.
  explicit ClearanceGrid(const LocalMap& local);

  [[nodiscard]] const GridGeometry& geometry() const noexcept { return geometry_; }

  /// The clearance at @p p_W, interpolated bilinearly between the centres of
  /// the four cells around it, and the interpolant's gradient: continuous in
  /// p_W, so a robot sees the room it has within its cell (on a 0.2 m map a
  /// cell's value is blind to 10 cm either way). Beyond the outermost
  /// centres the border cells' values hold (the value is flat there; the
  /// gradient is the border cells' slope). Nothing outside the grid, or
  /// where a value involved is not finite (a map without any blocked cell
  /// has clearance +inf everywhere).
  [[nodiscard]] std::optional<ClearanceSample> sample(Vec2 p_W) const noexcept;

 private:
  GridGeometry geometry_;
  std::vector<float> clearance_;
};

}  // namespace clfnav::map
