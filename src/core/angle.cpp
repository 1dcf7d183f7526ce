#include <cmath>

#include <clfnav/core/angle.hpp>

namespace clfnav {

double wrap_angle(double angle) noexcept {
  // Fast paths for the common cases: already wrapped, or one turn off.
  if (angle > -kPi && angle <= kPi) return angle;
  if (angle > kPi && angle <= 3.0 * kPi) {
    const double w = angle - kTwoPi;
    if (w > -kPi && w <= kPi) return w;
  } else if (angle <= -kPi && angle > -3.0 * kPi) {
    const double w = angle + kTwoPi;
    if (w > -kPi && w <= kPi) return w;
  }
  if (!std::isfinite(angle)) return angle;
  // std::remainder is exact and yields [-pi, pi]; the closed end moves to +pi.
  double wrapped = std::remainder(angle, kTwoPi);
  if (wrapped <= -kPi) wrapped += kTwoPi;
  if (wrapped > kPi) wrapped = kPi;
  return wrapped;
}

double angle_difference(double to, double from) noexcept {
  return wrap_angle(to - from);
}

}  // namespace clfnav
