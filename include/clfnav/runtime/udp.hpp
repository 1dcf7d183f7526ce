#pragma once
/// @file
/// The UDP side of the wire format (link/wire.hpp): a small POSIX datagram
/// socket; the two ends of the link: UdpRobotLink, the RobotLink through
/// which the real-time runner talks to a robot on the other end (paper
/// Sec. VI-B/C: poses in, commands out), and UdpRobotEnd, the simulated
/// robot on that other end (commands in, poses out). Both validate every
/// datagram through a LinkGate (source, size, magic, version, CRC, the tag
/// when a key is set, finite values, plausible ranges, freshness, sequence
/// moving forward) and count and drop bad ones. UdpRobotLink's
/// receive thread stamps good states with the local clock, so the reactive
/// loop's watchdog turns a silent robot into stop commands; UdpRobotEnd
/// stands still when the planner goes silent.

#include <atomic>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <thread>

#include <netinet/in.h>

#include <clfnav/link/wire.hpp>
#include <clfnav/runtime/realtime.hpp>
#include <clfnav/system/run_record.hpp>

namespace clfnav::runtime {

/// An IPv4 address and port.
struct Endpoint {
  sockaddr_in address{};
  [[nodiscard]] std::string to_string() const;
};

/// Parses "HOST:PORT" (dotted IPv4 or "localhost"; port 0-65535, 0: any).
/// Throws std::invalid_argument with the reason.
[[nodiscard]] Endpoint parse_endpoint(const std::string& text);

/// A bound, non-blocking IPv4 UDP socket. Throws std::runtime_error naming
/// the address when it cannot be opened or bound.
class UdpSocket {
 public:
  explicit UdpSocket(const Endpoint& bind);
  ~UdpSocket();
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;

  /// The address actually bound (the port is filled in when 0 was asked).
  [[nodiscard]] Endpoint local() const;
  /// The file descriptor (for poll() over several sockets); owned by this.
  [[nodiscard]] int native_handle() const noexcept { return fd_; }
  /// Sends one datagram; false when the OS refused it (never throws).
  bool send_to(const Endpoint& peer, std::span<const std::uint8_t> bytes) noexcept;
  /// Waits up to @p timeout_s for a datagram; returns its size (0 when none;
  /// datagrams longer than @p buffer are truncated and reported longer).
  std::size_t receive(std::span<std::uint8_t> buffer, double timeout_s,
                      Endpoint* from = nullptr) noexcept;

 private:
  int fd_{-1};
};

/// Who may speak to one end of the link, and how (docs/wire.md, "Security").
struct LinkSecurity {
  /// Accept the peer's address from any source port (for robots whose
  /// source port changes); by default only the peer's address and port.
  bool any_port{false};
  /// Set: authenticated packets (version 2) only, tagged with this key, in
  /// both directions.
  std::optional<link::Key> key;
};

/// Told once per refusal cause that points at a misconfiguration (another
/// sender, a key on one end only, another key, a replay), with a sentence
/// for the operator; called from the receiving thread, with the link's lock
/// held: it must not call back into the link.
using LinkWarning = std::function<void(const std::string&)>;

/// Reads the key in @p path (64 hexadecimal digits, docs/wire.md). Throws
/// std::runtime_error naming the file when it cannot be read, is not a
/// regular file, belongs to another user than this one or root, is readable
/// or writable by group or others, or does not hold a key.
[[nodiscard]] link::Key read_key_file(const std::string& path);

/// Writes a new key from the OS's random source to @p path, created with
/// mode 0600. Throws std::runtime_error when the file exists or cannot be
/// written.
void write_key_file(const std::string& path);

/// A session number from the OS's random source, never 0 (link::Session).
/// The one unseeded random choice of the project: it changes the bytes on
/// the wire, never a result.
[[nodiscard]] std::uint64_t random_session();

/// What one end of the link does with every datagram it reads and writes
/// (docs/wire.md, "Validation"): admits a packet only from the peer, well
/// framed, intact, authentic when a key is set, with finite and plausible
/// values, fresh and in order; counts every refusal by cause; frames the
/// packets it sends in the same format. Not thread-safe: its owner locks.
class LinkGate {
 public:
  /// @p peer: the other end; @p warn may be empty.
  LinkGate(const Endpoint& peer, LinkSecurity security, LinkWarning warn = {});

