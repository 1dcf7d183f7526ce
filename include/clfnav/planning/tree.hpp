#pragma once
/// @file
/// The CLF-RRT* tree: nodes are poses, edges are cached CLF trajectories
/// with their cost split into distance and traversability parts.

#include <cstdint>
#include <span>
#include <vector>

#include <clfnav/core/pose.hpp>

namespace clfnav::planning {

/// Index of a node in a Tree.
using NodeId = std::int32_t;
inline constexpr NodeId kNoNode = -1;

/// A tree node and the edge from its parent.
struct Node {
  Pose2 pose;                 ///< where the robot is at this node (heading from the incoming edge).
  NodeId parent{kNoNode};     ///< kNoNode for the root.
  double cost{0.0};           ///< cost from the root.
  double edge_distance{0.0};  ///< distance part d of the incoming edge's cost.
  /// map part of the incoming edge's cost: k_t T + the clearance cost.
  double edge_traversability{0.0};
  /// the traversability integrand at the node's cell (near-set test).
  double node_traversability{0.0};
  std::uint32_t trajectory_begin{0};  ///< first sample of the incoming edge in Tree::samples().
  std::uint32_t trajectory_size{0};   ///< number of samples of the incoming edge (0 for the root).
  std::vector<NodeId> children;

  [[nodiscard]] double edge_cost() const noexcept { return edge_distance + edge_traversability; }
};

/// Nodes and the pool of their edges' trajectory samples.
class Tree {
 public:
  void clear() noexcept;
  /// Adds the root (no edge).
  NodeId add_root(const Pose2& pose, double node_traversability);
  /// Adds a node under @p parent with the edge trajectory @p samples (first
  /// sample at the parent, last at the new node).
  NodeId add_node(NodeId parent, std::span<const Pose2> samples, double edge_distance,
                  double edge_traversability, double node_traversability);
  /// Replaces the incoming edge of @p id (re-parenting it when @p parent differs).
  void set_edge(NodeId id, NodeId parent, std::span<const Pose2> samples, double edge_distance,
                double edge_traversability);

  [[nodiscard]] std::size_t size() const noexcept { return nodes_.size(); }
  [[nodiscard]] bool empty() const noexcept { return nodes_.empty(); }
  [[nodiscard]] const Node& node(NodeId id) const noexcept {
    return nodes_[static_cast<std::size_t>(id)];
  }
  [[nodiscard]] Node& node(NodeId id) noexcept { return nodes_[static_cast<std::size_t>(id)]; }
  [[nodiscard]] const std::vector<Node>& nodes() const noexcept { return nodes_; }
  /// The samples of the incoming edge of @p id.
  [[nodiscard]] std::span<const Pose2> edge(NodeId id) const noexcept;
  /// Nodes from the root to @p id.
  [[nodiscard]] std::vector<NodeId> path_to(NodeId id) const;
  /// Samples in the pool, including ones of replaced edges (compacted by compact()).
  [[nodiscard]] std::size_t pool_size() const noexcept { return samples_.size(); }
  /// Drops samples of replaced edges when they exceed half the pool.
  void compact();
  /// An order-sensitive hash of every node's pose, parent and cost (determinism tests).
  [[nodiscard]] std::uint64_t hash() const noexcept;

 private:
  std::vector<Node> nodes_;
  std::vector<Pose2> samples_;
  std::size_t live_samples_{0};
};

}  // namespace clfnav::planning
