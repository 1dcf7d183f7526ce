#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include <clfnav/core/random.hpp>
#include <clfnav/global/memory.hpp>
#include <clfnav/map/local_map.hpp>

namespace clfnav::global {
namespace {

/// 101 x 81 cells of 5 cm (not multiples of the factors used): gentle hills, an obstacle
/// block and a wall.
map::GridMap test_world() {
  map::GridMap m({0.05, {-2.0, 1.0}, 101, 81});
  const map::LayerId e = m.add_layer(map::layers::kElevation);
  const map::LayerId o = m.add_layer(map::layers::kObstacle, 0.0f);
  const map::GridGeometry& g = m.geometry();
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const Vec2 c = g.center({x, y});
      m.at(e, {x, y}) = static_cast<float>(0.1 * std::sin(1.5 * c.x) + 0.05 * c.y);
    }
  }
  for (int y = 30; y < 36; ++y) {
    for (int x = 40; x < 47; ++x) m.at(o, {x, y}) = 1.0f;
  }
  return m;
}

struct Snapshot {
  std::vector<Knowledge> knowledge;
  std::vector<float> elevation, slope;
  explicit Snapshot(const MapMemory& m)
      : knowledge(m.knowledge().begin(), m.knowledge().end()),
        elevation(m.elevation().begin(), m.elevation().end()),
        slope(m.slope().begin(), m.slope().end()) {}
};

bool differs(float a, float b, double tol) {
  if (std::isnan(a) || std::isnan(b)) return std::isnan(a) != std::isnan(b);
  return std::abs(double{a} - double{b}) > tol;
}

/// The cells whose content differs between two snapshots, as update() reports them.
std::vector<std::uint32_t> diff(const Snapshot& a, const Snapshot& b) {
  std::vector<std::uint32_t> out;
  for (std::size_t i = 0; i < a.knowledge.size(); ++i) {
    if (a.knowledge[i] != b.knowledge[i] || differs(a.elevation[i], b.elevation[i], 0.01) ||
        differs(a.slope[i], b.slope[i], 0.01)) {
      out.push_back(static_cast<std::uint32_t>(i));
    }
  }
  return out;
}

TEST(MapMemory, GeometryAndValidation) {
  const map::GridGeometry world{0.05, {-2.0, 1.0}, 101, 81};
  const MapMemory m(world, 4);
  EXPECT_EQ(m.geometry().width, 26);
  EXPECT_EQ(m.geometry().height, 21);
  EXPECT_DOUBLE_EQ(m.geometry().resolution, 0.2);
  EXPECT_EQ(m.geometry().origin, world.origin);
  EXPECT_EQ(m.factor(), 4);
  EXPECT_EQ(m.knowledge().size(), 26u * 21u);
  EXPECT_EQ(m.seen_count(), 0u);
  for (const Knowledge k : m.knowledge()) EXPECT_EQ(k, Knowledge::kUnseen);
  for (const float e : m.elevation()) EXPECT_TRUE(std::isnan(e));
  try {
    (void)MapMemory(world, 0);
    ADD_FAILURE() << "a factor of 0 was taken";
  } catch (const ParameterError& e) {
    EXPECT_STREQ(e.what(), "map_memory.factor = 0 is invalid: must be finite and >= 1");
  }
  EXPECT_THROW(MapMemory(map::GridGeometry{0.05, {0.0, 0.0}, 0, 10}, 1), ParameterError);
}

TEST(MapMemory, FactorFor) {
  const map::GridGeometry world{0.05, {0.0, 0.0}, 10, 10};
  EXPECT_EQ(MapMemory::factor_for(world, 0.2), 4);
  EXPECT_EQ(MapMemory::factor_for(world, 0.05), 1);
  EXPECT_EQ(MapMemory::factor_for(world, 0.01), 1);
  EXPECT_EQ(MapMemory::factor_for(world, 0.07), 1);
  EXPECT_EQ(MapMemory::factor_for(world, 0.08), 2);
  EXPECT_EQ(MapMemory::factor_for(world, 0.124), 2);
  EXPECT_EQ(MapMemory::factor_for(world, 0.126), 3);
  EXPECT_EQ(MapMemory::factor_for(world, 0.1), 2);
  EXPECT_EQ(MapMemory::factor_for(world, std::numeric_limits<double>::quiet_NaN()), 1);
  EXPECT_EQ(MapMemory::factor_for(world, -1.0), 1);
}

