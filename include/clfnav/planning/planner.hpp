#pragma once
/// @file
/// The anytime omnidirectional CLF-RRT* (paper Sec. IV, Algorithms 1-3) with
/// traversability costs and the warm start of Sec. VI-E.
///
/// Nodes are poses; Extend and Steer follow the CLF closed loop (each command held
/// for rollout_step or rollout_step_length, whichever ends first, stretched
/// in the slow tail near the target; exact arcs) towards a position; the heading of a
/// node is the one its incoming trajectory arrives with. Nearest and the near
/// sets use d = ell (optionally FoV-penalised) through an exact spatial index.
/// ChooseParent and ReWire evaluate candidates in order of a lower bound of
/// their cost and stop when the bound cannot win, which leaves the result
/// unchanged. A rewire changes the rewired node's heading, so its subtree is
/// re-steered from the new poses and committed only if every re-steered edge
/// is collision-free and no descendant's cost grows (costs never increase,
/// and every descendant's cost is propagated).
///
/// Clearance (ObstacleFree). With F = footprint_radius + half a cell diagonal
/// (LocalMap::is_free) and N = F + clearance_margin, every cell that the
/// chord between two samples of an edge passes through normally needs a
/// clearance above N_i = N + the sagitta of the held command's arc,
/// L |dtheta| / 8. A start with less than N (a tight start) gets out through
/// a ratchet that is local to the start: every node n carries a clearance
/// level q(n), and so does every cell along an edge:
///   - root: q = max(F, c(root) - 1e-3), c the clearance at a position;
///   - along an edge from parent p, starting from q = q(p), each cell in
///     order is valid when c > min(N_i, q); then, while q < N,
///     q = max(q, c - 1e-3) (once q >= N it no longer changes);
///   - the child's q is the value after the edge's last cell.
/// So a path may run with less than the normal clearance only while its
/// clearance does not decrease (by more than 1 mm) from the largest one it
/// has had; as soon as it has had N + 1 mm its descendants need the normal
/// requirement (min(N_i, q) with q >= N), exactly as every edge does for a
/// start that has N + 1 mm: for such a start q is c(root) - 1e-3 on every
/// node and the tree is the one of a planner without the ratchet. Rewires and
/// re-steered subtrees recompute q from the new parent along every edge and
/// validate each edge with it; warm_start() applies it to the kept branch.
///
/// Moving obstacles (set_moving_obstacles; the next step of the paper's
/// Sec. VII, planned in time). Every node has the time tau its path from the
/// root takes, the sum of its edges' rollout times (the reactive loop's
/// motion, model_reactive). Along every edge, each segment between samples,
/// from tau_a to tau_b, tau_a < mover_horizon, keeps from each obstacle,
/// predicted at constant velocity, a distance above R(tau_b) + the segment's
/// sagitta, R(tau) = footprint + radius + mover_margin + mover_growth tau;
/// both move linearly over the segment, so the distance is that of the
/// origin from the segment of their relative positions (exact for the
/// chord). A plan ends where the robot then stands: a node is a plan's end
/// (the goal set, or the closest node of an approximate plan) only when
/// standing there from its time to mover_horizon keeps more than R
/// (safe_to_end, standing_margin > 0). An obstacle the root is closer to
/// than R(0) already is a threat: edges need only keep out of contact with
/// it (footprint + radius; where the root is in contact already, the root's
/// distance less 1 mm: they may not close in). When no node closer
/// to the goal is safe to end at and the root is not either, the plan goes
/// to the refuge: the node safe to end at closest to the goal, else the
/// node of the largest standing margin, if larger than the root's. Rewires
/// and warm starts re-steer from the new parents' times, so every edge is
/// tested at the times its path has.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <clfnav/clf/clf.hpp>
#include <clfnav/clf/rollout.hpp>
#include <clfnav/core/random.hpp>
#include <clfnav/core/robot.hpp>
#include <clfnav/core/snapshot.hpp>
#include <clfnav/map/clearance_grid.hpp>
#include <clfnav/map/local_map.hpp>
#include <clfnav/planning/node_index.hpp>
#include <clfnav/planning/params.hpp>
#include <clfnav/planning/plan.hpp>
#include <clfnav/planning/tree.hpp>

