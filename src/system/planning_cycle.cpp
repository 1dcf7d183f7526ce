/// @file
/// PlanningCycle (components.hpp): one planning-loop cycle of the paper's
/// Sec. V-B, and the planner parameters it resolves from the run's config.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include <clfnav/core/angle.hpp>
#include <clfnav/system/components.hpp>
#include <clfnav/system/lockstep.hpp>

namespace clfnav::system {

namespace {
/// The longest part of @p sweep from @p c that keeps the swept disc @p gap
/// (its radius and the robot's footprint) plus 5 cm off the robot at @p robot.
Vec2 clipped_sweep(Vec2 c, Vec2 sweep, double gap, Vec2 robot) {
  const double keep = gap + 0.05;
  const auto clear = [&](double s) {
    const Vec2 d = s * sweep;
    const double len2 = d.squared_norm();
    const Vec2 rel = robot - c;
    const double u = len2 > 0.0 ? std::clamp((rel.x * d.x + rel.y * d.y) / len2, 0.0, 1.0) : 0.0;
    return (rel - u * d).norm() >= keep;
  };
  if (clear(1.0)) return sweep;
  if (!clear(0.0)) return {};
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 20; ++i) {
    const double mid = 0.5 * (lo + hi);
    (clear(mid) ? lo : hi) = mid;
  }
  return lo * sweep;
}
}  // namespace

std::vector<map::Disc> mover_discs(std::span<const planning::MovingObstacle> movers, double horizon,
                                   double footprint, Vec2 robot) {
  std::vector<map::Disc> discs;
  discs.reserve(movers.size());
  for (const planning::MovingObstacle& m : movers)
    discs.push_back({m.position, m.radius,
                     clipped_sweep(m.position, horizon * m.velocity, m.radius + footprint, robot)});
  return discs;
}

namespace {
/// The world coarsened to the cells the planner needs, or nothing when its
/// own cells are no finer than that.
std::optional<map::GridMap> coarse_world(const SimConfig& c) {
  if (c.world == nullptr) throw ParameterError("sim_config.world is not set");
  const double cell = c.map.cell_size > 0.0 ? c.map.cell_size : c.robot.footprint_radius / 3.0;
  const int factor = map::coarsening_factor(c.world->geometry().resolution, cell);
  if (factor == 1) return std::nullopt;
  return map::coarsen(*c.world, factor);
}
}  // namespace

double push_displacement(const sim::AlipParams& a) {
  if (!(a.push_probability > 0.0)) return 0.0;
  // A push dv just after touchdown (the foot placed for the old velocity)
  // moves the CoM dv sinh(xi) / rho off its way within the step, xi = rho
  // tau, and leaves it dv cosh(xi) faster; the next foot, placed so that the
  // step ends without that velocity, lets it run on by dv cosh(xi)
  // (cosh(xi) - 1) / (rho sinh(xi)). The ALIP is linear: this holds for the
  // deviation from any walk.
  const double rho = a.rho();
  const double xi = rho * a.step_duration;
  const double run_on = std::cosh(xi) * (std::cosh(xi) - 1.0) / std::sinh(xi);
  return a.push_speed * (std::sinh(xi) + run_on) / rho;
}

planning::PlannerParams resolved_planner_params(const SimConfig& c) {
  planning::PlannerParams p = c.planner;
  p.ramp_acceleration = c.reactive.max_acceleration;
  p.ramp_yaw_acceleration = c.reactive.max_yaw_acceleration;
  if (!(p.clearance_preferred > 0.0)) p.clearance_preferred = push_displacement(c.alip);
  return p;
}

PlanningCycle::PlanningCycle(const SimConfig& config)
    : c_(config),
      coarse_world_(coarse_world(config)),
      planner_(resolved_planner_params(config), config.clf, config.robot),
      builder_(config.map),
      planner_goal_(config.goals.empty() ? config.start.position() : config.goals.front()) {
  if (config.global.enabled && config.turning == Turning::kNone) {
    // Away from a tight start the planner needs the footprint plus its margin.
    global_.emplace(config.global, planning_world(), config.map.terrain,
                    config.robot.footprint_radius,
                    config.robot.footprint_radius + config.planner.clearance_margin);
  }
}

const map::GridMap& PlanningCycle::planning_world() const noexcept {
  return coarse_world_ ? *coarse_world_ : *c_.world;
}

