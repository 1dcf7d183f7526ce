#pragma once
/// @file
/// Bresenham lines on the grid and the glass-wall cleanup of the paper's
/// Sec. V-B-1 / VI-D: cells that lie behind an obstacle as seen from the
/// robot are not walkable, however free the map says they are.

#include <cstdlib>
#include <span>

#include <clfnav/map/grid.hpp>
#include <clfnav/map/terrain.hpp>

namespace clfnav::map {

/// Visits the cells of the 8-connected Bresenham line from @p a to @p b,
/// both included, in order; stops early when @p visit returns false.
template <class Visit>
void bresenham_line(CellIndex a, CellIndex b, Visit&& visit) {
  const int dx = std::abs(b.x - a.x);
  const int dy = -std::abs(b.y - a.y);
  const int sx = a.x < b.x ? 1 : -1;
  const int sy = a.y < b.y ? 1 : -1;
  int error = dx + dy;
  CellIndex c = a;
  while (true) {
    if (!visit(c)) return;
    if (c == b) return;
    const int e2 = 2 * error;
    if (e2 >= dy) {
      error += dy;
      c.x += sx;
    }
    if (e2 <= dx) {
      error += dx;
      c.y += sy;
    }
  }
}

/// Casts one Bresenham ray from @p robot to every border cell of the grid;
/// on each ray, every walkable cell after the first cell that blocks the view
/// (an obstacle) becomes CellClass::kShadow. A cell is shadowed when any ray
/// through it is blocked before it. The robot's own cell never blocks. Total
/// work is proportional to the number of cells. Does nothing when @p robot is
/// outside the grid. Returns the number of cells shadowed.
std::size_t glass_wall_cleanup(const GridGeometry& g, CellIndex robot,
                               std::span<CellClass> classes);

}  // namespace clfnav::map
