#pragma once
/// @file
/// The UDP wire format between the planner (`clfnav serve`) and a robot's
/// gait controller or simulator (`clfnav robot`) (docs/wire.md): version 1,
/// plain, and version 2, authenticated with a pre-shared key.
/// The paper's planner got poses from, and sent commands to, Cassie's gait
/// controller over UDP (Sec. VI-B, VI-C); the original's packets had no
/// framing, timestamps or checks (REFERENCE.md Sec. 5). Here every packet is
/// fixed-size little-endian with a magic number, version, type, sequence
/// number, sender timestamp and a trailing CRC-32, and every received
/// packet is validated before anything acts on it. Version 2 adds the two
/// ends' session numbers and a keyed MAC (libsodium's crypto_auth,
/// HMAC-SHA-512-256) over the packet, and Session decides whether an
/// authentic packet is fresh. Pure functions: no sockets, no clocks, no
/// randomness (the caller draws session numbers and keys).

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include <clfnav/core/command.hpp>
#include <clfnav/core/pose.hpp>

namespace clfnav::link {

inline constexpr std::uint32_t kMagic = 0x4E464C43;        ///< "CLFN" as bytes on the wire.
inline constexpr std::uint16_t kVersion = 1;               ///< plain packets.
inline constexpr std::uint16_t kVersionAuthenticated = 2;  ///< with session numbers and a tag.

enum class PacketType : std::uint16_t { kState = 1, kCommand = 2 };

/// Robot -> planner: the pose estimate (and optionally the velocity).
struct StatePacket {
  std::uint32_t sequence{0};
  double timestamp{0.0};          ///< [s] sender's clock.
  double x{0.0}, y{0.0}, z{0.0};  ///< [m] world frame (REP-103).
  /// Orientation as a unit quaternion (w, x, y, z); the planner uses its yaw.
  double qw{1.0}, qx{0.0}, qy{0.0}, qz{0.0};
  bool has_velocity{false};
  double v_x{0.0}, v_y{0.0}, yaw_rate{0.0};  ///< body frame [m/s, m/s, rad/s].

  [[nodiscard]] double yaw() const noexcept;
  [[nodiscard]] Pose2 pose() const noexcept { return {x, y, yaw()}; }
  /// Sets the quaternion from a yaw angle.
  void set_yaw(double yaw) noexcept;
};

/// What the gait controller is told to do.
enum class WireBehavior : std::uint8_t { kStop = 0, kWalk = 1, kTurnInPlace = 2 };

/// Planner -> robot: the body-frame command and what it follows.
struct CommandPacket {
  std::uint32_t sequence{0};
  double timestamp{0.0};  ///< [s] sender's clock.
  WireBehavior behavior{WireBehavior::kStop};
  std::uint8_t planner_status{0};  ///< planning::PlanStatus of the plan in force.
  std::uint8_t stop_cause{0};      ///< reactive::StopCause when stopping.
  std::uint32_t waypose_index{0};
  double v_x{0.0}, v_y{0.0}, yaw_rate{0.0};  ///< body frame [m/s, m/s, rad/s].
  double torso_yaw{0.0};                     ///< [rad] world-frame yaw the torso should hold.
  double waypose_x{0.0}, waypose_y{0.0}, waypose_theta{0.0};  ///< current waypose.
  std::uint32_t state_sequence{0};  ///< sequence of the newest state the command used.

