#pragma once
/// @file
/// The reactive loop of the paper's Sec. V-C: from the instantaneous pose,
/// the CLF law towards the current waypose of the latest plan (not path
/// tracking), at 300 Hz. Turns in place first when the waypose is outside
/// the field of view (Remark III.2), scales the whole command only when it
/// exceeds a limit, passes it through the CBF safety filter (safety.hpp),
/// ramps it, and stops on a stale pose or a missing plan. On a stale plan a robot inside the
/// filter's barrier backs away instead (kWalk with safety_active, its target its own position).

#include <array>
#include <cmath>
#include <cstddef>
#include <memory>
#include <span>
#include <string_view>

#include <clfnav/clf/clf.hpp>
#include <clfnav/core/angle.hpp>
#include <clfnav/core/command.hpp>
#include <clfnav/core/fields.hpp>
#include <clfnav/core/pose.hpp>
#include <clfnav/core/robot.hpp>
#include <clfnav/core/validate.hpp>
#include <clfnav/planning/plan.hpp>
#include <clfnav/reactive/safety.hpp>

namespace clfnav::reactive {

/// How the reactive loop follows a plan.
enum class Tracker {
  kClf,          ///< the paper's: the CLF law towards the current waypose (Sec. V-C).
  kPurePursuit,  ///< baseline: pure pursuit of a look-ahead point on the plan's trajectory.
};
[[nodiscard]] std::string_view to_string(Tracker t) noexcept;

/// What the radial speed v_r of the CLF law is computed from.
enum class SpeedRange {
  kWaypose,        ///< the distance to the current waypose (the paper's law as printed).
  kRemainingPath,  ///< the path length left to the plan's end (no saw-tooth; clf_command).
  /// Full speed until the braking distance of the path left, then
  /// v_r = sqrt(2 b (L - goal_tolerance)): the robot arrives at rest.
  kBraking,
};
[[nodiscard]] std::string_view to_string(SpeedRange s) noexcept;

/// YAML names of Tracker.
inline constexpr std::array<Choice<Tracker>, 2> kTrackerNames{
    {{"clf", Tracker::kClf}, {"pure_pursuit", Tracker::kPurePursuit}}};
/// YAML names of SpeedRange.
inline constexpr std::array<Choice<SpeedRange>, 3> kSpeedRangeNames{
    {{"braking", SpeedRange::kBraking},
     {"remaining_path", SpeedRange::kRemainingPath},
     {"waypose", SpeedRange::kWaypose}}};

/// Parameters of the reactive loop (fields() gives units, ranges and meanings).
struct ReactiveParams {
  Tracker tracker{Tracker::kClf};
  SpeedRange speed_range{SpeedRange::kBraking};
  /// Keep braking_deceleration below the ramp's max_acceleration, or the
  /// ramp, not b, sets the braking.
  double braking_deceleration{0.5};
  double lookahead{0.8};
  double rate{300.0};  // the runner's tick rate
  /// 0.05 (with planner.model_reactive, the default) makes the robot turn
  /// where each planned edge ends: it walks its plans within 0.059 m
  /// (docs/reactive.md). Steer's CLF alone (model_reactive false) wants 0.4,
  /// which cuts the corners the ramp rounds anyway. Pure pursuit reaches a
  /// waypose within max(waypose_tolerance, lookahead).
  double waypose_tolerance{0.05};
  double behind_angle{2.6};  // about 150 deg
  double goal_tolerance{0.15};
  double max_pose_age{0.1};
  /// Stop commands are never ramped.
  double max_acceleration{1.0};
  double max_yaw_acceleration{1.0};
  double max_plan_age{3.0};
  double progress_window{3.0};
  double settled_retreat_speed{0.01};
  /// The CBF safety filter on the clearance of the plan's local map
  /// (safety.hpp), applied to walking and turning commands before the ramp.
  SafetyParams safety;

  static constexpr std::string_view kSection = "reactive";
  template <class Self, class V>
  static void fields(Self& p, V&& v) {
    v.choice("tracker", p.tracker, kTrackerNames,
             "clf (the CLF law towards the current waypose) or pure_pursuit (baseline)");
    v.choice("speed_range", p.speed_range, kSpeedRangeNames,
             "v_r: full speed until the braking distance of the path left (braking), from the "
             "path length left (remaining_path) or from the distance to the waypose (waypose, as "
             "printed)");
    v.number("rate", p.rate, "Hz", closed(1, 10000), "reactive ticks per second");
    v.number("braking_deceleration", p.braking_deceleration, "m/s^2", open_closed(0, 10),
             "b of the braking speed law, v_r <= sqrt(2 b (path left - goal_tolerance))");
    v.number("lookahead", p.lookahead, "m", open_closed(0, 5), "pure pursuit's look-ahead");
    v.number("waypose_tolerance", p.waypose_tolerance, "m", open_closed(0, 5),
             "advance to the next waypose within this distance, or once the progress along the "
             "plan passed it (pure pursuit: at least lookahead)");
    v.number("behind_angle", p.behind_angle, "rad", open_closed(kPi / 2, kPi),
             "... or, for a plan without waypose samples, when it lies this far behind "
             "(abs(delta))");
    v.number("goal_tolerance", p.goal_tolerance, "m", open_closed(0, 5),
             "stop within this distance of the plan's last waypose");
    v.number("max_pose_age", p.max_pose_age, "s", positive(),
             "older poses give a stop command (watchdog)");
    v.number("max_acceleration", p.max_acceleration, "m/s^2", non_negative(),
             "largest change rate of v_x, v_y while walking or turning (0: off)");
    v.number("max_yaw_acceleration", p.max_yaw_acceleration, "rad/s^2", non_negative(),
             "largest change rate of the yaw rate (0: off)");
    v.number("max_plan_age", p.max_plan_age, "s", positive(),
             "older plans give a stop command ...");
    v.number("settled_retreat_speed", p.settled_retreat_speed, "m/s", non_negative(),
             "... unless the old plan's clearance says the robot is inside the barrier: then it "
             "backs out along the barrier's gradient, until that is slower than this (the "
             "barrier is met only in the limit)");
    v.number("progress_window", p.progress_window, "m", positive(),
             "the progress along a plan is the segment nearest the robot within this much path "
             "ahead of the last (it never goes back)");
    SafetyParams::fields(p.safety, v);
  }

