#pragma once
/// @file
/// The UDP wire format between the planner (`clfnav serve`) and a robot's
/// gait controller or simulator (`clfnav robot`), version 1 (docs/wire.md).
/// The paper's planner got poses from, and sent commands to, Cassie's gait
/// controller over UDP (Sec. VI-B, VI-C); the original's packets had no
/// framing, timestamps or checks (REFERENCE.md Sec. 5). Here every packet is
/// fixed-size little-endian with a magic number, version, type, sequence
/// number, sender timestamp and a trailing CRC-32, and every received
/// packet is validated before anything acts on it. Pure functions: no
/// sockets, no clocks.

#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>

#include <clfnav/core/command.hpp>
#include <clfnav/core/pose.hpp>

namespace clfnav::link {

inline constexpr std::uint32_t kMagic = 0x4E464C43;  ///< "CLFN" as bytes on the wire.
inline constexpr std::uint16_t kVersion = 1;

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

/// Why a received datagram was refused.
enum class WireError {
  kNone,
  kSize,         ///< not the size of its type.
  kBadMagic,     ///< not a clfnav packet.
  kBadVersion,   ///< another version of the format.
  kType,         ///< unknown or unexpected type.
  kChecksum,     ///< CRC-32 mismatch (corrupted).
  kNotFinite,    ///< a NaN or infinite field.
  kImplausible,  ///< outside the plausible ranges (docs/wire.md).
  kSequence,     ///< not newer than the last accepted packet (duplicate or reordered).
};
[[nodiscard]] std::string_view to_string(WireError e) noexcept;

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

/// Accepts only sequence numbers newer than the last accepted one, in
/// serial-number arithmetic modulo 2^32 (newer: 1 to 2^31 - 1 ahead, so a
/// wrap-around is newer). Receivers reset() it when the peer times out, so
/// a restarted sender is accepted again.
class SequenceFilter {
 public:
  [[nodiscard]] bool accept(std::uint32_t sequence) noexcept;
  void reset() noexcept { last_.reset(); }

 private:
  std::optional<std::uint32_t> last_;
};

/// Counters a receiver keeps; every refused packet is counted by cause.
struct LinkCounters {
  std::uint64_t received{0};  ///< datagrams read.
  std::uint64_t accepted{0};
  std::array<std::uint64_t, 9> refused{};  ///< indexed by WireError.
  std::uint64_t timeouts{0};               ///< times the peer went silent past the limit.

  void refuse(WireError e) noexcept { ++refused[static_cast<std::size_t>(e)]; }
  [[nodiscard]] std::uint64_t refused_total() const noexcept;
};

}  // namespace clfnav::link
