// libFuzzer target: the UDP packet decoders, plain (version 1) and
// authenticated (version 2, with the seeds' test key of
// scripts/wire_seeds.py), must refuse any datagram that is not a valid packet
// (with a cause) or decode it to finite, plausible values that re-encode to
// the same bytes; never crash or read out of bounds. A decoded version-2
// packet also passes through a Session, which must never call a packet fresh
// twice.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <span>

#include <clfnav/link/wire.hpp>

namespace {
using namespace clfnav::link;

Key test_key() {
  Key k;
  for (std::size_t i = 0; i < k.bytes.size(); ++i) k.bytes[i] = static_cast<std::uint8_t>(i);
  return k;
}

template <class Bytes>
bool same(const Bytes& again, const std::uint8_t* data, std::size_t size) {
  return size == again.size() && std::equal(again.begin(), again.end(), data);
}

/// The authenticated decoders on @p bytes: refusal with a cause, or a packet
/// that re-encodes to the same bytes and that a Session admits at most once.
void fuzz_authenticated(std::span<const std::uint8_t> bytes) {
  static const Key key = test_key();
  WireError e = WireError::kNone;
  SessionWords words;
  if (const auto s = decode_state(bytes, key, words, e)) {
    if (e != WireError::kNone || words.session == 0 || !std::isfinite(s->x)) std::abort();
    if (!same(encode(*s, key, words), bytes.data(), bytes.size())) std::abort();
    Session session(words.echo != 0 ? words.echo : 1, [] { return std::uint64_t{0x5EED}; });
    const Session::Verdict first = session.admit(words, s->sequence);
    if (first == Session::Verdict::kFresh &&
        session.admit(words, s->sequence) == Session::Verdict::kFresh)
      std::abort();  // a replay is never fresh
  } else if (e == WireError::kNone) {
    std::abort();
  }
  if (const auto c = decode_command(bytes, key, words, e)) {
    if (e != WireError::kNone || !std::isfinite(c->v_x)) std::abort();
    if (!same(encode(*c, key, words), bytes.data(), bytes.size())) std::abort();
  } else if (e == WireError::kNone) {
    std::abort();
  }
}
/// Behind the CRC and the tag: @p bytes as a state's raw fields, encoded
/// with the key, must decode to the same fields or be refused for their
/// values (not finite, implausible), never for the frame or the tag.
void fuzz_fields(std::span<const std::uint8_t> bytes) {
  constexpr std::size_t kDoubles = 11;
  if (bytes.size() < kDoubles * 8 + 20) return;
  static const Key key = test_key();
  std::array<double, kDoubles> v{};
  std::memcpy(v.data(), bytes.data(), sizeof(v));
  StatePacket p;
  p.timestamp = v[0];
  p.x = v[1];
  p.y = v[2];
  p.z = v[3];
  p.qw = v[4];
  p.qx = v[5];
  p.qy = v[6];
  p.qz = v[7];
  p.v_x = v[8];
  p.v_y = v[9];
  p.yaw_rate = v[10];
  std::uint32_t sequence = 0;
  SessionWords words;
  std::memcpy(&sequence, bytes.data() + kDoubles * 8, 4);
  std::memcpy(&words.session, bytes.data() + kDoubles * 8 + 4, 8);
  std::memcpy(&words.echo, bytes.data() + kDoubles * 8 + 12, 8);
  p.sequence = sequence;
  p.has_velocity = (sequence & 1U) != 0;
  const auto encoded = encode(p, key, words);
  WireError e = WireError::kNone;
  SessionWords back;
  if (const auto d = decode_state(encoded, key, back, e)) {
    if (back != words || d->sequence != p.sequence || std::memcmp(&d->x, &p.x, 8) != 0 ||
        std::memcmp(&d->yaw_rate, &p.yaw_rate, 8) != 0)
      std::abort();
  } else if (e != WireError::kNotFinite && e != WireError::kImplausible) {
    std::abort();
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> bytes(data, size);
  fuzz_authenticated(bytes);
  fuzz_fields(bytes);
  WireError e = WireError::kNone;
  if (const auto s = decode_state(bytes, e)) {
    if (e != WireError::kNone || !std::isfinite(s->x) || !std::isfinite(s->yaw())) std::abort();
    if (!same(encode(*s), data, size)) {
      // Reserved words and unused flag bits are refused when set, so a decoded
      // packet re-encodes to exactly its bytes.
      std::abort();
    }
  } else if (e == WireError::kNone) {
    std::abort();
  }
  if (const auto c = decode_command(bytes, e)) {
    if (e != WireError::kNone || !std::isfinite(c->v_x)) std::abort();
  } else if (e == WireError::kNone) {
    std::abort();
  }
  return 0;
}
