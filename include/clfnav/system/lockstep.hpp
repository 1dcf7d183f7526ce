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
#include <clfnav/core/fields.hpp>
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

/// Parameters of the system and of the simulation around it (fields() gives
/// units, ranges and meanings).
struct SystemParams {
  double planner_rate{5.0};
  std::size_t planner_iterations{150};
  std::size_t planner_stall_iterations{40};
  double planner_stall_fraction{0.01};
  bool warm_start{true};
  /// The robot follows the previous plan (and a cycle warm-starts) while its
  /// estimate is within follow_tolerance of the plan's trajectory; farther
  /// (pushed, slipped), the tree starts afresh from where it is.
  double follow_tolerance{0.1};
  /// A tree that found nothing yet keeps growing across cycles while the
  /// robot stands within resume_distance and resume_angle of its root.
  double resume_distance{0.15};
  double resume_angle{0.15};
  double goal_tolerance{0.5};
  /// [s] simulated-time limit, (0, 1e6]: not a field, a scenario's top-level
  /// time_limit sets it.
  double time_limit{600.0};
  double no_progress_time{40.0};
  double progress_distance{0.25};
  double checkpoint_tolerance{1.0};
  double no_plan_time{20.0};
  double pose_noise{0.0};
  double stop_speed{0.05};

  static constexpr std::string_view kSection = "system";
  template <class Self, class V>
  static void fields(Self& p, V&& v) {
    v.number("planner_rate", p.planner_rate, "Hz", open_closed(0, 100),
             "planning cycles per second");
    v.number("planner_iterations", p.planner_iterations, "-", at_least(1),
             "CLF-RRT* iterations per cycle in lockstep runs (real time: 0.8 of the period)");
    v.number("planner_stall_iterations", p.planner_stall_iterations, "-", non_negative(),
             "a cycle ends early once its path improved by less than planner_stall_fraction "
             "for this many iterations (0: never)");
    v.number("planner_stall_fraction", p.planner_stall_fraction, "1", closed_open(0, 1),
             "relative improvement that counts for planner_stall_iterations");
    v.boolean("warm_start", p.warm_start,
              "keep the path to the current waypose between cycles (Sec. VI-E)");
    v.number("follow_tolerance", p.follow_tolerance, "m", positive(),
             "a cycle warm-starts only while the robot's estimate is this close to the previous "
             "plan's trajectory (farther, pushed or slipped: a fresh tree)");
    v.number("resume_distance", p.resume_distance, "m", positive(),
             "a tree that found no path yet grows on while the robot is this close to its root "
             "...");
    v.number("resume_angle", p.resume_angle, "rad", positive(), "... and turned less than this");
    v.number("goal_tolerance", p.goal_tolerance, "m", open_closed(0, 5),
             "a mission goal is reached this close");
    v.number("no_progress_time", p.no_progress_time, "s", positive(),
             "fail when the goal got no progress_distance closer for this long");
    v.number("progress_distance", p.progress_distance, "m", positive(),
             "what counts as progress towards the goal (straight line or cost-to-go)");
    v.number("checkpoint_tolerance", p.checkpoint_tolerance, "m", positive(),
             "turn missions reach their checkpoint goals at least this close, and walking this "
             "far counts as progress");
    v.number("no_plan_time", p.no_plan_time, "s", positive(),
             "fail when no plan was published for this long");
    v.number("pose_noise", p.pose_noise, "m", non_negative(),
             "std dev of the pose estimate per axis (heading: this / 1 m rad)");
    v.number("stop_speed", p.stop_speed, "m/s", positive(),
             "below this, > 1 m from the goal, a stop-and-go event starts");
  }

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
