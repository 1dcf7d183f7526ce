#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <vector>

#include <gtest/gtest.h>

#include <clfnav/core/random.hpp>
#include <clfnav/global/cost_to_go.hpp>
#include <clfnav/global/memory.hpp>
#include <clfnav/map/local_map.hpp>

namespace clfnav::global {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr float kNaNf = std::numeric_limits<float>::quiet_NaN();

// ------------------------------------------------------------ memories for tests

/// A memory seeded from hand-made prior layers: @p cls (CellClass), elevation, slope.
MapMemory seeded_memory(const map::GridGeometry& g, const std::vector<map::CellClass>& cls,
                        const std::vector<float>& elevation, const std::vector<float>& slope) {
  map::GridMap prior(g);
  const map::LayerId c = prior.add_layer("class");
  const map::LayerId e = prior.add_layer("elevation_smoothed");
  const map::LayerId s = prior.add_layer("slope");
  for (std::size_t i = 0; i < g.cell_count(); ++i) {
    prior.layer(c)[i] = static_cast<float>(cls[i]);
    prior.layer(e)[i] = elevation[i];
    prior.layer(s)[i] = slope[i];
  }
  MapMemory memory(g, 1);
  memory.seed_from_prior(prior);
  return memory;
}

/// A free, flat memory of w x h cells with the given blocked cells.
MapMemory flat_memory(int w, int h, double res, const std::vector<map::CellIndex>& blocked) {
  const map::GridGeometry g{res, {0.0, 0.0}, w, h};
  std::vector<map::CellClass> cls(g.cell_count(), map::CellClass::kFree);
  for (const map::CellIndex b : blocked) cls[g.linear(b)] = map::CellClass::kObstacle;
  return seeded_memory(g, cls, std::vector<float>(g.cell_count(), 0.0f),
                       std::vector<float>(g.cell_count(), 0.0f));
}

/// A random world: smooth non-negative elevation (many cells exactly 0), random obstacle
/// blocks and a few unknown patches.
map::GridMap random_world(Rng& rng, int w, int h, double res) {
  map::GridMap world({res, {-1.0, 2.0}, w, h});
  const map::LayerId e = world.add_layer(map::layers::kElevation);
  const map::LayerId o = world.add_layer(map::layers::kObstacle, 0.0f);
  const double a = rng.uniform(0.5, 2.0);
  const double b = rng.uniform(0.5, 2.0);
  const double phase = rng.uniform(0.0, 6.0);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const double v = 0.2 * std::sin(a * x * res + phase) * std::cos(b * y * res) - 0.05;
      world.at(e, {x, y}) = static_cast<float>(std::max(0.0, v));
    }
  }
  const int blocks = 4 + static_cast<int>(rng.uniform_index(6));
  for (int k = 0; k < blocks; ++k) {
    const int bx = static_cast<int>(rng.uniform_index(static_cast<std::uint64_t>(w)));
    const int by = static_cast<int>(rng.uniform_index(static_cast<std::uint64_t>(h)));
    const int bw = 1 + static_cast<int>(rng.uniform_index(4));
    const int bh = 1 + static_cast<int>(rng.uniform_index(4));
    for (int y = by; y < std::min(h, by + bh); ++y) {
      for (int x = bx; x < std::min(w, bx + bw); ++x) world.at(o, {x, y}) = 1.0f;
    }
  }
  for (int k = 0; k < 2; ++k) {  // unknown patches
    const int bx = static_cast<int>(rng.uniform_index(static_cast<std::uint64_t>(w)));
    const int by = static_cast<int>(rng.uniform_index(static_cast<std::uint64_t>(h)));
    const int r = 1 + static_cast<int>(rng.uniform_index(5));
    for (int y = by; y < std::min(h, by + r); ++y) {
      for (int x = bx; x < std::min(w, bx + r); ++x) {
        world.at(e, {x, y}) = std::numeric_limits<float>::quiet_NaN();
      }
    }
  }
  return world;
}

