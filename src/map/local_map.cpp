#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include <clfnav/map/local_map.hpp>
#include <clfnav/map/raycast.hpp>

#include "terrain_region.hpp"

namespace clfnav::map {

ValidationError LocalMapParams::validate() const {
  return validate_fields(*this);
}

bool LocalMap::disc_clear_of_blocked_squares(Vec2 p_W, double radius) const noexcept {
  const GridGeometry& g = geometry_;
  const double s = g.resolution;
  const double reach = radius + 0.5 * s;  // centres farther than this on an axis cannot touch
  const CellIndex lo = g.cell_of({p_W.x - reach, p_W.y - reach});
  const CellIndex hi = g.cell_of({p_W.x + reach, p_W.y + reach});
  const double r2 = radius * radius;
  for (int y = std::max(lo.y, 0); y <= std::min(hi.y, g.height - 1); ++y) {
    for (int x = std::max(lo.x, 0); x <= std::min(hi.x, g.width - 1); ++x) {
      if (is_walkable(classes_[g.linear({x, y})])) continue;
      const Vec2 q = g.center({x, y});
      const double dx = std::max(std::abs(p_W.x - q.x) - 0.5 * s, 0.0);
      const double dy = std::max(std::abs(p_W.y - q.y) - 0.5 * s, 0.0);
      if (dx * dx + dy * dy <= r2) return false;
    }
  }
  return true;
}

LocalMap::Counts LocalMap::counts() const noexcept {
  Counts n;
  for (CellClass c : classes_) {
    if (c == CellClass::kFree) {
      ++n.free;
    } else if (c == CellClass::kUnknown) {
      ++n.unknown;
    } else {
      ++n.blocked;
    }
  }
  return n;
}

GridMap LocalMap::to_grid_map() const {
  GridMap m(geometry_);
  const auto put = [&](std::string_view name, std::span<const float> values) {
    const LayerId id = m.add_layer(name);
    std::copy(values.begin(), values.end(), m.layer(id).begin());
  };
  put(layers::kElevation, raw_);
  put(layers::kElevationSmoothed, smoothed_);
  put(layers::kSlope, slope_);
  const LayerId cls = m.add_layer(layers::kClass);
  for (std::size_t i = 0; i < classes_.size(); ++i) {
    m.layer(cls)[i] = static_cast<float>(classes_[i]);
  }
  put(layers::kClearance, clearance_);
  put(layers::kCost, cost_);
  return m;
}

LocalMapBuilder::LocalMapBuilder(const LocalMapParams& params) : params_(params) {
  throw_if_invalid(params.validate());
}

namespace {

double default_robot_elevation(std::span<const float> smoothed, CellIndex robot,
                               const GridGeometry& g) {
  if (g.contains(robot)) {
    const float e = smoothed[g.linear(robot)];
    if (!std::isnan(e)) return static_cast<double>(e);
  }
  std::vector<float> known;
  for (float v : smoothed) {
    if (!std::isnan(v)) known.push_back(v);
  }
  if (known.empty()) return 0.0;
  auto mid = known.begin() + static_cast<std::ptrdiff_t>(known.size() / 2);
  std::nth_element(known.begin(), mid, known.end());
  return static_cast<double>(*mid);
}

using detail::CellRect;

/// [lo, hi) of the cells at least m from both ends of [0, n) in a crop and
/// in the one before, shifted by d (cell x is the earlier crop's x + d).
CellRect kept_rect(int n, int m, int dx, int dy) {
  const int x0 = std::max(m, m - dx);
  const int y0 = std::max(m, m - dy);
  return {x0, y0, std::max(x0, std::min(n - m, n - m - dx)),
          std::max(y0, std::min(n - m, n - m - dy))};
}

/// The strips of [0, n)^2 around @p keep: below, above, left and right of it.
std::array<CellRect, 4> around(int n, const CellRect& keep) {
  if (keep.empty()) return {CellRect{0, 0, n, n}, CellRect{}, CellRect{}, CellRect{}};
  return {CellRect{0, 0, n, keep.y0}, CellRect{0, keep.y1, n, n},
          CellRect{0, keep.y0, keep.x0, keep.y1}, CellRect{keep.x1, keep.y0, n, keep.y1}};
}

std::size_t area(const CellRect& r) {
  return r.empty() ? 0
                   : static_cast<std::size_t>(r.x1 - r.x0) * static_cast<std::size_t>(r.y1 - r.y0);
}

/// Copies the cells of @p r from @p from, the n x n crop shifted by (dx, dy).
void copy_shifted(std::span<const float> from, int dx, int dy, std::span<float> to, int n,
                  const CellRect& r) {
  if (r.empty()) return;
  const auto at = [n](int x, int y) {
    return static_cast<std::ptrdiff_t>(y) * n + static_cast<std::ptrdiff_t>(x);
  };
  for (int y = r.y0; y < r.y1; ++y) {
    std::copy_n(from.begin() + at(r.x0 + dx, y + dy), r.x1 - r.x0, to.begin() + at(r.x0, y));
  }
}

/// Whether the cells two n x n crops shifted by (dx, dy) share hold the same bits.
bool same_shared_cells(std::span<const float> before, std::span<const float> now, int n, int dx,
                       int dy) {
  const int x0 = std::max(0, -dx);
  const int x1 = std::min(n, n - dx);
  const int y0 = std::max(0, -dy);
  const int y1 = std::min(n, n - dy);
  if (x0 >= x1 || y0 >= y1) return false;
  const auto bytes = static_cast<std::size_t>(x1 - x0) * sizeof(float);
  for (int y = y0; y < y1; ++y) {
    const float* a = now.data() + static_cast<std::ptrdiff_t>(y) * n + x0;
    const float* b = before.data() + static_cast<std::ptrdiff_t>(y + dy) * n + x0 + dx;
    if (std::memcmp(a, b, bytes) != 0) return false;
  }
  return true;
}

}  // namespace

void LocalMapBuilder::build(const GridMap& global, const Pose2& pose_W, LocalMap& out,
                            std::optional<double> z_robot, std::span<const Disc> movers) const {
  if (!pose_W.is_finite()) {
    throw std::invalid_argument("LocalMapBuilder: robot pose (" + format_value(pose_W.x) + ", " +
                                format_value(pose_W.y) + ", " + format_value(pose_W.theta) +
                                ") is not finite");
  }
  if (z_robot && !std::isfinite(*z_robot)) {
    throw std::invalid_argument("LocalMapBuilder: robot elevation " + format_value(*z_robot) +
                                " is not finite");
  }
  const GridGeometry& gg = global.geometry();
  const LayerId elevation_id = global.layer_id(layers::kElevation);
  const std::optional<LayerId> obstacle_id = global.find_layer(layers::kObstacle);

  const int n = std::max(1, static_cast<int>(std::lround(params_.side / gg.resolution)));
  const CellIndex robot_global = gg.cell_of(pose_W.position());
  const CellIndex first{robot_global.x - n / 2, robot_global.y - n / 2};
  const TerrainParams& tp = params_.terrain;
  // The previous build, when it is of the same source grid, size and
  // smoothing, may lend its smoothed elevation and slope (see below).
  const LocalMap::Source before = out.source_;
  const std::size_t cells_n = static_cast<std::size_t>(n) * static_cast<std::size_t>(n);
  const bool may_keep = params_.incremental && before.valid && before.origin == gg.origin &&
                        out.raw_.size() == cells_n && out.smoothed_.size() == cells_n &&
                        out.slope_.size() == cells_n && before.resolution == gg.resolution &&
                        out.geometry_.width == n && out.geometry_.height == n &&
                        before.smoothing_radius == tp.smoothing_radius &&
                        before.min_known_fraction == tp.min_known_fraction;
  const int dx = first.x - before.first.x;
  const int dy = first.y - before.first.y;
  out.source_ = {};
  if (may_keep) {
    out.raw_.swap(out.previous_raw_);
    out.smoothed_.swap(out.previous_smoothed_);
    out.slope_.swap(out.previous_slope_);
  }
  GridGeometry& g = out.geometry_;
  g.resolution = gg.resolution;
  g.width = n;
  g.height = n;
  g.origin = {gg.origin.x + first.x * gg.resolution, gg.origin.y + first.y * gg.resolution};
  out.pose_ = pose_W;
  const std::size_t cells = g.cell_count();
  for (auto* v :
       {&out.raw_, &out.smoothed_, &out.slope_, &out.explicit_, &out.clearance_, &out.cost_}) {
    v->resize(cells);
  }
  out.classes_.resize(cells);

  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::span<const float> elevation = global.layer(elevation_id);
  std::span<const float> obstacle;
  if (obstacle_id) obstacle = global.layer(*obstacle_id);
  // The square's cells inside the world: columns [x0, x1), rows [y0, y1)
  // (possibly empty); the rest is outside, unknown and unobstructed.
  const int x0 = std::clamp(-first.x, 0, n);
  const int x1 = std::clamp(gg.width - first.x, x0, n);
  const int y0 = std::clamp(-first.y, 0, n);
  const int y1 = std::clamp(gg.height - first.y, y0, n);
  std::fill(out.raw_.begin(), out.raw_.end(), nan);
  std::fill(out.explicit_.begin(), out.explicit_.end(), 0.0f);
  for (int y = y0; y < y1; ++y) {
    const std::size_t i = g.linear({x0, y});
    const std::size_t j = gg.linear({first.x + x0, first.y + y});
    const auto len = static_cast<std::ptrdiff_t>(x1 - x0);
    std::copy_n(elevation.begin() + static_cast<std::ptrdiff_t>(j), len,
                out.raw_.begin() + static_cast<std::ptrdiff_t>(i));
    if (!obstacle.empty()) {
      std::copy_n(obstacle.begin() + static_cast<std::ptrdiff_t>(j), len,
                  out.explicit_.begin() + static_cast<std::ptrdiff_t>(i));
    }
  }
  for (const Disc& d : movers) {
    if (!(d.radius > 0.0) || !d.center.is_finite() || !d.sweep.is_finite()) continue;
    // The cells whose centres the swept disc (a capsule) covers.
    const Vec2 end = d.center + d.sweep;
    const double len2 = d.sweep.squared_norm();
    const Vec2 lo_p{std::min(d.center.x, end.x) - d.radius, std::min(d.center.y, end.y) - d.radius};
    const Vec2 hi_p{std::max(d.center.x, end.x) + d.radius, std::max(d.center.y, end.y) + d.radius};
    const CellIndex lo = g.cell_of(lo_p);
    const CellIndex hi = g.cell_of(hi_p);
    for (int y = std::max(lo.y, 0); y <= std::min(hi.y, n - 1); ++y) {
      for (int x = std::max(lo.x, 0); x <= std::min(hi.x, n - 1); ++x) {
        const Vec2 c = g.center({x, y});
        const Vec2 rel = c - d.center;
        const double u =
            len2 > 0.0 ? std::clamp((rel.x * d.sweep.x + rel.y * d.sweep.y) / len2, 0.0, 1.0) : 0.0;
        if ((rel - u * d.sweep).norm() <= d.radius) out.explicit_[g.linear({x, y})] = 1.0f;
      }
    }
    // The cell under its centre, however coarse the grid.
    if (const auto c = g.cell_at(d.center)) out.explicit_[g.linear(*c)] = 1.0f;
  }
  // Smoothed elevation and slope (classify_terrain's first two stages). Away
  // from the crop's border a cell's values depend only on the raw cells
  // around it (terrain_region.hpp): those the previous crop had away from its
  // border too are kept when the raw cells the crops share are unchanged.
  CellRect keep_smoothed;
  CellRect keep_slope;
  if (may_keep && same_shared_cells(out.previous_raw_, out.raw_, n, dx, dy)) {
    const int k = detail::smoothing_cells(tp.smoothing_radius, g.resolution);
    keep_smoothed = kept_rect(n, k, dx, dy);
    keep_slope = kept_rect(n, k + detail::slope_cells(tp.smoothing_radius, g.resolution), dx, dy);
    copy_shifted(out.previous_smoothed_, dx, dy, out.smoothed_, n, keep_smoothed);
    copy_shifted(out.previous_slope_, dx, dy, out.slope_, n, keep_slope);
  }
  const std::array<CellRect, 4> smooth_rest = around(n, keep_smoothed);
  detail::smooth_elevation_in(g, out.raw_, tp.smoothing_radius, tp.min_known_fraction,
                              out.smoothed_, smooth_rest);
  const std::array<CellRect, 4> slope_rest = around(n, keep_slope);
  detail::compute_slope_in(g, out.smoothed_, tp.smoothing_radius, out.slope_, slope_rest);
  out.reused_ = {area(keep_smoothed), area(keep_slope)};
  classify_cells(g, out.raw_, out.smoothed_, out.slope_, out.explicit_, tp, out.classes_);
  for (int y = 0; y < n; ++y) {
    const auto row = out.classes_.begin() + static_cast<std::ptrdiff_t>(g.linear({0, y}));
    if (y < y0 || y >= y1) {
      std::fill(row, row + n, CellClass::kOutside);
    } else {
      std::fill(row, row + x0, CellClass::kOutside);
      std::fill(row + x1, row + n, CellClass::kOutside);
    }
  }
  const CellIndex robot_local{robot_global.x - first.x, robot_global.y - first.y};
  if (params_.glass_wall_cleanup) glass_wall_cleanup(g, robot_local, out.classes_);
  clearance_transform(g, out.classes_, out.clearance_);
  out.z_robot_ = z_robot ? *z_robot : default_robot_elevation(out.smoothed_, robot_local, g);
  traversability_cost(g, out.smoothed_, out.slope_, out.classes_, tp, out.cost_);
  out.source_ = {true, gg.origin, gg.resolution, first, tp.smoothing_radius, tp.min_known_fraction};
}

LocalMap LocalMapBuilder::build(const GridMap& global, const Pose2& pose_W,
                                std::optional<double> z_robot) const {
  LocalMap out;
  build(global, pose_W, out, z_robot);
  return out;
}

int coarsening_factor(double world_resolution, double cell_size) noexcept {
  const double r = cell_size / world_resolution;
  if (!(r >= 2.0)) return 1;  // also NaN
  constexpr double kMax = 1 << 16;
  return static_cast<int>(std::floor(std::min(r, kMax) + 1e-9));
}

GridMap coarsen(const GridMap& fine, int factor) {
  if (factor < 1) {
    throw std::invalid_argument("coarsen: factor = " + std::to_string(factor) +
                                " is invalid: must be >= 1");
  }
  const GridGeometry& fg = fine.geometry();
  const std::span<const float> elevation = fine.layer(fine.layer_id(layers::kElevation));
  const std::optional<LayerId> obstacle_id = fine.find_layer(layers::kObstacle);
  std::span<const float> obstacle;
  if (obstacle_id) obstacle = fine.layer(*obstacle_id);
  GridGeometry g = fg;
  g.resolution = fg.resolution * factor;
  g.width = (fg.width + factor - 1) / factor;
  g.height = (fg.height + factor - 1) / factor;
  GridMap coarse(g);
  const std::span<float> e_out = coarse.layer(coarse.add_layer(layers::kElevation));
  const std::span<float> o_out = coarse.layer(coarse.add_layer(layers::kObstacle, 0.0f));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int cy = 0; cy < g.height; ++cy) {
    for (int cx = 0; cx < g.width; ++cx) {
      const int x0 = cx * factor;
      const int y0 = cy * factor;
      const int x1 = std::min(x0 + factor, fg.width);
      const int y1 = std::min(y0 + factor, fg.height);
      const bool partial = x1 - x0 < factor || y1 - y0 < factor;
      float highest = -std::numeric_limits<float>::infinity();
      bool unknown = false;
      bool blocked = partial;
      bool obstacle_known = partial || obstacle.empty();
      for (int y = y0; y < y1; ++y) {
        for (int x = x0; x < x1; ++x) {
          const std::size_t i = fg.linear({x, y});
          const float v = elevation[i];
          if (std::isnan(v)) {
            unknown = true;
          } else {
            highest = std::max(highest, v);
          }
          if (!obstacle.empty() && !std::isnan(obstacle[i])) {
            obstacle_known = true;
            blocked = blocked || obstacle[i] > 0.5f;
          }
        }
      }
      const std::size_t c = g.linear({cx, cy});
      e_out[c] = unknown ? nan : highest;
      o_out[c] = blocked ? 1.0f : (obstacle_known ? 0.0f : nan);
    }
  }
  return coarse;
}

