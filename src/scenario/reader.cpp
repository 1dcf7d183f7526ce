// The scenario reader: YAML text to a Scenario, every key checked against
// the field lists, every error naming the file, line and key.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <map>

#include <yaml-cpp/yaml.h>

#include <clfnav/io/map_formats.hpp>
#include <clfnav/scenario/scenario.hpp>

#include "sections.hpp"

namespace clfnav::scenario {

using io::fail;
using io::parse_map_format;
using io::read_text_file;

std::string_view to_string(Mission m) noexcept {
  return choice_name(kMissionNames, m);
}

std::optional<Mission> parse_mission(std::string_view text) noexcept {
  return parse_choice(kMissionNames, text);
}

namespace {

/// Error raised while parsing one value; the caller adds file, line and key.
using ValueError = FieldValueError;

std::string scalar_text(const YAML::Node& node) {
  if (!node.IsScalar()) throw ValueError("expected a single value");
  return node.Scalar();
}

double as_real(const YAML::Node& node) {
  return parse_field_value<double>(scalar_text(node));
}

int as_int(const YAML::Node& node) {
  return parse_field_value<int>(scalar_text(node));
}

std::uint64_t as_seed(const YAML::Node& node) {
  const std::string text = scalar_text(node);
  std::uint64_t v = 0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size()) {
    throw ValueError("'" + text + "' is not a non-negative integer");
  }
  return v;
}

std::vector<double> as_reals(const YAML::Node& node, std::size_t count) {
  if (!node.IsSequence() || node.size() != count) {
    throw ValueError("expected a list of " + std::to_string(count) + " numbers");
  }
  std::vector<double> out;
  for (const auto& item : node) {
    const double v = as_real(item);
    if (!std::isfinite(v)) throw ValueError("values must be finite");
    out.push_back(v);
  }
  return out;
}

/// Parses one file, remembering where each key was for error messages.
class Parser {
 public:
  Parser(std::string_view name, std::string base_dir)
      : name_(name), base_dir_(std::move(base_dir)) {}

  [[noreturn]] void error(const YAML::Node& node, std::string_view key,
                          std::string_view problem) const {
    std::string where(name_);
    const YAML::Mark mark = node.Mark();
    if (mark.line >= 0) where += ":" + std::to_string(mark.line + 1);
    fail(where, std::string(key) + ": " + std::string(problem));
  }

  /// Runs f, turning a ValueError into an error at node.
  template <class F>
  void guarded(const YAML::Node& node, std::string_view key, F&& f) {
    try {
      f();
    } catch (const ValueError& e) {
      error(node, key, e.what());
    }
  }

  /// Applies a mapping of parameters to bindings; records where each was set.
  void apply_section(const YAML::Node& node, std::string_view section,
                     const std::vector<FieldEntry>& bindings) {
    if (!node.IsMap()) error(node, section, "expected a mapping of parameters");
    for (const auto& entry : node) {
      const std::string key = entry.first.Scalar();
      const auto it = std::find_if(bindings.begin(), bindings.end(),
                                   [&](const FieldEntry& b) { return b.key == key; });
      const std::string full = field_name(section, key);
      if (it == bindings.end()) {
        std::string known;
        for (const auto& b : bindings) known += (known.empty() ? "" : ", ") + b.key;
        error(entry.first, full, "unknown key (known: " + known + ")");
      }
      guarded(entry.second, full, [&] { it->set(scalar_text(entry.second)); });
      where_[full] = {full, entry.second};
    }
  }

  /// Turns a validate() message into an error at the key that set the field.
  void check(const ValidationError& e, std::string_view section_fallback,
             const YAML::Node& fallback) {
    if (!e) return;
    const std::string field = e->substr(0, e->find(' '));
    const auto it = where_.find(field);
    if (it != where_.end()) error(it->second.second, it->second.first, *e);
    error(fallback, section_fallback, *e);
  }

  std::string resolve(const std::string& path) const {
    std::filesystem::path p(path);
    if (p.is_relative() && !base_dir_.empty()) p = std::filesystem::path(base_dir_) / p;
    return p.lexically_normal().string();
  }

