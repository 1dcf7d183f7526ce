#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include <clfnav/core/random.hpp>
#include <clfnav/map/local_map.hpp>

namespace clfnav::map {
namespace {

GridMap hilly_map() {
  GridMap m({0.05, {-10.0, -5.0}, 400, 200});
  const LayerId e = m.add_layer(layers::kElevation);
  const LayerId o = m.add_layer(layers::kObstacle, 0.0f);
  const GridGeometry& g = m.geometry();
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const Vec2 c = g.center({x, y});
      m.at(e, {x, y}) = static_cast<float>(0.3 * std::sin(0.5 * c.x) + 0.1 * c.y);
    }
  }
  // A wall of explicit obstacles at x in [2, 2.2).
  for (int y = 0; y < g.height; ++y) {
    for (int x = 240; x < 244; ++x) m.at(o, {x, y}) = 1.0f;
  }
  return m;
}

TEST(LocalMapParams, Validation) {
  LocalMapParams p;
  EXPECT_FALSE(p.validate());
  p.side = 125.0;
  EXPECT_NE(p.validate()->find("map.side = 125"), std::string::npos);
  EXPECT_THROW(LocalMapBuilder{p}, ParameterError);
  p = {};
  p.terrain.max_slope = -1.0;
  EXPECT_TRUE(p.validate());
}

TEST(LocalMap, CropIsAlignedWithTheGlobalGrid) {
  const GridMap global = hilly_map();
  const LocalMapBuilder builder(LocalMapParams{});
  const LocalMap local = builder.build(global, {1.234, 0.567, 0.3});
  const GridGeometry& g = local.geometry();
  EXPECT_EQ(g.width, 160);
  EXPECT_EQ(g.height, 160);
  EXPECT_EQ(g.resolution, 0.05);
  // The robot is in the central cell; the square spans about +-4 m.
  EXPECT_NEAR(g.origin.x + 0.5 * g.size_x(), 1.234, 0.05);
  EXPECT_NEAR(g.origin.y + 0.5 * g.size_y(), 0.567, 0.05);
  const LayerId e = global.layer_id(layers::kElevation);
  for (int y = 0; y < g.height; y += 7) {
    for (int x = 0; x < g.width; x += 7) {
      const Vec2 c = g.center({x, y});
      const auto gc = global.geometry().cell_at(c);
      ASSERT_TRUE(gc);
      const Vec2 gcenter = global.geometry().center(*gc);
      ASSERT_NEAR(gcenter.x, c.x, 1e-9);
      ASSERT_NEAR(gcenter.y, c.y, 1e-9);
      ASSERT_EQ(local.raw_elevation()[g.linear({x, y})], global.at(e, *gc));
    }
  }
  EXPECT_EQ(local.class_at({2.1, 0.5}), CellClass::kObstacle);
  EXPECT_EQ(local.class_at({0.0, 0.5}), CellClass::kFree);
}

TEST(LocalMap, CellsOutsideTheGlobalMapAreOutside) {
  const GridMap global = hilly_map();
  const LocalMap local = LocalMapBuilder(LocalMapParams{}).build(global, {-9.0, -4.0, 0.0});
  EXPECT_EQ(local.class_at({-11.0, -4.0}), CellClass::kOutside);
  EXPECT_EQ(local.class_at({-9.0, -6.0}), CellClass::kOutside);
  EXPECT_EQ(local.class_at({-8.0, -3.0}), CellClass::kFree);
  EXPECT_EQ(local.class_at({100.0, 100.0}), CellClass::kOutside);
  EXPECT_FALSE(local.is_free({-9.95, -3.0}, 0.2));  // too close to the outside
}

TEST(LocalMap, RobotElevationDefaultsToTheGroundUnderIt) {
  const GridMap global = hilly_map();
  const LocalMapBuilder builder(LocalMapParams{});
  const LocalMap local = builder.build(global, {0.0, 1.0, 0.0});
  EXPECT_NEAR(local.robot_elevation(), 0.1, 0.01);
  const LocalMap given = builder.build(global, {0.0, 1.0, 0.0}, 3.0);
  EXPECT_EQ(given.robot_elevation(), 3.0);
  EXPECT_THROW((void)builder.build(global, {std::numeric_limits<double>::quiet_NaN(), 0, 0}),
               std::invalid_argument);
  GridMap no_elevation({0.05, {0, 0}, 10, 10});
  EXPECT_THROW((void)builder.build(no_elevation, {0, 0, 0}), std::out_of_range);
}