namespace clfnav::planning {

/// A moving obstacle as the planner predicts it: a disc of @p radius at
/// @p position at the root's time (the problem's start), moving at the
/// constant @p velocity.
struct MovingObstacle {
  Vec2 position;
  Vec2 velocity;
  double radius{0.0};   ///< [m]
  std::uint64_t id{0};  ///< its track, the same from cycle to cycle (0: unknown).
};

/// When solve() stops: whichever comes first.
struct StopCondition {
  double time_budget{std::numeric_limits<double>::infinity()};  ///< [s] wall time.
  std::size_t max_iterations{std::numeric_limits<std::size_t>::max()};
  /// stop once an exact path costs at most this.
  double cost_threshold{-std::numeric_limits<double>::infinity()};
  const std::atomic<bool>* cancel{nullptr};  ///< stop when set (thread-safe).
  /// Convergence: stop once an exact path exists and the last this many
  /// iterations lowered its cost by less than stall_fraction of it (0: never).
  /// Anytime planning keeps refining a warm-started path that rarely
  /// improves; this returns the cycle's remaining budget instead.
  std::size_t stall_iterations{0};
  double stall_fraction{0.01};  ///< [1] smallest relative improvement that counts, [0, 1).
};

/// Work counters of a planner since its last reset (what bounds the speed).
struct PlannerStats {
  std::size_t rollouts{0};                ///< closed-loop rollouts (Extend + Steer).
  std::size_t samples_rejected{0};        ///< samples on blocked cells.
  std::size_t extends_blocked{0};         ///< Extend trajectories in collision.
  std::size_t samples_outside_domain{0};  ///< samples drawn again (dynamic domain).
  std::size_t parent_steers{0};           ///< ChooseParent steers (after lower-bound pruning).
  std::size_t rewire_steers{0};           ///< ReWire steers (after lower-bound pruning).
  std::size_t rewires{0};                 ///< committed rewires.
  std::size_t resteered{0};               ///< descendant edges re-steered by committed rewires.
  std::size_t warm_cut{0};  ///< warm starts whose kept branch the map cut after its prefix.
};

/// The planner. Not thread-safe except latest(), which any thread may call.
class ClfRrtStar {
 public:
  /// Throws ParameterError for invalid parameters.
  ClfRrtStar(const PlannerParams& params, const clf::ClfParams& clf, const RobotParams& robot);

  /// Starts a new problem on @p local (which must outlive every solve) from
  /// @p start to @p goal with a fresh tree; returns kInvalidStart /
  /// kStartInCollision / kInvalidGoal (with reason()) or kReady.
  PlanStatus reset(const map::LocalMap& local, const Pose2& start, Vec2 goal, std::uint64_t seed);

  /// The command the robot walks with at the start of the next reset() or
  /// warm_start() (the reactive loop's last command; zero: at rest). Steer's
  /// first edges start their ramp from it (PlannerParams::model_reactive).
  /// Throws std::invalid_argument when it is not finite.
  void set_start_command(const BodyCommand& command);

  /// Warm start (Sec. VI-E): a new tree rooted at @p robot that keeps the
  /// previous best path from its first unreached waypose
  /// (@p first_unreached, an index into previous.wayposes, >= 1) as a branch:
  /// that waypose's position stays fixed, later ones follow, and every new
  /// path passes through it (the root keeps it as its only child). The rest
  /// of the old tree is dropped. The goal may differ from the previous
  /// plan's. If the new map blocks the prefix (robot -> that waypose), the
  /// tree starts afresh (warm_started() is false); a later edge it blocks
  /// cuts the branch there (stats().warm_cut). With moving obstacles set,
  /// the kept branch does not hold new paths: they may leave the root in
  /// any direction (the way it takes may be the one the obstacles are
  /// about to block). Returns as reset().
  PlanStatus warm_start(const map::LocalMap& local, const Pose2& robot, Vec2 goal,
                        std::uint64_t seed, const Plan& previous, std::size_t first_unreached);

