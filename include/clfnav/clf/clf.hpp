#pragma once
/// @file
/// The omnidirectional Control Lyapunov Function of Huang & Grizzle,
/// "Efficient Anytime CLF Reactive Planning System for a Bipedal Robot on
/// Undulating Terrain", Section III, and its closed-form feedback law.
///
/// State: a robot pose (x, y, theta) and a target position (x_t, y_t) give
/// the robot-pose-centric polar state (r, delta), r the distance to the
/// target and delta = wrap(bearing_to_target - theta) in (-pi, pi].
///
/// Sign convention. In the paper's model (eq. RobotState)
///   r_dot = -cos(delta) v_x - sin(delta) v_y,
///   delta_dot = (sin(delta) v_x - cos(delta) v_y) / r + omega,
/// so the paper's omega is the rate that a pure rotation adds to delta, which
/// is minus the robot's REP-103 yaw rate. The paper's variables live in
/// ClfControl; the single conversion to a robot command is
/// to_body_command(), which sets yaw_rate = -omega.

#include <clfnav/core/command.hpp>
#include <clfnav/core/fields.hpp>
#include <clfnav/core/pose.hpp>
#include <clfnav/core/validate.hpp>

namespace clfnav::clf {

/// Parameters of the CLF and its feedback; defaults are the paper's Table I.
/// Each field's unit, range and meaning are in fields() (core/fields.hpp).
struct ClfParams {
  double alpha{10.0};
  double beta{1.2};
  double gamma{1.0};
  double k_r1{1.0};
  double k_r2{5.0};
  double k_delta1{0.1};
  double k_delta2{10.0};
  double fov_hysteresis{0.17};
  /// Within fov_min_range of its target the law walks the last piece
  /// (sideways, or backwards, for a few centimetres) instead of turning: there
  /// the bearing swings with every centimetre of offset, so a turn would hinge
  /// on millimetres between the plan and the walk. 0.2 m is about one step of
  /// the biped at full speed (0.7 m/s x 0.3 s). An edge to a target behind
  /// still starts with its turn (clf::TargetPhase).
  double fov_min_range{0.2};

  static constexpr std::string_view kSection = "clf";
  template <class Self, class V>
  static void fields(Self& p, V&& v) {
    v.number("alpha", p.alpha, "1", positive(),
             "yaw penalty in J = v_y^2 + alpha omega^2 (eq. optimization; s^2 m^2/rad^2)");
    v.number("beta", p.beta, "1", positive(), "angular scale; field of view +-pi/(2 beta)");
    v.number("gamma", p.gamma, "m", positive(),
             "weight of the heading term in ell (eq. CLFDistance)");
    v.number("k_r1", p.k_r1, "m/s", positive(),
             "asymptotic radial speed of v_r (eq. NewCLFConditions1)");
    v.number("k_r2", p.k_r2, "m", positive(), "distance at which v_r reaches half of k_r1");
    v.number("k_delta1", p.k_delta1, "rad/s", positive(), "gain of the angular feedback v_delta");
    v.number("k_delta2", p.k_delta2, "m", positive(),
             "distance at which v_delta reaches half of its gain");
    v.number("fov_hysteresis", p.fov_hysteresis, "rad", closed(0, 1),
             "a turn into the field of view (planner and reactive loop) ends this far inside it "
             "(not in the paper's table)");
    v.number("fov_min_range", p.fov_min_range, "m", closed(0, 5),
             "... and, on the way to a target, begins only farther than this from it (not in "
             "the paper; 0: the angle alone)");
  }