void compute_derived_layers(GridMap& map, const TerrainParams& params) {
  throw_if_invalid(params.validate());
  const GridGeometry& g = map.geometry();
  const LayerId elevation_id = map.layer_id(layers::kElevation);
  const std::optional<LayerId> obstacle_id = map.find_layer(layers::kObstacle);
  const LayerId smoothed = map.ensure_layer(layers::kElevationSmoothed);
  const LayerId slope = map.ensure_layer(layers::kSlope);
  const LayerId cls = map.ensure_layer(layers::kClass);
  const LayerId clearance = map.ensure_layer(layers::kClearance);
  const LayerId cost = map.ensure_layer(layers::kCost);
  std::vector<CellClass> classes(g.cell_count());
  std::span<const float> obstacle;
  if (obstacle_id) obstacle = map.layer(*obstacle_id);
  classify_terrain(g, map.layer(elevation_id), obstacle, params, map.layer(smoothed),
                   map.layer(slope), classes);
  for (std::size_t i = 0; i < classes.size(); ++i)
    map.layer(cls)[i] = static_cast<float>(classes[i]);
  clearance_transform(g, classes, map.layer(clearance));
  traversability_cost(g, map.layer(smoothed), map.layer(slope), classes, params, map.layer(cost));
}

}  // namespace clfnav::map
