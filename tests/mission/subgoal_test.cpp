#include <cmath>

#include <gtest/gtest.h>

#include <clfnav/core/random.hpp>
#include <clfnav/mission/subgoal.hpp>

namespace clfnav::mission {
namespace {

/// A 20 x 20 m floor with a wall across x = 3 from y = -10 to y = 1.
map::LocalMap local_at(Pose2 pose) {
  map::GridMap m({0.05, {-10.0, -10.0}, 400, 400});
  m.add_layer(map::layers::kElevation, 0.0f);
  const map::LayerId o = m.add_layer(map::layers::kObstacle, 0.0f);
  const map::GridGeometry& g = m.geometry();
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const Vec2 c = g.center({x, y});
      if (c.x > 2.8 && c.x < 3.2 && c.y < 1.0) m.at(o, {x, y}) = 1.0f;
    }
  }
  return map::LocalMapBuilder(map::LocalMapParams{}).build(m, pose);
}

/// segment_free's reference: every sample, one per half cell, is free.
bool naive_segment_free(const map::LocalMap& local, Vec2 a, Vec2 b, double footprint) {
  const double h = 0.5 * local.geometry().resolution;
  const int n = std::max(1, static_cast<int>(std::ceil((b - a).norm() / h)));
  for (int k = 0; k <= n; ++k) {
    if (!local.is_free(a + (static_cast<double>(k) / n) * (b - a), footprint)) return false;
  }
  return true;
}

TEST(SegmentFree, SkippingByClearanceMatchesTestingEverySample) {
  // Random boxes and thin walls on a floor; random segments, many of them
  // grazing an obstacle, and some leaving the local map.
  Rng rng(57);
  int free = 0;
  int blocked = 0;
  for (int world = 0; world < 12; ++world) {
    map::GridMap m({0.05, {-6.0, -6.0}, 240, 240});
    m.add_layer(map::layers::kElevation, 0.0f);
    const map::LayerId o = m.add_layer(map::layers::kObstacle, 0.0f);
    const map::GridGeometry& g = m.geometry();
    for (int box = 0; box < 8; ++box) {
      const double cx = rng.uniform(-4.0, 4.0);
      const double cy = rng.uniform(-4.0, 4.0);
      const double hx = rng.uniform(0.03, 0.8);
      const double hy = rng.uniform(0.03, 0.8);
      for (int y = 0; y < g.height; ++y) {
        for (int x = 0; x < g.width; ++x) {
          const Vec2 c = g.center({x, y});
          if (std::abs(c.x - cx) < hx && std::abs(c.y - cy) < hy) m.at(o, {x, y}) = 1.0f;
        }
      }
    }
    const map::LocalMap local = map::LocalMapBuilder(map::LocalMapParams{}).build(m, {0, 0, 0});
    for (int trial = 0; trial < 400; ++trial) {
      const Vec2 a{rng.uniform(-4.3, 4.3), rng.uniform(-4.3, 4.3)};
      const Vec2 b{rng.uniform(-4.3, 4.3), rng.uniform(-4.3, 4.3)};
      const double footprint = rng.uniform(0.05, 0.5);
      const bool expected = naive_segment_free(local, a, b, footprint);
      ASSERT_EQ(segment_free(local, a, b, footprint), expected)
          << "world " << world << " trial " << trial << " from (" << a.x << ", " << a.y << ") to ("
          << b.x << ", " << b.y << ") footprint " << footprint;
      (expected ? free : blocked) += 1;
    }
  }
  // Both outcomes are exercised.
  EXPECT_GT(free, 300);
  EXPECT_GT(blocked, 300);
}

TEST(Subgoal, FinalGoalInsideTheLocalMapIsTheGoal) {
  const map::LocalMap local = local_at({0, 0, 0});
  const auto s = find_subgoal(local, {0, 0, 0}, {2.0, 1.0}, 0.2, SubgoalParams{}, std::nullopt);
  ASSERT_TRUE(s);
  EXPECT_TRUE(s->is_final);
  EXPECT_EQ(s->goal, (Vec2{2.0, 1.0}));
}

TEST(Subgoal, FarGoalGivesAFreeVisibleCandidateOnTheArc) {
  const map::LocalMap local = local_at({0, 0, 0});
  // Behind the wall, far away: the straight bearing is blocked.
  const auto s = find_subgoal(local, {0, 0, 0}, {20.0, -3.0}, 0.2, SubgoalParams{}, std::nullopt);
  ASSERT_TRUE(s);
  EXPECT_FALSE(s->is_final);
  EXPECT_NEAR(s->goal.norm(), 3.0, 1e-9);
  EXPECT_TRUE(local.is_free(s->goal, 0.3));
  EXPECT_TRUE(segment_free(local, {0, 0}, s->goal, 0.2));
  // Candidates behind the wall are not usable: it hides them.
  std::size_t usable = 0;
  for (const Candidate& c : s->candidates) {
    usable += c.usable ? 1 : 0;
    if (c.position.x > 3.3 && c.position.y < 0.8) {
      EXPECT_FALSE(c.usable) << c.position.x << "," << c.position.y;
    }
  }
  EXPECT_GT(usable, 10u);
  EXPECT_LT(usable, s->candidates.size());
}

TEST(Subgoal, HysteresisKeepsThePreviousChoice) {
  const map::LocalMap local = local_at({0, 0, 0});
  SubgoalParams p;
  const auto first = find_subgoal(local, {0, 0, 0}, {20.0, 5.0}, 0.2, p, std::nullopt);
  ASSERT_TRUE(first);
  // A slightly worse previous choice is kept; a much worse one is not.
  const double b = std::atan2(first->goal.y, first->goal.x);
  const Vec2 near_previous = 3.0 * Vec2{std::cos(b + 0.1), std::sin(b + 0.1)};
  const auto kept = find_subgoal(local, {0, 0, 0}, {20.0, 5.0}, 0.2, p, near_previous);
  EXPECT_EQ(kept->goal, near_previous);
  const Vec2 far_previous = 3.0 * Vec2{std::cos(b + 2.5), std::sin(b + 2.5)};
  const auto switched = find_subgoal(local, {0, 0, 0}, {20.0, 5.0}, 0.2, p, far_previous);
  EXPECT_EQ(switched->goal, first->goal);
  p.radius = -1.0;
  EXPECT_TRUE(p.validate());
}

}  // namespace
}  // namespace clfnav::mission
