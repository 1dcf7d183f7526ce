// A scenario's world and run: the generator or map file, the start and
// goals (a Moving AI problem when given), and the system configuration.
#include <algorithm>
#include <cctype>
#include <filesystem>

#include <yaml-cpp/yaml.h>

#include <clfnav/io/map_formats.hpp>
#include <clfnav/scenario/scenario.hpp>

namespace clfnav::scenario {

using namespace clfnav::io;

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
  static_cast<system::RunParameters&>(config) = s;
  config.map = world.map_params;
  config.movers = s.movers;
  return config;
}

namespace {
/// A file a scenario names must exist: otherwise an error that names the
/// scenario, its @p key and where the path led (relative paths are the
/// scenario folder's), e.g. a real-map scenario installed without its data.
void require_file(const Scenario& s, std::string_view key, const std::string& path) {
  std::error_code error;
  if (std::filesystem::is_regular_file(path, error)) return;
  fail(s.source, std::string(key) + ": no file at " + path +
                     " (a relative path is read from the scenario's folder)");
}
}  // namespace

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
    require_file(s, "world.file", s.world.file);
    out.map = load_map_file(s.world.file, s.world.file_options);
  }
  if (s.problem) {
    require_file(s, "problem.scen", s.problem->scen);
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

}  // namespace clfnav::scenario
