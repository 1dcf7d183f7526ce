#pragma once
/// @file
/// The movers of a simulated run (worlds/movers.hpp) and the simulated
/// perception of them: tracks for the planning cycles (at map time) and for
/// the reactive loop's safety filter (position and velocity with noise and
/// latency, within range, nearest first). Also measures the robot's contacts
/// with them, separately from the static world's collisions. Seeded: the same
/// seed gives the same walkers and the same track noise.

#include <cstdint>
#include <vector>

#include <clfnav/core/random.hpp>
#include <clfnav/planning/planner.hpp>
#include <clfnav/reactive/safety.hpp>
#include <clfnav/system/components.hpp>
#include <clfnav/system/config.hpp>
#include <clfnav/worlds/movers.hpp>

namespace clfnav::system {

/// What the robot met of the movers along its true path.
struct MoverMeasures {
  std::size_t contacts{0};  ///< entries of the true footprint into a mover's disc.
  /// [m] smallest distance between the footprint and a mover's disc (+inf
  /// without movers).
  double min_clearance{0.0};
};

/// One mover's path during a run, for drawing: its positions at the
/// trajectory's sample times.
struct MoverTrack {
  double radius{0.0};
  std::vector<Vec2> positions;
};

class SimulatedMovers {
 public:
  /// The movers of @p c (random walkers drawn on @p truth's free space, for
  /// c.system.time_limit, from c.seed).
  SimulatedMovers(const SimConfig& c, const TrueWorld& truth);

  [[nodiscard]] bool empty() const noexcept { return movers_.empty(); }
  /// The movers tracked at time @p t from @p robot, for a planning cycle
  /// then (Navigator::set_movers): where each track predicts its mover at
  /// @p t, its velocity and radius (the tracks of track()).
  [[nodiscard]] const std::vector<planning::MovingObstacle>& observe(double t, Vec2 robot);
  /// The tracks the reactive loop has at time @p t for a robot at @p robot:
  /// each mover within range as measured tracking.latency ago, with noise,
  /// nearest first, at most reactive::kMaxTrackedObjects.
  [[nodiscard]] const std::vector<reactive::TrackedObject>& track(double t, Vec2 robot);
  /// Measures the true pose @p p at time @p t against the movers.
  void measure(double t, Vec2 p);
  /// Records every mover's position at @p t (a trajectory sample).
  void sample(double t);

  [[nodiscard]] MoverMeasures measures() const noexcept { return measures_; }
  [[nodiscard]] std::vector<MoverTrack> tracks() const { return tracks_; }

 private:
  const SimConfig& c_;
  std::vector<worlds::MoverPath> movers_;
  std::vector<planning::MovingObstacle> predicted_;
  std::vector<reactive::TrackedObject> tracked_;
  std::vector<bool> in_contact_;
  std::vector<MoverTrack> tracks_;
  MoverMeasures measures_;
  Rng rng_;
};

}  // namespace clfnav::system
