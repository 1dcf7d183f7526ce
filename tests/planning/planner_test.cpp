#include <atomic>
#include <cmath>
#include <limits>
#include <thread>
#include <tuple>

#include <gtest/gtest.h>

#include <clfnav/core/angle.hpp>
#include <clfnav/core/random.hpp>
#include <clfnav/map/local_map.hpp>
#include <clfnav/map/segment.hpp>
#include <clfnav/planning/planner.hpp>

#include "support/floor_world.hpp"

namespace clfnav::planning {
namespace {

/// A 12 x 12 m flat floor at 0.05 m with a wall segment and a box.
map::GridMap scene(bool wall = true) {
  return test::centred_floor([wall](Vec2 c) {
    const bool in_wall = wall && c.x > -0.2 && c.x < 0.2 && c.y > -2.0 && c.y < 2.5;
    const bool in_box = c.x > 1.5 && c.x < 2.2 && c.y > -3.0 && c.y < -2.2;
    return in_wall || in_box;
  });
}

struct Fixture {
  map::GridMap global = scene();
  map::LocalMap local = map::LocalMapBuilder(map::LocalMapParams{}).build(global, {0.0, 0.0, 0.0});
  PlannerParams params;
  ClfRrtStar planner{params, clf::ClfParams{}, RobotParams{}};
};

StopCondition iterations(std::size_t n) {
  StopCondition s;
  s.max_iterations = n;
  return s;
}

TEST(PlannerParams, Validation) {
  PlannerParams p;
  EXPECT_FALSE(p.validate());
  p.kappa = 0.0;
  EXPECT_NE(p.validate()->find("planner.kappa = 0"), std::string::npos);
  p = {};
  p.goal_bias = 0.6;
  p.gaussian_probability = 0.6;
  EXPECT_NE(p.validate()->find("must be <= 1"), std::string::npos);
  EXPECT_THROW((ClfRrtStar{p, clf::ClfParams{}, RobotParams{}}), ParameterError);
}

TEST(Planner, InvalidStartAndGoalHaveReasons) {
  Fixture f;
  EXPECT_EQ(f.planner.reset(f.local, {0.0, 0.0, 0.0}, {3.0, 0.0}, 1),
            PlanStatus::kStartInCollision);
  EXPECT_NE(f.planner.reason().find("in collision"), std::string::npos);
  const Plan p = f.planner.solve(iterations(10));
  EXPECT_EQ(p.status, PlanStatus::kStartInCollision);
  EXPECT_FALSE(p.reason.empty());
  EXPECT_EQ(f.planner.reset(f.local, {-3.0, 0.0, 0.0}, {1.8, -2.6}, 1), PlanStatus::kInvalidGoal);
  EXPECT_NE(f.planner.reason().find("goal (1.8, -2.6) is in collision"), std::string::npos);
  EXPECT_EQ(f.planner.solve(iterations(10)).status, PlanStatus::kInvalidGoal);
  EXPECT_EQ(f.planner.reset(f.local, {-3.0, 0.0, 0.0}, {30.0, 0.0}, 1), PlanStatus::kInvalidGoal);
  EXPECT_NE(f.planner.reason().find("outside the local map"), std::string::npos);
  EXPECT_EQ(f.planner.reset(f.local, {NAN, 0.0, 0.0}, {3.0, 0.0}, 1), PlanStatus::kInvalidStart);
  EXPECT_EQ(f.planner.reset(f.local, {-3.0, 0.0, 0.0}, {NAN, 0.0}, 1), PlanStatus::kInvalidGoal);
}

TEST(Planner, FindsAnExactPathAroundTheWall) {
  Fixture f;
  ASSERT_EQ(f.planner.reset(f.local, {-3.0, 0.0, 0.0}, {3.0, 0.5}, 7), PlanStatus::kReady);
  const Plan p = f.planner.solve(iterations(3000));
  ASSERT_EQ(p.status, PlanStatus::kExact) << p.reason;
  EXPECT_TRUE(p.reason.empty());
  EXPECT_EQ(p.wayposes.front(), (Pose2{-3.0, 0.0, 0.0}));
  EXPECT_LE((p.wayposes.back().position() - Vec2{3.0, 0.5}).norm(), f.params.goal_tolerance);
  EXPECT_NEAR(p.cost, p.distance_cost + p.traversability_cost, 1e-9);
  EXPECT_GT(p.distance_cost, 6.0);  // longer than the straight line through the wall
  // The dense trajectory keeps the footprint plus the margin clear, and is continuous.
  for (std::size_t i = 0; i < p.trajectory.size(); ++i) {
    ASSERT_TRUE(f.local.is_free(p.trajectory[i].position(), 0.2 + f.params.clearance_margin))
        << "sample " << i;
    if (i > 0) {
      ASSERT_LT((p.trajectory[i].position() - p.trajectory[i - 1].position()).norm(), 0.2);
    }
  }
  EXPECT_FALSE(std::isnan(p.time_to_first_solution));
  EXPECT_FALSE(f.planner.check_invariants()) << *f.planner.check_invariants();
  // The published snapshot is the same path.
  const auto latest = f.planner.latest();
  ASSERT_TRUE(latest);
  EXPECT_EQ(latest->cost, p.cost);
}

TEST(Planner, AStartInsideTheMarginCanLeaveButNotGetCloser) {
  Fixture f;
  // 0.25 m from the wall: free for the 0.2 m footprint, inside its 0.1 m margin.
  const Pose2 start{-0.45, 0.0, kPi};
  const double start_clearance = static_cast<double>(f.local.clearance_at(start.position()));
  ASSERT_GT(start_clearance, 0.2);
  ASSERT_LT(start_clearance, 0.2 + f.params.clearance_margin);
  ASSERT_EQ(f.planner.reset(f.local, start, {-3.0, 1.0}, 5), PlanStatus::kReady);
  const Plan p = f.planner.solve(iterations(2000));
  ASSERT_EQ(p.status, PlanStatus::kExact) << p.reason;
  for (const Pose2& q : p.trajectory)
    ASSERT_GE(static_cast<double>(f.local.clearance_at(q.position())), start_clearance - 1e-3);
  // Even a margin wider than the free space around the start leaves the
  // robot a way out: the clearance ratchet lets it leave through clearances
  // that never fall below the start's.
  PlannerParams wide;
  wide.clearance_margin = 1.0;
  ClfRrtStar planner(wide, clf::ClfParams{}, RobotParams{});
  ASSERT_EQ(planner.reset(f.local, start, {-3.0, 1.0}, 5), PlanStatus::kReady);
  EXPECT_EQ(planner.solve(iterations(500)).status, PlanStatus::kExact);
}

TEST(Planner, TreeInvariantsHoldAfterEveryIteration) {
  Fixture f;
  ASSERT_EQ(f.planner.reset(f.local, {-3.0, -1.0, 0.5}, {3.0, 1.5}, 11), PlanStatus::kReady);
  for (int i = 0; i < 600; ++i) {
    (void)f.planner.solve(iterations(1));
    const auto violation = f.planner.check_invariants();
    ASSERT_FALSE(violation) << "after iteration " << i << ": " << *violation;
  }
  EXPECT_GT(f.planner.tree().size(), 100u);
  // The invariants held through rewires that re-steered whole subtrees.
  EXPECT_GT(f.planner.stats().rewires, 10u);
  EXPECT_GT(f.planner.stats().resteered, 10u);
}

TEST(Planner, AnytimeCostNeverIncreases) {
  Fixture f;
  ASSERT_EQ(f.planner.reset(f.local, {-3.0, 0.0, 0.0}, {3.0, 0.5}, 3), PlanStatus::kReady);
  double previous = std::numeric_limits<double>::infinity();
  for (int round = 0; round < 10; ++round) {
    const Plan p = f.planner.solve(iterations(300));
    if (p.status == PlanStatus::kExact) {
      EXPECT_LE(p.cost, previous + 1e-12);
      previous = p.cost;
    }
  }
  ASSERT_TRUE(std::isfinite(previous));
  const auto history = f.planner.latest()->cost_history;
  for (std::size_t i = 1; i < history.size(); ++i) {
    EXPECT_LT(history[i].second, history[i - 1].second);
  }
}

TEST(Planner, SameSeedSameTree) {
  Fixture a;
  Fixture b;
  Fixture c;
  ASSERT_EQ(a.planner.reset(a.local, {-3.0, 0.0, 0.0}, {3.0, 0.5}, 5), PlanStatus::kReady);
  ASSERT_EQ(b.planner.reset(b.local, {-3.0, 0.0, 0.0}, {3.0, 0.5}, 5), PlanStatus::kReady);
  ASSERT_EQ(c.planner.reset(c.local, {-3.0, 0.0, 0.0}, {3.0, 0.5}, 6), PlanStatus::kReady);
  (void)a.planner.solve(iterations(1500));
  (void)b.planner.solve(iterations(1500));
  (void)c.planner.solve(iterations(1500));
  EXPECT_EQ(a.planner.tree().hash(), b.planner.tree().hash());
  EXPECT_NE(a.planner.tree().hash(), c.planner.tree().hash());
}

TEST(Planner, ConvergedCyclesStopEarlyButNeverWithoutASolution) {
  Fixture f;
  ASSERT_EQ(f.planner.reset(f.local, {-3.0, 0.0, 0.0}, {3.0, 0.5}, 4), PlanStatus::kReady);
  StopCondition stop = iterations(4000);
  stop.stall_iterations = 60;
  const Plan p = f.planner.solve(stop);
  ASSERT_EQ(p.status, PlanStatus::kExact);
  EXPECT_LT(p.iterations, 4000u);
  // A path was published before it stopped.
  ASSERT_FALSE(p.cost_history.empty());
  // Same seed, same stop: the same tree.
  Fixture g;
  ASSERT_EQ(g.planner.reset(g.local, {-3.0, 0.0, 0.0}, {3.0, 0.5}, 4), PlanStatus::kReady);
  EXPECT_EQ(g.planner.solve(stop).iterations, p.iterations);
  EXPECT_EQ(g.planner.tree().hash(), f.planner.tree().hash());
  // Stalling needs a solution: towards an enclosed goal every iteration runs.
  map::GridMap m = scene(false);
  const map::LayerId o = m.layer_id(map::layers::kObstacle);
  const map::GridGeometry& grid = m.geometry();
  for (int y = 0; y < grid.height; ++y) {
    for (int x = 0; x < grid.width; ++x) {
      const double r = (grid.center({x, y}) - Vec2{2.5, 0.0}).norm();
      if (r > 0.8 && r < 1.0) m.at(o, {x, y}) = 1.0f;
    }
  }
  const map::LocalMap local = map::LocalMapBuilder(map::LocalMapParams{}).build(m, {0.0, 0.0, 0.0});
  ClfRrtStar enclosed(PlannerParams{}, clf::ClfParams{}, RobotParams{});
  ASSERT_EQ(enclosed.reset(local, {-3.0, 0.0, 0.0}, {2.5, 0.0}, 2), PlanStatus::kReady);
  stop.max_iterations = 300;
  EXPECT_EQ(enclosed.solve(stop).iterations, 300u);
}

TEST(Planner, StallFractionDecidesWhatCountsAsProgress) {
  // With stall_fraction 0.99 almost nothing counts: the cycle ends
  // stall_iterations after the first solution.
  Fixture f;
  ASSERT_EQ(f.planner.reset(f.local, {-3.0, 0.0, 0.0}, {3.0, 0.5}, 4), PlanStatus::kReady);
  StopCondition strict = iterations(4000);
  strict.stall_iterations = 60;
  strict.stall_fraction = 0.99;
  const Plan p = f.planner.solve(strict);
  ASSERT_EQ(p.status, PlanStatus::kExact);
  ASSERT_FALSE(p.cost_history.empty());
  Fixture g;
  ASSERT_EQ(g.planner.reset(g.local, {-3.0, 0.0, 0.0}, {3.0, 0.5}, 4), PlanStatus::kReady);
  StopCondition loose = strict;
  loose.stall_fraction = 0.0;
  EXPECT_GE(g.planner.solve(loose).iterations, p.iterations);
}

TEST(Planner, EnclosedGoalGivesAnApproximatePath) {
  map::GridMap m = scene(false);
  const map::LayerId o = m.layer_id(map::layers::kObstacle);
  const map::GridGeometry& g = m.geometry();
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const double r = (g.center({x, y}) - Vec2{2.5, 0.0}).norm();
      if (r > 0.8 && r < 1.0) m.at(o, {x, y}) = 1.0f;  // a closed ring around the goal
    }
  }
  const map::LocalMap local = map::LocalMapBuilder(map::LocalMapParams{}).build(m, {0.0, 0.0, 0.0});
  ClfRrtStar planner(PlannerParams{}, clf::ClfParams{}, RobotParams{});
  ASSERT_EQ(planner.reset(local, {-3.0, 0.0, 0.0}, {2.5, 0.0}, 2), PlanStatus::kReady);
  const Plan p = planner.solve(iterations(1500));
  EXPECT_EQ(p.status, PlanStatus::kApproximate);
  EXPECT_NE(p.reason.find("closest reachable node"), std::string::npos);
  EXPECT_FALSE(p.wayposes.empty());
}

