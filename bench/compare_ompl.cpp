// Our CLF-RRT* against OMPL's planners on the same local maps, starts, goals
// and footprint validity check, over many seeds: the peers an
// omnidirectional robot's user would pick (RRT*, Informed RRT*, BIT* and
// RRT# in SE(2) with straight-line motions), OMPL's RRT* driven by our CLF
// (ClfSpace: distance sqrt(2 ell), motions the CLF rollout), and OMPL's RRT*
// with Reeds-Shepp and Dubins curves (car-like, 0.5 m turning radius); on the
// whole real maps (--problems global) also ours with the global layer's way
// as route samples ("clfnav CLF-RRT* + route"), as the system plans a whole
// map. Each OMPL run is in a child process (an assertion in OMPL counts as a
// failed run). Every final and intermediate path is measured by one function,
// quality(): the length walked along it and the traversability integral of
// the local map along it (docs/benchmarks.md), not by each planner's own
// cost. Ours minimises path length here (k_t = 0, lateral_weight = 1),
// OMPL's planners PathLengthOptimizationObjective.
//
// Usage: compare_ompl [--seeds N] [--budget S] [--json FILE] [--planner NAME ...]
//                     [--problems local|global|all]
// (--planner: only the planners named as in the table, e.g. "OMPL RRT* CLF";
// --problems: the 8 m local maps (the default), the whole real maps, or both).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/base/objectives/PathLengthOptimizationObjective.h>
#include <ompl/base/spaces/DubinsStateSpace.h>
#include <ompl/base/spaces/ReedsSheppStateSpace.h>
#include <ompl/base/spaces/SE2StateSpace.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/informedtrees/BITstar.h>
#include <ompl/geometric/planners/rrt/InformedRRTstar.h>
#include <ompl/geometric/planners/rrt/RRTsharp.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/util/Console.h>
#include <sys/wait.h>
#include <unistd.h>

#include <clfnav/clf/rollout.hpp>
#include <clfnav/global/cost_to_go.hpp>
#include <clfnav/global/memory.hpp>
#include <clfnav/map/segment.hpp>
#include <clfnav/planning/planner.hpp>
#include <clfnav/scenario/scenario.hpp>