TEST(MapMemory, UpdateWritesWholeCellsInsideTheBorder) {
  const map::GridMap world = test_world();
  const map::GridGeometry& wg = world.geometry();
  for (const int factor : {1, 2, 3}) {
    for (const double border : {0.0, 0.1, 0.17}) {
      MapMemory memory(wg, factor);
      map::LocalMapParams lp;
      lp.side = 2.0;
      const map::LocalMap local = map::LocalMapBuilder(lp).build(world, {0.3, 2.9, 0.0});
      const std::vector<std::uint32_t> changed = memory.update(local, border);
      ASSERT_TRUE(std::is_sorted(changed.begin(), changed.end()));
      ASSERT_EQ(std::adjacent_find(changed.begin(), changed.end()), changed.end());
      // Expected: memory cells whose world cells all lie at least border inside the crop.
      const map::GridGeometry& lg = local.geometry();
      const map::GridGeometry& mg = memory.geometry();
      std::vector<std::uint32_t> expected;
      for (int my = 0; my < mg.height; ++my) {
        for (int mx = 0; mx < mg.width; ++mx) {
          bool inside = true;
          bool blocked = false;
          for (int y = my * factor; y < std::min((my + 1) * factor, wg.height); ++y) {
            for (int x = mx * factor; x < std::min((mx + 1) * factor, wg.width); ++x) {
              const Vec2 lo{wg.origin.x + x * wg.resolution, wg.origin.y + y * wg.resolution};
              const Vec2 hi{lo.x + wg.resolution, lo.y + wg.resolution};
              const double eps = 1e-9;
              if (lo.x < lg.origin.x + border - eps || lo.y < lg.origin.y + border - eps ||
                  hi.x > lg.origin.x + lg.size_x() - border + eps ||
                  hi.y > lg.origin.y + lg.size_y() - border + eps) {
                inside = false;
              } else if (!map::is_walkable(local.class_at(wg.center({x, y})))) {
                blocked = true;
              }
            }
          }
          const std::size_t m = mg.linear({mx, my});
          if (inside) {
            expected.push_back(static_cast<std::uint32_t>(m));
            EXPECT_EQ(memory.knowledge()[m], blocked ? Knowledge::kBlocked : Knowledge::kFree);
          } else {
            EXPECT_EQ(memory.knowledge()[m], Knowledge::kUnseen);
          }
        }
      }
      EXPECT_EQ(changed, expected) << "factor " << factor << " border " << border;
      EXPECT_EQ(memory.seen_count(), expected.size());
      // The obstacle block is remembered.
      EXPECT_EQ(memory.knowledge()[mg.linear(mg.cell_of(wg.center({43, 32})))],
                Knowledge::kBlocked);
      // A second identical view changes nothing.
      EXPECT_TRUE(memory.update(local, border).empty());
    }
  }
}

TEST(MapMemory, ElevationIsTheMeanAndSlopeTheMaximum) {
  const map::GridMap world = test_world();
  MapMemory memory(world.geometry(), 3);
  map::LocalMapParams lp;
  lp.side = 2.0;
  const map::LocalMap local = map::LocalMapBuilder(lp).build(world, {0.3, 2.9, 0.0});
  (void)memory.update(local, 0.0);
  const map::GridGeometry& mg = memory.geometry();
  const map::GridGeometry& wg = world.geometry();
  int checked = 0;
  for (std::size_t m = 0; m < mg.cell_count(); ++m) {
    if (memory.knowledge()[m] == Knowledge::kUnseen) continue;
    const map::CellIndex c = mg.cell(m);
    double sum = 0.0;
    int n = 0;
    float smax = -1.0f;
    for (int y = c.y * 3; y < c.y * 3 + 3; ++y) {
      for (int x = c.x * 3; x < c.x * 3 + 3; ++x) {
        const auto lc = local.geometry().cell_at(wg.center({x, y}));
        ASSERT_TRUE(lc);
        const std::size_t i = local.geometry().linear(*lc);
        if (std::isfinite(local.elevation()[i])) {
          sum += local.elevation()[i];
          ++n;
        }
        if (std::isfinite(local.slope()[i])) smax = std::max(smax, local.slope()[i]);
      }
    }
    ASSERT_GT(n, 0);
    EXPECT_NEAR(memory.elevation()[m], sum / n, 1e-6);
    EXPECT_FLOAT_EQ(memory.slope()[m], smax);
    ++checked;
  }
  EXPECT_GT(checked, 20);
}

