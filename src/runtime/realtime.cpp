#include <algorithm>
#include <cmath>
#include <limits>

#include <clfnav/core/fields.hpp>
#include <clfnav/runtime/realtime.hpp>
#include <clfnav/system/navigator.hpp>

namespace clfnav::runtime {

// --- SimulatedRobot --------------------------------------------------------

SimulatedRobot::SimulatedRobot(const system::SimConfig& config, const system::TrueWorld& truth,
                               const RunClock& clock, double rate)
    : clock_(clock), rate_(rate), biped_(config, truth) {
  if (!(rate >= 1.0 && rate <= 10000.0))
    throw ParameterError("SimulatedRobot rate = " + format_value(rate) +
                         " Hz is invalid: must be in [1, 10000]");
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
      true_pose = biped_.walk(t, command_);
      pose_ = StampedPose{biped_.estimate(true_pose), t};
    }
    biped_.measure(true_pose);
    if (t >= next_sample) {
      next_sample = t + 1.0 / 30.0;
      biped_.sample(
          t, true_pose,
          Vec2{std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()});
    }
  }
}

void SimulatedRobot::write(system::SimResult& r) const {
  biped_.write(r);
}

system::LoopTiming loop_timing(const RealtimeStats& stats) {
  system::LoopTiming t;
  t.jitter_us = system::quantiles(stats.tick_lateness_us.items());
  t.period_us = system::quantiles(stats.tick_period_us.items());
  t.missed_deadlines = stats.missed_deadlines;
  t.planner_skipped_cycles = stats.planner_skipped_cycles;
  t.late_stops = stats.late_stops;
  return t;
}

// --- run_realtime ----------------------------------------------------------

namespace {

/// What the two loops share, under one short lock.
struct Shared {
  std::mutex mutex;
  std::shared_ptr<const planning::Plan> plan;  ///< newest plan (planning -> reactive).
  double plan_time{-std::numeric_limits<double>::infinity()};
  system::ReactiveState state;  ///< the reactive loop's progress (reactive -> planning).
  std::vector<system::CycleRecord> field_measures;  ///< global layer's progress (-> reactive).
  /// Plans the reactive loop let go of (reactive -> planning), so that their
  /// memory is freed on the planning thread, not within a 300 Hz tick.
  std::vector<std::shared_ptr<const planning::Plan>> retired;
};

/// The planning and the reactive loop of one run, driving one Navigator:
/// its plan step on the planning thread, its react step on the reactive
/// thread. The reactive loop also ends the run.
class Loops {
 public:
  Loops(const system::SimConfig& c, RobotLink& robot, const RunClock& clock,
        const RealtimeOptions& options, RealtimeStats& stats)
      : c_(c),
        robot_(robot),
        clock_(clock),
        options_(options),
        stats_(stats),
        navigator_(c, system::RunMode::kRealtime) {
    const auto expected =
        static_cast<std::size_t>(std::min(c.system.time_limit * c.reactive.rate + 16.0, 4.0e6));
    navigator_.reserve(expected);
    stats_.tick_lateness_us.reserve(expected);
    stats_.tick_period_us.reserve(expected);
    shared_.retired.reserve(64);
  }

  void planning_loop(const std::stop_token& token);
  void reactive_loop(const std::stop_token& token);

  /// After both loops have ended.
  system::SimResult finish() {
    {
      // The newest plan, which the reactive loop may not have taken yet.
      const std::lock_guard<std::mutex> lock(shared_.mutex);
      (void)navigator_.take_plan(shared_.plan, shared_.plan_time);
    }
    return navigator_.finish();
  }

 private:
  /// A pose estimate recent enough to act on at time @p t.
  [[nodiscard]] bool fresh(const std::optional<StampedPose>& pose, double t) const {
    return pose && t - pose->t <= c_.reactive.max_pose_age && pose->pose.is_finite();
  }

