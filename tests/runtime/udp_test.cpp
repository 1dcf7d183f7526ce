#include <array>
#include <atomic>
#include <cstdio>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <clfnav/core/random.hpp>
#include <clfnav/runtime/udp.hpp>

#include "support/floor_world.hpp"
#include "support/mission.hpp"

namespace clfnav::runtime {
namespace {

Endpoint loopback_any() {
  return parse_endpoint("127.0.0.1:0");
}

link::StatePacket state(std::uint32_t sequence, double x) {
  link::StatePacket s;
  s.sequence = sequence;
  s.x = x;
  s.y = 3.0;
  s.set_yaw(0.0);
  return s;
}

/// 8 x 6 m flat floor.
map::GridMap floor_map() {
  return test::floor_world(8.0, 6.0);
}

/// A run across @p w (floor_map) from (1.5, 3) to (6.5, 3) for @p time_limit seconds.
system::SimConfig floor_run(const map::GridMap& w, double time_limit) {
  system::SimConfig c;
  c.world = &w;
  c.start = {1.5, 3.0, 0.0};
  c.goals = {{6.5, 3.0}};
  c.system.time_limit = time_limit;
  return c;
}

/// A free loopback port (bound and released at once) for an end that binds later.
Endpoint free_loopback_port() {
  const UdpSocket probe(loopback_any());
  return probe.local();
}

/// Sends @p bytes and gives the receive thread time to read them.
void send(UdpSocket& from, const Endpoint& to, std::span<const std::uint8_t> bytes) {
  ASSERT_TRUE(from.send_to(to, bytes));
}

void settle() {
  std::this_thread::sleep_for(std::chrono::milliseconds(60));
}

TEST(Endpoint, ParsesAndRefusesWithReasons) {
  EXPECT_EQ(parse_endpoint("127.0.0.1:31000").to_string(), "127.0.0.1:31000");
  EXPECT_EQ(parse_endpoint("localhost:5").to_string(), "127.0.0.1:5");
  EXPECT_THROW((void)parse_endpoint("127.0.0.1"), std::invalid_argument);
  EXPECT_THROW((void)parse_endpoint("127.0.0.1:70000"), std::invalid_argument);
  EXPECT_THROW((void)parse_endpoint("robot.local:1"), std::invalid_argument);
}

TEST(UdpRobotLink, CountsAndDropsEveryBadPacket) {
  UdpSocket robot(loopback_any());
  const RunClock clock;
  UdpRobotLink link(loopback_any(), robot.local(), clock);
  const Endpoint to = link.local();
  EXPECT_FALSE(link.latest_pose());
  send(robot, to, link::encode(state(5, 1.0)));
  send(robot, to, link::encode(state(5, 9.0)));  // duplicate
  send(robot, to, link::encode(state(4, 9.0)));  // reordered (older)
  auto corrupt = link::encode(state(6, 9.0));
  corrupt[30] ^= 0x01;
  send(robot, to, corrupt);
  const auto whole = link::encode(state(7, 9.0));
  send(robot, to, std::span(whole).first(50));  // truncated
  link::StatePacket nan = state(8, 9.0);
  nan.y = NAN;
  send(robot, to, link::encode(nan));
  link::StatePacket far = state(9, 9.0);
  far.x = 5e6;
  send(robot, to, link::encode(far));
  settle();
  const link::LinkCounters c = link.counters();
  EXPECT_EQ(c.received, 7u);
  EXPECT_EQ(c.accepted, 1u);
  EXPECT_EQ(c.refused[static_cast<std::size_t>(link::WireError::kSequence)], 2u);
  EXPECT_EQ(c.refused[static_cast<std::size_t>(link::WireError::kChecksum)], 1u);
  EXPECT_EQ(c.refused[static_cast<std::size_t>(link::WireError::kSize)], 1u);
  EXPECT_EQ(c.refused[static_cast<std::size_t>(link::WireError::kNotFinite)], 1u);
  EXPECT_EQ(c.refused[static_cast<std::size_t>(link::WireError::kImplausible)], 1u);
  // Only the one good packet was acted on.
  ASSERT_TRUE(link.latest_pose());
  EXPECT_EQ(link.latest_pose()->pose.x, 1.0);
  // Silence counts a timeout, after which a restarted robot is accepted.
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  EXPECT_EQ(link.counters().timeouts, 1u);
  send(robot, to, link::encode(state(1, 2.0)));
  settle();
  EXPECT_EQ(link.latest_pose()->pose.x, 2.0);
}

std::size_t refused(const link::LinkCounters& c, link::WireError e) {
  return c.refused[static_cast<std::size_t>(e)];
}

/// Collects a link's warnings (they come from its receiving thread).
struct Warnings {
  std::mutex mutex;
  std::vector<std::string> lines;
  LinkWarning sink() {
    return [this](const std::string& why) {
      const std::lock_guard<std::mutex> lock(mutex);
      lines.push_back(why);
    };
  }
  bool any(const std::string& part) {
    const std::lock_guard<std::mutex> lock(mutex);
    for (const std::string& l : lines) {
      if (l.find(part) != std::string::npos) return true;
    }
    return false;
  }
};

// A host that is not the robot cannot move the planner's pose: a state from
// 127.0.0.2 (another loopback address) is refused under "source", counted,
// and named once in a warning; --peer-any-port accepts another port of the
// robot's address but still no other address.
TEST(UdpRobotLink, RefusesStatesFromAnyoneButThePeer) {
  UdpSocket robot(loopback_any());
  UdpSocket spoofer(parse_endpoint("127.0.0.2:0"));
  UdpSocket robot_other_port(loopback_any());
  const RunClock clock;
  Warnings warnings;
  UdpLinkOptions options;
  options.warn = warnings.sink();
  UdpRobotLink link(loopback_any(), robot.local(), clock, options);
  send(robot, link.local(), link::encode(state(1, 1.0)));
  settle();
  send(spoofer, link.local(), link::encode(state(2, 7.0)));
  send(spoofer, link.local(), link::encode(state(3, 7.0)));
  send(robot_other_port, link.local(), link::encode(state(4, 7.0)));
  settle();
  const link::LinkCounters c = link.counters();
  EXPECT_EQ(c.accepted, 1u);
  EXPECT_EQ(refused(c, link::WireError::kSource), 3u);
  ASSERT_TRUE(link.latest_pose());
  EXPECT_EQ(link.latest_pose()->pose.x, 1.0);  // never the spoofed 7.0
  EXPECT_TRUE(warnings.any("refusing packets from 127.0.0.2:"));
  EXPECT_EQ(link.record().peer, robot.local().to_string());

  options.security.any_port = true;
  UdpRobotLink any_port(loopback_any(), robot.local(), clock, options);
  send(robot_other_port, any_port.local(), link::encode(state(1, 2.0)));
  send(spoofer, any_port.local(), link::encode(state(2, 7.0)));
  settle();
  EXPECT_EQ(any_port.counters().accepted, 1u);
  EXPECT_EQ(refused(any_port.counters(), link::WireError::kSource), 1u);
  EXPECT_EQ(any_port.latest_pose()->pose.x, 2.0);
  EXPECT_EQ(any_port.record().peer, "127.0.0.1:*");
}

/// A key with every byte @p b.
link::Key key_of(std::uint8_t b) {
  link::Key k;
  k.bytes.fill(b);
  return k;
}

/// Waits up to 0.5 s for a command on @p robot; decodes it with @p key.
std::optional<link::CommandPacket> receive_command(UdpSocket& robot, const link::Key& key,
                                                   link::SessionWords& words) {
  std::array<std::uint8_t, 512> buffer{};
  const std::size_t n = robot.receive(buffer, 0.5);
  link::WireError e = link::WireError::kNone;
  return link::decode_command({buffer.data(), n}, key, words, e);
}

// With a key, a packet from the right address is still refused when its tag
// is another key's, when it is a replay (of this session, or recorded in an
// earlier run), when a bit flipped or when it is plain; none moves the pose.
TEST(UdpRobotLink, WithAKeyRefusesWrongTagsReplaysFlippedBitsAndPlainPackets) {
  const link::Key key = key_of(0x5A);
  UdpSocket robot(loopback_any());
  const RunClock clock;
  Warnings warnings;
  UdpLinkOptions options;
  options.security.key = key;
  options.warn = warnings.sink();
  UdpRobotLink link(loopback_any(), robot.local(), clock, options);
  const Endpoint to = link.local();
  // The handshake: the robot's first state is held off (it has not heard
  // the planner), the planner's command echoes the robot's session, and
  // from then on the robot's states echo the planner's and are acted on.
  link::Session session(0x0000123400005678ULL, [] { return std::uint64_t{0x9ABC}; });
  send(robot, to, link::encode(state(1, 1.0), key, session.outgoing()));
  settle();
  EXPECT_EQ(link.counters().unconfirmed, 1u);
  EXPECT_FALSE(link.latest_pose());
  link.send(reactive::ReactiveOutput{}, 0.0);
  link::SessionWords words;
  const auto cmd = receive_command(robot, key, words);
  ASSERT_TRUE(cmd);
  EXPECT_EQ(words.echo, 0x0000123400005678ULL);
  ASSERT_EQ(session.admit(words, cmd->sequence), link::Session::Verdict::kFresh);
  const auto good = link::encode(state(2, 1.5), key, session.outgoing());
  send(robot, to, good);
  settle();
  ASSERT_TRUE(link.latest_pose());
  EXPECT_EQ(link.latest_pose()->pose.x, 1.5);

  send(robot, to, link::encode(state(3, 7.0), key_of(0x5B), session.outgoing()));  // other key
  send(robot, to, good);                                                           // replayed
  auto flipped = link::encode(state(4, 7.0), key, session.outgoing());
  flipped[50] ^= 0x04U;
  send(robot, to, flipped);
  send(robot, to,
       link::encode(state(5, 7.0), key,
                    {session.outgoing().session, words.session + 1}));  // earlier run
  send(robot, to, link::encode(state(6, 7.0)));                         // plain
  settle();
  const link::LinkCounters c = link.counters();
  EXPECT_EQ(c.accepted, 1u);
  EXPECT_EQ(refused(c, link::WireError::kTag), 1u);
  EXPECT_EQ(refused(c, link::WireError::kSequence), 1u);
  EXPECT_EQ(refused(c, link::WireError::kChecksum), 1u);
  EXPECT_EQ(refused(c, link::WireError::kStale), 1u);
  EXPECT_EQ(refused(c, link::WireError::kUnauthenticated), 1u);
  EXPECT_EQ(link.latest_pose()->pose.x, 1.5);
  EXPECT_TRUE(warnings.any("fail authentication"));
  EXPECT_TRUE(warnings.any("made for another run of this end"));
  EXPECT_TRUE(warnings.any("unauthenticated"));
  EXPECT_TRUE(link.record().authenticated);
}

/// What both ends of a link gave, run in one process over loopback as
/// `clfnav serve` (run_realtime over a UdpRobotLink) and `clfnav robot`
/// (UdpRobotEnd, the simulated biped) run them.
struct LinkRun {
  system::SimResult planned, walked;
  link::LinkCounters serve, robot;
  system::LinkRecord serve_record, robot_record;
  std::uint64_t states_sent{0};
};

LinkRun run_both_ends(const system::SimConfig& c, UdpLinkOptions serve_options = {},
                      UdpRobotOptions robot_options = {}) {
  const system::TrueWorld truth(*c.world, c.map.terrain, c.robot.footprint_radius);
  const RunClock clock;  // the run's time limit counts from here
  const Endpoint robot_at = free_loopback_port();
  UdpRobotLink link(loopback_any(), robot_at, clock, std::move(serve_options));
  UdpRobotEnd robot(c, truth, robot_at, link.local(), clock, std::move(robot_options));
  LinkRun r;
  std::thread robot_thread([&] { r.walked = robot.run(); });
  RealtimeStats stats;
  r.planned = run_realtime(c, truth, link, clock, {}, stats);
  robot_thread.join();
  r.serve = link.counters();
  r.robot = robot.counters();
  r.serve_record = link.record();
  r.robot_record = robot.record();
  r.states_sent = robot.states_sent();
  return r;
}

// Two ends with different keys, or a key on one end only, say so at once
// (the first packets fail) instead of standing silent.
TEST(UdpRobotLink, AKeyMismatchIsReportedByBothEnds) {
  const map::GridMap w = floor_map();
  const system::SimConfig c = floor_run(w, 0.6);
  for (const bool robot_has_key : {true, false}) {
    Warnings serve_says, robot_says;
    UdpLinkOptions serve_options;
    serve_options.security.key = key_of(1);
    serve_options.warn = serve_says.sink();
    UdpRobotOptions robot_options;
    if (robot_has_key) robot_options.security.key = key_of(2);
    robot_options.warn = robot_says.sink();
    const LinkRun r = run_both_ends(c, serve_options, robot_options);
    EXPECT_NE(r.planned.status, system::RunStatus::kCompleted);
    EXPECT_EQ(r.serve.accepted, 0u);
    EXPECT_EQ(r.robot.accepted, 0u);
    if (robot_has_key) {
      EXPECT_TRUE(serve_says.any("do not have the same key")) << "robot_has_key " << robot_has_key;
      EXPECT_TRUE(robot_says.any("do not have the same key"));
      EXPECT_GT(refused(r.serve, link::WireError::kTag), 0u);
    } else {
      EXPECT_TRUE(serve_says.any("the peer has none"));
      EXPECT_TRUE(robot_says.any("the peer has a key and this end has none"));
      EXPECT_GT(refused(r.serve, link::WireError::kUnauthenticated), 0u);
      EXPECT_GT(refused(r.robot, link::WireError::kBadVersion), 0u);
    }
  }
}

// The whole serve side over loopback against a faulty robot: lossy,
// duplicating, reordering and corrupting for 1 s, then silent. Commands
// flow while states arrive, turn into stop commands within the pose age
// once the robot is silent, and nothing crashes.
TEST(UdpRobotLink, FaultyThenSilentRobotGetsStopCommandsInTime) {
  const map::GridMap w = floor_map();
  const system::SimConfig c = floor_run(w, 2.0);
  const system::TrueWorld truth(w, c.map.terrain, c.robot.footprint_radius);
  UdpSocket robot(loopback_any());
  const RunClock clock;
  UdpRobotLink link(loopback_any(), robot.local(), clock);
  const Endpoint to = link.local();
  constexpr double kSilentAfter = 1.0;

  std::atomic<bool> stop{false};
  std::vector<std::pair<double, link::CommandPacket>> received;
  std::thread peer([&] {
    Rng rng(3);
    std::uint32_t sequence = 0;
    std::array<std::uint8_t, 256> buffer{};
    double next = 0.0;
    while (!stop.load()) {
      const double t = clock.now();
      if (t >= next && t < kSilentAfter) {
        next = t + 0.01;
        const auto bytes = link::encode(state(++sequence, 1.5));
        const double u = rng.uniform(0.0, 1.0);
        if (u < 0.2) continue;  // lost
        if (u < 0.3) {          // corrupted
          auto bad = bytes;
          bad[rng.uniform_index(bad.size())] ^= 0x40;
          robot.send_to(to, bad);
          continue;
        }
        robot.send_to(to, bytes);
        if (u < 0.4) robot.send_to(to, bytes);  // duplicated
        if (u < 0.5 && sequence > 2)            // an old one arrives late
          robot.send_to(to, link::encode(state(sequence - 2, 1.5)));
      }
      const std::size_t n = robot.receive(buffer, 0.002);
      if (n > 0) {
        link::WireError e = link::WireError::kNone;
        if (auto cmd = link::decode_command({buffer.data(), n}, e))
          received.emplace_back(clock.now(), *cmd);
      }
    }
  });
  RealtimeStats stats;
  const system::SimResult r = run_realtime(c, truth, link, clock, {}, stats);
  stop.store(true);
  peer.join();
  EXPECT_EQ(r.status, system::RunStatus::kTimeout);
  const link::LinkCounters counters = link.counters();
  EXPECT_GT(counters.accepted, 40u);
  EXPECT_GT(counters.refused[static_cast<std::size_t>(link::WireError::kChecksum)], 0u);
  EXPECT_GT(counters.refused[static_cast<std::size_t>(link::WireError::kSequence)], 0u);
  EXPECT_EQ(counters.timeouts, 1u);
  ASSERT_GT(received.size(), 300u);
  std::size_t moving = 0, stopped_late = 0;
  for (const auto& [t, cmd] : received) {
    if (t < kSilentAfter && cmd.behavior != link::WireBehavior::kStop) ++moving;
    if (t > kSilentAfter + c.reactive.max_pose_age + 0.02) {
      ASSERT_EQ(cmd.behavior, link::WireBehavior::kStop) << "at t = " << t;
      ASSERT_EQ(cmd.command(), BodyCommand{});
      ++stopped_late;
    }
  }
  EXPECT_GT(moving, 50u) << "the robot was never told to walk while it was heard";
  EXPECT_GT(stopped_late, 100u);
}

// Both ends of the link in one process over loopback: the planner's
// (run_realtime over a UdpRobotLink) and the robot's (UdpRobotEnd, the
// simulated biped), as `clfnav serve` and `clfnav robot` run them.
TEST(UdpRobotEnd, TheTwoEndsCompleteAMissionOverLoopback) {
  const map::GridMap w = test::box_floor();
  system::SimConfig c = test::box_floor_mission(w, 5, 40.0);
  c.clf.k_r2 = 1.0;  // walk briskly: the test runs in wall time
  const LinkRun r = run_both_ends(c);
  EXPECT_EQ(r.planned.status, system::RunStatus::kCompleted) << r.planned.reason;
  EXPECT_FALSE(r.planned.true_path_measured);  // the planner sees pose estimates only
  EXPECT_EQ(r.serve.refused_total(), 0u);
  EXPECT_EQ(r.walked.status, system::RunStatus::kCompleted) << r.walked.reason;
  EXPECT_TRUE(r.walked.mission_completed);
  EXPECT_TRUE(r.walked.true_path_measured);
  EXPECT_EQ(r.walked.collisions, 0u);
  EXPECT_GT(r.walked.distance_travelled, 3.0);
  EXPECT_FALSE(r.walked.trajectory.empty());
  EXPECT_GT(r.states_sent, 100u);
  EXPECT_GT(r.robot.accepted, 100u);
  EXPECT_EQ(r.robot.refused_total(), 0u);
}

// The same with a key on both ends: every packet authenticated, none
// refused, a few held off until the handshake.
TEST(UdpRobotEnd, TheTwoEndsCompleteAMissionWithAKey) {
  const map::GridMap w = test::box_floor();
  system::SimConfig c = test::box_floor_mission(w, 5, 40.0);
  c.clf.k_r2 = 1.0;
  UdpLinkOptions serve_options;
  serve_options.security.key = key_of(0x33);
  UdpRobotOptions robot_options;
  robot_options.security.key = key_of(0x33);
  const LinkRun r = run_both_ends(c, serve_options, robot_options);
  EXPECT_EQ(r.planned.status, system::RunStatus::kCompleted) << r.planned.reason;
  EXPECT_EQ(r.walked.status, system::RunStatus::kCompleted) << r.walked.reason;
  EXPECT_EQ(r.walked.collisions, 0u);
  EXPECT_EQ(r.serve.refused_total(), 0u);
  EXPECT_EQ(r.robot.refused_total(), 0u);
  EXPECT_GT(r.serve.accepted, 100u);
  EXPECT_GT(r.robot.accepted, 100u);
  EXPECT_LT(r.serve.unconfirmed + r.robot.unconfirmed, 20u);
  EXPECT_TRUE(r.serve_record.authenticated);
  EXPECT_TRUE(r.robot_record.authenticated);
}

// The robot's end of the link restarts mid-mission (new session, sequence
// numbers from 1, silent for the pause): the planner sees one silence, stops
// the robot meanwhile, takes up the new session and the mission completes;
// the robot ends on the planner's arrival.
TEST(UdpRobotEnd, ARestartOfTheRobotsLinkMidMissionIsTakenUp) {
  const map::GridMap w = test::box_floor();
  system::SimConfig c = test::box_floor_mission(w, 5, 40.0);
  c.clf.k_r2 = 1.0;
  for (const bool keyed : {false, true}) {
    std::atomic<bool> restart{false};
    UdpLinkOptions serve_options;
    UdpRobotOptions robot_options;
    if (keyed) serve_options.security.key = robot_options.security.key = key_of(0x44);
    robot_options.restart = &restart;
    std::thread trigger([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(1500));
      restart.store(true);
    });
    const LinkRun r = run_both_ends(c, serve_options, robot_options);
    trigger.join();
    EXPECT_EQ(r.planned.status, system::RunStatus::kCompleted) << "keyed " << keyed;
    EXPECT_EQ(r.walked.status, system::RunStatus::kCompleted) << r.walked.reason;
    EXPECT_EQ(r.walked.collisions, 0u);
    EXPECT_EQ(r.robot_record.restarts, 1u);
    EXPECT_GE(r.serve.timeouts, 1u) << "the pause is longer than the silence timeout";
    EXPECT_FALSE(restart.load()) << "the request is taken";
    EXPECT_EQ(r.serve_record.unsafe_commands, 0u);
    EXPECT_GT(r.serve_record.stop_commands, 3u);
    EXPECT_EQ(r.serve.refused_total(), 0u) << "no fault was injected";
  }
}

// A walking command sent while the newest state is older than the watchdog's
// limit is counted as unsafe (the soak test's check that it never happens);
// stop commands are counted as such.
TEST(UdpRobotLink, CountsStopsAndWalkingCommandsOnAStalePose) {
  UdpSocket robot(loopback_any());
  const RunClock clock;
  UdpLinkOptions options;
  options.max_pose_age = 0.05;
  UdpRobotLink link(loopback_any(), robot.local(), clock, options);
  reactive::ReactiveOutput walk;
  walk.behavior = reactive::Behavior::kWalk;
  walk.command = {0.3, 0.0, 0.0};
  link.send(walk, clock.now());  // no state yet
  EXPECT_EQ(link.record().unsafe_commands, 1u);
  send(robot, link.local(), link::encode(state(1, 1.5)));
  settle();
  link.send(walk, clock.now());  // fresh, if this thread was not held up for 50 ms
  link.send(reactive::ReactiveOutput{}, clock.now());
  EXPECT_LE(link.record().unsafe_commands, 2u);
  EXPECT_EQ(link.record().stop_commands, 1u);
  const std::uint64_t before = link.record().unsafe_commands;
  std::this_thread::sleep_for(std::chrono::milliseconds(80));
  // Stamped with an old tick time or a new one: judged when it leaves.
  link.send(walk, link.latest_pose()->t);
  EXPECT_EQ(link.record().unsafe_commands, before + 1);
  EXPECT_EQ(link.record().sent, 4u);
  options.max_pose_age = 0.0;
  EXPECT_THROW(UdpRobotLink(loopback_any(), robot.local(), clock, options), ParameterError);
}

/// A fresh scratch path for a key file.
std::string scratch_key_path(const std::string& name) {
  const std::string path = ::testing::TempDir() + "clfnav_key_" + name;
  std::remove(path.c_str());
  return path;
}

TEST(KeyFile, KeygenWritesAPrivateKeyThatReadsBack) {
  const std::string path = scratch_key_path("new");
  write_key_file(path);
  struct stat st {};
  ASSERT_EQ(::stat(path.c_str(), &st), 0);
  EXPECT_EQ(st.st_mode & 0777, 0600u);
  const link::Key key = read_key_file(path);
  EXPECT_NE(key.bytes, link::Key{}.bytes);
  EXPECT_THROW(write_key_file(path), std::runtime_error);  // never overwritten
  const std::string other = scratch_key_path("other");
  write_key_file(other);
  EXPECT_NE(read_key_file(other).bytes, key.bytes);
}

/// The message read_key_file() throws for @p path.
std::string key_file_error(const std::string& path) {
  try {
    (void)read_key_file(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(KeyFile, RefusesLoosePermissionsMissingFilesAndBadContents) {
  const std::string path = scratch_key_path("loose");
  write_key_file(path);
  ASSERT_EQ(::chmod(path.c_str(), 0644), 0);
  const std::string loose = key_file_error(path);
  EXPECT_NE(loose.find("readable or writable by group or others (mode 0644)"), std::string::npos)
      << loose;
  EXPECT_NE(loose.find("chmod 600"), std::string::npos) << loose;
  ASSERT_EQ(::chmod(path.c_str(), 0620), 0);
  EXPECT_NE(key_file_error(path).find("mode 0620"), std::string::npos);
  ASSERT_EQ(::chmod(path.c_str(), 0400), 0);
  EXPECT_EQ(key_file_error(path), "");  // owner-only is fine
  EXPECT_NE(key_file_error(path + ".missing").find("No such file"), std::string::npos);
  const std::string bad = scratch_key_path("bad");
  {
    std::FILE* f = std::fopen(bad.c_str(), "w");
    ASSERT_NE(f, nullptr);
    std::fputs("not a key\n", f);
    std::fclose(f);
  }
  ASSERT_EQ(::chmod(bad.c_str(), 0600), 0);
  const std::string content = key_file_error(bad);
  EXPECT_NE(content.find("64 hexadecimal digits"), std::string::npos) << content;
  EXPECT_NE(content.find("clfnav keygen"), std::string::npos) << content;
  EXPECT_NE(key_file_error(::testing::TempDir()).find("not a regular file"), std::string::npos);
}

TEST(UdpRobotEnd, RefusesABadGoalAndStopsWhenCancelled) {
  const map::GridMap w = test::box_floor();
  system::SimConfig c = test::box_floor_mission(w, 1, 60.0);
  c.goals = {{3.7, 4.0}};  // inside the box
  const system::TrueWorld truth(w, c.map.terrain, c.robot.footprint_radius);
  const RunClock clock;
  UdpSocket planner(loopback_any());
  UdpRobotEnd bad(c, truth, loopback_any(), planner.local(), clock);
  const system::SimResult invalid = bad.run();
  EXPECT_EQ(invalid.status, system::RunStatus::kInvalid);
  EXPECT_NE(invalid.reason.find("in collision"), std::string::npos) << invalid.reason;
  c.goals = {{5.0, 3.0}};
  const std::atomic<bool> cancel{true};
  UdpRobotOptions cancelling;
  cancelling.cancel = &cancel;
  UdpRobotEnd cancelled(c, truth, loopback_any(), planner.local(), clock, cancelling);
  const system::SimResult r = cancelled.run();
  EXPECT_EQ(r.status, system::RunStatus::kCancelled);
  EXPECT_EQ(r.reason, "the run was cancelled");
  UdpRobotOptions no_rate;
  no_rate.rate = 0.0;
  EXPECT_THROW(UdpRobotEnd(c, truth, loopback_any(), planner.local(), clock, no_rate),
               ParameterError);
  UdpRobotOptions no_pause;
  no_pause.restart_pause = 0.0;
  EXPECT_THROW(UdpRobotEnd(c, truth, loopback_any(), planner.local(), clock, no_pause),
               ParameterError);
}

}  // namespace
}  // namespace clfnav::runtime
