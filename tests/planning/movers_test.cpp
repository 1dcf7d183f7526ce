// The CLF-RRT* among moving obstacles (planner.hpp, "Moving obstacles"):
// edges keep their distance from each obstacle where it is predicted at the
// edge's planned time, plans end only where the robot may stand, a robot in
// an obstacle's way gets a refuge, and a warm start does not hold new paths
// to the old way.
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include <clfnav/core/random.hpp>
#include <clfnav/map/local_map.hpp>
#include <clfnav/planning/planner.hpp>

#include "support/floor_world.hpp"

namespace clfnav::planning {
namespace {

/// A 3 m wide corridor along x through the 12 x 12 m floor.
map::GridMap corridor() {
  return test::centred_floor([](Vec2 c) { return std::abs(c.y) > 1.5; });
}

StopCondition iterations(std::size_t n) {
  StopCondition s;
  s.max_iterations = n;
  return s;
}

/// Where @p m is at planned time @p tau.
Vec2 at(const MovingObstacle& m, double tau) {
  return m.position + tau * m.velocity;
}

/// Every node within the horizon keeps R(tau) from every obstacle at its
/// own time, recomputed from the public values (not the planner's segment
/// test), for a root that is not too close to any of them.
void expect_nodes_keep_their_distance(const ClfRrtStar& p, std::span<const MovingObstacle> ms) {
  const Tree& tree = p.tree();
  for (std::size_t i = 1; i < tree.size(); ++i) {
    const auto id = static_cast<NodeId>(i);
    const double tau = p.node_time(id);
    ASSERT_GT(tau, p.node_time(tree.node(id).parent)) << "node " << i;
    if (tau > p.params().mover_horizon) continue;
    for (std::size_t k = 0; k < ms.size(); ++k) {
      EXPECT_GT((tree.node(id).pose.position() - at(ms[k], tau)).norm(),
                p.mover_requirement(k, tau))
          << "node " << i << " at " << tau << " s, obstacle " << k;
    }
  }
}

/// The node a plan ends at.
NodeId end_node(const ClfRrtStar& p, const Plan& plan) {
  for (std::size_t i = 0; i < p.tree().size(); ++i) {
    const auto id = static_cast<NodeId>(i);
    if ((p.tree().node(id).pose.position() - plan.wayposes.back().position()).norm() < 1e-12)
      return id;
  }
  return kNoNode;
}

TEST(PlannerMovers, AHeadOnPersonMovesThePlanOutOfTheirWayInTime) {
  const map::GridMap world = corridor();
  const map::LocalMap local =
      map::LocalMapBuilder(map::LocalMapParams{}).build(world, {0.0, 0.0, 0.0});
  // A person 5 m ahead walks down the corridor's middle at the robot.
  const MovingObstacle person{{2.0, 0.0}, {-0.7, 0.0}, 0.3};
  const Vec2 goal{2.5, 0.0};
  const auto solve = [&](ClfRrtStar& planner) {
    EXPECT_EQ(planner.reset(local, {-3.0, 0.0, 0.0}, goal, 7), PlanStatus::kReady)
        << planner.reason();
    const Plan plan = planner.solve(iterations(1500));
    EXPECT_FALSE(planner.check_invariants().has_value()) << *planner.check_invariants();
    return plan;
  };
  // Blind to the person, the plan walks the middle, through where they will be.
  {
    ClfRrtStar blind(PlannerParams{}, clf::ClfParams{}, RobotParams{});
    const Plan plan = solve(blind);
    ASSERT_EQ(plan.status, PlanStatus::kExact);
    double widest = 0.0;
    for (const Pose2& w : plan.wayposes) widest = std::max(widest, std::abs(w.y));
    EXPECT_LT(widest, 0.5);
  }
  // Planned in time: every node keeps R at its time, and the plan ends where
  // the robot may stand.
  ClfRrtStar planner(PlannerParams{}, clf::ClfParams{}, RobotParams{});
  planner.set_moving_obstacles(std::span<const MovingObstacle>(&person, 1));
  const Plan plan = solve(planner);
  ASSERT_TRUE(plan.status == PlanStatus::kExact || plan.status == PlanStatus::kApproximate)
      << plan.reason;
  expect_nodes_keep_their_distance(planner, std::span<const MovingObstacle>(&person, 1));
  const std::vector<NodeId> path = planner.tree().path_to(end_node(planner, plan));
  ASSERT_FALSE(path.empty());
  EXPECT_TRUE(planner.safe_to_end(path.back()));
  // ... which is beside the person's way: at least R(horizon) from its line.
  if (planner.node_time(path.back()) < planner.params().mover_horizon) {
    EXPECT_GT(std::abs(plan.wayposes.back().y), planner.mover_requirement(0, 0.0));
  }
}

TEST(PlannerMovers, RandomObstaclesNeverComeCloserThanTheyNeedToAnyNode) {
  const map::GridMap world = test::centred_floor([](Vec2) { return false; });
  const map::LocalMap local =
      map::LocalMapBuilder(map::LocalMapParams{}).build(world, {0.0, 0.0, 0.0});
  Rng rng(20261217);
  for (int trial = 0; trial < 12; ++trial) {
    std::vector<MovingObstacle> ms;
    const int n = 1 + static_cast<int>(rng.uniform_index(4));
    while (static_cast<int>(ms.size()) < n) {
      const double a = rng.uniform(-kPi, kPi);
      const double d = rng.uniform(1.5, 4.0);
      const double s = rng.uniform(0.0, 1.2);
      const double b = rng.uniform(-kPi, kPi);
      ms.push_back({{d * std::cos(a), d * std::sin(a)},
                    {s * std::cos(b), s * std::sin(b)},
                    rng.uniform(0.1, 0.5)});
    }
    ClfRrtStar planner(PlannerParams{}, clf::ClfParams{}, RobotParams{});
    planner.set_moving_obstacles(ms);
    const Vec2 goal{rng.uniform(-3.5, 3.5), rng.uniform(-3.5, 3.5)};
    if (planner.reset(local, {0.0, 0.0, rng.uniform(-kPi, kPi)}, goal,
                      rng.uniform_index(1U << 30)) != PlanStatus::kReady)
      continue;
    // Only roots that keep R(0) from every obstacle: no threat relaxes edges.
    bool threat = false;
    for (std::size_t k = 0; k < ms.size(); ++k)
      threat = threat || !(ms[k].position.norm() > planner.mover_requirement(k, 0.0));
    if (threat) continue;
    const Plan plan = planner.solve(iterations(400));
    ASSERT_FALSE(planner.check_invariants().has_value())
        << "trial " << trial << ": " << *planner.check_invariants();
    expect_nodes_keep_their_distance(planner, ms);
    if (plan.status == PlanStatus::kExact) {
      // The goal node the plan ends at is safe to stand at.
      const NodeId end = end_node(planner, plan);
      ASSERT_NE(end, kNoNode);
      EXPECT_TRUE(planner.safe_to_end(end)) << "trial " << trial;
      // Standing there, checked every 10 ms against R(tau).
      for (double tau = planner.node_time(end); tau <= planner.params().mover_horizon;
           tau += 0.01) {
        for (std::size_t k = 0; k < ms.size(); ++k)
          EXPECT_GT((plan.wayposes.back().position() - at(ms[k], tau)).norm(),
                    planner.mover_requirement(k, tau));
      }
    }
  }
}

TEST(PlannerMovers, ARobotInAPersonsWayGetsARefugeInsteadOfNoPlan) {
  const map::GridMap world = corridor();
  const map::LocalMap local =
      map::LocalMapBuilder(map::LocalMapParams{}).build(world, {0.0, 0.0, 0.0});
  // The person is 1.6 m ahead and walks at the robot; the goal is behind
  // them, so no path reaches it in time, and standing still is not safe.
  const MovingObstacle person{{1.6, 0.0}, {-0.7, 0.0}, 0.3};
  ClfRrtStar planner(PlannerParams{}, clf::ClfParams{}, RobotParams{});
  planner.set_moving_obstacles(std::span<const MovingObstacle>(&person, 1));
  ASSERT_EQ(planner.reset(local, {0.0, 0.0, 0.0}, {2.5, 0.0}, 3), PlanStatus::kReady);
  EXPECT_FALSE(planner.safe_to_end(0));
  const Plan plan = planner.solve(iterations(600));
  ASSERT_EQ(plan.status, PlanStatus::kApproximate) << plan.reason;
  EXPECT_FALSE(planner.check_invariants().has_value()) << *planner.check_invariants();
  // The refuge keeps more from the person than standing at the root would,
  // and lies off the person's way.
  const NodeId end = end_node(planner, plan);
  ASSERT_NE(end, kNoNode);
  EXPECT_GT(planner.standing_margin(end), planner.standing_margin(0));
  EXPECT_GT(plan.wayposes.size(), 1U);
}

TEST(PlannerMovers, NoObstaclesPlansExactlyAsBefore) {
  const map::GridMap world = corridor();
  const map::LocalMap local =
      map::LocalMapBuilder(map::LocalMapParams{}).build(world, {0.0, 0.0, 0.0});
  ClfRrtStar a(PlannerParams{}, clf::ClfParams{}, RobotParams{});
  ClfRrtStar b(PlannerParams{}, clf::ClfParams{}, RobotParams{});
  const MovingObstacle person{{2.0, 0.0}, {-0.7, 0.0}, 0.3};
  b.set_moving_obstacles(std::span<const MovingObstacle>(&person, 1));
  b.set_moving_obstacles({});  // cleared
  ASSERT_EQ(a.reset(local, {-3.0, 0.0, 0.0}, {2.5, 0.0}, 11), PlanStatus::kReady);
  ASSERT_EQ(b.reset(local, {-3.0, 0.0, 0.0}, {2.5, 0.0}, 11), PlanStatus::kReady);
  (void)a.solve(iterations(500));
  (void)b.solve(iterations(500));
  EXPECT_EQ(a.tree().hash(), b.tree().hash());
  // Off (mover_horizon 0): the obstacles change nothing either.
  PlannerParams off;
  off.mover_horizon = 0.0;
  ClfRrtStar c(off, clf::ClfParams{}, RobotParams{});
  ClfRrtStar d(off, clf::ClfParams{}, RobotParams{});
  d.set_moving_obstacles(std::span<const MovingObstacle>(&person, 1));
  ASSERT_EQ(c.reset(local, {-3.0, 0.0, 0.0}, {2.5, 0.0}, 11), PlanStatus::kReady);
  ASSERT_EQ(d.reset(local, {-3.0, 0.0, 0.0}, {2.5, 0.0}, 11), PlanStatus::kReady);
  (void)c.solve(iterations(500));
  (void)d.solve(iterations(500));
  EXPECT_EQ(c.tree().hash(), d.tree().hash());
}

TEST(PlannerMovers, AWarmStartAmongMoversLetsNewPathsLeaveTheRootAnyWay) {
  const map::GridMap world = corridor();
  const map::LocalMap local =
      map::LocalMapBuilder(map::LocalMapParams{}).build(world, {0.0, 0.0, 0.0});
  ClfRrtStar planner(PlannerParams{}, clf::ClfParams{}, RobotParams{});
  ASSERT_EQ(planner.reset(local, {-3.0, 0.0, 0.0}, {2.5, 0.0}, 5), PlanStatus::kReady);
  const Plan previous = planner.solve(iterations(800));
  ASSERT_EQ(previous.status, PlanStatus::kExact);
  ASSERT_GE(previous.wayposes.size(), 3U);
  const auto children_of_root = [](const ClfRrtStar& p) {
    return p.tree().node(0).children.size();
  };
  // Without movers the kept waypose is the root's only child ...
  ASSERT_EQ(planner.warm_start(local, {-3.0, 0.0, 0.0}, {2.5, 0.0}, 6, previous, 1),
            PlanStatus::kReady);
  (void)planner.solve(iterations(400));
  EXPECT_TRUE(planner.warm_started());
  EXPECT_EQ(children_of_root(planner), 1U);
  // ... with one, the kept branch is a start, not a constraint.
  const MovingObstacle far{{5.5, 1.2}, {0.0, 0.0}, 0.3};
  planner.set_moving_obstacles(std::span<const MovingObstacle>(&far, 1));
  ASSERT_EQ(planner.warm_start(local, {-3.0, 0.0, 0.0}, {2.5, 0.0}, 6, previous, 1),
            PlanStatus::kReady);
  (void)planner.solve(iterations(400));
  EXPECT_TRUE(planner.warm_started());
  EXPECT_GT(children_of_root(planner), 1U);
  EXPECT_FALSE(planner.check_invariants().has_value()) << *planner.check_invariants();
  // Off (mover_horizon 0), the obstacle changes nothing: anchored again.
  PlannerParams off;
  off.mover_horizon = 0.0;
  ClfRrtStar blind(off, clf::ClfParams{}, RobotParams{});
  blind.set_moving_obstacles(std::span<const MovingObstacle>(&far, 1));
  ASSERT_EQ(blind.warm_start(local, {-3.0, 0.0, 0.0}, {2.5, 0.0}, 6, previous, 1),
            PlanStatus::kReady);
  (void)blind.solve(iterations(400));
  EXPECT_TRUE(blind.warm_started());
  EXPECT_EQ(children_of_root(blind), 1U);
}

/// The side of the person's way @p plan passes them on (PassSide::side of
/// id 1), 0 when it names none.
int side_of_person(const Plan& plan) {
  for (const PassSide& s : plan.pass_sides)
    if (s.id == 1) return s.side;
  return 0;
}

TEST(PlannerMovers, APlanKeepsToTheSideItIsCommittedTo) {
  // The head-on person of the corridor: left or right of them costs about
  // the same, so without a commitment the seed decides.
  const map::GridMap world = corridor();
  const map::LocalMap local =
      map::LocalMapBuilder(map::LocalMapParams{}).build(world, {0.0, 0.0, 0.0});
  const MovingObstacle person{{2.0, 0.0}, {-0.7, 0.0}, 0.3, 1};
  const auto side = [&](std::uint64_t seed, std::vector<PassSide> commitment) {
    ClfRrtStar planner(PlannerParams{}, clf::ClfParams{}, RobotParams{});
    planner.set_moving_obstacles(std::span<const MovingObstacle>(&person, 1));
    planner.set_pass_sides(commitment);
    EXPECT_EQ(planner.reset(local, {-3.0, 0.0, 0.0}, {2.5, 0.0}, seed), PlanStatus::kReady);
    const Plan plan = planner.solve(iterations(1200));
    EXPECT_FALSE(planner.check_invariants().has_value()) << *planner.check_invariants();
    return side_of_person(plan);
  };
  constexpr int kSeeds = 16;
  int free_left = 0;
  int free_right = 0;
  int kept_left = 0;
  int kept_right = 0;
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    const int free = side(seed, {});
    free_left += free == 1 ? 1 : 0;
    free_right += free == -1 ? 1 : 0;
    kept_left += side(seed, {{1, 1}}) == 1 ? 1 : 0;
    kept_right += side(seed, {{1, -1}}) == -1 ? 1 : 0;
    // A commitment to another track changes nothing.
    EXPECT_EQ(side(seed, {{2, -free}}), free) << "seed " << seed;
  }
  // Uncommitted, both sides occur; committed, nearly every plan keeps to
  // the side (a switch must save mover_side_cost, which a few trees of
  // 1200 iterations find).
  // (16 seeds at 1200 iterations: 12 left and 4 right free, 15 left and 13
  // right committed.)
  EXPECT_GT(free_left, 2);
  EXPECT_GT(free_right, 2);
  EXPECT_GE(kept_left, 12);
  EXPECT_GE(kept_right, 12);
  EXPECT_GE(kept_left, free_left);
  EXPECT_GT(kept_right, free_right + 4);
}

TEST(PlannerMovers, ACommitmentIsACostNotAConstraint) {
  // The person's right (y > 0 for a person walking towards -x) is walled off
  // all along their way: committed to it, the plan still passes on their
  // left.
  const map::GridMap world =
      test::centred_floor([](Vec2 c) { return std::abs(c.y) > 2.5 || (c.y > 0.5 && c.x > -2.5); });
  const map::LocalMap local =
      map::LocalMapBuilder(map::LocalMapParams{}).build(world, {0.0, 0.0, 0.0});
  const MovingObstacle person{{2.0, 0.0}, {-0.7, 0.0}, 0.3, 1};
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    ClfRrtStar planner(PlannerParams{}, clf::ClfParams{}, RobotParams{});
    planner.set_moving_obstacles(std::span<const MovingObstacle>(&person, 1));
    const std::vector<PassSide> right{{1, -1}};
    planner.set_pass_sides(right);
    ASSERT_EQ(planner.reset(local, {-3.0, 0.0, 0.0}, {2.5, 0.0}, seed), PlanStatus::kReady);
    const Plan plan = planner.solve(iterations(800));
    ASSERT_TRUE(plan.status == PlanStatus::kExact || plan.status == PlanStatus::kApproximate)
        << plan.reason;
    EXPECT_EQ(side_of_person(plan), 1) << "seed " << seed;
  }
}

