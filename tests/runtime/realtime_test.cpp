#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <thread>

#include <gtest/gtest.h>

#include <clfnav/runtime/realtime.hpp>
#include <clfnav/system/components.hpp>

#include "support/mission.hpp"

namespace clfnav::runtime {
namespace {

map::GridMap world() {
  return test::box_floor();
}

system::SimConfig config(const map::GridMap& w) {
  system::SimConfig c = test::box_floor_mission(w, 5, 40.0);
  c.clf.k_r2 = 1.0;  // walk briskly: the test runs in wall time
  return c;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

TEST(Realtime, SimulatedRobotReachesTheGoalWithTheLoopsAtTheirRates) {
  const map::GridMap w = world();
  const system::SimConfig c = config(w);
  RealtimeStats stats;
  const system::SimResult r = simulate_realtime(c, {}, stats);
  ASSERT_EQ(r.status, system::RunStatus::kCompleted) << r.reason;
  EXPECT_EQ(r.collisions, 0u);
  EXPECT_GT(r.distance_travelled, 3.0);
  EXPECT_GT(r.cycles.size(), 3u);
  EXPECT_FALSE(r.trajectory.empty());
  // The reactive loop ran at 300 Hz: ticks and periods match the wall time.
  const double expected_ticks = 300.0 * r.sim_time;
  EXPECT_GT(static_cast<double>(r.commands.size()), 0.8 * expected_ticks);
  EXPECT_LT(static_cast<double>(r.commands.size()), 1.05 * expected_ticks + 2.0);
  EXPECT_NEAR(median(stats.tick_period_us.items()), 1e6 / 300.0, 0.2 * 1e6 / 300.0);
  ASSERT_EQ(stats.tick_lateness_us.pushed(), r.reactive_ticks);
  ASSERT_EQ(r.commands.size(), r.reactive_ticks);  // shorter than 2^20 ticks: every one kept
  for (const auto& s : r.commands) ASSERT_TRUE(s.command.is_finite());
  // Planning cycles at 5 Hz, each within its budget (plus map and sub-goal time).
  EXPECT_NEAR(static_cast<double>(r.cycles.size()), 5.0 * r.sim_time, 0.3 * 5.0 * r.sim_time + 2);
  // ... and using it: no convergence stop in real time (lockstep stops after
  // planner_stall_iterations without progress, 40 by default).
  std::vector<double> cycle_ms;
  for (const auto& cycle : r.cycles) cycle_ms.push_back(cycle.wall_ms);
  const double budget_ms = 1e3 * RealtimeOptions{}.planner_budget / c.system.planner_rate;
  EXPECT_GT(median(cycle_ms), 0.9 * budget_ms);
}

TEST(PlanningCycle, HandsOverEveryImprovementWithinTheCycle) {
  const map::GridMap w = world();
  const system::SimConfig c = config(w);
  system::PlanningCycle cycle(c);
  std::vector<std::shared_ptr<const planning::Plan>> improved;
  system::CycleRecord record;
  planning::StopCondition stop;
  stop.max_iterations = 2000;
  const auto plan =
      cycle.run(0.0, c.start, c.goals.front(), nullptr, 0, stop, 3, record,
                [&](std::shared_ptr<const planning::Plan> p) { improved.push_back(std::move(p)); });
  ASSERT_TRUE(plan);
  ASSERT_EQ(plan->status, planning::PlanStatus::kExact);
  ASSERT_GE(improved.size(), 2u);
  for (std::size_t i = 0; i < improved.size(); ++i) {
    EXPECT_EQ(improved[i]->status, planning::PlanStatus::kExact);
    EXPECT_GE(improved[i]->wayposes.size(), 2u);
    EXPECT_TRUE(improved[i]->clearance);                 // ready for the safety filter
    EXPECT_EQ(improved[i]->clearance, plan->clearance);  // one grid per cycle
    if (i > 0) {
      EXPECT_LT(improved[i]->cost, improved[i - 1]->cost);
    }
  }
  EXPECT_EQ(improved.back()->cost, plan->cost);  // the last is the cycle's plan
  // Without a sink the cycle runs as before (same seed, same plan).
  system::PlanningCycle plain(c);
  const auto same = plain.run(0.0, c.start, c.goals.front(), nullptr, 0, stop, 3, record);
  ASSERT_TRUE(same);
  EXPECT_EQ(same->cost, plan->cost);
}

/// A robot that gives a fresh pose until @p silent_after [s], then nothing new.
class FadingRobot final : public RobotLink {
 public:
  FadingRobot(const RunClock& clock, Pose2 pose, double silent_after)
      : clock_(clock), pose_(pose), silent_after_(silent_after) {}
  std::optional<StampedPose> latest_pose() override {
    const double t = clock_.now();
    if (t < 0.0) return std::nullopt;
    return StampedPose{pose_, std::min(t, silent_after_)};
  }
  void send(const reactive::ReactiveOutput& out, double t) override {
    if (out.command.speed() > 0.0 || out.command.yaw_rate != 0.0) last_moving_ = t;
  }
  std::atomic<double> last_moving_{-1.0};

 private:
  RunClock clock_;
  Pose2 pose_;
  double silent_after_;
};

/// The mission of config() for 2 s.
system::SimConfig two_seconds(const map::GridMap& w) {
  system::SimConfig c = config(w);
  c.system.time_limit = 2.0;
  return c;
}

/// The loops of @p c against @p robot on @p clock.
system::SimResult run_against(const system::SimConfig& c, RobotLink& robot, const RunClock& clock,
                              RealtimeStats& stats) {
  const system::TrueWorld truth(*c.world, c.map.terrain, c.robot.footprint_radius);
  return run_realtime(c, truth, robot, clock, {}, stats);
}

TEST(Realtime, SilentRobotGetsStopCommandsWithinThePoseAge) {
  const map::GridMap w = world();
  const system::SimConfig c = two_seconds(w);
  const RunClock clock;
  FadingRobot robot(clock, c.start, 0.8);
  RealtimeStats stats;
  const system::SimResult r = run_against(c, robot, clock, stats);
  EXPECT_EQ(r.status, system::RunStatus::kTimeout);
  // The robot never moved, so every command after the pose went silent is a stop.
  EXPECT_GT(robot.last_moving_.load(), 0.2) << "the loops never commanded motion";
  EXPECT_LT(robot.last_moving_.load(), 0.8 + c.reactive.max_pose_age + 0.02);
  std::size_t stale = 0;
  for (const auto& s : r.commands) {
    if (s.t > 0.8 + c.reactive.max_pose_age + 0.01) {
      ASSERT_EQ(s.behavior, reactive::Behavior::kStop) << "at t = " << s.t;
      ++stale;
    }
  }
  EXPECT_GT(stale, 100u);
}

// Overload: the planner stalls for 1.5 s in its fourth cycle (a test hook),
// longer than max_plan_age. The reactive loop keeps its rate, stops once the
// plan it follows is older than max_plan_age, walks again once a new plan
// comes, and the skipped planning cycles are counted.
TEST(Realtime, AStalledPlannerIsNeverFollowedPastThePlanAge) {
  const map::GridMap w = world();
  system::SimConfig c = config(w);
  c.reactive.max_plan_age = 0.5;
  static constexpr std::size_t kStalled = 3;
  static constexpr double kStall = 1.5;
  RealtimeOptions options;
  options.after_cycle = [](std::size_t cycle) {
    if (cycle == kStalled) std::this_thread::sleep_for(std::chrono::duration<double>(kStall));
  };
  RealtimeStats stats;
  const system::SimResult r = simulate_realtime(c, options, stats);
  ASSERT_EQ(r.status, system::RunStatus::kCompleted) << r.reason;
  EXPECT_EQ(r.collisions, 0u);
  ASSERT_GT(r.cycles.size(), kStalled + 1);
  const double stalled_from = r.cycles[kStalled].t;
  const double resumed_at = r.cycles[kStalled + 1].t;
  EXPECT_GT(resumed_at - stalled_from, kStall);
  // Its plan was handed over before its cycle ended, one period after it began.
  const double stale_from = stalled_from + 1.0 / c.system.planner_rate + c.reactive.max_plan_age;
  std::size_t walking_before = 0, stopped = 0, walking_after = 0;
  for (const auto& s : r.commands) {
    const bool walking = s.behavior != reactive::Behavior::kStop;
    if (s.t < stalled_from && walking) ++walking_before;
    if (s.t > stale_from + 0.01 && s.t < resumed_at) {
      ASSERT_FALSE(walking) << "followed a plan older than max_plan_age at t = " << s.t;
      ++stopped;
    }
    if (s.t > resumed_at + 0.5 && walking) ++walking_after;
  }
  EXPECT_GT(walking_before, 30u) << "the stall must come while the robot walks";
  EXPECT_GT(stopped, 100u) << "stalled from " << stalled_from << " to " << resumed_at << ", "
                           << r.cycles.size() << " cycles";
  EXPECT_GT(walking_after, 30u) << "a new plan puts the robot back on its way";
  // The reactive loop kept its rate meanwhile, and the skipped planning cycles are counted.
  EXPECT_NEAR(median(stats.tick_period_us.items()), 1e6 / 300.0, 0.2 * 1e6 / 300.0);
  EXPECT_GE(stats.planner_skipped_cycles,
            static_cast<std::size_t>(kStall * c.system.planner_rate) - 1);
  // At most the periods between the cycles that ran, less those cycles: a
  // loaded machine (sanitizers, a busy CI) skips some besides the stall, and
  // those count too (the first cycle starts at t = 0, period 0).
  const double period = 1.0 / c.system.planner_rate;
  std::size_t between = 0;
  for (std::size_t i = 0; i + 1 < r.cycles.size(); ++i) {
    const auto a = static_cast<std::size_t>(std::floor(r.cycles[i].t / period));
    const auto b = static_cast<std::size_t>(std::floor(r.cycles[i + 1].t / period));
    if (b > a) between += b - a - 1;
  }
  between += static_cast<std::size_t>(std::floor(r.cycles.front().t / period));
  EXPECT_LE(stats.planner_skipped_cycles, between);
  EXPECT_EQ(loop_timing(stats).planner_skipped_cycles, stats.planner_skipped_cycles);
}

/// A robot whose pose is 90 ms old when it is asked for it and which takes
/// 20 ms to give it: every reactive tick runs late past max_pose_age (0.1 s).
class LateRobot final : public RobotLink {
 public:
  LateRobot(const RunClock& clock, Pose2 pose) : clock_(clock), pose_(pose) {}
  std::optional<StampedPose> latest_pose() override {
    const double t = clock_.now();
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    return StampedPose{pose_, t - 0.09};
  }
  void send(const reactive::ReactiveOutput& out, double /*t*/) override {
    if (out.behavior != reactive::Behavior::kStop) ++walking_;
    if (out.stop_cause == reactive::StopCause::kStalePose) ++stale_;
  }
  std::atomic<std::size_t> walking_{0}, stale_{0};

 private:
  RunClock clock_;
  Pose2 pose_;
};

// A tick that runs late must not send a walking command resting on a pose
// the watchdog would refuse by then: the watchdog passed the pose at the
// tick's start (80 ms old), but by the send it is older than 0.1 s, so a
// stop goes instead, and those stops are counted.
TEST(Realtime, ALateTickSendsAStopInsteadOfWalkingOnAStalePose) {
  const map::GridMap w = world();
  const system::SimConfig c = two_seconds(w);
  const RunClock clock;
  LateRobot robot(clock, c.start);
  RealtimeStats stats;
  const system::SimResult r = run_against(c, robot, clock, stats);
  EXPECT_EQ(r.status, system::RunStatus::kTimeout);
  EXPECT_EQ(robot.walking_.load(), 0u);
  EXPECT_GT(stats.late_stops, 10u) << "the planner must have given plans to walk on";
  EXPECT_GE(robot.stale_.load(), stats.late_stops);
  EXPECT_EQ(loop_timing(stats).late_stops, stats.late_stops);
}

TEST(Realtime, CancelEndsTheRunAndInvalidGoalsAreRefused) {
  const map::GridMap w = world();
  system::SimConfig c = config(w);
  std::atomic<bool> cancel{true};
  RealtimeOptions options;
  options.cancel = &cancel;
  RealtimeStats stats;
  const system::SimResult r = simulate_realtime(c, options, stats);
  EXPECT_EQ(r.status, system::RunStatus::kCancelled);
  EXPECT_LT(r.sim_time, 1.0);
  c.goals = {{3.7, 4.0}};  // inside the box
  EXPECT_EQ(simulate_realtime(c, {}, stats).status, system::RunStatus::kInvalid);
  options.planner_budget = 1.5;
  EXPECT_THROW((void)simulate_realtime(config(w), options, stats), ParameterError);
}

// Movers are simulated in lockstep runs only: a real-time run refuses them
// with a clear error instead of ignoring them.
TEST(Realtime, RefusesMovers) {
  const map::GridMap w = test::box_floor();
  system::SimConfig c = test::box_floor_mission(w, 5, 10.0);
  worlds::MoverSpec m;
  m.waypoints = {{1.0, 1.0}, {2.0, 1.0}};
  c.movers = {m};
  RealtimeStats stats;
  try {
    (void)simulate_realtime(c, {}, stats);
    FAIL() << "a real-time run took movers";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("lockstep runs only"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace clfnav::runtime