  std::string_view name() const { return name_; }

 private:
  std::string_view name_;
  std::string base_dir_;
  std::map<std::string, std::pair<std::string, YAML::Node>> where_;
};

void parse_world(Parser& parser, const YAML::Node& node, WorldSpec& world) {
  if (!node.IsMap()) parser.error(node, "world", "expected a mapping");
  const bool has_generator = static_cast<bool>(node["generator"]);
  const bool has_file = static_cast<bool>(node["file"]);
  if (has_generator == has_file)
    parser.error(node, "world", "give exactly one of 'generator' or 'file'");
  static const char* const kKeys[] = {"generator", "params", "resolution",   "seed",         "file",
                                      "format",    "origin", "height_scale", "height_offset"};
  for (const auto& entry : node) {
    const std::string key = entry.first.Scalar();
    if (std::find(std::begin(kKeys), std::end(kKeys), key) == std::end(kKeys)) {
      parser.error(entry.first, "world." + key, "unknown key");
    }
    const bool generator_only = key == "generator" || key == "params";
    const bool file_only = key == "file" || key == "format" || key == "origin" ||
                           key == "height_scale" || key == "height_offset";
    if ((generator_only && !has_generator) || (file_only && !has_file)) {
      parser.error(entry.first, "world." + key,
                   has_file ? "not used with a map file" : "not used with a generator");
    }
  }
  if (has_generator) {
    parser.guarded(node["generator"], "world.generator",
                   [&] { world.generator = scalar_text(node["generator"]); });
    const auto defaults = worlds::generator_defaults(world.generator);
    if (!defaults) {
      std::string known;
      for (auto n : worlds::generator_names())
        known += (known.empty() ? "" : ", ") + std::string(n);
      parser.error(node["generator"], "world.generator",
                   "unknown generator '" + world.generator + "' (known: " + known + ")");
    }
    world.generator_params = *defaults;
    if (node["params"]) {
      const std::vector<FieldEntry> b =
          std::visit([](auto& p) { return field_entries(p); }, world.generator_params);
      parser.apply_section(node["params"], "world.params", b);
      std::visit([&](const auto& p) { parser.check(p.validate(), "world.params", node["params"]); },
                 world.generator_params);
    }
  } else {
    parser.guarded(node["file"], "world.file",
                   [&] { world.file = parser.resolve(scalar_text(node["file"])); });
    if (node["format"]) {
      std::string text;
      parser.guarded(node["format"], "world.format", [&] { text = scalar_text(node["format"]); });
      const auto f = parse_map_format(text);
      if (!f)
        parser.error(node["format"], "world.format",
                     "'" + text + "' is not auto, ros, heightmap, movingai or csv");
      world.file_options.format = *f;
    }
    if (node["origin"]) {
      parser.guarded(node["origin"], "world.origin", [&] {
        const auto v = as_reals(node["origin"], 2);
        world.file_options.origin = {v[0], v[1]};
      });
    }
    for (const char* key : {"height_scale", "height_offset"}) {
      if (!node[key]) continue;
      double v = 0.0;
      parser.guarded(node[key], std::string("world.") + key, [&] { v = as_real(node[key]); });
      if (!std::isfinite(v)) parser.error(node[key], std::string("world.") + key, "must be finite");
      (std::string_view(key) == "height_scale" ? world.file_options.height_scale
                                               : world.file_options.height_offset) = v;
    }
  }
  if (node["resolution"]) {
    double r = 0.0;
    parser.guarded(node["resolution"], "world.resolution",
                   [&] { r = as_real(node["resolution"]); });
    world.common.resolution = r;
    world.file_options.resolution = r;
    if (has_generator) {
      parser.check(world.common.validate(), "world.resolution", node["resolution"]);
    } else if (!(r > 0.0 && r <= 100.0)) {
      parser.error(node["resolution"], "world.resolution", "must be in (0, 100]");
    }
  }
  if (node["seed"])
    parser.guarded(node["seed"], "world.seed", [&] { world.seed = as_seed(node["seed"]); });
}

}  // namespace

