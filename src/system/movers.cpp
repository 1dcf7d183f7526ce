#include <algorithm>
#include <cmath>
#include <limits>

#include <clfnav/system/movers.hpp>

namespace clfnav::system {

namespace {
/// A disc of radius r may walk a -> b in the true world: every 0.1 m of the
/// segment has at least r of clearance.
worlds::SegmentFree free_space(const TrueWorld& truth, double footprint) {
  return [&truth, footprint](Vec2 a, Vec2 b, double r) {
    const double length = (b - a).norm();
    const int n = std::max(1, static_cast<int>(std::ceil(length / 0.1)));
    for (int i = 0; i <= n; ++i) {
      const Vec2 p = a + (static_cast<double>(i) / n) * (b - a);
      // TrueWorld's clearance is less the robot's footprint.
      if (!(truth.clearance(p, r + 0.5) + footprint >= r)) return false;
    }
    return true;
  };
}
}  // namespace

SimulatedMovers::SimulatedMovers(const SimConfig& c, const TrueWorld& truth)
    : c_(c),
      movers_(worlds::make_movers(c.movers, free_space(truth, c.robot.footprint_radius),
                                  c.system.time_limit, Rng(c.seed).derive(0x6D6F76).seed())),
      rng_(Rng(c.seed).derive(0x747261)) {
  predicted_.reserve(movers_.size());
  in_contact_.assign(movers_.size(), false);
  tracks_.resize(movers_.size());
  for (std::size_t i = 0; i < movers_.size(); ++i) tracks_[i].radius = movers_[i].radius();
  tracked_.reserve(movers_.size());
  measures_.min_clearance = std::numeric_limits<double>::infinity();
}

const std::vector<planning::MovingObstacle>& SimulatedMovers::observe(double t, Vec2 robot) {
  predicted_.clear();
  for (const reactive::TrackedObject& o : track(t, robot)) {
    // Where the track says the mover is now, and where it goes next.
    predicted_.push_back({o.position + (t - o.stamp) * o.velocity, o.velocity, o.radius, o.id});
  }
  return predicted_;
}

const std::vector<reactive::TrackedObject>& SimulatedMovers::track(double t, Vec2 robot) {
  tracked_.clear();
  const TrackingParams& p = c_.tracking;
  const double seen = t - p.latency;
  for (std::size_t i = 0; i < movers_.size(); ++i) {
    const worlds::MoverPath& m = movers_[i];
    reactive::TrackedObject o;
    o.id = i + 1;
    o.position = m.position(seen);
    o.velocity = m.velocity(seen);
    o.radius = m.radius();
    o.stamp = seen;
    if ((o.position - robot).norm() > p.range) continue;
    o.position =
        o.position + Vec2{rng_.normal(0.0, p.position_noise), rng_.normal(0.0, p.position_noise)};
    o.velocity =
        o.velocity + Vec2{rng_.normal(0.0, p.velocity_noise), rng_.normal(0.0, p.velocity_noise)};
    tracked_.push_back(o);
  }
  std::sort(tracked_.begin(), tracked_.end(), [robot](const auto& a, const auto& b) {
    return (a.position - robot).squared_norm() < (b.position - robot).squared_norm();
  });
  if (tracked_.size() > reactive::kMaxTrackedObjects) tracked_.resize(reactive::kMaxTrackedObjects);
  return tracked_;
}

void SimulatedMovers::measure(double t, Vec2 p) {
  for (std::size_t i = 0; i < movers_.size(); ++i) {
    const double gap =
        (movers_[i].position(t) - p).norm() - movers_[i].radius() - c_.robot.footprint_radius;
    measures_.min_clearance = std::min(measures_.min_clearance, gap);
    const bool contact = gap < 0.0;
    if (contact && !in_contact_[i]) ++measures_.contacts;
    in_contact_[i] = contact;
  }
}

void SimulatedMovers::sample(double t) {
  for (std::size_t i = 0; i < movers_.size(); ++i)
    tracks_[i].positions.push_back(movers_[i].position(t));
}

}  // namespace clfnav::system
