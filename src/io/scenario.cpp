#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include <clfnav/io/scenario.hpp>

namespace clfnav::io {

std::string_view to_string(Mission m) noexcept {
  switch (m) {
    case Mission::kGoToGoal:
      return "go_to_goal";
    case Mission::kWaypoints:
      return "waypoints";
    case Mission::kTurnLeft:
      return "turn_left";
    case Mission::kTurnRight:
      return "turn_right";
    case Mission::kReturnToStart:
      return "return_to_start";
  }
  return "unknown";
}

std::optional<Mission> parse_mission(std::string_view text) noexcept {
  for (Mission m : {Mission::kGoToGoal, Mission::kWaypoints, Mission::kTurnLeft,
                    Mission::kTurnRight, Mission::kReturnToStart}) {
    if (to_string(m) == text) return m;
  }
  return std::nullopt;
}

namespace {

/// Error raised while parsing one value; the caller adds file, line and key.
struct ValueError {
  std::string message;
};

std::optional<double> parse_real(std::string_view s) {
  if (s == "inf" || s == ".inf" || s == "+inf" || s == ".Inf" || s == "Infinity") {
    return std::numeric_limits<double>::infinity();
  }
  if (s == "-inf" || s == "-.inf" || s == "-Infinity")
    return -std::numeric_limits<double>::infinity();
  double v = 0.0;
  const char* begin = s.data();
  if (!s.empty() && *begin == '+') ++begin;
  const auto r = std::from_chars(begin, s.data() + s.size(), v);
  if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size() || std::isnan(v))
    return std::nullopt;
  return v;
}

std::string scalar_text(const YAML::Node& node) {
  if (!node.IsScalar()) throw ValueError{"expected a single value"};
  return node.Scalar();
}

double as_real(const YAML::Node& node) {
  const std::string text = scalar_text(node);
  const auto v = parse_real(text);
  if (!v) throw ValueError{"'" + text + "' is not a number"};
  return *v;
}

int as_int(const YAML::Node& node) {
  const std::string text = scalar_text(node);
  int v = 0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size()) {
    throw ValueError{"'" + text + "' is not an integer"};
  }
  return v;
}

bool as_bool(const YAML::Node& node) {
  const std::string text = scalar_text(node);
  if (text == "true" || text == "yes" || text == "on") return true;
  if (text == "false" || text == "no" || text == "off") return false;
  throw ValueError{"'" + text + "' is not true or false"};
}

std::uint64_t as_seed(const YAML::Node& node) {
  const std::string text = scalar_text(node);
  std::uint64_t v = 0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || r.ec != std::errc() || r.ptr != text.data() + text.size()) {
    throw ValueError{"'" + text + "' is not a non-negative integer"};
  }
  return v;
}

std::vector<double> as_reals(const YAML::Node& node, std::size_t count) {
  if (!node.IsSequence() || node.size() != count) {
    throw ValueError{"expected a list of " + std::to_string(count) + " numbers"};
  }
  std::vector<double> out;
  for (const auto& item : node) {
    const double v = as_real(item);
    if (!std::isfinite(v)) throw ValueError{"values must be finite"};
    out.push_back(v);
  }
  return out;
}

/// One settable parameter: its key, documentation, and how to set it.
struct Binding {
  std::string key;
  std::string unit;
  std::string doc;
  std::string default_text;
  std::string validated_name;  ///< the name its struct's validate() uses ("ClfParams.alpha").
  std::function<void(const YAML::Node&)> set;
};

/// How each parameter type is read and how its default is printed.
template <class V>
V parse_value(const YAML::Node& n);
template <>
double parse_value<double>(const YAML::Node& n) {
  return as_real(n);
}
template <>
int parse_value<int>(const YAML::Node& n) {
  return as_int(n);
}
template <>
bool parse_value<bool>(const YAML::Node& n) {
  return as_bool(n);
}
template <>
std::size_t parse_value<std::size_t>(const YAML::Node& n) {
  const int v = as_int(n);
  if (v < 0) throw ValueError{"must be >= 0"};
  return static_cast<std::size_t>(v);
}

std::string default_text(double v) {
  return format_value(v);
}
std::string default_text(int v) {
  return std::to_string(v);
}
std::string default_text(bool v) {
  return v ? "true" : "false";
}
std::string default_text(std::size_t v) {
  return std::to_string(v);
}

/// Binds field @p member of @p target under @p key; the default printed in
/// the docs is the one of a default-constructed T.
template <class T, class V>
Binding bind(T& target, std::string_view struct_name, std::string key, V T::*member,
             std::string unit, std::string doc) {
  const T defaults{};
  return {key,
          std::move(unit),
          std::move(doc),
          default_text(defaults.*member),
          std::string(struct_name) + "." + key,
          [&target, member](const YAML::Node& n) {
            target.*member = parse_value<V>(n);
          }};
}

/// Binds an enumeration @p target to the names in @p choices; the default
/// printed in the docs is the name of its current value.
template <class E>
Binding bind_choice(E& target, std::string_view struct_name, std::string key, std::string doc,
                    std::vector<std::pair<std::string, E>> choices) {
  std::string names;
  for (const auto& [name, value] : choices) names += (names.empty() ? "" : " or ") + name;
  std::string current;
  for (const auto& [name, value] : choices) {
    if (value == target) current = name;
  }
  return {key,
          "-",
          std::move(doc),
          current,
          std::string(struct_name) + "." + key,
          [&target, choices = std::move(choices), names](const YAML::Node& n) {
            const std::string text = scalar_text(n);
            for (const auto& [name, value] : choices) {
              if (name == text) {
                target = value;
                return;
              }
            }
            throw ValueError{"'" + text + "' is not " + names};
          }};
}

std::vector<Binding> system_bindings(system::SystemParams& p) {
  using P = system::SystemParams;
  const char* s = "SystemParams";
  return {
      bind(p, s, "planner_rate", &P::planner_rate, "Hz", "planning cycles per second, (0, 100]"),
      bind(p, s, "planner_iterations", &P::planner_iterations, "-",
           "CLF-RRT* iterations per cycle in lockstep runs (real time: 0.8 of the period), "
           ">= 1"),
      bind(p, s, "planner_stall_iterations", &P::planner_stall_iterations, "-",
           "a cycle ends early once its path improved by less than planner_stall_fraction "
           "for this many iterations (0: never)"),
      bind(p, s, "planner_stall_fraction", &P::planner_stall_fraction, "1",
           "relative improvement that counts for planner_stall_iterations, [0, 1)"),
      bind(p, s, "warm_start", &P::warm_start, "-",
           "keep the path to the current waypose between cycles (Sec. VI-E)"),
      bind(p, s, "follow_tolerance", &P::follow_tolerance, "m",
           "a cycle warm-starts only while the robot's estimate is this close to the previous "
           "plan's trajectory (farther, pushed or slipped: a fresh tree), > 0"),
      bind(p, s, "goal_tolerance", &P::goal_tolerance, "m",
           "a mission goal is reached this close, (0, 5]"),
      bind(p, s, "no_progress_time", &P::no_progress_time, "s",
           "fail when the goal got no 0.25 m closer for this long, > 0"),
      bind(p, s, "no_plan_time", &P::no_plan_time, "s",
           "fail when no plan was published for this long, > 0"),
      bind(p, s, "pose_noise", &P::pose_noise, "m",
           "std dev of the pose estimate per axis (heading: this / 1 m rad), >= 0"),
      bind(p, s, "stop_speed", &P::stop_speed, "m/s",
           "below this, > 1 m from the goal, a stop-and-go event starts, > 0")};
}

