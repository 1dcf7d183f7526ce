#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <deque>
#include <functional>
#include <vector>

#include <gtest/gtest.h>

#include <clfnav/map/local_map.hpp>
#include <clfnav/worlds/worlds.hpp>

namespace clfnav::worlds {
namespace {

std::uint64_t hash_layer(const map::GridMap& m) {
  std::uint64_t h = 1469598103934665603ULL;
  for (float v : m.layer(m.layer_id(map::layers::kElevation))) {
    std::uint32_t bits = 0;
    static_assert(sizeof(bits) == sizeof(v));
    std::memcpy(&bits, &v, sizeof(bits));
    h = (h ^ bits) * 1099511628211ULL;
  }
  return h;
}

using Generator = std::function<World(std::uint64_t)>;

std::vector<std::pair<std::string, Generator>> all_generators() {
  const CommonParams c;
  return {{"wave_field",
           [c](std::uint64_t s) {
             return wave_field({}, c, s);
           }},
          {"outdoor",
           [c](std::uint64_t s) {
             return outdoor({}, c, s);
           }},
          {"indoor_lab",
           [c](std::uint64_t s) {
             return indoor_lab({}, c, s);
           }},
          {"plus_corridors",
           [c](std::uint64_t s) {
             return plus_corridors({}, c, s);
           }},
          {"four_block_loop",
           [c](std::uint64_t s) {
             return four_block_loop({}, c, s);
           }},
          {"spiral_maze",
           [c](std::uint64_t s) {
             return spiral_maze({}, c, s);
           }},
          {"glass_loop", [c](std::uint64_t s) {
             return glass_loop({}, c, s);
           }}};
}

/// Derived layers with the world's recommended obstacle height.
map::GridMap derived(World& w) {
  map::TerrainParams p;
  p.max_elevation = w.recommended_max_elevation;
  map::compute_derived_layers(w.map, p);
  return std::move(w.map);
}

/// Cells reachable from @p from by 4-connected moves over cells whose
/// clearance exceeds @p radius.
std::vector<std::uint8_t> reachable(const map::GridMap& m, Vec2 from, double radius) {
  const map::GridGeometry& g = m.geometry();
  const auto clearance = m.layer(m.layer_id("clearance"));
  std::vector<std::uint8_t> seen(g.cell_count(), 0);
  const auto start = g.cell_at(from);
  if (!start || clearance[g.linear(*start)] <= radius) return seen;
  std::deque<map::CellIndex> queue{*start};
  seen[g.linear(*start)] = 1;
  while (!queue.empty()) {
    const map::CellIndex c = queue.front();
    queue.pop_front();
    for (const map::CellIndex d : {map::CellIndex{1, 0}, {-1, 0}, {0, 1}, {0, -1}}) {
      const map::CellIndex n{c.x + d.x, c.y + d.y};
      if (!g.contains(n)) continue;
      const std::size_t i = g.linear(n);
      if (!seen[i] && clearance[i] > radius) {
        seen[i] = 1;
        queue.push_back(n);
      }
    }
  }
  return seen;
}

TEST(Worlds, SameSeedSameWorld) {
  for (const auto& [name, make] : all_generators()) {
    EXPECT_EQ(hash_layer(make(5).map), hash_layer(make(5).map)) << name;
  }
  for (const char* name : {"wave_field", "outdoor", "indoor_lab"}) {
    for (const auto& [n, make] : all_generators()) {
      if (n == name) {
        EXPECT_NE(hash_layer(make(5).map), hash_layer(make(6).map)) << name;
      }
    }
  }
}

// Every generated world is solvable for a 0.2 m footprint: the start and
// every goal lie in one connected walkable region.
TEST(Worlds, StartAndGoalsAreConnectedForTheFootprint) {
  for (std::uint64_t seed : {1, 2, 3}) {
    for (const auto& [name, make] : all_generators()) {
      World w = make(seed);
      const Pose2 start = w.start;
      const std::vector<Vec2> goals = w.goals;
      ASSERT_FALSE(goals.empty()) << name;
      const map::GridMap m = derived(w);
      const auto seen = reachable(m, start.position(), 0.25);
      const auto& g = m.geometry();
      for (const Vec2& goal : goals) {
        const auto c = g.cell_at(goal);
        ASSERT_TRUE(c) << name << " goal outside the map";
        EXPECT_TRUE(seen[g.linear(*c)]) << name << " seed " << seed << ": goal (" << goal.x << ", "
                                        << goal.y << ") unreachable from the start";
      }
    }
  }
}

TEST(Worlds, WaveFieldHasItsHeightsAndNoObstacles) {
  World w = wave_field({}, {}, 1);
  const auto e = w.map.layer(w.map.layer_id(map::layers::kElevation));
  const auto [lo, hi] = std::minmax_element(e.begin(), e.end());
  EXPECT_NEAR(*hi - *lo, 1.5 + 0.25, 0.1);
  const map::GridMap m = derived(w);
  for (float c : m.layer(m.layer_id("class")))
    ASSERT_EQ(c, static_cast<float>(map::CellClass::kFree));
}

TEST(Worlds, IndoorBoxesAndWallsAreWholeObstacles) {
  World w = indoor_lab({}, {}, 7);
  const map::GridGeometry g = w.map.geometry();
  const std::vector<float> raw(w.map.layer(w.map.layer_id(map::layers::kElevation)).begin(),
                               w.map.layer(w.map.layer_id(map::layers::kElevation)).end());
  const map::GridMap m = derived(w);
  const auto cls = m.layer(m.layer_id("class"));
  std::size_t box_cells = 0;
  std::size_t hole_cells = 0;
  for (std::size_t i = 0; i < g.cell_count(); ++i) {
    if (raw[i] > 0.25f) {
      ++box_cells;
      ASSERT_EQ(cls[i], static_cast<float>(map::CellClass::kObstacle)) << "cell " << i;
    }
    if (std::isnan(raw[i])) {
      ++hole_cells;
      ASSERT_FALSE(map::is_walkable(static_cast<map::CellClass>(static_cast<int>(cls[i]))))
          << "cell " << i;
    }
  }
  EXPECT_GT(box_cells, 10000u);  // 40 boxes of 0.16-1.44 m^2 plus walls
  EXPECT_GT(hole_cells, 500u);
}

TEST(Worlds, OutdoorHasUnknownsAndRocks) {
  World w = outdoor({}, {}, 3);
  const auto e = w.map.layer(w.map.layer_id(map::layers::kElevation));
  std::size_t unknown = 0;
  for (float v : e) unknown += std::isnan(v) ? 1 : 0;
  const double fraction = static_cast<double>(unknown) / static_cast<double>(e.size());
  EXPECT_GT(fraction, 0.01);
  EXPECT_LT(fraction, 0.15);
  const map::GridMap m = derived(w);
  std::size_t obstacles = 0;
  for (float c : m.layer(m.layer_id("class")))
    obstacles += c == static_cast<float>(map::CellClass::kObstacle) ? 1 : 0;
  EXPECT_GT(obstacles, 100u);  // the rocks
}

TEST(Worlds, FourBlockLoopHasTheOriginalGoals) {
  const World w = four_block_loop({}, {}, 0);
  ASSERT_EQ(w.goals.size(), 5u);
  EXPECT_EQ(w.goals[1], (Vec2{0.0, 9.0}));
  EXPECT_EQ(w.goals[4], (Vec2{-10.0, 0.0}));
}

TEST(Worlds, GlassLoopFloorBehindWallsIsShadowedFromTheCorridor) {
  World w = glass_loop({}, {}, 0);
  const Pose2 start = w.start;
  map::LocalMapParams p;
  p.side = 9.0;
  p.glass_wall_cleanup = false;
  p.terrain.max_elevation = w.recommended_max_elevation;
  const map::LocalMap plain = map::LocalMapBuilder(p).build(w.map, start);
  p.glass_wall_cleanup = true;
  const map::LocalMap cleaned = map::LocalMapBuilder(p).build(w.map, start);
  // Inside the hollow block (behind its wall) and outside the outer ring.
  for (const Vec2 behind : {Vec2{start.x + 3.0, start.y + 3.0}, Vec2{start.x - 1.8, start.y}}) {
    EXPECT_EQ(plain.class_at(behind), map::CellClass::kFree);
    EXPECT_EQ(cleaned.class_at(behind), map::CellClass::kShadow);
  }
  // Along the corridor stays free.
  EXPECT_EQ(cleaned.class_at({start.x + 3.0, start.y}), map::CellClass::kFree);
}

TEST(Worlds, ParameterErrorsNameTheField) {
  WaveFieldParams p;
  p.amplitude = -1.0;
  try {
    (void)wave_field(p, {}, 0);
    FAIL();
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("world.params.amplitude = -1"), std::string::npos);
  }
  CommonParams c;
  c.resolution = 0.0;
  EXPECT_THROW((void)indoor_lab({}, c, 0), ParameterError);
  CorridorParams k;
  k.crossings = 0;
  EXPECT_THROW((void)plus_corridors(k, {}, 0), ParameterError);
  EXPECT_EQ(generator_names().size(), 7u);
}

}  // namespace
}  // namespace clfnav::worlds
