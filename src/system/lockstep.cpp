#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>

#include <clfnav/core/angle.hpp>
#include <clfnav/core/random.hpp>
#include <clfnav/system/lockstep.hpp>

namespace clfnav::system {

ValidationError SystemParams::validate() const {
  if (auto e = require_in_range("SystemParams.planner_rate", planner_rate, 1e-3, 100.0)) return e;
  if (planner_iterations < 1)
    return std::string("SystemParams.planner_iterations = 0 is invalid: must be >= 1");
  if (auto e = require_in_range("SystemParams.goal_tolerance", goal_tolerance, 1e-3, 5.0)) return e;
  if (auto e = require_in_range("SystemParams.time_limit", time_limit, 1e-3, 1e6)) return e;
  if (auto e = require_positive("SystemParams.no_progress_time", no_progress_time)) return e;
  if (auto e = require_non_negative("SystemParams.pose_noise", pose_noise)) return e;
  if (auto e = require_positive("SystemParams.stop_speed", stop_speed)) return e;
  return std::nullopt;
}

namespace {

using Clock = std::chrono::steady_clock;

double since_ms(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

SimResult invalid(std::string reason) {
  SimResult r;
  r.status = "invalid";
  r.reason = std::move(reason);
  return r;
}

}  // namespace

namespace {

/// The planner's goal in a turn mission: keep the branch committed to at the
/// last intersection until within 1 m of it; at a new intersection (three or
/// more branches, 2.5 m past the last decision) commit to the left-most
/// (right-most) branch; elsewhere follow the branch closest to the direction
/// of travel @p travel (an omnidirectional robot's heading need not be it)
/// that is not the way back.
std::optional<mission::Subgoal> turn_goal(const map::LocalMap& local, const Pose2& pose,
                                          double travel, double footprint, const SimConfig& c,
                                          std::optional<Vec2>& committed,
                                          std::optional<Vec2>& last_decision,
                                          std::vector<Vec2>& turns) {
  const Vec2 p = pose.position();
  if (committed && ((*committed - p).norm() < 1.0 || !local.is_free(*committed, footprint))) {
    committed.reset();
  }
  if (committed) return mission::Subgoal{*committed, false, {}};
  const auto branches = mission::detect_branches(local, p, footprint, c.branches);
  if (branches.empty()) return std::nullopt;
  const bool fresh = !last_decision || (*last_decision - p).norm() > 2.5;
  if (branches.size() >= 3 && fresh) {
    if (const auto turn = mission::choose_turn(branches, travel, c.turning == Turning::kLeft)) {
      committed = turn->representative;
      last_decision = p;
      turns.push_back(p);
      return mission::Subgoal{turn->representative, false, {}};
    }
  }
  // Follow the corridor: the branch closest to the heading, not the way back.
  const mission::Branch* ahead = nullptr;
  double best = kTwoPi;
  for (const auto& b : branches) {
    const double e = std::abs(angle_difference(b.bearing, travel));
    if (e < best && e < deg_to_rad(120.0)) {
      best = e;
      ahead = &b;
    }
  }
  if (ahead == nullptr) return std::nullopt;
  return mission::Subgoal{ahead->representative, false, {}};
}

}  // namespace

SimResult run_lockstep(const SimConfig& c) {
  throw_if_invalid(c.system.validate());
  throw_if_invalid(c.clf.validate());
  throw_if_invalid(c.robot.validate());
  throw_if_invalid(c.alip.validate());
  throw_if_invalid(c.map.validate());
  throw_if_invalid(c.planner.validate());
  throw_if_invalid(c.reactive.validate());
  throw_if_invalid(c.subgoal.validate());
  throw_if_invalid(c.branches.validate());
  if (c.world == nullptr) throw ParameterError("SimConfig.world is not set");

  // The true world, for collisions: the same derived layers the robot's maps use.
  map::GridMap truth = *c.world;
  map::compute_derived_layers(truth, c.map.terrain);
  const map::GridGeometry& tg = truth.geometry();
  const auto true_clearance = truth.layer(truth.layer_id("clearance"));
  const auto elevation = truth.layer(truth.layer_id("elevation_smoothed"));
  const double footprint = c.robot.footprint_radius;
  const auto clearance_at = [&](Vec2 p) {
    const auto cell = tg.cell_at(p);
    return cell ? static_cast<double>(true_clearance[tg.linear(*cell)]) - footprint
                : -std::numeric_limits<double>::infinity();
  };

  std::vector<Vec2> goals = c.goals;
  if (c.return_to_start) goals.push_back(c.start.position());
  if (!c.start.is_finite()) return invalid("start pose is not finite");
  if (!tg.contains(c.start.position())) return invalid("start lies outside the world");
  if (!(clearance_at(c.start.position()) > 0.0)) {
    return invalid("start (" + format_value(c.start.x) + ", " + format_value(c.start.y) +
                   ") is in collision");
  }
  if (goals.empty()) return invalid("no goal");
  for (const Vec2& g : goals) {
    if (!g.is_finite()) return invalid("a goal is not finite");
    if (!tg.contains(g))
      return invalid("goal (" + format_value(g.x) + ", " + format_value(g.y) +
                     ") lies outside the world");
    if (!(clearance_at(g) > 0.0)) {
      return invalid("goal (" + format_value(g.x) + ", " + format_value(g.y) + ") is in collision");
    }
  }

  const Rng root(c.seed);
  sim::AlipRobot robot(c.alip, c.start, root.derive(1).seed());
  Rng noise = root.derive(2);
  planning::ClfRrtStar planner(c.planner, c.clf, c.robot);
  reactive::ReactiveController controller(c.reactive, c.clf, c.robot);
  const map::LocalMapBuilder builder(c.map);
  map::LocalMap local;

  SimResult r;
  r.min_clearance = std::numeric_limits<double>::infinity();
  const double dt_tick = 1.0 / c.reactive.rate;
  const double dt_plan = 1.0 / c.system.planner_rate;
  double next_plan = 0.0;
  BodyCommand command{};
  std::shared_ptr<const planning::Plan> plan;
  double plan_time = -std::numeric_limits<double>::infinity();
  std::optional<Vec2> previous_subgoal;
  Vec2 planner_goal = goals.front();
  std::size_t goal_index = 0;
  reactive::ReactiveOutput last_out;
  bool in_collision = false;
  bool slow = false;
  double best_distance = std::numeric_limits<double>::infinity();
  double last_progress_time = 0.0;
  std::size_t cycle_index = 0;
  // Turn missions: the branch target the robot committed to at the last
  // intersection, and where that decision was taken.
  std::optional<Vec2> committed_turn;
  std::optional<Vec2> last_decision;
  Vec2 previous_position = c.start.position();
  robot.step(command);  // the first step starts at rest

  const auto n_ticks = static_cast<std::size_t>(std::ceil(c.system.time_limit / dt_tick));
  for (std::size_t k = 0; k <= n_ticks; ++k) {
    const double t = static_cast<double>(k) * dt_tick;
    // The biped reads the latest command at each touchdown.
    while (robot.last_step().start.t + robot.last_step().duration <= t) robot.step(command);
    const sim::AlipState truth_state = robot.last_step().at(t);
    const Pose2 true_pose = truth_state.pose;
    Pose2 estimate = true_pose;
    if (c.system.pose_noise > 0.0) {
      estimate.x += noise.normal(0.0, c.system.pose_noise);
      estimate.y += noise.normal(0.0, c.system.pose_noise);
      estimate.theta = wrap_angle(estimate.theta + noise.normal(0.0, c.system.pose_noise));
    }

    if (t >= next_plan) {
      next_plan += dt_plan;
      const auto t0 = Clock::now();
      CycleRecord cycle;
      cycle.t = t;
      cycle.pose = estimate;
      builder.build(*c.world, estimate, local);
      cycle.local = local.geometry();
      std::optional<mission::Subgoal> sub;
      if (c.turning == Turning::kNone) {
        sub = mission::find_subgoal(local, estimate, goals[goal_index], footprint, c.subgoal,
                                    previous_subgoal);
      } else {
        // Direction of travel: from where the robot was 1 m of path ago.
        double travel = estimate.theta;
        double along = 0.0;
        for (std::size_t i = r.trajectory.size(); i-- > 1;) {
          along += (r.trajectory[i].pose.position() - r.trajectory[i - 1].pose.position()).norm();
          if (along >= 1.0) {
            const Vec2 d = estimate.position() - r.trajectory[i - 1].pose.position();
            travel = std::atan2(d.y, d.x);
            break;
          }
        }
        sub = turn_goal(local, estimate, travel, footprint, c, committed_turn, last_decision,
                        r.turns);
      }
      if (sub) {
        planner_goal = sub->goal;
        cycle.goal = sub->goal;
        cycle.subgoal = !sub->is_final;
        if (!sub->is_final) {
          if (!previous_subgoal || (*previous_subgoal - sub->goal).norm() > 1e-9)
            r.subgoals.push_back(sub->goal);
          previous_subgoal = sub->goal;
        } else {
          previous_subgoal.reset();
        }
        const std::uint64_t seed = root.derive(100 + cycle_index).seed();
        const bool keep = c.system.warm_start && plan &&
                          plan->status == planning::PlanStatus::kExact &&
                          (plan->goal - sub->goal).norm() < 1e-6 && last_out.waypose_index >= 1 &&
                          last_out.waypose_index < plan->wayposes.size();
        const planning::PlanStatus ready =
            keep ? planner.warm_start(local, estimate, sub->goal, seed, *plan,
                                      last_out.waypose_index)
                 : planner.reset(local, estimate, sub->goal, seed);
        planning::StopCondition stop;
        stop.max_iterations = c.system.planner_iterations;
        const planning::Plan p =
            ready == planning::PlanStatus::kExact ? planner.solve(stop) : planner.solve({});
        cycle.status = p.status;
        if ((p.status == planning::PlanStatus::kExact ||
             p.status == planning::PlanStatus::kApproximate) &&
            p.wayposes.size() >= 2) {
          plan = std::make_shared<const planning::Plan>(p);
          plan_time = t;
        }
      }
      cycle.wall_ms = since_ms(t0);
      r.cycles.push_back(cycle);
      ++cycle_index;
    }

    const auto t0 = Clock::now();
    const reactive::ReactiveOutput out = controller.tick(estimate, t, t, plan, plan_time);
    r.tick_us.push_back(1e3 * since_ms(t0));
    if (!r.commands.empty()) {
      const BodyCommand& prev = r.commands.back().command;
      r.max_abs_dvx = std::max(r.max_abs_dvx, std::abs(out.command.v_x - prev.v_x));
      r.max_abs_dvy = std::max(r.max_abs_dvy, std::abs(out.command.v_y - prev.v_y));
      r.max_abs_dyaw_rate =
          std::max(r.max_abs_dyaw_rate, std::abs(out.command.yaw_rate - prev.yaw_rate));
      const bool switched = out.target != last_out.target &&
                            last_out.behavior != reactive::Behavior::kStop &&
                            out.behavior != reactive::Behavior::kStop;
      if (switched) {
        const double dvx = out.command.v_x - prev.v_x;
        const double dvy = out.command.v_y - prev.v_y;
        const double dw = out.command.yaw_rate - prev.yaw_rate;
        r.waypose_switch_jumps.push_back(std::sqrt(dvx * dvx + dvy * dvy + dw * dw));
      }
    }
    command = out.command;
    last_out = out;
    r.commands.push_back({t, out.command, out.behavior, out.waypose_index});

    // Measures on the true trajectory.
    r.distance_travelled += (true_pose.position() - previous_position).norm();
    previous_position = true_pose.position();
    const double clear = clearance_at(true_pose.position());
    r.min_clearance = std::min(r.min_clearance, clear);
    if (clear <= 0.0 && !in_collision) ++r.collisions;
    in_collision = clear <= 0.0;
    const double to_goal = (true_pose.position() - goals.back()).norm();
    const double speed = out.command.speed();
    if (speed < c.system.stop_speed && to_goal > 1.0 && t > 1.0) slow = true;
    if (slow && speed > 2.0 * c.system.stop_speed) {
      ++r.stop_and_go_events;
      slow = false;
    }
    if (k % 10 == 0) {
      const auto cell = tg.cell_at(true_pose.position());
      r.trajectory.push_back({t, true_pose,
                              cell ? static_cast<double>(elevation[tg.linear(*cell)]) : NAN,
                              planner_goal});
    }
    r.sim_time = t;

    // Mission progress.
    const double d_goal = (true_pose.position() - goals[goal_index]).norm();
    // Checkpoints of turn missions are passed, not aimed at: a corridor's
    // half-width counts.
    const double tolerance = c.turning == Turning::kNone ? c.system.goal_tolerance
                                                         : std::max(c.system.goal_tolerance, 1.0);
    if (d_goal <= tolerance) {
      ++goal_index;
      ++r.goals_reached;
      best_distance = std::numeric_limits<double>::infinity();
      last_progress_time = t;
      previous_subgoal.reset();
      if (goal_index == goals.size()) {
        r.reached_goal = true;
        r.mission_completed = true;
        r.status = "completed";
        break;
      }
    } else if (d_goal < best_distance - 0.25) {
      best_distance = d_goal;
      last_progress_time = t;
    } else if (t - last_progress_time > c.system.no_progress_time) {
      r.status = "failed";
      r.reason =
          "no progress towards goal " + std::to_string(goal_index + 1) + " (" +
          format_value(goals[goal_index].x) + ", " + format_value(goals[goal_index].y) + ") for " +
          format_value(c.system.no_progress_time) + " s; last planner status " +
          std::string(r.cycles.empty() ? "none" : planning::to_string(r.cycles.back().status));
      break;
    }
  }
  if (r.status.empty()) {
    r.status = "timeout";
    r.reason = "simulated-time limit of " + format_value(c.system.time_limit) + " s reached with " +
               std::to_string(r.goals_reached) + " of " + std::to_string(goals.size()) + " goals";
  }
  r.last_plan = plan;
  for (std::size_t i = 1; i < planner.tree().size(); ++i) {
    std::vector<Vec2> edge;
    for (const Pose2& p : planner.tree().edge(static_cast<planning::NodeId>(i)))
      edge.push_back(p.position());
    r.last_tree.push_back(std::move(edge));
  }
  return r;
}

}  // namespace clfnav::system
