#include <clfnav/core/robot.hpp>

namespace clfnav {

ValidationError RobotParams::validate() const {
  if (auto e = require_in_range("RobotParams.footprint_radius", footprint_radius, 0.0, 2.0))
    return e;
  if (auto e = require_in_range("RobotParams.max_forward_speed", max_forward_speed, 1e-6, 5.0))
    return e;
  if (auto e = require_in_range("RobotParams.max_lateral_speed", max_lateral_speed, 1e-6, 5.0))
    return e;
  if (auto e = require_in_range("RobotParams.max_yaw_rate", max_yaw_rate, 1e-6, 10.0)) return e;
  if (auto e = require_in_range("RobotParams.turn_in_place_rate", turn_in_place_rate, 1e-6,
                                max_yaw_rate)) {
    return e;
  }
  if (auto e = require_in_range("RobotParams.turn_walk_speed", turn_walk_speed, 0.0,
                                max_lateral_speed)) {
    return e;
  }
  return std::nullopt;
}

}  // namespace clfnav
