#include <clfnav/map/raycast.hpp>

namespace clfnav::map {

std::size_t glass_wall_cleanup(const GridGeometry& g, CellIndex robot,
                               std::span<CellClass> classes) {
  if (!g.contains(robot)) return 0;
  std::size_t shadowed = 0;
  const auto cast = [&](CellIndex border) {
    bool blocked = false;
    bresenham_line(robot, border, [&](CellIndex c) {
      if (c == robot) return true;
      CellClass& cls = classes[g.linear(c)];
      if (blocked && is_walkable(cls)) {
        cls = CellClass::kShadow;
        ++shadowed;
      } else if (blocks_view(cls)) {
        blocked = true;
      }
      return true;
    });
  };
  for (int x = 0; x < g.width; ++x) {
    cast({x, 0});
    cast({x, g.height - 1});
  }
  for (int y = 1; y + 1 < g.height; ++y) {
    cast({0, y});
    cast({g.width - 1, y});
  }
  return shadowed;
}

}  // namespace clfnav::map