TEST(Planner, CancelStopsBeforeASolution) {
  Fixture f;
  ASSERT_EQ(f.planner.reset(f.local, {-3.0, 0.0, 0.0}, {3.0, 0.5}, 3), PlanStatus::kReady);
  std::atomic<bool> cancel{true};
  StopCondition stop;
  stop.cancel = &cancel;
  const Plan p = f.planner.solve(stop);
  EXPECT_EQ(p.status, PlanStatus::kCancelled);
  EXPECT_NE(p.reason.find("cancelled"), std::string::npos);
}

TEST(Planner, SnapshotsCanBeTakenFromAnotherThreadWhileSolving) {
  Fixture f;
  ASSERT_EQ(f.planner.reset(f.local, {-3.0, 0.0, 0.0}, {3.0, 0.5}, 9), PlanStatus::kReady);
  std::atomic<bool> done{false};
  std::size_t seen = 0;
  std::thread reader([&] {
    double last = std::numeric_limits<double>::infinity();
    while (!done.load()) {
      if (const auto p = f.planner.latest()) {
        if (p->status == PlanStatus::kExact) {
          EXPECT_LE(p->cost, last);
          last = p->cost;
          ++seen;
        }
      }
    }
  });
  (void)f.planner.solve(iterations(3000));
  done = true;
  reader.join();
  EXPECT_GT(seen, 0u);
}

TEST(Planner, WarmStartKeepsTheFirstUnreachedWayposeFixed) {
  Fixture f;
  ASSERT_EQ(f.planner.reset(f.local, {-3.0, 0.0, 0.0}, {3.0, 0.5}, 4), PlanStatus::kReady);
  Plan previous = f.planner.solve(iterations(3000));
  ASSERT_EQ(previous.status, PlanStatus::kExact);
  ASSERT_GE(previous.wayposes.size(), 3u);
  const Vec2 kept = previous.wayposes[1].position();
  // Three cycles: the robot moves a little towards the first waypose each time.
  Pose2 robot = previous.wayposes[0];
  for (int cycle = 0; cycle < 3; ++cycle) {
    const Vec2 step = 0.2 * (kept - robot.position());
    robot = {robot.x + step.x, robot.y + step.y, robot.theta};
    ASSERT_EQ(f.planner.warm_start(f.local, robot, {3.0, 0.5}, 10 + cycle, previous, 1),
              PlanStatus::kReady);
    EXPECT_TRUE(f.planner.warm_started());
    const Plan next = f.planner.solve(iterations(300));
    ASSERT_EQ(next.status, PlanStatus::kExact);
    ASSERT_GE(next.wayposes.size(), 2u);
    EXPECT_EQ(next.wayposes[1].position(), kept) << "cycle " << cycle;
    EXPECT_FALSE(f.planner.check_invariants());
    previous = next;
  }
}