/// The naive reference of is_free: the distance from @p p to every blocked
/// cell's square, all of them.
bool naive_disc_free(const LocalMap& local, Vec2 p, double radius) {
  const GridGeometry& g = local.geometry();
  if (!g.contains(p)) return false;
  for (std::size_t j = 0; j < g.cell_count(); ++j) {
    if (is_walkable(local.classes()[j])) continue;
    const Vec2 c = g.center(g.cell(j));
    const double dx = std::max(std::abs(p.x - c.x) - 0.5 * g.resolution, 0.0);
    const double dy = std::max(std::abs(p.y - c.y) - 0.5 * g.resolution, 0.0);
    if (std::hypot(dx, dy) <= radius) return false;
  }
  return true;
}

// Issue 12, item 5: the footprint test measures to cell squares, exactly:
// differential against the naive reference at random points, radii and two
// resolutions, with points drawn near obstacles (where the one-look-up
// bounds do not decide) as often as anywhere.
TEST(LocalMap, FootprintCheckIsExactToCellSquares) {
  for (const double resolution : {0.05, 0.2}) {
    GridMap global({resolution,
                    {-6.0, -6.0},
                    static_cast<int>(12.0 / resolution),
                    static_cast<int>(12.0 / resolution)});
    const LayerId e = global.add_layer(layers::kElevation);
    const LayerId o = global.add_layer(layers::kObstacle);
    Rng rng(71);
    const GridGeometry& gg = global.geometry();
    for (int y = 0; y < gg.height; ++y) {
      for (int x = 0; x < gg.width; ++x) {
        global.at(e, {x, y}) = 0.0f;
        if (rng.uniform(0.0, 1.0) < 0.02) global.at(o, {x, y}) = 1.0f;
      }
    }
    const LocalMap local = LocalMapBuilder(LocalMapParams{}).build(global, {0.0, 0.0, 0.0});
    const GridGeometry& g = local.geometry();
    std::size_t free = 0, blocked = 0, band = 0;
    for (int i = 0; i < 3000; ++i) {
      const double radius = rng.uniform(0.05, 0.6);
      Vec2 p{rng.uniform(g.origin.x, g.origin.x + g.size_x()),
             rng.uniform(g.origin.y, g.origin.y + g.size_y())};
      const bool expected = naive_disc_free(local, p, radius);
      ASSERT_EQ(local.is_free(p, radius), expected)
          << "resolution " << resolution << " point " << p.x << "," << p.y << " radius " << radius;
      (expected ? free : blocked) += 1;
      const double d = static_cast<double>(local.clearance_at(p));
      if (d > radius - resolution && d < radius + 1.5 * resolution) ++band;
    }
    EXPECT_GT(free, 300u);
    EXPECT_GT(blocked, 300u);
    EXPECT_GT(band, 300u);  // the exact scan's band is exercised
  }
}

// What the old centre test missed: a disc clear of every blocked centre that
// overlaps a blocked square.
TEST(LocalMap, ADiscOverlappingACornerOfABlockedSquareIsNotFree) {
  GridMap global({0.2, {-4.0, -4.0}, 40, 40});
  const LayerId e = global.add_layer(layers::kElevation);
  const LayerId o = global.add_layer(layers::kObstacle);
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 40; ++x) global.at(e, {x, y}) = 0.0f;
  global.at(o, {25, 25}) = 1.0f;  // the square [1.0, 1.2]^2
  const LocalMap local = LocalMapBuilder(LocalMapParams{}).build(global, {0.0, 0.0, 0.0});
  // In the cell centred on (0.7, 0.9), 0.447 m from the blocked centre (1.1,
  // 1.1), more than 0.25 m + half a cell diagonal: the centre test called a
  // 0.25 m disc free. The square is 0.21 m away.
  const Vec2 p{0.79, 0.99};
  ASSERT_NEAR(static_cast<double>(local.clearance_at(p)), std::hypot(0.4, 0.2), 1e-6);
  EXPECT_GT(static_cast<double>(local.clearance_at(p)), 0.25 + 0.5 * std::sqrt(2.0) * 0.2);
  EXPECT_FALSE(local.is_free(p, 0.25));
  EXPECT_TRUE(local.is_free(p, 0.2));
}

TEST(LocalMap, GlassCleanupIsApplied) {
  const GridMap global = hilly_map();
  LocalMapParams p;
  p.glass_wall_cleanup = true;
  const LocalMap local = LocalMapBuilder(p).build(global, {0.0, 0.0, 0.0});
  EXPECT_EQ(local.class_at({3.0, 0.0}), CellClass::kShadow);  // behind the wall
  EXPECT_EQ(local.class_at({1.0, 0.0}), CellClass::kFree);
}

