// Python bindings of clfnav (pybind11): the CLF law and rollouts (paper
// Sec. III), grid maps with numpy layers and the robot-centric local map
// (Sec. V-B), the anytime CLF-RRT* (Sec. IV, Alg. 1-3), the lockstep
// simulator (Sec. V, VI-A), and PNG output drawn by the library itself.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <clfnav/clf/clf.hpp>
#include <clfnav/clf/rollout.hpp>
#include <clfnav/map/local_map.hpp>
#include <clfnav/planning/planner.hpp>
#include <clfnav/scenario/scenario.hpp>
#include <clfnav/system/lockstep.hpp>
#include <clfnav/system/run_record.hpp>
#include <clfnav/viz/canvas.hpp>
#include <clfnav/viz/path.hpp>

#include "fields.hpp"

namespace py = pybind11;
using namespace clfnav;

namespace {

using FloatArray = py::array_t<float, py::array::c_style | py::array::forcecast>;

/// A (height, width) numpy copy of a row-major layer (row 0 at the bottom: y up).
FloatArray to_numpy(std::span<const float> values, int width, int height) {
  FloatArray out({height, width});
  std::copy(values.begin(), values.end(), out.mutable_data());
  return out;
}

py::array_t<double> poses_to_numpy(std::span<const Pose2> poses) {
  py::array_t<double> out({static_cast<py::ssize_t>(poses.size()), py::ssize_t{3}});
  auto m = out.mutable_unchecked<2>();
  for (py::ssize_t i = 0; i < static_cast<py::ssize_t>(poses.size()); ++i) {
    m(i, 0) = poses[i].x;
    m(i, 1) = poses[i].y;
    m(i, 2) = poses[i].theta;
  }
  return out;
}

Pose2 to_pose(const std::array<double, 3>& p) {
  return {p[0], p[1], p[2]};
}
Vec2 to_vec(const std::array<double, 2>& p) {
  return {p[0], p[1]};
}

/// A grid map from numpy layers (each (height, width), row 0 at y = origin.y).
map::GridMap make_grid(const FloatArray& elevation, double resolution, std::array<double, 2> origin,
                       const py::object& obstacle) {
  if (elevation.ndim() != 2) throw py::value_error("elevation must be a 2-D array (rows = y)");
  const auto height = static_cast<int>(elevation.shape(0));
  const auto width = static_cast<int>(elevation.shape(1));
  map::GridMap m({resolution, to_vec(origin), width, height});
  const map::LayerId e = m.add_layer(map::layers::kElevation);
  std::copy(elevation.data(), elevation.data() + elevation.size(), m.layer(e).begin());
  if (!obstacle.is_none()) {
    const FloatArray o = obstacle.cast<FloatArray>();
    if (o.ndim() != 2 || o.shape(0) != height || o.shape(1) != width)
      throw py::value_error("obstacle must have the shape of elevation");
    const map::LayerId id = m.add_layer(map::layers::kObstacle);
    std::copy(o.data(), o.data() + o.size(), m.layer(id).begin());
  }
  return m;
}

/// Draws @p local (its cost layer), the planner's tree and @p plan to a PNG.
void save_plan_png(const std::string& path, const map::LocalMap& local,
                   const planning::ClfRrtStar* planner, const planning::Plan* plan,
                   const std::string& title) {
  const map::GridGeometry& g = local.geometry();
  viz::Canvas canvas(900, 840);
  const viz::Bounds extent{g.origin.x, g.origin.x + g.size_x(), g.origin.y,
                           g.origin.y + g.size_y()};
  viz::Axes axes = canvas.axes({0, 0, 820, 840}, extent, {.equal_aspect = true, .title = title});
  // Walkable cells by cost, blocked ones dark.
  std::vector<float> cost(local.cost().begin(), local.cost().end());
  float hi = 0.0f;
  for (std::size_t i = 0; i < cost.size(); ++i) {
    if (!map::is_walkable(local.classes()[i])) {
      cost[i] = std::numeric_limits<float>::quiet_NaN();
    } else if (std::isfinite(cost[i])) {
      hi = std::max(hi, cost[i]);
    }
  }
  axes.image(viz::colorize(cost, g.width, g.height, viz::Colormap::kMagma, 0.0,
                           std::max(1e-3, static_cast<double>(hi)), {0.2, 0.2, 0.25}),
             extent);
  canvas.colorbar({826, 30, 70, 760}, viz::Colormap::kMagma, 0.0,
                  std::max(1e-3, static_cast<double>(hi)), "cost [m]");
  if (planner != nullptr) {
    const planning::Tree& tree = planner->tree();
    for (std::size_t i = 1; i < tree.size(); ++i) {
      std::vector<Vec2> edge;
      for (const Pose2& p : tree.edge(static_cast<planning::NodeId>(i)))
        edge.push_back(p.position());
      axes.line(edge, {0.45, 0.85, 1.0, 0.35}, 0.7);
    }
  }
  if (plan != nullptr && !plan->trajectory.empty()) {
    viz::draw_posed_path(axes, plan->trajectory, {1.0, 0.6, 0.0}, 3.0, 0.4, 0.8);
    for (const Pose2& w : plan->wayposes) axes.dot(w.position(), 4.0, {0.1, 0.8, 0.2});
    axes.cross(plan->goal, 12.0, {0.95, 0.3, 0.0}, 3.0);
  }
  axes.dot(local.center_pose().position(), 6.0, {0.1, 0.6, 0.1});
  axes.finish();
  canvas.save_png(path);
}

}  // namespace