/// A random memory of about 40 x 30 cells: random classes (obstacles, holes, unknown-but-
/// walkable), elevations (some unknown), slopes, and random unseen rectangles (the memory
/// is filled by local maps over a random world, which leaves the rest unseen).
MapMemory random_memory(Rng& rng, bool with_unseen) {
  const int w = 36 + static_cast<int>(rng.uniform_index(10));
  const int h = 26 + static_cast<int>(rng.uniform_index(10));
  const double res = rng.bernoulli(0.5) ? 0.05 : 0.1;
  if (!with_unseen) {
    const map::GridGeometry g{res, {1.0, -2.0}, w, h};
    std::vector<map::CellClass> cls(g.cell_count(), map::CellClass::kFree);
    std::vector<float> elev(g.cell_count()), slope(g.cell_count());
    for (std::size_t i = 0; i < g.cell_count(); ++i) {
      const double u = rng.uniform01();
      cls[i] = u < 0.02    ? map::CellClass::kObstacle
               : u < 0.025 ? map::CellClass::kHole
               : u < 0.1   ? map::CellClass::kUnknown
                           : map::CellClass::kFree;
      elev[i] = rng.bernoulli(0.1) ? kNaNf : static_cast<float>(rng.uniform(-0.5, 1.5));
      slope[i] = rng.bernoulli(0.1) ? kNaNf : static_cast<float>(rng.uniform(0.0, 0.8));
    }
    return seeded_memory(g, cls, elev, slope);
  }
  const map::GridMap world = random_world(rng, w, h, res);
  MapMemory memory(world.geometry(), 1);
  map::LocalMapParams lp;
  lp.side = res * 16;
  const map::LocalMapBuilder builder(lp);
  const map::GridGeometry& g = world.geometry();
  for (int k = 0; k < 5; ++k) {
    const Pose2 pose{g.origin.x + rng.uniform(0.0, g.size_x()),
                     g.origin.y + rng.uniform(0.0, g.size_y()), 0.0};
    (void)memory.update(builder.build(world, pose), 0.0);
  }
  if (rng.bernoulli(0.5)) {
    (void)memory.mark_blocked(
        {g.origin.x + rng.uniform(0.0, g.size_x()), g.origin.y + rng.uniform(0.0, g.size_y())},
        rng.uniform(0.0, 0.3));
  }
  return memory;
}

FieldParams random_params(Rng& rng, double res) {
  FieldParams p;
  // Footprints on exact multiples of half cells too (ties of the impassable rule).
  p.footprint = rng.bernoulli(0.5) ? res * 0.5 * static_cast<double>(rng.uniform_index(7))
                                   : rng.uniform(0.0, 3.0 * res);
  p.margin = rng.bernoulli(0.2) ? 0.0 : rng.uniform(0.0, 0.3);
  p.margin_penalty = rng.uniform(0.0, 6.0);
  p.unknown_penalty = rng.uniform(0.0, 2.0);
  p.k_traversability = rng.uniform(0.0, 2.0);
  p.k_s = rng.uniform(0.0, 2.0);
  return p;
}

// ------------------------------------------------------------ the naive reference

struct Reference {
  std::vector<double> clearance;  ///< exact, uncapped
  std::vector<bool> impassable;
  std::vector<float> weight;
  std::vector<double> value;
};

bool blocked(const MapMemory& m, int x, int y) {
  const map::GridGeometry& g = m.geometry();
  if (!g.contains(map::CellIndex{x, y})) return true;
  return m.knowledge()[g.linear({x, y})] == Knowledge::kBlocked;
}

/// Brute force over every blocked cell, and a one-cell ring outside the memory.
std::vector<double> brute_clearance(const MapMemory& m) {
  const map::GridGeometry& g = m.geometry();
  std::vector<map::CellIndex> sites;
  for (int y = -1; y <= g.height; ++y) {
    for (int x = -1; x <= g.width; ++x) {
      if (blocked(m, x, y)) sites.push_back({x, y});
    }
  }
  std::vector<double> out(g.cell_count(), kInf);
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      double best = kInf;
      for (const map::CellIndex s : sites) {
        const double a = std::max(std::abs(x - s.x) - 0.5, 0.0);
        const double b = std::max(std::abs(y - s.y) - 0.5, 0.0);
        best = std::min(best, g.resolution * std::hypot(a, b));
      }
      out[g.linear({x, y})] = best;
    }
  }
  return out;
}

Reference reference(const MapMemory& m, const FieldParams& p, Vec2 goal) {
  const map::GridGeometry& g = m.geometry();
  const std::size_t n = g.cell_count();
  Reference r;
  r.clearance = brute_clearance(m);
  const double cap = p.footprint + p.margin + g.resolution;
  float e_ref = std::numeric_limits<float>::infinity();
  for (const float e : m.elevation()) {
    if (std::isfinite(e)) e_ref = std::min(e_ref, e);
  }
  if (!std::isfinite(e_ref)) e_ref = 0.0f;
  r.impassable.resize(n);
  r.weight.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const bool is_blocked = m.knowledge()[i] == Knowledge::kBlocked;
    r.impassable[i] = is_blocked || r.clearance[i] < p.footprint;
    if (r.impassable[i]) {
      r.weight[i] = std::numeric_limits<float>::infinity();
      continue;
    }
    const float cf = static_cast<float>(std::min(r.clearance[i], cap));
    const float ce = m.elevation()[i];
    const float cs = m.slope()[i];
    const double slope_term = std::isnan(cs) ? 0.0 : p.k_s * static_cast<double>(cs);
    const double height_term = std::isnan(ce) ? 0.0 : std::max(0.0, double{ce} - double{e_ref});
    const double unknown = m.knowledge()[i] == Knowledge::kUnseen ? p.unknown_penalty : 0.0;
    const double base = 1.0 + p.k_traversability * (slope_term + height_term) + unknown;
    // The band the local planner does not walk: a constant penalty per metre.
    const double pen = double{cf} < p.footprint + p.margin ? p.margin_penalty : 0.0;
    r.weight[i] = static_cast<float>(base + pen);
  }
  r.value.assign(n, kInf);
  const auto gc = g.cell_at(goal);
  if (!gc) return r;
  const std::size_t goal_i = g.linear(*gc);
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> pq;
  r.value[goal_i] = 0.0;
  pq.push({0.0, goal_i});
  const auto passable = [&](int x, int y) {
    return g.contains(map::CellIndex{x, y}) && !r.impassable[g.linear({x, y})];
  };
  while (!pq.empty()) {
    const auto [d, u] = pq.top();
    pq.pop();
    if (d > r.value[u]) continue;
    const map::CellIndex c = g.cell(u);
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0) continue;
        if (!passable(c.x + dx, c.y + dy)) continue;
        if (dx != 0 && dy != 0 && (!passable(c.x + dx, c.y) || !passable(c.x, c.y + dy))) continue;
        const std::size_t v = g.linear({c.x + dx, c.y + dy});
        const double wv = r.weight[v];
        const double wu = (u == goal_i && r.impassable[u]) ? wv : double{r.weight[u]};
        const double s = (dx != 0 && dy != 0) ? g.resolution * std::sqrt(2.0) : g.resolution;
        const double nd = d + s * (wu + wv) / 2;
        if (nd < r.value[v]) {
          r.value[v] = nd;
          pq.push({nd, v});
        }
      }
    }
  }
  return r;
}

