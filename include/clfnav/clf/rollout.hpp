#pragma once
/// @file
/// Closed-loop rollouts of the CLF law: the integral curves of the vector
/// field of Section III that become the edges of the CLF-RRT* (Section IV,
/// "Steering and Extending") and the paths of Figs. 5 and 6.
///
/// The world-frame kinematics x_dot_W = R(theta) v_B, theta_dot = yaw_rate
/// are integrated, never the polar model, so the sign convention of the
/// command is exercised by every rollout.

#include <cstddef>
#include <functional>
#include <limits>
#include <string_view>
#include <vector>

#include <clfnav/clf/clf.hpp>
#include <clfnav/core/command.hpp>
#include <clfnav/core/pose.hpp>
#include <clfnav/core/validate.hpp>

namespace clfnav::clf {

/// How the command is applied along a rollout.
enum class CommandMode {
  kContinuous,         ///< Re-evaluated continuously (fixed-step RK4).
  kPiecewiseConstant,  ///< Evaluated at the start of each step of duration tau and held (biped).
};

/// Parameters of a rollout.
struct RolloutParams {
  double dt{0.02};         ///< [s] RK4 step, and sample spacing in both modes, (0, 1].
  double tolerance{0.05};  ///< [m] stop once r <= tolerance, > 0.
  /// [m] kappa: path-length cap, > 0 (inf: none).
  double max_length{std::numeric_limits<double>::infinity()};
  std::size_t max_steps{200000};               ///< cap on integration steps, >= 1.
  CommandMode mode{CommandMode::kContinuous};  ///< continuous or piecewise constant.
  double step_duration{0.3};  ///< [s] tau, the hold time in kPiecewiseConstant mode, (0, 10].
  /// [m] piecewise mode: a step also ends after this much path (planner edges), > 0.
  double max_step_length{std::numeric_limits<double>::infinity()};
  /// piecewise mode: a step is stretched beyond step_duration to cover this fraction of the
  /// distance r left (the slow tail of v_r = k_r1 r / (k_r2 + r)), [0, 1); 0: never. A
  /// stretched step is sampled at its end only.
  double min_step_fraction{0.0};
  double max_step_turn{0.2};  ///< [rad] ... as long as it turns at most this much, > 0.
  bool annotate{true};  ///< fill every sample's delta and ell (false: only polar.r, for speed).
  /// [rad/s] outside the field of view (clf::turn_in_place) the robot turns
  /// at this rate into it, as the reactive loop does, then follows the law
  /// (clf::turn_into_view_command). 0: the law everywhere (the paper's
  /// curves, Figs. 5 and 6), >= 0.
  double turn_rate{0.0};
  /// [m/s] ... walking straight at the target meanwhile (a walking turn;
  /// samples along the straight segment at most max_step_length and
  /// step_duration apart, flagged `turning`). 0: a turn in place, one sample
  /// at its end, same position, command (0, 0, +-turn_rate) held from the
  /// sample before. >= 0.
  double turn_speed{0.0};
  /// The reactive loop's shaping of the law, so that Steer rolls out what
  /// the robot walks (issue 12, item 2). @p cruise_speed > 0 [m/s]: the law's
  /// command is scaled as a whole to v_r = cruise_speed (the reactive speed
  /// law away from the goal; clf_command_at_speed) and saturated by the
  /// max_* limits (the turn into view is not scaled). max_acceleration or
  /// max_yaw_acceleration > 0: the applied command follows that through the
  /// ramp (ramp_command), from initial_command, and the turn ends early by
  /// the ramp's braking angle. Any of these makes the rollout a sequence of
  /// held commands (exact arcs, each at most step_duration and
  /// max_step_length long, and at most the distance left to the target
  /// less half the tolerance), in either mode; each holds the ramp's mean
  /// over its step. Once the ramp holds a walking turn's command, the turn
  /// is walked in closed form (straight at the target, sampled only for the
  /// checks along it). The range rule of the field of view
  /// (ClfParams::fov_min_range) treats the first step as a new target
  /// (clf::TargetPhase). All 0: the law itself.
  double cruise_speed{0.0};
  double max_forward_speed{std::numeric_limits<double>::infinity()};  ///< [m/s] > 0.
  double max_lateral_speed{std::numeric_limits<double>::infinity()};  ///< [m/s] > 0.
  double max_yaw_rate{std::numeric_limits<double>::infinity()};       ///< [rad/s] > 0.
  double max_acceleration{0.0};      ///< [m/s^2] >= 0 (0: no ramp).
  double max_yaw_acceleration{0.0};  ///< [rad/s^2] >= 0 (0: no ramp).
  BodyCommand initial_command{};     ///< the command applied just before the start.

