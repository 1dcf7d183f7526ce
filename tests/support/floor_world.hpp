#pragma once
// A flat floor with an optional rectangular box of obstacle cells: the small
// world of the system, real-time and UDP tests.
#include <functional>
#include <optional>

#include <clfnav/map/grid.hpp>

namespace clfnav::test {

struct Box {
  double x0, x1, y0, y1;  ///< [m] cells whose centres lie strictly inside are obstacles.
};

/// Marks the cells of @p box as obstacles in @p m (its "obstacle" layer).
inline void add_box(map::GridMap& m, const Box& box) {
  const map::LayerId o = m.layer_id(map::layers::kObstacle);
  const map::GridGeometry& g = m.geometry();
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const Vec2 c = g.center({x, y});
      if (c.x > box.x0 && c.x < box.x1 && c.y > box.y0 && c.y < box.y1) m.at(o, {x, y}) = 1.0f;
    }
  }
}

/// A @p size_x by @p size_y m floor at 0.05 m from the origin.
inline map::GridMap floor_world(double size_x, double size_y, std::optional<Box> box = {}) {
  map::GridMap m({0.05,
                  {0.0, 0.0},
                  static_cast<int>(size_x / 0.05 + 0.5),
                  static_cast<int>(size_y / 0.05 + 0.5)});
  m.add_layer(map::layers::kElevation, 0.0f);
  m.add_layer(map::layers::kObstacle, 0.0f);
  if (box) add_box(m, *box);
  return m;
}

/// A 12 x 12 m floor at 0.05 m centred on the origin (cell centres at
/// 0.025 + 0.05 k), the cells whose centre satisfies @p blocked obstacles.
inline map::GridMap centred_floor(const std::function<bool(Vec2)>& blocked) {
  map::GridMap m({0.05, {-6.0, -6.0}, 240, 240});
  (void)m.add_layer(map::layers::kElevation, 0.0f);
  const map::LayerId o = m.add_layer(map::layers::kObstacle, 0.0f);
  const map::GridGeometry& g = m.geometry();
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      if (blocked(g.center({x, y}))) m.at(o, {x, y}) = 1.0f;
    }
  }
  return m;
}

}  // namespace clfnav::test