void expect_values_equal(std::span<const double> got, std::span<const double> want,
                         const char* what) {
  ASSERT_EQ(got.size(), want.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    if (std::isinf(want[i])) {
      ASSERT_TRUE(std::isinf(got[i])) << what << ": cell " << i << " got " << got[i];
    } else {
      ASSERT_NEAR(got[i], want[i], 1e-9 * std::max(1e-300, want[i])) << what << ": cell " << i;
    }
  }
}

Vec2 random_goal(Rng& rng, const map::GridGeometry& g) {
  return {g.origin.x + rng.uniform(0.0, g.size_x()), g.origin.y + rng.uniform(0.0, g.size_y())};
}

// ------------------------------------------------------------ tests

TEST(FieldParams, Validation) {
  FieldParams p;
  EXPECT_FALSE(p.validate());
  p.margin = -0.1;
  ASSERT_TRUE(p.validate());
  EXPECT_EQ(p.validate(), "cost_to_go.margin = -0.1 is invalid: must be in [0, 2]");
  EXPECT_THROW(CostToGoField{p}, ParameterError);
  p = {};
  p.footprint = 2.5;
  EXPECT_NE(p.validate()->find("cost_to_go.footprint"), std::string::npos);
  p = {};
  p.unknown_penalty = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(p.validate()->find("cost_to_go.unknown_penalty"), std::string::npos);
  p = {};
  p.k_s = -1.0;
  EXPECT_NE(p.validate()->find("cost_to_go.k_s"), std::string::npos);
}

TEST(CostToGoField, MatchesNaiveDijkstraOnRandomMaps) {
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    Rng rng(seed);
    const MapMemory memory = random_memory(rng, seed % 2 == 0);
    const FieldParams params = random_params(rng, memory.geometry().resolution);
    SCOPED_TRACE("seed " + std::to_string(seed));
    // Goals until one reaches a tenth of the map (every attempt is compared).
    std::size_t finite = 0;
    for (int attempt = 0; attempt < 30 && finite <= memory.geometry().cell_count() / 10;
         ++attempt) {
      const Vec2 goal = random_goal(rng, memory.geometry());
      CostToGoField field(params);
      ASSERT_TRUE(field.compute(memory, goal));
      const Reference ref = reference(memory, params, goal);
      finite = 0;
      for (std::size_t i = 0; i < ref.value.size(); ++i) {
        ASSERT_EQ(field.passable(i), !ref.impassable[i]) << "cell " << i;
        ASSERT_EQ(field.weights()[i], ref.weight[i]) << "cell " << i;
        finite += std::isfinite(ref.value[i]) ? 1 : 0;
      }
      expect_values_equal(field.values(), ref.value, "values");
    }
    EXPECT_GT(finite, memory.geometry().cell_count() / 10);
  }
}

TEST(CostToGoField, HugeWeightsMatchTheNaiveDijkstraToo) {
  // Weights spanning too many buckets take the radix heap instead of the bucket ring.
  for (std::uint64_t seed = 60; seed < 64; ++seed) {
    Rng rng(seed);
    const MapMemory memory = random_memory(rng, seed % 2 == 0);
    FieldParams params = random_params(rng, memory.geometry().resolution);
    params.footprint = 0.0;
    params.margin = 0.3;
    params.margin_penalty = 1e6;
    const Vec2 goal = random_goal(rng, memory.geometry());
    CostToGoField field(params);
    ASSERT_TRUE(field.compute(memory, goal));
    const Reference ref = reference(memory, params, goal);
    expect_values_equal(field.values(), ref.value, "values");
  }
}

