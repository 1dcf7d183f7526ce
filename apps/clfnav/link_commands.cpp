#include "clfnav/link_commands.hpp"

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>

#include <clfnav/link/wire.hpp>
#include <clfnav/runtime/udp.hpp>
#include <clfnav/system/navigator.hpp>
#include <clfnav/system/run_record.hpp>

#include "clfnav/cli_util.hpp"
#include "clfnav/plan_command.hpp"
#include "clfnav/simulate_command.hpp"

namespace clfnav::app {
namespace {

std::atomic<bool> g_interrupted{false};

void on_signal(int /*signal*/) {
  g_interrupted.store(true);
}

/// SIGINT and SIGTERM end the run cleanly (summary written, sockets closed).
void install_signal_handlers() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}

runtime::Endpoint endpoint_option(const std::string& option, const std::string& text) {
  try {
    return runtime::parse_endpoint(text);
  } catch (const std::invalid_argument& e) {
    throw UsageError(fmt::format("{}: {}", option, e.what()));
  }
}

/// summary.json in @p out_dir (when set) and one line on stdout.
void write_record(const std::string& out_dir, const system::RunRecord& record) {
  if (!out_dir.empty()) {
    ensure_directory(out_dir);
    std::ofstream(out_dir + "/summary.json") << system::to_json(record) << "\n";
  }
  std::printf("%s\n", system::to_json(record, -1).c_str());
}

struct LinkOptions {
  std::string scenario;
  std::string bind;
  std::string peer;
  std::string out;
  std::string seed;
  std::vector<std::string> overrides;
  double timeout{0.25};
  double rate{200.0};
};

void add_common(CLI::App* cmd, LinkOptions& o, const char* bind_default, const char* peer_default) {
  o.bind = bind_default;
  o.peer = peer_default;
  cmd->add_option("scenario", o.scenario, "Scenario YAML")->required();
  cmd->add_option("--bind", o.bind, fmt::format("Local HOST:PORT (default {})", bind_default))
      ->type_name("HOST:PORT");
  cmd->add_option("--peer", o.peer, fmt::format("Peer HOST:PORT (default {})", peer_default))
      ->type_name("HOST:PORT");
  cmd->add_option("--out", o.out, "Write summary.json here")->type_name("DIR");
  cmd->add_option("--seed", o.seed, "Seed (default: the scenario's)")->type_name("N");
  cmd->add_option("--set", o.overrides, "Override a parameter (repeatable)")
      ->type_name("KEY=VALUE");
}

int run_serve(const LinkOptions& o) {
  const runtime::Endpoint bind = endpoint_option("--bind", o.bind);
  const runtime::Endpoint peer = endpoint_option("--peer", o.peer);
  require_positive_option("--silence-timeout", o.timeout);
  const std::unique_ptr<PreparedRun> run = prepare_run(o.scenario, o.seed, o.overrides);
  const system::TrueWorld world(run->world.map, run->config.map.terrain,
                                run->config.robot.footprint_radius);
  install_signal_handlers();
  const runtime::RunClock clock;
  runtime::UdpRobotLink robot(bind, peer, clock, {o.timeout});
  std::fprintf(stderr, "clfnav serve: %s: states on %s, commands to %s\n",
               run->scenario.name.c_str(), robot.local().to_string().c_str(),
               peer.to_string().c_str());
  runtime::RealtimeOptions options;
  options.cancel = &g_interrupted;
  runtime::RealtimeStats stats;
  const auto t0 = std::chrono::steady_clock::now();
  const system::SimResult r =
      runtime::run_realtime(run->config, world, robot, clock, options, stats);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // Leave the robot standing: the reactive loop has ended.
  for (int k = 0; k < 3; ++k) robot.send(reactive::ReactiveOutput{}, clock.now());
  system::RunRecord record = system::make_run_record(run->config, r, run->scenario.name, wall);
  if (r.status != system::RunStatus::kInvalid) record.timing = runtime::loop_timing(stats);
  record.link = runtime::link_record("serve", robot.counters(), robot.commands_sent());
  write_record(o.out, record);
  if (r.status == system::RunStatus::kCompleted || r.status == system::RunStatus::kCancelled)
    return kExitOk;
  std::fprintf(stderr, "clfnav serve: %s: %s\n", std::string(system::to_string(r.status)).c_str(),
               r.reason.c_str());
  return r.status == system::RunStatus::kInvalid ? kExitUsage : kExitNoPlan;
}

int run_robot(const LinkOptions& o) {
  const runtime::Endpoint bind = endpoint_option("--bind", o.bind);
  const runtime::Endpoint peer = endpoint_option("--peer", o.peer);
  require_positive_option("--command-timeout", o.timeout);
  require_positive_option("--rate", o.rate);
  if (o.rate > 2000.0) throw UsageError("--rate: must be at most 2000 Hz");
  const std::unique_ptr<PreparedRun> run = prepare_run(o.scenario, o.seed, o.overrides);
  const system::SimConfig& c = run->config;
  const system::TrueWorld truth(run->world.map, c.map.terrain, c.robot.footprint_radius);
  const std::vector<Vec2> goals = system::mission_goals(c);
  if (auto why = system::check_mission(c, truth, goals)) throw UsageError(o.scenario + ": " + *why);
  install_signal_handlers();
  const runtime::RunClock clock;
  runtime::UdpSocket socket(bind);
  runtime::SimulatedRobot robot(c, truth, clock);
  robot.start();
  std::fprintf(stderr, "clfnav robot: %s: commands on %s, states to %s\n",
               run->scenario.name.c_str(), socket.local().to_string().c_str(),
               peer.to_string().c_str());
  system::MissionProgress mission(goals, c.system.goal_tolerance, c.system.no_progress_time,
                                  c.turning != system::Turning::kNone);
  link::LinkCounters counters;
  link::SequenceFilter filter;
  std::array<std::uint8_t, 2048> buffer{};
  const double period = 1.0 / o.rate;
  double next_send = 0.0;
  double last_command = 0.0;
  bool silent = false;
  bool completed = false;
  std::uint32_t sequence = 0;
  std::uint64_t states_sent = 0, commands_applied = 0;
  double t = 0.0;
  std::string status = "timeout";
  while (true) {
    t = clock.now();
    if (g_interrupted.load()) {
      status = "cancelled";
      break;
    }
    if (t > c.system.time_limit) break;
    const std::size_t n = socket.receive(buffer, std::max(0.0, next_send - t));
    t = clock.now();
    if (n > 0) {
      ++counters.received;
      link::WireError error = link::WireError::kSize;
      std::optional<link::CommandPacket> cmd;
      if (n <= buffer.size()) cmd = link::decode_command({buffer.data(), n}, error);
      if (cmd && !filter.accept(cmd->sequence)) {
        error = link::WireError::kSequence;
        cmd.reset();
      }
      if (cmd) {
        ++counters.accepted;
        reactive::ReactiveOutput out;
        out.command = cmd->behavior == link::WireBehavior::kStop ? BodyCommand{} : cmd->command();
        robot.send(out, t);
        ++commands_applied;
        last_command = t;
        silent = false;
        if (completed && cmd->behavior == link::WireBehavior::kStop) {
          status = "completed";
          break;
        }
      } else {
        counters.refuse(error);
      }
    }
    if (completed && silent) {
      status = "completed";  // the planner finished and went quiet
      break;
    }
    if (!silent && t - last_command > o.timeout) {
      // The planner went silent: stand still until it is back.
      silent = true;
      ++counters.timeouts;
      filter.reset();
      robot.send(reactive::ReactiveOutput{}, t);
    }
    if (t >= next_send) {
      next_send = t + period;
      if (const auto pose = robot.latest_pose()) {
        link::StatePacket s;
        s.sequence = ++sequence;
        s.timestamp = pose->t;
        s.x = pose->pose.x;
        s.y = pose->pose.y;
        s.set_yaw(pose->pose.theta);
        const auto bytes = link::encode(s);
        if (socket.send_to(peer, bytes)) ++states_sent;
        if (!completed &&
            mission.update(t, pose->pose.position()) == system::MissionProgress::Event::kCompleted)
          completed = true;
      }
    }
  }
  robot.stop();
  system::SimResult r;
  robot.write(r);
  r.mode = system::RunMode::kRealtime;
  r.status = status == "completed"   ? system::RunStatus::kCompleted
             : status == "cancelled" ? system::RunStatus::kCancelled
                                     : system::RunStatus::kTimeout;
  r.reached_goal = r.mission_completed = completed;
  r.goals_reached = mission.goal_index();
  r.sim_time = t;
  if (r.status == system::RunStatus::kTimeout)
    r.reason = system::timeout_reason(c.system.time_limit, r.goals_reached, goals.size(),
                                      system::RunMode::kRealtime);
  system::RunRecord record = system::make_run_record(c, r, run->scenario.name, t);
  record.link = runtime::link_record("robot", counters, states_sent);
  write_record(o.out, record);
  (void)commands_applied;
  if (r.status == system::RunStatus::kCompleted || r.status == system::RunStatus::kCancelled)
    return kExitOk;
  std::fprintf(stderr, "clfnav robot: %s\n", r.reason.c_str());
  return kExitNoPlan;
}

}  // namespace

