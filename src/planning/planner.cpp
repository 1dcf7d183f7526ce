// The omnidirectional CLF-RRT* (paper Sec. IV, Algorithms 1-3): its parameters,
// the problem (start and goal checks, the root of the tree), the route that
// guides the sampling, the anytime loop of Algorithm 1 (solve) and the start
// and goal helpers of planner.hpp. The rest of ClfRrtStar is split by step:
//   planner_iterate.cpp    one iteration of Algorithm 1: Sample, Nearest with the
//                          dynamic domain, Extend, ChooseParent (Algorithm 2);
//   planner_rewire.cpp     ReWire (Algorithm 3) with subtree re-steering;
//   planner_steer.cpp      Steer and its edges: cost d + k_t T (+ the clearance
//                          cost), ObstacleFree and
//                          the clearance ratchet, adding a node;
//   planner_snapshot.cpp   warm start, the best goal node, the published plans;
//   planner_invariants.cpp check_invariants().

#include <algorithm>
#include <cmath>
#include <deque>
#include <stdexcept>
#include <string>

#include <clfnav/core/angle.hpp>
#include <clfnav/map/segment.hpp>
#include <clfnav/planning/planner.hpp>

namespace clfnav::planning {

ValidationError PlannerParams::validate() const {
  if (auto e = validate_fields(*this)) return e;
  const double total =
      goal_bias + gaussian_probability + sector_probability + route_probability + mover_probability;
  if (total > 1.0 + 1e-12) {
    return "planner.goal_bias + gaussian_probability + sector_probability + route_probability + "
           "mover_probability = " +
           format_value(total) + " is invalid: must be <= 1";
  }
  if (rollout_sample > rollout_step)
    return range_error(kSection, "rollout_sample", rollout_sample, open_closed(0, rollout_step));
  if (auto e = require_non_negative("planner.ramp_acceleration", ramp_acceleration)) return e;
  return require_non_negative("planner.ramp_yaw_acceleration", ramp_yaw_acceleration);
}

std::string_view to_string(StopReason s) noexcept {
  switch (s) {
    case StopReason::kNotRun:
      return "not_run";
    case StopReason::kIterations:
      return "iterations";
    case StopReason::kTime:
      return "time";
    case StopReason::kCost:
      return "cost";
    case StopReason::kConverged:
      return "converged";
    case StopReason::kCancelled:
      return "cancelled";
    case StopReason::kTreeFull:
      return "tree_full";
  }
  return "unknown";
}

std::string_view to_string(PlanStatus s) noexcept {
  switch (s) {
    case PlanStatus::kExact:
      return "exact";
    case PlanStatus::kApproximate:
      return "approximate";
    case PlanStatus::kNoSolution:
      return "no_solution";
    case PlanStatus::kInvalidStart:
      return "invalid_start";
    case PlanStatus::kInvalidGoal:
      return "invalid_goal";
    case PlanStatus::kCancelled:
      return "cancelled";
    case PlanStatus::kStartInCollision:
      return "start_in_collision";
    case PlanStatus::kReady:
      return "ready";
  }
  return "unknown";
}

ClfRrtStar::ClfRrtStar(const PlannerParams& params, const clf::ClfParams& clf,
                       const RobotParams& robot)
    : params_(params), clf_(clf), robot_(robot) {
  throw_if_invalid(params.validate());
  throw_if_invalid(clf.validate());
  throw_if_invalid(robot.validate());
  steer_params_.dt = params.rollout_sample;
  steer_params_.tolerance = params.steer_tolerance;
  steer_params_.mode = clf::CommandMode::kPiecewiseConstant;
  steer_params_.step_duration = params.rollout_step;
  steer_params_.max_steps = 1'000'000;
  steer_params_.annotate = false;
  steer_params_.max_step_length = params.rollout_step_length;
  steer_params_.min_step_fraction = params.rollout_tail_fraction;
  steer_params_.max_step_turn = params.rollout_step_turn;
  // The reactive loop's motion: the (walking) turn into the field of view first.
  steer_params_.turn_rate = params.turn_in_place ? robot.turn_in_place_rate : 0.0;
  steer_params_.turn_speed = params.turn_in_place ? robot.turn_walk_speed : 0.0;
  if (params.model_reactive) {
    // The command the reactive loop makes of the law away from the goal: its
    // braking law's cruise speed, the robot's limits and the command ramp.
    steer_params_.cruise_speed = std::min(robot.max_forward_speed, 0.999 * clf.k_r1);
    steer_params_.max_forward_speed = robot.max_forward_speed;
    steer_params_.max_lateral_speed = robot.max_lateral_speed;
    steer_params_.max_yaw_rate = robot.max_yaw_rate;
    steer_params_.max_acceleration = params.ramp_acceleration;
    steer_params_.max_yaw_acceleration = params.ramp_yaw_acceleration;
  }
  throw_if_invalid(steer_params_.validate());
}

double ClfRrtStar::near_radius(std::size_t m) const noexcept {
  if (m < 2) return params_.max_near_ell;
  const double md = static_cast<double>(m);
  return std::min(params_.max_near_ell,
                  params_.eta * std::pow(std::log(md) / md, 2.0 / params_.xi));
}

double ClfRrtStar::distance(const Pose2& from, Vec2 to) const noexcept {
  const clf::PolarState s = clf::polar_state(from, to);
  return params_.fov_penalty > 0.0 ? clf::fov_penalized_distance(s, clf_, params_.fov_penalty)
                                   : clf::lyapunov(s, clf_);
}

PlanStatus ClfRrtStar::validate_endpoints(const Pose2& start, Vec2 goal) {
  ready_ = false;
  const double r = robot_.footprint_radius;
  if (!start.is_finite()) {
    reason_ = "start pose is not finite";
    return PlanStatus::kInvalidStart;
  }
  if (!local_->geometry().contains(start.position())) {
    reason_ = "start (" + format_value(start.x) + ", " + format_value(start.y) +
              ") is outside the local map";
    return PlanStatus::kInvalidStart;
  }
  if (auto why = start_collision(*local_, start.position(), r)) {
    reason_ = std::move(*why);
    return PlanStatus::kStartInCollision;
  }
  if (!goal.is_finite()) {
    reason_ = "goal is not finite";
    return PlanStatus::kInvalidGoal;
  }
  if (!local_->geometry().contains(goal)) {
    reason_ = "goal (" + format_value(goal.x) + ", " + format_value(goal.y) +
              ") is outside the local map";
    return PlanStatus::kInvalidGoal;
  }
  if (!local_->is_free(goal, r)) {
    reason_ = "goal (" + format_value(goal.x) + ", " + format_value(goal.y) +
              ") is in collision (clearance " + format_value(local_->clearance_at(goal)) +
              " m, footprint " + format_value(r) + " m)";
    return PlanStatus::kInvalidGoal;
  }
  reason_.clear();
  ready_ = true;
  // The clearance ratchet starts at what the start has (never below the
  // footprint's is_free floor F): a robot close to an obstacle can leave, but
  // only through clearances that do not decrease (see planner.hpp).
  const double half_diagonal = 0.5 * std::sqrt(2.0) * local_->geometry().resolution;
  const double start_clearance = static_cast<double>(local_->clearance_at(start.position()));
  root_level_ = std::max(r + half_diagonal, start_clearance - 1e-3);
  // Moving obstacles the start is closer to than R(0) already: edges need
  // only stay out of contact with them, or not close in where the start is
  // in contact (planner.hpp).
  mover_floors_.assign(movers_.size(), std::numeric_limits<double>::infinity());
  for (std::size_t i = 0; i < movers_.size(); ++i) {
    const double d = (start.position() - movers_[i].position).norm();
    if (d > mover_requirement(i, 0.0)) continue;
    mover_floors_[i] = std::max(0.0, std::min(r + movers_[i].radius, d - 1e-3));
  }
  return PlanStatus::kReady;
}

PlanStatus ClfRrtStar::remember(PlanStatus status) {
  last_status_ = status;
  return status;
}

void ClfRrtStar::start_tree(const Pose2& start, Vec2 goal, std::uint64_t seed) {
  goal_ = goal;
  rng_ = Rng(seed);
  const map::GridGeometry& g = local_->geometry();
  tree_.add_root({start.x, start.y, wrap_angle(start.theta)},
                 node_traversability(start.position()));
  levels_.clear();
  levels_.push_back(root_level_);
  commands_.clear();
  commands_.push_back(start_command_);
  times_.clear();
  times_.push_back(0.0);
  domains_.clear();
  domains_.push_back(std::numeric_limits<double>::infinity());
  index_.reset(g.origin, {g.origin.x + g.size_x(), g.origin.y + g.size_y()}, params_.index_cell);
  index_.insert(0, tree_.node(0).pose);
  goal_nodes_.clear();
  best_goal_node_ = kNoNode;
  // The sides committed to: those of the plan the robot follows.
  committed_sides_.assign(movers_.size(), 0);
  sides_committed_ = false;
  if (in_time() && params_.mover_side_cost > 0.0) {
    for (const PassSide& s : pass_sides_) {
      for (std::size_t i = 0; i < movers_.size(); ++i) {
        if (movers_[i].id == 0 || movers_[i].id != s.id) continue;
        committed_sides_[i] = s.side;
        sides_committed_ = true;
      }
    }
  }
  closest_node_ = 0;
  published_cost_ = std::numeric_limits<double>::infinity();
  iterations_ = 0;
  first_solution_time_ = std::numeric_limits<double>::quiet_NaN();
  history_.clear();
  warm_started_ = false;
  anchored_ = false;
  stats_ = {};
  if ((start.position() - goal).norm() <= params_.goal_tolerance) goal_nodes_.push_back(0);
  update_best();
}

PlanStatus ClfRrtStar::reset(const map::LocalMap& local, const Pose2& start, Vec2 goal,
                             std::uint64_t seed) {
  local_ = &local;
  const PlanStatus status = remember(validate_endpoints(start, goal));
  if (!ready_) return status;
  start_tree(start, goal, seed);
  return status;
}

void ClfRrtStar::set_start_command(const BodyCommand& command) {
  if (!command.is_finite())
    throw std::invalid_argument("ClfRrtStar::set_start_command: the command is not finite");
  start_command_ = command;
}

void ClfRrtStar::set_route(std::span<const Vec2> route) {
  route_.clear();
  route_length_.clear();
  for (const Vec2& q : route) {
    if (!q.is_finite()) {
      throw std::invalid_argument("ClfRrtStar::set_route: point " + std::to_string(route_.size()) +
                                  " is not finite");
    }
    route_length_.push_back(route_.empty() ? 0.0
                                           : route_length_.back() + (q - route_.back()).norm());
    route_.push_back(q);
  }
  // A single point or a route of no length guides nothing the goal does not.
  if (route_.size() < 2 || !(route_length_.back() > 0.0)) {
    route_.clear();
    route_length_.clear();
  }
}

void ClfRrtStar::set_moving_obstacles(std::span<const MovingObstacle> obstacles) {
  for (std::size_t i = 0; i < obstacles.size(); ++i) {
    const MovingObstacle& o = obstacles[i];
    if (!o.position.is_finite() || !o.velocity.is_finite() || !std::isfinite(o.radius) ||
        o.radius < 0.0) {
      throw std::invalid_argument("ClfRrtStar::set_moving_obstacles: obstacle " +
                                  std::to_string(i) +
                                  " has a non-finite position, velocity or radius, or a "
                                  "negative radius");
    }
  }
  movers_.assign(obstacles.begin(), obstacles.end());
  mover_floors_.assign(movers_.size(), std::numeric_limits<double>::infinity());
  // Commitments are per obstacle: the next reset() or warm_start() makes them.
  committed_sides_.assign(movers_.size(), 0);
  sides_committed_ = false;
}

void ClfRrtStar::set_pass_sides(std::span<const PassSide> sides) {
  pass_sides_.assign(sides.begin(), sides.end());
}

double ClfRrtStar::mover_requirement(std::size_t i, double tau) const noexcept {
  return robot_.footprint_radius + movers_[i].radius + params_.mover_margin +
         params_.mover_growth * tau;
}

NodeId ClfRrtStar::refuge_node() const {
  if (!in_time()) return kNoNode;
  double best = standing_margin(0);
  if (best > 0.0) return kNoNode;  // the root is safe: standing still is
  // The node safe to end at closest to the goal; without one, the node of
  // the largest margin.
  NodeId refuge = kNoNode;
  double closest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 1; i < tree_.size(); ++i) {
    const auto id = static_cast<NodeId>(i);
    const double m = standing_margin(id);
    double d = (tree_.node(id).pose.position() - goal_).norm();
    if (m > 0.0 && d < closest) d += side_penalty(id);
    if (m > 0.0 ? d < closest : closest == std::numeric_limits<double>::infinity() && m > best) {
      if (m > 0.0) closest = d;
      best = std::max(best, m);
      refuge = id;
    }
  }
  return refuge;
}

