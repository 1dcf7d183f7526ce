// The incremental local map (LocalMapParams::incremental): a build into the
// LocalMap of the previous cycle keeps the smoothed elevation and slope of
// the cells the crops share, and every layer is bit-identical to a fresh full
// build (differential test on seeded random walks).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include <clfnav/core/random.hpp>
#include <clfnav/map/local_map.hpp>

namespace clfnav::map {
namespace {

constexpr float kNan = std::numeric_limits<float>::quiet_NaN();

/// Rough terrain with what every stage reacts to: noise, steep bumps, unknown
/// cells and unknown patches (holes), explicit obstacles; 12 x 9 m at 0.05 m.
GridMap rough_world(std::uint64_t seed) {
  GridMap m({0.05, {-6.0, -4.5}, 240, 180});
  const LayerId e = m.add_layer(layers::kElevation);
  const LayerId o = m.add_layer(layers::kObstacle, 0.0f);
  const GridGeometry& g = m.geometry();
  Rng rng(seed);
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const Vec2 c = g.center({x, y});
      const double z = 0.2 * std::sin(0.7 * c.x) * std::cos(0.4 * c.y) + rng.normal(0.0, 0.01);
      m.at(e, {x, y}) = rng.bernoulli(0.02) ? kNan : static_cast<float>(z);
    }
  }
  for (int patch = 0; patch < 12; ++patch) {
    const CellIndex c{static_cast<int>(rng.uniform(0, g.width)),
                      static_cast<int>(rng.uniform(0, g.height))};
    const int r = 2 + static_cast<int>(rng.uniform(0, 8));
    const bool unknown = rng.bernoulli(0.5);
    for (int y = c.y - r; y <= c.y + r; ++y) {
      for (int x = c.x - r; x <= c.x + r; ++x) {
        if (!g.contains(CellIndex{x, y})) continue;
        if (unknown) {
          m.at(e, {x, y}) = kNan;
        } else if (rng.bernoulli(0.5)) {
          m.at(o, {x, y}) = 1.0f;
        } else {
          m.at(e, {x, y}) += 0.4f;  // a block: steps and steep sides
        }
      }
    }
  }
  return m;
}

bool same_bits(std::span<const float> a, std::span<const float> b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

/// Every layer, bit for bit; names the first that differs.
void expect_identical(const LocalMap& a, const LocalMap& b, const std::string& where) {
  ASSERT_EQ(a.geometry().origin, b.geometry().origin) << where;
  ASSERT_EQ(a.geometry().width, b.geometry().width) << where;
  EXPECT_TRUE(same_bits(a.raw_elevation(), b.raw_elevation())) << where << ": raw";
  EXPECT_TRUE(same_bits(a.elevation(), b.elevation())) << where << ": smoothed";
  EXPECT_TRUE(same_bits(a.slope(), b.slope())) << where << ": slope";
  ASSERT_EQ(a.classes().size(), b.classes().size()) << where;
  EXPECT_EQ(std::memcmp(a.classes().data(), b.classes().data(), a.classes().size_bytes()), 0)
      << where << ": classes";
  EXPECT_TRUE(same_bits(a.clearance(), b.clearance())) << where << ": clearance";
  EXPECT_TRUE(same_bits(a.cost(), b.cost())) << where << ": cost";
  EXPECT_EQ(a.robot_elevation(), b.robot_elevation()) << where;
}

LocalMapParams params(bool incremental, bool glass, double radius = 0.1,
                      double min_known_fraction = 0.2) {
  LocalMapParams p;
  p.side = 4.0;
  p.glass_wall_cleanup = glass;
  p.incremental = incremental;
  p.terrain.smoothing_radius = radius;
  p.terrain.min_known_fraction = min_known_fraction;
  return p;
}

TEST(IncrementalLocalMap, RandomWalksGiveTheLayersOfAFullBuild) {
  std::size_t kept = 0;
  std::size_t builds = 0;
  // Smoothing radii of 0, 1, 2 and 5 cells (the slope's half baseline is
  // max(1, k) cells), with several known fractions.
  const double radii[] = {0.0, 0.03, 0.1, 0.27};
  const double fractions[] = {0.2, 0.6, 0.2, 0.9};
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    GridMap world = rough_world(seed);
    const LayerId elevation = world.layer_id(layers::kElevation);
    const bool glass = seed % 2 == 0;
    const double radius = radii[seed - 1];
    const double fraction = fractions[seed - 1];
    const LocalMapBuilder incremental(params(true, glass, radius, fraction));
    const LocalMapBuilder full(params(false, glass, radius, fraction));
    Rng rng(100 + seed);
    LocalMap walked;   // built cycle after cycle, like PlanningCycle's
    LocalMap control;  // rebuilt from nothing
    Pose2 pose{rng.uniform(-5, 5), rng.uniform(-4, 4), rng.uniform(-3.14, 3.14)};
    for (int cycle = 0; cycle < 60; ++cycle) {
      // Mostly a cycle's walk (0-0.3 m); sometimes a jump (a new crop that
      // shares nothing) or standing still; the walk leaves the world at times.
      const double u = rng.uniform01();
      const double step = u < 0.1 ? 0.0 : (u < 0.15 ? rng.uniform(3.0, 8.0) : rng.uniform(0, 0.3));
      pose.theta += rng.uniform(-0.5, 0.5);
      pose.x = std::clamp(pose.x + step * std::cos(pose.theta), -8.0, 8.0);
      pose.y = std::clamp(pose.y + step * std::sin(pose.theta), -6.5, 6.5);
      std::vector<Disc> movers;
      if (rng.bernoulli(0.3)) {
        movers.push_back({pose.position() + Vec2{1.0, 0.5}, 0.3, {0.4, -0.2}});
      }
      incremental.build(world, pose, walked, std::nullopt, movers);
      LocalMap fresh;
      full.build(world, pose, fresh, std::nullopt, movers);
      full.build(world, pose, control, std::nullopt, movers);
      const std::string where = "seed " + std::to_string(seed) + " cycle " + std::to_string(cycle);
      expect_identical(walked, fresh, where);
      expect_identical(control, fresh, where);
      if (::testing::Test::HasFailure()) return;
      EXPECT_EQ(fresh.reused().smoothed, 0u);
      EXPECT_EQ(control.reused().smoothed, 0u) << "incremental = false keeps nothing";
      kept += walked.reused().smoothed;
      ++builds;
      // Sometimes the world changes near the crop's border between cycles
      // (a map update where the next crop shares cells with this one).
      if (rng.bernoulli(0.15)) {
        const int n = walked.geometry().width;
        const int edge = static_cast<int>(rng.uniform(0, 3));
        const int along = static_cast<int>(rng.uniform(0, n));
        const CellIndex local =
            rng.bernoulli(0.5) ? CellIndex{edge, along} : CellIndex{along, n - 1 - edge};
        const CellIndex cell = world.geometry().cell_of(walked.geometry().center(local));
        if (world.geometry().contains(cell)) world.at(elevation, cell) += 0.05f;
      }
    }
  }
  // Most cycles are short steps: most cells were kept, not recomputed.
  const double cells = 80.0 * 80.0;
  EXPECT_GT(static_cast<double>(kept) / (static_cast<double>(builds) * cells), 0.5);
}