TEST(LocalMap, ExportsItsLayers) {
  const GridMap global = hilly_map();
  const LocalMap local = LocalMapBuilder(LocalMapParams{}).build(global, {0.0, 0.0, 0.0});
  const GridMap m = local.to_grid_map();
  // The names of compute_derived_layers(): one vocabulary for both.
  GridMap derived = global;
  compute_derived_layers(derived, LocalMapParams{}.terrain);
  for (const std::string_view name :
       {layers::kElevation, layers::kElevationSmoothed, layers::kSlope, layers::kClass,
        layers::kClearance, layers::kCost}) {
    EXPECT_TRUE(m.has_layer(name)) << name;
    EXPECT_TRUE(derived.has_layer(name)) << name;
  }
  // The raw elevation is the input's at the robot's cell; the smoothed one its own.
  const Vec2 at{0.5, 0.5};
  EXPECT_EQ(m.at(m.layer_id(layers::kElevation), m.geometry().cell_of(at)),
            global.at(global.layer_id(layers::kElevation), global.geometry().cell_of(at)));
  EXPECT_EQ(m.at(m.layer_id(layers::kElevationSmoothed), m.geometry().cell_of(at)),
            local.elevation()[local.geometry().linear(local.geometry().cell_of(at))]);
  const auto n = local.counts();
  EXPECT_EQ(n.free + n.unknown + n.blocked, local.geometry().cell_count());
  EXPECT_GT(n.blocked, 0u);
}

/// A 0.03 m world (as a fine SLAM map) with random obstacles, unknown specks
/// and, unless @p flat, random bumps; its width and height are no multiples
/// of 2 or 3.
GridMap speckled_map(std::uint64_t seed, bool flat = false) {
  GridMap m({0.03, {-2.0, -1.5}, 161, 127});
  const LayerId e = m.add_layer(layers::kElevation, 0.0f);
  const LayerId o = m.add_layer(layers::kObstacle, 0.0f);
  Rng rng(seed);
  for (std::size_t i = 0; i < m.geometry().cell_count(); ++i) {
    const double u = rng.uniform01();
    if (u < 0.02) m.layer(o)[i] = 1.0f;
    if (u > 0.99) m.layer(e)[i] = std::numeric_limits<float>::quiet_NaN();
    if (!flat && u >= 0.02 && u < 0.05) m.layer(e)[i] = static_cast<float>(rng.uniform(0.0, 0.3));
  }
  return m;
}

TEST(Coarsen, FactorIsTheLargestThatStaysWithinTheCellSize) {
  EXPECT_EQ(coarsening_factor(0.03, 0.2 / 3.0), 2);
  EXPECT_EQ(coarsening_factor(0.03, 0.09), 3);
  EXPECT_EQ(coarsening_factor(0.05, 0.2 / 3.0), 1);
  EXPECT_EQ(coarsening_factor(0.2, 0.2 / 3.0), 1);
  EXPECT_EQ(coarsening_factor(0.05, 0.1), 2);
  EXPECT_EQ(coarsening_factor(0.05, 0.0), 1);
  EXPECT_EQ(coarsening_factor(0.05, std::numeric_limits<double>::quiet_NaN()), 1);
  const GridMap fine = speckled_map(1);
  EXPECT_THROW((void)coarsen(fine, 0), std::invalid_argument);
  GridMap no_elevation({0.03, {0.0, 0.0}, 4, 4});
  EXPECT_THROW((void)coarsen(no_elevation, 2), std::out_of_range);
}

TEST(Coarsen, EveryCoarseCellIsAsBlockedUnknownAndHighAsTheCellsItMerges) {
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const GridMap fine = speckled_map(seed);
    for (int factor : {1, 2, 3}) {
      const GridMap coarse = coarsen(fine, factor);
      const GridGeometry& fg = fine.geometry();
      const GridGeometry& cg = coarse.geometry();
      ASSERT_DOUBLE_EQ(cg.resolution, fg.resolution * factor);
      ASSERT_EQ(cg.width, (fg.width + factor - 1) / factor);
      ASSERT_EQ(cg.origin, fg.origin);
      const auto fe = fine.layer(fine.layer_id(layers::kElevation));
      const auto fo = fine.layer(fine.layer_id(layers::kObstacle));
      const auto ce = coarse.layer(coarse.layer_id(layers::kElevation));
      const auto co = coarse.layer(coarse.layer_id(layers::kObstacle));
      // Naive reference: each fine cell against the coarse cell holding its centre.
      std::vector<int> merged(cg.cell_count(), 0);
      std::vector<float> highest(cg.cell_count(), -std::numeric_limits<float>::infinity());
      for (std::size_t i = 0; i < fg.cell_count(); ++i) {
        const auto c = cg.cell_at(fg.center(fg.cell(i)));
        ASSERT_TRUE(c);
        const std::size_t j = cg.linear(*c);
        ++merged[j];
        if (fo[i] > 0.5f) {
          ASSERT_EQ(co[j], 1.0f);
        }
        if (std::isnan(fe[i])) {
          ASSERT_TRUE(std::isnan(ce[j]));
        } else {
          highest[j] = std::max(highest[j], fe[i]);
        }
      }
      for (std::size_t j = 0; j < cg.cell_count(); ++j) {
        // The coarse value is the highest merged value, not a new one,
        if (!std::isnan(ce[j])) {
          ASSERT_EQ(ce[j], highest[j]) << "coarse cell " << j;
        }
        // and a cell reaching beyond the fine map is blocked.
        if (merged[j] < factor * factor) {
          ASSERT_EQ(co[j], 1.0f);
        }
      }
    }
  }
}

