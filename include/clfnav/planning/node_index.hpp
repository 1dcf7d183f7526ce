#pragma once
/// @file
/// A uniform-grid spatial index over node poses that answers the CLF-RRT*
/// queries exactly: the nearest node under an asymmetric distance
/// d >= r^2 / 2 (ell and the FoV-penalised distance both satisfy it, since
/// r^2/2 <= ell <= (r^2 + gamma^2)/2), and all nodes within a radius.
///
/// Two grids: the *order* grid of the configured cell (PlannerParams::
/// index_cell) fixes the order in which within() visits nodes (by order cell,
/// then in the order nodes entered it), and the *search* grid holds the nodes
/// with their positions and headings in contiguous cells. The search cells
/// shrink as the tree grows (a few nodes per cell; rebuilt when the count
/// passes a threshold), so that a query scans about as many entries at 100k
/// nodes as at 1k and never touches a node it does not return; the order,
/// hence the planner's result, does not depend on them.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include <clfnav/core/pose.hpp>
#include <clfnav/planning/tree.hpp>

namespace clfnav::planning {

/// A node as the index holds it.
struct IndexedNode {
  Vec2 position;
  Vec2 heading;  ///< (cos theta, sin theta)
  NodeId id{kNoNode};
};

class NodeIndex {
 public:
  /// Covers the rectangle [lo, hi] with order cells of @p cell metres (points
  /// outside are clamped into the border cells, which keeps queries exact as
  /// long as the lower bounds are taken from true positions).
  void reset(Vec2 lo, Vec2 hi, double cell);
  void clear();
  void insert(NodeId id, const Pose2& pose);
  /// Moves @p id (inserted before) to @p to.
  void move(NodeId id, const Pose2& to);

  /// The node minimising @p distance(id) (which must be >= r^2/2 with r the
  /// Euclidean distance from the node's position to @p query); ties go to the
  /// lowest id. kNoNode when empty.
  template <class Distance>
  [[nodiscard]] NodeId nearest(Vec2 query, Distance&& distance) const;

  /// Calls @p visit(const IndexedNode&) for every node whose position lies
  /// within @p radius of @p query and that @p keep(const IndexedNode&)
  /// accepts, by order cell (increasing row, then column) and in a cell in
  /// the order the nodes entered it. @p keep must not depend on that order
  /// (it sees the nodes in another); it spares the ordering of what it drops.
  template <class Keep, class Visit>
  void within(Vec2 query, double radius, Keep&& keep, Visit&& visit) const;
  template <class Visit>
  void within(Vec2 query, double radius, Visit&& visit) const {
    within(
        query, radius, [](const IndexedNode&) { return true; }, visit);
  }

  /// The same nodes as within(), in no particular order (for callers that
  /// sort what they collect): no ordering cost.
  template <class Visit>
  void within_any_order(Vec2 query, double radius, Visit&& visit) const;

  [[nodiscard]] std::size_t size() const noexcept { return count_; }
  /// [m] the search cells' side now (for tests and benchmarks).
  [[nodiscard]] double search_cell() const noexcept { return search_.cell; }

 private:
  struct Entry {
    IndexedNode node;
    std::uint32_t order_cell{0};
    std::uint64_t seq{0};  ///< when the node entered its order cell.
  };
  struct Grid {
    Vec2 lo{};
    double cell{1.0};
    int nx{1};
    int ny{1};
    void reset(Vec2 lo_, Vec2 hi, double cell_);
    [[nodiscard]] int cx(double x) const noexcept {
      return std::clamp(static_cast<int>(std::floor((x - lo.x) / cell)), 0, nx - 1);
    }
    [[nodiscard]] int cy(double y) const noexcept {
      return std::clamp(static_cast<int>(std::floor((y - lo.y) / cell)), 0, ny - 1);
    }
    [[nodiscard]] std::uint32_t of(Vec2 p) const noexcept {
      return static_cast<std::uint32_t>(cy(p.y) * nx + cx(p.x));
    }
  };
  struct Where {
    std::uint32_t cell{0};
    std::uint32_t slot{0};
  };
  void place(const Entry& e);
  void remove(NodeId id);
  /// A finer search grid when the nodes per search cell grow past the target.
  void refine();
  /// Calls @p f(const Entry&) for the entries within @p radius of @p query.
  template <class F>
  void scan_disc(Vec2 query, double radius, F&& f) const;

  Vec2 hi_{};
  Grid order_;
  Grid search_;
  std::vector<std::vector<Entry>> cells_{1};  ///< search cells.
  std::vector<Where> where_;                  ///< by node id.
  std::size_t count_{0};
  std::uint64_t next_seq_{0};
  /// within()'s scratch (the planner is single-threaded).
  mutable std::vector<std::pair<std::pair<std::uint32_t, std::uint64_t>, const IndexedNode*>>
      found_;
};

template <class Distance>
NodeId NodeIndex::nearest(Vec2 query, Distance&& distance) const {
  if (count_ == 0) return kNoNode;
  const Grid& g = search_;
  const int qx = g.cx(query.x);
  const int qy = g.cy(query.y);
  // Distance from the query to the border of its own cell region grows by
  // one cell per ring; a point in ring k is at least (k - 1) cells away, and
  // further when the query lies outside the covered rectangle.
  NodeId best = kNoNode;
  double best_d = std::numeric_limits<double>::infinity();
  const int max_ring = std::max(g.nx, g.ny);
  const auto scan = [&](int bx, int by) {
    if (bx < 0 || by < 0 || bx >= g.nx || by >= g.ny) return;
    for (const Entry& e : cells_[static_cast<std::size_t>(by) * static_cast<std::size_t>(g.nx) +
                                 static_cast<std::size_t>(bx)]) {
      const double r2 = (e.node.position - query).squared_norm();
      if (0.5 * r2 > best_d) continue;
      const double d = distance(e.node.id);
      if (d < best_d || (d == best_d && e.node.id < best)) {
        best_d = d;
        best = e.node.id;
      }
    }
  };
  for (int k = 0; k <= max_ring; ++k) {
    if (k >= 1) {
      const double lb = (k - 1) * g.cell;
      if (0.5 * lb * lb > best_d) break;
    }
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

template <class F>
void NodeIndex::scan_disc(Vec2 query, double radius, F&& f) const {
  if (count_ == 0 || !(radius >= 0.0)) return;
  const Grid& g = search_;
  const int x0 = g.cx(query.x - radius);
  const int x1 = g.cx(query.x + radius);
  const int y0 = g.cy(query.y - radius);
  const int y1 = g.cy(query.y + radius);
  const double r2 = radius * radius;
  for (int by = y0; by <= y1; ++by) {
    for (int bx = x0; bx <= x1; ++bx) {
      for (const Entry& e : cells_[static_cast<std::size_t>(by) * static_cast<std::size_t>(g.nx) +
                                   static_cast<std::size_t>(bx)]) {
        if ((e.node.position - query).squared_norm() <= r2) f(e);
      }
    }
  }
}

template <class Keep, class Visit>
void NodeIndex::within(Vec2 query, double radius, Keep&& keep, Visit&& visit) const {
  found_.clear();
  scan_disc(query, radius, [&](const Entry& e) {
    if (keep(e.node)) found_.push_back({{e.order_cell, e.seq}, &e.node});
  });
  std::sort(found_.begin(), found_.end(),
            [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& f : found_) visit(*f.second);
}

template <class Visit>
void NodeIndex::within_any_order(Vec2 query, double radius, Visit&& visit) const {
  scan_disc(query, radius, [&](const Entry& e) { visit(e.node); });
}

}  // namespace clfnav::planning
