#include "clfnav/cli_util.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>

#include <fmt/format.h>

namespace clfnav::app {

double parse_number(std::string_view option, std::string_view text) {
  double value = 0.0;
  const char* begin = text.data();
  const char* end = text.data() + text.size();
  if (!text.empty() && *begin == '+') ++begin;
  const auto result = std::from_chars(begin, end, value);
  if (text.empty() || result.ec != std::errc() || result.ptr != end) {
    throw UsageError(fmt::format("{}: '{}' is not a number", option, text));
  }
  if (!std::isfinite(value)) {
    throw UsageError(fmt::format("{}: '{}' is not a finite number", option, text));
  }
  return value;
}

std::vector<double> parse_numbers(std::string_view option, std::string_view text,
                                  std::size_t count) {
  std::vector<double> values;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string_view part = text.substr(
        start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
    if (part.empty() || values.size() == count) {
      throw UsageError(
          fmt::format("{}: '{}' must be {} comma-separated numbers", option, text, count));
    }
    values.push_back(parse_number(option, part));
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  if (values.size() != count) {
    throw UsageError(
        fmt::format("{}: '{}' must be {} comma-separated numbers", option, text, count));
  }
  return values;
}

void require_positive_option(std::string_view option, double value) {
  if (!(std::isfinite(value) && value > 0.0)) {
    throw UsageError(fmt::format("{}: {} is invalid: must be a finite number > 0", option, value));
  }
}

void ensure_directory(const std::string& path) {
  std::error_code error;
  std::filesystem::create_directories(path, error);
  if (error) {
    throw std::runtime_error(
        fmt::format("cannot create directory '{}': {}", path, error.message()));
  }
}

}  // namespace clfnav::app
