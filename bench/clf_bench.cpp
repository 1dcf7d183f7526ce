// Benchmarks of the CLF law (target: <= 100 ns per command evaluation) and
// of closed-loop rollouts (the unit of work of an RRT* edge).
#include <vector>

#include <benchmark/benchmark.h>

#include <clfnav/clf/clf.hpp>
#include <clfnav/clf/rollout.hpp>
#include <clfnav/core/random.hpp>

namespace {

using clfnav::Pose2;
using clfnav::Vec2;

struct Query {
  Pose2 pose;
  Vec2 target;
};

std::vector<Query> random_queries(std::size_t n) {
  clfnav::Rng rng(1234);
  std::vector<Query> q(n);
  for (auto& e : q) {
    e.pose = {rng.uniform(-10, 10), rng.uniform(-10, 10), rng.uniform(-3.14, 3.14)};
    e.target = {rng.uniform(-10, 10), rng.uniform(-10, 10)};
  }
  return q;
}

void BM_ClfCommand(benchmark::State& state) {
  const auto queries = random_queries(1024);
  const clfnav::clf::ClfParams params;
  std::size_t i = 0;
  for (auto _ : state) {
    const Query& q = queries[i++ & 1023U];
    benchmark::DoNotOptimize(clfnav::clf::clf_command(q.pose, q.target, params));
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_ClfCommand);

void BM_Lyapunov(benchmark::State& state) {
  const auto queries = random_queries(1024);
  const clfnav::clf::ClfParams params;
  std::size_t i = 0;
  for (auto _ : state) {
    const Query& q = queries[i++ & 1023U];
    benchmark::DoNotOptimize(clfnav::clf::lyapunov(q.pose, q.target, params));
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_Lyapunov);

void BM_RolloutExtend(benchmark::State& state) {
  // An RRT* extend: kappa = 1.5 m of closed loop at dt = 0.05 s.
  const auto queries = random_queries(256);
  const clfnav::clf::ClfParams params;
  clfnav::clf::RolloutParams rp;
  rp.dt = 0.05;
  rp.max_length = 1.5;
  rp.mode = state.range(0) == 0 ? clfnav::clf::CommandMode::kContinuous
                                : clfnav::clf::CommandMode::kPiecewiseConstant;
  clfnav::clf::Rollout out;
  std::size_t i = 0;
  for (auto _ : state) {
    const Query& q = queries[i++ & 255U];
    clfnav::clf::rollout_into(q.pose, q.target, params, rp, out);
    benchmark::DoNotOptimize(out.samples.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_RolloutExtend)->Arg(0)->Arg(1)->ArgNames({"piecewise"});

}  // namespace

BENCHMARK_MAIN();
