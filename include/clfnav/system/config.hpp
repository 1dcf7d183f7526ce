#pragma once
/// @file
/// The run configuration: what a run of the system needs (the true world,
/// the mission, the seed and every module's parameters), and the system's own
/// parameters. Both runners (lockstep.hpp, runtime/realtime.hpp) and the
/// scenario files (scenario/scenario.hpp, make_sim_config) share it.

#include <cstdint>
#include <vector>

#include <clfnav/clf/clf.hpp>
#include <clfnav/core/fields.hpp>
#include <clfnav/core/robot.hpp>
#include <clfnav/map/local_map.hpp>
#include <clfnav/mission/intersections.hpp>
#include <clfnav/mission/subgoal.hpp>
#include <clfnav/planning/planner.hpp>
#include <clfnav/reactive/controller.hpp>
#include <clfnav/sim/alip.hpp>
#include <clfnav/system/global_layer.hpp>
#include <clfnav/system/track_filter.hpp>
#include <clfnav/worlds/movers.hpp>

namespace clfnav::system {

/// Parameters of the system and of the simulation around it (fields() gives
/// units, ranges and meanings).
struct SystemParams {
  double planner_rate{5.0};
  std::size_t planner_iterations{150};
  std::size_t planner_stall_iterations{40};
  double planner_stall_fraction{0.01};
  bool warm_start{true};
  /// The robot follows the previous plan (and a cycle warm-starts) while its
  /// estimate is within follow_tolerance of the plan's trajectory; farther
  /// (pushed, slipped), the tree starts afresh from where it is.
  double follow_tolerance{0.1};
  /// A tree that found nothing yet keeps growing across cycles while the
  /// robot stands within resume_distance and resume_angle of its root.
  double resume_distance{0.15};
  double resume_angle{0.15};
  double goal_tolerance{0.5};
  /// [s] simulated-time limit, in kTimeLimitRange: not a field, a scenario's
  /// top-level time_limit sets it.
  double time_limit{600.0};
  /// The admissible time_limit (validate(), the scenario reader, the schema).
  static constexpr Range kTimeLimitRange = open_closed(0, 1e6);
  double no_progress_time{40.0};
  double progress_distance{0.25};
  double checkpoint_tolerance{1.0};
  double no_plan_time{20.0};
  double pose_noise{0.0};
  double stop_speed{0.05};

  static constexpr std::string_view kSection = "system";
  template <class Self, class V>
  static void fields(Self& p, V&& v) {
    v.number("planner_rate", p.planner_rate, "Hz", open_closed(0, 100),
             "planning cycles per second");
    v.number("planner_iterations", p.planner_iterations, "-", at_least(1),
             "CLF-RRT* iterations per cycle in lockstep runs (real time: 0.8 of the period)");
    v.number("planner_stall_iterations", p.planner_stall_iterations, "-", non_negative(),
             "a cycle ends early once its path improved by less than planner_stall_fraction "
             "for this many iterations (0: never)");
    v.number("planner_stall_fraction", p.planner_stall_fraction, "1", closed_open(0, 1),
             "relative improvement that counts for planner_stall_iterations");
    v.boolean("warm_start", p.warm_start,
              "keep the path to the current waypose between cycles (Sec. VI-E)");
    v.number("follow_tolerance", p.follow_tolerance, "m", positive(),
             "a cycle warm-starts only while the robot's estimate is this close to the previous "
             "plan's trajectory (farther, pushed or slipped: a fresh tree)");
    v.number("resume_distance", p.resume_distance, "m", positive(),
             "a tree that found no path yet grows on while the robot is this close to its root "
             "...");
    v.number("resume_angle", p.resume_angle, "rad", positive(), "... and turned less than this");
    v.number("goal_tolerance", p.goal_tolerance, "m", open_closed(0, 5),
             "a mission goal is reached this close");
    v.number("no_progress_time", p.no_progress_time, "s", positive(),
             "fail when the goal got no progress_distance closer for this long");
    v.number("progress_distance", p.progress_distance, "m", positive(),
             "what counts as progress towards the goal (straight line or cost-to-go)");
    v.number("checkpoint_tolerance", p.checkpoint_tolerance, "m", positive(),
             "turn missions reach their checkpoint goals at least this close, and walking this "
             "far counts as progress");
    v.number("no_plan_time", p.no_plan_time, "s", positive(),
             "fail when no plan was published for this long");
    v.number("pose_noise", p.pose_noise, "m", non_negative(),
             "std dev of the pose estimate per axis (heading: this / 1 m rad)");
    v.number("stop_speed", p.stop_speed, "m/s", positive(),
             "below this, > 1 m from the goal, a stop-and-go event starts");
  }

