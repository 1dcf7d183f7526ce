#include "clfnav/suite_command.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <clfnav/scenario/scenario.hpp>

#include "clfnav/cli_util.hpp"
#include "clfnav/plan_command.hpp"
#include "clfnav/progress.hpp"
#include "clfnav/simulate_command.hpp"

namespace clfnav::app {
namespace {

struct SuiteOptions {
  std::string dir;
  std::string out{"suite_out"};
  std::string jobs{"2"};
  std::string seeds{"1"};
  std::vector<std::string> overrides;
  ProgressOptions progress;
};

/// One run of the suite: its record, or why it could not run.
struct Row {
  enum class Kind { kRun, kUnsupported, kError };
  std::string scenario;  ///< the file's stem (the run's folder is SCENARIO_seedN).
  std::uint64_t seed{0};
  Kind kind{Kind::kRun};
  std::string problem;  ///< why a run is unsupported or failed with an error.
  system::RunRecord record;

  [[nodiscard]] bool completed() const {
    return kind == Kind::kRun && record.status == system::RunStatus::kCompleted;
  }
  [[nodiscard]] std::size_t collisions() const { return record.collisions.value_or(0); }
  [[nodiscard]] double distance() const { return record.distance_travelled_m.value_or(0.0); }
  [[nodiscard]] double real_time_factor() const {
    return record.wall_time_s > 0.0 ? record.time_s / record.wall_time_s : 0.0;
  }
  [[nodiscard]] std::string status() const {
    if (kind == Kind::kUnsupported) return "unsupported";
    if (kind == Kind::kError) return "error";
    return std::string(system::to_string(record.status));
  }
  [[nodiscard]] const std::string& reason() const {
    return kind == Kind::kRun ? record.reason : problem;
  }
  /// The waypose switch jumps' mean and largest.
  [[nodiscard]] std::pair<double, double> switch_jumps() const {
    double mean = 0.0, largest = 0.0;
    for (const double jump : record.waypose_switch_jumps) {
      largest = std::max(largest, jump);
      mean += jump / static_cast<double>(record.waypose_switch_jumps.size());
    }
    return {mean, largest};
  }
  /// suite.json's row: the run record (its scenario the file's stem) and the
  /// switch jumps' mean and largest; or why the run could not run.
  [[nodiscard]] nlohmann::json to_json() const {
    if (kind != Kind::kRun)
      return {{"scenario", scenario}, {"seed", seed}, {"status", status()}, {"reason", problem}};
    nlohmann::json row = nlohmann::json::parse(system::to_json(record, -1));
    row["scenario"] = scenario;
    const auto [mean, largest] = switch_jumps();
    row["waypose_switch_jump_mean"] = mean;
    row["waypose_switch_jump_max"] = largest;
    return row;
  }
};

int run_suite(const SuiteOptions& o) {
  const double jobs_d = parse_number("--jobs", o.jobs);
  const double seeds_d = parse_number("--seeds", o.seeds);
  if (jobs_d < 1 || jobs_d > 64 || jobs_d != std::floor(jobs_d))
    throw UsageError(fmt::format("--jobs: '{}' must be an integer in [1, 64]", o.jobs));
  if (seeds_d < 1 || seeds_d > 1000 || seeds_d != std::floor(seeds_d))
    throw UsageError(fmt::format("--seeds: '{}' must be an integer in [1, 1000]", o.seeds));
  std::vector<std::string> scenarios;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(o.dir, error)) {
    if (entry.path().extension() == ".yaml") scenarios.push_back(entry.path().string());
  }
  if (error)
    throw UsageError(fmt::format("{}: cannot read the folder: {}", o.dir, error.message()));
  if (scenarios.empty()) throw UsageError(fmt::format("{}: no .yaml scenarios", o.dir));
  std::sort(scenarios.begin(), scenarios.end());
  const auto seeds = static_cast<std::size_t>(seeds_d);
  std::vector<Row> rows(scenarios.size() * seeds);
  ensure_directory(o.out);
  std::atomic<std::size_t> next{0};
  std::mutex print;  ///< guards line, done, failed, unsupported and last.
  ProgressLine line(o.progress);
  std::size_t done = 0, failed = 0, unsupported = 0;
  std::string last;  ///< the run finished last.
  // Runs done of all, failures so far, and the time left at the pace so far
  // (runs differ: an estimate). Called with print held.
  const auto progress_text = [&] {
    const double elapsed = line.elapsed();
    const double left =
        elapsed / static_cast<double>(done) * static_cast<double>(rows.size() - done);
    return fmt::format("suite: {}/{} runs done, {} failed{}, {} elapsed, about {} left (last: {})",
                       done, rows.size(), failed,
                       unsupported > 0 ? fmt::format(", {} unsupported", unsupported) : "",
                       format_duration(elapsed), format_duration(left), last);
  };
  const auto worker = [&] {
    for (std::size_t i = next++; i < rows.size(); i = next++) {
      const std::string& path = scenarios[i / seeds];
      const std::size_t k = i % seeds;
      Row& row = rows[i];
      row.scenario = std::filesystem::path(path).stem().string();
      try {
        const scenario::Scenario s = scenario::load_scenario(path);
        row.seed = s.seed + k;
        const SimulationOutcome out =
            simulate_scenario(path, std::to_string(row.seed), o.overrides,
                              fmt::format("{}/{}_seed{}", o.out, row.scenario, row.seed));
        row.record = out.record;
      } catch (const UsageError& e) {
        row.kind = Row::Kind::kUnsupported;
        row.problem = e.what();
      } catch (const io::FormatError& e) {
        row.kind = Row::Kind::kUnsupported;
        row.problem = e.what();
      } catch (const std::exception& e) {
        row.kind = Row::Kind::kError;
        row.problem = e.what();
      }
      const std::lock_guard<std::mutex> lock(print);
      ++done;
      if (row.kind == Row::Kind::kUnsupported)
        ++unsupported;
      else if (!row.completed() || row.collisions() > 0)
        ++failed;
      last = fmt::format("{} seed {}", row.scenario, row.seed);
      line.update(progress_text());
    }
  };
  std::vector<std::thread> pool;
  for (std::size_t j = 0; j < static_cast<std::size_t>(jobs_d); ++j) pool.emplace_back(worker);
  {
    // On a terminal the line is redrawn every second between runs too, so
    // that the elapsed time and the estimate do not freeze on long runs.
    std::jthread ticker;
    if (line.terminal()) {
      ticker = std::jthread([&](const std::stop_token& token) {
        while (!token.stop_requested()) {
          std::this_thread::sleep_for(std::chrono::seconds(1));
          const std::lock_guard<std::mutex> lock(print);
          if (done > 0) line.update(progress_text());
        }
      });
    }
    for (auto& t : pool) t.join();
  }
  line.finish(fmt::format("suite: {} runs in {}, {} failed{}", rows.size(),
                          format_duration(line.elapsed()), failed,
                          unsupported > 0 ? fmt::format(", {} unsupported", unsupported) : ""));

