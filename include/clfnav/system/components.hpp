#pragma once
/// @file
/// The parts of the reactive planning system (paper Sec. V) that the lockstep
/// runner and the real-time runner share, each free of threads and clocks:
/// - PlanningCycle: one planning-loop cycle (Sec. V-B): crop the local map
///   around the pose estimate, pick this cycle's goal (the final goal inside
///   the local map, else the sub-goal finder's, or a branch in turn missions,
///   Sec. V-B-3), and run the warm-started anytime CLF-RRT* (Alg. 1) for the
///   cycle's budget;
/// - MissionProgress: which goal the mission is at, and when it has failed
///   for lack of progress;
/// - RunMetrics: smoothness of the command stream (largest change between
///   consecutive commands, the jump at each waypose switch), walk-and-stop
///   events (Sec. VI-E) and, on the true trajectory, distance, clearance and
///   collisions.

#include <cstdint>
#include <deque>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include <clfnav/map/local_map.hpp>
#include <clfnav/mission/intersections.hpp>
#include <clfnav/mission/subgoal.hpp>
#include <clfnav/planning/planner.hpp>
#include <clfnav/reactive/controller.hpp>
#include <clfnav/system/config.hpp>
#include <clfnav/system/global_layer.hpp>

namespace clfnav::system {

struct SimConfig;
struct SimResult;

/// [m] How far a push moves the biped @p a off its way before its steps can
/// stop it: with xi = rho tau, push_speed / rho (sinh(xi) + cosh(xi)
/// (cosh(xi) - 1) / sinh(xi)): the step it lands in, then one step placed to
/// end without the push's velocity. 0 when push_probability is 0. With the
/// defaults and 0.3 m/s: 0.17 m.
[[nodiscard]] double push_displacement(const sim::AlipParams& a);

/// The planner's parameters as the planning cycle uses them: the reactive
/// loop's ramp (which Steer rolls out) and, for clearance_preferred 0, the
/// push_displacement() of the robot (the clearance cost off without pushes).
[[nodiscard]] planning::PlannerParams resolved_planner_params(const SimConfig& c);

/// What one planning cycle did.
struct CycleRecord {
  double t{0.0};
  Pose2 pose;  ///< pose estimate the cycle planned from.
  map::GridGeometry local;
  Vec2 goal;
  bool subgoal{false};
  planning::PlanStatus status{planning::PlanStatus::kNoSolution};
  double wall_ms{0.0};
  std::size_t iterations{0};  ///< CLF-RRT* iterations this cycle ran.
  bool has_field{false};      ///< the global layer ran (the fields below are set).
  double cost_to_go{std::numeric_limits<double>::infinity()};  ///< at the pose estimate.
  std::uint64_t field_revision{0};  ///< the field's revision after this cycle.
};

/// The moving obstacles @p movers as a local map marks them for a robot at
/// @p robot with footprint radius @p footprint: each disc swept along its
/// velocity over @p horizon seconds (where it goes next, so plans pass beside
/// its way, not through it), the sweep cut short where the swept disc would
/// come within 5 cm of the robot's footprint (the robot's own cell is never
/// marked where a mover will be: its start would be in collision, and no
/// plan could leave).
[[nodiscard]] std::vector<map::Disc> mover_discs(std::span<const planning::MovingObstacle> movers,
                                                 double horizon, double footprint, Vec2 robot);

/// The planning loop's state between cycles.
class PlanningCycle {
 public:
  /// @p config must outlive the object; throws ParameterError for invalid parameters.
  explicit PlanningCycle(const SimConfig& config);

  /// One cycle at time @p t from the pose estimate @p estimate, towards
  /// mission goal @p goal. @p previous is the plan the reactive loop follows
  /// (may be null) and @p waypose_index its current target there; with warm
  /// start on, the path up to that waypose is kept (Sec. VI-E). @p seed seeds
  /// this cycle's sampling. Returns the new plan, or null when the cycle
  /// produced none worth following (the record says why). @p improved, when
  /// set, gets every improved exact plan as the planner publishes it within
  /// the cycle (on the calling thread; an exact returned plan has the cost
  /// of the last of them), so that a real-time runner can hand it over at once.
  using PlanSink = std::function<void(std::shared_ptr<const planning::Plan>)>;
  /// The moving obstacles perception sees for the next run()s (copied): as
  /// @p discs in the local maps, and as @p predicted for the planner, which
  /// keeps its distance from them in time (planning::MovingObstacle, their
  /// positions at the next run()'s time). The global layer never sees them:
  /// its memory is of the static world.
  void set_movers(std::span<const map::Disc> discs,
                  std::span<const planning::MovingObstacle> predicted) {
    movers_.assign(discs.begin(), discs.end());
    predicted_.assign(predicted.begin(), predicted.end());
  }

  std::shared_ptr<const planning::Plan> run(double t, const Pose2& estimate, Vec2 goal,
                                            const std::shared_ptr<const planning::Plan>& previous,
                                            std::size_t waypose_index,
                                            const planning::StopCondition& stop, std::uint64_t seed,
                                            CycleRecord& record, const PlanSink& improved = {});

