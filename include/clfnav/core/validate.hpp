#pragma once
/// @file
/// Parameter validation helpers. Every parameter struct in clfnav has a
/// `validate()` returning a ValidationError: empty when valid, else one line
/// naming the field and its bad value.
///
/// Every error names its field "scope.key" and is worded as range_error()
/// (core/fields.hpp) words it: the scope is the scenario section of a struct
/// that is part of one ("planner.kappa"), else the struct's snake_case name
/// without a Params/Options suffix, or what it configures
/// ("rollout.max_length", "grid_geometry.resolution", "cost_to_go.margin").

#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>

namespace clfnav {

/// Empty when valid; otherwise a message such as
/// "clf.alpha = -1 is invalid: must be finite and > 0".
using ValidationError = std::optional<std::string>;

/// Thrown by constructors and functions given invalid parameters.
class ParameterError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Formats a value the way error messages print it (shortest round-trip form).
[[nodiscard]] std::string format_value(double value);

/// Error unless @p value is finite and > 0.
[[nodiscard]] ValidationError require_positive(std::string_view field, double value);

/// Error unless @p value is finite and >= 0.
[[nodiscard]] ValidationError require_non_negative(std::string_view field, double value);

/// Error unless @p value is finite and lies in [lo, hi].
[[nodiscard]] ValidationError require_in_range(std::string_view field, double value, double lo,
                                               double hi);

/// Error unless @p value lies in [0, 1) (a fraction that must stay below one).
[[nodiscard]] ValidationError require_fraction(std::string_view field, double value);

/// Error unless @p value is finite (any sign).
[[nodiscard]] ValidationError require_finite(std::string_view field, double value);

/// Throws ParameterError carrying @p error if it holds a message.
void throw_if_invalid(const ValidationError& error);

}  // namespace clfnav
