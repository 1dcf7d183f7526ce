#pragma once
/// @file
/// Dial's bucket queue on a ring (private to the global module), for the
/// grid searches whose every step costs at least 2 delta: with buckets of
/// width delta, an item of bucket k only ever lowers items to bucket k + 2 or
/// later (k + 1 at worst after rounding), so the items of a bucket are final
/// when it is reached and may be expanded in any order; the values equal those
/// of an ordered Dijkstra search. Live values span at most the largest step,
/// so a ring of ceil(largest_step / delta) + 3 buckets holds them. Buckets
/// keep their capacity between searches (one ring per thread and search).

#include <cmath>
#include <cstdint>
#include <vector>

namespace clfnav::global::detail {

class BucketRing {
 public:
  /// Readies an empty ring for buckets of @p delta (> 0) and steps of at most
  /// @p largest_step; false (and nothing to run) when that takes more than
  /// 65536 buckets or either is not finite.
  [[nodiscard]] bool reset(double delta, double largest_step) {
    inv_ = 1.0 / delta;
    const double ring = std::ceil(largest_step * inv_) + 3.0;
    if (!(delta > 0.0) || !(ring <= 65536.0)) return false;
    count_ = static_cast<std::size_t>(ring);
    if (buckets_.size() < count_) buckets_.resize(count_);
    for (std::size_t i = 0; i < count_; ++i) buckets_[i].clear();
    pending_ = 0;
    return true;
  }

  /// Queues @p item of value @p v (>= 0, at least the value of the bucket
  /// being expanded).
  void push(double v, std::int32_t item) {
    buckets_[static_cast<std::size_t>(bucket_of(v)) % count_].push_back(item);
    ++pending_;
  }

  /// Expands the queue in order of buckets until it is empty: @p expand(item,
  /// value) for every item whose current value(item) still lies in the bucket
  /// it was queued in (a later, lower push makes the earlier entry stale).
  template <class Value, class Expand>
  void run(Value&& value, Expand&& expand) {
    for (std::int64_t k = 0; pending_ > 0; ++k) {
      std::vector<std::int32_t>& b = buckets_[static_cast<std::size_t>(k) % count_];
      for (std::size_t idx = 0; idx < b.size(); ++idx) {
        const std::int32_t u = b[idx];
        const double vu = value(u);
        if (bucket_of(vu) != k) continue;  // stale
        expand(u, vu);
      }
      pending_ -= b.size();
      b.clear();
    }
  }

 private:
  [[nodiscard]] std::int64_t bucket_of(double v) const noexcept {
    return static_cast<std::int64_t>(v * inv_);
  }

  std::vector<std::vector<std::int32_t>> buckets_;
  std::size_t count_{0};
  std::size_t pending_{0};
  double inv_{1.0};
};

}  // namespace clfnav::global::detail