double PlanningCycle::travel_direction(const Pose2& estimate) {
  const Vec2 p = estimate.position();
  if (history_.empty() || (history_.back() - p).norm() > 0.05) history_.push_back(p);
  // The history reaches back travel_history of path for the direction of
  // travel, and at least to the branch ring for approach_direction().
  const double keep = std::max(c_.branches.travel_history, c_.branches.radius) + 1.0;
  double along = 0.0;
  std::optional<double> travel;
  for (std::size_t i = history_.size(); i-- > 1;) {
    along += (history_[i] - history_[i - 1]).norm();
    if (!travel && along >= c_.branches.travel_history) {
      const Vec2 d = p - history_[i - 1];
      travel = std::atan2(d.y, d.x);
    }
    if (along >= keep) {
      history_.erase(history_.begin(), history_.begin() + static_cast<std::ptrdiff_t>(i - 1));
      break;
    }
  }
  return travel ? *travel : estimate.theta;
}

std::optional<double> PlanningCycle::approach_direction(Vec2 p) const {
  for (std::size_t i = history_.size(); i-- > 0;) {
    const Vec2 d = p - history_[i];
    if (d.norm() >= c_.branches.radius) return std::atan2(d.y, d.x);
  }
  return std::nullopt;
}

/// The planner's goal in a turn mission: keep the branch committed to at the
/// last intersection until within branches.reach_distance of it, then walk on
/// in its direction for branches.travel_history; at a new intersection (three
/// or more branches, branches.decision_spacing past the last decision) commit
/// to the left-most (right-most) branch, and decide again within that
/// distance if the ring shows more branches than it did; elsewhere follow the
/// branch closest to the direction of travel @p travel (an omnidirectional robot's heading need not
/// be it) that is not the way back. In a hall (one branch round more than half the ring, or an open
/// ring: no corridor to follow) the mission's checkpoint
/// @p goal guides, as in a goal-directed mission, until corridors show again.
std::optional<mission::Subgoal> PlanningCycle::turn_goal(const Pose2& pose, Vec2 goal,
                                                         double travel) {
  const double footprint = c_.robot.footprint_radius;
  const Vec2 p = pose.position();
  if (committed_turn_ && ((*committed_turn_ - p).norm() < c_.branches.reach_distance ||
                          !local_.is_free(*committed_turn_, footprint))) {
    // Reached: the branch taken is the direction of travel from now on,
    // until the walked path says so itself (travel_history of it lies in the branch).
    turned_ = std::make_pair(p, committed_bearing_);
    committed_turn_.reset();
  }
  if (turned_ && (turned_->first - p).norm() > c_.branches.travel_history) turned_.reset();
  if (turned_) travel = turned_->second;
  const auto branches = mission::detect_branches(local_, p, footprint, c_.branches);
  const mission::TurnSide turn_side =
      c_.turning == Turning::kLeft ? mission::TurnSide::kLeft : mission::TurnSide::kRight;
  // Near the last decision the ring may show a branch it did not show then
  // (a robot walking fast decides on the first ring that shows three): with
  // more branches, decide again as from the approach.
  if (last_decision_ && (*last_decision_ - p).norm() <= c_.branches.decision_spacing &&
      branches.size() > decided_branches_ && branches.size() >= 3) {
    if (const auto turn =
            mission::choose_turn(branches, decision_travel_, turn_side, c_.branches)) {
      committed_turn_ = turn->representative;
      committed_bearing_ = turn->bearing;
      decided_branches_ = branches.size();
      turned_.reset();
    }
  }
  if (committed_turn_) return mission::Subgoal{*committed_turn_, false, {}};
  if (branches.empty()) return std::nullopt;
  // A hall: one branch round more than half the ring (all of it when open).
  if (branches.size() == 1 && (branches.front().open || branches.front().extent > kPi)) {
    return mission::find_subgoal(local_, pose, goal, footprint, c_.subgoal, previous_subgoal_);
  }
  const bool fresh = !last_decision_ || (*last_decision_ - p).norm() > c_.branches.decision_spacing;
  if (branches.size() >= 3 && fresh) {
    // The way back is where the walked path crosses the ring: the direction
    // from there to the robot is the approach, which the last metre's chord
    // is not when the robot wiggles or cuts a corner under noise (it then
    // took a corner's outer pocket for the way back and turned "left" into
    // the corridor it came from). After a turn the committed bearing holds.
    const double heading = turned_ ? travel : approach_direction(p).value_or(travel);
    if (const auto turn = mission::choose_turn(branches, heading, turn_side, c_.branches)) {
      committed_turn_ = turn->representative;
      committed_bearing_ = turn->bearing;
      decided_branches_ = branches.size();
      decision_travel_ = heading;
      last_decision_ = p;
      turns_.push_back(p);
      return mission::Subgoal{turn->representative, false, {}};
    }
  }
  // Follow the corridor: the branch closest to the heading, not the way back
  // (the branch nearest the reverse of travel, when it lies within 90 deg of
  // it). No fixed cone: a robot that overshot a corner sees the corridor's
  // continuation more than 120 deg from where it was walking.
  const mission::Branch* back = nullptr;
  double back_error = kPi / 2;
  for (const auto& b : branches) {
    const double e = std::abs(angle_difference(b.bearing, travel + kPi));
    if (e < back_error) {
      back_error = e;
      back = &b;
    }
  }
  const mission::Branch* ahead = nullptr;
  double best = kTwoPi;
  for (const auto& b : branches) {
    const double e = std::abs(angle_difference(b.bearing, travel));
    if (&b != back && e < best) {
      best = e;
      ahead = &b;
    }
  }
  if (ahead != nullptr) return mission::Subgoal{ahead->representative, false, {}};
  // A robot that overshot a corner sees the corridor it came from and the
  // one it turns into as one branch round the corner's inner side: go to the
  // end of that arc farthest from the way back, if it lies at least
  // branches.corner_min_angle from it (else the ring shows the way back
  // alone: a dead end).
  std::optional<Vec2> corner;
  for (const auto& b : branches) {
    const double ring = (b.representative - p).norm();  // the ring's radius (maybe shrunk)
    for (const double side : {-1.0, 1.0}) {
      // The arc's end candidate, or the first free one inwards of it.
      for (double in = 0.0; in < 0.5 * b.extent; in += c_.branches.step) {
        const double end = b.bearing + side * (0.5 * b.extent - in);
        if (std::abs(angle_difference(end, travel + kPi)) < c_.branches.corner_min_angle) break;
        const double e = std::abs(angle_difference(end, travel));
        if (e >= best) break;
        const Vec2 at = p + ring * Vec2{std::cos(end), std::sin(end)};
        if (!local_.is_free(at, footprint + c_.branches.margin)) continue;
        best = e;
        corner = at;
        break;
      }
    }
  }
  if (corner) return mission::Subgoal{*corner, false, {}};
  return std::nullopt;
}

