#pragma once
/// @file
/// The run record: one summary of a run of the reactive planning system, the
/// same for `clfnav simulate` (lockstep or real time), `suite`, `serve`,
/// `robot` and Python's `clfnav.simulate`, and its one JSON writer (the keys
/// are listed in docs/run_record.md).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <clfnav/system/global_layer.hpp>
#include <clfnav/system/run_status.hpp>

namespace clfnav::system {

struct SimConfig;
struct SimResult;

/// The median and the 99th percentile of a series.
struct Quantiles {
  double median{0.0};
  double p99{0.0};
};

/// Quantiles of @p values (nearest rank below; 0, 0 when empty).
[[nodiscard]] Quantiles quantiles(std::vector<double> values);

/// Timing of the real-time reactive loop.
struct LoopTiming {
  Quantiles jitter_us;  ///< [us] tick start minus its deadline.
  Quantiles period_us;  ///< [us] between consecutive tick starts.
  std::size_t missed_deadlines{0};
  std::size_t planner_skipped_cycles{0};  ///< planning cycles skipped after an overrun.
  std::size_t late_stops{0};              ///< walking commands turned into stops by a late tick.
};

/// One end of the UDP link (docs/wire.md): its packet counters.
struct LinkRecord {
  std::string end;  ///< "serve" (the planner) or "robot" (the simulated biped).
  std::uint64_t received{0};
  std::uint64_t accepted{0};
  std::vector<std::pair<std::string, std::uint64_t>> refused;  ///< per cause (link::WireError).
  std::uint64_t refused_total{0};
  std::uint64_t timeouts{0};
  std::uint64_t sent{0};           ///< datagrams sent: commands (serve) or states (robot).
  std::string peer;                ///< whom packets are accepted from: "HOST:PORT", or "HOST:*".
  bool authenticated{false};       ///< version 2 packets with a key (docs/wire.md).
  std::uint64_t unconfirmed{0};    ///< authentic packets held off until the handshake.
  std::uint64_t stop_commands{0};  ///< serve: stop commands among those sent.
  /// serve: walking commands sent while the newest valid state was older than
  /// reactive.max_pose_age (the watchdog's limit): must be 0.
  std::uint64_t unsafe_commands{0};
  std::uint64_t restarts{0};  ///< robot: restarts of its end of the link (new session).
};

/// The global layer at the end of a run.
struct GlobalRecord {
  bool prior_map{false};
  std::size_t memory_cells{0};
  double memory_resolution_m{0.0};
  double memory_seen_fraction{0.0};
  std::vector<RecoveryRecord> recoveries;
};

/// The summary of a run (docs/run_record.md names each field's JSON key).
struct RunRecord {
  std::string scenario;
  std::uint64_t seed{0};
  RunMode mode{RunMode::kLockstep};
  RunStatus status{RunStatus::kInvalid};
  std::string reason;  ///< empty when completed.
  bool reached_goal{false};
  bool mission_completed{false};
  std::size_t goals{0};  ///< the mission's goals (with the return to the start).
  std::size_t goals_reached{0};
  double time_s{0.0};       ///< [s] the run's time: simulated (lockstep) or wall (real time).
  double wall_time_s{0.0};  ///< [s] wall time of the whole run.
  /// The true path (nothing when the program sees pose estimates only: serve).
  std::optional<double> distance_travelled_m{};
  std::optional<std::size_t> collisions{};
  std::optional<double> min_clearance_m{};  ///< also nothing when not finite (no sample).
  /// Moving obstacles: contacts of the true footprint with their discs, and
  /// the smallest gap to one; nothing without movers (or without the true path).
  std::optional<std::size_t> mover_contacts{};
  std::optional<double> min_mover_clearance_m{};
  std::size_t planner_cycles{0};
  Quantiles planner_cycle_ms{};
  Quantiles planner_iterations{};
  std::vector<std::pair<std::string, std::size_t>> planner_statuses{};  ///< cycles per PlanStatus.
  std::size_t reactive_ticks{0};
  Quantiles reactive_tick_us{};
  std::size_t stop_commands{0};        ///< reactive ticks whose behaviour was stop.
  std::optional<LoopTiming> timing{};  ///< real time only.
  double max_abs_dvx{0.0}, max_abs_dvy{0.0}, max_abs_dyaw_rate{0.0};
  std::vector<double> waypose_switch_jumps{};
  std::size_t stop_and_go_events{0};
  std::optional<GlobalRecord> global{};  ///< when the global layer ran.
  std::optional<LinkRecord> link{};      ///< the ends of the UDP link.
};

/// The record of @p r, a run of @p config (seed, goals, global layer) on the
/// scenario named @p scenario that took @p wall_time_s.
[[nodiscard]] RunRecord make_run_record(const SimConfig& config, const SimResult& r,
                                        std::string scenario, double wall_time_s);

/// @p r as a JSON object (docs/run_record.md); @p indent as nlohmann's dump
/// (-1: one line).
[[nodiscard]] std::string to_json(const RunRecord& r, int indent = 2);

}  // namespace clfnav::system