namespace {

using namespace clfnav;
namespace ob = ompl::base;
namespace og = ompl::geometric;

const double kCheckpoints[] = {0.02, 0.05, 0.2, 1.0};

struct Problem {
  std::string name;
  map::LocalMap local;
  Pose2 start;
  Vec2 goal;
  double footprint{0.2};
  /// A whole real map (start and goal far apart, walls between): reported,
  /// not one of the local-map goals.
  bool global{false};
  /// Global problems: the map memory of the whole world (as the global
  /// layer seeds it from a prior map), for "clfnav CLF-RRT* + route".
  std::shared_ptr<const global::MapMemory> memory;
};

/// What a path is worth, the same for every planner: the length walked
/// along it and the traversability integral T of the local map along it.
struct Quality {
  double length{0.0};          ///< [m]
  double traversability{0.0};  ///< [m] T (map::traversability_integral)
};

/// The one measure of every path (dense samples: our trajectories, OMPL's
/// paths interpolated at their validity-checking resolution).
Quality quality(const map::LocalMap& local, std::span<const Pose2> path) {
  Quality q;
  for (std::size_t i = 1; i < path.size(); ++i)
    q.length += (path[i].position() - path[i - 1].position()).norm();
  q.traversability = map::traversability_integral(local, path);
  return q;
}

/// One run: each improved path's time [s] and quality, and the work done.
/// (OMPL's runs have one entry: the exact solution path at the end, see
/// run_ompl.)
struct Run {
  std::vector<std::pair<double, Quality>> history;
  double first_solution{std::numeric_limits<double>::quiet_NaN()};  ///< [s]
  double iterations_per_second{0.0};
  bool crashed{false};  ///< the planner aborted (OMPL 1.5's Dubins asserts on some inputs)
};

enum class Peer {
  kClf,
  kClfRoute,
  kRrtStar,
  kInformedRrtStar,
  kBitStar,
  kRrtSharp,
  kClfSpace,
  kReedsShepp,
  kDubins
};
constexpr Peer kPeers[] = {Peer::kClf,     Peer::kClfRoute, Peer::kRrtStar,  Peer::kInformedRrtStar,
                           Peer::kBitStar, Peer::kRrtSharp, Peer::kClfSpace, Peer::kReedsShepp,
                           Peer::kDubins};

/// Our CLF-RRT* (alone or with the global layer's way), not an OMPL planner.
constexpr bool is_ours(Peer p) {
  return p == Peer::kClf || p == Peer::kClfRoute;
}

const char* name_of(Peer p) {
  switch (p) {
    case Peer::kClf:
      return "clfnav CLF-RRT*";
    case Peer::kClfRoute:
      return "clfnav CLF-RRT* + route";
    case Peer::kRrtStar:
      return "OMPL RRT* SE(2)";
    case Peer::kInformedRrtStar:
      return "OMPL Informed RRT* SE(2)";
    case Peer::kBitStar:
      return "OMPL BIT* SE(2)";
    case Peer::kRrtSharp:
      return "OMPL RRT# SE(2)";
    case Peer::kClfSpace:
      return "OMPL RRT* CLF";
    case Peer::kReedsShepp:
      return "OMPL RRT* Reeds-Shepp";
    case Peer::kDubins:
      return "OMPL RRT* Dubins";
  }
  return "?";
}

/// The local problem of @p scenario: the 8 m local map around its start,
/// the first goal clipped into it.
Problem make_problem(const std::string& scenario) {
  const scenario::Scenario s =
      scenario::load_scenario(std::string(CLFNAV_SOURCE_DIR) + "/scenarios/" + scenario);
  const scenario::LoadedWorld w = scenario::load_world(s);
  map::LocalMapParams mp = w.map_params;
  mp.side = 8.0;
  Problem p{s.name,
            map::LocalMapBuilder(mp).build(w.map, w.start),
            w.start,
            {},
            s.robot.footprint_radius,
            false,
            nullptr};
  p.goal = planning::clip_goal_to_local_map(p.local, w.start.position(), w.goals.front(),
                                            p.footprint + 0.1);
  return p;
}

/// The global problem of @p scenario: its whole world map as one "local"
/// map (a square centred on the map's centre, side its longer extent), at
/// the cells the system would plan on (footprint / 3, coarsening the
/// world), from its start to its first goal, unclipped.
Problem make_global_problem(const std::string& scenario) {
  const scenario::Scenario s =
      scenario::load_scenario(std::string(CLFNAV_SOURCE_DIR) + "/scenarios/" + scenario);
  const scenario::LoadedWorld w = scenario::load_world(s);
  const map::GridGeometry& g = w.map.geometry();
  map::LocalMapParams mp = w.map_params;
  mp.side = std::max(g.size_x(), g.size_y());
  const double cell = mp.cell_size > 0.0 ? mp.cell_size : s.robot.footprint_radius / 3.0;
  const map::GridMap coarse = map::coarsen(w.map, map::coarsening_factor(g.resolution, cell));
  const Pose2 centre{g.origin.x + 0.5 * g.size_x(), g.origin.y + 0.5 * g.size_y(), 0.0};
  Problem p{s.name + " (whole map)",
            map::LocalMapBuilder(mp).build(coarse, centre),
            w.start,
            w.goals.front(),
            s.robot.footprint_radius,
            true,
            nullptr};
  // The memory the global layer would hold with the map as its prior (its
  // cells no coarser than half the footprint radius; system/global_layer.cpp).
  map::GridMap prior = coarse;
  map::compute_derived_layers(prior, mp.terrain);
  auto memory = std::make_shared<global::MapMemory>(
      prior.geometry(),
      global::MapMemory::factor_for(prior.geometry(), std::min(0.1, 0.5 * p.footprint)));
  memory->seed_from_prior(prior);
  p.memory = std::move(memory);
  return p;
}

/// Ours; with @p routed, first the global layer's cheapest way (the
/// cost-to-go field over the problem's memory, Dijkstra from the goal, then
/// path_from the start: its time counts) as the planner's route samples
/// (PlannerParams::route_probability), as the system plans a whole map.
Run run_ours(const Problem& p, std::uint64_t seed, double budget, bool routed = false) {
  planning::PlannerParams params;
  params.k_t = 0.0;
  params.lateral_weight = 1.0;
  // The validity test OMPL gets (the footprint disc overlaps no blocked
  // square) without our margin for the biped's tracking error; the planner
  // still keeps footprint + half a cell diagonal from blocked cells' centres,
  // a little more than OMPL's test (planner.hpp).
  params.clearance_margin = 0.0;
  RobotParams robot;
  robot.footprint_radius = p.footprint;
  planning::ClfRrtStar planner(params, clf::ClfParams{}, robot);
  Run run;
  const auto t0 = std::chrono::steady_clock::now();
  if (routed) {
    global::FieldParams f;
    f.footprint = p.footprint;
    f.margin = 0.0;
    global::CostToGoField field(f);
    if (!field.compute(*p.memory, p.goal)) return run;
    const std::vector<Vec2> route = field.path_from(p.start.position());
    if (route.empty()) return run;
    planner.set_route(route);
  }
  if (planner.reset(p.local, p.start, p.goal, seed) != planning::PlanStatus::kReady) return run;
  planning::StopCondition stop;
  stop.time_budget =
      budget - std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  // The improved plans as published (snapshots: keeping one costs a
  // pointer); measured after the run, off the clock.
  std::vector<std::pair<double, std::shared_ptr<const planning::Plan>>> improved;
  improved.reserve(256);
  planner.set_on_improvement([&improved, t0](const std::shared_ptr<const planning::Plan>& plan) {
    improved.emplace_back(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), plan);
  });
  const planning::Plan plan = planner.solve(stop);
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (const auto& [t, snapshot] : improved)
    run.history.emplace_back(t, quality(p.local, snapshot->trajectory));
  if (!run.history.empty()) run.first_solution = run.history.front().first;
  run.iterations_per_second = static_cast<double>(plan.iterations) / elapsed;
  return run;
}

