#pragma once
/// @file
/// Parameter fields: every parameter struct lists its fields once, next to its
/// members, and everything else is generated from that list (as Drake's
/// `Serialize` visitors do): range validation, scenario YAML and `--set`, the
/// ROS `~section/key` parameter names, the Python attributes and
/// docs/scenario.md.
///
/// A parameter struct P declares its YAML section and its field list:
///
///     static constexpr std::string_view kSection = "planner";
///     template <class Self, class V>
///     static void fields(Self& p, V&& v) {
///       v.number("kappa", p.kappa, "m", open_closed(0, 20), "path-length cap of Extend");
///       v.boolean("warm_start", p.warm_start, "keep the path to the current waypose");
///       v.choice("metric", p.metric, kEdgeCostMetricNames, "distance part of edge costs");
///       SafetyParams::fields(p.safety, v);  // a nested struct, same section
///     }
///
/// Self is P or const P, so one list serves readers and writers. A visitor
/// has the three member templates number(key, value, unit, range, doc),
/// boolean(key, value, doc) and choice(key, value, names, doc); `value` is a
/// reference to the member. Fields that the system fills from other fields
/// (e.g. PlannerParams::ramp_acceleration, from reactive.max_acceleration) are
/// not listed: the user sets the original. Cross-field rules ("at most
/// max_yaw_rate") stay in the struct's validate(), after validate_fields().
///
/// Every error names a field "section.key" as the user writes it in a
/// scenario file or after `--set` ("planner.kappa = -1 is invalid: must be in
/// (0, 20]").

#include <array>
#include <cmath>
#include <cstddef>
#include <functional>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <clfnav/core/validate.hpp>

namespace clfnav {

/// The admissible values of a numeric field: an interval whose ends are open
/// or closed. NaN is never admissible; an infinite end is admissible only
/// when closed (so "(0, inf)" means finite and positive).
struct Range {
  double lo{-std::numeric_limits<double>::infinity()};
  double hi{std::numeric_limits<double>::infinity()};
  bool lo_open{true};
  bool hi_open{true};

