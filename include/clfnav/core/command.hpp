#pragma once
/// @file
/// The velocity command every part of clfnav exchanges with a gait
/// controller: a body-frame twist in REP-103 conventions.

#include <cmath>

namespace clfnav {

/// Body-frame velocity command of an omnidirectional robot.
struct BodyCommand {
  double v_x{0.0};       ///< [m/s] forward velocity in the body frame.
  double v_y{0.0};       ///< [m/s] leftward velocity in the body frame.
  double yaw_rate{0.0};  ///< [rad/s] heading rate, counter-clockwise positive (REP-103).

  [[nodiscard]] bool is_finite() const noexcept {
    return std::isfinite(v_x) && std::isfinite(v_y) && std::isfinite(yaw_rate);
  }
  [[nodiscard]] double speed() const noexcept { return std::sqrt(v_x * v_x + v_y * v_y); }
  friend constexpr bool operator==(const BodyCommand&, const BodyCommand&) noexcept = default;
};

}  // namespace clfnav