/// The goal as every planner here has it: within 0.3 m of the goal
/// position, any heading (ours: PlannerParams::goal_tolerance). Sampleable
/// (8 headings), for BIT* and Informed RRT*.
class PositionGoal : public ob::GoalSampleableRegion {
 public:
  PositionGoal(const ob::SpaceInformationPtr& si, Vec2 goal)
      : ob::GoalSampleableRegion(si), goal_(goal) {
    setThreshold(0.3);
  }
  double distanceGoal(const ob::State* s) const override {
    const auto* se2 = s->as<ob::SE2StateSpace::StateType>();
    return std::hypot(se2->getX() - goal_.x, se2->getY() - goal_.y);
  }
  void sampleGoal(ob::State* s) const override {
    auto* se2 = s->as<ob::SE2StateSpace::StateType>();
    se2->setXY(goal_.x, goal_.y);
    se2->setYaw(rng_.uniformReal(-kPi, kPi));
  }
  /// Goal states per problem (BIT* and RRT*'s input states take each as a
  /// vertex, as many as there are: a few headings, not an endless stream).
  unsigned int maxSampleCount() const override { return 8; }

 private:
  Vec2 goal_;
  mutable ompl::RNG rng_;
};

/// SE(2) whose motions are clfnav's: from a state to another, the CLF
/// closed-loop rollout (clf::rollout, paper eq. 4-6) to the second state's
/// position, then a turn on the spot to its heading; the distance is
/// sqrt(2 ell) (ell, eq. 2: metres, the Euclidean distance when the heading
/// points at the target), asymmetric like ell. This separates the
/// algorithm (OMPL's RRT*) from the implementation (clfnav's CLF-RRT*).
class ClfSpace final : public ob::SE2StateSpace {
 public:
  /// @p rollout: how motions are integrated (ours: the planner's own steering).
  explicit ClfSpace(const clf::RolloutParams& rollout) : rollout_(rollout) { setName("CLF"); }
  bool isMetricSpace() const override { return false; }
  bool hasSymmetricDistance() const override { return false; }
  bool hasSymmetricInterpolate() const override { return false; }
  static Pose2 pose(const ob::State* s) {
    const auto* se2 = s->as<ob::SE2StateSpace::StateType>();
    return {se2->getX(), se2->getY(), se2->getYaw()};
  }
  double distance(const ob::State* a, const ob::State* b) const override {
    return std::sqrt(2.0 * clf::lyapunov(pose(a), pose(b).position(), clf_));
  }
  /// The rollout from @p a to @p b's position (empty samples when it fails to arrive).
  clf::Rollout motion(const ob::State* a, const ob::State* b) const {
    clf::Rollout r = clf::rollout(pose(a), pose(b).position(), clf_, rollout_);
    if (r.end != clf::RolloutEnd::kReachedTarget) r.samples.clear();
    return r;
  }
  void interpolate(const ob::State* from, const ob::State* to, double t,
                   ob::State* state) const override {
    if (t >= 1.0) {
      copyState(state, to);  // the turn on the spot ends at the target's heading
      return;
    }
    const clf::Rollout r = motion(from, to);
    if (r.samples.size() < 2 || t <= 0.0) {
      copyState(state, t <= 0.0 || r.samples.empty() ? from : to);
      return;
    }
    const double s = t * r.length();
    std::size_t i = 1;
    while (i + 1 < r.samples.size() && r.samples[i].length < s) ++i;
    const clf::RolloutSample& a = r.samples[i - 1];
    const clf::RolloutSample& b = r.samples[i];
    const double span = b.length - a.length;
    const double u = span > 0.0 ? std::clamp((s - a.length) / span, 0.0, 1.0) : 1.0;
    auto* out = state->as<ob::SE2StateSpace::StateType>();
    out->setXY(a.pose.x + u * (b.pose.x - a.pose.x), a.pose.y + u * (b.pose.y - a.pose.y));
    out->setYaw(wrap_angle(a.pose.theta + u * wrap_angle(b.pose.theta - a.pose.theta)));
  }

