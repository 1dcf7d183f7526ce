#pragma once
// `clfnav suite`: every scenario of a folder, for several seeds, in parallel.

#include <functional>

#include <CLI/CLI.hpp>

namespace clfnav::app {

std::function<int()> add_suite_command(CLI::App& app);

}  // namespace clfnav::app
