#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>

#include <gtest/gtest.h>

#include <clfnav/scenario/scenario.hpp>
#include <clfnav/system/lockstep.hpp>
#include <clfnav/system/run_record.hpp>

namespace clfnav::scenario {
namespace {

using io::FormatError;

const std::string kSource = CLFNAV_SOURCE_DIR;
const std::string kShared = CLFNAV_SHARED_DATA_DIR;

std::string error_of(std::string_view yaml) {
  try {
    (void)parse_scenario(yaml, "s.yaml", "");
  } catch (const FormatError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a FormatError for:\n" << yaml;
  return {};
}

TEST(Scenario, ParsesEverySection) {
  const Scenario s = parse_scenario(R"(
name: demo
world:
  generator: indoor_lab
  resolution: 0.1
  params: {boxes: 5, holes: 2}
  seed: 9
start: [1.5, 1.5, 0.3]
goals: [[5, 5], [8, 2]]
mission: waypoints
seed: 4
time_limit: 120
clf: {alpha: 20, beta: 1.5}
robot: {footprint_radius: 0.3, step_duration: 0.4}
map: {side: 10, glass_wall_cleanup: true, max_slope: 0.8}
)",
                                    "demo.yaml", "");
  EXPECT_EQ(s.name, "demo");
  EXPECT_EQ(s.world.generator, "indoor_lab");
  EXPECT_EQ(s.world.common.resolution, 0.1);
  EXPECT_EQ(std::get<worlds::IndoorParams>(s.world.generator_params).boxes, 5);
  EXPECT_EQ(s.world.seed, 9u);
  EXPECT_EQ(*s.start, (Pose2{1.5, 1.5, 0.3}));
  ASSERT_EQ(s.goals.size(), 2u);
  EXPECT_EQ(s.mission, Mission::kWaypoints);
  EXPECT_EQ(s.seed, 4u);
  EXPECT_EQ(s.system.time_limit, 120.0);
  EXPECT_EQ(s.clf.alpha, 20.0);
  EXPECT_EQ(s.clf.beta, 1.5);
  EXPECT_EQ(s.clf.gamma, 1.0);  // untouched default
  EXPECT_EQ(s.robot.footprint_radius, 0.3);
  EXPECT_EQ(s.alip.step_duration, 0.4);
  EXPECT_EQ(s.map.side, 10.0);
  EXPECT_TRUE(s.map.glass_wall_cleanup);
  EXPECT_EQ(s.map.terrain.max_slope, 0.8);
  const LoadedWorld w = load_world(s);
  EXPECT_EQ(w.map.geometry().resolution, 0.1);
  EXPECT_EQ(w.goals.size(), 2u);
  EXPECT_EQ(w.map_params.terrain.max_elevation, 0.25);  // the indoor world's recommendation
}

TEST(Scenario, ErrorsNameTheKeyAndLine) {
  EXPECT_NE(
      error_of("world: {generator: wave_field}\nspeed: 3\n").find("s.yaml:2: speed: unknown key"),
      std::string::npos);
  EXPECT_NE(error_of("world: {generator: wave_field}\nclf:\n  alpha: -1\n")
                .find("s.yaml:3: clf.alpha: clf.alpha = -1 is invalid"),
            std::string::npos);
  EXPECT_NE(error_of("world: {generator: wave_field}\nclf:\n  alfa: 2\n")
                .find("s.yaml:3: clf.alfa: unknown key (known: alpha"),
            std::string::npos);
  EXPECT_NE(error_of("world: {generator: wave_field}\nmap:\n  side: abc\n")
                .find("s.yaml:3: map.side: 'abc' is not a number"),
            std::string::npos);
  EXPECT_NE(error_of("world: {generator: wave_field}\nmap:\n  side: 150\n")
                .find("s.yaml:3: map.side: map.side = 150"),
            std::string::npos);
  EXPECT_NE(error_of("world: {generator: wave_field}\nrobot:\n  step_duration: 0.2\n  "
                     "step_time_jitter: 0.15\n")
                .find("s.yaml:4: robot.step_time_jitter"),
            std::string::npos);
  EXPECT_NE(error_of("world:\n  generator: wave_field\n  params: {amplitude: -2}\n")
                .find("s.yaml:3: world.params.amplitude: world.params.amplitude = -2"),
            std::string::npos);
  EXPECT_NE(
      error_of("world: {generator: lava}\n").find("unknown generator 'lava' (known: wave_field"),
      std::string::npos);
  EXPECT_NE(error_of("world: {generator: wave_field, file: a.map}\n").find("exactly one of"),
            std::string::npos);
  EXPECT_NE(error_of("world: {file: a.map, params: {x: 1}}\n")
                .find("world.params: not used with a map file"),
            std::string::npos);
  EXPECT_NE(error_of("seed: 3\n").find("world: missing"), std::string::npos);
  EXPECT_NE(error_of("world: {generator: wave_field}\nstart: [1, 2]\n")
                .find("s.yaml:2: start: expected a list of 3 numbers"),
            std::string::npos);
  EXPECT_NE(error_of("world: {generator: wave_field}\nstart: [1, 2, .nan]\n").find("start"),
            std::string::npos);
  EXPECT_NE(error_of("world: {generator: wave_field}\nmission: dance\n")
                .find("mission: 'dance' is not go_to_goal"),
            std::string::npos);
  EXPECT_NE(error_of("world: {generator: wave_field}\nseed: -1\n")
                .find("seed: '-1' is not a non-negative integer"),
            std::string::npos);
  EXPECT_NE(error_of("world: {generator: wave_field}\ntime_limit: 0\n")
                .find("time_limit: must be in (0, 1e+06]"),
            std::string::npos);
  EXPECT_NE(error_of("world: {generator: wave_field\n").find("invalid YAML"), std::string::npos);
  EXPECT_NE(error_of("- 1\n- 2\n").find("must be a mapping"), std::string::npos);
  EXPECT_NE(
      error_of("world: {generator: wave_field}\ngoal: [1, 1]\ngoals: [[2, 2]]\n").find("not both"),
      std::string::npos);
}

/// The FormatError message of @p f(), or empty when it throws none.
template <class F>
std::string format_error(F&& f) {
  try {
    f();
  } catch (const FormatError& e) {
    return e.what();
  }
  return "";
}

TEST(Scenario, LoadWorldChecksStartGoalAndMission) {
  const auto load_error = [](std::string_view yaml) {
    return format_error([&] { (void)load_world(parse_scenario(yaml, "w.yaml", "")); });
  };
  EXPECT_NE(load_error("world: {generator: wave_field}\nstart: [100, 0, 0]\n")
                .find("start: lies outside the map"),
            std::string::npos);
  EXPECT_NE(load_error("world: {generator: wave_field}\ngoals: [[1, 1], [2, 2]]\n")
                .find("go_to_goal takes one goal"),
            std::string::npos);
  // A missing map file: the error names the scenario, the key and the path.
  EXPECT_NE(load_error("world: {file: nowhere.csv}\nstart: [0, 0, 0]\n")
                .find("w.yaml: world.file: no file at nowhere.csv"),
            std::string::npos);
  const auto load_in = [](std::string_view yaml, const std::string& dir) {
    return format_error([&] { (void)load_world(parse_scenario(yaml, dir + "/w.yaml", dir)); });
  };
  // Relative paths are the scenario folder's, wherever the program runs.
  EXPECT_NE(load_in("world: {file: maps/none.yaml}\nstart: [0, 0, 0]\n", "/some/where")
                .find("no file at /some/where/maps/none.yaml"),
            std::string::npos);
  EXPECT_EQ(load_in("world: {file: maps/open_hall.yaml}\nstart: [2, 12, 0]\ngoal: [33, 16]\n",
                    CLFNAV_SOURCE_DIR "/scenarios"),
            "");
  EXPECT_EQ(load_error("world: {generator: plus_corridors}\nmission: turn_left\n"), "");
}

TEST(Scenario, OverridesUseTheSameTables) {
  Scenario s = parse_scenario("world: {generator: wave_field}\n", "o.yaml", "");
  apply_override(s, "clf.alpha", "42");
  apply_override(s, "map.glass_wall_cleanup", "true");
  apply_override(s, "robot.max_yaw_rate", "1.5");
  EXPECT_EQ(s.clf.alpha, 42.0);
  EXPECT_TRUE(s.map.glass_wall_cleanup);
  EXPECT_EQ(s.robot.max_yaw_rate, 1.5);
  EXPECT_THROW(apply_override(s, "clf.alpha", "-3"), FormatError);
  EXPECT_THROW(apply_override(s, "clf.omega", "1"), FormatError);
  EXPECT_THROW(apply_override(s, "planet.alpha", "1"), FormatError);
}

// The sub-goal finder's and the branch detection's parameters reach the run
// from YAML and from --set, with their validation.
TEST(Scenario, SubgoalAndBranchSectionsReachTheRun) {
  Scenario s = parse_scenario(R"(
world: {generator: plus_corridors}
start: [1.5, 10, 0]
goal: [10, 17]
mission: turn_left
subgoal: {radius: 2.5, hysteresis: 0.3}
branches: {min_width: 0.5, link_distance: 0.3}
)",
                              "sections.yaml", "");
  EXPECT_EQ(s.subgoal.radius, 2.5);
  EXPECT_EQ(s.subgoal.hysteresis, 0.3);
  EXPECT_EQ(s.subgoal.step, mission::SubgoalParams{}.step);  // untouched default
  EXPECT_EQ(s.branches.min_width, 0.5);
  apply_override(s, "branches.radius", "1.5");
  apply_override(s, "subgoal.margin", "0.2");
  const LoadedWorld w = load_world(s);
  const system::SimConfig c = make_sim_config(s, w, 1);
  EXPECT_EQ(c.subgoal.radius, 2.5);
  EXPECT_EQ(c.subgoal.margin, 0.2);
  EXPECT_EQ(c.branches.radius, 1.5);
  EXPECT_EQ(c.branches.link_distance, 0.3);
  try {
    apply_override(s, "branches.min_width", "-1");
    ADD_FAILURE() << "no error";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("branches.min_width = -1"), std::string::npos) << e.what();
  }
  EXPECT_THROW((void)parse_scenario("subgoal: {radius: 0}\n", "bad.yaml", ""), FormatError);
}

