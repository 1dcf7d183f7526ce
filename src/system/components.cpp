#include <algorithm>
#include <cmath>
#include <limits>

#include <clfnav/system/components.hpp>
#include <clfnav/system/lockstep.hpp>

namespace clfnav::system {

std::vector<Vec2> mission_goals(const SimConfig& c) {
  std::vector<Vec2> goals = c.goals;
  if (c.return_to_start) goals.push_back(c.start.position());
  return goals;
}

std::optional<std::string> check_mission(const SimConfig& c, const TrueWorld& truth,
                                         const std::vector<Vec2>& goals) {
  const map::GridGeometry& tg = truth.geometry();
  const auto free_at = [&](Vec2 p) {
    return truth.clearance(p) > 0.0;
  };
  const auto where = [](Vec2 p) {
    // Appended piece by piece: g++ 12 -O3 warns (-Wrestrict) on "(" + std::string&&.
    std::string text("(");
    text += format_value(p.x);
    text += ", ";
    text += format_value(p.y);
    text += ")";
    return text;
  };
  if (!c.start.is_finite()) return "start pose is not finite";
  if (!tg.contains(c.start.position())) return "start lies outside the world";
  if (!free_at(c.start.position()))
    return "start " + where(c.start.position()) + " is in collision";
  if (goals.empty()) return "no goal";
  for (const Vec2& g : goals) {
    if (!g.is_finite()) return "a goal is not finite";
    if (!tg.contains(g)) return "goal " + where(g) + " lies outside the world";
    if (!free_at(g)) return "goal " + where(g) + " is in collision";
  }
  return std::nullopt;
}

// --- MissionProgress -------------------------------------------------------

MissionProgress::MissionProgress(std::vector<Vec2> goals, GoalKind kind, const SystemParams& rules)
    : goals_(std::move(goals)),
      checkpoints_(kind == GoalKind::kCheckpoint),
      tolerance_(checkpoints_ ? std::max(rules.goal_tolerance, rules.checkpoint_tolerance)
                              : rules.goal_tolerance),
      no_progress_time_(rules.no_progress_time),
      progress_distance_(rules.progress_distance),
      checkpoint_tolerance_(rules.checkpoint_tolerance),
      best_distance_(std::numeric_limits<double>::infinity()),
      no_plan_time_(rules.no_plan_time) {
  if (goals_.empty()) throw ParameterError("MissionProgress: no goal");
}

MissionProgress::Event MissionProgress::update(double t, Vec2 position) {
  if (index_ >= goals_.size()) return Event::kCompleted;
  if (!started_) {
    // The clocks start when the robot is first heard (a planner may wait for it).
    started_ = true;
    last_plan_ = std::max(last_plan_, t);
    last_progress_time_ = t;
  }
  if (t - last_plan_ > no_plan_time_) {
    no_plan_ = true;
    return Event::kFailed;
  }
  const double d = (position - goals_[index_]).norm();
  if (d <= tolerance_) {
    ++index_;
    best_distance_ = std::numeric_limits<double>::infinity();
    best_value_ = std::numeric_limits<double>::infinity();
    progress_value_ = best_value_;
    last_progress_time_ = t;
    return index_ == goals_.size() ? Event::kCompleted : Event::kGoalReached;
  }
  // Checkpoint missions walk corridors that may lead away from the next
  // checkpoint first: walking on counts as progress there.
  const bool walked =
      checkpoints_ &&
      (!progress_position_ || (position - *progress_position_).norm() > checkpoint_tolerance_);
  const bool closer = !use_field_ && d < best_distance_ - progress_distance_;
  if (closer || walked) {
    best_distance_ = std::min(best_distance_, d);
    last_progress_time_ = t;
    progress_position_ = position;
  } else if (t - last_progress_time_ > no_progress_time_) {
    return Event::kFailed;
  }
  return Event::kNone;
}

void MissionProgress::field_measure(double t, double value, std::uint64_t revision) noexcept {
  use_field_ = true;
  if (!started_ || !std::isfinite(value)) {
    revision_ = revision;
    return;
  }
  if (value < best_value_ - progress_distance_) {
    best_value_ = value;
    progress_value_ = value;
    last_progress_time_ = t;
  } else if (revision != revision_ && value > best_value_) {
    // The map showed something new that made the way longer: measure from
    // here. Exploring, the robot may learn faster than it walks (walls show
    // up along a way thought open): a way found progress_distance longer than
    // at the last progress is progress too, as a way that much shorter is.
    best_value_ = value;
    if (!(value <= progress_value_ + progress_distance_)) {
      progress_value_ = value;
      last_progress_time_ = t;
    }
  }
  revision_ = revision;
}

std::string MissionProgress::failure_reason(std::string_view last_status) const {
  const Vec2 g = current_goal();
  if (no_plan_) {
    return "no plan for " + format_value(no_plan_time_) + " s towards goal " +
           std::to_string(index_ + 1) + " (" + format_value(g.x) + ", " + format_value(g.y) +
           "); last planner status " + std::string(last_status);
  }
  return "no progress towards goal " + std::to_string(index_ + 1) + " (" + format_value(g.x) +
         ", " + format_value(g.y) + ") for " + format_value(no_progress_time_) +
         " s; last planner status " + std::string(last_status);
}

// --- metrics ---------------------------------------------------------------

CommandMetrics::CommandMetrics(double stop_speed, Vec2 final_goal)
    : stop_speed_(stop_speed), final_goal_(final_goal) {}

void CommandMetrics::add(double t, const reactive::ReactiveOutput& out, Vec2 position) {
  if (last_) {
    const BodyCommand& prev = last_->command;
    const double dvx = out.command.v_x - prev.v_x;
    const double dvy = out.command.v_y - prev.v_y;
    const double dw = out.command.yaw_rate - prev.yaw_rate;
    max_dvx_ = std::max(max_dvx_, std::abs(dvx));
    max_dvy_ = std::max(max_dvy_, std::abs(dvy));
    max_dw_ = std::max(max_dw_, std::abs(dw));
    const bool switched = out.target != last_->target &&
                          last_->behavior != reactive::Behavior::kStop &&
                          out.behavior != reactive::Behavior::kStop;
    if (switched) switch_jumps_.push_back(std::sqrt(dvx * dvx + dvy * dvy + dw * dw));
  }
  last_ = out;
  const double speed = out.command.speed();
  if (speed < stop_speed_ && (position - final_goal_).norm() > 1.0 && t > 1.0) slow_ = true;
  if (slow_ && speed > 2.0 * stop_speed_) {
    ++stop_and_go_;
    slow_ = false;
  }
}

void CommandMetrics::write(SimResult& r) const {
  r.max_abs_dvx = max_dvx_;
  r.max_abs_dvy = max_dvy_;
  r.max_abs_dyaw_rate = max_dw_;
  r.waypose_switch_jumps = switch_jumps_;
  r.stop_and_go_events = stop_and_go_;
}

TruthMetrics::TruthMetrics(Vec2 start)
    : previous_position_(start), min_clearance_(std::numeric_limits<double>::infinity()) {}

void TruthMetrics::add(Vec2 position, double clearance) {
  distance_ += (position - previous_position_).norm();
  previous_position_ = position;
  min_clearance_ = std::min(min_clearance_, clearance);
  if (clearance <= 0.0 && !in_collision_) ++collisions_;
  in_collision_ = clearance <= 0.0;
}

void TruthMetrics::write(SimResult& r) const {
  r.true_path_measured = true;
  r.distance_travelled = distance_;
  r.min_clearance = min_clearance_;
  r.collisions = collisions_;
}

TrueWorld::TrueWorld(const map::GridMap& world, const map::TerrainParams& terrain, double footprint)
    : geometry_(world.geometry()), footprint_(footprint) {
  // The layers it needs, straight into its own arrays (no copy of the world:
  // on a large world the pages weigh as much as the arithmetic).
  throw_if_invalid(terrain.validate());
  const std::size_t n = geometry_.cell_count();
  std::span<const float> obstacle;
  if (const auto id = world.find_layer(map::layers::kObstacle)) obstacle = world.layer(*id);
  elevation_.resize(n);
  std::vector<float> slope(n);
  std::vector<map::CellClass> classes(n);
  map::classify_terrain(geometry_, world.layer(world.layer_id(map::layers::kElevation)), obstacle,
                        terrain, elevation_, slope, classes);
  clearance_.resize(n);
  map::clearance_transform(geometry_, classes, clearance_);
  blocked_.resize(n);
  for (std::size_t i = 0; i < n; ++i) blocked_[i] = map::is_walkable(classes[i]) ? 0 : 1;
}

double TrueWorld::clearance(Vec2 p) const noexcept {
  return clearance(p, std::numeric_limits<double>::infinity());
}

double TrueWorld::clearance(Vec2 p, double below) const noexcept {
  const map::GridGeometry& g = geometry_;
  const auto cell = g.cell_at(p);
  if (!cell) return -std::numeric_limits<double>::infinity();
  const double h = g.resolution;
  const double diagonal = std::sqrt(2.0) * h;
  // c: between the centre of p's cell and the nearest blocked centre. The
  // nearest blocked square is at least c - diagonal from p, and its cell's
  // centre within c + diagonal of p.
  const double c = static_cast<double>(clearance_[g.linear(*cell)]);
  const double reach = footprint_ + kExactReach;
  if (!(c - diagonal <= reach) || c - diagonal - footprint_ >= below)
    return c - diagonal - footprint_;
  const int k = static_cast<int>(std::ceil((c + diagonal) / h));
  double best = std::numeric_limits<double>::infinity();
  for (int dy = -k; dy <= k; ++dy) {
    for (int dx = -k; dx <= k; ++dx) {
      const map::CellIndex q{cell->x + dx, cell->y + dy};
      if (!g.contains(q) || blocked_[g.linear(q)] == 0) continue;
      const double x0 = g.origin.x + q.x * h;
      const double y0 = g.origin.y + q.y * h;
      const double ex = std::max({x0 - p.x, 0.0, p.x - (x0 + h)});
      const double ey = std::max({y0 - p.y, 0.0, p.y - (y0 + h)});
      best = std::min(best, std::hypot(ex, ey));
    }
  }
  return best - footprint_;
}

double TrueWorld::elevation(Vec2 p) const noexcept {
  const auto cell = geometry_.cell_at(p);
  if (!cell) return std::numeric_limits<double>::quiet_NaN();
  return static_cast<double>(elevation_[geometry_.linear(*cell)]);
}

}  // namespace clfnav::system
