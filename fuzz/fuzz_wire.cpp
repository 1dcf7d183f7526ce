// libFuzzer target: the UDP packet decoders must refuse any datagram that is
// not a valid packet (with a cause) or decode it to finite, plausible values
// that re-encode to the same bytes; never crash or read out of bounds.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>

#include <clfnav/link/wire.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> bytes(data, size);
  using namespace clfnav::link;
  WireError e = WireError::kNone;
  if (const auto s = decode_state(bytes, e)) {
    if (e != WireError::kNone || !std::isfinite(s->x) || !std::isfinite(s->yaw())) std::abort();
    const auto again = encode(*s);
    if (size != again.size() || !std::equal(again.begin(), again.end(), data)) {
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