/// The fixture's scene with obstacle cells within 0.1 m of @p blocked.
map::LocalMap blocked_at(Vec2 blocked) {
  map::GridMap changed = scene();
  const map::LayerId o = changed.layer_id(map::layers::kObstacle);
  const map::GridGeometry& g = changed.geometry();
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      if ((g.center({x, y}) - blocked).norm() < 0.1) changed.at(o, {x, y}) = 1.0f;
    }
  }
  return map::LocalMapBuilder(map::LocalMapParams{}).build(changed, {0.0, 0.0, 0.0});
}

// Sec. VI-E: the kept prefix (robot -> first unreached waypose) decides; a
// blocked prefix starts afresh, a blocked later edge only cuts the branch.
TEST(Planner, WarmStartDiscardsABlockedPrefixAndCutsABlockedLaterEdge) {
  Fixture f;
  ASSERT_EQ(f.planner.reset(f.local, {-3.0, 0.0, 0.0}, {3.0, 0.5}, 4), PlanStatus::kReady);
  const Plan previous = f.planner.solve(iterations(3000));
  ASSERT_EQ(previous.status, PlanStatus::kExact);
  ASSERT_GE(previous.wayposes.size(), 4u);
  const auto& w = previous.wayposes;
  const auto gap = [&](std::size_t k) {
    return (w[k + 1].position() - w[k].position()).norm();
  };
  // The robot at a waypose k far enough from the next one for an obstacle
  // there not to touch it.
  std::size_t k = 0;
  while (k + 3 < w.size() && gap(k) < 0.55) ++k;
  ASSERT_LT(k + 3, w.size());
  const Pose2 robot = w[k];
  // An obstacle at waypose k + 1 blocks the prefix, robot -> waypose k + 1.
  ASSERT_EQ(
      f.planner.warm_start(blocked_at(w[k + 1].position()), robot, {3.0, 0.5}, 5, previous, k + 1),
      PlanStatus::kReady);
  EXPECT_FALSE(f.planner.warm_started());
  EXPECT_EQ(f.planner.tree().size(), 1u);
  // An obstacle at the last waypose but one blocks a later edge: the branch
  // is kept up to it.
  const std::size_t last = w.size() - 1;
  const map::LocalMap on_later = blocked_at(w[last - 1].position());
  ASSERT_EQ(f.planner.warm_start(on_later, robot, {3.0, 0.5}, 5, previous, k + 1),
            PlanStatus::kReady);
  EXPECT_TRUE(f.planner.warm_started());
  EXPECT_EQ(f.planner.stats().warm_cut, 1u);
  EXPECT_EQ(f.planner.tree().size(), last - 1 - k);  // the root and wayposes k + 1 .. last - 2
  ASSERT_EQ(f.planner.tree().node(0).children.size(), 1u);
  EXPECT_EQ(f.planner.tree().node(f.planner.tree().node(0).children[0]).pose.position(),
            w[k + 1].position());
  EXPECT_FALSE(f.planner.check_invariants());
  // It grows on from there and still passes through the kept waypose.
  const Plan next = f.planner.solve(iterations(500));
  ASSERT_EQ(next.status, PlanStatus::kExact);
  EXPECT_EQ(next.wayposes[1].position(), w[k + 1].position());
  EXPECT_FALSE(f.planner.check_invariants());
}

TEST(Traversability, LineIntegralDoesNotDependOnTheSampling) {
  // A sloped floor (elevation 0.2 x): the cost integrand grows linearly in x.
  map::GridMap m({0.05, {-6.0, -6.0}, 240, 240});
  const map::LayerId e = m.add_layer(map::layers::kElevation);
  const map::GridGeometry& g = m.geometry();
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x)
      m.at(e, {x, y}) = static_cast<float>(0.2 * g.center({x, y}).x);
  }
  const map::LocalMap local = map::LocalMapBuilder(map::LocalMapParams{}).build(m, {0.0, 0.0, 0.0});
  // The same quarter circle sampled coarsely and finely.
  const auto arc = [](int n) {
    std::vector<Pose2> poses;
    for (int i = 0; i <= n; ++i) {
      const double a = 0.5 * kPi * i / n;
      poses.push_back({-2.0 + 3.0 * std::sin(a), -3.0 + 3.0 * (1.0 - std::cos(a)), a});
    }
    return poses;
  };
  const double coarse = map::traversability_integral(local, arc(40));
  const double fine = map::traversability_integral(local, arc(2000));
  EXPECT_NEAR(coarse, fine, 0.01 * fine);
  // On a straight line the integral is the mean integrand times the length.
  const std::vector<Pose2> line{{-3.0, 0.0, 0.0}, {3.0, 0.0, 0.0}};
  double mean = 0.0;
  for (int i = 0; i <= 600; ++i) mean += local.cost_at({-3.0 + 0.01 * i, 0.0}) / 601.0;
  EXPECT_NEAR(map::traversability_integral(local, line), 6.0 * mean, 0.02 * 6.0 * mean);
  const std::vector<Pose2> split{
      {-3.0, 0.0, 0.0}, {-1.0, 0.0, 0.0}, {0.5, 0.0, 0.0}, {3.0, 0.0, 0.0}};
  EXPECT_NEAR(map::traversability_integral(local, split), map::traversability_integral(local, line),
              1e-3);
}

TEST(Traversability, MatchesANaiveIntegralOfTheMapLookUps) {
  // Differential: the cell-unit walk of segment_traversability against the
  // trapezoid rule on LocalMap::cost_at, on random polylines over a noisy
  // slope with blocked and unknown cells, some leaving the map.
  map::GridMap m({0.05, {-6.0, -6.0}, 240, 240});
  const map::LayerId e = m.add_layer(map::layers::kElevation);
  const map::GridGeometry& g = m.geometry();
  Rng rng(77);
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const Vec2 c = g.center({x, y});
      float v = static_cast<float>(0.1 * c.x + 0.05 * std::sin(c.y) + rng.uniform(-0.01, 0.01));
      if (rng.uniform01() < 0.03) v = std::numeric_limits<float>::quiet_NaN();
      if (rng.uniform01() < 0.01) v = 2.0f;
      m.at(e, {x, y}) = v;
    }
  }
  const map::LocalMap local = map::LocalMapBuilder(map::LocalMapParams{}).build(m, {0.0, 0.0, 0.0});
  const auto integrand = [&](Vec2 p) {
    const float c = local.cost_at(p);
    return std::isfinite(c) ? static_cast<double>(c) : 0.0;
  };
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<Pose2> poly;
    for (int k = 0; k < 6; ++k)
      poly.push_back({rng.uniform(-4.5, 4.5), rng.uniform(-4.5, 4.5), 0.0});
    double naive = 0.0;
    for (std::size_t i = 1; i < poly.size(); ++i) {
      const Vec2 a = poly[i - 1].position();
      const Vec2 b = poly[i].position();
      const double len = (b - a).norm();
      const int n = std::max(1, static_cast<int>(std::ceil(len / g.resolution)));
      for (int k = 1; k <= n; ++k) {
        naive += 0.5 *
                 (integrand(a + (static_cast<double>(k - 1) / n) * (b - a)) +
                  integrand(a + (static_cast<double>(k) / n) * (b - a))) *
                 len / n;
      }
    }
    // Look-ups may differ only for points within rounding of a cell border.
    EXPECT_NEAR(map::traversability_integral(local, poly), naive, 1e-3 * (1.0 + naive))
        << "trial " << trial;
  }
}

