#include <cmath>
#include <memory>

#include <gtest/gtest.h>

#include <clfnav/core/angle.hpp>
#include <clfnav/core/kinematics.hpp>
#include <clfnav/core/random.hpp>
#include <clfnav/reactive/controller.hpp>

namespace clfnav::reactive {
namespace {

std::shared_ptr<const planning::Plan> plan_of(std::vector<Pose2> wayposes) {
  auto p = std::make_shared<planning::Plan>();
  p->status = planning::PlanStatus::kExact;
  p->wayposes = std::move(wayposes);
  p->goal = p->wayposes.back().position();
  return p;
}

ReactiveController controller() {
  return {ReactiveParams{}, clf::ClfParams{}, RobotParams{}};
}

TEST(ReactiveParams, Validation) {
  ReactiveParams p;
  EXPECT_FALSE(p.validate());
  p.max_pose_age = 0.0;
  EXPECT_NE(p.validate()->find("reactive.max_pose_age = 0"), std::string::npos);
  EXPECT_THROW((ReactiveController{p, clf::ClfParams{}, RobotParams{}}), ParameterError);
}

TEST(Saturation, ScalesTheWholeCommandOnlyWhenALimitIsExceeded) {
  const ReactiveController c = controller();
  const BodyCommand small{0.3, 0.1, 0.2};
  EXPECT_EQ(c.saturate(small), small);
  const BodyCommand big{1.4, 0.1, 0.2};  // v_x twice its 0.7 m/s limit
  const BodyCommand s = c.saturate(big);
  EXPECT_NEAR(s.v_x, 0.7, 1e-12);
  EXPECT_NEAR(s.v_y, 0.05, 1e-12);
  EXPECT_NEAR(s.yaw_rate, 0.1, 1e-12);
  const BodyCommand lateral = c.saturate({0.1, -0.6, 0.0});  // three times 0.2 m/s
  EXPECT_NEAR(lateral.v_y, -0.2, 1e-12);
  EXPECT_NEAR(lateral.v_x, 0.1 / 3.0, 1e-12);
  EXPECT_EQ(c.saturate({NAN, 0.0, 0.0}), BodyCommand{});
}

TEST(Controller, WatchdogStopsOnStalePoseMissingOrStalePlan) {
  ReactiveController c = controller();
  const auto plan = plan_of({{0, 0, 0}, {2, 0, 0}});
  EXPECT_EQ(c.tick({0, 0, 0}, 0.0, 0.5, plan, 0.0).stop_cause, StopCause::kStalePose);
  EXPECT_EQ(c.tick({0, 0, 0}, 1.0, 1.0, nullptr, 0.0).stop_cause, StopCause::kNoPlan);
  EXPECT_EQ(c.tick({0, 0, 0}, 10.0, 10.0, plan, 0.0).stop_cause, StopCause::kStalePlan);
  const ReactiveOutput nan = c.tick({NAN, 0, 0}, 1.0, 1.0, plan, 1.0);
  EXPECT_EQ(nan.stop_cause, StopCause::kInvalidPose);
  EXPECT_EQ(nan.command, BodyCommand{});
  const ReactiveOutput ok = c.tick({0, 0, 0}, 1.0, 1.0, plan, 1.0);
  EXPECT_EQ(ok.behavior, Behavior::kWalk);
  EXPECT_GT(ok.command.v_x, 0.0);
}

// Outside the field of view the robot turns into it, walking straight at
// the target at turn_walk_speed meanwhile (0: the paper's turn in place).
TEST(Controller, TurnsIntoViewTowardsATargetToTheSideThenWalks) {
  for (const double walk : {0.2, 0.0}) {
    RobotParams robot;
    robot.turn_walk_speed = walk;
    ReactiveController c(ReactiveParams{}, clf::ClfParams{}, robot);
    const auto plan = plan_of({{0, 0, 0}, {0.0, 3.0, 0}});  // target to the left, delta = +90 deg
    Pose2 pose{0, 0, 0};
    ReactiveOutput out = c.tick(pose, 0.0, 0.0, plan, 0.0);
    ASSERT_EQ(out.behavior, Behavior::kTurnInPlace);
    EXPECT_NEAR(out.command.v_x, 0.0, 1e-12);
    EXPECT_GT(out.command.yaw_rate, 0.0);  // counter-clockwise, towards the target
    // The ramp moves the command straight towards the law's: the
    // translation keeps the ratio walk : turn rate.
    EXPECT_NEAR(out.command.v_y * robot.turn_in_place_rate, walk * out.command.yaw_rate, 1e-12);
    // Integrate the turn until it walks: on the line to the target.
    double t = 0.0;
    while (out.behavior == Behavior::kTurnInPlace && t < 20.0) {
      pose = integrate_constant_command(pose, out.command, 1.0 / 300.0);
      t += 1.0 / 300.0;
      out = c.tick(pose, t, t, plan, t);
      ASSERT_NEAR(pose.x, 0.0, 2e-3) << "walk " << walk << " t " << t;
    }
    ASSERT_EQ(out.behavior, Behavior::kWalk);
    if (walk > 0.0) {
      EXPECT_GT(pose.y, 0.5 * walk * t);  // it walked while it turned
    } else {
      EXPECT_EQ(pose.position(), (Vec2{0.0, 0.0}));
    }
    // It walks once |delta| is inside the FoV by the hysteresis, less the
    // angle the ramp still turns while it brakes the yaw rate w: w^2 / (2 a).
    const double delta = clf::polar_state(pose, {0.0, 3.0}).delta;
    const double w = robot.turn_in_place_rate;
    const double braking = w * w / (2.0 * ReactiveParams{}.max_yaw_acceleration);
    const double inside = clf::fov_half_angle(clf::ClfParams{}) - clf::ClfParams{}.fov_hysteresis;
    EXPECT_LT(std::abs(delta), inside + braking + 0.01) << "walk " << walk;
    EXPECT_GT(std::abs(delta), inside + braking - 0.01) << "walk " << walk;
  }
}

// The closed loop under 300 Hz ticks with the robot's true kinematics
// reaches the last waypose through every intermediate one, within limits.
/// Closed loop with every tracker and speed law: visits the wayposes in
/// order, within the limits, and arrives.
class ClosedLoop : public ::testing::TestWithParam<std::pair<Tracker, SpeedRange>> {};

TEST_P(ClosedLoop, VisitsTheWayposesAndArrives) {
  ReactiveParams params;
  params.tracker = GetParam().first;
  params.speed_range = GetParam().second;
  ReactiveController c(params, clf::ClfParams{}, RobotParams{});
  const auto plan = plan_of({{0, 0, 0}, {2.0, 0.5, 0}, {3.5, 2.0, 0}, {3.0, 4.0, 0}});
  Pose2 pose{0, 0, 0.2};
  const RobotParams limits;
  std::size_t last_index = 1;
  double t = 0.0;
  ReactiveOutput out;
  for (int k = 0; k < 300 * 120; ++k) {
    out = c.tick(pose, t, t, plan, t);  // a planner republishing every cycle
    ASSERT_TRUE(out.command.is_finite());
    ASSERT_LE(std::abs(out.command.v_x), limits.max_forward_speed + 1e-12);
    ASSERT_LE(std::abs(out.command.v_y), limits.max_lateral_speed + 1e-12);
    ASSERT_LE(std::abs(out.command.yaw_rate), limits.max_yaw_rate + 1e-12);
    if (params.tracker == Tracker::kPurePursuit) {
      ASSERT_EQ(out.command.v_y, 0.0);  // pure pursuit steers a unicycle
    }
    ASSERT_GE(out.waypose_index, last_index);  // never goes back
    last_index = out.waypose_index;
    if (out.stop_cause == StopCause::kArrived) break;
    pose = integrate_constant_command(pose, out.command, 1.0 / 300.0);
    t += 1.0 / 300.0;
  }
  EXPECT_EQ(out.stop_cause, StopCause::kArrived);
  EXPECT_LE((pose.position() - Vec2{3.0, 4.0}).norm(), ReactiveParams{}.goal_tolerance);
  EXPECT_EQ(out.waypose_index, 3u);
}

INSTANTIATE_TEST_SUITE_P(TrackersAndSpeedLaws, ClosedLoop,
                         ::testing::Values(std::pair{Tracker::kClf, SpeedRange::kBraking},
                                           std::pair{Tracker::kClf, SpeedRange::kRemainingPath},
                                           std::pair{Tracker::kClf, SpeedRange::kWaypose},
                                           std::pair{Tracker::kPurePursuit,
                                                     SpeedRange::kRemainingPath}),
                         [](const auto& param_info) {
                           return std::string(to_string(param_info.param.first)) + "_" +
                                  std::string(to_string(param_info.param.second));
                         });

/// Largest change of v_x between consecutive 300 Hz ticks along a straight
/// 8 m plan with a waypose every metre, over its first 6 m.
double largest_speed_step(SpeedRange range, double continues_for) {
  ReactiveParams params;
  params.speed_range = range;
  params.max_acceleration = 0.0;  // the law itself, without the command ramp
  params.max_yaw_acceleration = 0.0;
  ReactiveController c(params, clf::ClfParams{}, RobotParams{});
  std::vector<Pose2> w;
  for (int i = 0; i <= 8; ++i) w.push_back({static_cast<double>(i), 0.0, 0.0});
  auto plan = std::make_shared<planning::Plan>(*plan_of(w));
  plan->continues_for = continues_for;
  const std::shared_ptr<const planning::Plan> fixed = plan;
  Pose2 pose{0, 0, 0};
  double t = 0.0, previous = NAN, step = 0.0;
  while (pose.x < 6.0) {
    const ReactiveOutput out = c.tick(pose, t, t, fixed, t);
    if (!std::isnan(previous)) step = std::max(step, std::abs(out.command.v_x - previous));
    previous = out.command.v_x;
    pose = integrate_constant_command(pose, out.command, 1.0 / 300.0);
    t += 1.0 / 300.0;
  }
  return step;
}

TEST(Controller, RemainingPathSpeedHasNoSawToothAtWayposes) {
  // The law as printed slows towards every waypose and jumps at the switch
  // (r goes from the 0.4 m tolerance to 1.4 m: v_r from 0.074 to 0.22 m/s).
  EXPECT_GT(largest_speed_step(SpeedRange::kWaypose, 0.0), 0.1);
  // From the path left, r changes by at most the triangle-inequality slack
  // at a switch, so v_x changes little, with or without a path beyond.
  EXPECT_LT(largest_speed_step(SpeedRange::kRemainingPath, 0.0), 0.01);
  EXPECT_LT(largest_speed_step(SpeedRange::kRemainingPath, 20.0), 0.01);
  EXPECT_LT(largest_speed_step(SpeedRange::kBraking, 0.0), 0.01);
}

TEST(Controller, RampLimitsCommandChangesButNeverDelaysAStop) {
  ReactiveParams params;
  params.max_acceleration = 1.0;
  params.max_yaw_acceleration = 2.0;
  ReactiveController c(params, clf::ClfParams{}, RobotParams{});
  // A zig-zag plan: the target jumps sideways at every switch.
  const auto plan = plan_of({{0, 0, 0}, {1.0, 0.6, 0}, {2.0, -0.6, 0}, {3.0, 0.6, 0}, {4.0, 0, 0}});
  const double dt = 1.0 / 300.0;
  Pose2 pose{0, 0, 0};
  BodyCommand previous{};
  double t = 0.0;
  ReactiveOutput out;
  for (int k = 0; k < 300 * 60; ++k, t += dt) {
    out = c.tick(pose, t, t, plan, t);
    if (out.stop_cause == StopCause::kArrived) break;
    ASSERT_LE(std::abs(out.command.v_x - previous.v_x), 1.0 * dt + 1e-12) << "tick " << k;
    ASSERT_LE(std::abs(out.command.v_y - previous.v_y), 1.0 * dt + 1e-12) << "tick " << k;
    ASSERT_LE(std::abs(out.command.yaw_rate - previous.yaw_rate), 2.0 * dt + 1e-12) << "tick " << k;
    previous = out.command;
    pose = integrate_constant_command(pose, out.command, dt);
  }
  EXPECT_EQ(out.stop_cause, StopCause::kArrived);
  // A stale pose stops at once, whatever the speed was; walking again starts from rest.
  ReactiveController d(params, clf::ClfParams{}, RobotParams{});
  const auto straight = plan_of({{0, 0, 0}, {5.0, 0, 0}});
  for (int k = 0; k < 300; ++k) (void)d.tick({0, 0, 0}, k * dt, k * dt, straight, k * dt);
  EXPECT_GT(d.tick({0, 0, 0}, 1.0, 1.0, straight, 1.0).command.v_x, 0.3);
  EXPECT_EQ(d.tick({0, 0, 0}, 0.0, 1.5, straight, 1.5).command, BodyCommand{});
  EXPECT_LE(d.tick({0, 0, 0}, 1.6, 1.6, straight, 1.6).command.v_x, 1.0 * dt + 1e-12);
  EXPECT_LE(d.tick({0, 0, 0}, 1.7, 1.7, straight, 1.7).command.v_x, 1.0 * dt + 0.1 + 1e-12);
}

// Each rate has its own limit: the first step from rest is exactly one
// tick of it (the limits differ from each other and from their defaults, so
// a ramp that mixed them up fails here).
TEST(Controller, FirstStepFromRestIsOneTickOfEachRatesOwnLimit) {
  ReactiveParams params;
  params.max_acceleration = 1.5;
  params.max_yaw_acceleration = 3.5;
  const double dt = 1.0 / params.rate;
  // Straight ahead: the law asks for speed along x only.
  ReactiveController ahead(params, clf::ClfParams{}, RobotParams{});
  const BodyCommand walk =
      ahead.tick({0, 0, 0}, 0.0, 0.0, plan_of({{0, 0, 0}, {5.0, 0, 0}}), 0.0).command;
  EXPECT_NEAR(walk.v_x, 1.5 * dt, 1e-12);
  EXPECT_NEAR(walk.v_y, 0.0, 1e-12);
  EXPECT_NEAR(walk.yaw_rate, 0.0, 1e-12);
  // Behind: the robot turns in place first (no walking turn), so the law
  // asks for yaw only.
  RobotParams in_place;
  in_place.turn_walk_speed = 0.0;
  ReactiveController behind(params, clf::ClfParams{}, in_place);
  const BodyCommand turn =
      behind.tick({0, 0, 0}, 0.0, 0.0, plan_of({{0, 0, 0}, {-3.0, 0.5, 0}}), 0.0).command;
  EXPECT_NEAR(std::abs(turn.yaw_rate), 3.5 * dt, 1e-12);
  EXPECT_NEAR(turn.v_x, 0.0, 1e-12);
  EXPECT_NEAR(turn.v_y, 0.0, 1e-12);
}

TEST(Controller, NeverEmitsNaNOnRandomInputs) {
  ReactiveController c = controller();
  Rng rng(91);
  for (int i = 0; i < 20000; ++i) {
    std::vector<Pose2> w;
    const auto n = 2 + rng.uniform_index(5);
    for (std::size_t k = 0; k < n; ++k)
      w.push_back({rng.uniform(-1e3, 1e3), rng.uniform(-1e3, 1e3), rng.uniform(-4, 4)});
    const Pose2 pose{rng.uniform(-1e3, 1e3), rng.uniform(-1e3, 1e3), rng.uniform(-10, 10)};
    const ReactiveOutput out = c.tick(pose, 0.0, 0.0, plan_of(w), 0.0);
    ASSERT_TRUE(out.command.is_finite());
  }
}

// Issue 12, item 7: the braking law walks at full speed until the braking
// distance of the path left, then slows at b and arrives at rest, so the
// "arrived" stop is no step; the law from the path length left crawls
// over the last metres (v_r = k_r1 L / (k_r2 + L)).
TEST(Controller, BrakingArrivesAtRestAndSoonerThanTheRemainingPathLaw) {
  const auto run = [](SpeedRange range, double& top, double& last, double& time) {
    ReactiveParams params;
    params.speed_range = range;
    ReactiveController c(params, clf::ClfParams{}, RobotParams{});
    const auto plan = plan_of({{0, 0, 0}, {2.5, 0, 0}, {5.0, 0, 0}});
    Pose2 pose{0, 0, 0};
    top = 0.0;
    last = 0.0;
    for (int k = 0; k < 300 * 60; ++k) {
      const double t = k / 300.0;
      const ReactiveOutput out = c.tick(pose, t, t, plan, t);
      if (out.stop_cause == StopCause::kArrived) {
        time = t;
        return;
      }
      top = std::max(top, out.command.speed());
      last = out.command.speed();
      pose = integrate_constant_command(pose, out.command, 1.0 / 300.0);
    }
    time = NAN;
  };
  double top = 0.0, last = 0.0, braking_time = 0.0, remaining_time = 0.0;
  run(SpeedRange::kBraking, top, last, braking_time);
  EXPECT_NEAR(top, RobotParams{}.max_forward_speed, 1e-9);  // full speed on the way
  EXPECT_LT(last, 0.05);  // the stop at the goal: a step below the ramp's 1 m/s^2 x 0.05 s
  run(SpeedRange::kRemainingPath, top, last, remaining_time);
  EXPECT_LT(top, 0.5);
  EXPECT_LT(braking_time, 0.75 * remaining_time);
  ReactiveParams bad;
  bad.braking_deceleration = 0.0;
  EXPECT_NE(bad.validate()->find("reactive.braking_deceleration = 0"), std::string::npos);
}

}  // namespace
}  // namespace clfnav::reactive