std::vector<Binding> global_bindings(system::GlobalParams& p) {
  using P = system::GlobalParams;
  const char* s = "GlobalParams";
  return {
      bind(p, s, "enabled", &P::enabled, "-",
           "sub-goals from the global cost-to-go (false: the paper's straight-line rule)"),
      bind(p, s, "prior_map", &P::prior_map, "-",
           "seed the map memory with the world map (else unseen space is optimistic)"),
      bind(p, s, "resolution", &P::resolution, "m",
           "memory cells of about this size (whole world cells, no coarser than half the "
           "footprint radius), (0, 5]"),
      bind(p, s, "map_border", &P::map_border, "m",
           "edge of each local map not written to memory, [0, 5]"),
      bind(p, s, "margin_penalty", &P::margin_penalty, "1",
           "extra cost per metre where the clearance is below footprint + "
           "planner.clearance_margin, >= 0"),
      bind(p, s, "unknown_penalty", &P::unknown_penalty, "1",
           "extra cost per metre on unseen cells, >= 0"),
      bind(p, s, "k_traversability", &P::k_traversability, "1/m",
           "weight of the terrain term k_s C_s + (C_e - e_ref) per metre, >= 0"),
      bind(p, s, "recovery_time", &P::recovery_time, "s",
           "no cost-to-go progress for this long (robot staying put) starts a recovery, > 0"),
      bind(p, s, "recovery_progress", &P::recovery_progress, "m",
           "decrease of the cost-to-go that counts as progress, > 0"),
      bind(p, s, "recovery_radius", &P::recovery_radius, "m",
           "a robot that walked this far from where it stalled is not stuck, > 0"),
      bind(p, s, "mark_radius", &P::mark_radius, "m",
           "radius of the disc a recovery marks as blocked, (0, 5]"),
      bind(p, s, "backout_distance", &P::backout_distance, "m",
           "how far back along the walked path a back-out goes, [0, 20]"),
      bind(p, s, "max_recoveries", &P::max_recoveries, "-", "recoveries per mission goal, >= 0"),
      bind(p, s, "replan_period", &P::replan_period, "s",
           "the field is repaired and the goal chosen anew this often (sooner when the "
           "choice is no longer usable), (0, 60]")};
}

std::vector<Binding> subgoal_bindings(mission::SubgoalParams& p) {
  using P = mission::SubgoalParams;
  const char* s = "SubgoalParams";
  return {bind(p, s, "radius", &P::radius, "m",
               "radius of the arc of sub-goal candidates (kept inside the local map), (0, 10]"),
          bind(p, s, "step", &P::step, "rad", "spacing of the candidates, (0, 1]"),
          bind(p, s, "half_view", &P::half_view, "rad",
               "candidates within this of the goal bearing, (0, pi]"),
          bind(p, s, "k_traversability", &P::k_traversability, "1",
               "weight of the straight-line traversability in the cost-to-come, >= 0"),
          bind(p, s, "hysteresis", &P::hysteresis, "m",
               "keep the previous sub-goal unless a candidate is this much cheaper, >= 0"),
          bind(p, s, "margin", &P::margin, "m",
               "clearance beyond the footprint for a candidate to be free, >= 0")};
}

std::vector<Binding> branch_bindings(mission::BranchParams& p) {
  using P = mission::BranchParams;
  const char* s = "BranchParams";
  return {bind(p, s, "radius", &P::radius, "m",
               "radius of the ring of branch candidates (kept inside the local map), (0, 10]"),
          bind(p, s, "step", &P::step, "rad", "spacing of the ring candidates, (0, 1]"),
          bind(p, s, "link_distance", &P::link_distance, "m",
               "single-linkage cut: candidates closer than this join a branch, > 0"),
          bind(p, s, "min_width", &P::min_width, "m",
               "branches whose arc on the ring is shorter are dropped, >= 0"),
          bind(p, s, "margin", &P::margin, "m",
               "clearance beyond the footprint for a candidate to be free, >= 0")};
}

std::vector<Binding> reactive_bindings(reactive::ReactiveParams& p) {
  using P = reactive::ReactiveParams;
  const char* s = "ReactiveParams";
  std::vector<Binding> b{
      bind_choice(
          p.tracker, s, "tracker",
          "clf (the CLF law towards the current waypose) or pure_pursuit (baseline)",
          {{"clf", reactive::Tracker::kClf}, {"pure_pursuit", reactive::Tracker::kPurePursuit}}),
      bind_choice(p.speed_range, s, "speed_range",
                  "v_r: full speed until the braking distance of the path left (braking), "
                  "from the path length left (remaining_path) or from the distance to the "
                  "waypose (waypose, as printed)",
                  {{"braking", reactive::SpeedRange::kBraking},
                   {"remaining_path", reactive::SpeedRange::kRemainingPath},
                   {"waypose", reactive::SpeedRange::kWaypose}})};
  for (Binding& x : std::vector<Binding>{
           bind(p, s, "rate", &P::rate, "Hz", "reactive ticks per second, [1, 10000]"),
           bind(p, s, "braking_deceleration", &P::braking_deceleration, "m/s^2",
                "b of the braking speed law, v_r <= sqrt(2 b (path left - goal_tolerance)), "
                "(0, 10]"),
           bind(p, s, "lookahead", &P::lookahead, "m", "pure pursuit's look-ahead, (0, 5]"),
           bind(p, s, "waypose_tolerance", &P::waypose_tolerance, "m",
                "advance to the next waypose within this distance (pure pursuit: at least "
                "lookahead), (0, 5]"),
           bind(p, s, "behind_angle", &P::behind_angle, "rad",
                "... or when it lies this far behind (abs(delta)), (pi/2, pi]"),
           bind(p, s, "goal_tolerance", &P::goal_tolerance, "m",
                "stop within this distance of the plan's last waypose, (0, 5]"),
           bind(p, s, "max_pose_age", &P::max_pose_age, "s",
                "older poses give a stop command (watchdog), > 0"),
           bind(p, s, "max_acceleration", &P::max_acceleration, "m/s^2",
                "largest change rate of v_x, v_y while walking or turning (0: off), >= 0"),
           bind(p, s, "max_yaw_acceleration", &P::max_yaw_acceleration, "rad/s^2",
                "largest change rate of the yaw rate (0: off), >= 0"),
           bind(p, s, "max_plan_age", &P::max_plan_age, "s",
                "older plans give a stop command, > 0"),
           bind(
               p.safety, "SafetyParams", "filter", &reactive::SafetyParams::filter, "-",
               "the CBF safety filter on the clearance of the plan's local map (docs/reactive.md)"),
           bind(p.safety, "SafetyParams", "barrier_rate", &reactive::SafetyParams::barrier_rate,
                "1/s",
                "gamma of dh/dt >= -gamma h: the clearance barrier decays no faster, "
                "(0, 100]"),
           bind(p.safety, "SafetyParams", "barrier_margin", &reactive::SafetyParams::barrier_margin,
                "m", "clearance the filter keeps beyond the footprint disc, [0, 1]"),
           bind(p.safety, "SafetyParams", "barrier_influence",
                &reactive::SafetyParams::barrier_influence, "m",
                "obstacles farther than this beyond the barrier margin are ignored, > 0")})
    b.push_back(std::move(x));
  return b;
}

