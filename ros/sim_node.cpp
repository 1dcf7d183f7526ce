// clfnav_sim_node: the simulated ALIP biped of a scenario as a ROS 1 robot
// (C++17; sees clfnav only through ros/sim_world.hpp), for
// ros/launch/sim.launch and tests: what a legged robot's driver and
// localisation would give a navigation stack.
//
// Subscribes: cmd_vel (geometry_msgs/Twist, body frame; none for
//             ~command_timeout [s] is a stop).
// Publishes:  map (nav_msgs/OccupancyGrid, latched: 100 blocked, 0 walkable,
//             -1 unknown by the scenario's terrain classification),
//             elevation (nav_msgs/OccupancyGrid, latched: height /
//             ~elevation_scale, clamped to 0 .. 127; -1 unknown), the tf
//             map -> odom (static, identity) and odom -> base_link (the pose
//             estimate, at ~rate), odom (nav_msgs/Odometry), ~summary
//             (std_msgs/String, latched, once a second: distance, collisions,
//             smallest clearance).
// Parameters: ~scenario (required), every scenario key as ~section/key,
//             ~rate (100 Hz), ~map_frame (map), ~odom_frame (odom),
//             ~robot_base_frame (base_link), ~elevation_scale (0.01),
//             ~command_timeout (0.5 s). Sets ~goals ([x0, y0, x1, y1, ...],
//             the scenario's mission goals) for clients.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include <geometry_msgs/TransformStamped.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <std_msgs/String.h>
#include <tf2_ros/static_transform_broadcaster.h>
#include <tf2_ros/transform_broadcaster.h>

#include "ros_util.hpp"
#include "sim_world.hpp"

namespace {

using clfnav_ros::quaternion_of;

class SimNode {
 public:
  SimNode(ros::NodeHandle& nh, ros::NodeHandle& pnh)
      : world_(pnh.param<std::string>("scenario", ""), clfnav_ros::scenario_params(pnh)) {
    pnh.param("map_frame", map_frame_, std::string("map"));
    pnh.param("odom_frame", odom_frame_, std::string("odom"));
    pnh.param("robot_base_frame", base_frame_, std::string("base_link"));
    pnh.param("command_timeout", command_timeout_, 0.5);
    const double scale = pnh.param("elevation_scale", 0.01);
    const double rate = pnh.param("rate", 100.0);
    if (!(rate > 0.0) || !(scale > 0.0) || !(command_timeout_ > 0.0))
      throw std::invalid_argument("~rate, ~elevation_scale and ~command_timeout must be positive");
    std::vector<double> goals;
    for (const auto& g : world_.goals()) goals.insert(goals.end(), {g[0], g[1]});
    pnh.setParam("goals", goals);

    map_pub_ = nh.advertise<nav_msgs::OccupancyGrid>("map", 1, true);
    elevation_pub_ = nh.advertise<nav_msgs::OccupancyGrid>("elevation", 1, true);
    odom_pub_ = nh.advertise<nav_msgs::Odometry>("odom", 10);
    summary_pub_ = pnh.advertise<std_msgs::String>("summary", 1, true);
    publish_maps(scale);
    geometry_msgs::TransformStamped identity;
    identity.header.stamp = ros::Time::now();
    identity.header.frame_id = map_frame_;
    identity.child_frame_id = odom_frame_;
    identity.transform.rotation.w = 1.0;
    static_broadcaster_.sendTransform(identity);

    cmd_sub_ = nh.subscribe("cmd_vel", 10, &SimNode::on_cmd, this);
    origin_ = ros::Time::now();
    last_cmd_ = origin_;
    timers_.push_back(nh.createTimer(ros::Duration(1.0 / rate), &SimNode::step, this));
    timers_.push_back(nh.createTimer(ros::Duration(1.0), &SimNode::publish_summary, this));
    const clfnav_ros::Pose s = world_.start();
    ROS_INFO("clfnav_sim: %d x %d cells at %.3f m, start (%.2f, %.2f, %.2f)", world_.map().width,
             world_.map().height, world_.map().resolution, s.x, s.y, s.yaw);
  }
  ~SimNode() { ROS_INFO("clfnav_sim: %s", world_.summary().c_str()); }
  SimNode(const SimNode&) = delete;
  SimNode& operator=(const SimNode&) = delete;

