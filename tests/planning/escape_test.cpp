// Clearance in ClfRrtStar (see planner.hpp): the floor, the band and its
// cost, tight starts, and the start_in_collision status.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <clfnav/core/random.hpp>
#include <clfnav/map/local_map.hpp>
#include <clfnav/planning/planner.hpp>

namespace clfnav::planning {
namespace {

/// A 12 x 12 m flat floor at 0.05 m (cell centres at 0.025 + 0.05 k) with
/// the cells whose centre satisfies @p blocked made obstacles.
map::GridMap floor_with(const std::function<bool(Vec2)>& blocked) {
  map::GridMap m({0.05, {-6.0, -6.0}, 240, 240});
  (void)m.add_layer(map::layers::kElevation, 0.0f);
  const map::LayerId o = m.add_layer(map::layers::kObstacle, 0.0f);
  const map::GridGeometry& g = m.geometry();
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      if (blocked(g.center({x, y}))) m.at(o, {x, y}) = 1.0f;
    }
  }
  return m;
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

/// An independent check of a plan's dense trajectory: every sample is free
/// for the footprint (LocalMap::is_free) and has more than the start's
/// clearance or the floor F + @p slack. Returns the first offending sample or -1.
long clearance_violation(const map::LocalMap& local, const std::vector<Pose2>& trajectory,
                         double footprint, double slack) {
  if (trajectory.empty()) return -1;
  const double floor = footprint + 0.5 * std::sqrt(2.0) * local.geometry().resolution;
  const double start = clearance(local, trajectory[0].position()) - 1e-3;
  for (std::size_t k = 0; k < trajectory.size(); ++k) {
    const double c = clearance(local, trajectory[k].position());
    if (!local.is_free(trajectory[k].position(), footprint)) return static_cast<long>(k);
    if (!(c > std::min(floor + slack, start))) return static_cast<long>(k);
  }
  return -1;
}

TEST(Escape, StatusNames) {
  EXPECT_EQ(to_string(PlanStatus::kStartInCollision), "start_in_collision");
  EXPECT_EQ(to_string(PlanStatus::kInvalidStart), "invalid_start");
}

// (a) A gap between two boxes narrower than the normal clearance N but wider
// than the floor, on the straight line to the goal, with a short way round
// the boxes: the band's cost makes the way round cheaper, and the plans keep
// N wherever they are more than 1 m from the start (which starts one cell
// inside the margin beside a wall).
TEST(Escape, ANarrowGapLosesToAShortWayRound) {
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
    ASSERT_EQ(planner.reset(local, start, goal, seed), PlanStatus::kExact) << planner.reason();
    const double normal = planner.clearance_normal();
    const double footprint = RobotParams{}.footprint_radius;
    const double c0 = clearance(local, start.position());
    const double gap = clearance(local, {0.5, 0.01});
    ASSERT_GT(c0, planner.clearance_floor() + 0.05);
    ASSERT_LT(c0, normal - 0.05);
    ASSERT_GT(gap, planner.clearance_floor() + 0.05);
    ASSERT_LT(gap, normal - 0.01);
    EXPECT_DOUBLE_EQ(planner.start_level(), c0 - 1e-3);
    const Plan p = planner.solve(iterations(3000));
    ASSERT_EQ(p.status, PlanStatus::kExact) << p.reason;
    EXPECT_LE((p.wayposes.back().position() - goal).norm(), PlannerParams{}.goal_tolerance);
    EXPECT_FALSE(planner.check_invariants()) << *planner.check_invariants();
    EXPECT_EQ(clearance_violation(local, p.trajectory, footprint, 0.0), -1);
    std::size_t far = 0;
    for (std::size_t k = 0; k < p.trajectory.size(); ++k) {
      const Vec2 q = p.trajectory[k].position();
      if ((q - start.position()).norm() > 1.0) {
        ++far;
        ASSERT_GT(clearance(local, q), normal - 0.02)
            << "sample " << k << " at (" << q.x << ", " << q.y << ") is "
            << (q - start.position()).norm() << " m from the start";
      }
    }
    EXPECT_GT(far, 10u);
  }
}

