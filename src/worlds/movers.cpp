#include <algorithm>
#include <cmath>

#include <clfnav/core/random.hpp>
#include <clfnav/worlds/movers.hpp>

namespace clfnav::worlds {

ValidationError MoverSpec::validate() const {
  const auto finite = [](Vec2 p) {
    return std::isfinite(p.x) && std::isfinite(p.y);
  };
  if (!(radius > 0.0 && radius <= 5.0))
    return "movers.radius = " + format_value(radius) + " m is invalid: must be in (0, 5]";
  if (!(speed >= 0.0 && speed <= 5.0))
    return "movers.speed = " + format_value(speed) + " m/s is invalid: must be in [0, 5]";
  if (!(start_time >= 0.0 && std::isfinite(start_time)))
    return "movers.start_time = " + format_value(start_time) + " s is invalid: must be >= 0";
  if (mode == MoverMode::kRandom) {
    if (count < 1 || count > 1000)
      return "movers.count = " + std::to_string(count) + " is invalid: must be in [1, 1000]";
    if (!finite(region_min) || !finite(region_max) || !(region_min.x < region_max.x) ||
        !(region_min.y < region_max.y))
      return "movers.region must be [x_min, y_min, x_max, y_max] with x_min < x_max and y_min < "
             "y_max";
    return std::nullopt;
  }
  if (waypoints.size() < 2)
    return "movers.waypoints: a " + std::string(choice_name(kMoverModeNames, mode)) +
           " mover needs at least 2 waypoints";
  for (const Vec2& p : waypoints) {
    if (!finite(p)) return "movers.waypoints must be finite";
  }
  return std::nullopt;
}

MoverPath::MoverPath(std::vector<Vec2> points, double radius, double speed, MoverMode mode,
                     double start_time)
    : radius_(radius), speed_(speed), mode_(mode), start_time_(start_time) {
  if (points.empty()) throw ParameterError("MoverPath: no points");
  // The polyline walked: closed for a loop, there and back for back and forth.
  if (mode == MoverMode::kLoop && points.size() > 1) points.push_back(points.front());
  if (mode == MoverMode::kBackAndForth && points.size() > 1) {
    for (std::size_t i = points.size() - 1; i-- > 0;) points.push_back(points[i]);
  }
  points_ = std::move(points);
  cumulative_.assign(points_.size(), 0.0);
  for (std::size_t i = 1; i < points_.size(); ++i)
    cumulative_[i] = cumulative_[i - 1] + (points_[i] - points_[i - 1]).norm();
}

double MoverPath::arc(double t) const noexcept {
  const double length = cumulative_.back();
  const double s = speed_ * std::max(0.0, t - start_time_);
  if (!(length > 0.0)) return 0.0;
  if (mode_ == MoverMode::kLoop || mode_ == MoverMode::kBackAndForth) return std::fmod(s, length);
  return std::min(s, length);
}

Vec2 MoverPath::at_arc(double s) const noexcept {
  const auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), s);
  if (it == cumulative_.end()) return points_.back();
  const auto i = static_cast<std::size_t>(it - cumulative_.begin());  // >= 1
  const double seg = cumulative_[i] - cumulative_[i - 1];
  const double u = seg > 0.0 ? (s - cumulative_[i - 1]) / seg : 0.0;
  return points_[i - 1] + u * (points_[i] - points_[i - 1]);
}

Vec2 MoverPath::position(double t) const noexcept {
  return at_arc(arc(t));
}

Vec2 MoverPath::velocity(double t) const noexcept {
  if (t < start_time_ || !(speed_ > 0.0) || points_.size() < 2) return {};
  const double s = arc(t);
  if ((mode_ == MoverMode::kOnce || mode_ == MoverMode::kRandom) && s >= cumulative_.back())
    return {};
  auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), s);
  if (it == cumulative_.end()) it = cumulative_.end() - 1;
  const auto i = std::max<std::size_t>(1, static_cast<std::size_t>(it - cumulative_.begin()));
  const Vec2 d = points_[i] - points_[i - 1];
  const double n = d.norm();
  return n > 0.0 ? (speed_ / n) * d : Vec2{};
}

namespace {

/// A random walker's points: free points of the region, joined by free
/// straight segments, at least @p length of them in all.
std::vector<Vec2> random_walk(const MoverSpec& s, const SegmentFree& free, double length,
                              Rng& rng) {
  const auto draw = [&] {
    return Vec2{rng.uniform(s.region_min.x, s.region_max.x),
                rng.uniform(s.region_min.y, s.region_max.y)};
  };
  std::vector<Vec2> points;
  for (int attempt = 0; attempt < 1000 && points.empty(); ++attempt) {
    const Vec2 p = draw();
    if (free(p, p, s.radius)) points.push_back(p);
  }
  if (points.empty())
    throw ParameterError("movers: no free point for a random walker of radius " +
                         format_value(s.radius) + " m in its region");
  double walked = 0.0;
  int misses = 0;
  while (walked < length && misses < 200) {
    const Vec2 p = draw();
    if (!free(points.back(), p, s.radius)) {
      ++misses;
      continue;
    }
    misses = 0;
    walked += (p - points.back()).norm();
    points.push_back(p);
  }
  return points;
}

}  // namespace

std::vector<MoverPath> make_movers(const std::vector<MoverSpec>& specs, const SegmentFree& free,
                                   double duration, std::uint64_t seed) {
  std::vector<MoverPath> movers;
  const Rng root(seed);
  std::uint64_t stream = 0;
  for (const MoverSpec& s : specs) {
    if (auto why = s.validate()) throw ParameterError(*why);
    if (s.mode != MoverMode::kRandom) {
      movers.emplace_back(s.waypoints, s.radius, s.speed, s.mode, s.start_time);
      continue;
    }
    for (std::size_t k = 0; k < s.count; ++k) {
      Rng rng = root.derive(++stream);
      const double length = s.speed * std::max(0.0, duration - s.start_time) + 1.0;
      movers.emplace_back(random_walk(s, free, length, rng), s.radius, s.speed, MoverMode::kRandom,
                          s.start_time);
    }
  }
  return movers;
}

}  // namespace clfnav::worlds
