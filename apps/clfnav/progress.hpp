#pragma once
// Progress of long runs on stderr (`suite`, `simulate`): one line redrawn in
// place when stderr is a terminal, plain lines every few seconds otherwise
// (CI logs, pipes); --quiet turns it off.

#include <chrono>
#include <cstdio>
#include <string>

#include <CLI/CLI.hpp>

namespace clfnav::app {

/// How progress is shown.
struct ProgressOptions {
  bool quiet{false};  ///< show nothing.
  /// Force the terminal form (true) or the plain one (false); unset: the
  /// terminal form exactly when stderr is a terminal.
  int terminal{-1};
  /// [s] between plain lines (and before the first one: runs shorter than
  /// this print none). 0: a line at every update.
  double plain_period{5.0};
};

/// One progress display. Not thread-safe: its owner locks.
class ProgressLine {
 public:
  explicit ProgressLine(ProgressOptions options, std::FILE* out = stderr);
  ~ProgressLine();
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  /// Shows @p text: redrawn at most 10 times a second on a terminal (after
  /// the first second), printed as a line every plain_period otherwise.
  void update(const std::string& text);
  /// Ends the display: @p text (when not empty) as a last line in both forms;
  /// on a terminal the progress line is erased first.
  void finish(const std::string& text = {});

  /// [s] wall time since the display started.
  [[nodiscard]] double elapsed() const;
  /// The terminal form (a line redrawn in place) is in use.
  [[nodiscard]] bool terminal() const noexcept { return terminal_; }

 private:
  ProgressOptions options_;
  std::FILE* out_;
  bool terminal_;
  bool drawn_{false};  ///< a terminal line is on screen.
  bool finished_{false};
  double last_{-1.0};  ///< [s] when the last line or redraw was shown.
  std::chrono::steady_clock::time_point start_;
};

/// Adds --quiet and --progress-every to @p cmd, into @p options; @p what
/// says what the progress shows.
void add_progress_options(CLI::App& cmd, ProgressOptions& options, const std::string& what);

/// "1:05", "12 s", "1:02:03": a duration for a person.
[[nodiscard]] std::string format_duration(double seconds);

}  // namespace clfnav::app
