#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include <clfnav/core/angle.hpp>
#include <clfnav/core/random.hpp>

namespace clfnav {
namespace {

TEST(WrapAngle, KeepsValuesInsideTheInterval) {
  EXPECT_DOUBLE_EQ(wrap_angle(0.0), 0.0);
  EXPECT_DOUBLE_EQ(wrap_angle(1.0), 1.0);
  EXPECT_DOUBLE_EQ(wrap_angle(-1.0), -1.0);
}

TEST(WrapAngle, PiIsIncludedAndMinusPiMapsToPi) {
  EXPECT_EQ(wrap_angle(kPi), kPi);
  EXPECT_EQ(wrap_angle(-kPi), kPi);
  EXPECT_EQ(wrap_angle(3.0 * kPi), kPi);
  EXPECT_EQ(wrap_angle(-3.0 * kPi), kPi);
}

TEST(WrapAngle, JustInsideTheSeamStaysOnItsSide) {
  const double below = std::nextafter(kPi, 0.0);
  EXPECT_EQ(wrap_angle(below), below);
  const double above_minus_pi = std::nextafter(-kPi, 0.0);
  EXPECT_EQ(wrap_angle(above_minus_pi), above_minus_pi);
  // Just past +pi wraps to just above -pi.
  EXPECT_NEAR(wrap_angle(kPi + 1e-9), -kPi + 1e-9, 1e-15);
  EXPECT_GT(wrap_angle(kPi + 1e-9), -kPi);
}

TEST(WrapAngle, MultipleTurns) {
  EXPECT_NEAR(wrap_angle(kTwoPi + 0.5), 0.5, 1e-12);
  EXPECT_NEAR(wrap_angle(-kTwoPi - 0.5), -0.5, 1e-12);
  EXPECT_NEAR(wrap_angle(100.0 * kTwoPi + 0.25), 0.25, 1e-10);
}

TEST(WrapAngle, PropertyResultInIntervalAndCongruent) {
  Rng rng(7);
  for (int i = 0; i < 100000; ++i) {
    const double a = rng.uniform(-1e4, 1e4);
    const double w = wrap_angle(a);
    ASSERT_GT(w, -kPi) << "input " << a;
    ASSERT_LE(w, kPi) << "input " << a;
    const double turns = (a - w) / kTwoPi;
    ASSERT_NEAR(turns, std::round(turns), 1e-9) << "input " << a;
  }
}

TEST(WrapAngle, NonFiniteIsPassedThrough) {
  EXPECT_TRUE(std::isnan(wrap_angle(std::numeric_limits<double>::quiet_NaN())));
  EXPECT_TRUE(std::isinf(wrap_angle(std::numeric_limits<double>::infinity())));
}

TEST(AngleDifference, ShortestSignedRotationAcrossTheSeam) {
  EXPECT_NEAR(angle_difference(deg_to_rad(-170.0), deg_to_rad(170.0)), deg_to_rad(20.0), 1e-12);
  EXPECT_NEAR(angle_difference(deg_to_rad(170.0), deg_to_rad(-170.0)), deg_to_rad(-20.0), 1e-12);
  EXPECT_NEAR(angle_difference(0.3, 0.1), 0.2, 1e-15);
}

TEST(DegreesRadians, RoundTrip) {
  EXPECT_DOUBLE_EQ(deg_to_rad(180.0), kPi);
  EXPECT_DOUBLE_EQ(rad_to_deg(kPi / 2.0), 90.0);
  EXPECT_NEAR(rad_to_deg(deg_to_rad(37.5)), 37.5, 1e-12);
}

}  // namespace
}  // namespace clfnav
