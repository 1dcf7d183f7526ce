#include <cmath>

#include <clfnav/map/clearance_grid.hpp>

namespace clfnav::map {

ClearanceGrid::ClearanceGrid(const LocalMap& local)
    : geometry_(local.geometry()), clearance_(local.clearance().begin(), local.clearance().end()) {}

std::optional<ClearanceSample> ClearanceGrid::sample(Vec2 p_W) const noexcept {
  const auto c = geometry_.cell_at(p_W);
  if (!c || clearance_.size() != geometry_.cell_count()) return std::nullopt;
  const auto value = [this](int x, int y) {
    return static_cast<double>(clearance_[geometry_.linear({x, y})]);
  };
  // One axis: central difference, one-sided at the border (a one-cell-wide
  // grid has no gradient along that axis).
  const auto derivative = [&](int lo, int hi, double at_lo, double at_hi) {
    return hi > lo ? (at_hi - at_lo) / ((hi - lo) * geometry_.resolution) : 0.0;
  };
  const int x0 = std::max(0, c->x - 1);
  const int x1 = std::min(geometry_.width - 1, c->x + 1);
  const int y0 = std::max(0, c->y - 1);
  const int y1 = std::min(geometry_.height - 1, c->y + 1);
  ClearanceSample s;
  s.clearance = value(c->x, c->y);
  const double xl = value(x0, c->y), xh = value(x1, c->y);
  const double yl = value(c->x, y0), yh = value(c->x, y1);
  if (!std::isfinite(s.clearance) || !std::isfinite(xl) || !std::isfinite(xh) ||
      !std::isfinite(yl) || !std::isfinite(yh))
    return std::nullopt;
  s.gradient = {derivative(x0, x1, xl, xh), derivative(y0, y1, yl, yh)};
  return s;
}

}  // namespace clfnav::map
