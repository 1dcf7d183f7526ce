#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include <clfnav/clf/clf.hpp>
#include <clfnav/core/angle.hpp>
#include <clfnav/core/kinematics.hpp>
#include <clfnav/core/random.hpp>

namespace clfnav::clf {
namespace {

TEST(ClfParams, DefaultsAreTableI) {
  const ClfParams p;
  EXPECT_EQ(p.alpha, 10.0);
  EXPECT_EQ(p.beta, 1.2);
  EXPECT_EQ(p.gamma, 1.0);
  EXPECT_EQ(p.k_r1, 1.0);
  EXPECT_EQ(p.k_r2, 5.0);
  EXPECT_EQ(p.k_delta1, 0.1);
  EXPECT_EQ(p.k_delta2, 10.0);
  EXPECT_FALSE(p.validate());
}

TEST(ClfParams, ValidationNamesTheFieldAndValue) {
  ClfParams p;
  p.alpha = 0.0;
  ASSERT_TRUE(p.validate());
  EXPECT_EQ(*p.validate(), "clf.alpha = 0 is invalid: must be finite and > 0");
  p = {};
  p.k_delta2 = -3.0;
  EXPECT_EQ(*p.validate(), "clf.k_delta2 = -3 is invalid: must be finite and > 0");
  p = {};
  p.beta = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(p.validate()->find("clf.beta = nan"), std::string::npos);
}

TEST(PolarState, DistanceAndRelativeBearing) {
  // Robot at origin facing +x; target ahead-left at 45 degrees.
  const PolarState s = polar_state({0, 0, 0}, {1.0, 1.0});
  EXPECT_NEAR(s.r, std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(s.delta, kPi / 4.0, 1e-15);
  // Facing +y, the same target is 45 degrees to the right.
  EXPECT_NEAR(polar_state({0, 0, kPi / 2.0}, {1.0, 1.0}).delta, -kPi / 4.0, 1e-15);
  // Directly behind: delta = pi (the closed end of the interval).
  EXPECT_EQ(polar_state({0, 0, 0}, {-1.0, 0.0}).delta, kPi);
}

TEST(PolarState, AtTheTargetIsZero) {
  const PolarState s = polar_state({2, 3, 1.0}, {2.0, 3.0});
  EXPECT_EQ(s.r, 0.0);
  EXPECT_EQ(s.delta, 0.0);
}

TEST(PolarState, HugeDistancesAreClampedAndFinite) {
  const PolarState s = polar_state({-1e308, 0.0, 0.0}, {1e308, 0.0});
  EXPECT_EQ(s.r, kMaxRange);
  EXPECT_EQ(s.delta, 0.0);
  EXPECT_TRUE(std::isfinite(lyapunov(s, ClfParams{})));
}

TEST(Lyapunov, MatchesEquationClfDistance) {
  const ClfParams p;
  const PolarState s{2.0, 0.5};
  const double expected = 0.5 * (4.0 + std::pow(std::sin(1.2 * 0.5), 2));
  EXPECT_NEAR(lyapunov(s, p), expected, 1e-15);
  // Bounds used by the planner's nearest-neighbour pruning.
  EXPECT_GE(lyapunov(s, p), 0.5 * s.r * s.r);
  EXPECT_LE(lyapunov(s, p), 0.5 * (s.r * s.r + p.gamma * p.gamma));
}

TEST(Lyapunov, IgnoresTargetHeadingAndIsAsymmetric) {
  const ClfParams p;
  // From a pose facing the target, ell is r^2 / 2; from the target looking
  // away, the heading term adds.
  const double toward = lyapunov(Pose2{0, 0, 0}, Vec2{3.0, 0.0}, p);
  const double away = lyapunov(Pose2{3, 0, 0}, Vec2{0.0, 0.0}, p);
  EXPECT_NEAR(toward, 4.5, 1e-15);
  EXPECT_GT(away, toward);
}

TEST(FieldOfView, HalfAngleIs75DegreesForBeta12) {
  const ClfParams p;
  EXPECT_NEAR(rad_to_deg(fov_half_angle(p)), 75.0, 1e-12);
  EXPECT_TRUE(in_field_of_view(deg_to_rad(74.9), p));
  EXPECT_TRUE(in_field_of_view(-deg_to_rad(75.0), p));
  EXPECT_FALSE(in_field_of_view(deg_to_rad(75.1), p));
}

TEST(FieldOfView, PenalisedDistanceAddsOnlyOutsideFov) {
  const ClfParams p;
  const PolarState inside{2.0, deg_to_rad(60.0)};
  EXPECT_EQ(fov_penalized_distance(inside, p, 5.0), lyapunov(inside, p));
  const PolarState outside{2.0, deg_to_rad(-100.0)};
  EXPECT_NEAR(fov_penalized_distance(outside, p, 5.0),
              lyapunov(outside, p) + 5.0 * deg_to_rad(25.0), 1e-12);
}

TEST(PolarFeedback, MatchesEquationNewClfConditions1) {
  const ClfParams p;
  const PolarState s{3.0, 0.4};
  const PolarFeedback f = polar_feedback(s, p);
  EXPECT_NEAR(f.v_r, 3.0 / 8.0, 1e-15);
  EXPECT_NEAR(f.v_delta, -(2.0 / 1.2) * 0.1 * (3.0 / 13.0) * std::sin(2.4 * 0.4), 1e-15);
}

TEST(ClosedForm, HandValuesAtR2Sqrt2Delta60) {
  // Worked by hand from eqs. CLFOmega and CLFVxVy.
  const ClfParams p;
  const PolarState s{2.0 * std::sqrt(2.0), deg_to_rad(60.0)};
  const PolarFeedback f = polar_feedback(s, p);
  const double c = 0.5;
  const double sn = std::sqrt(3.0) / 2.0;
  const double d = 10.0 + 8.0 * c * c;
  const ClfControl u = closed_form_control(s, f, p.alpha);
  EXPECT_NEAR(u.omega, s.r * c * (s.r * f.v_delta * c - f.v_r * sn) / d, 1e-15);
  EXPECT_NEAR(u.v_y, 10.0 * (f.v_r * sn - s.r * f.v_delta * c) / d, 1e-15);
  EXPECT_NEAR(u.v_x, (f.v_r * c * 8.0 + 10.0 * f.v_delta * sn * s.r + 10.0 * f.v_r * c) / d, 1e-15);
}

TEST(SignConvention, YawRateIsMinusPaperOmega) {
  const ClfControl u{0.1, 0.2, 0.3};
  const BodyCommand b = to_body_command(u);
  EXPECT_EQ(b.v_x, 0.1);
  EXPECT_EQ(b.v_y, 0.2);
  EXPECT_EQ(b.yaw_rate, -0.3);
  EXPECT_EQ(to_clf_control(b).omega, 0.3);
}

// The model of eq. RobotState, checked by integrating world-frame kinematics:
// finite differences of (r, delta) along the true motion equal -v_r and
// v_delta computed from the command through eq. LinearizingFeedback.
TEST(SignConvention, WorldKinematicsReproducePolarRates) {
  Rng rng(21);
  const ClfParams p;
  for (int trial = 0; trial < 1000; ++trial) {
    const Pose2 pose{rng.uniform(-10, 10), rng.uniform(-10, 10), rng.uniform(-kPi, kPi)};
    const Vec2 target{rng.uniform(-10, 10), rng.uniform(-10, 10)};
    const PolarState s0 = polar_state(pose, target);
    if (s0.r < 0.5 || std::abs(s0.delta) > 3.0) continue;
    const BodyCommand u = clf_command(pose, target, p);
    const double h = 1e-6;
    const PolarState s1 = polar_state(integrate_constant_command(pose, u, h), target);
    const double r_dot = (s1.r - s0.r) / h;
    const double delta_dot = angle_difference(s1.delta, s0.delta) / h;
    const PolarFeedback expected = polar_feedback(s0, p);
    ASSERT_NEAR(r_dot, -expected.v_r, 1e-5) << "trial " << trial;
    ASSERT_NEAR(delta_dot, expected.v_delta, 1e-5) << "trial " << trial;
  }
}

TEST(ClfCommand, DefinedEverywhere) {
  const ClfParams p;
  const double deltas[] = {
      0.0, kPi, -kPi, std::nextafter(kPi, 0.0), kPi / 2.0, -kPi / 2.0, fov_half_angle(p)};
  const double radii[] = {0.0, 1e-300, 1e-12, 1e-3, 1.0, 1e3, 1e12, 1e150, kMaxRange};
  for (double r : radii) {
    for (double d : deltas) {
      const BodyCommand u = clf_command(PolarState{r, d}, p);
      ASSERT_TRUE(u.is_finite()) << "r " << r << " delta " << d;
    }
  }
  // Huge positions.
  EXPECT_TRUE(clf_command(Pose2{1e308, -1e308, 3.0}, Vec2{-1e308, 1e308}, p).is_finite());
  EXPECT_TRUE(clf_command(Pose2{1e200, 0.0, 0.0}, Vec2{-1e200, 1e-200}, p).is_finite());
}

// The pose overload takes a faster body-frame path; it must agree with the
// polar one everywhere, including straight behind (delta = pi).
TEST(ClfCommand, PoseAndPolarOverloadsAgree) {
  const ClfParams p;
  Rng rng(23);
  for (int i = 0; i < 100000; ++i) {
    const Pose2 pose{rng.uniform(-50, 50), rng.uniform(-50, 50), rng.uniform(-4, 4)};
    const Vec2 target{rng.uniform(-50, 50), rng.uniform(-50, 50)};
    const BodyCommand a = clf_command(pose, target, p);
    const BodyCommand b = clf_command(polar_state(pose, target), p);
    ASSERT_NEAR(a.v_x, b.v_x, 1e-9);
    ASSERT_NEAR(a.v_y, b.v_y, 1e-9);
    ASSERT_NEAR(a.yaw_rate, b.yaw_rate, 1e-9);
  }
  const BodyCommand behind = clf_command(Pose2{0, 0, 0}, Vec2{-3.0, -0.0}, p);
  const BodyCommand behind_polar = clf_command(PolarState{3.0, kPi}, p);
  EXPECT_NEAR(behind.v_x, behind_polar.v_x, 1e-12);
  EXPECT_NEAR(behind.v_y, behind_polar.v_y, 1e-12);
  EXPECT_NEAR(behind.yaw_rate, behind_polar.yaw_rate, 1e-12);
}

TEST(ClfCommand, VanishesAtTheTarget) {
  const ClfParams p;
  const BodyCommand at = clf_command(Pose2{1, 1, 0.3}, Vec2{1.0, 1.0}, p);
  EXPECT_EQ(at.v_x, 0.0);
  EXPECT_EQ(at.v_y, 0.0);
  EXPECT_EQ(at.yaw_rate, 0.0);
  const BodyCommand near = clf_command(PolarState{1e-6, 1.0}, p);
  EXPECT_LT(near.speed(), 1e-6);
  EXPECT_LT(std::abs(near.yaw_rate), 1e-6);
}

TEST(ClfCommand, NonFiniteInputGivesZeroCommand) {
  const ClfParams p;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(clf_command(Pose2{nan, 0, 0}, Vec2{1, 1}, p), BodyCommand{});
  EXPECT_EQ(clf_command(Pose2{0, 0, inf}, Vec2{1, 1}, p), BodyCommand{});
  EXPECT_EQ(clf_command(Pose2{0, 0, 0}, Vec2{nan, 1}, p), BodyCommand{});
}

TEST(ClfCommand, FacingTheTargetWalksStraightForward) {
  const ClfParams p;
  const BodyCommand u = clf_command(Pose2{0, 0, 0}, Vec2{4.0, 0.0}, p);
  EXPECT_NEAR(u.v_x, 4.0 / 9.0, 1e-15);
  EXPECT_EQ(u.v_y, 0.0);
  EXPECT_EQ(u.yaw_rate, 0.0);
}

TEST(ClfCommand, MirrorSymmetry) {
  // Mirroring the scene in the robot's x axis mirrors v_y and the yaw rate.
  const ClfParams p;
  Rng rng(22);
  for (int i = 0; i < 1000; ++i) {
    const PolarState s{rng.uniform(0.0, 30.0), rng.uniform(-3.1, 3.1)};
    const BodyCommand a = clf_command(s, p);
    const BodyCommand b = clf_command(PolarState{s.r, -s.delta}, p);
    ASSERT_NEAR(a.v_x, b.v_x, 1e-12);
    ASSERT_NEAR(a.v_y, -b.v_y, 1e-12);
    ASSERT_NEAR(a.yaw_rate, -b.yaw_rate, 1e-12);
  }
}

}  // namespace
}  // namespace clfnav::clf

namespace clfnav::clf {
namespace {

// The speed-shaped law (v_r at rho = max(speed_range, r)) is still a CLF
// feedback: the world kinematics give r_dot = -v_r(rho), delta_dot as the
// unshaped law, and ell_dot < 0 away from the target.
TEST(ShapedClfCommand, KeepsTheLyapunovDecreaseAndTheAngularRate) {
  Rng rng(33);
  const ClfParams p;
  for (int trial = 0; trial < 1000; ++trial) {
    const Pose2 pose{rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-kPi, kPi)};
    const Vec2 target{rng.uniform(-5, 5), rng.uniform(-5, 5)};
    const PolarState s0 = polar_state(pose, target);
    if (s0.r < 0.5 || std::abs(s0.delta) > 3.0) continue;
    const double rho = s0.r + rng.uniform(0.0, 20.0);
    const BodyCommand u = clf_command(s0, p, rho);
    ASSERT_TRUE(u.is_finite());
    const double h = 1e-6;
    const PolarState s1 = polar_state(integrate_constant_command(pose, u, h), target);
    const double r_dot = (s1.r - s0.r) / h;
    const double delta_dot = angle_difference(s1.delta, s0.delta) / h;
    ASSERT_NEAR(r_dot, -p.k_r1 * rho / (p.k_r2 + rho), 1e-5) << "trial " << trial;
    ASSERT_NEAR(delta_dot, polar_feedback(s0, p).v_delta, 1e-5) << "trial " << trial;
    ASSERT_LT(lyapunov(s1, p), lyapunov(s0, p)) << "trial " << trial;
  }
}

TEST(ShapedClfCommand, EqualsTheLawWhenTheRangeIsShortAndVanishesAtTheTarget) {
  const ClfParams p;
  const PolarState s{2.0, 0.4};
  EXPECT_EQ(clf_command(s, p, 0.0), clf_command(s, p));
  EXPECT_EQ(clf_command(s, p, 1.5), clf_command(s, p));
  EXPECT_GT(clf_command(s, p, 10.0).v_x, clf_command(s, p).v_x);
  EXPECT_EQ(clf_command(PolarState{0.0, 0.0}, p, 10.0), BodyCommand{});
  EXPECT_TRUE(clf_command(s, p, 1e300).is_finite());
  EXPECT_TRUE(clf_command(s, p, NAN).is_finite());
}

}  // namespace
}  // namespace clfnav::clf