TEST(CostToGoField, ClearanceIsTheCappedDistanceToBlockedSquares) {
  for (std::uint64_t seed = 20; seed < 26; ++seed) {
    Rng rng(seed);
    const MapMemory memory = random_memory(rng, seed % 2 == 1);
    const FieldParams params = random_params(rng, memory.geometry().resolution);
    CostToGoField field(params);
    ASSERT_TRUE(field.compute(memory, random_goal(rng, memory.geometry())));
    const std::vector<double> brute = brute_clearance(memory);
    const double cap = params.footprint + params.margin + memory.geometry().resolution;
    for (std::size_t i = 0; i < brute.size(); ++i) {
      ASSERT_EQ(field.clearances()[i], static_cast<float>(std::min(brute[i], cap))) << i;
    }
  }
}

TEST(CostToGoField, FootprintRuleIsTheReferees) {
  // shared/tools/footprint_optimum.py: a cell is blocked when some occupied cell (dr, dc)
  // away has hypot(max(0, |dr| - 0.5), max(0, |dc| - 0.5)) * res < radius. A blocked frame
  // makes the memory's edge rule (outside counts as blocked) agree with it.
  for (const double res : {0.05, 0.1, 0.2}) {
    for (const double radius : {0.0, 0.1, 0.15, 0.2, 0.25, 0.3}) {
      Rng rng(static_cast<std::uint64_t>(res * 1000 + radius * 100));
      const int w = 40;
      const int h = 30;
      std::vector<map::CellIndex> occ;
      for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
          if (x == 0 || y == 0 || x == w - 1 || y == h - 1 || rng.bernoulli(0.04)) {
            occ.push_back({x, y});
          }
        }
      }
      const MapMemory memory = flat_memory(w, h, res, occ);
      FieldParams p;
      p.footprint = radius;
      CostToGoField field(p);
      ASSERT_TRUE(field.compute(memory, {1.0, 1.0}));
      const int k = static_cast<int>(std::ceil(radius / res));
      for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
          bool referee_blocked = false;
          for (const map::CellIndex o : occ) {
            const int dr = y - o.y;
            const int dc = x - o.x;
            if (std::abs(dr) > k || std::abs(dc) > k) continue;
            if (dr == 0 && dc == 0) referee_blocked = true;
            if (std::hypot(std::max(0.0, std::abs(dr) - .5), std::max(0.0, std::abs(dc) - .5)) *
                    res <
                radius) {
              referee_blocked = true;
            }
          }
          ASSERT_EQ(field.passable(memory.geometry().linear({x, y})), !referee_blocked)
              << "res " << res << " radius " << radius << " cell " << x << "," << y;
        }
      }
    }
  }
}

TEST(CostToGoField, CellsWithinTheFootprintOfTheEdgeAreImpassable) {
  const MapMemory memory = flat_memory(20, 20, 0.1, {});
  FieldParams p;
  p.footprint = 0.2;  // cells 0 and 1 from the edge: 0.05, 0.15 < 0.2; cell 2: 0.25
  CostToGoField field(p);
  ASSERT_TRUE(field.compute(memory, {1.0, 1.0}));
  const map::GridGeometry& g = memory.geometry();
  EXPECT_FALSE(field.passable(g.linear({0, 10})));
  EXPECT_FALSE(field.passable(g.linear({1, 10})));
  EXPECT_TRUE(field.passable(g.linear({2, 10})));
  EXPECT_FALSE(field.passable(g.linear({18, 10})));
  EXPECT_TRUE(field.passable(g.linear({17, 10})));
  EXPECT_FLOAT_EQ(field.clearances()[g.linear({2, 10})], 0.25f);
}

TEST(CostToGoField, NoCornerCutting) {
  // Goal at cell (2, 2); (3, 2) blocked: the diagonal to (3, 3) is forbidden.
  const MapMemory memory = flat_memory(6, 6, 0.1, {{3, 2}});
  FieldParams p;
  p.footprint = 0.0;
  p.margin = 0.0;
  CostToGoField field(p);
  ASSERT_TRUE(field.compute(memory, {0.25, 0.25}));
  EXPECT_NEAR(field.at({0.35, 0.35}), 0.2, 1e-12);                   // two orthogonal steps
  EXPECT_NEAR(field.at({0.15, 0.35}), 0.1 * std::sqrt(2.0), 1e-12);  // free diagonal
  // Two diagonal blocks: (1, 2) and (2, 1) around goal (1, 1)... no way to (2, 2) directly.
  const MapMemory pinch = flat_memory(6, 6, 0.1, {{2, 1}, {1, 2}});
  ASSERT_TRUE(field.compute(pinch, {0.15, 0.15}));
  const double via = field.at({0.25, 0.25});
  EXPECT_GT(via, 0.1 * std::sqrt(2.0) + 1e-9);
}

