// ClfRrtStar's ReWire (paper Sec. IV, Algorithm 3): a near node takes the new
// node as its parent when that is cheaper; its subtree is re-steered from the
// new poses and committed only if all of it stays collision-free (with the
// clearance levels of its new paths) and no descendant gets more expensive.

#include <cstddef>
#include <limits>
#include <utility>
#include <vector>

#include <clfnav/planning/planner.hpp>

namespace clfnav::planning {

void ClfRrtStar::rewire(NodeId from, NodeId target) {
  Edge edge;
  ++stats_.rewire_steers;
  if (!connect(start_of(from), tree_.node(target).pose.position(), params_.max_steer_length,
               Reach::kTarget, edge,
               params_.lower_bound_pruning ? tree_.node(target).cost - tree_.node(from).cost
                                           : std::numeric_limits<double>::infinity())) {
    return;
  }
  const double new_cost = tree_.node(from).cost + edge.cost();
  if (!(new_cost < tree_.node(target).cost)) return;
  // The target's heading changes with its new incoming edge: re-steer its
  // subtree from the new poses and commit only if all of it stays feasible
  // and no descendant gets more expensive. The new parent also changes the
  // clearance levels below it: each re-steered edge is tested from the level
  // its new parent ends with (Edge::level), so the ratchet holds on the new
  // paths whether the levels rise or fall.
  struct Pending {
    NodeId id;
    NodeId parent;
    Edge edge;
    double cost;
  };
  std::vector<Pending> pending;
  pending.push_back({target, from, std::move(edge), new_cost});
  for (std::size_t i = 0; i < pending.size(); ++i) {
    for (NodeId child : tree_.node(pending[i].id).children) {
      if (pending.size() >= params_.max_rewire_subtree) return;
      Edge e;
      if (!connect(pending[i].edge.end(), tree_.node(child).pose.position(),
                   params_.max_steer_length, Reach::kTarget, e,
                   tree_.node(child).cost + 1e-9 - pending[i].cost))
        return;
      const double c = pending[i].cost + e.cost();
      if (c > tree_.node(child).cost + 1e-9) return;
      pending.push_back({child, pending[i].id, std::move(e), c});
    }
  }
  ++stats_.rewires;
  stats_.resteered += pending.size() - 1;
  // New times may make the best goal node unsafe to end at (moving
  // obstacles); the goal set is then searched again.
  bool best_moved = false;
  for (Pending& p : pending) {
    best_moved = best_moved || p.id == best_goal_node_;
    tree_.set_edge(p.id, p.parent, p.edge.samples, p.edge.distance, p.edge.traversability);
    levels_[static_cast<std::size_t>(p.id)] = p.edge.level;
    commands_[static_cast<std::size_t>(p.id)] = p.edge.command;
    times_[static_cast<std::size_t>(p.id)] = p.edge.time;
    index_.move(p.id, tree_.node(p.id).pose);
    consider_goal(p.id);
  }
  // ... or pass a moving obstacle on another side.
  if (best_moved && ((in_time() && !safe_to_end(best_goal_node_)) || sides_committed_))
    update_best();
}

}  // namespace clfnav::planning
