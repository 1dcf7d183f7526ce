#pragma once
/// @file
/// The sub-goal finder of the paper's Sec. V-B-3: when the final goal lies
/// outside the local map, candidates on an arc of radius R around the robot
/// are scored by cost-to-come (distance plus traversability along the
/// straight segment from the robot) plus cost-to-goal (distance to the final
/// goal); the cheapest free, visible candidate becomes the planner's goal,
/// with hysteresis so that the choice does not flip between cycles.

#include <optional>
#include <vector>

#include <clfnav/core/angle.hpp>
#include <clfnav/core/fields.hpp>
#include <clfnav/core/pose.hpp>
#include <clfnav/core/validate.hpp>
#include <clfnav/map/local_map.hpp>

namespace clfnav::mission {

/// Parameters of the sub-goal finder (fields() gives units, ranges and meanings).
struct SubgoalParams {
  double radius{3.0};
  double step{0.035};  // about 2 deg
  double half_view{kPi};
  double k_traversability{1.0};
  double hysteresis{0.5};
  double margin{0.1};
  double route_factor{1.05};
  double route_slack{0.5};
  double winding_factor{1.5};

  static constexpr std::string_view kSection = "subgoal";
  template <class Self, class V>
  static void fields(Self& p, V&& v) {
    v.number("radius", p.radius, "m", open_closed(0, 10),
             "radius R of the arc of sub-goal candidates (kept inside the local map)");
    v.number("step", p.step, "rad", open_closed(0, 1), "spacing of the candidates");
    v.number("half_view", p.half_view, "rad", open_closed(0, kPi),
             "candidates within this of the goal bearing");
    v.number("k_traversability", p.k_traversability, "1", non_negative(),
             "weight of the straight-line traversability in the cost-to-come");
    v.number("hysteresis", p.hysteresis, "m", non_negative(),
             "keep the previous sub-goal unless a candidate is this much cheaper");
    v.number("margin", p.margin, "m", non_negative(),
             "clearance beyond the footprint for a candidate to be free");
    v.number("route_factor", p.route_factor, "1", closed(1, 10),
             "with the global layer, the final goal in view is the goal when its cheapest route "
             "inside the local map costs at most this times the cost-to-go at the robot ...");
    v.number("route_slack", p.route_slack, "m", non_negative(), "... plus this");
    v.number("winding_factor", p.winding_factor, "1", closed(1, 100),
             "... and at most this times the straight distance plus the radius (a winding way "
             "is left to sub-goals along it)");
  }

  [[nodiscard]] ValidationError validate() const;
};

/// One scored candidate.
struct Candidate {
  Vec2 position;
  double bearing{0.0};  ///< [rad] world-frame bearing from the robot.
  bool usable{false};   ///< free for the footprint and visible from the robot.
  double cost{0.0};     ///< cost-to-come + cost-to-goal (when usable).
};

/// The finder's choice for one planning cycle.
struct Subgoal {
  Vec2 goal;                          ///< what the planner should aim at.
  bool is_final{false};               ///< the final goal itself (inside the local map).
  std::vector<Candidate> candidates;  ///< the arc, for drawing (empty when is_final).
};

/// Picks the planner's goal for this cycle. Returns nothing when the final
/// goal is outside the local map and no candidate is usable.
[[nodiscard]] std::optional<Subgoal> find_subgoal(const map::LocalMap& local, const Pose2& robot,
                                                  Vec2 final_goal, double footprint,
                                                  const SubgoalParams& params,
                                                  std::optional<Vec2> previous);

/// The arc both finders score (find_subgoal here, and the global layer's
/// system::find_subgoal_on_field): its radius, params.radius kept inside the
/// local map of geometry @p g with @p clearance [m] to spare (nothing when it
/// does not fit) ...
[[nodiscard]] std::optional<double> arc_radius(const map::GridGeometry& g, double clearance,
                                               const SubgoalParams& params);
/// ... and its candidates at @p radius from @p p, every params.step within
/// +-half_view of @p final_goal's bearing (unscored, unusable).
[[nodiscard]] std::vector<Candidate> arc_candidates(Vec2 p, Vec2 final_goal, double radius,
                                                    const SubgoalParams& params);

/// True when the straight segment from @p a to @p b keeps the footprint free
/// (every sample, one per half cell, passes LocalMap::is_free; samples that
/// the clearance already proves free are not looked up).
[[nodiscard]] bool segment_free(const map::LocalMap& local, Vec2 a, Vec2 b,
                                double footprint) noexcept;

}  // namespace clfnav::mission
