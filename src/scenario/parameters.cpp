// Parameters by name: --set (apply_override), the field table of every
// section and the names the ROS node reads.
#include <algorithm>
#include <variant>

#include <clfnav/io/image.hpp>
#include <clfnav/scenario/scenario.hpp>

#include "sections.hpp"

namespace clfnav::scenario {

using io::fail;

namespace {

/// Sets the field @p key of the scenario's world generator ("world.params.KEY").
void apply_generator_override(Scenario& s, std::string_view dotted_key, std::string_view key,
                              std::string_view value) {
  if (s.world.generator.empty()) {
    fail(dotted_key, "the scenario's world is a map file, it has no generator parameters");
  }
  std::visit(
      [&](auto& params) {
        const std::vector<FieldEntry> entries = field_entries(params);
        const auto it = std::find_if(entries.begin(), entries.end(),
                                     [&](const FieldEntry& e) { return e.key == key; });
        if (it == entries.end()) {
          fail(dotted_key,
               "unknown key '" + std::string(key) + "' of generator '" + s.world.generator + "'");
        }
        try {
          it->set(value);
        } catch (const FieldValueError& e) {
          fail(dotted_key, e.what());
        }
        if (const ValidationError e = params.validate()) fail(dotted_key, *e);
      },
      s.world.generator_params);
}

}  // namespace

void apply_override(Scenario& s, std::string_view dotted_key, std::string_view value) {
  constexpr std::string_view kGenerator = "world.params.";
  if (dotted_key.substr(0, kGenerator.size()) == kGenerator) {
    apply_generator_override(s, dotted_key, dotted_key.substr(kGenerator.size()), value);
    return;
  }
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
    fail(dotted_key, "unknown section '" + std::string(section) + "' (known: " + section_names() +
                         ", and world.params.KEY)");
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
