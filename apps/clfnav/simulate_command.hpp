#pragma once
// `clfnav simulate`: the reactive planning system with the ALIP biped in
// lockstep simulated time on a scenario.

#include <functional>

#include <CLI/CLI.hpp>

namespace clfnav::app {

std::function<int()> add_simulate_command(CLI::App& app);

}  // namespace clfnav::app