  /// The state packet in the first @p size bytes of @p datagram from
  /// @p from (size > datagram.size(): truncated), or none when refused.
  std::optional<link::StatePacket> admit_state(std::span<const std::uint8_t> datagram,
                                               std::size_t size, const Endpoint& from);
  /// Likewise for a command packet.
  std::optional<link::CommandPacket> admit_command(std::span<const std::uint8_t> datagram,
                                                   std::size_t size, const Endpoint& from);
  /// The peer went silent past the limit: counts a timeout. A plain link
  /// then accepts a restarted sender's sequence numbers again; an
  /// authenticated one needs no reset (a restarted peer has a new session).
  void peer_silent();
  /// This end restarts (as a restarted process would): a new session number
  /// (a new run half), no memory of the peer's sequence or session; the
  /// counters are kept.
  void restart();
  /// A datagram that arrived while this end was down (a restart): counted
  /// as received and refused as stale, never decoded.
  void discard_stale() noexcept {
    ++counters_.received;
    counters_.refuse(link::WireError::kStale);
  }

  /// The datagram of @p p in this link's format (valid until the next call).
  [[nodiscard]] std::span<const std::uint8_t> frame(const link::StatePacket& p);
  [[nodiscard]] std::span<const std::uint8_t> frame(const link::CommandPacket& p);

  [[nodiscard]] const link::LinkCounters& counters() const noexcept { return counters_; }
  [[nodiscard]] bool authenticated() const noexcept { return security_.key.has_value(); }
  /// Whom packets are accepted from: "HOST:PORT", or "HOST:*" (any_port).
  [[nodiscard]] std::string peer_text() const;

 private:
  template <class Packet, class Plain, class Keyed>
  std::optional<Packet> admit(std::span<const std::uint8_t> datagram, std::size_t size,
                              const Endpoint& from, Plain plain, Keyed keyed);
  [[nodiscard]] bool from_peer(const Endpoint& from) const noexcept;
  void refuse(link::WireError e, std::span<const std::uint8_t> bytes, const Endpoint& from);

  Endpoint peer_;
  LinkSecurity security_;
  LinkWarning warn_;
  link::SequenceFilter filter_;  ///< plain links.
  link::Session session_;        ///< authenticated links.
  link::LinkCounters counters_;
  std::array<bool, link::kWireErrorCount> warned_{};
  std::array<std::uint8_t, link::kAuthStateSize> out_{};  ///< the largest packet.
};

/// The run record's section of one end of the link (@p end: "serve" or
/// "robot"): @p counters and the @p sent datagrams.
[[nodiscard]] system::LinkRecord link_record(std::string end, const LinkGate& gate,
                                             std::uint64_t sent);

/// Options of UdpRobotLink.
struct UdpLinkOptions {
  double silence_timeout{0.25};  ///< [s] no valid state this long counts a timeout.
  /// [s] the watchdog's limit (reactive.max_pose_age): a walking command that
  /// leaves while the newest valid state is older (by this link's clock, at
  /// the moment of sending) is counted as unsafe; the soak test checks that
  /// none does.
  double max_pose_age{0.1};
  LinkSecurity security;  ///< who may send states; the commands' format.
  LinkWarning warn;       ///< told of misconfigurations (LinkGate).
};

/// The robot behind UDP.
class UdpRobotLink final : public RobotLink {
 public:
  /// Binds @p bind and sends commands to @p peer; timestamps on @p clock.
  UdpRobotLink(const Endpoint& bind, const Endpoint& peer, const RunClock& clock,
               UdpLinkOptions options = {});
  ~UdpRobotLink() override;
  UdpRobotLink(const UdpRobotLink&) = delete;
  UdpRobotLink& operator=(const UdpRobotLink&) = delete;

  std::optional<StampedPose> latest_pose() override;
  void send(const reactive::ReactiveOutput& out, double t) override;
  void planner_status(planning::PlanStatus status) override;
  /// Three stop commands (a datagram may be lost).
  void stand_still(double t) override;

  /// A consistent copy of the counters.
  [[nodiscard]] link::LinkCounters counters() const;
  /// The run record's section of this end (link_record).
  [[nodiscard]] system::LinkRecord record() const;
  [[nodiscard]] std::uint64_t commands_sent() const noexcept { return sent_.load(); }
  [[nodiscard]] Endpoint local() const { return socket_.local(); }

