#pragma once
/// @file
/// The global layer of the reactive planning system (beyond the paper: its
/// Sec. VII names a global planner as the remedy for the sub-goal finder's
/// local minima; move_base and Nav2 split the work the same way). Every
/// planning cycle it
///  1. writes the local map into the map memory (global::MapMemory),
///  2. repairs (or, for a new goal, recomputes) the cost-to-go field
///     (global::CostToGoField) towards the mission goal,
///  3. chooses the planner's goal: the final goal when its cheapest route stays
///     inside the local map, else the arc candidate of least cost-to-come
///     (global::CostToCome within the local map) plus cost-to-go, with the
///     hysteresis of the paper's finder (find_subgoal_on_field),
///  4. watches the cost-to-go at the robot: when it has not fallen by
///     recovery_progress for recovery_time while the robot stays put, a
///     recovery marks what blocks in the memory (the field's narrow passage the
///     planner cannot take, else the unreachable sub-goal), repairs the field
///     and, when the robot had no plan, backs out along the walked path.
/// The local CLF-RRT* then plans the last metres towards that goal.

#include <cstdint>
#include <deque>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <clfnav/core/fields.hpp>
#include <clfnav/core/pose.hpp>
#include <clfnav/core/validate.hpp>
#include <clfnav/global/cost_to_go.hpp>
#include <clfnav/global/memory.hpp>
#include <clfnav/map/grid.hpp>
#include <clfnav/map/local_map.hpp>
#include <clfnav/mission/subgoal.hpp>
#include <clfnav/planning/planner.hpp>

namespace clfnav::system {

/// Parameters of the global layer (fields() gives units, ranges and meanings).
struct GlobalParams {
  bool enabled{true};
  bool prior_map{false};  // the ROS node: the map topic
  double resolution{0.1};
  double map_border{0.3};
  /// The band below footprint + planner.clearance_margin is the one the local
  /// planner only walks to leave a tight start.
  double margin_penalty{50.0};
  double unknown_penalty{1.0};
  double k_traversability{1.0};
  double recovery_time{10.0};
  double recovery_progress{0.5};
  double recovery_radius{2.0};
  double mark_radius{0.4};
  double backout_distance{1.5};
  double backout_timeout{10.0};
  double breadcrumb_spacing{0.25};
  double breadcrumb_length{30.0};
  std::size_t max_recoveries{20};
  /// As move_base / Nav2 run their global planner slower than the local one.
  double replan_period{1.0};

  static constexpr std::string_view kSection = "global";
  template <class Self, class V>
  static void fields(Self& p, V&& v) {
    v.boolean("enabled", p.enabled,
              "sub-goals from the global cost-to-go (false: the paper's straight-line rule)");
    v.boolean("prior_map", p.prior_map,
              "seed the map memory with the world map (else unseen space is optimistic)");
    v.number("resolution", p.resolution, "m", open_closed(0, 5),
             "memory cells of about this size (whole world cells, no coarser than half the "
             "footprint radius)");
    v.number("map_border", p.map_border, "m", closed(0, 5),
             "edge of each local map not written to memory");
    v.number("margin_penalty", p.margin_penalty, "1", non_negative(),
             "extra cost per metre where the clearance is below footprint + "
             "planner.clearance_margin");
    v.number("unknown_penalty", p.unknown_penalty, "1", non_negative(),
             "extra cost per metre on unseen cells");
    v.number("k_traversability", p.k_traversability, "1/m", non_negative(),
             "weight of the terrain term k_s C_s + (C_e - e_ref) per metre");
    v.number("recovery_time", p.recovery_time, "s", positive(),
             "no cost-to-go progress for this long (robot staying put) starts a recovery");
    v.number("recovery_progress", p.recovery_progress, "m", positive(),
             "decrease of the cost-to-go that counts as progress");
    v.number("recovery_radius", p.recovery_radius, "m", positive(),
             "a robot that walked this far from where it stalled is not stuck");
    v.number("mark_radius", p.mark_radius, "m", open_closed(0, 5),
             "radius of the disc a recovery marks as blocked");
    v.number("backout_distance", p.backout_distance, "m", closed(0, 20),
             "how far back along the walked path a back-out goes");
    v.number("backout_timeout", p.backout_timeout, "s", positive(),
             "a back-out goal not reached in this long is given up");
    v.number("breadcrumb_spacing", p.breadcrumb_spacing, "m", open_closed(0, 5),
             "the walked path that back-outs follow is kept as points this far apart ...");
    v.number("breadcrumb_length", p.breadcrumb_length, "m", positive(),
             "... over its last this much");
    v.number("max_recoveries", p.max_recoveries, "-", non_negative(),
             "recoveries per mission goal");
    v.number("replan_period", p.replan_period, "s", open_closed(0, 60),
             "the field is repaired and the goal chosen anew this often (sooner when the choice "
             "is no longer usable)");
  }