Plan ClfRrtStar::solve(const StopCondition& stop) {
  if (!ready_ || local_ == nullptr) {
    Plan plan;
    plan.status = last_status_;
    plan.reason = reason_.empty() ? "no problem set: call reset() first" : reason_;
    return plan;
  }
  solve_start_ = std::chrono::steady_clock::now();
  const auto elapsed = [this] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - solve_start_).count();
  };
  publish(0.0);
  StopReason stopped = StopReason::kIterations;
  // Convergence watch: the cost to beat by stall_fraction and since when.
  double stall_cost = std::numeric_limits<double>::infinity();
  std::size_t stall_since = 0;
  for (std::size_t i = 0; i < stop.max_iterations; ++i) {
    if (stop.cancel != nullptr && stop.cancel->load(std::memory_order_relaxed)) {
      stopped = StopReason::kCancelled;
      break;
    }
    if ((i & 15U) == 0 && elapsed() >= stop.time_budget) {
      stopped = StopReason::kTime;
      break;
    }
    if (tree_.size() >= params_.max_nodes) {  // no iteration can add a node
      stopped = StopReason::kTreeFull;
      break;
    }
    if (best_goal_node_ != kNoNode) {
      const double cost = best_cost();
      if (cost <= stop.cost_threshold) {
        stopped = StopReason::kCost;
        break;
      }
      if (stop.stall_iterations > 0) {
        if (cost < stall_cost * (1.0 - stop.stall_fraction) || !std::isfinite(stall_cost)) {
          stall_cost = cost;
          stall_since = i;
        } else if (i - stall_since >= stop.stall_iterations) {
          stopped = StopReason::kConverged;
          break;
        }
      }
    }
    iterate();
    ++iterations_;
    if (best_goal_node_ != kNoNode && best_cost() < published_cost_) publish(elapsed());
  }
  const bool cancelled = stopped == StopReason::kCancelled;
  tree_.compact();
  Plan plan;
  if (best_goal_node_ != kNoNode) {
    plan = make_plan(best_goal_node_, PlanStatus::kExact, "");
  } else {
    // Rewires may have changed the closest node's time (moving obstacles);
    // with sides committed to, the closest is the node safe to end at of the
    // least distance + side_penalty(), the root at its distance (a node must
    // be mover_side_cost closer than the root to be worth a hedge; with the
    // root's own penalty the corridor had 16 runs with a contact of 90
    // against 11).
    if (sides_committed_) {
      closest_node_ = 0;
      double best = (tree_.node(0).pose.position() - goal_).norm();
      for (std::size_t i = 1; i < tree_.size(); ++i) {
        const auto id = static_cast<NodeId>(i);
        const double d = (tree_.node(id).pose.position() - goal_).norm();
        if (!(d < best) || !safe_to_end(id)) continue;
        const double score = d + side_penalty(id);
        if (score < best) {
          best = score;
          closest_node_ = id;
        }
      }
    } else if (!safe_to_end(closest_node_)) {
      closest_node_ = 0;
      for (std::size_t i = 1; i < tree_.size(); ++i) {
        const auto id = static_cast<NodeId>(i);
        if ((tree_.node(id).pose.position() - goal_).norm() <
                (tree_.node(closest_node_).pose.position() - goal_).norm() &&
            safe_to_end(id))
          closest_node_ = id;
      }
    }
    const double d_root = (tree_.node(0).pose.position() - goal_).norm();
    const double d_close = (tree_.node(closest_node_).pose.position() - goal_).norm();
    if (cancelled) {
      plan = make_plan(closest_node_, PlanStatus::kCancelled,
                       "cancelled after " + std::to_string(iterations_) +
                           " iterations before reaching the goal");
    } else if (const NodeId refuge = closest_node_ == 0 ? refuge_node() : kNoNode;
               refuge != kNoNode) {
      const double margin = standing_margin(refuge);
      plan = make_plan(
          refuge, PlanStatus::kApproximate,
          (margin > 0.0
               ? std::string("the start is in a moving obstacle's way and no node closer to the "
                             "goal may stand until the horizon; the plan goes to the one closest "
                             "to the goal that may (")
               : std::string("no node the robot may stand at keeps its distance from the moving "
                             "obstacles until the horizon; the plan goes to the one that keeps "
                             "the most (")) +
              format_value(margin) + " m of margin against " + format_value(standing_margin(0)) +
              " m at the start)");
    } else if (closest_node_ != 0 && (d_close < d_root || !safe_to_end(0))) {
      // (A root a moving obstacle will reach: any node safe to end at is
      // better than standing there.)
      plan = make_plan(closest_node_, PlanStatus::kApproximate,
                       "no path reached the goal within " + format_value(params_.goal_tolerance) +
                           " m; the closest reachable node is " + format_value(d_close) +
                           " m from it after " + std::to_string(iterations_) + " iterations");
    } else {
      plan = make_plan(0, PlanStatus::kNoSolution,
                       "no node got closer to the goal than the start after " +
                           std::to_string(iterations_) + " iterations");
    }
  }
  plan.stopped = stopped;
  published_.store(std::make_shared<const Plan>(plan));
  return plan;
}