 private:
  void receive_loop(const std::stop_token& token);

  UdpSocket socket_;
  Endpoint peer_;
  RunClock clock_;
  UdpLinkOptions options_;
  mutable std::mutex mutex_;  ///< guards pose_, state_sequence_ and gate_.
  std::optional<StampedPose> pose_;
  std::uint32_t state_sequence_{0};
  LinkGate gate_;
  std::atomic<std::uint8_t> planner_status_{0};
  std::atomic<std::uint64_t> sent_{0};
  std::uint64_t stops_sent_{0};        ///< guarded by mutex_.
  std::uint64_t unsafe_sent_{0};       ///< guarded by mutex_.
  std::uint32_t command_sequence_{0};  ///< reactive thread only.
  std::jthread thread_;
};

/// Options of UdpRobotEnd.
struct UdpRobotOptions {
  double command_timeout{0.2};  ///< [s] stand still after this long without a valid command, > 0.
  double rate{200.0};           ///< [Hz] state packets, (0, 2000].
  /// When set, the run also stops once this is set (e.g. by a signal handler).
  const std::atomic<bool>* cancel{nullptr};
  /// When set, this end restarts its link each time this is set (and clears
  /// it): it stands still, is silent for restart_pause, drops what queued
  /// meanwhile (refused as stale) and then starts anew (LinkGate::restart;
  /// its sequence numbers from 1), keeping the walk. As a robot whose link
  /// process restarts; for soak tests.
  std::atomic<bool>* restart{nullptr};
  /// [s] how long a restart is silent, > 0 (longer than the planner's
  /// silence timeout, so that it sees the restart as one).
  double restart_pause{0.5};
  LinkSecurity security;  ///< who may send commands; the states' format.
  LinkWarning warn;       ///< told of misconfigurations (LinkGate).
};

/// The robot end of the link (UdpRobotLink is the planner's): the simulated
/// ALIP biped of a scenario (SimulatedRobot) behind the wire format, as the
/// paper's whole-body simulator was. Commands arrive on the bound socket and
/// are applied at the next touchdown; states go to the peer at the options'
/// rate. Without a valid command for command_timeout it stands still until
/// one comes. The mission's progress follows the states it sends.
class UdpRobotEnd {
 public:
  /// @p config and @p truth as for run_lockstep; binds @p bind (throws
  /// std::runtime_error when it cannot) and sends states to @p peer;
  /// timestamps on @p clock. Throws ParameterError for invalid options.
  UdpRobotEnd(const system::SimConfig& config, const system::TrueWorld& truth, const Endpoint& bind,
              const Endpoint& peer, const RunClock& clock, UdpRobotOptions options = {});

  /// Walks until the mission's goals are reached and then a stop command
  /// for the arrival comes or the planner is silent for 1 s (kCompleted), c.system.time_limit
  /// passes (kTimeout) or options.cancel is set (kCancelled); kInvalid, at
  /// once, for a bad start or goal. The result has the true path and its
  /// measures, no planning cycles and no commands. Call once.
  [[nodiscard]] system::SimResult run();

  [[nodiscard]] Endpoint local() const { return socket_.local(); }
  /// After run(): the link's counters, the run record's section of this end
  /// and the states sent.
  [[nodiscard]] const link::LinkCounters& counters() const noexcept { return gate_.counters(); }
  [[nodiscard]] system::LinkRecord record() const;
  [[nodiscard]] std::uint64_t states_sent() const noexcept { return states_sent_; }

 private:
  /// Sends the newest pose estimate; returns it (nothing before the first).
  std::optional<StampedPose> send_state();
  /// A restart of this end's link (UdpRobotOptions::restart); false when
  /// cancelled during its pause.
  bool restart_link(double t);

  const system::SimConfig& c_;
  const system::TrueWorld& truth_;
  RunClock clock_;
  UdpRobotOptions options_;
  UdpSocket socket_;
  Endpoint peer_;
  SimulatedRobot robot_;
  LinkGate gate_;
  std::uint32_t sequence_{0};
  std::uint64_t states_sent_{0};
  std::uint64_t restarts_{0};
};

}  // namespace clfnav::runtime
