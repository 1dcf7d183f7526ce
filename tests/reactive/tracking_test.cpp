// What is planned is what is walked (issue 12, item 2): plans of the
// CLF-RRT* tracked by the reactive controller on the kinematic robot (300 Hz
// ticks, exact integration of each held command) stay on the plan's dense
// trajectory.
#include <cmath>
#include <memory>

#include <gtest/gtest.h>

#include <clfnav/clf/rollout.hpp>
#include <clfnav/core/angle.hpp>
#include <clfnav/core/kinematics.hpp>
#include <clfnav/core/pose.hpp>
#include <clfnav/core/random.hpp>
#include <clfnav/map/local_map.hpp>
#include <clfnav/planning/planner.hpp>
#include <clfnav/reactive/controller.hpp>

#include "support/floor_world.hpp"

namespace clfnav::reactive {
namespace {

/// The planner tests' floor: a wall segment and a box.
map::GridMap scene() {
  return test::centred_floor([](Vec2 c) {
    const bool in_wall = c.x > -0.2 && c.x < 0.2 && c.y > -2.0 && c.y < 2.5;
    const bool in_box = c.x > 1.5 && c.x < 2.2 && c.y > -3.0 && c.y < -2.2;
    return in_wall || in_box;
  });
}

/// Walks @p plan with the controller's @p params on the kinematic robot from
/// @p start (300 Hz ticks, exact integration of each held command) until it
/// arrives or @p seconds pass; returns the largest distance to the plan's
/// dense trajectory, and in @p arrived whether it arrived.
double walk(const ReactiveParams& params, const std::shared_ptr<const planning::Plan>& plan,
            const Pose2& start, int seconds, bool& arrived) {
  ReactiveController controller(params, clf::ClfParams{}, RobotParams{});
  Pose2 pose = start;
  double t = 0.0;
  double worst = 0.0;
  arrived = false;
  for (int k = 0; k < 300 * seconds; ++k) {
    const ReactiveOutput out = controller.tick(pose, t, t, plan, t);
    if (out.stop_cause == StopCause::kArrived) {
      arrived = true;
      break;
    }
    pose = integrate_constant_command(pose, out.command, 1.0 / 300.0);
    t += 1.0 / 300.0;
    worst = std::max(worst, distance_to_path(plan->trajectory, pose.position()));
  }
  return worst;
}

/// The largest distance of the kinematic robot, tracking CLF-RRT* plans made
/// with @p planner_params with the controller's @p params from rest (10 seeds, starts facing 0.1-1
/// rad off the goal), to each plan's dense trajectory.
double farthest_from_the_plan(const ReactiveParams& params,
                              const planning::PlannerParams& planner_params) {
  const map::GridMap global = scene();
  const map::LocalMap local =
      map::LocalMapBuilder(map::LocalMapParams{}).build(global, {0.0, 0.0, 0.0});
  double worst = 0.0;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    planning::ClfRrtStar planner(planner_params, clf::ClfParams{}, RobotParams{});
    const Pose2 start{-3.0, 0.5 * static_cast<double>(seed % 3), 0.1 * static_cast<double>(seed)};
    EXPECT_EQ(planner.reset(local, start, {3.0, 0.5}, seed), planning::PlanStatus::kReady);
    planning::StopCondition stop;
    stop.max_iterations = 1500;
    const auto plan = std::make_shared<const planning::Plan>(planner.solve(stop));
    EXPECT_EQ(plan->status, planning::PlanStatus::kExact);
    EXPECT_EQ(plan->waypose_samples.size(), plan->wayposes.size());
    bool arrived = false;
    worst = std::max(worst, walk(params, plan, start, 120, arrived));
    EXPECT_TRUE(arrived) << "seed " << seed;
  }
  return worst;
}

// Measured (issue 12, item 2, which asks for 0.1 m). The defaults: Steer
// rolls out the reactive loop's cruise, ramp and walking turn into view
// (planner.model_reactive) and the waypose tolerance is 0.05 m: 0.059 m.
// With Steer's CLF alone and the same tolerance, 0.192 m: the ramp rounds
// every corner of the plan; the CLF alone with 0.4 m (the defaults before,
// which turn early and cut corners): 0.263 m. Without the ramp on either
// side (the CLF alone), 0.045 m.
TEST(Tracking, TheKinematicRobotWalksThePlannedTrajectory) {
  const ReactiveParams defaults;
  ASSERT_TRUE(planning::PlannerParams{}.model_reactive);
  EXPECT_LE(farthest_from_the_plan(defaults, planning::PlannerParams{}), 0.1);
  planning::PlannerParams law;
  law.model_reactive = false;
  EXPECT_GT(farthest_from_the_plan(defaults, law), 0.15);
  ReactiveParams early = defaults;
  early.waypose_tolerance = 0.4;
  EXPECT_GT(farthest_from_the_plan(early, law), 0.2);
  ReactiveParams no_ramp = defaults;
  no_ramp.max_acceleration = 0.0;
  no_ramp.max_yaw_acceleration = 0.0;
  planning::PlannerParams plain = law;
  plain.ramp_acceleration = 0.0;
  plain.ramp_yaw_acceleration = 0.0;
  EXPECT_LE(farthest_from_the_plan(no_ramp, plain), 0.06);
}

// One motion model (issue 12, item 2): Steer's rollout of an edge chain,
// each edge starting from the command the one before ends with, is what the
// reactive controller walks on the kinematic robot along it (300 Hz ticks,
// its ramp, the walking turn into view, wayposes passed by progress), from
// random starts towards random targets ahead, aside and behind.
TEST(Tracking, SteerRollsOutWhatTheReactiveLoopWalks) {
  planning::PlannerParams modelled;
  modelled.model_reactive = true;
  const planning::ClfRrtStar planner(modelled, clf::ClfParams{}, RobotParams{});
  clf::RolloutParams steer = planner.steer_params();
  ASSERT_TRUE(steer.shaped());
  ASSERT_GT(steer.turn_speed, 0.0);
  Rng rng(1216);
  double worst = 0.0;
  std::size_t turns = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const Pose2 start{0.0, 0.0, rng.uniform(-kPi, kPi)};
    std::vector<Vec2> targets;
    Vec2 at = start.position();
    for (int k = 0; k < 3; ++k) {
      const double bearing = rng.uniform(-kPi, kPi);
      const double r = rng.uniform(0.8, 2.5);
      at = at + Vec2{r * std::cos(bearing), r * std::sin(bearing)};
      targets.push_back(at);
    }
    auto plan = std::make_shared<planning::Plan>();
    plan->status = planning::PlanStatus::kExact;
    plan->continues_for = 100.0;  // a sub-goal: the robot walks on at cruise speed
    plan->wayposes.push_back(start);
    plan->trajectory.push_back(start);
    plan->waypose_samples.push_back(0);
    Pose2 from = start;
    steer.initial_command = {};
    for (const Vec2& target : targets) {
      steer.max_length = 20.0;
      const clf::Rollout r = clf::rollout(from, target, clf::ClfParams{}, steer);
      ASSERT_EQ(r.end, clf::RolloutEnd::kReachedTarget) << "trial " << trial;
      for (std::size_t i = 1; i < r.samples.size(); ++i) {
        plan->trajectory.push_back(r.samples[i].pose);
        turns += r.samples[i - 1].turning ? 1 : 0;
      }
      from = r.end_pose();
      plan->wayposes.push_back(from);
      plan->waypose_samples.push_back(plan->trajectory.size() - 1);
      steer.initial_command = r.final_command;
    }
    ReactiveParams params;
    params.waypose_tolerance = 0.05;
    bool arrived = false;
    worst = std::max(worst, walk(params, plan, start, 60, arrived));
    EXPECT_TRUE(arrived) << "trial " << trial;
  }
  EXPECT_GT(turns, 40u);  // walking turns into view are exercised
  // Measured: 0.052 m, on edges of up to 2.5 m walked sideways at the
  // lateral limit (300 Hz ticks against held steps of at most 0.1 m and
  // 0.2 rad; the walking turn in closed form once the ramp holds it).
  // Steer's CLF alone: 0.36 m.
  EXPECT_LE(worst, 0.08);
}

}  // namespace
}  // namespace clfnav::reactive
