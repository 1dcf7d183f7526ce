#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include <clfnav/core/angle.hpp>
#include <clfnav/core/kinematics.hpp>
#include <clfnav/core/random.hpp>
#include <clfnav/map/local_map.hpp>
#include <clfnav/reactive/controller.hpp>
#include <clfnav/reactive/safety.hpp>

#include "support/wall_plan.hpp"

namespace clfnav::reactive {
namespace {

double objective(Vec2 u, Vec2 u0, Vec2 limits) {
  const Vec2 e = u - u0;
  return e.x * e.x / (limits.x * limits.x) + e.y * e.y / (limits.y * limits.y);
}

double smallest_slack(Vec2 u, const std::vector<VelocityConstraint>& cs) {
  double s = std::numeric_limits<double>::infinity();
  for (const auto& c : cs) s = std::min(s, c.a.x * u.x + c.a.y * u.y - c.b);
  return s;
}

TEST(SafetyParams, Validation) {
  SafetyParams p;
  EXPECT_FALSE(p.validate());
  p.barrier_rate = 0.0;
  EXPECT_NE(p.validate()->find("reactive.barrier_rate = 0"), std::string::npos);
  ReactiveParams r;
  r.safety.barrier_margin = -1.0;
  EXPECT_NE(r.validate()->find("reactive.barrier_margin = -1"), std::string::npos);
}

TEST(SafetyFilter, KeepsACommandThatMeetsTheConstraints) {
  const std::vector<VelocityConstraint> cs{{{1.0, 0.0}, -0.2}, {{0.0, 1.0}, -0.1}};
  const FilteredVelocity f = filter_velocity({0.3, 0.05}, cs, {0.7, 0.2});
  EXPECT_FALSE(f.changed);
  EXPECT_TRUE(f.feasible);
  EXPECT_EQ(f.velocity, (Vec2{0.3, 0.05}));
  EXPECT_FALSE(filter_velocity({0.3, 0.05}, {}, {0.7, 0.2}).changed);
}

// Differential test: the exact QP solution against a brute-force search over
// a fine grid of the velocity box, for random commands, limits and one to
// three constraints.
TEST(SafetyFilter, MatchesABruteForceSearchOfTheBox) {
  Rng rng(23);
  int infeasible = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const Vec2 limits{rng.uniform(0.2, 1.0), rng.uniform(0.1, 0.5)};
    const Vec2 u0{rng.uniform(-limits.x, limits.x), rng.uniform(-limits.y, limits.y)};
    std::vector<VelocityConstraint> cs(1 + rng.uniform_index(3));
    for (auto& c : cs) {
      const double angle = rng.uniform(-kPi, kPi);
      c.a = {std::cos(angle), std::sin(angle)};
      c.b = rng.uniform(-0.5, 0.4);
    }
    const FilteredVelocity f = filter_velocity(u0, cs, limits);
    // The brute force: the feasible grid point of least objective (and the
    // largest smallest slack, for infeasible problems).
    const int n = 600;
    double best = std::numeric_limits<double>::infinity();
    double most_slack = -std::numeric_limits<double>::infinity();
    for (int i = 0; i <= n; ++i) {
      for (int j = 0; j <= n; ++j) {
        const Vec2 u{-limits.x + 2.0 * limits.x * i / n, -limits.y + 2.0 * limits.y * j / n};
        const double s = smallest_slack(u, cs);
        most_slack = std::max(most_slack, s);
        if (s >= 0.0) best = std::min(best, objective(u, u0, limits));
      }
    }
    ASSERT_LE(std::abs(f.velocity.x), limits.x + 1e-9) << "trial " << trial;
    ASSERT_LE(std::abs(f.velocity.y), limits.y + 1e-9) << "trial " << trial;
    if (f.feasible) {
      ASSERT_GE(smallest_slack(f.velocity, cs), -1e-7) << "trial " << trial;
      if (std::isfinite(best)) {
        // Never worse than the grid's best (which is feasible, so >= optimum)
        // and close to it (the grid's spacing bounds the gap).
        ASSERT_LE(objective(f.velocity, u0, limits), best + 1e-9) << "trial " << trial;
        ASSERT_GE(objective(f.velocity, u0, limits), best - 0.05) << "trial " << trial;
      }
    } else {
      ++infeasible;
      ASSERT_LT(most_slack, 1e-3) << "trial " << trial << ": the grid found a feasible point";
      if (cs.size() == 1) {
        ASSERT_GE(smallest_slack(f.velocity, cs), most_slack - 1e-7) << "trial " << trial;
      }
    }
  }
  EXPECT_GT(infeasible, 5);  // the random problems include infeasible ones
}

TEST(ClearanceGrid, GradientPointsAwayFromTheWall) {
  const map::ClearanceGrid grid(test::wall_local_map());
  const auto s = grid.sample({2.0, 3.0});
  ASSERT_TRUE(s);
  // The wall's first blocked cell centres stand at x = 3.025: in front of it
  // the interpolated field is that distance, at the point itself.
  EXPECT_NEAR(s->clearance, 3.025 - 2.0, 1e-4);
  EXPECT_NEAR(s->gradient.x, -1.0, 1e-5);  // float layer
  EXPECT_NEAR(s->gradient.y, 0.0, 1e-5);
  const auto beyond = grid.sample({4.0, 3.0});
  ASSERT_TRUE(beyond);
  EXPECT_NEAR(beyond->gradient.x, 1.0, 1e-5);
  EXPECT_FALSE(grid.sample({-1.5, 3.0}));  // outside the 8 m local map
}

// Within a cell the sample moves with the point (a cell's own value is blind
// to half a cell either way): random points in front of the wall see their
// own distance to the blocked centres, and nearby points nearby values.
TEST(ClearanceGrid, IsContinuousAndExactInFrontOfAStraightWall) {
  const map::ClearanceGrid grid(test::wall_local_map());
  Rng rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    const Vec2 p{rng.uniform(2.2, 2.95), rng.uniform(1.0, 5.0)};
    const auto s = grid.sample(p);
    ASSERT_TRUE(s) << "trial " << trial;
    EXPECT_NEAR(s->clearance, 3.025 - p.x, 2e-4) << "trial " << trial;
    const auto t = grid.sample(p + Vec2{1e-4, 1e-4});
    ASSERT_TRUE(t);
    EXPECT_LT(std::abs(t->clearance - s->clearance), 3e-4) << "trial " << trial;
  }
}

