// udp_chaos: a fault-injecting UDP relay between `clfnav serve` and
// `clfnav robot` on loopback, for the soak test (scripts/soak_udp.sh).
//
// serve <-> [--serve-side socket] udp_chaos [--robot-side socket] <-> robot
//
// Each end's --peer is the relay's socket on its side, so the ends' source
// filters hold. Every datagram from the expected sender gets at most one
// fault, drawn from a seeded stream: lost, duplicated (sent twice in a row),
// reordered (held until the next datagram of its direction has been sent,
// then sent after it; sent as it is after 0.1 s without one), or corrupted
// (one bit flipped after the 24-byte header, so the CRC-32 catches it).
// Delay spikes hold every datagram of both directions for --spike-length
// seconds every --spike-every seconds and release them in order. The figures
// of every fault, per direction, go to --report as one JSON object when the
// relay ends (SIGINT, SIGTERM or --duration). Until an end has sent its first
// datagram it may not be listening yet: what comes for it before is counted
// as `unready` and not relayed.
#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <deque>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <poll.h>

#include <clfnav/core/random.hpp>
#include <clfnav/runtime/udp.hpp>

namespace {

using clfnav::runtime::Endpoint;
using clfnav::runtime::UdpSocket;
using Datagram = std::vector<std::uint8_t>;

std::atomic<bool> g_stop{false};
void on_signal(int /*signal*/) {
  g_stop.store(true);
}

constexpr std::size_t kHeaderBytes = 24;  // link::kHeaderSize: corruption stays after it
constexpr double kHoldLimit = 0.1;        // [s] a reordered datagram waits at most this long

struct Faults {
  double loss{0.10};
  double duplicate{0.03};
  double reorder{0.03};
  double corrupt{0.03};
};

/// One direction of the relay and its figures.
struct Direction {
  UdpSocket* in{nullptr};
  UdpSocket* out{nullptr};
  Endpoint sender;  ///< datagrams are relayed only from here.
  Endpoint to;
  std::optional<Datagram> held;  ///< a datagram to reorder.
  double held_since{0.0};
  std::deque<Datagram> spiked;        ///< held by a delay spike.
  const Direction* reverse{nullptr};  ///< the other direction (its sender is this one's receiver).

  std::uint64_t received{0}, forwarded{0}, send_failed{0}, foreign{0}, unready{0};
  std::uint64_t dropped{0}, duplicated{0}, reordered{0}, reorder_unpaired{0}, corrupted{0},
      delayed{0};