  const system::SimConfig& c_;
  RobotLink& robot_;
  const RunClock& clock_;
  const RealtimeOptions& options_;
  RealtimeStats& stats_;
  system::Navigator navigator_;
  Shared shared_;
  std::atomic<bool> done_{false};
};

void Loops::planning_loop(const std::stop_token& token) {
  const double period = 1.0 / c_.system.planner_rate;
  std::size_t k = 0;
  std::size_t cycles = 0;
  std::vector<std::shared_ptr<const planning::Plan>> retired;
  retired.reserve(64);
  // Every improvement goes to the reactive loop as soon as it is found.
  std::shared_ptr<const planning::Plan> handed;
  const auto hand_over = [&](std::shared_ptr<const planning::Plan> plan) {
    handed = plan;
    const std::lock_guard<std::mutex> lock(shared_.mutex);
    shared_.plan = std::move(plan);
    shared_.plan_time = clock_.now();
  };
  while (!token.stop_requested() && !done_.load()) {
    std::this_thread::sleep_until(clock_.at(static_cast<double>(k) * period));
    if (token.stop_requested() || done_.load()) break;
    const double t = clock_.now();
    // An overrun skips the missed cycles instead of bunching them.
    const auto due = static_cast<std::size_t>(std::floor(t / period));
    if (due > k) stats_.planner_skipped_cycles += due - k;
    k = due + 1;
    const std::optional<StampedPose> pose = robot_.latest_pose();
    if (!fresh(pose, t)) continue;
    system::ReactiveState state;
    {
      const std::lock_guard<std::mutex> lock(shared_.mutex);
      state = shared_.state;
      retired.swap(shared_.retired);
    }
    retired.clear();  // the last references: freed here
    if (state.goal_index >= navigator_.goals().size()) break;
    // The anytime planner refines until the cycle's budget (no convergence
    // stop: an improvement found late in the cycle reaches the robot too).
    planning::StopCondition stop;
    stop.time_budget = options_.planner_budget * period;
    stop.cancel = &done_;
    handed.reset();
    system::PlanStep step = navigator_.plan(t, pose->pose, state, stop, hand_over);
    // The cycle's exact plan is its last improvement, already handed over:
    // the robot link is told of it, the reactive loop keeps what it has.
    const bool already_handed = step.plan && handed &&
                                step.plan->status == planning::PlanStatus::kExact &&
                                step.plan->cost == handed->cost;
    robot_.planner_status(step.cycle.status);
    robot_.cycle(step.cycle, already_handed ? handed : step.plan, navigator_.planning());
    if (already_handed) step.plan.reset();
    {
      const std::lock_guard<std::mutex> lock(shared_.mutex);
      if (step.plan) {
        shared_.plan = std::move(step.plan);
        shared_.plan_time = clock_.now();
      }
      if (step.cycle.has_field) shared_.field_measures.push_back(step.cycle);
    }
    if (options_.after_cycle) options_.after_cycle(cycles++);
  }
}

void Loops::reactive_loop(const std::stop_token& token) {
  const double period = 1.0 / c_.reactive.rate;
  std::size_t k = 0;
  double previous_start = std::numeric_limits<double>::quiet_NaN();
  // The global layer's measures, swapped with the planning loop's buffer:
  // the two buffers keep their capacity, so a tick does not allocate.
  std::vector<system::CycleRecord> measures;
  while (!token.stop_requested() && !done_.load()) {
    const double deadline = static_cast<double>(k) * period;
    std::this_thread::sleep_until(clock_.at(deadline));
    const auto wall0 = std::chrono::steady_clock::now();
    const double t = clock_.seconds(wall0);
    stats_.tick_lateness_us.push(1e6 * (t - deadline));
    if (std::isfinite(previous_start)) stats_.tick_period_us.push(1e6 * (t - previous_start));
    previous_start = t;
    ++k;
    if (t - deadline >= period) {
      ++stats_.missed_deadlines;
      k = static_cast<std::size_t>(std::floor(t / period)) + 1;
    }
    const std::optional<StampedPose> pose = robot_.latest_pose();
    {
      const std::lock_guard<std::mutex> lock(shared_.mutex);
      if (shared_.plan != navigator_.following()) {
        std::shared_ptr<const planning::Plan> old =
            navigator_.take_plan(shared_.plan, shared_.plan_time);
        // Freed by the planning loop (the capacity is reserved: no allocation).
        if (old && shared_.retired.size() < shared_.retired.capacity())
          shared_.retired.push_back(std::move(old));
      }
      measures.swap(shared_.field_measures);
    }
    for (const system::CycleRecord& m : measures) navigator_.field_measure(m);
    measures.clear();
    const StampedPose p = pose ? *pose : StampedPose{Pose2{}, -std::numeric_limits<double>::max()};
    // Mission progress follows the pose estimates (all a real robot gives).
    const std::optional<Vec2> position =
        fresh(pose, t) ? std::optional<Vec2>(p.pose.position()) : std::nullopt;
    reactive::ReactiveOutput out = navigator_.react(t, p.pose, p.t, position);
    // A tick that ran late (a busy CPU) must not send a walking command
    // resting on a pose the watchdog would now refuse (1 ms of margin for
    // the send itself): a stop goes instead.
    if (out.behavior != reactive::Behavior::kStop &&
        !(pose && clock_.now() + 1e-3 - pose->t <= c_.reactive.max_pose_age)) {
      out = reactive::ReactiveOutput{};
      out.stop_cause = reactive::StopCause::kStalePose;
      ++stats_.late_stops;
    }
    robot_.send(out, t);
    navigator_.tick_took(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - wall0)
            .count());
    {
      const std::lock_guard<std::mutex> lock(shared_.mutex);
      shared_.state = navigator_.reactive_state();
      if (options_.goals_reached != nullptr)
        options_.goals_reached->store(shared_.state.goal_index, std::memory_order_relaxed);
    }
    if (t > c_.system.time_limit) navigator_.stop(system::RunStatus::kTimeout);
    if (options_.cancel != nullptr && options_.cancel->load())
      navigator_.stop(system::RunStatus::kCancelled);
    if (navigator_.done()) done_.store(true);
  }
  // A completed mission's last word is an arrival (the robot's end of a link
  // knows from it that the planner saw the last goal reached too); three, as
  // a datagram may be lost.
  if (navigator_.status() == system::RunStatus::kCompleted) {
    reactive::ReactiveOutput arrived;
    arrived.stop_cause = reactive::StopCause::kArrived;
    for (int i = 0; i < 3; ++i) robot_.send(arrived, clock_.now());
  }
}

}  // namespace

