#include <cstddef>
#include <vector>

#include <gtest/gtest.h>

#include <clfnav/core/history.hpp>
#include <clfnav/core/random.hpp>

namespace clfnav {
namespace {

// Against a naive reference: the kept items are exactly the pushed items
// whose index is a multiple of the stride, never more than the capacity and
// more than half of it once full; capacity and stride from seeded draws.
TEST(DecimatingHistory, KeepsEveryStrideThItemWithinItsCapacity) {
  Rng rng(5);
  for (int trial = 0; trial < 200; ++trial) {
    const std::size_t capacity = 2 + rng.uniform_index(64);
    const std::size_t n = rng.uniform_index(5000);
    DecimatingHistory<std::size_t> h(capacity);
    h.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
      h.push(i);
      ASSERT_LE(h.items().size(), capacity);
    }
    EXPECT_EQ(h.pushed(), n);
    std::vector<std::size_t> expected;
    for (std::size_t i = 0; i < n; i += h.stride()) expected.push_back(i);
    ASSERT_EQ(h.items(), expected) << "capacity " << capacity << ", " << n << " items";
    if (n >= capacity) {
      EXPECT_GT(2 * h.items().size(), capacity) << "at least half full once it was full";
    }
    if (n <= capacity) {
      EXPECT_EQ(h.stride(), 1u);
    }
  }
}

// No allocation once reserved: the storage never moves.
TEST(DecimatingHistory, NeverReallocatesAfterReserve) {
  DecimatingHistory<double> h(1000);
  h.reserve(1u << 30);  // bounded by the capacity
  h.push(0.0);
  const double* storage = h.items().data();
  for (int i = 1; i < 100000; ++i) {
    h.push(i);
    ASSERT_EQ(h.items().data(), storage);
  }
  EXPECT_EQ(h.stride(), 128u);
  EXPECT_THROW(DecimatingHistory<int>(1), std::invalid_argument);
  const std::vector<double> taken = h.take();
  EXPECT_EQ(taken.size(), (100000 + 127) / 128);
  EXPECT_TRUE(h.items().empty());
}

}  // namespace
}  // namespace clfnav
