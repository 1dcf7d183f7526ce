#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <clfnav/reactive/safety.hpp>

namespace clfnav::reactive {

ValidationError SafetyParams::validate() const {
  if (auto e = require_in_range("SafetyParams.barrier_rate", barrier_rate, 1e-6, 100.0)) return e;
  if (auto e = require_in_range("SafetyParams.barrier_margin", barrier_margin, 0.0, 1.0)) return e;
  if (auto e = require_positive("SafetyParams.barrier_influence", barrier_influence)) return e;
  return std::nullopt;
}

namespace {

double dot(Vec2 a, Vec2 b) noexcept {
  return a.x * b.x + a.y * b.y;
}

/// A line n . u = d of the velocity plane (a constraint's or a limit's edge).
struct Line {
  Vec2 n;
  double d{0.0};
};

}  // namespace

FilteredVelocity filter_velocity(Vec2 u0, std::span<const VelocityConstraint> cs,
                                 Vec2 limits) noexcept {
  FilteredVelocity out;
  const Vec2 box{std::max(0.0, limits.x), std::max(0.0, limits.y)};
  u0 = {std::clamp(u0.x, -box.x, box.x), std::clamp(u0.y, -box.y, box.y)};
  out.velocity = u0;
  const auto slack = [&](Vec2 u) {
    double s = std::numeric_limits<double>::infinity();
    for (const VelocityConstraint& c : cs) s = std::min(s, dot(c.a, u) - c.b);
    return s;
  };
  constexpr double kTol = 1e-12;
  if (cs.empty() || slack(u0) >= -kTol) return out;
  // W = diag(wx, wy); a zero limit pins that component (weight "infinite").
  const double wx = box.x > 0.0 ? 1.0 / (box.x * box.x) : 1e12;
  const double wy = box.y > 0.0 ? 1.0 / (box.y * box.y) : 1e12;
  const auto objective = [&](Vec2 u) {
    const Vec2 e = u - u0;
    return wx * e.x * e.x + wy * e.y * e.y;
  };
  const auto in_box = [&](Vec2 u) {
    return std::abs(u.x) <= box.x + 1e-12 && std::abs(u.y) <= box.y + 1e-12;
  };
  // The optimum of a convex QP in the plane lies where 0, 1 or 2 of its
  // constraints are active: on a constraint's line (the line's minimiser of
  // the objective) or at the crossing of two lines. Try them all.
  std::array<Line, 4 + 8> lines{};
  std::size_t n = 0;
  lines[n++] = {{1.0, 0.0}, box.x};
  lines[n++] = {{1.0, 0.0}, -box.x};
  lines[n++] = {{0.0, 1.0}, box.y};
  lines[n++] = {{0.0, 1.0}, -box.y};
  for (const VelocityConstraint& c : cs) {
    if (n == lines.size()) break;  // at most 8 constraints are considered
    if (c.a.squared_norm() > 0.0) lines[n++] = {c.a, c.b};
  }
  double best = std::numeric_limits<double>::infinity();
  Vec2 best_u = u0;
  const auto consider = [&](Vec2 u) {
    if (!u.is_finite() || !in_box(u) || slack(u) < -1e-9) return;
    const double f = objective(u);
    if (f < best) {
      best = f;
      best_u = u;
    }
  };
  for (std::size_t i = 0; i < n; ++i) {
    // The minimiser of (u - u0)^T W (u - u0) on n . u = d: u0 + t W^-1 n.
    const Line& l = lines[i];
    const Vec2 wn{l.n.x / wx, l.n.y / wy};
    const double q = dot(l.n, wn);
    if (q > 0.0) consider(u0 + ((l.d - dot(l.n, u0)) / q) * wn);
    for (std::size_t j = i + 1; j < n; ++j) {
      const Line& m = lines[j];
      const double det = l.n.x * m.n.y - l.n.y * m.n.x;
      if (std::abs(det) < 1e-12) continue;
      consider({(l.d * m.n.y - l.n.y * m.d) / det, (l.n.x * m.d - l.d * m.n.x) / det});
    }
  }
  if (best < std::numeric_limits<double>::infinity()) {
    out.velocity = best_u;
    out.changed = true;
    return out;
  }
  // Infeasible within the limits: the box point with the largest smallest
  // slack among the corners and the crossings of two constraint lines (for
  // one constraint, the corner that moves along a fastest: exact).
  out.feasible = false;
  out.changed = true;
  double most = -std::numeric_limits<double>::infinity();
  const auto try_point = [&](Vec2 u) {
    if (!u.is_finite() || !in_box(u)) return;
    const double s = slack(u);
    if (s > most) {
      most = s;
      out.velocity = u;
    }
  };
  for (double sx : {-1.0, 1.0}) {
    for (double sy : {-1.0, 1.0}) try_point({sx * box.x, sy * box.y});
  }
  for (std::size_t i = 4; i < n; ++i) {
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      const Line& l = lines[i];
      const Line& m = lines[j];
      const double det = l.n.x * m.n.y - l.n.y * m.n.x;
      if (std::abs(det) < 1e-12) continue;
      try_point({(l.d * m.n.y - l.n.y * m.d) / det, (l.n.x * m.d - l.d * m.n.x) / det});
    }
  }
  return out;
}

std::optional<VelocityConstraint> clearance_constraint(const map::ClearanceGrid& grid,
                                                       const Pose2& pose, double footprint,
                                                       const SafetyParams& params) noexcept {
  const auto s = grid.sample(pose.position());
  if (!s) return std::nullopt;
  const double floor =
      footprint + 0.5 * std::sqrt(2.0) * grid.geometry().resolution + params.barrier_margin;
  const double h = s->clearance - floor;
  if (h > params.barrier_influence) return std::nullopt;
  // Inside a blocked cell the distance field is flat: no direction to go.
  if (s->gradient.norm() < 0.5) return std::nullopt;
  VelocityConstraint c;
  c.a = rotate(s->gradient, -pose.theta);  // grad h in the body frame
  c.b = -params.barrier_rate * h;
  return c;
}

}  // namespace clfnav::reactive
