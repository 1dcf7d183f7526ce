#pragma once
/// @file
/// Physical limits of the robot shared by the planner, the reactive loop and
/// the simulator.

#include <clfnav/core/fields.hpp>
#include <clfnav/core/validate.hpp>

namespace clfnav {

/// The robot's footprint and command limits (fields() gives units, ranges and meanings).
struct RobotParams {
  double footprint_radius{0.2};
  double max_forward_speed{0.7};
  double max_lateral_speed{0.2};
  double max_yaw_rate{0.5};
  double turn_in_place_rate{0.35};  // about 20 deg/s
  /// While it turns into the field of view at turn_in_place_rate, the robot
  /// walks straight at its target at turn_walk_speed (a walking turn, so a
  /// corner needs no stop); 0: the paper's turn in place.
  double turn_walk_speed{0.2};

  static constexpr std::string_view kSection = "robot";
  template <class Self, class V>
  static void fields(Self& p, V&& v) {
    v.number("footprint_radius", p.footprint_radius, "m", closed(0, 2),
             "disc checked against obstacles");
    v.number("max_forward_speed", p.max_forward_speed, "m/s", open_closed(0, 5), "largest |v_x|");
    v.number("max_lateral_speed", p.max_lateral_speed, "m/s", open_closed(0, 5), "largest |v_y|");
    v.number("max_yaw_rate", p.max_yaw_rate, "rad/s", open_closed(0, 10), "largest |yaw rate|");
    v.number("turn_in_place_rate", p.turn_in_place_rate, "rad/s", open_closed(0, 10),
             "yaw rate of a turn into the field of view, at most max_yaw_rate");
    v.number("turn_walk_speed", p.turn_walk_speed, "m/s", closed(0, 5),
             "walking speed straight at the target during that turn (0: turn in place), at most "
             "max_lateral_speed");
  }

  /// Empty when valid; otherwise names the field and value.
  [[nodiscard]] ValidationError validate() const;
};

}  // namespace clfnav