void require_no_movers(const system::SimConfig& c) {
  if (!c.movers.empty())
    throw ParameterError(
        "movers: moving obstacles are simulated in lockstep runs only (clfnav simulate without "
        "--realtime); a real-time run has no perception of them");
}

system::SimResult run_realtime(const system::SimConfig& c, const system::TrueWorld& truth,
                               RobotLink& robot, const RunClock& clock,
                               const RealtimeOptions& options, RealtimeStats& stats) {
  system::validate_config(c);
  require_no_movers(c);
  if (!(options.planner_budget > 0.0 && options.planner_budget <= 1.0))
    throw ParameterError(
        range_error("realtime", "planner_budget", options.planner_budget, open_closed(0, 1)));
  if (auto why = system::check_mission(c, truth, system::mission_goals(c)))
    return system::invalid_run(std::move(*why), system::RunMode::kRealtime);
  stats = RealtimeStats{};
  Loops loops(c, robot, clock, options, stats);
  {
    std::jthread planner_thread([&](const std::stop_token& token) { loops.planning_loop(token); });
    std::jthread reactive_thread([&](const std::stop_token& token) { loops.reactive_loop(token); });
    reactive_thread.join();  // returns once the reactive loop ended the run
  }                          // the planner thread is stopped and joined here
  robot.stand_still(clock.now());
  return loops.finish();
}

system::SimResult simulate_realtime(const system::SimConfig& c, const RealtimeOptions& options,
                                    RealtimeStats& stats) {
  system::validate_config(c);
  require_no_movers(c);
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
