// Benchmarks of the 300 Hz reactive tick with and without the CBF safety
// filter (reactive/safety.hpp), and of the filter's QP alone.
#include <memory>
#include <vector>

#include <benchmark/benchmark.h>

#include <clfnav/core/random.hpp>
#include <clfnav/map/local_map.hpp>
#include <clfnav/reactive/controller.hpp>
#include <clfnav/reactive/safety.hpp>

#include "support/wall_plan.hpp"

namespace {

using namespace clfnav;

/// Ticks on 1024 seeded poses within 1 m of the wall (the barrier binds on
/// about half of them), towards a plan through the wall; state.range(0)
/// switches the filter.
void BM_ReactiveTick(benchmark::State& state) {
  const map::LocalMap local = test::wall_local_map();
  const std::shared_ptr<const planning::Plan> p = test::plan_through_wall(local);
  Rng rng(77);
  std::vector<Pose2> poses(1024);
  for (Pose2& q : poses)
    q = {rng.uniform(2.0, 2.75), rng.uniform(1.0, 5.0), rng.uniform(-1.0, 1.0)};
  reactive::ReactiveParams params;
  params.safety.filter = state.range(0) != 0;
  reactive::ReactiveController c{params, clf::ClfParams{}, RobotParams{}};
  std::size_t i = 0;
  double t = 0.0;
  for (auto _ : state) {
    t += 1.0 / 300.0;
    benchmark::DoNotOptimize(c.tick(poses[i++ & 1023U], t, t, p, t));
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_ReactiveTick)->Arg(0)->Arg(1);

/// The tick with the filter and state.range(0) tracked movers (issue 17's
/// case: 10), on the same poses: the movers stand 0.8-2.5 m around each pose
/// and walk at up to 1 m/s, so most of their barriers are within influence
/// and some bind; the tracks are set before each tick, as the runners do.
void BM_ReactiveTickWithMovers(benchmark::State& state) {
  const map::LocalMap local = test::wall_local_map();
  const std::shared_ptr<const planning::Plan> p = test::plan_through_wall(local);
  Rng rng(79);
  const auto movers = static_cast<std::size_t>(state.range(0));
  std::vector<Pose2> poses(1024);
  std::vector<std::vector<reactive::TrackedObject>> tracks(poses.size());
  for (std::size_t k = 0; k < poses.size(); ++k) {
    poses[k] = {rng.uniform(2.0, 2.75), rng.uniform(1.0, 5.0), rng.uniform(-1.0, 1.0)};
    for (std::size_t j = 0; j < movers; ++j) {
      const double a = rng.uniform(-3.14, 3.14);
      const double r = rng.uniform(0.8, 2.5);
      const double b = rng.uniform(-3.14, 3.14);
      const double v = rng.uniform(0.0, 1.0);
      tracks[k].push_back({poses[k].position() + Vec2{r * std::cos(a), r * std::sin(a)},
                           {v * std::cos(b), v * std::sin(b)},
                           0.3,
                           0.0});
    }
  }
  reactive::ReactiveParams params;
  reactive::ReactiveController c{params, clf::ClfParams{}, RobotParams{}};
  std::size_t i = 0;
  double t = 0.0;
  for (auto _ : state) {
    t += 1.0 / 300.0;
    const std::size_t k = i++ & 1023U;
    for (auto& o : tracks[k]) o.stamp = t - 0.05;
    c.set_tracked(tracks[k]);
    benchmark::DoNotOptimize(c.tick(poses[k], t, t, p, t));
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_ReactiveTickWithMovers)->Arg(0)->Arg(1)->Arg(10);

/// The QP alone: one random binding constraint.
void BM_FilterVelocity(benchmark::State& state) {
  Rng rng(78);
  std::vector<reactive::VelocityConstraint> cs(1024);
  std::vector<Vec2> u(1024);
  for (std::size_t k = 0; k < cs.size(); ++k) {
    const double a = rng.uniform(-3.14, 3.14);
    cs[k] = {{std::cos(a), std::sin(a)}, rng.uniform(0.0, 0.3)};
    u[k] = {rng.uniform(-0.7, 0.7), rng.uniform(-0.2, 0.2)};
  }
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ & 1023U;
    benchmark::DoNotOptimize(reactive::filter_velocity(
        u[k], std::span<const reactive::VelocityConstraint>(&cs[k], 1), {0.7, 0.2}));
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()));
}
BENCHMARK(BM_FilterVelocity);

}  // namespace

BENCHMARK_MAIN();
