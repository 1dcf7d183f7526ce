#include <algorithm>
#include <cmath>
#include <limits>

#include <clfnav/core/angle.hpp>
#include <clfnav/runtime/realtime.hpp>
#include <clfnav/system/navigator.hpp>

namespace clfnav::runtime {

// --- SimulatedRobot --------------------------------------------------------

SimulatedRobot::SimulatedRobot(const system::SimConfig& config, const system::TrueWorld& truth,
                               const RunClock& clock, double rate)
    : c_(config),
      truth_(truth),
      clock_(clock),
      rate_(rate),
      robot_(config.alip, config.start, Rng(config.seed).derive(1).seed()),
      noise_(Rng(config.seed).derive(2)),
      metrics_(config.start.position()) {
  if (!(rate >= 1.0 && rate <= 10000.0))
    throw ParameterError("SimulatedRobot rate = " + format_value(rate) +
                         " Hz is invalid: must be in [1, 10000]");
  robot_.step(BodyCommand{});  // the first step starts at rest, at t = 0
}

SimulatedRobot::~SimulatedRobot() {
  stop();
}

void SimulatedRobot::start() {
  thread_ = std::jthread([this](const std::stop_token& token) { loop(token); });
}

void SimulatedRobot::stop() {
  if (thread_.joinable()) {
    thread_.request_stop();
    thread_.join();
  }
}

std::optional<StampedPose> SimulatedRobot::latest_pose() {
  const std::lock_guard<std::mutex> lock(mutex_);
  return pose_;
}

void SimulatedRobot::send(const reactive::ReactiveOutput& out, double /*t*/) {
  const std::lock_guard<std::mutex> lock(mutex_);
  command_ = out.command;
}

void SimulatedRobot::loop(const std::stop_token& token) {
  const double period = 1.0 / rate_;
  std::size_t k = 0;
  double next_sample = 0.0;
  while (!token.stop_requested()) {
    std::this_thread::sleep_until(clock_.at(static_cast<double>(k) * period));
    const double t = clock_.now();
    k = static_cast<std::size_t>(std::floor(t / period)) + 1;
    Pose2 true_pose;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      // The biped reads the latest command at each touchdown.
      while (robot_.last_step().start.t + robot_.last_step().duration <= t) robot_.step(command_);
      true_pose = robot_.last_step().at(t).pose;
      Pose2 estimate = true_pose;
      if (c_.system.pose_noise > 0.0) {
        estimate.x += noise_.normal(0.0, c_.system.pose_noise);
        estimate.y += noise_.normal(0.0, c_.system.pose_noise);
        estimate.theta = wrap_angle(estimate.theta + noise_.normal(0.0, c_.system.pose_noise));
      }
      pose_ = StampedPose{estimate, t};
    }
    metrics_.add(true_pose.position(),
                 truth_.clearance(true_pose.position(), metrics_.exact_below()));
    if (t >= next_sample) {
      next_sample = t + 1.0 / 30.0;
      trajectory_.push_back({t, true_pose, truth_.elevation(true_pose.position()),
                             Vec2{std::numeric_limits<double>::quiet_NaN(),
                                  std::numeric_limits<double>::quiet_NaN()}});
    }
  }
}

void SimulatedRobot::write(system::SimResult& r) const {
  metrics_.write(r);
  r.trajectory = trajectory_;
}

// --- run_realtime ----------------------------------------------------------

namespace {

/// What the two loops share, under one short lock.
struct Shared {
  std::mutex mutex;
  std::shared_ptr<const planning::Plan> plan;  ///< newest plan (planning -> reactive).
  double plan_time{-std::numeric_limits<double>::infinity()};
  std::shared_ptr<const planning::Plan> following;  ///< plan the reactive loop follows ...
  std::size_t waypose_index{0};                     ///< ... and its target there.
  BodyCommand command;                              ///< ... and its last command.
  std::size_t goal_index{0};                        ///< mission goal (reactive -> planning).
  std::vector<system::CycleRecord> field_measures;  ///< global layer's progress (-> reactive).
  /// Plans the reactive loop let go of (reactive -> planning), so that their
  /// memory is freed on the planning thread, not within a 300 Hz tick.
  std::vector<std::shared_ptr<const planning::Plan>> retired;
};

}  // namespace

