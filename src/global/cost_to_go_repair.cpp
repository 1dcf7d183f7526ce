// CostToGoField::repair(), the exact incremental repair (beyond the paper: the
// global layer): the clearances and weights round the changed cells are
// recomputed, the cells whose value can only have risen are invalidated with
// their descendants and re-seeded from their neighbours, the cells that got
// cheaper propagate, and finish() (cost_to_go_lazy.cpp) runs the propagation,
// bounded by the focus when there is one.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include <clfnav/global/cost_to_go.hpp>

#include "global/cost_to_go_internal.hpp"

namespace clfnav::global {

using detail::blocked_at;
using detail::edge_distance;
using detail::kInf;
using detail::kInfF;
using detail::PendingHeap;

std::size_t CostToGoField::repair(const MapMemory& memory, std::span<const std::uint32_t> changed) {
  if (!valid_) return 0;
  const map::GridGeometry& g = memory.geometry();
  if (g.width != geometry_.width || g.height != geometry_.height ||
      g.resolution != geometry_.resolution || g.origin != geometry_.origin) {
    throw std::invalid_argument(
        "CostToGoField::repair: the memory's geometry differs from the field's");
  }
  const int w = geometry_.width;
  const int h = geometry_.height;
  const std::size_t n = geometry_.cell_count();
  for (const std::uint32_t c : changed) {
    if (c >= n) {
      throw std::invalid_argument("CostToGoField::repair: changed cell " + std::to_string(c) +
                                  " is outside the memory");
    }
  }
  // Nothing changed: continue a lazy propagation only when the focus needs more of it.
  if (changed.empty() && (!has_pending() || settled_bound_ > focus_bound())) return 0;
  const std::size_t padded = padded_value_.size();
  if (touched_.size() != padded) {
    region_.assign(padded, 0);
    invalid_.assign(padded, 0);
    touched_.assign(padded, 0);
  }
  if (stamp_ > std::numeric_limits<std::uint32_t>::max() - 4) {
    std::fill(region_.begin(), region_.end(), 0);
    std::fill(invalid_.begin(), invalid_.end(), 0);
    std::fill(touched_.begin(), touched_.end(), 0);
    stamp_ = 0;
  }
  const std::uint32_t stamp = ++stamp_;
  const std::int32_t s = stride_;
  const auto pad = [&](int x, int y) {
    return (y + 1) * s + x + 1;
  };
  const std::span<const Knowledge> know = memory.knowledge();
  const double res = geometry_.resolution;
  const double cap = params_.footprint + params_.margin + res;

  // 1. Clearances and weights of the changed cells and, around a cell that
  // became blocked or unblocked, of every cell within the stencil's reach
  // (clearance depends on nothing else; base_ is +inf exactly on the cells
  // that were blocked when last weighed; read them all before any is rewritten).
  std::vector<std::int32_t> increased, decreased, opened, closed;
  bool goal_changed = false;
  std::vector<std::uint8_t> flipped(changed.size());
  for (std::size_t k = 0; k < changed.size(); ++k) {
    flipped[k] = blocked_at(know, changed[k]) != !(base_[changed[k]] < kInfF) ? 1 : 0;
  }
  for (std::size_t k = 0; k < changed.size(); ++k) {
    const std::uint32_t c = changed[k];
    const int cx = static_cast<int>(c % static_cast<std::uint32_t>(w));
    const int cy = static_cast<int>(c / static_cast<std::uint32_t>(w));
    const int r = flipped[k] != 0 ? reach_ : 0;
    for (int y = std::max(cy - r, 0); y <= std::min(cy + r, h - 1); ++y) {
      for (int x = std::max(cx - r, 0); x <= std::min(cx + r, w - 1); ++x) {
        const std::int32_t p = pad(x, y);
        if (region_[p] == stamp) continue;
        region_[p] = stamp;
        const std::size_t i = static_cast<std::size_t>(y) * w + x;
        float clear = 0.0f;
        if (!blocked_at(know, i)) {
          clear = static_cast<float>(std::min(edge_distance(res, x, y, w, h), cap));
          for (const Offset& o : stencil_) {
            const int nx = x + o.dx;
            const int ny = y + o.dy;
            if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
            if (blocked_at(know, static_cast<std::size_t>(ny) * w + nx)) {
              clear = std::min(clear, o.distance);
            }
          }
        }
        clearance_[i] = clear;
        const float old_w = weight_[i];
        const float new_w = cell_weight(memory, i, clear, base_[i]);
        if (new_w == old_w) continue;
        weight_[i] = new_w;
        padded_weight_[p] = new_w;
        if (p == goal_cell_) goal_changed = true;
        if (new_w > old_w) {
          increased.push_back(p);
          if (!(new_w < kInfF)) closed.push_back(p);
        } else {
          decreased.push_back(p);
          if (!(old_w < kInfF)) opened.push_back(p);
        }
      }
    }
  }
  if (increased.empty() && decreased.empty() && (!has_pending() || settled_bound_ > focus_bound()))
    return 0;

  float* const pw = padded_weight_.data();
  double* const pv = padded_value_.data();
  std::int32_t* const parent = parent_.data();
  const std::int32_t orth[4] = {1, s, -1, -s};
  const std::int32_t diag[4] = {s + 1, s - 1, -s - 1, -s + 1};
  const std::int32_t all8[8] = {1, s, -1, -s, s + 1, s - 1, -s - 1, -s + 1};
  touched_list_.clear();
  const auto touch = [&](std::int32_t p) {
    if (touched_[p] != stamp) {
      touched_[p] = stamp;
      touched_list_.push_back(p);
    }
  };

  // 2. Invalidate the cells whose weight rose, the cells whose step to their parent cut a
  // corner that closed, and all their descendants (the goal keeps 0).
  std::vector<std::int32_t> queue;
  const auto seed = [&](std::int32_t p) {
    if (p != goal_cell_ && invalid_[p] != stamp) {
      invalid_[p] = stamp;
      queue.push_back(p);
    }
  };
  for (const std::int32_t p : increased) seed(p);
  for (const std::int32_t o : closed) {
    for (int k = 0; k < 4; ++k) {
      const std::int32_t a = o + orth[k];
      const std::int32_t b = o + orth[(k + 1) & 3];
      if (parent[a] == b) seed(a);
      if (parent[b] == a) seed(b);
    }
  }
  if (goal_changed) {
    for (const std::int32_t d : all8) {
      if (parent[goal_cell_ + d] == goal_cell_) seed(goal_cell_ + d);
    }
  }
  for (std::size_t q = 0; q < queue.size(); ++q) {
    const std::int32_t u = queue[q];
    for (const std::int32_t d : all8) {
      if (parent[u + d] == u) seed(u + d);
    }
  }
  for (const std::int32_t u : queue) {
    pv[u] = kInf;
    parent[u] = -1;
    touch(u);
  }

  // The cheapest value of @p u from its neighbours' current values (u passable).
  const double half_orth = 0.5 * res;
  const double half_diag = 0.5 * (res * std::sqrt(2.0));
  const auto best_from_neighbours = [&](std::int32_t u) {
    const float wu = pw[u];
    double best = kInf;
    std::int32_t best_parent = -1;
    bool open[4];
    const auto consider = [&](std::int32_t v, double half) {
      float wv = pw[v];
      if (v == goal_cell_ && !(wv < kInfF)) wv = wu;
      const double vv = pv[v];
      if (!(wv < kInfF) || !(vv < kInf)) return;
      const double nv = vv + half * (static_cast<double>(wv) + static_cast<double>(wu));
      if (nv < best) {
        best = nv;
        best_parent = v;
      }
    };
    for (int k = 0; k < 4; ++k) {
      const std::int32_t v = u + orth[k];
      open[k] = pw[v] < kInfF;
      consider(v, half_orth);
    }
    for (int k = 0; k < 4; ++k) {
      if (open[k] && open[(k + 1) & 3]) consider(u + diag[k], half_diag);
    }
    pv[u] = best;
    parent[u] = best_parent;
  };

  // The repair's heap holds what earlier lazy repairs left pending; entries of
  // invalidated cells are stale now (their value is +inf), and they are re-seeded.
  PendingHeap<Pending> heap(pending_);
  // 3. Tentative values of the invalidated cells from their valid neighbours.
  for (const std::int32_t u : queue) {
    if (!(pw[u] < kInfF)) continue;
    best_from_neighbours(u);
    if (pv[u] < kInf) heap.push(pv[u], u);
  }
  // 4. Cells that became cheaper: their value from their neighbours, then they propagate.
  for (const std::int32_t u : decreased) {
    if (u == goal_cell_ || invalid_[u] == stamp) continue;
    best_from_neighbours(u);
    touch(u);
    if (pv[u] < kInf) heap.push(pv[u], u);
  }
  // A cell that opened lets its orthogonal neighbours step diagonally past it.
  for (const std::int32_t o : opened) {
    for (const std::int32_t d : orth) {
      const std::int32_t v = o + d;
      if (pw[v] < kInfF && pv[v] < kInf) heap.push(pv[v], v);
    }
  }
  if (goal_changed) heap.push(0.0, goal_cell_);
  // 5. Ordinary propagation (up to the focus' bound when there is one).
  return finish(!focus_.empty());
}

}  // namespace clfnav::global
