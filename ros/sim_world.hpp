#pragma once
// The ROS-free face of clfnav's biped simulation for the simulation node
// (ros/sim_node.cpp, C++17): the world and the ALIP biped of a scenario
// (paper Sec. VI-A), walked in the node's time with the commands it
// receives. Plain types only, as ros/navigator.hpp.

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "navigator.hpp"

namespace clfnav_ros {

/// The scenario's world and its simulated ALIP biped.
class SimWorld {
 public:
  /// @p scenario: a scenario YAML; @p params: "section.key" -> value over
  /// it (as Navigator). Throws std::invalid_argument naming what is wrong.
  SimWorld(const std::string& scenario,
           const std::vector<std::pair<std::string, std::string>>& params);
  ~SimWorld();
  SimWorld(const SimWorld&) = delete;
  SimWorld& operator=(const SimWorld&) = delete;

  /// The world: elevation [m] (NaN unknown) and, as obstacles, the cells the
  /// scenario's terrain classification blocks (1), leaves walkable (0) or
  /// does not know (NaN).
  [[nodiscard]] const Grid& map() const;
  /// The scenario's start and mission goals.
  [[nodiscard]] Pose start() const;
  [[nodiscard]] std::vector<std::array<double, 2>> goals() const;
  /// Walks on to @p t [s since construction]: every step that ends by then
  /// is followed by one that takes @p command (the ALIP's piecewise-constant
  /// per-step command). Returns the true pose at @p t.
  Pose walk(double t, const Command& command);
  /// The pose estimate of @p true_pose (system.pose_noise).
  [[nodiscard]] Pose estimate(const Pose& true_pose);
  /// Clearance minus footprint [m] at the true pose of the last walk().
  [[nodiscard]] double clearance() const;
  /// What the walk measured: distance, collisions, smallest clearance.
  [[nodiscard]] std::string summary() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace clfnav_ros
