#pragma once
/// @file
/// Parameters of the omnidirectional CLF-RRT* (paper Sec. IV, Algorithms 1-3).

#include <cstddef>
#include <limits>

#include <clfnav/core/angle.hpp>
#include <clfnav/core/validate.hpp>

namespace clfnav::planning {

/// What the distance part of an edge cost measures.
enum class EdgeCostMetric {
  kArcLength,  ///< effort-weighted length [m] of the CLF trajectory, integral of sqrt(v_x^2 + (w
               ///< v_y)^2) dt with w = lateral_weight (default): additive, so RRT* converges to
               ///< short, mostly forward paths.
  kLyapunov,   ///< ell from the parent pose to the child position, as the paper prints c = d + k_t
               ///< T.
};

/// Parameters of the planner; every length in metres, every ell in m^2.
struct PlannerParams {
  // Sampling (Sec. IV-B-1), all seeded.
  double goal_bias{0.15};  ///< probability of sampling the goal, [0, 1].
  double gaussian_probability{
      0.25};  ///< probability of a Gaussian sample around the best path (or the goal), [0, 1].
  double gaussian_sigma{0.5};  ///< [m] standard deviation of Gaussian samples, (0, 10].
  double sector_probability{
      0.25};  ///< probability of a sample in the sector towards the goal, [0, 1].
  /// Probability of a sample near the route set by set_route() (the global
  /// layer's way to the goal); without a route, a sample in the sector. [0, 1].
  double route_probability{0.15};
  double route_sigma{0.1};  ///< [m] standard deviation of route samples, (0, 10].
  double sector_half_angle{
      kPi / 4};  ///< [rad] half-angle of that sector around the start-goal bearing, (0, pi].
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
  /// [m/s^2] the reactive loop's ramp of v_x, v_y (reactive.max_acceleration;
  /// the system sets it from there), >= 0 (0: none).
  double ramp_acceleration{1.0};
  /// [rad/s^2] ... of the yaw rate (reactive.max_yaw_acceleration), >= 0.
  double ramp_yaw_acceleration{1.0};
  /// [m] dynamic domain (Yershova et al. 2005): once an Extend from a node
  /// is blocked, the node only takes samples within this distance of it
  /// (others are drawn again), so iterations go to the nodes that can grow.
  /// One Extend length (kappa) by default; 0: off (the plain Voronoi bias of
  /// RRT*). [0, 50].
  double domain_radius{1.5};
  double kappa{1.5};             ///< [m] path-length cap of Extend, (0, 20].
  double steer_tolerance{0.03};  ///< [m] Steer ends this close to the target position, (0, 0.5].
  double goal_tolerance{0.3};    ///< [m] a node this close to the goal reaches it, (0, 5].
  double rollout_step{
      0.5};  ///< [s] the closed loop holds each command at most this long (exact arcs), (0, 1].
  double rollout_step_length{0.1};  ///< [m] ... and at most this much path, (0, 1].
  double rollout_tail_fraction{
      0.5};  ///< [1] near the target, where v_r ~ k_r1 r / k_r2 is slow, a held command covers
             ///< at least this fraction of the distance r left (fewer, equally exact arcs), [0, 1).
  double rollout_step_turn{0.2};  ///< [rad] ... as long as it turns at most this much, (0, pi].
  double rollout_sample{0.5};  ///< [s] largest time between trajectory samples, (0, rollout_step].
  double max_steer_length{6.0};  ///< [m] Steer gives up after this path length, (0, 50].
  // Near sets (Sec. IV-B-5): L(m) = eta (log m / m)^(2/xi) in ell units. The
  // paper's L = eta (log m / m)^(1/xi) is a radius; ell is a squared distance,
  // so the radius enters squared, which keeps the near sets at O(log m) nodes.
  double eta{10.0};          ///< [m^2] near-set constant, > 0.
  double xi{3.0};            ///< dimension of the space, >= 1.
  double max_near_ell{1.0};  ///< [m^2] cap of L(m) for small trees, > 0.
  double traversability_gap{
      std::numeric_limits<double>::infinity()};  ///< T_k: largest |T(n) - T(n_i)| between near
                                                 ///< nodes, > 0.
  // Costs (Sec. IV-B-3, IV-B-4).
  double k_t{0.5};  ///< [1] weight of traversability in c = d + k_t T, >= 0.
  EdgeCostMetric metric{EdgeCostMetric::kArcLength};  ///< distance part of edge costs.
  double lateral_weight{2.0};  ///< [1] w: lateral walking costs w times forward walking (Sec.
                               ///< III-A: it takes more effort), >= 1.
  double fov_penalty{0.0};     ///< [m^2/rad] k_delta of the FoV-penalised distance for nearest/near
                               ///< (0: plain ell), >= 0.
  // Rewiring and limits.
  std::size_t max_rewire_subtree{256};  ///< rewires re-steer at most this many descendants, >= 1.
  std::size_t max_nodes{200000};        ///< tree size cap, >= 2.
  double index_cell{0.4};               ///< [m] bucket size of the spatial index, (0, 10].
  /// ChooseParent and ReWire skip candidates whose cost lower bound cannot
  /// win, and stop rollouts once their cost cannot (planner.hpp); off gives
  /// the same tree with more steering (a reference for tests and benchmarks).
  bool lower_bound_pruning{true};
  /// [m] edges keep this much clearance beyond the footprint (a biped's
  /// tracking error), [0, 1]. A start with less leaves through clearances
  /// that do not decrease until they have reached it (the ratchet of
  /// planner.hpp); the rest of the tree keeps the margin.
  double clearance_margin{0.15};

  /// Empty when valid; otherwise names the field and value.
  [[nodiscard]] ValidationError validate() const;
};

}  // namespace clfnav::planning
