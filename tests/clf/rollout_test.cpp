#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include <clfnav/clf/rollout.hpp>
#include <clfnav/core/angle.hpp>
#include <clfnav/core/kinematics.hpp>
#include <clfnav/core/random.hpp>

namespace clfnav::clf {
namespace {

TEST(RolloutParams, ValidationNamesField) {
  RolloutParams p;
  EXPECT_FALSE(p.validate());
  p.dt = 0.0;
  EXPECT_NE(p.validate()->find("rollout.dt = 0"), std::string::npos);
  p = {};
  p.max_length = -1.0;
  EXPECT_EQ(p.validate(), "rollout.max_length = -1 is invalid: must be in (0, inf]");
  p = {};
  p.max_steps = 0;
  EXPECT_EQ(p.validate(), "rollout.max_steps = 0 is invalid: must be finite and >= 1");
  EXPECT_THROW((void)rollout({}, {1, 1}, ClfParams{}, p), ParameterError);
  ClfParams bad;
  bad.gamma = -1.0;
  EXPECT_THROW((void)rollout({}, {1, 1}, bad, RolloutParams{}), ParameterError);
}

TEST(RolloutParams, TailParametersAreValidated) {
  RolloutParams p;
  p.min_step_fraction = 1.0;
  EXPECT_NE(p.validate()->find("rollout.min_step_fraction = 1"), std::string::npos);
  p.min_step_fraction = -0.1;
  EXPECT_TRUE(p.validate());
  p = {};
  p.max_step_turn = 0.0;
  EXPECT_NE(p.validate()->find("rollout.max_step_turn"), std::string::npos);
}

TEST(Rollout, ObserverSeesEverySampleAndCanStop) {
  RolloutParams p;
  p.mode = CommandMode::kPiecewiseConstant;
  const Rollout full = rollout({0, 0, 0.3}, {4.0, -2.0}, ClfParams{}, p);
  ASSERT_EQ(full.end, RolloutEnd::kReachedTarget);
  ASSERT_GT(full.samples.size(), 20u);
  // Watching changes nothing.
  std::size_t calls = 0;
  Rollout watched;
  rollout_into({0, 0, 0.3}, {4.0, -2.0}, ClfParams{}, p, watched, [&](const Rollout& r) {
    ++calls;
    EXPECT_EQ(r.samples.size(), calls);  // called once per new sample, the start included
    return true;
  });
  EXPECT_EQ(calls, full.samples.size());
  ASSERT_EQ(watched.samples.size(), full.samples.size());
  EXPECT_EQ(watched.end_pose(), full.end_pose());
  // Stopping after 10 samples keeps exactly the first 10.
  Rollout stopped;
  rollout_into({0, 0, 0.3}, {4.0, -2.0}, ClfParams{}, p, stopped,
               [](const Rollout& r) { return r.samples.size() < 10; });
  EXPECT_EQ(stopped.end, RolloutEnd::kStopped);
  ASSERT_EQ(stopped.samples.size(), 10u);
  for (std::size_t i = 0; i + 1 < 10; ++i) EXPECT_EQ(stopped.samples[i].pose, full.samples[i].pose);
  EXPECT_EQ(to_string(RolloutEnd::kStopped), "stopped");
}

TEST(Rollout, StretchedTailStepsKeepTheCurveWithFewerSamples) {
  // The planner's steer: holds of at most 0.5 s or 0.1 m. Near the target
  // v_r ~ r / 5 makes 0.5 s steps tiny; stretching them to half the distance
  // left must keep the curve (same end, same length) with far fewer samples.
  Rng rng(23);
  for (int trial = 0; trial < 50; ++trial) {
    RolloutParams p;
    p.mode = CommandMode::kPiecewiseConstant;
    p.dt = 0.5;
    p.step_duration = 0.5;
    p.max_step_length = 0.1;
    p.tolerance = 0.03;
    p.annotate = false;
    const Pose2 start{0.0, 0.0, rng.uniform(-kPi, kPi)};
    const Vec2 target{rng.uniform(-1.5, 1.5), rng.uniform(-1.5, 1.5)};
    if (target.norm() < 0.2) continue;
    const Rollout plain = rollout(start, target, ClfParams{}, p);
    p.min_step_fraction = 0.5;
    p.max_step_turn = 0.2;
    const Rollout tail = rollout(start, target, ClfParams{}, p);
    ASSERT_EQ(plain.end, RolloutEnd::kReachedTarget);
    ASSERT_EQ(tail.end, RolloutEnd::kReachedTarget);
    EXPECT_LT(tail.samples.size(), plain.samples.size()) << "trial " << trial;
    EXPECT_NEAR(tail.length(), plain.length(), 0.03 * plain.length() + 0.02) << "trial " << trial;
    // Every step still turns at most max_step_turn more than a 0.5 s hold would.
    for (std::size_t i = 1; i < tail.samples.size(); ++i) {
      const double turn =
          std::abs(angle_difference(tail.samples[i].pose.theta, tail.samples[i - 1].pose.theta));
      EXPECT_LE(turn, std::max(0.2, 0.5 * std::abs(tail.samples[i - 1].command.yaw_rate)) + 1e-9);
    }
  }
}

TEST(Rollout, ReachesTargetWithinTolerance) {
  const Rollout r = rollout({0, 0, 0.5}, {5.0, 3.0}, ClfParams{}, RolloutParams{});
  ASSERT_EQ(r.end, RolloutEnd::kReachedTarget);
  EXPECT_LE(r.samples.back().polar.r, 0.05);
  EXPECT_GT(r.samples[r.samples.size() - 2].polar.r, 0.05);
  EXPECT_EQ(r.samples.front().pose, (Pose2{0, 0, 0.5}));
  EXPECT_EQ(r.samples.front().t, 0.0);
}

TEST(Rollout, StartInsideToleranceIsOneSample) {
  const Rollout r = rollout({1, 1, 0}, {1.01, 1.0}, ClfParams{}, RolloutParams{});
  EXPECT_EQ(r.end, RolloutEnd::kReachedTarget);
  EXPECT_EQ(r.samples.size(), 1u);
}

TEST(Rollout, MaxLengthEndsOnKappa) {
  for (CommandMode mode : {CommandMode::kContinuous, CommandMode::kPiecewiseConstant}) {
    RolloutParams p;
    p.max_length = 1.5;
    p.mode = mode;
    const Rollout r = rollout({0, 0, 1.0}, {10.0, -4.0}, ClfParams{}, p);
    ASSERT_EQ(r.end, RolloutEnd::kMaxLength);
    EXPECT_NEAR(r.length(), 1.5, 1e-6);
    // The geometric length of the sampled curve agrees with the integrated one.
    double chord = 0.0;
    for (std::size_t i = 1; i < r.samples.size(); ++i) {
      chord += (r.samples[i].pose.position() - r.samples[i - 1].pose.position()).norm();
    }
    EXPECT_NEAR(chord, 1.5, 1e-3);
  }
}

TEST(Rollout, StepCap) {
  RolloutParams p;
  p.max_steps = 10;
  const Rollout r = rollout({0, 0, 0}, {50.0, 0.0}, ClfParams{}, p);
  EXPECT_EQ(r.end, RolloutEnd::kStepCap);
  EXPECT_EQ(r.samples.size(), 11u);
}

TEST(Rollout, InvalidInputDoesNotThrow) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const Rollout r = rollout({nan, 0, 0}, {1.0, 1.0}, ClfParams{}, RolloutParams{});
  EXPECT_EQ(r.end, RolloutEnd::kInvalidInput);
  EXPECT_EQ(r.samples.size(), 1u);
  EXPECT_EQ(r.samples.front().command, BodyCommand{});
}

TEST(Rollout, ContinuousConvergesWithStepSize) {
  // RK4: halving dt changes the end of a fixed-length rollout by ~1/16.
  auto end_at = [](double dt) {
    RolloutParams p;
    p.dt = dt;
    p.max_length = 6.0;
    return rollout({0, 0, 2.0}, {8.0, 2.0}, ClfParams{}, p).end_pose();
  };
  const Pose2 coarse = end_at(0.1);
  const Pose2 fine = end_at(0.05);
  const Pose2 finest = end_at(0.0125);
  const double e_coarse = (coarse.position() - finest.position()).norm();
  const double e_fine = (fine.position() - finest.position()).norm();
  EXPECT_LT(e_coarse, 1e-3);
  EXPECT_LT(e_fine, e_coarse);
}

TEST(Rollout, PiecewiseHoldsTheCommandForEachStep) {
  RolloutParams p;
  p.mode = CommandMode::kPiecewiseConstant;
  p.step_duration = 0.3;
  p.dt = 0.05;
  const Rollout r = rollout({0, 0, 1.2}, {6.0, 1.0}, ClfParams{}, p);
  ASSERT_EQ(r.end, RolloutEnd::kReachedTarget);
  for (std::size_t i = 1; i < r.samples.size(); ++i) {
    const auto& s = r.samples[i];
    const double step_index = std::floor(s.t / 0.3 + 1e-9);
    const double phase = s.t - step_index * 0.3;
    if (phase > 1e-9) {
      // Inside a step the command equals the one at the step start.
      ASSERT_EQ(s.command, r.samples[i - 1].command) << "t " << s.t;
    }
  }
  // Each step's command is the law evaluated at the pose of its start.
  for (const auto& s : r.samples) {
    if (std::abs(std::remainder(s.t, 0.3)) < 1e-9 && s.polar.r > p.tolerance) {
      const BodyCommand expected = clf_command(s.pose, {6.0, 1.0}, ClfParams{});
      ASSERT_EQ(s.command, expected) << "t " << s.t;
    }
  }
}

TEST(Rollout, PiecewiseSamplesLieOnExactArcs) {
  RolloutParams p;
  p.mode = CommandMode::kPiecewiseConstant;
  p.dt = 0.1;
  const Rollout r = rollout({1, 2, -0.4}, {-3.0, 4.0}, ClfParams{}, p);
  for (std::size_t i = 1; i < r.samples.size(); ++i) {
    const auto& a = r.samples[i - 1];
    const auto& b = r.samples[i];
    const Pose2 predicted = integrate_constant_command(a.pose, a.command, b.t - a.t);
    ASSERT_NEAR(predicted.x, b.pose.x, 1e-9);
    ASSERT_NEAR(predicted.y, b.pose.y, 1e-9);
  }
}

TEST(Rollout, ReusedBufferGivesIdenticalResult) {
  Rollout out;
  const RolloutParams p;
  rollout_into({0, 0, 0}, {3.0, 3.0}, ClfParams{}, p, out);
  const auto first = out.samples.size();
  const Pose2 first_end = out.end_pose();
  rollout_into({5, 5, 0}, {-3.0, 1.0}, ClfParams{}, p, out);
  rollout_into({0, 0, 0}, {3.0, 3.0}, ClfParams{}, p, out);
  EXPECT_EQ(out.samples.size(), first);
  EXPECT_EQ(out.end_pose(), first_end);
}

/// A rollout that turns into the field of view at 0.4 rad/s walking at
/// @p walk (0: in place), in @p mode.
RolloutParams turning(CommandMode mode, double walk) {
  RolloutParams p;
  p.mode = mode;
  p.turn_rate = 0.4;
  p.turn_speed = walk;
  return p;
}

TEST(Rollout, TurnsInPlaceIntoTheFieldOfViewFirstAsTheReactiveLoopDoes) {
  const ClfParams clf;
  const double fov = fov_half_angle(clf);
  for (CommandMode mode : {CommandMode::kContinuous, CommandMode::kPiecewiseConstant}) {
    const RolloutParams p = turning(mode, 0.0);
    const Pose2 start{0.0, 0.0, 0.0};
    const Vec2 behind{-2.0, 1.0};  // delta = 2.68 rad, outside +-1.31
    const Rollout r = rollout(start, behind, clf, p);
    ASSERT_GE(r.samples.size(), 3u);
    // First the turn: same place, a pure yaw command, ending fov_hysteresis inside.
    const RolloutSample& turned = r.samples[1];
    EXPECT_EQ(turned.pose.position(), start.position());
    EXPECT_EQ(r.samples[0].command.v_x, 0.0);
    EXPECT_EQ(r.samples[0].command.v_y, 0.0);
    EXPECT_DOUBLE_EQ(r.samples[0].command.yaw_rate, 0.4);  // towards delta > 0
    const double delta0 = polar_state(start, behind).delta;
    EXPECT_NEAR(polar_state(turned.pose, behind).delta, fov - clf.fov_hysteresis, 1e-9);
    EXPECT_NEAR(turned.t, (delta0 - (fov - clf.fov_hysteresis)) / 0.4, 1e-9);
    EXPECT_EQ(turned.length, 0.0);
    // Then the law, which never leaves the field of view again here.
    EXPECT_EQ(r.end, RolloutEnd::kReachedTarget);
    for (std::size_t i = 1; i < r.samples.size(); ++i) {
      ASSERT_FALSE(turn_in_place(polar_state(r.samples[i].pose, behind).delta, clf, false));
    }
    // Inside the field of view nothing changes.
    RolloutParams plain = p;
    plain.turn_rate = 0.0;
    const Vec2 ahead{2.0, 1.0};
    const Rollout a = rollout(start, ahead, clf, p);
    const Rollout b = rollout(start, ahead, clf, plain);
    ASSERT_EQ(a.samples.size(), b.samples.size());
    EXPECT_EQ(a.end_pose(), b.end_pose());
  }
  RolloutParams bad;
  bad.turn_rate = -1.0;
  EXPECT_NE(bad.validate()->find("rollout.turn_rate"), std::string::npos);
}

// The walking turn (issue 12, item 2): straight at the target at
// turn_speed while the heading turns at turn_rate, samples flagged, then the
// law; it ends early on reaching the target or at max_length.
TEST(Rollout, TheWalkingTurnGoesStraightAtTheTargetWhileItTurns) {
  const ClfParams clf;
  const double fov = fov_half_angle(clf);
  for (CommandMode mode : {CommandMode::kContinuous, CommandMode::kPiecewiseConstant}) {
    RolloutParams p = turning(mode, 0.2);
    p.max_step_length = 0.1;
    const Pose2 start{0.0, 0.0, 0.0};
    const Vec2 behind{-2.0, 1.0};  // delta = 2.68 rad, outside +-1.31
    const PolarState s0 = polar_state(start, behind);
    const double duration = (s0.delta - (fov - clf.fov_hysteresis)) / 0.4;
    const Rollout r = rollout(start, behind, clf, p);
    EXPECT_EQ(r.end, RolloutEnd::kReachedTarget);
    std::size_t i = 0;
    for (; r.samples[i].turning; ++i) {
      const RolloutSample& a = r.samples[i];
      const RolloutSample& b = r.samples[i + 1];
      // Pieces of at most 0.1 m; the bearing to the target stays; r falls
      // at turn_speed; the heading turns at turn_rate.
      EXPECT_LE(b.length - a.length, 0.1 + 1e-12);
      const PolarState here = polar_state(b.pose, behind);
      EXPECT_NEAR(wrap_angle(here.delta + b.pose.theta), s0.delta, 1e-9);
      EXPECT_NEAR(here.r, s0.r - 0.2 * b.t, 1e-9);
      EXPECT_NEAR(b.pose.theta, 0.4 * b.t, 1e-9);
      EXPECT_NEAR(b.length, 0.2 * b.t, 1e-9);
      EXPECT_EQ(a.command, turn_into_view_command(polar_state(a.pose, behind), 0.4, 0.2));
    }
    EXPECT_GE(i, 5u);  // 0.52 m in pieces of 0.1 m
    EXPECT_NEAR(r.samples[i].t, duration, 1e-9);
    EXPECT_NEAR(polar_state(r.samples[i].pose, behind).delta, fov - clf.fov_hysteresis, 1e-9);
    for (std::size_t k = i + 1; k < r.samples.size(); ++k) EXPECT_FALSE(r.samples[k].turning);
    // A target reached during the turn ends the rollout there.
    const Vec2 near_behind{-0.3, 0.15};
    const Rollout n = rollout(start, near_behind, clf, p);
    EXPECT_EQ(n.end, RolloutEnd::kReachedTarget);
    EXPECT_LE(n.samples.back().polar.r, p.tolerance);
    EXPECT_TRUE(n.samples[n.samples.size() - 2].turning);
    // The length cap ends it too, on kappa.
    RolloutParams capped = p;
    capped.max_length = 0.25;
    const Rollout c = rollout(start, behind, clf, capped);
    EXPECT_EQ(c.end, RolloutEnd::kMaxLength);
    EXPECT_NEAR(c.length(), 0.25, 1e-12);
  }
  // The command: r_dot = -walk, delta_dot = -sign(delta) rate, in the
  // paper's polar model (eq. RobotState).
  Rng rng(12);
  for (int k = 0; k < 1000; ++k) {
    const PolarState s{rng.uniform(0.1, 5.0), rng.uniform(-kPi, kPi)};
    const BodyCommand u = turn_into_view_command(s, 0.35, 0.2);
    const double r_dot = -std::cos(s.delta) * u.v_x - std::sin(s.delta) * u.v_y;
    const double delta_dot =
        (std::sin(s.delta) * u.v_x - std::cos(s.delta) * u.v_y) / s.r - u.yaw_rate;
    EXPECT_NEAR(r_dot, -0.2, 1e-12);
    EXPECT_NEAR(delta_dot, s.delta >= 0.0 ? -0.35 : 0.35, 1e-12);
  }
  RolloutParams bad;
  bad.turn_speed = -1.0;
  EXPECT_NE(bad.validate()->find("rollout.turn_speed"), std::string::npos);
}

/// Steer's shaped rollout with the planner's defaults: cruise at 0.7 m/s,
/// the robot's limits, a 1 m/s^2 and 1 rad/s^2 ramp, the walking turn.
RolloutParams shaped() {
  return {.dt = 0.5,
          .mode = CommandMode::kPiecewiseConstant,
          .step_duration = 0.5,
          .max_step_length = 0.1,
          .max_step_turn = 0.2,
          .turn_rate = 0.35,
          .turn_speed = 0.2,
          .cruise_speed = 0.7,
          .max_forward_speed = 0.7,
          .max_lateral_speed = 0.2,
          .max_yaw_rate = 0.5,
          .max_acceleration = 1.0,
          .max_yaw_acceleration = 1.0};
}

// Each held step of a shaped rollout has the mean of the ramp over it, also
// when the ramp reaches its command within the step: from rest straight
// ahead, the path is exactly 0.5 a t^2 up to cruise speed, then 0.7 m/s.
TEST(Rollout, ShapedStepsMoveAsTheRampDoes) {
  const ClfParams clf;
  RolloutParams p = shaped();
  p.max_length = 3.0;
  const Rollout r = rollout({0.0, 0.0, 0.0}, {10.0, 0.0}, clf, p);
  ASSERT_EQ(r.end, RolloutEnd::kMaxLength);
  const double v = 0.7;
  const double t_cruise = v / p.max_acceleration;
  std::size_t across = 0;  // steps in which the ramp reaches cruise speed
  for (std::size_t i = 1; i < r.samples.size(); ++i) {
    const double t = r.samples[i].t;
    const double expected =
        t <= t_cruise ? 0.5 * p.max_acceleration * t * t : 0.5 * v * t_cruise + v * (t - t_cruise);
    EXPECT_NEAR(r.samples[i].length, expected, 1e-9) << "sample " << i << " at " << t << " s";
    EXPECT_NEAR(r.samples[i].pose.x, expected, 1e-9);
    if (r.samples[i - 1].t < t_cruise && t > t_cruise) ++across;
  }
  EXPECT_EQ(across, 1u);
  EXPECT_NEAR(r.final_command.v_x, v, 1e-12);
}

// Once the ramp holds the walking turn's command, the shaped rollout walks
// the turn exactly (straight at the target, the heading at turn_rate) in
// a few samples, and ends it where the rule with the ramp's braking angle
// does.
TEST(Rollout, TheShapedWalkingTurnIsExactOnceTheRampFollowsIt) {
  const ClfParams clf;
  const RolloutParams p = shaped();
  const Pose2 start{0.0, 0.0, 0.0};
  const Vec2 behind{-2.0, 1.0};  // delta = 2.68 rad
  const Rollout r = rollout(start, behind, clf, p);
  ASSERT_EQ(r.end, RolloutEnd::kReachedTarget);
  std::size_t turning = 0;
  std::size_t straight = 0;
  for (std::size_t i = 1; i < r.samples.size(); ++i) {
    const RolloutSample& a = r.samples[i - 1];
    const RolloutSample& b = r.samples[i];
    if (!a.turning) continue;
    ++turning;
    if (std::abs(a.command.yaw_rate - p.turn_rate) > 1e-12) continue;  // ramping in
    if (!b.turning) continue;
    // The bearing of the target stays, r falls at turn_speed.
    const PolarState sa = polar_state(a.pose, behind);
    const PolarState sb = polar_state(b.pose, behind);
    EXPECT_NEAR(wrap_angle(sb.delta + b.pose.theta), wrap_angle(sa.delta + a.pose.theta), 1e-9);
    EXPECT_NEAR(sa.r - sb.r, p.turn_speed * (b.t - a.t), 1e-9);
    EXPECT_NEAR(angle_difference(b.pose.theta, a.pose.theta), p.turn_rate * (b.t - a.t), 1e-9);
    ++straight;
  }
  EXPECT_GE(straight, 5u);
  // Ramping in takes steps of 0.05 rad; the rest is pieces of 0.1 m / 0.5 s.
  EXPECT_LE(turning, 25u);
  // The turn ends where the rule ends it under the ramp.
  std::size_t last = 0;
  while (r.samples[last + 1].turning) ++last;
  const RolloutSample& end = r.samples[last + 1];
  const PolarState s = polar_state(end.pose, behind);
  EXPECT_NEAR(turn_angle_left(s.delta, clf), ramp_braking_angle(p.turn_rate, 1.0), 1e-9);
}

// The range rule (ClfParams::fov_min_range) in Steer: an edge to a target
// behind starts with its turn whatever the range, and no turn begins later
// within the range; without the rule some random edges begin one there.
TEST(Rollout, ATurnBeginsWithinTheMinimumRangeOnlyAtTheStart) {
  const RolloutParams p = shaped();
  ClfParams clf;
  const Rollout near = rollout({0.0, 0.0, 0.0}, {-0.15, 0.02}, clf, p);
  EXPECT_TRUE(near.samples.front().turning);
  EXPECT_EQ(near.end, RolloutEnd::kReachedTarget);
  for (const double min_range : {clf.fov_min_range, 0.0}) {
    clf.fov_min_range = min_range;
    Rng rng(2024);
    std::size_t begun_close = 0;
    std::size_t begun = 0;
    for (int trial = 0; trial < 3000; ++trial) {
      const Pose2 start{0.0, 0.0, rng.uniform(-kPi, kPi)};
      const Vec2 target{rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)};
      RolloutParams q = p;
      q.initial_command = {rng.uniform(0.0, 0.7), rng.uniform(-0.2, 0.2), rng.uniform(-0.3, 0.3)};
      const Rollout r = rollout(start, target, clf, q);
      for (std::size_t i = 1; i < r.samples.size(); ++i) {
        if (!r.samples[i].turning || r.samples[i - 1].turning) continue;
        ++begun;
        if (polar_state(r.samples[i].pose, target).r <= 0.2) ++begun_close;
      }
    }
    if (min_range > 0.0) {
      EXPECT_EQ(begun_close, 0u);
    } else {
      EXPECT_GT(begun_close, 0u);
    }
    EXPECT_GT(begun, 0u);
  }
}

TEST(Rollout, EndNames) {
  EXPECT_EQ(to_string(RolloutEnd::kReachedTarget), "reached_target");
  EXPECT_EQ(to_string(RolloutEnd::kMaxLength), "max_length");
  EXPECT_EQ(to_string(RolloutEnd::kStepCap), "step_cap");
  EXPECT_EQ(to_string(RolloutEnd::kInvalidInput), "invalid_input");
}

}  // namespace
}  // namespace clfnav::clf
