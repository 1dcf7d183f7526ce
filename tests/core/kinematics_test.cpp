#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include <clfnav/core/angle.hpp>
#include <clfnav/core/kinematics.hpp>
#include <clfnav/core/random.hpp>

namespace clfnav {
namespace {

TEST(Kinematics, ForwardCommandMovesAlongHeading) {
  const Pose2 pose{1.0, 2.0, kPi / 2.0};
  const Pose2 end = integrate_constant_command(pose, {1.0, 0.0, 0.0}, 2.0);
  EXPECT_NEAR(end.x, 1.0, 1e-12);
  EXPECT_NEAR(end.y, 4.0, 1e-12);
  EXPECT_NEAR(end.theta, kPi / 2.0, 1e-12);
}

TEST(Kinematics, LateralCommandMovesLeftOfHeading) {
  // REP-103: +v_y is to the robot's left. Facing +x, left is +y.
  const Pose2 end = integrate_constant_command({0.0, 0.0, 0.0}, {0.0, 0.5, 0.0}, 2.0);
  EXPECT_NEAR(end.x, 0.0, 1e-12);
  EXPECT_NEAR(end.y, 1.0, 1e-12);
}

TEST(Kinematics, PositiveYawRateTurnsCounterClockwise) {
  const Pose2 end = integrate_constant_command({0.0, 0.0, 0.0}, {0.0, 0.0, 0.5}, 1.0);
  EXPECT_NEAR(end.theta, 0.5, 1e-12);
  // A full circle of radius v / w returns to the start.
  const Pose2 circle = integrate_constant_command({0.0, 0.0, 0.0}, {1.0, 0.0, 1.0}, kTwoPi);
  EXPECT_NEAR(circle.x, 0.0, 1e-12);
  EXPECT_NEAR(circle.y, 0.0, 1e-12);
  // Half a circle counter-clockwise from facing +x ends at (0, 2r).
  const Pose2 half = integrate_constant_command({0.0, 0.0, 0.0}, {1.0, 0.0, 1.0}, kPi);
  EXPECT_NEAR(half.x, 0.0, 1e-12);
  EXPECT_NEAR(half.y, 2.0, 1e-12);
}

TEST(Kinematics, ExactArcMatchesFineEulerIntegration) {
  Rng rng(11);
  for (int trial = 0; trial < 200; ++trial) {
    const Pose2 start{rng.uniform(-5, 5), rng.uniform(-5, 5), rng.uniform(-3, 3)};
    const BodyCommand u{rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-2, 2)};
    const double duration = rng.uniform(0.0, 2.0);
    const Pose2 exact = integrate_constant_command(start, u, duration);
    // Midpoint integration with many tiny steps.
    Pose2 p = start;
    constexpr int kSteps = 20000;
    const double h = duration / kSteps;
    for (int k = 0; k < kSteps; ++k) {
      const PoseRate r = pose_rate({p.x, p.y, p.theta + 0.5 * h * u.yaw_rate}, u);
      p = {p.x + h * r.x_dot, p.y + h * r.y_dot, p.theta + h * r.theta_dot};
    }
    ASSERT_NEAR(exact.x, p.x, 1e-7) << "trial " << trial;
    ASSERT_NEAR(exact.y, p.y, 1e-7) << "trial " << trial;
    ASSERT_NEAR(angle_difference(exact.theta, p.theta), 0.0, 1e-9) << "trial " << trial;
  }
}

TEST(Kinematics, TinyYawRateIsContinuousWithStraightLine) {
  const Pose2 straight = integrate_constant_command({0, 0, 0.3}, {1.0, 0.2, 0.0}, 1.0);
  const Pose2 tiny = integrate_constant_command({0, 0, 0.3}, {1.0, 0.2, 1e-12}, 1.0);
  EXPECT_NEAR(straight.x, tiny.x, 1e-11);
  EXPECT_NEAR(straight.y, tiny.y, 1e-11);
}

TEST(Pose, BodyWorldRoundTrip) {
  const Pose2 pose{1.0, -2.0, 0.7};
  const Vec2 p_W{3.0, 4.0};
  const Vec2 p_B = to_body(pose, p_W);
  const Vec2 back = to_world(pose, p_B);
  EXPECT_NEAR(back.x, p_W.x, 1e-12);
  EXPECT_NEAR(back.y, p_W.y, 1e-12);
  // A point straight ahead is on the body x axis.
  const Vec2 ahead = to_body({0, 0, kPi / 2}, {0.0, 2.0});
  EXPECT_NEAR(ahead.x, 2.0, 1e-12);
  EXPECT_NEAR(ahead.y, 0.0, 1e-12);
}

}  // namespace
}  // namespace clfnav

namespace clfnav {
namespace {

// distance_to_path against a naive reference: the nearest of 2000 points
// sampled along each segment.
TEST(Pose, DistanceToPathMatchesDenseSampling) {
  Rng rng(17);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<Pose2> path(1 + rng.uniform_index(5));
    for (Pose2& q : path) q = {rng.uniform(-3.0, 3.0), rng.uniform(-3.0, 3.0), 0.0};
    if (trial % 10 == 0 && path.size() > 1) path[1] = path[0];  // a zero-length segment
    const Vec2 p{rng.uniform(-4.0, 4.0), rng.uniform(-4.0, 4.0)};
    double naive = (p - path.front().position()).norm();
    for (std::size_t i = 1; i < path.size(); ++i) {
      for (int k = 0; k <= 2000; ++k) {
        const double t = k / 2000.0;
        const Vec2 a = path[i - 1].position();
        naive = std::min(naive, (p - (a + t * (path[i].position() - a))).norm());
      }
    }
    const double d = distance_to_path(path, p);
    ASSERT_LE(d, naive + 1e-12) << "trial " << trial;
    ASSERT_GE(d, naive - 6.0 * 6.0 / 2000.0) << "trial " << trial;
  }
  EXPECT_TRUE(std::isinf(distance_to_path({}, {0.0, 0.0})));
}

}  // namespace
}  // namespace clfnav
