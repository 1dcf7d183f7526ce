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
// (xoshiro256** seeded by SplitMix64, from scripts/rng_golden.py, an
// independent Python implementation of both published algorithms.) Eight
// outputs and the 1000th for two seeds: a change to any shift, rotation or
// multiplier shows within the first four outputs of one of them.
TEST(Rng, GoldenValuesAreStable) {
  struct Golden {
    std::uint64_t seed;
    std::uint64_t first[8];
    std::uint64_t thousandth;
  };
  const Golden golden[] = {
      {0,
       {0x99EC5F36CB75F2B4ULL, 0xBF6E1F784956452AULL, 0x1A5F849D4933E6E0ULL, 0x6AA594F1262D2D2CULL,
        0xBBA5AD4A1F842E59ULL, 0xFFEF8375D9EBCACAULL, 0x6C160DEED2F54C98ULL, 0x8920AD648FC30A3FULL},
       0x7AAC8C483A2EDD2FULL},
      {20261216,
       {0x41C2A13AEE5E1292ULL, 0xAB992F9EBA3008CEULL, 0x2336D05BC2558DAEULL, 0xE31A02DD6039BF9DULL,
        0xC9FCFE146A11AF3DULL, 0x48253D4BA7BE7AA5ULL, 0xBF87CB8268D8A932ULL, 0xDB1E281F6404504AULL},
       0xF652C042ADCA260BULL},
  };
  for (const Golden& g : golden) {
    Rng rng(g.seed);
    for (int i = 0; i < 8; ++i)
      EXPECT_EQ(rng(), g.first[i]) << "seed " << g.seed << " output " << i + 1;
    for (int i = 8; i < 999; ++i) (void)rng();
    EXPECT_EQ(rng(), g.thousandth) << "seed " << g.seed << " output 1000";
  }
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
