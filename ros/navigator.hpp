#pragma once
// The ROS-free face of clfnav for the ROS 1 node (ros/node.cpp). ROS 1 message
// headers do not compile as C++20, so the node is a C++17 target that sees
// only this header: plain types, no clfnav headers. navigator.cpp (C++20)
// runs clfnav's real-time runner (planning + reactive threads) behind it.

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace clfnav_ros {

/// A pose [m, rad].
struct Pose {
  double x{0.0}, y{0.0}, z{0.0}, yaw{0.0};
};

/// A body-frame command and the reactive loop's behaviour (0 stop, 1 walk, 2 turn in place).
struct Command {
  double v_x{0.0}, v_y{0.0}, yaw_rate{0.0};
  int behavior{0};
};

/// A map as rows of cells from the bottom row (y up), NaN elevation unknown.
struct Grid {
  double resolution{0.05};
  double origin_x{0.0}, origin_y{0.0};
  int width{0}, height{0};
  std::vector<float> elevation;  ///< [m]
  std::vector<float> obstacle;   ///< 1 obstacle, 0 free, NaN unknown (may be empty).
};

/// A grid of nav_msgs/OccupancyGrid values (rows from the bottom, y up): 0
/// free and cheap, up to 99 costly, 100 not walkable, -1 unknown.
struct Occupancy {
  double resolution{0.05};
  double origin_x{0.0}, origin_y{0.0};
  int width{0}, height{0};
  std::vector<std::int8_t> data;
};

/// What the planner last did, for RViz.
struct PlanView {
  std::string status;      ///< planning::PlanStatus name; empty before the first cycle.
  std::uint64_t cycle{0};  ///< planning cycles so far in this mission.
  std::vector<std::array<double, 3>> trajectory;  ///< x, y, theta: the CLF plan (local plan).
  std::vector<std::array<double, 3>> wayposes;
  std::vector<std::array<double, 2>> tree_segments;  ///< pairs of points (a LINE_LIST).
  std::vector<std::array<double, 2>> subgoals;
  /// The last cycle's local map: its traversability cost on walkable cells
  /// (0 .. 99 for cost 0 .. terrain.blocked_cost), 100 where it may not walk,
  /// -1 where the elevation is unknown.
  Occupancy local_map;
  /// The global layer's cheapest way from the pose to the goal (global plan;
  /// empty without a global layer).
  std::vector<std::array<double, 2>> global_path;
  /// The global layer's cost-to-go (0 .. 99 for 0 .. the largest finite
  /// value, 100 impassable, -1 unreached), redrawn at most once a second
  /// when the field changed; cost_to_go_revision counts the drawings (0: none yet).
  Occupancy cost_to_go;
  std::uint64_t cost_to_go_revision{0};
};

/// Navigation with clfnav's planning and reactive loops in real time.
class Navigator {
 public:
  /// @p params: "section.key" -> value, as scenario files and `clfnav --set`
  /// (e.g. {"planner.kappa", "1.0"}); applied over the scenario file
  /// @p scenario when not empty, else over the defaults. Throws
  /// std::invalid_argument naming the key when one is unknown or invalid.
  Navigator(const std::string& scenario,
            const std::vector<std::pair<std::string, std::string>>& params);
  ~Navigator();
  Navigator(const Navigator&) = delete;

  /// Every parameter the node takes besides its own: "section/key" (read as
  /// the private ~section/key), one per field of clfnav's parameter structs,
  /// in the order of docs/scenario.md.
  [[nodiscard]] static std::vector<std::string> parameter_names();
  Navigator& operator=(const Navigator&) = delete;

  /// The map missions plan in. A running mission stops (it ends as
  /// "cancelled"); the node starts its goal again in the new map.
  void set_map(const Grid& grid);
  /// The newest pose estimate, measured @p age seconds ago (>= 0; any
  /// thread). A non-finite pose is ignored: the last one goes stale and the
  /// reactive loop's watchdog (reactive.max_pose_age) stops the robot.
  void set_pose(const Pose& pose, double age = 0.0);
  /// The newest pose estimate and its age [s] now, or false before the first.
  bool pose(Pose& pose, double& age) const;
  /// Starts a mission to (x, y) from the newest pose; replaces a running one
  /// (which ends as "cancelled" before this returns). Returns the mission's
  /// number (1, 2, ...), or 0 (with @p why) when it cannot start.
  std::uint64_t set_goal(double x, double y, std::string& why);
  /// Stops the running mission; it ends as "cancelled" and a stop command
  /// is sent before this returns.
  void cancel();

  /// Called from the reactive thread at the reactive rate with every command.
  void on_command(std::function<void(const Command&)> callback);
  /// Called from the mission's thread when it ends, with its number, status
  /// (system::RunStatus name: completed, failed, timeout, cancelled, invalid)
  /// and reason. It must not wait for the thread calling set_goal or cancel.
  void on_finished(
      std::function<void(std::uint64_t, const std::string&, const std::string&)> callback);

  /// The latest plan, tree and sub-goals (empty status before the first).
  [[nodiscard]] PlanView plan_view() const;
  /// The reactive rate [Hz] and planner rate [Hz] in use.
  [[nodiscard]] double reactive_rate() const;
  [[nodiscard]] double planner_rate() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace clfnav_ros
