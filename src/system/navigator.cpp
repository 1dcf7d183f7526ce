#include <algorithm>

#include <clfnav/system/navigator.hpp>

namespace clfnav::system {

namespace {

/// Moves what @p planning learnt (sub-goals, turns, recoveries, the global
/// layer's memory and field, the last tree) into @p r (after r.sim_time is set).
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

}  // namespace

SimResult invalid_run(std::string reason, RunMode mode) {
  SimResult r;
  r.mode = mode;
  r.status = RunStatus::kInvalid;
  r.reason = std::move(reason);
  return r;
}

std::string stop_reason(RunStatus status, double limit, std::size_t reached, std::size_t goals,
                        RunMode mode) {
  if (status == RunStatus::kCancelled) return "the run was cancelled";
  if (status != RunStatus::kTimeout) return {};
  return std::string(mode == RunMode::kLockstep ? "simulated-time" : "time") + " limit of " +
         format_value(limit) + " s reached with " + std::to_string(reached) + " of " +
         std::to_string(goals) + " goals";
}

Navigator::Navigator(const SimConfig& config, RunMode mode)
    : c_(config),
      mode_(mode),
      goals_(mission_goals(config)),
      root_(config.seed),
      planning_(config),
      track_filter_(config.track_filter),
      controller_(config.reactive, config.clf, config.robot),
      mission_(goals_,
               config.turning != Turning::kNone ? MissionProgress::GoalKind::kCheckpoint
                                                : MissionProgress::GoalKind::kGoal,
               config.system),
      command_metrics_(config.system.stop_speed, goals_.back()) {}

void Navigator::set_movers(double t, Vec2 robot, std::span<const planning::MovingObstacle> tracks) {
  const std::vector<planning::MovingObstacle> smoothed = track_filter_.update(t, tracks);
  planning_.set_movers(mover_discs(smoothed, c_.tracking.horizon, c_.robot.footprint_radius, robot),
                       smoothed);
}

PlanStep Navigator::plan(double t, const Pose2& estimate, const ReactiveState& state,
                         const planning::StopCondition& stop,
                         const PlanningCycle::PlanSink& improved) {
  if (state.goal_index != goal_seen_) {
    planning_.goal_reached();
    goal_seen_ = state.goal_index;
  }
  PlanStep step;
  planning_.set_robot_command(state.command);
  step.plan =
      planning_.run(t, estimate, goals_.at(state.goal_index), state.following, state.waypose_index,
                    stop, root_.derive(100 + cycles_.pushed()).seed(), step.cycle, improved);
  cycles_.push(step.cycle);
  ++status_counts_[std::string(planning::to_string(step.cycle.status))];
  last_status_ = step.cycle.status;
  return step;
}

std::shared_ptr<const planning::Plan> Navigator::take_plan(
    std::shared_ptr<const planning::Plan> plan, double t) noexcept {
  plan_time_ = t;
  plan_.swap(plan);
  return plan;
}

void Navigator::field_measure(const CycleRecord& cycle) noexcept {
  if (cycle.has_field) mission_.field_measure(cycle.t, cycle.cost_to_go, cycle.field_revision);
}

reactive::ReactiveOutput Navigator::react(double t, const Pose2& estimate, double measured_at,
                                          std::optional<Vec2> position) {
  if (plan_) mission_.plan_published(plan_time_);
  const reactive::ReactiveOutput out =
      controller_.tick(estimate, measured_at, t, plan_, plan_time_);
  commands_.push({t, out.command, out.behavior, out.waypose_index});
  if (out.behavior == reactive::Behavior::kStop) ++stop_commands_;
  // Without a position the robot is counted as at the goal, so that watchdog
  // stops are not taken for walk-and-stop events.
  command_metrics_.add(t, out, position ? *position : goals_.back());
  last_ = out;
  time_ = t;
  if (position && !status_) {
    const MissionProgress::Event event = mission_.update(t, *position);
    if (event == MissionProgress::Event::kCompleted) status_ = RunStatus::kCompleted;
    if (event == MissionProgress::Event::kFailed) status_ = RunStatus::kFailed;
  }
  return out;
}

void Navigator::reserve(std::size_t ticks) {
  commands_.reserve(ticks);
  tick_us_.reserve(ticks);
}

ReactiveState Navigator::reactive_state() const {
  return {plan_, last_.waypose_index, last_.command, mission_.goal_index()};
}

void Navigator::stop(RunStatus status) noexcept {
  if (!status_) status_ = status;
}

SimResult Navigator::finish() {
  SimResult r;
  r.mode = mode_;
  r.status = status_.value_or(RunStatus::kTimeout);
  r.reached_goal = r.status == RunStatus::kCompleted;
  r.mission_completed = r.reached_goal;
  r.goals_reached = mission_.goal_index();
  r.sim_time = time_;
  r.reason =
      r.status == RunStatus::kFailed
          ? mission_.failure_reason(cycles_.pushed() == 0 ? "none"
                                                          : planning::to_string(last_status_))
          : stop_reason(r.status, c_.system.time_limit, r.goals_reached, goals_.size(), mode_);
  command_metrics_.write(r);
  r.reactive_ticks = commands_.pushed();
  r.stop_commands = stop_commands_;
  r.history_stride = commands_.stride();
  r.commands = commands_.take();
  r.tick_us = tick_us_.take();
  r.planner_cycles = cycles_.pushed();
  r.planner_statuses.assign(status_counts_.begin(), status_counts_.end());
  r.cycles = cycles_.take();
  r.last_plan = plan_;
  collect_planning_record(std::move(planning_), r);
  return r;
}

}  // namespace clfnav::system
