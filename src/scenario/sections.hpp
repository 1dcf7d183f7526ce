#pragma once
// The parameter sections of a scenario (private to the scenario module): the
// one list of sections that the reader, --set, the ROS names and the schema
// all iterate, over the field lists of core/fields.hpp.
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <clfnav/scenario/scenario.hpp>

namespace clfnav::scenario {

/// The fields of every part of a parameter section (robot: RobotParams and
/// AlipParams), in order.
template <class... P>
std::vector<FieldEntry> section_entries(P&... parts) {
  std::vector<FieldEntry> out;
  (
      [&] {
        for (FieldEntry& e : field_entries(parts)) out.push_back(std::move(e));
      }(),
      ...);
  return out;
}

/// The first validate() error of the parts of a section.
template <class... P>
ValidationError section_error(const P&... parts) {
  ValidationError error;
  ((error = error ? error : parts.validate()), ...);
  return error;
}

/// Calls f(name, title, parts...) for every parameter section of a scenario,
/// in the order of docs/scenario.md (system::RunParameters::for_each_section,
/// the one list of sections).
template <class S, class F>
void for_each_section(S& s, F&& f) {
  system::RunParameters::for_each_section(s, std::forward<F>(f));
}

inline std::string section_names() {
  std::string names;
  Scenario s;
  for_each_section(s, [&](std::string_view name, std::string_view, auto&...) {
    names += (names.empty() ? "" : ", ") + std::string(name);
  });
  return names;
}

}  // namespace clfnav::scenario