namespace clfnav::reactive {
namespace {

// The range rule of the field of view (clf.fov_min_range), as Steer applies
// it: on the way to a waypose no turn into view begins within 0.2 m of it;
// at a new target (the index moved on, or a new plan) one begins at any
// range.
TEST(Controller, BeginsNoTurnCloseToAWayposeOnTheWayButAtANewTarget) {
  for (const double min_range : {0.2, 0.0}) {
    clf::ClfParams clf;
    clf.fov_min_range = min_range;
    ReactiveController c(ReactiveParams{}, clf, RobotParams{});
    const std::vector<Pose2> w{{-1.0, 0.0, 0.0}, {0.0, 0.0, 0.0}, {3.0, 0.0, 0.0}};
    const auto plan = plan_of(w);
    double t = 1.0;
    // Walking at the waypose (0, 0) from 1 m before it.
    EXPECT_EQ(c.tick({-1.0, 0.0, 0.0}, t, t, plan, t).behavior, Behavior::kWalk);
    // The robot finds itself 0.15 m from it, the waypose 100 deg to its left.
    const Pose2 beside{0.15 * std::sin(deg_to_rad(10.0)), -0.15 * std::cos(deg_to_rad(10.0)), 0.0};
    t += 1.0 / 300.0;
    const ReactiveOutput on_the_way = c.tick(beside, t, t, plan, t);
    ASSERT_EQ(on_the_way.waypose_index, 1u);
    EXPECT_EQ(on_the_way.behavior, min_range > 0.0 ? Behavior::kWalk : Behavior::kTurnInPlace)
        << "min range " << min_range;
    // A new plan with the same waypose: a new target, so the turn begins.
    t += 1.0 / 300.0;
    const ReactiveOutput fresh = c.tick(beside, t, t, plan_of(w), t);
    EXPECT_EQ(fresh.waypose_index, 1u);
    EXPECT_EQ(fresh.behavior, Behavior::kTurnInPlace) << "min range " << min_range;
  }
}

}  // namespace
}  // namespace clfnav::reactive
