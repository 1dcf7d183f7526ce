// CostToGoField, the build (beyond the paper: the global layer): the
// clearances (a stencil scattered from the rims of the blocked regions), the
// per-metre weights, and the 8-connected Dijkstra from the goal, by buckets of
// half a cell (exact) or, when the weights span too many buckets, with the
// radix heap; reading the values and the descent path. The rest of the field:
//   cost_to_go_repair.cpp   the exact incremental repair after map changes;
//   cost_to_go_lazy.cpp     the lazy repair focused on the robot;
//   cost_to_come.cpp        CostToCome within the local map;
//   cost_to_go_internal.hpp what they share.

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string_view>

#include <clfnav/core/fields.hpp>
#include <clfnav/global/cost_to_go.hpp>

#include "global/cost_to_go_internal.hpp"
#include "global/radix_heap.hpp"

namespace clfnav::global {

using detail::blocked_at;
using detail::edge_distance;
using detail::kInf;
using detail::kInfF;
using detail::square_distance;
using detail::Steps;

namespace {

/// The heap of the field's searches, kept warm between calls (one per thread).
detail::RadixHeap& field_heap() {
  thread_local detail::RadixHeap heap;
  return heap;
}

}  // namespace

ValidationError FieldParams::validate() const {
  const auto check = [](std::string_view key, double value, const Range& range) -> ValidationError {
    if (range.contains(value)) return std::nullopt;
    return range_error("cost_to_go", key, value, range);
  };
  if (auto e = check("footprint", footprint, closed(0, 2))) return e;
  if (auto e = check("margin", margin, closed(0, 2))) return e;
  if (auto e = check("margin_penalty", margin_penalty, non_negative())) return e;
  if (auto e = check("unknown_penalty", unknown_penalty, non_negative())) return e;
  if (auto e = check("k_traversability", k_traversability, non_negative())) return e;
  if (auto e = check("k_s", k_s, non_negative())) return e;
  if (auto e = check("coarsening", coarsening, closed(0, 1))) return e;
  return std::nullopt;
}

CostToGoField::CostToGoField(const FieldParams& params) : params_(params) {
  throw_if_invalid(params.validate());
}

float CostToGoField::cell_weight(const MapMemory& memory, std::size_t cell, float clearance,
                                 float& base) const noexcept {
  const Knowledge k = memory.knowledge()[cell];
  if (k == Knowledge::kBlocked) {
    base = kInfF;
    return kInfF;
  }
  const float ce = memory.elevation()[cell];
  const float cs = memory.slope()[cell];
  const double slope_term = std::isnan(cs) ? 0.0 : params_.k_s * static_cast<double>(cs);
  const double height_term =
      std::isnan(ce) ? 0.0 : std::max(0.0, static_cast<double>(ce) - static_cast<double>(e_ref_));
  const double unknown = k == Knowledge::kUnseen ? params_.unknown_penalty : 0.0;
  const double b = 1.0 + params_.k_traversability * (slope_term + height_term) + unknown;
  base = static_cast<float>(b);
  if (clearance < impassable_below_) return kInfF;
  // The band beyond the footprint that the local planner does not walk
  // (except to leave a tight start): passable, at a constant penalty per metre.
  const double penalty =
      static_cast<double>(clearance) < params_.footprint + params_.margin - params_.coarsening
          ? params_.margin_penalty
          : 0.0;
  return static_cast<float>(b + penalty);
}

void CostToGoField::compute_clearance_and_weights(const MapMemory& memory) {
  const map::GridGeometry& g = memory.geometry();
  const int w = g.width;
  const int h = g.height;
  const double res = g.resolution;
  const std::size_t n = g.cell_count();
  stride_ = w + 2;
  const double cap = params_.footprint + params_.margin + res;
  cap_ = static_cast<float>(cap);

  // The stencil: every offset whose square lies closer than the cap. A clearance is
  // min(distance, cap) over a finite set of distances; the smallest of them not below the
  // footprint (as a float) separates the impassable values exactly.
  reach_ = static_cast<int>(std::ceil(cap / res)) + 1;
  stencil_.clear();
  double threshold = cap;
  for (int dy = -reach_; dy <= reach_; ++dy) {
    for (int dx = -reach_; dx <= reach_; ++dx) {
      const double d = square_distance(res, dx, dy);
      if (d < cap) stencil_.push_back({dx, dy, static_cast<float>(d)});
      if (d >= std::max(0.0, params_.footprint - params_.coarsening) && d < threshold)
        threshold = d;
    }
  }
  impassable_below_ = static_cast<float>(threshold);

  const std::span<const Knowledge> know = memory.knowledge();
  clearance_.resize(n);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      clearance_[i] = blocked_at(know, i)
                          ? 0.0f
                          : static_cast<float>(std::min(edge_distance(res, x, y, w, h), cap));
    }
  }
  // Scatter the stencil from the blocked cells on the rim of their regions (a blocked cell
  // whose 8 neighbours are all blocked, inside the memory or outside it, is never nearest).
  const auto is_blocked = [&](int x, int y) {
    return x < 0 || y < 0 || x >= w || y >= h ||
           blocked_at(know, static_cast<std::size_t>(y) * w + x);
  };
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      if (!blocked_at(know, static_cast<std::size_t>(y) * w + x)) continue;
      bool rim = false;
      for (int dy = -1; dy <= 1 && !rim; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          if ((dx != 0 || dy != 0) && !is_blocked(x + dx, y + dy)) {
            rim = true;
            break;
          }
        }
      }
      if (!rim) continue;
      float* const centre = clearance_.data() + static_cast<std::ptrdiff_t>(y) * w + x;
      if (x >= reach_ && y >= reach_ && x + reach_ < w && y + reach_ < h) {
        for (const Offset& o : stencil_) {
          float& c = centre[static_cast<std::ptrdiff_t>(o.dy) * w + o.dx];
          c = std::min(c, o.distance);
        }
      } else {
        for (const Offset& o : stencil_) {
          const int nx = x + o.dx;
          const int ny = y + o.dy;
          if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
          float& c = centre[static_cast<std::ptrdiff_t>(o.dy) * w + o.dx];
          c = std::min(c, o.distance);
        }
      }
    }
  }

  base_.resize(n);
  weight_.resize(n);
  padded_weight_.resize(static_cast<std::size_t>(stride_) * (h + 2));
  std::fill_n(padded_weight_.begin(), stride_, kInfF);  // the ring of impassable cells
  std::fill_n(padded_weight_.end() - stride_, stride_, kInfF);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      const float wt = cell_weight(memory, i, clearance_[i], base_[i]);
      weight_[i] = wt;
      padded_weight_[static_cast<std::size_t>(y + 1) * stride_ + x + 1] = wt;
    }
    padded_weight_[static_cast<std::size_t>(y + 1) * stride_] = kInfF;
    padded_weight_[static_cast<std::size_t>(y + 1) * stride_ + w + 1] = kInfF;
  }
}

