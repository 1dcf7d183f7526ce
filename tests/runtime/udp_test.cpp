#include <array>
#include <atomic>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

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

/// 8 x 6 m flat floor.
map::GridMap floor_map() {
  return test::floor_world(8.0, 6.0);
}

// The whole serve side over loopback against a faulty robot: lossy,
// duplicating, reordering and corrupting for 1 s, then silent. Commands
// flow while states arrive, turn into stop commands within the pose age
// once the robot is silent, and nothing crashes.
TEST(UdpRobotLink, FaultyThenSilentRobotGetsStopCommandsInTime) {
  const map::GridMap w = floor_map();
  system::SimConfig c;
  c.world = &w;
  c.start = {1.5, 3.0, 0.0};
  c.goals = {{6.5, 3.0}};
  c.system.time_limit = 2.0;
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
  const system::TrueWorld truth(w, c.map.terrain, c.robot.footprint_radius);
  const RunClock clock;
  const Endpoint robot_at = [] {
    const UdpSocket probe(loopback_any());  // a free port, released at once
    return probe.local();
  }();
  UdpRobotLink link(loopback_any(), robot_at, clock);
  UdpRobotEnd robot(c, truth, robot_at, link.local(), clock);
  system::SimResult walked;
  std::thread robot_thread([&] { walked = robot.run(); });
  RealtimeStats stats;
  const system::SimResult planned = run_realtime(c, truth, link, clock, {}, stats);
  robot_thread.join();
  EXPECT_EQ(planned.status, system::RunStatus::kCompleted) << planned.reason;
  EXPECT_FALSE(planned.true_path_measured);  // the planner sees pose estimates only
  EXPECT_EQ(link.counters().refused_total(), 0u);
  EXPECT_EQ(walked.status, system::RunStatus::kCompleted) << walked.reason;
  EXPECT_TRUE(walked.mission_completed);
  EXPECT_TRUE(walked.true_path_measured);
  EXPECT_EQ(walked.collisions, 0u);
  EXPECT_GT(walked.distance_travelled, 3.0);
  EXPECT_FALSE(walked.trajectory.empty());
  EXPECT_GT(robot.states_sent(), 100u);
  EXPECT_GT(robot.counters().accepted, 100u);
  EXPECT_EQ(robot.counters().refused_total(), 0u);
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
  UdpRobotEnd cancelled(c, truth, loopback_any(), planner.local(), clock,
                        {.command_timeout = 0.2, .rate = 200.0, .cancel = &cancel});
  const system::SimResult r = cancelled.run();
  EXPECT_EQ(r.status, system::RunStatus::kCancelled);
  EXPECT_EQ(r.reason, "the run was cancelled");
  EXPECT_THROW(UdpRobotEnd(c, truth, loopback_any(), planner.local(), clock, {.rate = 0.0}),
               ParameterError);
}

}  // namespace
}  // namespace clfnav::runtime
