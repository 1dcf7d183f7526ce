// ClfRrtStar's Steer and the edges it makes (paper Sec. IV-B, the Extend and
// Steer of Algorithm 1): the CLF closed-loop rollout that stops once it cannot
// win, the edge cost c = d + k_t T (+ the clearance cost), ObstacleFree with
// the clearance ratchet (planner.hpp), and adding a node to the tree and the
// goal set.

#include <algorithm>
#include <cmath>
#include <limits>

#include <clfnav/core/angle.hpp>
#include <clfnav/map/segment.hpp>
#include <clfnav/planning/planner.hpp>

namespace clfnav::planning {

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

double ClfRrtStar::clearance_normal() const noexcept {
  if (local_ == nullptr) return 0.0;
  const double half_diagonal = 0.5 * std::sqrt(2.0) * local_->geometry().resolution;
  return robot_.footprint_radius + half_diagonal + params_.clearance_margin;
}

double ClfRrtStar::clearance_cost(Vec2 a, Vec2 b) const noexcept {
  if (local_ == nullptr || !(params_.clearance_cost > 0.0) || !(params_.clearance_preferred > 0.0))
    return 0.0;
  const double h = static_cast<double>(local_->clearance_at(b)) - clearance_normal();
  // Not capped at 1: within the margin (the edges that leave a tight start)
  // every centimetre of room gained still pays.
  const double shortfall = std::max(0.0, 1.0 - h / params_.clearance_preferred);
  return params_.clearance_cost * (b - a).norm() * shortfall;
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

bool ClfRrtStar::clear_of_movers(const clf::Rollout& r, double t0) const noexcept {
  if (!in_time()) return true;
  const double s0 = r.samples.front().t;
  for (std::size_t k = 0; k + 1 < r.samples.size(); ++k) {
    const double ta = t0 + (r.samples[k].t - s0);
    if (ta >= params_.mover_horizon) break;
    const double tb = t0 + (r.samples[k + 1].t - s0);
    const Pose2& pa = r.samples[k].pose;
    const Pose2& pb = r.samples[k + 1].pose;
    const Vec2 a = pa.position();
    const Vec2 b = pb.position();
    const double turn = std::abs(angle_difference(pb.theta, pa.theta));
    const double sagitta = 0.125 * (b - a).norm() * std::min(turn, kPi);
    for (std::size_t i = 0; i < movers_.size(); ++i) {
      const MovingObstacle& m = movers_[i];
      // Relative positions at both ends; both move linearly in between.
      const Vec2 ra = a - (m.position + ta * m.velocity);
      const Vec2 rb = b - (m.position + tb * m.velocity);
      const Vec2 d = rb - ra;
      const double len2 = d.squared_norm();
      const double u = len2 > 0.0 ? std::clamp(-(ra.x * d.x + ra.y * d.y) / len2, 0.0, 1.0) : 0.0;
      const double gap = (ra + u * d).norm();
      const double need = std::min(mover_requirement(i, tb) + sagitta, mover_floors_[i]);
      if (!(gap > need)) return false;
    }
  }
  return true;
}

double ClfRrtStar::standing_margin(Vec2 p, double t0, std::size_t i) const noexcept {
  if (!(params_.mover_horizon > 0.0) || t0 >= params_.mover_horizon)
    return std::numeric_limits<double>::infinity();
  // f(tau) = |p - q(tau)| - R(tau) changes at most |v| + growth per second:
  // sampled every dt, it stays above its samples less half a step of that in
  // between.
  constexpr double dt = 0.1;
  const MovingObstacle& m = movers_[i];
  const double slack = 0.5 * dt * (m.velocity.norm() + params_.mover_growth);
  const auto steps = static_cast<int>(std::ceil((params_.mover_horizon - t0) / dt));
  double margin = std::numeric_limits<double>::infinity();
  for (int k = 0; k <= steps; ++k) {
    const double tau = std::min(params_.mover_horizon, t0 + k * dt);
    margin =
        std::min(margin, (p - (m.position + tau * m.velocity)).norm() - mover_requirement(i, tau));
  }
  return margin - slack;
}

double ClfRrtStar::standing_margin(NodeId id) const noexcept {
  double margin = std::numeric_limits<double>::infinity();
  const Vec2 p = tree_.node(id).pose.position();
  const double t0 = times_[static_cast<std::size_t>(id)];
  for (std::size_t i = 0; i < movers_.size(); ++i)
    margin = std::min(margin, standing_margin(p, t0, i));
  return margin;
}

bool ClfRrtStar::safe_to_end(NodeId id) const noexcept {
  return standing_margin(id) > 0.0;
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
                                                             b.pose.position(), integrand) +
                   clearance_cost(a.pose.position(), b.pose.position());
  distance += d;
  traversability += t;
  return d + t;
}

bool ClfRrtStar::connect(const Start& start, Vec2 to, double max_length, Reach reach, Edge& out,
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
    double traversability{0.0};  // k_t T + clearance cost of the settled segments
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
  if (reach == Reach::kTarget && rollout_.end != clf::RolloutEnd::kReachedTarget) return false;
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
  out.time = start.time + (rollout_.samples.back().t - rollout_.samples.front().t);
  return collision_free(out.samples, out.level) && clear_of_movers(rollout_, start.time);
}

NodeId ClfRrtStar::insert(NodeId parent, Edge& edge) {
  const Vec2 p = edge.samples.back().position();
  const NodeId id = tree_.add_node(parent, edge.samples, edge.distance, edge.traversability,
                                   node_traversability(p));
  levels_.push_back(edge.level);
  commands_.push_back(edge.command);
  times_.push_back(edge.time);
  domains_.push_back(std::numeric_limits<double>::infinity());
  index_.insert(id, tree_.node(id).pose);
  if ((p - goal_).norm() <= params_.goal_tolerance) {
    goal_nodes_.push_back(id);
    consider_goal(id);
  }
  if ((p - goal_).norm() < (tree_.node(closest_node_).pose.position() - goal_).norm() &&
      safe_to_end(id))
    closest_node_ = id;
  return id;
}

}  // namespace clfnav::planning
