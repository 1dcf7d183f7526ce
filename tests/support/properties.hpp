#pragma once
// Random property tests at scale (docs/reliability.md, "Property tests"):
// how many cases a test runs, from which seed, how a failure is reproduced,
// and random parameter sets drawn within each field's documented range.
//
//   CLFNAV_PROPERTY_CASES=N  run N cases instead of the test's CI count
//   CLFNAV_PROPERTY_SEED=S   base seed (default 1); case i uses Rng(S).derive(i)
//   CLFNAV_PROPERTY_ONLY=I   run case I alone (what a failure prints)
// scripts/properties.sh runs the large counts.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <optional>
#include <string>
#include <string_view>

#include <gtest/gtest.h>

#include <clfnav/core/fields.hpp>
#include <clfnav/core/random.hpp>

namespace clfnav::test {

inline std::optional<std::uint64_t> env_number(const char* name) {
  const char* text = std::getenv(name);
  if (text == nullptr || *text == '\0') return std::nullopt;
  char* end = nullptr;
  const unsigned long long v = std::strtoull(text, &end, 10);
  if (end == nullptr || *end != '\0') return std::nullopt;
  return static_cast<std::uint64_t>(v);
}

/// The cases of one property test: [first, last) with their base seed.
struct PropertyCases {
  std::uint64_t seed{1};
  std::uint64_t first{0};
  std::uint64_t last{0};

  [[nodiscard]] std::uint64_t count() const { return last - first; }
  /// The engine of case @p i.
  [[nodiscard]] Rng rng(std::uint64_t i) const { return Rng(seed).derive(i); }
  /// Calls @p f(i, rng) for every case with its engine; stops at the first
  /// fatal failure (an ASSERT in @p f).
  template <class F>
  void for_each(F&& f) const {
    for (std::uint64_t i = first; i < last; ++i) {
      Rng engine = rng(i);
      f(i, engine);
      if (::testing::Test::HasFatalFailure()) return;
    }
  }
  /// What a failure of case @p i prints: how to run it alone.
  [[nodiscard]] std::string reproduce(std::uint64_t i) const {
    return "case " + std::to_string(i) +
           " (reproduce: CLFNAV_PROPERTY_SEED=" + std::to_string(seed) +
           " CLFNAV_PROPERTY_ONLY=" + std::to_string(i) + ")";
  }
};

/// @p ci cases unless the environment asks for more, fewer or one.
inline PropertyCases property_cases(std::uint64_t ci) {
  PropertyCases c;
  c.seed = env_number("CLFNAV_PROPERTY_SEED").value_or(1);
  if (const auto only = env_number("CLFNAV_PROPERTY_ONLY")) {
    c.first = *only;
    c.last = *only + 1;
    return c;
  }
  c.last = env_number("CLFNAV_PROPERTY_CASES").value_or(ci);
  return c;
}

/// A field visitor that draws every number within its documented range:
/// the default times 10^u, u uniform in [-decades, decades], brought into
/// the range (a zero default: uniform over a bounded range, else [0, 1]);
/// booleans and choices uniformly.
struct RandomFields {
  Rng& rng;
  double decades{1.0};

  void number(std::string_view, auto& value, std::string_view, Range range, std::string_view) {
    using T = std::remove_reference_t<decltype(value)>;
    const double d = static_cast<double>(value);
    double v = 0.0;
    if (std::isfinite(range.lo) && std::isfinite(range.hi)) {
      v = rng.uniform(range.lo, range.hi);
    } else if (d != 0.0 && std::isfinite(d)) {
      v = d * std::pow(10.0, rng.uniform(-decades, decades));
    } else {
      v = rng.uniform(0.0, 1.0);
    }
    if (!range.contains(v)) v = range.lo_open ? std::nextafter(range.lo, range.hi) : range.lo;
    if constexpr (std::is_integral_v<T>) {
      T n = static_cast<T>(std::llround(v));
      if (!range.contains(static_cast<double>(n))) n = static_cast<T>(value);
      value = n;
    } else {
      value = static_cast<T>(v);
    }
  }
  void boolean(std::string_view, bool& value, std::string_view) { value = rng.uniform01() < 0.5; }
  void choice(std::string_view, auto& value, const auto& names, std::string_view) {
    const auto i = rng.uniform_index(std::size(names));
    std::size_t k = 0;
    for (const auto& entry : names) {
      if (k++ == i) value = entry.value;
    }
  }
};

/// A random parameter set of P (P::fields) that passes P::validate() (up to
/// 100 draws; the defaults otherwise), @p decades around each default.
template <class P>
P random_params(Rng& rng, double decades = 1.0) {
  for (int attempt = 0; attempt < 100; ++attempt) {
    P p;
    P::fields(p, RandomFields{rng, decades});
    if (!p.validate()) return p;
  }
  return P{};
}

}  // namespace clfnav::test
