#pragma once
// Options shared by the verbs that run a scenario: --set overrides and --seed.

#include <cstdint>
#include <string>
#include <vector>

#include <clfnav/scenario/scenario.hpp>

namespace clfnav::app {

/// Applies each "section.key=value" of @p overrides; throws UsageError for a
/// malformed entry and FormatError (naming the key) for a bad key or value.
void apply_overrides(scenario::Scenario& scenario, const std::vector<std::string>& overrides);

/// The seed given as @p text (an integer >= 0), or @p fallback when empty.
[[nodiscard]] std::uint64_t parse_seed(const std::string& text, std::uint64_t fallback);

}  // namespace clfnav::app
