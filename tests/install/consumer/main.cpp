// Uses the installed headers and libraries of every module.
#include <cstdio>
#include <string>

#include <clfnav/clf/clf.hpp>
#include <clfnav/clf/rollout.hpp>
#include <clfnav/core/version.hpp>
#include <clfnav/link/wire.hpp>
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
  // An authenticated packet's round trip (clfnav::link with libsodium).
  clfnav::link::Key key;
  key.bytes.fill(7);
  clfnav::link::StatePacket state;
  state.sequence = 1;
  state.x = 2.5;
  const auto bytes = clfnav::link::encode(state, key, {42, 0});
  clfnav::link::SessionWords words;
  clfnav::link::WireError error = clfnav::link::WireError::kNone;
  const auto back = clfnav::link::decode_state(bytes, key, words, error);
  if (!back || back->x != 2.5 || words.session != 42) return 2;
  std::printf("consumer ok: %zu samples, clfnav %s (commit %s)\n", r.samples.size(),
              std::string(clfnav::build_info().version).c_str(),
              std::string(clfnav::build_info().commit).c_str());
  return 0;
}
