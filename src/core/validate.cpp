#include <charconv>
#include <cmath>

#include <clfnav/core/validate.hpp>

namespace clfnav {

std::string format_value(double value) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

namespace {
ValidationError make_error(std::string_view field, double value, std::string_view requirement) {
  std::string message(field);
  message += " = ";
  message += format_value(value);
  message += " is invalid: must be ";
  message += requirement;
  return message;
}
}  // namespace

ValidationError require_positive(std::string_view field, double value) {
  if (std::isfinite(value) && value > 0.0) return std::nullopt;
  return make_error(field, value, "finite and > 0");
}

ValidationError require_non_negative(std::string_view field, double value) {
  if (std::isfinite(value) && value >= 0.0) return std::nullopt;
  return make_error(field, value, "finite and >= 0");
}

ValidationError require_in_range(std::string_view field, double value, double lo, double hi) {
  if (std::isfinite(value) && value >= lo && value <= hi) return std::nullopt;
  return make_error(field, value,
                    "finite and in [" + format_value(lo) + ", " + format_value(hi) + "]");
}

ValidationError require_fraction(std::string_view field, double value) {
  if (value >= 0.0 && value < 1.0) return std::nullopt;
  return make_error(field, value, "in [0, 1)");
}

ValidationError require_finite(std::string_view field, double value) {
  if (std::isfinite(value)) return std::nullopt;
  return make_error(field, value, "finite");
}

void throw_if_invalid(const ValidationError& error) {
  if (error) throw ParameterError(*error);
}

}  // namespace clfnav