  /// The command the robot walks with now (the reactive loop's last output):
  /// the next run()'s trees start their ramp from it
  /// (planning::PlannerParams::model_reactive). Non-finite: at rest.
  void set_robot_command(const BodyCommand& command) noexcept {
    robot_command_ = command.is_finite() ? command : BodyCommand{};
  }

  /// Forget the sub-goal held for hysteresis (a mission goal was reached).
  void goal_reached() noexcept {
    previous_subgoal_.reset();
    if (global_) global_->goal_reached();
  }

  [[nodiscard]] const planning::ClfRrtStar& planner() const noexcept { return planner_; }
  /// Sub-goals chosen, in order.
  [[nodiscard]] const std::vector<Vec2>& subgoals() const noexcept { return subgoals_; }
  /// Turn missions: where the robot decided to turn.
  [[nodiscard]] const std::vector<Vec2>& turns() const noexcept { return turns_; }
  /// The last cycle's planner goal (the first mission goal before any cycle).
  [[nodiscard]] Vec2 planner_goal() const noexcept { return planner_goal_; }
  /// The global layer (null when off or in turn missions).
  [[nodiscard]] const GlobalLayer* global() const noexcept { return global_ ? &*global_ : nullptr; }
  [[nodiscard]] GlobalLayer* global() noexcept { return global_ ? &*global_ : nullptr; }
  /// The last cycle's plan, whatever its status (kNoSolution with a reason
  /// when the cycle found no goal to plan to).
  [[nodiscard]] const planning::Plan& last_plan() const noexcept { return last_plan_; }
  /// The last cycle's local map.
  [[nodiscard]] const map::LocalMap& local_map() const noexcept { return local_; }
  /// The map local maps are cropped from: the configured world, coarsened to
  /// map.cell_size (a third of the footprint radius by default) when finer.
  [[nodiscard]] const map::GridMap& planning_world() const noexcept;

 private:
  /// Direction of travel: from where the robot was 1 m of path ago.
  double travel_direction(const Pose2& estimate);
  /// Direction from the newest walked point at least branches.radius from
  /// @p p in a straight line (where the path crossed the branch ring) to
  /// @p p; nothing when no walked point is that far (the caller then takes
  /// the direction of travel).
  [[nodiscard]] std::optional<double> approach_direction(Vec2 p) const;
  std::optional<mission::Subgoal> turn_goal(const Pose2& pose, Vec2 goal, double travel);

  const SimConfig& c_;
  std::optional<map::GridMap> coarse_world_;  ///< set when the world is finer than needed.
  planning::ClfRrtStar planner_;
  map::LocalMapBuilder builder_;
  map::LocalMap local_;
  std::vector<map::Disc> movers_;                    ///< set_movers().
  std::vector<planning::MovingObstacle> predicted_;  ///< set_movers().
  std::optional<GlobalLayer> global_;
  planning::Plan last_plan_;
  std::optional<Vec2> previous_subgoal_;
  std::optional<Vec2> committed_turn_;  ///< branch target committed to at the last intersection.
  double committed_bearing_{0.0};       ///< [rad] that branch's bearing from the decision point.
  std::size_t decided_branches_{0};     ///< branches seen at that decision ...
  double decision_travel_{0.0};         ///< ... and the approach it was decided from [rad].
  std::optional<Vec2> last_decision_;   ///< where that decision was taken.
  /// Where a committed branch was reached and its bearing, the direction of
  /// travel for the next metre (the walked path still points the old way).
  std::optional<std::pair<Vec2, double>> turned_;
  std::deque<Vec2> history_;            ///< recent cycle positions, newest last.
  std::optional<Pose2> unsolved_root_;  ///< root of a tree that has no solution yet.
  Vec2 unsolved_goal_;
  std::vector<Vec2> subgoals_;
  std::vector<Vec2> turns_;
  Vec2 planner_goal_;
  BodyCommand robot_command_;  ///< set_robot_command()
};

/// Goals in order, with the no-progress watchdog of the mission FSM.
class MissionProgress {
 public:
  enum class Event { kNone, kGoalReached, kCompleted, kFailed };

  /// What the goals are.
  enum class GoalKind {
    kGoal,        ///< places to reach (within goal_tolerance).
    kCheckpoint,  ///< checkpoints of a turn mission (below).
  };

  /// @p goals non-empty, judged by @p rules' goal_tolerance, no_progress_time,
  /// progress_distance and no_plan_time (fail when no plan was published for
  /// that long; inf: never). Checkpoints of turn missions count as reached
  /// within max(goal_tolerance, checkpoint_tolerance) (a corridor's
  /// half-width), and there walking checkpoint_tolerance on also counts as
  /// progress (a corridor may lead away first).
  MissionProgress(std::vector<Vec2> goals, GoalKind kind, const SystemParams& rules);

  /// A plan was published at time @p t.
  void plan_published(double t) noexcept { last_plan_ = t; }

