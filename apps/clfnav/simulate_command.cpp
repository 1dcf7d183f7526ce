#include "clfnav/simulate_command.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <thread>

#include <fmt/format.h>

#include <clfnav/runtime/realtime.hpp>
#include <clfnav/scenario/scenario.hpp>
#include <clfnav/system/lockstep.hpp>
#include <clfnav/viz/path.hpp>

#include "clfnav/animate.hpp"
#include "clfnav/cli_util.hpp"
#include "clfnav/map_render.hpp"
#include "clfnav/plan_command.hpp"
#include "clfnav/progress.hpp"
#include "clfnav/scenario_options.hpp"

namespace clfnav::app {
namespace {

struct SimulateOptions {
  std::string scenario;
  std::string out{"."};
  std::string seed;
  std::vector<std::string> overrides;
  RunOptions run;
  ProgressOptions progress;
};

void write_csvs(const std::string& dir, const system::SimResult& r) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> traj(
      std::fopen((dir + "/trajectory.csv").c_str(), "w"), &std::fclose);
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> cmds(
      std::fopen((dir + "/commands.csv").c_str(), "w"), &std::fclose);
  if (!traj || !cmds) throw std::runtime_error(fmt::format("cannot write CSV files in '{}'", dir));
  fmt::print(traj.get(), "t,x,y,z,theta,goal_x,goal_y\n");
  for (const auto& s : r.trajectory) {
    fmt::print(traj.get(), "{:.4f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f}\n", s.t, s.pose.x,
               s.pose.y, s.z, s.pose.theta, s.planner_goal.x, s.planner_goal.y);
  }
  fmt::print(cmds.get(), "t,vx,vy,yaw_rate,state\n");
  for (const auto& s : r.commands) {
    fmt::print(cmds.get(), "{:.4f},{:.6f},{:.6f},{:.6f},{}\n", s.t, s.command.v_x, s.command.v_y,
               s.command.yaw_rate, reactive::to_string(s.behavior));
  }
}

void draw_run(const std::string& path, const map::GridMap& truth,
              const scenario::LoadedWorld& world, const system::SimResult& r,
              const std::string& title) {
  const viz::Bounds view = run_view(truth, world, r);
  const double aspect = (view.y_max - view.y_min) / (view.x_max - view.x_min);
  const int w = 1200;
  const int h = static_cast<int>(std::clamp((w - 150) * aspect + 90.0, 300.0, 1500.0));
  viz::Canvas canvas(w, h);
  viz::Axes axes = draw_map_layer(canvas, {0, 0, static_cast<double>(w), static_cast<double>(h)},
                                  truth, MapLayer::kCost, title, 1.0, view);
  double contours = 0.0;
  if (r.memory && r.field) {
    global::CostToGoField field = *r.field;
    field.settle();  // the lazy repairs' pending part, so that every value is exact
    // Contours to the scale of the walk: up to the highest value on the path.
    std::optional<Vec2> farthest;
    double highest = 0.0;
    for (const auto& sample : r.trajectory) {
      const double v = field.at(sample.pose.position());
      if (std::isfinite(v) && v > highest) {
        highest = v;
        farthest = sample.pose.position();
      }
    }
    contours = draw_global_overlay(axes, *r.memory, field, 0.0, farthest);
  }
  // About ten local-map squares along the run.
  const std::size_t every = std::max<std::size_t>(1, r.cycles.size() / 10);
  for (std::size_t i = 0; i < r.cycles.size(); i += every) {
    const map::GridGeometry& l = r.cycles[i].local;
    const Vec2 lo = l.origin;
    const std::vector<Vec2> sq{lo, lo + Vec2{l.size_x(), 0}, lo + Vec2{l.size_x(), l.size_y()},
                               lo + Vec2{0, l.size_y()}};
    axes.polygon(sq, {0.3, 0.6, 1.0, 0.7}, 1.2);
  }
  std::vector<Vec2> points;
  for (const auto& e : r.last_tree) axes.line(e, {0.45, 0.85, 1.0, 0.45}, 0.7);
  if (r.last_plan) {
    points.clear();
    for (const Pose2& p : r.last_plan->trajectory) points.push_back(p.position());
    axes.line(points, {1.0, 0.6, 0.0}, 2.0);
  }
  std::vector<Pose2> poses;
  for (const auto& s : r.trajectory) poses.push_back(s.pose);
  viz::draw_posed_path(axes, poses, {0.85, 0.1, 0.1}, 2.0, 0.5, 2.5);
  // Moving obstacles: their paths during the run, and their discs at its end.
  for (const system::MoverTrack& m : r.movers) {
    axes.line(m.positions, {0.8, 0.45, 1.0, 0.8}, 1.5);
    if (!m.positions.empty())
      axes.polygon(circle_points(m.positions.back(), m.radius), {0.8, 0.45, 1.0}, 2.5);
  }
  for (const Vec2& s : r.subgoals) axes.dot(s, 3.0, {0.1, 0.8, 0.2});
  for (const system::RecoveryRecord& rec : r.recoveries) {
    axes.cross(rec.position, 12.0, {0.9, 0.1, 0.9}, 2.5);
    if (rec.marks) axes.dot(rec.marked, 5.0, {0.9, 0.1, 0.9});
  }
  axes.dot(world.start.position(), 6.0, {0.1, 0.6, 0.1});
  for (std::size_t i = 0; i < world.goals.size(); ++i)
    axes.cross(world.goals[i], 14.0, {0.95, 0.3, 0.0}, 3.0);
  std::vector<std::pair<std::string, viz::Color>> legend{
      {"true path (heading arrows)", {0.85, 0.1, 0.1}},
      {"last plan", {1.0, 0.6, 0.0}},
      {"last tree", {0.45, 0.85, 1.0}},
      {"local maps along the run", {0.3, 0.6, 1.0}},
      {"sub-goals", {0.1, 0.8, 0.2}},
      {"goals", {0.95, 0.3, 0.0}}};
  if (!r.movers.empty())
    legend.push_back({fmt::format("movers ({}): paths, at the end; {} contacts", r.movers.size(),
                                  r.mover_contacts),
                      {0.8, 0.45, 1.0}});
  if (r.memory) {
    legend.push_back({"unseen (memory)", {0.85, 0.85, 0.85}});
    if (contours > 0.0)
      legend.push_back({fmt::format("cost-to-go every {:g} m", contours), {0.0, 0.75, 0.85}});
    if (!r.recoveries.empty())
      legend.push_back(
          {fmt::format("recoveries ({}): where, marked", r.recoveries.size()), {0.9, 0.1, 0.9}});
  }
  axes.legend(legend);
  axes.finish();
  canvas.save_png(path);
}

void draw_commands(const std::string& path, const system::SimResult& r, const RobotParams& limits) {
  viz::Canvas canvas(1200, 900);
  const char* names[] = {"v_x [m/s]", "v_y [m/s]", "yaw rate [rad/s]"};
  const double bounds[] = {limits.max_forward_speed, limits.max_lateral_speed, limits.max_yaw_rate};
  const double t_end = r.commands.empty() ? 1.0 : std::max(1.0, r.commands.back().t);
  for (int k = 0; k < 3; ++k) {
    viz::Axes axes =
        canvas.axes({0, 300.0 * k, 1200, 300}, {0.0, t_end, -1.1 * bounds[k], 1.1 * bounds[k]},
                    {.equal_aspect = false,
                     .title = k == 0 ? "commands (paper Fig. 11)" : "",
                     .x_label = "t [s]",
                     .y_label = names[k]});
    axes.grid();
    std::vector<Vec2> pts;
    pts.reserve(r.commands.size());
    for (const auto& c : r.commands) {
      pts.push_back({c.t, k == 0 ? c.command.v_x : k == 1 ? c.command.v_y : c.command.yaw_rate});
    }
    axes.line(pts, viz::palette(static_cast<std::size_t>(k)), 1.2);
    axes.finish();
  }
  canvas.save_png(path);
}

}  // namespace

