// clfnav_node: clfnav's reactive planning system as a ROS 1 node that drops
// in where move_base was (C++17; sees clfnav only through ros/navigator.hpp).
//
// Poses:      tf2 (~global_frame -> ~robot_base_frame, older than
//             ~transform_tolerance is stale) by default; ~pose_source odom or
//             pose reads nav_msgs/Odometry on odom or
//             geometry_msgs/PoseStamped on pose instead.
// Goals:      the actionlib server move_base (move_base_msgs/MoveBaseAction:
//             feedback with the pose, SUCCEEDED / ABORTED with the mission's
//             reason, preemption by a new goal, cancel) and
//             move_base_simple/goal (geometry_msgs/PoseStamped, sent on as an
//             action goal, as move_base does); goals in any frame tf2 can
//             transform into ~global_frame. Only their positions are used.
// Maps:       map (nav_msgs/OccupancyGrid, obstacles), elevation
//             (nav_msgs/OccupancyGrid whose values times ~elevation_scale are
//             heights [m]; optional).
// Publishes:  cmd_vel (geometry_msgs/Twist) at the reactive rate; at the
//             planning rate ~local_plan and ~global_plan (nav_msgs/Path),
//             ~local_costmap and ~global_costmap (nav_msgs/OccupancyGrid: the
//             local map's traversability, the global layer's cost-to-go),
//             ~markers (tree, sub-goals); ~current_goal; ~mission_status when a
//             mission ends.
// Parameters: ~scenario (a scenario YAML for the defaults), every scenario
//             key as ~section/key (docs/scenario.md), and the node's own
//             (docs/ros.md).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <actionlib/server/simple_action_server.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <move_base_msgs/MoveBaseAction.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <nav_msgs/Path.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <std_msgs/String.h>
#include <tf2_geometry_msgs/tf2_geometry_msgs.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>
#include <visualization_msgs/MarkerArray.h>

#include "navigator.hpp"
#include "ros_util.hpp"

namespace {

using clfnav_ros::grid_message;
using clfnav_ros::quaternion_of;
using clfnav_ros::scenario_params;
using clfnav_ros::yaw_of;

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

/// A path through @p points: (x, y, yaw) or (x, y) with the heading of the next segment.
nav_msgs::Path path_message(const std_msgs::Header& header,
                            const std::vector<std::array<double, 3>>& points) {
  nav_msgs::Path path;
  path.header = header;
  for (const auto& p : points) {
    geometry_msgs::PoseStamped ps;
    ps.header = header;
    ps.pose.position.x = p[0];
    ps.pose.position.y = p[1];
    ps.pose.orientation = quaternion_of(p[2]);
    path.poses.push_back(ps);
  }
  return path;
}
nav_msgs::Path path_message(const std_msgs::Header& header,
                            const std::vector<std::array<double, 2>>& points) {
  std::vector<std::array<double, 3>> poses;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& a = points[i];
    const auto& b = points[std::min(i + 1, points.size() - 1)];
    const auto& c = i + 1 < points.size() ? a : points[i > 0 ? i - 1 : 0];
    const auto& d = i + 1 < points.size() ? b : a;
    poses.push_back({a[0], a[1], std::atan2(d[1] - c[1], d[0] - c[0])});
  }
  return path_message(header, poses);
}

using ActionServer = actionlib::SimpleActionServer<move_base_msgs::MoveBaseAction>;

/// @p nh with its callbacks on @p queue.
ros::NodeHandle on_queue(ros::NodeHandle nh, ros::CallbackQueue* queue) {
  nh.setCallbackQueue(queue);
  return nh;
}

/// The node's own parameters (every other ~name is a scenario key ~section/key).
const char* const kNodeParams[] = {
    "scenario",    "global_frame", "robot_base_frame", "transform_tolerance",
    "pose_source", "pose_rate",    "feedback_rate",    "elevation_scale"};

/// The scenario keys for the navigator. With poses from tf, ~transform_tolerance
/// is the staleness limit: it becomes reactive.max_pose_age (the watchdog)
/// unless ~reactive/max_pose_age is set itself.
std::vector<std::pair<std::string, std::string>> navigator_params(const ros::NodeHandle& pnh) {
  auto params = scenario_params(pnh);
  if (pnh.param<std::string>("pose_source", "tf") == "tf" &&
      !pnh.hasParam("reactive/max_pose_age")) {
    std::ostringstream v;
    v.precision(17);
    v << pnh.param("transform_tolerance", 0.2);
    params.emplace_back("reactive.max_pose_age", v.str());
  }
  return params;
}

