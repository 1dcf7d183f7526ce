#include <array>
#include <ostream>

#include <clfnav/system/run_status.hpp>

namespace clfnav::system {

namespace {
/// In RunStatus's order.
constexpr std::array<std::string_view, 5> kStatusNames{"completed", "failed", "timeout",
                                                       "cancelled", "invalid"};
}  // namespace

std::string_view to_string(RunStatus s) noexcept {
  const auto i = static_cast<std::size_t>(s);
  return i < kStatusNames.size() ? kStatusNames[i] : "invalid";
}

std::optional<RunStatus> parse_run_status(std::string_view text) noexcept {
  for (std::size_t i = 0; i < kStatusNames.size(); ++i) {
    if (kStatusNames[i] == text) return static_cast<RunStatus>(i);
  }
  return std::nullopt;
}

std::ostream& operator<<(std::ostream& out, RunStatus s) {
  return out << to_string(s);
}

std::string_view to_string(RunMode m) noexcept {
  return m == RunMode::kLockstep ? "lockstep" : "realtime";
}

}  // namespace clfnav::system
