#pragma once
// Helpers shared by the clfnav verbs: strict parsing of option values and
// the error type that main() turns into "one line on stderr, exit 2".

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace clfnav::app {

/// Bad usage: main() prints "clfnav: error: <what>" and exits with status 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Exit statuses of the tool.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;

/// Parses the whole of @p text as a finite number; throws UsageError naming
/// @p option and the text.
[[nodiscard]] double parse_number(std::string_view option, std::string_view text);

/// Parses exactly @p count comma-separated finite numbers ("1,2,0.5").
[[nodiscard]] std::vector<double> parse_numbers(std::string_view option, std::string_view text,
                                                std::size_t count);

/// Throws UsageError unless @p value is finite and > 0.
void require_positive_option(std::string_view option, double value);

/// Creates directory @p path (and parents); throws std::runtime_error on failure.
void ensure_directory(const std::string& path);

}  // namespace clfnav::app
