#include <clfnav/core/angle.hpp>
#include <clfnav/system/simulated_biped.hpp>

namespace clfnav::system {

SimulatedBiped::SimulatedBiped(const SimConfig& config, const TrueWorld& truth)
    : truth_(truth),
      pose_noise_(config.system.pose_noise),
      robot_(config.alip, config.start, Rng(config.seed).derive(1).seed()),
      noise_(Rng(config.seed).derive(2)),
      metrics_(config.start.position()) {
  robot_.step(BodyCommand{});  // the first step starts at rest
}

Pose2 SimulatedBiped::walk(double t, const BodyCommand& command) {
  // The biped reads the latest command at each touchdown.
  while (robot_.last_step().start.t + robot_.last_step().duration <= t) robot_.step(command);
  return robot_.last_step().at(t).pose;
}

Pose2 SimulatedBiped::estimate(const Pose2& true_pose) {
  Pose2 estimate = true_pose;
  if (pose_noise_ > 0.0) {
    estimate.x += noise_.normal(0.0, pose_noise_);
    estimate.y += noise_.normal(0.0, pose_noise_);
    estimate.theta = wrap_angle(estimate.theta + noise_.normal(0.0, pose_noise_));
  }
  return estimate;
}

void SimulatedBiped::measure(const Pose2& true_pose) {
  metrics_.add(true_pose.position(),
               truth_.clearance(true_pose.position(), metrics_.exact_below()));
}

void SimulatedBiped::sample(double t, const Pose2& true_pose, Vec2 planner_goal) {
  trajectory_.push({t, true_pose, truth_.elevation(true_pose.position()), planner_goal});
}

void SimulatedBiped::write(SimResult& r) const {
  metrics_.write(r);
  r.trajectory = trajectory_.items();
}

}  // namespace clfnav::system
