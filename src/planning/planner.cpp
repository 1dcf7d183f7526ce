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
  const double total = goal_bias + gaussian_probability + sector_probability + route_probability;
  if (total > 1.0 + 1e-12) {
    return "planner.goal_bias + gaussian_probability + sector_probability + route_probability = " +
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

namespace {
/// The traversability integrand at @p p; unknown (NaN) or outside counts 0.
double cost_integrand(const map::LocalMap& local, Vec2 p) noexcept {
  const float c = local.cost_at(p);
  return std::isfinite(c) ? static_cast<double>(c) : 0.0;
}
}  // namespace

double ClfRrtStar::node_traversability(Vec2 p) const noexcept {
  return cost_integrand(*local_, p);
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
  return PlanStatus::kExact;
}

PlanStatus ClfRrtStar::remember(PlanStatus status) {
  last_status_ = ready_ ? PlanStatus::kExact : status;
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
  domains_.clear();
  domains_.push_back(std::numeric_limits<double>::infinity());
  index_.reset(g.origin, {g.origin.x + g.size_x(), g.origin.y + g.size_y()}, params_.index_cell);
  index_.insert(0, start.position());
  goal_nodes_.clear();
  best_goal_node_ = kNoNode;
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

PlanStatus ClfRrtStar::warm_start(const map::LocalMap& local, const Pose2& robot, Vec2 goal,
                                  std::uint64_t seed, const Plan& previous,
                                  std::size_t first_unreached) {
  local_ = &local;
  const PlanStatus status = remember(validate_endpoints(robot, goal));
  if (!ready_) return status;
  start_tree(robot, goal, seed);
  if (first_unreached < 1 || first_unreached >= previous.wayposes.size()) return status;
  // The kept prefix, robot -> first unreached waypose, must be valid in the
  // new map, or the tree starts afresh; the rest of the branch is kept up to
  // its first edge that the map now blocks.
  NodeId parent = 0;
  for (std::size_t i = first_unreached; i < previous.wayposes.size(); ++i) {
    if (!connect(start_of(parent), previous.wayposes[i].position(), params_.max_steer_length, true,
                 edge_a_)) {
      if (i == first_unreached) {
        start_tree(robot, goal, seed);
        return status;
      }
      ++stats_.warm_cut;
      break;
    }
    parent = insert(parent, edge_a_);
  }
  // Every new path goes through the first unreached waypose: the root keeps
  // it as its only child, so the robot's current target does not jump.
  warm_started_ = true;
  anchored_ = true;
  update_best();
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

double ClfRrtStar::clearance_normal() const noexcept {
  if (local_ == nullptr) return 0.0;
  const double half_diagonal = 0.5 * std::sqrt(2.0) * local_->geometry().resolution;
  return robot_.footprint_radius + half_diagonal + params_.clearance_margin;
}

bool ClfRrtStar::collision_free(std::span<const Pose2> samples, double& level) const noexcept {
  const double r = clearance_normal();
  // Once the level has reached N it stays (the normal requirement; for a
  // start with normal clearance, the whole tree) and this is the plain test.
  double q = level;
  double required = 0.0;
  const auto passes = [&](double clearance) {
    if (!(clearance > std::min(required, q))) return false;
    // Leaving a tight start: the clearance may not fall below the largest
    // one seen so far (less 1 mm) until that reaches N.
    if (q < r) q = std::max(q, clearance - 1e-3);
    return true;
  };
  // Every cell each chord between samples passes through is tested (a
  // walking turn's samples lie up to max_step_length apart): a point in a
  // cell is within half a diagonal of its centre, which N includes. A held
  // command's arc leaves its chord by at most its sagitta, L |dtheta| / 8
  // (the velocity turns with the heading), which the chord's cells add.
  if (samples.size() == 1) {
    required = r;
    if (!passes(static_cast<double>(local_->clearance_at(samples[0].position())))) return false;
  }
  for (std::size_t i = 0; i + 1 < samples.size(); ++i) {
    const Vec2 a = samples[i].position();
    const Vec2 b = samples[i + 1].position();
    const double turn = std::abs(angle_difference(samples[i + 1].theta, samples[i].theta));
    required = r + 0.125 * (b - a).norm() * std::min(turn, kPi);
    if (!map::for_each_cell_on_segment(local_->geometry(), local_->clearance(), a, b, passes))
      return false;
  }
  level = q;
  return true;
}

double ClfRrtStar::segment_cost(const clf::RolloutSample& a, const clf::RolloutSample& b,
                                double& distance, double& traversability,
                                double& integrand) const noexcept {
  double d = 0.0;
  if (params_.metric == EdgeCostMetric::kArcLength) {
    // Effort-weighted length: a's command is held until b.
    const BodyCommand& u = a.command;
    const double w2 = params_.lateral_weight * params_.lateral_weight;
    d = (b.t - a.t) * std::sqrt(u.v_x * u.v_x + w2 * u.v_y * u.v_y);
    // A turn into the field of view (walking or in place) costs its time:
    // the path the robot could have walked at full speed meanwhile.
    if (a.turning) d = (b.t - a.t) * robot_.max_forward_speed;
  }
  const double t = params_.k_t * map::segment_traversability(*local_, a.pose.position(),
                                                             b.pose.position(), integrand);
  distance += d;
  traversability += t;
  return d + t;
}

bool ClfRrtStar::connect(const Start& start, Vec2 to, double max_length, bool must_reach, Edge& out,
                         double max_cost) {
  if (!(max_cost > 0.0)) return false;  // every edge has a positive cost
  const Pose2& from = start.pose;
  clf::RolloutParams rp = steer_params_;
  rp.max_length = max_length;
  rp.initial_command = start.command;
  ++stats_.rollouts;
  // While the rollout grows, the cost of every segment but the last (whose
  // end the snap below may still move) is final and only adds up: once it
  // reaches max_cost the edge cannot win, and the rollout stops there. This
  // changes no result; most near-set steers of ChooseParent and ReWire lose.
  struct Meter {
    const ClfRrtStar* planner;
    double distance{0.0};        // distance part of the settled segments
    double traversability{0.0};  // k_t T of the settled segments
    std::size_t settled{0};      // segments [0, settled) are settled
    double max_cost{0.0};
    double integrand{std::numeric_limits<double>::quiet_NaN()};  // at sample `settled`
    void settle(const clf::Rollout& r, std::size_t keep_open) {
      for (; settled + keep_open + 1 < r.samples.size(); ++settled) {
        planner->segment_cost(r.samples[settled], r.samples[settled + 1], distance, traversability,
                              integrand);
      }
    }
  } meter{this};
  meter.max_cost = max_cost;
  if (params_.metric == EdgeCostMetric::kLyapunov) meter.distance = clf::lyapunov(from, to, clf_);
  clf::RolloutObserver keep_going;
  if (std::isfinite(max_cost)) {
    keep_going = [&meter](const clf::Rollout& r) {
      meter.settle(r, 1);
      return meter.distance + meter.traversability < meter.max_cost;
    };
  }
  clf::rollout_into(from, to, clf_, rp, rollout_, keep_going);
  if (rollout_.end == clf::RolloutEnd::kStopped) return false;
  if (must_reach && rollout_.end != clf::RolloutEnd::kReachedTarget) return false;
  if (rollout_.samples.size() < 2) return false;
  // Steer ends exactly at the target (paper Sec. IV-B-7): snap the last
  // sample, which is within steer_tolerance of it. The snapped piece is
  // charged at the lateral rate, so that chains of short edges gain nothing
  // from it.
  if (rollout_.end == clf::RolloutEnd::kReachedTarget) {
    Pose2& last = rollout_.samples.back().pose;
    if (params_.metric == EdgeCostMetric::kArcLength)
      meter.distance += params_.lateral_weight * (to - last.position()).norm();
    last.x = to.x;
    last.y = to.y;
  }
  meter.settle(rollout_, 0);
  out.distance = meter.distance;
  out.traversability = meter.traversability;
  if (!(out.cost() < max_cost)) return false;
  out.samples.clear();
  for (const auto& sample : rollout_.samples) out.samples.push_back(sample.pose);
  out.level = start.level;
  out.command = rollout_.final_command;
  return collision_free(out.samples, out.level);
}

NodeId ClfRrtStar::insert(NodeId parent, Edge& edge) {
  const Vec2 p = edge.samples.back().position();
  const NodeId id = tree_.add_node(parent, edge.samples, edge.distance, edge.traversability,
                                   node_traversability(p));
  levels_.push_back(edge.level);
  commands_.push_back(edge.command);
  domains_.push_back(std::numeric_limits<double>::infinity());
  index_.insert(id, p);
  if ((p - goal_).norm() <= params_.goal_tolerance) {
    goal_nodes_.push_back(id);
    consider_goal(id);
  }
  if ((p - goal_).norm() < (tree_.node(closest_node_).pose.position() - goal_).norm())
    closest_node_ = id;
  return id;
}

void ClfRrtStar::consider_goal(NodeId id) {
  // Costs in the tree never increase and node positions never move (steered
  // edges end exactly at their targets), so the best goal node can be kept
  // incrementally.
  const Node& n = tree_.node(id);
  if ((n.pose.position() - goal_).norm() > params_.goal_tolerance) return;
  if (best_goal_node_ == kNoNode || n.cost < tree_.node(best_goal_node_).cost ||
      (n.cost == tree_.node(best_goal_node_).cost && id < best_goal_node_)) {
    best_goal_node_ = id;
  }
}

Vec2 ClfRrtStar::sample() {
  const map::GridGeometry& g = local_->geometry();
  const Vec2 root = tree_.node(0).pose.position();
  const double u = rng_.uniform01();
  Vec2 p;
  if (u < params_.goal_bias) {
    p = goal_;
  } else if (u < params_.goal_bias + params_.gaussian_probability) {
    Vec2 center = goal_;
    if (best_goal_node_ != kNoNode) {
      // Around a random node of the best path.
      const auto path = tree_.path_to(best_goal_node_);
      center = tree_.node(path[rng_.uniform_index(path.size())]).pose.position();
    }
    p = {rng_.normal(center.x, params_.gaussian_sigma),
         rng_.normal(center.y, params_.gaussian_sigma)};
  } else if (u < params_.goal_bias + params_.gaussian_probability + params_.route_probability &&
             !route_.empty()) {
    // Near a point drawn uniformly by length along the route.
    const double at = rng_.uniform(0.0, route_length_.back());
    const auto k = static_cast<std::size_t>(
        std::upper_bound(route_length_.begin(), route_length_.end(), at) - route_length_.begin());
    Vec2 center = route_.back();
    if (k < route_.size()) {
      const double piece = route_length_[k] - route_length_[k - 1];
      const double f = piece > 0.0 ? (at - route_length_[k - 1]) / piece : 0.0;
      center = route_[k - 1] + f * (route_[k] - route_[k - 1]);
    }
    p = {rng_.normal(center.x, params_.route_sigma), rng_.normal(center.y, params_.route_sigma)};
  } else if (u < params_.goal_bias + params_.gaussian_probability + params_.route_probability +
                     params_.sector_probability) {
    const Vec2 d = goal_ - root;
    const double bearing =
        std::atan2(d.y, d.x) + rng_.uniform(-params_.sector_half_angle, params_.sector_half_angle);
    const double radius = rng_.uniform(0.0, d.norm() + 1.0);
    p = root + radius * Vec2{std::cos(bearing), std::sin(bearing)};
  } else {
    p = {rng_.uniform(g.origin.x, g.origin.x + g.size_x()),
         rng_.uniform(g.origin.y, g.origin.y + g.size_y())};
  }
  const double eps = 1e-6;
  return {std::clamp(p.x, g.origin.x + eps, g.origin.x + g.size_x() - eps),
          std::clamp(p.y, g.origin.y + eps, g.origin.y + g.size_y() - eps)};
}

void ClfRrtStar::iterate() {
  if (tree_.size() >= params_.max_nodes) return;
  const auto position_of = [this](NodeId id) {
    return tree_.node(id).pose.position();
  };
  // Dynamic domain (Yershova et al., ICRA 2005): a node whose Extend was
  // blocked only takes samples within domain_radius of it; a sample whose
  // nearest node is farther is drawn again (at most kMaxDraws times, so an
  // iteration stays bounded). Without it, a node facing an obstacle (a tight
  // start in front of a pillar) keeps the large region of samples nearest to
  // it under ell and spends most iterations on rollouts that are blocked.
  constexpr int kMaxDraws = 64;
  Vec2 target;
  NodeId nearest = kNoNode;
  for (int draw = 0;; ++draw) {
    if (draw == kMaxDraws) return;
    target = sample();
    if (!map::is_walkable(local_->class_at(target))) {
      ++stats_.samples_rejected;
      return;
    }
    nearest = index_.nearest(
        target,
        [&](NodeId id) {
          return anchored_ && id == 0 ? std::numeric_limits<double>::infinity()
                                      : distance(tree_.node(id).pose, target);
        },
        position_of);
    if (nearest == kNoNode || (anchored_ && nearest == 0)) return;
    if ((target - position_of(nearest)).norm() <= domains_[static_cast<std::size_t>(nearest)])
      break;
    ++stats_.samples_outside_domain;
  }
  // Extend(kappa).
  if (!connect(start_of(nearest), target, params_.kappa, false, edge_a_)) {
    ++stats_.extends_blocked;
    if (params_.domain_radius > 0.0)
      domains_[static_cast<std::size_t>(nearest)] = params_.domain_radius;
    return;
  }
  const Vec2 p_new = edge_a_.samples.back().position();
  if ((p_new - tree_.node(nearest).pose.position()).norm() < 1e-3) return;
  const double t_new = node_traversability(p_new);
  const double L = near_radius(tree_.size());
  const double search = std::sqrt(2.0 * L);
  const auto lower_bound = [this](Vec2 a, Vec2 b) {
    const double r = (a - b).norm();
    return params_.metric == EdgeCostMetric::kLyapunov ? 0.5 * r * r : r;
  };
  // ChooseParent (Algorithm 2) over the near-to set, best lower bound first.
  candidates_.clear();
  index_.within(p_new, search, position_of, [&](NodeId id) {
    if (id == nearest || (anchored_ && id == 0)) return;
    const Node& n = tree_.node(id);
    if (distance(n.pose, p_new) > L) return;
    if (std::abs(n.node_traversability - t_new) > params_.traversability_gap) return;
    candidates_.emplace_back(n.cost + lower_bound(n.pose.position(), p_new), id);
  });
  std::sort(candidates_.begin(), candidates_.end());
  NodeId parent = nearest;
  double best = tree_.node(nearest).cost + edge_a_.cost();
  const bool prune = params_.lower_bound_pruning;
  for (const auto& [bound, id] : candidates_) {
    if (prune && bound >= best) break;
    ++stats_.parent_steers;
    if (!connect(start_of(id), p_new, params_.max_steer_length, true, edge_b_,
                 prune ? best - tree_.node(id).cost : std::numeric_limits<double>::infinity())) {
      continue;
    }
    const double c = tree_.node(id).cost + edge_b_.cost();
    if (c < best) {
      best = c;
      parent = id;
      std::swap(edge_a_, edge_b_);
    }
  }
  const NodeId added = insert(parent, edge_a_);
  // ReWire (Algorithm 3) over the near-from set, skipping the new node's ancestors.
  candidates_.clear();
  const Pose2 pose_new = tree_.node(added).pose;
  const double cost_new = tree_.node(added).cost;
  index_.within(p_new, search, position_of, [&](NodeId id) {
    if (id == added || id == parent || id == 0) return;
    const Node& n = tree_.node(id);
    if (distance(pose_new, n.pose.position()) > L) return;
    if (std::abs(n.node_traversability - t_new) > params_.traversability_gap) return;
    if (prune && cost_new + lower_bound(p_new, n.pose.position()) >= n.cost) return;
    candidates_.emplace_back(n.cost, id);
  });
  if (!candidates_.empty()) {
    std::vector<NodeId> ancestors = tree_.path_to(added);
    std::sort(ancestors.begin(), ancestors.end());
    for (const auto& [unused, id] : candidates_) {
      if (std::binary_search(ancestors.begin(), ancestors.end(), id)) continue;
      rewire(added, id);
    }
  }
}

void ClfRrtStar::rewire(NodeId from, NodeId target) {
  Edge edge;
  ++stats_.rewire_steers;
  if (!connect(start_of(from), tree_.node(target).pose.position(), params_.max_steer_length, true,
               edge,
               params_.lower_bound_pruning ? tree_.node(target).cost - tree_.node(from).cost
                                           : std::numeric_limits<double>::infinity())) {
    return;
  }
  const double new_cost = tree_.node(from).cost + edge.cost();
  if (!(new_cost < tree_.node(target).cost)) return;
  // The target's heading changes with its new incoming edge: re-steer its
  // subtree from the new poses and commit only if all of it stays feasible
  // and no descendant gets more expensive. The new parent also changes the
  // clearance levels below it: each re-steered edge is tested from the level
  // its new parent ends with (Edge::level), so the ratchet holds on the new
  // paths whether the levels rise or fall.
  struct Pending {
    NodeId id;
    NodeId parent;
    Edge edge;
    double cost;
  };
  std::vector<Pending> pending;
  pending.push_back({target, from, std::move(edge), new_cost});
  for (std::size_t i = 0; i < pending.size(); ++i) {
    for (NodeId child : tree_.node(pending[i].id).children) {
      if (pending.size() >= params_.max_rewire_subtree) return;
      Edge e;
      if (!connect(pending[i].edge.end(), tree_.node(child).pose.position(),
                   params_.max_steer_length, true, e,
                   tree_.node(child).cost + 1e-9 - pending[i].cost))
        return;
      const double c = pending[i].cost + e.cost();
      if (c > tree_.node(child).cost + 1e-9) return;
      pending.push_back({child, pending[i].id, std::move(e), c});
    }
  }
  ++stats_.rewires;
  stats_.resteered += pending.size() - 1;
  for (Pending& p : pending) {
    const Vec2 old_position = tree_.node(p.id).pose.position();
    tree_.set_edge(p.id, p.parent, p.edge.samples, p.edge.distance, p.edge.traversability);
    levels_[static_cast<std::size_t>(p.id)] = p.edge.level;
    commands_[static_cast<std::size_t>(p.id)] = p.edge.command;
    index_.move(p.id, old_position, tree_.node(p.id).pose.position());
    consider_goal(p.id);
  }
}

void ClfRrtStar::update_best() {
  NodeId best = kNoNode;
  double best_cost = std::numeric_limits<double>::infinity();
  for (NodeId id : goal_nodes_) {
    const Node& n = tree_.node(id);
    if ((n.pose.position() - goal_).norm() > params_.goal_tolerance) continue;
    if (n.cost < best_cost || (n.cost == best_cost && id < best)) {
      best_cost = n.cost;
      best = id;
    }
  }
  best_goal_node_ = best;
}

Plan ClfRrtStar::make_plan(NodeId last, PlanStatus status, std::string reason) const {
  Plan plan;
  plan.status = status;
  plan.reason = std::move(reason);
  plan.iterations = iterations_;
  plan.tree_size = tree_.size();
  plan.time_to_first_solution = first_solution_time_;
  plan.cost_history = history_;
  plan.goal = goal_;
  if (last == kNoNode || tree_.empty()) return plan;
  const std::vector<NodeId> path = tree_.path_to(last);
  for (std::size_t i = 0; i < path.size(); ++i) {
    const Node& n = tree_.node(path[i]);
    plan.wayposes.push_back(n.pose);
    if (i == 0) {
      plan.trajectory.push_back(n.pose);
      plan.waypose_samples.push_back(0);
      continue;
    }
    const auto edge = tree_.edge(path[i]);
    plan.trajectory.insert(plan.trajectory.end(), edge.begin() + 1, edge.end());
    plan.waypose_samples.push_back(plan.trajectory.size() - 1);
    plan.distance_cost += n.edge_distance;
    plan.traversability_cost += n.edge_traversability;
  }
  plan.cost = tree_.node(last).cost;
  return plan;
}

void ClfRrtStar::publish(double elapsed) {
  if (best_goal_node_ == kNoNode) return;
  const double cost = tree_.node(best_goal_node_).cost;
  if (!(cost < published_cost_)) return;
  published_cost_ = cost;
  if (std::isnan(first_solution_time_)) first_solution_time_ = elapsed;
  history_.emplace_back(elapsed, cost);
  auto plan = std::make_shared<const Plan>(make_plan(best_goal_node_, PlanStatus::kExact, ""));
  published_.store(plan);
  if (on_improvement_) on_improvement_(plan);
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
      const double cost = tree_.node(best_goal_node_).cost;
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
    if (best_goal_node_ != kNoNode && tree_.node(best_goal_node_).cost < published_cost_)
      publish(elapsed());
  }
  const bool cancelled = stopped == StopReason::kCancelled;
  tree_.compact();
  Plan plan;
  if (best_goal_node_ != kNoNode) {
    plan = make_plan(best_goal_node_, PlanStatus::kExact, "");
  } else {
    const double d_root = (tree_.node(0).pose.position() - goal_).norm();
    const double d_close = (tree_.node(closest_node_).pose.position() - goal_).norm();
    if (cancelled) {
      plan = make_plan(closest_node_, PlanStatus::kCancelled,
                       "cancelled after " + std::to_string(iterations_) +
                           " iterations before reaching the goal");
    } else if (closest_node_ != 0 && d_close < d_root) {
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

std::optional<std::string> ClfRrtStar::check_invariants() const {
  const std::size_t n = tree_.size();
  if (n == 0) return std::nullopt;
  if (levels_.size() != n) return std::string("clearance levels do not match the tree size");
  if (commands_.size() != n) return std::string("node commands do not match the tree size");
  // The clearance ratchet, recomputed from the root down: the root's level
  // from the map, every edge tested from its parent's recomputed level.
  const double half_diagonal = 0.5 * std::sqrt(2.0) * local_->geometry().resolution;
  std::vector<double> level(n, std::numeric_limits<double>::quiet_NaN());
  std::vector<char> edge_free(n, 1);
  level[0] =
      std::max(robot_.footprint_radius + half_diagonal,
               static_cast<double>(local_->clearance_at(tree_.node(0).pose.position())) - 1e-3);
  if (level[0] != levels_[0]) {
    return "root: clearance level " + format_value(levels_[0]) + " != " + format_value(level[0]);
  }
  {
    std::vector<NodeId> queue{0};
    for (std::size_t k = 0; k < queue.size() && queue.size() <= n; ++k) {
      const auto parent = static_cast<std::size_t>(queue[k]);
      for (NodeId child : tree_.node(queue[k]).children) {
        if (child <= 0 || static_cast<std::size_t>(child) >= n) {
          return "node " + std::to_string(parent) + " has an invalid child";
        }
        const auto c = static_cast<std::size_t>(child);
        double q = level[parent];
        edge_free[c] = collision_free(tree_.edge(child), q) ? 1 : 0;
        level[c] = q;
        queue.push_back(child);
      }
    }
  }
  for (std::size_t i = 1; i < n; ++i) {
    const auto id = static_cast<NodeId>(i);
    const Node& node = tree_.node(id);
    if (node.parent < 0 || static_cast<std::size_t>(node.parent) >= n)
      return "node " + std::to_string(i) + " has no valid parent";
    const Node& parent = tree_.node(node.parent);
    const double expected = parent.cost + node.edge_cost();
    if (std::abs(node.cost - expected) > 1e-9 * (1.0 + std::abs(expected))) {
      return "node " + std::to_string(i) + ": cost " + format_value(node.cost) +
             " != parent cost + edge cost " + format_value(expected);
    }
    if (std::find(parent.children.begin(), parent.children.end(), id) == parent.children.end()) {
      return "node " + std::to_string(i) + " is missing from its parent's children";
    }
    // Walk up: a cycle would never reach the root.
    std::size_t steps = 0;
    for (NodeId a = id; a != 0; a = tree_.node(a).parent) {
      if (++steps > n) return "node " + std::to_string(i) + " is on a cycle";
    }
    const auto edge = tree_.edge(id);
    if (edge.size() < 2) return "node " + std::to_string(i) + " has an empty edge";
    if ((edge.front().position() - parent.pose.position()).norm() > 1e-9 ||
        std::abs(angle_difference(edge.front().theta, parent.pose.theta)) > 1e-9) {
      return "edge of node " + std::to_string(i) + " does not start at its parent's pose";
    }
    if ((edge.back().position() - node.pose.position()).norm() > params_.steer_tolerance) {
      return "edge of node " + std::to_string(i) + " does not end at its position";
    }
    if (std::isnan(level[i])) {
      return "node " + std::to_string(i) + " is not reached from the root";
    }
    if (edge_free[i] == 0) {
      return "edge of node " + std::to_string(i) + " is in collision (clearance level of its " +
             "parent " + format_value(level[static_cast<std::size_t>(node.parent)]) + " m)";
    }
    if (level[i] != levels_[i]) {
      return "node " + std::to_string(i) + ": clearance level " + format_value(levels_[i]) +
             " != " + format_value(level[i]) + " recomputed along its path";
    }
    if (params_.metric == EdgeCostMetric::kArcLength) {
      // The effort-weighted length can never be shorter than the path.
      double chord = 0.0;
      for (std::size_t k = 1; k < edge.size(); ++k)
        chord += (edge[k].position() - edge[k - 1].position()).norm();
      if (node.edge_distance < chord - 1e-9) {
        return "edge of node " + std::to_string(i) + ": distance " +
               format_value(node.edge_distance) + " is shorter than its path " +
               format_value(chord);
      }
    }
    if (node.edge_traversability < 0.0)
      return "edge of node " + std::to_string(i) + " has a negative traversability";
    // The incremental sums of connect() against the reference integral.
    const double integral = params_.k_t * map::traversability_integral(*local_, edge);
    if (std::abs(node.edge_traversability - integral) > 1e-9 * (1.0 + integral)) {
      return "edge of node " + std::to_string(i) + ": traversability " +
             format_value(node.edge_traversability) + " != k_t T of its path " +
             format_value(integral);
    }
  }
  return std::nullopt;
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
