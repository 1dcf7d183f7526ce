// CostToCome (beyond the paper: the global layer): Dijkstra from the robot's
// cell over the field's weights within the local map's window, with the way
// out of a tight start (impassable, not blocked cells of no lower clearance).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <span>

#include <clfnav/global/cost_to_go.hpp>

#include "global/cost_to_go_internal.hpp"
#include "global/radix_heap.hpp"

namespace clfnav::global {

using detail::kInf;
using detail::kInfF;

bool CostToCome::compute(const CostToGoField& field, Vec2 from, const map::GridGeometry& window) {
  field_ = &field;
  const map::GridGeometry& g = field.geometry();
  x0_ = y0_ = w_ = h_ = 0;
  value_.clear();
  if (field.weight_.size() != g.cell_count() || g.cell_count() == 0) return false;
  if (!std::isfinite(from.x) || !std::isfinite(from.y)) return false;
  const auto start = g.cell_at(from);
  if (!start) return false;
  // The window in memory cells: those whose centres lie inside it.
  const auto inside_x = [&](int x) {
    const double cx = g.origin.x + (x + 0.5) * g.resolution;
    const int wx = window.cell_of({cx, window.origin.y}).x;
    return wx >= 0 && wx < window.width;
  };
  const auto inside_y = [&](int y) {
    const double cy = g.origin.y + (y + 0.5) * g.resolution;
    const int wy = window.cell_of({window.origin.x, cy}).y;
    return wy >= 0 && wy < window.height;
  };
  int x1 = -1;
  int y1 = -1;
  x0_ = g.width;
  y0_ = g.height;
  for (int x = 0; x < g.width; ++x) {
    if (inside_x(x)) {
      x0_ = std::min(x0_, x);
      x1 = x;
    }
  }
  for (int y = 0; y < g.height; ++y) {
    if (inside_y(y)) {
      y0_ = std::min(y0_, y);
      y1 = y;
    }
  }
  if (x1 < x0_ || y1 < y0_) {
    x0_ = y0_ = 0;
    return true;  // the window holds no memory cell: nothing is reached
  }
  w_ = x1 - x0_ + 1;
  h_ = y1 - y0_ + 1;
  value_.assign(static_cast<std::size_t>(w_) * h_, kInf);
  if (start->x < x0_ || start->x > x1 || start->y < y0_ || start->y > y1) return true;

  const std::span<const float> weight = field.weight_;
  const std::span<const float> base = field.base_;
  const std::span<const float> clear = field.clearance_;
  const double band = field.params_.margin_penalty;
  // Per-metre cost of a cell for the search; escape cells (impassable, not blocked) are
  // charged the most the band charges, base + margin_penalty.
  const auto cost_of = [&](std::size_t i) -> double {
    if (weight[i] < kInfF) return weight[i];
    return static_cast<double>(base[i]) + band;  // +inf on blocked cells
  };
  const int gw = g.width;
  const auto mem = [&](int x, int y) {
    return static_cast<std::size_t>(y) * gw + x;
  };
  const auto local = [&](int x, int y) {
    return static_cast<std::size_t>(y - y0_) * w_ + (x - x0_);
  };
  const double half_orth = 0.5 * g.resolution;
  const double half_diag = 0.5 * (g.resolution * std::sqrt(2.0));
  thread_local detail::RadixHeap heap;
  heap.clear();
  value_[local(start->x, start->y)] = 0.0;
  heap.push(0.0, static_cast<std::int32_t>(local(start->x, start->y)));
  constexpr int kDx[8] = {1, 0, -1, 0, 1, -1, -1, 1};
  constexpr int kDy[8] = {0, 1, 0, -1, 1, 1, -1, -1};
  while (!heap.empty()) {
    const detail::RadixHeap::Item item = heap.pop();
    const double vu = value_[static_cast<std::size_t>(item.value)];
    if (detail::RadixHeap::key_of(vu) != item.key) continue;
    const int ux = x0_ + item.value % w_;
    const int uy = y0_ + item.value / w_;
    const std::size_t iu = mem(ux, uy);
    const bool passable_u = weight[iu] < kInfF;
    const double wu = cost_of(iu);
    const auto enterable = [&](int x, int y) {
      if (x < 0 || y < 0 || x >= g.width || y >= g.height) return false;
      const std::size_t i = mem(x, y);
      return passable_u ? weight[i] < kInfF : clear[i] > 0.0f;
    };
    for (int k = 0; k < 8; ++k) {
      const int vx = ux + kDx[k];
      const int vy = uy + kDy[k];
      if (vx < x0_ || vy < y0_ || vx > x1 || vy > y1) continue;
      const std::size_t iv = mem(vx, vy);
      double wv;
      if (weight[iv] < kInfF) {
        wv = weight[iv];
      } else if (!passable_u && clear[iv] > 0.0f && clear[iv] >= clear[iu]) {
        wv = cost_of(iv);
      } else {
        continue;
      }
      if (k >= 4 && (!enterable(ux + kDx[k], uy) || !enterable(ux, uy + kDy[k]))) continue;
      const double wuu = wu < kInf ? wu : wv;
      const double nv = vu + (k < 4 ? half_orth : half_diag) * (wuu + wv);
      double& out = value_[local(vx, vy)];
      if (nv < out) {
        out = nv;
        heap.push(nv, static_cast<std::int32_t>(local(vx, vy)));
      }
    }
  }
  return true;
}

double CostToCome::at(Vec2 p) const noexcept {
  if (field_ == nullptr || value_.empty()) return kInf;
  const auto c = field_->geometry().cell_at(p);
  if (!c || c->x < x0_ || c->y < y0_ || c->x >= x0_ + w_ || c->y >= y0_ + h_) return kInf;
  return value_[static_cast<std::size_t>(c->y - y0_) * w_ + (c->x - x0_)];
}

}  // namespace clfnav::global
