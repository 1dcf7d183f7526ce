#include <algorithm>
#include <cmath>
#include <limits>

#include <clfnav/core/validate.hpp>
#include <clfnav/map/terrain.hpp>
#include <clfnav/system/global_layer.hpp>

namespace clfnav::system {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}  // namespace

ValidationError GlobalParams::validate() const {
  return validate_fields(*this);
}

global::FieldParams GlobalParams::field_params(double footprint, double margin,
                                               double k_s) const noexcept {
  global::FieldParams f;
  f.footprint = footprint;
  f.margin = margin;
  f.margin_penalty = margin_penalty;
  f.unknown_penalty = unknown_penalty;
  f.k_traversability = k_traversability;
  f.k_s = k_s;
  return f;
}

namespace {
global::MapMemory make_memory(const GlobalParams& p, const map::GridMap& world,
                              const map::TerrainParams& terrain, double footprint) {
  const map::GridGeometry& g = world.geometry();
  // A memory cell can reach up to one cell farther than the obstacles it stands
  // for: no coarser than half the footprint radius, so that a small robot's
  // passages stay open.
  const double target = footprint > 0.0 ? std::min(p.resolution, 0.5 * footprint) : p.resolution;
  global::MapMemory memory(g, global::MapMemory::factor_for(g, target));
  if (p.prior_map) {
    map::GridMap prior = world;
    map::compute_derived_layers(prior, terrain);
    memory.seed_from_prior(prior);
  }
  return memory;
}
/// @p f with the coarsening of @p memory over @p world.
global::FieldParams coarsened(global::FieldParams f, const global::MapMemory& memory,
                              const map::GridGeometry& world) {
  f.coarsening = std::min(1.0, (memory.factor() - 1) * world.resolution);
  return f;
}
}  // namespace

GlobalLayer::GlobalLayer(const GlobalParams& params, const map::GridMap& world,
                         const map::TerrainParams& terrain, double footprint,
                         double planner_clearance)
    : params_((throw_if_invalid(params.validate()), params)),
      footprint_(footprint),
      planner_clearance_(planner_clearance),
      memory_(make_memory(params, world, terrain, footprint)),
      field_(coarsened(
          params.field_params(footprint, std::max(0.0, planner_clearance - footprint), terrain.k_s),
          memory_, world.geometry())) {}

void GlobalLayer::update(const map::LocalMap& local, const Pose2& pose, Vec2 goal, double slack) {
  const std::vector<std::uint32_t> changed = memory_.update(local, params_.map_border);
  focus_pose_ = pose;
  focus_slack_ = slack;
  if (!field_goal_set_ || (field_.goal() - goal).norm() > 1e-9) {
    field_.compute(memory_, goal);
    field_goal_set_ = true;
    unrepaired_.clear();
    last_choice_.reset();
  } else {
    unrepaired_.insert(unrepaired_.end(), changed.begin(), changed.end());
  }
}

void GlobalLayer::repair_now() {
  // The goal choice reads values around the robot (value_near's disc) up to
  // its own value plus the slack: settle that much, leave the rest pending.
  field_.set_focus(focus_pose_.position(), planner_clearance_ + field_.geometry().resolution,
                   focus_slack_);
  (void)field_.repair(memory_, unrepaired_);
  unrepaired_.clear();
}

std::optional<mission::Subgoal> GlobalLayer::choose(const map::LocalMap& local, const Pose2& pose,
                                                    Vec2 goal, const mission::SubgoalParams& params,
                                                    std::optional<Vec2> previous, double t) {
  if (backout_) return mission::Subgoal{*backout_, false, {}};
  const Vec2 p = pose.position();
  if (last_choice_ && std::isfinite(t) && t - last_choice_t_ < params_.replan_period) {
    const mission::Subgoal& last = *last_choice_;
    const bool goal_in_view = local.geometry().contains(goal);
    const bool usable = last.is_final ? goal_in_view
                                      : !goal_in_view && local.is_free(last.goal, footprint_) &&
                                            (last.goal - p).norm() > 0.5 * params.radius;
    if (usable) return mission::Subgoal{last.goal, last.is_final, {}};
  }
  repair_now();
  come_.compute(field_, p, local.geometry());
  auto sub = find_subgoal_on_field(local, pose, goal, footprint_, planner_clearance_, params,
                                   field_, come_, previous);
  last_choice_ = sub;
  last_choice_t_ = std::isfinite(t) ? t : 0.0;
  if (!std::isfinite(t)) last_choice_.reset();
  return sub;
}

std::vector<Vec2> GlobalLayer::route(const map::LocalMap& local, Vec2 p) const {
  const map::GridGeometry& lg = local.geometry();
  // The way leaves a square of n cells after at most 4n steps of 8-neighbours
  // (it never revisits a cell); the bound only caps the work.
  const auto n = static_cast<std::size_t>(lg.size_x() / field_.geometry().resolution) + 1;
  std::vector<Vec2> path = field_.path_from(p, 4 * n);
  const auto out = std::find_if(path.begin(), path.end(), [&](Vec2 q) { return !lg.contains(q); });
  path.erase(out, path.end());
  return path;
}

