#include <algorithm>
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include <clfnav/core/random.hpp>
#include <clfnav/map/grid.hpp>
#include <clfnav/map/terrain.hpp>
#include <clfnav/system/components.hpp>
#include <clfnav/system/lockstep.hpp>

#include "support/floor_world.hpp"
#include "support/mission.hpp"

namespace clfnav::system {
namespace {

using Event = MissionProgress::Event;

TEST(MissionProgress, ReachesGoalsInOrderAndCompletes) {
  MissionProgress m({{5.0, 0.0}, {5.0, 5.0}}, MissionProgress::GoalKind::kGoal,
                    test::rules(0.5, 10.0));
  EXPECT_EQ(m.update(0.0, {0.0, 0.0}), Event::kNone);
  EXPECT_EQ(m.update(1.0, {5.0, 5.0}), Event::kNone);  // the second goal does not count first
  EXPECT_EQ(m.update(2.0, {4.7, 0.2}), Event::kGoalReached);
  EXPECT_EQ(m.goal_index(), 1u);
  EXPECT_EQ(m.current_goal(), (Vec2{5.0, 5.0}));
  EXPECT_EQ(m.update(3.0, {5.0, 4.6}), Event::kCompleted);
  EXPECT_THROW(MissionProgress({}, MissionProgress::GoalKind::kGoal, test::rules(0.5, 10.0)),
               ParameterError);
}

TEST(MissionProgress, FailsWithoutProgressAndSaysWhy) {
  MissionProgress m({{10.0, 0.0}}, MissionProgress::GoalKind::kGoal, test::rules(0.5, 5.0));
  EXPECT_EQ(m.update(0.0, {0.0, 0.0}), Event::kNone);
  EXPECT_EQ(m.update(4.0, {1.0, 0.0}), Event::kNone);  // 1 m closer: progress at t = 4
  // Circling at the same distance is no progress.
  EXPECT_EQ(m.update(8.0, {1.0, 0.1}), Event::kNone);
  EXPECT_EQ(m.update(9.5, {1.1, 0.0}), Event::kFailed);
  EXPECT_NE(m.failure_reason("no_solution")
                .find("no progress towards goal 1 (10, 0) for 5 s; "
                      "last planner status no_solution"),
            std::string::npos);
}

TEST(MissionProgress, FailsWhenNoPlanArrivesForTheSetTime) {
  MissionProgress m({{10.0, 0.0}}, MissionProgress::GoalKind::kGoal, test::rules(0.5, 100.0, 3.0));
  EXPECT_EQ(m.update(0.0, {0.0, 0.0}), Event::kNone);
  m.plan_published(2.0);
  EXPECT_EQ(m.update(4.5, {0.5, 0.0}), Event::kNone);    // 2.5 s since the plan
  EXPECT_EQ(m.update(5.5, {1.0, 0.0}), Event::kFailed);  // progress, but no plan for 3.5 s
  EXPECT_NE(m.failure_reason("no_solution").find("no plan for 3 s towards goal 1 (10, 0)"),
            std::string::npos);
}

TEST(MissionProgress, ClocksStartWhenTheRobotIsFirstHeard) {
  // A planner that waited 60 s for its robot does not fail on the first pose.
  MissionProgress m({{10.0, 0.0}}, MissionProgress::GoalKind::kGoal, test::rules(0.5, 5.0, 3.0));
  EXPECT_EQ(m.update(60.0, {0.0, 0.0}), Event::kNone);
  m.plan_published(60.5);
  EXPECT_EQ(m.update(62.0, {1.0, 0.0}), Event::kNone);
}

TEST(MissionProgress, CheckpointsCountWalkingOnAndAWiderTolerance) {
  // A corridor that leads away from the checkpoint first.
  MissionProgress corridor({{0.0, 5.0}}, MissionProgress::GoalKind::kCheckpoint,
                           test::rules(0.5, 5.0));
  MissionProgress plain({{0.0, 5.0}}, MissionProgress::GoalKind::kGoal, test::rules(0.5, 5.0));
  for (int k = 0; k <= 20; ++k) {
    const double t = k;
    const Vec2 p{0.5 * t, 0.0};  // walking along x, never closer to (0, 5)
    ASSERT_NE(corridor.update(t, p), Event::kFailed) << "t = " << t;
    if (plain.update(t, p) == Event::kFailed) break;
    ASSERT_LT(t, 20.0) << "the plain mission should have failed";
  }
  EXPECT_EQ(corridor.update(21.0, {0.0, 4.1}), Event::kCompleted);  // within 1 m
}

reactive::ReactiveOutput walking(double vx, Vec2 target) {
  reactive::ReactiveOutput o;
  o.command = {vx, 0.0, 0.0};
  o.behavior = reactive::Behavior::kWalk;
  o.stop_cause = reactive::StopCause::kNone;
  o.target = target;
  return o;
}

TEST(CommandMetrics, JumpsSwitchesAndStopAndGo) {
  CommandMetrics m(0.05, {100.0, 0.0});
  SimResult r;
  m.add(0.0, walking(0.2, {1, 0}), {0, 0});
  m.add(1.5, walking(0.3, {1, 0}), {0, 0});
  m.add(2.0, walking(0.5, {2, 0}), {0, 0});      // a waypose switch with a 0.2 m/s jump
  m.add(3.0, walking(0.01, {2, 0}), {0, 0});     // slow ...
  m.add(4.0, walking(0.2, {2, 0}), {0, 0});      // ... and going again: one event
  m.add(5.0, walking(0.01, {2, 0}), {99.5, 0});  // slowing at the goal is no event
  m.add(6.0, walking(0.2, {2, 0}), {99.5, 0});
  m.write(r);
  EXPECT_NEAR(r.max_abs_dvx, 0.49, 1e-12);
  ASSERT_EQ(r.waypose_switch_jumps.size(), 1u);
  EXPECT_NEAR(r.waypose_switch_jumps[0], 0.2, 1e-12);
  EXPECT_EQ(r.stop_and_go_events, 1u);
}

TEST(TruthMetrics, DistanceClearanceAndCollisionEntries) {
  TruthMetrics m({0.0, 0.0});
  m.add({3.0, 4.0}, 0.5);
  m.add({3.0, 5.0}, -0.1);  // enters an obstacle
  m.add({3.0, 6.0}, -0.2);  // still inside: the same collision
  m.add({3.0, 7.0}, 0.3);
  m.add({3.0, 8.0}, -0.05);  // a second entry
  SimResult r;
  m.write(r);
  EXPECT_NEAR(r.distance_travelled, 9.0, 1e-12);
  EXPECT_EQ(r.collisions, 2u);
  EXPECT_NEAR(r.min_clearance, -0.2, 1e-12);
}

}  // namespace
}  // namespace clfnav::system

