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

/// True when the segment @p a -> @p b meets the open square of centre @p c
/// and half-side @p h (Liang-Barsky clipping; exact up to rounding).
bool segment_meets_square(Vec2 a, Vec2 b, Vec2 c, double h) {
  double t0 = 0.0;
  double t1 = 1.0;
  const double d[2] = {b.x - a.x, b.y - a.y};
  const double lo[2] = {c.x - h - a.x, c.y - h - a.y};
  const double hi[2] = {c.x + h - a.x, c.y + h - a.y};
  for (int k = 0; k < 2; ++k) {
    if (d[k] == 0.0) {
      if (!(lo[k] < 0.0 && 0.0 < hi[k])) return false;
      continue;
    }
    double ta = lo[k] / d[k];
    double tb = hi[k] / d[k];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (!(t0 < t1)) return false;
  }
  return true;
}

// An independent definition of "behind an obstacle" (issue 12, item 8): a
// cell is hidden when the straight segment from the robot cell's centre to
// its centre passes through an obstacle cell's square (exact clipping). The
// cleanup casts discrete rays to the border instead; each ray through a cell
// stays within 1.25 cells of that segment (half a cell of Bresenham error,
// 0.71 of a cell where it crosses the target's square). So a cell whose
// segment keeps 1.25 cells off every obstacle square is never shadowed, one
// whose segment crosses an obstacle square shrunk by 1.25 cells always is,
// and between the two (a shadow's edge) they may differ.
TEST(GlassWallCleanup, AgreesWithExactVisibilityAwayFromShadowEdges) {
  Rng rng(91);
  std::size_t sure = 0;
  std::size_t cells = 0;
  std::size_t agree = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const GridGeometry g{0.1, {0, 0}, 36, 30};
    std::vector<CellClass> classes(g.cell_count(), CellClass::kFree);
    // Thick obstacles: 2 x 2 to 6 x 6 blocks.
    for (int k = 0; k < 7; ++k) {
      const int n = 2 + static_cast<int>(rng.uniform_index(5));
      const int x0 = static_cast<int>(rng.uniform_index(g.width - n));
      const int y0 = static_cast<int>(rng.uniform_index(g.height - n));
      for (int y = y0; y < y0 + n; ++y)
        for (int x = x0; x < x0 + n; ++x) classes[g.linear({x, y})] = CellClass::kObstacle;
    }
    const CellIndex robot{18, 15};
    classes[g.linear(robot)] = CellClass::kFree;
    std::vector<CellClass> cleaned = classes;
    (void)glass_wall_cleanup(g, robot, cleaned);
    const Vec2 eye = g.center(robot);
    const double h = 0.5 * g.resolution;
    const double margin = 1.25 * g.resolution;
    for (std::size_t i = 0; i < g.cell_count(); ++i) {
      if (!is_walkable(classes[i])) continue;
      const Vec2 target = g.center(g.cell(i));
      bool hidden = false, surely_hidden = false, near = false;
      for (std::size_t j = 0; j < g.cell_count(); ++j) {
        if (classes[j] != CellClass::kObstacle) continue;
        const Vec2 c = g.center(g.cell(j));
        hidden = hidden || segment_meets_square(eye, target, c, h);
        near = near || segment_meets_square(eye, target, c, h + margin);
      }
      // The obstacle squares shrunk by the margin: blocks' interiors.
      for (std::size_t j = 0; j < g.cell_count() && !surely_hidden; ++j) {
        if (classes[j] != CellClass::kObstacle) continue;
        const CellIndex o = g.cell(j);
        // Inside a block when every cell within the margin is an obstacle too.
        bool interior = true;
        for (int dy = -2; dy <= 2 && interior; ++dy)
          for (int dx = -2; dx <= 2 && interior; ++dx) {
            const CellIndex n{o.x + dx, o.y + dy};
            interior = g.contains(n) && classes[g.linear(n)] == CellClass::kObstacle;
          }
        surely_hidden = interior && segment_meets_square(eye, target, g.center(o), h);
      }
      const bool shadowed = cleaned[i] == CellClass::kShadow;
      ++cells;
      agree += shadowed == hidden ? 1 : 0;
      const CellIndex c = g.cell(i);
      if (!near) {
        ++sure;
        ASSERT_FALSE(shadowed) << "trial " << trial << " cell (" << c.x << ", " << c.y
                               << ") is in plain view but shadowed";
      }
      if (surely_hidden) {
        ++sure;
        ASSERT_TRUE(shadowed) << "trial " << trial << " cell (" << c.x << ", " << c.y
                              << ") is behind a block but not shadowed";
      }
    }
  }
  EXPECT_GT(sure, cells / 5) << sure << " of " << cells << " cells are clear cases";
  EXPECT_GT(static_cast<double>(agree), 0.9 * static_cast<double>(cells))
      << agree << " of " << cells;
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
