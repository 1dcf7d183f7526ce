#include <algorithm>
#include <cmath>

#include <clfnav/clf/clf.hpp>
#include <clfnav/core/angle.hpp>

namespace clfnav::clf {

ValidationError ClfParams::validate() const {
  return validate_fields(*this);
}

PolarState polar_state(const Pose2& pose_WB, Vec2 p_WT) noexcept {
  const double dx = p_WT.x - pose_WB.x;
  const double dy = p_WT.y - pose_WB.y;
  double r = std::sqrt(dx * dx + dy * dy);
  if (!(r <= kMaxRange) && !std::isnan(dx) && !std::isnan(dy)) r = kMaxRange;  // huge or overflowed
  if (r == 0.0) return {0.0, 0.0};
  return {r, wrap_angle(std::atan2(dy, dx) - pose_WB.theta)};
}

double lyapunov(const PolarState& state, const ClfParams& params) noexcept {
  const double s = std::sin(params.beta * state.delta);
  return 0.5 * (state.r * state.r + params.gamma * params.gamma * s * s);
}

double lyapunov(const Pose2& pose_WB, Vec2 p_WT, const ClfParams& params) noexcept {
  return lyapunov(polar_state(pose_WB, p_WT), params);
}

double fov_half_angle(const ClfParams& params) noexcept {
  return kPi / (2.0 * params.beta);
}

bool in_field_of_view(double delta, const ClfParams& params) noexcept {
  return std::abs(delta) <= fov_half_angle(params);
}

bool turn_in_place(double delta, const ClfParams& params, bool turning) noexcept {
  const double fov = fov_half_angle(params);
  const double d = std::abs(delta);
  return turning ? !(d < fov - params.fov_hysteresis) : d > fov;
}

BodyCommand turn_into_view_command(const PolarState& state, double turn_rate,
                                   double walk_speed) noexcept {
  const double direction = state.delta >= 0.0 ? 1.0 : -1.0;
  if (!(state.r > 0.0)) return {0.0, 0.0, direction * turn_rate};
  return {walk_speed * std::cos(state.delta), walk_speed * std::sin(state.delta),
          direction * turn_rate};
}

double turn_angle_left(double delta, const ClfParams& params) noexcept {
  return std::abs(delta) - (fov_half_angle(params) - params.fov_hysteresis);
}

double ramp_braking_angle(double yaw_rate, double max_yaw_acceleration) noexcept {
  return max_yaw_acceleration > 0.0 ? yaw_rate * yaw_rate / (2.0 * max_yaw_acceleration) : 0.0;
}

bool turn_in_place(const PolarState& state, const ClfParams& params, bool turning,
                   TargetPhase phase) noexcept {
  if (!turning && phase == TargetPhase::kUnderWay && !(state.r > params.fov_min_range))
    return false;
  return turn_in_place(state.delta, params, turning);
}

bool turn_in_place(const PolarState& state, const ClfParams& params, bool turning,
                   TargetPhase phase, double yaw_rate, double max_yaw_acceleration) noexcept {
  const double delta = state.delta;
  bool turn = turn_in_place(state, params, turning, phase);
  if (turn && turning && max_yaw_acceleration > 0.0 && yaw_rate * delta > 0.0 &&
      turn_angle_left(delta, params) <= ramp_braking_angle(yaw_rate, max_yaw_acceleration))
    turn = false;
  return turn;
}

BodyCommand clf_command_at_speed(const PolarState& state, const ClfParams& params,
                                 double v_r) noexcept {
  const BodyCommand plain = clf_command(state, params);
  const double own = params.k_r1 * state.r / (params.k_r2 + state.r);
  const double scale = own > 0.0 ? v_r / own : 0.0;
  return {scale * plain.v_x, scale * plain.v_y, scale * plain.yaw_rate};
}

BodyCommand saturate_command(const BodyCommand& u, double max_forward_speed,
                             double max_lateral_speed, double max_yaw_rate) noexcept {
  if (!u.is_finite()) return {};
  const double ratio =
      std::max({std::abs(u.v_x) / max_forward_speed, std::abs(u.v_y) / max_lateral_speed,
                std::abs(u.yaw_rate) / max_yaw_rate});
  if (!(ratio > 1.0)) return u;
  return {u.v_x / ratio, u.v_y / ratio, u.yaw_rate / ratio};
}

BodyCommand ramp_command(const BodyCommand& previous, const BodyCommand& wanted, double dt,
                         double max_acceleration, double max_yaw_acceleration) noexcept {
  double k = 1.0;
  const auto fit = [&](double change, double rate) {
    if (rate > 0.0 && std::abs(change) > rate * dt) k = std::min(k, rate * dt / std::abs(change));
  };
  fit(wanted.v_x - previous.v_x, max_acceleration);
  fit(wanted.v_y - previous.v_y, max_acceleration);
  fit(wanted.yaw_rate - previous.yaw_rate, max_yaw_acceleration);
  return {previous.v_x + k * (wanted.v_x - previous.v_x),
          previous.v_y + k * (wanted.v_y - previous.v_y),
          previous.yaw_rate + k * (wanted.yaw_rate - previous.yaw_rate)};
}

double fov_penalized_distance(const PolarState& state, const ClfParams& params,
                              double k_fov) noexcept {
  return lyapunov(state, params) +
         k_fov * std::max(std::abs(state.delta) - fov_half_angle(params), 0.0);
}

PolarFeedback polar_feedback(const PolarState& state, const ClfParams& params) noexcept {
  const double r = state.r;
  return {params.k_r1 * r / (params.k_r2 + r), -(2.0 / params.beta) * params.k_delta1 *
                                                   (r / (params.k_delta2 + r)) *
                                                   std::sin(2.0 * params.beta * state.delta)};
}

namespace {

/// eqs. CLFOmega and CLFVxVy with cos(delta), sin(delta) already known.
ClfControl closed_form(double r, double c, double s, const PolarFeedback& feedback,
                       double alpha) noexcept {
  const double v_r = feedback.v_r;
  const double v_d = feedback.v_delta;
  const double denominator = alpha + r * r * c * c;
  ClfControl control;
  control.omega = r * c * (r * v_d * c - v_r * s) / denominator;  // eq. CLFOmega
  control.v_y = alpha * (v_r * s - r * v_d * c) / denominator;    // eq. CLFVxVy
  control.v_x =
      (v_r * c * r * r + alpha * v_d * s * r + alpha * v_r * c) / denominator;  // eq. CLFVxVy
  return control;
}

/// The whole law from r, delta and its cosine and sine; v_r at @p rho >= r.
BodyCommand command_from(double r, double delta, double c, double s, const ClfParams& params,
                         double rho = 0.0) noexcept {
  PolarFeedback feedback = polar_feedback(PolarState{r, delta}, params);
  if (rho > r && rho <= kMaxRange) feedback.v_r = params.k_r1 * rho / (params.k_r2 + rho);
  const BodyCommand command = to_body_command(closed_form(r, c, s, feedback, params.alpha));
  return command.is_finite() ? command : BodyCommand{};
}

}  // namespace

ClfControl closed_form_control(const PolarState& state, const PolarFeedback& feedback,
                               double alpha) noexcept {
  return closed_form(state.r, std::cos(state.delta), std::sin(state.delta), feedback, alpha);
}

PolarFeedback linearizing_feedback(const PolarState& state, const ClfControl& control) noexcept {
  const double c = std::cos(state.delta);
  const double s = std::sin(state.delta);
  return {c * control.v_x + s * control.v_y,
          (s * control.v_x - c * control.v_y) / state.r + control.omega};
}

Vec2 linearizing_feedback_inverse(const PolarState& state, const PolarFeedback& feedback,
                                  double omega) noexcept {
  const double c = std::cos(state.delta);
  const double s = std::sin(state.delta);
  const double turn = feedback.v_delta - omega;
  return {c * feedback.v_r + state.r * s * turn, s * feedback.v_r - state.r * c * turn};
}

double lyapunov_rate(const PolarState& state, const PolarFeedback& rates,
                     const ClfParams& params) noexcept {
  return -state.r * rates.v_r + 0.5 * params.beta * params.gamma * params.gamma *
                                    std::sin(2.0 * params.beta * state.delta) * rates.v_delta;
}

BodyCommand clf_command(const PolarState& state, const ClfParams& params) noexcept {
  return command_from(state.r, state.delta, std::cos(state.delta), std::sin(state.delta), params);
}

BodyCommand clf_command(const PolarState& state, const ClfParams& params,
                        double speed_range) noexcept {
  if (state.r == 0.0) return {};
  return command_from(state.r, state.delta, std::cos(state.delta), std::sin(state.delta), params,
                      speed_range);
}

BodyCommand clf_command(const Pose2& pose_WB, Vec2 p_WT, const ClfParams& params) noexcept {
  if (!pose_WB.is_finite() || !p_WT.is_finite()) return {};
  // Work with the target in the body frame: delta = atan2(y_B, x_B) is
  // already in (-pi, pi] and cos/sin(delta) come from the vector itself,
  // which saves a wrap and a sincos per evaluation.
  const Vec2 p_B = to_body(pose_WB, p_WT);
  const double r = std::sqrt(p_B.x * p_B.x + p_B.y * p_B.y);
  if (!(r <= kMaxRange) || r == 0.0) return clf_command(polar_state(pose_WB, p_WT), params);
  double delta = std::atan2(p_B.y, p_B.x);
  if (delta <= -kPi) delta = kPi;  // atan2(-0, x < 0) = -pi lies outside (-pi, pi]
  return command_from(r, delta, p_B.x / r, p_B.y / r, params);
}

}  // namespace clfnav::clf
