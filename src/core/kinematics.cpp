#include <cmath>

#include <clfnav/core/angle.hpp>
#include <clfnav/core/kinematics.hpp>

namespace clfnav {

PoseRate pose_rate(const Pose2& pose_WB, const BodyCommand& command) noexcept {
  const Vec2 v_W = rotate({command.v_x, command.v_y}, pose_WB.theta);
  return {v_W.x, v_W.y, command.yaw_rate};
}

Pose2 integrate_constant_command(const Pose2& pose_WB, const BodyCommand& command,
                                 double duration) noexcept {
  // The displacement is the integral of R(theta0 + w s) v_B over [0, t],
  // which equals t * sinc(w t / 2) * R(theta0 + w t / 2) v_B; the sinc form
  // stays accurate when w t is tiny.
  const double half_turn = 0.5 * command.yaw_rate * duration;
  const double sinc = std::abs(half_turn) < 1e-4 ? 1.0 - half_turn * half_turn / 6.0
                                                 : std::sin(half_turn) / half_turn;
  const Vec2 step_W = rotate({command.v_x, command.v_y}, pose_WB.theta + half_turn);
  return {pose_WB.x + duration * sinc * step_W.x, pose_WB.y + duration * sinc * step_W.y,
          wrap_angle(pose_WB.theta + 2.0 * half_turn)};
}

}  // namespace clfnav