namespace clfnav::system {
namespace {

TEST(TrueWorld, ClearanceIsTheDistanceToBlockedSquaresNearObstacles) {
  // A 6 x 4 m floor at 0.05 m with seeded random boxes; random points, compared
  // with a brute force over every blocked cell's square.
  Rng rng(77);
  map::GridMap w({0.05, {0.0, 0.0}, 120, 80});
  w.add_layer(map::layers::kElevation, 0.0f);
  const map::LayerId o = w.add_layer(map::layers::kObstacle, 0.0f);
  for (int b = 0; b < 12; ++b) {
    const int x = static_cast<int>(rng.uniform_index(110));
    const int y = static_cast<int>(rng.uniform_index(70));
    const int sx = 1 + static_cast<int>(rng.uniform_index(8));
    const int sy = 1 + static_cast<int>(rng.uniform_index(8));
    for (int j = y; j < std::min(y + sy, 80); ++j)
      for (int i = x; i < std::min(x + sx, 120); ++i) w.at(o, {i, j}) = 1.0f;
  }
  const double footprint = 0.2;
  const TrueWorld truth(w, map::TerrainParams{}, footprint);
  // The blocked cells as the map module's whole-map pipeline classifies them.
  map::GridMap t = w;
  map::compute_derived_layers(t, map::TerrainParams{});
  const auto cls = t.layer(t.layer_id("class"));
  const map::GridGeometry& g = t.geometry();
  ASSERT_EQ(truth.geometry().width, g.width);
  std::size_t exact = 0;
  for (int n = 0; n < 400; ++n) {
    const Vec2 p{rng.uniform(0.0, 6.0), rng.uniform(0.0, 4.0)};
    double want = std::numeric_limits<double>::infinity();
    for (int y = 0; y < g.height; ++y) {
      for (int x = 0; x < g.width; ++x) {
        if (map::is_walkable(static_cast<map::CellClass>(static_cast<int>(cls[g.linear({x, y})]))))
          continue;
        const double ex = std::max({x * 0.05 - p.x, 0.0, p.x - (x + 1) * 0.05});
        const double ey = std::max({y * 0.05 - p.y, 0.0, p.y - (y + 1) * 0.05});
        want = std::min(want, std::hypot(ex, ey));
      }
    }
    const double got = truth.clearance(p) + footprint;
    // Exact below a limit, never less than it above: what the run's metrics ask.
    const double limited = truth.clearance(p, 0.1);
    if (got - footprint < 0.1) {
      EXPECT_EQ(limited, got - footprint);
    } else {
      EXPECT_GE(limited, 0.1);
      EXPECT_LE(limited, got - footprint + 1e-12);
    }
    if (want <= footprint + TrueWorld::kExactReach) {
      EXPECT_NEAR(got, want, 1e-9) << p.x << ", " << p.y;
      ++exact;
    } else {
      EXPECT_LE(got, want + 1e-9);  // a lower bound farther out
      EXPECT_GT(got, footprint + TrueWorld::kExactReach - 0.15);
    }
  }
  EXPECT_GT(exact, 50u);
}

}  // namespace
}  // namespace clfnav::system