/// The `movers:` list (docs/scenario.md): each entry a mapping of radius,
/// speed, mode and waypoints, or (mode random) count and region.
void parse_movers(Parser& parser, const YAML::Node& node, std::vector<worlds::MoverSpec>& out) {
  if (!node.IsSequence())
    parser.error(node, "movers", "expected a list of movers ({radius, speed, mode, waypoints})");
  for (const auto& m : node) {
    if (!m.IsMap()) parser.error(m, "movers", "expected a mapping per mover");
    for (const auto& entry : m) {
      const std::string key = entry.first.Scalar();
      static const std::vector<std::string> known{"radius", "speed",      "mode",  "waypoints",
                                                  "count",  "start_time", "region"};
      if (std::find(known.begin(), known.end(), key) == known.end())
        parser.error(entry.first, "movers." + key,
                     "unknown key (known: radius, speed, mode, waypoints, count, start_time, "
                     "region)");
    }
    worlds::MoverSpec spec;
    if (m["radius"])
      parser.guarded(m["radius"], "movers.radius", [&] { spec.radius = as_real(m["radius"]); });
    if (m["speed"])
      parser.guarded(m["speed"], "movers.speed", [&] { spec.speed = as_real(m["speed"]); });
    if (m["start_time"])
      parser.guarded(m["start_time"], "movers.start_time",
                     [&] { spec.start_time = as_real(m["start_time"]); });
    if (m["mode"]) {
      std::string text;
      parser.guarded(m["mode"], "movers.mode", [&] { text = scalar_text(m["mode"]); });
      const auto mode = parse_choice(worlds::kMoverModeNames, text);
      if (!mode)
        parser.error(m["mode"], "movers.mode",
                     "'" + text + "' is not " + choice_list(worlds::kMoverModeNames));
      spec.mode = *mode;
    }
    if (m["waypoints"]) {
      const YAML::Node w = m["waypoints"];
      if (!w.IsSequence()) parser.error(w, "movers.waypoints", "expected a list of [x, y]");
      for (const auto& p : w) {
        parser.guarded(p, "movers.waypoints", [&] {
          const auto v = as_reals(p, 2);
          spec.waypoints.push_back({v[0], v[1]});
        });
      }
    }
    if (m["count"]) {
      int count = 0;
      parser.guarded(m["count"], "movers.count", [&] { count = as_int(m["count"]); });
      if (count < 1) parser.error(m["count"], "movers.count", "must be >= 1");
      spec.count = static_cast<std::size_t>(count);
    }
    if (m["region"]) {
      parser.guarded(m["region"], "movers.region", [&] {
        const auto v = as_reals(m["region"], 4);
        spec.region_min = {v[0], v[1]};
        spec.region_max = {v[2], v[3]};
      });
    }
    if (spec.mode != worlds::MoverMode::kRandom && (m["count"] || m["region"]))
      parser.error(m, "movers", "count and region are for mode random");
    if (spec.mode == worlds::MoverMode::kRandom && m["waypoints"])
      parser.error(m, "movers", "a random mover draws its own points: no waypoints");
    if (auto why = spec.validate()) parser.error(m, "movers", *why);
    out.push_back(std::move(spec));
  }
}

