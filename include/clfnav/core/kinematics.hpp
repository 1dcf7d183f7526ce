#pragma once
/// @file
/// World-frame kinematics of an omnidirectional robot under a body-frame
/// command: xdot_W = R(theta) v_B, thetadot = yaw_rate.

#include <clfnav/core/command.hpp>
#include <clfnav/core/pose.hpp>

namespace clfnav {

/// Time derivative of a pose under a body-frame command.
struct PoseRate {
  double x_dot{0.0};      ///< [m/s] world frame.
  double y_dot{0.0};      ///< [m/s] world frame.
  double theta_dot{0.0};  ///< [rad/s].
};

/// The world-frame rate of @p pose_WB when the robot executes @p command.
[[nodiscard]] PoseRate pose_rate(const Pose2& pose_WB, const BodyCommand& command) noexcept;

/// Integrates a constant body-frame command exactly for @p duration [s]: the
/// robot moves on a circular arc (or a line when yaw_rate is zero). The
/// result's heading is wrapped to (-pi, pi].
[[nodiscard]] Pose2 integrate_constant_command(const Pose2& pose_WB, const BodyCommand& command,
                                               double duration) noexcept;

}  // namespace clfnav