  /// Empty when valid; otherwise names the field and value.
  [[nodiscard]] ValidationError validate() const;
};

/// What the robot is told to do.
enum class Behavior {
  kWalk,         ///< the CLF command towards the current waypose.
  kTurnInPlace,  ///< the waypose is outside the field of view: turn first.
  kStop,         ///< zero velocity (arrived, stale pose, no plan).
};
[[nodiscard]] std::string_view to_string(Behavior b) noexcept;

/// Why the controller stops, when it does.
enum class StopCause { kNone, kArrived, kStalePose, kNoPlan, kStalePlan, kInvalidPose };
[[nodiscard]] std::string_view to_string(StopCause c) noexcept;

/// The result of one tick.
struct ReactiveOutput {
  BodyCommand command;  ///< body-frame command, finite, within the robot's limits.
  Behavior behavior{Behavior::kStop};
  StopCause stop_cause{StopCause::kNoPlan};
  std::size_t waypose_index{0};  ///< index into plan->wayposes of the current target.
  Vec2 target{};                 ///< current target position.
  double target_theta{0.0};      ///< [rad] heading the plan arrives at the target with.
  bool safety_active{false};     ///< the safety filter changed the velocity.
};

/// The two passes of ReactiveController's safety filter: the full one on the
/// command the law gives (the movers' look-ahead constraints and the escape
/// turn), and the exact one after the ramp, on the barriers alone (so that
/// what is sent meets them).
enum class SafetyPass { kFull, kBarriersOnly };

/// One controller per robot; tick() is allocation-free and noexcept.
class ReactiveController {
 public:
  /// Throws ParameterError for invalid parameters.
  ReactiveController(const ReactiveParams& params, const clf::ClfParams& clf,
                     const RobotParams& robot);

  /// The command for @p pose_W measured at @p pose_time, at time @p now [s],
  /// towards @p plan (published at @p plan_time; may be null).
  ReactiveOutput tick(const Pose2& pose_W, double pose_time, double now,
                      const std::shared_ptr<const planning::Plan>& plan, double plan_time) noexcept;

  /// Scales @p u down uniformly when any component exceeds its limit.
  [[nodiscard]] BodyCommand saturate(const BodyCommand& u) const noexcept;

  /// The moving obstacles perception tracks now (world frame), for the next
  /// ticks' safety filter: at most kMaxTrackedObjects of them, the first ones
  /// (give the nearest first). Copied: no allocation.
  void set_tracked(std::span<const TrackedObject> objects) noexcept;

  [[nodiscard]] const ReactiveParams& params() const noexcept { return params_; }

 private:
  ReactiveParams params_;
  clf::ClfParams clf_;
  RobotParams robot_;
  /// Moves progress_ to the segment of @p path (>= 2 poses) nearest the
  /// robot within the next 3 m of path.
  void update_progress(const Pose2& pose, const std::vector<Pose2>& path) noexcept;
  /// Pure pursuit: the command towards the look-ahead point of @p plan.
  [[nodiscard]] BodyCommand pure_pursuit(const Pose2& pose, const planning::Plan& plan,
                                         double speed_range) noexcept;

  /// The safety filter applied to @p u at @p pose on @p plan's clearance.
  /// The filtered @p u: the static barrier of @p plan's clearance (when
  /// there is one) and the tracked objects' barriers at time @p now (with
  /// their look-ahead constraints in the full @p pass). When a mover's barrier
  /// binds at a speed limit (or cannot be met within them) in the full pass, the yaw
  /// rate turns the body's nearer walking axis (forward or backward, the
  /// fast one) towards the barrier's gradient: with 0.2 m/s sideways the
  /// cheapest way to meet it is otherwise to walk backwards in front of the
  /// person, at their speed, instead of leaving their way.
  [[nodiscard]] BodyCommand make_safe(const BodyCommand& u, const Pose2& pose,
                                      const planning::Plan* plan, double now, bool& changed,
                                      SafetyPass pass = SafetyPass::kFull) const noexcept;
  /// The safety filter applied to @p u, then the ramp; remembers what is sent.
  [[nodiscard]] BodyCommand ramped_and_safe(const BodyCommand& u, const Pose2& pose,
                                            const planning::Plan& plan, double now,
                                            bool& changed) noexcept;

  /// Limits the change from the previous command to the accelerations and
  /// remembers the result.
  [[nodiscard]] BodyCommand ramp(const BodyCommand& u, double now) noexcept;

  const planning::Plan* plan_{nullptr};  ///< identity of the plan the index refers to.
  BodyCommand previous_{};               ///< the last command sent ...
  double previous_time_{NAN};            ///< ... and when (NaN: none, or a stop).
  std::size_t index_{1};
  std::size_t progress_{0};  ///< nearest trajectory segment so far (the robot's progress).
  bool turning_{false};
  /// The target of the last walking tick (NaN: none): a different one, or
  /// any on a new plan, is new (clf::TargetPhase), where a turn into view may
  /// begin at any range.
  Vec2 last_target_{NAN, NAN};
  std::array<TrackedObject, kMaxTrackedObjects> tracked_{};
  std::size_t tracked_count_{0};
};

}  // namespace clfnav::reactive