 private:
  void publish_maps(double scale) {
    const clfnav_ros::Grid& g = world_.map();
    clfnav_ros::Occupancy o{g.resolution, g.origin_x, g.origin_y, g.width, g.height, {}};
    std_msgs::Header header;
    header.stamp = ros::Time::now();
    header.frame_id = map_frame_;
    o.data.resize(g.obstacle.size());
    for (std::size_t i = 0; i < g.obstacle.size(); ++i)
      o.data[i] = std::isnan(g.obstacle[i]) ? -1 : (g.obstacle[i] > 0.5f ? 100 : 0);
    map_pub_.publish(clfnav_ros::grid_message(header, o));
    o.data.resize(g.elevation.size());
    for (std::size_t i = 0; i < g.elevation.size(); ++i)
      o.data[i] =
          std::isnan(g.elevation[i])
              ? -1
              : static_cast<std::int8_t>(std::clamp(std::lround(g.elevation[i] / scale), 0L, 127L));
    elevation_pub_.publish(clfnav_ros::grid_message(header, o));
  }
  void on_cmd(const geometry_msgs::Twist& t) {
    const std::lock_guard<std::mutex> lock(mutex_);
    command_ = {t.linear.x, t.linear.y, t.angular.z, 1};
    last_cmd_ = ros::Time::now();
  }
  void step(const ros::TimerEvent&) {
    const ros::Time now = ros::Time::now();
    clfnav_ros::Command c;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      if ((now - last_cmd_).toSec() <= command_timeout_) c = command_;
    }
    const clfnav_ros::Pose truth = world_.walk((now - origin_).toSec(), c);
    const clfnav_ros::Pose p = world_.estimate(truth);
    geometry_msgs::TransformStamped t;
    t.header.stamp = now;
    t.header.frame_id = odom_frame_;
    t.child_frame_id = base_frame_;
    t.transform.translation.x = p.x;
    t.transform.translation.y = p.y;
    t.transform.translation.z = p.z;
    t.transform.rotation = quaternion_of(p.yaw);
    broadcaster_.sendTransform(t);
    nav_msgs::Odometry odom;
    odom.header = t.header;
    odom.child_frame_id = base_frame_;
    odom.pose.pose.position.x = p.x;
    odom.pose.pose.position.y = p.y;
    odom.pose.pose.orientation = t.transform.rotation;
    odom.twist.twist.linear.x = c.v_x;
    odom.twist.twist.linear.y = c.v_y;
    odom.twist.twist.angular.z = c.yaw_rate;
    odom_pub_.publish(odom);
  }
  void publish_summary(const ros::TimerEvent&) {
    std_msgs::String s;
    s.data = world_.summary();
    summary_pub_.publish(s);
  }

  clfnav_ros::SimWorld world_;
  std::string map_frame_, odom_frame_, base_frame_;
  double command_timeout_{0.5};
  ros::Publisher map_pub_, elevation_pub_, odom_pub_, summary_pub_;
  ros::Subscriber cmd_sub_;
  std::vector<ros::Timer> timers_;
  tf2_ros::TransformBroadcaster broadcaster_;
  tf2_ros::StaticTransformBroadcaster static_broadcaster_;
  ros::Time origin_, last_cmd_;
  std::mutex mutex_;  ///< guards command_ and last_cmd_.
  clfnav_ros::Command command_;
};

}  // namespace

int main(int argc, char** argv) {
  // One thread: the walk and the commands never race.
  return clfnav_ros::run_node<SimNode>(argc, argv, "clfnav_sim", [](SimNode&) { ros::spin(); });
}