double GlobalLayer::value_near(Vec2 p) const noexcept {
  const map::GridGeometry& g = field_.geometry();
  if (!field_.valid() || !p.is_finite()) return kInf;
  const double reach = planner_clearance_ + g.resolution;
  const int k = static_cast<int>(std::ceil(reach / g.resolution));
  const map::CellIndex c = g.cell_of(p);
  double best = kInf;
  for (int dy = -k; dy <= k; ++dy) {
    for (int dx = -k; dx <= k; ++dx) {
      const map::CellIndex q{c.x + dx, c.y + dy};
      if (!g.contains(q)) continue;
      const double d = (g.center(q) - p).norm();
      if (d > reach) continue;
      best = std::min(best, field_.values()[g.linear(q)] + d);
    }
  }
  return best;
}

void GlobalLayer::goal_reached() noexcept {
  monitoring_ = false;
  recoveries_this_goal_ = 0;
  backout_.reset();
}

void GlobalLayer::end_recovery(double t) noexcept {
  if (!active_) return;
  RecoveryRecord& r = recoveries_[*active_];
  r.duration = std::max(0.0, t - r.t);
  active_.reset();
}

void GlobalLayer::watch(double t, const map::LocalMap& local, const Pose2& pose,
                        planning::PlanStatus status, Vec2 planner_goal, bool have_plan) {
  const Vec2 p = pose.position();
  if (breadcrumbs_.empty() || (breadcrumbs_.back() - p).norm() >= params_.breadcrumb_spacing) {
    breadcrumbs_.push_back(p);
    while (static_cast<double>(breadcrumbs_.size()) * params_.breadcrumb_spacing >
           params_.breadcrumb_length)
      breadcrumbs_.pop_front();
  }
  if (backout_ && ((*backout_ - p).norm() < 0.5 || t > backout_until_)) backout_.reset();
  const double v = value_near(p);
  if (!monitoring_) {
    monitoring_ = true;
    best_value_ = v;
    best_time_ = t;
    best_position_ = p;
    seen_revision_ = field_.revision();
    end_recovery(t);  // a recovery still open when the mission goal was reached ends now
    return;
  }
  if (v < best_value_ - params_.recovery_progress) {
    best_value_ = v;
    best_time_ = t;
    best_position_ = p;
    end_recovery(t);
  } else if (field_.revision() != seen_revision_ && v > best_value_) {
    // The map showed something new that made the way longer: measure from here.
    best_value_ = v;
  }
  seen_revision_ = field_.revision();
  if ((p - best_position_).norm() > params_.recovery_radius) {
    // Walking somewhere (a detour, exploring) is not being stuck.
    best_position_ = p;
    best_time_ = t;
  }
  if (t - best_time_ >= params_.recovery_time && recoveries_this_goal_ < params_.max_recoveries) {
    start_recovery(t, local, pose, status, planner_goal, have_plan);
    best_time_ = t;
    best_position_ = p;
    best_value_ = value_near(p);
    seen_revision_ = field_.revision();
  }
}

void GlobalLayer::start_recovery(double t, const map::LocalMap& local, const Pose2& pose,
                                 planning::PlanStatus status, Vec2 planner_goal, bool have_plan) {
  end_recovery(t);
  ++recoveries_this_goal_;
  const Vec2 p = pose.position();
  RecoveryRecord r;
  r.t = t;
  r.position = p;
  // What blocks: the first point of the field's route, inside the local map
  // and beyond the robot's own footprint band, where the local planner cannot pass.
  const double half_diagonal = 0.5 * std::sqrt(2.0) * local.geometry().resolution;
  std::optional<Vec2> narrow;
  for (const Vec2& q : field_.path_from(p)) {
    if (!local.geometry().contains(q)) break;
    if ((q - p).norm() < footprint_ + params_.mark_radius) continue;  // the robot's own spot
    if (!(static_cast<double>(local.clearance_at(q)) > planner_clearance_ + half_diagonal)) {
      narrow = q;
      break;
    }
  }
  const bool reached = status == planning::PlanStatus::kExact;
  if (narrow) {
    r.marked = *narrow;
    r.reason = "narrow passage";
  } else {
    r.marked = planner_goal;
    r.reason = reached ? "no progress" : "unreachable sub-goal";
  }
  // Nothing is marked when the planner reaches its goal (the way is open; the
  // robot is slow, or the choice flips: it is made anew), nor the mission goal
  // itself (a goal the planner cannot reach from here may be reachable from elsewhere).
  r.marks = !reached || narrow;
  r.marks = r.marks && (r.marked - field_.goal()).norm() > params_.mark_radius + footprint_;
  if (r.marks) {
    const std::vector<std::uint32_t> marked = memory_.mark_blocked(r.marked, params_.mark_radius);
    unrepaired_.insert(unrepaired_.end(), marked.begin(), marked.end());
  }
  repair_now();
  if (!std::isfinite(value_near(p))) {
    // The marks closed every way: they were wrong, forget them.
    const std::vector<std::uint32_t> cleared = memory_.clear_marks();
    unrepaired_.insert(unrepaired_.end(), cleared.begin(), cleared.end());
    repair_now();
  }
  last_choice_.reset();  // choose anew on the repaired field
  if (!have_plan || !reached) {
    // Back out: the walked path, backout_distance back, where it is free.
    double along = 0.0;
    for (std::size_t i = breadcrumbs_.size(); i-- > 1;) {
      along += (breadcrumbs_[i] - breadcrumbs_[i - 1]).norm();
      const Vec2 q = breadcrumbs_[i - 1];
      if (along >= params_.backout_distance && local.is_free(q, footprint_)) {
        backout_ = q;
        backout_until_ = t + params_.backout_timeout;
        r.backed_out = true;
        break;
      }
    }
  }
  active_ = recoveries_.size();
  recoveries_.push_back(std::move(r));
}

}  // namespace clfnav::system