  nlohmann::json j;
  std::size_t supported = 0, completed = 0, collisions = 0;
  std::string md =
      "| scenario | seed | status | sim time [s] | wall time [s] | x real time | distance [m] | "
      "collisions | min clearance [m] | max abs dv_x [m/s] | max abs d yaw rate [rad/s] | "
      "switch jump mean / max | stop-and-go |\n"
      "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const Row& r : rows) {
    j["runs"].push_back(r.to_json());
    if (r.kind != Row::Kind::kUnsupported) ++supported;
    if (r.completed()) ++completed;
    collisions += r.collisions();
    const system::RunRecord& rec = r.record;
    const auto [mean_jump, max_jump] = r.switch_jumps();
    md += fmt::format(
        "| {} | {} | {} | {:.1f} | {:.2f} | {:.0f} | {:.1f} | {} | {} | {:.3f} | {:.3f} | {:.3f} / "
        "{:.3f} | {} |\n",
        r.scenario, r.seed,
        r.completed() || r.reason().empty() ? r.status() : r.status() + ": " + r.reason(),
        rec.time_s, rec.wall_time_s, r.real_time_factor(), r.distance(),
        rec.collisions ? fmt::format("{}", *rec.collisions) : "-",
        rec.min_clearance_m ? fmt::format("{:.2f}", *rec.min_clearance_m) : "-", rec.max_abs_dvx,
        rec.max_abs_dyaw_rate, mean_jump, max_jump, rec.stop_and_go_events);
  }
  // One line per scenario over its seeds.
  md +=
      "\n| scenario | runs | completed | mean time [s] | mean distance [m] | collisions | mean x "
      "real time |\n| --- | --- | --- | --- | --- | --- | --- |\n";
  for (std::size_t i = 0; i < rows.size(); i += seeds) {
    std::size_t n_done = 0, n_coll = 0;
    double time = 0.0, dist = 0.0, factor = 0.0;
    for (std::size_t k = i; k < i + seeds; ++k) {
      n_done += rows[k].completed() ? 1 : 0;
      n_coll += rows[k].collisions();
      time += rows[k].record.time_s / static_cast<double>(seeds);
      dist += rows[k].distance() / static_cast<double>(seeds);
      factor += rows[k].real_time_factor() / static_cast<double>(seeds);
    }
    md += fmt::format("| {} | {} | {} | {:.1f} | {:.1f} | {} | {:.0f} |\n", rows[i].scenario, seeds,
                      n_done, time, dist, n_coll, factor);
  }
  j["supported_runs"] = supported;
  j["completed_runs"] = completed;
  j["collisions"] = collisions;
  j["success_rate"] =
      supported == 0 ? 0.0 : static_cast<double>(completed) / static_cast<double>(supported);
  std::ofstream(o.out + "/suite.json") << j.dump(2) << "\n";
  std::ofstream(o.out + "/suite.md") << md;
  std::printf("%s\n%s\n%zu of %zu supported runs completed, %zu collisions\n",
              (o.out + "/suite.json").c_str(), (o.out + "/suite.md").c_str(), completed, supported,
              collisions);
  return completed == supported && collisions == 0 ? kExitOk : kExitNoPlan;
}

}  // namespace

std::function<int()> add_suite_command(CLI::App& app) {
  auto o = std::make_shared<SuiteOptions>();
  CLI::App* cmd = app.add_subcommand(
      "suite",
      "Simulate every scenario of a folder for several seeds in parallel; writes suite.json, "
      "suite.md and "
      "each run's outputs. Exit 3 unless every supported run completes without collisions.");
  cmd->add_option("dir", o->dir, "Folder of scenario YAML files")->required();
  cmd->add_option("--out", o->out, "Output folder (default suite_out)")->type_name("DIR");
  cmd->add_option("--jobs", o->jobs, "Parallel runs (default 2)")->type_name("N");
  cmd->add_option("--set", o->overrides,
                  "Override a parameter in every run, e.g. --set reactive.tracker=pure_pursuit "
                  "(repeatable)")
      ->type_name("KEY=VALUE");
  cmd->add_option("--seeds", o->seeds, "Seeds per scenario: its seed, seed + 1, ... (default 1)")
      ->type_name("K");
  add_progress_options(*cmd, o->progress,
                       "Progress on stderr: runs done of all, failures so far and an estimate of "
                       "the time left");
  return [o] {
    return run_suite(*o);
  };
}

}  // namespace clfnav::app