  /// Empty when every field is in its range; else names the field and value.
  [[nodiscard]] ValidationError validate() const;
};

/// Largest distance [m] the law distinguishes: r is clamped to this so that
/// r^2 and every command stay finite for every finite input.
inline constexpr double kMaxRange = 1e100;

/// Robot-pose-centric polar state of a target (Section III-B).
struct PolarState {
  double r{0.0};      ///< [m] distance from the robot to the target, in [0, kMaxRange].
  double delta{0.0};  ///< [rad] bearing to the target minus heading, in (-pi, pi].
};

/// The polar state of target position @p p_WT seen from @p pose_WB (world frame).
/// r = 0 gives delta = 0.
[[nodiscard]] PolarState polar_state(const Pose2& pose_WB, Vec2 p_WT) noexcept;

/// The CLF value ell = (r^2 + gamma^2 sin^2(beta delta)) / 2 (eq. CLFDistance) [m^2].
[[nodiscard]] double lyapunov(const PolarState& state, const ClfParams& params) noexcept;

/// ell from a pose to a target position; the target's heading plays no role.
[[nodiscard]] double lyapunov(const Pose2& pose_WB, Vec2 p_WT, const ClfParams& params) noexcept;

/// Half-width [rad] of the field of view, pi / (2 beta): the repulsive
/// invariant manifolds of Remark III.2.
[[nodiscard]] double fov_half_angle(const ClfParams& params) noexcept;

/// True when |delta| <= pi / (2 beta).
[[nodiscard]] bool in_field_of_view(double delta, const ClfParams& params) noexcept;

/// The field-of-view rule of Remark III.2, one for the planner's Steer and
/// the reactive loop: outside +-pi/(2 beta) the robot turns in place;
/// @p turning (whether it turns now) ends once |delta| < pi/(2 beta) -
/// fov_hysteresis. Returns whether it turns in place at @p delta.
[[nodiscard]] bool turn_in_place(double delta, const ClfParams& params, bool turning) noexcept;

/// Where a rollout or the reactive loop is on its way to a target, for the
/// range rule of the field of view (ClfParams::fov_min_range).
enum class TargetPhase {
  kNew,       ///< the target has just become the one walked to (an edge's start).
  kUnderWay,  ///< the robot has walked towards it since.
};

/// The same at the polar state @p state, with the range rule: on its way
/// (@p phase kUnderWay) a turn begins only while r > fov_min_range; at a
/// new target it begins at any range, so that an edge to a target behind
/// always starts with its turn. A turn under way ends by the angle alone.
[[nodiscard]] bool turn_in_place(const PolarState& state, const ClfParams& params, bool turning,
                                 TargetPhase phase) noexcept;

/// The motion into the field of view (Remark III.2, with walking): yaw
/// towards the target at @p turn_rate [rad/s] and walk straight at it at
/// @p walk_speed [m/s], so that r_dot = -walk_speed and delta_dot =
/// -sign(delta) turn_rate (the bearing of a target walked straight at does
/// not change). @p walk_speed = 0 is the paper's turn in place. Used while
/// turn_in_place() holds, by the planner's Steer and by the reactive loop.
[[nodiscard]] BodyCommand turn_into_view_command(const PolarState& state, double turn_rate,
                                                 double walk_speed) noexcept;

/// [rad] how far a turn into the field of view at @p delta still has to go
/// before turn_in_place() ends it: |delta| - (pi/(2 beta) - fov_hysteresis)
/// (<= 0 once there).
[[nodiscard]] double turn_angle_left(double delta, const ClfParams& params) noexcept;

/// [rad] the angle the command ramp still turns while it brakes @p yaw_rate
/// [rad/s] to 0 at @p max_yaw_acceleration [rad/s^2]: w^2 / (2 a); 0 without
/// a ramp (@p max_yaw_acceleration 0).
[[nodiscard]] double ramp_braking_angle(double yaw_rate, double max_yaw_acceleration) noexcept;

/// The field-of-view rule with the command ramp: turn_in_place() at
/// @p state (with the range rule of @p phase), and a turn under way ends
/// early by the angle the ramp still turns while it brakes the yaw rate,
/// w^2 / (2 @p max_yaw_acceleration) with w = @p yaw_rate (the command now,
/// turning towards delta), so that the robot walks on from the heading the
/// rule aims at. @p max_yaw_acceleration 0: no ramp.
[[nodiscard]] bool turn_in_place(const PolarState& state, const ClfParams& params, bool turning,
                                 TargetPhase phase, double yaw_rate,
                                 double max_yaw_acceleration) noexcept;

/// The law's command (clf_command) scaled as a whole so that its radial
/// speed is @p v_r [m/s]: a time scaling of the CLF's vector field, whose
/// integral curves stay the same. The zero command at r = 0.
[[nodiscard]] BodyCommand clf_command_at_speed(const PolarState& state, const ClfParams& params,
                                               double v_r) noexcept;

/// @p u scaled down as a whole, only when a component exceeds its limit
/// [m/s, m/s, rad/s] (so that it keeps its direction); non-finite: zero.
[[nodiscard]] BodyCommand saturate_command(const BodyCommand& u, double max_forward_speed,
                                           double max_lateral_speed, double max_yaw_rate) noexcept;

/// The command ramp: @p previous moved towards @p wanted over @p dt [s], the
/// change scaled as a whole (not clamped per component, so the command moves
/// straight towards the wanted one) so that v_x and v_y change at most
/// @p max_acceleration [m/s^2] and the yaw rate @p max_yaw_acceleration
/// [rad/s^2]; a limit of 0 does not limit.
[[nodiscard]] BodyCommand ramp_command(const BodyCommand& previous, const BodyCommand& wanted,
                                       double dt, double max_acceleration,
                                       double max_yaw_acceleration) noexcept;

/// The FoV-penalised distance of the remark in Section IV-B-2:
/// d = ell + k_fov * max(|delta| - pi/(2 beta), 0); @p k_fov [m^2/rad] >= 0.
[[nodiscard]] double fov_penalized_distance(const PolarState& state, const ClfParams& params,
                                            double k_fov) noexcept;

/// The feedback-linearised inputs (v_r, v_delta) with r_dot = -v_r, delta_dot = v_delta.
struct PolarFeedback {
  double v_r{0.0};      ///< [m/s]
  double v_delta{0.0};  ///< [rad/s]
};

/// The feedback of eq. NewCLFConditions1:
/// v_r = k_r1 r / (k_r2 + r), v_delta = -(2/beta) k_delta1 r / (k_delta2 + r) sin(2 beta delta).
[[nodiscard]] PolarFeedback polar_feedback(const PolarState& state,
                                           const ClfParams& params) noexcept;

/// The paper's control variables: body velocities and omega, the rate that
/// rotation adds to delta (omega = -yaw_rate).
struct ClfControl {
  double v_x{0.0};    ///< [m/s] body frame, forward.
  double v_y{0.0};    ///< [m/s] body frame, left.
  double omega{0.0};  ///< [rad/s] paper's omega; the robot's yaw rate is -omega.
};

/// The closed-form minimiser of J = v_y^2 + alpha omega^2 subject to eq.
/// LinearizingFeedbackInverse: omega* (eq. CLFOmega) and v_x*, v_y* (eq. CLFVxVy).
/// D = alpha + r^2 cos^2(delta) >= alpha > 0, so nothing is singular.
[[nodiscard]] ClfControl closed_form_control(const PolarState& state, const PolarFeedback& feedback,
                                             double alpha) noexcept;

/// The one place where the paper's omega becomes a REP-103 yaw rate.
[[nodiscard]] constexpr BodyCommand to_body_command(const ClfControl& control) noexcept {
  return {control.v_x, control.v_y, -control.omega};
}

/// The inverse conversion, for analysis and tests.
[[nodiscard]] constexpr ClfControl to_clf_control(const BodyCommand& command) noexcept {
  return {command.v_x, command.v_y, -command.yaw_rate};
}

/// eq. LinearizingFeedback: (v_r, v_delta) produced by a control (v_x, v_y, omega).
[[nodiscard]] PolarFeedback linearizing_feedback(const PolarState& state,
                                                 const ClfControl& control) noexcept;

/// eq. LinearizingFeedbackInverse: the (v_x, v_y) [m/s] that realise
/// (v_r, v_delta) for a given omega.
[[nodiscard]] Vec2 linearizing_feedback_inverse(const PolarState& state,
                                                const PolarFeedback& feedback,
                                                double omega) noexcept;

/// ell_dot [m^2/s] for given polar rates: -r v_r + (beta gamma^2 / 2) sin(2 beta delta) v_delta.
/// Under polar_feedback() this is
/// -k_r1 r^2/(k_r2 + r) - k_delta1 gamma^2 r/(k_delta2 + r) sin^2(2 beta delta) < 0 for r > 0
/// (eq. DNewCLFConditions1, whose sine factor the paper prints without the square).
[[nodiscard]] double lyapunov_rate(const PolarState& state, const PolarFeedback& rates,
                                   const ClfParams& params) noexcept;

/// The full law for one instant: body-frame command steering @p pose_WB to
/// the target @p p_WT. Allocation-free. Non-finite input gives the zero
/// command; the result is finite for every finite input and valid params.
[[nodiscard]] BodyCommand clf_command(const Pose2& pose_WB, Vec2 p_WT,
                                      const ClfParams& params) noexcept;

/// The same from a polar state.
[[nodiscard]] BodyCommand clf_command(const PolarState& state, const ClfParams& params) noexcept;

/// The law with the radial speed shaped by @p speed_range [m] instead of r:
/// v_r = k_r1 rho / (k_r2 + rho) with rho = max(@p speed_range, r), v_delta
/// and eqs. CLFOmega / CLFVxVy as in clf_command. Any v_r > 0 keeps
/// ell_dot = -r v_r + (beta gamma^2 / 2) sin(2 beta delta) v_delta < 0, so the
/// law is still a CLF feedback; with rho the path length left to the goal,
/// the speed no longer falls towards every waypose and jumps at the switch
/// (the saw-tooth of a waypose-by-waypose CLF). Raising v_r alone bends the
/// integral curves (less turning per metre); the reactive loop scales the
/// whole clf_command instead, which keeps them.
[[nodiscard]] BodyCommand clf_command(const PolarState& state, const ClfParams& params,
                                      double speed_range) noexcept;

}  // namespace clfnav::clf
