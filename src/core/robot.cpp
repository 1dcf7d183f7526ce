#include <clfnav/core/robot.hpp>

namespace clfnav {

ValidationError RobotParams::validate() const {
  if (auto e = validate_fields(*this)) return e;
  if (turn_in_place_rate > max_yaw_rate) {
    return range_error(kSection, "turn_in_place_rate", turn_in_place_rate,
                       open_closed(0, max_yaw_rate));
  }
  if (turn_walk_speed > max_lateral_speed)
    return range_error(kSection, "turn_walk_speed", turn_walk_speed, closed(0, max_lateral_speed));
  return std::nullopt;
}

}  // namespace clfnav