// The barrier's constraint: far from the wall nothing, near it an approach
// speed limited to gamma h, inside the margin a required retreat.
TEST(ClearanceConstraint, LimitsTheApproachSpeedToGammaH) {
  const map::ClearanceGrid grid(test::wall_local_map());
  SafetyParams p;
  const double footprint = 0.2;
  const double floor = footprint + 0.5 * std::sqrt(2.0) * 0.05 + p.barrier_margin;
  EXPECT_FALSE(clearance_constraint(grid, {1.0, 3.0, 0.0}, footprint, p));  // beyond influence
  const auto near = clearance_constraint(grid, {2.5, 3.0, 0.0}, footprint, p);
  ASSERT_TRUE(near);
  const double h = (3.025 - 2.5) - floor;
  EXPECT_NEAR(near->a.x, -1.0, 1e-6);  // facing the wall: forward speed is approach
  EXPECT_NEAR(near->b, -p.barrier_rate * h, 1e-6);
  const FilteredVelocity f =
      filter_velocity({0.7, 0.0}, std::span<const VelocityConstraint>(&*near, 1), {0.7, 0.2});
  EXPECT_NEAR(f.velocity.x, p.barrier_rate * h, 1e-6);
  // Facing along the wall (theta = pi/2) the wall is on the robot's right.
  const auto side = clearance_constraint(grid, {2.5, 3.0, kPi / 2}, footprint, p);
  ASSERT_TRUE(side);
  EXPECT_NEAR(side->a.y, 1.0, 1e-6);
  // Pushed inside the margin: it must move away.
  const auto inside = clearance_constraint(grid, {2.8, 3.0, 0.0}, footprint, p);
  ASSERT_TRUE(inside);
  EXPECT_GT(inside->b, 0.0);
  const FilteredVelocity back =
      filter_velocity({0.0, 0.0}, std::span<const VelocityConstraint>(&*inside, 1), {0.7, 0.2});
  EXPECT_LT(back.velocity.x, 0.0);
}