TEST(CostToGoField, UnseenCellsCostThePenalty) {
  const map::GridGeometry g{0.1, {0.0, 0.0}, 30, 5};
  const MapMemory unseen(g, 1);
  const MapMemory seen = flat_memory(30, 5, 0.1, {});
  FieldParams p;
  p.footprint = 0.0;
  p.margin = 0.0;
  p.unknown_penalty = 1.5;
  CostToGoField a(p);
  CostToGoField b(p);
  ASSERT_TRUE(a.compute(unseen, {0.05, 0.25}));
  ASSERT_TRUE(b.compute(seen, {0.05, 0.25}));
  EXPECT_NEAR(b.at({2.05, 0.25}), 2.0, 1e-9);
  EXPECT_NEAR(a.at({2.05, 0.25}), 2.0 * 2.5, 1e-9);
  EXPECT_FLOAT_EQ(a.weights()[g.linear({5, 2})], 2.5f);
}

TEST(CostToGoField, ValleysAreCheaperThanCrests) {
  // e(y) = 0.5 (1 + sin(2 pi y / 40)): a crest at y = 10, a valley at y = 30; the goal at y = 20.
  const map::GridGeometry g{0.1, {0.0, 0.0}, 41, 41};
  std::vector<float> e(g.cell_count()), s(g.cell_count());
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const double a = 2.0 * M_PI * y / 40.0;
      e[g.linear({x, y})] = static_cast<float>(0.5 * (1.0 + std::sin(a)));
      s[g.linear({x, y})] = static_cast<float>(std::abs(0.5 * std::cos(a) * 2.0 * M_PI / 4.0));
    }
  }
  const MapMemory memory =
      seeded_memory(g, std::vector<map::CellClass>(g.cell_count(), map::CellClass::kFree), e, s);
  CostToGoField field(FieldParams{});
  ASSERT_TRUE(field.compute(memory, g.center({20, 20})));
  const double valley = field.at(g.center({20, 30}));
  const double crest = field.at(g.center({20, 10}));
  EXPECT_LT(valley, crest);
  // From a point on the crest line, the cheapest path bends into lower ground.
  const std::vector<Vec2> path = field.path_from(g.center({35, 20}));
  ASSERT_FALSE(path.empty());
  for (const Vec2 q : path) EXPECT_GE(q.y, g.center({0, 19}).y - 1e-9);
}

TEST(CostToGoField, GoalOutsideGivesNoField) {
  const MapMemory memory = flat_memory(10, 10, 0.1, {});
  CostToGoField field(FieldParams{});
  EXPECT_FALSE(field.compute(memory, {-0.5, 0.5}));
  EXPECT_FALSE(field.valid());
  ASSERT_EQ(field.values().size(), 100u);
  for (const double v : field.values()) EXPECT_TRUE(std::isinf(v));
  EXPECT_TRUE(std::isinf(field.at({0.5, 0.5})));
  EXPECT_TRUE(field.path_from({0.5, 0.5}).empty());
  EXPECT_FALSE(field.compute(memory, {std::numeric_limits<double>::quiet_NaN(), 0.5}));
  const std::uint32_t cell = 55;
  EXPECT_EQ(field.repair(memory, std::span(&cell, 1)), 0u);
}

TEST(CostToGoField, AtOutsideIsInfinite) {
  const MapMemory memory = flat_memory(10, 10, 0.1, {});
  CostToGoField field(FieldParams{});
  EXPECT_TRUE(std::isinf(field.at({0.5, 0.5})));  // no field yet
  ASSERT_TRUE(field.compute(memory, {0.5, 0.5}));
  EXPECT_EQ(field.at({0.55, 0.55}), 0.0);
  EXPECT_TRUE(std::isinf(field.at({1.5, 0.5})));
  EXPECT_TRUE(std::isinf(field.at({0.5, -0.01})));
  EXPECT_TRUE(std::isinf(field.at({std::numeric_limits<double>::quiet_NaN(), 0.5})));
}

TEST(CostToGoField, ImpassableGoalIsStillTheSource) {
  const MapMemory memory = flat_memory(20, 20, 0.1, {{10, 10}});
  FieldParams p;
  p.footprint = 0.1;  // (10, 11) at 0.05 is impassable, (10, 12) and (9, 12) are not
  CostToGoField field(p);
  const map::GridGeometry& g = memory.geometry();
  ASSERT_TRUE(field.compute(memory, g.center({10, 11})));  // inside the footprint
  EXPECT_FALSE(field.passable(g.linear({10, 11})));
  EXPECT_EQ(field.at(g.center({10, 11})), 0.0);
  EXPECT_TRUE(std::isfinite(field.at(g.center({5, 15}))));
}