namespace clfnav::system {
namespace {

// A turn mission round an L corner (a 2.5 m corridor east, then south): a
// robot that walked past the corner to 0.35 m from the end wall sees the way
// it came and the way on as one branch round the corner's inner side. The
// cycle still goes on, to the end of that branch's arc away from the way
// back (the continuation south), not to "no usable goal" (found on
// spiral_maze under noise, seed 36: 20 s without a plan in such a corner).
TEST(PlanningCycle, ATurnMissionGoesOnFromACornerItOvershot) {
  const map::GridMap w = test::centred_floor([](Vec2 c) {
    const bool east = std::abs(c.y) < 1.25 && c.x < 1.25;
    const bool south = std::abs(c.x) < 1.25 && c.y < 1.25;
    return !(east || south);
  });
  SimConfig c;
  c.world = &w;
  c.start = {-4.0, 0.0, 0.0};
  c.goals = {{0.0, -5.0}};
  c.turning = Turning::kLeft;
  c.map.side = 9.0;
  PlanningCycle cycle(c);
  planning::StopCondition stop;
  stop.max_iterations = 150;
  CycleRecord record;
  double t = 0.0;
  std::shared_ptr<const planning::Plan> plan;
  for (double x = -4.0; x <= 0.9 + 1e-9; x += 0.1, t += 0.2) {
    plan = cycle.run(t, {x, 0.0, 0.0}, c.goals.front(), nullptr, 0, stop, 1, record);
  }
  ASSERT_TRUE(plan != nullptr) << cycle.last_plan().reason;
  EXPECT_TRUE(record.subgoal);
  EXPECT_LT(record.goal.y, -1.0) << record.goal.x << ", " << record.goal.y;
  EXPECT_LT(std::abs(record.goal.x), 1.25);
}

// push_displacement() against the ALIP's own flow (sim::alip_flow): a push
// at touchdown, the step it lands in with the foot placed before it, then a
// step whose foot stops the push's velocity; the deviation's largest value
// over both steps is the formula's (the ALIP is linear, so any walk's
// deviation is this one).
TEST(PushDisplacement, IsTheAlipsDeviationOverTheTwoSteps) {
  for (const double speed : {0.1, 0.3, 0.5}) {
    for (const double tau : {0.25, 0.3, 0.4}) {
      sim::AlipParams a;
      a.push_probability = 0.05;
      a.push_speed = speed;
      a.step_duration = tau;
      const double rho = a.rho();
      const sim::AlipAxis pushed{0.0, speed};
      double largest = 0.0;
      for (int k = 0; k <= 200; ++k)
        largest = std::max(largest, sim::alip_flow(pushed, 0.0, rho, tau * k / 200.0).position);
      const sim::AlipAxis at_touchdown = sim::alip_flow(pushed, 0.0, rho, tau);
      const double foot = sim::alip_foot_for_end_velocity(at_touchdown, 0.0, rho, tau);
      for (int k = 0; k <= 200; ++k)
        largest =
            std::max(largest, sim::alip_flow(at_touchdown, foot, rho, tau * k / 200.0).position);
      EXPECT_NEAR(push_displacement(a), largest, 1e-9) << speed << " m/s, " << tau << " s";
    }
  }
  sim::AlipParams calm;
  calm.push_probability = 0.0;
  EXPECT_EQ(push_displacement(calm), 0.0);
}

// The planning cycle's clearance_preferred: an explicit value is kept, 0
// becomes the robot's push_displacement(), and without pushes it stays 0,
// which turns the cost off (ClfRrtStar::clearance_cost; the planner tests).
TEST(ResolvedPlannerParams, ClearancePreferredFromTheRobotsPushes) {
  SimConfig c;
  c.alip.push_probability = 0.05;
  EXPECT_DOUBLE_EQ(resolved_planner_params(c).clearance_preferred, push_displacement(c.alip));
  EXPECT_NEAR(resolved_planner_params(c).clearance_preferred, 0.174, 0.001);
  c.planner.clearance_preferred = 0.4;
  EXPECT_EQ(resolved_planner_params(c).clearance_preferred, 0.4);
  c.planner.clearance_preferred = 0.0;
  c.alip.push_probability = 0.0;
  EXPECT_EQ(resolved_planner_params(c).clearance_preferred, 0.0);
  EXPECT_EQ(resolved_planner_params(c).ramp_acceleration, c.reactive.max_acceleration);
}

// The wiring: a planning cycle for a robot that declares pushes plans with
// the clearance cost at its push_displacement(), one that declares none
// without it, and round the inner corner of a 2.5 m corridor the first keeps
// more room (the least clearance along each plan, 4 seeds).
TEST(PlanningCycle, DeclaredPushesBuyRoomRoundACorner) {
  const map::GridMap w = test::centred_floor([](Vec2 c) {
    const bool east = std::abs(c.y) < 1.25 && c.x < 1.25;
    const bool south = std::abs(c.x) < 1.25 && c.y < 1.25;
    return !(east || south);
  });
  double room[2] = {0.0, 0.0};
  for (const bool pushed : {false, true}) {
    SimConfig c;
    c.world = &w;
    c.start = {-3.0, 0.0, 0.0};
    c.goals = {{0.0, -3.0}};
    c.map.side = 9.0;
    c.alip.push_probability = pushed ? 0.05 : 0.0;
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      PlanningCycle cycle(c);
      EXPECT_EQ(cycle.planner().params().clearance_preferred, push_displacement(c.alip));
      planning::StopCondition stop;
      stop.max_iterations = 1500;
      CycleRecord record;
      const auto plan = cycle.run(0.0, c.start, c.goals.front(), nullptr, 0, stop, seed, record);
      ASSERT_TRUE(plan != nullptr) << cycle.last_plan().reason;
      double least = std::numeric_limits<double>::infinity();
      for (const Pose2& q : plan->trajectory) {
        least = std::min(least, static_cast<double>(cycle.local_map().clearance_at(q.position())));
      }
      room[pushed ? 1 : 0] += least / 4.0;
    }
  }
  EXPECT_GT(room[1], room[0] + 0.05) << room[1] << " against " << room[0];
}

}  // namespace
}  // namespace clfnav::system