// The controller with the filter on a plan that runs into the wall (as a
// stale plan would after a push): the kinematic robot stops short of the
// barrier; without the filter it walks into the wall.
TEST(Controller, TheSafetyFilterStopsARobotShortOfAWall) {
  const map::LocalMap local = test::wall_local_map();
  const std::shared_ptr<const planning::Plan> plan = test::plan_through_wall(local);
  const auto closest_to_wall = [&](bool filter, double max_acceleration) {
    ReactiveParams params;
    params.safety.filter = filter;
    params.max_acceleration = max_acceleration;
    ReactiveController c{params, clf::ClfParams{}, RobotParams{}};
    Pose2 pose{1.0, 3.0, 0.0};
    double nearest = 10.0;
    for (int k = 0; k < 300 * 20; ++k) {
      const double t = k / 300.0;
      const ReactiveOutput out = c.tick(pose, t, t, plan, t);
      pose = integrate_constant_command(pose, out.command, 1.0 / 300.0);
      nearest = std::min(nearest, 3.0 - pose.x);  // to the wall's face
    }
    return nearest;
  };
  // The barrier keeps the disc barrier_margin off the wall's squares, less
  // half a cell diagonal (the robot inside its cell) and what the ramp's
  // 1 m/s^2 lets it overshoot while braking (about 1 cm; the filter runs
  // before the ramp).
  const double footprint = RobotParams{}.footprint_radius;
  const double kept = footprint + SafetyParams{}.barrier_margin - 0.5 * std::sqrt(2.0) * 0.05;
  EXPECT_GT(closest_to_wall(true, 1.0), kept - 0.015);
  EXPECT_GT(closest_to_wall(true, 0.0), kept - 1e-3);  // no ramp: no overshoot
  EXPECT_LT(closest_to_wall(false, 1.0), footprint);
  // A ramp too weak for the barrier's braking is refused.
  ReactiveParams weak;
  weak.max_acceleration = 0.5;
  EXPECT_THROW((ReactiveController{weak, clf::ClfParams{}, RobotParams{}}), ParameterError);
  weak.safety.filter = false;
  EXPECT_NO_THROW((ReactiveController{weak, clf::ClfParams{}, RobotParams{}}));
}

// No velocity within the limits meets the constraint (it needs more lateral
// speed than 0.2 m/s): the filter gives the most it can along the
// constraint and keeps the rest of the command, also for a constraint along
// a body axis (a tie between corners, once a full-speed dash either way).
TEST(SafetyFilter, AnInfeasibleConstraintKeepsTheRestOfTheCommand) {
  for (const double ax : {0.0, 6e-17, -6e-17}) {
    const VelocityConstraint c{{ax, 1.0}, 0.3};
    const FilteredVelocity f =
        filter_velocity({0.1, 0.0}, std::span<const VelocityConstraint>(&c, 1), {0.7, 0.2});
    EXPECT_FALSE(f.feasible);
    EXPECT_NEAR(f.velocity.y, 0.2, 1e-9) << "a.x = " << ax;
    EXPECT_NEAR(f.velocity.x, 0.1, 1e-6) << "a.x = " << ax;
  }
  const VelocityConstraint c{{1.0, 0.0}, 0.9};  // needs v_x >= 0.9 > 0.7
  const FilteredVelocity f =
      filter_velocity({0.3, -0.1}, std::span<const VelocityConstraint>(&c, 1), {0.7, 0.2});
  EXPECT_NEAR(f.velocity.x, 0.7, 1e-9);
  EXPECT_NEAR(f.velocity.y, -0.1, 1e-6);
  // A non-finite command is a stop.
  EXPECT_EQ(
      filter_velocity({NAN, 0.0}, std::span<const VelocityConstraint>(&c, 1), {0.7, 0.2}).velocity,
      (Vec2{0.0, 0.0}));
}