 private:
  clf::ClfParams clf_;
  clf::RolloutParams rollout_;
};

/// The CLF motion is valid when the rollout arrives and every sample of it
/// (2 cm apart at most at 1 m/s) is free for the footprint.
class ClfMotionValidator final : public ob::MotionValidator {
 public:
  ClfMotionValidator(const ob::SpaceInformationPtr& si, const map::LocalMap* local,
                     double footprint)
      : ob::MotionValidator(si), local_(local), footprint_(footprint) {}
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    std::pair<ob::State*, double> unused{nullptr, 0.0};
    return check(s1, s2, unused);
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& last_valid) const override {
    return check(s1, s2, last_valid);
  }

 private:
  bool check(const ob::State* s1, const ob::State* s2,
             std::pair<ob::State*, double>& last_valid) const {
    const clf::Rollout r = si_->getStateSpace()->as<ClfSpace>()->motion(s1, s2);
    bool ok = !r.samples.empty() && si_->isValid(s2);
    std::size_t good = 0;
    for (; ok && good < r.samples.size(); ++good)
      ok = local_->is_free(r.samples[good].pose.position(), footprint_);
    if (ok) {
      ++valid_;
      return true;
    }
    ++invalid_;
    if (last_valid.first != nullptr) {
      const std::size_t k = good > 0 ? good - 1 : 0;
      const double total = r.length();
      last_valid.second = total > 0.0 && !r.samples.empty() ? r.samples[k].length / total : 0.0;
      auto* out = last_valid.first->as<ob::SE2StateSpace::StateType>();
      const Pose2 p = r.samples.empty() ? ClfSpace::pose(s1) : r.samples[k].pose;
      out->setXY(p.x, p.y);
      out->setYaw(p.theta);
    }
    return false;
  }
  const map::LocalMap* local_;
  double footprint_;
};

