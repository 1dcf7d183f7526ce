// clfnav_node: clfnav's reactive planning system as a ROS 1 node (C++17;
// sees clfnav only through ros/navigator.hpp).
//
// Subscribes: odom (nav_msgs/Odometry) or pose (geometry_msgs/PoseStamped),
//             map (nav_msgs/OccupancyGrid, obstacles), elevation
//             (nav_msgs/OccupancyGrid whose cell values times ~elevation_scale
//             are heights [m]; optional), goal (geometry_msgs/PoseStamped).
// Publishes:  cmd_vel (geometry_msgs/Twist) at the reactive rate, plan
//             (nav_msgs/Path) and markers (visualization_msgs/MarkerArray:
//             the tree and the sub-goals) at the planning rate, status
//             (std_msgs/String) when a mission ends.
// Parameters: ~scenario (a scenario YAML for the defaults) and every
//             scenario key as ~section/key (e.g. ~planner/kappa), with the
//             same names and defaults as the scenario files (docs/scenario.md).
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <std_msgs/String.h>
#include <visualization_msgs/MarkerArray.h>

#include "navigator.hpp"

namespace {

double yaw_of(const geometry_msgs::Quaternion& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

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

/// Every ~section/key parameter as ("section.key", value): the names of
/// Navigator::parameter_names(), and any other ~a/b (a typo: the navigator
/// rejects it, naming the key, instead of ignoring it).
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
  std::vector<std::string> names;
  ros::param::getParamNames(names);
  const std::string prefix = pnh.getNamespace() + "/";
  for (const std::string& name : names) {
    if (name.rfind(prefix, 0) != 0) continue;
    const std::string rest = name.substr(prefix.size());
    const std::size_t slash = rest.find('/');
    if (slash == std::string::npos || rest.find('/', slash + 1) != std::string::npos) continue;
    if (std::find(known.begin(), known.end(), rest) != known.end()) continue;
    XmlRpc::XmlRpcValue v;
    if (ros::param::get(name, v)) out.emplace_back(dotted(rest), to_text(v));
  }
  return out;
}

/// An RViz marker of @p points (x, y) in namespace @p ns: a LINE_LIST of
/// lines @p scale wide or a SPHERE_LIST of spheres @p scale across, in
/// colour @p rgba.
visualization_msgs::Marker marker(const std_msgs::Header& header, const char* ns, int type,
                                  double scale, const std::array<float, 4>& rgba,
                                  const std::vector<std::array<double, 2>>& points) {
  visualization_msgs::Marker m;
  m.header = header;
  m.ns = ns;
  m.type = type;
  m.scale.x = m.scale.y = m.scale.z = scale;
  if (type == visualization_msgs::Marker::LINE_LIST) m.scale.y = m.scale.z = 0.0;
  m.color.r = rgba[0];
  m.color.g = rgba[1];
  m.color.b = rgba[2];
  m.color.a = rgba[3];
  m.pose.orientation.w = 1.0;
  for (const auto& p : points) {
    geometry_msgs::Point q;
    q.x = p[0];
    q.y = p[1];
    m.points.push_back(q);
  }
  return m;
}

class Node {
 public:
  explicit Node(ros::NodeHandle& nh, ros::NodeHandle& pnh)
      : navigator_(pnh.param<std::string>("scenario", ""), scenario_params(pnh)) {
    pnh.param("frame_id", frame_, std::string("map"));
    pnh.param("elevation_scale", elevation_scale_, 0.01);
    cmd_ = nh.advertise<geometry_msgs::Twist>("cmd_vel", 10);
    path_ = nh.advertise<nav_msgs::Path>("plan", 2, true);
    markers_ = nh.advertise<visualization_msgs::MarkerArray>("markers", 2);
    status_ = nh.advertise<std_msgs::String>("status", 10, true);
    subs_.push_back(nh.subscribe("odom", 10, &Node::on_odom, this));
    subs_.push_back(nh.subscribe("pose", 10, &Node::on_pose, this));
    subs_.push_back(nh.subscribe("map", 1, &Node::on_map, this));
    subs_.push_back(nh.subscribe("elevation", 1, &Node::on_elevation, this));
    subs_.push_back(nh.subscribe("goal", 1, &Node::on_goal, this));
    navigator_.on_command([this](const clfnav_ros::Command& c) {
      geometry_msgs::Twist t;
      t.linear.x = c.v_x;
      t.linear.y = c.v_y;
      t.angular.z = c.yaw_rate;
      cmd_.publish(t);  // ROS publishers are thread-safe
    });
    navigator_.on_finished([this](const std::string& status, const std::string& reason) {
      std_msgs::String s;
      s.data = reason.empty() ? status : status + ": " + reason;
      status_.publish(s);
      ROS_INFO("clfnav: mission %s", s.data.c_str());
    });
    timer_ =
        nh.createTimer(ros::Duration(1.0 / navigator_.planner_rate()), &Node::publish_plan, this);
  }
  ~Node() { navigator_.cancel(); }  // the mission thread publishes through members
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

