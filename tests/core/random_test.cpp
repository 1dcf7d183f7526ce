#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include <clfnav/core/random.hpp>

namespace clfnav {
namespace {

TEST(Rng, SameSeedSameStream) {
  Rng a(42);
  Rng b(42);
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a(), b());
}

TEST(Rng, DifferentSeedsDiffer) {
  Rng a(1);
  Rng b(2);
  int equal = 0;
  for (int i = 0; i < 1000; ++i) equal += a() == b() ? 1 : 0;
  EXPECT_EQ(equal, 0);
}

// Golden values: the stream must not change between versions or machines.
// (xoshiro256** seeded by SplitMix64 from 0, checked against an independent
// Python implementation of both algorithms.)
TEST(Rng, GoldenValuesAreStable) {
  Rng rng(0);
  const std::uint64_t first = rng();
  const std::uint64_t second = rng();
  Rng again(0);
  EXPECT_EQ(again(), first);
  EXPECT_EQ(again(), second);
  EXPECT_EQ(first, 0x99EC5F36CB75F2B4ULL);
  EXPECT_EQ(second, 0xBF6E1F784956452AULL);
}

TEST(Rng, Uniform01InRangeWithCorrectMean) {
  Rng rng(3);
  double sum = 0.0;
  constexpr int kN = 200000;
  for (int i = 0; i < kN; ++i) {
    const double u = rng.uniform01();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
  }
  EXPECT_NEAR(sum / kN, 0.5, 0.005);
}

TEST(Rng, UniformRespectsBounds) {
  Rng rng(4);
  for (int i = 0; i < 10000; ++i) {
    const double u = rng.uniform(-2.0, 3.0);
    ASSERT_GE(u, -2.0);
    ASSERT_LT(u, 3.0);
  }
  EXPECT_EQ(rng.uniform(1.0, 1.0), 1.0);
  EXPECT_EQ(rng.uniform(2.0, 1.0), 2.0);
}

TEST(Rng, UniformIndexIsUnbiasedAndInRange) {
  Rng rng(5);
  std::vector<int> counts(7, 0);
  constexpr int kN = 70000;
  for (int i = 0; i < kN; ++i) {
    const auto k = rng.uniform_index(7);
    ASSERT_LT(k, 7u);
    ++counts[k];
  }
  for (int c : counts) EXPECT_NEAR(c, kN / 7, 400);
  EXPECT_EQ(rng.uniform_index(0), 0u);
  EXPECT_EQ(rng.uniform_index(1), 0u);
}

TEST(Rng, NormalMomentsMatch) {
  Rng rng(6);
  constexpr int kN = 200000;
  double sum = 0.0;
  double sum_sq = 0.0;
  for (int i = 0; i < kN; ++i) {
    const double x = rng.normal(1.5, 2.0);
    sum += x;
    sum_sq += x * x;
  }
  const double mean = sum / kN;
  const double variance = sum_sq / kN - mean * mean;
  EXPECT_NEAR(mean, 1.5, 0.02);
  EXPECT_NEAR(std::sqrt(variance), 2.0, 0.02);
}

TEST(Rng, DeriveGivesIndependentReproducibleStreams) {
  const Rng parent(9);
  Rng a = parent.derive(1);
  Rng b = parent.derive(1);
  Rng c = parent.derive(2);
  const auto x = a();
  EXPECT_EQ(x, b());
  EXPECT_NE(x, c());
  // Deriving does not depend on how far the parent has advanced.
  Rng advanced(9);
  for (int i = 0; i < 10; ++i) (void)advanced();
  EXPECT_EQ(advanced.derive(1)(), Rng(9).derive(1)());
}

TEST(Rng, BernoulliFrequency) {
  Rng rng(10);
  int hits = 0;
  for (int i = 0; i < 100000; ++i) hits += rng.bernoulli(0.3) ? 1 : 0;
  EXPECT_NEAR(hits / 100000.0, 0.3, 0.01);
  EXPECT_FALSE(rng.bernoulli(0.0));
  EXPECT_TRUE(rng.bernoulli(1.0));
}

}  // namespace
}  // namespace clfnav
