// Our CLF-RRT* against OMPL's RRT* (SE(2) with Reeds-Shepp and Dubins
// curves) on the same local maps, starts, goals and footprint validity
// check, over many seeds, in one process. Both optimise path length here
// (ours with k_t = 0 and lateral_weight = 1) so that costs compare.
//
// Usage: compare_ompl [--seeds N] [--budget S] [--json FILE]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <sys/wait.h>
#include <unistd.h>

#include <clfnav/planning/planner.hpp>
#include <clfnav/scenario/scenario.hpp>

namespace {

using namespace clfnav;
namespace ob = ompl::base;
namespace og = ompl::geometric;

const double kCheckpoints[] = {0.02, 0.05, 0.2, 1.0};

struct Problem {
  std::string name;
  map::LocalMap local;
  Pose2 start;
  Vec2 goal;
  double footprint{0.2};
};

/// One run: improvements over time and work done.
struct Run {
  std::vector<std::pair<double, double>> history;  // (s, path length)
  double iterations_per_second{0.0};
  bool crashed{false};  ///< the planner aborted (OMPL 1.5's Dubins asserts on some inputs)
};

Problem make_problem(const std::string& scenario) {
  const scenario::Scenario s =
      scenario::load_scenario(std::string(CLFNAV_SOURCE_DIR) + "/scenarios/" + scenario);
  const scenario::LoadedWorld w = scenario::load_world(s);
  map::LocalMapParams mp = w.map_params;
  mp.side = 8.0;
  Problem p{s.name,
            map::LocalMapBuilder(mp).build(w.map, w.start),
            w.start,
            {},
            s.robot.footprint_radius};
  p.goal = planning::clip_goal_to_local_map(p.local, w.start.position(), w.goals.front(),
                                            p.footprint + 0.1);
  return p;
}

Run run_ours(const Problem& p, std::uint64_t seed, double budget) {
  planning::PlannerParams params;
  params.k_t = 0.0;
  params.lateral_weight = 1.0;
  RobotParams robot;
  robot.footprint_radius = p.footprint;
  planning::ClfRrtStar planner(params, clf::ClfParams{}, robot);
  Run run;
  if (planner.reset(p.local, p.start, p.goal, seed) != planning::PlanStatus::kReady) return run;
  planning::StopCondition stop;
  stop.time_budget = budget;
  const auto t0 = std::chrono::steady_clock::now();
  const planning::Plan plan = planner.solve(stop);
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  run.history = plan.cost_history;
  run.iterations_per_second = static_cast<double>(plan.iterations) / elapsed;
  return run;
}

Run run_ompl(const Problem& p, std::uint64_t seed, double budget, bool reeds_shepp) {
  ompl::RNG::setSeed(seed == 0 ? 1 : static_cast<std::uint_fast32_t>(seed));
  constexpr double kTurningRadius = 0.5;
  ob::StateSpacePtr space =
      reeds_shepp ? ob::StateSpacePtr(std::make_shared<ob::ReedsSheppStateSpace>(kTurningRadius))
                  : ob::StateSpacePtr(std::make_shared<ob::DubinsStateSpace>(kTurningRadius, true));
  const map::GridGeometry& g = p.local.geometry();
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, g.origin.x);
  bounds.setHigh(0, g.origin.x + g.size_x());
  bounds.setLow(1, g.origin.y);
  bounds.setHigh(1, g.origin.y + g.size_y());
  space->as<ob::SE2StateSpace>()->setBounds(bounds);
  og::SimpleSetup ss(space);
  const map::LocalMap* local = &p.local;
  const double footprint = p.footprint;
  ss.setStateValidityChecker([local, footprint](const ob::State* s) {
    const auto* se2 = s->as<ob::SE2StateSpace::StateType>();
    return local->is_free({se2->getX(), se2->getY()}, footprint);
  });
  // Check motions every 2.5 cm (the resolution is a fraction of the extent).
  ss.getSpaceInformation()->setStateValidityCheckingResolution(0.025 / space->getMaximumExtent());
  ob::ScopedState<ob::SE2StateSpace> start(space), goal(space);
  start->setXY(p.start.x, p.start.y);
  start->setYaw(p.start.theta);
  goal->setXY(p.goal.x, p.goal.y);
  goal->setYaw(std::atan2(p.goal.y - p.start.y, p.goal.x - p.start.x));
  ss.setStartAndGoalStates(start, goal, 0.3);
  auto planner = std::make_shared<og::RRTstar>(ss.getSpaceInformation());
  ss.setPlanner(planner);
  ss.setOptimizationObjective(
      std::make_shared<ob::PathLengthOptimizationObjective>(ss.getSpaceInformation()));
  Run run;
  const auto t0 = std::chrono::steady_clock::now();
  ss.getProblemDefinition()->setIntermediateSolutionCallback(
      [&run, t0](const ob::Planner*, const std::vector<const ob::State*>&, const ob::Cost cost) {
        const double t =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        if (run.history.empty() || cost.value() < run.history.back().second)
          run.history.emplace_back(t, cost.value());
      });
  ss.setup();
  const ob::PlannerStatus status = ss.solve(budget);
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (status != ob::PlannerStatus::EXACT_SOLUTION)
    run.history.clear();  // approximate does not count
  run.iterations_per_second = planner->numIterations() / elapsed;
  return run;
}

