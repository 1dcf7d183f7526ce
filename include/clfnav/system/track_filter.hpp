#pragma once
/// @file
/// Smoothing of the moving obstacles' tracks between planning cycles (beyond
/// the paper). Perception reports each obstacle's position and velocity at
/// every cycle with independent errors; planned in time over seconds, a
/// velocity error of a few cm/s moves the predicted way by decimetres and the
/// planner's side of it flips from cycle to cycle. TrackFilter keeps a
/// constant-velocity Kalman filter per obstacle (each axis its own
/// position-velocity pair; the discrete white-noise acceleration model of
/// Bar-Shalom, Li and Kirubarajan, "Estimation with Applications to Tracking
/// and Navigation", 2001, Sec. 6.3.3), fed with the reported position and
/// velocity. A report with a track id (MovingObstacle::id, as a tracker
/// gives) updates the filter of that id; one without is associated by greedy
/// nearest neighbour of the predicted positions within a gate, and the
/// filter gives it an id. Deterministic; no threads.

#include <cstddef>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include <clfnav/core/fields.hpp>
#include <clfnav/core/pose.hpp>
#include <clfnav/planning/planner.hpp>

namespace clfnav::system {

struct TrackFilterParams {
  bool enabled{true};
  double position_noise{0.02};
  double velocity_noise{0.05};
  double acceleration_noise{0.2};
  double gate{0.75};
  double max_age{1.0};

  static constexpr std::string_view kSection = "track_filter";
  template <class Self, class V>
  static void fields(Self& p, V&& v) {
    v.boolean("enabled", p.enabled,
              "smooth the moving obstacles' tracks across planning cycles before the planner "
              "predicts them (off: each cycle's report as it is)");
    v.number("position_noise", p.position_noise, "m", open_closed(0, 1),
             "standard deviation of a reported position, per axis");
    v.number("velocity_noise", p.velocity_noise, "m/s", open_closed(0, 2),
             "standard deviation of a reported velocity, per axis");
    v.number("acceleration_noise", p.acceleration_noise, "m/s^2", open_closed(0, 10),
             "standard deviation of an obstacle's acceleration, per axis (how fast its velocity "
             "may change; more follows turns sooner and smooths less)");
    v.number("gate", p.gate, "m", open_closed(0, 10),
             "a report farther than this from every track's predicted position starts a new "
             "track");
    v.number("max_age", p.max_age, "s", open_closed(0, 60),
             "a track not reported for this long is dropped");
  }
  [[nodiscard]] ValidationError validate() const { return validate_fields(*this); }
};

class TrackFilter {
 public:
  explicit TrackFilter(const TrackFilterParams& params = {});

  /// The obstacles @p reports (positions at time @p t, velocities, radii,
  /// ids), smoothed with the tracks of the earlier calls: one obstacle per
  /// report, in the reports' order, with its track's id. A report of a new
  /// id, or without an id and with no track predicted within the gate,
  /// starts a track (a second report of one id in a call gets an id of the
  /// filter's); tracks not reported for max_age are dropped. Disabled, the
  /// reports as they are. Throws std::invalid_argument for a time before the
  /// last call's or a non-finite report.
  [[nodiscard]] std::vector<planning::MovingObstacle> update(
      double t, std::span<const planning::MovingObstacle> reports);

  /// The number of tracks kept.
  [[nodiscard]] std::size_t size() const noexcept { return tracks_.size(); }

 private:
  /// One axis: position p and velocity v with covariance [[pp, pv], [pv, vv]].
  struct Axis {
    double p{0.0}, v{0.0};
    double pp{0.0}, pv{0.0}, vv{0.0};
  };
  struct Track {
    Axis x, y;
    double time{0.0};     ///< [s] of the last report.
    std::uint64_t id{0};  ///< the reports' id, or one the filter gave.
  };
  void predict(Axis& a, double dt) const noexcept;
  void correct(Axis& a, double p, double v) const noexcept;
  [[nodiscard]] Axis start(double p, double v) const noexcept;

  static constexpr std::uint64_t kOwnIds = std::uint64_t{1} << 63;

  TrackFilterParams params_;
  std::vector<Track> tracks_;
  double last_t_{0.0};
  /// The next id for a track of reports without one (far above a tracker's).
  std::uint64_t next_id_{kOwnIds};
  bool started_{false};
};

}  // namespace clfnav::system