bool CostToGoField::propagate_buckets() {
  // Every weight is >= 1, so every step costs >= res: with buckets of res / 2 a step from
  // bucket k lands in bucket k + 2 or later (k + 1 at worst after rounding), so the cells
  // of a bucket are final when it is reached, in any order, and the values equal those of
  // an ordered Dijkstra. Live keys span at most the largest step cost: a ring of buckets.
  const double res = geometry_.resolution;
  float w_max = 1.0f;
  for (const float w : weight_) {
    if (w < kInfF) w_max = std::max(w_max, w);
  }
  const double delta = 0.5 * res;
  const double inv = 1.0 / delta;
  const double largest_step = res * std::sqrt(2.0) * static_cast<double>(w_max);
  const double ring = std::ceil(largest_step * inv) + 3.0;
  if (!(ring <= 65536.0)) return false;
  const auto nb = static_cast<std::size_t>(ring);
  thread_local std::vector<std::vector<std::int32_t>> buckets;
  if (buckets.size() < nb) buckets.resize(nb);
  for (std::size_t i = 0; i < nb; ++i) buckets[i].clear();
  const auto bucket_of = [inv](double v) {
    return static_cast<std::int64_t>(v * inv);
  };

  const Steps steps(stride_, res);
  float* const pw = padded_weight_.data();
  double* const pv = padded_value_.data();
  std::int32_t* const parent = parent_.data();
  std::size_t pending = 1;
  buckets[0].push_back(goal_cell_);
  const auto relax = [&](std::int32_t u, std::int32_t v, double nv) {
    if (nv < pv[v]) {
      pv[v] = nv;
      parent[v] = u;
      buckets[static_cast<std::size_t>(bucket_of(nv)) % nb].push_back(v);
      ++pending;
    }
  };
  for (std::int64_t k = 0; pending > 0; ++k) {
    std::vector<std::int32_t>& b = buckets[static_cast<std::size_t>(k) % nb];
    for (std::size_t idx = 0; idx < b.size(); ++idx) {
      const std::int32_t u = b[idx];
      const double vu = pv[u];
      if (bucket_of(vu) != k) continue;  // stale
      steps.expand(u, vu, pw, relax);
    }
    pending -= b.size();
    b.clear();
  }
  return true;
}

