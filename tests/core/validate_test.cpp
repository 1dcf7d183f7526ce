#include <limits>

#include <gtest/gtest.h>

#include <clfnav/core/validate.hpp>

namespace clfnav {
namespace {

TEST(Validate, PositiveNamesFieldAndValue) {
  EXPECT_FALSE(require_positive("P.a", 1.0));
  const auto error = require_positive("P.a", -2.5);
  ASSERT_TRUE(error);
  EXPECT_EQ(*error, "P.a = -2.5 is invalid: must be finite and > 0");
  EXPECT_TRUE(require_positive("P.a", 0.0));
  EXPECT_TRUE(require_positive("P.a", std::numeric_limits<double>::quiet_NaN()));
  EXPECT_TRUE(require_positive("P.a", std::numeric_limits<double>::infinity()));
}

TEST(Validate, RangeAndNonNegative) {
  EXPECT_FALSE(require_in_range("P.b", 0.5, 0.0, 1.0));
  EXPECT_FALSE(require_in_range("P.b", 1.0, 0.0, 1.0));
  const auto error = require_in_range("P.b", 1.5, 0.0, 1.0);
  ASSERT_TRUE(error);
  EXPECT_EQ(*error, "P.b = 1.5 is invalid: must be finite and in [0, 1]");
  EXPECT_FALSE(require_non_negative("P.c", 0.0));
  EXPECT_TRUE(require_non_negative("P.c", -1e-9));
  EXPECT_TRUE(require_finite("P.d", std::numeric_limits<double>::quiet_NaN()));
}

TEST(Validate, FractionIsHalfOpen) {
  EXPECT_FALSE(require_fraction("P.f", 0.0));
  EXPECT_FALSE(require_fraction("P.f", 0.999));
  const auto error = require_fraction("P.f", 1.0);
  ASSERT_TRUE(error);
  EXPECT_EQ(*error, "P.f = 1 is invalid: must be in [0, 1)");
  EXPECT_TRUE(require_fraction("P.f", -0.1));
  EXPECT_TRUE(require_fraction("P.f", std::numeric_limits<double>::quiet_NaN()));
}

TEST(Validate, ThrowIfInvalid) {
  EXPECT_NO_THROW(throw_if_invalid(std::nullopt));
  EXPECT_THROW(throw_if_invalid(std::string("bad")), ParameterError);
}

}  // namespace
}  // namespace clfnav
