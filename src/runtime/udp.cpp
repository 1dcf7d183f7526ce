#include <array>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <stdexcept>

#include <arpa/inet.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <clfnav/core/fields.hpp>
#include <clfnav/runtime/udp.hpp>

namespace clfnav::runtime {

std::string Endpoint::to_string() const {
  std::array<char, INET_ADDRSTRLEN> text{};
  ::inet_ntop(AF_INET, &address.sin_addr, text.data(), text.size());
  return std::string(text.data()) + ":" + std::to_string(ntohs(address.sin_port));
}

Endpoint parse_endpoint(const std::string& text) {
  const std::size_t colon = text.rfind(':');
  if (colon == std::string::npos) throw std::invalid_argument("'" + text + "' is not HOST:PORT");
  std::string host = text.substr(0, colon);
  const std::string port_text = text.substr(colon + 1);
  unsigned port = 0;
  const auto r = std::from_chars(port_text.data(), port_text.data() + port_text.size(), port);
  if (port_text.empty() || r.ec != std::errc() || r.ptr != port_text.data() + port_text.size() ||
      port > 65535)
    throw std::invalid_argument("'" + text + "': port '" + port_text + "' is not in 0-65535");
  if (host == "localhost") host = "127.0.0.1";
  Endpoint e;
  e.address.sin_family = AF_INET;
  e.address.sin_port = htons(static_cast<std::uint16_t>(port));
  if (::inet_pton(AF_INET, host.c_str(), &e.address.sin_addr) != 1)
    throw std::invalid_argument("'" + text + "': host '" + host + "' is not a dotted IPv4 address");
  return e;
}

namespace {
const sockaddr* as_sockaddr(const sockaddr_in& a) {
  return reinterpret_cast<const sockaddr*>(&a);  // the POSIX socket API's own idiom
}
}  // namespace

UdpSocket::UdpSocket(const Endpoint& bind) {
  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0)
    throw std::runtime_error(std::string("cannot open a UDP socket: ") + std::strerror(errno));
  if (::bind(fd_, as_sockaddr(bind.address), sizeof(bind.address)) != 0) {
    const int e = errno;
    ::close(fd_);
    throw std::runtime_error("cannot bind UDP " + bind.to_string() + ": " + std::strerror(e));
  }
}

UdpSocket::~UdpSocket() {
  if (fd_ >= 0) ::close(fd_);
}

Endpoint UdpSocket::local() const {
  Endpoint e;
  socklen_t n = sizeof(e.address);
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&e.address), &n);
  return e;
}

bool UdpSocket::send_to(const Endpoint& peer, std::span<const std::uint8_t> bytes) noexcept {
  const ssize_t n = ::sendto(fd_, bytes.data(), bytes.size(), MSG_DONTWAIT,
                             as_sockaddr(peer.address), sizeof(peer.address));
  return n == static_cast<ssize_t>(bytes.size());
}

std::size_t UdpSocket::receive(std::span<std::uint8_t> buffer, double timeout_s,
                               Endpoint* from) noexcept {
  pollfd p{fd_, POLLIN, 0};
  const int ms = timeout_s <= 0.0 ? 0 : static_cast<int>(timeout_s * 1000.0 + 0.5);
  if (::poll(&p, 1, ms) <= 0 || (p.revents & POLLIN) == 0) return 0;
  sockaddr_in source{};
  socklen_t len = sizeof(source);
  const ssize_t n = ::recvfrom(fd_, buffer.data(), buffer.size(), MSG_TRUNC,
                               reinterpret_cast<sockaddr*>(&source), &len);
  if (n <= 0) return 0;
  if (from != nullptr) from->address = source;
  return static_cast<std::size_t>(n);
}

// --- UdpRobotLink ----------------------------------------------------------

