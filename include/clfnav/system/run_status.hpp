#pragma once
/// @file
/// How a run of the reactive planning system ended (both runners, the robot
/// end of the UDP link, the ROS node), and its names in run records and on
/// the ROS status topic.

#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string_view>

namespace clfnav::system {

/// How a run ended. Every status but kCompleted comes with a reason for a person.
enum class RunStatus : std::uint8_t {
  kCompleted,  ///< every mission goal was reached, in order.
  /// The mission watchdog gave up: the goal got no closer (by the cost-to-go
  /// with the global layer) for SystemParams::no_progress_time, or no plan was
  /// published for SystemParams::no_plan_time.
  kFailed,
  kTimeout,    ///< SystemParams::time_limit (simulated or wall time) passed first.
  kCancelled,  ///< stopped from outside (RealtimeOptions::cancel: SIGINT, a ROS cancel).
  kInvalid,    ///< the run could not start: a start or goal outside the world or in collision.
};

/// "completed", "failed", "timeout", "cancelled", "invalid".
[[nodiscard]] std::string_view to_string(RunStatus s) noexcept;
/// The status named @p text (as to_string() names it), or nothing.
[[nodiscard]] std::optional<RunStatus> parse_run_status(std::string_view text) noexcept;
/// Writes to_string(@p s) (test messages).
std::ostream& operator<<(std::ostream& out, RunStatus s);

/// Which clock a run kept.
enum class RunMode : std::uint8_t {
  kLockstep,  ///< simulated time, reproducible from the seed (run_lockstep).
  kRealtime,  ///< wall time (runtime::run_realtime, the robot end of the UDP link).
};

/// "lockstep", "realtime".
[[nodiscard]] std::string_view to_string(RunMode m) noexcept;

}  // namespace clfnav::system