// (a') A door narrower than 2 N but wider than the floor in a wall across the
// whole local map: the only way. The planner goes through it, centred (the
// band's cost falls towards the door's middle), where a hard margin finds nothing.
TEST(Escape, TheOnlyWayThroughANarrowDoorIsTakenCentred) {
  // Wall x in (-0.2, 0.2) across the map; door |y - 0.5| < 0.3 (cell centres
  // y = 0.225 ... 0.775 free): centre clearance about 0.3 m, below N = 0.385.
  const map::GridMap global = floor_with(
      [](Vec2 c) { return c.x > -0.2 && c.x < 0.2 && std::abs(c.y - 0.5) > 0.3; });
  const map::LocalMap local = local_of(global);
  const Pose2 start{-2.0, -1.0, 0.0};
  const Vec2 goal{2.0, 1.5};
  const double footprint = RobotParams{}.footprint_radius;
  for (const std::uint64_t seed : {1, 2, 3}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    ClfRrtStar planner(PlannerParams{}, clf::ClfParams{}, RobotParams{});
    ASSERT_EQ(planner.reset(local, start, goal, seed), PlanStatus::kExact);
    const double door = clearance(local, {0.0, 0.51});
    ASSERT_GT(door, planner.clearance_floor() + 0.05);
    ASSERT_LT(door, planner.clearance_normal() - 0.05);
    const Plan p = planner.solve(iterations(4000));
    ASSERT_EQ(p.status, PlanStatus::kExact) << p.reason;
    EXPECT_FALSE(planner.check_invariants()) << *planner.check_invariants();
    EXPECT_EQ(clearance_violation(local, p.trajectory, footprint, 0.0), -1);
    // Where it crosses the wall's middle it is within 5 cm of the door's centre line.
    bool crossed = false;
    for (std::size_t k = 1; k < p.trajectory.size(); ++k) {
      const Vec2 a = p.trajectory[k - 1].position();
      const Vec2 b = p.trajectory[k].position();
      if ((a.x < 0.0) == (b.x < 0.0)) continue;
      const double y = a.y + (b.y - a.y) * (0.0 - a.x) / (b.x - a.x);
      EXPECT_NEAR(y, 0.5, 0.05);
      crossed = true;
    }
    EXPECT_TRUE(crossed);
    // With margin_penalty 0 the band costs nothing: same floor, cost d + k_t T.
    PlannerParams free_band;
    free_band.margin_penalty = 0.0;
    ClfRrtStar plain(free_band, clf::ClfParams{}, RobotParams{});
    ASSERT_EQ(plain.reset(local, start, goal, seed), PlanStatus::kExact);
    const Plan q = plain.solve(iterations(4000));
    ASSERT_EQ(q.status, PlanStatus::kExact) << q.reason;
    EXPECT_FALSE(plain.check_invariants()) << *plain.check_invariants();
    EXPECT_LT(q.cost, p.cost);
  }
}

TEST(Escape, BandCostIsTheTrapezoidOfTheFadingPenalty) {
  // A wall at x >= 1: cell-centre clearances fall by 0.05 per cell towards it.
  const map::GridMap global = floor_with([](Vec2 c) { return c.x > 1.0; });
  const map::LocalMap local = local_of(global);
  const double normal = 0.4;
  const double margin = 0.15;
  const auto w = [&](Vec2 p) {
    return std::clamp((normal - clearance(local, p)) / margin, 0.0, 1.0);
  };
  // Far from the wall: nothing.
  EXPECT_EQ(band_cost(local, {-2.0, 0.0}, {-1.0, 0.0}, normal, margin, 50.0), 0.0);
  // Into the band, along the x axis: the trapezoid of the ends' weights.
  const Vec2 a{0.4, 0.01};
  const Vec2 b{0.7, 0.01};
  ASSERT_GT(w(b), w(a));
  ASSERT_GT(w(b), 0.0);
  EXPECT_DOUBLE_EQ(band_cost(local, a, b, normal, margin, 50.0),
                   50.0 * 0.5 * (w(a) + w(b)) * 0.3);
  // Along the wall at the band's deepest sampled point: penalty x length x w.
  const Vec2 c{0.775, -1.0};
  const Vec2 d{0.775, 1.0};
  EXPECT_NEAR(band_cost(local, c, d, normal, margin, 50.0), 50.0 * 2.0 * w(c), 1e-12);
  // No margin or no penalty: no band.
  EXPECT_EQ(band_cost(local, a, b, normal, 0.0, 50.0), 0.0);
  EXPECT_EQ(band_cost(local, a, b, normal, margin, 0.0), 0.0);
}

