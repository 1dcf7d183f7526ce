#include <bit>
#include <cmath>

#include <clfnav/core/angle.hpp>
#include <clfnav/link/wire.hpp>

namespace clfnav::link {

std::string_view to_string(WireError e) noexcept {
  switch (e) {
    case WireError::kNone:
      return "none";
    case WireError::kSize:
      return "size";
    case WireError::kBadMagic:
      return "magic";
    case WireError::kBadVersion:
      return "version";
    case WireError::kType:
      return "type";
    case WireError::kChecksum:
      return "checksum";
    case WireError::kNotFinite:
      return "not_finite";
    case WireError::kImplausible:
      return "implausible";
    case WireError::kSequence:
      return "sequence";
  }
  return "unknown";
}

double StatePacket::yaw() const noexcept {
  return std::atan2(2.0 * (qw * qz + qx * qy), 1.0 - 2.0 * (qy * qy + qz * qz));
}

void StatePacket::set_yaw(double yaw) noexcept {
  qw = std::cos(0.5 * yaw);
  qx = 0.0;
  qy = 0.0;
  qz = std::sin(0.5 * yaw);
}

std::uint32_t crc32(std::span<const std::uint8_t> bytes) noexcept {
  static const auto table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1U) != 0 ? 0xEDB88320U ^ (c >> 1) : c >> 1;
      t[i] = c;
    }
    return t;
  }();
  std::uint32_t c = 0xFFFFFFFFU;
  for (std::uint8_t b : bytes) c = table[(c ^ b) & 0xFFU] ^ (c >> 8);
  return c ^ 0xFFFFFFFFU;
}

