#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <tuple>

#include <clfnav/system/track_filter.hpp>

namespace clfnav::system {

TrackFilter::TrackFilter(const TrackFilterParams& params) : params_(params) {
  throw_if_invalid(params_.validate());
}

void TrackFilter::predict(Axis& a, double dt) const noexcept {
  // x' = F x with F = [[1, dt], [0, 1]]; P' = F P F^T + Q, Q of a white
  // acceleration of variance q held over the step: q [[dt^4/4, dt^3/2],
  // [dt^3/2, dt^2]] (Bar-Shalom et al., eq. 6.3.3-4).
  const double q = params_.acceleration_noise * params_.acceleration_noise;
  a.p += dt * a.v;
  const double pp = a.pp + 2.0 * dt * a.pv + dt * dt * a.vv;
  const double pv = a.pv + dt * a.vv;
  a.pp = pp + q * dt * dt * dt * dt / 4.0;
  a.pv = pv + q * dt * dt * dt / 2.0;
  a.vv += q * dt * dt;
}

void TrackFilter::correct(Axis& a, double p, double v) const noexcept {
  // H = I, R = diag(rp, rv): K = P (P + R)^-1, x += K (z - x), P = (I - K) P.
  const double rp = params_.position_noise * params_.position_noise;
  const double rv = params_.velocity_noise * params_.velocity_noise;
  const double s_pp = a.pp + rp;
  const double s_vv = a.vv + rv;
  const double det = s_pp * s_vv - a.pv * a.pv;
  // S^-1 = [[s_vv, -pv], [-pv, s_pp]] / det; K = P S^-1 (P symmetric).
  const double k_pp = (a.pp * s_vv - a.pv * a.pv) / det;
  const double k_pv = (a.pv * s_pp - a.pp * a.pv) / det;
  const double k_vp = (a.pv * s_vv - a.vv * a.pv) / det;
  const double k_vv = (a.vv * s_pp - a.pv * a.pv) / det;
  const double ep = p - a.p;
  const double ev = v - a.v;
  a.p += k_pp * ep + k_pv * ev;
  a.v += k_vp * ep + k_vv * ev;
  const double pp = (1.0 - k_pp) * a.pp - k_pv * a.pv;
  const double pv = (1.0 - k_pp) * a.pv - k_pv * a.vv;
  const double vv = -k_vp * a.pv + (1.0 - k_vv) * a.vv;
  a.pp = pp;
  a.pv = pv;
  a.vv = vv;
}

TrackFilter::Axis TrackFilter::start(double p, double v) const noexcept {
  return {p, v, params_.position_noise * params_.position_noise, 0.0,
          params_.velocity_noise * params_.velocity_noise};
}

std::vector<planning::MovingObstacle> TrackFilter::update(
    double t, std::span<const planning::MovingObstacle> reports) {
  if (!std::isfinite(t) || (started_ && t < last_t_))
    throw std::invalid_argument("TrackFilter::update: time " + std::to_string(t) +
                                " is not finite or before the last update's");
  for (const planning::MovingObstacle& r : reports) {
    if (!r.position.is_finite() || !r.velocity.is_finite() || !std::isfinite(r.radius))
      throw std::invalid_argument("TrackFilter::update: a report is not finite");
  }
  std::vector<planning::MovingObstacle> out(reports.begin(), reports.end());
  started_ = true;
  last_t_ = t;
  if (!params_.enabled) return out;
  // Drop the tracks not reported for max_age, predict the others to t.
  std::erase_if(tracks_, [&](const Track& k) { return t - k.time > params_.max_age; });
  std::vector<Track> predicted = tracks_;
  for (Track& k : predicted) {
    predict(k.x, t - k.time);
    predict(k.y, t - k.time);
  }
  constexpr std::size_t kNone = std::numeric_limits<std::size_t>::max();
  std::vector<bool> track_used(predicted.size(), false);
  std::vector<std::size_t> track_of(reports.size(), kNone);
  // Reports with an id: the track of that id.
  for (std::size_t j = 0; j < reports.size(); ++j) {
    if (reports[j].id == 0) continue;
    for (std::size_t i = 0; i < predicted.size(); ++i) {
      if (predicted[i].id != reports[j].id || track_used[i]) continue;
      track_used[i] = true;
      track_of[j] = i;
      break;
    }
  }
  // The others: greedy nearest neighbour, the closest (track, report) pair
  // first, among the tracks the filter gave an id to.
  std::vector<std::tuple<double, std::size_t, std::size_t>> pairs;
  for (std::size_t i = 0; i < predicted.size(); ++i) {
    if (track_used[i] || predicted[i].id < kOwnIds) continue;
    for (std::size_t j = 0; j < reports.size(); ++j) {
      if (reports[j].id != 0) continue;
      const double d = (Vec2{predicted[i].x.p, predicted[i].y.p} - reports[j].position).norm();
      if (d <= params_.gate) pairs.emplace_back(d, i, j);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  for (const auto& [d, i, j] : pairs) {
    if (track_used[i] || track_of[j] != kNone) continue;
    track_used[i] = true;
    track_of[j] = i;
  }
  std::vector<Track> next;
  next.reserve(reports.size() + predicted.size());
  for (std::size_t j = 0; j < reports.size(); ++j) {
    const planning::MovingObstacle& r = reports[j];
    Track k;
    if (track_of[j] != kNone) {
      k = predicted[track_of[j]];
      correct(k.x, r.position.x, r.velocity.x);
      correct(k.y, r.position.y, r.velocity.y);
    } else {
      k.x = start(r.position.x, r.velocity.x);
      k.y = start(r.position.y, r.velocity.y);
      // An id already given to a track now (two reports of one id) is not
      // reused: the planner tells obstacles apart by it.
      const bool taken = r.id != 0 && std::any_of(next.begin(), next.end(),
                                                  [&](const Track& o) { return o.id == r.id; });
      k.id = r.id != 0 && !taken ? r.id : next_id_++;
    }
    k.time = t;
    out[j].position = {k.x.p, k.y.p};
    out[j].velocity = {k.x.v, k.y.v};
    out[j].id = k.id;
    next.push_back(k);
  }
  // Unreported tracks wait (unpredicted) until max_age.
  for (std::size_t i = 0; i < tracks_.size(); ++i)
    if (!track_used[i]) next.push_back(tracks_[i]);
  tracks_ = std::move(next);
  return out;
}

}  // namespace clfnav::system
