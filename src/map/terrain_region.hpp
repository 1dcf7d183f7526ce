#pragma once
/// @file
/// The smoothing and slope stages of terrain.hpp on parts of a grid, for the
/// incremental local map (local_map.cpp): a cell's value computed here is the
/// value the whole-grid functions give it, bit for bit, and away from the
/// grid's borders it depends on the cells around it only (not on where the
/// grid was cropped), so a build can keep the values of an overlapping crop.

#include <span>

#include <clfnav/map/grid.hpp>

namespace clfnav::map::detail {

/// Columns [x0, x1) of rows [y0, y1).
struct CellRect {
  int x0{0};
  int y0{0};
  int x1{0};
  int y1{0};
  [[nodiscard]] bool empty() const noexcept { return x0 >= x1 || y0 >= y1; }
};

/// Cells of the smoothing disc's radius: floor(radius / resolution).
[[nodiscard]] int smoothing_cells(double radius, double resolution) noexcept;
/// Cells of the slope's half baseline: max(1, floor(half_baseline / resolution)).
[[nodiscard]] int slope_cells(double half_baseline, double resolution) noexcept;

/// smooth_elevation() on the cells of @p rects only (the rest of @p out is
/// left as it is).
void smooth_elevation_in(const GridGeometry& g, std::span<const float> raw, double radius,
                         double min_known_fraction, std::span<float> out,
                         std::span<const CellRect> rects);

/// compute_slope() on the cells of @p rects only.
void compute_slope_in(const GridGeometry& g, std::span<const float> elevation, double half_baseline,
                      std::span<float> out, std::span<const CellRect> rects);

}  // namespace clfnav::map::detail