// With no fresh plan (none is found from inside an obstacle's margin) the
// robot inside the barrier backs away along the clearance gradient until it
// is out, then stands; outside the barrier a stale plan is a stop.
TEST(Controller, AStalePlanBacksARobotOutOfTheBarrier) {
  const map::LocalMap local = test::wall_local_map();
  const std::shared_ptr<const planning::Plan> p = test::plan_through_wall(local);
  ReactiveController c{ReactiveParams{}, clf::ClfParams{}, RobotParams{}};
  // 0.2 m from the wall's cells (centre 2.8, clearance 0.225 to the centres).
  Pose2 pose{2.8, 3.0, 0.0};
  const double plan_time = -10.0;  // stale
  ReactiveOutput out = c.tick(pose, 0.0, 0.0, p, plan_time);
  EXPECT_EQ(out.stop_cause, StopCause::kNone);
  EXPECT_EQ(out.behavior, Behavior::kWalk);
  EXPECT_TRUE(out.safety_active);
  EXPECT_EQ(out.target, pose.position());
  for (int k = 1; k < 300 * 5; ++k) {
    const double t = k / 300.0;
    out = c.tick(pose, t, t, p, plan_time);
    pose = integrate_constant_command(pose, out.command, 1.0 / 300.0);
  }
  // Out of the barrier: the disc barrier_margin off the wall's squares, less
  // half a cell diagonal.
  EXPECT_GE(3.0 - pose.x, RobotParams{}.footprint_radius + SafetyParams{}.barrier_margin -
                              0.5 * std::sqrt(2.0) * 0.05);
  EXPECT_LT(std::abs(pose.y - 3.0), 1e-9);   // straight back
  EXPECT_EQ(out.behavior, Behavior::kStop);  // and standing
  ReactiveParams off;
  off.safety.filter = false;
  ReactiveController plain{off, clf::ClfParams{}, RobotParams{}};
  EXPECT_EQ(plain.tick({2.8, 3.0, 0.0}, 0.0, 0.0, p, plan_time).behavior, Behavior::kStop);
}

// --- Moving obstacles --------------------------------------------------------

// Property (issue 17): with many constraints (a static barrier and up to ten
// movers' barriers), the filter never changes a command that meets them all,
// and a changed command meets them all whenever the problem is feasible; a
// brute-force grid finds no feasible point where the filter says there is none.
TEST(SafetyFilter, ManyConstraintsKeepAGoodCommandAndMeetEveryConstraintOtherwise) {
  Rng rng(29);
  int kept = 0, changed = 0;
  const Vec2 limits{0.7, 0.2};
  for (int trial = 0; trial < 400; ++trial) {
    std::vector<VelocityConstraint> cs(1 + rng.uniform_index(11));
    for (auto& c : cs) {
      const double angle = rng.uniform(-kPi, kPi);
      c.a = {std::cos(angle), std::sin(angle)};
      c.b = rng.uniform(-0.8, 0.15);
    }
    const Vec2 u0{rng.uniform(-0.7, 0.7), rng.uniform(-0.2, 0.2)};
    const FilteredVelocity f = filter_velocity(u0, cs, limits);
    if (smallest_slack(u0, cs) >= 0.0) {
      ASSERT_FALSE(f.changed) << "trial " << trial;
      ASSERT_EQ(f.velocity, u0) << "trial " << trial;
      ++kept;
      continue;
    }
    ++changed;
    ASSERT_TRUE(f.changed) << "trial " << trial;
    if (f.feasible) {
      ASSERT_GE(smallest_slack(f.velocity, cs), -1e-7) << "trial " << trial;
    } else {
      double most = -std::numeric_limits<double>::infinity();
      for (int i = 0; i <= 200; ++i) {
        for (int j = 0; j <= 200; ++j)
          most = std::max(most, smallest_slack({-0.7 + 1.4 * i / 200, -0.2 + 0.4 * j / 200}, cs));
      }
      ASSERT_LT(most, 1e-3) << "trial " << trial << ": the grid found a feasible point";
    }
  }
  EXPECT_GT(kept, 20);
  EXPECT_GT(changed, 100);
}

