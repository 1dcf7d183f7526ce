#pragma once
/// @file
/// The reactive planning system of the paper's Sec. V as one object that
/// both schedulers drive: the lockstep runner (system::run_lockstep, one
/// simulated clock) and the real-time runner (runtime::run_realtime, two
/// threads). It owns what a run is made of — the planning cycle with the
/// global layer, the reactive controller, the mission's progress, the
/// command metrics and the run's record — and offers a plan step and a
/// react step; a scheduler owns only the clock, the threads, the locks and
/// the deadlines. It has no threads and does no I/O. The robot is not part
/// of it: the pose estimates come from the robot, with their noise
/// (SimulatedBiped's pose-noise model in simulation, shared by both runners).
///
/// The plan step and the react step touch disjoint state: a scheduler may
/// run them on two threads at once, each step on one thread at a time, and
/// carry what one step hands the other (ReactiveState one way, the plan and
/// the CycleRecord the other) under its own lock.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <clfnav/core/history.hpp>
#include <clfnav/core/random.hpp>
#include <clfnav/reactive/controller.hpp>
#include <clfnav/system/components.hpp>
#include <clfnav/system/lockstep.hpp>
#include <clfnav/system/run_status.hpp>

namespace clfnav::system {

/// Where the reactive step stands, as the next plan step needs it.
struct ReactiveState {
  std::shared_ptr<const planning::Plan> following;  ///< the plan the robot follows (null: none) ...
  std::size_t waypose_index{0};                     ///< ... its current target there ...
  BodyCommand command;                              ///< ... and the last command.
  std::size_t goal_index{0};                        ///< the mission goal the robot is at.
};

/// What a plan step made.
struct PlanStep {
  std::shared_ptr<const planning::Plan> plan;  ///< the new plan (null: none worth following).
  CycleRecord cycle;
};

/// The result of a run that could not start.
[[nodiscard]] SimResult invalid_run(std::string reason, RunMode mode);

/// The reason of a run stopped with @p status: for kTimeout "<simulated-time
/// or time> limit of @p limit s reached with @p reached of @p goals goals", for
/// kCancelled "the run was cancelled"; empty for the others.
[[nodiscard]] std::string stop_reason(RunStatus status, double limit, std::size_t reached,
                                      std::size_t goals, RunMode mode);

class Navigator {
 public:
  /// @p config must outlive the object, and its start and goals pass
  /// check_mission() (else the run is invalid_run()); throws ParameterError
  /// for invalid parameters. @p mode: the clock the scheduler keeps (named
  /// in the result and the reasons).
  Navigator(const SimConfig& config, RunMode mode);

  // --- the plan step (the planning loop) --------------------------------

  /// One planning cycle at time @p t from the pose estimate @p estimate,
  /// towards the goal of @p state (state.goal_index < goals().size()),
  /// following on from the plan the robot follows there. @p stop is the scheduler's budget; @p
  /// improved as PlanningCycle::run. The cycle is recorded.
  PlanStep plan(double t, const Pose2& estimate, const ReactiveState& state,
                const planning::StopCondition& stop, const PlanningCycle::PlanSink& improved = {});
  /// The moving obstacles perception tracks at time @p t (@p tracks: where
  /// each is then, its velocity and radius), for the next plan steps of a
  /// robot at @p robot: smoothed across calls (TrackFilter,
  /// SimConfig::track_filter), they are planned against in time and marked
  /// in the local maps as discs swept along their velocities
  /// (mover_discs()); see PlanningCycle::set_movers.
  void set_movers(double t, Vec2 robot, std::span<const planning::MovingObstacle> tracks);
  /// The planning cycle (for the plan step's thread: e.g. the tree to draw).
  [[nodiscard]] const PlanningCycle& planning() const noexcept { return planning_; }

  // --- the react step (the reactive loop) -------------------------------

