#pragma once
// What clfnav's two ROS nodes (node.cpp, sim_node.cpp) share: the scenario
// keys from the parameter server, occupancy grids and yaw <-> quaternion
// (C++17, ROS types).
#include <string>
#include <utility>
#include <vector>

#include <geometry_msgs/Quaternion.h>
#include <nav_msgs/OccupancyGrid.h>
#include <ros/ros.h>

#include "navigator.hpp"

namespace clfnav_ros {

/// The names of @p pnh's private parameters, without its namespace ("a", "b/c").
std::vector<std::string> private_param_names(const ros::NodeHandle& pnh);

/// Every ~section/key parameter of @p pnh as ("section.key", value text):
/// the names of Navigator::parameter_names(), and any other ~a/b (a typo:
/// clfnav rejects it, naming the key, instead of ignoring it).
std::vector<std::pair<std::string, std::string>> scenario_params(const ros::NodeHandle& pnh);

/// @p o as a message with @p header (origin unrotated).
nav_msgs::OccupancyGrid grid_message(const std_msgs::Header& header, const Occupancy& o);

/// The heading of @p q (rotation about z).
double yaw_of(const geometry_msgs::Quaternion& q);
/// The rotation by @p yaw about z.
geometry_msgs::Quaternion quaternion_of(double yaw);

}  // namespace clfnav_ros