TEST(Scenario, EveryShippedScenarioLoads) {
  std::size_t count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kSource + "/scenarios")) {
    if (entry.path().extension() != ".yaml") continue;
    const Scenario s = load_scenario(entry.path().string());
    if (!s.world.file.empty() && !std::filesystem::exists(s.world.file)) {
      std::cout << "skipping " << entry.path() << ": " << s.world.file << " not present\n";
      continue;
    }
    const LoadedWorld w = load_world(s);
    EXPECT_TRUE(w.map.geometry().contains(w.start.position())) << entry.path();
    ++count;
  }
  EXPECT_GE(count, 11u);
}

TEST(Scenario, RealMovingAiProblemGivesStartAndGoal) {
  if (!std::filesystem::exists(kShared + "/movingai/Berlin_0_256.map"))
    GTEST_SKIP() << "no shared data";
  const Scenario s = load_scenario(kSource + "/scenarios/berlin_street.yaml");
  const LoadedWorld w = load_world(s);
  ASSERT_EQ(w.goals.size(), 1u);
  // Start and goal are cell centres of passable cells.
  const map::LayerId o = w.map.layer_id("obstacle");
  EXPECT_EQ(w.map.at(o, w.map.geometry().cell_of(w.start.position())), 0.0f);
  EXPECT_EQ(w.map.at(o, w.map.geometry().cell_of(w.goals[0])), 0.0f);
}

