// The ROS helpers both clfnav nodes share (ros/ros_util.hpp).
#include "ros_util.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "navigator.hpp"

namespace clfnav_ros {

namespace {

std::string to_text(const XmlRpc::XmlRpcValue& v) {
  switch (v.getType()) {
    case XmlRpc::XmlRpcValue::TypeBoolean:
      return static_cast<bool>(const_cast<XmlRpc::XmlRpcValue&>(v)) ? "true" : "false";
    case XmlRpc::XmlRpcValue::TypeInt:
      return std::to_string(static_cast<int>(const_cast<XmlRpc::XmlRpcValue&>(v)));
    case XmlRpc::XmlRpcValue::TypeDouble: {
      std::ostringstream s;
      s.precision(17);
      s << static_cast<double>(const_cast<XmlRpc::XmlRpcValue&>(v));
      return s.str();
    }
    case XmlRpc::XmlRpcValue::TypeString:
      return static_cast<std::string>(const_cast<XmlRpc::XmlRpcValue&>(v));
    default:
      return "";
  }
}

}  // namespace

std::vector<std::string> private_param_names(const ros::NodeHandle& pnh) {
  std::vector<std::string> names, out;
  ros::param::getParamNames(names);
  const std::string prefix = pnh.getNamespace() + "/";
  for (const std::string& name : names)
    if (name.rfind(prefix, 0) == 0) out.push_back(name.substr(prefix.size()));
  return out;
}

std::vector<std::pair<std::string, std::string>> scenario_params(const ros::NodeHandle& pnh) {
  std::vector<std::pair<std::string, std::string>> out;
  const std::vector<std::string> known = clfnav_ros::Navigator::parameter_names();
  const auto dotted = [](std::string name) {
    name[name.find('/')] = '.';
    return name;
  };
  for (const std::string& name : known) {
    XmlRpc::XmlRpcValue v;
    if (pnh.getParam(name, v)) out.emplace_back(dotted(name), to_text(v));
  }
  for (const std::string& rest : private_param_names(pnh)) {
    const std::size_t slash = rest.find('/');
    if (slash == std::string::npos || rest.find('/', slash + 1) != std::string::npos) continue;
    if (std::find(known.begin(), known.end(), rest) != known.end()) continue;
    XmlRpc::XmlRpcValue v;
    if (pnh.getParam(rest, v)) out.emplace_back(dotted(rest), to_text(v));
  }
  return out;
}

double yaw_of(const geometry_msgs::Quaternion& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

nav_msgs::OccupancyGrid grid_message(const std_msgs::Header& header, const Occupancy& o) {
  nav_msgs::OccupancyGrid g;
  g.header = header;
  g.info.map_load_time = header.stamp;
  g.info.resolution = static_cast<float>(o.resolution);
  g.info.width = static_cast<std::uint32_t>(o.width);
  g.info.height = static_cast<std::uint32_t>(o.height);
  g.info.origin.position.x = o.origin_x;
  g.info.origin.position.y = o.origin_y;
  g.info.origin.orientation.w = 1.0;
  g.data = o.data;
  return g;
}

geometry_msgs::Quaternion quaternion_of(double yaw) {
  geometry_msgs::Quaternion q;
  q.z = std::sin(0.5 * yaw);
  q.w = std::cos(0.5 * yaw);
  return q;
}

}  // namespace clfnav_ros
