#pragma once
/// @file
/// A uniform-grid spatial index over node positions that answers the
/// CLF-RRT* queries exactly: the nearest node under an asymmetric distance
/// d >= r^2 / 2 (ell and the FoV-penalised distance both satisfy it, since
/// r^2/2 <= ell <= (r^2 + gamma^2)/2), and all nodes within a radius.

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <clfnav/core/pose.hpp>
#include <clfnav/planning/tree.hpp>

namespace clfnav::planning {

class NodeIndex {
 public:
  /// Covers the rectangle [lo, hi] with buckets of @p cell metres (points
  /// outside are clamped into the border buckets, which keeps queries exact
  /// as long as the lower bound below is taken from true positions).
  void reset(Vec2 lo, Vec2 hi, double cell);
  void clear();
  void insert(NodeId id, Vec2 p);
  /// Moves @p id from @p from to @p to.
  void move(NodeId id, Vec2 from, Vec2 to);

  /// The node minimising @p distance(id) (which must be >= r^2/2 with r the
  /// Euclidean distance from the node's position @p position_of(id) to
  /// @p query); ties go to the lowest id. kNoNode when empty.
  template <class Distance, class Position>
  [[nodiscard]] NodeId nearest(Vec2 query, Distance&& distance, Position&& position_of) const;

  /// Calls @p visit(id) for every node whose position lies within @p radius
  /// of @p query (in increasing bucket order).
  template <class Visit, class Position>
  void within(Vec2 query, double radius, Position&& position_of, Visit&& visit) const;

  [[nodiscard]] std::size_t size() const noexcept { return count_; }

 private:
  [[nodiscard]] int bucket_x(double x) const noexcept {
    return std::clamp(static_cast<int>(std::floor((x - lo_.x) / cell_)), 0, nx_ - 1);
  }
  [[nodiscard]] int bucket_y(double y) const noexcept {
    return std::clamp(static_cast<int>(std::floor((y - lo_.y) / cell_)), 0, ny_ - 1);
  }
  [[nodiscard]] const std::vector<NodeId>& bucket(int bx, int by) const noexcept {
    return buckets_[static_cast<std::size_t>(by) * static_cast<std::size_t>(nx_) +
                    static_cast<std::size_t>(bx)];
  }

  Vec2 lo_{};
  double cell_{1.0};
  int nx_{1};
  int ny_{1};
  std::size_t count_{0};
  std::vector<std::vector<NodeId>> buckets_{1};
};

template <class Distance, class Position>
NodeId NodeIndex::nearest(Vec2 query, Distance&& distance, Position&& position_of) const {
  if (count_ == 0) return kNoNode;
  const int qx = bucket_x(query.x);
  const int qy = bucket_y(query.y);
  // Distance from the query to the border of its own bucket region grows by
  // one cell per ring; a point in ring k is at least (k - 1) cells away, and
  // further when the query lies outside the covered rectangle.
  NodeId best = kNoNode;
  double best_d = std::numeric_limits<double>::infinity();
  const int max_ring = std::max(nx_, ny_);
  for (int k = 0; k <= max_ring; ++k) {
    if (k >= 1) {
      const double lb = (k - 1) * cell_;
      if (0.5 * lb * lb > best_d) break;
    }
    const auto scan = [&](int bx, int by) {
      if (bx < 0 || by < 0 || bx >= nx_ || by >= ny_) return;
      for (NodeId id : bucket(bx, by)) {
        const Vec2 p = position_of(id);
        const double r2 = (p - query).squared_norm();
        if (0.5 * r2 > best_d) continue;
        const double d = distance(id);
        if (d < best_d || (d == best_d && id < best)) {
          best_d = d;
          best = id;
        }
      }
    };
    if (k == 0) {
      scan(qx, qy);
      continue;
    }
    for (int dx = -k; dx <= k; ++dx) {
      scan(qx + dx, qy - k);
      scan(qx + dx, qy + k);
    }
    for (int dy = -k + 1; dy <= k - 1; ++dy) {
      scan(qx - k, qy + dy);
      scan(qx + k, qy + dy);
    }
  }
  return best;
}

template <class Visit, class Position>
void NodeIndex::within(Vec2 query, double radius, Position&& position_of, Visit&& visit) const {
  if (count_ == 0 || !(radius >= 0.0)) return;
  const int x0 = bucket_x(query.x - radius);
  const int x1 = bucket_x(query.x + radius);
  const int y0 = bucket_y(query.y - radius);
  const int y1 = bucket_y(query.y + radius);
  const double r2 = radius * radius;
  for (int by = y0; by <= y1; ++by) {
    for (int bx = x0; bx <= x1; ++bx) {
      for (NodeId id : bucket(bx, by)) {
        if ((position_of(id) - query).squared_norm() <= r2) visit(id);
      }
    }
  }
}

}  // namespace clfnav::planning