std::function<int()> add_serve_command(CLI::App& app) {
  auto o = std::make_shared<LinkOptions>();
  CLI::App* cmd = app.add_subcommand(
      "serve",
      "Run the planning (5 Hz) and reactive (300 Hz) loops in real time against a robot over UDP "
      "(docs/wire.md): states in on --bind, commands out to --peer. Bad packets are counted and "
      "dropped; a robot silent for longer than reactive.max_pose_age gets stop commands. Ends when "
      "the mission completes or fails, at the scenario's time limit, or on SIGINT. Exit 3 when "
      "the mission does not complete.");
  add_common(cmd, *o, "127.0.0.1:31000", "127.0.0.1:30000");
  cmd->add_option("--silence-timeout", o->timeout,
                  "Seconds without a valid state that count as a link timeout (default 0.25)")
      ->type_name("S");
  return [o] {
    return run_serve(*o);
  };
}

std::function<int()> add_robot_command(CLI::App& app) {
  auto o = std::make_shared<LinkOptions>();
  CLI::App* cmd = app.add_subcommand(
      "robot",
      "The simulated ALIP biped of a scenario behind the UDP wire format (docs/wire.md): "
      "commands in on --bind, states out to --peer at --rate. Stands still when no valid "
      "command arrives for --command-timeout. Ends once the mission's goals are reached and a "
      "stop command arrives, at the scenario's time limit, or on SIGINT; summary.json has the "
      "true path's collisions. Exit 3 when the mission does not complete.");
  add_common(cmd, *o, "127.0.0.1:30000", "127.0.0.1:31000");
  o->timeout = 0.2;
  cmd->add_option("--command-timeout", o->timeout,
                  "Seconds without a valid command before standing still (default 0.2)")
      ->type_name("S");
  cmd->add_option("--rate", o->rate, "State packets per second (default 200)")->type_name("HZ");
  return [o] {
    return run_robot(*o);
  };
}

}  // namespace clfnav::app