  [[nodiscard]] constexpr bool contains(double v) const noexcept {
    if (v != v) return false;  // NaN
    const bool above = lo_open ? v > lo : v >= lo;
    const bool below = hi_open ? v < hi : v <= hi;
    return above && below;
  }
  /// "(0, 20]", "> 0", ">= 1", "[0, 1)", "(0, inf]" as docs print it.
  [[nodiscard]] std::string text() const;
  /// What an error says a value must be: text(), with "finite and" before a
  /// bound that excludes infinity implicitly ("finite and > 0").
  [[nodiscard]] std::string requirement() const;
};

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

/// (0, inf): finite and > 0.
[[nodiscard]] constexpr Range positive() noexcept {
  return {0.0, kInfinity, true, true};
}
/// [0, inf): finite and >= 0.
[[nodiscard]] constexpr Range non_negative() noexcept {
  return {0.0, kInfinity, false, true};
}
/// [lo, inf): finite and >= lo.
[[nodiscard]] constexpr Range at_least(double lo) noexcept {
  return {lo, kInfinity, false, true};
}
/// [lo, hi].
[[nodiscard]] constexpr Range closed(double lo, double hi) noexcept {
  return {lo, hi, false, false};
}
/// (lo, hi].
[[nodiscard]] constexpr Range open_closed(double lo, double hi) noexcept {
  return {lo, hi, true, false};
}
/// [lo, hi).
[[nodiscard]] constexpr Range closed_open(double lo, double hi) noexcept {
  return {lo, hi, false, true};
}
/// (0, inf]: > 0, infinity allowed (a limit that inf switches off).
[[nodiscard]] constexpr Range positive_or_inf() noexcept {
  return {0.0, kInfinity, true, false};
}
/// [-inf, inf]: any number but NaN (a limit that inf switches off).
[[nodiscard]] constexpr Range any_number() noexcept {
  return {-kInfinity, kInfinity, false, false};
}

/// One name of an enumeration's value, as YAML and docs spell it.
template <class E>
struct Choice {
  std::string_view name;
  E value;
};

/// The "section.key" name of a field (errors, --set, docs).
[[nodiscard]] std::string field_name(std::string_view section, std::string_view key);

/// The error of a field whose value is outside its range:
/// "<section>.<key> = <value> is invalid: must be <range.requirement()>".
[[nodiscard]] std::string range_error(std::string_view section, std::string_view key, double value,
                                      const Range& range);

namespace detail {
/// Counts fields.
struct FieldCounter {
  std::size_t n{0};
  void number(std::string_view, const auto&, std::string_view, Range, std::string_view) { ++n; }
  void boolean(std::string_view, const bool&, std::string_view) { ++n; }
  void choice(std::string_view, const auto&, const auto&, std::string_view) { ++n; }
};

/// Finds the first numeric field outside its range.
struct RangeChecker {
  std::string_view section;
  ValidationError error;
  void number(std::string_view key, const auto& value, std::string_view, Range range,
              std::string_view) {
    const double v = static_cast<double>(value);
    if (!error && !range.contains(v)) error = range_error(section, key, v, range);
  }
  void boolean(std::string_view, const bool&, std::string_view) {}
  void choice(std::string_view, const auto&, const auto&, std::string_view) {}
};
}  // namespace detail

/// The number of fields of P.
template <class P>
[[nodiscard]] std::size_t field_count() {
  detail::FieldCounter counter;
  const P defaults{};
  P::fields(defaults, counter);
  return counter.n;
}

/// Empty when every numeric field of @p p lies in its range; else the error
/// of the first one that does not (in the order of P::fields).
template <class P>
[[nodiscard]] ValidationError validate_fields(const P& p) {
  detail::RangeChecker checker{P::kSection, std::nullopt};
  P::fields(p, checker);
  return checker.error;
}

/// A text that is not a value of its field ("'x' is not a number"); the
/// caller adds where it came from (file, line, key).
class FieldValueError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Text to a number: decimal or exponent notation, an optional '+', and
/// "inf"/".inf"/"Infinity" (either sign); none for anything else or NaN.
[[nodiscard]] std::optional<double> parse_real(std::string_view text) noexcept;

/// Text to a field's value; throws FieldValueError naming the text. Integers
/// take integer notation only; booleans true/yes/on or false/no/off.
template <class T>
[[nodiscard]] T parse_field_value(std::string_view text);
template <>
[[nodiscard]] double parse_field_value<double>(std::string_view text);
template <>
[[nodiscard]] int parse_field_value<int>(std::string_view text);
template <>
[[nodiscard]] std::size_t parse_field_value<std::size_t>(std::string_view text);
template <>
[[nodiscard]] bool parse_field_value<bool>(std::string_view text);

/// A field's value as text, as parse_field_value() reads it back.
[[nodiscard]] std::string field_value_text(double v);
[[nodiscard]] std::string field_value_text(int v);
[[nodiscard]] std::string field_value_text(std::size_t v);
[[nodiscard]] std::string field_value_text(bool v);

/// "a or b or c": the names of an enumeration's choices.
template <class Names>
[[nodiscard]] std::string choice_list(const Names& names) {
  std::string out;
  for (const auto& c : names) out += (out.empty() ? "" : " or ") + std::string(c.name);
  return out;
}

/// The name of @p value in @p names ("?" when it has none).
template <class Names, class E>
[[nodiscard]] constexpr std::string_view choice_name(const Names& names, E value) noexcept {
  for (const auto& c : names) {
    if (c.value == value) return c.name;
  }
  return "?";
}

/// The value named @p text in @p names; none when no choice has that name.
template <class Names>
[[nodiscard]] constexpr auto parse_choice(const Names& names, std::string_view text) noexcept
    -> std::optional<std::decay_t<decltype(names.begin()->value)>> {
  for (const auto& c : names) {
    if (c.name == text) return c.value;
  }
  return std::nullopt;
}

/// One field of a parameter struct bound to an instance: what the docs print
/// and how text sets and reads it. The scenario reader, `--set`, the ROS
/// parameters and docs/scenario.md all work from these.
struct FieldEntry {
  std::string key;
  std::string unit;             ///< "m", "rad/s", "1" (dimensionless), "-" (count, flag, name).
  std::string range;            ///< Range::text(), the choices, or "true or false".
  std::optional<Range> bounds;  ///< a number's range (none for flags and choices).
  std::string doc;              ///< one line.
  std::string default_text;     ///< the value of a default-constructed struct.
  std::function<void(std::string_view)> set;  ///< throws FieldValueError.
  std::function<std::string()> get;
};

/// The fields of @p target (which must outlive the entries), in the order of
/// P::fields, with the defaults of a default-constructed P.
namespace detail {
/// Binds fields to FieldEntry setters and getters.
struct FieldBinder {
  std::vector<FieldEntry>& out;
  void number(std::string_view key, auto& value, std::string_view unit, Range range,
              std::string_view doc) {
    using T = std::decay_t<decltype(value)>;
    out.push_back({std::string(key), std::string(unit), range.text(), range, std::string(doc),
                   field_value_text(value),
                   [&value](std::string_view text) { value = parse_field_value<T>(text); },
                   [&value] {
                     return field_value_text(value);
                   }});
  }
  void boolean(std::string_view key, bool& value, std::string_view doc) {
    out.push_back({std::string(key), "-", "true or false", std::nullopt, std::string(doc),
                   field_value_text(value),
                   [&value](std::string_view text) { value = parse_field_value<bool>(text); },
                   [&value] {
                     return field_value_text(value);
                   }});
  }
  void choice(std::string_view key, auto& value, const auto& names, std::string_view doc) {
    out.push_back({std::string(key), "-", choice_list(names), std::nullopt, std::string(doc),
                   std::string(choice_name(names, value)),
                   [&value, &names](std::string_view text) {
                     const auto v = parse_choice(names, text);
                     if (!v) {
                       throw FieldValueError("'" + std::string(text) + "' is not " +
                                             choice_list(names));
                     }
                     value = *v;
                   },
                   [&value, &names] {
                     return std::string(choice_name(names, value));
                   }});
  }
};
}  // namespace detail

template <class P>
[[nodiscard]] std::vector<FieldEntry> field_entries(P& target) {
  // The defaults: a default-constructed P's entries give default_text.
  P defaults{};
  std::vector<FieldEntry> out;
  P::fields(defaults, detail::FieldBinder{out});
  std::vector<FieldEntry> bound;
  P::fields(target, detail::FieldBinder{bound});
  for (std::size_t i = 0; i < bound.size(); ++i) bound[i].default_text = out[i].default_text;
  return bound;
}

}  // namespace clfnav
