#pragma once
/// @file
/// Quantities of a local map along straight segments: the traversability
/// line integral of the CLF-RRT*'s cost (paper Sec. IV-B-3), shared by the
/// planner and the sub-goal finder, and the cells a segment passes through
/// (the planner's collision test).

#include <cmath>
#include <cstddef>
#include <limits>
#include <span>

#include <clfnav/core/pose.hpp>
#include <clfnav/map/grid.hpp>
#include <clfnav/map/local_map.hpp>

namespace clfnav::map {

/// T of the straight segment @p a -> @p b: the trapezoid rule on the cost
/// integrand resampled every cell (the summand of traversability_integral).
[[nodiscard]] double segment_traversability(const LocalMap& local, Vec2 a, Vec2 b) noexcept;

/// The same along a polyline: @p integrand holds the integrand at @p a (NaN:
/// look it up) and returns with the one at @p b, so that consecutive segments
/// share their end points' look-ups.
double segment_traversability(const LocalMap& local, Vec2 a, Vec2 b, double& integrand) noexcept;

/// The traversability T of a trajectory (paper Sec. IV-B-3) as a line
/// integral of the local map's cost integrand over arc length: the polyline
/// through @p samples is resampled every cell and integrated by the
/// trapezoid rule, so T does not depend on the rollout's step. Unknown
/// (NaN) integrand values count as 0.
[[nodiscard]] double traversability_integral(const LocalMap& local,
                                             std::span<const Pose2> samples) noexcept;

/// Calls @p visit(value) with the value of @p layer (one float per cell of
/// @p g, row-major) at every cell that the segment @p a -> @p b passes
/// through, in order from @p a (Amanatides and Woo's traversal; where it
/// crosses a corner exactly, both side cells as well); 0 for cells outside
/// the grid. A point within 1e-9 of a cell boundary lies on it, as in
/// GridGeometry::cell_of. Stops and returns false as soon as @p visit does.
template <class Visit>
bool for_each_cell_on_segment(const GridGeometry& g, std::span<const float> layer, Vec2 a, Vec2 b,
                              Visit&& visit) {
  const double inv = 1.0 / g.resolution;
  const double ax = (a.x - g.origin.x) * inv;
  const double ay = (a.y - g.origin.y) * inv;
  const double dx = (b.x - a.x) * inv;
  const double dy = (b.y - a.y) * inv;
  // As GridGeometry::cell_of: a point within 1e-9 of a cell boundary is on it.
  const auto cell = [](double u) {
    return std::floor(u + 1e-9);
  };
  long cx = static_cast<long>(cell(ax));
  long cy = static_cast<long>(cell(ay));
  const long ex = static_cast<long>(cell(ax + dx));
  const long ey = static_cast<long>(cell(ay + dy));
  const auto value = [&](long x, long y) {
    if (x < 0 || y < 0 || x >= g.width || y >= g.height) return 0.0;
    return static_cast<double>(
        layer[static_cast<std::size_t>(y) * static_cast<std::size_t>(g.width) +
              static_cast<std::size_t>(x)]);
  };
  if (!visit(value(cx, cy))) return false;
  const long step_x = dx > 0.0 ? 1 : -1;
  const long step_y = dy > 0.0 ? 1 : -1;
  const double inf = std::numeric_limits<double>::infinity();
  // Parameter t in [0, 1] along the segment at the next x and y boundaries.
  const double delta_x = dx != 0.0 ? std::abs(1.0 / dx) : inf;
  const double delta_y = dy != 0.0 ? std::abs(1.0 / dy) : inf;
  double next_x = dx != 0.0 ? ((dx > 0.0 ? cell(ax) + 1.0 : cell(ax)) - ax) / dx : inf;
  double next_y = dy != 0.0 ? ((dy > 0.0 ? cell(ay) + 1.0 : cell(ay)) - ay) / dy : inf;
  // At most the cells between the two ends (a corner crossing visits both).
  for (long left = std::abs(ex - cx) + std::abs(ey - cy); left > 0; --left) {
    if (std::abs(next_x - next_y) <= 1e-12) {
      // Through a corner: the two side cells as well.
      if (!visit(value(cx + step_x, cy)) || !visit(value(cx, cy + step_y))) return false;
      cx += step_x;
      cy += step_y;
      next_x += delta_x;
      next_y += delta_y;
      --left;
    } else if (next_x < next_y) {
      cx += step_x;
      next_x += delta_x;
    } else {
      cy += step_y;
      next_y += delta_y;
    }
    if (!visit(value(cx, cy))) return false;
  }
  return true;
}

}  // namespace clfnav::map
