#pragma once
/// @file
/// Angle helpers. Every angle in clfnav is in radians, counter-clockwise
/// positive (REP-103), and a heading is wrapped to the half-open interval
/// (-pi, pi].

#include <numbers>

namespace clfnav {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kTwoPi = 2.0 * std::numbers::pi;

/// Wraps @p angle [rad] to (-pi, pi]. Non-finite input is returned unchanged
/// (NaN stays NaN) so that callers can detect it.
[[nodiscard]] double wrap_angle(double angle) noexcept;

/// The signed smallest rotation from @p from to @p to, wrapped to (-pi, pi].
[[nodiscard]] double angle_difference(double to, double from) noexcept;

/// Converts degrees to radians.
[[nodiscard]] constexpr double deg_to_rad(double degrees) noexcept {
  return degrees * kPi / 180.0;
}

/// Converts radians to degrees.
[[nodiscard]] constexpr double rad_to_deg(double radians) noexcept {
  return radians * 180.0 / kPi;
}

}  // namespace clfnav