TEST(MapMemory, ChangedListIsExact) {
  map::GridMap world = test_world();
  const map::LayerId o = world.layer_id(map::layers::kObstacle);
  const map::LayerId e = world.layer_id(map::layers::kElevation);
  MapMemory memory(world.geometry(), 2);
  map::LocalMapParams lp;
  lp.side = 2.0;
  const map::LocalMapBuilder builder(lp);
  Rng rng(7);
  for (int step = 0; step < 30; ++step) {
    const Pose2 pose{rng.uniform(-2.0, 3.0), rng.uniform(1.0, 5.0), 0.0};
    const map::CellIndex c = world.geometry().cell_of(pose.position());
    for (int k = 0; k < 5; ++k) {
      const map::CellIndex q{c.x + static_cast<int>(rng.uniform_index(21)) - 10,
                             c.y + static_cast<int>(rng.uniform_index(21)) - 10};
      if (!world.geometry().contains(q)) continue;
      world.at(o, q) = rng.bernoulli(0.5) ? 1.0f : 0.0f;
      if (rng.bernoulli(0.3)) world.at(e, q) += static_cast<float>(rng.uniform(-0.05, 0.05));
    }
    const Snapshot before(memory);
    const std::vector<std::uint32_t> changed = memory.update(builder.build(world, pose), 0.1);
    const Snapshot after(memory);
    EXPECT_EQ(changed, diff(before, after)) << "step " << step;
  }
}

TEST(MapMemory, ShadowCellsAreNotObserved) {
  // A wall between the robot and the cells behind it, glass-wall cleanup on.
  map::GridMap world({0.05, {0.0, 0.0}, 80, 80});
  const map::LayerId e = world.add_layer(map::layers::kElevation, 0.0f);
  const map::LayerId o = world.add_layer(map::layers::kObstacle, 0.0f);
  (void)e;
  for (int y = 20; y < 60; ++y) world.at(o, {50, y}) = 1.0f;
  map::LocalMapParams lp;
  lp.side = 3.5;
  lp.glass_wall_cleanup = true;
  const map::LocalMap local = map::LocalMapBuilder(lp).build(world, {2.0, 2.0, 0.0});
  MapMemory memory(world.geometry(), 1);
  (void)memory.update(local, 0.0);
  const map::GridGeometry& g = world.geometry();
  // Behind the wall (seen from x = 2 m): shadowed, so still unseen.
  const map::CellIndex behind{60, 40};
  ASSERT_EQ(local.class_at(g.center(behind)), map::CellClass::kShadow);
  EXPECT_EQ(memory.knowledge()[g.linear(behind)], Knowledge::kUnseen);
  EXPECT_EQ(memory.knowledge()[g.linear({50, 40})], Knowledge::kBlocked);
  EXPECT_EQ(memory.knowledge()[g.linear({45, 40})], Knowledge::kFree);
  // A cell seen before keeps what it was when it is later in the shadow.
  MapMemory memory2(world.geometry(), 1);
  world.at(o, behind) = 1.0f;
  lp.glass_wall_cleanup = false;
  (void)memory2.update(map::LocalMapBuilder(lp).build(world, {2.0, 2.0, 0.0}), 0.0);
  EXPECT_EQ(memory2.knowledge()[g.linear(behind)], Knowledge::kBlocked);
  world.at(o, behind) = 0.0f;
  lp.glass_wall_cleanup = true;
  const map::LocalMap again = map::LocalMapBuilder(lp).build(world, {2.0, 2.0, 0.0});
  ASSERT_EQ(again.class_at(g.center(behind)), map::CellClass::kShadow);
  const std::vector<std::uint32_t> changed = memory2.update(again, 0.0);
  EXPECT_EQ(memory2.knowledge()[g.linear(behind)], Knowledge::kBlocked);
  EXPECT_FALSE(std::binary_search(changed.begin(), changed.end(),
                                  static_cast<std::uint32_t>(g.linear(behind))));
}

