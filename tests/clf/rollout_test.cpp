#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include <clfnav/clf/rollout.hpp>
#include <clfnav/core/angle.hpp>
#include <clfnav/core/kinematics.hpp>

namespace clfnav::clf {
namespace {

TEST(RolloutParams, ValidationNamesField) {
  RolloutParams p;
  EXPECT_FALSE(p.validate());
  p.dt = 0.0;
  EXPECT_NE(p.validate()->find("RolloutParams.dt = 0"), std::string::npos);
  p = {};
  p.max_length = -1.0;
  EXPECT_NE(p.validate()->find("RolloutParams.max_length = -1"), std::string::npos);
  p = {};
  p.max_steps = 0;
  EXPECT_TRUE(p.validate());
  EXPECT_THROW((void)rollout({}, {1, 1}, ClfParams{}, p), ParameterError);
  ClfParams bad;
  bad.gamma = -1.0;
  EXPECT_THROW((void)rollout({}, {1, 1}, bad, RolloutParams{}), ParameterError);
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

TEST(Rollout, EndNames) {
  EXPECT_EQ(to_string(RolloutEnd::kReachedTarget), "reached_target");
  EXPECT_EQ(to_string(RolloutEnd::kMaxLength), "max_length");
  EXPECT_EQ(to_string(RolloutEnd::kStepCap), "step_cap");
  EXPECT_EQ(to_string(RolloutEnd::kInvalidInput), "invalid_input");
}

}  // namespace
}  // namespace clfnav::clf
