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

#include <clfnav/core/pose.hpp>
#include <clfnav/core/validate.hpp>
#include <clfnav/map/local_map.hpp>

namespace clfnav::mission {

/// Parameters of the branch detection.
struct BranchParams {
  double radius{1.8};  ///< [m] ring radius (kept inside the local map): about a corridor width, so
                       ///< that side branches show only near their intersection, (0, 10].
  double step{0.035};  ///< [rad] spacing of the ring candidates (about 2 deg), (0, 1].
  double link_distance{
      0.25};  ///< [m] single-linkage cut: candidates closer than this join a cluster, > 0.
  double min_width{0.6};  ///< [m] branches whose arc on the ring from first to last candidate is
                          ///< shorter are dropped, >= 0.
  double margin{
      0.1};  ///< [m] extra clearance beyond the footprint for a candidate to be free, >= 0.

  [[nodiscard]] ValidationError validate() const;
};

/// One walkable branch leaving the robot's neighbourhood.
struct Branch {
  Vec2 representative;  ///< the middle candidate of the cluster.
  double bearing{0.0};  ///< [rad] world-frame bearing of the representative from the centre.
  double width{0.0};    ///< [m] arc length on the ring from the cluster's first to its last
                        ///< candidate (radius x extent).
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

/// The branch a turn mission takes: among branches other than the way back
/// (the one closest to heading + pi), the left-most (largest bearing relative
/// to @p heading) for a left turn, the right-most for a right turn; only
/// branches within [-20 deg, 110 deg] (mirrored for right turns) of the
/// heading qualify. Returns nothing when no branch qualifies.
[[nodiscard]] std::optional<Branch> choose_turn(const std::vector<Branch>& branches, double heading,
                                                bool left);

}  // namespace clfnav::mission