std::vector<Binding> planner_bindings(planning::PlannerParams& p) {
  using P = planning::PlannerParams;
  const char* s = "PlannerParams";
  std::vector<Binding> b{
      bind(p, s, "goal_bias", &P::goal_bias, "1", "probability of sampling the goal, [0, 1]"),
      bind(p, s, "gaussian_probability", &P::gaussian_probability, "1",
           "probability of a Gaussian sample around the best path (or goal), [0, 1]"),
      bind(p, s, "gaussian_sigma", &P::gaussian_sigma, "m", "std dev of Gaussian samples, (0, 10]"),
      bind(p, s, "sector_probability", &P::sector_probability, "1",
           "probability of a sample in the sector towards the goal, [0, 1]"),
      bind(p, s, "sector_half_angle", &P::sector_half_angle, "rad",
           "half-angle of that sector, (0, pi]"),
      bind(p, s, "route_probability", &P::route_probability, "1",
           "probability of a sample near the global layer's way through the local map "
           "(without one: in the sector), [0, 1]"),
      bind(p, s, "route_sigma", &P::route_sigma, "m",
           "standard deviation of route samples, (0, 10]"),
      bind(p, s, "domain_radius", &P::domain_radius, "m",
           "a node whose Extend was blocked takes only samples this close (dynamic domain; "
           "0: off), [0, 50]"),
      bind(p, s, "kappa", &P::kappa, "m", "path-length cap of Extend, (0, 20]"),
      bind(p, s, "steer_tolerance", &P::steer_tolerance, "m",
           "Steer ends this close to its target, (0, 0.5]"),
      bind(p, s, "goal_tolerance", &P::goal_tolerance, "m",
           "a node this close to the goal reaches it, (0, 5]"),
      bind(p, s, "rollout_step", &P::rollout_step, "s",
           "longest hold of one command in an edge, (0, 1]"),
      bind(p, s, "rollout_step_length", &P::rollout_step_length, "m",
           "longest path of one held command, (0, 1]"),
      bind(p, s, "rollout_tail_fraction", &P::rollout_tail_fraction, "1",
           "near the target a held command covers at least this fraction of the distance left "
           "(0: plain rollout_step), [0, 1)"),
      bind(p, s, "rollout_step_turn", &P::rollout_step_turn, "rad",
           "... while it turns at most this much, (0, pi]"),
      bind(p, s, "rollout_sample", &P::rollout_sample, "s",
           "longest time between trajectory samples, (0, rollout_step]"),
      bind(p, s, "max_steer_length", &P::max_steer_length, "m",
           "Steer gives up after this path length, (0, 50]"),
      bind(p, s, "eta", &P::eta, "m^2",
           "near-set constant of L(m) = eta (log m / m)^(2/xi) (ell is a squared distance), > 0"),
      bind(p, s, "xi", &P::xi, "1", "dimension in L(m), [1, 100]"),
      bind(p, s, "max_near_ell", &P::max_near_ell, "m^2", "cap of L(m), > 0"),
      bind(p, s, "traversability_gap", &P::traversability_gap, "m",
           "T_k: largest traversability difference of near nodes (inf: off), > 0"),
      bind(p, s, "k_t", &P::k_t, "1", "weight of traversability in c = d + k_t T, >= 0"),
      bind(p, s, "lateral_weight", &P::lateral_weight, "1",
           "lateral walking costs this many times forward walking, [1, 100]"),
      bind(p, s, "fov_penalty", &P::fov_penalty, "m^2/rad",
           "k_delta of the FoV-penalised distance (0: plain ell), >= 0"),
      bind(p, s, "max_rewire_subtree", &P::max_rewire_subtree, "-",
           "rewires re-steer at most this many descendants, >= 1"),
      bind(p, s, "max_nodes", &P::max_nodes, "-", "tree size cap, >= 2"),
      bind(p, s, "index_cell", &P::index_cell, "m", "bucket size of the spatial index, (0, 10]"),
      bind(p, s, "turn_in_place", &P::turn_in_place, "-",
           "Steer rolls out the reactive loop's (walking) turn into the FoV, its time in the "
           "cost (false: the CLF alone)"),
      bind(p, s, "model_reactive", &P::model_reactive, "-",
           "Steer rolls out the reactive loop's cruise speed, limits and ramp (reactive.max_*) "
           "from each node's command (false: the law itself; then use "
           "reactive.waypose_tolerance 0.4)"),
      bind(p, s, "lower_bound_pruning", &P::lower_bound_pruning, "-",
           "skip ChooseParent/ReWire candidates whose cost bound cannot win (same tree)"),
      bind(p, s, "clearance_margin", &P::clearance_margin, "m",
           "edges keep this clearance beyond the footprint; a start with less leaves through "
           "clearances that do not decrease until they reach it, [0, 1]")};
  b.push_back(bind_choice(p.metric, "PlannerParams", "metric",
                          "distance part of edge costs: arc_length (trajectory length) or "
                          "lyapunov (ell, as printed in the paper)",
                          {{"arc_length", planning::EdgeCostMetric::kArcLength},
                           {"lyapunov", planning::EdgeCostMetric::kLyapunov}}));
  return b;
}

std::vector<Binding> clf_bindings(clf::ClfParams& p) {
  const char* s = "ClfParams";
  return {
      bind(p, s, "alpha", &clf::ClfParams::alpha, "1",
           "yaw penalty in J = v_y^2 + alpha omega^2, > 0"),
      bind(p, s, "beta", &clf::ClfParams::beta, "1",
           "angular scale; field of view +-pi/(2 beta), > 0"),
      bind(p, s, "gamma", &clf::ClfParams::gamma, "m", "heading weight in ell, > 0"),
      bind(p, s, "k_r1", &clf::ClfParams::k_r1, "m/s", "asymptotic radial speed, > 0"),
      bind(p, s, "k_r2", &clf::ClfParams::k_r2, "m", "distance of half radial speed, > 0"),
      bind(p, s, "k_delta1", &clf::ClfParams::k_delta1, "rad/s", "angular feedback gain, > 0"),
      bind(p, s, "k_delta2", &clf::ClfParams::k_delta2, "m", "distance of half angular gain, > 0"),
      bind(p, s, "fov_hysteresis", &clf::ClfParams::fov_hysteresis, "rad",
           "a turn in place into the FoV (planner and reactive loop) ends this far inside it, "
           "[0, 1]"),
      bind(p, s, "fov_min_range", &clf::ClfParams::fov_min_range, "m",
           "... and begins only farther than this from the target, [0, 5] (0: the angle "
           "alone)")};
}

