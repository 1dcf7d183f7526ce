#pragma once
// A local map with a wall and a plan that runs into it (as a stale plan would
// after a push): the scene of the safety filter's tests and benchmark.
#include <memory>

#include <clfnav/map/clearance_grid.hpp>
#include <clfnav/map/local_map.hpp>
#include <clfnav/planning/planner.hpp>

#include "support/floor_world.hpp"

namespace clfnav::test {

/// The 8 m local map around (3, 3) of a 6 x 6 m floor at 0.05 m with a wall
/// of cells 3.0 <= x < 3.2 across it (cell centres 3.025 ... 3.175).
inline map::LocalMap wall_local_map() {
  const map::GridMap m = floor_world(6.0, 6.0, Box{3.0, 3.2, -1.0, 7.0});
  return map::LocalMapBuilder(map::LocalMapParams{}).build(m, {3.0, 3.0, 0.0});
}

/// An exact plan from (1, 3) to (5, 3), through the wall, carrying the
/// clearance of @p local.
inline std::shared_ptr<const planning::Plan> plan_through_wall(const map::LocalMap& local) {
  auto plan = std::make_shared<planning::Plan>();
  plan->status = planning::PlanStatus::kExact;
  plan->wayposes = {{1.0, 3.0, 0.0}, {5.0, 3.0, 0.0}};
  plan->goal = {5.0, 3.0};
  plan->clearance = std::make_shared<const map::ClearanceGrid>(local);
  return plan;
}

}  // namespace clfnav::test
