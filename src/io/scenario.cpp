#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include <clfnav/io/scenario.hpp>

namespace clfnav::io {

std::string_view to_string(Mission m) noexcept {
  switch (m) {
    case Mission::kGoToGoal:
      return "go_to_goal";
    case Mission::kWaypoints:
      return "waypoints";
    case Mission::kTurnLeft:
      return "turn_left";
    case Mission::kTurnRight:
      return "turn_right";
    case Mission::kReturnToStart:
      return "return_to_start";
  }
  return "unknown";
}

std::optional<Mission> parse_mission(std::string_view text) noexcept {
  for (Mission m : {Mission::kGoToGoal, Mission::kWaypoints, Mission::kTurnLeft,
                    Mission::kTurnRight, Mission::kReturnToStart}) {
    if (to_string(m) == text) return m;
  }
  return std::nullopt;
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
}

std::string section_names() {
  std::string names;
  Scenario s;
  for_each_section(s, [&](std::string_view name, std::string_view, auto&...) {
    names += (names.empty() ? "" : ", ") + std::string(name);
  });
  return names;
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
  std::vector<std::string> keys{"name",    "world",   "start", "goal",      "goals",
                                "problem", "mission", "seed",  "time_limit"};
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
  if (root["mission"]) {
    std::string mission_text;
    parser.guarded(root["mission"], "mission",
                   [&] { mission_text = scalar_text(root["mission"]); });
    const auto m = parse_mission(mission_text);
    if (!m) {
      parser.error(root["mission"], "mission",
                   "'" + mission_text +
                       "' is not go_to_goal, waypoints, turn_left, turn_right or return_to_start");
    }
    s.mission = *m;
  }
  if (root["seed"]) parser.guarded(root["seed"], "seed", [&] { s.seed = as_seed(root["seed"]); });
  if (root["time_limit"]) {
    parser.guarded(root["time_limit"], "time_limit",
                   [&] { s.time_limit = as_real(root["time_limit"]); });
    if (!(s.time_limit > 0.0 && s.time_limit <= 1e6))
      parser.error(root["time_limit"], "time_limit", "must be in (0, 1e6] s");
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
    } catch (const ValueError& e) {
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

system::SimConfig make_sim_config(const Scenario& s, const LoadedWorld& world, std::uint64_t seed) {
  system::SimConfig config;
  config.world = &world.map;
  config.start = world.start;
  config.goals = world.goals;
  config.return_to_start = s.mission == Mission::kReturnToStart;
  if (s.mission == Mission::kTurnLeft || s.mission == Mission::kTurnRight) {
    config.turning =
        s.mission == Mission::kTurnLeft ? system::Turning::kLeft : system::Turning::kRight;
    if (world.goals.empty()) {
      fail(s.source, "mission " + std::string(to_string(s.mission)) +
                         " needs checkpoint goals (goal or goals) to know when it is complete");
    }
  }
  config.seed = seed;
  config.clf = s.clf;
  config.robot = s.robot;
  config.alip = s.alip;
  config.map = world.map_params;
  config.planner = s.planner;
  config.system = s.system;
  config.system.time_limit = s.time_limit;
  config.reactive = s.reactive;
  config.global = s.global;
  config.subgoal = s.subgoal;
  config.branches = s.branches;
  return config;
}

LoadedWorld load_world(const Scenario& s) {
  const std::uint64_t seed = s.world.seed.value_or(s.seed);
  LoadedWorld out{map::GridMap({0.05, {0, 0}, 1, 1}), {}, {}, s.map};
  std::optional<Pose2> start = s.start;
  std::vector<Vec2> goals = s.goals;
  if (!s.world.generator.empty()) {
    worlds::World w = worlds::generate(s.world.generator_params, s.world.common, seed);
    if (!start) start = w.start;
    if (goals.empty()) goals = w.goals;
    if (!s.max_elevation_set) out.map_params.terrain.max_elevation = w.recommended_max_elevation;
    out.map = std::move(w.map);
  } else {
    out.map = load_map_file(s.world.file, s.world.file_options);
  }
  if (s.problem) {
    const auto problems = parse_movingai_scen(read_text_file(s.problem->scen), s.problem->scen);
    if (static_cast<std::size_t>(s.problem->index) >= problems.size()) {
      fail(s.source, "problem.index " + std::to_string(s.problem->index) + " is past the last of " +
                         std::to_string(problems.size()) + " problems in " + s.problem->scen);
    }
    const MovingAiProblem& p = problems[static_cast<std::size_t>(s.problem->index)];
    const map::GridGeometry& g = out.map.geometry();
    if (p.map_width != g.width || p.map_height != g.height) {
      fail(s.source, "problem is for a " + std::to_string(p.map_width) + " x " +
                         std::to_string(p.map_height) + " map, the world is " +
                         std::to_string(g.width) + " x " + std::to_string(g.height));
    }
    const Vec2 a = movingai_cell_center(p.start_x, p.start_y, p.map_height, g.resolution, g.origin);
    const Vec2 b = movingai_cell_center(p.goal_x, p.goal_y, p.map_height, g.resolution, g.origin);
    start = Pose2{a.x, a.y, std::atan2(b.y - a.y, b.x - a.x)};
    goals = {b};
  }
  if (!start) fail(s.source, "start: missing (a map-file world needs 'start' or 'problem')");
  if (!start->is_finite()) fail(s.source, "start: must be finite");
  if (!out.map.geometry().contains(start->position()))
    fail(s.source, "start: lies outside the map");
  const bool needs_goal = s.mission != Mission::kTurnLeft && s.mission != Mission::kTurnRight;
  if (needs_goal && goals.empty())
    fail(s.source, "goal: missing (mission " + std::string(to_string(s.mission)) + " needs one)");
  if (s.mission == Mission::kGoToGoal && goals.size() > 1) {
    fail(s.source, "goals: mission go_to_goal takes one goal, found " +
                       std::to_string(goals.size()) + " (use waypoints)");
  }
  for (const Vec2& g : goals) {
    if (!g.is_finite()) fail(s.source, "goal: must be finite");
  }
  out.start = *start;
  out.goals = std::move(goals);
  return out;
}

MapInput load_map_input(const std::string& path, const MapFileOptions& options) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".yaml" || ext == ".yml") {
    const std::string text = read_text_file(path);
    YAML::Node root;
    try {
      root = YAML::Load(text);
    } catch (const YAML::Exception& e) {
      fail(path + ":" + std::to_string(e.mark.line + 1), "invalid YAML: " + e.msg);
    }
    if (root.IsMap() && root["world"]) {
      const Scenario s =
          parse_scenario(text, path, std::filesystem::path(path).parent_path().string());
      LoadedWorld w = load_world(s);
      return {"scenario", std::move(w.map), w.start, std::move(w.goals), w.map_params};
    }
    if (root.IsMap() && root["image"]) return {"ros", load_ros_map(path), std::nullopt, {}, {}};
    fail(path, "a YAML input must be a scenario (with 'world') or a ROS map (with 'image')");
  }
  MapFileOptions o = options;
  if (o.format == MapFormat::kAuto) {
    if (ext == ".map")
      o.format = MapFormat::kMovingAi;
    else if (ext == ".csv")
      o.format = MapFormat::kCsv;
    else if (ext == ".png" || ext == ".pgm")
      o.format = MapFormat::kHeightmap;
  }
  const char* kind = o.format == MapFormat::kMovingAi ? "movingai"
                     : o.format == MapFormat::kCsv    ? "csv"
                     : o.format == MapFormat::kRos    ? "ros"
                                                      : "heightmap";
  return {kind, load_map_file(path, o), std::nullopt, {}, {}};
}

std::string scenario_schema_markdown() {
  std::ostringstream md;
  md << "# Scenario files\n\n"
        "<!-- Generated by `clfnav schema` from the field tables that parse the files; "
        "a test keeps this page identical to its output. -->\n\n"
        "A scenario is one YAML file describing a run. Relative paths are resolved against the\n"
        "scenario file's folder. Unknown keys and out-of-range values are errors that name the\n"
        "key and its line. Units are SI; angles in radians.\n\n"
        "## Top-level keys\n\n"
        "| key | type | default | meaning |\n| --- | --- | --- | --- |\n"
        "| `name` | text | file stem | name shown in reports |\n"
        "| `world` | mapping | required | the world: a generator or a map file (below) |\n"
        "| `start` | [x, y, theta] | generator's | start pose [m, m, rad] |\n"
        "| `goal` | [x, y] | generator's | the goal position [m] |\n"
        "| `goals` | [[x, y], ...] | generator's | goals in order (waypoints, loops) |\n"
        "| `problem` | {scen: FILE, index: N} | none | start and goal from a Moving AI .scen line "
        "(0-based) |\n"
        "| `mission` | text | go_to_goal | go_to_goal, waypoints, turn_left, turn_right, "
        "return_to_start |\n"
        "| `seed` | integer | 1 | seed of every random choice of the run |\n"
        "| `time_limit` | number | 600 | simulated-time limit of a run [s], (0, 1e6] |\n"
     << "| ";
  {
    Scenario sections;
    bool first_section = true;
    for_each_section(sections, [&](std::string_view name, std::string_view, auto&...) {
      md << (first_section ? "`" : ", `") << name << '`';
      first_section = false;
    });
  }
  md << " | mapping | defaults | parameter overrides (below) |\n\n"
        "## `world`\n\n"
        "Either `generator` (one of ";
  bool first = true;
  for (auto n : worlds::generator_names()) {
    md << (first ? "" : ", ") << '`' << n << '`';
    first = false;
  }
  md << ") with optional `params`, `resolution` [m/cell] (default 0.05, [0.01, 1]) and `seed`\n"
        "(default: the scenario seed); or `file` with optional `format` (auto, ros, heightmap, "
        "movingai,\n"
        "csv; auto picks by extension), `resolution` [m/cell] (heightmap, movingai, csv; default "
        "0.05),\n"
        "`origin` [x, y] of the lower-left corner [m] (default [0, 0]), `height_scale` [m] "
        "(elevation of\n"
        "the brightest heightmap value above `height_offset`, default 1) and `height_offset` [m]\n"
        "(default 0). ROS maps take resolution and origin from their own YAML.\n\n"
        "Indoor generators recommend an obstacle height (`map.max_elevation`) that makes their "
        "boxes\n"
        "and walls obstacles as a whole; it applies unless the scenario sets "
        "`map.max_elevation`.\n\n";
  const auto table = [&](const std::string& title, const std::vector<FieldEntry>& entries) {
    md << "### " << title
       << "\n\n| key | unit | default | range | meaning |\n| --- | --- | --- | --- | --- |\n";
    for (const FieldEntry& e : entries) {
      md << "| `" << e.key << "` | " << e.unit << " | " << e.default_text << " | " << e.range
         << " | " << e.doc << " |\n";
    }
    md << "\n";
  };
  for (auto n : worlds::generator_names()) {
    worlds::GeneratorParams p = *worlds::generator_defaults(n);
    table("`world.params` for `" + std::string(n) + "`",
          std::visit([](auto& q) { return field_entries(q); }, p));
  }
  md << "## Parameter sections\n\n";
  Scenario s;
  for_each_section(s, [&](std::string_view, std::string_view title, auto&... parts) {
    table(std::string(title), section_entries(parts...));
  });
  return md.str();
}

}  // namespace clfnav::io