std::vector<Binding> robot_bindings(sim::AlipParams& a, RobotParams& r) {
  const char* sa = "AlipParams";
  const char* sr = "RobotParams";
  return {
      bind(r, sr, "footprint_radius", &RobotParams::footprint_radius, "m",
           "disc checked against obstacles, [0, 2]"),
      bind(r, sr, "max_forward_speed", &RobotParams::max_forward_speed, "m/s",
           "largest |v_x|, (0, 5]"),
      bind(r, sr, "max_lateral_speed", &RobotParams::max_lateral_speed, "m/s",
           "largest |v_y|, (0, 5]"),
      bind(r, sr, "max_yaw_rate", &RobotParams::max_yaw_rate, "rad/s",
           "largest |yaw rate|, (0, 10]"),
      bind(r, sr, "turn_in_place_rate", &RobotParams::turn_in_place_rate, "rad/s",
           "yaw rate of a turn into the field of view, (0, max_yaw_rate]"),
      bind(r, sr, "turn_walk_speed", &RobotParams::turn_walk_speed, "m/s",
           "walking speed straight at the target during that turn (0: turn in place), "
           "[0, max_lateral_speed]"),
      bind(a, sa, "gravity", &sim::AlipParams::gravity, "m/s^2", "g of the ALIP model, (0, 100]"),
      bind(a, sa, "com_height", &sim::AlipParams::com_height, "m",
           "centre-of-mass height H, (0, 10]"),
      bind(a, sa, "step_duration", &sim::AlipParams::step_duration, "s",
           "nominal step time tau, (0, 5]"),
      bind(a, sa, "step_time_jitter", &sim::AlipParams::step_time_jitter, "s",
           "uniform +-jitter of each step's duration, [0, tau/2]"),
      bind(a, sa, "foot_placement_noise", &sim::AlipParams::foot_placement_noise, "m",
           "std dev of the foot error per axis, [0, 1]"),
      bind(a, sa, "push_probability", &sim::AlipParams::push_probability, "1",
           "probability that a step starts with a push (0: off), [0, 1]"),
      bind(a, sa, "push_speed", &sim::AlipParams::push_speed, "m/s",
           "velocity a push adds in a random direction, [0, 2]")};
}

std::vector<Binding> map_bindings(map::LocalMapParams& m) {
  const char* sl = "LocalMapParams";
  const char* st = "TerrainParams";
  map::TerrainParams& t = m.terrain;
  return {bind(m, sl, "side", &map::LocalMapParams::side, "m",
               "side of the robot-centric local map, (0, 20]"),
          bind(m, sl, "glass_wall_cleanup", &map::LocalMapParams::glass_wall_cleanup, "-",
               "shadow cells behind obstacles seen from the robot"),
          bind(m, sl, "cell_size", &map::LocalMapParams::cell_size, "m",
               "a world with finer cells is coarsened by floor(cell_size / resolution) "
               "(blocked or unknown when any merged cell is; 0: footprint_radius / 3), [0, 1]"),
          bind(t, st, "smoothing_radius", &map::TerrainParams::smoothing_radius, "m",
               "radius of the elevation smoothing disc, [0, 2]"),
          bind(t, st, "min_known_fraction", &map::TerrainParams::min_known_fraction, "1",
               "fraction of known disc cells for a cell to stay known, [0, 1]"),
          bind(t, st, "max_slope", &map::TerrainParams::max_slope, "1",
               "steeper cells are obstacles (rise over run), > 0"),
          bind(t, st, "max_step_height", &map::TerrainParams::max_step_height, "m",
               "larger jumps to a neighbour are obstacles, > 0"),
          bind(t, st, "max_elevation", &map::TerrainParams::max_elevation, "m",
               "higher cells are obstacles (inf: off; indoor worlds recommend one)"),
          bind(t, st, "min_hole_radius", &map::TerrainParams::min_hole_radius, "m",
               "unknown regions at least this wide are holes, [0, 10]"),
          bind(t, st, "k_s", &map::TerrainParams::k_s, "m",
               "weight of slope in the traversability integrand, >= 0"),
          bind(t, st, "k_r", &map::TerrainParams::k_r, "1",
               "weight of the height relative to the robot, C_e - z_r, >= 0"),
          bind(t, st, "unknown_cost", &map::TerrainParams::unknown_cost, "m",
               "added cost of cells of unknown raw elevation, >= 0"),
          bind(t, st, "blocked_cost", &map::TerrainParams::blocked_cost, "m",
               "cost shown on blocked cells, >= 0")};
}

