#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <clfnav/reactive/safety.hpp>

namespace clfnav::reactive {

ValidationError SafetyParams::validate() const {
  return validate_fields(*this);
}

namespace {

/// A line n . u = d of the velocity plane (a constraint's or a limit's edge).
struct Line {
  Vec2 n;
  double d{0.0};
};

/// Lines of the plane: the box's four edges, and one per constraint (the
/// static barrier and the tracked objects').
using Lines = std::array<Line, 4 + 1 + 2 * kMaxTrackedObjects>;

/// The four edges of the box |u| <= box, then the lines a . u = b + shift of
/// (as many as fit of) the constraints; returns how many were written.
std::size_t edge_lines(std::span<const VelocityConstraint> cs, Vec2 box, double shift,
                       Lines& lines) noexcept {
  std::size_t n = 0;
  lines[n++] = {{1.0, 0.0}, box.x};
  lines[n++] = {{1.0, 0.0}, -box.x};
  lines[n++] = {{0.0, 1.0}, box.y};
  lines[n++] = {{0.0, 1.0}, -box.y};
  for (const VelocityConstraint& c : cs) {
    if (n == lines.size()) break;
    if (c.a.squared_norm() > 0.0) lines[n++] = {c.a, c.b + shift};
  }
  return n;
}

/// Where lines @p l and @p m cross (nothing when parallel).
std::optional<Vec2> crossing(const Line& l, const Line& m) noexcept {
  const double det = l.n.x * m.n.y - l.n.y * m.n.x;
  if (std::abs(det) < 1e-12) return std::nullopt;
  return Vec2{(l.d * m.n.y - l.n.y * m.d) / det, (l.n.x * m.d - l.d * m.n.x) / det};
}

bool in_box(Vec2 u, Vec2 box) noexcept {
  return u.is_finite() && std::abs(u.x) <= box.x + 1e-12 && std::abs(u.y) <= box.y + 1e-12;
}

}  // namespace

namespace {

/// The exact minimiser of (u - u0)^T W (u - u0) over the box |u| <= box that
/// meets every constraint (slack >= -1e-9), or nothing. The optimum of a
/// convex QP in the plane lies where 0, 1 or 2 of its constraints are active:
/// on a constraint's line (the line's minimiser of the objective) or at the
/// crossing of two lines; all are tried.
std::optional<Vec2> solve_qp(Vec2 u0, std::span<const VelocityConstraint> cs, Vec2 box,
                             double shift) noexcept {
  // W = diag(wx, wy); a zero limit pins that component (weight "infinite").
  const double wx = box.x > 0.0 ? 1.0 / (box.x * box.x) : 1e12;
  const double wy = box.y > 0.0 ? 1.0 / (box.y * box.y) : 1e12;
  const auto objective = [&](Vec2 u) {
    const Vec2 e = u - u0;
    return wx * e.x * e.x + wy * e.y * e.y;
  };
  const auto feasible = [&](Vec2 u) {
    if (!in_box(u, box)) return false;
    for (const VelocityConstraint& c : cs) {
      if (dot(c.a, u) - (c.b + shift) < -1e-9) return false;
    }
    return true;
  };
  Lines lines{};
  const std::size_t n = edge_lines(cs, box, shift, lines);
  std::optional<Vec2> best;
  double best_f = std::numeric_limits<double>::infinity();
  const auto consider = [&](Vec2 u) {
    if (!feasible(u)) return;
    const double f = objective(u);
    if (f < best_f) {
      best_f = f;
      best = u;
    }
  };
  consider(u0);
  for (std::size_t i = 0; i < n; ++i) {
    const Line& l = lines[i];
    const Vec2 wn{l.n.x / wx, l.n.y / wy};
    const double q = dot(l.n, wn);
    if (q > 0.0) consider(u0 + ((l.d - dot(l.n, u0)) / q) * wn);
    for (std::size_t j = i + 1; j < n; ++j) {
      if (const auto u = crossing(l, lines[j])) consider(*u);
    }
  }
  return best;
}

}  // namespace

FilteredVelocity filter_velocity(Vec2 u0, std::span<const VelocityConstraint> cs,
                                 Vec2 limits) noexcept {
  FilteredVelocity out;
  if (!u0.is_finite()) {
    out.changed = true;
    return out;  // a stop: nothing better is known of a non-finite command
  }
  const Vec2 box{std::max(0.0, limits.x), std::max(0.0, limits.y)};
  const Vec2 clamped{std::clamp(u0.x, -box.x, box.x), std::clamp(u0.y, -box.y, box.y)};
  out.velocity = clamped;
  out.changed = !(clamped == u0);
  const auto slack = [&](Vec2 u) {
    double s = std::numeric_limits<double>::infinity();
    for (const VelocityConstraint& c : cs) s = std::min(s, dot(c.a, u) - c.b);
    return s;
  };
  if (cs.empty() || slack(clamped) >= -1e-12) return out;
  out.changed = true;
  if (const auto u = solve_qp(clamped, cs, box, 0.0)) {
    out.velocity = *u;
    return out;
  }
  // Infeasible within the limits: the largest smallest slack s* among the
  // box's corners and the crossings of a constraint line with another line
  // (exact for one constraint: a linear function peaks at a corner), then
  // the least change among the points that reach it (the QP with every
  // constraint shifted by s*): ties, such as a wall along a body axis, keep
  // the other component of the command instead of a full-speed corner.
  out.feasible = false;
  double most = -std::numeric_limits<double>::infinity();
  const auto try_point = [&](Vec2 u) {
    if (in_box(u, box)) most = std::max(most, slack(u));
  };
  for (double sx : {-1.0, 1.0}) {
    for (double sy : {-1.0, 1.0}) try_point({sx * box.x, sy * box.y});
  }
  Lines lines{};
  const std::size_t n = edge_lines(cs, box, 0.0, lines);
  for (std::size_t i = 4; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      if (const auto u = crossing(lines[i], lines[j])) try_point(*u);
    }
  }
  if (const auto u = solve_qp(clamped, cs, box, most - 1e-9)) out.velocity = *u;
  return out;
}

