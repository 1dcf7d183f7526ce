// The cells a segment passes through (map::for_each_cell_on_segment, the
// planner's collision test) against a naive reference: dense points along
// the segment and the cells around every corner it crosses.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include <clfnav/core/random.hpp>
#include <clfnav/map/segment.hpp>

namespace clfnav::map {
namespace {

/// A 20 x 12 grid of 0.05 m cells whose value is its linear index + 1, so
/// that a visited value names its cell.
struct Numbered {
  GridGeometry g{0.05, {-0.5, -0.3}, 20, 12};
  std::vector<float> values;
  Numbered() {
    for (int i = 0; i < g.width * g.height; ++i) values.push_back(static_cast<float>(i + 1));
  }
  [[nodiscard]] std::vector<long> visit(Vec2 a, Vec2 b) const {
    std::vector<long> out;
    (void)for_each_cell_on_segment(g, values, a, b, [&out](double v) {
      out.push_back(static_cast<long>(v) - 1);  // -1: outside
      return true;
    });
    return out;
  }
  [[nodiscard]] long index(Vec2 p) const {
    const CellIndex c = g.cell_of(p);
    if (!g.contains(c)) return -1;
    return static_cast<long>(g.linear(c));
  }
};

TEST(SegmentCells, VisitsEveryCellADensePointOfTheSegmentLiesInInOrder) {
  const Numbered n;
  Rng rng(77);
  for (int trial = 0; trial < 2000; ++trial) {
    const Vec2 a{rng.uniform(-0.6, 0.6), rng.uniform(-0.4, 0.4)};
    // Short and long segments, some axis-aligned or diagonal.
    Vec2 b{a.x + rng.uniform(-0.3, 0.3), a.y + rng.uniform(-0.3, 0.3)};
    if (trial % 7 == 0) b.y = a.y;
    if (trial % 11 == 0) b.x = a.x;
    if (trial % 13 == 0) b = {a.x + 0.15, a.y + 0.15};
    const std::vector<long> cells = n.visit(a, b);
    ASSERT_FALSE(cells.empty());
    EXPECT_EQ(cells.front(), n.index(a)) << "trial " << trial;
    // Every dense point's cell is visited, and in the order of the points.
    std::size_t at = 0;
    const int k = 4000;
    for (int i = 0; i <= k; ++i) {
      const double f = static_cast<double>(i) / k;
      const long c = n.index(a + f * (b - a));
      while (at < cells.size() && cells[at] != c) ++at;
      ASSERT_LT(at, cells.size()) << "trial " << trial << ": cell of point " << i << " missed";
    }
    // No cell the segment does not come near (within a rounding of its line).
    for (long c : cells) {
      if (c < 0) continue;
      const Vec2 centre =
          n.g.center({static_cast<int>(c % n.g.width), static_cast<int>(c / n.g.width)});
      const Vec2 d = b - a;
      const double len = d.norm();
      double dist = (centre - a).norm();
      if (len > 0.0) {
        const double t =
            std::clamp(((centre - a).x * d.x + (centre - a).y * d.y) / (len * len), 0.0, 1.0);
        dist = (centre - (a + t * d)).norm();
      }
      EXPECT_LE(dist, 0.5 * std::sqrt(2.0) * n.g.resolution + 1e-6) << "trial " << trial;
    }
  }
}

TEST(SegmentCells, ACornerCrossingVisitsBothSideCellsAndAPointOneCell) {
  const Numbered n;
  // Through the corner at (0, 0) on the diagonal: the two side cells too.
  const std::vector<long> diag = n.visit({-0.025, -0.025}, {0.025, 0.025});
  ASSERT_EQ(diag.size(), 4u);
  EXPECT_EQ(diag.front(), n.index({-0.025, -0.025}));
  EXPECT_EQ(diag.back(), n.index({0.025, 0.025}));
  const std::set<long> sides{diag[1], diag[2]};
  EXPECT_EQ(sides, (std::set<long>{n.index({0.025, -0.025}), n.index({-0.025, 0.025})}));
  // A zero-length segment is its cell; outside the grid visits give 0.
  EXPECT_EQ(n.visit({0.01, 0.01}, {0.01, 0.01}), std::vector<long>{n.index({0.01, 0.01})});
  const std::vector<long> out = n.visit({-0.7, 0.0}, {-0.45, 0.0});
  EXPECT_EQ(out.front(), -1);
  EXPECT_EQ(out.back(), n.index({-0.45, 0.0}));
  // visit returning false stops the walk.
  int calls = 0;
  EXPECT_FALSE(for_each_cell_on_segment(n.g, n.values, {-0.4, 0.0}, {0.4, 0.0},
                                        [&](double) { return ++calls < 3; }));
  EXPECT_EQ(calls, 3);
}

}  // namespace
}  // namespace clfnav::map
