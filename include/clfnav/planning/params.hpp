#pragma once
/// @file
/// Parameters of the omnidirectional CLF-RRT* (paper Sec. IV, Algorithms 1-3).

#include <array>
#include <cstddef>
#include <limits>

#include <clfnav/core/angle.hpp>
#include <clfnav/core/fields.hpp>
#include <clfnav/core/validate.hpp>

namespace clfnav::planning {

/// What the distance part of an edge cost measures.
enum class EdgeCostMetric {
  /// effort-weighted length [m] of the CLF trajectory, integral of sqrt(v_x^2 + (w v_y)^2) dt
  /// with w = lateral_weight (default): additive, so RRT* converges to short, mostly forward
  /// paths.
  kArcLength,
  /// ell from the parent pose to the child position, as the paper prints c = d + k_t T.
  kLyapunov,
};

/// YAML names of EdgeCostMetric.
inline constexpr std::array<Choice<EdgeCostMetric>, 2> kEdgeCostMetricNames{
    {{"arc_length", EdgeCostMetric::kArcLength}, {"lyapunov", EdgeCostMetric::kLyapunov}}};

/// Parameters of the planner; every length in metres, every ell in m^2.
/// fields() gives each one's unit, range and meaning.
struct PlannerParams {
  // Sampling (Sec. IV-B-1), all seeded.
  double goal_bias{0.15};
  double gaussian_probability{0.25};
  double gaussian_sigma{0.5};
  double sector_probability{0.25};
  /// Route samples lie near the route set by set_route() (the global layer's
  /// way to the goal); without a route, a route sample is a sector sample.
  double route_probability{0.15};
  double route_sigma{0.1};
  /// Among moving obstacles (set_moving_obstacles), samples beside their
  /// predicted ways; without them, this share is uniform.
  double mover_probability{0.1};
  double sector_half_angle{kPi / 4};
  /// Once a path exists, Gaussian, sector and uniform samples that could not
  /// lie on a cheaper one are drawn again from the informed set (Gammell, Srinivasa
  /// and Barfoot, IROS 2014): with the arc_length metric a path costs at
  /// least its length, so a point whose distances to the root and the goal
  /// sum to more than the best cost plus goal_tolerance is on no better path.
  bool informed_sampling{true};
  // Extension and steering (Sec. IV-B-7).
  /// Steer and Extend roll out the robot's motion as the reactive loop makes
  /// it: the turn into the field of view (clf::turn_into_view_command, at
  /// turn_in_place_rate while walking straight at the target at
  /// turn_walk_speed; with the arc_length metric its time costs what the
  /// robot would walk in it at max_forward_speed), then the CLF. false: the
  /// CLF alone (the paper's edges, which converge walking backwards when they
  /// start outside the field of view, a motion the robot never makes).
  bool turn_in_place{true};
  /// Steer rolls out the command the reactive loop makes of the law: scaled
  /// to its cruise speed min(max_forward_speed, 0.999 k_r1) (the braking
  /// speed law away from the goal), saturated by the robot's limits, and
  /// through the command ramp below, from the command the robot has at the
  /// edge's start (each node keeps it). With reactive.waypose_tolerance
  /// 0.05 (the default) the robot walks its plans within 0.059 m
  /// (docs/reactive.md, "What is planned is what is walked"). false: the law
  /// itself (the paper's edges; the ramp then rounds every corner of a plan
  /// the robot walks, by up to 0.19 m; use waypose_tolerance 0.4 with it).
  bool model_reactive{true};
  /// [m/s^2] the reactive loop's ramp of v_x, v_y; not a field: the system
  /// sets it from reactive.max_acceleration. >= 0 (0: none).
  double ramp_acceleration{1.0};
  /// [rad/s^2] ... of the yaw rate (from reactive.max_yaw_acceleration), >= 0.
  double ramp_yaw_acceleration{1.0};
  /// Dynamic domain (Yershova et al. 2005): once an Extend from a node is
  /// blocked, the node only takes samples within domain_radius of it (others
  /// are drawn again), so iterations go to the nodes that can grow. One
  /// Extend length (kappa) by default; 0: off (the plain Voronoi bias of RRT*).
  double domain_radius{1.5};
  double kappa{1.5};
  double steer_tolerance{0.03};
  double goal_tolerance{0.3};
  double rollout_step{0.5};  // exact arcs
  double rollout_step_length{0.1};
  /// Near the target, where v_r ~ k_r1 r / k_r2 is slow, a held command
  /// covers at least rollout_tail_fraction of the distance r left (fewer,
  /// equally exact arcs).
  double rollout_tail_fraction{0.5};
  double rollout_step_turn{0.2};
  double rollout_sample{0.5};
  double max_steer_length{6.0};
  // Near sets (Sec. IV-B-5): L(m) = eta (log m / m)^(2/xi) in ell units. The
  // paper's L = eta (log m / m)^(1/xi) is a radius; ell is a squared distance,
  // so the radius enters squared, which keeps the near sets at O(log m) nodes.
  double eta{10.0};
  double xi{3.0};
  double max_near_ell{1.0};
  double traversability_gap{std::numeric_limits<double>::infinity()};
  // Costs (Sec. IV-B-3, IV-B-4).
  double k_t{0.5};
  EdgeCostMetric metric{EdgeCostMetric::kArcLength};
  double lateral_weight{2.0};  // Sec. III-A: lateral walking takes more effort
  double fov_penalty{0.0};
  // Rewiring and limits.
  std::size_t max_rewire_subtree{256};
  std::size_t max_nodes{200000};
  double index_cell{0.4};
  /// ChooseParent and ReWire skip candidates whose cost lower bound cannot
  /// win, and stop rollouts once their cost cannot (planner.hpp); off gives
  /// the same tree with more steering (a reference for tests and benchmarks).
  bool lower_bound_pruning{true};
  /// Edges keep clearance_margin beyond the footprint (a biped's tracking
  /// error). A start with less leaves through clearances that do not decrease
  /// until they have reached it (the ratchet of planner.hpp); the rest of the
  /// tree keeps the margin.
  double clearance_margin{0.15};
  /// Edges cost clearance_cost x the length they walk closer than
  /// clearance_margin + clearance_preferred to an obstacle, scaled by how
  /// much closer (0 beyond the preferred distance, 1 at the margin, more
  /// within it, where edges leaving a tight start gain room first): plans
  /// keep room from walls where room costs little (corners, wide corridors)
  /// and still pass narrow gaps (a cost, not a constraint). Room for a robot
  /// that is pushed: clearance_preferred 0 (the default) is off for the
  /// planner alone, and the system resolves it from the robot's declared
  /// pushes (system::resolved_planner_params: how far a push moves the biped
  /// before its steps can stop it; off for a robot that declares none).
  double clearance_cost{1.0};
  double clearance_preferred{0.0};
  /// Moving obstacles (ClfRrtStar::set_moving_obstacles): every edge keeps
  /// footprint + the obstacle's radius + mover_margin + mover_growth tau
  /// from where the obstacle is predicted (constant velocity) at the time
  /// tau the edge's rollout is there, for tau up to mover_horizon after the
  /// root (0: moving obstacles are not planned against).
  double mover_horizon{4.0};
  double mover_margin{0.15};
  double mover_growth{0.05};
  /// Side commitment among moving obstacles: a path that does not pass a
  /// tracked moving obstacle on the side the followed plan did (the other
  /// side, or not yet) costs mover_side_cost more when the best path, an
  /// approximate plan's end or a refuge is chosen (not in the tree), and the
  /// samples beside its way keep to that side (0: off).
  double mover_side_cost{1.0};
  double mover_side_min_speed{0.1};
  double mover_side_probability{0.75};