  [[nodiscard]] BodyCommand command() const noexcept { return {v_x, v_y, yaw_rate}; }
};

inline constexpr std::size_t kHeaderSize = 24;
inline constexpr std::size_t kStateSize = 116;
inline constexpr std::size_t kCommandSize = 100;
/// Version 2: the header adds the sender's session and the echo of the
/// receiver's (2 x u64), and a 32-byte tag precedes the CRC.
inline constexpr std::size_t kAuthHeaderSize = kHeaderSize + 16;
inline constexpr std::size_t kTagSize = 32;
inline constexpr std::size_t kAuthStateSize = kStateSize + 16 + kTagSize;      // 164
inline constexpr std::size_t kAuthCommandSize = kCommandSize + 16 + kTagSize;  // 148

/// Why a received datagram was refused, in the order the checks run
/// (docs/wire.md, "Validation").
enum class WireError {
  kNone,
  kSource,           ///< not sent by the configured peer (address, or address and port).
  kSize,             ///< not the size of its type.
  kBadMagic,         ///< not a clfnav packet.
  kBadVersion,       ///< another version of the format (e.g. authenticated, to an end without key).
  kUnauthenticated,  ///< a plain (version 1) packet to an end that requires a key.
  kType,             ///< unknown or unexpected type.
  kChecksum,         ///< CRC-32 mismatch (corrupted).
  kTag,              ///< the MAC does not match: another key, or forged.
  kNotFinite,        ///< a NaN or infinite field.
  kImplausible,      ///< outside the plausible ranges (docs/wire.md).
  kStale,            ///< authentic but not made for this run of the receiver (a replay).
  kSequence,         ///< not newer than the last accepted packet (duplicate or reordered).
};
inline constexpr std::size_t kWireErrorCount = static_cast<std::size_t>(WireError::kSequence) + 1;
[[nodiscard]] std::string_view to_string(WireError e) noexcept;

/// A pre-shared key of the authenticated format.
struct Key {
  std::array<std::uint8_t, 32> bytes{};
};

/// Parses a key's text form: 64 hexadecimal digits (either case), white
/// space around them ignored. Throws std::invalid_argument saying what is
/// wrong, never quoting the key.
[[nodiscard]] Key parse_key(std::string_view text);
/// The text form of @p key: 64 lower-case hexadecimal digits.
[[nodiscard]] std::string key_text(const Key& key);

/// The session words of an authenticated packet: the sender's session number
/// for this run (never 0) and the newest session number it has heard from
/// the receiver (0 before it has heard any).
struct SessionWords {
  std::uint64_t session{0};
  std::uint64_t echo{0};
  friend bool operator==(const SessionWords&, const SessionWords&) = default;
};

/// CRC-32 (IEEE 802.3, reflected, polynomial 0xEDB88320) of @p bytes.
[[nodiscard]] std::uint32_t crc32(std::span<const std::uint8_t> bytes) noexcept;

[[nodiscard]] std::array<std::uint8_t, kStateSize> encode(const StatePacket& p) noexcept;
[[nodiscard]] std::array<std::uint8_t, kCommandSize> encode(const CommandPacket& p) noexcept;

/// Decodes and validates one datagram (size, magic, version, type, CRC,
/// finite values, plausible ranges); sequence order is the receiver's
/// (SequenceFilter). @p error tells why on failure.
[[nodiscard]] std::optional<StatePacket> decode_state(std::span<const std::uint8_t> bytes,
                                                      WireError& error) noexcept;
[[nodiscard]] std::optional<CommandPacket> decode_command(std::span<const std::uint8_t> bytes,
                                                          WireError& error) noexcept;

/// Version 2: the packet with @p words, tagged with @p key.
[[nodiscard]] std::array<std::uint8_t, kAuthStateSize> encode(const StatePacket& p, const Key& key,
                                                              SessionWords words) noexcept;
[[nodiscard]] std::array<std::uint8_t, kAuthCommandSize> encode(const CommandPacket& p,
                                                                const Key& key,
                                                                SessionWords words) noexcept;

/// Version 2: as the plain decoders, and the tag must be @p key's (checked
/// after the CRC, so noise counts as kChecksum and a wrong key as kTag); a
/// plain packet is kUnauthenticated. @p words receives the session words;
/// whether the packet is fresh is Session's to judge.
[[nodiscard]] std::optional<StatePacket> decode_state(std::span<const std::uint8_t> bytes,
                                                      const Key& key, SessionWords& words,
                                                      WireError& error) noexcept;
[[nodiscard]] std::optional<CommandPacket> decode_command(std::span<const std::uint8_t> bytes,
                                                          const Key& key, SessionWords& words,
                                                          WireError& error) noexcept;

/// Accepts only sequence numbers newer than the last accepted one, in
/// serial-number arithmetic modulo 2^32 (newer: 1 to 2^31 - 1 ahead, so a
/// wrap-around is newer). Receivers reset() it when the peer times out, so
/// a restarted sender is accepted again.
class SequenceFilter {
 public:
  [[nodiscard]] bool accept(std::uint32_t sequence) noexcept;
  /// Whether accept(@p sequence) would accept it (changes nothing).
  [[nodiscard]] bool newer(std::uint32_t sequence) const noexcept;
  void reset() noexcept { last_.reset(); }