TEST(MoverConstraints, LimitTheClosingSpeedToGammaH) {
  SafetyParams params;
  const double footprint = 0.2;
  // A mover 2 m ahead of a robot facing +x, walking towards it at 0.5 m/s,
  // measured 0.1 s ago (it is predicted 5 cm nearer).
  const TrackedObject o{{2.05, 0.0}, {-0.5, 0.0}, 0.3, -0.1};
  std::array<VelocityConstraint, 2> out{};
  ASSERT_EQ(mover_constraints({0.0, 0.0, 0.0}, 0.0, o, footprint, params, out), 1u);
  const double h = 2.0 - (footprint + 0.3 + params.mover_margin);
  EXPECT_NEAR(out[0].a.x, -1.0, 1e-12);
  EXPECT_NEAR(out[0].a.y, 0.0, 1e-12);
  EXPECT_NEAR(out[0].b, 0.5 - params.mover_rate * h, 1e-12);  // v_x <= gamma h - 0.5
  // In the body frame: a robot turned by 90 degrees gets the same world constraint.
  ASSERT_EQ(mover_constraints({0.0, 0.0, kPi / 2}, 0.0, o, footprint, params, out), 1u);
  EXPECT_NEAR(out[0].a.x, 0.0, 1e-12);
  EXPECT_NEAR(out[0].a.y, 1.0, 1e-12);
  // Beyond the influence distance, or not finite: nothing.
  EXPECT_EQ(mover_constraints({-5.0, 0.0, 0.0}, 0.0, o, footprint, params, out), 0u);
  const TrackedObject nan{{NAN, 0.0}, {0.0, 0.0}, 0.3, 0.0};
  EXPECT_EQ(mover_constraints({0.0, 0.0, 0.0}, 0.0, nan, footprint, params, out), 0u);
}

TEST(MoverConstraints, TheLookAheadSendsTheRobotToTheSideItPassesOn) {
  SafetyParams params;
  params.mover_lookahead = 2.0;
  std::array<VelocityConstraint, 2> out{};
  // Oncoming, 0.2 m to the robot's left of the mover's way: pass on the left.
  const TrackedObject left{{1.2, -0.2}, {-0.7, 0.0}, 0.3, 0.0};
  ASSERT_EQ(mover_constraints({0.0, 0.0, 0.0}, 0.0, left, 0.2, params, out), 2u);
  EXPECT_GT(out[1].a.y, 0.99);  // move +y
  EXPECT_GT(out[1].b, 0.0);
  // Dead ahead: the mover's left, the robot's right (each keeps right).
  const TrackedObject ahead{{1.2, 0.0}, {-0.7, 0.0}, 0.3, 0.0};
  ASSERT_EQ(mover_constraints({0.0, 0.0, 0.0}, 0.0, ahead, 0.2, params, out), 2u);
  EXPECT_LT(out[1].a.y, -0.99);
  // Walking away, or passing clear: the distance barrier only.
  const TrackedObject away{{2.0, 0.0}, {0.7, 0.0}, 0.3, 0.0};
  EXPECT_EQ(mover_constraints({0.0, 0.0, 0.0}, 0.0, away, 0.2, params, out), 1u);
  const TrackedObject clear{{1.2, 1.5}, {-0.7, 0.0}, 0.3, 0.0};
  EXPECT_EQ(mover_constraints({0.0, 0.0, 0.0}, 0.0, clear, 0.2, params, out), 1u);
  // Off by default.
  EXPECT_EQ(mover_constraints({0.0, 0.0, 0.0}, 0.0, ahead, 0.2, SafetyParams{}, out), 1u);
}

/// A plan from (1, 3) to (2.9, 3) at heading @p theta without a clearance
/// layer: the movers' barriers alone.
std::shared_ptr<const planning::Plan> plan_without_walls(double theta) {
  auto plan = std::make_shared<planning::Plan>(*test::plan_through_wall(test::wall_local_map()));
  plan->clearance.reset();
  plan->wayposes = {{1.0, 3.0, theta}, {2.9, 3.0, theta}};
  return plan;
}

// A person walks straight at a robot that follows its plan towards them: the
// filter (after the ramp too) backs it away, so the gap never closes below
// the margin less a tick's motion; without the filter they collide.
TEST(Controller, BacksAwayFromAnOncomingMoverFasterThanTheRampAllows) {
  const std::shared_ptr<const planning::Plan> p = plan_without_walls(0.0);
  const auto smallest_gap = [&](bool filter) {
    ReactiveParams params;
    params.safety.filter = filter;
    ReactiveController c{params, clf::ClfParams{}, RobotParams{}};
    Pose2 pose{1.0, 3.0, 0.0};
    double gap = 10.0;
    for (int k = 0; k < 300 * 6; ++k) {
      const double t = k / 300.0;
      const Vec2 q{4.5 - 0.5 * t, 3.0};  // walks at 0.5 m/s towards the robot
      const TrackedObject o{q, {-0.5, 0.0}, 0.3, t};
      c.set_tracked(std::span<const TrackedObject>(&o, 1));
      const ReactiveOutput out = c.tick(pose, t, t, p, t);
      pose = integrate_constant_command(pose, out.command, 1.0 / 300.0);
      gap = std::min(gap, (pose.position() - q).norm() - 0.3 - RobotParams{}.footprint_radius);
    }
    return gap;
  };
  EXPECT_GT(smallest_gap(true), SafetyParams{}.mover_margin - 0.01);
  EXPECT_LT(smallest_gap(false), 0.0);
}