TEST(CostToGoField, PathEndsAtGoalAndSumsToValue) {
  for (std::uint64_t seed = 40; seed < 46; ++seed) {
    Rng rng(seed);
    const MapMemory memory = random_memory(rng, true);
    const map::GridGeometry& g = memory.geometry();
    CostToGoField field(random_params(rng, g.resolution));
    const Vec2 goal = random_goal(rng, g);
    ASSERT_TRUE(field.compute(memory, goal));
    const map::CellIndex goal_cell = *g.cell_at(goal);
    int checked = 0;
    for (int trial = 0; trial < 50; ++trial) {
      const Vec2 p = random_goal(rng, g);
      const double value = field.at(p);
      const std::vector<Vec2> path = field.path_from(p);
      if (!std::isfinite(value)) {
        EXPECT_TRUE(path.empty());
        continue;
      }
      ++checked;
      ASSERT_FALSE(path.empty());
      EXPECT_EQ(*g.cell_at(path.front()), *g.cell_at(p));
      EXPECT_EQ(*g.cell_at(path.back()), goal_cell);
      double sum = 0.0;
      for (std::size_t k = 0; k + 1 < path.size(); ++k) {
        const map::CellIndex a = *g.cell_at(path[k]);
        const map::CellIndex b = *g.cell_at(path[k + 1]);
        ASSERT_LE(std::abs(a.x - b.x), 1);
        ASSERT_LE(std::abs(a.y - b.y), 1);
        const double wa = field.weights()[g.linear(a)];
        double wb = field.weights()[g.linear(b)];
        if (b == goal_cell && std::isinf(wb)) wb = wa;
        const double s = (a.x != b.x && a.y != b.y) ? g.resolution * std::sqrt(2.0) : g.resolution;
        sum += s * (wa + wb) / 2;
      }
      EXPECT_NEAR(sum, value, 1e-9 * std::max(1.0, value));
      const std::vector<Vec2> capped = field.path_from(p, 2);
      EXPECT_LE(capped.size(), 2u);
    }
    EXPECT_GT(checked, 5);
  }
}

// ------------------------------------------------------------ repair == compute

void expect_field_equals_fresh(const CostToGoField& field, const MapMemory& memory) {
  CostToGoField fresh(field.params());
  ASSERT_TRUE(fresh.compute(memory, field.goal()));
  ASSERT_EQ(field.clearances().size(), fresh.clearances().size());
  for (std::size_t i = 0; i < fresh.clearances().size(); ++i) {
    ASSERT_EQ(field.clearances()[i], fresh.clearances()[i]) << "clearance of " << i;
    ASSERT_EQ(field.weights()[i], fresh.weights()[i]) << "weight of " << i;
  }
  expect_values_equal(field.values(), fresh.values(), "repaired values");
}

/// With a focus, every value below the settled bound (and every focus cell's) is exact.
void expect_settled_part_equals_fresh(const CostToGoField& field, const MapMemory& memory,
                                      Vec2 focus) {
  CostToGoField fresh(field.params());
  ASSERT_TRUE(fresh.compute(memory, field.goal()));
  const double bound = field.settled_bound();
  std::size_t checked = 0;
  for (std::size_t i = 0; i < fresh.values().size(); ++i) {
    const double want = fresh.values()[i];
    if (!(want < bound)) {
      // Beyond the bound a value is an upper bound (never below the truth).
      ASSERT_GE(field.values()[i], want * (1.0 - 1e-9)) << "cell " << i;
      continue;
    }
    ++checked;
    ASSERT_NEAR(field.values()[i], want, 1e-9 * std::max(1.0, want)) << "cell " << i;
  }
  EXPECT_GT(checked, 0u);
  // The bound covers the focus: the least exact value at the focus cell plus the slack.
  const double at_focus = fresh.at(focus);
  if (at_focus < std::numeric_limits<double>::infinity()) {
    EXPECT_GE(bound, at_focus - 1e-9) << "focus " << focus.x << ", " << focus.y;
    EXPECT_NEAR(field.at(focus), at_focus, 1e-9 * std::max(1.0, at_focus));
  }
}