bool CostToGoField::compute(const MapMemory& memory, Vec2 goal) {
  geometry_ = memory.geometry();
  goal_ = goal;
  valid_ = false;
  ++revision_;
  const std::size_t n = geometry_.cell_count();
  value_.assign(n, kInf);
  if (n == 0 || memory.knowledge().size() != n) {
    clearance_.clear();
    weight_.clear();
    base_.clear();
    padded_weight_.clear();
    padded_value_.clear();
    parent_.clear();
    return false;
  }
  float lowest = kInfF;
  for (const float e : memory.elevation()) {
    if (e < lowest) lowest = e;  // NaN compares false
  }
  e_ref_ = lowest < kInfF ? lowest : 0.0f;
  compute_clearance_and_weights(memory);
  const std::size_t padded = static_cast<std::size_t>(stride_) * (geometry_.height + 2);
  padded_value_.assign(padded, kInf);
  parent_.assign(padded, -1);
  if (touched_.size() != padded) {  // the repair's stamps; kept (and valid) between computes
    region_.assign(padded, 0);
    invalid_.assign(padded, 0);
    touched_.assign(padded, 0);
    stamp_ = 0;
  }
  goal_cell_ = -1;
  focus_.clear();
  pending_.clear();
  settled_bound_ = kInf;
  if (!std::isfinite(goal.x) || !std::isfinite(goal.y)) return false;
  const auto cell = geometry_.cell_at(goal);
  if (!cell) return false;
  goal_cell_ = (cell->y + 1) * stride_ + cell->x + 1;
  padded_value_[goal_cell_] = 0.0;
  if (!propagate_buckets()) {
    detail::RadixHeap& heap = field_heap();
    heap.clear();
    heap.push(0.0, goal_cell_);
    propagate<false>(heap);
  }
  const int w = geometry_.width;
  for (int y = 0; y < geometry_.height; ++y) {
    const double* row = padded_value_.data() + static_cast<std::size_t>(y + 1) * stride_ + 1;
    std::copy(row, row + w, value_.data() + static_cast<std::size_t>(y) * w);
  }
  valid_ = true;
  return true;
}

double CostToGoField::at(Vec2 p) const noexcept {
  if (!valid_) return kInf;
  const auto c = geometry_.cell_at(p);
  if (!c) return kInf;
  return value_[geometry_.linear(*c)];
}

std::vector<Vec2> CostToGoField::path_from(Vec2 p, std::size_t max_points) const {
  std::vector<Vec2> path;
  if (!valid_ || max_points == 0) return path;
  const auto c = geometry_.cell_at(p);
  if (!c || !(value_[geometry_.linear(*c)] < kInf)) return path;
  std::int32_t u = (c->y + 1) * stride_ + c->x + 1;
  const std::size_t limit = std::min(max_points, geometry_.cell_count());
  while (path.size() < limit) {
    path.push_back(geometry_.center({u % stride_ - 1, u / stride_ - 1}));
    if (u == goal_cell_) break;
    u = parent_[u];
    if (u < 0) break;
  }
  return path;
}

}  // namespace clfnav::global
