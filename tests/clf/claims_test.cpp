// The paper's claims about the CLF (Section III), checked as seeded
// property tests and as measurements of the Fig. 5 / Fig. 6 closed loops.
#include <cmath>
#include <iostream>

#include <gtest/gtest.h>

#include <clfnav/clf/clf.hpp>
#include <clfnav/clf/rollout.hpp>
#include <clfnav/core/angle.hpp>
#include <clfnav/core/random.hpp>

namespace clfnav::clf {
namespace {

ClfParams random_params(Rng& rng) {
  ClfParams p;
  p.alpha = std::exp(rng.uniform(std::log(0.1), std::log(1000.0)));
  p.beta = rng.uniform(0.6, 3.0);
  p.gamma = rng.uniform(0.1, 3.0);
  p.k_r1 = rng.uniform(0.1, 2.0);
  p.k_r2 = rng.uniform(0.5, 10.0);
  p.k_delta1 = rng.uniform(0.01, 1.0);
  p.k_delta2 = rng.uniform(0.5, 20.0);
  return p;
}

// Claim: ell strictly decreases along the closed loops for r > 0
// (eq. DNewCLFConditions1). The paper treats delta as a real number; it is an
// angle in (-pi, pi], and sin^2(beta delta) is 2 pi-periodic only for beta a
// multiple of 1/2, so for other beta ell has a kink at delta = +-pi. The
// delta rate is -(2/beta) k_d1 r/(k_d2 + r) sin(2 beta delta): at delta = pi
// it points back into (-pi, pi] exactly when sin(2 beta pi) >= 0, that is
// beta in [m, m + 1/2] for an integer m >= 0, and then no loop reaches the
// kink and the claim holds as the paper states it. For beta in (m + 1/2,
// m + 1) the rate points into the kink from both sides: a continuous loop
// slides along delta = +-pi with ell still falling through r, but a
// discrete rollout crosses the kink back and forth and ell can rise by a
// little at a step when r falls slowly (large alpha). docs/clf.md, "Where
// the decrease holds". The defaults (beta = 1.2) lie inside the region.
ClfParams params_in_region(Rng& rng) {
  ClfParams p = random_params(rng);
  // [1, 1.5] or [2, 2.5], uniformly over their union.
  const double u = rng.uniform(0.0, 1.0);
  p.beta = u < 0.5 ? 1.0 + u : 2.0 + (u - 0.5);
  return p;
}

TEST(PaperClaims, LyapunovStrictlyDecreasesAlongClosedLoops) {
  RolloutParams rp;
  rp.dt = 0.02;
  rp.tolerance = 0.05;
  rp.max_steps = 4000;
  Rollout out;
  // One loop per seed, 1200 seeds: random parameters in the region, starts and
  // targets in a 40 m square, every heading.
  for (std::uint64_t seed = 0; seed < 1200; ++seed) {
    Rng rng(seed);
    const ClfParams p = params_in_region(rng);
    const Pose2 start{rng.uniform(-20, 20), rng.uniform(-20, 20), rng.uniform(-kPi, kPi)};
    const Vec2 target{rng.uniform(-20, 20), rng.uniform(-20, 20)};
    rollout_into(start, target, p, rp, out);
    for (std::size_t i = 1; i < out.samples.size(); ++i) {
      ASSERT_LT(out.samples[i].lyapunov, out.samples[i - 1].lyapunov)
          << "seed " << seed << " sample " << i << " start (" << start.x << ", " << start.y << ", "
          << start.theta << ") target (" << target.x << ", " << target.y << ") alpha " << p.alpha
          << " beta " << p.beta;
    }
  }
}

// Where the region ends (found by a search over 4000 random loops, the only
// failure, with beta = 0.83): outside [m, m + 1/2] a loop that starts with
// the target well behind is drawn into the kink at delta = +-pi, the
// discrete ell rises at nearly every step there, and with these gains (slow
// range gain, strong heading gain) the loop does not even approach the
// target. With beta = 1.2 (inside, the default) the same loop turns round,
// ell never rises, and it ends at the target.
TEST(PaperClaims, OutsideTheRegionTheDiscreteDecreaseFailsAtTheAngleWrap) {
  ClfParams p;
  p.alpha = 700.0;
  p.gamma = 1.6;
  p.k_r1 = 0.1;
  p.k_r2 = 7.5;
  p.k_delta1 = 0.8;
  p.k_delta2 = 5.0;
  RolloutParams rp;
  rp.dt = 0.02;
  rp.tolerance = 0.05;
  rp.max_steps = 40000;
  const Pose2 start{0.0, 0.0, -2.49};  // delta = 2.49 rad: the target 143 deg to the left, behind
  const Vec2 target{16.0, 0.0};
  const auto rises = [](const Rollout& r) {
    std::size_t n = 0;
    for (std::size_t i = 1; i < r.samples.size(); ++i)
      n += r.samples[i].lyapunov < r.samples[i - 1].lyapunov ? 0 : 1;
    return n;
  };
  Rollout out;
  p.beta = 0.83;
  rollout_into(start, target, p, rp, out);
  EXPECT_GT(rises(out), out.samples.size() / 2);
  EXPECT_GT((out.samples.back().pose.position() - target).norm(), 16.0);
  p.beta = 1.2;
  rollout_into(start, target, p, rp, out);
  EXPECT_EQ(rises(out), 0u);
  EXPECT_LT((out.samples.back().pose.position() - target).norm(), 0.1);
}

// The analytic rate under the feedback is negative for every r > 0.
TEST(PaperClaims, LyapunovRateIsNegativeForPositiveR) {
  Rng rng(2022);
  for (int trial = 0; trial < 100000; ++trial) {
    const ClfParams p = random_params(rng);
    const PolarState s{std::exp(rng.uniform(-8.0, 6.0)), rng.uniform(-kPi, kPi)};
    const PolarFeedback f = polar_feedback(s, p);
    const double rate = lyapunov_rate(s, f, p);
    const double expected = -p.k_r1 * s.r * s.r / (p.k_r2 + s.r) -
                            p.k_delta1 * p.gamma * p.gamma * s.r / (p.k_delta2 + s.r) *
                                std::pow(std::sin(2.0 * p.beta * s.delta), 2);
    ASSERT_LT(rate, 0.0) << "r " << s.r << " delta " << s.delta;
    ASSERT_NEAR(rate, expected, 1e-12 * (1.0 + std::abs(expected)));
    // And the realised command produces exactly these polar rates.
    const ClfControl u = closed_form_control(s, f, p.alpha);
    const PolarFeedback back = linearizing_feedback(s, u);
    ASSERT_NEAR(back.v_r, f.v_r, 1e-9 * (1.0 + std::abs(f.v_r)));
    ASSERT_NEAR(back.v_delta, f.v_delta, 1e-9 * (1.0 + std::abs(f.v_delta)));
  }
}

// Remark III.2: delta in {0, pi/beta, +-pi/(2 beta)} is invariant.
TEST(PaperClaims, InvariantManifoldsHaveZeroDeltaRate) {
  Rng rng(2023);
  for (int trial = 0; trial < 1000; ++trial) {
    ClfParams p = random_params(rng);
    p.beta = rng.uniform(1.0, 3.0);  // so that pi/beta lies in (-pi, pi]
    const double r = rng.uniform(0.1, 30.0);
    for (double delta : {0.0, kPi / p.beta, kPi / (2.0 * p.beta), -kPi / (2.0 * p.beta)}) {
      const PolarFeedback f = polar_feedback({r, delta}, p);
      ASSERT_NEAR(f.v_delta, 0.0, 1e-12) << "delta " << delta << " beta " << p.beta;
      // The realised command keeps delta_dot = 0 in the true kinematics.
      const ClfControl u = closed_form_control({r, delta}, f, p.alpha);
      ASSERT_NEAR(linearizing_feedback({r, delta}, u).v_delta, 0.0, 1e-12);
    }
  }
}

// delta = 0 attracts and +-pi/(2 beta) repels: start close to each and
// follow delta along the world-frame closed loop.
TEST(PaperClaims, ZeroAttractsAndFovEdgeRepels) {
  const ClfParams p;
  RolloutParams rp;
  rp.max_length = 8.0;
  const double edge = fov_half_angle(p);
  for (double sign : {1.0, -1.0}) {
    // Near 0.
    const Rollout near_zero = rollout({-20.0, 0.0, -sign * 0.05}, {0.0, 0.0}, p, rp);
    EXPECT_LT(std::abs(near_zero.samples.back().polar.delta), 0.5 * 0.05);
    // Just inside and just outside the FoV edge: both move away from it.
    for (double offset : {-0.02, 0.02}) {
      const double delta0 = sign * (edge + offset);
      const Rollout r = rollout({-20.0, 0.0, -delta0}, {0.0, 0.0}, p, rp);
      const double d_end = std::abs(r.samples.back().polar.delta - sign * edge);
      EXPECT_GT(d_end, 2.0 * std::abs(offset)) << "delta0 " << delta0;
    }
  }
}

// The closed form minimises J = v_y^2 + alpha omega^2 subject to eq.
// LinearizingFeedbackInverse: compare with a numeric minimisation over omega.
TEST(PaperClaims, ClosedFormIsTheConstrainedMinimiser) {
  Rng rng(2024);
  for (int trial = 0; trial < 5000; ++trial) {
    const ClfParams p = random_params(rng);
    const PolarState s{rng.uniform(0.01, 40.0), rng.uniform(-kPi, kPi)};
    const PolarFeedback f = polar_feedback(s, p);
    const auto cost = [&](double omega) {
      const Vec2 v = linearizing_feedback_inverse(s, f, omega);
      return v.y * v.y + p.alpha * omega * omega;
    };
    // Golden-section search on a bracket that surely holds the minimiser.
    double lo = -100.0;
    double hi = 100.0;
    const double g = (std::sqrt(5.0) - 1.0) / 2.0;
    double a = hi - g * (hi - lo);
    double b = lo + g * (hi - lo);
    for (int it = 0; it < 200; ++it) {
      if (cost(a) < cost(b)) {
        hi = b;
      } else {
        lo = a;
      }
      a = hi - g * (hi - lo);
      b = lo + g * (hi - lo);
    }
    const double omega_numeric = 0.5 * (lo + hi);
    const ClfControl u = closed_form_control(s, f, p.alpha);
    ASSERT_NEAR(u.omega, omega_numeric, 1e-6) << "trial " << trial;
    ASSERT_LE(cost(u.omega), cost(omega_numeric) * (1.0 + 1e-12) + 1e-15);
    // (v_x*, v_y*) are eq. LinearizingFeedbackInverse at omega*.
    const Vec2 v = linearizing_feedback_inverse(s, f, u.omega);
    ASSERT_NEAR(u.v_x, v.x, 1e-9 * (1.0 + std::abs(v.x)));
    ASSERT_NEAR(u.v_y, v.y, 1e-9 * (1.0 + std::abs(v.y)));
  }
}

/// Measures of a closed loop that the paper describes in words.
struct LoopShape {
  double heading_change;  ///< |theta_end - theta_0| [rad] (unwrapped).
  double lateral;         ///< integral of |v_y| dt [m].
  double forward;         ///< integral of |v_x| dt [m].
  double align_length;    ///< path length [m] until |delta| < 5 deg (inf if never).
  double total_length;    ///< [m]
};

LoopShape shape_of(const Rollout& r) {
  LoopShape m{0.0, 0.0, 0.0, std::numeric_limits<double>::infinity(), r.length()};
  double heading = 0.0;
  for (std::size_t i = 1; i < r.samples.size(); ++i) {
    const auto& a = r.samples[i - 1];
    const auto& b = r.samples[i];
    const double h = b.t - a.t;
    heading += angle_difference(b.pose.theta, a.pose.theta);
    m.lateral += h * std::abs(a.command.v_y);
    m.forward += h * std::abs(a.command.v_x);
    if (!std::isfinite(m.align_length) && std::abs(b.polar.delta) < deg_to_rad(5.0)) {
      m.align_length = b.length;
    }
  }
  m.heading_change = std::abs(heading);
  return m;
}

LoopShape fig5_loop(double k, double alpha) {
  ClfParams p;
  p.alpha = alpha;
  const Rollout r = rollout({-k, -k, deg_to_rad(45.0 - 60.0)}, {0.0, 0.0}, p, RolloutParams{});
  EXPECT_EQ(r.end, RolloutEnd::kReachedTarget);
  return shape_of(r);
}

// Fig. 5, near: at r = 2 sqrt(2) m the robot walks mostly sideways and
// barely turns, for the medium and heavy yaw penalties.
TEST(PaperClaims, Fig5NearTargetWalksSidewaysAndBarelyTurns) {
  for (double alpha : {10.0, 100.0}) {
    const LoopShape m = fig5_loop(2.0, alpha);
    std::cout << "fig5 r=2sqrt2 alpha=" << alpha << " turn_deg=" << rad_to_deg(m.heading_change)
              << " lateral=" << m.lateral << " forward=" << m.forward << "\n";
    // "Barely": under 15 deg, against about 77 deg from 15 sqrt(2) m.
    EXPECT_LT(m.heading_change, deg_to_rad(15.0)) << "alpha " << alpha;
    EXPECT_GT(m.lateral, m.forward) << "alpha " << alpha;
  }
}

// Fig. 5, far: at r = 15 sqrt(2) m with alpha = 10 the robot turns to face
// the target and walks forward; with alpha = 100 it turns less and walks
// sideways more.
TEST(PaperClaims, Fig5FarTargetAlignsUnlessYawIsExpensive) {
  const LoopShape medium = fig5_loop(15.0, 10.0);
  const LoopShape heavy = fig5_loop(15.0, 100.0);
  std::cout << "fig5 far alpha=10 turn_deg=" << rad_to_deg(medium.heading_change)
            << " lateral=" << medium.lateral << " forward=" << medium.forward
            << " align=" << medium.align_length << "/" << medium.total_length << "\n";
  std::cout << "fig5 far alpha=100 turn_deg=" << rad_to_deg(heavy.heading_change)
            << " lateral=" << heavy.lateral << " forward=" << heavy.forward
            << " align=" << heavy.align_length << "/" << heavy.total_length << "\n";
  EXPECT_GT(medium.forward, 3.0 * medium.lateral);
  EXPECT_GT(medium.heading_change, deg_to_rad(45.0));
  EXPECT_LT(heavy.heading_change, medium.heading_change);
  EXPECT_GT(heavy.lateral, 2.0 * medium.lateral);
}

// Fig. 6: at r = 15 m, alpha = 10, headings errors under 40 deg are aligned
// quickly and forward walking dominates.
TEST(PaperClaims, Fig6SmallHeadingErrorsAlignQuickly) {
  for (double delta0_deg : {-35.0, -20.0, -10.0, 10.0, 20.0, 35.0}) {
    const Rollout r =
        rollout({-15.0, 0.0, deg_to_rad(-delta0_deg)}, {0.0, 0.0}, ClfParams{}, RolloutParams{});
    ASSERT_EQ(r.end, RolloutEnd::kReachedTarget);
    const LoopShape m = shape_of(r);
    std::cout << "fig6 delta0=" << delta0_deg << " align=" << m.align_length << "/"
              << m.total_length << " forward=" << m.forward << " lateral=" << m.lateral << "\n";
    EXPECT_LT(m.align_length, 0.5 * m.total_length) << "delta0 " << delta0_deg;
    EXPECT_GT(m.forward, 4.0 * m.lateral) << "delta0 " << delta0_deg;
  }
}

}  // namespace
}  // namespace clfnav::clf