TEST(NodeIndex, NearestMatchesBruteForceOnRandomTrees) {
  Rng rng(81);
  const clf::ClfParams clf;
  for (int trial = 0; trial < 40; ++trial) {
    NodeIndex index;
    const double cell = rng.uniform(0.1, 1.5);
    index.reset({-4.0, -4.0}, {4.0, 4.0}, cell);
    std::vector<Pose2> poses;
    // Up to 8000 nodes: the search cells shrink several times.
    const std::size_t n = 1 + rng.uniform_index(trial % 4 == 0 ? 8000 : 2000);
    for (std::size_t i = 0; i < n; ++i) {
      poses.push_back({rng.uniform(-4, 4), rng.uniform(-4, 4), rng.uniform(-kPi, kPi)});
      index.insert(static_cast<NodeId>(i), poses.back());
    }
    // Some nodes move (as rewiring moves them), some a little, some far.
    for (std::size_t i = 0; i < n; i += 7) {
      const Vec2 from = poses[i].position();
      const Vec2 to = i % 2 == 0 ? from + Vec2{rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05)}
                                 : Vec2{rng.uniform(-4, 4), rng.uniform(-4, 4)};
      poses[i] = {to.x, to.y, rng.uniform(-kPi, kPi)};
      index.move(static_cast<NodeId>(i), poses[i]);
    }
    const double side = std::ceil(8.0 / cell);
    if (static_cast<double>(n) > 4.0 * side * side) {
      EXPECT_LT(index.search_cell(), cell) << "trial " << trial;
    }
    for (int q = 0; q < 50; ++q) {
      const Vec2 query{rng.uniform(-5, 5), rng.uniform(-5, 5)};
      const auto ell = [&](NodeId id) {
        return clf::lyapunov(poses[static_cast<std::size_t>(id)], query, clf);
      };
      NodeId brute = 0;
      for (std::size_t i = 1; i < n; ++i) {
        if (ell(static_cast<NodeId>(i)) < ell(brute)) brute = static_cast<NodeId>(i);
      }
      ASSERT_EQ(index.nearest(query, ell), brute) << "trial " << trial << " query " << q;
      // within() returns exactly the nodes in the disc, with their poses.
      const double radius = rng.uniform(0.0, 2.0);
      std::vector<NodeId> found;
      index.within(query, radius, [&](const IndexedNode& e) {
        const Pose2& p = poses[static_cast<std::size_t>(e.id)];
        EXPECT_EQ(e.position, p.position());
        EXPECT_NEAR(e.heading.x, std::cos(p.theta), 1e-15);
        EXPECT_NEAR(e.heading.y, std::sin(p.theta), 1e-15);
        found.push_back(e.id);
      });
      std::vector<NodeId> expected;
      for (std::size_t i = 0; i < n; ++i)
        if ((poses[i].position() - query).norm() <= radius)
          expected.push_back(static_cast<NodeId>(i));
      std::vector<NodeId> sorted = found;
      std::sort(sorted.begin(), sorted.end());
      ASSERT_EQ(sorted, expected);
    }
  }
}

/// within()'s order is the order grid's (by order cell, then when the node
/// entered it), whatever the search cells: a naive list kept in that order
/// gives the same sequence.
TEST(NodeIndex, WithinVisitsInTheOrderOfTheOrderCells) {
  Rng rng(82);
  for (int trial = 0; trial < 10; ++trial) {
    const double cell = 0.4;
    NodeIndex index;
    index.reset({-4.0, -4.0}, {4.0, 4.0}, cell);
    const auto order_cell = [&](Vec2 p) {
      const auto c = [&](double v) {
        return std::clamp(static_cast<int>(std::floor((v + 4.0) / cell)), 0, 19);
      };
      return c(p.y) * 20 + c(p.x);
    };
    // The naive reference: one list per order cell, in entering order.
    std::vector<std::vector<NodeId>> lists(400);
    std::vector<Vec2> at;
    const std::size_t n = 3000 + rng.uniform_index(3000);
    for (std::size_t i = 0; i < n; ++i) {
      const Pose2 p{rng.uniform(-4, 4), rng.uniform(-4, 4), 0.0};
      index.insert(static_cast<NodeId>(i), p);
      lists[static_cast<std::size_t>(order_cell(p.position()))].push_back(static_cast<NodeId>(i));
      at.push_back(p.position());
      if (i % 5 == 4) {  // a move, sometimes into another order cell
        const std::size_t j = rng.uniform_index(i + 1);
        const Vec2 to = at[j] + Vec2{rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3)};
        const auto a = static_cast<std::size_t>(order_cell(at[j]));
        const auto b = static_cast<std::size_t>(order_cell(to));
        if (a != b) {
          auto& la = lists[a];
          la.erase(std::find(la.begin(), la.end(), static_cast<NodeId>(j)));
          lists[b].push_back(static_cast<NodeId>(j));
        }
        at[j] = to;
        index.move(static_cast<NodeId>(j), {to.x, to.y, 0.0});
      }
    }
    for (int q = 0; q < 30; ++q) {
      const Vec2 query{rng.uniform(-4, 4), rng.uniform(-4, 4)};
      const double radius = rng.uniform(0.05, 1.0);
      std::vector<NodeId> got;
      index.within(query, radius, [&](const IndexedNode& e) { got.push_back(e.id); });
      std::vector<NodeId> want;
      for (const auto& list : lists)
        for (const NodeId id : list)
          if ((at[static_cast<std::size_t>(id)] - query).norm() <= radius) want.push_back(id);
      ASSERT_EQ(got, want) << "trial " << trial << " query " << q;
    }
  }
}

TEST(Planner, NearRadiusShrinksWithTheTree) {
  const ClfRrtStar planner(PlannerParams{}, clf::ClfParams{}, RobotParams{});
  EXPECT_GT(planner.near_radius(100), planner.near_radius(10000));
  EXPECT_LE(planner.near_radius(2), PlannerParams{}.max_near_ell);
}

TEST(ClipGoal, PullsAFarGoalOntoTheLocalMapBorder) {
  Fixture f;
  const Vec2 inside = clip_goal_to_local_map(f.local, {0.0, 0.0}, {1.0, 1.0}, 0.3);
  EXPECT_EQ(inside, (Vec2{1.0, 1.0}));
  const Vec2 far = clip_goal_to_local_map(f.local, {0.0, 0.0}, {100.0, 0.0}, 0.3);
  const map::GridGeometry& g = f.local.geometry();
  EXPECT_NEAR(far.x, g.origin.x + g.size_x() - 0.3, 1e-9);
  EXPECT_NEAR(far.y, 0.0, 1e-9);
}

// Paper Sec. IV-B-3: T charges C_e + k_r (C_e - z_r), so lower ground is
// cheaper than ground at the robot's height. A box stands between start and
// goal on the edge of a plateau (elevation 0 for y >= 0, falling at 0.3 for
// y < 0): round the box on the plateau or down the slope is the same length,
// and the path goes the low way. (With |C_e - z_r| every cell below the robot
// cost the same as level ground, and the slope's cost sent it over the top.)
// 6000 iterations: with Steer's model of the reactive loop (the default) a
// node's command is part of its state, fewer subtree rewires succeed, and
// 3000 found the low way on 1 of the 3 seeds (the CLF alone: 3 of 3).
TEST(Planner, GoesTheLowWayRoundABoxOnAPlateauEdge) {
  map::GridMap m({0.05, {-6.0, -6.0}, 240, 240});
  const map::LayerId e = m.add_layer(map::layers::kElevation, 0.0f);
  const map::LayerId o = m.add_layer(map::layers::kObstacle, 0.0f);
  for (int y = 0; y < 240; ++y) {
    for (int x = 0; x < 240; ++x) {
      const Vec2 c = m.geometry().center({x, y});
      m.at(e, {x, y}) = static_cast<float>(0.3 * std::min(0.0, c.y));
      if (std::abs(c.x) < 0.5 && std::abs(c.y) < 1.0) m.at(o, {x, y}) = 1.0f;
    }
  }
  const map::LocalMap local = map::LocalMapBuilder(map::LocalMapParams{}).build(m, {0.0, 0.0, 0.0});
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    ClfRrtStar planner{PlannerParams{}, clf::ClfParams{}, RobotParams{}};
    ASSERT_EQ(planner.reset(local, {-3.0, 0.0, 0.0}, {3.0, 0.0}, seed), PlanStatus::kReady);
    const Plan p = planner.solve(iterations(6000));
    ASSERT_EQ(p.status, PlanStatus::kExact);
    double y_at_box = 0.0;
    double best = 1e9;
    for (const Pose2& q : p.trajectory) {
      if (std::abs(q.x) < best) {
        best = std::abs(q.x);
        y_at_box = q.y;
      }
    }
    EXPECT_LT(y_at_box, -1.0) << "seed " << seed;
  }
}

