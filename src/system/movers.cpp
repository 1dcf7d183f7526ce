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
/// The longest part of @p sweep from @p c that keeps the swept disc @p gap
/// (its radius and the robot's footprint) plus 5 cm off the robot at @p robot:
/// the robot's own cell is never marked where the mover will be (its start
/// would be in collision, and no plan could leave).
Vec2 clipped_sweep(Vec2 c, Vec2 sweep, double gap, Vec2 robot) {
  const double keep = gap + 0.05;
  const auto clear = [&](double s) {
    const Vec2 d = s * sweep;
    const double len2 = d.squared_norm();
    const Vec2 rel = robot - c;
    const double u = len2 > 0.0 ? std::clamp((rel.x * d.x + rel.y * d.y) / len2, 0.0, 1.0) : 0.0;
    return (rel - u * d).norm() >= keep;
  };
  if (clear(1.0)) return sweep;
  if (!clear(0.0)) return {};
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 20; ++i) {
    const double mid = 0.5 * (lo + hi);
    (clear(mid) ? lo : hi) = mid;
  }
  return lo * sweep;
}

}  // namespace

SimulatedMovers::SimulatedMovers(const SimConfig& c, const TrueWorld& truth)
    : c_(c),
      movers_(worlds::make_movers(c.movers, free_space(truth, c.robot.footprint_radius),
                                  c.system.time_limit, Rng(c.seed).derive(0x6D6F76).seed())),
      rng_(Rng(c.seed).derive(0x747261)) {
  discs_.reserve(movers_.size());
  predicted_.reserve(movers_.size());
  in_contact_.assign(movers_.size(), false);
  tracks_.resize(movers_.size());
  for (std::size_t i = 0; i < movers_.size(); ++i) tracks_[i].radius = movers_[i].radius();
  tracked_.reserve(movers_.size());
  measures_.min_clearance = std::numeric_limits<double>::infinity();
}

const std::vector<map::Disc>& SimulatedMovers::discs(double t, Vec2 robot) {
  discs_.clear();
  predicted_.clear();
  for (const reactive::TrackedObject& o : track(t, robot)) {
    // Where the track says the mover is now, and where it goes next.
    const Vec2 now = o.position + (t - o.stamp) * o.velocity;
    predicted_.push_back({now, o.velocity, o.radius});
    discs_.push_back({now, o.radius,
                      clipped_sweep(now, c_.tracking.horizon * o.velocity,
                                    o.radius + c_.robot.footprint_radius, robot)});
  }
  return discs_;
}

const std::vector<reactive::TrackedObject>& SimulatedMovers::track(double t, Vec2 robot) {
  tracked_.clear();
  const TrackingParams& p = c_.tracking;
  const double seen = t - p.latency;
  for (const worlds::MoverPath& m : movers_) {
    reactive::TrackedObject o;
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