  [[nodiscard]] ValidationError validate() const;
  /// The convergence part of a cycle's stop condition (the runner adds its
  /// iteration or time budget).
  [[nodiscard]] planning::StopCondition cycle_stop() const noexcept;
};

/// Turn missions (Sec. VI-E): which way to turn at every intersection.
enum class Turning { kNone, kLeft, kRight };

/// Everything a run needs.
/// The simulated perception of moving obstacles: what the reactive loop's
/// tracks (reactive::TrackedObject) know of the movers, and how late.
struct TrackingParams {
  double latency{0.05};
  double position_noise{0.02};
  double velocity_noise{0.05};
  double range{6.0};
  double horizon{1.5};

  static constexpr std::string_view kSection = "tracking";
  template <class Self, class V>
  static void fields(Self& p, V&& v) {
    v.number("latency", p.latency, "s", closed(0, 1),
             "age of a track when the reactive loop gets it (it predicts the position on)");
    v.number("position_noise", p.position_noise, "m", closed(0, 1),
             "standard deviation of a track's position, per axis");
    v.number("velocity_noise", p.velocity_noise, "m/s", closed(0, 2),
             "standard deviation of a track's velocity, per axis");
    v.number("range", p.range, "m", open_closed(0, 50),
             "movers farther than this from the robot are not tracked");
    v.number("horizon", p.horizon, "s", closed(0, 10),
             "a local map marks each tracked mover's disc swept along its velocity over this "
             "long (where it goes next), so plans pass beside its way, not through it");
  }
  [[nodiscard]] ValidationError validate() const { return validate_fields(*this); }
};

/// Every module's parameters, as a run takes them: the part that a scenario
/// (scenario::Scenario) and a run's configuration (SimConfig) share, so that
/// one copies into the other whole. for_each_section() is the one list of its
/// sections, in the order of docs/scenario.md: validation, the scenario
/// reader, `--set`, the ROS parameter names and the schema all iterate it.
struct RunParameters {
  clf::ClfParams clf;
  RobotParams robot;
  sim::AlipParams alip;
  map::LocalMapParams map;
  planning::PlannerParams planner;
  /// In a scenario, its time_limit is the top-level `time_limit`.
  SystemParams system;
  reactive::ReactiveParams reactive;
  GlobalParams global;
  mission::SubgoalParams subgoal;
  mission::BranchParams branches;
  TrackingParams tracking;
  TrackFilterParams track_filter;

  /// Calls f(section, title, parts...) for every section: its name in
  /// scenario files and after `--set`, its heading in docs/scenario.md and
  /// the parameter structs whose fields it holds (robot: RobotParams and
  /// AlipParams). Self is RunParameters or const RunParameters, or a type
  /// derived from it.
  template <class Self, class F>
  static void for_each_section(Self& s, F&& f) {
    f("clf", "`clf` (paper Table I)", s.clf);
    f("robot", "`robot`", s.robot, s.alip);
    f("map", "`map`", s.map);
    f("planner", "`planner` (CLF-RRT*, paper Sec. IV)", s.planner);
    f("system", "`system` (the two loops, paper Sec. V)", s.system);
    f("reactive", "`reactive` (the 300 Hz loop, paper Sec. V-C)", s.reactive);
    f("global", "`global` (map memory, cost-to-go and recoveries; beyond the paper)", s.global);
    f("subgoal", "`subgoal` (the sub-goal finder's arc, paper Sec. V-B-3)", s.subgoal);
    f("branches", "`branches` (intersections of turn missions, paper Sec. VI-E)", s.branches);
    f("tracking", "`tracking` (the simulated perception of `movers`; beyond the paper)",
      s.tracking);
    f("track_filter",
      "`track_filter` (the moving obstacles' tracks smoothed for the planner; beyond the paper)",
      s.track_filter);
  }

  /// The first error of the sections' validate(), in their order.
  [[nodiscard]] ValidationError validate() const;
};

/// What a run of the system takes: the true world, the mission, the seed and
/// every module's parameters (RunParameters).
struct SimConfig : RunParameters {
  /// The true global map (must have "elevation").
  const map::GridMap* world{nullptr};
  Pose2 start;
  /// In order (checkpoints of turn missions).
  std::vector<Vec2> goals;
  /// Append the start as the last goal.
  bool return_to_start{false};
  /// Turn missions pick the planner goal from the branches around the robot.
  Turning turning{Turning::kNone};
  std::uint64_t seed{1};
  /// Moving obstacles (worlds/movers.hpp), seen by the local maps and tracked
  /// by the reactive loop's safety filter (lockstep runs).
  std::vector<worlds::MoverSpec> movers;
};

/// Throws ParameterError naming the first invalid parameter of @p c (or a
/// missing world).
void validate_config(const SimConfig& c);

}  // namespace clfnav::system
