#include <algorithm>
#include <cstring>

#include <clfnav/planning/tree.hpp>

namespace clfnav::planning {

void Tree::clear() noexcept {
  nodes_.clear();
  samples_.clear();
  live_samples_ = 0;
}

NodeId Tree::add_root(const Pose2& pose, double node_traversability) {
  clear();
  Node root;
  root.pose = pose;
  root.node_traversability = node_traversability;
  nodes_.push_back(std::move(root));
  return 0;
}

NodeId Tree::add_node(NodeId parent, std::span<const Pose2> samples, double edge_distance,
                      double edge_traversability, double node_traversability) {
  Node n;
  n.pose = samples.back();
  n.parent = parent;
  n.edge_distance = edge_distance;
  n.edge_traversability = edge_traversability;
  n.cost = node(parent).cost + edge_distance + edge_traversability;
  n.node_traversability = node_traversability;
  n.trajectory_begin = static_cast<std::uint32_t>(samples_.size());
  n.trajectory_size = static_cast<std::uint32_t>(samples.size());
  samples_.insert(samples_.end(), samples.begin(), samples.end());
  live_samples_ += samples.size();
  const auto id = static_cast<NodeId>(nodes_.size());
  nodes_.push_back(std::move(n));
  node(parent).children.push_back(id);
  return id;
}

void Tree::set_edge(NodeId id, NodeId parent, std::span<const Pose2> samples, double edge_distance,
                    double edge_traversability) {
  Node& n = node(id);
  if (n.parent != parent) {
    auto& siblings = node(n.parent).children;
    siblings.erase(std::remove(siblings.begin(), siblings.end(), id), siblings.end());
    node(parent).children.push_back(id);
    n.parent = parent;
  }
  live_samples_ -= n.trajectory_size;
  n.trajectory_begin = static_cast<std::uint32_t>(samples_.size());
  n.trajectory_size = static_cast<std::uint32_t>(samples.size());
  samples_.insert(samples_.end(), samples.begin(), samples.end());
  live_samples_ += samples.size();
  n.pose = samples.back();
  n.edge_distance = edge_distance;
  n.edge_traversability = edge_traversability;
  n.cost = node(parent).cost + edge_distance + edge_traversability;
}

std::span<const Pose2> Tree::edge(NodeId id) const noexcept {
  const Node& n = node(id);
  return {samples_.data() + n.trajectory_begin, n.trajectory_size};
}

std::vector<NodeId> Tree::path_to(NodeId id) const {
  std::vector<NodeId> path;
  for (NodeId n = id; n != kNoNode; n = node(n).parent) path.push_back(n);
  std::reverse(path.begin(), path.end());
  return path;
}

void Tree::compact() {
  if (live_samples_ * 2 >= samples_.size()) return;
  std::vector<Pose2> packed;
  packed.reserve(live_samples_);
  for (Node& n : nodes_) {
    const auto begin = static_cast<std::uint32_t>(packed.size());
    packed.insert(packed.end(), samples_.begin() + n.trajectory_begin,
                  samples_.begin() + n.trajectory_begin + n.trajectory_size);
    n.trajectory_begin = begin;
  }
  samples_ = std::move(packed);
}

std::uint64_t Tree::hash() const noexcept {
  std::uint64_t h = 1469598103934665603ULL;
  const auto mix = [&h](const void* data, std::size_t size) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) h = (h ^ bytes[i]) * 1099511628211ULL;
  };
  for (const Node& n : nodes_) {
    mix(&n.pose, sizeof(n.pose));
    mix(&n.parent, sizeof(n.parent));
    mix(&n.cost, sizeof(n.cost));
  }
  return h;
}

}  // namespace clfnav::planning