std::vector<Binding> generator_bindings(GeneratorParams& params) {
  using namespace worlds;
  return std::visit(
      [](auto& p) -> std::vector<Binding> {
        using T = std::decay_t<decltype(p)>;
        if constexpr (std::is_same_v<T, WaveFieldParams>) {
          const char* s = "wave_field";
          return {
              bind(p, s, "size_x", &T::size_x, "m", "extent along x, [2, 200]"),
              bind(p, s, "size_y", &T::size_y, "m", "extent along y, [2, 200]"),
              bind(p, s, "amplitude", &T::amplitude, "m",
                   "valley-to-crest height of the humps, [0, 5]"),
              bind(p, s, "wavelength", &T::wavelength, "m", "crest-to-crest distance, [0.5, 100]"),
              bind(p, s, "ripple", &T::ripple, "m",
                   "valley-to-crest height of the orthogonal ripple, [0, 2]"),
              bind(p, s, "ripple_wavelength", &T::ripple_wavelength, "m",
                   "ripple wavelength, [0.5, 100]"),
              bind(p, s, "noise", &T::noise, "m", "half-width of uniform noise, [0, 0.5]")};
        } else if constexpr (std::is_same_v<T, OutdoorParams>) {
          const char* s = "outdoor";
          return {bind(p, s, "size_x", &T::size_x, "m", "extent along x, [2, 200]"),
                  bind(p, s, "size_y", &T::size_y, "m", "extent along y, [2, 200]"),
                  bind(p, s, "humps", &T::humps, "-", "number of Gaussian humps, [0, 1000]"),
                  bind(p, s, "hump_height", &T::hump_height, "m", "largest hump peak, [0, 5]"),
                  bind(p, s, "hump_sigma", &T::hump_sigma, "m",
                       "largest hump standard deviation, [0.1, 20]"),
                  bind(p, s, "rocks", &T::rocks, "-", "narrow 0.6 m rocks (obstacles), [0, 1000]"),
                  bind(p, s, "unknown_fraction", &T::unknown_fraction, "1",
                       "fraction of unknown cells, [0, 0.5]"),
                  bind(p, s, "unknown_patches", &T::unknown_patches, "1/m^2",
                       "unknown discs (radius 0.05-0.3 m) per square metre, [0, 10]"),
                  bind(p, s, "noise", &T::noise, "m", "half-width of uniform noise, [0, 0.5]")};
        } else if constexpr (std::is_same_v<T, IndoorParams>) {
          const char* s = "indoor_lab";
          return {bind(p, s, "size_x", &T::size_x, "m", "room extent along x, [4, 200]"),
                  bind(p, s, "size_y", &T::size_y, "m", "room extent along y, [4, 200]"),
                  bind(p, s, "boxes", &T::boxes, "-", "number of boxes, [0, 1000]"),
                  bind(p, s, "box_height", &T::box_height, "m", "box height, [0.05, 5]"),
                  bind(p, s, "holes", &T::holes, "-", "number of unknown pits, [0, 1000]"),
                  bind(p, s, "wall_height", &T::wall_height, "m", "outer wall height, [0.1, 10]"),
                  bind(p, s, "clear_radius", &T::clear_radius, "m",
                       "kept free around start and goal, [0, 10]")};
        } else if constexpr (std::is_same_v<T, CorridorParams>) {
          const char* s = "plus_corridors";
          return {
              bind(p, s, "size_x", &T::size_x, "m", "extent along x, [6, 200]"),
              bind(p, s, "size_y", &T::size_y, "m", "extent along y, [6, 200]"),
              bind(p, s, "width", &T::width, "m", "corridor width, [0.5, 10]"),
              bind(p, s, "crossings", &T::crossings, "-", "number of crossing corridors, [1, 20]"),
              bind(p, s, "wall_height", &T::wall_height, "m", "wall height, [0.1, 10]")};
        } else if constexpr (std::is_same_v<T, FourBlockParams>) {
          const char* s = "four_block_loop";
          return {bind(p, s, "width", &T::width, "m", "corridor width, [0.8, 5]"),
                  bind(p, s, "wall_height", &T::wall_height, "m", "block height, [0.1, 10]")};
        } else if constexpr (std::is_same_v<T, SpiralParams>) {
          const char* s = "spiral_maze";
          return {bind(p, s, "size", &T::size, "m", "side of the maze, [8, 200]"),
                  bind(p, s, "corridor", &T::corridor, "m", "corridor width, [0.8, 10]"),
                  bind(p, s, "wall_thickness", &T::wall_thickness, "m", "wall thickness, [0.1, 2]"),
                  bind(p, s, "wall_height", &T::wall_height, "m", "wall height, [0.1, 10]")};
        } else {
          const char* s = "glass_loop";
          return {bind(p, s, "width", &T::width, "m", "corridor width, [0.8, 5]"),
                  bind(p, s, "wall_thickness", &T::wall_thickness, "m",
                       "glass wall thickness, [0.1, 1]"),
                  bind(p, s, "wall_height", &T::wall_height, "m", "wall height, [0.1, 10]")};
        }
      },
      params);
}

std::optional<GeneratorParams> generator_defaults(std::string_view name) {
  if (name == "wave_field") return worlds::WaveFieldParams{};
  if (name == "outdoor") return worlds::OutdoorParams{};
  if (name == "indoor_lab") return worlds::IndoorParams{};
  if (name == "plus_corridors") return worlds::CorridorParams{};
  if (name == "four_block_loop") return worlds::FourBlockParams{};
  if (name == "spiral_maze") return worlds::SpiralParams{};
  if (name == "glass_loop") return worlds::GlassLoopParams{};
  return std::nullopt;
}

/// Parses one file, remembering where each key was for error messages.
class Parser {
 public:
  Parser(std::string_view name, std::string base_dir)
      : name_(name), base_dir_(std::move(base_dir)) {}

  [[noreturn]] void error(const YAML::Node& node, std::string_view key,
                          std::string_view problem) const {
    std::string where(name_);
    const YAML::Mark mark = node.Mark();
    if (mark.line >= 0) where += ":" + std::to_string(mark.line + 1);
    fail(where, std::string(key) + ": " + std::string(problem));
  }

  /// Runs f, turning a ValueError into an error at node.
  template <class F>
  void guarded(const YAML::Node& node, std::string_view key, F&& f) {
    try {
      f();
    } catch (const ValueError& e) {
      error(node, key, e.message);
    }
  }

  /// Applies a mapping of parameters to bindings; records where each was set.
  void apply_section(const YAML::Node& node, std::string_view section,
                     const std::vector<Binding>& bindings) {
    if (!node.IsMap()) error(node, section, "expected a mapping of parameters");
    for (const auto& entry : node) {
      const std::string key = entry.first.Scalar();
      const auto it = std::find_if(bindings.begin(), bindings.end(),
                                   [&](const Binding& b) { return b.key == key; });
      const std::string full = std::string(section) + "." + key;
      if (it == bindings.end()) {
        std::string known;
        for (const auto& b : bindings) known += (known.empty() ? "" : ", ") + b.key;
        error(entry.first, full, "unknown key (known: " + known + ")");
      }
      guarded(entry.second, full, [&] { it->set(entry.second); });
      where_[it->validated_name] = {full, entry.second};
    }
  }

  /// Turns a validate() message into an error at the key that set the field.
  void check(const ValidationError& e, std::string_view section_fallback,
             const YAML::Node& fallback) {
    if (!e) return;
    const std::string field = e->substr(0, e->find(' '));
    const auto it = where_.find(field);
    if (it != where_.end()) error(it->second.second, it->second.first, *e);
    error(fallback, section_fallback, *e);
  }

  std::string resolve(const std::string& path) const {
    std::filesystem::path p(path);
    if (p.is_relative() && !base_dir_.empty()) p = std::filesystem::path(base_dir_) / p;
    return p.lexically_normal().string();
  }

  std::string_view name() const { return name_; }

 private:
  std::string_view name_;
  std::string base_dir_;
  std::map<std::string, std::pair<std::string, YAML::Node>> where_;
};