  /// The global layer's cost-to-go at the robot, @p value [m], measured at
  /// time @p t on field revision @p revision. Once given, progress is the
  /// cost-to-go falling by progress_distance, not the straight-line distance (a detour
  /// round a pocket walks away from the goal); a field that grew (the robot
  /// saw a wall) is measured from its new value.
  void field_measure(double t, double value, std::uint64_t revision) noexcept;

  /// Update with the robot's position at time @p t.
  Event update(double t, Vec2 position);

  [[nodiscard]] std::size_t goal_index() const noexcept { return index_; }
  [[nodiscard]] const std::vector<Vec2>& goals() const noexcept { return goals_; }
  [[nodiscard]] Vec2 current_goal() const noexcept {
    return goals_[std::min(index_, goals_.size() - 1)];
  }
  /// Why the mission failed (after kFailed); @p last_status is appended.
  [[nodiscard]] std::string failure_reason(std::string_view last_status) const;

 private:
  std::vector<Vec2> goals_;
  bool checkpoints_;
  double tolerance_;
  double no_progress_time_;
  double progress_distance_;
  double checkpoint_tolerance_;
  std::size_t index_{0};
  double best_distance_;
  double last_progress_time_{0.0};
  double no_plan_time_;
  double last_plan_{0.0};
  bool no_plan_{false};    ///< the failure was for lack of a plan.
  bool started_{false};    ///< update() was called.
  bool use_field_{false};  ///< field_measure() was called.
  double best_value_{std::numeric_limits<double>::infinity()};
  double progress_value_{std::numeric_limits<double>::infinity()};  ///< at the last progress.
  std::uint64_t revision_{0};
  std::optional<Vec2> progress_position_;  ///< where the robot was at the last progress.
};

/// Measures of the command stream; fills the matching fields of SimResult.
class CommandMetrics {
 public:
  /// @p stop_speed as SystemParams::stop_speed; walk-and-stop counts only
  /// while the robot is more than 1 m from @p final_goal.
  CommandMetrics(double stop_speed, Vec2 final_goal);

  /// Every reactive tick's output at time @p t, with the robot at @p position.
  void add(double t, const reactive::ReactiveOutput& out, Vec2 position);
  /// Copies the measures into @p r.
  void write(SimResult& r) const;

 private:
  double stop_speed_;
  Vec2 final_goal_;
  std::optional<reactive::ReactiveOutput> last_;
  bool slow_{false};
  double max_dvx_{0.0}, max_dvy_{0.0}, max_dw_{0.0};
  std::vector<double> switch_jumps_;
  std::size_t stop_and_go_{0};
};

/// Measures on the robot's true trajectory; fills the matching fields of SimResult.
class TruthMetrics {
 public:
  explicit TruthMetrics(Vec2 start);
  /// The robot's true position and the true clearance (minus footprint) there.
  void add(Vec2 position, double clearance);
  /// Clearances at or above this change nothing but the distance: add() needs
  /// them exact only below it (for TrueWorld::clearance(p, below)).
  [[nodiscard]] double exact_below() const noexcept { return std::max(min_clearance_, 0.0) + 1e-9; }
  /// Copies the measures into @p r.
  void write(SimResult& r) const;

 private:
  Vec2 previous_position_;
  bool in_collision_{false};
  double distance_{0.0};
  double min_clearance_;
  std::size_t collisions_{0};
};

/// The true world of a run, for collisions: the world with the derived
/// layers the robot's maps use.
class TrueWorld {
 public:
  TrueWorld(const map::GridMap& world, const map::TerrainParams& terrain, double footprint);
  /// Clearance minus footprint at @p p (-inf outside the world): the exact
  /// distance from @p p to the nearest blocked cell's square (as
  /// shared/tools/true_clearance.py measures it) where that is below the
  /// footprint + kExactReach; farther out the distance between cell centres
  /// less one cell diagonal, a lower bound.
  [[nodiscard]] double clearance(Vec2 p) const noexcept;
  /// [m] beyond the footprint, the clearance is exact up to this.
  static constexpr double kExactReach = 0.5;
  /// The same, but exact only where it is below @p below [m]: elsewhere a lower
  /// bound that is at least @p below (a metric that needs no more costs less).
  [[nodiscard]] double clearance(Vec2 p, double below) const noexcept;
  /// Smoothed ground elevation at @p p (NaN where unknown or outside).
  [[nodiscard]] double elevation(Vec2 p) const noexcept;
  [[nodiscard]] const map::GridGeometry& geometry() const noexcept { return geometry_; }

 private:
  map::GridGeometry geometry_;
  std::vector<float> clearance_;       ///< [m] centre to nearest blocked centre, per cell.
  std::vector<float> elevation_;       ///< [m] smoothed, per cell.
  std::vector<std::uint8_t> blocked_;  ///< not walkable, per cell.
  double footprint_;
};

/// Checks the start and goals of @p c against @p truth; returns a reason
/// for a person when the run cannot start.
[[nodiscard]] std::optional<std::string> check_mission(const SimConfig& c, const TrueWorld& truth,
                                                       const std::vector<Vec2>& goals);

/// The mission's goals: c.goals, plus the start when returning to it.
[[nodiscard]] std::vector<Vec2> mission_goals(const SimConfig& c);

}  // namespace clfnav::system