  /// A route to the goal (a polyline, e.g. the global layer's way through
  /// the local map) to sample near with probability route_probability; an
  /// empty one (or one of no length) clears it, and that share goes to the
  /// sector. Kept across reset() and warm_start() until set again. Throws
  /// std::invalid_argument for a non-finite point.
  void set_route(std::span<const Vec2> route);
  [[nodiscard]] std::span<const Vec2> route() const noexcept { return route_; }

  /// The moving obstacles of the next reset() or warm_start(), predicted
  /// from its start (see the file comment); empty: none. Kept until set
  /// again; the side commitments (set_pass_sides) are made anew for them at
  /// the next reset() or warm_start(). Throws std::invalid_argument for a
  /// non-finite value or a negative radius.
  void set_moving_obstacles(std::span<const MovingObstacle> obstacles);
  [[nodiscard]] std::span<const MovingObstacle> moving_obstacles() const noexcept {
    return movers_;
  }
  /// The sides the plan the robot follows passes the moving obstacles on
  /// (its Plan::pass_sides): the next reset() or warm_start() commits to
  /// them for the obstacles of the same id (PlannerParams::mover_side_cost);
  /// empty: none. Kept until set again.
  void set_pass_sides(std::span<const PassSide> sides);

  /// Called on the solving thread with every improved path solve() publishes
  /// (the snapshot latest() returns), while the tree keeps growing; empty: none.
  using ImprovementHook = std::function<void(const std::shared_ptr<const Plan>&)>;
  void set_on_improvement(ImprovementHook hook) { on_improvement_ = std::move(hook); }

  /// Grows the tree until @p stop; publishes every improved path at once.
  Plan solve(const StopCondition& stop);

  /// The latest published plan (nullptr before the first), without waiting.
  [[nodiscard]] std::shared_ptr<const Plan> latest() const noexcept { return published_.load(); }

  [[nodiscard]] const Tree& tree() const noexcept { return tree_; }
  [[nodiscard]] const std::string& reason() const noexcept { return reason_; }
  [[nodiscard]] bool warm_started() const noexcept { return warm_started_; }
  [[nodiscard]] std::size_t iterations() const noexcept { return iterations_; }
  [[nodiscard]] const PlannerParams& params() const noexcept { return params_; }
  [[nodiscard]] const PlannerStats& stats() const noexcept { return stats_; }

  /// [m] the clearance level q of node @p id (see the file comment): the
  /// edges to its children need at every sample a clearance above
  /// min(N_i, q), and q >= clearance_normal() means the normal requirement.
  [[nodiscard]] double clearance_level(NodeId id) const noexcept {
    return levels_[static_cast<std::size_t>(id)];
  }
  /// [s] the time the path from the root to node @p id takes (the sum of
  /// its edges' rollout times).
  [[nodiscard]] double node_time(NodeId id) const noexcept {
    return times_[static_cast<std::size_t>(id)];
  }
  /// [m] the distance every edge keeps from moving obstacle @p i at planned
  /// time @p tau, without an edge's sagitta (see the file comment).
  [[nodiscard]] double mover_requirement(std::size_t i, double tau) const noexcept;
  /// Whether a plan may end at node @p id: standing at it from its time to
  /// mover_horizon keeps the distance from every moving obstacle (always
  /// true without them).
  [[nodiscard]] bool safe_to_end(NodeId id) const noexcept;
  /// [m] how much more than it needs node @p id keeps from the moving
  /// obstacles while the robot stands there from its time to mover_horizon
  /// (the smallest excess, less the sampling's bound; +inf without them):
  /// safe_to_end() is standing_margin() > 0.
  [[nodiscard]] double standing_margin(NodeId id) const noexcept;
  /// ... of a robot standing at @p p from planned time @p t0, against moving
  /// obstacle @p i alone.
  [[nodiscard]] double standing_margin(Vec2 p, double t0, std::size_t i) const noexcept;

