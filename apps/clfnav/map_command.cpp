#include "clfnav/map_command.hpp"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <clfnav/global/cost_to_go.hpp>
#include <clfnav/global/memory.hpp>
#include <clfnav/map/local_map.hpp>
#include <clfnav/planning/params.hpp>
#include <clfnav/scenario/scenario.hpp>
#include <clfnav/system/global_layer.hpp>

#include "clfnav/cli_util.hpp"
#include "clfnav/map_render.hpp"

namespace clfnav::app {
namespace {

struct MapOptions {
  std::string input;
  std::string png;
  std::string layer{"all"};
  std::string pose;
  bool info{false};
  std::string format{"auto"};
  std::string resolution{"0.05"};
  std::string origin{"0,0"};
  std::string height_scale{"1"};
  std::string height_offset{"0"};
  bool field{false};
  std::string goal;
  std::string footprint{"0.2"};
};

void draw_overlays(viz::Axes& axes, const scenario::MapInput& in,
                   const std::optional<Pose2>& pose) {
  if (in.start) {
    axes.dot(in.start->position(), 5.0, {0.1, 0.6, 0.1});
    axes.arrow(in.start->position(), in.start->theta, 0.8, {0.1, 0.6, 0.1}, 2.0);
    axes.label(in.start->position(), "start", {0.1, 0.5, 0.1});
  }
  for (std::size_t i = 0; i < in.goals.size(); ++i) {
    axes.cross(in.goals[i], 12.0, {0.85, 0.1, 0.1}, 2.5);
    axes.label(in.goals[i], in.goals.size() == 1 ? "goal" : fmt::format("goal {}", i + 1),
               {0.85, 0.1, 0.1});
  }
  if (pose) {
    // The local-map square, aligned with the grid as LocalMapBuilder crops it.
    const map::GridGeometry& g = in.map.geometry();
    const int n = std::max(1, static_cast<int>(std::lround(in.map_params.side / g.resolution)));
    const map::CellIndex c = g.cell_of(pose->position());
    const Vec2 lo{g.origin.x + (c.x - n / 2) * g.resolution,
                  g.origin.y + (c.y - n / 2) * g.resolution};
    const double side = n * g.resolution;
    const std::vector<Vec2> square{lo, lo + Vec2{side, 0.0}, lo + Vec2{side, side},
                                   lo + Vec2{0.0, side}};
    axes.polygon(square, {0.1, 0.4, 0.95}, 2.5);
    axes.arrow(pose->position(), pose->theta, 0.8, {0.1, 0.4, 0.95}, 2.5);
  }
}

int run_map(const MapOptions& o) {
  io::MapFileOptions file;
  const auto format = io::parse_map_format(o.format);
  if (!format)
    throw UsageError(fmt::format(
        "--format: '{}' is invalid: must be auto, ros, heightmap, movingai or csv", o.format));
  file.format = *format;
  file.resolution = parse_number("--resolution", o.resolution);
  require_positive_option("--resolution", file.resolution);
  const auto origin = parse_numbers("--origin", o.origin, 2);
  file.origin = {origin[0], origin[1]};
  file.height_scale = parse_number("--height-scale", o.height_scale);
  file.height_offset = parse_number("--height-offset", o.height_offset);
  std::optional<Pose2> pose;
  if (!o.pose.empty()) {
    const auto p = parse_numbers("--pose", o.pose, 3);
    pose = Pose2{p[0], p[1], p[2]};
  }
  std::vector<MapLayer> layers;
  if (o.layer == "all") {
    layers = all_map_layers();
  } else {
    for (MapLayer l : all_map_layers()) {
      if (to_string(l) == o.layer) layers = {l};
    }
    if (layers.empty()) {
      throw UsageError(fmt::format(
          "--layer: '{}' is invalid: must be elevation, slope, obstacle, clearance, cost or all",
          o.layer));
    }
  }
  if (o.png.empty() && !o.info) throw UsageError("--png or --info: give at least one");
  if (o.field && o.png.empty()) throw UsageError("--field: needs --png");
  const double footprint = parse_number("--footprint", o.footprint);
  if (!(footprint >= 0.0 && footprint <= 2.0))
    throw UsageError(fmt::format("--footprint: '{}' is invalid: must be in [0, 2] m", o.footprint));
  std::optional<Vec2> field_goal;
  if (!o.goal.empty()) {
    const auto p = parse_numbers("--goal", o.goal, 2);
    field_goal = Vec2{p[0], p[1]};
  }

  scenario::MapInput in = scenario::load_map_input(o.input, file);
  map::compute_derived_layers(in.map, in.map_params.terrain);
  const map::GridGeometry& g = in.map.geometry();

  if (o.info) {
    std::size_t counts[6] = {};
    std::size_t raw_unknown = 0;
    const auto cls = in.map.layer(in.map.layer_id(map::layers::kClass));
    const auto raw = in.map.layer(in.map.layer_id(map::layers::kElevation));
    for (std::size_t i = 0; i < cls.size(); ++i) {
      ++counts[static_cast<int>(cls[i])];
      raw_unknown += std::isnan(raw[i]) ? 1 : 0;
    }
    const auto count = [&](map::CellClass c) {
      return counts[static_cast<int>(c)];
    };
    nlohmann::json j = {{"input", o.input},
                        {"kind", in.kind},
                        {"width", g.width},
                        {"height", g.height},
                        {"resolution", g.resolution},
                        {"origin", {g.origin.x, g.origin.y}},
                        {"layers", in.map.layer_names()},
                        {"free", count(map::CellClass::kFree)},
                        {"obstacle", count(map::CellClass::kObstacle)},
                        {"unknown", raw_unknown},
                        {"hole", count(map::CellClass::kHole)},
                        {"unknown_walkable", count(map::CellClass::kUnknown)}};
    if (in.start) j["start"] = {in.start->x, in.start->y, in.start->theta};
    nlohmann::json goals = nlohmann::json::array();
    for (const Vec2& goal : in.goals) goals.push_back({goal.x, goal.y});
    j["goals"] = goals;
    std::cout << j.dump(2) << "\n";
  }
  if (!o.png.empty()) {
    // Panels sized so that the map keeps its aspect ratio.
    const double aspect = g.size_y() / g.size_x();
    const int panel_w = layers.size() == 1 ? 1100 : 700;
    const int panel_h =
        static_cast<int>(std::clamp((panel_w - 150) * aspect + 80.0, 250.0, 1400.0));
    const int cols = layers.size() == 1 ? 1 : 2;
    const int rows = static_cast<int>((layers.size() + cols - 1) / cols);
    viz::Canvas canvas(cols * panel_w, rows * panel_h + 36);
    canvas.text(16.0, 24.0,
                fmt::format("{} ({}: {} x {} cells at {:g} m)", o.input, in.kind, g.width, g.height,
                            g.resolution),
                15.0);
    for (std::size_t i = 0; i < layers.size(); ++i) {
      const viz::PixelRect rect{static_cast<double>((i % cols) * panel_w),
                                36.0 + static_cast<double>((i / cols) * panel_h),
                                static_cast<double>(panel_w), static_cast<double>(panel_h)};
      viz::Axes axes =
          draw_map_layer(canvas, rect, in.map, layers[i], std::string(to_string(layers[i])));
      draw_overlays(axes, in, pose);
      if (o.field) {
        // The cost-to-go of the global layer on the whole map as the prior.
        if (!field_goal && !in.goals.empty()) field_goal = in.goals.front();
        if (!field_goal) throw UsageError("--field: give --goal X,Y (the input has no goal)");
        const system::GlobalParams gp;
        const planning::PlannerParams planner;
        global::MapMemory memory(g, global::MapMemory::factor_for(g, gp.resolution));
        memory.seed_from_prior(in.map);
        global::FieldParams fp =
            gp.field_params(footprint, planner.clearance_margin, in.map_params.terrain.k_s);
        fp.coarsening = std::min(1.0, (memory.factor() - 1) * g.resolution);
        global::CostToGoField field(fp);
        if (!field.compute(memory, *field_goal))
          throw UsageError(
              fmt::format("--goal: ({}, {}) lies outside the map", field_goal->x, field_goal->y));
        const double spacing = draw_global_overlay(
            axes, memory, field, 0.0,
            in.start ? std::optional<Vec2>(in.start->position()) : std::nullopt);
        const double at_start =
            in.start ? field.at(in.start->position()) : std::numeric_limits<double>::quiet_NaN();
        canvas.text(rect.left + 70.0, rect.top + rect.height - 12.0,
                    fmt::format("cost-to-go to ({:g}, {:g}), contours every {:g} m; at the start "
                                "{:.1f} m",
                                field_goal->x, field_goal->y, spacing, at_start),
                    12.0);
      }
      axes.finish();
    }
    canvas.save_png(o.png);
    if (!o.info) std::printf("%s\n", o.png.c_str());
  }
  return kExitOk;
}

}  // namespace

std::function<int()> add_map_command(CLI::App& app) {
  auto o = std::make_shared<MapOptions>();
  CLI::App* cmd = app.add_subcommand(
      "map",
      "Draw the layers of a map (scenario YAML, ROS map YAML, Moving AI .map, heightmap PNG/PGM or "
      "CSV grid) "
      "with a colour bar, a 1 m grid and the start and goal, or print its statistics as JSON.");
  cmd->add_option("input", o->input, "Scenario or map file")->required();
  cmd->add_option("--png", o->png, "Write the picture to FILE (PNG)")->type_name("FILE");
  cmd->add_option("--layer", o->layer,
                  "elevation, slope, obstacle, clearance, cost or all (default all)")
      ->type_name("LAYER");
  cmd->add_option("--pose", o->pose, "Also draw the local-map square around X,Y,THETA [m, m, rad]")
      ->type_name("X,Y,THETA");
  cmd->add_flag(
      "--info", o->info,
      "Print JSON: size, resolution, origin, layers, counts of free/obstacle/unknown cells");
  cmd->add_option("--format", o->format,
                  "auto, ros, heightmap, movingai or csv (default auto: by extension)")
      ->type_name("FMT");
  cmd->add_option("--resolution", o->resolution,
                  "Cell size of .map, heightmap and CSV inputs [m/cell] (default 0.05)")
      ->type_name("M");
  cmd->add_option("--origin", o->origin,
                  "Lower-left corner of .map, heightmap and CSV inputs [m, m] (default 0,0)")
      ->type_name("X,Y");
  cmd->add_option("--height-scale", o->height_scale,
                  "Heightmaps: elevation of the brightest value [m] (default 1)")
      ->type_name("M");
  cmd->add_option("--height-offset", o->height_offset,
                  "Heightmaps: elevation of value 0 [m] (default 0)")
      ->type_name("M");
  cmd->add_flag("--field", o->field,
                "Overlay the global layer's cost-to-go towards the goal (the map as prior)");
  cmd->add_option("--goal", o->goal, "Goal of --field [m, m] (default: the scenario's first goal)")
      ->type_name("X,Y");
  cmd->add_option("--footprint", o->footprint, "Robot disc radius of --field [m] (default 0.2)")
      ->type_name("M");
  return [o] {
    return run_map(*o);
  };
}

std::function<int()> add_schema_command(CLI::App& app) {
  app.add_subcommand(
      "schema", "Print the scenario-file reference (Markdown; docs/scenario.md is its output)");
  return [] {
    std::cout << scenario::scenario_schema_markdown();
    return kExitOk;
  };
}

}  // namespace clfnav::app
