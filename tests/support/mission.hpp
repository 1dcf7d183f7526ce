#pragma once
// The missions of the runner tests (lockstep, Navigator, real time, UDP):
// a go-to-goal configuration of the system, and the small world most of
// them walk.
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include <clfnav/system/lockstep.hpp>

#include "support/floor_world.hpp"

namespace clfnav::test {

/// The system going from @p start through @p goals in order on @p world
/// (which must outlive the configuration); every other field at its default.
inline system::SimConfig sim_config(const map::GridMap& world, const Pose2& start,
                                    std::vector<Vec2> goals) {
  system::SimConfig c;
  c.world = &world;
  c.start = start;
  c.goals = std::move(goals);
  return c;
}

/// The system going from @p start to @p goal on @p world (which must
/// outlive the configuration) within @p time_limit [s], seeded with @p seed.
inline system::SimConfig mission(const map::GridMap& world, Pose2 start, Vec2 goal,
                                 std::uint64_t seed, double time_limit) {
  system::SimConfig c = sim_config(world, start, {goal});
  c.system.time_limit = time_limit;
  c.seed = seed;
  return c;
}

/// The system parameters that judge a mission's progress: goals reached
/// within @p goal_tolerance [m], failure after @p no_progress_time [s] without
/// progress or @p no_plan_time [s] without a plan (inf: never).
inline system::SystemParams rules(double goal_tolerance, double no_progress_time,
                                  double no_plan_time = std::numeric_limits<double>::infinity()) {
  system::SystemParams p;
  p.goal_tolerance = goal_tolerance;
  p.no_progress_time = no_progress_time;
  p.no_plan_time = no_plan_time;
  return p;
}

/// 8 x 6 m flat floor with a small box beside the straight line of
/// box_floor_mission().
inline map::GridMap box_floor() {
  return floor_world(8.0, 6.0, Box{3.5, 4.0, 3.2, 4.5});
}

/// From (1.5, 3) to (5, 3) on box_floor() @p world.
inline system::SimConfig box_floor_mission(const map::GridMap& world, std::uint64_t seed,
                                           double time_limit) {
  return mission(world, {1.5, 3.0, 0.0}, {5.0, 3.0}, seed, time_limit);
}

}  // namespace clfnav::test