TEST(Scenario, DocsAreTheGeneratedSchema) {
  std::ifstream file(kSource + "/docs/scenario.md");
  ASSERT_TRUE(file) << "docs/scenario.md missing: run `clfnav schema > docs/scenario.md`";
  std::stringstream text;
  text << file.rdbuf();
  EXPECT_EQ(text.str(), scenario_schema_markdown())
      << "docs/scenario.md is stale: run `build/apps/clfnav schema > docs/scenario.md`";
}

TEST(MapInput, DetectsScenarioAndRosYaml) {
  const MapInput in = load_map_input(kSource + "/scenarios/wave_field.yaml", {});
  EXPECT_EQ(in.kind, "scenario");
  EXPECT_TRUE(in.start.has_value());
  if (std::filesystem::exists(kShared + "/ros_maps/turtlebot3_world.yaml")) {
    EXPECT_EQ(load_map_input(kShared + "/ros_maps/turtlebot3_world.yaml", {}).kind, "ros");
  }
  const std::string bad = ::testing::TempDir() + "/neither.yaml";
  std::ofstream(bad) << "hello: 1\n";
  EXPECT_THROW((void)load_map_input(bad, {}), FormatError);
}

// Issue 12, item 4: in an open hall every ring candidate is free, which once
// gave no branch at all and ended the turn mission in the hall; the
// checkpoint now guides across it, and the robot turns left at the T beyond.
TEST(Scenario, TheTurnMissionCrossesAnOpenHall) {
  const Scenario s = load_scenario(kSource + "/scenarios/open_hall_turn_left.yaml");
  const LoadedWorld w = load_world(s);
  for (std::uint64_t seed : {51u, 52u}) {
    const system::SimResult r = system::run_lockstep(make_sim_config(s, w, seed));
    EXPECT_EQ(r.status, system::RunStatus::kCompleted) << "seed " << seed << ": " << r.reason;
    EXPECT_EQ(r.collisions, 0u) << "seed " << seed;
    ASSERT_FALSE(r.turns.empty()) << "seed " << seed;
    // The decision at the T (33, 12), up the left branch.
    EXPECT_GT(r.turns.back().x, 31.0) << "seed " << seed;
    EXPECT_GT(r.trajectory.back().pose.y, 14.0) << "seed " << seed;
  }
}

