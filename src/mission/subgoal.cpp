#include <algorithm>
#include <cmath>
#include <limits>

#include <clfnav/core/angle.hpp>
#include <clfnav/map/segment.hpp>
#include <clfnav/mission/subgoal.hpp>

namespace clfnav::mission {

ValidationError SubgoalParams::validate() const {
  return validate_fields(*this);
}

bool segment_free(const map::LocalMap& local, Vec2 a, Vec2 b, double footprint) noexcept {
  const map::GridGeometry& g = local.geometry();
  const double h = 0.5 * g.resolution;
  const double len = (b - a).norm();
  const int n = std::max(1, static_cast<int>(std::ceil(len / h)));
  // Every sample k / n must pass LocalMap::is_free. That holds outright
  // where the cell's clearance exceeds sure = footprint + a cell diagonal
  // (is_free's one-look-up bound); elsewhere it is asked exactly. The
  // clearance is the exact distance between cell centres, so it is
  // 1-Lipschitz over them: a sample s metres from one with clearance C has
  // at least C - s - diagonal, and the samples that surely pass are skipped
  // (the result is the same as testing each). Both ends must lie in the map;
  // the rectangle holds the rest.
  if (!g.contains(a) || !g.contains(b)) return false;
  const double diagonal = std::sqrt(2.0) * g.resolution;
  const double sure = footprint + diagonal + 1e-6;
  const double spacing = len / n;
  for (int k = 0; k <= n;) {
    const Vec2 q = a + (static_cast<double>(k) / n) * (b - a);
    const double c = static_cast<double>(local.clearance_at(q));
    if (!(c > sure)) {
      if (!local.is_free(q, footprint)) return false;
      ++k;
      continue;
    }
    // Samples strictly closer than c - sure - diagonal pass (less 1e-6 m
    // for the float clearances): the next one to test is ceil(reach / spacing)
    // samples on.
    const double reach = c - sure - diagonal - 1e-6;
    k += reach > spacing ? static_cast<int>(std::min(std::ceil(reach / spacing), 1e6)) : 1;
  }
  return true;
}

namespace {

double candidate_cost(const map::LocalMap& local, Vec2 from, Vec2 at, Vec2 final_goal,
                      const SubgoalParams& p) {
  return (at - from).norm() + p.k_traversability * map::segment_traversability(local, from, at) +
         (final_goal - at).norm();
}

}  // namespace

std::optional<double> arc_radius(const map::GridGeometry& g, double clearance,
                                 const SubgoalParams& params) {
  const double half_side = 0.5 * std::min(g.size_x(), g.size_y());
  const double radius = std::min(params.radius, half_side - clearance - g.resolution);
  if (!(radius > 0.0)) return std::nullopt;
  return radius;
}

std::vector<Candidate> arc_candidates(Vec2 p, Vec2 final_goal, double radius,
                                      const SubgoalParams& params) {
  const Vec2 d = final_goal - p;
  const double heading = std::atan2(d.y, d.x);
  const int n = static_cast<int>(std::floor(params.half_view / params.step));
  std::vector<Candidate> out;
  out.reserve(static_cast<std::size_t>(2 * n + 1));
  for (int k = -n; k <= n; ++k) {
    Candidate c;
    c.bearing = wrap_angle(heading + k * params.step);
    c.position = p + radius * Vec2{std::cos(c.bearing), std::sin(c.bearing)};
    out.push_back(c);
  }
  return out;
}

std::optional<Subgoal> find_subgoal(const map::LocalMap& local, const Pose2& robot, Vec2 final_goal,
                                    double footprint, const SubgoalParams& params,
                                    std::optional<Vec2> previous) {
  const map::GridGeometry& g = local.geometry();
  const Vec2 p = robot.position();
  const double clearance = footprint + params.margin;
  if (g.contains(final_goal)) {
    // The final goal is in view: it is the goal (the planner judges it).
    return Subgoal{final_goal, true, {}};
  }
  const auto arc = arc_radius(g, clearance, params);
  if (!arc) return std::nullopt;
  const double radius = *arc;
  Subgoal out{{}, false, arc_candidates(p, final_goal, radius, params)};
  const Candidate* best = nullptr;
  for (Candidate& c : out.candidates) {
    c.usable =
        local.is_free(c.position, clearance) && segment_free(local, p, c.position, footprint);
    if (c.usable) c.cost = candidate_cost(local, p, c.position, final_goal, params);
  }
  for (const Candidate& c : out.candidates) {
    if (c.usable && (best == nullptr || c.cost < best->cost)) best = &c;
  }
  if (best == nullptr) return std::nullopt;
  out.goal = best->position;
  if (previous && local.is_free(*previous, clearance) &&
      segment_free(local, p, *previous, footprint) && (*previous - p).norm() > 0.5 * radius) {
    // Hysteresis: stay with the previous branch unless clearly worse.
    const double kept = candidate_cost(local, p, *previous, final_goal, params);
    if (kept <= best->cost + params.hysteresis) out.goal = *previous;
  }
  return out;
}

}  // namespace clfnav::mission
