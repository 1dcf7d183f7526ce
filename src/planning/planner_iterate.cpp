// One iteration of ClfRrtStar (paper Sec. IV, Algorithm 1): Sample (goal bias,
// Gaussian around the best path, route, sector, uniform), Nearest with the
// dynamic domain, Extend(kappa), ChooseParent (Algorithm 2) over the near-to
// set, and the near-from set handed to ReWire (Algorithm 3, planner_rewire.cpp).

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include <clfnav/planning/planner.hpp>

namespace clfnav::planning {

namespace {

/// A necessary condition for ell(pose -> target) <= L that needs no
/// trigonometric call, read from cos(delta) = heading . (target - position) / r:
/// ell = (r^2 + gamma^2 sin^2(beta delta)) / 2 <= L needs sin^2(beta delta)
/// <= 2 L / gamma^2, which puts delta within a = asin(sqrt(2 L) / gamma) / beta
/// of a zero k pi / beta of sin(beta delta); |delta| in [c - a, c + a] is
/// cos(delta) in [cos(c + a), cos(c - a)]. Widened by 1e-6 rad (rounding), it
/// only skips nodes the exact test would refuse: the tree is the same.
class HeadingWindows {
 public:
  HeadingWindows(double L, const clf::ClfParams& clf) {
    const double q = 2.0 * L / (clf.gamma * clf.gamma);
    if (!(q < 1.0) || !(clf.beta > 0.0)) return;  // every heading may pass
    const double a = std::asin(std::sqrt(q)) / clf.beta + 1e-6;
    for (int k = 0; k * kPi / clf.beta - a <= kPi; ++k) {
      if (static_cast<std::size_t>(k) == windows_.size()) return;  // too many: no filter
      const double c = k * kPi / clf.beta;
      windows_[static_cast<std::size_t>(k)] = {std::cos(std::min(c + a, kPi)) - 1e-12,
                                               std::cos(std::max(c - a, 0.0)) + 1e-12};
      count_ = static_cast<std::size_t>(k) + 1;
    }
    active_ = true;
  }
  /// False only when a pose with unit heading @p heading at @p from cannot
  /// be within ell L of @p to.
  [[nodiscard]] bool may_pass(Vec2 heading, Vec2 from, Vec2 to) const noexcept {
    if (!active_) return true;
    const Vec2 d = to - from;
    const double r = d.norm();
    if (!(r > 1e-9)) return true;
    const double c = (heading.x * d.x + heading.y * d.y) / r;
    for (std::size_t i = 0; i < count_; ++i)
      if (c >= windows_[i].first && c <= windows_[i].second) return true;
    return false;
  }

