#include <ostream>

#include <clfnav/system/run_status.hpp>

namespace clfnav::system {

std::string_view to_string(RunStatus s) noexcept {
  switch (s) {
    case RunStatus::kCompleted:
      return "completed";
    case RunStatus::kFailed:
      return "failed";
    case RunStatus::kTimeout:
      return "timeout";
    case RunStatus::kCancelled:
      return "cancelled";
    case RunStatus::kInvalid:
      return "invalid";
  }
  return "invalid";
}

std::optional<RunStatus> parse_run_status(std::string_view text) noexcept {
  for (const RunStatus s : {RunStatus::kCompleted, RunStatus::kFailed, RunStatus::kTimeout,
                            RunStatus::kCancelled, RunStatus::kInvalid}) {
    if (to_string(s) == text) return s;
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