std::optional<VelocityConstraint> clearance_constraint(const map::ClearanceGrid& grid,
                                                       const Pose2& pose, double footprint,
                                                       const SafetyParams& params) noexcept {
  const auto s = grid.sample(pose.position());
  if (!s) return std::nullopt;
  // The value is the distance to the nearest blocked cell centre at the
  // robot's position (interpolated between cell centres), and a blocked
  // square reaches half a diagonal beyond its centre (LocalMap::is_free's
  // rule). The cell's own value instead was blind to where in its cell the
  // robot stands: on 0.2 m maps, 10 cm either way (measured: a start 3 cm
  // off a wall, in the middle cell of a 0.6 m street, saw no barrier).
  const double floor =
      footprint + 0.5 * std::sqrt(2.0) * grid.geometry().resolution + params.barrier_margin;
  const double h = s->clearance - floor;
  if (h > params.barrier_influence) return std::nullopt;
  // Where the interpolated field is flat (between two equal centres, e.g.
  // the middle strip of a street an even number of cells wide, where h is
  // largest), no direction to go.
  if (s->gradient.norm() < 0.5) return std::nullopt;
  VelocityConstraint c;
  c.a = rotate(s->gradient, -pose.theta);  // grad h in the body frame
  c.b = -params.barrier_rate * h;
  return c;
}

std::size_t mover_constraints(const Pose2& pose, double now, const TrackedObject& o,
                              double footprint, const SafetyParams& params,
                              std::span<VelocityConstraint, 2> out, bool lookahead) noexcept {
  // Where the object is now: perception's position, carried on by its velocity.
  const double age = std::clamp(now - o.stamp, 0.0, 1.0);
  const Vec2 q = o.position + age * o.velocity;
  const Vec2 d = pose.position() - q;
  const double dist = d.norm();
  if (!std::isfinite(dist) || !o.velocity.is_finite() || !(dist > 1e-9)) return 0;
  const double safe = footprint + o.radius + params.mover_margin;
  const double h = dist - safe;
  if (h > params.mover_influence) return 0;
  const Vec2 n = (1.0 / dist) * d;
  std::size_t count = 0;
  out[count++] = {rotate(n, -pose.theta), dot(n, o.velocity) - params.mover_rate * h};
  // The look-ahead: the closest approach to a robot that stood still.
  const double v2 = o.velocity.squared_norm();
  if (!lookahead || !(params.mover_lookahead > 0.0) || !(v2 > 1e-6)) return count;
  const double tau = dot(d, o.velocity) / v2;
  if (!(tau > 0.05) || tau > params.mover_lookahead) return count;  // passed, or far off
  const Vec2 miss = d - tau * o.velocity;
  const double m = miss.norm();
  if (m >= safe) return count;  // it passes clear
  // The side to pass on: the one the robot is on, unless it is nearly
  // head-on (within track noise), then the mover's left (each keeps right).
  constexpr double kHeadOn = 0.1;  // [m]
  const Vec2 left = (1.0 / std::sqrt(v2)) * Vec2{-o.velocity.y, o.velocity.x};
  const Vec2 side = m > kHeadOn ? (1.0 / m) * miss : left;
  out[count++] = {rotate(side, -pose.theta), (safe - m) / tau};
  return count;
}

}  // namespace clfnav::reactive
