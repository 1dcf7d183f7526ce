#pragma once
// The parameter sections of a scenario (private to the scenario module): the
// one list of sections that the reader, --set, the ROS names and the schema
// all iterate, over the field lists of core/fields.hpp.
#include <string>
#include <string_view>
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
/// in the order of docs/scenario.md. The one list of sections: the reader,
/// --set, the ROS names and the docs all iterate it.
template <class S, class F>
void for_each_section(S& s, F&& f) {
  f("clf", "`clf` (paper Table I)", s.clf);
  f("robot", "`robot`", s.robot, s.alip);
  f("map", "`map`", s.map);
  f("planner", "`planner` (CLF-RRT*, paper Sec. IV)", s.planner);
  f("system", "`system` (the two loops, paper Sec. V)", s.system);
  f("reactive", "`reactive` (the 300 Hz loop, paper Sec. V-C)", s.reactive);
  f("global", "`global` (map memory, cost-to-go and recoveries; beyond the paper)", s.global);
  f("subgoal", "`subgoal` (the sub-goal finder's arc, paper Sec. V-B-3)", s.subgoal);
  f("branches", "`branches` (intersections of turn missions, paper Sec. VI-E)", s.branches);
  f("tracking", "`tracking` (the simulated perception of `movers`; beyond the paper)", s.tracking);
  f("track_filter",
    "`track_filter` (the moving obstacles' tracks smoothed for the planner; beyond the paper)",
    s.track_filter);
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
