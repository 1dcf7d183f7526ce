#pragma once
/// @file
/// Planar geometry types in REP-103 conventions: x forward, y left, yaw
/// counter-clockwise positive, SI units (metres, radians).

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>

namespace clfnav {

/// A 2D vector or position [m] (or a velocity [m/s]); the frame is named by
/// the variable (`p_W` world, `v_B` body).
struct Vec2 {
  double x{0.0};
  double y{0.0};

  friend constexpr Vec2 operator+(Vec2 a, Vec2 b) noexcept { return {a.x + b.x, a.y + b.y}; }
  friend constexpr Vec2 operator-(Vec2 a, Vec2 b) noexcept { return {a.x - b.x, a.y - b.y}; }
  friend constexpr Vec2 operator*(double s, Vec2 a) noexcept { return {s * a.x, s * a.y}; }
  friend constexpr bool operator==(Vec2 a, Vec2 b) noexcept = default;
  /// Euclidean length (sqrt(x^2 + y^2): fast, and exact enough for
  /// coordinates below 1e150 m; std::hypot guards overflow at 10x the cost).
  [[nodiscard]] double norm() const noexcept { return std::sqrt(x * x + y * y); }
  [[nodiscard]] constexpr double squared_norm() const noexcept { return x * x + y * y; }
  [[nodiscard]] bool is_finite() const noexcept { return std::isfinite(x) && std::isfinite(y); }
};

/// The dot product a . b.
[[nodiscard]] constexpr double dot(Vec2 a, Vec2 b) noexcept {
  return a.x * b.x + a.y * b.y;
}

/// Rotates @p v by @p angle [rad] counter-clockwise.
[[nodiscard]] inline Vec2 rotate(Vec2 v, double angle) noexcept {
  const double c = std::cos(angle);
  const double s = std::sin(angle);
  return {c * v.x - s * v.y, s * v.x + c * v.y};
}

/// A planar pose of the body frame B in the world frame W: position [m] and
/// heading theta [rad] (yaw, counter-clockwise from the world x axis).
struct Pose2 {
  double x{0.0};
  double y{0.0};
  double theta{0.0};

  [[nodiscard]] constexpr Vec2 position() const noexcept { return {x, y}; }
  [[nodiscard]] bool is_finite() const noexcept {
    return std::isfinite(x) && std::isfinite(y) && std::isfinite(theta);
  }
  friend constexpr bool operator==(const Pose2& a, const Pose2& b) noexcept = default;
};

/// Expresses the world point @p p_W in the body frame of @p pose_WB.
[[nodiscard]] inline Vec2 to_body(const Pose2& pose_WB, Vec2 p_W) noexcept {
  return rotate(p_W - pose_WB.position(), -pose_WB.theta);
}

/// Expresses the body point @p p_B of @p pose_WB in the world frame.
[[nodiscard]] inline Vec2 to_world(const Pose2& pose_WB, Vec2 p_B) noexcept {
  return pose_WB.position() + rotate(p_B, pose_WB.theta);
}

/// [m] distance from @p p to the segment from @p a to @p b.
[[nodiscard]] inline double distance_to_segment(Vec2 p, Vec2 a, Vec2 b) noexcept {
  const Vec2 d = b - a;
  const double l2 = d.squared_norm();
  const double t =
      l2 > 0.0 ? std::clamp(((p.x - a.x) * d.x + (p.y - a.y) * d.y) / l2, 0.0, 1.0) : 0.0;
  return (p - (a + t * d)).norm();
}

/// [m] distance from @p p to the polyline through the positions of @p path
/// (+inf for an empty path).
[[nodiscard]] inline double distance_to_path(std::span<const Pose2> path, Vec2 p) noexcept {
  if (path.empty()) return std::numeric_limits<double>::infinity();
  double best = (p - path.front().position()).norm();
  for (std::size_t i = 1; i < path.size(); ++i)
    best = std::min(best, distance_to_segment(p, path[i - 1].position(), path[i].position()));
  return best;
}

}  // namespace clfnav