  /// True when cruise_speed or a ramp shapes the law.
  [[nodiscard]] bool shaped() const noexcept {
    return cruise_speed > 0.0 || max_acceleration > 0.0 || max_yaw_acceleration > 0.0;
  }

  /// Empty when valid; otherwise names the field and value.
  [[nodiscard]] ValidationError validate() const;
};

/// Why a rollout ended.
enum class RolloutEnd {
  kReachedTarget,  ///< r <= tolerance.
  kMaxLength,      ///< travelled max_length metres (the RRT* "extend" end).
  kStepCap,        ///< max_steps taken without reaching the target.
  kInvalidInput,   ///< non-finite start pose or target; the rollout holds the start only.
  kStopped,        ///< the observer passed to rollout_into asked to stop.
};

/// Human-readable name of a RolloutEnd ("reached_target", ...).
[[nodiscard]] std::string_view to_string(RolloutEnd end) noexcept;

/// One sample of a rollout.
struct RolloutSample {
  double t{0.0};         ///< [s] time since the start.
  double length{0.0};    ///< [m] path length travelled since the start.
  Pose2 pose;            ///< world-frame pose.
  BodyCommand command;   ///< command applied from this instant on (held value in piecewise mode).
  PolarState polar;      ///< (r, delta) of the target from this pose (delta NaN unless annotated).
  double lyapunov{0.0};  ///< ell at this pose [m^2] (NaN unless annotated).
  bool turning{false};   ///< its command is the turn into the field of view.
};

/// A sampled closed-loop curve from a start pose towards a target position.
struct Rollout {
  std::vector<RolloutSample> samples;  ///< first is the start; never empty after rollout().
  RolloutEnd end{RolloutEnd::kInvalidInput};
  /// The ramp's command after the last sample (the next rollout's
  /// initial_command); shaped rollouts only, else the last sample's command.
  BodyCommand final_command{};

  /// Total path length [m] (0 when empty).
  [[nodiscard]] double length() const noexcept {
    return samples.empty() ? 0.0 : samples.back().length;
  }
  /// Final pose (the start when only one sample).
  [[nodiscard]] const Pose2& end_pose() const { return samples.back().pose; }
};

/// A sample at pose @p pose (time @p t [s], path length @p length [m]) with
/// the command applied from it; with @p annotate, the polar state and ell of
/// target @p p_WT, else only polar.r (delta and ell NaN).
[[nodiscard]] RolloutSample make_rollout_sample(double t, double length, const Pose2& pose,
                                                const BodyCommand& command, Vec2 p_WT,
                                                const ClfParams& params, bool annotate) noexcept;

/// Rolls out the closed loop from @p start_WB towards @p p_WT. The params are
/// validated (throws ParameterError naming the field). Non-finite inputs end
/// with RolloutEnd::kInvalidInput instead of throwing.
[[nodiscard]] Rollout rollout(const Pose2& start_WB, Vec2 p_WT, const ClfParams& clf_params,
                              const RolloutParams& params);

/// Watches a rollout as it grows: called with the rollout after every new
/// sample (the start included); returning false stops it with
/// RolloutEnd::kStopped. The command of the last sample may still change (in
/// piecewise mode it becomes the next held command), every earlier sample is
/// final.
using RolloutObserver = std::function<bool(const Rollout&)>;

/// The same, reusing @p out's storage (no allocation once it is large enough).
/// Params are assumed valid (call validate() once beforehand). A non-empty
/// @p keep_going may stop the rollout early (the planner abandons a steer
/// once its cost can no longer win).
void rollout_into(const Pose2& start_WB, Vec2 p_WT, const ClfParams& clf_params,
                  const RolloutParams& params, Rollout& out,
                  const RolloutObserver& keep_going = {});

}  // namespace clfnav::clf
