// Escape from a tight start: the clearance ratchet of ClfRrtStar (see
// planner.hpp), the start_in_collision status, and trees that do not change
// for starts with the normal clearance.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <clfnav/core/random.hpp>
#include <clfnav/map/local_map.hpp>
#include <clfnav/planning/planner.hpp>

#include "support/floor_world.hpp"

namespace clfnav::planning {
namespace {

map::GridMap floor_with(const std::function<bool(Vec2)>& blocked) {
  return test::centred_floor(blocked);
}

map::LocalMap local_of(const map::GridMap& m) {
  return map::LocalMapBuilder(map::LocalMapParams{}).build(m, {0.0, 0.0, 0.0});
}

double clearance(const map::LocalMap& local, Vec2 p) {
  return static_cast<double>(local.clearance_at(p));
}

StopCondition iterations(std::size_t n) {
  StopCondition s;
  s.max_iterations = n;
  return s;
}

/// The scene of planner_test.cpp: a wall segment and a box.
map::GridMap wall_and_box() {
  return floor_with([](Vec2 c) {
    const bool in_wall = c.x > -0.2 && c.x < 0.2 && c.y > -2.0 && c.y < 2.5;
    const bool in_box = c.x > 1.5 && c.x < 2.2 && c.y > -3.0 && c.y < -2.2;
    return in_wall || in_box;
  });
}

/// An independent check of the ratchet on a plan's dense trajectory with the
/// spacing-free N: the running level q starts at max(F, c(start) - 1e-3),
/// rises with every sample's clearance - 1e-3 until it reaches N, and every
/// sample needs more than min(N, q) (the planner's per-sample N_i >= N) and
/// is free for the footprint. Returns the first offending sample or -1.
long ratchet_violation(const map::LocalMap& local, const std::vector<Pose2>& trajectory,
                       double footprint, double normal) {
  const double half_diagonal = 0.5 * std::sqrt(2.0) * local.geometry().resolution;
  if (trajectory.empty()) return -1;
  double q = std::max(footprint + half_diagonal, clearance(local, trajectory[0].position()) - 1e-3);
  for (std::size_t k = 0; k < trajectory.size(); ++k) {
    const double c = clearance(local, trajectory[k].position());
    if (!local.is_free(trajectory[k].position(), footprint)) return static_cast<long>(k);
    if (!(c > std::min(normal, q))) return static_cast<long>(k);
    if (q < normal) q = std::max(q, c - 1e-3);
  }
  return -1;
}

TEST(Escape, StatusNames) {
  EXPECT_EQ(to_string(PlanStatus::kStartInCollision), "start_in_collision");
  EXPECT_EQ(to_string(PlanStatus::kInvalidStart), "invalid_start");
}

// (a) A start one cell inside the margin beside a wall in open space. Today's
// rule (every edge of the cycle needs only the start's clearance) would let
// the plan take the gap between two boxes that is narrower than the normal
// requirement but wider than the start's clearance (with it, seeds 3, 4, 5
// gave plans with 0.30, 0.35, 0.30 m of clearance more than 1 m from the
// start); the ratchet does not: once the path has left the wall it needs the
// full margin.
TEST(Escape, TightStartBesideAWallOnlyRelaxesTheWayOut) {
  // Wall cells x in {-1.175, ..., -1.025}; two boxes at x in (0.3, 0.7)
  // leave a gap whose two middle rows (y = +-0.025) have clearance 0.35.
  const map::GridMap global = floor_with([](Vec2 c) {
    const bool wall = c.x > -1.2 && c.x < -1.0 && std::abs(c.y) < 2.0;
    const bool boxes = c.x > 0.3 && c.x < 0.7 && std::abs(c.y) > 0.35 && std::abs(c.y) < 1.5;
    return wall || boxes;
  });
  const map::LocalMap local = local_of(global);
  const Pose2 start{-0.725, 0.01, kPi / 2};  // clearance 0.30, heading along the wall
  const Vec2 goal{2.27, 0.0};                // 3 m away, behind the gap
  for (const std::uint64_t seed : {3, 4, 5}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    ClfRrtStar planner(PlannerParams{}, clf::ClfParams{}, RobotParams{});
    ASSERT_EQ(planner.reset(local, start, goal, seed), PlanStatus::kReady) << planner.reason();
    const double normal = planner.clearance_normal();
    const double footprint = RobotParams{}.footprint_radius;
    const double c0 = clearance(local, start.position());
    const double gap = clearance(local, {0.5, 0.01});
    // One cell inside the margin; the gap is wider than the start's clearance
    // but narrower than the normal requirement.
    ASSERT_GT(c0, normal - 0.1);
    ASSERT_LT(c0, normal - 0.05);
    ASSERT_GT(gap, c0 + 0.01);
    ASSERT_LT(gap, normal - 0.01);
    EXPECT_DOUBLE_EQ(planner.clearance_level(0), c0 - 1e-3);
    const Plan p = planner.solve(iterations(3000));
    ASSERT_EQ(p.status, PlanStatus::kExact) << p.reason;
    EXPECT_LE((p.wayposes.back().position() - goal).norm(), PlannerParams{}.goal_tolerance);
    EXPECT_FALSE(planner.check_invariants()) << *planner.check_invariants();
    std::size_t far = 0;
    for (std::size_t k = 0; k < p.trajectory.size(); ++k) {
      const Vec2 q = p.trajectory[k].position();
      ASSERT_GE(clearance(local, q), c0 - 1e-3) << "sample " << k;
      if ((q - start.position()).norm() > 1.0) {
        ++far;
        ASSERT_GT(clearance(local, q), normal)
            << "sample " << k << " at (" << q.x << ", " << q.y << ") is "
            << (q - start.position()).norm() << " m from the start";
      }
    }
    EXPECT_GT(far, 10u);
    EXPECT_EQ(ratchet_violation(local, p.trajectory, footprint, normal), -1);
    // Every node that is more than 1 m from the start needs the full margin.
    for (std::size_t i = 0; i < planner.tree().size(); ++i) {
      const auto id = static_cast<NodeId>(i);
      if ((planner.tree().node(id).pose.position() - start.position()).norm() > 1.0 &&
          clearance(local, planner.tree().node(id).pose.position()) > normal + 0.05) {
        EXPECT_GE(planner.clearance_level(id), normal) << "node " << i;
      }
    }
  }
}

// (b) A corridor just wider than 2 (footprint + half a cell diagonal) but
// narrower than the normal requirement, with the start inside it, opening
// into open space.
TEST(Escape, TightCorridorLeadsOutIntoOpenSpace) {
  // Free cell centres |y| <= 0.225 for x < 1: 0.5 m between the blocked
  // cells' edges; only the two middle rows (y = +-0.025, clearance 0.25) are
  // free for the footprint.
  const map::GridMap global =
      floor_with([](Vec2 c) { return c.x < 1.0 && std::abs(c.y) > 0.25 && c.x > -3.0; });
  const map::LocalMap local = local_of(global);
  const Pose2 start{-1.0, 0.01, 0.0};
  const Vec2 goal{2.5, 1.0};
  ClfRrtStar planner(PlannerParams{}, clf::ClfParams{}, RobotParams{});
  ASSERT_EQ(planner.reset(local, start, goal, 5), PlanStatus::kReady) << planner.reason();
  const double normal = planner.clearance_normal();
  const double footprint = RobotParams{}.footprint_radius;
  const double c0 = clearance(local, start.position());
  const double half_diagonal = 0.5 * std::sqrt(2.0) * 0.05;
  ASSERT_GT(c0, footprint + half_diagonal);
  ASSERT_LT(c0, normal);
  const Plan p = planner.solve(iterations(6000));
  ASSERT_EQ(p.status, PlanStatus::kExact) << p.reason;
  EXPECT_FALSE(planner.check_invariants()) << *planner.check_invariants();
  for (std::size_t k = 0; k < p.trajectory.size(); ++k)
    ASSERT_GE(clearance(local, p.trajectory[k].position()), c0 - 1e-3) << "sample " << k;
  EXPECT_EQ(ratchet_violation(local, p.trajectory, footprint, normal), -1);
  // Out in the open the plan keeps the normal clearance.
  for (const Pose2& q : p.trajectory) {
    if (q.x > 2.0) {
      ASSERT_GT(clearance(local, q.position()), normal);
    }
  }

  // Warm start: from the same pose the kept branch passes the same ratchet;
  // from a pose in the open (normal clearance), the corridor is blocked for
  // it and the tree starts afresh.
  ASSERT_GE(p.wayposes.size(), 3u);
  ASSERT_EQ(planner.warm_start(local, start, goal, 6, p, 1), PlanStatus::kReady);
  EXPECT_TRUE(planner.warm_started());
  EXPECT_FALSE(planner.check_invariants()) << *planner.check_invariants();
  const Plan next = planner.solve(iterations(300));
  ASSERT_EQ(next.status, PlanStatus::kExact) << next.reason;
  EXPECT_EQ(next.wayposes[1].position(), p.wayposes[1].position());
  EXPECT_FALSE(planner.check_invariants()) << *planner.check_invariants();
  const Pose2 outside{-3.5, 0.01, 0.0};
  ASSERT_GT(clearance(local, outside.position()), normal + 0.1);
  ASSERT_EQ(planner.warm_start(local, outside, goal, 7, p, 1), PlanStatus::kReady);
  EXPECT_FALSE(planner.warm_started());
}

// (c) A start whose footprint disc touches a blocked cell.
TEST(Escape, StartInCollisionHasItsOwnStatus) {
  const map::GridMap global = floor_with([](Vec2 c) { return c.x > -0.2 && c.x < 0.2; });
  const map::LocalMap local = local_of(global);
  ClfRrtStar planner(PlannerParams{}, clf::ClfParams{}, RobotParams{});
  const double footprint = RobotParams{}.footprint_radius;
  // Clearances 0.2 and 0.15 (cell centres that far from the wall's), not
  // more than the footprint + half a cell diagonal (0.235): the disc
  // overlaps a blocked cell; and a start inside the wall.
  for (const Pose2 start :
       {Pose2{-0.375, 0.01, 0.0}, Pose2{-0.325, 0.01, 0.0}, Pose2{0.0, 0.0, 0.0}}) {
    ASSERT_FALSE(local.is_free(start.position(), footprint));
    EXPECT_EQ(planner.reset(local, start, {-3.0, 0.0}, 1), PlanStatus::kStartInCollision);
    const std::string& reason = planner.reason();
    EXPECT_NE(reason.find("in collision"), std::string::npos) << reason;
    EXPECT_NE(reason.find("clearance " + format_value(clearance(local, start.position())) + " m"),
              std::string::npos)
        << reason;
    EXPECT_NE(reason.find("footprint " + format_value(footprint) + " m"), std::string::npos)
        << reason;
    const Plan p = planner.solve(iterations(10));
    EXPECT_EQ(p.status, PlanStatus::kStartInCollision);
    EXPECT_EQ(p.reason, reason);
  }
  // One more cell away it is free: a tight start, not a collision.
  ASSERT_TRUE(local.is_free({-0.425, 0.01}, footprint));
  EXPECT_EQ(planner.reset(local, {-0.425, 0.01, 0.0}, {-3.0, 0.0}, 1), PlanStatus::kReady);
  // Non-finite or outside starts keep invalid_start.
  EXPECT_EQ(planner.reset(local, {NAN, 0.0, 0.0}, {-3.0, 0.0}, 1), PlanStatus::kInvalidStart);
  EXPECT_EQ(planner.reset(local, {40.0, 0.0, 0.0}, {-3.0, 0.0}, 1), PlanStatus::kInvalidStart);
  EXPECT_NE(planner.reason().find("outside the local map"), std::string::npos);
}

// A start in collision gets no tree (above), but a way out: the steepest
// ascent of the clearance, every step clearer than the last, to the normal
// clearance (or the ascent's top), heading kept; from its end the planner
// plans again. A centre inside the wall has none.
TEST(Escape, AStartInCollisionStepsOutAlongTheClearance) {
  const map::GridMap global = floor_with([](Vec2 c) { return c.x > -0.2 && c.x < 0.2; });
  const map::LocalMap local = local_of(global);
  const double footprint = RobotParams{}.footprint_radius;
  const double half_diagonal = 0.5 * std::sqrt(2.0) * local.geometry().resolution;
  const double normal = footprint + half_diagonal + PlannerParams{}.clearance_margin;
  Rng rng(20261218);
  for (int k = 0; k < 40; ++k) {
    // Overlapping the wall on either side, at any heading.
    const double side = k % 2 == 0 ? -1.0 : 1.0;
    const Pose2 start{side * rng.uniform(0.21, 0.39), rng.uniform(-2.0, 2.0),
                      rng.uniform(-kPi, kPi)};
    ASSERT_TRUE(start_collision(local, start.position(), footprint).has_value());
    const std::optional<Plan> out = escape_plan(local, start, footprint, normal, 0.15);
    ASSERT_TRUE(out.has_value()) << start.x;
    EXPECT_EQ(out->status, PlanStatus::kApproximate);
    EXPECT_NE(out->reason.find("in collision"), std::string::npos) << out->reason;
    ASSERT_GE(out->wayposes.size(), 2U);
    EXPECT_EQ(out->wayposes.front().position(), start.position());
    EXPECT_EQ(out->waypose_samples.size(), out->wayposes.size());
    double last = clearance(local, start.position());
    // The ascent, then the carrot 0.15 m and half a cell beyond it.
    ASSERT_GE(out->wayposes.size(), 3U);
    const std::size_t n = out->wayposes.size() - 1;
    EXPECT_NEAR((out->wayposes[n].position() - out->wayposes[n - 1].position()).norm(),
                0.15 + 0.025, 1e-9);
    for (std::size_t i = 1; i < n; ++i) {
      const Pose2& w = out->wayposes[i];
      EXPECT_GT(clearance(local, w.position()), last) << "step " << i;
      last = clearance(local, w.position());
      EXPECT_EQ(w.theta, start.theta);
      EXPECT_GT(side * w.x, 0.2);  // on the start's side of the wall
    }
    EXPECT_GE(last, normal);
    // From there the planner plans.
    ClfRrtStar planner(PlannerParams{}, clf::ClfParams{}, RobotParams{});
    EXPECT_EQ(planner.reset(local, out->wayposes[n - 1], {side * 3.0, 0.0}, 1), PlanStatus::kReady)
        << planner.reason();
  }
  // Inside the wall, or outside the map: no way out.
  EXPECT_FALSE(escape_plan(local, {0.0, 0.0, 0.0}, footprint, normal, 0.15).has_value());
  EXPECT_FALSE(escape_plan(local, {40.0, 0.0, 0.0}, footprint, normal, 0.15).has_value());
}

// (d) Starts with the normal clearance: the trees are the ones of the planner
// before the ratchet (values recorded with it, same seed, same inputs), and
// re-recorded when the collision test became every cell of each chord
// between samples (the levels, checked below, still never move).
TEST(Escape, NormalStartsGiveTheSameTreesAsBefore) {
  // Recorded with Steer's CLF alone (before the turn into the field of view
  // and the reactive loop's shaping), without the dynamic domain and without
  // informed sampling.
  PlannerParams recorded;
  recorded.turn_in_place = false;
  recorded.model_reactive = false;
  recorded.domain_radius = 0.0;
  recorded.informed_sampling = false;
  struct Expected {
    Pose2 start;
    Vec2 goal;
    std::uint64_t seed;
    std::size_t nodes;
    double cost;
    std::uint64_t hash;
    std::size_t warm_nodes;
    double warm_cost;
    std::uint64_t warm_hash;
  };
  // Start clearances 2.8, 2.8, 2.35, 0.45, 0.5, 0.4, 0.4 m (N = 0.385 m): the
  // last ones are where the old rule capped the per-sample requirement at the
  // start's clearance, which the ratchet keeps for them.
  const Expected cases[] = {
      {{-3.0, 0.0, 0.0},
       {3.0, 0.5},
       5,
       1037,
       12.739058674115309,
       12398859615275048608ULL,
       233,
       12.360429432397208,
       5247495272313877567ULL},
      {{-3.0, -1.0, 0.5},
       {3.0, 1.5},
       11,
       1014,
       11.729599678881725,
       3873635301802652288ULL,
       237,
       11.664325355814984,
       16421108909873235559ULL},
      {{2.5, 2.5, -1.0},
       {-3.0, -3.0},
       3,
       1056,
       15.072438574807151,
       4799619952240548098ULL,
       213,
       15.729157533845923,
       1303923066519593985ULL},
      {{-0.62, 0.5, kPi},
       {-3.0, 1.0},
       8,
       1128,
       2.2820270593727359,
       4853519147973100003ULL,
       215,
       2.2820270593727359,
       8708196259305840804ULL},
      {{-0.6, -2.3, 0.0},
       {3.0, 0.0},
       9,
       891,
       6.0738615527634199,
       16770905928172585336ULL,
       204,
       5.9887854012550372,
       1913488090112427311ULL},
      {{-0.575, 0.3, kPi},
       {-3.0, 1.0},
       4,
       1097,
       2.5091540642977868,
       14369304092398593486ULL,
       235,
       2.5511405188922165,
       5099524539141985332ULL},
      {{-0.57, -1.0, 2.0},
       {-2.0, -3.0},
       6,
       1107,
       3.732649753464194,
       1754284308791142242ULL,
       211,
       3.8173945439558539,
       10096092491715694316ULL},
  };
  const map::GridMap global = wall_and_box();
  const map::LocalMap local = local_of(global);
  for (const Expected& e : cases) {
    SCOPED_TRACE("start (" + format_value(e.start.x) + ", " + format_value(e.start.y) + ")");
    ClfRrtStar planner(recorded, clf::ClfParams{}, RobotParams{});
    ASSERT_EQ(planner.reset(local, e.start, e.goal, e.seed), PlanStatus::kReady);
    ASSERT_GE(clearance(local, e.start.position()) - 1e-3, planner.clearance_normal());
    const Plan plan = planner.solve(iterations(1500));
    ASSERT_EQ(plan.status, PlanStatus::kExact);
    EXPECT_FALSE(planner.check_invariants()) << *planner.check_invariants();
    // The level never moves from the root's: the old rule on every edge.
    for (std::size_t i = 0; i < planner.tree().size(); ++i)
      ASSERT_EQ(planner.clearance_level(static_cast<NodeId>(i)), planner.clearance_level(0));
    ASSERT_GE(plan.wayposes.size(), 3u);
    ASSERT_EQ(planner.warm_start(local, plan.wayposes[0], e.goal, e.seed + 100, plan, 1),
              PlanStatus::kReady);
    EXPECT_TRUE(planner.warm_started());
    const Plan warm = planner.solve(iterations(300));
#if defined(__x86_64__)
    // Recorded on x86-64 (g++ 12, glibc); bit-exact values elsewhere may
    // differ in the last digits, and with them the trees.
    EXPECT_EQ(planner.tree().size(), e.warm_nodes);
    EXPECT_NEAR(warm.cost, e.warm_cost, 1e-12 * e.warm_cost);
    EXPECT_EQ(planner.tree().hash(), e.warm_hash);
    // The first tree once more (warm_start replaced it).
    ClfRrtStar again(recorded, clf::ClfParams{}, RobotParams{});
    ASSERT_EQ(again.reset(local, e.start, e.goal, e.seed), PlanStatus::kReady);
    const Plan first = again.solve(iterations(1500));
    EXPECT_EQ(again.tree().size(), e.nodes);
    EXPECT_NEAR(first.cost, e.cost, 1e-12 * e.cost);
    EXPECT_EQ(again.tree().hash(), e.hash);
#else
    (void)warm;
#endif
  }
}

// (e) Property: on seeded random maps, from random tight starts, the tree
// invariants (with the ratchet recomputed from the root) hold during and
// after solve, and the plans pass an independent ratchet check.
TEST(Escape, InvariantsHoldFromRandomTightStarts) {
  Rng rng(2024);
  int tested = 0;
  int exact = 0;
  for (int trial = 0; trial < 60 && tested < 12; ++trial) {
    // Random boxes and discs.
    struct Box {
      Vec2 lo, hi;
    };
    struct Disc {
      Vec2 c;
      double r;
    };
    std::vector<Box> boxes;
    std::vector<Disc> discs;
    const std::size_t n_boxes = 3 + rng.uniform_index(6);
    for (std::size_t k = 0; k < n_boxes; ++k) {
      const Vec2 c{rng.uniform(-3.5, 3.5), rng.uniform(-3.5, 3.5)};
      const Vec2 h{rng.uniform(0.05, 1.2), rng.uniform(0.05, 1.2)};
      boxes.push_back({c - h, c + h});
    }
    const std::size_t n_discs = rng.uniform_index(5);
    for (std::size_t k = 0; k < n_discs; ++k)
      discs.push_back({{rng.uniform(-3.5, 3.5), rng.uniform(-3.5, 3.5)}, rng.uniform(0.1, 0.8)});
    const map::GridMap global = floor_with([&](Vec2 p) {
      for (const Box& b : boxes)
        if (p.x > b.lo.x && p.x < b.hi.x && p.y > b.lo.y && p.y < b.hi.y) return true;
      for (const Disc& d : discs)
        if ((p - d.c).norm() < d.r) return true;
      return false;
    });
    const map::LocalMap local = local_of(global);
    ClfRrtStar planner(PlannerParams{}, clf::ClfParams{}, RobotParams{});
    const double footprint = RobotParams{}.footprint_radius;
    // A tight start (free, but with less than the normal clearance) and a
    // free goal 2-5 m away.
    const double normal =
        footprint + 0.5 * std::sqrt(2.0) * 0.05 + PlannerParams{}.clearance_margin;
    Pose2 start{};
    bool found = false;
    for (int k = 0; k < 4000 && !found; ++k) {
      start = {rng.uniform(-3.5, 3.5), rng.uniform(-3.5, 3.5), rng.uniform(-kPi, kPi)};
      found = local.is_free(start.position(), footprint) &&
              clearance(local, start.position()) < normal - 1e-3;
    }
    if (!found) continue;
    Vec2 goal{};
    found = false;
    for (int k = 0; k < 4000 && !found; ++k) {
      goal = {rng.uniform(-3.5, 3.5), rng.uniform(-3.5, 3.5)};
      const double d = (goal - start.position()).norm();
      found = d > 2.0 && d < 5.0 && local.is_free(goal, footprint);
    }
    if (!found) continue;
    ++tested;
    SCOPED_TRACE("trial " + std::to_string(trial));
    ASSERT_EQ(planner.reset(local, start, goal, 100 + static_cast<std::uint64_t>(trial)),
              PlanStatus::kReady);
    ASSERT_LT(planner.clearance_level(0), planner.clearance_normal());
    for (int round = 0; round < 8; ++round) {
      (void)planner.solve(iterations(150));
      const auto violation = planner.check_invariants();
      ASSERT_FALSE(violation) << "round " << round << ": " << *violation;
    }
    const Plan p = planner.solve(iterations(300));
    const auto violation = planner.check_invariants();
    ASSERT_FALSE(violation) << *violation;
    // Levels stay in [F, ...) and never fall along a path.
    for (std::size_t i = 1; i < planner.tree().size(); ++i) {
      const auto id = static_cast<NodeId>(i);
      ASSERT_GE(planner.clearance_level(id),
                planner.clearance_level(planner.tree().node(id).parent));
    }
    EXPECT_EQ(ratchet_violation(local, p.trajectory, footprint, planner.clearance_normal()), -1);
    if (p.status == PlanStatus::kExact) ++exact;
    // A warm start along the plan keeps the invariants too.
    if (p.wayposes.size() >= 3) {
      ASSERT_EQ(planner.warm_start(local, start, goal, 7, p, 1), PlanStatus::kReady);
      (void)planner.solve(iterations(200));
      const auto warm_violation = planner.check_invariants();
      ASSERT_FALSE(warm_violation) << *warm_violation;
    }
  }
  EXPECT_GE(tested, 10);
  EXPECT_GE(exact, 1);
}

}  // namespace
}  // namespace clfnav::planning
