#pragma once
// `clfnav simulate`: the reactive planning system with the ALIP biped in
// lockstep simulated time on a scenario; `clfnav suite`: every scenario of a
// folder, in parallel.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <clfnav/scenario/scenario.hpp>
#include <clfnav/system/lockstep.hpp>
#include <clfnav/system/run_record.hpp>

namespace clfnav::app {

/// One simulated scenario run.
struct SimulationOutcome {
  std::string name;
  std::uint64_t seed{0};
  system::SimResult result;
  double wall_time{0.0};     ///< [s]
  system::RunRecord record;  ///< as summary.json has it.
};

/// A scenario ready to run: its world and the system's configuration
/// (config.world points into world, so the object does not move).
struct PreparedRun {
  scenario::Scenario scenario;
  scenario::LoadedWorld world{map::GridMap({0.05, {0, 0}, 1, 1}), {}, {}, {}};
  system::SimConfig config;
  std::uint64_t seed{0};
};

/// Loads @p scenario_path with @p overrides and @p seed_text (empty: the
/// scenario's seed). Throws UsageError / FormatError for bad input.
std::unique_ptr<PreparedRun> prepare_run(const std::string& scenario_path,
                                         const std::string& seed_text,
                                         const std::vector<std::string>& overrides);

/// How a scenario is run.
struct RunOptions {
  bool realtime{false};  ///< threads at the configured rates in wall time (else lockstep).
  bool animate{false};   ///< also write run.mp4 (cairo frames through ffmpeg).
  /// Told of a run's progress (may be empty): once per simulated second in
  /// lockstep, four times a second from another thread in real time.
  system::ProgressSink progress;
};

/// Loads @p scenario_path, applies @p overrides and @p seed_text (empty: the
/// scenario's seed), runs it (lockstep unless options.realtime) and writes
/// summary.json, trajectory.csv, commands.csv, run.png and commands.png (and
/// run.mp4 with options.animate) into @p out_dir. Throws UsageError /
/// FormatError for bad input (including turn missions).
SimulationOutcome simulate_scenario(const std::string& scenario_path, const std::string& seed_text,
                                    const std::vector<std::string>& overrides,
                                    const std::string& out_dir, const RunOptions& options = {});

std::function<int()> add_simulate_command(CLI::App& app);

}  // namespace clfnav::app
