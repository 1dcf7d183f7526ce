#pragma once
/// @file
/// The reactive planning system of the paper's Sec. V in lockstep simulated
/// time: planning cycles (default 5 Hz: local map, goal or sub-goal, warm-started
/// CLF-RRT* for an iteration budget), reactive ticks (default 300 Hz: the CLF law
/// towards the current waypose) and the ALIP biped (commands read at each
/// touchdown), all scheduled on one clock, so a run is reproducible from its seed.
/// Only the local map reaches the planner; collisions are measured on the
/// robot's true trajectory against the true world. The system is a
/// Navigator (navigator.hpp) and the robot a SimulatedBiped
/// (simulated_biped.hpp); run_lockstep is their clock.

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <clfnav/planning/planner.hpp>
#include <clfnav/reactive/controller.hpp>
#include <clfnav/system/components.hpp>
#include <clfnav/system/config.hpp>
#include <clfnav/system/movers.hpp>
#include <clfnav/system/run_status.hpp>

namespace clfnav::system {

struct TrajectorySample {
  double t{0.0};
  Pose2 pose;         ///< true pose.
  double z{0.0};      ///< [m] ground elevation under the robot (NaN when unknown).
  Vec2 planner_goal;  ///< the goal of the planning cycle in force.
};

struct CommandSample {
  double t{0.0};
  BodyCommand command;
  reactive::Behavior behavior{reactive::Behavior::kStop};
  std::size_t waypose_index{0};
};

/// The outcome and the record of a run.
struct SimResult {
  bool reached_goal{false};       ///< the final goal was reached.
  bool mission_completed{false};  ///< every goal was reached in order.
  RunStatus status{RunStatus::kInvalid};
  std::string reason;  ///< for a person; empty when completed.
  RunMode mode{RunMode::kLockstep};
  double sim_time{0.0};  ///< [s] of the last reactive tick: simulated (lockstep) or wall time.
  /// distance_travelled, collisions and min_clearance were measured on the
  /// true path (not by a runner that sees pose estimates only: serve).
  bool true_path_measured{false};
  double distance_travelled{0.0};
  std::size_t collisions{0};  ///< entries of the true footprint into blocked cells.
  double min_clearance{0.0};  ///< [m] smallest clearance minus footprint along the true path.
  std::size_t goals_reached{0};
  /// Moving obstacles (lockstep runs with movers): contacts of the true
  /// footprint with their discs, the smallest gap to one (+inf without), and
  /// their positions at the trajectory's sample times.
  std::size_t mover_contacts{0};
  double min_mover_clearance{std::numeric_limits<double>::infinity()};
  std::vector<MoverTrack> movers;
  /// At every reactive tick / 10; evenly fewer after 2^20 samples.
  std::vector<TrajectorySample> trajectory;
  /// The reactive ticks' commands: every tick, or every history_stride-th
  /// once a run is longer than 2^20 ticks (about 1 h; core/history.hpp).
  std::vector<CommandSample> commands;
  /// The planning cycles: every one, or evenly fewer after 2^18 (14.5 h at 5 Hz).
  std::vector<CycleRecord> cycles;
  std::size_t planner_cycles{0};                                      ///< all of them.
  std::vector<std::pair<std::string, std::size_t>> planner_statuses;  ///< of all, per status.
  std::vector<double> tick_us;    ///< wall time of the ticks of `commands`.
  std::size_t history_stride{1};  ///< commands[k] and tick_us[k] are tick k * history_stride.
  std::size_t reactive_ticks{0};  ///< all of them, recorded or not.
  std::size_t stop_commands{0};   ///< stop commands among them.
  std::shared_ptr<const planning::Plan> last_plan;
  std::vector<std::vector<Vec2>> last_tree;  ///< edges of the last planning cycle's tree.
  std::vector<Vec2> subgoals;                ///< sub-goals chosen, in order.
  std::vector<Vec2> turns;                   ///< turn missions: where the robot decided to turn.
  std::vector<RecoveryRecord> recoveries;    ///< the global layer's recoveries, in order.
  /// The global layer at the end of the run (null when off), for drawing. The
  /// field is as the lazy repairs left it: values above its settled_bound()
  /// are upper bounds until a copy is settle()d.
  std::shared_ptr<const global::MapMemory> memory;
  std::shared_ptr<const global::CostToGoField> field;
  // Smoothness (largest change between consecutive commands) and walk-and-stop.
  double max_abs_dvx{0.0}, max_abs_dvy{0.0}, max_abs_dyaw_rate{0.0};
  std::vector<double> waypose_switch_jumps;  ///< |command change| at each waypose switch.
  std::size_t stop_and_go_events{0};
};

/// How far a run has come, for progress displays.
struct RunProgress {
  double time{0.0};              ///< [s] simulated time.
  double time_limit{0.0};        ///< [s] system.time_limit.
  std::size_t goals_reached{0};  ///< mission goals reached, in order.
  std::size_t goals{0};          ///< the mission's goals.
};

/// Told of a run's progress once per simulated second, on the running thread.
using ProgressSink = std::function<void(const RunProgress&)>;

/// Runs the system (a Navigator, navigator.hpp) with the simulated biped in
/// lockstep simulated time; @p progress (may be empty) hears of it once per
/// simulated second, and does not change the run. Throws ParameterError for
/// invalid parameters; bad starts and goals end the run with status kInvalid
/// and a reason.
[[nodiscard]] SimResult run_lockstep(const SimConfig& config, const ProgressSink& progress = {});

/// The edges of @p tree as polylines (for drawing).
[[nodiscard]] std::vector<std::vector<Vec2>> tree_edges(const planning::Tree& tree);

}  // namespace clfnav::system