  void forward(const Datagram& d) {
    if (out->send_to(to, d)) {
      ++forwarded;
    } else {
      ++send_failed;
    }
  }
  void flush_spiked() {
    for (const Datagram& d : spiked) forward(d);
    spiked.clear();
  }
  void release_held() {
    forward(*held);
    held.reset();
    ++reorder_unpaired;
  }
  [[nodiscard]] std::string json() const {
    char text[512];
    std::snprintf(
        text, sizeof(text),
        "{\"received\":%llu,\"forwarded\":%llu,\"send_failed\":%llu,\"foreign\":%llu,"
        "\"unready\":%llu,"
        "\"dropped\":%llu,\"duplicated\":%llu,\"reordered\":%llu,"
        "\"reorder_unpaired\":%llu,\"corrupted\":%llu,\"delayed\":%llu}",
        static_cast<unsigned long long>(received), static_cast<unsigned long long>(forwarded),
        static_cast<unsigned long long>(send_failed), static_cast<unsigned long long>(foreign),
        static_cast<unsigned long long>(unready), static_cast<unsigned long long>(dropped),
        static_cast<unsigned long long>(duplicated), static_cast<unsigned long long>(reordered),
        static_cast<unsigned long long>(reorder_unpaired),
        static_cast<unsigned long long>(corrupted), static_cast<unsigned long long>(delayed));
    return text;
  }
};

bool same_endpoint(const Endpoint& a, const Endpoint& b) {
  return a.address.sin_addr.s_addr == b.address.sin_addr.s_addr &&
         a.address.sin_port == b.address.sin_port;
}

/// Reads every datagram waiting on @p d's socket and relays it with its fault.
void relay(Direction& d, clfnav::Rng& rng, const Faults& f, bool in_spike, double now) {
  std::array<std::uint8_t, 2048> buffer{};
  while (true) {
    Endpoint from;
    const std::size_t n = d.in->receive(buffer, 0.0, &from);
    if (n == 0) return;
    if (!same_endpoint(from, d.sender)) {
      ++d.foreign;
      continue;
    }
    ++d.received;
    if (d.reverse->received == 0) {
      ++d.unready;
      continue;
    }
    Datagram datagram(buffer.begin(),
                      buffer.begin() + static_cast<long>(std::min(n, buffer.size())));
    if (in_spike) {
      if (d.held) {
        d.spiked.push_back(std::move(*d.held));
        d.held.reset();
        ++d.reorder_unpaired;
      }
      d.spiked.push_back(std::move(datagram));
      ++d.delayed;
      continue;
    }
    if (d.held) {  // the held one goes right after this one, which gets no fault
      d.forward(datagram);
      d.forward(*d.held);
      d.held.reset();
      ++d.reordered;
      continue;
    }
    const double u = rng.uniform01();
    if (u < f.loss) {
      ++d.dropped;
    } else if (u < f.loss + f.duplicate) {
      d.forward(datagram);
      d.forward(datagram);
      ++d.duplicated;
    } else if (u < f.loss + f.duplicate + f.reorder) {
      d.held = std::move(datagram);
      d.held_since = now;
    } else if (u < f.loss + f.duplicate + f.reorder + f.corrupt && datagram.size() > kHeaderBytes) {
      const std::size_t byte = kHeaderBytes + rng.uniform_index(datagram.size() - kHeaderBytes);
      datagram[byte] ^= static_cast<std::uint8_t>(1U << rng.uniform_index(8));
      d.forward(datagram);
      ++d.corrupted;
    } else {
      d.forward(datagram);
    }
  }
}

Endpoint endpoint(const std::string& option, const std::string& text) {
  try {
    return clfnav::runtime::parse_endpoint(text);
  } catch (const std::invalid_argument& e) {
    throw CLI::ValidationError(option, e.what());
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Fault-injecting UDP relay between clfnav serve and clfnav robot (soak tests)"};
  std::string serve_side = "127.0.0.1:32000", serve = "127.0.0.1:31000";
  std::string robot_side = "127.0.0.1:32001", robot = "127.0.0.1:30000";
  std::string report;
  std::uint64_t seed = 1;
  Faults f;
  double spike_every = 10.0, spike_length = 0.3, duration = 0.0;
  app.add_option("--serve-side", serve_side, "Bind: the serve end's --peer")->capture_default_str();
  app.add_option("--serve", serve, "The serve end's --bind")->capture_default_str();
  app.add_option("--robot-side", robot_side, "Bind: the robot end's --peer")->capture_default_str();
  app.add_option("--robot", robot, "The robot end's --bind")->capture_default_str();
  app.add_option("--seed", seed, "Seed of the faults")->capture_default_str();
  app.add_option("--loss", f.loss, "Fraction of datagrams lost")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app.add_option("--duplicate", f.duplicate, "Fraction duplicated")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app.add_option("--reorder", f.reorder, "Fraction reordered")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app.add_option("--corrupt", f.corrupt, "Fraction corrupted")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  app.add_option("--spike-every", spike_every, "Seconds between delay spikes (0: none)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--spike-length", spike_length, "Seconds a spike holds every datagram")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--duration", duration, "End after this many seconds (0: at SIGTERM)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--report", report, "Write the figures here as JSON (default: stdout)");
  CLI11_PARSE(app, argc, argv);
  if (f.loss + f.duplicate + f.reorder + f.corrupt > 1.0) {
    std::fprintf(stderr, "udp_chaos: the fault fractions add up to more than 1\n");
    return 2;
  }
  if (spike_every > 0.0 && spike_length >= spike_every) {
    std::fprintf(stderr, "udp_chaos: --spike-length must be shorter than --spike-every\n");
    return 2;
  }
  try {
    UdpSocket to_serve(endpoint("--serve-side", serve_side));
    UdpSocket to_robot(endpoint("--robot-side", robot_side));
    Direction states;  // robot -> serve
    states.in = &to_robot;
    states.out = &to_serve;
    states.sender = endpoint("--robot", robot);
    states.to = endpoint("--serve", serve);
    Direction commands;  // serve -> robot
    commands.in = &to_serve;
    commands.out = &to_robot;
    commands.sender = states.to;
    commands.to = states.sender;
    states.reverse = &commands;
    commands.reverse = &states;
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    clfnav::Rng rng_states(clfnav::Rng(seed).derive(1));
    clfnav::Rng rng_commands(clfnav::Rng(seed).derive(2));
    const auto t0 = std::chrono::steady_clock::now();
    std::uint64_t spikes = 0;
    bool was_in_spike = false;
    double now = 0.0;
    while (!g_stop.load()) {
      now = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (duration > 0.0 && now >= duration) break;
      // Spikes end each interval: [k * every - length, k * every).
      const bool in_spike = spike_every > 0.0 && spike_length > 0.0 &&
                            std::fmod(now, spike_every) >= spike_every - spike_length;
      if (in_spike && !was_in_spike) ++spikes;
      if (!in_spike && was_in_spike) {
        states.flush_spiked();
        commands.flush_spiked();
      }
      was_in_spike = in_spike;
      for (Direction* d : {&states, &commands}) {
        if (!d->held || now - d->held_since <= kHoldLimit) continue;
        if (in_spike) {  // a spike holds it with the others
          d->spiked.push_back(std::move(*d->held));
          d->held.reset();
          ++d->reorder_unpaired;
        } else {
          d->release_held();
        }
      }
      std::array<pollfd, 2> fds{pollfd{to_robot.native_handle(), POLLIN, 0},
                                pollfd{to_serve.native_handle(), POLLIN, 0}};
      if (::poll(fds.data(), fds.size(), 2) > 0) {
        if ((fds[0].revents & POLLIN) != 0) relay(states, rng_states, f, in_spike, now);
        if ((fds[1].revents & POLLIN) != 0) relay(commands, rng_commands, f, in_spike, now);
      }
    }
    // What is still held is delivered: every datagram is accounted for.
    for (Direction* d : {&states, &commands}) {
      d->flush_spiked();
      if (d->held) d->release_held();
    }
    char head[256];
    std::snprintf(head, sizeof(head),
                  "{\"seed\":%llu,\"seconds\":%.3f,\"loss\":%g,\"duplicate\":%g,\"reorder\":%g,"
                  "\"corrupt\":%g,\"spike_every_s\":%g,\"spike_length_s\":%g,\"spikes\":%llu,",
                  static_cast<unsigned long long>(seed), now, f.loss, f.duplicate, f.reorder,
                  f.corrupt, spike_every, spike_length, static_cast<unsigned long long>(spikes));
    const std::string text = std::string(head) + "\"states\":" + states.json() +
                             ",\"commands\":" + commands.json() + "}\n";
    if (report.empty()) {
      std::fputs(text.c_str(), stdout);
    } else {
      std::ofstream(report) << text;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "udp_chaos: %s\n", e.what());
    return 2;
  }
  return 0;
}