std::shared_ptr<const planning::Plan> PlanningCycle::run(
    double t, const Pose2& estimate, Vec2 goal,
    const std::shared_ptr<const planning::Plan>& previous, std::size_t waypose_index,
    const planning::StopCondition& stop, std::uint64_t seed, CycleRecord& cycle,
    const PlanSink& improved) {
  const auto t0 = std::chrono::steady_clock::now();
  cycle = CycleRecord{};
  cycle.t = t;
  cycle.pose = estimate;
  builder_.build(planning_world(), estimate, local_);
  cycle.local = local_.geometry();
  const double travel = travel_direction(estimate);
  std::optional<mission::Subgoal> sub;
  if (global_) {
    // Values up to 1 m beyond the hysteresis past the robot's are read.
    global_->update(local_, estimate, goal, c_.subgoal.hysteresis + 1.0);
  }
  // The movers, seen at map time: in the local map, not in the global
  // layer's memory (it would keep their trails as walls).
  if (!movers_.empty()) {
    builder_.build(planning_world(), estimate, local_, std::nullopt, movers_);
    cycle.local = local_.geometry();
  }
  if (global_) {
    sub = global_->choose(local_, estimate, goal, c_.subgoal, previous_subgoal_, t);
  } else if (c_.turning == Turning::kNone) {
    sub = mission::find_subgoal(local_, estimate, goal, c_.robot.footprint_radius, c_.subgoal,
                                previous_subgoal_);
  } else {
    sub = turn_goal(estimate, goal, travel);
  }
  std::shared_ptr<const planning::Plan> result;
  if (!sub) {
    last_plan_ = planning::Plan{};
    cycle.goal = goal;
    if (auto why =
            planning::start_collision(local_, estimate.position(), c_.robot.footprint_radius)) {
      // Said as the planner says it: no goal can help a start in collision.
      last_plan_.status = planning::PlanStatus::kStartInCollision;
      last_plan_.reason = std::move(*why);
    } else {
      last_plan_.status = planning::PlanStatus::kNoSolution;
      last_plan_.reason =
          "no usable goal in the local map (every sub-goal candidate is blocked or unreachable)";
    }
    cycle.status = last_plan_.status;
  } else {
    planner_goal_ = sub->goal;
    cycle.goal = sub->goal;
    cycle.subgoal = !sub->is_final;
    if (!sub->is_final) {
      if (!previous_subgoal_ || (*previous_subgoal_ - sub->goal).norm() > 1e-9)
        subgoals_.push_back(sub->goal);
      previous_subgoal_ = sub->goal;
    } else {
      previous_subgoal_.reset();
    }
    // Warm start whenever the robot follows the previous plan, whatever the
    // new goal (Sec. VI-E): within follow_tolerance of its trajectory, so a
    // push or a slip beyond it starts a fresh tree from where the robot is.
    const bool keep =
        c_.system.warm_start && previous && previous->status == planning::PlanStatus::kExact &&
        waypose_index >= 1 && waypose_index < previous->wayposes.size() &&
        distance_to_path(previous->trajectory, estimate.position()) <= c_.system.follow_tolerance;
    // A tree that found nothing yet keeps growing while the robot stands
    // still at its root (anytime across cycles), instead of starting over.
    // (Not among moving obstacles: the tree was tested against where they
    // were.)
    const bool resume =
        !keep && unsolved_root_ && movers_.empty() &&
        (unsolved_root_->position() - estimate.position()).norm() < c_.system.resume_distance &&
        std::abs(angle_difference(unsolved_root_->theta, estimate.theta)) <
            c_.system.resume_angle &&
        (unsolved_goal_ - sub->goal).norm() < 1e-6;
    planner_.set_start_command(robot_command_);
    planner_.set_moving_obstacles(predicted_);
    // Passing a person on one side, the robot keeps to it from cycle to cycle
    // (whatever the plan's status) unless the other saves mover_side_cost.
    planner_.set_pass_sides(previous ? std::span<const planning::PassSide>(previous->pass_sides)
                                     : std::span<const planning::PassSide>());
    const planning::PlanStatus ready =
        resume ? planning::PlanStatus::kReady
        : keep ? planner_.warm_start(local_, estimate, sub->goal, seed, *previous, waypose_index)
               : planner_.reset(local_, estimate, sub->goal, seed);
    // Samples near the field's way through the local map find its narrow
    // passages (and so does a resumed tree from the same spot).
    if (global_) {
      planner_.set_route(global_->route(local_, estimate.position()));
    } else {
      planner_.set_route({});
    }
    // What the reactive loop gets: the plan with how far the mission goes on
    // beyond its goal and the clearance of this cycle's map for the safety
    // filter (the local map itself is rebuilt in place), shared by every
    // plan of the cycle.
    std::shared_ptr<const map::ClearanceGrid> clearance;
    const auto handover = [&](const planning::Plan& plan) {
      auto published = std::make_shared<planning::Plan>(plan);
      if (!sub->is_final) published->continues_for = (goal - sub->goal).norm();
      if (!clearance) clearance = std::make_shared<const map::ClearanceGrid>(local_);
      published->clearance = clearance;
      return published;
    };
    if (improved) {
      planner_.set_on_improvement([&](const std::shared_ptr<const planning::Plan>& plan) {
        if (plan->wayposes.size() >= 2) improved(handover(*plan));
      });
    }
    const std::size_t before = resume ? planner_.iterations() : 0;
    last_plan_ = ready == planning::PlanStatus::kReady ? planner_.solve(stop) : planner_.solve({});
    planner_.set_on_improvement({});
    const planning::Plan& p = last_plan_;
    cycle.status = p.status;
    cycle.iterations = planner_.iterations() - before;
    if (p.status == planning::PlanStatus::kNoSolution) {
      if (!resume) unsolved_root_ = estimate;
      unsolved_goal_ = sub->goal;
    } else {
      unsolved_root_.reset();
    }
    if ((p.status == planning::PlanStatus::kExact ||
         p.status == planning::PlanStatus::kApproximate) &&
        p.wayposes.size() >= 2) {
      result = handover(p);
    }
  }
  if (!result && last_plan_.status == planning::PlanStatus::kStartInCollision) {
    // The planner plans from nowhere in collision (a push, a walker or a
    // pose error put the robot there): the robot steps out first, and the
    // next cycles plan from where it is then. The cycle keeps its status.
    const double half_diagonal = 0.5 * std::sqrt(2.0) * local_.geometry().resolution;
    if (auto out = planning::escape_plan(
            local_, estimate, c_.robot.footprint_radius,
            c_.robot.footprint_radius + half_diagonal + c_.planner.clearance_margin,
            c_.reactive.goal_tolerance)) {
      out->clearance = std::make_shared<const map::ClearanceGrid>(local_);
      last_plan_.reason += "; " + out->reason;
      result = std::make_shared<const planning::Plan>(std::move(*out));
    }
  }
  if (global_) {
    global_->watch(t, local_, estimate, cycle.status, planner_goal_, result != nullptr);
    cycle.has_field = true;
    cycle.cost_to_go = global_->value_near(estimate.position());
    cycle.field_revision = global_->field().revision();
  }
  cycle.wall_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  return result;
}

}  // namespace clfnav::system
