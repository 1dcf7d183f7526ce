#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <clfnav/core/angle.hpp>
#include <clfnav/core/random.hpp>
#include <clfnav/system/lockstep.hpp>

namespace clfnav::system {

ValidationError SystemParams::validate() const {
  if (auto e = validate_fields(*this)) return e;
  if (!open_closed(0, 1e6).contains(time_limit))
    return range_error("", "time_limit", time_limit, open_closed(0, 1e6));
  return std::nullopt;
}

planning::StopCondition SystemParams::cycle_stop() const noexcept {
  planning::StopCondition stop;
  stop.stall_iterations = planner_stall_iterations;
  stop.stall_fraction = planner_stall_fraction;
  return stop;
}

namespace {

using Clock = std::chrono::steady_clock;

SimResult invalid(std::string reason) {
  SimResult r;
  r.status = "invalid";
  r.reason = std::move(reason);
  return r;
}

}  // namespace

SimResult run_lockstep(const SimConfig& c) {
  validate_config(c);

  const TrueWorld truth(*c.world, c.map.terrain, c.robot.footprint_radius);
  const std::vector<Vec2> goals = mission_goals(c);
  if (auto why = check_mission(c, truth, goals)) return invalid(std::move(*why));

  const Rng root(c.seed);
  sim::AlipRobot robot(c.alip, c.start, root.derive(1).seed());
  Rng noise = root.derive(2);
  PlanningCycle planning(c);
  reactive::ReactiveController controller(c.reactive, c.clf, c.robot);
  MissionProgress mission(goals, c.system.goal_tolerance, c.system.no_progress_time,
                          c.turning != Turning::kNone, c.system.no_plan_time);
  CommandMetrics command_metrics(c.system.stop_speed, goals.back());
  TruthMetrics truth_metrics(c.start.position());

  SimResult r;
  const double dt_tick = 1.0 / c.reactive.rate;
  const double dt_plan = 1.0 / c.system.planner_rate;
  double next_plan = 0.0;
  BodyCommand command{};
  std::shared_ptr<const planning::Plan> plan;
  double plan_time = -std::numeric_limits<double>::infinity();
  reactive::ReactiveOutput last_out;
  std::size_t cycle_index = 0;
  robot.step(command);  // the first step starts at rest

  const auto n_ticks = static_cast<std::size_t>(std::ceil(c.system.time_limit / dt_tick));
  for (std::size_t k = 0; k <= n_ticks; ++k) {
    const double t = static_cast<double>(k) * dt_tick;
    // The biped reads the latest command at each touchdown.
    while (robot.last_step().start.t + robot.last_step().duration <= t) robot.step(command);
    const Pose2 true_pose = robot.last_step().at(t).pose;
    Pose2 estimate = true_pose;
    if (c.system.pose_noise > 0.0) {
      estimate.x += noise.normal(0.0, c.system.pose_noise);
      estimate.y += noise.normal(0.0, c.system.pose_noise);
      estimate.theta = wrap_angle(estimate.theta + noise.normal(0.0, c.system.pose_noise));
    }

    if (t >= next_plan) {
      next_plan += dt_plan;
      planning::StopCondition stop = c.system.cycle_stop();
      stop.max_iterations = c.system.planner_iterations;
      CycleRecord cycle;
      planning.set_robot_command(last_out.command);
      auto fresh = planning.run(t, estimate, mission.current_goal(), plan, last_out.waypose_index,
                                stop, root.derive(100 + cycle_index).seed(), cycle);
      if (fresh) {
        plan = std::move(fresh);
        plan_time = t;
        mission.plan_published(t);
      }
      if (cycle.has_field) mission.field_measure(t, cycle.cost_to_go, cycle.field_revision);
      r.cycles.push_back(cycle);
      ++cycle_index;
    }

    const auto t0 = Clock::now();
    const reactive::ReactiveOutput out = controller.tick(estimate, t, t, plan, plan_time);
    r.tick_us.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count());
    command_metrics.add(t, out, true_pose.position());
    command = out.command;
    last_out = out;
    r.commands.push_back({t, out.command, out.behavior, out.waypose_index});

    // Measures on the true trajectory.
    truth_metrics.add(true_pose.position(),
                      truth.clearance(true_pose.position(), truth_metrics.exact_below()));
    if (k % 10 == 0) {
      r.trajectory.push_back(
          {t, true_pose, truth.elevation(true_pose.position()), planning.planner_goal()});
    }
    r.sim_time = t;

    const MissionProgress::Event event = mission.update(t, true_pose.position());
    if (event == MissionProgress::Event::kGoalReached) planning.goal_reached();
    if (event == MissionProgress::Event::kCompleted) {
      r.reached_goal = true;
      r.mission_completed = true;
      r.status = "completed";
      break;
    }
    if (event == MissionProgress::Event::kFailed) {
      r.status = "failed";
      r.reason = mission.failure_reason(
          r.cycles.empty() ? "none" : planning::to_string(r.cycles.back().status));
      break;
    }
  }
  r.goals_reached = mission.goal_index();
  if (r.status.empty()) {
    r.status = "timeout";
    r.reason = "simulated-time limit of " + format_value(c.system.time_limit) + " s reached with " +
               std::to_string(r.goals_reached) + " of " + std::to_string(goals.size()) + " goals";
  }
  command_metrics.write(r);
  truth_metrics.write(r);
  r.last_plan = plan;
  collect_planning_record(std::move(planning), r);
  return r;
}

void collect_planning_record(PlanningCycle&& planning, SimResult& r) {
  r.subgoals = planning.subgoals();
  r.turns = planning.turns();
  r.last_tree = tree_edges(planning.planner().tree());
  if (GlobalLayer* g = planning.global()) {
    r.recoveries = g->recoveries();
    const double end = r.sim_time;
    for (RecoveryRecord& rec : r.recoveries) {
      if (rec.duration == 0.0) rec.duration = std::max(0.0, end - rec.t);
    }
    r.memory = std::make_shared<const global::MapMemory>(g->release_memory());
    // As the run left it: whoever draws it settles a copy (that costs as much
    // as several planning cycles, and a run need not be drawn).
    r.field = std::make_shared<const global::CostToGoField>(g->release_field());
  }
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
