#include "clfnav/progress.hpp"

#include <cmath>

#include <fmt/format.h>
#include <unistd.h>

namespace clfnav::app {

ProgressLine::ProgressLine(ProgressOptions options, std::FILE* out)
    : options_(options),
      out_(out),
      terminal_(options.terminal >= 0 ? options.terminal != 0 : isatty(fileno(out)) != 0),
      start_(std::chrono::steady_clock::now()) {}

ProgressLine::~ProgressLine() {
  if (!finished_) finish();
}

double ProgressLine::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void ProgressLine::update(const std::string& text) {
  if (options_.quiet || finished_) return;
  const double now = elapsed();
  if (terminal_) {
    // A run shorter than a second never flashes a line; then 10 redraws a second.
    if (now < 1.0 || (last_ >= 0.0 && now - last_ < 0.1)) return;
    // Carriage return, the text, and "erase to the end of the line".
    std::fprintf(out_, "\r%s\x1b[K", text.c_str());
    drawn_ = true;
  } else {
    const double since = last_ < 0.0 ? now : now - last_;
    if (since < options_.plain_period) return;
    std::fprintf(out_, "%s\n", text.c_str());
  }
  std::fflush(out_);
  last_ = now;
}

void ProgressLine::finish(const std::string& text) {
  if (finished_) return;
  finished_ = true;
  if (options_.quiet) return;
  if (drawn_) std::fprintf(out_, "\r\x1b[K");
  if (!text.empty()) std::fprintf(out_, "%s\n", text.c_str());
  std::fflush(out_);
}

void add_progress_options(CLI::App& cmd, ProgressOptions& options, const std::string& what) {
  cmd.add_flag("--quiet", options.quiet, "No progress on stderr");
  cmd.add_option("--progress-every", options.plain_period,
                 what +
                     ". On a terminal one line is redrawn in place; otherwise (a log, a pipe) a "
                     "line is printed every S seconds, the first after S: shorter runs print "
                     "none (default 5; 0: at every update)")
      ->type_name("S")
      ->check(CLI::NonNegativeNumber);
}

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0.0) return "?";
  const auto s = static_cast<long long>(std::llround(seconds));
  if (s < 60) return fmt::format("{} s", s);
  if (s < 3600) return fmt::format("{}:{:02}", s / 60, s % 60);
  return fmt::format("{}:{:02}:{:02}", s / 3600, (s / 60) % 60, s % 60);
}

}  // namespace clfnav::app
