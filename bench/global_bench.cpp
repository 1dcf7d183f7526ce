// The global layer's cost-to-go field on a real street map: full computation
// on the 1024 x 1024 Moving AI Boston map at 0.2 m (target: <= 50 ms) and the
// incremental repair after one 8 m local-map update (changed obstacles or a
// recovery mark), with a prior map and without (empty memory).
#include <cstdio>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include <clfnav/global/cost_to_go.hpp>
#include <clfnav/global/memory.hpp>
#include <clfnav/io/map_formats.hpp>
#include <clfnav/map/local_map.hpp>

namespace {

using namespace clfnav;

constexpr double kResolution = 0.2;

struct Boston {
  map::GridMap world{map::GridGeometry{kResolution, {0.0, 0.0}, 1, 1}};
  Vec2 start;  ///< on a street
  Vec2 goal;   ///< far away, on a street
};

const Boston& boston() {
  static const Boston b = [] {
    const std::string dir = std::string(CLFNAV_SOURCE_DIR) + "/../shared/data/movingai/";
    io::MapFileOptions options;
    options.format = io::MapFormat::kMovingAi;
    options.resolution = kResolution;
    Boston out;
    out.world = io::load_map_file(dir + "Boston_1_1024.map", options);
    map::compute_derived_layers(out.world, map::TerrainParams{});
    // The last (longest) problem of the scenario file.
    const std::string path = dir + "Boston_1_1024.map.scen";
    std::FILE* f = std::fopen(path.c_str(), "rb");
    std::string text;
    if (f != nullptr) {
      char buf[65536];
      std::size_t n;
      while ((n = std::fread(buf, 1, sizeof buf, f)) > 0) text.append(buf, n);
      std::fclose(f);
    }
    const auto problems = io::parse_movingai_scen(text, path);
    const auto centre = [](int x, int y) {
      return io::movingai_cell_center(x, y, 1024, kResolution, {0.0, 0.0});
    };
    out.goal = centre(problems.back().goal_x, problems.back().goal_y);
    // The start: the longest problem's start that a 0.2 m disc can leave (some starts of
    // the grid benchmark sit in alleys narrower than the robot).
    global::MapMemory memory(out.world.geometry(), 1);
    memory.seed_from_prior(out.world);
    global::CostToGoField field(global::FieldParams{});
    field.compute(memory, out.goal);
    out.start = centre(problems.back().start_x, problems.back().start_y);
    for (auto it = problems.rbegin(); it != problems.rend(); ++it) {
      const Vec2 s = centre(it->start_x, it->start_y);
      if (field.at(s) < 1e300 && field.path_from(s).size() > 50) {
        out.start = s;
        break;
      }
    }
    return out;
  }();
  return b;
}

global::MapMemory prior_memory() {
  global::MapMemory memory(boston().world.geometry(), 1);
  memory.seed_from_prior(boston().world);
  return memory;
}

void BM_FieldCompute(benchmark::State& state) {
  const global::MapMemory memory = prior_memory();
  global::CostToGoField field(global::FieldParams{});
  for (auto _ : state) benchmark::DoNotOptimize(field.compute(memory, boston().goal));
  std::size_t reached = 0;
  for (const double v : field.values()) reached += v < 1e300 ? 1 : 0;
  state.counters["cells"] = static_cast<double>(memory.geometry().cell_count());
  state.counters["reached"] = static_cast<double>(reached);
  state.counters["start_cost"] = field.at(boston().start);
}
BENCHMARK(BM_FieldCompute)->Unit(benchmark::kMillisecond);

/// Repair after one 8 m local-map update at the start, on a street, after a few obstacle
/// cells of the world changed (added and removed in turn).
void BM_FieldRepairLocalMap(benchmark::State& state) {
  global::MapMemory memory = prior_memory();
  map::GridMap world = boston().world;
  const map::LayerId obstacle = world.layer_id(map::layers::kObstacle);
  const map::LocalMapParams lp;  // 8 m
  const map::LocalMapBuilder builder(lp);
  global::CostToGoField field(global::FieldParams{});
  field.compute(memory, boston().goal);
  const Pose2 pose{boston().start.x, boston().start.y, 0.0};
  const map::CellIndex c = world.geometry().cell_of(boston().start);
  const map::CellIndex cells[] = {{c.x + 5, c.y},
                                  {c.x + 5, c.y + 1},
                                  {c.x - 4, c.y + 3},
                                  {c.x + 2, c.y - 6},
                                  {c.x - 7, c.y - 2}};
  bool add = true;
  std::size_t changed_total = 0, recomputed_total = 0;
  for (auto _ : state) {
    state.PauseTiming();
    for (const map::CellIndex q : cells) world.at(obstacle, q) = add ? 1.0f : 0.0f;
    add = !add;
    const std::vector<std::uint32_t> changed = memory.update(builder.build(world, pose), 0.4);
    changed_total += changed.size();
    state.ResumeTiming();
    recomputed_total += field.repair(memory, changed);
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["changed"] = static_cast<double>(changed_total) / n;
  state.counters["recomputed"] = static_cast<double>(recomputed_total) / n;
}
BENCHMARK(BM_FieldRepairLocalMap)->Unit(benchmark::kMicrosecond);

/// Repair after a recovery marks a 0.5 m disc as blocked on the street ahead (and, untimed,
/// after the mark is cleared again).
void BM_FieldRepairMark(benchmark::State& state) {
  global::MapMemory memory = prior_memory();
  global::CostToGoField field(global::FieldParams{});
  field.compute(memory, boston().goal);
  // A point 1.5 m along the cheapest path from the start.
  const std::vector<Vec2> path = field.path_from(boston().start);
  const Vec2 spot = path.size() > 8 ? path[8] : boston().start;
  std::size_t recomputed_total = 0;
  for (auto _ : state) {
    const std::vector<std::uint32_t> changed = memory.mark_blocked(spot, 0.5);
    recomputed_total += field.repair(memory, changed);
    state.PauseTiming();
    field.repair(memory, memory.clear_marks());
    state.ResumeTiming();
  }
  state.counters["recomputed"] =
      static_cast<double>(recomputed_total) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_FieldRepairMark)->Unit(benchmark::kMicrosecond);

/// No prior: an empty (unseen) memory, one local map, repair. Every cell of the view
/// gets cheaper (unseen penalty gone), so the decrease reaches far.
void BM_FieldRepairNoPrior(benchmark::State& state) {
  const global::MapMemory empty(boston().world.geometry(), 1);
  global::CostToGoField empty_field(global::FieldParams{});
  empty_field.compute(empty, boston().goal);
  const map::LocalMap local = map::LocalMapBuilder(map::LocalMapParams{})
                                  .build(boston().world, {boston().start.x, boston().start.y, 0.0});
  std::size_t recomputed_total = 0;
  global::MapMemory memory = empty;
  global::CostToGoField field = empty_field;
  for (auto _ : state) {
    state.PauseTiming();
    memory = empty;  // copies into the same buffers
    field = empty_field;
    const std::vector<std::uint32_t> changed = memory.update(local, 0.4);
    state.ResumeTiming();
    recomputed_total += field.repair(memory, changed);
  }
  state.counters["recomputed"] =
      static_cast<double>(recomputed_total) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_FieldRepairNoPrior)->Unit(benchmark::kMillisecond);

/// Exploring without a prior: 40 planning cycles walking 0.5 m per cycle along the
/// cheapest path from the start, each a local-map update and a repair, with the lazy
/// repair focused on the robot (focused:1, what the system runs) or settling everything
/// (focused:0). Time per cycle.
void BM_FieldExplore(benchmark::State& state) {
  const bool focused = state.range(0) != 0;
  global::CostToGoField prior_field(global::FieldParams{});
  prior_field.compute(prior_memory(), boston().goal);
  const std::vector<Vec2> route = prior_field.path_from(boston().start);
  const map::LocalMapBuilder builder(map::LocalMapParams{});
  std::vector<map::LocalMap> views;
  for (std::size_t k = 0; k < 40; ++k) {
    const Vec2 p = route[std::min(route.size() - 1, k * 3)];  // 3 cells of 0.2 m: ~0.5 m
    views.push_back(builder.build(boston().world, {p.x, p.y, 0.0}));
  }
  const global::MapMemory empty(boston().world.geometry(), 1);
  global::CostToGoField empty_field(global::FieldParams{});
  empty_field.compute(empty, boston().goal);
  std::size_t recomputed_total = 0;
  for (auto _ : state) {
    state.PauseTiming();
    global::MapMemory memory = empty;
    global::CostToGoField field = empty_field;
    state.ResumeTiming();
    for (const map::LocalMap& view : views) {
      const std::vector<std::uint32_t> changed = memory.update(view, 0.3);
      if (focused) field.set_focus(view.center_pose().position(), 0.5, 1.5);
      recomputed_total += field.repair(memory, changed);
    }
  }
  const double cycles = static_cast<double>(state.iterations()) * 40.0;
  state.counters["recomputed_per_cycle"] = static_cast<double>(recomputed_total) / cycles;
  state.counters["s_per_cycle"] =
      benchmark::Counter(cycles, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_FieldExplore)->ArgName("focused")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

/// The memory update itself (8 m local map, prior memory).
void BM_MemoryUpdate(benchmark::State& state) {
  global::MapMemory memory = prior_memory();
  const map::LocalMap local = map::LocalMapBuilder(map::LocalMapParams{})
                                  .build(boston().world, {boston().start.x, boston().start.y, 0.0});
  for (auto _ : state) benchmark::DoNotOptimize(memory.update(local, 0.4));
}
BENCHMARK(BM_MemoryUpdate)->Unit(benchmark::kMicrosecond);

/// The cost-to-come from the robot over an 8 m (side_m:8) or 20 m local-map
/// window of the prior field, as every sub-goal choice computes it.
void BM_CostToCome(benchmark::State& state) {
  global::CostToGoField field(global::FieldParams{});
  field.compute(prior_memory(), boston().goal);
  map::LocalMapParams params;
  params.side = static_cast<double>(state.range(0));
  const map::LocalMap local =
      map::LocalMapBuilder(params).build(boston().world, {boston().start.x, boston().start.y, 0.0});
  global::CostToCome come;
  for (auto _ : state) {
    come.compute(field, boston().start, local.geometry());
    benchmark::DoNotOptimize(come.at(boston().start));
  }
}
BENCHMARK(BM_CostToCome)->ArgName("side_m")->Arg(8)->Arg(20)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