namespace clfnav::clf {
namespace {

TEST(FieldOfView, TurnInPlaceStartsOutsideAndEndsHysteresisInside) {
  ClfParams p;
  const double fov = fov_half_angle(p);
  EXPECT_FALSE(turn_in_place(fov, p, false));  // on the boundary: still walking
  EXPECT_TRUE(turn_in_place(fov + 1e-6, p, false));
  EXPECT_TRUE(turn_in_place(-(fov + 1e-6), p, false));
  EXPECT_TRUE(turn_in_place(fov - 0.5 * p.fov_hysteresis, p, true));  // turning goes on
  EXPECT_FALSE(turn_in_place(fov - p.fov_hysteresis - 1e-6, p, true));
  EXPECT_FALSE(turn_in_place(0.0, p, true));
  p.fov_hysteresis = 1.5;
  EXPECT_NE(p.validate()->find("clf.fov_hysteresis = 1.5"), std::string::npos);
}

// Close to the target no turn into view begins (the bearing swings there
// with every centimetre); one under way ends by the angle alone.
TEST(FieldOfView, ATurnBeginsOnlyBeyondTheMinimumRange) {
  ClfParams p;
  const double fov = fov_half_angle(p);
  const double behind = fov + 0.3;
  EXPECT_FALSE(
      turn_in_place(PolarState{0.5 * p.fov_min_range, behind}, p, false, TargetPhase::kUnderWay));
  EXPECT_FALSE(
      turn_in_place(PolarState{p.fov_min_range, -behind}, p, false, TargetPhase::kUnderWay));
  EXPECT_TRUE(
      turn_in_place(PolarState{p.fov_min_range + 1e-6, behind}, p, false, TargetPhase::kUnderWay));
  EXPECT_TRUE(
      turn_in_place(PolarState{0.5 * p.fov_min_range, behind}, p, true, TargetPhase::kUnderWay));
  EXPECT_FALSE(
      turn_in_place(PolarState{0.5 * p.fov_min_range, 0.1}, p, true, TargetPhase::kUnderWay));
  // At a new target (an edge's start) a turn begins at any range.
  EXPECT_TRUE(
      turn_in_place(PolarState{0.5 * p.fov_min_range, behind}, p, false, TargetPhase::kNew));
  // The ramp's rule keeps it.
  EXPECT_FALSE(turn_in_place(PolarState{0.5 * p.fov_min_range, behind}, p, false,
                             TargetPhase::kUnderWay, 0.0, 1.0));
  EXPECT_TRUE(turn_in_place(PolarState{2.0, behind}, p, false, TargetPhase::kUnderWay, 0.0, 1.0));
  p.fov_min_range = 0.0;
  EXPECT_TRUE(turn_in_place(PolarState{0.01, behind}, p, false, TargetPhase::kUnderWay));
  p.fov_min_range = -0.1;
  EXPECT_NE(p.validate()->find("clf.fov_min_range = -0.1"), std::string::npos);
}

}  // namespace
}  // namespace clfnav::clf
