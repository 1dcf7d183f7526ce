#pragma once
// `clfnav plan`: one CLF-RRT* planning cycle on a scenario's local map.

#include <functional>

#include <CLI/CLI.hpp>

namespace clfnav::app {

/// Exit status when the planner produced no plan (no solution, invalid start or goal).
inline constexpr int kExitNoPlan = 3;

std::function<int()> add_plan_command(CLI::App& app);

}  // namespace clfnav::app
