#pragma once
/// @file
/// What the parts of CostToGoField share (private to the global module): the
/// 8-connected steps and their costs, the repairs' heap over pending_, the
/// clearance distances, and CostToGoField::propagate(), the heap Dijkstra that
/// both the build (cost_to_go.cpp, when the bucket Dijkstra does not apply) and
/// the lazy repair (cost_to_go_lazy.cpp) run. The global layer is beyond the
/// paper (no algorithm of it).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <span>
#include <vector>

#include <clfnav/global/cost_to_go.hpp>

#include "global/radix_heap.hpp"

namespace clfnav::global {
namespace detail {

inline constexpr float kInfF = std::numeric_limits<float>::infinity();
inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// The repairs' persistent binary min-heap over CostToGoField::pending_, with
/// the interface of detail::RadixHeap that propagate() uses (any push order).
template <class Entry>
class PendingHeap {
 public:
  explicit PendingHeap(std::vector<Entry>& v) : v_(v) {}
  [[nodiscard]] bool empty() const noexcept { return v_.empty(); }
  void push(double key, std::int32_t cell) {
    v_.push_back({key, cell});
    std::push_heap(v_.begin(), v_.end(), greater);
  }
  detail::RadixHeap::Item pop() {
    std::pop_heap(v_.begin(), v_.end(), greater);
    const Entry e = v_.back();
    v_.pop_back();
    return {detail::RadixHeap::key_of(e.key), e.cell};
  }

 private:
  static bool greater(const Entry& a, const Entry& b) noexcept { return a.key > b.key; }
  std::vector<Entry>& v_;
};

/// The 8-connected steps out of padded cell @p u of value @p vu: @p relax(u, v,
/// value through u) for every passable neighbour v (diagonals only past two
/// passable orthogonal cells). A step costs its length times the mean of the two
/// weights; out of an impassable cell (only the goal's is ever expanded) it
/// takes the neighbour's weight.
struct Steps {
  std::int32_t orth[4];  ///< E, N, W, S
  std::int32_t diag[4];  ///< NE, NW, SW, SE
  double half_orth;
  double half_diag;
  Steps(std::int32_t stride, double res)
      : orth{1, stride, -1, -stride},
        diag{stride + 1, stride - 1, -stride - 1, -stride + 1},
        half_orth(0.5 * res),
        half_diag(0.5 * (res * std::sqrt(2.0))) {}

  template <class Relax>
  void expand(std::int32_t u, double vu, const float* pw, Relax&& relax) const {
    const float wu = pw[u];
    const bool special = !(wu < std::numeric_limits<float>::infinity());
    bool open[4];
    for (int k = 0; k < 4; ++k) {
      const std::int32_t v = u + orth[k];
      const float wv = pw[v];
      open[k] = wv < std::numeric_limits<float>::infinity();
      if (!open[k]) continue;
      relax(u, v, vu + half_orth * (static_cast<double>(special ? wv : wu) + wv));
    }
    for (int k = 0; k < 4; ++k) {
      if (!open[k] || !open[(k + 1) & 3]) continue;
      const std::int32_t v = u + diag[k];
      const float wv = pw[v];
      if (!(wv < std::numeric_limits<float>::infinity())) continue;
      relax(u, v, vu + half_diag * (static_cast<double>(special ? wv : wu) + wv));
    }
  }
};

[[nodiscard]] inline bool blocked_at(std::span<const Knowledge> k, std::size_t i) noexcept {
  return k[i] == Knowledge::kBlocked;
}

/// res * hypot(max(|i| - 1/2, 0), max(|j| - 1/2, 0)): distance from a cell centre to the
/// square of the cell (i, j) cells away.
[[nodiscard]] inline double square_distance(double res, int i, int j) noexcept {
  const double a = std::max(std::abs(i) - 0.5, 0.0);
  const double b = std::max(std::abs(j) - 0.5, 0.0);
  return res * std::hypot(a, b);
}

/// Distance from the centre of cell (x, y) to the nearest cell outside a w x h grid (which
/// counts as blocked): the same value as square_distance() to that cell.
[[nodiscard]] inline double edge_distance(double res, int x, int y, int w, int h) noexcept {
  const int m = std::min(std::min(x, w - 1 - x), std::min(y, h - 1 - y));
  return res * (m + 0.5);  // square_distance(res, m + 1, 0): hypot(a, 0) is exactly a
}

}  // namespace detail

template <bool kTrack, class Heap>
double CostToGoField::propagate(Heap& heap, bool bounded) {
  const detail::Steps steps(stride_, geometry_.resolution);
  float* const pw = padded_weight_.data();
  double* const pv = padded_value_.data();
  std::int32_t* const parent = parent_.data();
  const auto relax = [&](std::int32_t u, std::int32_t v, double nv) {
    if (nv < pv[v]) {
      pv[v] = nv;
      parent[v] = u;
      if constexpr (kTrack) {
        if (touched_[v] != stamp_) {
          touched_[v] = stamp_;
          touched_list_.push_back(v);
        }
      }
      heap.push(nv, v);
    }
  };
  double bound = bounded ? focus_bound() : detail::kInf;
  std::size_t pops = 0;
  while (!heap.empty()) {
    const detail::RadixHeap::Item item = heap.pop();
    const std::int32_t u = item.value;
    const double vu = pv[u];
    if (detail::RadixHeap::key_of(vu) != item.key) continue;  // stale
    if (bounded) {
      // The focus values only fall as the search goes on: refresh the bound now and then.
      if ((++pops & 63U) == 0) bound = focus_bound();
      if (vu > bound) {
        bound = focus_bound();
        if (vu > bound) {
          heap.push(vu, u);  // not relaxed: it stays pending
          return vu;
        }
      }
    }
    steps.expand(u, vu, pw, relax);
  }
  return detail::kInf;
}

}  // namespace clfnav::global
