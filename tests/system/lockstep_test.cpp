#include <cstdint>
#include <cstring>

#include <gtest/gtest.h>

#include <clfnav/system/lockstep.hpp>
#include <clfnav/worlds/worlds.hpp>

#include "support/floor_world.hpp"
#include "support/mission.hpp"

namespace clfnav::system {
namespace {

/// 14 x 10 m flat floor with a box between start and goal.
map::GridMap world() {
  return test::floor_world(14.0, 10.0, test::Box{5.0, 6.0, 3.5, 6.5});
}

SimConfig config(const map::GridMap& w) {
  return test::mission(w, {2.0, 5.0, 0.0}, {11.0, 5.0}, 3, 200.0);
}

TEST(Lockstep, ReachesTheGoalAroundTheBoxWithoutCollisions) {
  const map::GridMap w = world();
  const SimResult r = run_lockstep(config(w));
  EXPECT_EQ(r.status, RunStatus::kCompleted) << r.reason;
  EXPECT_TRUE(r.reached_goal);
  EXPECT_EQ(r.collisions, 0u);
  EXPECT_GT(r.min_clearance, 0.0);
  EXPECT_GT(r.distance_travelled, 9.0);
  EXPECT_GT(r.cycles.size(), 10u);
  // 300 Hz ticks and 5 Hz planning cycles on one clock: 60 ticks per cycle.
  EXPECT_NEAR(static_cast<double>(r.commands.size()), 60.0 * static_cast<double>(r.cycles.size()),
              60.0);
  for (const auto& c : r.commands) ASSERT_TRUE(c.command.is_finite());
}

TEST(Lockstep, ConvergedCyclesEndEarly) {
  const map::GridMap w = world();
  SimConfig c = config(w);
  const SimResult converging = run_lockstep(c);
  c.system.planner_stall_iterations = 0;
  const SimResult full = run_lockstep(c);
  ASSERT_EQ(converging.status, RunStatus::kCompleted) << converging.reason;
  ASSERT_EQ(full.status, RunStatus::kCompleted) << full.reason;
  const auto total = [](const SimResult& r) {
    std::size_t n = 0;
    for (const CycleRecord& cycle : r.cycles) {
      EXPECT_LE(cycle.iterations, 150u);
      n += cycle.iterations;
    }
    return static_cast<double>(n) / static_cast<double>(r.cycles.size());
  };
  // Without the convergence stop every solved cycle runs all 150.
  EXPECT_GT(total(full), 140.0);
  EXPECT_LT(total(converging), 0.6 * total(full));
  EXPECT_EQ(converging.collisions, 0u);
  SystemParams bad;
  bad.planner_stall_fraction = 1.0;
  EXPECT_NE(bad.validate()->find("system.planner_stall_fraction = 1"), std::string::npos);
}

/// FNV-1a over the bits of everything a run records: the true trajectory,
/// every command with its behaviour and waypose, every cycle (pose, goal,
/// status, iterations) and the last plan's wayposes.
std::uint64_t run_hash(const SimResult& r) {
  std::uint64_t h = 1469598103934665603ull;
  const auto mix = [&h](double v) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &v, sizeof bits);
    for (int k = 0; k < 8; ++k) {
      h ^= (bits >> (8 * k)) & 0xffu;
      h *= 1099511628211ull;
    }
  };
  for (const TrajectorySample& s : r.trajectory) {
    for (double v : {s.t, s.pose.x, s.pose.y, s.pose.theta, s.planner_goal.x, s.planner_goal.y})
      mix(v);
  }
  for (const CommandSample& c : r.commands) {
    for (double v : {c.t, c.command.v_x, c.command.v_y, c.command.yaw_rate,
                     static_cast<double>(c.behavior), static_cast<double>(c.waypose_index)})
      mix(v);
  }
  for (const CycleRecord& c : r.cycles) {
    for (double v : {c.t, c.pose.x, c.pose.y, c.pose.theta, c.goal.x, c.goal.y,
                     static_cast<double>(c.status), static_cast<double>(c.iterations)})
      mix(v);
  }
  if (r.last_plan) {
    for (const Pose2& q : r.last_plan->wayposes) {
      for (double v : {q.x, q.y, q.theta}) mix(v);
    }
  }
  return h;
}