  /// [m] N = footprint_radius + half a cell diagonal + clearance_margin on
  /// the current local map (0 before reset()).
  [[nodiscard]] double clearance_normal() const noexcept;

  /// The clearance part of the segment @p a -> @p b's cost: clearance_cost x
  /// |b - a| x the shortfall at b, max(0, 1 - h / clearance_preferred) with
  /// h = the local map's clearance at b - clearance_normal() (above 1 inside
  /// the margin, where only the edges that leave a tight start go)
  /// (0 when clearance_cost or clearance_preferred is 0, and before reset()).
  [[nodiscard]] double clearance_cost(Vec2 a, Vec2 b) const noexcept;

  /// Checks the tree invariants: costs add up along edges, no cycles, every
  /// edge starts at its parent and ends at its child, is collision-free
  /// under the clearance ratchet (q recomputed from the root down), and
  /// (arc-length metric) costs at least its path length, and its map part
  /// is k_t T of its path (map::traversability_integral) plus the
  /// clearance_cost() of its segments.
  /// Returns the first violation, or nothing.
  [[nodiscard]] std::optional<std::string> check_invariants() const;

  /// The near-set bound L(m) = min(max_near_ell, eta (ln m / m)^(2/xi)) in
  /// ell units for a tree of @p m nodes.
  [[nodiscard]] double near_radius(std::size_t m) const noexcept;

  /// The rollout Steer and Extend use (the reactive loop's motion model; its
  /// initial_command and max_length are set per edge).
  [[nodiscard]] const clf::RolloutParams& steer_params() const noexcept { return steer_params_; }

 private:
  /// Where an edge starts: a pose, its clearance level q and the command
  /// the robot has there (the ramp's state).
  struct Start {
    Pose2 pose;
    double level{0.0};
    BodyCommand command;
    double time{0.0};  ///< [s] planned time since the root.
  };
  struct Edge {
    std::vector<Pose2> samples;
    double distance{0.0};
    double traversability{0.0};
    double level{0.0};    ///< [m] clearance level q after the last cell (the child's).
    BodyCommand command;  ///< the command at the last sample (the child's).
    double time{0.0};     ///< [s] planned time at the last sample (the child's).
    [[nodiscard]] double cost() const noexcept { return distance + traversability; }
    [[nodiscard]] Start end() const { return {samples.back(), level, command, time}; }
  };
  [[nodiscard]] Start start_of(NodeId id) const {
    const auto i = static_cast<std::size_t>(id);
    return {tree_.node(id).pose, levels_[i], commands_[i], times_[i]};
  }