std::unique_ptr<PreparedRun> prepare_run(const std::string& scenario_path,
                                         const std::string& seed_text,
                                         const std::vector<std::string>& overrides) {
  auto run = std::make_unique<PreparedRun>();
  scenario::Scenario& scenario = run->scenario;
  scenario = scenario::load_scenario(scenario_path);
  apply_overrides(scenario, overrides);
  run->seed = parse_seed(seed_text, scenario.seed);
  run->world = scenario::load_world(scenario);
  run->config = scenario::make_sim_config(scenario, run->world, run->seed);
  return run;
}

SimulationOutcome simulate_scenario(const std::string& scenario_path, const std::string& seed_text,
                                    const std::vector<std::string>& overrides,
                                    const std::string& out_dir, const RunOptions& options) {
  const std::unique_ptr<PreparedRun> run = prepare_run(scenario_path, seed_text, overrides);
  const scenario::Scenario& scenario = run->scenario;
  const scenario::LoadedWorld& world = run->world;
  const system::SimConfig& config = run->config;
  const std::uint64_t seed = run->seed;
  ensure_directory(out_dir);
  const auto t0 = std::chrono::steady_clock::now();
  const auto seconds_since = [](std::chrono::steady_clock::time_point from) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - from).count();
  };
  runtime::RealtimeStats stats;
  const auto realtime = [&] {
    // Progress of a real-time run from a thread of its own: its time is the
    // wall time since the start, its goals the reactive loop's count.
    std::atomic<std::size_t> reached{0};
    runtime::RealtimeOptions realtime_options;
    realtime_options.goals_reached = &reached;
    std::jthread ticker;
    if (options.progress) {
      const std::size_t goals = system::mission_goals(config).size();
      ticker = std::jthread([&, goals](const std::stop_token& token) {
        while (!token.stop_requested()) {
          std::this_thread::sleep_for(std::chrono::milliseconds(250));
          options.progress({seconds_since(t0), config.system.time_limit, reached.load(), goals});
        }
      });
    }
    return runtime::simulate_realtime(config, realtime_options, stats);
  };
  SimulationOutcome outcome{
      scenario.name,
      seed,
      options.realtime ? realtime() : system::run_lockstep(config, options.progress),
      0.0,
      {}};
  outcome.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const system::SimResult& r = outcome.result;
  outcome.record = system::make_run_record(config, r, scenario.name, outcome.wall_time);
  if (options.realtime && r.status != system::RunStatus::kInvalid)
    outcome.record.timing = runtime::loop_timing(stats);
  std::ofstream(out_dir + "/summary.json") << system::to_json(outcome.record) << "\n";
  write_csvs(out_dir, r);
  map::GridMap truth = world.map;
  map::compute_derived_layers(truth, config.map.terrain);
  draw_run(
      out_dir + "/run.png", truth, world, r,
      fmt::format("{}: {} in {:.1f} s, {:.1f} m, {} collisions", scenario.name,
                  system::to_string(r.status), r.sim_time, r.distance_travelled, r.collisions));
  draw_commands(out_dir + "/commands.png", r, config.robot);
  if (options.animate) {
    write_animation(
        out_dir + "/run.mp4", truth, world, r,
        fmt::format("{} ({})", scenario.name, options.realtime ? "real time" : "lockstep"));
  }
  return outcome;
}