// Issue 19's noise profile on the spiral maze's turn mission. Seed 37 cut
// the corner at the innermost ring's entrance, the last metre's chord
// pointed back the way it came, the corner's outer pocket showed as a third
// branch, and "left" of the chord was the corridor it came from: it walked
// back 30 m and stood between two sub-goals until the no-progress watchdog
// ended it. The decision now takes the approach from where the walked path
// crosses the branch ring (PlanningCycle::approach_direction).
TEST(Scenario, TheTurnMissionWalksTheSpiralUnderNoise) {
  Scenario s = load_scenario(kSource + "/scenarios/spiral_maze.yaml");
  apply_override(s, "robot.foot_placement_noise", "0.02");
  apply_override(s, "robot.push_probability", "0.05");
  apply_override(s, "robot.step_time_jitter", "0.03");
  apply_override(s, "system.pose_noise", "0.02");
  const LoadedWorld w = load_world(s);
  const system::SimResult r = system::run_lockstep(make_sim_config(s, w, 37));
  EXPECT_EQ(r.status, system::RunStatus::kCompleted) << r.reason;
  EXPECT_EQ(r.collisions, 0u);
  EXPECT_LT(r.sim_time, 1000.0);  // one walk of the spiral (about 740 s), not a second
}

TEST(Scenario, ParsesMoversAndRefusesBadOnes) {
  const Scenario s = parse_scenario(R"(
world: {generator: wave_field}
movers:
  - {radius: 0.25, speed: 0.9, mode: back_and_forth, waypoints: [[1, 2], [5, 2]], start_time: 3}
  - {mode: random, count: 4, region: [0, 0, 10, 8]}
tracking: {latency: 0.1, horizon: 2}
)",
                                    "m.yaml", "");
  ASSERT_EQ(s.movers.size(), 2u);
  EXPECT_EQ(s.movers[0].mode, worlds::MoverMode::kBackAndForth);
  EXPECT_EQ(s.movers[0].radius, 0.25);
  EXPECT_EQ(s.movers[0].start_time, 3.0);
  EXPECT_EQ(s.movers[0].waypoints.back(), (Vec2{5.0, 2.0}));
  EXPECT_EQ(s.movers[1].count, 4u);
  EXPECT_EQ(s.movers[1].region_max, (Vec2{10.0, 8.0}));
  EXPECT_EQ(s.tracking.latency, 0.1);
  EXPECT_EQ(s.tracking.horizon, 2.0);
  const auto error_of = [](std::string_view movers) {
    return format_error([&] {
      (void)parse_scenario("world: {generator: wave_field}\nmovers:\n" + std::string(movers),
                           "m.yaml", "");
    });
  };
  EXPECT_NE(error_of("  - {speed: 1, waypoints: [[0, 0], [1, 1]], colour: red}\n")
                .find("movers.colour: unknown key"),
            std::string::npos);
  EXPECT_NE(error_of("  - {mode: sideways, waypoints: [[0, 0], [1, 1]]}\n").find("sideways"),
            std::string::npos);
  EXPECT_NE(error_of("  - {waypoints: [[0, 0]]}\n").find("at least 2 waypoints"),
            std::string::npos);
  EXPECT_NE(error_of("  - {mode: random, count: 2, region: [0, 0, 5, 5], waypoints: [[0, 0], "
                     "[1, 1]]}\n")
                .find("no waypoints"),
            std::string::npos);
  EXPECT_NE(error_of("  - {radius: -1, waypoints: [[0, 0], [1, 1]]}\n").find("movers.radius"),
            std::string::npos);
  EXPECT_NE(error_of("  {radius: 1}\n").find("expected a list"), std::string::npos);
}

