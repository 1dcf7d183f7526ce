// Parameters by name: --set (apply_override), the field table of every
// section and the names the ROS node reads.
#include <algorithm>

#include <clfnav/io/image.hpp>
#include <clfnav/scenario/scenario.hpp>

#include "sections.hpp"

namespace clfnav::scenario {

using io::fail;

void apply_override(Scenario& s, std::string_view dotted_key, std::string_view value) {
  const std::size_t dot = dotted_key.find('.');
  const std::string_view section = dotted_key.substr(0, dot);
  const std::string_view key =
      dot == std::string_view::npos ? std::string_view{} : dotted_key.substr(dot + 1);
  bool found_section = false;
  for_each_section(s, [&](std::string_view name, std::string_view, auto&... parts) {
    if (name != section) return;
    found_section = true;
    const std::vector<FieldEntry> entries = section_entries(parts...);
    const auto it = std::find_if(entries.begin(), entries.end(),
                                 [&](const FieldEntry& e) { return e.key == key; });
    if (it == entries.end()) {
      fail(dotted_key,
           "unknown key '" + std::string(key) + "' in section '" + std::string(section) + "'");
    }
    try {
      it->set(value);
    } catch (const FieldValueError& e) {
      fail(dotted_key, e.what());
    }
  });
  if (!found_section) {
    fail(dotted_key,
         "unknown section '" + std::string(section) + "' (known: " + section_names() + ")");
  }
  if (section == "map" && key == "max_elevation") s.max_elevation_set = true;
  for_each_section(s, [&](std::string_view, std::string_view, auto&... parts) {
    if (const ValidationError e = section_error(parts...)) fail(dotted_key, *e);
  });
}

std::vector<std::pair<std::string, FieldEntry>> parameter_fields(Scenario& s) {
  std::vector<std::pair<std::string, FieldEntry>> out;
  for_each_section(s, [&](std::string_view name, std::string_view, auto&... parts) {
    for (FieldEntry& e : section_entries(parts...))
      out.emplace_back(std::string(name), std::move(e));
  });
  return out;
}

std::vector<std::string> parameter_names(char separator) {
  Scenario s;
  std::vector<std::string> names;
  for (const auto& [section, e] : parameter_fields(s)) names.push_back(section + separator + e.key);
  return names;
}

}  // namespace clfnav::scenario