TEST(Coarsen, AFreeDiscOnTheCoarseLocalMapTouchesNoBlockedFineCell) {
  const GridMap fine = speckled_map(7, true);
  const LocalMapParams params;
  const Pose2 centre{0.4, 0.4, 0.0};
  const LocalMap local_fine = LocalMapBuilder(params).build(fine, centre);
  const LocalMap local_coarse = LocalMapBuilder(params).build(coarsen(fine, 2), centre);
  ASSERT_DOUBLE_EQ(local_coarse.geometry().resolution, 0.06);
  const GridGeometry& g = local_fine.geometry();
  Rng rng(11);
  const double radius = 0.12;
  int free_discs = 0;
  for (int n = 0; n < 3000; ++n) {
    const Vec2 p{rng.uniform(-2.2, 3.0), rng.uniform(-1.7, 2.5)};
    // Free of every coarse blocked square: from p's cell centre, p is within
    // half a diagonal, and a square's nearest point within half a diagonal of its centre.
    const double diagonal = std::sqrt(2.0) * local_coarse.geometry().resolution;
    if (!(local_coarse.clearance_at(p) > radius + diagonal)) continue;
    ++free_discs;
    // No blocked fine square within the disc (nearest point of each square).
    for (std::size_t j = 0; j < g.cell_count(); ++j) {
      if (is_walkable(local_fine.classes()[j])) continue;
      if ((g.center(g.cell(j)) - p).norm() > 2.0 * radius) continue;
      const Vec2 c = g.center(g.cell(j));
      const double h = 0.5 * g.resolution;
      const double dx = std::max(0.0, std::abs(p.x - c.x) - h);
      const double dy = std::max(0.0, std::abs(p.y - c.y) - h);
      ASSERT_GT(std::hypot(dx, dy), radius) << "point " << p.x << "," << p.y;
    }
  }
  EXPECT_GT(free_discs, 100);
}

TEST(DerivedLayers, WholeMap) {
  GridMap global = hilly_map();
  compute_derived_layers(global, TerrainParams{});
  const LayerId cls = global.layer_id("class");
  EXPECT_EQ(global.at(cls, {241, 10}), static_cast<float>(CellClass::kObstacle));
  EXPECT_EQ(global.at(global.layer_id("clearance"), {241, 10}), 0.0f);
}

// Movers seen at map time: the cells their swept discs cover are obstacles
// of the local map, and nothing else changes; a disc smaller than a cell
// still blocks the cell under its centre.
TEST(LocalMap, MoversAreObstaclesAlongTheirSweep) {
  GridMap m({0.05, {0.0, 0.0}, 200, 200});
  m.add_layer(layers::kElevation, 0.0f);
  const LocalMapBuilder builder(LocalMapParams{});
  const Pose2 robot{5.0, 5.0, 0.0};
  const LocalMap plain = builder.build(m, robot);
  LocalMap seen;
  const std::vector<Disc> movers{{{7.0, 5.0}, 0.3, {0.0, 1.0}}, {{3.0, 3.0}, 0.01, {}}};
  builder.build(m, robot, seen, std::nullopt, movers);
  EXPECT_EQ(plain.class_at({7.0, 5.0}), CellClass::kFree);
  EXPECT_EQ(seen.class_at({7.0, 5.0}), CellClass::kObstacle);
  EXPECT_EQ(seen.class_at({7.0, 6.0}), CellClass::kObstacle);   // the sweep's end
  EXPECT_EQ(seen.class_at({7.25, 5.5}), CellClass::kObstacle);  // within 0.3 m of it
  EXPECT_EQ(seen.class_at({7.0, 6.4}), CellClass::kFree);       // beyond
  EXPECT_EQ(seen.class_at({7.4, 5.5}), CellClass::kFree);
  EXPECT_EQ(seen.class_at({3.0, 3.0}), CellClass::kObstacle);  // the tiny one
  EXPECT_TRUE(seen.is_free(robot.position(), 0.2));
  EXPECT_FALSE(seen.is_free({7.0, 5.5}, 0.2));
  // A mover that is not finite is ignored.
  builder.build(m, robot, seen, std::nullopt, std::vector<Disc>{{{NAN, 5.0}, 0.3, {}}});
  EXPECT_EQ(seen.class_at({7.0, 5.0}), CellClass::kFree);
}

}  // namespace
}  // namespace clfnav::map
