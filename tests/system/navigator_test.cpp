#include <condition_variable>
#include <mutex>
#include <optional>
#include <thread>

#include <gtest/gtest.h>

#include <clfnav/system/navigator.hpp>
#include <clfnav/system/simulated_biped.hpp>

#include "support/mission.hpp"

namespace clfnav::system {
namespace {

map::GridMap world() {
  return test::box_floor();
}

SimConfig config(const map::GridMap& w) {
  return test::box_floor_mission(w, 11, 60.0);
}

planning::StopCondition budget(const SimConfig& c) {
  planning::StopCondition stop = c.system.cycle_stop();
  stop.max_iterations = c.system.planner_iterations;
  return stop;
}

constexpr double kTick = 1.0 / 300.0;
constexpr int kTicksPerCycle = 60;  // 5 Hz planning, 300 Hz reactive

/// A mission on the small floor and the simulated biped that walks it.
class NavigatorRun : public ::testing::Test {
 protected:
  const map::GridMap w = world();
  const SimConfig c = config(w);
  const TrueWorld truth{w, c.map.terrain, c.robot.footprint_radius};
  SimulatedBiped robot{c, truth};
};

// The lockstep scheduler's way: both steps on one thread and one clock, the
// plan handed over at once.
TEST_F(NavigatorRun, DrivesAMissionFromOneThread) {
  Navigator navigator(c, RunMode::kLockstep);
  ASSERT_EQ(navigator.goals().size(), 1u);
  BodyCommand command;
  std::size_t plans = 0;
  for (int k = 0; !navigator.done() && k * kTick <= c.system.time_limit; ++k) {
    const double t = k * kTick;
    const Pose2 pose = robot.walk(t, command);
    if (k % kTicksPerCycle == 0) {
      PlanStep step = navigator.plan(t, pose, navigator.reactive_state(), budget(c));
      if (step.plan) {
        ++plans;
        EXPECT_EQ(navigator.take_plan(step.plan, t) == nullptr, plans == 1);
        EXPECT_EQ(navigator.following(), step.plan);
      }
      navigator.field_measure(step.cycle);
    }
    command = navigator.react(t, pose, t, pose.position()).command;
    robot.measure(pose);
  }
  ASSERT_TRUE(navigator.done());
  EXPECT_EQ(navigator.status(), RunStatus::kCompleted);
  const SimResult r = navigator.finish();
  EXPECT_EQ(r.status, RunStatus::kCompleted) << r.reason;
  EXPECT_TRUE(r.reason.empty());
  EXPECT_TRUE(r.mission_completed);
  EXPECT_EQ(r.goals_reached, 1u);
  EXPECT_EQ(r.mode, RunMode::kLockstep);
  EXPECT_GT(plans, 2u);
  EXPECT_EQ(r.commands.size(), static_cast<std::size_t>(std::lround(r.sim_time / kTick)) + 1);
  EXPECT_TRUE(r.last_plan);
  EXPECT_TRUE(r.memory);               // the global layer's record, collected at the end
  EXPECT_FALSE(r.true_path_measured);  // the scheduler's robot adds that
}

// The real-time scheduler's way: the plan step on a thread of its own,
// running while the react steps go on; what crosses between them (the
// ReactiveState one way, the PlanStep the other) under the scheduler's lock.
TEST_F(NavigatorRun, DrivesAMissionFromTwoThreads) {
  Navigator navigator(c, RunMode::kRealtime);
  std::mutex mutex;
  std::condition_variable wake;
  struct Request {
    double t;
    Pose2 pose;
    ReactiveState state;
  };
  std::optional<Request> request;
  std::optional<PlanStep> result;
  bool quit = false;
  std::thread planner([&] {
    std::unique_lock<std::mutex> lock(mutex);
    while (true) {
      wake.wait(lock, [&] { return request.has_value() || quit; });
      if (quit) return;
      const Request job = *std::exchange(request, std::nullopt);
      lock.unlock();
      PlanStep step = navigator.plan(job.t, job.pose, job.state, budget(c));
      lock.lock();
      result = std::move(step);
      wake.notify_all();
    }
  });
  BodyCommand command;
  for (int k = 0; !navigator.done() && k * kTick <= c.system.time_limit; ++k) {
    const double t = k * kTick;
    const Pose2 pose = robot.walk(t, command);
    if (k % kTicksPerCycle == 0) {
      const std::lock_guard<std::mutex> lock(mutex);
      request = Request{t, pose, navigator.reactive_state()};
      wake.notify_all();
    }
    // The react steps in between run while the planner plans; the plan
    // comes half a cycle later.
    if (k % kTicksPerCycle == kTicksPerCycle / 2) {
      std::unique_lock<std::mutex> lock(mutex);
      wake.wait(lock, [&] { return result.has_value(); });
      if (result->plan) (void)navigator.take_plan(std::move(result->plan), t);
      navigator.field_measure(result->cycle);
      result.reset();
    }
    command = navigator.react(t, pose, t, pose.position()).command;
    navigator.tick_took(1.0);
  }
  {
    const std::lock_guard<std::mutex> lock(mutex);
    quit = true;
    wake.notify_all();
  }
  planner.join();
  const SimResult r = navigator.finish();
  EXPECT_EQ(r.status, RunStatus::kCompleted) << r.reason;
  EXPECT_EQ(r.mode, RunMode::kRealtime);
  EXPECT_GT(r.cycles.size(), 2u);
  EXPECT_EQ(r.tick_us.size(), r.commands.size());
}

TEST(Navigator, TheSchedulerEndsARunWithAReason) {
  const map::GridMap w = world();
  const SimConfig c = config(w);
  {
    Navigator navigator(c, RunMode::kRealtime);
    (void)navigator.react(0.0, c.start, 0.0, c.start.position());
    EXPECT_FALSE(navigator.done());
    navigator.stop(RunStatus::kCancelled);
    navigator.stop(RunStatus::kTimeout);  // the first stop stands
    EXPECT_EQ(navigator.status(), RunStatus::kCancelled);
    const SimResult r = navigator.finish();
    EXPECT_EQ(r.status, RunStatus::kCancelled);
    EXPECT_EQ(r.reason, "the run was cancelled");
    EXPECT_FALSE(r.mission_completed);
  }
  {
    // Not ended by the mission nor the scheduler: the time limit passed.
    Navigator navigator(c, RunMode::kLockstep);
    (void)navigator.react(0.0, c.start, 0.0, c.start.position());
    const SimResult r = navigator.finish();
    EXPECT_EQ(r.status, RunStatus::kTimeout);
    EXPECT_EQ(r.reason, "simulated-time limit of 60 s reached with 0 of 1 goals");
  }
  EXPECT_EQ(stop_reason(RunStatus::kTimeout, 2.5, 1, 3, RunMode::kRealtime),
            "time limit of 2.5 s reached with 1 of 3 goals");
  EXPECT_EQ(stop_reason(RunStatus::kCompleted, 2.5, 3, 3, RunMode::kRealtime), "");
  const SimResult invalid = invalid_run("start lies outside the world", RunMode::kRealtime);
  EXPECT_EQ(invalid.status, RunStatus::kInvalid);
  EXPECT_EQ(invalid.mode, RunMode::kRealtime);
  EXPECT_EQ(invalid.reason, "start lies outside the world");
}

// Without a position (no fresh pose) the mission does not move on, and the
// robot counts as at the goal for walk-and-stop.
TEST(Navigator, AReactStepWithoutAPositionLeavesTheMissionAlone) {
  const map::GridMap w = world();
  SimConfig c = config(w);
  c.system.no_progress_time = 0.5;
  Navigator navigator(c, RunMode::kRealtime);
  for (int k = 0; k < 600; ++k) (void)navigator.react(k * kTick, c.start, -1e9, std::nullopt);
  EXPECT_FALSE(navigator.done());  // no progress measured without a position
  for (int k = 600; k < 1200 && !navigator.done(); ++k)
    (void)navigator.react(k * kTick, c.start, k * kTick, c.start.position());
  EXPECT_EQ(navigator.status(), RunStatus::kFailed);
  const SimResult r = navigator.finish();
  // The watchdog's clocks start at the first position (t = 2 s), not at 0.
  EXPECT_NE(r.reason.find("no progress"), std::string::npos) << r.reason;
  EXPECT_GE(r.sim_time, 2.5);
  EXPECT_EQ(r.stop_and_go_events, 0u);
}

}  // namespace
}  // namespace clfnav::system
