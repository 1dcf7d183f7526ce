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
#include <memory>
#include <string>
#include <vector>

#include <clfnav/clf/clf.hpp>
#include <clfnav/core/robot.hpp>
#include <clfnav/map/local_map.hpp>
#include <clfnav/mission/intersections.hpp>
#include <clfnav/mission/subgoal.hpp>
#include <clfnav/planning/planner.hpp>
#include <clfnav/reactive/controller.hpp>
#include <clfnav/sim/alip.hpp>
#include <clfnav/system/components.hpp>
#include <clfnav/system/run_status.hpp>

namespace clfnav::system {

/// Parameters of the system and of the simulation around it.
struct SystemParams {
  double planner_rate{5.0};             ///< [Hz] planning cycles, (0, 100].
  std::size_t planner_iterations{150};  ///< CLF-RRT* iterations per cycle (lockstep), >= 1.
  std::size_t planner_stall_iterations{
      40};  ///< a cycle ends once its path improved by < planner_stall_fraction for this many
            ///< iterations (both modes; 0: never), >= 0.
  double planner_stall_fraction{0.01};  ///< [1] relative improvement that counts, [0, 1).
  bool warm_start{true};                ///< keep the previous path between cycles (Sec. VI-E).
  double follow_tolerance{
      0.1};  ///< [m] the robot follows the previous plan (and a cycle warm-starts) while its
             ///< estimate is this close to the plan's trajectory; farther (pushed, slipped), the
             ///< tree starts afresh from where it is, > 0.
  double goal_tolerance{0.5};  ///< [m] a mission goal is reached this close, (0, 5].
  double time_limit{600.0};    ///< [s] simulated-time limit, (0, 1e6].
  double no_progress_time{
      40.0};                  ///< [s] fail when the goal got no 0.25 m closer for this long, > 0.
  double no_plan_time{20.0};  ///< [s] fail when no plan was published for this long, > 0.
  double pose_noise{
      0.0};  ///< [m] std dev of the pose estimate per axis (heading: this / 1 m rad), >= 0.
  double stop_speed{
      0.05};  ///< [m/s] below this while the goal is > 1 m away a stop-and-go event starts, > 0.

  [[nodiscard]] ValidationError validate() const;
  /// The convergence part of a cycle's stop condition (the runner adds its
  /// iteration or time budget).
  [[nodiscard]] planning::StopCondition cycle_stop() const noexcept;
};

/// Turn missions (Sec. VI-E): which way to turn at every intersection.
enum class Turning { kNone, kLeft, kRight };

/// Everything a run needs.
struct SimConfig {
  const map::GridMap* world{nullptr};  ///< the true global map (must have "elevation").
  Pose2 start;
  std::vector<Vec2> goals;      ///< in order (checkpoints of turn missions).
  bool return_to_start{false};  ///< append the start as the last goal.
  Turning turning{
      Turning::kNone};  ///< turn missions pick the planner goal from the branches around the robot.
  std::uint64_t seed{1};
  clf::ClfParams clf;
  RobotParams robot;
  sim::AlipParams alip;
  map::LocalMapParams map;
  planning::PlannerParams planner;
  reactive::ReactiveParams reactive;
  mission::SubgoalParams subgoal;
  mission::BranchParams branches;
  SystemParams system;
  GlobalParams global;
};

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
  std::vector<TrajectorySample> trajectory;  ///< at every reactive tick / 10.
  std::vector<CommandSample> commands;       ///< every reactive tick.
  std::vector<CycleRecord> cycles;
  std::vector<double> tick_us;  ///< wall time of each reactive tick.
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

/// Runs the system (a Navigator, navigator.hpp) with the simulated biped in
/// lockstep simulated time. Throws ParameterError for invalid parameters;
/// bad starts and goals end the run with status kInvalid and a reason.
[[nodiscard]] SimResult run_lockstep(const SimConfig& config);

/// The edges of @p tree as polylines (for drawing).
[[nodiscard]] std::vector<std::vector<Vec2>> tree_edges(const planning::Tree& tree);

}  // namespace clfnav::system