system::SimResult run_realtime(const system::SimConfig& c, const system::TrueWorld& truth,
                               RobotLink& robot, const RunClock& clock,
                               const RealtimeOptions& options, RealtimeStats& stats) {
  system::validate_config(c);
  if (!(options.planner_budget > 0.0 && options.planner_budget <= 1.0))
    throw ParameterError("RealtimeOptions.planner_budget = " +
                         format_value(options.planner_budget) + " is invalid: must be in (0, 1]");
  const std::vector<Vec2> goals = system::mission_goals(c);
  if (auto why = system::check_mission(c, truth, goals))
    return system::invalid_run(std::move(*why), system::RunMode::kRealtime);

  Shared shared;
  std::atomic<bool> done{false};
  const Rng root(c.seed);
  system::PlanningCycle planning(c);
  std::vector<system::CycleRecord> cycles;
  system::SimResult r;
  r.mode = system::RunMode::kRealtime;
  std::optional<system::RunStatus> status;
  stats = RealtimeStats{};

  // The planning loop.
  shared.retired.reserve(64);
  auto planning_loop = [&](const std::stop_token& token) {
    const double period = 1.0 / c.system.planner_rate;
    std::size_t k = 0;
    std::size_t goal_seen = 0;
    std::vector<std::shared_ptr<const planning::Plan>> retired;
    retired.reserve(64);
    // Every improvement goes to the reactive loop as soon as it is found.
    std::shared_ptr<const planning::Plan> handed;
    const auto hand_over = [&](std::shared_ptr<const planning::Plan> plan) {
      handed = plan;
      const std::lock_guard<std::mutex> lock(shared.mutex);
      shared.plan = std::move(plan);
      shared.plan_time = clock.now();
    };
    while (!token.stop_requested() && !done.load()) {
      std::this_thread::sleep_until(clock.at(static_cast<double>(k) * period));
      if (token.stop_requested() || done.load()) break;
      const double t = clock.now();
      // An overrun skips the missed cycles instead of bunching them.
      k = static_cast<std::size_t>(std::floor(t / period)) + 1;
      const std::optional<StampedPose> pose = robot.latest_pose();
      if (!pose || t - pose->t > c.reactive.max_pose_age || !pose->pose.is_finite()) continue;
      std::shared_ptr<const planning::Plan> following;
      std::size_t waypose = 0;
      std::size_t goal_index = 0;
      BodyCommand command;
      {
        const std::lock_guard<std::mutex> lock(shared.mutex);
        following = shared.following;
        waypose = shared.waypose_index;
        command = shared.command;
        goal_index = shared.goal_index;
      }
      {
        const std::lock_guard<std::mutex> lock(shared.mutex);
        retired.swap(shared.retired);
      }
      retired.clear();  // the last references: freed here
      if (goal_index >= goals.size()) break;
      if (goal_index != goal_seen) {
        planning.goal_reached();
        goal_seen = goal_index;
      }
      // The anytime planner refines until the cycle's budget (no convergence
      // stop: an improvement found late in the cycle reaches the robot too).
      planning::StopCondition stop;
      stop.time_budget = options.planner_budget * period;
      stop.cancel = &done;
      system::CycleRecord cycle;
      handed.reset();
      planning.set_robot_command(command);
      auto plan = planning.run(t, pose->pose, goals[goal_index], following, waypose, stop,
                               root.derive(100 + cycles.size()).seed(), cycle, hand_over);
      // The cycle's exact plan is its last improvement, already handed over:
      // the robot link is told of it, the reactive loop keeps what it has.
      const bool already_handed = plan && handed && plan->status == planning::PlanStatus::kExact &&
                                  plan->cost == handed->cost;
      robot.planner_status(cycle.status);
      robot.cycle(cycle, already_handed ? handed : plan,
                  robot.wants_tree() ? system::tree_edges(planning.planner().tree())
                                     : std::vector<std::vector<Vec2>>{});
      if (already_handed) plan.reset();
      {
        const std::lock_guard<std::mutex> lock(shared.mutex);
        if (plan) {
          shared.plan = std::move(plan);
          shared.plan_time = clock.now();
        }
        if (cycle.has_field) shared.field_measures.push_back(cycle);
      }
      cycles.push_back(cycle);
    }
  };

  // The reactive loop; it also keeps the mission's progress and ends the run.
  reactive::ReactiveController controller(c.reactive, c.clf, c.robot);
  system::MissionProgress mission(goals, c.system.goal_tolerance, c.system.no_progress_time,
                                  c.turning != system::Turning::kNone, c.system.no_plan_time);
  system::CommandMetrics command_metrics(c.system.stop_speed, goals.back());
  const auto expected =
      static_cast<std::size_t>(std::min(c.system.time_limit * c.reactive.rate + 16.0, 4.0e6));
  r.commands.reserve(expected);
  r.tick_us.reserve(expected);
  stats.tick_lateness_us.reserve(expected);
  stats.tick_period_us.reserve(expected);
  auto reactive_loop = [&](const std::stop_token& token) {
    const double period = 1.0 / c.reactive.rate;
    std::size_t k = 0;
    double previous_start = std::numeric_limits<double>::quiet_NaN();
    std::shared_ptr<const planning::Plan> plan;
    double plan_time = 0.0;
    // The global layer's measures, swapped with the planning loop's buffer:
    // the two buffers keep their capacity, so a tick does not allocate.
    std::vector<system::CycleRecord> measures;
    while (!token.stop_requested() && !done.load()) {
      const double deadline = static_cast<double>(k) * period;
      std::this_thread::sleep_until(clock.at(deadline));
      const auto wall0 = std::chrono::steady_clock::now();
      const double t = clock.seconds(wall0);
      stats.tick_lateness_us.push_back(1e6 * (t - deadline));
      if (std::isfinite(previous_start)) stats.tick_period_us.push_back(1e6 * (t - previous_start));
      previous_start = t;
      ++k;
      if (t - deadline >= period) {
        ++stats.missed_deadlines;
        k = static_cast<std::size_t>(std::floor(t / period)) + 1;
      }
      const std::optional<StampedPose> pose = robot.latest_pose();
      {
        const std::lock_guard<std::mutex> lock(shared.mutex);
        if (shared.plan != plan) {
          // Freed by the planning loop (the capacity is reserved: no allocation).
          if (plan && shared.retired.size() < shared.retired.capacity())
            shared.retired.push_back(std::move(plan));
          plan = shared.plan;
        }
        plan_time = shared.plan_time;
        measures.swap(shared.field_measures);
      }
      if (plan) mission.plan_published(plan_time);
      for (const system::CycleRecord& m : measures)
        mission.field_measure(m.t, m.cost_to_go, m.field_revision);
      measures.clear();
      const StampedPose p =
          pose ? *pose : StampedPose{Pose2{}, -std::numeric_limits<double>::max()};
      const reactive::ReactiveOutput out = controller.tick(p.pose, p.t, t, plan, plan_time);
      robot.send(out, t);
      r.tick_us.push_back(
          std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - wall0)
              .count());
      r.commands.push_back({t, out.command, out.behavior, out.waypose_index});
      const bool fresh = pose && t - pose->t <= c.reactive.max_pose_age && pose->pose.is_finite();
      // Without a fresh pose the robot's position is unknown: count it as at the
      // goal, so watchdog stops are not taken for walk-and-stop events.
      command_metrics.add(t, out, fresh ? p.pose.position() : goals.back());
      system::MissionProgress::Event event = system::MissionProgress::Event::kNone;
      if (fresh) event = mission.update(t, p.pose.position());
      {
        const std::lock_guard<std::mutex> lock(shared.mutex);
        shared.following = plan;
        shared.waypose_index = out.waypose_index;
        shared.command = out.command;
        shared.goal_index = mission.goal_index();
      }
      r.sim_time = t;
      if (event == system::MissionProgress::Event::kCompleted) {
        r.reached_goal = true;
        r.mission_completed = true;
        status = system::RunStatus::kCompleted;
      } else if (event == system::MissionProgress::Event::kFailed) {
        status = system::RunStatus::kFailed;  // the reason is written after the join
      } else if (t > c.system.time_limit) {
        status = system::RunStatus::kTimeout;
      } else if (options.cancel != nullptr && options.cancel->load()) {
        status = system::RunStatus::kCancelled;
        r.reason = "the run was cancelled";
      }
      if (status) done.store(true);
    }
  };

  {
    std::jthread planner_thread(planning_loop);
    std::jthread reactive_thread(reactive_loop);
    reactive_thread.join();  // returns once the reactive loop set done
  }                          // the planner thread is stopped and joined here

  r.goals_reached = mission.goal_index();
  r.status = status.value_or(system::RunStatus::kTimeout);
  if (r.status == system::RunStatus::kTimeout) {
    r.reason = system::timeout_reason(c.system.time_limit, r.goals_reached, goals.size(),
                                      system::RunMode::kRealtime);
  }
  if (r.status == system::RunStatus::kFailed) {
    r.reason =
        mission.failure_reason(cycles.empty() ? "none" : planning::to_string(cycles.back().status));
  }
  command_metrics.write(r);
  r.cycles = std::move(cycles);
  {
    const std::lock_guard<std::mutex> lock(shared.mutex);
    r.last_plan = shared.plan;
  }
  system::collect_planning_record(std::move(planning), r);
  return r;
}

system::SimResult simulate_realtime(const system::SimConfig& c, const RealtimeOptions& options,
                                    RealtimeStats& stats) {
  system::validate_config(c);
  const system::TrueWorld truth(*c.world, c.map.terrain, c.robot.footprint_radius);
  const RunClock clock;
  SimulatedRobot robot(c, truth, clock);
  robot.start();
  system::SimResult r = run_realtime(c, truth, robot, clock, options, stats);
  robot.stop();
  if (r.status == system::RunStatus::kInvalid) return r;
  robot.write(r);
  // The planner goal in force at each trajectory sample.
  std::size_t i = 0;
  for (auto& s : r.trajectory) {
    while (i + 1 < r.cycles.size() && r.cycles[i + 1].t <= s.t) ++i;
    s.planner_goal = r.cycles.empty() ? c.goals.front() : r.cycles[i].goal;
  }
  return r;
}

}  // namespace clfnav::runtime
