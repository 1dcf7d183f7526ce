#pragma once
/// @file
/// A monotone radix heap over non-negative double keys (private to the
/// global module). The IEEE-754 bit patterns of non-negative doubles order
/// as the doubles do, so the heap works on the 64-bit patterns. To keep the
/// number of bucket moves small, the radix part uses the patterns without
/// their kShift lowest bits (a relative granularity of 2^-(52 - kShift)):
/// an item lives in bucket 64 - kShift - clz(coarse ^ last) of the radix
/// part, and the items whose coarse key equals the last popped one live in
/// bucket 0, a binary heap on the whole pattern. Pops are therefore exact
/// minima (ties in any order). Every pushed key must be >= the last popped
/// one, which Dijkstra's algorithm guarantees. Buckets keep their capacity
/// between runs, so a warm heap does not allocate.

#include <algorithm>
#include <bit>
#include <cassert>
#include <cstdint>
#include <vector>

namespace clfnav::global::detail {

class RadixHeap {
 public:
  struct Item {
    std::uint64_t key;
    std::int32_t value;
  };

  /// Empties the heap and restarts it at key 0 (capacity kept).
  void clear() noexcept {
    for (auto& b : buckets_) b.clear();
    size_ = 0;
    last_ = 0;
  }
  [[nodiscard]] bool empty() const noexcept { return size_ == 0; }
  [[nodiscard]] std::size_t size() const noexcept { return size_; }

  [[nodiscard]] static std::uint64_t key_of(double k) noexcept {
    return std::bit_cast<std::uint64_t>(k);
  }

  /// Pushes @p value with key @p k (finite, >= 0 and >= the last popped key).
  void push(double k, std::int32_t value) {
    const std::uint64_t key = key_of(k);
    assert((key >> kShift) >= last_);
    const std::size_t b = bucket_of(key);
    buckets_[b].push_back({key, value});
    if (b == 0) std::push_heap(buckets_[0].begin(), buckets_[0].end(), greater);
    ++size_;
  }

  /// Calls @p f(item) for every item, in no particular order.
  template <class F>
  void for_each(F&& f) const {
    for (const auto& b : buckets_) {
      for (const Item& it : b) f(it);
    }
  }

  /// Pops an item of the least key; the heap must not be empty.
  Item pop() {
    std::vector<Item>& top = buckets_[0];
    if (top.empty()) {
      std::size_t i = 1;
      while (buckets_[i].empty()) ++i;
      std::vector<Item>& b = buckets_[i];
      std::uint64_t least = b[0].key >> kShift;
      for (const Item& it : b) least = std::min(least, it.key >> kShift);
      last_ = least;
      for (const Item& it : b) {
        const std::size_t j = bucket_of(it.key);
        buckets_[j].push_back(it);
      }
      b.clear();
      std::make_heap(top.begin(), top.end(), greater);
    }
    std::pop_heap(top.begin(), top.end(), greater);
    const Item item = top.back();
    top.pop_back();
    --size_;
    return item;
  }

 private:
  static constexpr int kShift = 36;
  static constexpr std::size_t kBuckets = 64 - kShift + 1;
  struct Greater {
    bool operator()(const Item& a, const Item& b) const noexcept { return a.key > b.key; }
  };
  static constexpr Greater greater{};

  [[nodiscard]] std::size_t bucket_of(std::uint64_t key) const noexcept {
    const std::uint64_t x = (key >> kShift) ^ last_;
    return x == 0 ? 0 : static_cast<std::size_t>(64 - std::countl_zero(x));
  }

  std::vector<Item> buckets_[kBuckets];
  std::size_t size_{0};
  std::uint64_t last_{0};  ///< coarse key of the last refill of bucket 0.
};

}  // namespace clfnav::global::detail
