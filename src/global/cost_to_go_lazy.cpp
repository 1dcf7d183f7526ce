// CostToGoField's lazy repair focused on the robot (beyond the paper: the
// global layer): the focus disc and its bound, the pending relaxations kept
// between repairs, finish() (the heap Dijkstra up to the bound, then the
// touched values copied out) and settle() (all that is pending).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include <clfnav/global/cost_to_go.hpp>

#include "global/cost_to_go_internal.hpp"
#include "global/radix_heap.hpp"

namespace clfnav::global {

using detail::kInf;
using detail::PendingHeap;

double CostToGoField::focus_bound() const noexcept {
  if (focus_.empty()) return kInf;
  double least = kInf;
  for (const std::int32_t p : focus_) least = std::min(least, padded_value_[p]);
  return least + focus_slack_;
}

void CostToGoField::set_focus(Vec2 p, double radius, double slack) {
  focus_.clear();
  focus_slack_ = std::max(0.0, slack);
  if (!valid_ || !p.is_finite()) return;
  const double res = geometry_.resolution;
  const int k = static_cast<int>(std::ceil(std::max(radius, 0.0) / res));
  const map::CellIndex c = geometry_.cell_of(p);
  for (int dy = -k; dy <= k; ++dy) {
    for (int dx = -k; dx <= k; ++dx) {
      const map::CellIndex q{c.x + dx, c.y + dy};
      // Every cell the disc touches (the cell holding p always).
      if (!geometry_.contains(q) ||
          (geometry_.center(q) - p).norm() > radius + 0.5 * std::sqrt(2.0) * res)
        continue;
      focus_.push_back((q.y + 1) * stride_ + q.x + 1);
    }
  }
  if (focus_.empty()) focus_.push_back(goal_cell_);  // outside the memory: the goal
}

bool CostToGoField::has_pending() const noexcept {
  for (const Pending& e : pending_) {
    if (detail::RadixHeap::key_of(padded_value_[e.cell]) == detail::RadixHeap::key_of(e.key))
      return true;
  }
  return false;
}

void CostToGoField::settle() {
  if (!valid_ || pending_.empty()) return;
  if (stamp_ > std::numeric_limits<std::uint32_t>::max() - 4) {
    std::fill(region_.begin(), region_.end(), 0);
    std::fill(invalid_.begin(), invalid_.end(), 0);
    std::fill(touched_.begin(), touched_.end(), 0);
    stamp_ = 0;
  }
  ++stamp_;
  touched_list_.clear();
  finish(false);
}

std::size_t CostToGoField::finish(bool bounded) {
  PendingHeap<Pending> heap(pending_);
  settled_bound_ = propagate<true>(heap, bounded);
  if (pending_.size() > 2 * padded_value_.size() + 1024) {
    // Many stale entries: keep the live ones, once each (marked with a stamp
    // no repair has used yet, then given back the current one).
    std::vector<Pending> live;
    for (const Pending& e : pending_) {
      if (detail::RadixHeap::key_of(padded_value_[e.cell]) == detail::RadixHeap::key_of(e.key) &&
          touched_[e.cell] != stamp_ + 1) {
        touched_[e.cell] = stamp_ + 1;
        live.push_back(e);
      }
    }
    for (const Pending& e : live) touched_[e.cell] = stamp_;
    pending_ = std::move(live);
    std::make_heap(pending_.begin(), pending_.end(),
                   [](const Pending& x, const Pending& y) { return x.key > y.key; });
  }
  const int w = geometry_.width;
  const std::int32_t s = stride_;
  bool any = false;
  for (const std::int32_t p : touched_list_) {
    const int y = p / s - 1;
    const int x = p % s - 1;
    double& out = value_[static_cast<std::size_t>(y) * w + x];
    if (detail::RadixHeap::key_of(out) != detail::RadixHeap::key_of(padded_value_[p])) {
      out = padded_value_[p];
      any = true;
    }
  }
  if (any) ++revision_;
  return touched_list_.size();
}

}  // namespace clfnav::global
