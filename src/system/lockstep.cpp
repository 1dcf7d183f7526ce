#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <clfnav/system/lockstep.hpp>
#include <clfnav/system/navigator.hpp>
#include <clfnav/system/simulated_biped.hpp>

namespace clfnav::system {

SimResult run_lockstep(const SimConfig& c, const ProgressSink& progress) {
  validate_config(c);
  const TrueWorld truth(*c.world, c.map.terrain, c.robot.footprint_radius);
  if (auto why = check_mission(c, truth, mission_goals(c)))
    return invalid_run(std::move(*why), RunMode::kLockstep);

  SimulatedBiped robot(c, truth);
  SimulatedMovers movers(c, truth);
  Navigator navigator(c, RunMode::kLockstep);
  const double dt_tick = 1.0 / c.reactive.rate;
  const double dt_plan = 1.0 / c.system.planner_rate;
  double next_plan = 0.0;
  BodyCommand command{};
  const auto n_ticks = static_cast<std::size_t>(std::ceil(c.system.time_limit / dt_tick));
  const auto ticks_per_second =
      static_cast<std::size_t>(std::max(1.0, std::round(c.reactive.rate)));
  for (std::size_t k = 0; k <= n_ticks && !navigator.done(); ++k) {
    const double t = static_cast<double>(k) * dt_tick;
    if (progress && k % ticks_per_second == 0 && k > 0)
      progress({t, c.system.time_limit, navigator.reactive_state().goal_index,
                navigator.goals().size()});
    const Pose2 true_pose = robot.walk(t, command);
    const Pose2 estimate = robot.estimate(true_pose);
    if (t >= next_plan) {
      next_plan += dt_plan;
      if (!movers.empty()) {
        navigator.set_movers(t, estimate.position(), movers.observe(t, estimate.position()));
      }
      planning::StopCondition stop = c.system.cycle_stop();
      stop.max_iterations = c.system.planner_iterations;
      PlanStep step = navigator.plan(t, estimate, navigator.reactive_state(), stop);
      if (step.plan) navigator.take_plan(std::move(step.plan), t);
      navigator.field_measure(step.cycle);
    }
    const auto t0 = std::chrono::steady_clock::now();
    if (!movers.empty()) navigator.set_tracked(movers.track(t, estimate.position()));
    // The mission's progress is measured on the true trajectory.
    command = navigator.react(t, estimate, t, true_pose.position()).command;
    navigator.tick_took(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    robot.measure(true_pose);
    if (!movers.empty()) movers.measure(t, true_pose.position());
    if (k % 10 == 0) {
      robot.sample(t, true_pose, navigator.planner_goal());
      if (!movers.empty()) movers.sample(t);
    }
  }
  SimResult r = navigator.finish();
  robot.write(r);
  r.mover_contacts = movers.measures().contacts;
  r.min_mover_clearance = movers.measures().min_clearance;
  r.movers = movers.tracks();
  return r;
}

std::vector<std::vector<Vec2>> tree_edges(const planning::Tree& tree) {
  std::vector<std::vector<Vec2>> out;
  for (std::size_t i = 1; i < tree.size(); ++i) {
    std::vector<Vec2> edge;
    for (const Pose2& p : tree.edge(static_cast<planning::NodeId>(i))) edge.push_back(p.position());
    out.push_back(std::move(edge));
  }
  return out;
}

}  // namespace clfnav::system
