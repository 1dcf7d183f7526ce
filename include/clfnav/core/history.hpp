#pragma once
/// @file
/// A history in bounded memory for what a run records at every tick
/// (commands, tick times): it keeps every item until it holds `capacity` of
/// them, then keeps every other one and from then on records every 2nd pushed
/// item, then every 4th, and so on. However long a run, the history holds at
/// most `capacity` items evenly spaced over the whole run (the k-th kept item
/// is pushed item k * stride()), and push() never allocates once reserve()
/// was called with at least the capacity, or as many items as will come.

#include <cstddef>
#include <stdexcept>
#include <utility>
#include <vector>

namespace clfnav {

template <class T>
class DecimatingHistory {
 public:
  /// 2^20 items: 1 h of a 300 Hz loop before the first halving.
  static constexpr std::size_t kDefaultCapacity = std::size_t{1} << 20;

  DecimatingHistory() = default;
  explicit DecimatingHistory(std::size_t capacity) : capacity_(capacity) {
    if (capacity < 2) throw std::invalid_argument("DecimatingHistory: capacity must be >= 2");
  }

  /// Reserves room for @p expected items, at most the capacity.
  void reserve(std::size_t expected) {
    items_.reserve(expected < capacity_ ? expected : capacity_);
  }

  /// Records @p item if its index is a multiple of the stride; halves the
  /// history first when it is full.
  void push(const T& item) {
    const std::size_t index = pushed_++;
    if (index % stride_ != 0) return;
    if (items_.size() == capacity_) {
      halve();
      if (index % stride_ != 0) return;
    }
    items_.push_back(item);
  }

  [[nodiscard]] std::size_t pushed() const noexcept { return pushed_; }
  /// Kept item k is pushed item k * stride().
  [[nodiscard]] std::size_t stride() const noexcept { return stride_; }
  [[nodiscard]] std::size_t capacity() const noexcept { return capacity_; }
  [[nodiscard]] const std::vector<T>& items() const noexcept { return items_; }
  /// The kept items, moved out (the history is left empty but counting).
  [[nodiscard]] std::vector<T> take() { return std::exchange(items_, {}); }

 private:
  void halve() {
    std::size_t j = 0;
    for (std::size_t i = 0; i < items_.size(); i += 2) items_[j++] = std::move(items_[i]);
    items_.erase(items_.begin() + static_cast<std::ptrdiff_t>(j), items_.end());
    stride_ *= 2;
  }

  std::size_t capacity_{kDefaultCapacity};
  std::size_t stride_{1};
  std::size_t pushed_{0};
  std::vector<T> items_;
};

}  // namespace clfnav