TEST(MapMemory, OutsideCellsAndPartialCellsAtTheWorldEdge) {
  const map::GridMap world = test_world();  // 101 x 81: factor 4 leaves partial cells
  MapMemory memory(world.geometry(), 4);
  map::LocalMapParams lp;
  lp.side = 2.0;
  const map::GridGeometry& wg = world.geometry();
  const Vec2 corner{wg.origin.x + wg.size_x() - 0.1, wg.origin.y + wg.size_y() - 0.1};
  const map::LocalMap local = map::LocalMapBuilder(lp).build(world, {corner.x, corner.y, 0.0});
  const std::vector<std::uint32_t> changed = memory.update(local, 0.0);
  const map::GridGeometry& mg = memory.geometry();
  ASSERT_FALSE(changed.empty());
  // The last memory column and row (one world column / row) are written.
  EXPECT_NE(memory.knowledge()[mg.linear({mg.width - 1, mg.height - 1})], Knowledge::kUnseen);
  EXPECT_TRUE(std::isfinite(memory.elevation()[mg.linear({mg.width - 1, mg.height - 1})]));
}

TEST(MapMemory, MarksPersistUntilCleared) {
  const map::GridMap world = test_world();
  MapMemory memory(world.geometry(), 2);
  const map::GridGeometry& mg = memory.geometry();
  map::LocalMapParams lp;
  lp.side = 2.0;
  const map::LocalMap local = map::LocalMapBuilder(lp).build(world, {-1.0, 2.0, 0.0});
  (void)memory.update(local, 0.0);
  const Vec2 seen_centre{-1.0, 2.0};
  const Vec2 unseen_centre{2.5, 4.5};
  const std::vector<std::uint32_t> m1 = memory.mark_blocked(seen_centre, 0.25);
  const std::vector<std::uint32_t> m2 = memory.mark_blocked(unseen_centre, 0.15);
  ASSERT_TRUE(std::is_sorted(m1.begin(), m1.end()));
  ASSERT_TRUE(std::is_sorted(m2.begin(), m2.end()));
  ASSERT_FALSE(m1.empty());
  ASSERT_FALSE(m2.empty());
  std::size_t marked = 0;
  for (std::size_t i = 0; i < mg.cell_count(); ++i) {
    const Vec2 c = mg.center(mg.cell(i));
    const bool in1 = std::hypot(c.x - seen_centre.x, c.y - seen_centre.y) <= 0.25;
    const bool in2 = std::hypot(c.x - unseen_centre.x, c.y - unseen_centre.y) <= 0.15;
    EXPECT_EQ(memory.marked()[i] != 0, in1 || in2) << i;
    if (in1 || in2) {
      EXPECT_EQ(memory.knowledge()[i], Knowledge::kBlocked);
      ++marked;
    }
  }
  EXPECT_EQ(marked, m1.size() + m2.size());  // all were free or unseen
  // Marking again changes nothing; an observation keeps the marks blocked.
  EXPECT_TRUE(memory.mark_blocked(seen_centre, 0.25).empty());
  EXPECT_TRUE(memory.update(local, 0.0).empty());
  for (const std::uint32_t i : m1) EXPECT_EQ(memory.knowledge()[i], Knowledge::kBlocked);
  // Clearing restores the observation (free) and unseen.
  const std::vector<std::uint32_t> cleared = memory.clear_marks();
  std::vector<std::uint32_t> both = m1;
  both.insert(both.end(), m2.begin(), m2.end());
  std::sort(both.begin(), both.end());
  EXPECT_EQ(cleared, both);
  for (const std::uint32_t i : m1) EXPECT_EQ(memory.knowledge()[i], Knowledge::kFree);
  for (const std::uint32_t i : m2) EXPECT_EQ(memory.knowledge()[i], Knowledge::kUnseen);
  for (const std::uint8_t m : memory.marked()) EXPECT_EQ(m, 0);
  EXPECT_TRUE(memory.clear_marks().empty());
}