namespace {

int run_simulate(const SimulateOptions& o) {
  ProgressLine line(o.progress);
  RunOptions run = o.run;
  run.progress = [&line](const system::RunProgress& p) {
    line.update(
        fmt::format("simulate: simulated {} of at most {}, {} of {} goals reached, {} "
                    "wall time",
                    format_duration(p.time), format_duration(p.time_limit), p.goals_reached,
                    p.goals, format_duration(line.elapsed())));
  };
  const SimulationOutcome outcome = simulate_scenario(o.scenario, o.seed, o.overrides, o.out, run);
  line.finish();
  std::printf("%s\n%s\n", (o.out + "/run.png").c_str(), (o.out + "/commands.png").c_str());
  if (o.run.animate) std::printf("%s\n", (o.out + "/run.mp4").c_str());
  if (outcome.result.status != system::RunStatus::kCompleted) {
    std::fprintf(stderr, "clfnav simulate: %s: %s\n",
                 std::string(system::to_string(outcome.result.status)).c_str(),
                 outcome.result.reason.c_str());
    return kExitNoPlan;
  }
  return kExitOk;
}

}  // namespace

std::function<int()> add_simulate_command(CLI::App& app) {
  auto o = std::make_shared<SimulateOptions>();
  CLI::App* cmd = app.add_subcommand(
      "simulate",
      "Run the reactive planning system (5 Hz planner, 300 Hz CLF loop) with the ALIP biped on a "
      "scenario in lockstep simulated time (or with --realtime, in wall time); writes "
      "summary.json, trajectory.csv, commands.csv, "
      "run.png "
      "and commands.png. Exit 3 when the mission does not complete.");
  cmd->add_option("scenario", o->scenario, "Scenario YAML")->required();
  cmd->add_option("--out", o->out, "Output directory (default .)")->type_name("DIR");
  cmd->add_option("--seed", o->seed, "Seed (default: the scenario's)")->type_name("N");
  cmd->add_option("--set", o->overrides,
                  "Override a parameter, e.g. --set planner.kappa=1.0 (repeatable)")
      ->type_name("KEY=VALUE");
  cmd->add_flag("--realtime", o->run.realtime,
                "Run the planning and reactive loops as threads at their rates in wall time "
                "against the simulated robot's own thread (summary.json adds the reactive "
                "loop's jitter)");
  cmd->add_flag("--animate", o->run.animate,
                "Also write run.mp4: the run drawn with cairo every 0.25 s and encoded by ffmpeg "
                "(libx264) at 20 frames per second");
  add_progress_options(*cmd, o->progress,
                       "Progress on stderr: the simulated time (the wall time with --realtime) "
                       "and the goals reached");
  return [o] {
    return run_simulate(*o);
  };
}

}  // namespace clfnav::app