/// Warns of a ~name that is neither a node parameter nor a scenario section
/// (a misspelt node parameter would otherwise be ignored).
void warn_unknown_params(const ros::NodeHandle& pnh) {
  for (const std::string& rest : clfnav_ros::private_param_names(pnh)) {
    if (rest.find('/') != std::string::npos) continue;  // ~section/key: checked by clfnav
    if (std::find(std::begin(kNodeParams), std::end(kNodeParams), rest) == std::end(kNodeParams))
      ROS_WARN("clfnav: unknown parameter ~%s (ignored)", rest.c_str());
  }
}

class Node {
 public:
  Node(ros::NodeHandle& nh, ros::NodeHandle& pnh)
      : navigator_(pnh.param<std::string>("scenario", ""), navigator_params(pnh)),
        listener_(buffer_),
        action_nh_(on_queue(nh, &action_queue_)),
        server_(action_nh_, "move_base", false),
        action_spinner_(1, &action_queue_) {
    pnh.param("global_frame", global_frame_, std::string("map"));
    pnh.param("robot_base_frame", base_frame_, std::string("base_link"));
    pnh.param("transform_tolerance", transform_tolerance_, 0.2);
    pnh.param("pose_source", pose_source_, std::string("tf"));
    pnh.param("elevation_scale", elevation_scale_, 0.01);
    const double pose_rate = pnh.param("pose_rate", 100.0);
    const double feedback_rate = pnh.param("feedback_rate", 5.0);
    if (pose_source_ != "tf" && pose_source_ != "odom" && pose_source_ != "pose")
      throw std::invalid_argument("~pose_source = '" + pose_source_ +
                                  "' is invalid: tf, odom or pose");
    if (!(transform_tolerance_ > 0.0) || !(pose_rate > 0.0) || !(feedback_rate > 0.0) ||
        !std::isfinite(elevation_scale_))
      throw std::invalid_argument(
          "~transform_tolerance, ~pose_rate and ~feedback_rate must be positive, "
          "~elevation_scale finite");
    cmd_ = nh.advertise<geometry_msgs::Twist>("cmd_vel", 10);
    local_plan_ = pnh.advertise<nav_msgs::Path>("local_plan", 2, true);
    global_plan_ = pnh.advertise<nav_msgs::Path>("global_plan", 2, true);
    local_costmap_ = pnh.advertise<nav_msgs::OccupancyGrid>("local_costmap", 2);
    global_costmap_ = pnh.advertise<nav_msgs::OccupancyGrid>("global_costmap", 1, true);
    markers_ = pnh.advertise<visualization_msgs::MarkerArray>("markers", 2);
    current_goal_ = pnh.advertise<geometry_msgs::PoseStamped>("current_goal", 1, true);
    status_ = pnh.advertise<std_msgs::String>("mission_status", 10, true);
    // A move_base_simple goal becomes an action goal of this node's server.
    action_goal_ = nh.advertise<move_base_msgs::MoveBaseActionGoal>("move_base/goal", 1);
    if (pose_source_ == "odom") subs_.push_back(nh.subscribe("odom", 10, &Node::on_odom, this));
    if (pose_source_ == "pose") subs_.push_back(nh.subscribe("pose", 10, &Node::on_pose, this));
    subs_.push_back(nh.subscribe("map", 1, &Node::on_map, this));
    subs_.push_back(nh.subscribe("elevation", 1, &Node::on_elevation, this));
    subs_.push_back(nh.subscribe("move_base_simple/goal", 1, &Node::on_simple_goal, this));
    navigator_.on_command([this](const clfnav_ros::Command& c) {
      geometry_msgs::Twist t;
      t.linear.x = c.v_x;
      t.linear.y = c.v_y;
      t.angular.z = c.yaw_rate;
      cmd_.publish(t);  // ROS publishers are thread-safe
    });
    // The mission thread only queues its end: the action server is answered
    // from a timer (its lock may be held by a callback waiting for that thread).
    navigator_.on_finished(
        [this](std::uint64_t id, const std::string& status, const std::string& reason) {
          const std::lock_guard<std::mutex> lock(mutex_);
          finished_.push_back({id, status, reason});
        });
    server_.registerGoalCallback([this] { on_action_goal(); });
    server_.registerPreemptCallback([this] { on_preempt(); });
    server_.start();
    timers_.push_back(
        nh.createTimer(ros::Duration(1.0 / navigator_.planner_rate()), &Node::publish_plan, this));
    // The goal and preempt callbacks, the answers and the feedback run on one
    // thread (action_queue_): an answer cannot meet a goal being accepted.
    timers_.push_back(action_nh_.createTimer(ros::Duration(0.05), &Node::answer_finished, this));
    timers_.push_back(
        action_nh_.createTimer(ros::Duration(1.0 / feedback_rate), &Node::publish_feedback, this));
    action_spinner_.start();
    warn_unknown_params(pnh);
    if (pose_source_ == "tf")
      timers_.push_back(nh.createTimer(ros::Duration(1.0 / pose_rate), &Node::poll_tf, this));
    ROS_INFO("clfnav: move_base action server up; poses from %s (%s -> %s)", pose_source_.c_str(),
             global_frame_.c_str(), base_frame_.c_str());
  }
  ~Node() {
    action_spinner_.stop();  // no new goal from here on
    navigator_.cancel();     // the mission thread publishes through members
  }
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

