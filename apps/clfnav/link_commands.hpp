#pragma once
// `clfnav serve`: the planning and reactive loops in real time against a
// robot over UDP (docs/wire.md). `clfnav robot`: the simulated ALIP biped
// behind the same wire format, as the paper's whole-body simulator was.
// `clfnav keygen`: a key for the authenticated format.

#include <functional>

#include <CLI/CLI.hpp>

namespace clfnav::app {

std::function<int()> add_serve_command(CLI::App& app);
std::function<int()> add_robot_command(CLI::App& app);
std::function<int()> add_keygen_command(CLI::App& app);

}  // namespace clfnav::app
