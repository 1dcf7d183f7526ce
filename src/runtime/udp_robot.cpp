#include <algorithm>
#include <array>
#include <chrono>
#include <limits>
#include <thread>

#include <clfnav/core/fields.hpp>
#include <clfnav/runtime/udp.hpp>
#include <clfnav/system/navigator.hpp>

namespace clfnav::runtime {
namespace {
/// [s] after the goals are reached, a planner silent this long has finished
/// (a short silence is a link hiccup, and the planner may still need a state
/// to see the last goal reached).
constexpr double kCompletionSilence = 1.0;
}  // namespace

UdpRobotEnd::UdpRobotEnd(const system::SimConfig& config, const system::TrueWorld& truth,
                         const Endpoint& bind, const Endpoint& peer, const RunClock& clock,
                         UdpRobotOptions options)
    : c_(config),
      truth_(truth),
      clock_(clock),
      options_(options),
      socket_(bind),
      peer_(peer),
      robot_(config, truth, clock),
      gate_(peer, options_.security, options_.warn) {
  if (!(options.command_timeout > 0.0)) {
    throw ParameterError(
        range_error("udp_robot", "command_timeout", options.command_timeout, positive_or_inf()));
  }
  if (!(options.restart_pause > 0.0)) {
    throw ParameterError(
        range_error("udp_robot", "restart_pause", options.restart_pause, positive_or_inf()));
  }
  if (!(options.rate > 0.0 && options.rate <= 2000.0))
    throw ParameterError(range_error("udp_robot", "rate", options.rate, open_closed(0, 2000)));
}

std::optional<StampedPose> UdpRobotEnd::send_state() {
  const std::optional<StampedPose> pose = robot_.latest_pose();
  if (!pose) return pose;
  link::StatePacket s;
  s.sequence = ++sequence_;
  s.timestamp = pose->t;
  s.x = pose->pose.x;
  s.y = pose->pose.y;
  s.set_yaw(pose->pose.theta);
  if (socket_.send_to(peer_, gate_.frame(s))) ++states_sent_;
  return pose;
}

bool UdpRobotEnd::restart_link(double t) {
  robot_.send(reactive::ReactiveOutput{}, t);  // the gait controller stands meanwhile
  const double until = t + options_.restart_pause;
  while (clock_.now() < until) {
    if (options_.cancel != nullptr && options_.cancel->load()) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  // What queued while this end was down is what a restarted process, with
  // a new socket, would never read: dropped, counted as stale.
  std::array<std::uint8_t, 2048> buffer{};
  while (socket_.receive(buffer, 0.0) > 0) gate_.discard_stale();
  gate_.restart();
  sequence_ = 0;
  ++restarts_;
  return true;
}

system::SimResult UdpRobotEnd::run() {
  system::validate_config(c_);
  require_no_movers(c_);
  const std::vector<Vec2> goals = system::mission_goals(c_);
  if (auto why = system::check_mission(c_, truth_, goals))
    return system::invalid_run(std::move(*why), system::RunMode::kRealtime);
  robot_.start();
  // The planner is the judge of failure; this end only sees the goals reached
  // (it hears of no plan: no no-plan watchdog).
  system::SystemParams rules = c_.system;
  rules.no_plan_time = std::numeric_limits<double>::infinity();
  system::MissionProgress mission(goals,
                                  c_.turning != system::Turning::kNone
                                      ? system::MissionProgress::GoalKind::kCheckpoint
                                      : system::MissionProgress::GoalKind::kGoal,
                                  rules);
  std::array<std::uint8_t, 2048> buffer{};
  const double period = 1.0 / options_.rate;
  double next_send = 0.0;
  double last_command = 0.0;
  bool silent = false;
  bool reached = false;
  double t = 0.0;
  system::RunStatus status = system::RunStatus::kTimeout;
  while (true) {
    t = clock_.now();
    if (options_.cancel != nullptr && options_.cancel->load()) {
      status = system::RunStatus::kCancelled;
      break;
    }
    if (t > c_.system.time_limit) break;
    if (options_.restart != nullptr && options_.restart->exchange(false)) {
      if (!restart_link(t)) continue;  // cancelled: ends at the top of the loop
      t = clock_.now();
      last_command = t;
      silent = true;  // standing until the planner answers the new session
      next_send = t;
    }
    Endpoint from;
    const std::size_t n = socket_.receive(buffer, std::max(0.0, next_send - t), &from);
    t = clock_.now();
    if (n > 0) {
      if (const std::optional<link::CommandPacket> cmd = gate_.admit_command(buffer, n, from)) {
        reactive::ReactiveOutput out;
        out.command = cmd->behavior == link::WireBehavior::kStop ? BodyCommand{} : cmd->command();
        robot_.send(out, t);
        last_command = t;
        silent = false;
        // The planner saw the arrival too (a stop for any other cause, such
        // as a pose that arrived late, does not end the run).
        if (reached && cmd->behavior == link::WireBehavior::kStop &&
            cmd->stop_cause == static_cast<std::uint8_t>(reactive::StopCause::kArrived)) {
          status = system::RunStatus::kCompleted;
          break;
        }
      }
    }
    if (reached && silent && t - last_command > kCompletionSilence) {
      status = system::RunStatus::kCompleted;  // the planner finished and went quiet
      break;
    }
    if (!silent && t - last_command > options_.command_timeout) {
      // The planner went silent: stand still until it is back.
      silent = true;
      gate_.peer_silent();
      robot_.send(reactive::ReactiveOutput{}, t);
    }
    if (t >= next_send) {
      next_send = t + period;
      const std::optional<StampedPose> pose = send_state();
      if (pose && !reached &&
          mission.update(t, pose->pose.position()) == system::MissionProgress::Event::kCompleted)
        reached = true;
    }
  }
  robot_.stop();
  system::SimResult r;
  robot_.write(r);
  r.mode = system::RunMode::kRealtime;
  r.status = status;
  r.reached_goal = r.mission_completed = reached;
  r.goals_reached = mission.goal_index();
  r.sim_time = t;
  r.reason = system::stop_reason(status, c_.system.time_limit, r.goals_reached, goals.size(),
                                 system::RunMode::kRealtime);
  return r;
}

system::LinkRecord UdpRobotEnd::record() const {
  system::LinkRecord r = link_record("robot", gate_, states_sent_);
  r.restarts = restarts_;
  return r;
}

}  // namespace clfnav::runtime