UdpRobotLink::UdpRobotLink(const Endpoint& bind, const Endpoint& peer, const RunClock& clock,
                           UdpLinkOptions options)
    : socket_(bind),
      peer_(peer),
      clock_(clock),
      options_(options),
      gate_(peer, options_.security, options_.warn) {
  if (!(options.silence_timeout > 0.0)) {
    throw ParameterError(
        range_error("udp_link", "silence_timeout", options.silence_timeout, positive_or_inf()));
  }
  if (!(options.max_pose_age > 0.0)) {
    throw ParameterError(
        range_error("udp_link", "max_pose_age", options.max_pose_age, positive_or_inf()));
  }
  thread_ = std::jthread([this](const std::stop_token& token) { receive_loop(token); });
}

UdpRobotLink::~UdpRobotLink() {
  thread_.request_stop();
  if (thread_.joinable()) thread_.join();
}

void UdpRobotLink::receive_loop(const std::stop_token& token) {
  std::array<std::uint8_t, 2048> buffer{};
  double last_valid = clock_.now();
  bool silent = false;
  while (!token.stop_requested()) {
    Endpoint from;
    const std::size_t n = socket_.receive(buffer, 0.01, &from);
    const double now = clock_.now();
    const std::lock_guard<std::mutex> lock(mutex_);
    if (n > 0) {
      if (const std::optional<link::StatePacket> state = gate_.admit_state(buffer, n, from)) {
        pose_ = StampedPose{state->pose(), now};
        state_sequence_ = state->sequence;
        last_valid = now;
        silent = false;
      }
    }
    if (!silent && now - last_valid > options_.silence_timeout) {
      // The robot went silent: count it once (a restarted sender is heard again).
      silent = true;
      gate_.peer_silent();
    }
  }
}

std::optional<StampedPose> UdpRobotLink::latest_pose() {
  const std::lock_guard<std::mutex> lock(mutex_);
  return pose_;
}

void UdpRobotLink::planner_status(planning::PlanStatus status) {
  planner_status_.store(static_cast<std::uint8_t>(status));
}

void UdpRobotLink::send(const reactive::ReactiveOutput& out, double t) {
  link::CommandPacket p;
  p.sequence = ++command_sequence_;
  p.timestamp = t;
  p.behavior = out.behavior == reactive::Behavior::kWalk          ? link::WireBehavior::kWalk
               : out.behavior == reactive::Behavior::kTurnInPlace ? link::WireBehavior::kTurnInPlace
                                                                  : link::WireBehavior::kStop;
  p.planner_status = planner_status_.load();
  p.stop_cause = static_cast<std::uint8_t>(out.stop_cause);
  p.waypose_index = static_cast<std::uint32_t>(out.waypose_index);
  p.v_x = out.command.v_x;
  p.v_y = out.command.v_y;
  p.yaw_rate = out.command.yaw_rate;
  p.waypose_x = out.target.x;
  p.waypose_y = out.target.y;
  p.waypose_theta = out.target_theta;
  const std::lock_guard<std::mutex> lock(mutex_);
  p.torso_yaw = pose_ ? pose_->pose.theta : 0.0;
  p.state_sequence = state_sequence_;
  if (!socket_.send_to(peer_, gate_.frame(p))) return;
  ++sent_;
  // Judged at the moment it leaves (not at the tick time the watchdog used):
  // a tick that took too long is caught too.
  if (p.behavior == link::WireBehavior::kStop) {
    ++stops_sent_;
  } else if (!pose_ || clock_.now() - pose_->t > options_.max_pose_age) {
    ++unsafe_sent_;
  }
}

void UdpRobotLink::stand_still(double t) {
  for (int k = 0; k < 3; ++k) send(reactive::ReactiveOutput{}, t);
}

link::LinkCounters UdpRobotLink::counters() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  return gate_.counters();
}

system::LinkRecord UdpRobotLink::record() const {
  const std::lock_guard<std::mutex> lock(mutex_);
  system::LinkRecord r = link_record("serve", gate_, sent_.load());
  r.stop_commands = stops_sent_;
  r.unsafe_commands = unsafe_sent_;
  return r;
}

}  // namespace clfnav::runtime