/// Runs OMPL in a child process so that an assertion in OMPL (seen with
/// its Dubins space) counts as a failed run instead of ending the benchmark.
Run run_ompl_isolated(const Problem& p, std::uint64_t seed, double budget, bool reeds_shepp) {
  int fd[2];
  if (pipe(fd) != 0) return run_ompl(p, seed, budget, reeds_shepp);
  const pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    const Run run = run_ompl(p, seed, budget, reeds_shepp);
    const std::size_t n = run.history.size();
    [[maybe_unused]] ssize_t w = write(fd[1], &run.iterations_per_second, sizeof(double));
    w = write(fd[1], &n, sizeof(n));
    for (const auto& [t, c] : run.history) {
      w = write(fd[1], &t, sizeof(double));
      w = write(fd[1], &c, sizeof(double));
    }
    close(fd[1]);
    _exit(0);
  }
  close(fd[1]);
  Run run;
  std::size_t n = 0;
  bool ok = read(fd[0], &run.iterations_per_second, sizeof(double)) == sizeof(double) &&
            read(fd[0], &n, sizeof(n)) == sizeof(n);
  for (std::size_t i = 0; ok && i < n; ++i) {
    double t = 0.0, c = 0.0;
    ok = read(fd[0], &t, sizeof(double)) == sizeof(double) &&
         read(fd[0], &c, sizeof(double)) == sizeof(double);
    if (ok) run.history.emplace_back(t, c);
  }
  close(fd[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (!ok || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    run = Run{};
    run.crashed = true;
  }
  return run;
}

double cost_at(const Run& run, double t) {
  double c = std::numeric_limits<double>::quiet_NaN();
  for (const auto& [time, cost] : run.history) {
    if (time <= t) c = cost;
  }
  return c;
}

/// Median and quartiles of the finite values (NaN when none).
struct Quartiles {
  double q1, median, q3;
  std::size_t count;
};
Quartiles quartiles(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return {NAN, NAN, NAN, 0};
  std::sort(v.begin(), v.end());
  const auto at = [&](double q) {
    return v[static_cast<std::size_t>(std::lround(q * static_cast<double>(v.size() - 1)))];
  };
  return {at(0.25), at(0.5), at(0.75), v.size()};
}

}  // namespace

int main(int argc, char** argv) {
  int seeds = 20;
  double budget = 1.0;
  std::string json_path;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--seeds") == 0 && i + 1 < argc)
      seeds = std::atoi(argv[++i]);
    else if (std::strcmp(argv[i], "--budget") == 0 && i + 1 < argc)
      budget = std::atof(argv[++i]);
    else if (std::strcmp(argv[i], "--json") == 0 && i + 1 < argc)
      json_path = argv[++i];
    else {
      std::fprintf(stderr, "usage: compare_ompl [--seeds N] [--budget S] [--json FILE]\n");
      return 2;
    }
  }
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  const std::vector<std::string> scenarios{"indoor_cluttered_a.yaml",   "indoor_cluttered_b.yaml",
                                           "outdoor_undulating_1.yaml", "wave_field.yaml",
                                           "glass_loop.yaml",           "four_block_loop.yaml",
                                           "berlin_street.yaml"};
  std::vector<Problem> problems;
  for (const auto& s : scenarios) problems.push_back(make_problem(s));
  const char* planners[] = {"clfnav CLF-RRT*", "OMPL RRT* Reeds-Shepp", "OMPL RRT* Dubins"};
  nlohmann::json out;
  out["seeds"] = seeds;
  out["budget_s"] = budget;
  out["checkpoints_s"] = kCheckpoints;
  std::printf(
      "| planner | problem | success | first solution [ms] | iterations/s | cost@20ms | cost@50ms "
      "| cost@200ms | cost@1000ms |\n");
  std::printf("| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
  for (int k = 0; k < 3; ++k) {
    for (const Problem& p : problems) {
      std::vector<double> first, rate;
      std::vector<std::vector<double>> at(std::size(kCheckpoints));
      int success = 0;
      int crashes = 0;
      for (int s = 0; s < seeds; ++s) {
        const auto seed = static_cast<std::uint64_t>(s + 1);
        const Run run =
            k == 0 ? run_ours(p, seed, budget) : run_ompl_isolated(p, seed, budget, k == 1);
        crashes += run.crashed ? 1 : 0;
        if (!run.history.empty()) {
          ++success;
          first.push_back(1e3 * run.history.front().first);
        }
        rate.push_back(run.iterations_per_second);
        for (std::size_t c = 0; c < std::size(kCheckpoints); ++c)
          at[c].push_back(cost_at(run, kCheckpoints[c]));
      }
      const auto fq = quartiles(first);
      const auto rq = quartiles(rate);
      const std::string crash_note =
          crashes > 0 ? " (" + std::to_string(crashes) + " aborted)" : "";
      std::printf("| %s | %s | %d/%d%s | %.2f [%.2f, %.2f] | %.0f [%.0f, %.0f] |", planners[k],
                  p.name.c_str(), success, seeds, crash_note.c_str(), fq.median, fq.q1, fq.q3,
                  rq.median, rq.q1, rq.q3);
      nlohmann::json row;
      row["planner"] = planners[k];
      row["problem"] = p.name;
      row["success"] = success;
      row["aborted"] = crashes;
      row["time_to_first_solution_ms"] = {fq.q1, fq.median, fq.q3};
      row["iterations_per_second"] = {rq.q1, rq.median, rq.q3};
      for (std::size_t c = 0; c < std::size(kCheckpoints); ++c) {
        const auto q = quartiles(at[c]);
        std::printf(" %.2f [%.2f, %.2f] (%zu) |", q.median, q.q1, q.q3, q.count);
        row["cost_at_" + std::to_string(static_cast<int>(kCheckpoints[c] * 1000)) + "ms"] = {
            q.q1, q.median, q.q3, q.count};
      }
      std::printf("\n");
      std::fflush(stdout);
      out["rows"].push_back(row);
    }
  }
  if (!json_path.empty()) std::ofstream(json_path) << out.dump(2) << "\n";
  return 0;
}