Scenario parse_scenario(std::string_view text, std::string_view name, const std::string& base_dir) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    fail(std::string(name) + ":" + std::to_string(e.mark.line + 1), "invalid YAML: " + e.msg);
  }
  Parser parser(name, base_dir);
  if (!root.IsMap()) parser.error(root, "scenario", "the file must be a mapping of keys");
  Scenario s;
  s.source = std::string(name);
  s.name = std::filesystem::path(std::string(name)).stem().string();
  std::vector<std::string> keys{"name",    "world",   "start", "goal",       "goals",
                                "problem", "mission", "seed",  "time_limit", "movers"};
  for_each_section(
      s, [&](std::string_view section, std::string_view, auto&...) { keys.emplace_back(section); });
  for (const auto& entry : root) {
    const std::string key = entry.first.Scalar();
    if (std::find(keys.begin(), keys.end(), key) == keys.end()) {
      std::string known;
      for (const auto& k : keys) known += (known.empty() ? "" : ", ") + k;
      parser.error(entry.first, key, "unknown key (known: " + known + ")");
    }
  }
  if (!root["world"]) parser.error(root, "world", "missing: every scenario needs a world");
  if (root["name"])
    parser.guarded(root["name"], "name", [&] { s.name = scalar_text(root["name"]); });
  parse_world(parser, root["world"], s.world);
  if (root["start"]) {
    parser.guarded(root["start"], "start", [&] {
      const auto v = as_reals(root["start"], 3);
      s.start = Pose2{v[0], v[1], v[2]};
    });
  }
  if (root["goal"] && root["goals"])
    parser.error(root["goals"], "goals", "give 'goal' or 'goals', not both");
  if (root["goal"]) {
    parser.guarded(root["goal"], "goal", [&] {
      const auto v = as_reals(root["goal"], 2);
      s.goals = {{v[0], v[1]}};
    });
  }
  if (root["goals"]) {
    const YAML::Node goals = root["goals"];
    if (!goals.IsSequence() || goals.size() == 0)
      parser.error(goals, "goals", "expected a non-empty list of [x, y]");
    for (const auto& g : goals) {
      parser.guarded(g, "goals", [&] {
        const auto v = as_reals(g, 2);
        s.goals.push_back({v[0], v[1]});
      });
    }
  }
  if (root["problem"]) {
    const YAML::Node p = root["problem"];
    if (!p.IsMap() || !p["scen"]) parser.error(p, "problem", "expected {scen: FILE, index: N}");
    for (const auto& entry : p) {
      const std::string key = entry.first.Scalar();
      if (key != "scen" && key != "index")
        parser.error(entry.first, "problem." + key, "unknown key");
    }
    ProblemSpec spec;
    parser.guarded(p["scen"], "problem.scen",
                   [&] { spec.scen = parser.resolve(scalar_text(p["scen"])); });
    if (p["index"]) {
      parser.guarded(p["index"], "problem.index", [&] { spec.index = as_int(p["index"]); });
      if (spec.index < 0) parser.error(p["index"], "problem.index", "must be >= 0");
    }
    if (s.start || !s.goals.empty())
      parser.error(p, "problem", "give a problem or start/goal, not both");
    s.problem = spec;
  }
  if (root["movers"]) parse_movers(parser, root["movers"], s.movers);
  if (root["mission"]) {
    std::string mission_text;
    parser.guarded(root["mission"], "mission",
                   [&] { mission_text = scalar_text(root["mission"]); });
    const auto m = parse_mission(mission_text);
    if (!m) {
      parser.error(root["mission"], "mission",
                   "'" + mission_text + "' is not " + choice_list(kMissionNames));
    }
    s.mission = *m;
  }
  if (root["seed"]) parser.guarded(root["seed"], "seed", [&] { s.seed = as_seed(root["seed"]); });
  if (root["time_limit"]) {
    double& limit = s.system.time_limit;
    parser.guarded(root["time_limit"], "time_limit", [&] { limit = as_real(root["time_limit"]); });
    if (!system::SystemParams::kTimeLimitRange.contains(limit))
      parser.error(root["time_limit"], "time_limit",
                   "must be " + system::SystemParams::kTimeLimitRange.requirement() + " s");
  }
  for_each_section(s, [&](std::string_view section, std::string_view, auto&... parts) {
    const YAML::Node node = root[std::string(section)];
    if (!node) return;
    parser.apply_section(node, section, section_entries(parts...));
    parser.check(section_error(parts...), section, node);
  });
  s.max_elevation_set = root["map"] && root["map"]["max_elevation"];
  return s;
}

Scenario load_scenario(const std::string& path) {
  const std::string text = read_text_file(path);
  return parse_scenario(text, path, std::filesystem::path(path).parent_path().string());
}

}  // namespace clfnav::scenario
