#pragma once
/// @file
/// The safety filter of the 300 Hz loop: a control barrier function (CBF)
/// constraint on the walking velocity, solved as the minimal change of the
/// CLF command (Ames et al., "Control Barrier Function Based Quadratic
/// Programs for Safety Critical Systems", IEEE TAC 2017; the paper's Sec. VII
/// names CBFs as its next step). For a barrier h(p) >= 0 on the position,
/// the constraint dh/dt = grad h . v_W >= -gamma h is linear in the body
/// velocity u = (v_x, v_y):  a . u >= b  with  a = R(theta)^T grad h,
/// b = -gamma h. The filtered u solves
///   min (u - u0)^T W (u - u0)  s.t.  a_i . u >= b_i,  |v_x| <= X, |v_y| <= Y
/// exactly (2-D: enumeration of the active sets), with W = diag(1/X^2,
/// 1/Y^2), the change relative to the speed limits. The yaw rate is kept.
///
/// The static barrier is the clearance: h = c(p) - (footprint + half a cell
/// diagonal + margin), with c the cells' distance to the nearest blocked cell
/// centre interpolated bilinearly to the robot's position
/// (map::ClearanceGrid::sample). Beside a straight wall c less half a cell
/// is the distance to the squares' face, so h >= 0 keeps the footprint disc
/// `margin` plus (sqrt 2 - 1) / 2 of a cell off it (the floor's half
/// diagonal); near a convex corner or a pillar the interpolation reads a
/// little more than the true distance (about 1 cm on a 0.2 m map), which the
/// planner's clearance_margin covers. A robot pushed inside (h < 0) is told
/// to move away at gamma |h|.
///
/// Moving obstacles add one constraint each (tracked objects: position,
/// velocity, radius): h = |p - q| - (footprint + radius + mover_margin), and
/// dh/dt = n . (v_W - v_q) >= -gamma_m h with n = (p - q) / |p - q|, so
/// a = R(theta)^T n, b = n . v_q - gamma_m h: the robot may close on a mover
/// no faster than gamma_m h, and backs away from one that closes faster. The
/// object's position is predicted to the tick's time with its velocity
/// (perception's latency).

#include <cstdint>
#include <optional>
#include <span>

#include <clfnav/core/fields.hpp>
#include <clfnav/core/pose.hpp>
#include <clfnav/core/validate.hpp>
#include <clfnav/map/clearance_grid.hpp>

namespace clfnav::reactive {

/// Parameters of the safety filter (fields() gives units, ranges and meanings).
struct SafetyParams {
  bool filter{true};
  double barrier_rate{2.0};
  double barrier_margin{0.05};
  /// Obstacles farther than barrier_influence beyond the margin are ignored:
  /// their constraint cannot bind at walking speeds.
  double barrier_influence{0.6};
  double mover_rate{2.0};
  double mover_margin{0.15};
  double mover_influence{2.5};
  double mover_lookahead{0.0};
  double escape_turn_gain{2.0};

  /// Its fields live in the reactive loop's section.
  static constexpr std::string_view kSection = "reactive";
  template <class Self, class V>
  static void fields(Self& p, V&& v) {
    v.boolean("filter", p.filter,
              "the CBF safety filter on the clearance of the plan's local map (docs/reactive.md)");
    v.number("barrier_rate", p.barrier_rate, "1/s", open_closed(0, 100),
             "gamma of dh/dt >= -gamma h: the clearance barrier decays no faster");
    v.number("barrier_margin", p.barrier_margin, "m", closed(0, 1),
             "clearance the filter keeps beyond the footprint disc");
    v.number("barrier_influence", p.barrier_influence, "m", positive(),
             "obstacles farther than this beyond the barrier margin are ignored");
    v.number("mover_rate", p.mover_rate, "1/s", open_closed(0, 100),
             "gamma of a moving obstacle's barrier: the robot closes on one no faster than "
             "gamma h");
    v.number("mover_margin", p.mover_margin, "m", closed(0, 2),
             "distance the filter keeps between the footprint and a moving obstacle's disc");
    v.number("mover_influence", p.mover_influence, "m", positive(),
             "moving obstacles farther than this beyond the margin are ignored");
    v.number("mover_lookahead", p.mover_lookahead, "s", closed(0, 10),
             "a mover whose closest approach to the robot comes within this time adds the "
             "step-aside constraint on the miss distance (0, the default: off; docs/reactive.md "
             "measured it on, 2 s: more contacts)");
    v.number("escape_turn_gain", p.escape_turn_gain, "1/s", non_negative(),
             "a mover's barrier met only at a speed limit (or not at all) turns the body's nearer "
             "fast axis towards its gradient at this gain times the angle (0: no turn)");
  }

  /// Empty when valid; otherwise names the field and value.
  [[nodiscard]] ValidationError validate() const;
};

/// A moving obstacle as the reactive loop knows it: perception's track.
struct TrackedObject {
  Vec2 position;        ///< [m] world frame, measured at stamp.
  Vec2 velocity;        ///< [m/s] world frame.
  double radius{0.0};   ///< [m] of its disc.
  double stamp{0.0};    ///< [s] when position was measured.
  std::uint64_t id{0};  ///< its track, the same from report to report (0: unknown).
};

/// The tracked objects the filter takes at most (the nearest, by the
/// caller's order): the tick stays allocation-free.
inline constexpr std::size_t kMaxTrackedObjects = 16;

/// One linear constraint a . u >= b on the body-frame velocity u.
struct VelocityConstraint {
  Vec2 a;
  double b{0.0};
};

/// The filtered velocity and whether the constraints changed it.
struct FilteredVelocity {
  Vec2 velocity;
  bool changed{false};
  /// false: no velocity within the limits meets every constraint; the result reaches the
  /// largest smallest slack found (exact for one constraint) with the least change.
  bool feasible{true};
};

/// The minimal change of @p u0 (within the limits |v_x| <= limits.x,
/// |v_y| <= limits.y, which @p u0 is clamped to first) that meets every
/// constraint, in the norm of W = diag(1/limits.x^2, 1/limits.y^2). A
/// non-finite @p u0 gives zero.
[[nodiscard]] FilteredVelocity filter_velocity(Vec2 u0, std::span<const VelocityConstraint> cs,
                                               Vec2 limits) noexcept;

/// The clearance barrier's constraint at @p pose (body frame), or nothing
/// when the clearance is unknown there, beyond the influence distance, or has
/// no usable gradient (inside a blocked cell).
[[nodiscard]] std::optional<VelocityConstraint> clearance_constraint(
    const map::ClearanceGrid& grid, const Pose2& pose, double footprint,
    const SafetyParams& params) noexcept;

/// The constraints of tracked object @p o for the robot at @p pose at time
/// @p now (body frame), written to @p out: its distance barrier and, on a
/// collision course, the look-ahead one; returns how many (0 when the object
/// is beyond the influence distance, not finite, or at the robot's very
/// centre).
/// @p lookahead false: the distance barrier only.
std::size_t mover_constraints(const Pose2& pose, double now, const TrackedObject& o,
                              double footprint, const SafetyParams& params,
                              std::span<VelocityConstraint, 2> out, bool lookahead = true) noexcept;

}  // namespace clfnav::reactive
