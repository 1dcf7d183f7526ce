#include <cmath>

#include <gtest/gtest.h>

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
