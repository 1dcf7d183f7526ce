#include <algorithm>
#include <cmath>
#include <numeric>
#include <optional>

#include <clfnav/core/angle.hpp>
#include <clfnav/mission/intersections.hpp>
#include <clfnav/mission/subgoal.hpp>

namespace clfnav::mission {

ValidationError BranchParams::validate() const {
  return validate_fields(*this);
}

std::vector<std::size_t> single_linkage(const std::vector<Vec2>& points, double link_distance) {
  // Union-find over every pair within the cut: the connected components are
  // exactly the clusters of single-linkage agglomeration stopped at the cut.
  const std::size_t n = points.size();
  std::vector<std::size_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  const auto find = [&parent](std::size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  const double cut2 = link_distance * link_distance;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      if ((points[i] - points[j]).squared_norm() <= cut2) parent[find(i)] = find(j);
    }
  }
  std::vector<std::size_t> label(n);
  std::vector<std::size_t> root_label(n, n);
  std::size_t next = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t r = find(i);
    if (root_label[r] == n) root_label[r] = next++;
    label[i] = root_label[r];
  }
  return label;
}

std::vector<Branch> detect_branches(const map::LocalMap& local, Vec2 center, double footprint,
                                    const BranchParams& params) {
  const map::GridGeometry& g = local.geometry();
  const double clearance = footprint + params.margin;
  const double half_side = 0.5 * std::min(g.size_x(), g.size_y());
  const double radius = std::min(params.radius, half_side - clearance - g.resolution);
  std::vector<Vec2> free;
  std::vector<double> bearings;
  if (!(radius > 0.0)) return {};
  const int n = static_cast<int>(std::floor(kTwoPi / params.step));
  for (int k = 0; k < n; ++k) {
    const double b = wrap_angle(-kPi + (k + 0.5) * kTwoPi / n);
    const Vec2 p = center + radius * Vec2{std::cos(b), std::sin(b)};
    if (local.is_free(p, clearance) && segment_free(local, center, p, footprint)) {
      free.push_back(p);
      bearings.push_back(b);
    }
  }
  const std::vector<std::size_t> label = single_linkage(free, params.link_distance);
  const std::size_t clusters =
      label.empty() ? 0 : *std::max_element(label.begin(), label.end()) + 1;
  std::vector<Branch> branches;
  for (std::size_t c = 0; c < clusters; ++c) {
    // Members in ring order, starting after the largest angular gap so that a
    // cluster crossing the -pi/pi seam stays contiguous.
    std::vector<std::size_t> members;
    for (std::size_t i = 0; i < free.size(); ++i) {
      if (label[i] == c) members.push_back(i);
    }
    std::size_t start = 0;
    double widest_gap = -1.0;
    for (std::size_t k = 0; k < members.size(); ++k) {
      const double a = bearings[members[k]];
      const double b = bearings[members[(k + 1) % members.size()]];
      const double gap = k + 1 < members.size() ? b - a : b + kTwoPi - a;
      if (gap > widest_gap) {
        widest_gap = gap;
        start = (k + 1) % members.size();
      }
    }
    std::rotate(members.begin(), members.begin() + static_cast<std::ptrdiff_t>(start),
                members.end());
    Branch br;
    br.size = members.size();
    // The arc from the first to the last member (a chord would shrink to
    // nothing for a cluster that covers most of the ring).
    br.extent = members.size() > 1 ? kTwoPi - widest_gap : 0.0;
    br.width = radius * br.extent;
    br.open = free.size() == static_cast<std::size_t>(n);
    br.representative = free[members[members.size() / 2]];
    br.bearing = bearings[members[members.size() / 2]];
    if (br.width >= params.min_width) branches.push_back(br);
  }
  std::sort(branches.begin(), branches.end(),
            [](const Branch& a, const Branch& b) { return a.bearing < b.bearing; });
  return branches;
}

std::optional<Branch> choose_turn(const std::vector<Branch>& branches, double heading,
                                  TurnSide side, const BranchParams& params) {
  if (branches.empty()) return std::nullopt;
  // The way back: closest to heading + pi.
  std::size_t back = 0;
  double back_error = kTwoPi;
  for (std::size_t i = 0; i < branches.size(); ++i) {
    const double e = std::abs(angle_difference(branches[i].bearing, heading + kPi));
    if (e < back_error) {
      back_error = e;
      back = i;
    }
  }
  std::optional<Branch> best;
  double best_score = -kTwoPi;
  for (std::size_t i = 0; i < branches.size(); ++i) {
    if (i == back && branches.size() > 1) continue;
    double rel = angle_difference(branches[i].bearing, heading);
    if (side == TurnSide::kRight) rel = -rel;
    if (rel < -params.turn_window_back || rel > params.turn_window_ahead) continue;
    if (rel > best_score) {
      best_score = rel;
      best = branches[i];
    }
  }
  return best;
}

}  // namespace clfnav::mission