/// Path length along the CLF motions (the rollout's length; the turn on the
/// spot adds none), with the straight line as the admissible heuristic.
class ClfLengthObjective final : public ob::PathLengthOptimizationObjective {
 public:
  explicit ClfLengthObjective(const ob::SpaceInformationPtr& si)
      : ob::PathLengthOptimizationObjective(si) {}
  ob::Cost motionCost(const ob::State* s1, const ob::State* s2) const override {
    const clf::Rollout r = si_->getStateSpace()->as<ClfSpace>()->motion(s1, s2);
    return ob::Cost(r.samples.empty() ? std::numeric_limits<double>::infinity() : r.length());
  }
  ob::Cost motionCostHeuristic(const ob::State* s1, const ob::State* s2) const override {
    return ob::Cost((ClfSpace::pose(s1).position() - ClfSpace::pose(s2).position()).norm());
  }
};

ob::StateSpacePtr make_space(Peer peer) {
  if (peer == Peer::kClfSpace) {
    // The motions CLF-RRT*'s Steer integrates (piecewise-constant commands,
    // the turn into view), without the reactive loop's ramp: a ramp starts
    // from the parent edge's last command, which OMPL's states do not carry.
    planning::PlannerParams params;
    params.model_reactive = false;
    const planning::ClfRrtStar ours(params, clf::ClfParams{}, RobotParams{});
    clf::RolloutParams rollout = ours.steer_params();
    rollout.max_length = 40.0;
    return std::make_shared<ClfSpace>(rollout);
  }
  constexpr double kTurningRadius = 0.5;
  if (peer == Peer::kReedsShepp) return std::make_shared<ob::ReedsSheppStateSpace>(kTurningRadius);
  if (peer == Peer::kDubins) return std::make_shared<ob::DubinsStateSpace>(kTurningRadius, true);
  return std::make_shared<ob::SE2StateSpace>();  // straight lines: a holonomic robot
}

ob::PlannerPtr make_planner(Peer peer, const ob::SpaceInformationPtr& si) {
  switch (peer) {
    case Peer::kInformedRrtStar:
      return std::make_shared<og::InformedRRTstar>(si);
    case Peer::kBitStar:
      return std::make_shared<og::BITstar>(si);
    case Peer::kRrtSharp:
      return std::make_shared<og::RRTsharp>(si);
    case Peer::kClfSpace: {
      // ell is no metric: exact neighbours by linear search (GNAT needs the triangle inequality).
      auto rrt = std::make_shared<og::RRTstar>(si);
      rrt->setNearestNeighbors<ompl::NearestNeighborsLinear>();
      return rrt;
    }
    default:
      return std::make_shared<og::RRTstar>(si);
  }
}

/// The planner's iterations, where it counts them (BIT* counts batches and
/// edges instead: NaN).
double iterations_of(const ob::PlannerPtr& planner) {
  if (const auto* r = dynamic_cast<const og::RRTstar*>(planner.get()))
    return static_cast<double>(r->numIterations());
  return std::numeric_limits<double>::quiet_NaN();
}

