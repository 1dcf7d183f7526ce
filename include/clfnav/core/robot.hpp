#pragma once
/// @file
/// Physical limits of the robot shared by the planner, the reactive loop and
/// the simulator.

#include <clfnav/core/validate.hpp>

namespace clfnav {

/// The robot's footprint and command limits.
struct RobotParams {
  double footprint_radius{0.2};   ///< [m] radius of the disc checked against obstacles, [0, 2].
  double max_forward_speed{0.7};  ///< [m/s] largest |v_x|, (0, 5].
  double max_lateral_speed{0.2};  ///< [m/s] largest |v_y|, (0, 5].
  double max_yaw_rate{0.5};       ///< [rad/s] largest |yaw_rate|, (0, 10].
  double turn_in_place_rate{
      0.35};  ///< [rad/s] yaw rate when turning in place (about 20 deg/s), (0, max_yaw_rate].
  /// [m/s] while it turns into the field of view at turn_in_place_rate, the
  /// robot walks straight at its target at this speed (a walking turn, so a
  /// corner needs no stop); 0: the paper's turn in place, [0, max_lateral_speed].
  double turn_walk_speed{0.2};

  /// Empty when valid; otherwise names the field and value.
  [[nodiscard]] ValidationError validate() const;
};

}  // namespace clfnav