void parse_world(Parser& parser, const YAML::Node& node, WorldSpec& world) {
  if (!node.IsMap()) parser.error(node, "world", "expected a mapping");
  const bool has_generator = static_cast<bool>(node["generator"]);
  const bool has_file = static_cast<bool>(node["file"]);
  if (has_generator == has_file)
    parser.error(node, "world", "give exactly one of 'generator' or 'file'");
  static const char* const kKeys[] = {"generator", "params", "resolution",   "seed",         "file",
                                      "format",    "origin", "height_scale", "height_offset"};
  for (const auto& entry : node) {
    const std::string key = entry.first.Scalar();
    if (std::find(std::begin(kKeys), std::end(kKeys), key) == std::end(kKeys)) {
      parser.error(entry.first, "world." + key, "unknown key");
    }
    const bool generator_only = key == "generator" || key == "params";
    const bool file_only = key == "file" || key == "format" || key == "origin" ||
                           key == "height_scale" || key == "height_offset";
    if ((generator_only && !has_generator) || (file_only && !has_file)) {
      parser.error(entry.first, "world." + key,
                   has_file ? "not used with a map file" : "not used with a generator");
    }
  }
  if (has_generator) {
    parser.guarded(node["generator"], "world.generator",
                   [&] { world.generator = scalar_text(node["generator"]); });
    const auto defaults = generator_defaults(world.generator);
    if (!defaults) {
      std::string known;
      for (auto n : worlds::generator_names())
        known += (known.empty() ? "" : ", ") + std::string(n);
      parser.error(node["generator"], "world.generator",
                   "unknown generator '" + world.generator + "' (known: " + known + ")");
    }
    world.generator_params = *defaults;
    if (node["params"]) {
      const std::vector<Binding> b = generator_bindings(world.generator_params);
      parser.apply_section(node["params"], "world.params", b);
      std::visit([&](const auto& p) { parser.check(p.validate(), "world.params", node["params"]); },
                 world.generator_params);
    }
  } else {
    parser.guarded(node["file"], "world.file",
                   [&] { world.file = parser.resolve(scalar_text(node["file"])); });
    if (node["format"]) {
      std::string text;
      parser.guarded(node["format"], "world.format", [&] { text = scalar_text(node["format"]); });
      const auto f = parse_map_format(text);
      if (!f)
        parser.error(node["format"], "world.format",
                     "'" + text + "' is not auto, ros, heightmap, movingai or csv");
      world.file_options.format = *f;
    }
    if (node["origin"]) {
      parser.guarded(node["origin"], "world.origin", [&] {
        const auto v = as_reals(node["origin"], 2);
        world.file_options.origin = {v[0], v[1]};
      });
    }
    for (const char* key : {"height_scale", "height_offset"}) {
      if (!node[key]) continue;
      double v = 0.0;
      parser.guarded(node[key], std::string("world.") + key, [&] { v = as_real(node[key]); });
      if (!std::isfinite(v)) parser.error(node[key], std::string("world.") + key, "must be finite");
      (std::string_view(key) == "height_scale" ? world.file_options.height_scale
                                               : world.file_options.height_offset) = v;
    }
  }
  if (node["resolution"]) {
    double r = 0.0;
    parser.guarded(node["resolution"], "world.resolution",
                   [&] { r = as_real(node["resolution"]); });
    world.common.resolution = r;
    world.file_options.resolution = r;
    if (has_generator) {
      parser.check(world.common.validate(), "world.resolution", node["resolution"]);
    } else if (!(r > 0.0 && r <= 100.0)) {
      parser.error(node["resolution"], "world.resolution", "must be in (0, 100]");
    }
  }
  if (node["seed"])
    parser.guarded(node["seed"], "world.seed", [&] { world.seed = as_seed(node["seed"]); });
}

}  // namespace

Scenario parse_scenario(std::string_view text, std::string_view name, const std::string& base_dir) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    fail(std::string(name) + ":" + std::to_string(e.mark.line + 1), "invalid YAML: " + e.msg);
  }
  Parser parser(name, base_dir);
  if (!root.IsMap()) parser.error(root, "scenario", "the file must be a mapping of keys");
  Scenario s;
  s.source = std::string(name);
  s.name = std::filesystem::path(std::string(name)).stem().string();
  static const char* const kKeys[] = {
      "name", "world", "start", "goal",    "goals",  "problem",  "mission", "seed",    "time_limit",
      "clf",  "robot", "map",   "planner", "system", "reactive", "global",  "subgoal", "branches"};
  for (const auto& entry : root) {
    const std::string key = entry.first.Scalar();
    if (std::find(std::begin(kKeys), std::end(kKeys), key) == std::end(kKeys)) {
      std::string known;
      for (const char* k : kKeys) known += (known.empty() ? "" : ", ") + std::string(k);
      parser.error(entry.first, key, "unknown key (known: " + known + ")");
    }
  }
  if (!root["world"]) parser.error(root, "world", "missing: every scenario needs a world");
  if (root["name"])
    parser.guarded(root["name"], "name", [&] { s.name = scalar_text(root["name"]); });
  parse_world(parser, root["world"], s.world);
  if (root["start"]) {
    parser.guarded(root["start"], "start", [&] {
      const auto v = as_reals(root["start"], 3);
      s.start = Pose2{v[0], v[1], v[2]};
    });
  }
  if (root["goal"] && root["goals"])
    parser.error(root["goals"], "goals", "give 'goal' or 'goals', not both");
  if (root["goal"]) {
    parser.guarded(root["goal"], "goal", [&] {
      const auto v = as_reals(root["goal"], 2);
      s.goals = {{v[0], v[1]}};
    });
  }
  if (root["goals"]) {
    const YAML::Node goals = root["goals"];
    if (!goals.IsSequence() || goals.size() == 0)
      parser.error(goals, "goals", "expected a non-empty list of [x, y]");
    for (const auto& g : goals) {
      parser.guarded(g, "goals", [&] {
        const auto v = as_reals(g, 2);
        s.goals.push_back({v[0], v[1]});
      });
    }
  }
  if (root["problem"]) {
    const YAML::Node p = root["problem"];
    if (!p.IsMap() || !p["scen"]) parser.error(p, "problem", "expected {scen: FILE, index: N}");
    for (const auto& entry : p) {
      const std::string key = entry.first.Scalar();
      if (key != "scen" && key != "index")
        parser.error(entry.first, "problem." + key, "unknown key");
    }
    ProblemSpec spec;
    parser.guarded(p["scen"], "problem.scen",
                   [&] { spec.scen = parser.resolve(scalar_text(p["scen"])); });
    if (p["index"]) {
      parser.guarded(p["index"], "problem.index", [&] { spec.index = as_int(p["index"]); });
      if (spec.index < 0) parser.error(p["index"], "problem.index", "must be >= 0");
    }
    if (s.start || !s.goals.empty())
      parser.error(p, "problem", "give a problem or start/goal, not both");
    s.problem = spec;
  }
  if (root["mission"]) {
    std::string mission_text;
    parser.guarded(root["mission"], "mission",
                   [&] { mission_text = scalar_text(root["mission"]); });
    const auto m = parse_mission(mission_text);
    if (!m) {
      parser.error(root["mission"], "mission",
                   "'" + mission_text +
                       "' is not go_to_goal, waypoints, turn_left, turn_right or return_to_start");
    }
    s.mission = *m;
  }
  if (root["seed"]) parser.guarded(root["seed"], "seed", [&] { s.seed = as_seed(root["seed"]); });
  if (root["time_limit"]) {
    parser.guarded(root["time_limit"], "time_limit",
                   [&] { s.time_limit = as_real(root["time_limit"]); });
    if (!(s.time_limit > 0.0 && s.time_limit <= 1e6))
      parser.error(root["time_limit"], "time_limit", "must be in (0, 1e6] s");
  }
  if (root["clf"]) {
    parser.apply_section(root["clf"], "clf", clf_bindings(s.clf));
    parser.check(s.clf.validate(), "clf", root["clf"]);
  }
  if (root["robot"]) {
    parser.apply_section(root["robot"], "robot", robot_bindings(s.alip, s.robot));
    parser.check(s.alip.validate(), "robot", root["robot"]);
    parser.check(s.robot.validate(), "robot", root["robot"]);
  }
  if (root["map"]) {
    parser.apply_section(root["map"], "map", map_bindings(s.map));
    parser.check(s.map.validate(), "map", root["map"]);
    s.max_elevation_set = static_cast<bool>(root["map"]["max_elevation"]);
  }
  if (root["planner"]) {
    parser.apply_section(root["planner"], "planner", planner_bindings(s.planner));
    parser.check(s.planner.validate(), "planner", root["planner"]);
  }
  if (root["system"]) {
    parser.apply_section(root["system"], "system", system_bindings(s.system));
    parser.check(s.system.validate(), "system", root["system"]);
  }
  if (root["reactive"]) {
    parser.apply_section(root["reactive"], "reactive", reactive_bindings(s.reactive));
    parser.check(s.reactive.validate(), "reactive", root["reactive"]);
  }
  if (root["global"]) {
    parser.apply_section(root["global"], "global", global_bindings(s.global));
    parser.check(s.global.validate(), "global", root["global"]);
  }
  if (root["subgoal"]) {
    parser.apply_section(root["subgoal"], "subgoal", subgoal_bindings(s.subgoal));
    parser.check(s.subgoal.validate(), "subgoal", root["subgoal"]);
  }
  if (root["branches"]) {
    parser.apply_section(root["branches"], "branches", branch_bindings(s.branches));
    parser.check(s.branches.validate(), "branches", root["branches"]);
  }
  return s;
}

