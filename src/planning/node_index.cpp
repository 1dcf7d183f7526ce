#include <clfnav/planning/node_index.hpp>

namespace clfnav::planning {

namespace {

/// Search cells hold about this many nodes at most before they are halved.
constexpr std::size_t kNodesPerCell = 4;
/// The search cells stop shrinking at the order cell / 2^kMaxHalvings.
constexpr int kMaxHalvings = 5;

}  // namespace

void NodeIndex::Grid::reset(Vec2 lo_, Vec2 hi, double cell_) {
  lo = lo_;
  cell = cell_ > 0.0 ? cell_ : 1.0;
  nx = std::max(1, static_cast<int>(std::ceil((hi.x - lo.x) / cell)));
  ny = std::max(1, static_cast<int>(std::ceil((hi.y - lo.y) / cell)));
}

void NodeIndex::reset(Vec2 lo, Vec2 hi, double cell) {
  hi_ = hi;
  order_.reset(lo, hi, cell);
  search_ = order_;
  cells_.assign(static_cast<std::size_t>(search_.nx) * static_cast<std::size_t>(search_.ny), {});
  where_.clear();
  count_ = 0;
  next_seq_ = 0;
}

void NodeIndex::clear() {
  reset(order_.lo, hi_, order_.cell);
}

void NodeIndex::place(const Entry& e) {
  const std::uint32_t c = search_.of(e.node.position);
  auto& cell = cells_[c];
  const auto id = static_cast<std::size_t>(e.node.id);
  if (where_.size() <= id) where_.resize(id + 1);
  where_[id] = {c, static_cast<std::uint32_t>(cell.size())};
  cell.push_back(e);
}

void NodeIndex::remove(NodeId id) {
  const Where w = where_[static_cast<std::size_t>(id)];
  auto& cell = cells_[w.cell];
  if (w.slot + 1 != cell.size()) {
    cell[w.slot] = cell.back();
    where_[static_cast<std::size_t>(cell[w.slot].node.id)].slot = w.slot;
  }
  cell.pop_back();
}

void NodeIndex::insert(NodeId id, const Pose2& pose) {
  Entry e;
  e.node = {pose.position(), {std::cos(pose.theta), std::sin(pose.theta)}, id};
  e.order_cell = order_.of(e.node.position);
  e.seq = next_seq_++;
  place(e);
  ++count_;
  if (count_ > kNodesPerCell * cells_.size()) refine();
}

void NodeIndex::move(NodeId id, const Pose2& to) {
  const Where w = where_[static_cast<std::size_t>(id)];
  Entry e = cells_[w.cell][w.slot];
  remove(id);
  e.node.position = to.position();
  e.node.heading = {std::cos(to.theta), std::sin(to.theta)};
  const std::uint32_t order_cell = order_.of(e.node.position);
  if (order_cell != e.order_cell) {  // enters another order cell: last there
    e.order_cell = order_cell;
    e.seq = next_seq_++;
  }
  place(e);
}

void NodeIndex::refine() {
  if (search_.cell <= order_.cell / static_cast<double>(1 << kMaxHalvings) * 1.000001) return;
  std::vector<std::vector<Entry>> old = std::move(cells_);
  search_.reset(order_.lo, hi_, 0.5 * search_.cell);
  cells_.assign(static_cast<std::size_t>(search_.nx) * static_cast<std::size_t>(search_.ny), {});
  for (const auto& cell : old)
    for (const Entry& e : cell) place(e);
}

}  // namespace clfnav::planning
