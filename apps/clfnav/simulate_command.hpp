#pragma once
// `clfnav simulate`: the reactive planning system with the ALIP biped in
// lockstep simulated time on a scenario.

#include <CLI/CLI.hpp>

#include <functional>

namespace clfnav::app {

std::function<int()> add_simulate_command(CLI::App& app);

}  // namespace clfnav::app
