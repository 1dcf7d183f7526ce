#pragma once
/// @file
/// Scenario files (the scenario module, on top of io's file formats): one
/// YAML file describes a run (the world, the start, the
/// goals, the mission, parameter overrides and the seed). The schema, with
/// every parameter's unit and default, is docs/scenario.md, generated from the
/// same field tables that parse the files (scenario_schema_markdown()).

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include <clfnav/clf/clf.hpp>
#include <clfnav/core/fields.hpp>
#include <clfnav/core/pose.hpp>
#include <clfnav/core/robot.hpp>
#include <clfnav/io/map_formats.hpp>
#include <clfnav/map/local_map.hpp>
#include <clfnav/planning/params.hpp>
#include <clfnav/reactive/controller.hpp>
#include <clfnav/sim/alip.hpp>
#include <clfnav/system/config.hpp>
#include <clfnav/worlds/worlds.hpp>

namespace clfnav::scenario {

using io::MapFileOptions;

/// What the robot is asked to do.
enum class Mission {
  kGoToGoal,       ///< reach the single goal.
  kWaypoints,      ///< reach each goal in order.
  kTurnLeft,       ///< turn left at every intersection (until the goal, if any, or the time limit).
  kTurnRight,      ///< turn right at every intersection.
  kReturnToStart,  ///< reach each goal in order, then come back to the start.
};

/// YAML names of Mission.
inline constexpr std::array<Choice<Mission>, 5> kMissionNames{
    {{"go_to_goal", Mission::kGoToGoal},
     {"waypoints", Mission::kWaypoints},
     {"turn_left", Mission::kTurnLeft},
     {"turn_right", Mission::kTurnRight},
     {"return_to_start", Mission::kReturnToStart}}};

/// "go_to_goal", "waypoints", "turn_left", "turn_right", "return_to_start".
[[nodiscard]] std::string_view to_string(Mission m) noexcept;
[[nodiscard]] std::optional<Mission> parse_mission(std::string_view text) noexcept;

/// The parameters of one generator (the registry of worlds::GeneratorParams).
using GeneratorParams = worlds::GeneratorParams;

/// Where the world comes from: a generator or a map file.
struct WorldSpec {
  std::string generator;              ///< generator name, or empty for a file.
  GeneratorParams generator_params;   ///< parameters of that generator.
  worlds::CommonParams common;        ///< resolution of generated worlds.
  std::string file;                   ///< map file (resolved against the scenario's folder).
  MapFileOptions file_options;        ///< format, resolution, origin, height scale/offset.
  std::optional<std::uint64_t> seed;  ///< world seed (default: the scenario seed).
};

/// A Moving AI problem picked from a .scen file as start and goal.
struct ProblemSpec {
  std::string scen;  ///< .scen path (resolved against the scenario's folder).
  int index{0};      ///< 0-based line of the problem, after the version line.
};

/// A parsed scenario file: its world, mission and seed, and every module's
/// parameters (system::RunParameters, whose sections are the file's).
struct Scenario : system::RunParameters {
  std::string name;    ///< "name" key, else the file stem.
  std::string source;  ///< file the scenario came from.
  WorldSpec world;
  std::optional<Pose2> start;  ///< when absent, the generator's or the problem's.
  std::vector<Vec2> goals;     ///< when empty, the generator's or the problem's.
  std::optional<ProblemSpec> problem;
  Mission mission{Mission::kGoToGoal};
  std::uint64_t seed{1};                  ///< drives every random choice of the run.
  std::vector<worlds::MoverSpec> movers;  ///< the `movers:` list (worlds/movers.hpp).
  bool max_elevation_set{false};          ///< map.max_elevation given explicitly.
};

/// Parses scenario YAML @p text; @p name names it in errors and
/// @p base_dir resolves relative paths. Unknown keys and out-of-range values
/// throw FormatError "<name>:<line>: <key>: <problem>".
[[nodiscard]] Scenario parse_scenario(std::string_view text, std::string_view name,
                                      const std::string& base_dir);
/// Reads and parses a scenario file.
[[nodiscard]] Scenario load_scenario(const std::string& path);

/// Sets one parameter "section.key" (e.g. "clf.alpha", "planner.kappa"), or
/// "world.params.KEY" of the scenario's world generator (e.g.
/// "world.params.corridor"), from text, as the CLI's --set does; throws
/// FormatError naming the key.
void apply_override(Scenario& scenario, std::string_view dotted_key, std::string_view value);

/// Every parameter of @p s as (section, its field bound to @p s), in the
/// order of docs/scenario.md; @p s must outlive the entries.
[[nodiscard]] std::vector<std::pair<std::string, FieldEntry>> parameter_fields(Scenario& s);

/// The name of every parameter a scenario, `--set` or a ROS node sets:
/// "section<separator>key" ("planner.kappa"; the ROS node's private parameters
/// are "~planner/kappa", separator '/'), in the order of docs/scenario.md.
[[nodiscard]] std::vector<std::string> parameter_names(char separator = '.');

/// A scenario's world, ready to run.
struct LoadedWorld {
  map::GridMap map;
  Pose2 start;
  std::vector<Vec2> goals;
  /// the scenario's, with the world's recommended obstacle height applied.
  map::LocalMapParams map_params;
};

/// The system configuration of @p s on @p world (which must outlive it:
/// config.world points at world.map). Throws FormatError when a turn
/// mission has no checkpoint goals.
[[nodiscard]] system::SimConfig make_sim_config(const Scenario& s, const LoadedWorld& world,
                                                std::uint64_t seed);

/// Generates or loads the world and resolves start and goals. Throws
/// FormatError when the start or a goal is missing, non-finite or outside the
/// map, or the mission needs goals it does not have.
[[nodiscard]] LoadedWorld load_world(const Scenario& scenario);

/// Any input that holds a map: a scenario, a ROS map YAML, a Moving AI map,
/// a heightmap or a CSV grid, loaded.
struct MapInput {
  std::string kind;  ///< "scenario", "ros", "movingai", "heightmap" or "csv".
  map::GridMap map;
  std::optional<Pose2> start;      ///< scenarios only.
  std::vector<Vec2> goals;         ///< scenarios only.
  map::LocalMapParams map_params;  ///< the scenario's, else defaults.
};

/// Loads @p path: .yaml/.yml files holding a `world` key are scenarios, those
/// with an `image` key ROS maps; other files go by extension with @p options.
[[nodiscard]] MapInput load_map_input(const std::string& path, const MapFileOptions& options);

/// The Markdown reference of every scenario key, unit and default.
[[nodiscard]] std::string scenario_schema_markdown();

}  // namespace clfnav::scenario