namespace {

/// Little-endian writer over a fixed buffer.
class Writer {
 public:
  explicit Writer(std::span<std::uint8_t> out) : out_(out) {}
  void u8(std::uint8_t v) noexcept { out_[at_++] = v; }
  void u16(std::uint16_t v) noexcept {
    for (int i = 0; i < 2; ++i) u8(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void u32(std::uint32_t v) noexcept {
    for (int i = 0; i < 4; ++i) u8(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  void f64(double v) noexcept {
    const auto bits = std::bit_cast<std::uint64_t>(v);
    for (int i = 0; i < 8; ++i) u8(static_cast<std::uint8_t>(bits >> (8 * i)));
  }
  /// Appends the CRC-32 of everything written so far.
  void crc() noexcept { u32(crc32(out_.first(at_))); }

 private:
  std::span<std::uint8_t> out_;
  std::size_t at_{0};
};

/// Little-endian reader; the caller checked the size.
class Reader {
 public:
  explicit Reader(std::span<const std::uint8_t> in) : in_(in) {}
  std::uint8_t u8() noexcept { return in_[at_++]; }
  std::uint16_t u16() noexcept {
    std::uint16_t v = 0;
    for (int i = 0; i < 2; ++i) v = static_cast<std::uint16_t>(v | (u8() << (8 * i)));
    return v;
  }
  std::uint32_t u32() noexcept {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(u8()) << (8 * i);
    return v;
  }
  double f64() noexcept {
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(u8()) << (8 * i);
    return std::bit_cast<double>(v);
  }
  /// Reads one double into each of @p fields, in order.
  void f64s(std::initializer_list<double*> fields) noexcept {
    for (double* f : fields) *f = f64();
  }

 private:
  std::span<const std::uint8_t> in_;
  std::size_t at_{0};
};

void header(Writer& w, PacketType type, std::uint32_t sequence, std::size_t size, double stamp) {
  w.u32(kMagic);
  w.u16(kVersion);
  w.u16(static_cast<std::uint16_t>(type));
  w.u32(sequence);
  w.u32(static_cast<std::uint32_t>(size));
  w.f64(stamp);
}

/// Checks the frame of a datagram of @p type; reads the header fields.
bool check_frame(std::span<const std::uint8_t> bytes, PacketType type, std::size_t size, Reader& r,
                 std::uint32_t& sequence, double& stamp, WireError& error) {
  if (bytes.size() != size) {
    error = WireError::kSize;
    // A well-framed packet of the other type is a type error, not a size one.
    if (bytes.size() >= 8) {
      Reader peek(bytes);
      if (peek.u32() == kMagic && peek.u16() == kVersion &&
          peek.u16() != static_cast<std::uint16_t>(type))
        error = WireError::kType;
    }
    return false;
  }
  if (r.u32() != kMagic) {
    error = WireError::kBadMagic;
    return false;
  }
  if (r.u16() != kVersion) {
    error = WireError::kBadVersion;
    return false;
  }
  if (r.u16() != static_cast<std::uint16_t>(type)) {
    error = WireError::kType;
    return false;
  }
  sequence = r.u32();
  if (r.u32() != size) {
    error = WireError::kSize;
    return false;
  }
  stamp = r.f64();
  Reader tail(bytes.subspan(size - 4));
  if (tail.u32() != crc32(bytes.first(size - 4))) {
    error = WireError::kChecksum;
    return false;
  }
  return true;
}

bool finite(std::initializer_list<double> values) noexcept {
  for (double v : values) {
    if (!std::isfinite(v)) return false;
  }
  return true;
}

constexpr double kMaxPosition = 1e6;  ///< [m]
constexpr double kMaxSpeed = 20.0;    ///< [m/s]
constexpr double kMaxYawRate = 50.0;  ///< [rad/s]

/// Decodes a datagram of @p type: its frame (check_frame), then @p body(r, p)
/// reads the payload into the packet and returns what is wrong with its values
/// (kNone: nothing). Sets @p error; the packet only when nothing is wrong.
template <class Packet, class Body>
std::optional<Packet> decode(std::span<const std::uint8_t> bytes, PacketType type, std::size_t size,
                             WireError& error, Body body) noexcept {
  error = WireError::kNone;
  Reader r(bytes);
  Packet p;
  if (!check_frame(bytes, type, size, r, p.sequence, p.timestamp, error)) return std::nullopt;
  error = body(r, p);
  if (error != WireError::kNone) return std::nullopt;
  return p;
}

}  // namespace

std::array<std::uint8_t, kStateSize> encode(const StatePacket& p) noexcept {
  std::array<std::uint8_t, kStateSize> out{};
  Writer w(out);
  header(w, PacketType::kState, p.sequence, kStateSize, p.timestamp);
  for (double v : {p.x, p.y, p.z, p.qw, p.qx, p.qy, p.qz}) w.f64(v);
  w.u32(p.has_velocity ? 1U : 0U);
  w.u32(0);
  for (double v : {p.v_x, p.v_y, p.yaw_rate}) w.f64(v);
  w.crc();
  return out;
}

std::array<std::uint8_t, kCommandSize> encode(const CommandPacket& p) noexcept {
  std::array<std::uint8_t, kCommandSize> out{};
  Writer w(out);
  header(w, PacketType::kCommand, p.sequence, kCommandSize, p.timestamp);
  w.u8(static_cast<std::uint8_t>(p.behavior));
  w.u8(p.planner_status);
  w.u8(p.stop_cause);
  w.u8(0);
  w.u32(p.waypose_index);
  for (double v :
       {p.v_x, p.v_y, p.yaw_rate, p.torso_yaw, p.waypose_x, p.waypose_y, p.waypose_theta})
    w.f64(v);
  w.u32(p.state_sequence);
  w.u32(0);
  w.crc();
  return out;
}

std::optional<StatePacket> decode_state(std::span<const std::uint8_t> bytes,
                                        WireError& error) noexcept {
  return decode<StatePacket>(
      bytes, PacketType::kState, kStateSize, error, [](Reader& r, StatePacket& p) {
        r.f64s({&p.x, &p.y, &p.z, &p.qw, &p.qx, &p.qy, &p.qz});
        const std::uint32_t flags = r.u32();
        const std::uint32_t reserved = r.u32();
        p.has_velocity = (flags & 1U) != 0;
        r.f64s({&p.v_x, &p.v_y, &p.yaw_rate});
        if (!finite({p.timestamp, p.x, p.y, p.z, p.qw, p.qx, p.qy, p.qz, p.v_x, p.v_y, p.yaw_rate}))
          return WireError::kNotFinite;
        const double qn = p.qw * p.qw + p.qx * p.qx + p.qy * p.qy + p.qz * p.qz;
        if ((flags & ~1U) != 0 || reserved != 0 || std::abs(p.x) > kMaxPosition ||
            std::abs(p.y) > kMaxPosition || std::abs(p.z) > kMaxPosition || qn < 0.81 ||
            qn > 1.21 || std::abs(p.v_x) > kMaxSpeed || std::abs(p.v_y) > kMaxSpeed ||
            std::abs(p.yaw_rate) > kMaxYawRate)
          return WireError::kImplausible;
        return WireError::kNone;
      });
}

std::optional<CommandPacket> decode_command(std::span<const std::uint8_t> bytes,
                                            WireError& error) noexcept {
  return decode<CommandPacket>(
      bytes, PacketType::kCommand, kCommandSize, error, [](Reader& r, CommandPacket& p) {
        const std::uint8_t behavior = r.u8();
        p.planner_status = r.u8();
        p.stop_cause = r.u8();
        std::uint32_t reserved = r.u8();
        p.waypose_index = r.u32();
        r.f64s({&p.v_x, &p.v_y, &p.yaw_rate, &p.torso_yaw, &p.waypose_x, &p.waypose_y,
                &p.waypose_theta});
        p.state_sequence = r.u32();
        reserved |= r.u32();
        if (!finite({p.timestamp, p.v_x, p.v_y, p.yaw_rate, p.torso_yaw, p.waypose_x, p.waypose_y,
                     p.waypose_theta}))
          return WireError::kNotFinite;
        if (behavior > 2 || reserved != 0 || std::abs(p.v_x) > kMaxSpeed ||
            std::abs(p.v_y) > kMaxSpeed || std::abs(p.yaw_rate) > kMaxYawRate ||
            std::abs(p.waypose_x) > kMaxPosition || std::abs(p.waypose_y) > kMaxPosition)
          return WireError::kImplausible;
        p.behavior = static_cast<WireBehavior>(behavior);
        return WireError::kNone;
      });
}

bool SequenceFilter::accept(std::uint32_t sequence) noexcept {
  if (last_) {
    const std::uint32_t ahead = sequence - *last_;
    if (ahead == 0 || ahead >= 0x80000000U) return false;
  }
  last_ = sequence;
  return true;
}

std::uint64_t LinkCounters::refused_total() const noexcept {
  std::uint64_t n = 0;
  for (std::uint64_t v : refused) n += v;
  return n;
}

}  // namespace clfnav::link
