#pragma once
// `clfnav map`: draws map layers and prints map statistics; `clfnav schema`
// prints the scenario file reference.

#include <functional>

#include <CLI/CLI.hpp>

namespace clfnav::app {

std::function<int()> add_map_command(CLI::App& app);
std::function<int()> add_schema_command(CLI::App& app);

}  // namespace clfnav::app
