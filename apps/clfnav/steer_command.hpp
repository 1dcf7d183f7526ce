#pragma once
// `clfnav steer`: closed-loop CLF rollouts from a pose to a target, and the
// paper's Fig. 5 and Fig. 6 families.

#include <functional>

#include <CLI/CLI.hpp>

namespace clfnav::app {

/// Registers the `steer` verb on @p app; the returned function runs it after
/// parsing and returns the exit status.
std::function<int()> add_steer_command(CLI::App& app);

}  // namespace clfnav::app
