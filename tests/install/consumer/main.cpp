// Uses the installed headers and libraries of every module.
#include <cstdio>

#include <clfnav/clf/clf.hpp>
#include <clfnav/clf/rollout.hpp>
#include <clfnav/sim/alip.hpp>
#include <clfnav/viz/canvas.hpp>

int main() {
  const clfnav::clf::ClfParams params;
  const clfnav::clf::Rollout r =
      clfnav::clf::rollout({0.0, 0.0, 0.0}, {3.0, 1.0}, params, clfnav::clf::RolloutParams{});
  clfnav::sim::AlipRobot robot(clfnav::sim::AlipParams{}, {0.0, 0.0, 0.0});
  robot.step(clfnav::clf::clf_command(robot.state().pose, {3.0, 1.0}, params));
  clfnav::viz::Canvas canvas(64, 64);
  if (r.end != clfnav::clf::RolloutEnd::kReachedTarget) return 1;
  std::printf("consumer ok: %zu samples\n", r.samples.size());
  return 0;
}