/// [m] from @p p to the nearest centre of a blocked cell of @p local, by
/// brute force over the cells within @p reach (+inf when none is): an
/// independent check, sharing nothing with the clearance transform.
double brute_clearance(const map::LocalMap& local, Vec2 p, double reach) {
  const map::GridGeometry& g = local.geometry();
  const map::CellIndex c = g.cell_of(p);
  const int k = static_cast<int>(std::ceil(reach / g.resolution)) + 1;
  double best = std::numeric_limits<double>::infinity();
  for (int y = c.y - k; y <= c.y + k; ++y) {
    for (int x = c.x - k; x <= c.x + k; ++x) {
      if (!g.contains(map::CellIndex{x, y})) continue;
      if (map::is_walkable(local.classes()[g.linear({x, y})])) continue;
      best = std::min(best, (g.center({x, y}) - p).norm());
    }
  }
  return best;
}

// ObstacleFree between the samples (planner.hpp): a sample needs a cell
// clearance above N + half the gap to its neighbours, so that the points
// between samples are covered. Checked on points interpolated along every
// chord of every tree edge and of the plan, for starts with the normal
// clearance, against a brute-force distance (not collision_free()):
//   - what the rule guarantees: each point keeps more than footprint +
//     clearance_margin to every blocked cell centre;
//   - what it is for: each point's own cell has the clearance N that a
//     sample needs (on these maps and seeds; a rule without the half gap
//     fails this at dozens of points).
TEST(Planner, EveryPointBetweenSamplesKeepsTheFootprintAndMarginClear) {
  const map::GridMap maps[] = {scene(), test::centred_floor([](Vec2 c) {
                                 // Two staggered walls with a gap each: a chicane.
                                 const bool w1 = c.x > -1.2 && c.x < -0.9 && c.y > -0.4;
                                 const bool w2 = c.x > 0.9 && c.x < 1.2 && c.y < 0.4;
                                 return w1 || w2;
                               })};
  const RobotParams robot;
  std::size_t points = 0;
  for (const map::GridMap& world : maps) {
    const map::LocalMap local = map::LocalMapBuilder(map::LocalMapParams{}).build(world, {0, 0, 0});
    for (std::uint64_t seed : {7u, 11u, 23u}) {
      PlannerParams params;
      ClfRrtStar planner{params, clf::ClfParams{}, robot};
      ASSERT_EQ(planner.reset(local, {-3.0, 0.0, 0.0}, {3.0, 0.5}, seed), PlanStatus::kReady);
      const Plan plan = planner.solve(iterations(1500));
      const double footprint_and_margin = robot.footprint_radius + params.clearance_margin;
      const double need = footprint_and_margin + 0.5 * std::sqrt(2.0) * local.geometry().resolution;
      const auto check_chords = [&](std::span<const Pose2> samples, const char* what) {
        for (std::size_t i = 0; i + 1 < samples.size(); ++i) {
          const Vec2 a = samples[i].position();
          const Vec2 b = samples[i + 1].position();
          for (int j = 0; j <= 8; ++j) {
            const Vec2 p = a + (j / 8.0) * (b - a);
            ++points;
            ASSERT_GT(brute_clearance(local, p, need + 0.1), footprint_and_margin)
                << what << ", seed " << seed << ", chord " << i << " at " << j << "/8";
            const Vec2 centre = local.geometry().center(local.geometry().cell_of(p));
            ASSERT_GT(brute_clearance(local, centre, need + 0.1), need)
                << what << ", seed " << seed << ", chord " << i << " at " << j << "/8";
          }
        }
      };
      for (NodeId n = 1; n < static_cast<NodeId>(planner.tree().size()); ++n)
        check_chords(planner.tree().edge(n), "tree edge");
      ASSERT_EQ(plan.status, PlanStatus::kExact) << "seed " << seed;
      check_chords(plan.trajectory, "plan");
    }
  }
  EXPECT_GT(points, 10000u);
}

// A golden value: the plan of FindsAnExactPathAroundTheWall (seed 7, 3000
// iterations) costs exactly this. Any change to what the tree explores, to
// ChooseParent's and ReWire's pruning or to the edge cost moves it (a lower
// bound that over-estimates, for one, prunes good parents and raises it).
TEST(Planner, GoldenPlanCostForSeed7) {
  Fixture f;
  ASSERT_EQ(f.planner.reset(f.local, {-3.0, 0.0, 0.0}, {3.0, 0.5}, 7), PlanStatus::kReady);
  const Plan p = f.planner.solve(iterations(3000));
  ASSERT_EQ(p.status, PlanStatus::kExact);
  EXPECT_NEAR(p.cost, 11.661112789715487, 1e-9);
}

// Informed sampling (PlannerParams::informed_sampling): once a path exists,
// uniform, sector and Gaussian samples that could lie on no cheaper path are
// drawn again in the ellipse of those that could. Round a box on a flat floor
// (no terrain cost, so the ellipse is tight) the paths of 800 iterations are
// shorter with it than without, the trees keep their invariants, and with
// the lyapunov metric (no length bound) it changes nothing.
TEST(Planner, InformedSamplingShortensThePathsOfABudget) {
  const map::GridMap global = test::centred_floor(
      [](Vec2 c) { return c.x > -0.3 && c.x < 0.3 && c.y > -0.6 && c.y < 0.6; });
  const map::LocalMap local =
      map::LocalMapBuilder(map::LocalMapParams{}).build(global, {0.0, 0.0, 0.0});
  double sum[2] = {0.0, 0.0};
  int shorter = 0;
  for (std::uint64_t seed = 1; seed <= 16; ++seed) {
    double cost[2] = {0.0, 0.0};
    for (int informed = 0; informed < 2; ++informed) {
      PlannerParams p;
      p.informed_sampling = informed == 1;
      ClfRrtStar planner(p, clf::ClfParams{}, RobotParams{});
      ASSERT_EQ(planner.reset(local, {-3.0, 0.0, 0.0}, {3.0, 0.0}, seed), PlanStatus::kReady);
      const Plan plan = planner.solve(iterations(800));
      ASSERT_EQ(plan.status, PlanStatus::kExact) << "seed " << seed;
      EXPECT_FALSE(planner.check_invariants()) << *planner.check_invariants();
      cost[informed] = plan.cost;
    }
    sum[0] += cost[0];
    sum[1] += cost[1];
    if (cost[1] < cost[0] - 1e-9) ++shorter;
  }
  EXPECT_LT(sum[1], sum[0]);
  EXPECT_GE(shorter, 10) << "of 16";
  std::uint64_t hashes[2] = {0, 0};
  for (int informed = 0; informed < 2; ++informed) {
    PlannerParams p;
    p.metric = EdgeCostMetric::kLyapunov;
    p.informed_sampling = informed == 1;
    ClfRrtStar planner(p, clf::ClfParams{}, RobotParams{});
    ASSERT_EQ(planner.reset(local, {-3.0, 0.0, 0.0}, {3.0, 0.0}, 3), PlanStatus::kReady);
    (void)planner.solve(iterations(400));
    hashes[informed] = planner.tree().hash();
  }
  EXPECT_EQ(hashes[0], hashes[1]);
}