TEST(MapMemory, SeedFromPrior) {
  map::GridMap world = test_world();
  map::compute_derived_layers(world, map::TerrainParams{});
  MapMemory memory(world.geometry(), 3);
  memory.seed_from_prior(world);
  const map::GridGeometry& mg = memory.geometry();
  const map::GridGeometry& wg = world.geometry();
  EXPECT_EQ(memory.seen_count(), mg.cell_count());
  const auto cls = world.layer(world.layer_id("class"));
  const auto elev = world.layer(world.layer_id("elevation_smoothed"));
  const auto slope = world.layer(world.layer_id("slope"));
  std::size_t blocked = 0;
  for (int my = 0; my < mg.height; ++my) {
    for (int mx = 0; mx < mg.width; ++mx) {
      bool any_blocked = false;
      double sum = 0.0;
      int n = 0;
      float smax = std::numeric_limits<float>::quiet_NaN();
      for (int y = my * 3; y < std::min(my * 3 + 3, wg.height); ++y) {
        for (int x = mx * 3; x < std::min(mx * 3 + 3, wg.width); ++x) {
          const std::size_t i = wg.linear({x, y});
          if (!map::is_walkable(static_cast<map::CellClass>(static_cast<int>(cls[i])))) {
            any_blocked = true;
          }
          if (std::isfinite(elev[i])) {
            sum += elev[i];
            ++n;
          }
          if (std::isfinite(slope[i]) && !(slope[i] <= smax)) smax = slope[i];
        }
      }
      const std::size_t m = mg.linear({mx, my});
      EXPECT_EQ(memory.knowledge()[m], any_blocked ? Knowledge::kBlocked : Knowledge::kFree);
      blocked += any_blocked ? 1 : 0;
      if (n > 0) {
        EXPECT_NEAR(memory.elevation()[m], sum / n, 1e-6);
      }
      if (std::isnan(smax)) {
        EXPECT_TRUE(std::isnan(memory.slope()[m]));
      } else {
        EXPECT_FLOAT_EQ(memory.slope()[m], smax);
      }
    }
  }
  EXPECT_GT(blocked, 0u);
  // Mismatches are rejected.
  map::GridMap other({0.05, {-2.0, 1.0}, 100, 81});
  EXPECT_THROW(memory.seed_from_prior(other), std::invalid_argument);
  map::GridMap no_layers({0.05, {-2.0, 1.0}, 101, 81});
  no_layers.add_layer(map::layers::kElevation, 0.0f);
  EXPECT_THROW(memory.seed_from_prior(no_layers), std::invalid_argument);
}

TEST(MapMemory, MisalignedLocalMapThrows) {
  const map::GridMap world = test_world();
  MapMemory memory(world.geometry(), 2);
  map::LocalMapParams lp;
  lp.side = 1.0;
  // The same terrain on a grid shifted by half a cell.
  map::GridMap shifted({0.05, {-2.0 + 0.025, 1.0}, 101, 81});
  shifted.add_layer(map::layers::kElevation, 0.0f);
  const map::LocalMapBuilder builder(lp);
  EXPECT_THROW((void)memory.update(builder.build(shifted, {0.0, 2.0, 0.0}), 0.0),
               std::invalid_argument);
  map::GridMap coarse({0.1, {-2.0, 1.0}, 50, 40});
  coarse.add_layer(map::layers::kElevation, 0.0f);
  EXPECT_THROW((void)memory.update(builder.build(coarse, {0.0, 2.0, 0.0}), 0.0),
               std::invalid_argument);
  // Shifted by a whole number of cells (plus rounding noise): accepted.
  map::GridMap whole({0.05, {-2.0 + 10 * 0.05 + 1e-12, 1.0 - 3 * 0.05}, 60, 60});
  whole.add_layer(map::layers::kElevation, 0.0f);
  EXPECT_NO_THROW((void)memory.update(builder.build(whole, {0.0, 2.0, 0.0}), 0.0));
  EXPECT_THROW((void)MapMemory{}.update(builder.build(whole, {0.0, 2.0, 0.0}), 0.0),
               std::invalid_argument);
}

}  // namespace
}  // namespace clfnav::global
