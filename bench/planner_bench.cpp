// CLF-RRT* throughput on 8 m local maps of the scenario suite, and the cost
// of one iteration as the tree grows (1k, 10k, 100k nodes).
#include <memory>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include <clfnav/core/random.hpp>
#include <clfnav/planning/planner.hpp>
#include <clfnav/scenario/scenario.hpp>

namespace {

using namespace clfnav;

struct Problem {
  map::LocalMap local;
  Pose2 start;
  Vec2 goal;
};

Problem problem(const std::string& scenario) {
  const scenario::Scenario s =
      scenario::load_scenario(std::string(CLFNAV_SOURCE_DIR) + "/scenarios/" + scenario);
  const scenario::LoadedWorld w = scenario::load_world(s);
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
/// range(0) = 1: with the reactive loop's model in Steer (model_reactive).
void BM_PlannerIterations(benchmark::State& state, const char* scenario) {
  const Problem p = problem(scenario);
  planning::PlannerParams params;
  params.model_reactive = state.range(0) != 0;
  planning::ClfRrtStar planner(params, clf::ClfParams{}, RobotParams{});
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
    ->Arg(0)
    ->Arg(1)
    ->ArgNames({"model_reactive"})
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PlannerIterations, outdoor, "outdoor_undulating_2.yaml")
    ->Arg(0)
    ->Arg(1)
    ->ArgNames({"model_reactive"})
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_PlannerIterations, wave, "wave_field.yaml")
    ->Arg(0)
    ->Arg(1)
    ->ArgNames({"model_reactive"})
    ->Unit(benchmark::kMillisecond);

/// The planner's own Extend (kappa of its Steer, from random poses towards
/// random targets) with the CLF alone (0) or the reactive loop's model (1:
/// cruise speed, the robot's limits, the command ramp). samples_per_edge: each
/// sample is a collision and cost check.
void BM_PlannerExtend(benchmark::State& state) {
  planning::PlannerParams params;
  params.model_reactive = state.range(0) != 0;
  const clf::ClfParams clf;
  const planning::ClfRrtStar planner(params, clf, RobotParams{});
  clf::RolloutParams rp = planner.steer_params();
  rp.max_length = params.kappa;
  Rng rng(1234);
  struct Query {
    Pose2 pose;
    Vec2 target;
  };
  std::vector<Query> queries(256);
  for (Query& q : queries) {
    q.pose = {rng.uniform(-4, 4), rng.uniform(-4, 4), rng.uniform(-3.14, 3.14)};
    q.target = {rng.uniform(-4, 4), rng.uniform(-4, 4)};
  }
  clf::Rollout out;
  std::size_t i = 0;
  double samples = 0.0;
  for (auto _ : state) {
    const Query& q = queries[i++ & 255U];
    clf::rollout_into(q.pose, q.target, clf, rp, out);
    samples += static_cast<double>(out.samples.size());
    benchmark::DoNotOptimize(out.samples.data());
  }
  state.counters["samples_per_edge"] = samples / static_cast<double>(state.iterations());
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_PlannerExtend)->Arg(0)->Arg(1)->ArgNames({"model_reactive"});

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
