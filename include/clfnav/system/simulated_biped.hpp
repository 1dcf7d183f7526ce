#pragma once
/// @file
/// The simulated robot of a run (paper Sec. VI-A), free of threads and
/// clocks: the ALIP biped (commands read at every touchdown), the pose-noise
/// model of the estimates it reports (SystemParams::pose_noise) and the
/// measures of its true path against the true world. run_lockstep walks it
/// on the simulated clock; runtime::SimulatedRobot on the wall clock, in its
/// own thread.

#include <vector>

#include <clfnav/core/command.hpp>
#include <clfnav/core/history.hpp>
#include <clfnav/core/pose.hpp>
#include <clfnav/core/random.hpp>
#include <clfnav/sim/alip.hpp>
#include <clfnav/system/components.hpp>
#include <clfnav/system/lockstep.hpp>

namespace clfnav::system {

class SimulatedBiped {
 public:
  /// From @p config (alip, start, seed, system.pose_noise); @p truth must
  /// outlive the object. The first step starts at rest at t = 0.
  SimulatedBiped(const SimConfig& config, const TrueWorld& truth);

  /// Walks on to time @p t: every step that ends by then is followed by one
  /// that takes @p command. Returns the true pose at @p t.
  Pose2 walk(double t, const BodyCommand& command);
  /// The robot's estimate of @p true_pose: each of x, y (and the heading, in
  /// rad) off by N(0, pose_noise).
  [[nodiscard]] Pose2 estimate(const Pose2& true_pose);
  /// Measures @p true_pose against the true world (distance, clearance, collisions).
  void measure(const Pose2& true_pose);
  /// Adds @p true_pose at time @p t to the trajectory (with the ground
  /// elevation and @p planner_goal, NaN when unknown).
  void sample(double t, const Pose2& true_pose, Vec2 planner_goal);

  /// Copies the measures and the trajectory into @p r.
  void write(SimResult& r) const;

 private:
  const TrueWorld& truth_;
  double pose_noise_;
  sim::AlipRobot robot_;
  Rng noise_;
  TruthMetrics metrics_;
  DecimatingHistory<TrajectorySample> trajectory_;  ///< bounded (core/history.hpp).
};

}  // namespace clfnav::system