PYBIND11_MODULE(clfnav, m) {
  m.doc() =
      "clfnav: anytime CLF reactive planning for bipedal and omnidirectional robots.\n"
      "SI units, REP-103 frames (x forward, y left, yaw CCW); poses are (x, y, theta).";

  // --- CLF (Sec. III) --------------------------------------------------------
  // Every parameter struct, one attribute per field (python/fields.hpp).
  python::bind_params<clf::ClfParams>(m, "ClfParams",
                                      "CLF parameters (scenario section clf); defaults are the "
                                      "paper's Table I.");
  python::bind_params<RobotParams>(m, "RobotParams", "Footprint and command limits (robot).");
  python::bind_params<sim::AlipParams>(m, "AlipParams", "The ALIP biped (robot).");
  python::bind_params<map::LocalMapParams>(m, "LocalMapParams",
                                           "Local map and derived layers (map).");
  python::bind_params<planning::PlannerParams>(m, "PlannerParams", "CLF-RRT* (planner).");
  python::bind_params<reactive::ReactiveParams>(
      m, "ReactiveParams", "The 300 Hz loop and its safety filter (reactive).");
  python::bind_params<system::SystemParams>(m, "SystemParams", "The two loops (system).");
  python::bind_params<system::GlobalParams>(m, "GlobalParams",
                                            "Map memory, cost-to-go, recoveries (global).");
  python::bind_params<mission::SubgoalParams>(m, "SubgoalParams", "The sub-goal finder (subgoal).");
  python::bind_params<system::TrackingParams>(
      m, "TrackingParams", "The simulated perception of moving obstacles (tracking).");
  python::bind_params<system::TrackFilterParams>(
      m, "TrackFilterParams",
      "The moving obstacles' tracks smoothed for the planner (track_filter).");
  python::bind_params<mission::BranchParams>(m, "BranchParams",
                                             "Intersections and turn missions (branches).");
  m.def(
      "parameter_names", [] { return scenario::parameter_names(); },
      "Every 'section.key' a scenario, simulate(overrides=...) and clfnav --set take.");

  m.def(
      "polar_state",
      [](std::array<double, 3> pose, std::array<double, 2> target) {
        const clf::PolarState s = clf::polar_state(to_pose(pose), to_vec(target));
        return py::make_tuple(s.r, s.delta);
      },
      py::arg("pose"), py::arg("target"),
      "(r, delta) of target seen from pose: distance and bearing minus heading (Sec. III-B).");
  m.def(
      "lyapunov",
      [](std::array<double, 3> pose, std::array<double, 2> target, const clf::ClfParams& p) {
        return clf::lyapunov(to_pose(pose), to_vec(target), p);
      },
      py::arg("pose"), py::arg("target"), py::arg("params") = clf::ClfParams{},
      "ell = (r^2 + gamma^2 sin^2(beta delta)) / 2 [m^2] (eq. CLFDistance).");
  m.def(
      "clf_command",
      [](std::array<double, 3> pose, std::array<double, 2> target, const clf::ClfParams& p) {
        throw_if_invalid(p.validate());
        const BodyCommand u = clf::clf_command(to_pose(pose), to_vec(target), p);
        return py::make_tuple(u.v_x, u.v_y, u.yaw_rate);
      },
      py::arg("pose"), py::arg("target"), py::arg("params") = clf::ClfParams{},
      "The closed-form CLF law (eqs. CLFOmega, CLFVxVy): body-frame (v_x, v_y, yaw_rate).");
  m.def(
      "rollout",
      [](std::array<double, 3> start, std::array<double, 2> target, const clf::ClfParams& p,
         double dt, double tolerance, double max_length, double step_duration) {
        clf::RolloutParams rp;
        rp.dt = dt;
        rp.tolerance = tolerance;
        rp.max_length = max_length;
        if (step_duration > 0.0) {
          rp.mode = clf::CommandMode::kPiecewiseConstant;
          rp.step_duration = step_duration;
        }
        const clf::Rollout r = clf::rollout(to_pose(start), to_vec(target), p, rp);
        py::array_t<double> out({static_cast<py::ssize_t>(r.samples.size()), py::ssize_t{7}});
        auto a = out.mutable_unchecked<2>();
        for (py::ssize_t i = 0; i < static_cast<py::ssize_t>(r.samples.size()); ++i) {
          const auto& s = r.samples[static_cast<std::size_t>(i)];
          const double row[7] = {s.t,           s.pose.x,      s.pose.y,          s.pose.theta,
                                 s.command.v_x, s.command.v_y, s.command.yaw_rate};
          for (int k = 0; k < 7; ++k) a(i, k) = row[k];
        }
        return py::make_tuple(out, std::string(clf::to_string(r.end)));
      },
      py::arg("start"), py::arg("target"), py::arg("params") = clf::ClfParams{},
      py::arg("dt") = 0.02, py::arg("tolerance") = 0.05,
      py::arg("max_length") = std::numeric_limits<double>::infinity(),
      py::arg("step_duration") = 0.0,
      "Closed loop from start to target. Returns (samples, end): samples an (N, 7) array of "
      "t, x, y, theta, v_x, v_y, yaw_rate; end 'reached_target', 'max_length', ... "
      "step_duration > 0 holds each command for a step, as a biped does.");

  // --- maps (Sec. V-B) -------------------------------------------------------
  py::class_<map::GridMap>(
      m, "GridMap",
      "A multi-layer grid; layers are (height, width) float arrays, row 0 at the bottom.")
      .def(py::init(&make_grid), py::arg("elevation"), py::arg("resolution"),
           py::arg("origin") = std::array<double, 2>{0.0, 0.0}, py::arg("obstacle") = py::none(),
           "A map from an elevation array [m] (NaN: unknown) and an optional obstacle array "
           "(1: obstacle).")
      .def_static(
          "load", [](const std::string& path) { return scenario::load_map_input(path, {}).map; },
          py::arg("path"), "Loads a scenario, ROS map YAML, Moving AI .map, heightmap or CSV grid.")
      .def_property_readonly("resolution",
                             [](const map::GridMap& g) { return g.geometry().resolution; })
      .def_property_readonly("origin",
                             [](const map::GridMap& g) {
                               return py::make_tuple(g.geometry().origin.x, g.geometry().origin.y);
                             })
      .def_property_readonly("shape",
                             [](const map::GridMap& g) {
                               return py::make_tuple(g.geometry().height, g.geometry().width);
                             })
      .def("layer_names", &map::GridMap::layer_names)
      .def(
          "layer",
          [](const map::GridMap& g, const std::string& name) {
            return to_numpy(g.layer(g.layer_id(name)), g.geometry().width, g.geometry().height);
          },
          py::arg("name"), "A copy of one layer as a (height, width) array.")
      .def(
          "compute_derived_layers",
          [](map::GridMap& g) { map::compute_derived_layers(g, map::TerrainParams{}); },
          "Adds smoothed elevation, slope, class, clearance and cost layers (default terrain "
          "parameters).");

  py::class_<map::LocalMap>(m, "LocalMap", "The robot-centric local map the planner sees.")
      .def(py::init([](const map::GridMap& global, std::array<double, 3> pose, double side) {
             map::LocalMapParams p;
             p.side = side;
             return map::LocalMapBuilder(p).build(global, to_pose(pose));
           }),
           py::arg("global_map"), py::arg("pose"), py::arg("side") = 8.0,
           "Crops the square of side [m] around pose from global_map and computes its layers.")
      .def_property_readonly("origin",
                             [](const map::LocalMap& l) {
                               return py::make_tuple(l.geometry().origin.x, l.geometry().origin.y);
                             })
      .def_property_readonly("resolution",
                             [](const map::LocalMap& l) { return l.geometry().resolution; })
      .def_property_readonly("elevation",
                             [](const map::LocalMap& l) {
                               return to_numpy(l.elevation(), l.geometry().width,
                                               l.geometry().height);
                             })
      .def_property_readonly("slope",
                             [](const map::LocalMap& l) {
                               return to_numpy(l.slope(), l.geometry().width, l.geometry().height);
                             })
      .def_property_readonly("clearance",
                             [](const map::LocalMap& l) {
                               return to_numpy(l.clearance(), l.geometry().width,
                                               l.geometry().height);
                             })
      .def_property_readonly("cost",
                             [](const map::LocalMap& l) {
                               return to_numpy(l.cost(), l.geometry().width, l.geometry().height);
                             })
      .def(
          "is_free",
          [](const map::LocalMap& l, std::array<double, 2> p, double radius) {
            return l.is_free(to_vec(p), radius);
          },
          py::arg("point"), py::arg("radius"));

  // --- planner (Sec. IV) -----------------------------------------------------
  py::class_<planning::Plan>(m, "Plan", "An immutable planning result.")
      .def_property_readonly(
          "status",
          [](const planning::Plan& p) { return std::string(planning::to_string(p.status)); })
      .def_readonly("reason", &planning::Plan::reason)
      .def_property_readonly("wayposes",
                             [](const planning::Plan& p) { return poses_to_numpy(p.wayposes); })
      .def_property_readonly("trajectory",
                             [](const planning::Plan& p) { return poses_to_numpy(p.trajectory); })
      .def_readonly("cost", &planning::Plan::cost)
      .def_readonly("distance_cost", &planning::Plan::distance_cost)
      .def_readonly("traversability_cost", &planning::Plan::traversability_cost,
                    "the map part of cost: k_t T and the clearance cost")
      .def_readonly("iterations", &planning::Plan::iterations)
      .def_readonly("tree_size", &planning::Plan::tree_size);

  py::class_<planning::ClfRrtStar>(m, "Planner", "The anytime omnidirectional CLF-RRT*.")
      .def(
          py::init([](const planning::PlannerParams& p, const clf::ClfParams& c, double footprint) {
            RobotParams robot;
            robot.footprint_radius = footprint;
            return std::make_unique<planning::ClfRrtStar>(p, c, robot);
          }),
          py::arg("params") = planning::PlannerParams{}, py::arg("clf") = clf::ClfParams{},
          py::arg("footprint_radius") = 0.2)
      .def(
          "plan",
          [](planning::ClfRrtStar& planner, const map::LocalMap& local, std::array<double, 3> start,
             std::array<double, 2> goal, std::uint64_t seed, py::object iterations,
             py::object time_budget) {
            // The planner keeps a pointer to the local map: the Python
            // object holds it alive (keep_alive below).
            planner.reset(local, to_pose(start), to_vec(goal), seed);
            planning::StopCondition stop;
            if (!iterations.is_none()) stop.max_iterations = iterations.cast<std::size_t>();
            if (!time_budget.is_none()) stop.time_budget = time_budget.cast<double>();
            if (iterations.is_none() && time_budget.is_none()) stop.max_iterations = 2000;
            py::gil_scoped_release release;
            return planner.solve(stop);
          },
          py::arg("local_map"), py::arg("start"), py::arg("goal"), py::arg("seed") = 1,
          py::arg("iterations") = py::none(), py::arg("time_budget") = py::none(),
          py::keep_alive<1, 2>(),
          "Plans from start to goal in local_map for an iteration count and/or a wall-time "
          "budget [s] (default 2000 iterations). Same seed and iterations, same plan.")
      .def(
          "tree_edges",
          [](const planning::ClfRrtStar& planner) {
            std::vector<py::array_t<double>> out;
            for (const auto& e : system::tree_edges(planner.tree())) {
              py::array_t<double> a({static_cast<py::ssize_t>(e.size()), py::ssize_t{2}});
              auto v = a.mutable_unchecked<2>();
              for (py::ssize_t i = 0; i < static_cast<py::ssize_t>(e.size()); ++i) {
                v(i, 0) = e[static_cast<std::size_t>(i)].x;
                v(i, 1) = e[static_cast<std::size_t>(i)].y;
              }
              out.push_back(std::move(a));
            }
            return out;
          },
          "The tree's edges as (N, 2) arrays of positions.");

  m.def(
      "save_plan_png",
      [](const std::string& path, const map::LocalMap& local, const planning::ClfRrtStar* planner,
         const planning::Plan* plan,
         const std::string& title) { save_plan_png(path, local, planner, plan, title); },
      py::arg("path"), py::arg("local_map"), py::arg("planner") = nullptr,
      py::arg("plan") = nullptr, py::arg("title") = "",
      "Draws the local map's cost, the planner's tree and the plan (with wayposes) to a PNG.");

  // --- simulation (Sec. V, VI-A) ---------------------------------------------
  m.def(
      "simulate",
      [](const std::string& scenario_path, py::object seed, std::vector<std::string> overrides) {
        scenario::Scenario s = scenario::load_scenario(scenario_path);
        for (const std::string& o : overrides) {
          const std::size_t eq = o.find('=');
          if (eq == std::string::npos)
            throw py::value_error("override '" + o + "' is not KEY=VALUE");
          scenario::apply_override(s, o.substr(0, eq), o.substr(eq + 1));
        }
        const std::uint64_t sd = seed.is_none() ? s.seed : seed.cast<std::uint64_t>();
        const scenario::LoadedWorld world = scenario::load_world(s);
        const system::SimConfig config = scenario::make_sim_config(s, world, sd);
        system::SimResult r;
        const auto t0 = std::chrono::steady_clock::now();
        {
          py::gil_scoped_release release;
          r = system::run_lockstep(config);
        }
        const double wall =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        // The run record as summary.json has it (docs/run_record.md), with the trajectory.
        const std::string record =
            system::to_json(system::make_run_record(config, r, s.name, wall));
        py::dict d = py::module_::import("json").attr("loads")(record);
        std::vector<Pose2> poses;
        std::vector<double> t;
        for (const auto& sample : r.trajectory) {
          poses.push_back(sample.pose);
          t.push_back(sample.t);
        }
        d["t"] = py::array_t<double>(static_cast<py::ssize_t>(t.size()), t.data());
        d["trajectory"] = poses_to_numpy(poses);
        return d;
      },
      py::arg("scenario"), py::arg("seed") = py::none(),
      py::arg("overrides") = std::vector<std::string>{},
      "Runs a scenario YAML in lockstep simulated time (planner 5 Hz, reactive loop 300 Hz, "
      "ALIP biped). overrides are 'section.key=value' strings as clfnav's --set. Returns the run "
      "record as a dict (the keys of summary.json, docs/run_record.md) with 't' and 'trajectory' "
      "((N, 3) true poses).");

  py::register_exception<ParameterError>(m, "ParameterError", PyExc_ValueError);
  py::register_exception<io::FormatError>(m, "FormatError", PyExc_ValueError);
}