// (b) A corridor just wider than 2 (footprint + half a cell diagonal) but
// narrower than the floor plus half a rollout step, with the start inside
// it, opening into open space: the start's level lets it out.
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
  ASSERT_EQ(planner.reset(local, start, goal, 5), PlanStatus::kExact) << planner.reason();
  const double normal = planner.clearance_normal();
  const double footprint = RobotParams{}.footprint_radius;
  const double c0 = clearance(local, start.position());
  ASSERT_GT(c0, planner.clearance_floor());
  ASSERT_LT(c0, planner.clearance_floor() + 0.5 * PlannerParams{}.rollout_step_length);
  EXPECT_DOUBLE_EQ(planner.start_level(), c0 - 1e-3);
  const Plan p = planner.solve(iterations(6000));
  ASSERT_EQ(p.status, PlanStatus::kExact) << p.reason;
  EXPECT_FALSE(planner.check_invariants()) << *planner.check_invariants();
  for (std::size_t k = 0; k < p.trajectory.size(); ++k)
    ASSERT_GE(clearance(local, p.trajectory[k].position()), c0 - 1e-3) << "sample " << k;
  EXPECT_EQ(clearance_violation(local, p.trajectory, footprint, 0.0), -1);
  // Out in the open the plan keeps the normal clearance.
  for (const Pose2& q : p.trajectory) {
    if (q.x > 2.0) {
      ASSERT_GT(clearance(local, q.position()), normal);
    }
  }

  // Warm start: from the same pose the kept branch passes again; from a pose
  // in the open (normal clearance), the corridor is too narrow for the floor
  // and the tree starts afresh.
  ASSERT_GE(p.wayposes.size(), 3u);
  ASSERT_EQ(planner.warm_start(local, start, goal, 6, p, 1), PlanStatus::kExact);
  EXPECT_TRUE(planner.warm_started());
  EXPECT_FALSE(planner.check_invariants()) << *planner.check_invariants();
  const Plan next = planner.solve(iterations(300));
  ASSERT_EQ(next.status, PlanStatus::kExact) << next.reason;
  EXPECT_EQ(next.wayposes[1].position(), p.wayposes[1].position());
  EXPECT_FALSE(planner.check_invariants()) << *planner.check_invariants();
  const Pose2 outside{-3.5, 0.01, 0.0};
  ASSERT_GT(clearance(local, outside.position()), normal + 0.1);
  ASSERT_EQ(planner.warm_start(local, outside, goal, 7, p, 1), PlanStatus::kExact);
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
  EXPECT_EQ(planner.reset(local, {-0.425, 0.01, 0.0}, {-3.0, 0.0}, 1), PlanStatus::kExact);
  // Non-finite or outside starts keep invalid_start.
  EXPECT_EQ(planner.reset(local, {NAN, 0.0, 0.0}, {-3.0, 0.0}, 1), PlanStatus::kInvalidStart);
  EXPECT_EQ(planner.reset(local, {40.0, 0.0, 0.0}, {-3.0, 0.0}, 1), PlanStatus::kInvalidStart);
  EXPECT_NE(planner.reason().find("outside the local map"), std::string::npos);
}

// (d) Property: on seeded random maps, from random tight starts, the tree
// invariants (collisions and band costs recomputed) hold during and after
// solve, and the plans pass an independent clearance check.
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
              PlanStatus::kExact);
    ASSERT_LT(planner.start_level(), planner.clearance_normal());
    for (int round = 0; round < 8; ++round) {
      (void)planner.solve(iterations(150));
      const auto violation = planner.check_invariants();
      ASSERT_FALSE(violation) << "round " << round << ": " << *violation;
    }
    const Plan p = planner.solve(iterations(300));
    const auto violation = planner.check_invariants();
    ASSERT_FALSE(violation) << *violation;
    EXPECT_EQ(clearance_violation(local, p.trajectory, footprint, 0.0), -1);
    if (p.status == PlanStatus::kExact) ++exact;
    // A warm start along the plan keeps the invariants too.
    if (p.wayposes.size() >= 3) {
      ASSERT_EQ(planner.warm_start(local, start, goal, 7, p, 1), PlanStatus::kExact);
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
