// The law at scale (issue 16): random states and random parameter sets,
// every parameter drawn within its documented range (its field list). The CI
// count is small; scripts/properties.sh runs 10^6 (tests/support/properties.hpp).
#include <cmath>

#include <gtest/gtest.h>

#include <clfnav/clf/clf.hpp>
#include <clfnav/core/angle.hpp>
#include <clfnav/core/kinematics.hpp>
#include <clfnav/core/robot.hpp>

#include "support/properties.hpp"

namespace clfnav::clf {
namespace {

/// A random state away from the target: r log-uniform in [1e-3, 1e3] m,
/// delta uniform in (-pi, pi].
PolarState random_state(Rng& rng) {
  return {std::exp(rng.uniform(std::log(1e-3), std::log(1e3))), rng.uniform(-kPi, kPi)};
}

/// d ell / dt of the kinematic model under body command @p u, from the
/// world-frame kinematics of a fixed target (not from the law's own
/// linearizing feedback): r_dot = -(v_x cos delta + v_y sin delta),
/// delta_dot = (v_x sin delta - v_y cos delta) / r - yaw_rate; and
/// ell = (r^2 + gamma^2 sin^2(beta delta)) / 2 (eq. CLFDistance).
struct EllRate {
  double rate;       ///< d ell / dt.
  double magnitude;  ///< the sum of the magnitudes of its terms (its rounding scale).
};
EllRate kinematic_ell_rate(const PolarState& s, const BodyCommand& u, const ClfParams& p) {
  const double c = std::cos(s.delta), sn = std::sin(s.delta);
  const double r_dot = -(u.v_x * c + u.v_y * sn);
  const double delta_dot = (u.v_x * sn - u.v_y * c) / s.r - u.yaw_rate;
  const double b = 0.5 * p.beta * p.gamma * p.gamma * std::sin(2.0 * p.beta * s.delta);
  const double scale_r = s.r * (std::abs(u.v_x) + std::abs(u.v_y));
  const double scale_d =
      std::abs(b) * ((std::abs(u.v_x) + std::abs(u.v_y)) / s.r + std::abs(u.yaw_rate));
  return {s.r * r_dot + b * delta_dot, scale_r + scale_d};
}

TEST(LawProperties, FiniteCommandsAndEllDecreasesOnTheKinematicModel) {
  const test::PropertyCases cases = test::property_cases(100000);
  std::uint64_t decreasing = 0;
  cases.for_each([&](std::uint64_t i, Rng& rng) {
    const ClfParams p = test::random_params<ClfParams>(rng);
    const PolarState s = random_state(rng);
    const BodyCommand u = clf_command(s, p);
    ASSERT_TRUE(u.is_finite()) << cases.reproduce(i);
    const EllRate e = kinematic_ell_rate(s, u, p);
    ASSERT_TRUE(std::isfinite(e.rate)) << cases.reproduce(i);
    // Strictly negative up to the rounding of its terms.
    ASSERT_LT(e.rate, 1e-12 * e.magnitude)
        << cases.reproduce(i) << ": r " << s.r << " delta " << s.delta << " rate " << e.rate;
    if (e.rate < 0.0) ++decreasing;
    // The same law at any radial speed is the same vector field, time-scaled.
    const double v_r = rng.uniform(1e-3, 2.0);
    const BodyCommand w = clf_command_at_speed(s, p, v_r);
    ASSERT_TRUE(w.is_finite()) << cases.reproduce(i);
    const EllRate ew = kinematic_ell_rate(s, w, p);
    ASSERT_LT(ew.rate, 1e-12 * ew.magnitude) << cases.reproduce(i);
    const double r_dot = -(w.v_x * std::cos(s.delta) + w.v_y * std::sin(s.delta));
    ASSERT_NEAR(r_dot, -v_r, 1e-9 * (1.0 + std::abs(w.v_x) + std::abs(w.v_y)))
        << cases.reproduce(i);
  });
  EXPECT_GT(decreasing, cases.count() * 99 / 100) << "strictly, not only within rounding";
  RecordProperty("cases", std::to_string(cases.count()));
}

TEST(LawProperties, SaturationKeepsTheLimitsAndTheDirection) {
  const test::PropertyCases cases = test::property_cases(100000);
  cases.for_each([&](std::uint64_t i, Rng& rng) {
    const ClfParams p = test::random_params<ClfParams>(rng);
    const RobotParams robot = test::random_params<RobotParams>(rng);
    const BodyCommand law = clf_command(random_state(rng), p);
    const double scale = std::exp(rng.uniform(-5.0, 5.0));
    const BodyCommand u{scale * law.v_x, scale * law.v_y, scale * law.yaw_rate};
    const BodyCommand s =
        saturate_command(u, robot.max_forward_speed, robot.max_lateral_speed, robot.max_yaw_rate);
    ASSERT_TRUE(s.is_finite()) << cases.reproduce(i);
    ASSERT_LE(std::abs(s.v_x), robot.max_forward_speed * (1 + 1e-12)) << cases.reproduce(i);
    ASSERT_LE(std::abs(s.v_y), robot.max_lateral_speed * (1 + 1e-12)) << cases.reproduce(i);
    ASSERT_LE(std::abs(s.yaw_rate), robot.max_yaw_rate * (1 + 1e-12)) << cases.reproduce(i);
    // Scaled as a whole: s = k u with k in (0, 1].
    const double nu = std::abs(u.v_x) + std::abs(u.v_y) + std::abs(u.yaw_rate);
    if (nu > 0.0) {
      const double k = (std::abs(s.v_x) + std::abs(s.v_y) + std::abs(s.yaw_rate)) / nu;
      ASSERT_GT(k, 0.0) << cases.reproduce(i);
      ASSERT_LE(k, 1.0 + 1e-12) << cases.reproduce(i);
      ASSERT_NEAR(s.v_x, k * u.v_x, 1e-9 * (1.0 + std::abs(u.v_x))) << cases.reproduce(i);
      ASSERT_NEAR(s.v_y, k * u.v_y, 1e-9 * (1.0 + std::abs(u.v_y))) << cases.reproduce(i);
      ASSERT_NEAR(s.yaw_rate, k * u.yaw_rate, 1e-9 * (1.0 + std::abs(u.yaw_rate)))
          << cases.reproduce(i);
    }
  });
}

TEST(LawProperties, OutsideTheFieldOfViewTheRobotTurnsTowardsTheTarget) {
  const test::PropertyCases cases = test::property_cases(100000);
  std::uint64_t outside = 0;
  cases.for_each([&](std::uint64_t i, Rng& rng) {
    const ClfParams p = test::random_params<ClfParams>(rng);
    const RobotParams robot = test::random_params<RobotParams>(rng);
    const PolarState s = random_state(rng);
    const bool in_view = in_field_of_view(s.delta, p);
    ASSERT_EQ(turn_in_place(s.delta, p, false), !in_view) << cases.reproduce(i);
    if (in_view) return;
    ++outside;
    // A turn under way goes on outside the view, whatever its phase.
    ASSERT_TRUE(turn_in_place(s, p, true, TargetPhase::kUnderWay)) << cases.reproduce(i);
    ASSERT_TRUE(turn_in_place(s, p, false, TargetPhase::kNew)) << cases.reproduce(i);
    const BodyCommand u =
        turn_into_view_command(s, robot.turn_in_place_rate, robot.turn_walk_speed);
    ASSERT_TRUE(u.is_finite()) << cases.reproduce(i);
    // It yaws towards the target at the turn rate and walks straight at it.
    ASSERT_NEAR(std::abs(u.yaw_rate), robot.turn_in_place_rate, 1e-12) << cases.reproduce(i);
    ASSERT_GT(u.yaw_rate * s.delta, 0.0) << cases.reproduce(i);
    ASSERT_NEAR(u.v_x, robot.turn_walk_speed * std::cos(s.delta), 1e-12) << cases.reproduce(i);
    ASSERT_NEAR(u.v_y, robot.turn_walk_speed * std::sin(s.delta), 1e-12) << cases.reproduce(i);
  });
  if (cases.count() >= 1000) {
    EXPECT_GT(outside, cases.count() / 10);
  }
}

}  // namespace
}  // namespace clfnav::clf