  PlanStatus validate_endpoints(const Pose2& start, Vec2 goal);
  PlanStatus remember(PlanStatus status);
  void start_tree(const Pose2& start, Vec2 goal, std::uint64_t seed);
  void iterate();
  Vec2 sample();
  /// A point drawn uniformly from the informed set of bound @p c (the points
  /// whose distances to the root and the goal sum to at most c, from
  /// informed_bound()) inside the local map; nothing when c does not exceed
  /// the root-goal distance or when 16 draws all fall outside the map.
  [[nodiscard]] std::optional<Vec2> informed_sample(double c);
  /// The informed set's bound (best cost + goal_tolerance), when informed
  /// sampling applies: on, a path found, the arc_length metric (whose costs
  /// are at least the length walked, lateral_weight >= 1 and k_t T >= 0).
  [[nodiscard]] std::optional<double> informed_bound() const noexcept;
  [[nodiscard]] double distance(const Pose2& from, Vec2 to) const noexcept;
  /// Whether an edge must end at its target.
  enum class Reach {
    kUpToLength,  ///< Extend: the edge may stop at max_length short of the target.
    kTarget,      ///< ChooseParent, ReWire, warm start: within steer_tolerance of it.
  };
  /// Rolls out from @p start to @p to; false when it collides, stops short of
  /// the steer tolerance while @p reach is kTarget, or when its cost
  /// (distance + k_t T + clearance cost) reaches @p max_cost, which stops the rollout as soon
  /// as the part already walked costs that much (before the collision test).
  bool connect(const Start& start, Vec2 to, double max_length, Reach reach, Edge& out,
               double max_cost = std::numeric_limits<double>::infinity());
  /// True when every sample passes the ratchet from @p level (the parent's
  /// q); @p level returns with the q after the last cell.
  bool collision_free(std::span<const Pose2> samples, double& level) const noexcept;
  /// True when the rollout @p r, starting at planned time @p t0, keeps its
  /// distance from every moving obstacle (see the file comment).
  bool clear_of_movers(const clf::Rollout& r, double t0) const noexcept;
  /// Adds the distance part and the map part (k_t T and clearance_cost()) of
  /// the rollout segment @p a -> @p b to @p distance and @p traversability;
  /// returns their sum.
  /// @p integrand chains the cost integrand from segment to segment (see
  /// map::segment_traversability).
  double segment_cost(const clf::RolloutSample& a, const clf::RolloutSample& b, double& distance,
                      double& traversability, double& integrand) const noexcept;
  double node_traversability(Vec2 p) const noexcept;
  NodeId insert(NodeId parent, Edge& edge);
  void rewire(NodeId from, NodeId target);
  void update_best();
  /// Whether the planner plans against moving obstacles: some are set and
  /// mover_horizon > 0.
  [[nodiscard]] bool in_time() const noexcept {
    return !movers_.empty() && params_.mover_horizon > 0.0;
  }
  /// With moving obstacles and a root not safe_to_end(): the node safe to
  /// end at closest to the goal, else the node of the largest
  /// standing_margin() if larger than the root's; else kNoNode.
  [[nodiscard]] NodeId refuge_node() const;
  void consider_goal(NodeId id);
  /// Side commitment (PlannerParams::mover_side_cost): per moving obstacle,
  /// the side of its way (+1 left, -1 right) that the path to node @p id,
  /// and the robot standing at its end until mover_horizon, is on where it
  /// comes closest to the obstacle's predicted position (at the sample's
  /// planned time, held after mover_horizon; times within an edge are
  /// interpolated by sample); 0 where the obstacle is then more ahead or
  /// behind than beside (not passed) or moves at less than 0.1 m/s.
  [[nodiscard]] std::vector<int> pass_sides(NodeId id) const;
  /// mover_side_cost per committed obstacle the path to @p id does not pass
  /// on the committed side: on the other one, or not yet (side 0; measured,
  /// penalising the other side only gave the corridor 18 runs with a contact
  /// of 90 against 11: paths that keep to the middle until the horizon hedge).
  [[nodiscard]] double side_penalty(NodeId id) const;
  /// The cost the best path is chosen by: the node's cost + side_penalty().
  [[nodiscard]] double selection_cost(NodeId id) const;
  /// selection_cost() of the best goal node (+inf: none).
  [[nodiscard]] double best_cost() const noexcept;
  void publish(double elapsed);
  Plan make_plan(NodeId last, PlanStatus status, std::string reason) const;