TEST(IncrementalLocalMap, AStepKeepsTheSharedInnerCells) {
  const GridMap world = rough_world(7);
  const LocalMapBuilder builder(params(true, false));
  LocalMap local;
  builder.build(world, {0.0, 0.0, 0.0}, local);
  EXPECT_EQ(local.reused().smoothed, 0u) << "nothing to keep on the first build";
  builder.build(world, {0.0, 0.0, 0.0}, local);
  // Smoothing radius 0.1 m = 2 cells, slope half baseline 2 cells: the
  // cells at least 2 (4) cells from the border are kept.
  EXPECT_EQ(local.reused().smoothed, 76u * 76u);
  EXPECT_EQ(local.reused().slope, 72u * 72u);
  builder.build(world, {0.15, -0.05, 0.3}, local);  // 3 cells ahead, 1 to the right
  EXPECT_EQ(local.reused().smoothed, 73u * 75u);
  EXPECT_EQ(local.reused().slope, 69u * 71u);
  builder.build(world, {4.15, -0.05, 0.3}, local);  // 4 m: nothing shared
  EXPECT_EQ(local.reused().smoothed, 0u);
}

TEST(IncrementalLocalMap, ChangedCellsOrParametersMeanAFullBuild) {
  GridMap world = rough_world(3);
  const LocalMapBuilder builder(params(true, false));
  const LocalMapBuilder control(params(false, false));
  LocalMap local;
  builder.build(world, {0.5, 0.5, 0.0}, local);
  // The world changes where both crops see it (a map update between cycles).
  world.at(world.layer_id(layers::kElevation), world.geometry().cell_of({0.6, 0.6})) += 0.05f;
  builder.build(world, {0.55, 0.5, 0.0}, local);
  EXPECT_EQ(local.reused().smoothed, 0u);
  expect_identical(local, control.build(world, {0.55, 0.5, 0.0}), "changed world");
  // Another smoothing radius: the kept values would be wrong.
  LocalMapParams other = params(true, false);
  other.terrain.smoothing_radius = 0.2;
  const LocalMapBuilder wider(other);
  wider.build(world, {0.6, 0.5, 0.0}, local);
  EXPECT_EQ(local.reused().smoothed, 0u);
  LocalMapParams other_control = other;
  other_control.incremental = false;
  expect_identical(local, LocalMapBuilder(other_control).build(world, {0.6, 0.5, 0.0}),
                   "other radius");
  // Another source grid (the same cells, its origin 1 cm on): nothing kept.
  GridGeometry g = world.geometry();
  g.origin.x += 0.01;
  GridMap moved(g);
  for (const std::string_view name : {layers::kElevation, layers::kObstacle}) {
    const LayerId from = world.layer_id(name);
    const LayerId to = moved.add_layer(name);
    std::copy(world.layer(from).begin(), world.layer(from).end(), moved.layer(to).begin());
  }
  builder.build(world, {0.6, 0.5, 0.0}, local);
  builder.build(moved, {0.6, 0.5, 0.0}, local);
  EXPECT_EQ(local.reused().smoothed, 0u);
  expect_identical(local, control.build(moved, {0.6, 0.5, 0.0}), "moved grid");
  // A LocalMap whose buffers were moved away keeps nothing.
  builder.build(world, {0.6, 0.5, 0.0}, local);
  const LocalMap taken = std::move(local);
  builder.build(world, {0.65, 0.5, 0.0}, local);  // NOLINT(bugprone-use-after-move): reused
  EXPECT_EQ(local.reused().smoothed, 0u);
  expect_identical(local, control.build(world, {0.65, 0.5, 0.0}), "moved-from map");
  EXPECT_FALSE(taken.empty());
}

}  // namespace
}  // namespace clfnav::map
