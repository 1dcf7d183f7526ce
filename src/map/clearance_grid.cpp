#include <algorithm>
#include <cmath>

#include <clfnav/map/clearance_grid.hpp>

namespace clfnav::map {

ClearanceGrid::ClearanceGrid(const LocalMap& local)
    : geometry_(local.geometry()), clearance_(local.clearance().begin(), local.clearance().end()) {}

std::optional<ClearanceSample> ClearanceGrid::sample(Vec2 p_W) const noexcept {
  if (!geometry_.cell_at(p_W) || clearance_.size() != geometry_.cell_count()) return std::nullopt;
  // Bilinear between the four cell centres around p_W (clamped to the border
  // cells, where the field is flat along the border's normal).
  const double res = geometry_.resolution;
  const double fx = (p_W.x - geometry_.origin.x) / res - 0.5;
  const double fy = (p_W.y - geometry_.origin.y) / res - 0.5;
  const auto lower = [](double f, int n) {
    return std::clamp(static_cast<int>(std::floor(f)), 0, std::max(0, n - 2));
  };
  const int x0 = lower(fx, geometry_.width);
  const int y0 = lower(fy, geometry_.height);
  const int x1 = std::min(x0 + 1, geometry_.width - 1);
  const int y1 = std::min(y0 + 1, geometry_.height - 1);
  const double tx = x1 > x0 ? std::clamp(fx - x0, 0.0, 1.0) : 0.0;
  const double ty = y1 > y0 ? std::clamp(fy - y0, 0.0, 1.0) : 0.0;
  const auto value = [this](int x, int y) {
    return static_cast<double>(clearance_[geometry_.linear({x, y})]);
  };
  const double v00 = value(x0, y0), v10 = value(x1, y0);
  const double v01 = value(x0, y1), v11 = value(x1, y1);
  if (!std::isfinite(v00) || !std::isfinite(v10) || !std::isfinite(v01) || !std::isfinite(v11))
    return std::nullopt;
  ClearanceSample s;
  s.clearance = (1.0 - ty) * ((1.0 - tx) * v00 + tx * v10) + ty * ((1.0 - tx) * v01 + tx * v11);
  s.gradient = {x1 > x0 ? ((1.0 - ty) * (v10 - v00) + ty * (v11 - v01)) / res : 0.0,
                y1 > y0 ? ((1.0 - tx) * (v01 - v00) + tx * (v11 - v10)) / res : 0.0};
  return s;
}

}  // namespace clfnav::map