// Issue 17: six random walkers in a lab. With the filter and the planner
// planning in time the robot has no contact with them and none with the
// walls; without both, it has some (the same seeds, the same walkers). The run record counts them
// apart from collisions, and the result keeps their paths for drawing.
TEST(Scenario, TheSafetyFilterKeepsTheRobotOffTheMovers) {
  Scenario s = load_scenario(kSource + "/scenarios/movers_lab_crowd.yaml");
  const LoadedWorld w = load_world(s);
  std::size_t contacts_off = 0;
  for (std::uint64_t seed : {64u, 65u}) {
    const system::SimConfig on = make_sim_config(s, w, seed);
    const system::SimResult r = system::run_lockstep(on);
    EXPECT_EQ(r.status, system::RunStatus::kCompleted) << "seed " << seed << ": " << r.reason;
    EXPECT_EQ(r.mover_contacts, 0u) << "seed " << seed;
    EXPECT_EQ(r.collisions, 0u) << "seed " << seed;
    EXPECT_GT(r.min_mover_clearance, 0.0) << "seed " << seed;
    ASSERT_EQ(r.movers.size(), 6u);
    EXPECT_EQ(r.movers[0].positions.size(), r.trajectory.size());
    const system::RunRecord record = system::make_run_record(on, r, s.name, 1.0);
    EXPECT_EQ(record.mover_contacts, std::optional<std::size_t>(0));
    system::SimConfig off = on;
    off.reactive.safety.filter = false;
    off.planner.mover_horizon = 0.0;
    contacts_off += system::run_lockstep(off).mover_contacts;
  }
  EXPECT_GT(contacts_off, 0u);
  // Without movers the record says null, not 0.
  const Scenario plain = load_scenario(kSource + "/scenarios/wave_field.yaml");
  const LoadedWorld pw = load_world(plain);
  const system::SimConfig pc = make_sim_config(plain, pw, 1);
  system::SimResult none;
  EXPECT_FALSE(system::make_run_record(pc, none, "x", 0.0).mover_contacts.has_value());
}

}  // namespace
}  // namespace clfnav::scenario
