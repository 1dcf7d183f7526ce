// ClfRrtStar's warm start (paper Sec. VI-E: the previous plan's branch from its
// first unreached waypose, kept where the new map allows), the best goal node,
// and the plans it makes and publishes while solve() runs (snapshots).

#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <clfnav/planning/planner.hpp>

namespace clfnav::planning {

PlanStatus ClfRrtStar::warm_start(const map::LocalMap& local, const Pose2& robot, Vec2 goal,
                                  std::uint64_t seed, const Plan& previous,
                                  std::size_t first_unreached) {
  local_ = &local;
  const PlanStatus status = remember(validate_endpoints(robot, goal));
  if (!ready_) return status;
  start_tree(robot, goal, seed);
  if (first_unreached < 1 || first_unreached >= previous.wayposes.size()) return status;
  // The kept prefix, robot -> first unreached waypose, must be valid in the
  // new map, or the tree starts afresh; the rest of the branch is kept up to
  // its first edge that the map now blocks.
  NodeId parent = 0;
  for (std::size_t i = first_unreached; i < previous.wayposes.size(); ++i) {
    if (!connect(start_of(parent), previous.wayposes[i].position(), params_.max_steer_length,
                 Reach::kTarget, edge_a_)) {
      if (i == first_unreached) {
        start_tree(robot, goal, seed);
        return status;
      }
      ++stats_.warm_cut;
      break;
    }
    parent = insert(parent, edge_a_);
  }
  // Every new path goes through the first unreached waypose: the root keeps
  // it as its only child, so the robot's current target does not jump.
  // Among moving obstacles the kept branch is a start, not a constraint:
  // the way it takes may be the one they are about to block, so new paths
  // may leave the root in any direction.
  warm_started_ = true;
  anchored_ = !in_time();
  update_best();
  return status;
}

void ClfRrtStar::update_best() {
  NodeId best = kNoNode;
  double best_cost = std::numeric_limits<double>::infinity();
  for (NodeId id : goal_nodes_) {
    const Node& n = tree_.node(id);
    if ((n.pose.position() - goal_).norm() > params_.goal_tolerance || !safe_to_end(id)) continue;
    if (n.cost < best_cost || (n.cost == best_cost && id < best)) {
      best_cost = n.cost;
      best = id;
    }
  }
  best_goal_node_ = best;
}

Plan ClfRrtStar::make_plan(NodeId last, PlanStatus status, std::string reason) const {
  Plan plan;
  plan.status = status;
  plan.reason = std::move(reason);
  plan.iterations = iterations_;
  plan.tree_size = tree_.size();
  plan.time_to_first_solution = first_solution_time_;
  plan.cost_history = history_;
  plan.goal = goal_;
  if (last == kNoNode || tree_.empty()) return plan;
  const std::vector<NodeId> path = tree_.path_to(last);
  for (std::size_t i = 0; i < path.size(); ++i) {
    const Node& n = tree_.node(path[i]);
    plan.wayposes.push_back(n.pose);
    if (i == 0) {
      plan.trajectory.push_back(n.pose);
      plan.waypose_samples.push_back(0);
      continue;
    }
    const auto edge = tree_.edge(path[i]);
    plan.trajectory.insert(plan.trajectory.end(), edge.begin() + 1, edge.end());
    plan.waypose_samples.push_back(plan.trajectory.size() - 1);
    plan.distance_cost += n.edge_distance;
    plan.traversability_cost += n.edge_traversability;
  }
  plan.cost = tree_.node(last).cost;
  return plan;
}

void ClfRrtStar::publish(double elapsed) {
  if (best_goal_node_ == kNoNode) return;
  const double cost = tree_.node(best_goal_node_).cost;
  if (!(cost < published_cost_)) return;
  published_cost_ = cost;
  if (std::isnan(first_solution_time_)) first_solution_time_ = elapsed;
  history_.emplace_back(elapsed, cost);
  auto plan = std::make_shared<const Plan>(make_plan(best_goal_node_, PlanStatus::kExact, ""));
  published_.store(plan);
  if (on_improvement_) on_improvement_(plan);
}

}  // namespace clfnav::planning