  [[nodiscard]] ValidationError validate() const;
  /// The field's parameters for a robot of @p footprint [m] whose planner keeps
  /// @p margin [m] beyond it, on terrain weighted by @p k_s.
  [[nodiscard]] global::FieldParams field_params(double footprint, double margin,
                                                 double k_s) const noexcept;
};

/// One recovery of a run.
struct RecoveryRecord {
  double t{0.0};         ///< [s] when it started.
  double duration{0.0};  ///< [s] until the cost-to-go fell again (or the run ended).
  Vec2 position;         ///< robot position when it started.
  Vec2 marked;           ///< centre of the disc marked as blocked (when marks) ...
  bool marks{false};     ///< ... a disc was marked (not for "no progress", nor on the goal).
  bool backed_out{false};
  std::string reason;  ///< "narrow passage", "unreachable sub-goal" or "no progress".
};

/// The global layer's state between planning cycles (no threads, no clocks).
class GlobalLayer {
 public:
  /// @p world: the world grid the local maps are cropped from (geometry, and the
  /// prior when params.prior_map; its derived layers are computed here with
  /// @p terrain). @p planner_clearance [m]: the clearance the local planner
  /// needs away from a tight start (footprint + clearance margin): the field's
  /// band, and what a recovery looks for. Throws ParameterError for invalid params.
  GlobalLayer(const GlobalParams& params, const map::GridMap& world,
              const map::TerrainParams& terrain, double footprint, double planner_clearance);

  /// Step 1-2 of a cycle: memory from @p local; a new @p goal gets a fresh
  /// field, otherwise the changed cells wait for the next repair, which is
  /// lazy (exact up to the cost-to-go around @p pose plus @p slack [m]: what the
  /// goal choice reads; the rest waits).
  void update(const map::LocalMap& local, const Pose2& pose, Vec2 goal, double slack);

  /// Step 3: the planner's goal for this cycle (nothing when no goal is usable).
  /// At time @p t [s] the last choice is kept for replan_period while it stays
  /// usable (in the local map and free, more than half the arc radius away, the
  /// final goal not newly in view); otherwise the field is repaired and the
  /// goal chosen anew. @p t NaN: always anew.
  [[nodiscard]] std::optional<mission::Subgoal> choose(
      const map::LocalMap& local, const Pose2& pose, Vec2 goal,
      const mission::SubgoalParams& params, std::optional<Vec2> previous,
      double t = std::numeric_limits<double>::quiet_NaN());

  /// Step 4, after the planner ran: @p status of this cycle, @p planner_goal it
  /// planned to, @p have_plan whether the robot has a plan to follow. A
  /// recovery may set a back-out goal, which choose() returns while it is in force.
  void watch(double t, const map::LocalMap& local, const Pose2& pose, planning::PlanStatus status,
             Vec2 planner_goal, bool have_plan);
  /// A back-out goal in force (set by watch()).
  [[nodiscard]] const std::optional<Vec2>& backout() const noexcept { return backout_; }

