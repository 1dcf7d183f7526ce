// CLF-RRT* throughput on 8 m local maps of the scenario suite, and the cost
// of one iteration as the tree grows (1k, 10k, 100k nodes).
#include <memory>
#include <string>

#include <benchmark/benchmark.h>

#include <clfnav/io/scenario.hpp>
#include <clfnav/planning/planner.hpp>

namespace {

using namespace clfnav;

struct Problem {
  map::LocalMap local;
  Pose2 start;
  Vec2 goal;
};

Problem problem(const std::string& scenario) {
  const io::Scenario s =
      io::load_scenario(std::string(CLFNAV_SOURCE_DIR) + "/scenarios/" + scenario);
  const io::LoadedWorld w = io::load_world(s);
  map::LocalMapParams mp = w.map_params;
  mp.side = 8.0;
  Problem p{map::LocalMapBuilder(mp).build(w.map, w.start), w.start, {}};
  p.goal = planning::clip_goal_to_local_map(p.local, w.start.position(), w.goals.front(), 0.5);
  return p;
}

void report(benchmark::State& state, const planning::ClfRrtStar& planner) {
  const auto& st = planner.stats();
  const auto it = static_cast<double>(planner.iterations());
  state.counters["tree"] = static_cast<double>(planner.tree().size());
  state.counters["rollouts_per_it"] = static_cast<double>(st.rollouts) / it;
  state.counters["resteered_per_it"] = static_cast<double>(st.resteered) / it;
  state.counters["parent_steers_per_it"] = static_cast<double>(st.parent_steers) / it;
  state.counters["rewire_steers_per_it"] = static_cast<double>(st.rewire_steers) / it;
}

/// Iterations per second from a fresh tree, 2000 iterations per repetition.
void BM_PlannerIterations(benchmark::State& state, const char* scenario) {
  const Problem p = problem(scenario);
  planning::ClfRrtStar planner(planning::PlannerParams{}, clf::ClfParams{}, RobotParams{});
  std::uint64_t seed = 1;
  for (auto _ : state) {
    state.PauseTiming();
    planner.reset(p.local, p.start, p.goal, seed++);
    state.ResumeTiming();
    planning::StopCondition stop;
    stop.max_iterations = 2000;
    benchmark::DoNotOptimize(planner.solve(stop).cost);
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * 2000);
  report(state, planner);
}
BENCHMARK_CAPTURE(BM_PlannerIterations, indoor, "indoor_cluttered_a.yaml")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PlannerIterations, outdoor, "outdoor_undulating_2.yaml")
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PlannerIterations, wave, "wave_field.yaml")->Unit(benchmark::kMillisecond);

/// The cost of one more iteration on a tree grown to range(0) nodes.
void BM_IterationAtTreeSize(benchmark::State& state) {
  const Problem p = problem("outdoor_undulating_2.yaml");
  planning::PlannerParams params;
  params.max_nodes = 1'000'000;
  planning::ClfRrtStar planner(params, clf::ClfParams{}, RobotParams{});
  planner.reset(p.local, p.start, p.goal, 3);
  const auto target = static_cast<std::size_t>(state.range(0));
  planning::StopCondition grow;
  grow.max_iterations = 1;
  while (planner.tree().size() < target) (void)planner.solve(grow);
  planning::StopCondition batch;
  batch.max_iterations = 200;
  for (auto _ : state) benchmark::DoNotOptimize(planner.solve(batch).cost);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * 200);
  report(state, planner);
}
BENCHMARK(BM_IterationAtTreeSize)
    ->Arg(1000)
    ->Arg(10000)
    ->Arg(100000)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
