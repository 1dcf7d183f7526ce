#pragma once
// The lockstep configuration of a system test: a world, a start and the goals
// to reach in order; every other field at its default.
#include <utility>
#include <vector>

#include <clfnav/system/lockstep.hpp>

namespace clfnav::test {

inline system::SimConfig sim_config(const map::GridMap& world, const Pose2& start,
                                    std::vector<Vec2> goals) {
  system::SimConfig c;
  c.world = &world;
  c.start = start;
  c.goals = std::move(goals);
  return c;
}

}  // namespace clfnav::test