// What the informed set rests on: with the arc_length metric a node's path
// from the root is no longer than its cost. (A turn into the field of view is
// charged its time at max_forward_speed; in principle a ramp blend of the held
// command could walk up to hypot(max_forward, max_lateral), 4 % faster with
// the defaults, which this would catch.) Every node of trees grown from starts
// that face away from the goal (so that they turn first), on a map with a box
// and terrain cost; seeded random starts.
TEST(Planner, EveryPathIsAtMostItsCost) {
  const map::GridMap global = scene();
  const map::LocalMap local = map::LocalMapBuilder(map::LocalMapParams{}).build(global, {});
  const RobotParams robot;
  Rng rng(404);
  std::size_t checked = 0;
  for (int trial = 0; trial < 8; ++trial) {
    PlannerParams p;
    p.lateral_weight = trial % 2 == 0 ? 1.0 : 2.0;
    p.k_t = trial % 3 == 0 ? 0.0 : 1.0;
    ClfRrtStar planner(p, clf::ClfParams{}, robot);
    const Pose2 start{rng.uniform(-3.0, -2.0), rng.uniform(-1.0, 1.0), rng.uniform(1.5, 4.7)};
    ASSERT_EQ(planner.reset(local, start, {3.0, rng.uniform(-1.0, 1.0)}, 10 + trial),
              PlanStatus::kReady);
    (void)planner.solve(iterations(300));
    const Tree& tree = planner.tree();
    for (NodeId id = 1; id < static_cast<NodeId>(tree.size()); ++id) {
      double length = 0.0;
      for (NodeId n : tree.path_to(id)) {
        const auto edge = tree.edge(n);
        for (std::size_t i = 1; i < edge.size(); ++i)
          length += (edge[i].position() - edge[i - 1].position()).norm();
      }
      ASSERT_LE(length, tree.node(id).cost + 1e-9) << "trial " << trial << " node " << id;
      ++checked;
    }
  }
  EXPECT_GT(checked, 1000u);
}

// The clearance cost (PlannerParams::clearance_cost): round the wall and
// the box the plans keep more room with it than without (8 seeds), the cost
// is part of the map part of edge costs that the invariants recompute, and
// the length it costs is small.
TEST(Planner, TheClearanceCostKeepsRoomRoundCorners) {
  const map::GridMap global = scene();
  const map::LocalMap local = map::LocalMapBuilder(map::LocalMapParams{}).build(global, {});
  // Room: the least clearance along the plan.
  const auto room = [&local](const Plan& p) {
    double least = std::numeric_limits<double>::infinity();
    for (const Pose2& q : p.trajectory)
      least = std::min(least, static_cast<double>(local.clearance_at(q.position())));
    return least;
  };
  double room_on = 0.0;
  double room_off = 0.0;
  double length_on = 0.0;
  double length_off = 0.0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    for (const double weight : {0.0, 1.0}) {
      PlannerParams params;
      params.clearance_cost = weight;
      params.clearance_preferred = 0.3;
      ClfRrtStar planner(params, clf::ClfParams{}, RobotParams{});
      ASSERT_EQ(planner.reset(local, {-3.0, 0.0, 0.0}, {3.0, 0.5}, seed), PlanStatus::kReady);
      const Plan p = planner.solve(iterations(3000));
      ASSERT_EQ(p.status, PlanStatus::kExact) << "seed " << seed;
      ASSERT_FALSE(planner.check_invariants()) << *planner.check_invariants();
      (weight > 0.0 ? room_on : room_off) += room(p) / 8.0;
      (weight > 0.0 ? length_on : length_off) += p.distance_cost / 8.0;
      if (weight > 0.0) {
        EXPECT_GT(p.traversability_cost, 0.0) << "seed " << seed;
      }
    }
  }
  EXPECT_GT(room_on, room_off + 0.08) << "least clearance " << room_on << " against " << room_off;
  EXPECT_LT(length_on, 1.1 * length_off) << length_on << " against " << length_off;
}

// A cost, not a constraint: a wall across with a 0.9 m gap (0.10 m of room
// either side beyond the footprint and the margin, less than
// clearance_preferred) and a way round its end 4 m away. The plan still
// takes the gap (the way round is longer than the gap costs), and the
// clearance part of a segment is clearance_cost per metre times the
// shortfall, zero where the room exceeds the preferred distance.
TEST(Planner, TheClearanceCostStillPassesANarrowGap) {
  const map::GridMap global = test::centred_floor(
      [](Vec2 c) { return c.x > -0.2 && c.x < 0.2 && std::abs(c.y) > 0.45 && c.y < 4.0; });
  const map::LocalMap local = map::LocalMapBuilder(map::LocalMapParams{}).build(global, {});
  PlannerParams params;
  params.clearance_cost = 2.0;
  params.clearance_preferred = 0.3;
  ClfRrtStar planner(params, clf::ClfParams{}, RobotParams{});
  ASSERT_EQ(planner.reset(local, {-2.0, 0.0, 0.0}, {2.0, 0.0}, 3), PlanStatus::kReady);
  const Plan p = planner.solve(iterations(3000));
  ASSERT_EQ(p.status, PlanStatus::kExact) << p.reason;
  EXPECT_FALSE(planner.check_invariants());
  double widest = 0.0;  // how far from y = 0 the plan crosses the wall's line
  for (std::size_t i = 1; i < p.trajectory.size(); ++i) {
    if ((p.trajectory[i - 1].x < 0.0) != (p.trajectory[i].x < 0.0))
      widest = std::max(widest, std::abs(p.trajectory[i].y));
  }
  EXPECT_LT(widest, 0.45);
  EXPECT_GT(p.traversability_cost, 0.0);
  EXPECT_GT(planner.clearance_cost({-0.05, 0.0}, {0.05, 0.0}), 0.0);
  EXPECT_EQ(planner.clearance_cost({-3.05, -3.0}, {-3.0, -3.0}), 0.0);  // metres of room
  EXPECT_NEAR(planner.clearance_cost({-0.05, 0.0}, {0.05, 0.0}) /
                  planner.clearance_cost({-0.05, 0.0}, {0.0, 0.0}),
              2.0, 1e-9);  // per metre walked
  // Inside the margin (the edges that leave a tight start) the cost keeps
  // growing as the room shrinks: every centimetre gained there pays.
  double previous = 0.0;
  for (const double y : {0.0, 0.1, 0.2, 0.25}) {  // towards the gap's side (|y| > 0.45 blocked)
    const double c = planner.clearance_cost({0.0, y}, {0.0, y + 0.01});
    EXPECT_GT(c, previous + 1e-4) << "y " << y;
    previous = c;
  }
  EXPECT_GT(previous, 2.0 * 0.01);  // more than the cap of the room beyond the margin
}

// Lower-bound pruning (ChooseParent, ReWire, and rollouts stopped once their
// cost cannot win) leaves the tree unchanged: on and off give the same tree,
// node for node, with fewer steers when on. Both metrics, and the clearance
// cost on (seed 3), whose part the bounds leave out.
TEST(Planner, LowerBoundPruningDoesNotChangeTheTree) {
  Fixture f;
  for (const EdgeCostMetric metric : {EdgeCostMetric::kArcLength, EdgeCostMetric::kLyapunov}) {
    for (std::uint64_t seed : {1u, 2u, 3u}) {
      PlannerParams on;
      on.metric = metric;
      if (seed == 3) on.clearance_preferred = 0.3;
      PlannerParams off = on;
      off.lower_bound_pruning = false;
      ClfRrtStar a{on, clf::ClfParams{}, RobotParams{}};
      ClfRrtStar b{off, clf::ClfParams{}, RobotParams{}};
      ASSERT_EQ(a.reset(f.local, {-3.0, 0.0, 0.0}, {3.0, 0.5}, seed), PlanStatus::kReady);
      ASSERT_EQ(b.reset(f.local, {-3.0, 0.0, 0.0}, {3.0, 0.5}, seed), PlanStatus::kReady);
      const Plan pa = a.solve(iterations(1500));
      const Plan pb = b.solve(iterations(1500));
      // Node for node: the same parent, pose and cost (to rounding: a
      // stopped rollout sums its segments in another order).
      ASSERT_EQ(a.tree().size(), b.tree().size()) << "seed " << seed;
      for (NodeId i = 0; i < static_cast<NodeId>(a.tree().size()); ++i) {
        const Node& x = a.tree().node(i);
        const Node& y = b.tree().node(i);
        ASSERT_EQ(x.parent, y.parent) << "node " << i << " seed " << seed;
        ASSERT_NEAR(x.pose.x, y.pose.x, 1e-9) << "node " << i;
        ASSERT_NEAR(x.pose.y, y.pose.y, 1e-9) << "node " << i;
        ASSERT_NEAR(x.cost, y.cost, 1e-9 * (1.0 + x.cost)) << "node " << i;
      }
      EXPECT_NEAR(pa.cost, pb.cost, 1e-9 * (1.0 + pa.cost));
      EXPECT_LT(a.stats().parent_steers + a.stats().rewire_steers,
                b.stats().parent_steers + b.stats().rewire_steers);
      EXPECT_FALSE(b.check_invariants()) << *b.check_invariants();
    }
  }
}

}  // namespace
}  // namespace clfnav::planning

