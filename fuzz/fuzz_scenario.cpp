// libFuzzer target: parse_scenario must reject any input with a FormatError or parse
// it, never crash, hang or read out of bounds.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>

#include <clfnav/scenario/scenario.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  [[maybe_unused]] const std::string_view text(reinterpret_cast<const char*>(data), size);
  [[maybe_unused]] const std::span<const std::uint8_t> bytes(data, size);
  try {
    (void)clfnav::scenario::parse_scenario(text, "fuzz.yaml", "");
  } catch (const clfnav::io::FormatError&) {
  }
  return 0;
}
