#include <algorithm>
#include <bit>
#include <cctype>
#include <cmath>
#include <stdexcept>

#include <sodium.h>

#include <clfnav/core/angle.hpp>
#include <clfnav/link/wire.hpp>

namespace clfnav::link {

std::string_view to_string(WireError e) noexcept {
  switch (e) {
    case WireError::kNone:
      return "none";
    case WireError::kSource:
      return "source";
    case WireError::kSize:
      return "size";
    case WireError::kBadMagic:
      return "magic";
    case WireError::kBadVersion:
      return "version";
    case WireError::kUnauthenticated:
      return "unauthenticated";
    case WireError::kType:
      return "type";
    case WireError::kChecksum:
      return "checksum";
    case WireError::kTag:
      return "tag";
    case WireError::kNotFinite:
      return "not_finite";
    case WireError::kImplausible:
      return "implausible";
    case WireError::kStale:
      return "stale";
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
  void u64(std::uint64_t v) noexcept {
    for (int i = 0; i < 8; ++i) u8(static_cast<std::uint8_t>(v >> (8 * i)));
  }
  /// Appends the CRC-32 of everything written so far.
  void crc() noexcept { u32(crc32(out_.first(at_))); }
  /// Appends @p key's tag of everything written so far.
  void tag(const Key& key) noexcept {
    crypto_auth(out_.data() + at_, out_.data(), at_, key.bytes.data());
    at_ += kTagSize;
  }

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
  std::uint64_t u64() noexcept {
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(u8()) << (8 * i);
    return v;
  }
  double f64() noexcept { return std::bit_cast<double>(u64()); }
  /// Reads one double into each of @p fields, in order.
  void f64s(std::initializer_list<double*> fields) noexcept {
    for (double* f : fields) *f = f64();
  }

 private:
  std::span<const std::uint8_t> in_;
  std::size_t at_{0};
};

/// The format a packet is framed in: version 1 (no key) or version 2 (with
/// @p key and session words).
struct Format {
  const Key* key{nullptr};
  [[nodiscard]] std::uint16_t version() const noexcept {
    return key != nullptr ? kVersionAuthenticated : kVersion;
  }
  /// The size of a packet whose version-1 size is @p plain.
  [[nodiscard]] std::size_t size(std::size_t plain) const noexcept {
    return key != nullptr ? plain + 16 + kTagSize : plain;
  }
};

void header(Writer& w, const Format& f, PacketType type, std::uint32_t sequence, std::size_t size,
            double stamp, SessionWords words) {
  w.u32(kMagic);
  w.u16(f.version());
  w.u16(static_cast<std::uint16_t>(type));
  w.u32(sequence);
  w.u32(static_cast<std::uint32_t>(size));
  w.f64(stamp);
  if (f.key != nullptr) {
    w.u64(words.session);
    w.u64(words.echo);
  }
}

/// Closes a packet: the tag (version 2), then the CRC-32 of all before it.
void trailer(Writer& w, const Format& f) {
  if (f.key != nullptr) w.tag(*f.key);
  w.crc();
}

/// The refusal of a packet of @p version to a receiver expecting @p f's.
WireError version_error(const Format& f, std::uint16_t version) {
  return f.key != nullptr && version == kVersion ? WireError::kUnauthenticated
                                                 : WireError::kBadVersion;
}

/// Checks the frame of a datagram of @p type in format @p f (its total size
/// @p size); reads the header fields.
bool check_frame(std::span<const std::uint8_t> bytes, const Format& f, PacketType type,
                 std::size_t size, Reader& r, std::uint32_t& sequence, double& stamp,
                 SessionWords& words, WireError& error) {
  if (bytes.size() != size) {
    error = WireError::kSize;
    // A well-framed packet of another version or of the other type is a
    // version or type error, not a size one.
    if (bytes.size() >= 8) {
      Reader peek(bytes);
      if (peek.u32() == kMagic) {
        const std::uint16_t version = peek.u16();
        if (version != f.version())
          error = version_error(f, version);
        else if (peek.u16() != static_cast<std::uint16_t>(type))
          error = WireError::kType;
      }
    }
    return false;
  }
  if (r.u32() != kMagic) {
    error = WireError::kBadMagic;
    return false;
  }
  if (const std::uint16_t version = r.u16(); version != f.version()) {
    error = version_error(f, version);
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
  if (f.key != nullptr) {
    words.session = r.u64();
    words.echo = r.u64();
  }
  Reader tail(bytes.subspan(size - 4));
  if (tail.u32() != crc32(bytes.first(size - 4))) {
    error = WireError::kChecksum;
    return false;
  }
  if (f.key != nullptr) {
    const std::size_t tagged = size - 4 - kTagSize;
    if (crypto_auth_verify(bytes.data() + tagged, bytes.data(), tagged, f.key->bytes.data()) != 0) {
      error = WireError::kTag;
      return false;
    }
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

/// Decodes a datagram of @p type in format @p f: its frame (check_frame),
/// then @p body(r, p) reads the payload into the packet and returns what is
/// wrong with its values (kNone: nothing). Sets @p error; the packet only
/// when nothing is wrong.
template <class Packet, class Body>
std::optional<Packet> decode(std::span<const std::uint8_t> bytes, const Format& f, PacketType type,
                             std::size_t plain_size, SessionWords& words, WireError& error,
                             Body body) noexcept {
  error = WireError::kNone;
  Reader r(bytes);
  Packet p;
  if (!check_frame(bytes, f, type, f.size(plain_size), r, p.sequence, p.timestamp, words, error))
    return std::nullopt;
  error = body(r, p);
  if (error == WireError::kNone && f.key != nullptr && words.session == 0)
    error = WireError::kImplausible;  // 0 is "none"; no sender has it
  if (error != WireError::kNone) return std::nullopt;
  return p;
}

/// The payloads, one writer and one reader per type (docs/wire.md).
void write_state(Writer& w, const StatePacket& p) {
  for (double v : {p.x, p.y, p.z, p.qw, p.qx, p.qy, p.qz}) w.f64(v);
  w.u32(p.has_velocity ? 1U : 0U);
  w.u32(0);
  for (double v : {p.v_x, p.v_y, p.yaw_rate}) w.f64(v);
}

void write_command(Writer& w, const CommandPacket& p) {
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
}

WireError read_state(Reader& r, StatePacket& p) {
  r.f64s({&p.x, &p.y, &p.z, &p.qw, &p.qx, &p.qy, &p.qz});
  const std::uint32_t flags = r.u32();
  const std::uint32_t reserved = r.u32();
  p.has_velocity = (flags & 1U) != 0;
  r.f64s({&p.v_x, &p.v_y, &p.yaw_rate});
  if (!finite({p.timestamp, p.x, p.y, p.z, p.qw, p.qx, p.qy, p.qz, p.v_x, p.v_y, p.yaw_rate}))
    return WireError::kNotFinite;
  const double qn = p.qw * p.qw + p.qx * p.qx + p.qy * p.qy + p.qz * p.qz;
  if ((flags & ~1U) != 0 || reserved != 0 || std::abs(p.x) > kMaxPosition ||
      std::abs(p.y) > kMaxPosition || std::abs(p.z) > kMaxPosition || qn < 0.81 || qn > 1.21 ||
      std::abs(p.v_x) > kMaxSpeed || std::abs(p.v_y) > kMaxSpeed ||
      std::abs(p.yaw_rate) > kMaxYawRate)
    return WireError::kImplausible;
  return WireError::kNone;
}

WireError read_command(Reader& r, CommandPacket& p) {
  const std::uint8_t behavior = r.u8();
  p.planner_status = r.u8();
  p.stop_cause = r.u8();
  std::uint32_t reserved = r.u8();
  p.waypose_index = r.u32();
  r.f64s({&p.v_x, &p.v_y, &p.yaw_rate, &p.torso_yaw, &p.waypose_x, &p.waypose_y, &p.waypose_theta});
  p.state_sequence = r.u32();
  reserved |= r.u32();
  if (!finite({p.timestamp, p.v_x, p.v_y, p.yaw_rate, p.torso_yaw, p.waypose_x, p.waypose_y,
               p.waypose_theta}))
    return WireError::kNotFinite;
  if (behavior > 2 || reserved != 0 || std::abs(p.v_x) > kMaxSpeed || std::abs(p.v_y) > kMaxSpeed ||
      std::abs(p.yaw_rate) > kMaxYawRate || std::abs(p.waypose_x) > kMaxPosition ||
      std::abs(p.waypose_y) > kMaxPosition)
    return WireError::kImplausible;
  p.behavior = static_cast<WireBehavior>(behavior);
  return WireError::kNone;
}

/// libsodium picks its implementations once, before its first use.
const Key& ready(const Key& key) noexcept {
  static const bool initialised = sodium_init() >= 0;
  (void)initialised;
  return key;
}

/// Encodes @p p of @p type into a packet of format @p f.
template <std::size_t N, class Packet, class Payload>
std::array<std::uint8_t, N> encode_as(const Packet& p, const Format& f, PacketType type,
                                      SessionWords words, Payload payload) noexcept {
  std::array<std::uint8_t, N> out{};
  Writer w(out);
  header(w, f, type, p.sequence, N, p.timestamp, words);
  payload(w, p);
  trailer(w, f);
  return out;
}

}  // namespace

std::array<std::uint8_t, kStateSize> encode(const StatePacket& p) noexcept {
  return encode_as<kStateSize>(p, Format{}, PacketType::kState, {}, write_state);
}

std::array<std::uint8_t, kCommandSize> encode(const CommandPacket& p) noexcept {
  return encode_as<kCommandSize>(p, Format{}, PacketType::kCommand, {}, write_command);
}

std::array<std::uint8_t, kAuthStateSize> encode(const StatePacket& p, const Key& key,
                                                SessionWords words) noexcept {
  return encode_as<kAuthStateSize>(p, Format{&ready(key)}, PacketType::kState, words, write_state);
}

std::array<std::uint8_t, kAuthCommandSize> encode(const CommandPacket& p, const Key& key,
                                                  SessionWords words) noexcept {
  return encode_as<kAuthCommandSize>(p, Format{&ready(key)}, PacketType::kCommand, words,
                                     write_command);
}

std::optional<StatePacket> decode_state(std::span<const std::uint8_t> bytes,
                                        WireError& error) noexcept {
  SessionWords none;
  return decode<StatePacket>(bytes, Format{}, PacketType::kState, kStateSize, none, error,
                             read_state);
}

std::optional<CommandPacket> decode_command(std::span<const std::uint8_t> bytes,
                                            WireError& error) noexcept {
  SessionWords none;
  return decode<CommandPacket>(bytes, Format{}, PacketType::kCommand, kCommandSize, none, error,
                               read_command);
}

std::optional<StatePacket> decode_state(std::span<const std::uint8_t> bytes, const Key& key,
                                        SessionWords& words, WireError& error) noexcept {
  return decode<StatePacket>(bytes, Format{&ready(key)}, PacketType::kState, kStateSize, words,
                             error, read_state);
}

std::optional<CommandPacket> decode_command(std::span<const std::uint8_t> bytes, const Key& key,
                                            SessionWords& words, WireError& error) noexcept {
  return decode<CommandPacket>(bytes, Format{&ready(key)}, PacketType::kCommand, kCommandSize,
                               words, error, read_command);
}

Key parse_key(std::string_view text) {
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.front())) != 0)
    text.remove_prefix(1);
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back())) != 0)
    text.remove_suffix(1);
  Key key;
  if (text.size() != 2 * key.bytes.size())
    throw std::invalid_argument("a key is 64 hexadecimal digits; this one has " +
                                std::to_string(text.size()) + " characters");
  const auto digit = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return -1;
  };
  for (std::size_t i = 0; i < key.bytes.size(); ++i) {
    const int hi = digit(text[2 * i]);
    const int lo = digit(text[2 * i + 1]);
    if (hi < 0 || lo < 0)
      throw std::invalid_argument("a key is 64 hexadecimal digits; character " +
                                  std::to_string(2 * i + (hi < 0 ? 1 : 2)) + " is not one");
    key.bytes[i] = static_cast<std::uint8_t>(hi * 16 + lo);
  }
  return key;
}