Scenario load_scenario(const std::string& path) {
  const std::string text = read_text_file(path);
  return parse_scenario(text, path, std::filesystem::path(path).parent_path().string());
}

void apply_override(Scenario& s, std::string_view dotted_key, std::string_view value) {
  const std::size_t dot = dotted_key.find('.');
  const std::string section(dotted_key.substr(0, dot));
  const std::string key(dot == std::string_view::npos ? "" : dotted_key.substr(dot + 1));
  std::vector<Binding> bindings;
  if (section == "clf") {
    bindings = clf_bindings(s.clf);
  } else if (section == "robot") {
    bindings = robot_bindings(s.alip, s.robot);
  } else if (section == "map") {
    bindings = map_bindings(s.map);
  } else if (section == "planner") {
    bindings = planner_bindings(s.planner);
  } else if (section == "system") {
    bindings = system_bindings(s.system);
  } else if (section == "reactive") {
    bindings = reactive_bindings(s.reactive);
  } else if (section == "global") {
    bindings = global_bindings(s.global);
  } else if (section == "subgoal") {
    bindings = subgoal_bindings(s.subgoal);
  } else if (section == "branches") {
    bindings = branch_bindings(s.branches);
  } else {
    fail(dotted_key,
         "unknown section '" + section +
             "' (known: clf, robot, map, planner, system, reactive, global, subgoal, branches)");
  }
  const auto it = std::find_if(bindings.begin(), bindings.end(),
                               [&](const Binding& b) { return b.key == key; });
  if (it == bindings.end())
    fail(dotted_key, "unknown key '" + key + "' in section '" + section + "'");
  try {
    it->set(YAML::Node(std::string(value)));
  } catch (const ValueError& e) {
    fail(dotted_key, e.message);
  }
  if (key == "max_elevation") s.max_elevation_set = true;
  for (const ValidationError& e :
       {s.clf.validate(), s.alip.validate(), s.robot.validate(), s.map.validate(),
        s.planner.validate(), s.system.validate(), s.reactive.validate(), s.global.validate(),
        s.subgoal.validate(), s.branches.validate()}) {
    if (e) fail(dotted_key, *e);
  }
}

system::SimConfig make_sim_config(const Scenario& s, const LoadedWorld& world, std::uint64_t seed) {
  system::SimConfig config;
  config.world = &world.map;
  config.start = world.start;
  config.goals = world.goals;
  config.return_to_start = s.mission == Mission::kReturnToStart;
  if (s.mission == Mission::kTurnLeft || s.mission == Mission::kTurnRight) {
    config.turning =
        s.mission == Mission::kTurnLeft ? system::Turning::kLeft : system::Turning::kRight;
    if (world.goals.empty()) {
      fail(s.source, "mission " + std::string(to_string(s.mission)) +
                         " needs checkpoint goals (goal or goals) to know when it is complete");
    }
  }
  config.seed = seed;
  config.clf = s.clf;
  config.robot = s.robot;
  config.alip = s.alip;
  config.map = world.map_params;
  config.planner = s.planner;
  config.system = s.system;
  config.system.time_limit = s.time_limit;
  config.reactive = s.reactive;
  config.global = s.global;
  config.subgoal = s.subgoal;
  config.branches = s.branches;
  return config;
}

LoadedWorld load_world(const Scenario& s) {
  const std::uint64_t seed = s.world.seed.value_or(s.seed);
  LoadedWorld out{map::GridMap({0.05, {0, 0}, 1, 1}), {}, {}, s.map};
  std::optional<Pose2> start = s.start;
  std::vector<Vec2> goals = s.goals;
  if (!s.world.generator.empty()) {
    worlds::World w = std::visit(
        [&](const auto& p) -> worlds::World {
          using T = std::decay_t<decltype(p)>;
          if constexpr (std::is_same_v<T, worlds::WaveFieldParams>)
            return worlds::wave_field(p, s.world.common, seed);
          else if constexpr (std::is_same_v<T, worlds::OutdoorParams>)
            return worlds::outdoor(p, s.world.common, seed);
          else if constexpr (std::is_same_v<T, worlds::IndoorParams>)
            return worlds::indoor_lab(p, s.world.common, seed);
          else if constexpr (std::is_same_v<T, worlds::CorridorParams>)
            return worlds::plus_corridors(p, s.world.common, seed);
          else if constexpr (std::is_same_v<T, worlds::FourBlockParams>)
            return worlds::four_block_loop(p, s.world.common, seed);
          else if constexpr (std::is_same_v<T, worlds::SpiralParams>)
            return worlds::spiral_maze(p, s.world.common, seed);
          else
            return worlds::glass_loop(p, s.world.common, seed);
        },
        s.world.generator_params);
    if (!start) start = w.start;
    if (goals.empty()) goals = w.goals;
    if (!s.max_elevation_set) out.map_params.terrain.max_elevation = w.recommended_max_elevation;
    out.map = std::move(w.map);
  } else {
    out.map = load_map_file(s.world.file, s.world.file_options);
  }
  if (s.problem) {
    const auto problems = parse_movingai_scen(read_text_file(s.problem->scen), s.problem->scen);
    if (static_cast<std::size_t>(s.problem->index) >= problems.size()) {
      fail(s.source, "problem.index " + std::to_string(s.problem->index) + " is past the last of " +
                         std::to_string(problems.size()) + " problems in " + s.problem->scen);
    }
    const MovingAiProblem& p = problems[static_cast<std::size_t>(s.problem->index)];
    const map::GridGeometry& g = out.map.geometry();
    if (p.map_width != g.width || p.map_height != g.height) {
      fail(s.source, "problem is for a " + std::to_string(p.map_width) + " x " +
                         std::to_string(p.map_height) + " map, the world is " +
                         std::to_string(g.width) + " x " + std::to_string(g.height));
    }
    const Vec2 a = movingai_cell_center(p.start_x, p.start_y, p.map_height, g.resolution, g.origin);
    const Vec2 b = movingai_cell_center(p.goal_x, p.goal_y, p.map_height, g.resolution, g.origin);
    start = Pose2{a.x, a.y, std::atan2(b.y - a.y, b.x - a.x)};
    goals = {b};
  }
  if (!start) fail(s.source, "start: missing (a map-file world needs 'start' or 'problem')");
  if (!start->is_finite()) fail(s.source, "start: must be finite");
  if (!out.map.geometry().contains(start->position()))
    fail(s.source, "start: lies outside the map");
  const bool needs_goal = s.mission != Mission::kTurnLeft && s.mission != Mission::kTurnRight;
  if (needs_goal && goals.empty())
    fail(s.source, "goal: missing (mission " + std::string(to_string(s.mission)) + " needs one)");
  if (s.mission == Mission::kGoToGoal && goals.size() > 1) {
    fail(s.source, "goals: mission go_to_goal takes one goal, found " +
                       std::to_string(goals.size()) + " (use waypoints)");
  }
  for (const Vec2& g : goals) {
    if (!g.is_finite()) fail(s.source, "goal: must be finite");
  }
  out.start = *start;
  out.goals = std::move(goals);
  return out;
}

