#pragma once
/// @file
/// A seedable random engine with distributions whose output is the same on
/// every machine and standard library (the std:: distributions are
/// implementation-defined). There is no global engine: pass one explicitly.

#include <cstdint>
#include <limits>

namespace clfnav {

/// xoshiro256** engine seeded through SplitMix64, with portable
/// distributions. Satisfies UniformRandomBitGenerator.
class Rng {
 public:
  using result_type = std::uint64_t;

  /// Creates an engine whose whole stream is determined by @p seed.
  explicit Rng(std::uint64_t seed) noexcept;

  /// An independent engine for sub-stream @p stream, derived from this
  /// engine's seed (not its position), e.g. one per scenario or per thread.
  [[nodiscard]] Rng derive(std::uint64_t stream) const noexcept;

  /// The seed this engine was created with.
  [[nodiscard]] std::uint64_t seed() const noexcept { return seed_; }

  static constexpr result_type min() noexcept { return 0; }
  static constexpr result_type max() noexcept { return std::numeric_limits<result_type>::max(); }

  /// The next 64 random bits.
  result_type operator()() noexcept;

  /// Uniform in [0, 1), with 53 random bits.
  double uniform01() noexcept;

  /// Uniform in [lo, hi) (returns lo when hi <= lo).
  double uniform(double lo, double hi) noexcept;

  /// Uniform integer in [0, n), unbiased (Lemire's method); 0 when n == 0.
  std::uint64_t uniform_index(std::uint64_t n) noexcept;

  /// Normal with the given mean and standard deviation (Marsaglia's polar
  /// method: only sqrt and log, both correctly rounded on IEEE-754 hosts in
  /// practice, so the numbers agree across machines).
  double normal(double mean, double stddev) noexcept;

  /// True with probability @p p (clamped to [0, 1]).
  bool bernoulli(double p) noexcept;

 private:
  std::uint64_t seed_;
  std::uint64_t s_[4];
  double spare_normal_{0.0};
  bool has_spare_{false};
};

}  // namespace clfnav