void run_repair_sequence(std::uint64_t seed, int factor, bool prior, bool focused = false) {
  SCOPED_TRACE("seed " + std::to_string(seed) + " factor " + std::to_string(factor));
  Rng rng(seed);
  const double res = 0.05;
  map::GridMap world = random_world(rng, 80, 64, res);
  const map::GridGeometry& wg = world.geometry();
  const map::LayerId obstacle = world.layer_id(map::layers::kObstacle);
  MapMemory memory(wg, factor);
  // Flat zero ground around the first view, so that e_ref is 0 from the first compute().
  const Pose2 first{wg.origin.x + 1.0, wg.origin.y + 1.0, 0.0};
  const map::LayerId elevation = world.layer_id(map::layers::kElevation);
  for (int y = 0; y < 40; ++y) {
    for (int x = 0; x < 40; ++x) world.at(elevation, {x, y}) = 0.0f;
  }
  map::LocalMapParams lp;
  lp.side = 1.6;
  const map::LocalMapBuilder builder(lp);
  const double border = 0.1;
  const auto random_pose = [&] {
    return Pose2{wg.origin.x + rng.uniform(0.0, wg.size_x()),
                 wg.origin.y + rng.uniform(0.0, wg.size_y()), 0.0};
  };
  if (prior) {
    map::GridMap copy = world;
    map::compute_derived_layers(copy, lp.terrain);
    memory.seed_from_prior(copy);
  } else {
    // Start from a view of the flat (zero) ground so that e_ref is 0 from the start.
    (void)memory.update(builder.build(world, first), border);
  }
  FieldParams params = random_params(rng, memory.geometry().resolution);
  params.footprint = std::min(params.footprint, 0.2);
  CostToGoField field(params);
  const Vec2 goal = {wg.origin.x + rng.uniform(0.2, wg.size_x() - 0.2),
                     wg.origin.y + rng.uniform(0.2, wg.size_y() - 0.2)};
  ASSERT_TRUE(field.compute(memory, goal));
  expect_field_equals_fresh(field, memory);
  for (int step = 0; step < 25; ++step) {
    std::vector<std::uint32_t> changed;
    const double u = rng.uniform01();
    if (u < 0.6) {
      // Change a few obstacle cells of the world, then look at them.
      const Pose2 pose = random_pose();
      const map::CellIndex c = wg.cell_of(pose.position());
      for (int k = 0; k < 6; ++k) {
        const map::CellIndex q{c.x + static_cast<int>(rng.uniform_index(13)) - 6,
                               c.y + static_cast<int>(rng.uniform_index(13)) - 6};
        if (!wg.contains(q)) continue;
        const int r = static_cast<int>(rng.uniform_index(3));
        const float v = rng.bernoulli(0.5) ? 1.0f : 0.0f;
        for (int y = q.y; y <= std::min(q.y + r, wg.height - 1); ++y) {
          for (int x = q.x; x <= std::min(q.x + r, wg.width - 1); ++x)
            world.at(obstacle, {x, y}) = v;
        }
      }
      changed = memory.update(builder.build(world, pose), border);
    } else if (u < 0.85) {
      changed = memory.mark_blocked(random_pose().position(), rng.uniform(0.0, 0.25));
    } else {
      changed = memory.clear_marks();
    }
    // Duplicates and any order are allowed.
    if (!changed.empty() && rng.bernoulli(0.3)) {
      changed.push_back(changed.front());
      std::reverse(changed.begin(), changed.end());
    }
    if (focused) {
      const Vec2 focus = random_pose().position();
      // A focus disc of one cell: its value plus the slack is the bound.
      field.set_focus(focus, 0.0, rng.uniform(0.0, 1.0));
      (void)field.repair(memory, changed);
      SCOPED_TRACE("focused step " + std::to_string(step));
      expect_settled_part_equals_fresh(field, memory, focus);
      if (step % 5 == 4) {
        field.settle();
        EXPECT_EQ(field.settled_bound(), std::numeric_limits<double>::infinity());
        expect_field_equals_fresh(field, memory);
      }
      if (::testing::Test::HasFatalFailure()) return;
      continue;
    }
    const std::uint64_t before = field.revision();
    const std::vector<double> old_values(field.values().begin(), field.values().end());
    const std::size_t recomputed = field.repair(memory, changed);
    SCOPED_TRACE("step " + std::to_string(step));
    expect_field_equals_fresh(field, memory);
    const bool value_changed =
        !std::equal(old_values.begin(), old_values.end(), field.values().begin(),
                    [](double a, double b) { return a == b || (std::isinf(a) && std::isinf(b)); });
    EXPECT_EQ(field.revision(), before + (value_changed ? 1 : 0));
    if (value_changed) {
      EXPECT_GT(recomputed, 0u);
    }
    if (::testing::Test::HasFatalFailure()) return;
  }
}

TEST(CostToGoField, RepairEqualsComputeWithoutPrior) {
  for (std::uint64_t seed = 100; seed < 108; ++seed) {
    run_repair_sequence(seed, seed % 2 == 0 ? 1 : 2, false);
    if (HasFatalFailure()) return;
  }
}

TEST(CostToGoField, RepairEqualsComputeWithPrior) {
  for (std::uint64_t seed = 200; seed < 208; ++seed) {
    run_repair_sequence(seed, seed % 2 == 0 ? 1 : 3, true);
    if (HasFatalFailure()) return;
  }
}

TEST(CostToGoField, FocusedRepairIsExactUpToItsBoundAndSettlesToCompute) {
  for (std::uint64_t seed = 300; seed < 306; ++seed) {
    run_repair_sequence(seed, seed % 2 == 0 ? 1 : 2, seed % 3 == 0, true);
    if (HasFatalFailure()) return;
  }
}

TEST(CostToGoField, RepairOfNothingChangesNothing) {
  const MapMemory memory = flat_memory(20, 20, 0.1, {{5, 5}});
  CostToGoField field(FieldParams{});
  ASSERT_TRUE(field.compute(memory, {1.0, 1.0}));
  const std::uint64_t rev = field.revision();
  EXPECT_EQ(field.repair(memory, {}), 0u);
  const std::uint32_t cell = 7;  // weight unchanged
  EXPECT_EQ(field.repair(memory, std::span(&cell, 1)), 0u);
  EXPECT_EQ(field.revision(), rev);
  const std::uint32_t bad = 400;
  EXPECT_THROW((void)field.repair(memory, std::span(&bad, 1)), std::invalid_argument);
}

