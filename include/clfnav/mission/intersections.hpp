#pragma once
/// @file
/// Intersection detection for turn missions (paper Sec. V-B-3, Sec. VI-E):
/// the free candidates on a ring around the robot are grouped into walkable
/// branches by single-linkage agglomerative clustering with a distance cut
/// (no preset number of clusters); branches whose arc is shorter than a
/// minimum width are dropped, and each branch is represented by its middle
/// candidate. A ring with every candidate free (an open hall) is one open
/// branch: there is no intersection to turn at.

#include <vector>

#include <clfnav/core/angle.hpp>
#include <clfnav/core/fields.hpp>
#include <clfnav/core/pose.hpp>
#include <clfnav/core/validate.hpp>
#include <clfnav/map/local_map.hpp>

namespace clfnav::mission {

/// Parameters of the branch detection and of the turn missions that use it
/// (fields() gives units, ranges and meanings).
struct BranchParams {
  /// About a corridor width, so that side branches show only near their
  /// intersection.
  double radius{1.8};
  double step{0.035};  // about 2 deg
  double link_distance{0.25};
  double min_width{0.6};
  double margin{0.1};
  double travel_history{1.0};
  double reach_distance{1.0};
  double decision_spacing{2.5};
  double corner_min_angle{kPi / 3};
  double turn_window_back{deg_to_rad(20.0)};
  double turn_window_ahead{deg_to_rad(110.0)};

  static constexpr std::string_view kSection = "branches";
  template <class Self, class V>
  static void fields(Self& p, V&& v) {
    v.number("radius", p.radius, "m", open_closed(0, 10),
             "radius of the ring of branch candidates (kept inside the local map)");
    v.number("step", p.step, "rad", open_closed(0, 1), "spacing of the ring candidates");
    v.number("link_distance", p.link_distance, "m", positive(),
             "single-linkage cut: candidates closer than this join a branch");
    v.number("min_width", p.min_width, "m", non_negative(),
             "branches whose arc on the ring is shorter are dropped");
    v.number("margin", p.margin, "m", non_negative(),
             "clearance beyond the footprint for a candidate to be free");
    v.number("travel_history", p.travel_history, "m", positive(),
             "turn missions: the direction of travel is that of the last this much walked path "
             "(after a turn: the branch taken, until this much was walked in it)");
    v.number("reach_distance", p.reach_distance, "m", positive(),
             "... the branch committed to at an intersection is reached this close");
    v.number("decision_spacing", p.decision_spacing, "m", positive(),
             "... a new intersection is this far from the last decision (closer, a ring that "
             "shows more branches decides again)");
    v.number("corner_min_angle", p.corner_min_angle, "rad", open_closed(0, kPi),
             "... past a corner, the end of the one branch round it is taken when it lies at "
             "least this far from the way back (else a dead end)");
    v.number("turn_window_back", p.turn_window_back, "rad", closed(0, kPi / 2),
             "... a left turn takes a branch from this far right of the heading (mirrored for "
             "right turns)");
    v.number("turn_window_ahead", p.turn_window_ahead, "rad", closed(0, kPi),
             "... to this far left of it (the left-most such branch but the way back)");
  }

  [[nodiscard]] ValidationError validate() const;
};

/// One walkable branch leaving the robot's neighbourhood.
struct Branch {
  Vec2 representative;  ///< the middle candidate of the cluster.
  double bearing{0.0};  ///< [rad] world-frame bearing of the representative from the centre.
  /// [m] arc length on the ring from the cluster's first to its last candidate (radius x
  /// extent).
  double width{0.0};
  double extent{0.0};   ///< [rad] angle from the first to the last candidate, [0, 2 pi).
  std::size_t size{0};  ///< candidates in the cluster.
  bool open{false};     ///< every ring candidate is free: no walls around, no intersection.
};

/// Clusters points by single linkage with cut @p link_distance: two points
/// are in one cluster when a chain of points, each within the cut of the
/// next, joins them. Returns a cluster label per point (labels 0, 1, ... in
/// order of first appearance).
[[nodiscard]] std::vector<std::size_t> single_linkage(const std::vector<Vec2>& points,
                                                      double link_distance);

/// The walkable branches around @p center: free ring candidates (footprint
/// plus margin) that are visible from the centre, clustered, filtered by
/// width, in increasing bearing order.
[[nodiscard]] std::vector<Branch> detect_branches(const map::LocalMap& local, Vec2 center,
                                                  double footprint, const BranchParams& params);

/// Which way a turn mission turns at every intersection.
enum class TurnSide { kLeft, kRight };

/// The branch a turn mission takes: among branches other than the way back
/// (the one closest to heading + pi), the left-most (largest bearing relative
/// to @p heading) for a left turn, the right-most for a right turn; only
/// branches within [-turn_window_back, turn_window_ahead] of @p params
/// (mirrored for right turns) of the heading qualify. Returns nothing when no
/// branch qualifies.
[[nodiscard]] std::optional<Branch> choose_turn(const std::vector<Branch>& branches, double heading,
                                                TurnSide side, const BranchParams& params);

}  // namespace clfnav::mission