TEST(PlannerMovers, NoCommitmentWithoutMoversOrWhenOff) {
  // Without moving obstacles, or with mover_side_cost 0, pass sides change
  // nothing: the same tree as without them.
  const map::GridMap world = corridor();
  const map::LocalMap local =
      map::LocalMapBuilder(map::LocalMapParams{}).build(world, {0.0, 0.0, 0.0});
  const MovingObstacle person{{2.0, 0.0}, {-0.7, 0.0}, 0.3, 1};
  const std::vector<PassSide> left{{1, 1}};
  PlannerParams off;
  off.mover_side_cost = 0.0;
  for (const bool with_person : {false, true}) {
    ClfRrtStar a(with_person ? off : PlannerParams{}, clf::ClfParams{}, RobotParams{});
    ClfRrtStar b(with_person ? off : PlannerParams{}, clf::ClfParams{}, RobotParams{});
    if (with_person) {
      a.set_moving_obstacles(std::span<const MovingObstacle>(&person, 1));
      b.set_moving_obstacles(std::span<const MovingObstacle>(&person, 1));
    }
    b.set_pass_sides(left);
    ASSERT_EQ(a.reset(local, {-3.0, 0.0, 0.0}, {2.5, 0.0}, 4), PlanStatus::kReady);
    ASSERT_EQ(b.reset(local, {-3.0, 0.0, 0.0}, {2.5, 0.0}, 4), PlanStatus::kReady);
    const Plan pa = a.solve(iterations(500));
    const Plan pb = b.solve(iterations(500));
    EXPECT_EQ(a.tree().hash(), b.tree().hash());
    EXPECT_EQ(pa.wayposes.size(), pb.wayposes.size());
    EXPECT_EQ(pa.pass_sides.empty(), !with_person);
  }
}

TEST(PlannerMovers, RejectsObstaclesThatAreNotFinite) {
  ClfRrtStar planner(PlannerParams{}, clf::ClfParams{}, RobotParams{});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<MovingObstacle> bad{{{0.0, 0.0}, {nan, 0.0}, 0.3}};
  EXPECT_THROW(planner.set_moving_obstacles(bad), std::invalid_argument);
  const std::vector<MovingObstacle> negative{{{0.0, 0.0}, {0.0, 0.0}, -0.1}};
  EXPECT_THROW(planner.set_moving_obstacles(negative), std::invalid_argument);
  EXPECT_TRUE(planner.moving_obstacles().empty());
}

}  // namespace
}  // namespace clfnav::planning
