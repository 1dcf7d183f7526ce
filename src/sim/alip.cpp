#include <algorithm>
#include <cmath>
#include <string>

#include <clfnav/core/angle.hpp>
#include <clfnav/sim/alip.hpp>

namespace clfnav::sim {

ValidationError AlipParams::validate() const {
  if (auto e = validate_fields(*this)) return e;
  if (step_time_jitter > 0.5 * step_duration) {
    return range_error(kSection, "step_time_jitter", step_time_jitter,
                       closed(0, 0.5 * step_duration));
  }
  return std::nullopt;
}

double AlipParams::rho() const noexcept {
  return std::sqrt(gravity / com_height);
}

AlipAxis alip_flow(const AlipAxis& state, double foot, double rho, double duration) noexcept {
  const double xi = rho * duration;
  const double ch = std::cosh(xi);
  const double sh = std::sinh(xi);
  return {ch * state.position + sh / rho * state.velocity + (1.0 - ch) * foot,
          rho * sh * state.position + ch * state.velocity - rho * sh * foot};
}

double alip_foot_for_end_velocity(const AlipAxis& state, double end_velocity, double rho,
                                  double duration) noexcept {
  const double xi = rho * duration;
  return state.position + (std::cosh(xi) * state.velocity - end_velocity) / (rho * std::sinh(xi));
}

AlipState AlipStep::at(double t) const noexcept {
  const double elapsed = std::clamp(t - start.t, 0.0, duration);
  AlipState s;
  s.t = start.t + elapsed;
  const AlipAxis x = alip_flow({start.pose.x, start.velocity_W.x}, foot_W.x, rho, elapsed);
  const AlipAxis y = alip_flow({start.pose.y, start.velocity_W.y}, foot_W.y, rho, elapsed);
  s.pose = {x.position, y.position, wrap_angle(start.pose.theta + command.yaw_rate * elapsed)};
  s.velocity_W = {x.velocity, y.velocity};
  return s;
}

AlipRobot::AlipRobot(const AlipParams& params, const Pose2& start_WB, std::uint64_t seed)
    : params_(params), rho_(params.rho()), rng_(seed) {
  throw_if_invalid(params.validate());
  if (!start_WB.is_finite()) {
    throw ParameterError("AlipRobot: start pose (" + format_value(start_WB.x) + ", " +
                         format_value(start_WB.y) + ", " + format_value(start_WB.theta) +
                         ") is invalid: must be finite");
  }
  state_.pose = {start_WB.x, start_WB.y, wrap_angle(start_WB.theta)};
  last_step_.start = state_;
  last_step_.foot_W = state_.pose.position();
  last_step_.rho = rho_;
}

const AlipStep& AlipRobot::step(const BodyCommand& command) noexcept {
  AlipStep next;
  next.start = state_;
  next.command = command.is_finite() ? command : BodyCommand{};
  next.rho = rho_;
  const double tau = params_.step_duration;
  // The commanded body velocity, in the world frame at touchdown.
  const Vec2 v_W = rotate({next.command.v_x, next.command.v_y}, state_.pose.theta);
  next.foot_W = {
      alip_foot_for_end_velocity({state_.pose.x, state_.velocity_W.x}, v_W.x, rho_, tau),
      alip_foot_for_end_velocity({state_.pose.y, state_.velocity_W.y}, v_W.y, rho_, tau)};
  if (params_.foot_placement_noise > 0.0) {
    // The first step is taken from standing: its stance foot was not swung,
    // so it carries no placement error (the draws keep the stream aligned).
    const Vec2 error{rng_.normal(0.0, params_.foot_placement_noise),
                     rng_.normal(0.0, params_.foot_placement_noise)};
    if (steps_taken_ > 0) next.foot_W = next.foot_W + error;
  }
  next.duration = tau;
  if (params_.step_time_jitter > 0.0) {
    next.duration += rng_.uniform(-params_.step_time_jitter, params_.step_time_jitter);
  }
  if (params_.push_probability > 0.0 && rng_.uniform(0.0, 1.0) < params_.push_probability) {
    const double direction = rng_.uniform(-kPi, kPi);
    next.push_W = {params_.push_speed * std::cos(direction),
                   params_.push_speed * std::sin(direction)};
    next.start.velocity_W = next.start.velocity_W + next.push_W;
  }
  last_step_ = next;
  state_ = last_step_.end();
  ++steps_taken_;
  return last_step_;
}

}  // namespace clfnav::sim
