#pragma once
// What clfnav's two ROS nodes (node.cpp, sim_node.cpp) share: the scenario
// keys from the parameter server and yaw <-> quaternion (C++17, ROS types).
#include <string>
#include <utility>
#include <vector>

#include <geometry_msgs/Quaternion.h>
#include <ros/ros.h>

namespace clfnav_ros {

/// Every ~section/key parameter of @p pnh as ("section.key", value text):
/// the names of Navigator::parameter_names(), and any other ~a/b (a typo:
/// clfnav rejects it, naming the key, instead of ignoring it).
std::vector<std::pair<std::string, std::string>> scenario_params(const ros::NodeHandle& pnh);

/// The heading of @p q (rotation about z).
double yaw_of(const geometry_msgs::Quaternion& q);
/// The rotation by @p yaw about z.
geometry_msgs::Quaternion quaternion_of(double yaw);

}  // namespace clfnav_ros