 private:
  std::array<std::pair<double, double>, 16> windows_{};
  std::size_t count_{0};
  bool active_{false};
};

}  // namespace

std::optional<double> ClfRrtStar::informed_bound() const noexcept {
  if (!params_.informed_sampling || best_goal_node_ == kNoNode ||
      params_.metric != EdgeCostMetric::kArcLength)
    return std::nullopt;
  const double c = tree_.node(best_goal_node_).cost + params_.goal_tolerance;
  if (!std::isfinite(c)) return std::nullopt;
  return c;
}

std::optional<Vec2> ClfRrtStar::informed_sample(double c) {
  // The ellipse with foci root and goal and major axis c: a path that reaches
  // the goal disc at cost below the best passes only points x with
  // |x - root| + |x - goal| <= cost + goal_tolerance (a cost is at least the
  // length walked). Uniform in it: a uniform point of the unit disc, scaled
  // by the half axes and turned to the foci's bearing.
  const Vec2 root = tree_.node(0).pose.position();
  const Vec2 d = goal_ - root;
  const double focal = d.norm();
  if (!(c > focal)) return std::nullopt;
  const double a = 0.5 * c;
  const double b = 0.5 * std::sqrt(c * c - focal * focal);
  const Vec2 axis = focal > 1e-9 ? (1.0 / focal) * d : Vec2{1.0, 0.0};
  const Vec2 center = root + 0.5 * d;
  const map::GridGeometry& g = local_->geometry();
  for (int draw = 0; draw < 16; ++draw) {
    const double r = std::sqrt(rng_.uniform01());
    const double phi = rng_.uniform(-kPi, kPi);
    const double x = a * r * std::cos(phi);
    const double y = b * r * std::sin(phi);
    const Vec2 q = center + Vec2{axis.x * x - axis.y * y, axis.y * x + axis.x * y};
    if (g.contains(q)) return q;
  }
  return std::nullopt;
}

Vec2 ClfRrtStar::sample() {
  const map::GridGeometry& g = local_->geometry();
  const Vec2 root = tree_.node(0).pose.position();
  // Once a path exists, a sample on no cheaper path is drawn again from the
  // informed set (when it has points in the map).
  const auto informed_or = [&](Vec2 q) {
    const std::optional<double> bound = informed_bound();
    if (!bound || (q - root).norm() + (q - goal_).norm() <= *bound) return q;
    return informed_sample(*bound).value_or(q);
  };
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
    p = informed_or(p);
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
    p = informed_or(p);
  } else if (u < params_.goal_bias + params_.gaussian_probability + params_.route_probability +
                     params_.sector_probability + params_.mover_probability &&
             in_time()) {
    // Beside a moving obstacle's predicted way, where the robot may stand
    // aside until the horizon: at a random time, on a random side, at least
    // the distance it needs then.
    const std::size_t i = rng_.uniform_index(movers_.size());
    const MovingObstacle& m = movers_[i];
    const double tau = rng_.uniform(0.0, params_.mover_horizon);
    const double speed = m.velocity.norm();
    const Vec2 along = speed > 1e-6 ? (1.0 / speed) * m.velocity : Vec2{1.0, 0.0};
    // mover_side_probability (three in four) on the side committed to
    // (PlannerParams::mover_side_cost), else on the root's side of its way
    // (stepping aside), the rest on the far side (passing behind it).
    const Vec2 rel = root - m.position;
    const double root_side = sides_committed_ && committed_sides_[i] != 0
                                 ? 0.5 * committed_sides_[i]
                                 : (along.x * rel.y - along.y * rel.x >= 0.0 ? 0.5 : -0.5);
    const double angle =
        speed > 1e-6
            ? (rng_.uniform01() < params_.mover_side_probability ? root_side : -root_side) * kPi
            : rng_.uniform(-kPi, kPi);
    const Vec2 side{std::cos(angle) * along.x - std::sin(angle) * along.y,
                    std::sin(angle) * along.x + std::cos(angle) * along.y};
    const double offset = mover_requirement(i, params_.mover_horizon) +
                          std::abs(rng_.normal(0.0, params_.gaussian_sigma));
    p = m.position + tau * m.velocity + offset * side;
  } else {
    p = {rng_.uniform(g.origin.x, g.origin.x + g.size_x()),
         rng_.uniform(g.origin.y, g.origin.y + g.size_y())};
    p = informed_or(p);
  }
  const double eps = 1e-6;
  return {std::clamp(p.x, g.origin.x + eps, g.origin.x + g.size_x() - eps),
          std::clamp(p.y, g.origin.y + eps, g.origin.y + g.size_y() - eps)};
}

void ClfRrtStar::iterate() {
  if (tree_.size() >= params_.max_nodes) return;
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
    nearest = index_.nearest(target, [&](NodeId id) {
      return anchored_ && id == 0 ? std::numeric_limits<double>::infinity()
                                  : distance(tree_.node(id).pose, target);
    });
    if (nearest == kNoNode || (anchored_ && nearest == 0)) return;
    if ((target - tree_.node(nearest).pose.position()).norm() <=
        domains_[static_cast<std::size_t>(nearest)])
      break;
    ++stats_.samples_outside_domain;
  }
  // Extend(kappa).
  if (!connect(start_of(nearest), target, params_.kappa, Reach::kUpToLength, edge_a_)) {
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
  // Nodes the exact test would refuse are skipped from the index alone.
  const HeadingWindows windows = params_.fov_penalty > 0.0
                                     ? HeadingWindows(std::numeric_limits<double>::infinity(), clf_)
                                     : HeadingWindows(L, clf_);
  // ChooseParent (Algorithm 2) over the near-to set, best lower bound first
  // (sorted by bound and id: the order the index gives them in does not matter).
  candidates_.clear();
  index_.within_any_order(p_new, search, [&](const IndexedNode& e) {
    const NodeId id = e.id;
    if (id == nearest || (anchored_ && id == 0)) return;
    if (!windows.may_pass(e.heading, e.position, p_new)) return;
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
    if (!connect(start_of(id), p_new, params_.max_steer_length, Reach::kTarget, edge_b_,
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
  const Vec2 heading_new{std::cos(pose_new.theta), std::sin(pose_new.theta)};
  index_.within(
      p_new, search,
      [&](const IndexedNode& e) { return windows.may_pass(heading_new, p_new, e.position); },
      [&](const IndexedNode& e) {
        const NodeId id = e.id;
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

}  // namespace clfnav::planning
