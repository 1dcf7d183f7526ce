// Local-map construction (target: <= 1 ms for 8 m x 8 m at 0.05 m with all
// layers) and its parts.
#include <cmath>

#include <benchmark/benchmark.h>

#include <clfnav/core/random.hpp>
#include <clfnav/map/local_map.hpp>
#include <clfnav/worlds/worlds.hpp>

namespace {

using namespace clfnav;
using namespace clfnav::map;

GridMap noisy_terrain() {
  GridMap m({0.05, {-15.0, -15.0}, 600, 600});
  const LayerId e = m.add_layer(layers::kElevation);
  Rng rng(99);
  const GridGeometry& g = m.geometry();
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const Vec2 c = g.center({x, y});
      float v = static_cast<float>(0.5 * std::sin(0.6 * c.x) * std::cos(0.4 * c.y) +
                                   rng.uniform(-0.1, 0.1));
      if (rng.bernoulli(0.01)) v = std::numeric_limits<float>::quiet_NaN();
      m.at(e, {x, y}) = v;
    }
  }
  return m;
}

void BM_LocalMapBuild(benchmark::State& state) {
  const GridMap global = noisy_terrain();
  LocalMapParams params;
  params.side = static_cast<double>(state.range(0));
  params.glass_wall_cleanup = state.range(1) != 0;
  params.incremental = false;  // random poses: every build a full one
  const LocalMapBuilder builder(params);
  LocalMap local;
  Rng rng(1);
  for (auto _ : state) {
    builder.build(global, {rng.uniform(-5, 5), rng.uniform(-5, 5), 0.0}, local);
    benchmark::DoNotOptimize(local.cost().data());
  }
  state.counters["cells"] = static_cast<double>(local.geometry().cell_count());
}
BENCHMARK(BM_LocalMapBuild)
    ->Args({8, 0})
    ->Args({8, 1})
    ->Args({20, 0})
    ->ArgNames({"side_m", "glass"})
    ->Unit(benchmark::kMicrosecond);

void BM_ClearanceTransform(benchmark::State& state) {
  const GridGeometry g{0.05, {0, 0}, 160, 160};
  std::vector<CellClass> classes(g.cell_count(), CellClass::kFree);
  Rng rng(2);
  for (auto& c : classes) c = rng.bernoulli(0.05) ? CellClass::kObstacle : CellClass::kFree;
  std::vector<float> out(g.cell_count());
  for (auto _ : state) {
    clearance_transform(g, classes, out);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_ClearanceTransform)->Unit(benchmark::kMicrosecond);

}  // namespace

namespace {

/// outdoor_undulating_1's terrain (scenarios/): humps, rocks, unknown cells
/// and unknown patches.
const GridMap& outdoor_terrain() {
  static const GridMap m = [] {
    worlds::OutdoorParams p;
    p.humps = 20;
    p.hump_height = 0.65;
    p.rocks = 9;
    return worlds::outdoor(p, {}, 21).map;
  }();
  return m;
}

/// The stages of a local-map build, one by one, on the same 8 m crop of the
/// noisy sine terrain (terrain 0) or the outdoor terrain (terrain 1).
void BM_LocalMapStage(benchmark::State& state) {
  const GridMap global = state.range(1) == 0 ? noisy_terrain() : outdoor_terrain();
  const GridGeometry& gg = global.geometry();
  const Vec2 middle = gg.center({gg.width / 2, gg.height / 2});
  const LocalMap local = LocalMapBuilder(LocalMapParams{}).build(global, {middle.x, middle.y, 0.0});
  const GridGeometry& g = local.geometry();
  const TerrainParams p;
  std::vector<float> out(g.cell_count());
  std::vector<CellClass> classes(g.cell_count());
  const std::vector<float> no_obstacles;
  for (auto _ : state) {
    switch (state.range(0)) {
      case 0:
        smooth_elevation(g, local.raw_elevation(), p.smoothing_radius, p.min_known_fraction, out);
        break;
      case 1:
        compute_slope(g, local.elevation(), p.smoothing_radius, out);
        break;
      case 2:
        classify_cells(g, local.raw_elevation(), local.elevation(), local.slope(), no_obstacles, p,
                       classes);
        break;
      case 3:
        clearance_transform(g, local.classes(), out);
        break;
      default:
        traversability_cost(g, local.elevation(), local.slope(), local.classes(), p, out);
        break;
    }
    benchmark::DoNotOptimize(out.data());
    benchmark::DoNotOptimize(classes.data());
  }
}
BENCHMARK(BM_LocalMapStage)
    ->ArgsProduct({benchmark::CreateDenseRange(0, 4, 1), {0, 1}})
    ->ArgNames({"stage", "terrain"})
    ->Unit(benchmark::kMicrosecond);

/// One planning cycle's local map while the robot walks: 0.1 m further along a
/// circle of radius 4 m around the world's middle each cycle (0.5 m/s at the
/// paper's 5 Hz), into the same LocalMap, as PlanningCycle builds it; full
/// builds (incremental:0) against the incremental one (incremental:1).
void BM_LocalMapCycle(benchmark::State& state) {
  const GridMap global = state.range(1) == 0 ? noisy_terrain() : outdoor_terrain();
  const GridGeometry& gg = global.geometry();
  const Vec2 middle = gg.center({gg.width / 2, gg.height / 2});
  LocalMapParams params;
  params.incremental = state.range(0) != 0;
  const LocalMapBuilder builder(params);
  LocalMap local;
  double s = 0.0;
  std::size_t kept = 0;
  std::size_t builds = 0;
  for (auto _ : state) {
    s += 0.1;
    const double a = s / 4.0;
    builder.build(global, {middle.x + 4.0 * std::cos(a), middle.y + 4.0 * std::sin(a), a + 1.57},
                  local);
    kept += local.reused().smoothed;
    ++builds;
    benchmark::DoNotOptimize(local.cost().data());
  }
  state.counters["kept"] =
      static_cast<double>(kept) /
      (static_cast<double>(builds) * static_cast<double>(local.geometry().cell_count()));
}
BENCHMARK(BM_LocalMapCycle)
    ->ArgsProduct({{0, 1}, {0, 1}})
    ->ArgNames({"incremental", "terrain"})
    ->Unit(benchmark::kMicrosecond);

/// Every derived layer of a whole 30 m x 30 m world at 0.05 m (360k cells), as
/// the simulation's ground truth computes once per run.
void BM_DerivedLayersOutdoorWorld(benchmark::State& state) {
  for (auto _ : state) {
    GridMap m = outdoor_terrain();
    compute_derived_layers(m, TerrainParams{});
    benchmark::DoNotOptimize(m.layer(m.layer_id("cost")).data());
  }
}
BENCHMARK(BM_DerivedLayersOutdoorWorld)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
