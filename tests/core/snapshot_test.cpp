#include <atomic>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include <clfnav/core/snapshot.hpp>

namespace clfnav {
namespace {

TEST(Snapshot, EmptyThenLatest) {
  Snapshot<int> slot;
  EXPECT_EQ(slot.load(), nullptr);
  slot.store(std::make_shared<const int>(3));
  const auto held = slot.load();
  slot.store(std::make_shared<const int>(4));
  EXPECT_EQ(*held, 3);  // a reader's snapshot outlives the next store
  EXPECT_EQ(*slot.load(), 4);
}

// One writer, two readers: every reader sees a non-decreasing sequence of
// complete values (run under ThreadSanitizer in CI).
TEST(Snapshot, ReadersSeeCompleteIncreasingValues) {
  Snapshot<std::vector<int>> slot;
  std::atomic<bool> done{false};
  const auto reader = [&] {
    int last = -1;
    while (!done.load()) {
      if (const auto v = slot.load()) {
        ASSERT_EQ(v->size(), 64u);
        ASSERT_EQ(v->front(), v->back());
        ASSERT_GE(v->front(), last);
        last = v->front();
      }
    }
  };
  std::thread a(reader);
  std::thread b(reader);
  for (int i = 0; i < 20000; ++i) slot.store(std::make_shared<const std::vector<int>>(64, i));
  done = true;
  a.join();
  b.join();
  EXPECT_EQ(slot.load()->front(), 19999);
}

}  // namespace
}  // namespace clfnav