  static constexpr std::string_view kSection = "planner";
  template <class Self, class V>
  static void fields(Self& p, V&& v) {
    v.number("goal_bias", p.goal_bias, "1", closed(0, 1), "probability of sampling the goal");
    v.number("gaussian_probability", p.gaussian_probability, "1", closed(0, 1),
             "probability of a Gaussian sample around the best path (or goal)");
    v.number("gaussian_sigma", p.gaussian_sigma, "m", open_closed(0, 10),
             "std dev of Gaussian samples");
    v.number("sector_probability", p.sector_probability, "1", closed(0, 1),
             "probability of a sample in the sector towards the goal (the five probabilities sum "
             "to at most 1)");
    v.number("sector_half_angle", p.sector_half_angle, "rad", open_closed(0, kPi),
             "half-angle of that sector around the start-goal bearing");
    v.boolean(
        "informed_sampling", p.informed_sampling,
        "once a path exists, Gaussian, sector and uniform samples outside the ellipse of points "
        "that could lie on a cheaper one are drawn again inside it (Informed RRT*; "
        "arc_length metric only)");
    v.number("route_probability", p.route_probability, "1", closed(0, 1),
             "probability of a sample near the global layer's way through the local map "
             "(without one: in the sector)");
    v.number("route_sigma", p.route_sigma, "m", open_closed(0, 10),
             "standard deviation of route samples");
    v.number("mover_probability", p.mover_probability, "1", closed(0, 1),
             "probability of a sample beside a moving obstacle's predicted way, where the robot "
             "may stand aside (without moving obstacles: uniform)");
    v.number("domain_radius", p.domain_radius, "m", closed(0, 50),
             "a node whose Extend was blocked takes only samples this close (dynamic domain; "
             "0: off)");
    v.number("kappa", p.kappa, "m", open_closed(0, 20), "path-length cap of Extend");
    v.number("steer_tolerance", p.steer_tolerance, "m", open_closed(0, 0.5),
             "Steer ends this close to its target");
    v.number("goal_tolerance", p.goal_tolerance, "m", open_closed(0, 5),
             "a node this close to the goal reaches it");
    v.number("rollout_step", p.rollout_step, "s", open_closed(0, 1),
             "longest hold of one command in an edge");
    v.number("rollout_step_length", p.rollout_step_length, "m", open_closed(0, 1),
             "longest path of one held command");
    v.number("rollout_tail_fraction", p.rollout_tail_fraction, "1", closed_open(0, 1),
             "near the target a held command covers at least this fraction of the distance left "
             "(0: plain rollout_step)");
    v.number("rollout_step_turn", p.rollout_step_turn, "rad", open_closed(0, kPi),
             "... while it turns at most this much");
    v.number("rollout_sample", p.rollout_sample, "s", open_closed(0, 1),
             "longest time between trajectory samples, at most rollout_step");
    v.number("max_steer_length", p.max_steer_length, "m", open_closed(0, 50),
             "Steer gives up after this path length");
    v.number("eta", p.eta, "m^2", positive(),
             "near-set constant of L(m) = eta (log m / m)^(2/xi) (ell is a squared distance)");
    v.number("xi", p.xi, "1", closed(1, 100), "dimension in L(m)");
    v.number("max_near_ell", p.max_near_ell, "m^2", positive(), "cap of L(m) for small trees");
    v.number("traversability_gap", p.traversability_gap, "m", positive_or_inf(),
             "T_k: largest traversability difference of near nodes (inf: off)");
    v.number("k_t", p.k_t, "1", non_negative(), "weight of traversability in c = d + k_t T");
    v.choice("metric", p.metric, kEdgeCostMetricNames,
             "distance part of edge costs: arc_length (effort-weighted trajectory length) or "
             "lyapunov (ell, as printed in the paper)");
    v.number("lateral_weight", p.lateral_weight, "1", closed(1, 100),
             "lateral walking costs this many times forward walking");
    v.number("fov_penalty", p.fov_penalty, "m^2/rad", non_negative(),
             "k_delta of the FoV-penalised distance for nearest/near (0: plain ell)");
    v.number("max_rewire_subtree", p.max_rewire_subtree, "-", at_least(1),
             "rewires re-steer at most this many descendants");
    v.number("max_nodes", p.max_nodes, "-", at_least(2), "tree size cap");
    v.number("index_cell", p.index_cell, "m", open_closed(0, 10),
             "order cell of the spatial index: rewiring visits near nodes by these cells (its "
             "search cells shrink as the tree grows)");
    v.boolean("turn_in_place", p.turn_in_place,
              "Steer rolls out the reactive loop's (walking) turn into the FoV, its time in the "
              "cost (false: the CLF alone)");
    v.boolean("model_reactive", p.model_reactive,
              "Steer rolls out the reactive loop's cruise speed, limits and ramp (reactive.max_*) "
              "from each node's command (false: the law itself; then use "
              "reactive.waypose_tolerance 0.4)");
    v.boolean("lower_bound_pruning", p.lower_bound_pruning,
              "skip ChooseParent/ReWire candidates whose cost bound cannot win (same tree)");
    v.number("clearance_margin", p.clearance_margin, "m", closed(0, 1),
             "edges keep this clearance beyond the footprint; a start with less leaves through "
             "clearances that do not decrease until they reach it");
    v.number("clearance_cost", p.clearance_cost, "1", closed(0, 10),
             "edges cost this x the length walked within clearance_preferred of the margin, "
             "scaled from 0 beyond it to 1 at the margin, and more inside the margin (0: off)");
    v.number("clearance_preferred", p.clearance_preferred, "m", closed(0, 5),
             "room beyond clearance_margin below which walking costs clearance_cost more (0: off "
             "for a bare planner; a planning cycle takes how far a robot.push_speed push moves "
             "the biped in two steps when robot.push_probability > 0, else off)");
    v.number("mover_horizon", p.mover_horizon, "s", closed(0, 60),
             "edges keep their distance from moving obstacles where they are predicted at the "
             "edge's planned time, up to this long after the root (0: off)");
    v.number("mover_margin", p.mover_margin, "m", closed(0, 2),
             "distance kept beyond the footprint and a moving obstacle's radius");
    v.number("mover_growth", p.mover_growth, "m/s", closed(0, 2),
             "the kept distance grows this fast with the planned time (the prediction's "
             "uncertainty)");
    v.number("mover_side_cost", p.mover_side_cost, "m", closed(0, 100),
             "a best path that does not pass a moving obstacle on the side the last plan did "
             "(the other side, or not within the horizon) costs this much more (hysteresis "
             "against switching sides at every cycle; 0: off)");
    v.number("mover_side_min_speed", p.mover_side_min_speed, "m/s", non_negative(),
             "... an obstacle slower than this has no way to pass on a side of");
    v.number("mover_side_probability", p.mover_side_probability, "1", closed(0, 1),
             "a sample beside a moving obstacle's way falls on the side committed to (else the "
             "start's side) with this probability, else on the other side");
  }

  /// Empty when valid; otherwise names the field and value.
  [[nodiscard]] ValidationError validate() const;
};

}  // namespace clfnav::planning