// Determinism: the same seed gives the same run, bit for bit (trajectory,
// commands, cycles, plans); another seed gives another.
TEST(Lockstep, SameSeedSameRun) {
  const map::GridMap w = world();
  SimConfig c = config(w);
  c.system.pose_noise = 0.01;  // the seed drives the noise too
  const SimResult a = run_lockstep(c);
  const SimResult b = run_lockstep(c);
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  ASSERT_EQ(a.commands.size(), b.commands.size());
  ASSERT_EQ(a.cycles.size(), b.cycles.size());
  EXPECT_EQ(run_hash(a), run_hash(b));
  EXPECT_EQ(a.sim_time, b.sim_time);
  c.seed = 4;
  EXPECT_NE(run_hash(run_lockstep(c)), run_hash(a));
}

TEST(Lockstep, InvalidStartOrGoalEndsWithAReason) {
  const map::GridMap w = world();
  SimConfig c = config(w);
  c.start = {5.5, 5.0, 0.0};  // inside the box
  const SimResult r = run_lockstep(c);
  EXPECT_EQ(r.status, RunStatus::kInvalid);
  EXPECT_NE(r.reason.find("in collision"), std::string::npos);
  c = config(w);
  c.goals = {{50.0, 5.0}};
  EXPECT_NE(run_lockstep(c).reason.find("outside the world"), std::string::npos);
}

// Pose-estimate noise, foot-placement noise, step-time jitter and pushes:
// the mission still completes without collisions (seeded, so reproducible).
TEST(Lockstep, CompletesUnderNoiseJitterAndPushes) {
  const map::GridMap w = world();
  SimConfig c = config(w);
  c.system.pose_noise = 0.02;
  c.alip.foot_placement_noise = 0.01;
  c.alip.step_time_jitter = 0.03;
  c.alip.push_probability = 0.05;
  c.alip.push_speed = 0.3;
  for (std::uint64_t seed : {3u, 4u, 5u}) {
    c.seed = seed;
    const SimResult r = run_lockstep(c);
    EXPECT_EQ(r.status, RunStatus::kCompleted) << "seed " << seed << ": " << r.reason;
    EXPECT_EQ(r.collisions, 0u) << "seed " << seed;
  }
}

TEST(Lockstep, UnreachableGoalFailsWithinTheTimeLimit) {
  map::GridMap w = world();
  const map::LayerId o = w.layer_id(map::layers::kObstacle);
  const map::GridGeometry& g = w.geometry();
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const double r = (g.center({x, y}) - Vec2{11.0, 5.0}).norm();
      if (r > 1.0 && r < 1.3) w.at(o, {x, y}) = 1.0f;  // a closed ring around the goal
    }
  }
  SimConfig c = config(w);
  c.system.no_progress_time = 15.0;
  const SimResult r = run_lockstep(c);
  EXPECT_NE(r.status, RunStatus::kCompleted);
  EXPECT_FALSE(r.reason.empty());
  EXPECT_EQ(r.collisions, 0u);
}

}  // namespace
}  // namespace clfnav::system

namespace clfnav::system {
namespace {

// Turn left at every intersection of the four blocks: left at the T, left at
// the central cross, left at the far T, round the corner and back (the
// checkpoints only tell when the loop is complete).
TEST(Lockstep, TurnLeftMissionLoopsAroundABlock) {
  const worlds::World w = worlds::four_block_loop({}, {}, 0);
  SimConfig c = test::sim_config(w.map, {-10.0, 0.0, 0.0},
                                 {{-7.0, 4.5}, {-14.0, 4.5}, {-14.0, 0.0}, {-10.0, 0.0}});
  c.turning = Turning::kLeft;
  c.map.side = 9.0;
  c.map.terrain.max_elevation = w.recommended_max_elevation;
  c.system.time_limit = 600.0;
  c.seed = 35;
  const SimResult r = run_lockstep(c);
  EXPECT_EQ(r.status, RunStatus::kCompleted) << r.reason;
  EXPECT_EQ(r.goals_reached, 4u);
  EXPECT_EQ(r.collisions, 0u);
  EXPECT_GE(r.turns.size(), 3u);
}

}  // namespace
}  // namespace clfnav::system
