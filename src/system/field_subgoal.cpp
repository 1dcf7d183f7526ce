/// @file
/// find_subgoal_on_field (global_layer.hpp): the paper's sub-goal finder
/// (Sec. V-B-3, mission/subgoal.hpp) scored by the global layer's cost-to-go.

#include <algorithm>
#include <cmath>
#include <limits>

#include <clfnav/system/global_layer.hpp>

namespace clfnav::system {

std::optional<mission::Subgoal> find_subgoal_on_field(
    const map::LocalMap& local, const Pose2& robot, Vec2 final_goal, double footprint,
    double clearance, const mission::SubgoalParams& params, const global::CostToGoField& field,
    const global::CostToCome& come, std::optional<Vec2> previous) {
  const map::GridGeometry& g = local.geometry();
  const Vec2 p = robot.position();
  const auto total = [&](Vec2 q) {
    return come.at(q) + field.at(q);
  };
  if (g.contains(final_goal) && local.is_free(final_goal, footprint)) {
    // The final goal is in view and its cheapest route stays in the local map.
    const double via_window = come.at(final_goal);
    double direct = std::numeric_limits<double>::infinity();
    for (const double dx : {-1.0, 0.0, 1.0}) {
      for (const double dy : {-1.0, 0.0, 1.0}) {
        // The robot's own cell may be impassable (inside the band): its neighbours' values.
        const Vec2 q = p + field.geometry().resolution * Vec2{dx, dy};
        direct = std::min(direct, field.at(q) + (q - p).norm());
      }
    }
    // ... and is short: a winding way (round a block, into a spiral's core) is
    // left to sub-goals along it, which the local planner reaches one by one.
    const double straight = (final_goal - p).norm();
    if (std::isfinite(via_window) &&
        via_window <= params.route_factor * direct + params.route_slack &&
        via_window <= params.winding_factor * straight + params.radius)
      return mission::Subgoal{final_goal, true, {}};
  }
  const auto arc = mission::arc_radius(g, clearance, params);
  if (!arc) return std::nullopt;
  const double radius = *arc;
  mission::Subgoal out{{}, false, mission::arc_candidates(p, final_goal, radius, params)};
  for (mission::Candidate& c : out.candidates) c.cost = total(c.position);
  // Candidates with the clearance the planner keeps; in a place that tight
  // nowhere on the arc, those free for the footprint.
  const mission::Candidate* best = nullptr;
  for (const double need : {clearance, footprint}) {
    for (mission::Candidate& c : out.candidates) {
      c.usable = std::isfinite(c.cost) && local.is_free(c.position, need);
      if (c.usable && (best == nullptr || c.cost < best->cost)) best = &c;
    }
    if (best != nullptr) break;
  }
  if (best != nullptr) {
    out.goal = best->position;
  } else {
    // Nothing on the arc is reachable (a pocket smaller than the arc): the
    // last point of the field's route inside the arc that the planner accepts.
    std::optional<Vec2> carrot;
    for (const Vec2& q : field.path_from(p)) {
      if ((q - p).norm() > radius) break;
      if (local.is_free(q, footprint)) carrot = q;
    }
    if (!carrot || (*carrot - p).norm() < 2.0 * g.resolution) return std::nullopt;
    out.goal = *carrot;
    return out;
  }
  if (previous && local.is_free(*previous, footprint) && (*previous - p).norm() > 0.5 * radius) {
    // Hysteresis: stay with the previous choice unless clearly worse.
    const double kept = total(*previous);
    if (std::isfinite(kept) && kept <= best->cost + params.hysteresis) out.goal = *previous;
  }
  return out;
}

}  // namespace clfnav::system
