#pragma once
/// @file
/// What a planning call returns: its status, why it stopped, and the
/// immutable Plan (wayposes and dense trajectory) that the reactive loop
/// tracks. Kept apart from the planner so that the reactive loop and the
/// robot interfaces need no planner.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <clfnav/core/pose.hpp>
#include <clfnav/map/clearance_grid.hpp>

namespace clfnav::planning {

/// Outcome of a planning call; never converted to bool.
enum class PlanStatus {
  kExact,         ///< a path reaches the goal within goal_tolerance.
  kApproximate,   ///< no path reaches the goal; the path to the closest reachable node.
  kNoSolution,    ///< the tree never got closer to the goal than the start.
  kInvalidStart,  ///< start not finite or outside the local map.
  kInvalidGoal,   ///< goal not finite, outside the local map or in collision.
  kCancelled,     ///< cancelled before any path reached the goal.
  /// The start's footprint disc touches a blocked cell (LocalMap::is_free is
  /// false); the reason names the clearance and the footprint. Last, so that
  /// the numbers of the others (wire format) do not change.
  kStartInCollision,
  /// Not a plan's status: reset() or warm_start() set the problem up and
  /// solve() may run. Last, as kStartInCollision.
  kReady,
};

/// "exact", "approximate", "no_solution", "invalid_start", "invalid_goal",
/// "cancelled", "start_in_collision", "ready".
[[nodiscard]] std::string_view to_string(PlanStatus s) noexcept;

/// Why a solve() ended.
enum class StopReason {
  kNotRun,      ///< no problem set (reset() failed or was not called): no iteration.
  kIterations,  ///< StopCondition::max_iterations ran.
  kTime,        ///< StopCondition::time_budget was used up.
  kCost,        ///< an exact path costs at most StopCondition::cost_threshold.
  kConverged,   ///< stall_iterations without a stall_fraction improvement.
  kCancelled,   ///< StopCondition::cancel was set.
  kTreeFull,    ///< the tree holds PlannerParams::max_nodes nodes.
};

/// "not_run", "iterations", "time", "cost", "converged", "cancelled",
/// "tree_full".
[[nodiscard]] std::string_view to_string(StopReason s) noexcept;

/// The side of a moving obstacle's way a plan passes it on (planner.hpp,
/// PlannerParams::mover_side_cost).
struct PassSide {
  std::uint64_t id{0};  ///< the obstacle's track (MovingObstacle::id).
  int side{0};          ///< +1: on its left (its velocity's), -1: on its right.
};

/// An immutable planning result.
struct Plan {
  PlanStatus status{PlanStatus::kNoSolution};
  std::string reason;  ///< empty for kExact; else why, for a person.
  /// root, ..., last node (the robot steers to each position in turn).
  std::vector<Pose2> wayposes;
  std::vector<Pose2> trajectory;  ///< the dense CLF trajectory through the wayposes.
  /// Index into trajectory of each waypose (the trajectory passes through
  /// them); empty for a hand-made plan.
  std::vector<std::size_t> waypose_samples;
  /// [m] how far the mission goes on past this plan's goal (0: the goal is
  /// final). Set by the system when the goal is a sub-goal, so the reactive
  /// loop does not slow down towards it.
  double continues_for{0.0};
  double cost{0.0};
  double distance_cost{0.0};
  /// The map part of cost: k_t T and the clearance cost (PlannerParams::clearance_cost).
  double traversability_cost{0.0};
  std::size_t iterations{0};
  std::size_t tree_size{0};
  StopReason stopped{StopReason::kNotRun};  ///< why the solve() that made it ended.
  /// [s] since the start of the solve() that found it; NaN if none.
  double time_to_first_solution{std::numeric_limits<double>::quiet_NaN()};
  /// ([s] since the start of the solve() that found it, cost) per improvement since reset();
  /// the cost the best path is chosen by: `cost` plus any side penalty of a
  /// committed moving obstacle (PlannerParams::mover_side_cost).
  std::vector<std::pair<double, double>> cost_history;
  Vec2 goal{};
  /// The side of every tracked moving obstacle's way (id not 0, moving at
  /// 0.1 m/s or more) that the path passes it on where it comes closest:
  /// the next cycle's planner commits to them (set_pass_sides).
  std::vector<PassSide> pass_sides;
  /// The clearance of the local map the plan was made on (set by the system
  /// for the reactive loop's safety filter; null: no filter).
  std::shared_ptr<const map::ClearanceGrid> clearance;
};

}  // namespace clfnav::planning