std::optional<std::string> start_collision(const map::LocalMap& local, Vec2 start,
                                           double footprint) {
  // Both the exact test (the disc overlaps a blocked square) and the
  // planner's floor F on the cell's clearance, which its clearance ratchet
  // needs at the root (a start can pass the first and fail the second only
  // within a tenth of a cell).
  const double half_diagonal = 0.5 * std::sqrt(2.0) * local.geometry().resolution;
  const double clearance = static_cast<double>(local.clearance_at(start));
  const bool overlaps = !local.is_free(start, footprint);
  if (!overlaps && clearance > footprint + half_diagonal) return std::nullopt;
  return "start (" + format_value(start.x) + ", " + format_value(start.y) +
         ") is in collision (clearance " + format_value(clearance) + " m, footprint " +
         format_value(footprint) + " m: " +
         (overlaps ? std::string("the footprint disc overlaps a blocked cell's square")
                   : "the planner needs a cell clearance above footprint + half a cell "
                     "diagonal = " +
                         format_value(footprint + half_diagonal) + " m") +
         ")";
}

std::optional<Plan> escape_plan(const map::LocalMap& local, const Pose2& start, double footprint,
                                double target, double reach) {
  const map::GridGeometry& g = local.geometry();
  const std::optional<map::CellIndex> first = g.cell_at(start.position());
  if (!first || !start.is_finite()) return std::nullopt;
  const auto clearance = [&](map::CellIndex c) {
    return static_cast<double>(local.clearance()[g.linear(c)]);
  };
  // A centre inside a blocked cell has no way out to follow (and through a
  // thin wall, the steepest ascent could lead to its far side).
  if (!(clearance(*first) > 0.0)) return std::nullopt;
  std::vector<map::CellIndex> cells{*first};
  // A step gains at least a hundredth of a cell, so the ascent ends.
  const double gain = 0.01 * g.resolution;
  while (clearance(cells.back()) < target) {
    const map::CellIndex at = cells.back();
    map::CellIndex best = at;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const map::CellIndex n{at.x + dx, at.y + dy};
        if ((dx != 0 || dy != 0) && g.contains(n) && clearance(n) > clearance(best)) best = n;
      }
    }
    if (!(clearance(best) > clearance(at) + gain)) break;
    cells.push_back(best);
  }
  const double floor = footprint + 0.5 * std::sqrt(2.0) * g.resolution;
  const double reached = clearance(cells.back());
  if (cells.size() < 2 || !(reached > floor)) return std::nullopt;
  Plan plan;
  plan.status = PlanStatus::kApproximate;
  plan.wayposes.push_back(start);
  for (std::size_t i = 1; i < cells.size(); ++i) {
    const Vec2 p = g.center(cells[i]);
    plan.wayposes.push_back({p.x, p.y, start.theta});
  }
  // A carrot reach (and half a cell) beyond the end, along the last step:
  // a loop that arrives within reach of a plan's end stops at the ascent's
  // end, not reach short of it (still in collision, in a street whose middle
  // is less than reach from the robot). Inside the map.
  const Vec2 end = g.center(cells.back());
  const Vec2 step = end - g.center(cells[cells.size() - 2]);
  const Vec2 carrot = end + ((reach + 0.5 * g.resolution) / step.norm()) * step;
  if (reach > 0.0 && g.cell_at(carrot)) plan.wayposes.push_back({carrot.x, carrot.y, start.theta});
  for (std::size_t i = 1; i < plan.wayposes.size(); ++i)
    plan.distance_cost += (plan.wayposes[i].position() - plan.wayposes[i - 1].position()).norm();
  plan.trajectory = plan.wayposes;
  for (std::size_t i = 0; i < plan.wayposes.size(); ++i) plan.waypose_samples.push_back(i);
  plan.cost = plan.distance_cost;
  plan.goal = plan.wayposes.back().position();
  plan.reason = "the start is in collision (clearance " + format_value(clearance(cells.front())) +
                " m, footprint " + format_value(footprint) +
                " m): the plan steps out along the clearance's steepest ascent to " +
                format_value(reached) + " m";
  return plan;
}

Vec2 clip_goal_to_local_map(const map::LocalMap& local, Vec2 from, Vec2 goal, double margin) {
  const map::GridGeometry& g = local.geometry();
  const double x0 = g.origin.x + margin;
  const double y0 = g.origin.y + margin;
  const double x1 = g.origin.x + g.size_x() - margin;
  const double y1 = g.origin.y + g.size_y() - margin;
  if (goal.x >= x0 && goal.x <= x1 && goal.y >= y0 && goal.y <= y1) return goal;
  // Largest t in [0, 1] with from + t (goal - from) inside the shrunk square.
  const Vec2 d = goal - from;
  double t = 1.0;
  if (d.x > 0) t = std::min(t, (x1 - from.x) / d.x);
  if (d.x < 0) t = std::min(t, (x0 - from.x) / d.x);
  if (d.y > 0) t = std::min(t, (y1 - from.y) / d.y);
  if (d.y < 0) t = std::min(t, (y0 - from.y) / d.y);
  t = std::clamp(t, 0.0, 1.0);
  return from + t * d;
}

}  // namespace clfnav::planning
