// The planner at scale (issue 16): random small worlds and problems, the
// tree's invariants after every iteration, no NaN, and every plan free of
// collisions by the exact metric (the robot's disc against the blocked cells'
// squares, by brute force). The CI count is small; scripts/properties.sh runs
// 10^4 (tests/support/properties.hpp).
//
// What the planner promises in that metric (planner.hpp, "Clearance"): the
// cells along a plan have a centre clearance above N = footprint + half a
// cell diagonal + clearance_margin, so every point of it keeps more than
// footprint + clearance_margin from every blocked cell's centre, and more
// than footprint + clearance_margin - half a cell diagonal from every blocked
// cell's square (not footprint + clearance_margin: the first run of 10^4
// found a sample 0.346 m from a square, with 0.35 m asked for).

#include <algorithm>
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include <clfnav/core/angle.hpp>
#include <clfnav/map/local_map.hpp>
#include <clfnav/planning/planner.hpp>

#include "support/floor_world.hpp"
#include "support/properties.hpp"

namespace clfnav::planning {
namespace {

struct Obstacle {
  Vec2 centre;
  double half_x, half_y;  ///< a box; half_y < 0: a disc of radius half_x.
};

/// A 12 x 12 m floor (test::centred_floor) with 0-7 random boxes and discs
/// within 4 m of the origin and undulating ground of up to 0.15 m.
map::GridMap random_world(Rng& rng) {
  std::vector<Obstacle> obstacles(rng.uniform_index(8));
  for (Obstacle& o : obstacles) {
    o.centre = {rng.uniform(-4.0, 4.0), rng.uniform(-4.0, 4.0)};
    o.half_x = rng.uniform(0.1, 1.2);
    o.half_y = rng.uniform01() < 0.5 ? rng.uniform(0.1, 1.2) : -1.0;
  }
  map::GridMap m = test::centred_floor([&](Vec2 c) {
    return std::any_of(obstacles.begin(), obstacles.end(), [c](const Obstacle& o) {
      const Vec2 d = c - o.centre;
      return o.half_y < 0.0 ? d.norm() < o.half_x
                            : std::abs(d.x) < o.half_x && std::abs(d.y) < o.half_y;
    });
  });
  const double a = rng.uniform(0.0, 0.15), kx = rng.uniform(0.3, 2.0), ky = rng.uniform(0.3, 2.0);
  const map::LayerId e = m.layer_id(map::layers::kElevation);
  const map::GridGeometry& g = m.geometry();
  for (std::size_t i = 0; i < g.cell_count(); ++i) {
    const Vec2 c = g.center(g.cell(i));
    m.layer(e)[i] = static_cast<float>(a * std::sin(kx * c.x) * std::cos(ky * c.y));
  }
  return m;
}

/// The exact distance from @p p to the nearest blocked cell square of
/// @p local within @p reach (infinity beyond), by brute force.
double distance_to_blocked_squares(const map::LocalMap& local, Vec2 p, double reach) {
  const map::GridGeometry& g = local.geometry();
  const map::CellIndex c = g.cell_of(p);
  const int k = static_cast<int>(std::ceil(reach / g.resolution)) + 1;
  const double h = 0.5 * g.resolution;
  double best = std::numeric_limits<double>::infinity();
  for (int y = c.y - k; y <= c.y + k; ++y) {
    for (int x = c.x - k; x <= c.x + k; ++x) {
      if (!g.contains(map::CellIndex{x, y})) continue;
      if (map::is_walkable(local.classes()[g.linear({x, y})])) continue;
      const Vec2 q = g.center({x, y});
      const double dx = std::max(std::abs(p.x - q.x) - h, 0.0);
      const double dy = std::max(std::abs(p.y - q.y) - h, 0.0);
      best = std::min(best, std::hypot(dx, dy));
    }
  }
  return best;
}

/// A random pose within 3.5 m of the origin whose disc keeps @p need from
/// every blocked square; none after 200 tries.
std::optional<Pose2> random_free_pose(Rng& rng, const map::LocalMap& local, double need) {
  for (int attempt = 0; attempt < 200; ++attempt) {
    const Pose2 q{rng.uniform(-3.5, 3.5), rng.uniform(-3.5, 3.5), rng.uniform(-kPi, kPi)};
    if (local.is_free(q.position(), need) &&
        distance_to_blocked_squares(local, q.position(), need + 0.1) > need)
      return q;
  }
  return std::nullopt;
}

/// The room a start or goal gets: footprint + the default clearance margin +
/// half a cell diagonal.
double need_of(const map::LocalMap& local) {
  return RobotParams{}.footprint_radius + PlannerParams{}.clearance_margin +
         0.5 * std::sqrt(2.0) * local.geometry().resolution;
}

TEST(PlannerProperties, InvariantsAfterEveryIterationNoNaNAndExactlyCollisionFreePlans) {
  const test::PropertyCases cases = test::property_cases(24);
  constexpr std::size_t kIterations = 250;
  std::uint64_t problems = 0, exact = 0, approximate = 0, iterations = 0;
  for (std::uint64_t i = cases.first; i < cases.last; ++i) {
    Rng rng = cases.rng(i);
    // A world with a free start and goal at least 1 m apart (a few draws).
    std::optional<map::GridMap> world;
    std::optional<map::LocalMap> local_map;
    std::optional<Pose2> start, goal;
    for (int attempt = 0; attempt < 20 && !goal; ++attempt) {
      world = random_world(rng);
      local_map = map::LocalMapBuilder(map::LocalMapParams{}).build(*world, {0, 0, 0});
      start = random_free_pose(rng, *local_map, need_of(*local_map));
      goal = start ? random_free_pose(rng, *local_map, need_of(*local_map)) : std::nullopt;
      if (goal && (start->position() - goal->position()).norm() < 1.0) goal.reset();
    }
    if (!goal) continue;
    const map::LocalMap& local = *local_map;
    PlannerParams params;
    params.metric = rng.uniform01() < 0.5 ? EdgeCostMetric::kArcLength : EdgeCostMetric::kLyapunov;
    params.fov_penalty = rng.uniform01() < 0.5 ? 0.0 : rng.uniform(0.5, 4.0);
    params.traversability_gap =
        rng.uniform01() < 0.5 ? std::numeric_limits<double>::infinity() : rng.uniform(0.01, 0.2);
    params.turn_in_place = rng.uniform01() < 0.7;
    params.model_reactive = params.turn_in_place && rng.uniform01() < 0.7;
    const clf::ClfParams clf_params = test::random_params<clf::ClfParams>(rng, 0.3);
    const RobotParams robot;
    const double half_diagonal = 0.5 * std::sqrt(2.0) * local.geometry().resolution;
    const double footprint_and_margin = robot.footprint_radius + params.clearance_margin;
    const double need = footprint_and_margin + half_diagonal;
    const double kept = footprint_and_margin - half_diagonal;  // from every blocked square
    ++problems;
    ClfRrtStar planner(params, clf_params, robot);
    ASSERT_EQ(planner.reset(local, *start, goal->position(), rng()), PlanStatus::kReady)
        << cases.reproduce(i);
    StopCondition one;
    one.max_iterations = 1;
    Plan plan;
    for (std::size_t it = 0; it < kIterations; ++it) {
      plan = planner.solve(one);
      ++iterations;
      const auto violation = planner.check_invariants();
      ASSERT_FALSE(violation) << cases.reproduce(i) << ", iteration " << it << ": " << *violation;
    }
    for (const Node& n : planner.tree().nodes()) {
      ASSERT_TRUE(std::isfinite(n.cost) && n.pose.is_finite()) << cases.reproduce(i);
    }
    // Every plan with a path, exact or approximate (the best partial path).
    if (plan.status == PlanStatus::kExact) ++exact;
    if (plan.status == PlanStatus::kApproximate) ++approximate;
    if (plan.trajectory.empty()) continue;
    ASSERT_TRUE(std::isfinite(plan.cost)) << cases.reproduce(i);
    ASSERT_GE(plan.trajectory.size(), 2u) << cases.reproduce(i);
    for (std::size_t k = 0; k < plan.trajectory.size(); ++k) {
      const Pose2& q = plan.trajectory[k];
      ASSERT_TRUE(q.is_finite()) << cases.reproduce(i) << ", sample " << k;
      // Every sample and every point between two samples keeps `kept`
      // (so the footprint is clear by clearance_margin - half a diagonal).
      ASSERT_GT(distance_to_blocked_squares(local, q.position(), need + 0.1), kept - 1e-9)
          << cases.reproduce(i) << ", sample " << k;
      if (k + 1 == plan.trajectory.size()) break;
      const Vec2 a = q.position(), b = plan.trajectory[k + 1].position();
      for (int j = 1; j < 8; ++j) {
        const Vec2 p = a + (j / 8.0) * (b - a);
        ASSERT_GT(distance_to_blocked_squares(local, p, need + 0.1), kept - 1e-9)
            << cases.reproduce(i) << ", between samples " << k << " and " << k + 1;
      }
    }
  }
  if (cases.count() >= 20) {
    EXPECT_GT(problems, cases.count() * 9 / 10);
    EXPECT_GT(exact, problems / 3) << "too few exact plans to check the paths";
  }
  RecordProperty("problems", std::to_string(problems));
  RecordProperty("exact", std::to_string(exact));
  RecordProperty("iterations", std::to_string(iterations));
  std::printf(
      "planner properties: %llu problems, %llu exact and %llu approximate plans, %llu iterations "
      "checked\n",
      static_cast<unsigned long long>(problems), static_cast<unsigned long long>(exact),
      static_cast<unsigned long long>(approximate), static_cast<unsigned long long>(iterations));
}

}  // namespace
}  // namespace clfnav::planning
