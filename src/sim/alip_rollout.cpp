#include <algorithm>
#include <cmath>

#include <clfnav/sim/alip_rollout.hpp>

namespace clfnav::sim {

clf::Rollout alip_rollout(const Pose2& start_WB, Vec2 p_WT, const clf::ClfParams& clf_params,
                          const clf::RolloutParams& params, const AlipParams& alip,
                          std::uint64_t seed) {
  throw_if_invalid(clf_params.validate());
  throw_if_invalid(params.validate());
  throw_if_invalid(alip.validate());
  clf::Rollout out;
  auto make_sample = [&](const AlipState& s, double length, const BodyCommand& command) {
    return clf::make_rollout_sample(s.t, length, s.pose, command, p_WT, clf_params, true);
  };
  if (!start_WB.is_finite() || !p_WT.is_finite()) {
    clf::RolloutSample sample;
    sample.pose = start_WB;
    out.samples.push_back(sample);
    out.end = clf::RolloutEnd::kInvalidInput;
    return out;
  }
  AlipRobot robot(alip, start_WB, seed);
  out.samples.push_back(make_sample(robot.state(), 0.0, {}));
  double length = 0.0;
  while (true) {
    const clf::RolloutSample& last = out.samples.back();
    if (last.polar.r <= params.tolerance) {
      out.end = clf::RolloutEnd::kReachedTarget;
      return out;
    }
    if (last.length >= params.max_length) {
      out.end = clf::RolloutEnd::kMaxLength;
      return out;
    }
    if (out.samples.size() >= params.max_steps) {
      out.end = clf::RolloutEnd::kStepCap;
      return out;
    }
    const BodyCommand command = clf::clf_command(robot.state().pose, p_WT, clf_params);
    out.samples.back().command = command;
    const AlipStep& step = robot.step(command);
    const auto substeps =
        static_cast<std::size_t>(std::max(1.0, std::ceil(step.duration / params.dt - 1e-9)));
    Vec2 previous = step.start.pose.position();
    for (std::size_t k = 1; k <= substeps; ++k) {
      const AlipState s = step.at(step.start.t + step.duration * static_cast<double>(k) /
                                                     static_cast<double>(substeps));
      length += (s.pose.position() - previous).norm();
      previous = s.pose.position();
      out.samples.push_back(make_sample(s, length, command));
    }
  }
}

}  // namespace clfnav::sim