Run run_ompl(const Problem& p, std::uint64_t seed, double budget, Peer peer) {
  ompl::RNG::setSeed(seed == 0 ? 1 : static_cast<std::uint_fast32_t>(seed));
  ob::StateSpacePtr space = make_space(peer);
  const map::GridGeometry& g = p.local.geometry();
  ob::RealVectorBounds bounds(2);
  bounds.setLow(0, g.origin.x);
  bounds.setHigh(0, g.origin.x + g.size_x());
  bounds.setLow(1, g.origin.y);
  bounds.setHigh(1, g.origin.y + g.size_y());
  space->as<ob::SE2StateSpace>()->setBounds(bounds);
  og::SimpleSetup ss(space);
  const map::LocalMap* local = &p.local;
  const double footprint = p.footprint;
  ss.setStateValidityChecker([local, footprint](const ob::State* s) {
    const auto* se2 = s->as<ob::SE2StateSpace::StateType>();
    return local->is_free({se2->getX(), se2->getY()}, footprint);
  });
  // Check motions every 2.5 cm (the resolution is a fraction of the extent).
  ss.getSpaceInformation()->setStateValidityCheckingResolution(0.025 / space->getMaximumExtent());
  ob::ScopedState<ob::SE2StateSpace> start(space);
  start->setXY(p.start.x, p.start.y);
  start->setYaw(p.start.theta);
  const ob::SpaceInformationPtr si = ss.getSpaceInformation();
  if (peer == Peer::kClfSpace)
    si->setMotionValidator(std::make_shared<ClfMotionValidator>(si, local, footprint));
  ss.setStartState(start);
  ss.setGoal(std::make_shared<PositionGoal>(si, p.goal));
  const ob::PlannerPtr planner = make_planner(peer, si);
  ss.setPlanner(planner);
  if (peer == Peer::kClfSpace)
    ss.setOptimizationObjective(std::make_shared<ClfLengthObjective>(si));
  else
    ss.setOptimizationObjective(std::make_shared<ob::PathLengthOptimizationObjective>(si));
  // The callback's states leave out the start and the goal state (RRT*,
  // RRT#), so only its time is used: the first solution's. The quality is
  // that of the exact solution path the run ends with; compare_ompl runs
  // each checkpoint's budget on its own (main).
  double first = std::numeric_limits<double>::quiet_NaN();
  const auto t0 = std::chrono::steady_clock::now();
  ss.getProblemDefinition()->setIntermediateSolutionCallback(
      [&first, t0](const ob::Planner*, const std::vector<const ob::State*>&, const ob::Cost) {
        if (std::isnan(first))
          first = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      });
  ss.setup();
  const ob::PlannerStatus status = ss.solve(budget);
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Run run;
  if (status == ob::PlannerStatus::EXACT_SOLUTION) {  // approximate does not count
    og::PathGeometric path = ss.getSolutionPath();
    path.interpolate();  // at the validity-checking resolution: curves are curves
    std::vector<Pose2> poses;
    for (const ob::State* s : path.getStates()) {
      const auto* se2 = s->as<ob::SE2StateSpace::StateType>();
      poses.push_back({se2->getX(), se2->getY(), se2->getYaw()});
    }
    run.first_solution = std::isnan(first) ? elapsed : first;
    run.history.emplace_back(elapsed, quality(p.local, poses));
  }
  run.iterations_per_second = iterations_of(planner) / elapsed;
  return run;
}