  /// A mission goal was reached: the next goal gets a fresh field and recovery budget.
  void goal_reached() noexcept;

  /// Cost-to-go near @p p: the least value + distance over the cells within
  /// the footprint's margin band (a robot inside the band still has a value);
  /// +inf when none is reachable.
  [[nodiscard]] double value_near(Vec2 p) const noexcept;

  /// The field's cheapest way from @p p towards the goal while it stays in
  /// @p local (the planner's sampling guide, ClfRrtStar::set_route); empty
  /// when @p p's cell has no finite value.
  [[nodiscard]] std::vector<Vec2> route(const map::LocalMap& local, Vec2 p) const;

  [[nodiscard]] const global::MapMemory& memory() const noexcept { return memory_; }
  [[nodiscard]] const global::CostToGoField& field() const noexcept { return field_; }
  /// The memory and the field moved out at the end of a run (no copy of a
  /// large world's arrays); the layer must not be used afterwards.
  [[nodiscard]] global::MapMemory release_memory() noexcept { return std::move(memory_); }
  [[nodiscard]] global::CostToGoField release_field() noexcept { return std::move(field_); }
  [[nodiscard]] const std::vector<RecoveryRecord>& recoveries() const noexcept {
    return recoveries_;
  }

 private:
  void start_recovery(double t, const map::LocalMap& local, const Pose2& pose,
                      planning::PlanStatus status, Vec2 planner_goal, bool have_plan);
  void end_recovery(double t) noexcept;
  /// Repairs the field for every change since the last repair, focused on the last pose.
  void repair_now();

  GlobalParams params_;
  double footprint_;
  double planner_clearance_;
  global::MapMemory memory_;
  global::CostToGoField field_;
  global::CostToCome come_;
  bool field_goal_set_{false};
  std::vector<std::uint32_t> unrepaired_;  ///< memory cells changed since the last repair.
  Pose2 focus_pose_;
  double focus_slack_{0.0};
  std::optional<mission::Subgoal> last_choice_;
  double last_choice_t_{0.0};
  // Recovery monitor.
  double best_value_{0.0};
  double best_time_{0.0};
  Vec2 best_position_;
  bool monitoring_{false};
  std::uint64_t seen_revision_{0};
  std::size_t recoveries_this_goal_{0};
  std::optional<std::size_t> active_;  ///< index of the recovery in progress.
  std::optional<Vec2> backout_;
  double backout_until_{0.0};
  std::deque<Vec2> breadcrumbs_;  ///< walked path, every 0.25 m, newest last.
  std::vector<RecoveryRecord> recoveries_;
};

/// The sub-goal finder's choice (mission::find_subgoal) with the global
/// layer's field instead of the straight-line cost-to-goal (beyond the paper; its Sec. VII): the
/// final goal is the goal when it lies inside the local map, is free for the footprint and its
/// cheapest route stays inside the local map (cost-to-come there at most route_factor times the
/// cost-to-go at the robot plus route_slack) and is not winding (at most winding_factor times the
/// straight distance plus the arc radius); otherwise each arc candidate that keeps @p clearance [m]
/// (what the planner keeps: footprint + its margin; the footprint alone where no candidate does)
/// costs @p come (cost-to-come within the local map) plus @p field (cost-to-go) at it, and the
/// cheapest wins, with the previous sub-goal kept unless a candidate is cheaper by
/// params.hysteresis. A candidate need not be visible from the robot: the cost-to-come goes round
/// what is in the way. When no arc candidate is reachable, the last point of
/// the field's descent path inside the arc is the goal. Returns nothing when
/// neither exists.
[[nodiscard]] std::optional<mission::Subgoal> find_subgoal_on_field(
    const map::LocalMap& local, const Pose2& robot, Vec2 final_goal, double footprint,
    double clearance, const mission::SubgoalParams& params, const global::CostToGoField& field,
    const global::CostToCome& come, std::optional<Vec2> previous);

}  // namespace clfnav::system
