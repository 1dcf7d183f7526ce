// How much faster than real time the lockstep system runs (paper Sec. V in
// simulated time): for every scenario of a folder, the first S seconds of
// the mission are simulated R times per planner budget, and the median
// factor (simulated s per wall s) is printed with the share of wall time the
// planning cycles took. Side by side in one run, as the budgets compete for
// the same cores.
//
// Usage: realtime_factor [SCENARIO_DIR] [--seconds S] [--repeats R] [--iterations N,...]
//                        [--stall K,...] [--set KEY=VALUE ...] [--vs KEY=VALUE ...]
// Every (iterations, stall) pair is a column: N iterations per cycle at most,
// a cycle ending after K iterations without a 1 % improvement (0: never).
// --seconds inf simulates whole missions (up to each scenario's time limit).
// --set overrides a scenario key for every column (as the CLI's --set); each
// --vs "KEY=VALUE [KEY=VALUE ...]" adds the same columns again with those
// overrides on top, interleaved with the others, so that configurations are
// compared side by side.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <clfnav/scenario/scenario.hpp>
#include <clfnav/system/lockstep.hpp>

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}

/// The space-separated words of @p text (one --vs may hold several KEY=VALUE).
std::vector<std::string> split_overrides(const std::string& text) {
  std::vector<std::string> out;
  std::size_t at = 0;
  while (at < text.size()) {
    const std::size_t end = std::min(text.find(' ', at), text.size());
    if (end > at) out.push_back(text.substr(at, end - at));
    at = end + 1;
  }
  return out;
}

std::vector<std::size_t> parse_list(const std::string& text) {
  std::vector<std::size_t> out;
  std::size_t at = 0;
  while (at < text.size()) {
    const std::size_t comma = text.find(',', at);
    out.push_back(std::stoul(text.substr(at, comma - at)));
    if (comma == std::string::npos) break;
    at = comma + 1;
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  std::string dir = CLFNAV_SOURCE_DIR "/scenarios";
  double seconds = 60.0;
  int repeats = 3;
  std::vector<std::size_t> budgets{150};
  std::vector<std::size_t> stalls{40, 0};
  std::vector<std::string> sets;
  std::vector<std::string> variants{""};  // "" : the scenario as loaded (with --set)
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--seconds" && i + 1 < argc) {
      seconds = std::atof(argv[++i]);
    } else if (a == "--repeats" && i + 1 < argc) {
      repeats = std::max(1, std::atoi(argv[++i]));
    } else if (a == "--iterations" && i + 1 < argc) {
      budgets = parse_list(argv[++i]);
    } else if (a == "--stall" && i + 1 < argc) {
      stalls = parse_list(argv[++i]);
    } else if (a == "--set" && i + 1 < argc) {
      sets.emplace_back(argv[++i]);
    } else if (a == "--vs" && i + 1 < argc) {
      variants.emplace_back(argv[++i]);
    } else if (!a.empty() && a[0] != '-') {
      dir = a;
    } else {
      std::fprintf(stderr,
                   "usage: realtime_factor [DIR] [--seconds S] [--repeats R] [--iterations N,...] "
                   "[--stall K,...] [--set K=V ...] [--vs K=V ...]\n");
      return 2;
    }
  }
  if (!(seconds > 0.0) || budgets.empty() || stalls.empty()) {
    std::fprintf(stderr,
                 "realtime_factor: --seconds must be > 0, --iterations and --stall non-empty\n");
    return 2;
  }
  std::vector<std::string> files;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.path().extension() == ".yaml") files.push_back(e.path().string());
  std::sort(files.begin(), files.end());
  // Every override is KEY=VALUE (a --vs may hold several, space-separated).
  std::vector<std::string> words;
  for (const auto* groups : {&sets, &variants})
    for (const std::string& group : *groups)
      for (std::string& kv : split_overrides(group)) words.push_back(std::move(kv));
  for (const std::string& kv : words) {
    if (kv.find('=') == std::string::npos) {
      std::fprintf(stderr, "realtime_factor: --set and --vs take KEY=VALUE, got '%s'\n",
                   kv.c_str());
      return 2;
    }
  }
  struct Column {
    std::size_t iterations, stall, variant;
  };
  std::vector<Column> columns;
  for (std::size_t v = 0; v < variants.size(); ++v)
    for (std::size_t b : budgets)
      for (std::size_t k : stalls) columns.push_back({b, k, v});
  const auto apply = [](clfnav::scenario::Scenario& scene, const std::string& overrides) {
    for (const std::string& kv : split_overrides(overrides)) {
      const std::size_t eq = kv.find('=');
      clfnav::scenario::apply_override(scene, std::string_view(kv).substr(0, eq),
                                       std::string_view(kv).substr(eq + 1));
    }
  };
  std::printf("| scenario |");
  for (const Column& c : columns) {
    std::printf(" x real time, %zu it/cycle, stall %zu%s%s | planner share |", c.iterations,
                c.stall, c.variant > 0 ? ", " : "", variants[c.variant].c_str());
  }
  std::printf("\n| --- |");
  for (std::size_t k = 0; k < columns.size(); ++k) std::printf(" --- | --- |");
  std::printf("\n");
  for (const std::string& file : files) {
    clfnav::scenario::Scenario s = clfnav::scenario::load_scenario(file);
    for (const std::string& kv : sets) apply(s, kv);
    std::vector<clfnav::scenario::Scenario> scenes(variants.size(), s);
    std::vector<clfnav::scenario::LoadedWorld> worlds;
    for (std::size_t v = 0; v < variants.size(); ++v) {
      apply(scenes[v], variants[v]);
      worlds.push_back(clfnav::scenario::load_world(scenes[v]));
    }
    std::printf("| %s |", s.name.c_str());
    std::vector<std::vector<double>> factors(columns.size()), shares(columns.size());
    // Repeats interleave the columns, so that they share the machine's moods.
    for (int r = 0; r < repeats; ++r) {
      for (std::size_t col = 0; col < columns.size(); ++col) {
        const clfnav::scenario::Scenario& scene = scenes[columns[col].variant];
        clfnav::system::SimConfig c =
            clfnav::scenario::make_sim_config(scene, worlds[columns[col].variant], scene.seed);
        c.system.time_limit = std::min(seconds, scene.system.time_limit);
        c.system.planner_iterations = columns[col].iterations;
        c.system.planner_stall_iterations = columns[col].stall;
        const auto t0 = std::chrono::steady_clock::now();
        const clfnav::system::SimResult res = clfnav::system::run_lockstep(c);
        const double wall =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        double planning = 0.0;
        for (const auto& cycle : res.cycles) planning += cycle.wall_ms / 1e3;
        factors[col].push_back(res.sim_time / wall);
        shares[col].push_back(planning / wall);
      }
    }
    for (std::size_t col = 0; col < columns.size(); ++col)
      std::printf(" %.0f | %.0f %% |", median(factors[col]), 100.0 * median(shares[col]));
    std::printf("\n");
    std::fflush(stdout);
  }
  return 0;
}
