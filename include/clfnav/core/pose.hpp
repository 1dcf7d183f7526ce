#pragma once
/// @file
/// Planar geometry types in REP-103 conventions: x forward, y left, yaw
/// counter-clockwise positive, SI units (metres, radians).

#include <cmath>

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

}  // namespace clfnav