 private:
  struct Finished {
    std::uint64_t id;
    std::string status, reason;
  };

  /// The age [s] of a message stamped @p stamp (0 for an unstamped one).
  static double age_of(const ros::Time& stamp) {
    return stamp.isZero() ? 0.0 : std::max((ros::Time::now() - stamp).toSec(), 0.0);
  }
  void poll_tf(const ros::TimerEvent&) {
    geometry_msgs::TransformStamped t;
    try {
      t = buffer_.lookupTransform(global_frame_, base_frame_, ros::Time(0));
    } catch (const tf2::TransformException& e) {
      ROS_WARN_THROTTLE(2.0, "clfnav: no pose from tf (%s -> %s): %s", global_frame_.c_str(),
                        base_frame_.c_str(), e.what());
      return;
    }
    const double age = age_of(t.header.stamp);
    if (age > transform_tolerance_) {
      // Not passed on: the navigator's pose goes stale and its watchdog stops the robot.
      ROS_WARN_THROTTLE(2.0, "clfnav: the tf pose is %.3f s old (transform_tolerance %.3f s)", age,
                        transform_tolerance_);
      return;
    }
    navigator_.set_pose({t.transform.translation.x, t.transform.translation.y,
                         t.transform.translation.z, yaw_of(t.transform.rotation)},
                        age);
  }
  void on_odom(const nav_msgs::Odometry& m) {
    navigator_.set_pose({m.pose.pose.position.x, m.pose.pose.position.y, m.pose.pose.position.z,
                         yaw_of(m.pose.pose.orientation)},
                        age_of(m.header.stamp));
  }
  void on_pose(const geometry_msgs::PoseStamped& m) {
    navigator_.set_pose(
        {m.pose.position.x, m.pose.position.y, m.pose.position.z, yaw_of(m.pose.orientation)},
        age_of(m.header.stamp));
  }
  /// False (with an error) for a grid the navigator cannot take as it is.
  bool usable(const nav_msgs::OccupancyGrid& m, const char* topic) const {
    if (!m.header.frame_id.empty() && m.header.frame_id != global_frame_) {
      ROS_ERROR("clfnav: %s is in frame '%s', not ~global_frame '%s': ignored", topic,
                m.header.frame_id.c_str(), global_frame_.c_str());
      return false;
    }
    const auto& q = m.info.origin.orientation;
    if (std::abs(yaw_of(q)) > 1e-6 || std::abs(q.x) > 1e-6 || std::abs(q.y) > 1e-6) {
      ROS_ERROR("clfnav: %s has a rotated origin (unsupported): ignored", topic);
      return false;
    }
    return true;
  }
  static bool same_grid(const nav_msgs::OccupancyGrid& a, const nav_msgs::OccupancyGrid& b) {
    return a.info.width == b.info.width && a.info.height == b.info.height &&
           a.info.resolution == b.info.resolution && a.info.origin == b.info.origin &&
           a.data == b.data;
  }
  // Both map callbacks take control_ (the spinner has two threads).
  void on_map(const nav_msgs::OccupancyGrid& m) {
    const std::lock_guard<std::mutex> control(control_);
    if (!usable(m, "map")) return;
    if (have_obstacles_ && same_grid(m, obstacles_)) return;  // a republished map changes nothing
    obstacles_ = m;
    have_obstacles_ = true;
    update_map();
  }
  void on_elevation(const nav_msgs::OccupancyGrid& m) {
    const std::lock_guard<std::mutex> control(control_);
    if (!usable(m, "elevation")) return;
    if (have_elevation_ && same_grid(m, elevation_)) return;
    elevation_ = m;
    have_elevation_ = true;
    update_map();
  }
  /// Under control_.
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
    // A goal being walked goes on in the new map (as move_base's does when its
    // costmap changes): its mission restarts from the newest pose.
    std::optional<std::array<double, 2>> resume;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      if (!closed_ && target_) {
        resume = target_;
        closed_ = true;  // the stopped mission's end is not the goal's
      }
    }
    try {
      navigator_.set_map(g);
      ROS_INFO("clfnav: map %d x %d at %.3f m", g.width, g.height, g.resolution);
    } catch (const std::exception& e) {
      ROS_ERROR("clfnav: map refused: %s", e.what());
    }
    if (!resume) return;
    std::string why;
    const std::uint64_t id = navigator_.set_goal((*resume)[0], (*resume)[1], why);
    const std::lock_guard<std::mutex> lock(mutex_);
    closed_ = false;
    if (id != 0) {
      current_ = id;
    } else {  // the stopped mission's "cancelled" is not the answer: this is
      finished_.erase(std::remove_if(finished_.begin(), finished_.end(),
                                     [this](const Finished& f) { return f.id == current_; }),
                      finished_.end());
      finished_.push_back({current_, "invalid", why});  // answered by answer_finished()
    }
  }
  void on_simple_goal(const geometry_msgs::PoseStamped& m) {
    move_base_msgs::MoveBaseActionGoal goal;
    goal.header.stamp = ros::Time::now();
    goal.goal_id.stamp = goal.header.stamp;
    goal.goal.target_pose = m;
    action_goal_.publish(goal);
  }
  /// @p in in ~global_frame (an empty frame is taken as it), or false with @p why.
  bool to_global(const geometry_msgs::PoseStamped& in, geometry_msgs::PoseStamped& out,
                 std::string& why) {
    if (in.header.frame_id.empty() || in.header.frame_id == global_frame_) {
      out = in;
      out.header.frame_id = global_frame_;
      return true;
    }
    try {
      geometry_msgs::PoseStamped latest = in;
      latest.header.stamp = ros::Time(0);  // the latest transform, as RViz's goals need
      out = buffer_.transform(latest, global_frame_, ros::Duration(transform_tolerance_));
      return true;
    } catch (const tf2::TransformException& e) {
      why = "cannot transform the goal from '" + in.header.frame_id + "' to '" + global_frame_ +
            "': " + e.what();
      return false;
    }
  }
  // Goal and preempt callbacks run under the action server's lock.
  void on_action_goal() {
    const auto goal = server_.acceptNewGoal();  // a running goal ends PREEMPTED
    const std::lock_guard<std::mutex> control(control_);
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      closed_ = true;  // the replaced mission's end is not this goal's
      target_.reset();
    }
    geometry_msgs::PoseStamped target;
    std::string why;
    std::uint64_t id = 0;
    if (to_global(goal->target_pose, target, why))
      id = navigator_.set_goal(target.pose.position.x, target.pose.position.y, why);
    if (id == 0) {
      navigator_.cancel();  // the goal it replaced must not walk on
      ROS_WARN("clfnav: goal refused: %s", why.c_str());
      publish_status("invalid: " + why);
      server_.setAborted(move_base_msgs::MoveBaseResult(), "invalid: " + why);
      return;
    }
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      current_ = id;
      closed_ = false;
      target_ = {target.pose.position.x, target.pose.position.y};
    }
    current_goal_.publish(target);
    ROS_INFO("clfnav: goal %llu (%.2f, %.2f) in %s", static_cast<unsigned long long>(id),
             target.pose.position.x, target.pose.position.y, global_frame_.c_str());
  }
  void on_preempt() {
    if (server_.isNewGoalAvailable()) return;  // on_action_goal() replaces the mission
    const std::lock_guard<std::mutex> control(control_);
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      closed_ = true;
      target_.reset();
    }
    navigator_.cancel();  // returns after the stop command
    ROS_INFO("clfnav: goal cancelled");
    publish_status("cancelled: by the action client");
    server_.setPreempted(move_base_msgs::MoveBaseResult(), "cancelled by the action client");
  }
  void answer_finished(const ros::TimerEvent&) {
    std::vector<Finished> mine;
    {
      const std::lock_guard<std::mutex> lock(mutex_);
      // Ends of later missions than the current goal's wait for on_action_goal.
      std::vector<Finished> later;
      for (Finished& f : finished_) {
        if (f.id > current_)
          later.push_back(std::move(f));
        else if (f.id == current_ && !closed_)
          mine.push_back(std::move(f));
      }
      finished_ = std::move(later);
      if (!mine.empty()) {
        closed_ = true;
        target_.reset();
      }
    }
    for (const Finished& f : mine) {
      const std::string text = f.reason.empty() ? f.status : f.status + ": " + f.reason;
      publish_status(text);
      ROS_INFO("clfnav: mission %s", text.c_str());
      if (!server_.isActive()) continue;
      if (f.status == "completed")
        server_.setSucceeded(move_base_msgs::MoveBaseResult(), text);
      else
        server_.setAborted(move_base_msgs::MoveBaseResult(), text);
    }
  }
  void publish_status(const std::string& text) {
    std_msgs::String s;
    s.data = text;
    status_.publish(s);
  }
  void publish_feedback(const ros::TimerEvent&) {
    clfnav_ros::Pose p;
    double age = 0.0;
    if (!server_.isActive() || !navigator_.pose(p, age)) return;
    move_base_msgs::MoveBaseFeedback feedback;
    const ros::Time now = ros::Time::now();
    feedback.base_position.header.stamp =
        age < now.toSec() ? now - ros::Duration(age) : ros::Time(0);
    feedback.base_position.header.frame_id = global_frame_;
    feedback.base_position.pose.position.x = p.x;
    feedback.base_position.pose.position.y = p.y;
    feedback.base_position.pose.position.z = p.z;
    feedback.base_position.pose.orientation = quaternion_of(p.yaw);
    server_.publishFeedback(feedback);
  }
  void publish_plan(const ros::TimerEvent&) {
    const clfnav_ros::PlanView v = navigator_.plan_view();
    if (v.status.empty() || v.cycle == last_cycle_) return;
    last_cycle_ = v.cycle;
    std_msgs::Header header;
    header.stamp = ros::Time::now();
    header.frame_id = global_frame_;
    local_plan_.publish(path_message(header, v.trajectory));
    global_plan_.publish(path_message(header, v.global_path));
    if (!v.local_map.data.empty()) local_costmap_.publish(grid_message(header, v.local_map));
    if (v.cost_to_go_revision != 0 && v.cost_to_go_revision != cost_to_go_revision_) {
      cost_to_go_revision_ = v.cost_to_go_revision;
      global_costmap_.publish(grid_message(header, v.cost_to_go));
    }
    visualization_msgs::MarkerArray markers;
    markers.markers.push_back(marker(header, "clfnav_tree", visualization_msgs::Marker::LINE_LIST,
                                     0.01, {0.45f, 0.85f, 1.0f, 0.6f}, v.tree_segments));
    markers.markers.push_back(marker(header, "clfnav_subgoals",
                                     visualization_msgs::Marker::SPHERE_LIST, 0.12,
                                     {0.1f, 0.8f, 0.2f, 1.0f}, v.subgoals));
    markers_.publish(markers);
  }

  clfnav_ros::Navigator navigator_;
  tf2_ros::Buffer buffer_;
  tf2_ros::TransformListener listener_;
  ros::CallbackQueue action_queue_;
  ros::NodeHandle action_nh_;
  ActionServer server_;
  ros::AsyncSpinner action_spinner_;
  std::string global_frame_, base_frame_, pose_source_;
  double transform_tolerance_{0.2};
  double elevation_scale_{0.01};
  ros::Publisher cmd_, local_plan_, global_plan_, local_costmap_, global_costmap_, markers_,
      current_goal_, status_, action_goal_;
  std::vector<ros::Subscriber> subs_;
  std::vector<ros::Timer> timers_;
  nav_msgs::OccupancyGrid obstacles_, elevation_;
  bool have_obstacles_{false}, have_elevation_{false};
  std::uint64_t last_cycle_{0}, cost_to_go_revision_{0};
  /// Serialises the navigator's mission calls (set_map, set_goal, cancel) from
  /// the callbacks. Lock order: the action server's, control_, mutex_.
  std::mutex control_;
  std::mutex mutex_;  ///< guards the four below (mission thread and callbacks).
  std::vector<Finished> finished_;
  std::uint64_t current_{0};  ///< the action goal's mission.
  bool closed_{true};         ///< the current goal has been answered (or replaced).
  std::optional<std::array<double, 2>> target_;  ///< the open goal in ~global_frame.
};

}  // namespace

int main(int argc, char** argv) {
  return clfnav_ros::run_node<Node>(argc, argv, "clfnav", [](Node&) {
    ros::AsyncSpinner spinner(2);
    spinner.start();
    ros::waitForShutdown();
  });
}