/// Runs OMPL in a child process so that an assertion in OMPL (seen with
/// its Dubins space) counts as a failed run instead of ending the benchmark.
Run run_ompl_isolated(const Problem& p, std::uint64_t seed, double budget, Peer peer) {
  int fd[2];
  if (pipe(fd) != 0) return run_ompl(p, seed, budget, peer);
  const pid_t pid = fork();
  if (pid == 0) {
    close(fd[0]);
    const Run run = run_ompl(p, seed, budget, peer);
    const std::size_t n = run.history.size();
    [[maybe_unused]] ssize_t w = write(fd[1], &run.iterations_per_second, sizeof(double));
    w = write(fd[1], &run.first_solution, sizeof(double));
    w = write(fd[1], &n, sizeof(n));
    for (const auto& [t, q] : run.history) {
      const double values[3] = {t, q.length, q.traversability};
      w = write(fd[1], values, sizeof(values));
    }
    close(fd[1]);
    _exit(0);
  }
  close(fd[1]);
  Run run;
  std::size_t n = 0;
  bool ok = read(fd[0], &run.iterations_per_second, sizeof(double)) == sizeof(double) &&
            read(fd[0], &run.first_solution, sizeof(double)) == sizeof(double) &&
            read(fd[0], &n, sizeof(n)) == sizeof(n);
  for (std::size_t i = 0; ok && i < n; ++i) {
    double values[3] = {0.0, 0.0, 0.0};
    ok = read(fd[0], values, sizeof(values)) == static_cast<ssize_t>(sizeof(values));
    if (ok) run.history.push_back({values[0], {values[1], values[2]}});
  }
  close(fd[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (!ok || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    run = Run{};
    run.crashed = true;
  }
  return run;
}

/// The quality of the best path by time @p t (NaN parts when none yet).
Quality quality_at(const Run& run, double t) {
  Quality q{std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::quiet_NaN()};
  for (const auto& [time, value] : run.history) {
    if (time <= t) q = value;
  }
  return q;
}

/// Median and quartiles of the finite values (NaN when none).
struct Quartiles {
  double q1, median, q3;
  std::size_t count;
};
Quartiles quartiles(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return {NAN, NAN, NAN, 0};
  std::sort(v.begin(), v.end());
  const auto at = [&](double q) {
    return v[static_cast<std::size_t>(std::lround(q * static_cast<double>(v.size() - 1)))];
  };
  return {at(0.25), at(0.5), at(0.75), v.size()};
}

}  // namespace

int main(int argc, char** argv) {
  int seeds = 20;
  double budget = 1.0;
  std::string json_path;
  std::vector<std::string> only;
  std::string which = "local";
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--seeds") == 0 && i + 1 < argc)
      seeds = std::atoi(argv[++i]);
    else if (std::strcmp(argv[i], "--budget") == 0 && i + 1 < argc)
      budget = std::atof(argv[++i]);
    else if (std::strcmp(argv[i], "--json") == 0 && i + 1 < argc)
      json_path = argv[++i];
    else if (std::strcmp(argv[i], "--planner") == 0 && i + 1 < argc)
      only.emplace_back(argv[++i]);
    else if (std::strcmp(argv[i], "--problems") == 0 && i + 1 < argc)
      which = argv[++i];
    else {
      std::fprintf(stderr,
                   "usage: compare_ompl [--seeds N] [--budget S] [--json FILE] [--planner NAME "
                   "...] [--problems local|global|all]\n");
      return 2;
    }
  }
  if (which != "local" && which != "global" && which != "all") {
    std::fprintf(stderr, "compare_ompl: --problems takes local, global or all, not '%s'\n",
                 which.c_str());
    return 2;
  }
  for (const std::string& name : only) {
    if (std::none_of(std::begin(kPeers), std::end(kPeers),
                     [&](Peer p) { return name == name_of(p); })) {
      std::fprintf(stderr, "compare_ompl: no planner is called '%s'\n", name.c_str());
      return 2;
    }
  }
  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
  const std::vector<std::string> scenarios{"indoor_cluttered_a.yaml",   "indoor_cluttered_b.yaml",
                                           "outdoor_undulating_1.yaml", "wave_field.yaml",
                                           "glass_loop.yaml",           "four_block_loop.yaml",
                                           "berlin_street.yaml"};
  // The whole real maps of shared/data (issue 15's global problems): the
  // depot's 1 m corridor between rows of boxes (15.7 m, referee
  // footprint_optimum.py) and the warehouse's dead-end corridor, whose way
  // goes round the top shelf row (40.5 m).
  const std::vector<std::string> global_scenarios{"real_depot_crossing.yaml",
                                                  "real_warehouse_dead_end.yaml"};
  std::vector<Problem> problems;
  if (which != "global")
    for (const auto& s : scenarios) problems.push_back(make_problem(s));
  if (which != "local")
    for (const auto& s : global_scenarios) problems.push_back(make_global_problem(s));
  nlohmann::json out;
  out["seeds"] = seeds;
  out["budget_s"] = budget;
  out["checkpoints_s"] = kCheckpoints;
  out["quality"] =
      "length: metres walked along the path; traversability: the local map's T along it "
      "(map::traversability_integral); both from compare_ompl's quality()";
  out["runs"] = nlohmann::json::array();
  std::printf(
      "| planner | problem | success | first solution [ms] | iterations/s | length@20ms | "
      "length@50ms | length@200ms | length@1000ms | T@1000ms |\n");
  std::printf("| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n");
  for (const Peer peer : kPeers) {
    if (!only.empty() && std::find(only.begin(), only.end(), name_of(peer)) == only.end()) continue;
    for (const Problem& p : problems) {
      if (peer == Peer::kClfRoute && !p.global) continue;  // a local map has no whole-map way
      std::vector<double> first, rate, final_t;
      std::vector<std::vector<double>> at(std::size(kCheckpoints));
      int success = 0;
      int crashes = 0;
      for (int s = 0; s < seeds; ++s) {
        const auto seed = static_cast<std::uint64_t>(s + 1);
        // The quality at each checkpoint: ours from the plans it published
        // by then; OMPL's from a run with that budget (the last is the full
        // budget's run, which gives the first solution and the rate).
        std::vector<Quality> at_checkpoint;
        Run run;
        if (is_ours(peer)) {
          run = run_ours(p, seed, budget, peer == Peer::kClfRoute);
          for (const double c : kCheckpoints) at_checkpoint.push_back(quality_at(run, c));
        } else {
          for (const double c : kCheckpoints) {
            run = run_ompl_isolated(p, seed, std::min(c, budget), peer);
            at_checkpoint.push_back(quality_at(run, c + 1.0));  // the run's end, within c
            crashes += run.crashed ? 1 : 0;
          }
        }
        if (is_ours(peer)) crashes += run.crashed ? 1 : 0;
        if (!run.history.empty()) {
          ++success;
          first.push_back(1e3 * run.first_solution);
        }
        rate.push_back(run.iterations_per_second);
        for (std::size_t c = 0; c < std::size(kCheckpoints); ++c)
          at[c].push_back(at_checkpoint[c].length);
        final_t.push_back(at_checkpoint.back().traversability);
        // Every run, so that the table can be recomputed.
        nlohmann::json r;
        r["planner"] = name_of(peer);
        r["problem"] = p.name;
        r["global"] = p.global;
        r["seed"] = seed;
        r["success"] = !run.history.empty();
        r["aborted"] = run.crashed;
        r["first_solution_s"] = run.first_solution;
        r["iterations_per_second"] = run.iterations_per_second;
        r["at_checkpoints"] = nlohmann::json::array();  // [length m, traversability m] or nulls
        for (const Quality& q : at_checkpoint)
          r["at_checkpoints"].push_back({q.length, q.traversability});
        if (is_ours(peer)) {
          r["history"] = nlohmann::json::array();  // [time s, length m, traversability m]
          for (const auto& [t, q] : run.history)
            r["history"].push_back({t, q.length, q.traversability});
        }
        out["runs"].push_back(r);
      }
      const auto fq = quartiles(first);
      const auto rq = quartiles(rate);
      const auto tq = quartiles(final_t);
      const std::string crash_note =
          crashes > 0 ? " (" + std::to_string(crashes) + " aborted)" : "";
      std::printf("| %s | %s | %d/%d%s | %.2f [%.2f, %.2f] | %.0f [%.0f, %.0f] |", name_of(peer),
                  p.name.c_str(), success, seeds, crash_note.c_str(), fq.median, fq.q1, fq.q3,
                  rq.median, rq.q1, rq.q3);
      nlohmann::json row;
      row["planner"] = name_of(peer);
      row["problem"] = p.name;
      row["global"] = p.global;
      row["success"] = success;
      row["aborted"] = crashes;
      row["time_to_first_solution_ms"] = {fq.q1, fq.median, fq.q3};
      row["iterations_per_second"] = {rq.q1, rq.median, rq.q3};
      for (std::size_t c = 0; c < std::size(kCheckpoints); ++c) {
        const auto q = quartiles(at[c]);
        std::printf(" %.2f [%.2f, %.2f] (%zu) |", q.median, q.q1, q.q3, q.count);
        row["length_at_" + std::to_string(static_cast<int>(kCheckpoints[c] * 1000)) + "ms"] = {
            q.q1, q.median, q.q3, q.count};
      }
      std::printf(" %.3f [%.3f, %.3f] |\n", tq.median, tq.q1, tq.q3);
      row["traversability_at_1000ms"] = {tq.q1, tq.median, tq.q3, tq.count};
      std::fflush(stdout);
      out["rows"].push_back(row);
    }
  }
  if (!json_path.empty()) std::ofstream(json_path) << out.dump(1) << "\n";
  return 0;
}