  /// A plan step's plan, published at time @p t, for the react steps from now
  /// on. Returns the plan it replaces (a real-time scheduler frees it on the
  /// planning thread).
  std::shared_ptr<const planning::Plan> take_plan(std::shared_ptr<const planning::Plan> plan,
                                                  double t) noexcept;
  /// A plan step's global-layer measure (@p cycle.has_field): the mission's
  /// progress follows the cost-to-go.
  void field_measure(const CycleRecord& cycle) noexcept;
  /// One reactive tick at time @p t from the pose estimate @p estimate
  /// measured at @p measured_at (the controller's watchdog stops the robot on
  /// a stale one). @p position, where the robot is for the mission's progress
  /// and the walk-and-stop count (the true position in simulation, the
  /// estimate in real time; nothing when unknown). Ends the run when the
  /// mission completes or fails.
  reactive::ReactiveOutput react(double t, const Pose2& estimate, double measured_at,
                                 std::optional<Vec2> position);
  /// The moving obstacles perception tracks now, for the next react steps'
  /// safety filter (reactive::ReactiveController::set_tracked; no allocation).
  void set_tracked(std::span<const reactive::TrackedObject> objects) noexcept {
    controller_.set_tracked(objects);
  }
  /// Records the wall time a tick took [us].
  void tick_took(double us) { tick_us_.push(us); }
  /// Room for @p ticks reactive ticks (a real-time tick does not allocate).
  void reserve(std::size_t ticks);
  /// What the next plan step needs from the react steps.
  [[nodiscard]] ReactiveState reactive_state() const;
  /// The plan the react steps follow (null before the first).
  [[nodiscard]] const std::shared_ptr<const planning::Plan>& following() const noexcept {
    return plan_;
  }

  // --- the end --------------------------------------------------------------

  /// Ends the run with @p status (kTimeout, kCancelled: the scheduler's
  /// decision) unless it has ended already.
  void stop(RunStatus status) noexcept;
  /// The run has ended: completed, failed or stopped.
  [[nodiscard]] bool done() const noexcept { return status_.has_value(); }
  [[nodiscard]] std::optional<RunStatus> status() const noexcept { return status_; }
  /// The mission's goals (SimConfig::goals, and the start when returning to it).
  [[nodiscard]] const std::vector<Vec2>& goals() const noexcept { return goals_; }
  /// The planner goal of the last cycle (trajectory samples).
  [[nodiscard]] Vec2 planner_goal() const noexcept { return planning_.planner_goal(); }

  /// After both steps have stopped: the result (a run not ended otherwise
  /// timed out), with the status's reason. The object is not used afterwards.
  [[nodiscard]] SimResult finish();

 private:
  const SimConfig& c_;
  RunMode mode_;
  std::vector<Vec2> goals_;
  Rng root_;
  // The plan step's state.
  PlanningCycle planning_;
  TrackFilter track_filter_;
  /// The cycles' records (5 Hz): every one for 2^18 cycles (14.5 h), then evenly fewer.
  DecimatingHistory<CycleRecord> cycles_{std::size_t{1} << 18};
  std::map<std::string, std::size_t> status_counts_;  ///< of every cycle.
  planning::PlanStatus last_status_{planning::PlanStatus::kNoSolution};
  std::size_t goal_seen_{0};  ///< the goal index of the last plan step.
  // The react step's state.
  reactive::ReactiveController controller_;
  MissionProgress mission_;
  CommandMetrics command_metrics_;
  std::shared_ptr<const planning::Plan> plan_;
  double plan_time_{-std::numeric_limits<double>::infinity()};
  reactive::ReactiveOutput last_;
  // Per-tick histories in bounded memory (core/history.hpp).
  DecimatingHistory<CommandSample> commands_;
  DecimatingHistory<double> tick_us_;
  std::size_t stop_commands_{0};
  double time_{0.0};
  std::optional<RunStatus> status_;
};

}  // namespace clfnav::system
