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
    // A side penalty is never negative: a node that costs more cannot win.
    if (n.cost > best_cost || (n.cost == best_cost && id > best)) continue;
    const double c = selection_cost(id);
    if (c < best_cost || (c == best_cost && id < best)) {
      best_cost = c;
      best = id;
    }
  }
  best_goal_node_ = best;
  best_cost_ = best_cost;
}

void ClfRrtStar::consider_goal(NodeId id) {
  // Costs in the tree never increase and node positions never move (steered
  // edges end exactly at their targets), so the best goal node can be kept
  // incrementally (a rewire that changes the best node's side searches the
  // goal set again).
  const Node& n = tree_.node(id);
  if ((n.pose.position() - goal_).norm() > params_.goal_tolerance || !safe_to_end(id)) return;
  const double best = best_cost();
  if (best_goal_node_ != kNoNode && n.cost > best) return;
  const double c = selection_cost(id);
  if (best_goal_node_ == kNoNode || c < best || (c == best && id < best_goal_node_)) {
    best_goal_node_ = id;
    best_cost_ = c;
  }
}

double ClfRrtStar::best_cost() const noexcept {
  if (best_goal_node_ == kNoNode) return std::numeric_limits<double>::infinity();
  return sides_committed_ ? best_cost_ : tree_.node(best_goal_node_).cost;
}

std::vector<int> ClfRrtStar::pass_sides(NodeId id) const {
  // Below mover_side_min_speed an obstacle's way has no direction to pass it by.
  std::vector<int> sides(movers_.size(), 0);
  std::vector<double> closest(movers_.size(), std::numeric_limits<double>::infinity());
  const auto visit = [&](Vec2 p, double tau) {
    tau = std::min(tau, params_.mover_horizon);
    for (std::size_t i = 0; i < movers_.size(); ++i) {
      const MovingObstacle& m = movers_[i];
      const double speed = m.velocity.norm();
      if (!(speed >= params_.mover_side_min_speed)) continue;
      const Vec2 rel = p - (m.position + tau * m.velocity);
      const double d2 = dot(rel, rel);
      if (!(d2 < closest[i])) continue;
      closest[i] = d2;
      // A side only where the obstacle is beside the robot then (within 45
      // degrees of abeam): one still ahead or behind is not passed.
      const double lateral = m.velocity.x * rel.y - m.velocity.y * rel.x;
      const double along = std::abs(dot(m.velocity, rel));
      sides[i] = std::abs(lateral) < along ? 0 : (lateral > 0.0 ? 1 : -1);
    }
  };
  const std::vector<NodeId> path = tree_.path_to(id);
  visit(tree_.node(path.front()).pose.position(), times_[static_cast<std::size_t>(path.front())]);
  for (std::size_t k = 1; k < path.size(); ++k) {
    const auto edge = tree_.edge(path[k]);
    const double t0 = times_[static_cast<std::size_t>(path[k - 1])];
    const double t1 = times_[static_cast<std::size_t>(path[k])];
    const double steps = static_cast<double>(edge.size() - 1);
    for (std::size_t j = 1; j < edge.size(); ++j)
      visit(edge[j].position(), t0 + (t1 - t0) * static_cast<double>(j) / steps);
  }
  // The robot then stands at the end until the horizon.
  const Vec2 end = tree_.node(id).pose.position();
  constexpr double kStandStep = 0.1;  // [s]
  for (double tau = times_[static_cast<std::size_t>(id)] + kStandStep;
       tau < params_.mover_horizon + kStandStep; tau += kStandStep)
    visit(end, tau);
  return sides;
}

double ClfRrtStar::side_penalty(NodeId id) const {
  if (!sides_committed_) return 0.0;
  const std::vector<int> sides = pass_sides(id);
  double penalty = 0.0;
  for (std::size_t i = 0; i < sides.size(); ++i)
    if (committed_sides_[i] != 0 && sides[i] != committed_sides_[i])
      penalty += params_.mover_side_cost;
  return penalty;
}

double ClfRrtStar::selection_cost(NodeId id) const {
  return tree_.node(id).cost + side_penalty(id);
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
  if (in_time()) {
    const std::vector<int> sides = pass_sides(last);
    for (std::size_t i = 0; i < movers_.size(); ++i)
      if (movers_[i].id != 0 && sides[i] != 0) plan.pass_sides.push_back({movers_[i].id, sides[i]});
  }
  return plan;
}

void ClfRrtStar::publish(double elapsed) {
  if (best_goal_node_ == kNoNode) return;
  const double cost = best_cost();
  if (!(cost < published_cost_)) return;
  published_cost_ = cost;
  if (std::isnan(first_solution_time_)) first_solution_time_ = elapsed;
  history_.emplace_back(elapsed, cost);
  auto plan = std::make_shared<const Plan>(make_plan(best_goal_node_, PlanStatus::kExact, ""));
  published_.store(plan);
  if (on_improvement_) on_improvement_(plan);
}

}  // namespace clfnav::planning