namespace clfnav::planning {
namespace {

/// A wall across the floor at x = 0 with a slit of @p width [m] at y = 0.
map::GridMap slit_scene(double width) {
  return test::centred_floor(
      [width](Vec2 c) { return c.x > -0.2 && c.x < 0.2 && std::abs(c.y) > 0.5 * width; });
}

// The narrow-passage problem of RRTs: a slit that leaves the planner a few
// centimetres of lateral room (0.8 m wide: every cell an edge passes through
// needs 0.2 + 0.15 m plus half a cell diagonal from the wall). Samples near a
// route through it (as the global layer gives) find it far more often.
TEST(Planner, ARouteThroughASlitIsFoundMoreOften) {
  const map::GridMap global = slit_scene(0.8);
  const map::LocalMap local =
      map::LocalMapBuilder(map::LocalMapParams{}).build(global, {0.0, 0.0, 0.0});
  const std::vector<Vec2> route{{-3.0, 1.0}, {-0.5, 0.0}, {0.5, 0.0}, {3.0, -1.0}};
  int found[2] = {0, 0};
  for (int guided = 0; guided < 2; ++guided) {
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      ClfRrtStar planner(PlannerParams{}, clf::ClfParams{}, RobotParams{});
      ASSERT_EQ(planner.reset(local, {-3.0, 1.0, 0.0}, {3.0, -1.0}, seed), PlanStatus::kReady);
      if (guided == 1) planner.set_route(route);
      if (planner.solve(iterations(300)).status == PlanStatus::kExact) ++found[guided];
    }
  }
  // Measured: 7 of 20 without the route, 16 of 20 with it.
  EXPECT_GE(found[1], 12);
  EXPECT_GE(found[1], found[0] + 6);
}

// The motion model of Steer (issue 12, item 2): a goal behind starts with the
// walking turn into the field of view, whose time costs what the robot would
// walk at full speed; with turn_walk_speed 0 it is the paper's turn in place.
TEST(Planner, AGoalBehindStartsWithATurnIntoViewThatCostsItsTime) {
  Fixture f;
  PlannerParams params;  // turn_in_place is the default
  ASSERT_TRUE(params.turn_in_place);
  params.model_reactive = false;  // the turn's closed form (the shaped one: Rollout.Shaped*)
  for (const double walk : {0.2, 0.0}) {
    RobotParams robot;
    robot.turn_walk_speed = walk;
    ClfRrtStar planner(params, clf::ClfParams{}, robot);
    // Facing +x at (-1, -3.5); the goal 2.5 m behind, the way free.
    const Pose2 start{-1.0, -3.5, 0.0};
    ASSERT_EQ(planner.reset(f.local, start, {-3.5, -3.5}, 5), PlanStatus::kReady);
    const Plan p = planner.solve(iterations(600));
    ASSERT_EQ(p.status, PlanStatus::kExact) << p.reason;
    ASSERT_GE(p.trajectory.size(), 3u);
    // The first edge's target is behind too: the turn is the fov's
    // complement of its bearing.
    const Vec2 target = p.wayposes[1].position();
    const clf::PolarState s0 = clf::polar_state(start, target);
    const double fov = clf::fov_half_angle(clf::ClfParams{});
    ASSERT_GT(std::abs(s0.delta), fov);
    const double turn = std::abs(s0.delta) - (fov - clf::ClfParams{}.fov_hysteresis);
    const double duration = turn / robot.turn_in_place_rate;
    // The samples of the turn: straight at the target (the bearing stays),
    // the heading turning at the turn rate, until the turn is done.
    const std::size_t edge_end = p.waypose_samples[1];
    std::size_t i = 1;
    while (i < edge_end &&
           std::abs(angle_difference(p.trajectory[i].theta, start.theta)) < turn - 1e-9) {
      EXPECT_NEAR(
          wrap_angle(std::atan2(target.y - p.trajectory[i].y, target.x - p.trajectory[i].x)),
          wrap_angle(s0.delta + start.theta), 1e-9)
          << "walk " << walk << " sample " << i;
      ++i;
    }
    if (i < edge_end) {  // the turn ended before the first waypose
      EXPECT_NEAR((p.trajectory[i].position() - start.position()).norm(), walk * duration, 1e-9)
          << "walk " << walk;
      EXPECT_NEAR(std::abs(angle_difference(p.trajectory[i].theta, start.theta)), turn, 1e-9);
    }
    // Distance part: at least the way (2.5 m less the goal tolerance) with
    // the turn's time at full speed instead of its walk.
    const double turned = std::min(
        duration, (p.trajectory[i].position() - start.position()).norm() / std::max(walk, 1e-9));
    EXPECT_GE(p.distance_cost,
              2.5 - params.goal_tolerance + turned * (robot.max_forward_speed - walk) - 1e-6)
        << "walk " << walk;
    EXPECT_FALSE(planner.check_invariants()) << *planner.check_invariants();
  }
}

// With model_reactive, Steer's first edges start their ramp from the
// robot's command: walking sideways already, the first samples keep going
// sideways; from rest they start along the law's direction.
TEST(Planner, TheStartCommandIsWhereTheRampOfTheFirstEdgesStarts) {
  Fixture f;
  PlannerParams params;
  params.model_reactive = true;
  ClfRrtStar planner(params, clf::ClfParams{}, RobotParams{});
  EXPECT_THROW(planner.set_start_command({NAN, 0.0, 0.0}), std::invalid_argument);
  const Pose2 start{-3.0, 0.0, 0.0};
  const auto first_step = [&](const BodyCommand& command) {
    planner.set_start_command(command);
    EXPECT_EQ(planner.reset(f.local, start, {-1.0, 0.0}, 3), PlanStatus::kReady);
    const Plan p = planner.solve(iterations(200));
    EXPECT_EQ(p.status, PlanStatus::kExact);
    EXPECT_FALSE(planner.check_invariants());
    return p.trajectory.at(1).position() - start.position();
  };
  const Vec2 at_rest = first_step({});
  const Vec2 sideways = first_step({0.0, 0.2, 0.0});
  EXPECT_NEAR(at_rest.y, 0.0, 0.02);  // straight at the goal ahead
  EXPECT_GT(sideways.y, 0.01);        // still drifting left
}

// Dynamic domain (PlannerParams::domain_radius): facing the wall from 0.4 m,
// most samples are nearest to the root under ell and its Extends walk into
// the wall. Once blocked, the root takes only samples within the domain
// radius, so the iterations grow the nodes that can: more nodes in the same
// iterations, on every seed, with the invariants kept. Off, no sample is
// drawn again.
TEST(Planner, TheDynamicDomainGrowsTheTreeAwayFromAWallAhead) {
  Fixture f;
  const Pose2 start{-0.6, 0.25, 0.0};
  const auto grow = [&](double radius, std::uint64_t seed) {
    PlannerParams params;
    params.domain_radius = radius;
    ClfRrtStar planner(params, clf::ClfParams{}, RobotParams{});
    EXPECT_EQ(planner.reset(f.local, start, {3.0, 0.5}, seed), PlanStatus::kReady);
    planner.solve(iterations(150));
    EXPECT_FALSE(planner.check_invariants()) << *planner.check_invariants();
    if (radius == 0.0) {
      EXPECT_EQ(planner.stats().samples_outside_domain, 0u);
    } else {
      EXPECT_GT(planner.stats().samples_outside_domain, 0u);
    }
    return planner.tree().size();
  };
  std::size_t on = 0;
  std::size_t off = 0;
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const std::size_t with = grow(PlannerParams{}.domain_radius, seed);
    const std::size_t without = grow(0.0, seed);
    EXPECT_GE(with, without) << "seed " << seed;
    on += with;
    off += without;
  }
  EXPECT_GT(on, off + off / 2) << on << " nodes against " << off;
}

