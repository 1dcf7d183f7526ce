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
  double clearance{0.0};  ///< [m] to the nearest blocked cell centre (the cell's value).
  /// [1] its gradient (central differences; unit length near an obstacle, pointing away from
  /// it).
  Vec2 gradient;
};

/// The clearance layer of one local map, immutable once built.
class ClearanceGrid {
 public:
  /// Copies @p local's geometry and clearance layer.
  explicit ClearanceGrid(const LocalMap& local);

  [[nodiscard]] const GridGeometry& geometry() const noexcept { return geometry_; }

  /// The clearance of @p p_W's cell and its gradient by central differences
  /// over the neighbouring cells (one-sided at the border). Nothing outside
  /// the grid, or where a value involved is not finite (a map without any
  /// blocked cell has clearance +inf everywhere).
  [[nodiscard]] std::optional<ClearanceSample> sample(Vec2 p_W) const noexcept;

 private:
  GridGeometry geometry_;
  std::vector<float> clearance_;
};

}  // namespace clfnav::map