 private:
  std::optional<std::uint32_t> last_;
};

/// The freshness rules of one end of an authenticated stream (docs/wire.md,
/// "Sessions"). A session number has two halves: the high 32 bits name the
/// sender's run (its identity, fixed), the low 32 bits are its current
/// challenge, which it draws anew whenever it switches to a peer session and
/// whenever its peer goes silent. Each end echoes the newest number of the
/// peer session it answers. A packet is acted on only when it echoes this
/// end's current number (so it was made after its sender heard it: a packet
/// recorded in an earlier run, or before this end's last switch or silence,
/// is stale) and its sequence number moves forward within its session. This
/// end answers a new peer session (a restart) only while no session is live,
/// and a live session's place cannot be taken by a session it did not
/// answer. The sequence filter is never reset on silence.
class Session {
 public:
  /// What admit() decided about an authentic packet.
  enum class Verdict {
    kFresh,        ///< act on it.
    kUnconfirmed,  ///< its sender has not heard this end's (new) number yet: hold off.
    kStale,        ///< made for another run, before a switch or silence, or unanswered.
    kReplayed,     ///< its sequence number does not move forward in its session.
  };

  /// @p own: this end's first number (both halves nonzero); @p draw gives
  /// the random bits of its later challenges (unpredictable: the caller
  /// draws them from the OS's random source).
  Session(std::uint64_t own, std::function<std::uint64_t()> draw)
      : own_(own), draw_(std::move(draw)) {}

  /// The words to put in the next packet sent.
  [[nodiscard]] SessionWords outgoing() const noexcept { return {own_, echo_}; }
  /// Judges an authentic packet (its tag checked) with @p words and @p sequence.
  [[nodiscard]] Verdict admit(SessionWords words, std::uint32_t sequence);
  /// The peer went silent past the limit: a new challenge, and a new peer
  /// session may be answered.
  void peer_silent();

  /// The run a session number names (its high half).
  [[nodiscard]] static std::uint32_t run_of(std::uint64_t number) noexcept {
    return static_cast<std::uint32_t>(number >> 32);
  }

 private:
  /// A new challenge for this end's number (same run, another low half).
  void rechallenge();

  std::uint64_t own_;
  std::uint64_t previous_own_{0};         ///< own_ before the last new challenge.
  std::uint64_t echo_{0};                 ///< the peer number this end answers.
  std::optional<std::uint32_t> current_;  ///< the peer run whose packets are acted on.
  bool live_{false};                      ///< current_ heard since the last silence.
  SequenceFilter filter_;                 ///< within current_.
  std::function<std::uint64_t()> draw_;
};

/// Counters a receiver keeps; every refused packet is counted by cause.
struct LinkCounters {
  std::uint64_t received{0};  ///< datagrams read.
  std::uint64_t accepted{0};
  std::array<std::uint64_t, kWireErrorCount> refused{};  ///< indexed by WireError.
  std::uint64_t timeouts{0};     ///< times the peer went silent past the limit.
  std::uint64_t unconfirmed{0};  ///< authentic packets held off until the handshake (Session).

  void refuse(WireError e) noexcept { ++refused[static_cast<std::size_t>(e)]; }
  [[nodiscard]] std::uint64_t refused_total() const noexcept;
};

}  // namespace clfnav::link