  PlannerParams params_;
  clf::ClfParams clf_;
  RobotParams robot_;
  clf::RolloutParams steer_params_;
  const map::LocalMap* local_{nullptr};
  Vec2 goal_{};
  Rng rng_{0};
  Tree tree_;
  NodeIndex index_;
  std::vector<NodeId> goal_nodes_;
  NodeId best_goal_node_{kNoNode};
  double best_cost_{std::numeric_limits<double>::infinity()};  ///< its selection_cost().
  NodeId closest_node_{kNoNode};
  double published_cost_{std::numeric_limits<double>::infinity()};
  std::size_t iterations_{0};
  double first_solution_time_{std::numeric_limits<double>::quiet_NaN()};
  std::vector<std::pair<double, double>> history_;
  std::string reason_;
  PlannerStats stats_;
  bool ready_{false};
  double root_level_{0.0};             ///< [m] q of the root: max(F, c(root) - 1e-3).
  std::vector<double> levels_;         ///< [m] q of every node, by NodeId.
  std::vector<double> domains_;        ///< [m] dynamic domain of every node (inf: none).
  std::vector<BodyCommand> commands_;  ///< the robot's command at every node, by NodeId.
  std::vector<double> times_;          ///< [s] planned time of every node, by NodeId.
  BodyCommand start_command_;          ///< ... at the root (set_start_command).
  PlanStatus last_status_{PlanStatus::kInvalidStart};
  bool warm_started_{false};
  bool anchored_{false};  ///< warm-started: the root's only child is the kept waypose.
  Snapshot<Plan> published_;
  ImprovementHook on_improvement_;
  std::vector<Vec2> route_;             ///< sampling guide (set_route()), empty: none.
  std::vector<double> route_length_;    ///< [m] length along route_ up to each point.
  std::vector<MovingObstacle> movers_;  ///< set_moving_obstacles().
  /// [m] per obstacle: what edges need of a threat (see the file comment),
  /// else +inf (validate_endpoints()).
  std::vector<double> mover_floors_;
  std::vector<PassSide> pass_sides_;  ///< set_pass_sides().
  /// Per obstacle: the side of its way committed to (from pass_sides_; 0: none).
  std::vector<int> committed_sides_;
  bool sides_committed_{false};  ///< some committed_sides_ entry is not 0.
  // Scratch reused across iterations.
  clf::Rollout rollout_;
  Edge edge_a_, edge_b_;
  std::vector<std::pair<double, NodeId>> candidates_;
  std::chrono::steady_clock::time_point solve_start_;
};

/// Why a robot at @p start is in collision on @p local for a disc of radius
/// @p footprint [m] (the reason of PlanStatus::kStartInCollision), or nothing
/// when LocalMap::is_free holds there (the disc overlaps no blocked cell's
/// square) and the cell's clearance exceeds the planner's floor, footprint +
/// half a cell diagonal.
[[nodiscard]] std::optional<std::string> start_collision(const map::LocalMap& local, Vec2 start,
                                                         double footprint);

/// For a robot at @p start in collision on @p local (start_collision): the
/// way out, an approximate Plan through the cell centres of the steepest
/// ascent of the clearance from the start's cell (each step to the 8-neighbour
/// of the largest clearance, while it is larger), up to the first cell of at
/// least @p target clearance [m] or the ascent's top, heading kept (the robot
/// steps out as it stands; the planner plans from there). Its last waypose
/// is a carrot @p reach [m] and half a cell beyond the ascent's end along the
/// last step (when inside the map): a reactive loop that arrives within
/// reach of a plan's end stops at the ascent's end, not reach short of it.
/// Nothing when the start is outside the map, its centre's cell is blocked,
/// or the ascent ends no clearer than footprint + half a cell diagonal (no
/// way out).
[[nodiscard]] std::optional<Plan> escape_plan(const map::LocalMap& local, const Pose2& start,
                                              double footprint, double target, double reach);

/// The point where the segment from @p from to @p goal leaves @p local,
/// pulled @p margin metres inside (the goal itself when it is inside).
[[nodiscard]] Vec2 clip_goal_to_local_map(const map::LocalMap& local, Vec2 from, Vec2 goal,
                                          double margin);

}  // namespace clfnav::planning
