#include <clfnav/map/segment.hpp>

namespace clfnav::map {

double segment_traversability(const LocalMap& local, Vec2 a, Vec2 b, double& integrand) noexcept {
  const GridGeometry& g = local.geometry();
  const std::span<const float> cost = local.cost();
  // Walk in cell units: one division per segment, not two per point.
  const double inv = 1.0 / g.resolution;
  const double ax = (a.x - g.origin.x) * inv;
  const double ay = (a.y - g.origin.y) * inv;
  const auto at = [&](double gx, double gy) {
    // As GridGeometry::cell_of: a point within 1e-9 of a cell boundary is on it.
    const double fx = std::floor(gx + 1e-9);
    const double fy = std::floor(gy + 1e-9);
    if (!(fx >= 0.0 && fy >= 0.0 && fx < g.width && fy < g.height)) return 0.0;
    const float c = cost[static_cast<std::size_t>(fy) * static_cast<std::size_t>(g.width) +
                         static_cast<std::size_t>(fx)];
    return std::isfinite(c) ? static_cast<double>(c) : 0.0;
  };
  if (std::isnan(integrand)) integrand = at(ax, ay);
  const double len = (b - a).norm();
  if (!(len > 0.0)) return 0.0;
  const int n = std::max(1, static_cast<int>(std::ceil(len / g.resolution)));
  const double step_x = (b.x - a.x) * inv / n;
  const double step_y = (b.y - a.y) * inv / n;
  double total = 0.0;
  double previous = integrand;
  for (int k = 1; k <= n; ++k) {
    const double current = at(ax + k * step_x, ay + k * step_y);
    total += previous + current;
    previous = current;
  }
  integrand = previous;
  return 0.5 * total * len / n;
}

double segment_traversability(const LocalMap& local, Vec2 a, Vec2 b) noexcept {
  double integrand = std::numeric_limits<double>::quiet_NaN();
  return segment_traversability(local, a, b, integrand);
}

double traversability_integral(const LocalMap& local, std::span<const Pose2> samples) noexcept {
  double total = 0.0;
  double integrand = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t i = 1; i < samples.size(); ++i) {
    total +=
        segment_traversability(local, samples[i - 1].position(), samples[i].position(), integrand);
  }
  return total;
}

}  // namespace clfnav::map
