#pragma once
// What clfnav's two ROS nodes (node.cpp, sim_node.cpp) share: the scenario
// keys from the parameter server, occupancy grids, yaw <-> quaternion and
// their main() (C++17, ROS types).
#include <exception>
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

/// A node's main(): ros::init as @p name, then the node @p N built from the
/// public and the private node handle, run by @p run(node) (a spinner). An
/// exception from either is a ROS_FATAL naming the node, and exit code 2.
template <class N, class Run>
int run_node(int argc, char** argv, const char* name, Run&& run) {
  ros::init(argc, argv, name);
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  try {
    N node(nh, pnh);
    run(node);
  } catch (const std::exception& e) {
    ROS_FATAL("%s: %s", name, e.what());
    return 2;
  }
  return 0;
}

}  // namespace clfnav_ros
