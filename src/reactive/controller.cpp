#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include <clfnav/core/angle.hpp>
#include <clfnav/core/kinematics.hpp>
#include <clfnav/reactive/controller.hpp>

namespace clfnav::reactive {

ValidationError ReactiveParams::validate() const {
  return validate_fields(*this);
}

std::string_view to_string(Tracker t) noexcept {
  return choice_name(kTrackerNames, t);
}

std::string_view to_string(SpeedRange s) noexcept {
  return choice_name(kSpeedRangeNames, s);
}

std::string_view to_string(Behavior b) noexcept {
  switch (b) {
    case Behavior::kWalk:
      return "walk";
    case Behavior::kTurnInPlace:
      return "turn_in_place";
    case Behavior::kStop:
      return "stop";
  }
  return "unknown";
}

std::string_view to_string(StopCause c) noexcept {
  switch (c) {
    case StopCause::kNone:
      return "none";
    case StopCause::kArrived:
      return "arrived";
    case StopCause::kStalePose:
      return "stale_pose";
    case StopCause::kNoPlan:
      return "no_plan";
    case StopCause::kStalePlan:
      return "stale_plan";
    case StopCause::kInvalidPose:
      return "invalid_pose";
  }
  return "unknown";
}

ReactiveController::ReactiveController(const ReactiveParams& params, const clf::ClfParams& clf,
                                       const RobotParams& robot)
    : params_(params), clf_(clf), robot_(robot) {
  throw_if_invalid(params.validate());
  throw_if_invalid(clf.validate());
  throw_if_invalid(robot.validate());
  // The ramp must (nearly) deliver the barrier's braking, gamma x speed, or
  // the robot walks through the barrier (1.4 <= 1.5 m/s^2 with the defaults:
  // about 1 cm of overshoot; at 2.8 against 1 it reached the wall).
  const double braking = params.safety.barrier_rate * robot.max_forward_speed;
  if (params.safety.filter && params.max_acceleration > 0.0 &&
      braking > 1.5 * params.max_acceleration) {
    throw ParameterError("reactive.max_acceleration = " + format_value(params.max_acceleration) +
                         " is invalid with the safety filter: the barrier brakes at up to "
                         "reactive.barrier_rate x robot.max_forward_speed = " +
                         format_value(braking) +
                         " m/s^2, more than 1.5 x max_acceleration (lower barrier_rate, raise "
                         "max_acceleration, set it to 0, or turn the filter off)");
  }
}

BodyCommand ReactiveController::saturate(const BodyCommand& u) const noexcept {
  return clf::saturate_command(u, robot_.max_forward_speed, robot_.max_lateral_speed,
                               robot_.max_yaw_rate);
}

ReactiveOutput ReactiveController::tick(const Pose2& pose, double pose_time, double now,
                                        const std::shared_ptr<const planning::Plan>& plan,
                                        double plan_time) noexcept {
  ReactiveOutput out;
  const auto stop = [&out, this](StopCause cause) {
    out.command = {};
    out.behavior = Behavior::kStop;
    out.stop_cause = cause;
    previous_time_ = NAN;  // stops are immediate, and the next start ramps from rest
    previous_ = {};
    return out;
  };
  if (!pose.is_finite() || !std::isfinite(pose_time) || !std::isfinite(now))
    return stop(StopCause::kInvalidPose);
  if (now - pose_time > params_.max_pose_age) return stop(StopCause::kStalePose);
  if (!plan || plan->wayposes.size() < 2) return stop(StopCause::kNoPlan);
  if (now - plan_time > params_.max_plan_age) {
    // No fresh plan (the planner may find none from inside an obstacle's
    // margin): stand still, unless the old plan's clearance says the robot
    // is inside the barrier, then back away along its gradient.
    // A retreat slower than settled_retreat_speed stands: the barrier's
    // continuous field is met only in the limit (gamma |h| -> 0), and the
    // default 1 cm/s is within half a centimetre of it with the default rate.
    const BodyCommand retreat = make_safe({}, pose, plan.get(), now, out.safety_active);
    if (!out.safety_active || std::hypot(retreat.v_x, retreat.v_y) < params_.settled_retreat_speed)
      return stop(StopCause::kStalePlan);
    out.behavior = Behavior::kWalk;
    out.stop_cause = StopCause::kNone;
    out.target = pose.position();  // no waypose: the barrier alone steers
    out.target_theta = pose.theta;
    out.command = ramp(retreat, now);
    return out;
  }
  const auto& w = plan->wayposes;
  const bool new_plan = plan.get() != plan_;
  if (new_plan) {
    // A new plan: its waypose 0 is where the robot was when it was planned.
    plan_ = plan.get();
    index_ = 1;
    progress_ = 0;
  }
  // Advance past wayposes that are reached, or that the robot's progress
  // along the plan's trajectory has passed (a plan without its waypose
  // samples: that lie behind, by bearing).
  // Pure pursuit steers at a point lookahead ahead on the path, so a waypose
  // closer than that is behind its carrot: reached.
  const double reach = params_.tracker == Tracker::kPurePursuit
                           ? std::max(params_.waypose_tolerance, params_.lookahead)
                           : params_.waypose_tolerance;
  const bool by_progress = plan->waypose_samples.size() == w.size() && plan->trajectory.size() >= 2;
  if (by_progress) update_progress(pose, plan->trajectory);
  while (index_ + 1 < w.size()) {
    const clf::PolarState s = clf::polar_state(pose, w[index_].position());
    const bool passed = by_progress ? progress_ >= plan->waypose_samples[index_]
                                    : std::abs(s.delta) >= params_.behind_angle;
    if (s.r <= reach || passed) {
      ++index_;
    } else {
      break;
    }
  }
  index_ = std::min(index_, w.size() - 1);
  out.waypose_index = index_;
  out.target = w[index_].position();
  out.target_theta = w[index_].theta;
  const clf::PolarState s = clf::polar_state(pose, out.target);
  if (index_ + 1 == w.size() && s.r <= params_.goal_tolerance) {
    out.waypose_index = index_;
    // Arrived, and standing: unless a mover closes in, then step aside.
    if (tracked_count_ > 0) {
      const BodyCommand evade = make_safe({}, pose, plan.get(), now, out.safety_active);
      if (out.safety_active) {
        out.behavior = Behavior::kWalk;
        out.stop_cause = StopCause::kNone;
        out.command = ramp(evade, now);
        return out;
      }
    }
    return stop(StopCause::kArrived);
  }
  // Field of view (Remark III.2): turn into it until well inside, ending
  // early by the ramp's braking angle (the rule Steer rolls out too).
  // A target is new on a new plan (Steer rolled its first edge from the
  // robot as a new target, even when a warm start kept the same waypose) or
  // when the index moves on.
  const clf::TargetPhase phase = new_plan || !(out.target == last_target_)
                                     ? clf::TargetPhase::kNew
                                     : clf::TargetPhase::kUnderWay;
  last_target_ = out.target;
  turning_ = clf::turn_in_place(s, clf_, turning_, phase, previous_.yaw_rate,
                                params_.max_yaw_acceleration);
  out.stop_cause = StopCause::kNone;
  if (turning_) {
    out.behavior = Behavior::kTurnInPlace;
    // The walking turn: yaw into the view and walk straight at the target
    // meanwhile (clf::turn_into_view_command, as the planner's Steer does).
    // (Pure pursuit, a baseline that never walks sideways, turns in place.)
    const double walk = params_.tracker == Tracker::kClf ? robot_.turn_walk_speed : 0.0;
    out.command = ramped_and_safe(clf::turn_into_view_command(s, robot_.turn_in_place_rate, walk),
                                  pose, *plan, now, out.safety_active);
    return out;
  }
  // The path length left: to the current waypose, along the wayposes, and
  // on past a sub-goal.
  double remaining = s.r + plan->continues_for;
  for (std::size_t i = index_ + 1; i < w.size(); ++i)
    remaining += (w[i].position() - w[i - 1].position()).norm();
  double range = s.r;
  if (params_.speed_range == SpeedRange::kRemainingPath) range = remaining;
  if (params_.speed_range == SpeedRange::kBraking) {
    // The speed range whose v_r = k_r1 R / (k_r2 + R) is the braking speed
    // (capped at the forward speed limit, below k_r1).
    const double cap = std::min(robot_.max_forward_speed, 0.999 * clf_.k_r1);
    const double v = std::min(cap, std::sqrt(2.0 * params_.braking_deceleration *
                                             std::max(0.0, remaining - params_.goal_tolerance)));
    range = clf_.k_r2 * v / (clf_.k_r1 - v);
  }
  out.behavior = Behavior::kWalk;
  BodyCommand u;
  if (params_.tracker == Tracker::kClf) {
    // The speed law is a time scaling of the CLF's vector field: the whole
    // command is scaled so that v_r is the law's k_r1 R / (k_r2 + R) at the
    // range R, and the robot walks the curve the planner rolled out (scaling
    // v_r alone would bend it: less turning per metre).
    u = saturate(clf::clf_command_at_speed(s, clf_, clf_.k_r1 * range / (clf_.k_r2 + range)));
  } else {
    u = pure_pursuit(pose, *plan, range);
  }
  out.command = ramped_and_safe(u, pose, *plan, now, out.safety_active);
  return out;
}

BodyCommand ReactiveController::ramped_and_safe(const BodyCommand& u, const Pose2& pose,
                                                const planning::Plan& plan, double now,
                                                bool& changed) noexcept {
  // The filter before the ramp: the ramp smooths what the barrier changes.
  // (After the ramp, the barrier would override the ramp's limits: measured
  // on the noisy suite, 14 contacts in 9 runs against 4 in 4, from jumps the
  // biped's per-step commands turn into jitter in tight streets.) The ramp
  // limits braking too, so with the defaults the robot may overshoot the
  // barrier by about a centimetre (gamma x max speed = 1.4 m/s^2 > 1 m/s^2).
  const BodyCommand ramped = ramp(make_safe(u, pose, &plan, now, changed), now);
  if (tracked_count_ == 0) return ramped;
  // A mover may close faster than the ramp lets the robot brake or back
  // away: its distance barriers hold after the ramp too, exactly (safety
  // before smoothness), and the ramp goes on from what was sent. (The
  // look-ahead constraints steer before the ramp only: after it, their
  // best-effort corners, when the robot cannot step aside in time, became
  // jumps between opposite corners.)
  bool again = false;
  const BodyCommand safe = make_safe(ramped, pose, &plan, now, again, SafetyPass::kBarriersOnly);
  if (again) {
    previous_ = safe;
    changed = true;
  }
  return safe;
}

void ReactiveController::set_tracked(std::span<const TrackedObject> objects) noexcept {
  tracked_count_ = std::min(objects.size(), tracked_.size());
  std::copy_n(objects.begin(), tracked_count_, tracked_.begin());
}

BodyCommand ReactiveController::make_safe(const BodyCommand& u, const Pose2& pose,
                                          const planning::Plan* plan, double now, bool& changed,
                                          SafetyPass pass) const noexcept {
  changed = false;
  if (!params_.safety.filter) return u;
  std::array<VelocityConstraint, 1 + 2 * kMaxTrackedObjects> cs{};
  std::size_t n = 0;
  if (plan != nullptr && plan->clearance) {
    if (const auto c =
            clearance_constraint(*plan->clearance, pose, robot_.footprint_radius, params_.safety)) {
      // The walls first: when the barriers cannot all be met, filter_velocity
      // reaches the largest smallest slack, and a slack scaled by 128 keeps
      // the wall's barrier to within a 128th of what the movers' miss.
      // (Weighed alike, a person walking at a robot with its back to a
      // pillar walked it backwards into the pillar at full speed: lab crowd,
      // seed 78.) A power of two scales exactly: the QP of a feasible case
      // has the same solution (up to its tolerances, 128 times finer here).
      constexpr double kWallPriority = 128.0;
      cs[n++] = {kWallPriority * c->a, kWallPriority * c->b};
    }
  }
  const std::size_t first_mover = n;
  for (std::size_t i = 0; i < tracked_count_; ++i) {
    n += mover_constraints(pose, now, tracked_[i], robot_.footprint_radius, params_.safety,
                           std::span<VelocityConstraint, 2>(cs.data() + n, 2),
                           pass == SafetyPass::kFull);
  }
  if (n == 0) return u;
  const FilteredVelocity f =
      filter_velocity({u.v_x, u.v_y}, std::span<const VelocityConstraint>(cs.data(), n),
                      {robot_.max_forward_speed, robot_.max_lateral_speed});
  changed = f.changed;
  double yaw_rate = u.yaw_rate;
  // Met only at a speed limit (or not at all): the limits, not the barrier,
  // decide, and a turn gives the barrier the robot's fast axis.
  const bool at_limit = std::abs(f.velocity.x) >= robot_.max_forward_speed - 1e-9 ||
                        std::abs(f.velocity.y) >= robot_.max_lateral_speed - 1e-9;
  if (f.changed && (!f.feasible || at_limit) && pass == SafetyPass::kFull) {
    // The binding mover barrier (the one met least): turn its gradient a
    // onto the body's x axis, forward or backward, whichever is nearer.
    // Without the turn, the cheapest way to meet it is often to walk
    // backwards in front of the person, as fast as they walk, for as long as
    // they do; along a, the robot leaves their way.
    double least = std::numeric_limits<double>::infinity();
    std::optional<Vec2> a;
    for (std::size_t i = first_mover; i < n; ++i) {
      const double slack = dot(cs[i].a, f.velocity) - cs[i].b;
      if (slack < least) {
        least = slack;
        a = cs[i].a;
      }
    }
    if (a && least < 1e-9) {
      const double phi = std::atan2(a->y, a->x);
      const double error = std::abs(phi) <= 0.5 * kPi ? phi : wrap_angle(phi - kPi);
      yaw_rate = std::clamp(params_.safety.escape_turn_gain * error, -robot_.max_yaw_rate,
                            robot_.max_yaw_rate);
      changed = true;
    }
  }
  return {f.velocity.x, f.velocity.y, yaw_rate};
}

BodyCommand ReactiveController::ramp(const BodyCommand& u, double now) noexcept {
  // From rest (the start, or after a stop) the first step is one tick long.
  const double dt =
      std::isnan(previous_time_) ? 1.0 / params_.rate : std::clamp(now - previous_time_, 0.0, 0.1);
  const BodyCommand out =
      clf::ramp_command(previous_, u, dt, params_.max_acceleration, params_.max_yaw_acceleration);
  previous_ = out;
  previous_time_ = now;
  return out;
}

namespace {
/// The point of segment @p i -> i + 1 of @p path closest to @p p.
Vec2 closest_on_segment(const std::vector<Pose2>& path, std::size_t i, Vec2 p) noexcept {
  const Vec2 a = path[i].position();
  const Vec2 d = path[i + 1].position() - a;
  const double len2 = d.x * d.x + d.y * d.y;
  const double u =
      len2 > 0.0 ? std::clamp(((p.x - a.x) * d.x + (p.y - a.y) * d.y) / len2, 0.0, 1.0) : 0.0;
  return a + u * d;
}
}  // namespace

void ReactiveController::update_progress(const Pose2& pose,
                                         const std::vector<Pose2>& path) noexcept {
  // The segment nearest the robot within the next progress_window of path
  // (monotone: the robot never goes back along a plan).
  const Vec2 p = pose.position();
  progress_ = std::min(progress_, path.size() - 2);
  double best = (closest_on_segment(path, progress_, p) - p).norm();
  double along = 0.0;
  for (std::size_t i = progress_ + 1; i + 1 < path.size() && along < params_.progress_window; ++i) {
    along += (path[i].position() - path[i - 1].position()).norm();
    const double d = (closest_on_segment(path, i, p) - p).norm();
    if (d < best) {
      best = d;
      progress_ = i;
    }
  }
}

BodyCommand ReactiveController::pure_pursuit(const Pose2& pose, const planning::Plan& plan,
                                             double speed_range) noexcept {
  // The path: the dense trajectory, else the wayposes, as a polyline.
  const std::vector<Pose2>& path = plan.trajectory.size() >= 2 ? plan.trajectory : plan.wayposes;
  const Vec2 p = pose.position();
  update_progress(pose, path);
  // The look-ahead point: where the path beyond the robot's projection first
  // leaves the circle of radius lookahead around the robot, else its end.
  Vec2 target = path.back().position();
  Vec2 from = closest_on_segment(path, progress_, p);
  for (std::size_t i = progress_; i + 1 < path.size(); ++i) {
    const Vec2 to = path[i + 1].position();
    if ((to - p).norm() >= params_.lookahead) {
      // Solve |from + u (to - from) - p| = lookahead for the largest u in [0, 1].
      const Vec2 d = to - from;
      const Vec2 f = from - p;
      const double qa = d.x * d.x + d.y * d.y;
      const double qb = 2.0 * (f.x * d.x + f.y * d.y);
      const double qc = f.x * f.x + f.y * f.y - params_.lookahead * params_.lookahead;
      const double disc = qb * qb - 4.0 * qa * qc;
      const double u = qa > 0.0 && disc >= 0.0
                           ? std::clamp((-qb + std::sqrt(disc)) / (2.0 * qa), 0.0, 1.0)
                           : 1.0;
      target = from + u * d;
      break;
    }
    from = to;
  }
  const Vec2 t_B = to_body(pose, target);
  const double l2 = t_B.x * t_B.x + t_B.y * t_B.y;
  if (!(l2 > 1e-12)) return {};
  // Same speed law as the CLF (v_r of eq. NewCLFConditions1 at the range),
  // steering by the pure-pursuit curvature 2 y / L^2, no lateral walking.
  const double v = clf_.k_r1 * speed_range / (clf_.k_r2 + speed_range);
  const double curvature = 2.0 * t_B.y / l2;
  if (!(t_B.x > 0.0)) return {0.0, 0.0, std::copysign(robot_.turn_in_place_rate, t_B.y)};
  return saturate({v, 0.0, v * curvature});
}

}  // namespace clfnav::reactive
