// ClfRrtStar::check_invariants(): the tree's structure, costs, edges and
// clearance ratchet (planner.hpp) recomputed from the map and compared with
// what the planner keeps (paper Sec. IV, Algorithms 1-3, as implemented in
// the other planner_*.cpp files).

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <clfnav/core/angle.hpp>
#include <clfnav/map/segment.hpp>
#include <clfnav/planning/planner.hpp>

namespace clfnav::planning {

std::optional<std::string> ClfRrtStar::check_invariants() const {
  const std::size_t n = tree_.size();
  if (n == 0) return std::nullopt;
  if (levels_.size() != n) return std::string("clearance levels do not match the tree size");
  if (commands_.size() != n) return std::string("node commands do not match the tree size");
  if (times_.size() != n) return std::string("node times do not match the tree size");
  if (times_[0] != 0.0) return "root: time " + format_value(times_[0]) + " != 0";
  // The clearance ratchet, recomputed from the root down: the root's level
  // from the map, every edge tested from its parent's recomputed level.
  const double half_diagonal = 0.5 * std::sqrt(2.0) * local_->geometry().resolution;
  std::vector<double> level(n, std::numeric_limits<double>::quiet_NaN());
  std::vector<char> edge_free(n, 1);
  level[0] =
      std::max(robot_.footprint_radius + half_diagonal,
               static_cast<double>(local_->clearance_at(tree_.node(0).pose.position())) - 1e-3);
  if (level[0] != levels_[0]) {
    return "root: clearance level " + format_value(levels_[0]) + " != " + format_value(level[0]);
  }
  {
    std::vector<NodeId> queue{0};
    for (std::size_t k = 0; k < queue.size() && queue.size() <= n; ++k) {
      const auto parent = static_cast<std::size_t>(queue[k]);
      for (NodeId child : tree_.node(queue[k]).children) {
        if (child <= 0 || static_cast<std::size_t>(child) >= n) {
          return "node " + std::to_string(parent) + " has an invalid child";
        }
        const auto c = static_cast<std::size_t>(child);
        double q = level[parent];
        edge_free[c] = collision_free(tree_.edge(child), q) ? 1 : 0;
        level[c] = q;
        queue.push_back(child);
      }
    }
  }
  for (std::size_t i = 1; i < n; ++i) {
    const auto id = static_cast<NodeId>(i);
    const Node& node = tree_.node(id);
    if (node.parent < 0 || static_cast<std::size_t>(node.parent) >= n)
      return "node " + std::to_string(i) + " has no valid parent";
    const Node& parent = tree_.node(node.parent);
    const double expected = parent.cost + node.edge_cost();
    if (std::abs(node.cost - expected) > 1e-9 * (1.0 + std::abs(expected))) {
      return "node " + std::to_string(i) + ": cost " + format_value(node.cost) +
             " != parent cost + edge cost " + format_value(expected);
    }
    if (std::find(parent.children.begin(), parent.children.end(), id) == parent.children.end()) {
      return "node " + std::to_string(i) + " is missing from its parent's children";
    }
    // Walk up: a cycle would never reach the root.
    std::size_t steps = 0;
    for (NodeId a = id; a != 0; a = tree_.node(a).parent) {
      if (++steps > n) return "node " + std::to_string(i) + " is on a cycle";
    }
    const auto edge = tree_.edge(id);
    if (edge.size() < 2) return "node " + std::to_string(i) + " has an empty edge";
    if ((edge.front().position() - parent.pose.position()).norm() > 1e-9 ||
        std::abs(angle_difference(edge.front().theta, parent.pose.theta)) > 1e-9) {
      return "edge of node " + std::to_string(i) + " does not start at its parent's pose";
    }
    if ((edge.back().position() - node.pose.position()).norm() > params_.steer_tolerance) {
      return "edge of node " + std::to_string(i) + " does not end at its position";
    }
    if (std::isnan(level[i])) {
      return "node " + std::to_string(i) + " is not reached from the root";
    }
    if (edge_free[i] == 0) {
      return "edge of node " + std::to_string(i) + " is in collision (clearance level of its " +
             "parent " + format_value(level[static_cast<std::size_t>(node.parent)]) + " m)";
    }
    if (level[i] != levels_[i]) {
      return "node " + std::to_string(i) + ": clearance level " + format_value(levels_[i]) +
             " != " + format_value(level[i]) + " recomputed along its path";
    }
    if (!(times_[i] > times_[static_cast<std::size_t>(node.parent)])) {
      return "node " + std::to_string(i) + ": time " + format_value(times_[i]) +
             " is not after its parent's " +
             format_value(times_[static_cast<std::size_t>(node.parent)]);
    }
    // Moving obstacles: a node within the horizon is where its edge ends,
    // which keeps the distance at the node's time (planner.hpp).
    if (params_.mover_horizon > 0.0 && times_[i] <= params_.mover_horizon) {
      for (std::size_t m = 0; m < movers_.size(); ++m) {
        const Vec2 q = movers_[m].position + times_[i] * movers_[m].velocity;
        const double gap = (node.pose.position() - q).norm();
        const double need = std::min(mover_requirement(m, times_[i]), mover_floors_[m]);
        if (!(gap > need)) {
          return "node " + std::to_string(i) + " at time " + format_value(times_[i]) + " s is " +
                 format_value(gap) + " m from moving obstacle " + std::to_string(m) +
                 ", which needs " + format_value(need) + " m";
        }
      }
    }
    if (params_.metric == EdgeCostMetric::kArcLength) {
      // The effort-weighted length can never be shorter than the path.
      double chord = 0.0;
      for (std::size_t k = 1; k < edge.size(); ++k)
        chord += (edge[k].position() - edge[k - 1].position()).norm();
      if (node.edge_distance < chord - 1e-9) {
        return "edge of node " + std::to_string(i) + ": distance " +
               format_value(node.edge_distance) + " is shorter than its path " +
               format_value(chord);
      }
    }
    if (node.edge_traversability < 0.0)
      return "edge of node " + std::to_string(i) + " has a negative traversability";
    // The incremental sums of connect() against the reference integral.
    double integral = params_.k_t * map::traversability_integral(*local_, edge);
    for (std::size_t k = 1; k < edge.size(); ++k)
      integral += clearance_cost(edge[k - 1].position(), edge[k].position());
    if (std::abs(node.edge_traversability - integral) > 1e-9 * (1.0 + integral)) {
      return "edge of node " + std::to_string(i) + ": traversability " +
             format_value(node.edge_traversability) + " != k_t T + clearance cost of its path " +
             format_value(integral);
    }
  }
  return std::nullopt;
}

}  // namespace clfnav::planning
