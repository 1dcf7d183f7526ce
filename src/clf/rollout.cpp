#include <algorithm>
#include <cmath>

#include <clfnav/clf/rollout.hpp>
#include <clfnav/core/angle.hpp>
#include <clfnav/core/fields.hpp>
#include <clfnav/core/kinematics.hpp>

namespace clfnav::clf {

ValidationError RolloutParams::validate() const {
  const auto check = [](std::string_view key, double value, const Range& range) -> ValidationError {
    if (range.contains(value)) return std::nullopt;
    return range_error("rollout", key, value, range);
  };
  if (auto e = check("dt", dt, closed(1e-9, 1))) return e;
  if (auto e = check("tolerance", tolerance, positive())) return e;
  if (auto e = check("max_length", max_length, positive_or_inf())) return e;
  if (max_steps < 1) return range_error("rollout", "max_steps", 0, at_least(1));
  if (auto e = check("step_duration", step_duration, closed(1e-6, 10))) return e;
  if (auto e = check("max_step_length", max_step_length, positive_or_inf())) return e;
  if (auto e = check("min_step_fraction", min_step_fraction, closed_open(0, 1))) return e;
  if (auto e = check("max_step_turn", max_step_turn, positive())) return e;
  if (auto e = check("turn_rate", turn_rate, non_negative())) return e;
  if (auto e = check("turn_speed", turn_speed, non_negative())) return e;
  if (auto e = check("cruise_speed", cruise_speed, non_negative())) return e;
  if (auto e = check("max_forward_speed", max_forward_speed, positive_or_inf())) return e;
  if (auto e = check("max_lateral_speed", max_lateral_speed, positive_or_inf())) return e;
  if (auto e = check("max_yaw_rate", max_yaw_rate, positive_or_inf())) return e;
  if (auto e = check("max_acceleration", max_acceleration, non_negative())) return e;
  if (auto e = check("max_yaw_acceleration", max_yaw_acceleration, non_negative())) return e;
  if (!initial_command.is_finite())
    return std::string("rollout.initial_command is invalid: must be finite");
  return std::nullopt;
}

std::string_view to_string(RolloutEnd end) noexcept {
  switch (end) {
    case RolloutEnd::kReachedTarget:
      return "reached_target";
    case RolloutEnd::kMaxLength:
      return "max_length";
    case RolloutEnd::kStepCap:
      return "step_cap";
    case RolloutEnd::kInvalidInput:
      return "invalid_input";
    case RolloutEnd::kStopped:
      return "stopped";
  }
  return "unknown";
}

namespace {

/// State integrated in continuous mode: the pose (heading unwrapped) and the
/// path length.
struct FlowState {
  double x, y, theta, length;
};

FlowState flow(const FlowState& s, Vec2 p_WT, const ClfParams& params) noexcept {
  const BodyCommand u = clf_command(Pose2{s.x, s.y, s.theta}, p_WT, params);
  const PoseRate rate = pose_rate(Pose2{s.x, s.y, s.theta}, u);
  return {rate.x_dot, rate.y_dot, rate.theta_dot, u.speed()};
}

FlowState axpy(const FlowState& s, double h, const FlowState& k) noexcept {
  return {s.x + h * k.x, s.y + h * k.y, s.theta + h * k.theta, s.length + h * k.length};
}

FlowState rk4_step(const FlowState& s, double h, Vec2 p_WT, const ClfParams& params) noexcept {
  const FlowState k1 = flow(s, p_WT, params);
  const FlowState k2 = flow(axpy(s, 0.5 * h, k1), p_WT, params);
  const FlowState k3 = flow(axpy(s, 0.5 * h, k2), p_WT, params);
  const FlowState k4 = flow(axpy(s, h, k3), p_WT, params);
  return {s.x + h / 6.0 * (k1.x + 2.0 * k2.x + 2.0 * k3.x + k4.x),
          s.y + h / 6.0 * (k1.y + 2.0 * k2.y + 2.0 * k3.y + k4.y),
          s.theta + h / 6.0 * (k1.theta + 2.0 * k2.theta + 2.0 * k3.theta + k4.theta),
          s.length + h / 6.0 * (k1.length + 2.0 * k2.length + 2.0 * k3.length + k4.length)};
}

/// Sets out.end and returns true when the last sample reached the target or
/// the path-length cap, or the observer asks to stop.
bool ended(Rollout& out, const RolloutParams& params, bool at_cap,
           const RolloutObserver& keep_going) {
  if (keep_going && !keep_going(out)) {
    out.end = RolloutEnd::kStopped;
    return true;
  }
  if (out.samples.back().polar.r <= params.tolerance) {
    out.end = RolloutEnd::kReachedTarget;
    return true;
  }
  if (at_cap) {
    out.end = RolloutEnd::kMaxLength;
    return true;
  }
  return false;
}

/// The walking turn into view from the last sample (its pose @p s from the
/// target), of @p duration [s] and @p walked [m] of path: the heading turns
/// at params.turn_rate towards the target (@p direction, +-1) while the
/// robot walks straight at it at params.turn_speed (r falls, the bearing of
/// the target stays). Exact, so its samples are spaced only for the checks
/// along it: at most max_step_length and min(step_duration, 10 dt) apart (one
/// at its end for a turn in place), each with the turn's command at its own
/// delta but the last, which has the law's.
void append_walking_turn(const PolarState& s, double duration, double walked, double direction,
                         Vec2 p_WT, const ClfParams& clf_params, const RolloutParams& params,
                         Rollout& out) {
  RolloutSample& last = out.samples.back();
  const Pose2 from = last.pose;
  const Vec2 towards = s.r > 0.0 ? (1.0 / s.r) * (p_WT - from.position()) : Vec2{0.0, 0.0};
  const double t0 = last.t;
  const double length0 = last.length;
  std::size_t pieces = 1;
  if (walked > 0.0) {
    const double by_length =
        std::isfinite(params.max_step_length) ? std::ceil(walked / params.max_step_length) : 1.0;
    const double by_time = std::ceil(duration / std::min(params.step_duration, 10.0 * params.dt));
    pieces = static_cast<std::size_t>(std::clamp(std::max(by_length, by_time), 1.0, 1e6));
  }
  last.turning = true;
  last.command = turn_into_view_command(s, params.turn_rate, params.turn_speed);
  for (std::size_t i = 1; i <= pieces; ++i) {
    const double f = static_cast<double>(i) / static_cast<double>(pieces);
    const Pose2 pose{from.x + f * walked * towards.x, from.y + f * walked * towards.y,
                     wrap_angle(from.theta + direction * f * duration * params.turn_rate)};
    RolloutSample sample =
        make_rollout_sample(t0 + f * duration, length0 + f * walked, pose,
                            clf_command(pose, p_WT, clf_params), p_WT, clf_params, params.annotate);
    if (i < pieces) {
      sample.turning = true;
      sample.command =
          turn_into_view_command(polar_state(pose, p_WT), params.turn_rate, params.turn_speed);
    }
    out.samples.push_back(sample);
  }
}

/// The length [m] a walking turn of @p duration [s] from the last sample
/// (target at @p s) walks: turn_speed duration, but at most to half the
/// tolerance short of the target and to the path-length cap (@p at_cap set
/// then); @p duration shrinks to match.
double walking_turn_length(const PolarState& s, const RolloutParams& params, const Rollout& out,
                           double& duration, bool& at_cap) noexcept {
  at_cap = false;
  double walked = params.turn_speed * duration;
  if (!(walked > 0.0)) return 0.0;
  const double to_target = std::max(0.0, s.r - 0.5 * params.tolerance);
  const double to_cap = params.max_length - out.samples.back().length;
  if (walked > to_target) walked = to_target;
  if (walked >= to_cap) {
    walked = to_cap;
    at_cap = true;
  }
  duration = walked / params.turn_speed;
  return walked;
}

/// With params.turn_rate > 0 and the target outside the field of view of
/// the last sample: the turn into it (until |delta| is fov_hysteresis
/// inside, clf::turn_into_view_command; append_walking_turn). The turn ends
/// early once r reaches the tolerance or the path reaches max_length
/// (@p at_cap). Returns the time it took (0: none).
double turn_into_view(Vec2 p_WT, const ClfParams& clf_params, const RolloutParams& params,
                      Rollout& out, bool& at_cap) {
  at_cap = false;
  if (!(params.turn_rate > 0.0)) return 0.0;
  const PolarState s = polar_state(out.samples.back().pose, p_WT);
  const TargetPhase phase = out.samples.size() == 1 ? TargetPhase::kNew : TargetPhase::kUnderWay;
  if (!turn_in_place(s, clf_params, false, phase)) return 0.0;
  double duration = turn_angle_left(s.delta, clf_params) / params.turn_rate;
  const double walked = walking_turn_length(s, params, out, duration, at_cap);
  if (!(duration > 0.0)) return 0.0;
  append_walking_turn(s, duration, walked, s.delta > 0.0 ? 1.0 : -1.0, p_WT, clf_params, params,
                      out);
  return duration;
}

void rollout_continuous(const Pose2& start, Vec2 p_WT, const ClfParams& clf_params,
                        const RolloutParams& params, Rollout& out,
                        const RolloutObserver& keep_going) {
  FlowState s{start.x, start.y, start.theta, 0.0};
  double t = 0.0;
  for (std::size_t step = 0; step < params.max_steps; ++step) {
    bool turn_at_cap = false;
    if (const double turned = turn_into_view(p_WT, clf_params, params, out, turn_at_cap);
        turned > 0.0) {
      t += turned;
      const RolloutSample& turned_to = out.samples.back();
      s = {turned_to.pose.x, turned_to.pose.y, turned_to.pose.theta, turned_to.length};
      if (ended(out, params, turn_at_cap, keep_going)) return;
    }
    double h = params.dt;
    FlowState next = rk4_step(s, h, p_WT, clf_params);
    bool at_cap = false;
    if (next.length >= params.max_length) {
      // Shorten the last step so that it ends on kappa; the length grows
      // almost linearly over one step, so two secant corrections suffice.
      for (int refine = 0; refine < 2 && next.length > s.length; ++refine) {
        h *= (params.max_length - s.length) / (next.length - s.length);
        next = rk4_step(s, h, p_WT, clf_params);
      }
      at_cap = true;
    }
    s = next;
    t += h;
    const Pose2 pose{s.x, s.y, wrap_angle(s.theta)};
    out.samples.push_back(make_rollout_sample(
        t, s.length, pose, clf_command(pose, p_WT, clf_params), p_WT, clf_params, params.annotate));
    if (ended(out, params, at_cap, keep_going)) return;
  }
  out.end = RolloutEnd::kStepCap;
}

/// How long the command @p held, read at distance @p r from the target, is
/// held: step_duration, stretched to cover min_step_fraction r while the turn
/// stays within max_step_turn, and never more than max_step_length of path.
double hold_time(const BodyCommand& held, double r, const RolloutParams& params) noexcept {
  const double speed = held.speed();
  double step_time = params.step_duration;
  if (params.min_step_fraction > 0.0 && speed > 0.0) {
    double stretched = params.min_step_fraction * r / speed;
    const double turn_rate = std::abs(held.yaw_rate);
    if (turn_rate * stretched > params.max_step_turn) stretched = params.max_step_turn / turn_rate;
    step_time = std::max(step_time, stretched);
  }
  if (speed * step_time > params.max_step_length) step_time = params.max_step_length / speed;
  return step_time;
}

void rollout_piecewise(const Pose2& start, Vec2 p_WT, const ClfParams& clf_params,
                       const RolloutParams& params, Rollout& out,
                       const RolloutObserver& keep_going) {
  Pose2 step_start = start;
  double t = 0.0;
  double length = 0.0;
  std::size_t taken = 0;
  while (taken < params.max_steps) {
    bool turn_at_cap = false;
    if (const double turned = turn_into_view(p_WT, clf_params, params, out, turn_at_cap);
        turned > 0.0) {
      t += turned;
      step_start = out.samples.back().pose;
      length = out.samples.back().length;
      if (ended(out, params, turn_at_cap, keep_going)) return;
    }
    // The command is read once, at the start of the step, and held.
    const BodyCommand held = clf_command(step_start, p_WT, clf_params);
    out.samples.back().command = held;
    const double speed = held.speed();
    const double step_time = hold_time(held, out.samples.back().polar.r, params);
    // A step stretched beyond step_duration (the slow tail) is sampled at its
    // end only: its arc is exact and no longer than max_step_length.
    const auto substeps =
        step_time > params.step_duration
            ? std::size_t{1}
            : static_cast<std::size_t>(std::max(1.0, std::ceil(step_time / params.dt - 1e-9)));
    const double h = step_time / static_cast<double>(substeps);
    for (std::size_t k = 1; k <= substeps && taken < params.max_steps; ++k, ++taken) {
      double elapsed = h * static_cast<double>(k);
      bool at_cap = false;
      if (length + speed * h >= params.max_length) {
        elapsed = h * static_cast<double>(k - 1) + (params.max_length - length) / speed;
        at_cap = true;
      }
      const Pose2 pose = integrate_constant_command(step_start, held, elapsed);
      const double step_length = at_cap ? params.max_length : length + speed * h;
      const double t_sample = at_cap ? t + elapsed : t + h * static_cast<double>(k);
      out.samples.push_back(make_rollout_sample(t_sample, step_length, pose, held, p_WT, clf_params,
                                                params.annotate));
      length = step_length;
      if (ended(out, params, at_cap, keep_going)) return;
    }
    t += step_time;
    step_start = out.samples.back().pose;
  }
  out.end = RolloutEnd::kStepCap;
}

/// [rad] the largest heading change of one held step of a shaped turn into view.
constexpr double kTurnStep = 0.05;

/// The mean over a step of @p h [s] of the command the ramp moves from
/// @p previous to @p end (its value after the step): the straight line
/// between them, reached at tau = the largest change over its rate (<= h)
/// and held after that, so mean = previous + (end - previous)(1 - tau/2h).
/// A held command with this mean moves the robot as the ramp does on a
/// straight line and turns it by the same angle.
BodyCommand ramp_mean(const BodyCommand& previous, const BodyCommand& end, double h,
                      const RolloutParams& params) noexcept {
  double tau = 0.0;
  const auto reach = [&tau](double change, double rate) {
    if (rate > 0.0) tau = std::max(tau, std::abs(change) / rate);
  };
  const BodyCommand d{end.v_x - previous.v_x, end.v_y - previous.v_y,
                      end.yaw_rate - previous.yaw_rate};
  reach(d.v_x, params.max_acceleration);
  reach(d.v_y, params.max_acceleration);
  reach(d.yaw_rate, params.max_yaw_acceleration);
  // Without a ramp on a component the change is immediate (tau 0 for it).
  const double f = h > 0.0 ? 1.0 - 0.5 * std::min(tau, h) / h : 0.5;
  return {previous.v_x + f * d.v_x, previous.v_y + f * d.v_y, previous.yaw_rate + f * d.yaw_rate};
}

/// True when the command ramp holds the turn's command @p wanted: the yaw
/// rate has reached turn_rate and the velocity, which only rotates with the
/// body (at turn_rate), is within one such step's reach of it, so that the
/// ramp follows it from then on.
bool ramp_follows_turn(const BodyCommand& previous, const BodyCommand& wanted,
                       const RolloutParams& params) noexcept {
  const double h = kTurnStep / params.turn_rate;
  const auto within = [h](double change, double rate) {
    return !(rate > 0.0) || std::abs(change) <= rate * h;
  };
  return std::abs(wanted.yaw_rate - previous.yaw_rate) <= 1e-12 * params.turn_rate &&
         within(wanted.v_x - previous.v_x, params.max_acceleration) &&
         within(wanted.v_y - previous.v_y, params.max_acceleration);
}

/// The shaped rollout: the reactive loop's tick, one held command per step
/// (see RolloutParams::shaped()).
void rollout_shaped(const Pose2& start, Vec2 p_WT, const ClfParams& clf_params,
                    const RolloutParams& params, Rollout& out, const RolloutObserver& keep_going) {
  Pose2 pose = start;
  BodyCommand previous = params.initial_command;
  bool turning = false;
  double t = 0.0;
  double length = 0.0;
  for (std::size_t step = 0; step < params.max_steps; ++step) {
    const PolarState s = polar_state(pose, p_WT);
    const bool may_turn = params.turn_rate > 0.0;
    turning = may_turn && turn_in_place(s, clf_params, turning,
                                        step == 0 ? TargetPhase::kNew : TargetPhase::kUnderWay,
                                        previous.yaw_rate, params.max_yaw_acceleration);
    BodyCommand wanted;
    if (turning) {
      wanted = turn_into_view_command(s, params.turn_rate, params.turn_speed);
      if (ramp_follows_turn(previous, wanted, params)) {
        // The ramp holds the turn's command (which only rotates with the
        // body, slower than the ramp can follow): the walking turn is exact,
        // up to where the rule ends it with the ramp's braking angle.
        double duration = (turn_angle_left(s.delta, clf_params) -
                           ramp_braking_angle(wanted.yaw_rate, params.max_yaw_acceleration)) /
                          params.turn_rate;
        bool at_cap = false;
        const double walked = walking_turn_length(s, params, out, duration, at_cap);
        if (duration > kTurnStep / params.turn_rate) {
          append_walking_turn(s, duration, walked, wanted.yaw_rate > 0.0 ? 1.0 : -1.0, p_WT,
                              clf_params, params, out);
          RolloutSample& end = out.samples.back();
          pose = end.pose;
          t = end.t;
          length = end.length;
          previous =
              turn_into_view_command(polar_state(pose, p_WT), params.turn_rate, params.turn_speed);
          end.command = previous;
          end.turning = true;
          out.final_command = previous;
          if (ended(out, params, at_cap, keep_going)) return;
          turning = false;  // the rule ends the turn here (it did not end early)
          continue;
        }
      }
    } else {
      wanted = params.cruise_speed > 0.0 ? clf_command_at_speed(s, clf_params, params.cruise_speed)
                                         : clf_command(s, clf_params);
      wanted = saturate_command(wanted, params.max_forward_speed, params.max_lateral_speed,
                                params.max_yaw_rate);
    }
    // The step: at most step_duration, max_step_length of path and the
    // distance to the target less half the tolerance.
    const double speed = std::max({wanted.speed(), previous.speed(), 1e-9});
    const double reach =
        std::min(params.max_step_length, std::max(s.r - 0.5 * params.tolerance, 0.25 * s.r));
    double h = std::min(params.step_duration, reach / speed);
    // ... turning at most max_step_turn, and a turn into view ends on a
    // step's end (where the reactive loop ends it, to within its tick).
    const double yaw = std::max(std::abs(wanted.yaw_rate), std::abs(previous.yaw_rate));
    if (yaw > 0.0) h = std::min(h, params.max_step_turn / yaw);
    if (turning && std::abs(wanted.yaw_rate) > 0.0) {
      // A held command's arc bends the walking turn's straight line towards
      // the target (the loop re-reads delta at every tick): at most
      // kTurnStep per step keeps that within millimetres.
      h = std::min(h, kTurnStep / std::abs(wanted.yaw_rate));
      const double left = turn_angle_left(s.delta, clf_params) -
                          ramp_braking_angle(previous.yaw_rate, params.max_yaw_acceleration);
      h = std::min(h, std::max(left, 1e-3) / std::abs(wanted.yaw_rate));
    }
    const BodyCommand end =
        ramp_command(previous, wanted, h, params.max_acceleration, params.max_yaw_acceleration);
    const BodyCommand held = ramp_mean(previous, end, h, params);
    const double held_speed = held.speed();
    bool at_cap = false;
    if (length + held_speed * h >= params.max_length) {
      h = (params.max_length - length) / held_speed;
      at_cap = true;
    }
    RolloutSample& last = out.samples.back();
    last.command = held;
    last.turning = turning;
    pose = integrate_constant_command(pose, held, h);
    t += h;
    length = at_cap ? params.max_length : length + held_speed * h;
    out.samples.push_back(
        make_rollout_sample(t, length, pose, held, p_WT, clf_params, params.annotate));
    previous = end;
    out.final_command = end;
    if (ended(out, params, at_cap, keep_going)) return;
  }
  out.end = RolloutEnd::kStepCap;
}

}  // namespace

RolloutSample make_rollout_sample(double t, double length, const Pose2& pose,
                                  const BodyCommand& command, Vec2 p_WT, const ClfParams& params,
                                  bool annotate) noexcept {
  RolloutSample sample;
  sample.t = t;
  sample.length = length;
  sample.pose = pose;
  sample.command = command;
  if (annotate) {
    sample.polar = polar_state(pose, p_WT);
    sample.lyapunov = lyapunov(sample.polar, params);
  } else {
    sample.polar = {(p_WT - pose.position()).norm(), std::numeric_limits<double>::quiet_NaN()};
    sample.lyapunov = std::numeric_limits<double>::quiet_NaN();
  }
  return sample;
}

void rollout_into(const Pose2& start_WB, Vec2 p_WT, const ClfParams& clf_params,
                  const RolloutParams& params, Rollout& out, const RolloutObserver& keep_going) {
  out.samples.clear();
  const Pose2 start{start_WB.x, start_WB.y, wrap_angle(start_WB.theta)};
  out.samples.push_back(make_rollout_sample(0.0, 0.0, start, clf_command(start, p_WT, clf_params),
                                            p_WT, clf_params, params.annotate));
  if (!start_WB.is_finite() || !p_WT.is_finite()) {
    out.samples.back().command = {};
    out.end = RolloutEnd::kInvalidInput;
    return;
  }
  out.final_command = params.initial_command;
  if (ended(out, params, false, keep_going)) return;
  if (params.shaped()) {
    rollout_shaped(start, p_WT, clf_params, params, out, keep_going);
  } else if (params.mode == CommandMode::kContinuous) {
    rollout_continuous(start, p_WT, clf_params, params, out, keep_going);
  } else {
    rollout_piecewise(start, p_WT, clf_params, params, out, keep_going);
  }
  if (!params.shaped()) out.final_command = out.samples.back().command;
}

Rollout rollout(const Pose2& start_WB, Vec2 p_WT, const ClfParams& clf_params,
                const RolloutParams& params) {
  throw_if_invalid(clf_params.validate());
  throw_if_invalid(params.validate());
  Rollout out;
  rollout_into(start_WB, p_WT, clf_params, params, out);
  return out;
}

}  // namespace clfnav::clf