 private:
  void on_odom(const nav_msgs::Odometry& m) {
    navigator_.set_pose({m.pose.pose.position.x, m.pose.pose.position.y, m.pose.pose.position.z,
                         yaw_of(m.pose.pose.orientation)});
  }
  void on_pose(const geometry_msgs::PoseStamped& m) {
    navigator_.set_pose(
        {m.pose.position.x, m.pose.position.y, m.pose.position.z, yaw_of(m.pose.orientation)});
  }
  void on_map(const nav_msgs::OccupancyGrid& m) {
    obstacles_ = m;
    have_obstacles_ = true;
    update_map();
  }
  void on_elevation(const nav_msgs::OccupancyGrid& m) {
    elevation_ = m;
    have_elevation_ = true;
    update_map();
  }
  void update_map() {
    const nav_msgs::OccupancyGrid& base = have_obstacles_ ? obstacles_ : elevation_;
    clfnav_ros::Grid g;
    g.resolution = base.info.resolution;
    g.origin_x = base.info.origin.position.x;
    g.origin_y = base.info.origin.position.y;
    g.width = static_cast<int>(base.info.width);
    g.height = static_cast<int>(base.info.height);
    const std::size_t n = static_cast<std::size_t>(g.width) * static_cast<std::size_t>(g.height);
    if (base.data.size() != n) {
      ROS_ERROR("clfnav: map has %zu cells, not %d x %d: ignored", base.data.size(), g.width,
                g.height);
      return;
    }
    g.elevation.assign(n, 0.0f);
    if (have_elevation_) {
      if (elevation_.info.width != base.info.width || elevation_.info.height != base.info.height) {
        ROS_ERROR("clfnav: elevation grid and map differ in size: elevation ignored");
      } else {
        for (std::size_t i = 0; i < n; ++i)
          g.elevation[i] = elevation_.data[i] < 0
                               ? std::numeric_limits<float>::quiet_NaN()
                               : static_cast<float>(elevation_.data[i] * elevation_scale_);
      }
    }
    if (have_obstacles_) {
      g.obstacle.resize(n);
      for (std::size_t i = 0; i < n; ++i) {
        const int v = obstacles_.data[i];
        g.obstacle[i] = v < 0 ? std::numeric_limits<float>::quiet_NaN() : (v >= 65 ? 1.0f : 0.0f);
        if (v < 0) g.elevation[i] = std::numeric_limits<float>::quiet_NaN();
      }
    }
    try {
      navigator_.set_map(g);
      ROS_INFO("clfnav: map %d x %d at %.3f m", g.width, g.height, g.resolution);
    } catch (const std::exception& e) {
      ROS_ERROR("clfnav: map refused: %s", e.what());
    }
  }
  void on_goal(const geometry_msgs::PoseStamped& m) {
    std::string why;
    if (navigator_.set_goal(m.pose.position.x, m.pose.position.y, why)) {
      ROS_INFO("clfnav: goal (%.2f, %.2f)", m.pose.position.x, m.pose.position.y);
    } else {
      ROS_WARN("clfnav: goal refused: %s", why.c_str());
      std_msgs::String s;
      s.data = "invalid: " + why;
      status_.publish(s);
    }
  }
  void publish_plan(const ros::TimerEvent&) {
    const clfnav_ros::PlanView v = navigator_.plan_view();
    if (v.status.empty()) return;
    const ros::Time now = ros::Time::now();
    nav_msgs::Path path;
    path.header.stamp = now;
    path.header.frame_id = frame_;
    for (const auto& p : v.trajectory) {
      geometry_msgs::PoseStamped ps;
      ps.header = path.header;
      ps.pose.position.x = p[0];
      ps.pose.position.y = p[1];
      ps.pose.orientation.z = std::sin(0.5 * p[2]);
      ps.pose.orientation.w = std::cos(0.5 * p[2]);
      path.poses.push_back(ps);
    }
    path_.publish(path);
    visualization_msgs::MarkerArray markers;
    markers.markers.push_back(marker(path.header, "clfnav_tree",
                                     visualization_msgs::Marker::LINE_LIST, 0.01,
                                     {0.45f, 0.85f, 1.0f, 0.6f}, v.tree_segments));
    markers.markers.push_back(marker(path.header, "clfnav_subgoals",
                                     visualization_msgs::Marker::SPHERE_LIST, 0.12,
                                     {0.1f, 0.8f, 0.2f, 1.0f}, v.subgoals));
    markers_.publish(markers);
  }

  clfnav_ros::Navigator navigator_;
  std::string frame_;
  double elevation_scale_{0.01};
  ros::Publisher cmd_, path_, markers_, status_;
  std::vector<ros::Subscriber> subs_;
  ros::Timer timer_;
  nav_msgs::OccupancyGrid obstacles_, elevation_;
  bool have_obstacles_{false}, have_elevation_{false};
};

}  // namespace

int main(int argc, char** argv) {
  ros::init(argc, argv, "clfnav");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  try {
    Node node(nh, pnh);
    ros::AsyncSpinner spinner(2);
    spinner.start();
    ros::waitForShutdown();
  } catch (const std::exception& e) {
    ROS_FATAL("clfnav: %s", e.what());
    return 2;
  }
  return 0;
}
