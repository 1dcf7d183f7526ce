#include <cmath>
#include <cstdlib>
#include <vector>

#include <gtest/gtest.h>

#include <clfnav/core/random.hpp>
#include <clfnav/map/raycast.hpp>

namespace clfnav::map {
namespace {

std::vector<CellIndex> line(CellIndex a, CellIndex b) {
  std::vector<CellIndex> cells;
  bresenham_line(a, b, [&](CellIndex c) {
    cells.push_back(c);
    return true;
  });
  return cells;
}

TEST(Bresenham, PropertiesOnRandomSegments) {
  Rng rng(61);
  for (int trial = 0; trial < 5000; ++trial) {
    const CellIndex a{static_cast<int>(rng.uniform_index(61)) - 30,
                      static_cast<int>(rng.uniform_index(61)) - 30};
    const CellIndex b{static_cast<int>(rng.uniform_index(61)) - 30,
                      static_cast<int>(rng.uniform_index(61)) - 30};
    const auto cells = line(a, b);
    ASSERT_EQ(cells.front(), a);
    ASSERT_EQ(cells.back(), b);
    const int dx = std::abs(b.x - a.x);
    const int dy = std::abs(b.y - a.y);
    ASSERT_EQ(static_cast<int>(cells.size()), std::max(dx, dy) + 1);
    for (std::size_t i = 1; i < cells.size(); ++i) {
      ASSERT_LE(std::abs(cells[i].x - cells[i - 1].x), 1);
      ASSERT_LE(std::abs(cells[i].y - cells[i - 1].y), 1);
    }
    // Every cell is within half a cell of the ideal segment along the minor axis.
    for (const CellIndex& c : cells) {
      if (dx >= dy && dx > 0) {
        const double y = a.y + (b.y - a.y) * static_cast<double>(c.x - a.x) / (b.x - a.x);
        ASSERT_LE(std::abs(y - c.y), 0.5 + 1e-12);
      } else if (dy > 0) {
        const double x = a.x + (b.x - a.x) * static_cast<double>(c.y - a.y) / (b.y - a.y);
        ASSERT_LE(std::abs(x - c.x), 0.5 + 1e-12);
      }
    }
  }
}

TEST(Bresenham, StopsWhenAsked) {
  int visited = 0;
  bresenham_line({0, 0}, {10, 3}, [&](CellIndex) { return ++visited < 4; });
  EXPECT_EQ(visited, 4);
}

/// Naive per-cell reference: a walkable cell is shadowed when some ray from
/// the robot to a border cell passes through it after an obstacle.
std::vector<CellClass> naive_cleanup(const GridGeometry& g, CellIndex robot,
                                     std::vector<CellClass> classes) {
  std::vector<CellIndex> border;
  for (int x = 0; x < g.width; ++x) {
    border.push_back({x, 0});
    border.push_back({x, g.height - 1});
  }
  for (int y = 1; y + 1 < g.height; ++y) {
    border.push_back({0, y});
    border.push_back({g.width - 1, y});
  }
  const std::vector<CellClass> original = classes;
  for (std::size_t i = 0; i < g.cell_count(); ++i) {
    if (!is_walkable(original[i])) continue;
    const CellIndex cell = g.cell(i);
    bool shadowed = false;
    for (const CellIndex& b : border) {
      const auto ray = line(robot, b);
      bool seen_obstacle = false;
      for (std::size_t k = 1; k < ray.size() && !shadowed; ++k) {
        if (ray[k] == cell && seen_obstacle) shadowed = true;
        if (blocks_view(original[g.linear(ray[k])])) seen_obstacle = true;
      }
      if (shadowed) break;
    }
    if (shadowed) classes[i] = CellClass::kShadow;
  }
  return classes;
}

TEST(GlassWallCleanup, MatchesNaivePerCellReference) {
  Rng rng(62);
  for (int trial = 0; trial < 25; ++trial) {
    const GridGeometry g{0.1,
                         {0, 0},
                         8 + static_cast<int>(rng.uniform_index(25)),
                         8 + static_cast<int>(rng.uniform_index(25))};
    std::vector<CellClass> classes(g.cell_count(), CellClass::kFree);
    for (auto& c : classes) {
      const double u = rng.uniform01();
      c = u < 0.06   ? CellClass::kObstacle
          : u < 0.09 ? CellClass::kHole
          : u < 0.12 ? CellClass::kUnknown
                     : CellClass::kFree;
    }
    const CellIndex robot{static_cast<int>(rng.uniform_index(g.width)),
                          static_cast<int>(rng.uniform_index(g.height))};
    const auto expected = naive_cleanup(g, robot, classes);
    std::vector<CellClass> fast = classes;
    const std::size_t count = glass_wall_cleanup(g, robot, fast);
    std::size_t expected_count = 0;
    for (std::size_t i = 0; i < fast.size(); ++i) {
      ASSERT_EQ(fast[i], expected[i]) << "trial " << trial << " cell " << i;
      expected_count += expected[i] == CellClass::kShadow ? 1 : 0;
    }
    EXPECT_EQ(count, expected_count);
  }
}

TEST(GlassWallCleanup, RemovesWalkableAreaBehindAWall) {
  // A corridor along x between walls at y = 10 and y = 20; "free" offices beyond.
  const GridGeometry g{0.1, {0, 0}, 40, 31};
  std::vector<CellClass> classes(g.cell_count(), CellClass::kFree);
  for (int x = 0; x < 40; ++x) {
    for (int y : {9, 10, 20, 21}) classes[g.linear({x, y})] = CellClass::kObstacle;
  }
  glass_wall_cleanup(g, {20, 15}, classes);
  for (int x = 0; x < 40; ++x) {
    for (int y = 0; y < 31; ++y) {
      const CellClass c = classes[g.linear({x, y})];
      if (y > 10 && y < 20) {
        ASSERT_EQ(c, CellClass::kFree) << x << "," << y;
      } else if (y < 9 || y > 21) {
        ASSERT_EQ(c, CellClass::kShadow) << x << "," << y;
      }
    }
  }
}

TEST(GlassWallCleanup, RobotOutsideDoesNothing) {
  const GridGeometry g{0.1, {0, 0}, 5, 5};
  std::vector<CellClass> classes(g.cell_count(), CellClass::kObstacle);
  EXPECT_EQ(glass_wall_cleanup(g, {-1, 2}, classes), 0u);
}

}  // namespace
}  // namespace clfnav::map