// solve() says why it ended, and a full tree ends it at once (before, it
// spun through the whole budget with nothing left to add).
TEST(Planner, SolveSaysWhyItStopped) {
  Fixture f;
  ClfRrtStar unset(f.params, clf::ClfParams{}, RobotParams{});
  EXPECT_EQ(unset.solve(iterations(10)).stopped, StopReason::kNotRun);
  ClfRrtStar planner(f.params, clf::ClfParams{}, RobotParams{});
  ASSERT_EQ(planner.reset(f.local, {-3.0, 0.0, 0.0}, {3.0, 0.5}, 7), PlanStatus::kReady);
  EXPECT_EQ(planner.solve(iterations(50)).stopped, StopReason::kIterations);
  StopCondition cost;
  cost.cost_threshold = std::numeric_limits<double>::infinity();
  cost.max_iterations = 100000;
  const Plan first = planner.solve(cost);  // ends at the first exact path
  ASSERT_EQ(first.status, PlanStatus::kExact);
  EXPECT_EQ(first.stopped, StopReason::kCost);
  StopCondition stall;
  stall.stall_iterations = 20;
  stall.stall_fraction = 0.5;
  EXPECT_EQ(planner.solve(stall).stopped, StopReason::kConverged);
  StopCondition time;
  time.time_budget = 0.0;
  EXPECT_EQ(planner.solve(time).stopped, StopReason::kTime);
  std::atomic<bool> cancel{true};
  StopCondition cancelled;
  cancelled.cancel = &cancel;
  EXPECT_EQ(planner.solve(cancelled).stopped, StopReason::kCancelled);

  PlannerParams small = f.params;
  small.max_nodes = 30;
  ClfRrtStar full(small, clf::ClfParams{}, RobotParams{});
  ASSERT_EQ(full.reset(f.local, {-3.0, 0.0, 0.0}, {3.0, 0.5}, 7), PlanStatus::kReady);
  const Plan p = full.solve(iterations(1000000));
  EXPECT_EQ(p.stopped, StopReason::kTreeFull);
  EXPECT_EQ(full.tree().size(), 30u);
  EXPECT_LT(full.iterations(), 1000000u);  // it did not run the whole budget
  EXPECT_EQ(to_string(StopReason::kTreeFull), "tree_full");
  EXPECT_EQ(to_string(StopReason::kConverged), "converged");
}

TEST(Planner, AnEmptyRouteSamplesAsWithoutOne) {
  Fixture f;
  const auto grow = [&](bool set_empty) {
    ClfRrtStar planner(f.params, clf::ClfParams{}, RobotParams{});
    EXPECT_EQ(planner.reset(f.local, {-3.0, 0.0, 0.0}, {3.0, 0.5}, 3), PlanStatus::kReady);
    if (set_empty) {
      planner.set_route(std::vector<Vec2>{{1.0, 1.0}, {5.0, 1.0}});
      planner.set_route({});  // cleared again
      EXPECT_TRUE(planner.route().empty());
    }
    const Plan p = planner.solve(iterations(400));
    return std::make_pair(planner.tree().size(), p.cost);
  };
  EXPECT_EQ(grow(false), grow(true));
  ClfRrtStar planner(f.params, clf::ClfParams{}, RobotParams{});
  EXPECT_THROW(planner.set_route(std::vector<Vec2>{{0.0, 0.0}, {NAN, 1.0}}), std::invalid_argument);
  planner.set_route(std::vector<Vec2>{{1.0, 1.0}, {1.0, 1.0}});  // no length: no route
  EXPECT_TRUE(planner.route().empty());
  PlannerParams p;
  p.route_probability = 0.5;
  EXPECT_NE(p.validate()->find("mover_probability = 1.25 is invalid"), std::string::npos);
}

}  // namespace
}  // namespace clfnav::planning

namespace clfnav::planning {
namespace {

/// The contract of every planner configuration (issue 12, item 8): the edge
/// metric x the FoV-penalised distance x the traversability gap x Steer's
/// motion model (0: the CLF alone, 1: with the walking turn into view, 2:
/// also the reactive loop's cruise speed and ramp), on undulating ground with
/// the wall and the box.
using Config = std::tuple<EdgeCostMetric, double, double, int>;
std::string config_name(const Config& c) {
  std::string name = std::get<0>(c) == EdgeCostMetric::kArcLength ? "arc_length" : "lyapunov";
  name += std::get<1>(c) > 0.0 ? "_fov" : "_plain";
  name += std::isfinite(std::get<2>(c)) ? "_gap" : "_nogap";
  name += std::get<3>(c) == 0 ? "_noturn" : std::get<3>(c) == 1 ? "_turn" : "_reactive";
  return name;
}
class PlannerContract : public ::testing::TestWithParam<Config> {};

TEST_P(PlannerContract, ExactCollisionFreeConsistentMonotoneAndDeterministic) {
  PlannerParams params;
  int model = 0;
  std::tie(params.metric, params.fov_penalty, params.traversability_gap, model) = GetParam();
  params.turn_in_place = model >= 1;
  params.model_reactive = model == 2;
  map::GridMap global = scene();
  const map::LayerId e = global.layer_id(map::layers::kElevation);
  const map::GridGeometry& g = global.geometry();
  for (std::size_t i = 0; i < g.cell_count(); ++i) {
    const Vec2 c = g.center(g.cell(i));
    global.layer(e)[i] = static_cast<float>(0.15 * std::sin(1.3 * c.x) * std::cos(0.9 * c.y));
  }
  const map::LocalMap local =
      map::LocalMapBuilder(map::LocalMapParams{}).build(global, {0.0, 0.0, 0.0});
  const RobotParams robot;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const Pose2 start{-3.0, -1.0 + 0.5 * static_cast<double>(seed),
                      0.8 * static_cast<double>(seed)};
    const Vec2 goal{3.0, 0.5};
    ClfRrtStar planner(params, clf::ClfParams{}, robot);
    ASSERT_EQ(planner.reset(local, start, goal, seed), PlanStatus::kReady);
    const Plan p = planner.solve(iterations(1500));
    ASSERT_EQ(p.status, PlanStatus::kExact) << "seed " << seed << ": " << p.reason;
    EXPECT_FALSE(planner.check_invariants()) << *planner.check_invariants();
    EXPECT_NEAR(p.cost, p.distance_cost + p.traversability_cost, 1e-9);
    EXPECT_GT(p.distance_cost, 0.0);
    EXPECT_GE(p.traversability_cost, 0.0);
    EXPECT_EQ(p.wayposes.front(), start);
    EXPECT_LE((p.wayposes.back().position() - goal).norm(), params.goal_tolerance);
    ASSERT_EQ(p.waypose_samples.size(), p.wayposes.size());
    for (std::size_t i = 0; i < p.wayposes.size(); ++i) {
      EXPECT_EQ(p.trajectory[p.waypose_samples[i]], p.wayposes[i]);
    }
    for (const Pose2& q : p.trajectory) {
      ASSERT_TRUE(local.is_free(q.position(), robot.footprint_radius + params.clearance_margin));
    }
    for (std::size_t i = 1; i < p.cost_history.size(); ++i) {
      EXPECT_LT(p.cost_history[i].second, p.cost_history[i - 1].second);
    }
    ClfRrtStar again(params, clf::ClfParams{}, robot);
    ASSERT_EQ(again.reset(local, start, goal, seed), PlanStatus::kReady);
    (void)again.solve(iterations(1500));
    EXPECT_EQ(again.tree().hash(), planner.tree().hash());
  }
}

INSTANTIATE_TEST_SUITE_P(
    MetricFovGapTurn, PlannerContract,
    ::testing::Combine(::testing::Values(EdgeCostMetric::kArcLength, EdgeCostMetric::kLyapunov),
                       ::testing::Values(0.0, 2.0),
                       ::testing::Values(std::numeric_limits<double>::infinity(), 0.05),
                       ::testing::Values(0, 1, 2)),
    [](const auto& param_info) { return config_name(param_info.param); });

}  // namespace
}  // namespace clfnav::planning