// A person walks at 0.7 m/s at a robot 0.44 m off their line, inside the
// mover margin: the barrier can be met only by backing at full speed (or not
// at all), since 0.2 m/s sideways cannot open the gap, so the filter also
// turns the body's backward axis towards the barrier's gradient (clockwise
// here), and the robot gets out of the person's way instead of being walked
// backwards in front of them (movers_oncoming_corridor seed 61: 3.6 s in
// contact).
TEST(Controller, TurnsToGetOutOfTheWayOfAPersonItCannotSidestep) {
  const std::shared_ptr<const planning::Plan> p = plan_without_walls(0.26);
  ReactiveController c{ReactiveParams{}, clf::ClfParams{}, RobotParams{}};
  Pose2 pose{1.0, 3.0, 0.26};
  double gap = 10.0;
  double least_x = pose.x;
  for (int k = 0; k < 300 * 4; ++k) {
    const double t = k / 300.0;
    const Vec2 q{1.45 - 0.7 * t, 2.56};
    const TrackedObject o{q, {-0.7, 0.0}, 0.3, t};
    c.set_tracked(std::span<const TrackedObject>(&o, 1));
    const ReactiveOutput out = c.tick(pose, t, t, p, t);
    pose = integrate_constant_command(pose, out.command, 1.0 / 300.0);
    gap = std::min(gap, (pose.position() - q).norm() - 0.3 - RobotParams{}.footprint_radius);
    least_x = std::min(least_x, pose.x);
  }
  EXPECT_GT(gap, 0.12);  // it starts 0.13 m off the person's disc
  // Walked back about a metre (without the turn: 2.8 m, at the person's
  // speed, for the whole 4 s), and on its way to the goal again.
  EXPECT_GT(least_x, -0.5);
  EXPECT_GT(pose.x, 0.5);
  EXPECT_GT(pose.y, 3.0);  // out of the person's way, on its own side
}

// A robot stands at its goal with its back to a wall when a person walks
// straight at it: no command meets both barriers (the wall behind, 0.2 m/s
// sideways), and the filter keeps the wall's: the robot sidesteps and turns
// as it can, and never backs into the wall (weighed alike, the movers'
// barrier walked it backwards into a pillar at full speed: lab crowd, seed
// 78).
TEST(Controller, APersonDoesNotPushTheRobotIntoAWall) {
  const map::LocalMap local = test::wall_local_map();
  auto plan = std::make_shared<planning::Plan>(*test::plan_through_wall(local));
  const double footprint = RobotParams{}.footprint_radius;
  const double kept = footprint + SafetyParams{}.barrier_margin - 0.5 * std::sqrt(2.0) * 0.05;
  const Pose2 start{3.0 - kept - 0.05, 3.0, kPi};  // 5 cm more than the barrier keeps
  plan->wayposes = {start, start};
  const std::shared_ptr<const planning::Plan> p = plan;
  ReactiveController c{ReactiveParams{}, clf::ClfParams{}, RobotParams{}};
  Pose2 pose = start;
  double nearest_wall = 10.0;
  bool stepped_aside = false;
  for (int k = 0; k < 300 * 5; ++k) {
    const double t = k / 300.0;
    const Vec2 q{0.5 + 0.7 * t, 3.1};  // walks at the robot at 0.7 m/s
    const TrackedObject o{q, {0.7, 0.0}, 0.3, t};
    c.set_tracked(std::span<const TrackedObject>(&o, 1));
    const ReactiveOutput out = c.tick(pose, t, t, p, t);
    pose = integrate_constant_command(pose, out.command, 1.0 / 300.0);
    nearest_wall = std::min(nearest_wall, 3.0 - pose.x);
    stepped_aside = stepped_aside || std::abs(pose.y - 3.0) > 0.05;
  }
  EXPECT_GT(nearest_wall, kept - 0.015);  // as a robot the barrier stops alone
  EXPECT_TRUE(stepped_aside);
}

}  // namespace
}  // namespace clfnav::reactive
