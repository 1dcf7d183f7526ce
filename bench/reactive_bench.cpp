// Benchmarks of the 300 Hz reactive tick with and without the CBF safety
// filter (reactive/safety.hpp), and of the filter's QP alone.
#include <memory>
#include <vector>

#include <benchmark/benchmark.h>

#include <clfnav/core/random.hpp>
#include <clfnav/map/local_map.hpp>
#include <clfnav/reactive/controller.hpp>
#include <clfnav/reactive/safety.hpp>

namespace {

using namespace clfnav;

/// An 8 m local map at 0.05 m with a wall at x in [3, 3.2).
map::LocalMap wall_map() {
  map::GridMap m({0.05, {0.0, 0.0}, 120, 120});
  (void)m.add_layer(map::layers::kElevation, 0.0f);
  const map::LayerId o = m.add_layer(map::layers::kObstacle, 0.0f);
  for (int y = 0; y < 120; ++y) {
    for (int x = 60; x < 64; ++x) m.at(o, {x, y}) = 1.0f;
  }
  return map::LocalMapBuilder(map::LocalMapParams{}).build(m, {3.0, 3.0, 0.0});
}

/// Ticks on 1024 seeded poses within 1 m of the wall (the barrier binds on
/// about half of them), towards a plan through the wall; state.range(0)
/// switches the filter.
void BM_ReactiveTick(benchmark::State& state) {
  const map::LocalMap local = wall_map();
  auto plan = std::make_shared<planning::Plan>();
  plan->status = planning::PlanStatus::kExact;
  plan->wayposes = {{1.0, 3.0, 0.0}, {5.0, 3.0, 0.0}};
  plan->goal = {5.0, 3.0};
  plan->clearance = std::make_shared<const map::ClearanceGrid>(local);
  const std::shared_ptr<const planning::Plan> p = plan;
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
