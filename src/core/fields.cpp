#include <charconv>

#include <clfnav/core/fields.hpp>

namespace clfnav {

namespace {
/// A bound as docs print it: pi and its simple fractions by name.
std::string bound_text(double v) {
  constexpr double kPiValue = 3.141592653589793;
  for (const auto& [value, name] :
       {std::pair{kPiValue, "pi"}, std::pair{kPiValue / 2, "pi/2"}, std::pair{kPiValue / 3, "pi/3"},
        std::pair{kPiValue / 4, "pi/4"}, std::pair{2 * kPiValue, "2 pi"}}) {
    if (v == value) return name;
  }
  return format_value(v);
}
}  // namespace

std::string Range::text() const {
  const bool unbounded_above = std::isinf(hi) && hi_open;
  if (unbounded_above && std::isinf(lo) && lo_open) return "finite";
  if (unbounded_above) return std::string(lo_open ? "> " : ">= ").append(bound_text(lo));
  if (std::isinf(lo) && !lo_open && std::isinf(hi)) return "any number (not NaN)";
  std::string out(1, lo_open ? '(' : '[');
  out += bound_text(lo);
  out += ", ";
  out += bound_text(hi);
  out += hi_open ? ')' : ']';
  return out;
}

std::string Range::requirement() const {
  const bool unbounded_above = std::isinf(hi) && hi_open;
  if (unbounded_above && std::isinf(lo) && lo_open) return "finite";
  if (std::isinf(lo) && !lo_open && std::isinf(hi)) return "a number (not NaN)";
  return std::string(unbounded_above ? "finite and " : "in ").append(text());
}

std::string field_name(std::string_view section, std::string_view key) {
  std::string name(section);
  if (!name.empty()) name += '.';
  name += key;
  return name;
}

std::string range_error(std::string_view section, std::string_view key, double value,
                        const Range& range) {
  return field_name(section, key) + " = " + format_value(value) + " is invalid: must be " +
         range.requirement();
}

std::optional<double> parse_real(std::string_view s) noexcept {
  if (s == "inf" || s == ".inf" || s == "+inf" || s == ".Inf" || s == "Infinity") return kInfinity;
  if (s == "-inf" || s == "-.inf" || s == "-Infinity") return -kInfinity;
  double v = 0.0;
  const char* begin = s.data();
  if (!s.empty() && *begin == '+') ++begin;
  const auto r = std::from_chars(begin, s.data() + s.size(), v);
  if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size() || std::isnan(v))
    return std::nullopt;
  return v;
}

namespace {
template <class I>
std::optional<I> parse_integer(std::string_view text) {
  I v{};
  const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size())
    return std::nullopt;
  return v;
}
}  // namespace

template <>
double parse_field_value<double>(std::string_view text) {
  const auto v = parse_real(text);
  if (!v) throw FieldValueError("'" + std::string(text) + "' is not a number");
  return *v;
}

template <>
int parse_field_value<int>(std::string_view text) {
  const auto v = parse_integer<int>(text);
  if (!v) throw FieldValueError("'" + std::string(text) + "' is not an integer");
  return *v;
}

template <>
std::size_t parse_field_value<std::size_t>(std::string_view text) {
  if (!text.empty() && text.front() == '-') throw FieldValueError("must be >= 0");
  const auto v = parse_integer<std::size_t>(text);
  if (!v) throw FieldValueError("'" + std::string(text) + "' is not an integer");
  return *v;
}

template <>
bool parse_field_value<bool>(std::string_view text) {
  if (text == "true" || text == "yes" || text == "on") return true;
  if (text == "false" || text == "no" || text == "off") return false;
  throw FieldValueError("'" + std::string(text) + "' is not true or false");
}

std::string field_value_text(double v) {
  return format_value(v);
}
std::string field_value_text(int v) {
  return std::to_string(v);
}
std::string field_value_text(std::size_t v) {
  return std::to_string(v);
}
std::string field_value_text(bool v) {
  return v ? "true" : "false";
}

}  // namespace clfnav
