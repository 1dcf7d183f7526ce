#include <clfnav/core/angle.hpp>

#include <cmath>

namespace clfnav {

double wrap_angle(double angle) noexcept {
  if (!std::isfinite(angle)) return angle;
  // std::remainder is exact and yields [-pi, pi]; the closed end moves to +pi.
  double wrapped = std::remainder(angle, kTwoPi);
  if (wrapped <= -kPi) wrapped += kTwoPi;
  if (wrapped > kPi) wrapped = kPi;
  return wrapped;
}

double angle_difference(double to, double from) noexcept { return wrap_angle(to - from); }

}  // namespace clfnav
