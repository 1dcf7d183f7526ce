#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <clfnav/global/cost_to_go.hpp>

#include "global/radix_heap.hpp"

namespace clfnav::global {

namespace {

constexpr float kInfF = std::numeric_limits<float>::infinity();
constexpr double kInf = std::numeric_limits<double>::infinity();

/// The heap of the field's searches, kept warm between calls (one per thread).
detail::RadixHeap& field_heap() {
  thread_local detail::RadixHeap heap;
  return heap;
}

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

[[nodiscard]] bool blocked_at(std::span<const Knowledge> k, std::size_t i) noexcept {
  return k[i] == Knowledge::kBlocked;
}

/// res * hypot(max(|i| - 1/2, 0), max(|j| - 1/2, 0)): distance from a cell centre to the
/// square of the cell (i, j) cells away.
[[nodiscard]] double square_distance(double res, int i, int j) noexcept {
  const double a = std::max(std::abs(i) - 0.5, 0.0);
  const double b = std::max(std::abs(j) - 0.5, 0.0);
  return res * std::hypot(a, b);
}

/// Distance from the centre of cell (x, y) to the nearest cell outside a w x h grid (which
/// counts as blocked): the same value as square_distance() to that cell.
[[nodiscard]] double edge_distance(double res, int x, int y, int w, int h) noexcept {
  const int m = std::min(std::min(x, w - 1 - x), std::min(y, h - 1 - y));
  return res * (m + 0.5);  // square_distance(res, m + 1, 0): hypot(a, 0) is exactly a
}

}  // namespace

ValidationError FieldParams::validate() const {
  if (auto e = require_in_range("FieldParams.footprint", footprint, 0.0, 2.0)) return e;
  if (auto e = require_in_range("FieldParams.margin", margin, 0.0, 2.0)) return e;
  if (auto e = require_non_negative("FieldParams.margin_penalty", margin_penalty)) return e;
  if (auto e = require_non_negative("FieldParams.unknown_penalty", unknown_penalty)) return e;
  if (auto e = require_non_negative("FieldParams.k_traversability", k_traversability)) return e;
  if (auto e = require_non_negative("FieldParams.k_s", k_s)) return e;
  if (auto e = require_in_range("FieldParams.coarsening", coarsening, 0.0, 1.0)) return e;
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

template <bool kTrack, class Heap>
double CostToGoField::propagate(Heap& heap, bool bounded) {
  const Steps steps(stride_, geometry_.resolution);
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
  double bound = bounded ? focus_bound() : kInf;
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
  return kInf;
}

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

// ------------------------------------------------------------------ CostToCome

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