std::string key_text(const Key& key) {
  static constexpr std::string_view kDigits = "0123456789abcdef";
  std::string out;
  out.reserve(2 * key.bytes.size());
  for (std::uint8_t b : key.bytes) {
    out.push_back(kDigits[b >> 4]);
    out.push_back(kDigits[b & 0xFU]);
  }
  return out;
}

bool SequenceFilter::newer(std::uint32_t sequence) const noexcept {
  if (!last_) return true;
  const std::uint32_t ahead = sequence - *last_;
  return ahead != 0 && ahead < 0x80000000U;
}

bool SequenceFilter::accept(std::uint32_t sequence) noexcept {
  if (last_) {
    const std::uint32_t ahead = sequence - *last_;
    if (ahead == 0 || ahead >= 0x80000000U) return false;
  }
  last_ = sequence;
  return true;
}

void Session::rechallenge() {
  previous_own_ = own_;
  std::uint64_t low = 0;
  while (low == 0 || low == (own_ & 0xFFFFFFFFULL)) low = draw_() & 0xFFFFFFFFULL;
  own_ = (own_ & 0xFFFFFFFF00000000ULL) | low;
}

void Session::peer_silent() {
  live_ = false;
  rechallenge();  // what was recorded before the silence is stale after it
}

Session::Verdict Session::admit(SessionWords words, std::uint32_t sequence) {
  const std::uint32_t run = run_of(words.session);
  const bool is_current = current_ == run;
  if (words.echo == 0) {
    // Its sender has not heard this end: answer it, unless a live session
    // is answered already (a recorded packet must not take the echo).
    if (!current_ || !live_ || is_current) echo_ = words.session;
    return Verdict::kUnconfirmed;
  }
  if (is_current && previous_own_ != 0 && words.echo == previous_own_) {
    // The current peer has not heard the new challenge yet (or this is a replay).
    if (!filter_.newer(sequence)) return Verdict::kReplayed;
    echo_ = words.session;
    return Verdict::kUnconfirmed;
  }
  if (words.echo != own_) return Verdict::kStale;
  if (!is_current) {
    // A live session's place goes only to the session this end answered.
    if (current_ && live_ && words.session != echo_) return Verdict::kStale;
    current_ = run;
    filter_.reset();
    rechallenge();  // ends everything recorded before the switch
  }
  if (!filter_.accept(sequence)) return Verdict::kReplayed;
  live_ = true;
  echo_ = words.session;
  return Verdict::kFresh;
}

std::uint64_t LinkCounters::refused_total() const noexcept {
  std::uint64_t n = 0;
  for (std::uint64_t v : refused) n += v;
  return n;
}

}  // namespace clfnav::link