MapInput load_map_input(const std::string& path, const MapFileOptions& options) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".yaml" || ext == ".yml") {
    const std::string text = read_text_file(path);
    YAML::Node root;
    try {
      root = YAML::Load(text);
    } catch (const YAML::Exception& e) {
      fail(path + ":" + std::to_string(e.mark.line + 1), "invalid YAML: " + e.msg);
    }
    if (root.IsMap() && root["world"]) {
      const Scenario s =
          parse_scenario(text, path, std::filesystem::path(path).parent_path().string());
      LoadedWorld w = load_world(s);
      return {"scenario", std::move(w.map), w.start, std::move(w.goals), w.map_params};
    }
    if (root.IsMap() && root["image"]) return {"ros", load_ros_map(path), std::nullopt, {}, {}};
    fail(path, "a YAML input must be a scenario (with 'world') or a ROS map (with 'image')");
  }
  MapFileOptions o = options;
  if (o.format == MapFormat::kAuto) {
    if (ext == ".map")
      o.format = MapFormat::kMovingAi;
    else if (ext == ".csv")
      o.format = MapFormat::kCsv;
    else if (ext == ".png" || ext == ".pgm")
      o.format = MapFormat::kHeightmap;
  }
  const char* kind = o.format == MapFormat::kMovingAi ? "movingai"
                     : o.format == MapFormat::kCsv    ? "csv"
                     : o.format == MapFormat::kRos    ? "ros"
                                                      : "heightmap";
  return {kind, load_map_file(path, o), std::nullopt, {}, {}};
}

std::string scenario_schema_markdown() {
  std::ostringstream md;
  md << "# Scenario files\n\n"
        "<!-- Generated by `clfnav schema` from the field tables that parse the files; "
        "a test keeps this page identical to its output. -->\n\n"
        "A scenario is one YAML file describing a run. Relative paths are resolved against the\n"
        "scenario file's folder. Unknown keys and out-of-range values are errors that name the\n"
        "key and its line. Units are SI; angles in radians.\n\n"
        "## Top-level keys\n\n"
        "| key | type | default | meaning |\n| --- | --- | --- | --- |\n"
        "| `name` | text | file stem | name shown in reports |\n"
        "| `world` | mapping | required | the world: a generator or a map file (below) |\n"
        "| `start` | [x, y, theta] | generator's | start pose [m, m, rad] |\n"
        "| `goal` | [x, y] | generator's | the goal position [m] |\n"
        "| `goals` | [[x, y], ...] | generator's | goals in order (waypoints, loops) |\n"
        "| `problem` | {scen: FILE, index: N} | none | start and goal from a Moving AI .scen line "
        "(0-based) |\n"
        "| `mission` | text | go_to_goal | go_to_goal, waypoints, turn_left, turn_right, "
        "return_to_start |\n"
        "| `seed` | integer | 1 | seed of every random choice of the run |\n"
        "| `time_limit` | number | 600 | simulated-time limit of a run [s], (0, 1e6] |\n"
        "| `clf`, `robot`, `map`, `planner`, `system`, `reactive`, `global` | mapping | defaults | "
        "parameter "
        "overrides (below) |\n\n"
        "## `world`\n\n"
        "Either `generator` (one of ";
  bool first = true;
  for (auto n : worlds::generator_names()) {
    md << (first ? "" : ", ") << '`' << n << '`';
    first = false;
  }
  md << ") with optional `params`, `resolution` [m/cell] (default 0.05, [0.01, 1]) and `seed`\n"
        "(default: the scenario seed); or `file` with optional `format` (auto, ros, heightmap, "
        "movingai,\n"
        "csv; auto picks by extension), `resolution` [m/cell] (heightmap, movingai, csv; default "
        "0.05),\n"
        "`origin` [x, y] of the lower-left corner [m] (default [0, 0]), `height_scale` [m] "
        "(elevation of\n"
        "the brightest heightmap value above `height_offset`, default 1) and `height_offset` [m]\n"
        "(default 0). ROS maps take resolution and origin from their own YAML.\n\n"
        "Indoor generators recommend an obstacle height (`map.max_elevation`) that makes their "
        "boxes\n"
        "and walls obstacles as a whole; it applies unless the scenario sets "
        "`map.max_elevation`.\n\n";
  const auto table = [&](const std::string& title, const std::vector<Binding>& bindings) {
    md << "### " << title << "\n\n| key | unit | default | meaning |\n| --- | --- | --- | --- |\n";
    for (const Binding& b : bindings) {
      md << "| `" << b.key << "` | " << b.unit << " | " << b.default_text << " | " << b.doc
         << " |\n";
    }
    md << "\n";
  };
  for (auto n : worlds::generator_names()) {
    GeneratorParams p = *generator_defaults(n);
    table("`world.params` for `" + std::string(n) + "`", generator_bindings(p));
  }
  md << "## Parameter sections\n\n";
  clf::ClfParams c;
  table("`clf` (paper Table I)", clf_bindings(c));
  sim::AlipParams a;
  RobotParams r;
  table("`robot`", robot_bindings(a, r));
  map::LocalMapParams m;
  table("`map`", map_bindings(m));
  planning::PlannerParams pl;
  table("`planner` (CLF-RRT*, paper Sec. IV)", planner_bindings(pl));
  system::SystemParams sy;
  table("`system` (the two loops, paper Sec. V)", system_bindings(sy));
  reactive::ReactiveParams re;
  table("`reactive` (the 300 Hz loop, paper Sec. V-C)", reactive_bindings(re));
  system::GlobalParams gl;
  table("`global` (map memory, cost-to-go and recoveries; beyond the paper)", global_bindings(gl));
  mission::SubgoalParams sg;
  table("`subgoal` (the sub-goal finder's arc, paper Sec. V-B-3)", subgoal_bindings(sg));
  mission::BranchParams br;
  table("`branches` (intersections of turn missions, paper Sec. VI-E)", branch_bindings(br));
  return md.str();
}

}  // namespace clfnav::io
