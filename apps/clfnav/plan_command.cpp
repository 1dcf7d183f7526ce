#include "clfnav/plan_command.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <clfnav/planning/planner.hpp>
#include <clfnav/scenario/scenario.hpp>
#include <clfnav/system/components.hpp>
#include <clfnav/system/lockstep.hpp>
#include <clfnav/viz/path.hpp>

#include "clfnav/cli_util.hpp"
#include "clfnav/map_render.hpp"
#include "clfnav/scenario_options.hpp"

namespace clfnav::app {
namespace {

struct PlanOptions {
  std::string scenario;
  std::string time_budget;
  std::string iterations;
  std::string seed;
  std::string json;
  std::string png;
  std::vector<std::string> overrides;
};

nlohmann::json stats_json(const planning::PlannerStats& st) {
  return {{"rollouts", st.rollouts},
          {"samples_rejected", st.samples_rejected},
          {"extends_blocked", st.extends_blocked},
          {"samples_outside_domain", st.samples_outside_domain},
          {"parent_steers", st.parent_steers},
          {"rewire_steers", st.rewire_steers},
          {"rewires", st.rewires},
          {"resteered", st.resteered},
          {"warm_cut", st.warm_cut}};
}

nlohmann::json plan_json(const planning::Plan& plan, const planning::PlannerStats& stats,
                         std::uint64_t seed) {
  nlohmann::json j;
  j["status"] = std::string(planning::to_string(plan.status));
  j["reason"] = plan.reason;
  j["cost"] = plan.cost;
  j["distance_cost"] = plan.distance_cost;
  j["traversability_cost"] = plan.traversability_cost;
  j["iterations"] = plan.iterations;
  j["stopped"] = std::string(planning::to_string(plan.stopped));
  j["tree_size"] = plan.tree_size;
  j["time_to_first_solution_s"] = std::isnan(plan.time_to_first_solution)
                                      ? nlohmann::json(nullptr)
                                      : nlohmann::json(plan.time_to_first_solution);
  nlohmann::json history = nlohmann::json::array();
  for (const auto& [t, c] : plan.cost_history) history.push_back({t, c});
  j["cost_history"] = history;
  nlohmann::json wayposes = nlohmann::json::array();
  for (const Pose2& w : plan.wayposes) wayposes.push_back({w.x, w.y, w.theta});
  j["wayposes"] = wayposes;
  j["goal"] = {plan.goal.x, plan.goal.y};
  j["seed"] = seed;
  j["stats"] = stats_json(stats);
  return j;
}

void draw_plan(const std::string& path, const map::LocalMap& local,
               const planning::ClfRrtStar& planner, const planning::Plan& plan, const Pose2& start,
               Vec2 goal, const std::string& title) {
  const map::GridMap m = local.to_grid_map();
  viz::Canvas canvas(1000, 900);
  // The traversability integrand as background; blocked cells are grey.
  viz::Axes axes = draw_map_layer(canvas, {0, 0, 1000, 900}, m, MapLayer::kCost, title);
  // The whole tree, as its real curved edges.
  const planning::Tree& tree = planner.tree();
  std::vector<Vec2> points;
  for (std::size_t i = 1; i < tree.size(); ++i) {
    points.clear();
    for (const Pose2& p : tree.edge(static_cast<planning::NodeId>(i)))
      points.push_back(p.position());
    axes.line(points, {0.45, 0.85, 1.0, 0.55}, 0.8);
  }
  if (!plan.wayposes.empty()) {
    viz::draw_posed_path(axes, plan.trajectory, {0.85, 0.1, 0.1}, 1e9, 0.0, 3.0);
    for (const Pose2& w : plan.wayposes) {
      axes.dot(w.position(), 3.5, {0.85, 0.1, 0.1});
      axes.arrow(w.position(), w.theta, 0.35, {0.6, 0.0, 0.0}, 1.8);
    }
  }
  axes.dot(start.position(), 6.0, {0.1, 0.6, 0.1});
  axes.arrow(start.position(), start.theta, 0.6, {0.1, 0.6, 0.1}, 2.5);
  axes.cross(goal, 14.0, {0.9, 0.5, 0.0}, 3.0);
  axes.legend({{"tree edges", {0.45, 0.85, 1.0}},
               {"best path, wayposes", {0.85, 0.1, 0.1}},
               {"start", {0.1, 0.6, 0.1}},
               {"goal", {0.9, 0.5, 0.0}}});
  axes.finish();
  canvas.save_png(path);
}

int run_plan(const PlanOptions& o) {
  if (!o.time_budget.empty() && !o.iterations.empty()) {
    throw UsageError("--time-budget and --iterations: give one, not both");
  }
  scenario::Scenario scenario = scenario::load_scenario(o.scenario);
  apply_overrides(scenario, o.overrides);
  planning::StopCondition stop;
  if (!o.iterations.empty()) {
    const double n = parse_number("--iterations", o.iterations);
    if (n < 1 || n != std::floor(n) || n > 1e9)
      throw UsageError(
          fmt::format("--iterations: '{}' must be an integer in [1, 1e9]", o.iterations));
    stop.max_iterations = static_cast<std::size_t>(n);
  } else {
    stop.time_budget = o.time_budget.empty() ? 0.5 : parse_number("--time-budget", o.time_budget);
    require_positive_option("--time-budget", stop.time_budget);
  }
  const std::uint64_t seed = parse_seed(o.seed, scenario.seed);
  const scenario::LoadedWorld world = scenario::load_world(scenario);
  // The same goal choice as simulate, serve and the ROS node: one planning
  // cycle of the system (local map, global layer or sub-goal finder, CLF-RRT*).
  const system::SimConfig config = scenario::make_sim_config(scenario, world, seed);
  system::PlanningCycle cycle(config);
  system::CycleRecord record;
  (void)cycle.run(0.0, world.start, system::mission_goals(config).front(), nullptr, 0, stop, seed,
                  record);
  const planning::Plan& plan = cycle.last_plan();
  const map::LocalMap& local = cycle.local_map();
  const planning::ClfRrtStar& planner = cycle.planner();
  const Vec2 goal = record.goal;
  const nlohmann::json j = plan_json(plan, planner.stats(), seed);
  if (o.json.empty()) {
    std::cout << j.dump(2) << "\n";
  } else {
    std::ofstream file(o.json);
    if (!file) throw std::runtime_error(fmt::format("cannot write JSON '{}'", o.json));
    file << j.dump(2) << "\n";
  }
  if (!o.png.empty()) {
    draw_plan(
        o.png, local, planner, plan, world.start, goal,
        fmt::format("{}: {} ({} iterations, {} nodes, cost {:.2f})", scenario.name,
                    planning::to_string(plan.status), plan.iterations, plan.tree_size, plan.cost));
  }
  switch (plan.status) {
    case planning::PlanStatus::kExact:
      return kExitOk;
    case planning::PlanStatus::kApproximate:
      std::fprintf(stderr, "clfnav plan: approximate: %s\n", plan.reason.c_str());
      return kExitOk;
    default:
      std::fprintf(stderr, "clfnav plan: %s: %s\n",
                   std::string(planning::to_string(plan.status)).c_str(), plan.reason.c_str());
      return kExitNoPlan;
  }
}

}  // namespace

std::function<int()> add_plan_command(CLI::App& app) {
  auto o = std::make_shared<PlanOptions>();
  CLI::App* cmd = app.add_subcommand("plan",
                                     "Plan once with the anytime CLF-RRT* (paper Sec. IV) in the "
                                     "local map around the scenario's start, towards the goal "
                                     "of the system's first planning cycle (the goal, or the "
                                     "sub-goal the global layer or the sub-goal finder picks). "
                                     "Exit 3 when there is no plan.");
  cmd->add_option("scenario", o->scenario, "Scenario YAML")->required();
  cmd->add_option("--time-budget", o->time_budget, "Wall-time budget [s] (default 0.5)")
      ->type_name("S");
  cmd->add_option("--iterations", o->iterations, "Iteration budget instead (deterministic)")
      ->type_name("N");
  cmd->add_option("--seed", o->seed, "Planner seed (default: the scenario's)")->type_name("N");
  cmd->add_option("--json", o->json, "Write the result JSON to FILE (default stdout)")
      ->type_name("FILE");
  cmd->add_option("--png", o->png,
                  "Draw the local map, the tree, the path and the wayposes to FILE")
      ->type_name("FILE");
  cmd->add_option("--set", o->overrides,
                  "Override a parameter, e.g. --set planner.kappa=1.0 (repeatable)")
      ->type_name("KEY=VALUE");
  return [o] {
    return run_plan(*o);
  };
}

}  // namespace clfnav::app
