#include "clfnav/scenario_options.hpp"

#include <cmath>

#include <fmt/format.h>

#include "clfnav/cli_util.hpp"

namespace clfnav::app {

void apply_overrides(scenario::Scenario& scenario, const std::vector<std::string>& overrides) {
  for (const std::string& kv : overrides) {
    const std::size_t eq = kv.find('=');
    if (eq == std::string::npos) throw UsageError(fmt::format("--set: '{}' must be KEY=VALUE", kv));
    scenario::apply_override(scenario, kv.substr(0, eq), kv.substr(eq + 1));
  }
}

std::uint64_t parse_seed(const std::string& text, std::uint64_t fallback) {
  if (text.empty()) return fallback;
  const double s = parse_number("--seed", text);
  if (s < 0 || s != std::floor(s) || s > 9e15) {
    throw UsageError(fmt::format("--seed: '{}' must be a non-negative integer", text));
  }
  return static_cast<std::uint64_t>(s);
}

}  // namespace clfnav::app