TEST(CostToGoField, RepairOfTheGoalCell) {
  MapMemory memory(map::GridGeometry{0.1, {0.0, 0.0}, 30, 30}, 1);
  CostToGoField field(FieldParams{});
  ASSERT_TRUE(field.compute(memory, {1.55, 1.55}));
  for (const double r : {0.05, 0.3}) {
    const std::vector<std::uint32_t> changed = memory.mark_blocked({1.55, 1.55}, r);
    (void)field.repair(memory, changed);
    EXPECT_EQ(field.at({1.55, 1.55}), 0.0);
    expect_field_equals_fresh(field, memory);
    (void)field.repair(memory, memory.clear_marks());
    expect_field_equals_fresh(field, memory);
  }
}

// ------------------------------------------------------------ CostToCome

TEST(CostToCome, RestrictedToTheWindow) {
  // A wall at x = 2.0 m with a gap at y in [0.2, 0.5): outside the window below.
  std::vector<map::CellIndex> wall;
  for (int y = 5; y < 40; ++y) wall.push_back({20, y});
  const MapMemory memory = flat_memory(40, 40, 0.1, wall);
  FieldParams p;
  p.footprint = 0.0;
  p.margin = 0.0;
  CostToGoField field(p);
  ASSERT_TRUE(field.compute(memory, {3.05, 2.05}));
  const map::GridGeometry window{0.05, {1.0, 1.0}, 40, 40};  // [1, 3) x [1, 3)
  CostToCome ctc;
  ASSERT_TRUE(ctc.compute(field, {1.55, 2.05}, window));
  EXPECT_EQ(ctc.at({1.55, 2.05}), 0.0);
  EXPECT_NEAR(ctc.at({1.85, 2.05}), 0.3, 1e-9);
  EXPECT_NEAR(ctc.at({1.75, 2.25}), 0.2 * std::sqrt(2.0), 1e-9);
  // Beyond the wall: reachable in the memory through the gap, not inside the window.
  EXPECT_TRUE(std::isfinite(field.at({1.55, 2.05})));
  EXPECT_TRUE(std::isinf(ctc.at({2.25, 2.05})));
  EXPECT_TRUE(std::isinf(ctc.at({0.55, 2.05})));  // outside the window
  EXPECT_TRUE(std::isinf(ctc.at({1.55, 3.05})));  // centre 3.05 outside [1, 3)
  EXPECT_TRUE(std::isfinite(ctc.at({1.55, 2.95})));
  EXPECT_FALSE(ctc.compute(field, {-1.0, 2.0}, window));
  EXPECT_TRUE(std::isinf(ctc.at({1.55, 2.05})));
}

TEST(CostToCome, EscapesFromAnImpassableStartTowardsRisingClearance) {
  const MapMemory memory = flat_memory(40, 40, 0.05, {{20, 20}, {20, 21}, {21, 20}, {21, 21}});
  FieldParams p;  // footprint 0.2: 4 cells around the block are impassable
  CostToGoField field(p);
  const map::GridGeometry& g = memory.geometry();
  ASSERT_TRUE(field.compute(memory, g.center({5, 5})));
  const map::CellIndex start{23, 21};  // clearance 0.075: impassable
  ASSERT_FALSE(field.passable(g.linear(start)));
  const map::GridGeometry window{0.05, {0.0, 0.0}, 40, 40};
  CostToCome ctc;
  ASSERT_TRUE(ctc.compute(field, g.center(start), window));
  EXPECT_EQ(ctc.at(g.center(start)), 0.0);
  // Moving away from the block: escape cells then free cells are reached.
  EXPECT_TRUE(std::isfinite(ctc.at(g.center({24, 21}))));
  EXPECT_TRUE(std::isfinite(ctc.at(g.center({30, 21}))));
  EXPECT_TRUE(std::isfinite(ctc.at(g.center({5, 5}))));
  // Towards the block (lower clearance): not entered.
  EXPECT_TRUE(std::isinf(ctc.at(g.center({22, 21}))));
  EXPECT_TRUE(std::isinf(ctc.at(g.center({21, 21}))));
  // The escape step is charged the band's largest per-metre cost (1 + margin_penalty).
  const double band = 1.0 + p.margin_penalty;
  EXPECT_NEAR(ctc.at(g.center({24, 21})), 0.05 * band, 1e-6);
  // The same start from a passable cell never enters the impassable band.
  CostToCome from_free;
  ASSERT_TRUE(from_free.compute(field, g.center({30, 21}), window));
  EXPECT_TRUE(std::isinf(from_free.at(g.center({23, 21}))));
  EXPECT_TRUE(std::isfinite(from_free.at(g.center({27, 21}))));
}

}  // namespace
}  // namespace clfnav::global
