#pragma once
/// @file
/// A slot holding the latest immutable snapshot of a value (a plan, a map),
/// written by one thread and read by others. Readers copy a shared_ptr under
/// a mutex held only for that copy (no allocation, no wait on the writer's
/// work), so a 300 Hz loop can take the newest snapshot at any moment.
/// (libstdc++ 12's std::atomic<std::shared_ptr> hides its lock from
/// ThreadSanitizer; this slot keeps the handoff checkable.)

#include <memory>
#include <mutex>
#include <utility>

namespace clfnav {

template <class T>
class Snapshot {
 public:
  /// The latest snapshot, or nullptr before the first store().
  [[nodiscard]] std::shared_ptr<const T> load() const noexcept {
    const std::lock_guard<std::mutex> lock(mutex_);
    return value_;
  }

  /// Publishes @p value; the previous snapshot lives on while readers hold it.
  void store(std::shared_ptr<const T> value) noexcept {
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      value_.swap(value);
    }
    // The old snapshot (now in `value`) is released outside the lock.
  }

 private:
  mutable std::mutex mutex_;
  std::shared_ptr<const T> value_;
};

}  // namespace clfnav
