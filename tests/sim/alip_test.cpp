#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include <clfnav/clf/clf.hpp>
#include <clfnav/core/angle.hpp>
#include <clfnav/core/random.hpp>
#include <clfnav/sim/alip.hpp>
#include <clfnav/sim/alip_rollout.hpp>

namespace clfnav::sim {
namespace {

TEST(AlipParams, DefaultsAndValidation) {
  AlipParams p;
  EXPECT_EQ(p.gravity, 9.81);
  EXPECT_EQ(p.com_height, 0.8);
  EXPECT_EQ(p.step_duration, 0.3);
  EXPECT_FALSE(p.validate());
  EXPECT_NEAR(p.rho(), std::sqrt(9.81 / 0.8), 1e-15);
  p.com_height = 0.0;
  EXPECT_NE(p.validate()->find("robot.com_height = 0"), std::string::npos);
  p = {};
  p.step_time_jitter = 0.2;  // more than tau / 2
  EXPECT_NE(p.validate()->find("robot.step_time_jitter = 0.2"), std::string::npos);
  p = {};
  p.foot_placement_noise = -0.1;
  EXPECT_TRUE(p.validate());
  EXPECT_THROW(AlipRobot(p, Pose2{}), ParameterError);
  EXPECT_THROW(AlipRobot(AlipParams{}, Pose2{std::numeric_limits<double>::quiet_NaN(), 0, 0}),
               ParameterError);
}

// x(t) = p + (x0 - p) cosh(rho t) + xdot0 / rho sinh(rho t) solves
// xddot = rho^2 (x - p); the step map must equal it.
TEST(AlipFlow, EqualsAnalyticSolution) {
  Rng rng(31);
  for (int i = 0; i < 1000; ++i) {
    const AlipAxis s{rng.uniform(-2, 2), rng.uniform(-1, 1)};
    const double p = rng.uniform(-2, 2);
    const double rho = rng.uniform(1.0, 6.0);
    const double t = rng.uniform(0.0, 0.6);
    const AlipAxis e = alip_flow(s, p, rho, t);
    const double x =
        p + (s.position - p) * std::cosh(rho * t) + s.velocity / rho * std::sinh(rho * t);
    const double v = (s.position - p) * rho * std::sinh(rho * t) + s.velocity * std::cosh(rho * t);
    ASSERT_NEAR(e.position, x, 1e-9);
    ASSERT_NEAR(e.velocity, v, 1e-9);
  }
}

TEST(AlipFlow, EqualsNumericIntegration) {
  Rng rng(32);
  for (int i = 0; i < 50; ++i) {
    const AlipAxis s{rng.uniform(-1, 1), rng.uniform(-1, 1)};
    const double p = rng.uniform(-1, 1);
    const double rho = std::sqrt(9.81 / 0.8);
    const double tau = 0.3;
    // RK4 on (x, v) with x'' = rho^2 (x - p).
    double x = s.position;
    double v = s.velocity;
    constexpr int kSteps = 3000;
    const double h = tau / kSteps;
    for (int k = 0; k < kSteps; ++k) {
      const auto acc = [&](double xx) {
        return rho * rho * (xx - p);
      };
      const double k1x = v, k1v = acc(x);
      const double k2x = v + 0.5 * h * k1v, k2v = acc(x + 0.5 * h * k1x);
      const double k3x = v + 0.5 * h * k2v, k3v = acc(x + 0.5 * h * k2x);
      const double k4x = v + h * k3v, k4v = acc(x + h * k3x);
      x += h / 6.0 * (k1x + 2 * k2x + 2 * k3x + k4x);
      v += h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    }
    const AlipAxis e = alip_flow(s, p, rho, tau);
    ASSERT_NEAR(e.position, x, 1e-9);
    ASSERT_NEAR(e.velocity, v, 1e-9);
  }
}

TEST(AlipFlow, MatchesTheMatrixFormOfTheRemark) {
  const double rho = 3.5;
  const double tau = 0.4;
  const double xi = rho * tau;
  const AlipAxis s{0.3, -0.2};
  const double p = 0.1;
  const AlipAxis e = alip_flow(s, p, rho, tau);
  EXPECT_NEAR(e.position,
              std::cosh(xi) * 0.3 + std::sinh(xi) / rho * -0.2 + (1 - std::cosh(xi)) * p, 1e-15);
  EXPECT_NEAR(e.velocity,
              rho * std::sinh(xi) * 0.3 + std::cosh(xi) * -0.2 - rho * std::sinh(xi) * p, 1e-15);
}

TEST(AlipRobot, ReachesCommandedVelocityAtTheEndOfEachStep) {
  AlipRobot robot(AlipParams{}, Pose2{0, 0, 0.7});
  Rng rng(33);
  for (int i = 0; i < 100; ++i) {
    const BodyCommand u{rng.uniform(-0.5, 1.0), rng.uniform(-0.3, 0.3), rng.uniform(-0.5, 0.5)};
    const double heading = robot.state().pose.theta;
    const AlipStep& step = robot.step(u);
    const Vec2 expected = rotate({u.v_x, u.v_y}, heading);
    ASSERT_NEAR(robot.state().velocity_W.x, expected.x, 1e-9);
    ASSERT_NEAR(robot.state().velocity_W.y, expected.y, 1e-9);
    ASSERT_NEAR(angle_difference(robot.state().pose.theta, heading), u.yaw_rate * 0.3, 1e-12);
    ASSERT_NEAR(step.duration, 0.3, 1e-15);
    ASSERT_EQ(step.command, u);
  }
  EXPECT_NEAR(robot.state().t, 30.0, 1e-9);
}

TEST(AlipRobot, StepStateIsContinuousAndHeldCommandTurnsLinearly) {
  AlipRobot robot(AlipParams{}, Pose2{1, 2, 0.0});
  const AlipStep& step = robot.step({0.5, 0.1, 0.4});
  const AlipState mid = step.at(step.start.t + 0.15);
  EXPECT_NEAR(mid.pose.theta, 0.4 * 0.15, 1e-12);
  EXPECT_EQ(step.at(-5.0).pose, step.start.pose);
  EXPECT_EQ(step.at(1e9).pose, step.end().pose);
}

TEST(AlipRobot, NonFiniteCommandIsTreatedAsStop) {
  AlipRobot robot(AlipParams{}, Pose2{});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const AlipStep& step = robot.step({nan, 0.0, 0.0});
  EXPECT_EQ(step.command, BodyCommand{});
  EXPECT_TRUE(robot.state().pose.is_finite());
  EXPECT_NEAR(robot.state().velocity_W.norm(), 0.0, 1e-12);
}

TEST(AlipRobot, JitterAndNoiseAreReproducibleFromTheSeed) {
  AlipParams p;
  p.step_time_jitter = 0.05;
  p.foot_placement_noise = 0.02;
  auto run = [&](std::uint64_t seed) {
    AlipRobot robot(p, Pose2{}, seed);
    for (int i = 0; i < 50; ++i) robot.step({0.5, 0.1, 0.2});
    return robot.state();
  };
  const AlipState a = run(5);
  const AlipState b = run(5);
  const AlipState c = run(6);
  EXPECT_EQ(a.pose, b.pose);
  EXPECT_EQ(a.t, b.t);
  EXPECT_NE(a.pose, c.pose);
  // Jitter stays inside its bounds and changes the durations.
  AlipRobot robot(p, Pose2{}, 7);
  bool varied = false;
  for (int i = 0; i < 100; ++i) {
    const double d = robot.step({0.3, 0.0, 0.0}).duration;
    ASSERT_GE(d, 0.25);
    ASSERT_LE(d, 0.35);
    varied = varied || std::abs(d - 0.3) > 1e-6;
  }
  EXPECT_TRUE(varied);
}

// The robot starts standing: its first step is taken on the foot it stands
// on, which no swing placed, so the placement noise starts with the second
// step (and the first step's draws keep the later steps' errors in place).
TEST(AlipRobot, TheFirstStepFromStandingHasNoPlacementError) {
  AlipParams p;
  p.foot_placement_noise = 0.05;
  const BodyCommand command{0.3, -0.1, 0.0};
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    AlipRobot noisy(p, {1.0, 2.0, 0.5}, seed);
    AlipRobot exact(AlipParams{}, {1.0, 2.0, 0.5}, seed);
    const AlipStep& first = noisy.step(command);
    const AlipStep& reference = exact.step(command);
    ASSERT_EQ(first.foot_W, reference.foot_W) << "seed " << seed;
    ASSERT_EQ(noisy.state().pose, exact.state().pose) << "seed " << seed;
    // The second step's error is the stream's second pair of draws: the
    // first step drew its pair too.
    Rng stream(seed);
    (void)stream.normal(0.0, 0.05);
    (void)stream.normal(0.0, 0.05);
    const double ex = stream.normal(0.0, 0.05);
    const double ey = stream.normal(0.0, 0.05);
    const Vec2 error = noisy.step(command).foot_W - exact.step(command).foot_W;
    EXPECT_NEAR(error.x, ex, 1e-12) << "seed " << seed;
    EXPECT_NEAR(error.y, ey, 1e-12) << "seed " << seed;
    EXPECT_GT(error.norm(), 1e-6) << "seed " << seed;
  }
}

TEST(AlipRobot, PushesAddTheirVelocityAfterTheFootIsPlaced) {
  AlipParams p;
  p.push_probability = 1.0;
  p.push_speed = 0.3;
  AlipRobot pushed(p, {0.0, 0.0, 0.0}, 9);
  AlipRobot again(p, {0.0, 0.0, 0.0}, 9);
  AlipRobot calm(AlipParams{}, {0.0, 0.0, 0.0}, 9);
  for (int k = 0; k < 20; ++k) {
    const AlipStep& s = pushed.step({});
    ASSERT_NEAR(s.push_W.norm(), 0.3, 1e-12);
    ASSERT_EQ(again.step({}).end().pose, s.end().pose);  // same seed, same pushes
    ASSERT_EQ(calm.step({}).push_W, Vec2{});
  }
  // Standing still under pushes the robot is moved; without them it stays.
  EXPECT_GT(pushed.state().pose.position().norm(), 0.01);
  EXPECT_EQ(calm.state().pose.position(), Vec2{});
  p.push_speed = 3.0;
  EXPECT_NE(p.validate()->find("robot.push_speed = 3"), std::string::npos);
}

TEST(AlipRollout, ClfWalksTheBipedToTheTarget) {
  clf::RolloutParams rp;
  rp.tolerance = 0.1;
  const clf::Rollout r = alip_rollout({0, 0, 0.3}, {6.0, 2.0}, clf::ClfParams{}, rp, AlipParams{});
  ASSERT_EQ(r.end, clf::RolloutEnd::kReachedTarget);
  EXPECT_LE(r.samples.back().polar.r, 0.1);
  // Commands change only at touchdowns (multiples of tau without jitter).
  for (std::size_t i = 1; i < r.samples.size(); ++i) {
    const double phase = std::remainder(r.samples[i].t, 0.3);
    if (std::abs(phase) > 1e-9) {
      ASSERT_EQ(r.samples[i].command, r.samples[i - 1].command);
    }
  }
  // The Lyapunov function decreases from step to step.
  double previous = r.samples.front().lyapunov;
  for (const auto& s : r.samples) {
    if (std::abs(std::remainder(s.t, 0.3)) < 1e-9 && s.t > 0.0) {
      ASSERT_LT(s.lyapunov, previous) << "t " << s.t;
      previous = s.lyapunov;
    }
  }
}

}  // namespace
}  // namespace clfnav::sim
