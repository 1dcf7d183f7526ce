#pragma once
/// @file
/// Moving obstacles: discs that walk through a world (people crossing a
/// corridor, a person walking towards the robot, a crowd of random walkers).
/// The paper's worlds are static; its Sec. VII names dynamic obstacles, with
/// control barrier functions in the reactive loop, as the next step
/// (reactive/safety.hpp has the filter). A mover follows waypoints at a
/// constant speed (looping, back and forth, or once), or walks at random
/// between free points of a region (seeded). Movers ignore the robot, as a
/// careless pedestrian would: avoiding them is the robot's job. Pure
/// functions of time: no clocks, no threads.

#include <array>
#include <cstdint>
#include <functional>
#include <string_view>
#include <vector>

#include <clfnav/core/fields.hpp>
#include <clfnav/core/pose.hpp>
#include <clfnav/core/validate.hpp>

namespace clfnav::worlds {

/// How a mover goes along its waypoints.
enum class MoverMode {
  kLoop,          ///< from the last waypoint back to the first, again and again.
  kBackAndForth,  ///< to the last waypoint, back to the first, again and again.
  kOnce,          ///< to the last waypoint, then stands there.
  kRandom,        ///< random free points of the region, one after another (seeded).
};
inline constexpr std::array<Choice<MoverMode>, 4> kMoverModeNames{
    {{"loop", MoverMode::kLoop},
     {"back_and_forth", MoverMode::kBackAndForth},
     {"once", MoverMode::kOnce},
     {"random", MoverMode::kRandom}}};

/// One mover (or, with kRandom, `count` of them) of a scenario's `movers:`
/// list (docs/scenario.md).
struct MoverSpec {
  double radius{0.3};  ///< [m] of the disc.
  double speed{0.8};   ///< [m/s] along its way.
  MoverMode mode{MoverMode::kLoop};
  std::vector<Vec2> waypoints;  ///< [m] world frame; at least 2, but for kRandom.
  double start_time{0.0};       ///< [s] it waits at its first point until then.
  // kRandom only:
  std::size_t count{1};             ///< walkers this entry makes.
  Vec2 region_min{}, region_max{};  ///< [m] the box their points are drawn from.

  /// Empty when valid; otherwise names the field and value.
  [[nodiscard]] ValidationError validate() const;
};

/// A mover's motion: piecewise-linear at constant speed through its points.
class MoverPath {
 public:
  /// @p points (at least 1), walked at @p speed from @p start_time in @p mode
  /// (kRandom paths are made by make_movers() and walked once).
  MoverPath(std::vector<Vec2> points, double radius, double speed, MoverMode mode,
            double start_time);

  [[nodiscard]] Vec2 position(double t) const noexcept;
  /// [m/s] world frame (0 while waiting or standing).
  [[nodiscard]] Vec2 velocity(double t) const noexcept;
  [[nodiscard]] double radius() const noexcept { return radius_; }
  [[nodiscard]] const std::vector<Vec2>& points() const noexcept { return points_; }

 private:
  /// The distance along the closed, mirrored or open polyline at time t.
  [[nodiscard]] double arc(double t) const noexcept;
  [[nodiscard]] Vec2 at_arc(double s) const noexcept;

  std::vector<Vec2> points_;  ///< the polyline walked (closed or mirrored as the mode says).
  std::vector<double> cumulative_;
  double radius_;
  double speed_;
  MoverMode mode_;
  double start_time_;
};

/// Whether a disc of a given radius may walk the straight segment a -> b
/// (the true world's free space).
using SegmentFree = std::function<bool(Vec2 a, Vec2 b, double radius)>;

/// The movers of @p specs; kRandom entries become `count` walkers each, whose
/// points are drawn uniformly in their region until a free one is found and
/// joined by free straight segments (@p free), enough of them to walk for
/// @p duration seconds. Deterministic in @p seed. Throws ParameterError for
/// an invalid spec or a random region with no free point.
[[nodiscard]] std::vector<MoverPath> make_movers(const std::vector<MoverSpec>& specs,
                                                 const SegmentFree& free, double duration,
                                                 std::uint64_t seed);

}  // namespace clfnav::worlds
