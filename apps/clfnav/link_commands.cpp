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

#include <clfnav/runtime/udp.hpp>
#include <clfnav/system/run_record.hpp>

#include "clfnav/cli_util.hpp"
#include "clfnav/plan_command.hpp"
#include "clfnav/simulate_command.hpp"

namespace clfnav::app {
namespace {

std::atomic<bool> g_interrupted{false};
std::atomic<bool> g_restart{false};
static_assert(std::atomic<bool>::is_always_lock_free, "set from a signal handler");

void on_signal(int /*signal*/) {
  g_interrupted.store(true);
}

void on_restart(int /*signal*/) {
  g_restart.store(true);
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

struct LinkOptions {
  std::string scenario;
  std::string bind;
  std::string peer;
  std::string out;
  std::string seed;
  std::vector<std::string> overrides;
  std::string key_file;
  bool any_port{false};
  double timeout{0.25};
  double rate{200.0};
};

/// One end of the link as a subcommand: its options (scenario, --bind,
/// --peer, --out, --seed, --set and the silence timeout @p timeout_option of
/// @p timeout_default seconds, described by @p timeout_help) into a new @p o.
CLI::App* add_link_command(CLI::App& app, const char* name, const std::string& help,
                           std::shared_ptr<LinkOptions>& o, const char* bind_default,
                           const char* peer_default, const char* timeout_option,
                           double timeout_default, const char* timeout_help) {
  o = std::make_shared<LinkOptions>();
  CLI::App* cmd = app.add_subcommand(name, help);
  o->bind = bind_default;
  o->peer = peer_default;
  o->timeout = timeout_default;
  cmd->add_option("scenario", o->scenario, "Scenario YAML")->required();
  cmd->add_option("--bind", o->bind, fmt::format("Local HOST:PORT (default {})", bind_default))
      ->type_name("HOST:PORT");
  cmd->add_option("--peer", o->peer, fmt::format("Peer HOST:PORT (default {})", peer_default))
      ->type_name("HOST:PORT");
  cmd->add_option("--out", o->out, "Write summary.json here")->type_name("DIR");
  cmd->add_option("--seed", o->seed, "Seed (default: the scenario's)")->type_name("N");
  cmd->add_option("--set", o->overrides, "Override a parameter (repeatable)")
      ->type_name("KEY=VALUE");
  cmd->add_option(timeout_option, o->timeout,
                  fmt::format("{} (default {})", timeout_help, timeout_default))
      ->type_name("S");
  cmd->add_option("--key-file", o->key_file,
                  "Authenticate every packet with the pre-shared key in FILE (version 2 of "
                  "docs/wire.md; both ends need the same key; FILE must not be readable by group "
                  "or others; `clfnav keygen FILE` makes one). Recommended on any interface but "
                  "loopback")
      ->type_name("FILE");
  cmd->add_flag("--peer-any-port", o->any_port,
                "Accept packets from any source port of --peer's address (default: only from "
                "--peer itself)");
  return cmd;
}

/// The link's security from @p o (the key read now: a bad key file stops the
/// program before anything binds) and a warning printer for @p program.
runtime::LinkSecurity link_security(const LinkOptions& o) {
  runtime::LinkSecurity s;
  s.any_port = o.any_port;
  if (!o.key_file.empty()) {
    try {
      s.key = runtime::read_key_file(o.key_file);
    } catch (const std::runtime_error& e) {
      throw UsageError(fmt::format("--key-file: {}", e.what()));
    }
  }
  return s;
}

runtime::LinkWarning link_warning(const char* program) {
  return [program](const std::string& why) {
    std::fprintf(stderr, "clfnav %s: warning: %s\n", program, why.c_str());
  };
}

/// Writes @p record (summary.json in @p out_dir when set, one line on
/// stdout) and gives the exit code of its status.
int finish(const char* program, const std::string& out_dir, const system::RunRecord& record) {
  if (!out_dir.empty()) {
    ensure_directory(out_dir);
    std::ofstream(out_dir + "/summary.json") << system::to_json(record) << "\n";
  }
  std::printf("%s\n", system::to_json(record, -1).c_str());
  if (record.status == system::RunStatus::kCompleted ||
      record.status == system::RunStatus::kCancelled)
    return kExitOk;
  std::fprintf(stderr, "clfnav %s: %s: %s\n", program,
               std::string(system::to_string(record.status)).c_str(), record.reason.c_str());
  return record.status == system::RunStatus::kInvalid ? kExitUsage : kExitNoPlan;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int run_serve(const LinkOptions& o) {
  const runtime::Endpoint bind = endpoint_option("--bind", o.bind);
  const runtime::Endpoint peer = endpoint_option("--peer", o.peer);
  require_positive_option("--silence-timeout", o.timeout);
  runtime::LinkSecurity security = link_security(o);
  const std::unique_ptr<PreparedRun> run = prepare_run(o.scenario, o.seed, o.overrides);
  const system::TrueWorld world(run->world.map, run->config.map.terrain,
                                run->config.robot.footprint_radius);
  install_signal_handlers();
  const runtime::RunClock clock;
  runtime::UdpLinkOptions link_options;
  link_options.silence_timeout = o.timeout;
  link_options.max_pose_age = run->config.reactive.max_pose_age;
  link_options.security = std::move(security);
  link_options.warn = link_warning("serve");
  runtime::UdpRobotLink robot(bind, peer, clock, std::move(link_options));
  std::fprintf(stderr, "clfnav serve: %s: states on %s from %s, commands to %s%s\n",
               run->scenario.name.c_str(), robot.local().to_string().c_str(),
               robot.record().peer.c_str(), peer.to_string().c_str(),
               robot.record().authenticated ? ", authenticated" : "");
  runtime::RealtimeOptions options;
  options.cancel = &g_interrupted;
  runtime::RealtimeStats stats;
  const auto t0 = std::chrono::steady_clock::now();
  const system::SimResult r =
      runtime::run_realtime(run->config, world, robot, clock, options, stats);
  system::RunRecord record =
      system::make_run_record(run->config, r, run->scenario.name, seconds_since(t0));
  if (r.status != system::RunStatus::kInvalid) record.timing = runtime::loop_timing(stats);
  record.link = robot.record();
  return finish("serve", o.out, record);
}

int run_robot(const LinkOptions& o) {
  const runtime::Endpoint bind = endpoint_option("--bind", o.bind);
  const runtime::Endpoint peer = endpoint_option("--peer", o.peer);
  require_positive_option("--command-timeout", o.timeout);
  require_positive_option("--rate", o.rate);
  if (o.rate > 2000.0) throw UsageError("--rate: must be at most 2000 Hz");
  runtime::LinkSecurity security = link_security(o);
  const std::unique_ptr<PreparedRun> run = prepare_run(o.scenario, o.seed, o.overrides);
  const system::SimConfig& c = run->config;
  const system::TrueWorld truth(run->world.map, c.map.terrain, c.robot.footprint_radius);
  install_signal_handlers();
  std::signal(SIGUSR1, on_restart);
  const runtime::RunClock clock;
  runtime::UdpRobotOptions robot_options;
  robot_options.command_timeout = o.timeout;
  robot_options.rate = o.rate;
  robot_options.cancel = &g_interrupted;
  robot_options.restart = &g_restart;
  robot_options.security = std::move(security);
  robot_options.warn = link_warning("robot");
  runtime::UdpRobotEnd robot(c, truth, bind, peer, clock, std::move(robot_options));
  std::fprintf(stderr, "clfnav robot: %s: commands on %s from %s, states to %s%s\n",
               run->scenario.name.c_str(), robot.local().to_string().c_str(),
               robot.record().peer.c_str(), peer.to_string().c_str(),
               robot.record().authenticated ? ", authenticated" : "");
  const auto t0 = std::chrono::steady_clock::now();
  const system::SimResult r = robot.run();
  system::RunRecord record = system::make_run_record(c, r, run->scenario.name, seconds_since(t0));
  record.link = robot.record();
  return finish("robot", o.out, record);
}

}  // namespace

std::function<int()> add_keygen_command(CLI::App& app) {
  auto path = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "keygen",
      "Write a new random key for the UDP link's --key-file to FILE (64 hexadecimal digits, mode "
      "0600; an existing file is never overwritten). Copy it to the other end over a channel you "
      "trust (scp, a provisioning tool), never over the link itself.");
  cmd->add_option("file", *path, "Key file to create")->required()->type_name("FILE");
  return [path] {
    try {
      runtime::write_key_file(*path);
    } catch (const std::runtime_error& e) {
      throw UsageError(e.what());
    }
    std::fprintf(stderr, "clfnav keygen: wrote a new key to %s (mode 0600)\n", path->c_str());
    return kExitOk;
  };
}

std::function<int()> add_serve_command(CLI::App& app) {
  std::shared_ptr<LinkOptions> o;
  add_link_command(
      app, "serve",
      "Run the planning (5 Hz) and reactive (300 Hz) loops in real time against a robot over UDP "
      "(docs/wire.md): states in on --bind, commands out to --peer. Bad packets are counted and "
      "dropped; a robot silent for longer than reactive.max_pose_age gets stop commands. Ends when "
      "the mission completes or fails, at the scenario's time limit, or on SIGINT. Exit 3 when "
      "the mission does not complete.",
      o, "127.0.0.1:31000", "127.0.0.1:30000", "--silence-timeout", 0.25,
      "Seconds without a valid state that count as a link timeout");
  return [o] {
    return run_serve(*o);
  };
}

std::function<int()> add_robot_command(CLI::App& app) {
  std::shared_ptr<LinkOptions> o;
  CLI::App* cmd = add_link_command(
      app, "robot",
      "The simulated ALIP biped of a scenario behind the UDP wire format (docs/wire.md): "
      "commands in on --bind, states out to --peer at --rate. Stands still when no valid "
      "command arrives for --command-timeout. Ends once the mission's goals are reached and the "
      "planner stops it on arrival or is silent for 1 s, at the scenario's time limit, or on "
      "SIGINT; summary.json has the "
      "true path's collisions. SIGUSR1 restarts its end of the link (it stands, is silent for "
      "0.5 s and starts a new session), as a robot's restarted link process would. Exit 3 when the "
      "mission does not complete.",
      o, "127.0.0.1:30000", "127.0.0.1:31000", "--command-timeout", 0.2,
      "Seconds without a valid command before standing still");
  cmd->add_option("--rate", o->rate, "State packets per second (default 200)")->type_name("HZ");
  return [o] {
    return run_robot(*o);
  };
}

}  // namespace clfnav::app
