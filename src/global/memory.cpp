#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <clfnav/core/fields.hpp>
#include <clfnav/global/memory.hpp>

namespace clfnav::global {

namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr double kElevationTolerance = 0.01;  // [m] smaller changes are not reported.
constexpr double kSlopeTolerance = 0.01;      // [1]

/// True when @p a and @p b differ by more than @p tol (NaN against a number differs).
bool differs(float a, float b, double tol) noexcept {
  const bool na = std::isnan(a);
  const bool nb = std::isnan(b);
  if (na || nb) return na != nb;
  return std::abs(static_cast<double>(a) - static_cast<double>(b)) > tol;
}

/// The integer k with |value - k| <= 1e-6, or throws naming @p what.
int integer_cells(double value, const char* what) {
  const double k = std::round(value);
  if (!(std::abs(value - k) <= 1e-6) || !(std::abs(k) < 1e9)) {
    throw std::invalid_argument(std::string("MapMemory: the local map's ") + what +
                                " is not aligned with the world grid (offset " +
                                std::to_string(value) + " cells)");
  }
  return static_cast<int>(k);
}

}  // namespace

MapMemory::MapMemory(const map::GridGeometry& world, int factor) : world_(world), factor_(factor) {
  throw_if_invalid(world.validate());
  if (factor < 1) {
    throw ParameterError(range_error("map_memory", "factor", factor, at_least(1)));
  }
  geometry_.resolution = world.resolution * factor;
  geometry_.origin = world.origin;
  geometry_.width = (world.width + factor - 1) / factor;
  geometry_.height = (world.height + factor - 1) / factor;
  const std::size_t n = geometry_.cell_count();
  knowledge_.assign(n, Knowledge::kUnseen);
  observed_.assign(n, Knowledge::kUnseen);
  elevation_.assign(n, kNaN);
  slope_.assign(n, kNaN);
  marked_.assign(n, 0);
}

int MapMemory::factor_for(const map::GridGeometry& world, double resolution) noexcept {
  const double r = resolution / world.resolution;
  if (!(r >= 1.5)) return 1;  // also NaN
  constexpr double kMax = 1 << 16;
  return static_cast<int>(std::round(std::min(r, kMax)));
}

std::size_t MapMemory::seen_count() const noexcept {
  return static_cast<std::size_t>(std::count_if(
      knowledge_.begin(), knowledge_.end(), [](Knowledge k) { return k != Knowledge::kUnseen; }));
}

void MapMemory::seed_from_prior(const map::GridMap& world) {
  const map::GridGeometry& g = world.geometry();
  if (knowledge_.empty() || g.width != world_.width || g.height != world_.height ||
      std::abs(g.resolution - world_.resolution) > 1e-9 * world_.resolution ||
      std::abs(g.origin.x - world_.origin.x) > 1e-6 * world_.resolution ||
      std::abs(g.origin.y - world_.origin.y) > 1e-6 * world_.resolution) {
    throw std::invalid_argument(
        "MapMemory::seed_from_prior: the prior's geometry differs from the "
        "world geometry of the memory");
  }
  const auto layer = [&](std::string_view name) {
    const auto id = world.find_layer(name);
    if (!id) {
      throw std::invalid_argument("MapMemory::seed_from_prior: the prior has no '" +
                                  std::string(name) + "' layer (run compute_derived_layers)");
    }
    return world.layer(*id);
  };
  const std::span<const float> cls = layer(map::layers::kClass);
  const std::span<const float> elev = layer(map::layers::kElevationSmoothed);
  const std::span<const float> slope = layer(map::layers::kSlope);
  for (int my = 0; my < geometry_.height; ++my) {
    for (int mx = 0; mx < geometry_.width; ++mx) {
      bool blocked = false;
      double sum = 0.0;
      int known = 0;
      float max_slope = kNaN;
      for (int y = my * factor_; y < std::min((my + 1) * factor_, g.height); ++y) {
        for (int x = mx * factor_; x < std::min((mx + 1) * factor_, g.width); ++x) {
          const std::size_t i = g.linear({x, y});
          const float c = cls[i];
          if (!(c >= 0.0f && c <= 5.0f) ||
              !map::is_walkable(static_cast<map::CellClass>(static_cast<int>(c)))) {
            blocked = true;
          }
          if (std::isfinite(elev[i])) {
            sum += elev[i];
            ++known;
          }
          if (std::isfinite(slope[i]) && !(slope[i] <= max_slope)) max_slope = slope[i];
        }
      }
      const std::size_t m = geometry_.linear({mx, my});
      observed_[m] = blocked ? Knowledge::kBlocked : Knowledge::kFree;
      knowledge_[m] = marked_[m] ? Knowledge::kBlocked : observed_[m];
      elevation_[m] = known > 0 ? static_cast<float>(sum / known) : kNaN;
      slope_[m] = max_slope;
    }
  }
}

std::vector<std::uint32_t> MapMemory::update(const map::LocalMap& local, double border) {
  const map::GridGeometry& lg = local.geometry();
  if (knowledge_.empty()) {
    throw std::invalid_argument("MapMemory::update: the memory has no cells");
  }
  if (local.empty() || local.classes().size() != lg.cell_count()) {
    throw std::invalid_argument("MapMemory::update: the local map is empty");
  }
  if (!(std::abs(lg.resolution - world_.resolution) <= 1e-9 * world_.resolution)) {
    throw std::invalid_argument("MapMemory::update: the local map's resolution " +
                                std::to_string(lg.resolution) + " differs from the world's " +
                                std::to_string(world_.resolution));
  }
  // Local cell (lx, ly) is world cell (lx + ox, ly + oy).
  const int ox = integer_cells((lg.origin.x - world_.origin.x) / world_.resolution, "origin.x");
  const int oy = integer_cells((lg.origin.y - world_.origin.y) / world_.resolution, "origin.y");
  const double b = std::isfinite(border) ? std::max(0.0, border) : 0.0;
  const int bc = static_cast<int>(std::ceil(b / world_.resolution - 1e-9));
  // World cells usable: [ox + bc, ox + lg.width - bc) x [oy + bc, oy + lg.height - bc),
  // clipped to the world.
  const int wx0 = std::max(ox + bc, 0);
  const int wx1 = std::min(ox + lg.width - bc, world_.width);
  const int wy0 = std::max(oy + bc, 0);
  const int wy1 = std::min(oy + lg.height - bc, world_.height);
  std::vector<std::uint32_t> changed;
  if (wx0 >= wx1 || wy0 >= wy1) return changed;
  // Memory cells whose (clipped) world cells all lie in that rectangle.
  const auto first_cell = [&](int w0) {
    return (w0 + factor_ - 1) / factor_;
  };
  const int mx0 = first_cell(wx0);
  const int my0 = first_cell(wy0);
  // Cell m is usable when min((m + 1) f, world size) <= w1.
  const auto last_cell = [&](int w1, int world_size, int mem_size) {
    if (w1 >= world_size) return mem_size;  // the partial last cell ends at the world's edge
    return w1 / factor_;
  };
  const int mx1 = last_cell(wx1, world_.width, geometry_.width);
  const int my1 = last_cell(wy1, world_.height, geometry_.height);
  const std::span<const map::CellClass> cls = local.classes();
  const std::span<const float> elev = local.elevation();
  const std::span<const float> slope = local.slope();
  for (int my = my0; my < my1; ++my) {
    for (int mx = mx0; mx < mx1; ++mx) {
      int observed = 0;
      bool blocked = false;
      double sum = 0.0;
      int known = 0;
      float max_slope = kNaN;
      for (int y = my * factor_; y < std::min((my + 1) * factor_, world_.height); ++y) {
        for (int x = mx * factor_; x < std::min((mx + 1) * factor_, world_.width); ++x) {
          const std::size_t i = lg.linear({x - ox, y - oy});
          const map::CellClass c = cls[i];
          if (c == map::CellClass::kShadow || c == map::CellClass::kOutside) continue;
          ++observed;
          if (!map::is_walkable(c)) blocked = true;
          if (std::isfinite(elev[i])) {
            sum += elev[i];
            ++known;
          }
          if (std::isfinite(slope[i]) && !(slope[i] <= max_slope)) max_slope = slope[i];
        }
      }
      if (observed == 0) continue;
      const std::size_t m = geometry_.linear({mx, my});
      const Knowledge obs = blocked ? Knowledge::kBlocked : Knowledge::kFree;
      const Knowledge k = marked_[m] ? Knowledge::kBlocked : obs;
      const float e = known > 0 ? static_cast<float>(sum / known) : kNaN;
      observed_[m] = obs;
      // Elevation and slope are only overwritten with the change they report,
      // so that the memory equals what the returned list says changed.
      if (k != knowledge_[m] || differs(e, elevation_[m], kElevationTolerance) ||
          differs(max_slope, slope_[m], kSlopeTolerance)) {
        knowledge_[m] = k;
        elevation_[m] = e;
        slope_[m] = max_slope;
        changed.push_back(static_cast<std::uint32_t>(m));
      }
    }
  }
  return changed;  // row-major loops: increasing
}

std::vector<std::uint32_t> MapMemory::mark_blocked(Vec2 center, double radius) {
  std::vector<std::uint32_t> changed;
  if (knowledge_.empty() || !std::isfinite(center.x) || !std::isfinite(center.y) ||
      !(radius >= 0.0) || !std::isfinite(radius)) {
    return changed;
  }
  const double res = geometry_.resolution;
  const auto range = [&](double c, double o, int size) {
    const double lo = std::ceil((c - radius - o) / res - 0.5);
    const double hi = std::floor((c + radius - o) / res - 0.5);
    return std::pair<int, int>{static_cast<int>(std::clamp(lo, 0.0, static_cast<double>(size))),
                               static_cast<int>(std::clamp(hi, -1.0, size - 1.0))};
  };
  const auto [x0, x1] = range(center.x, geometry_.origin.x, geometry_.width);
  const auto [y0, y1] = range(center.y, geometry_.origin.y, geometry_.height);
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const Vec2 c = geometry_.center({x, y});
      if (std::hypot(c.x - center.x, c.y - center.y) > radius) continue;
      const std::size_t m = geometry_.linear({x, y});
      marked_[m] = 1;
      if (knowledge_[m] != Knowledge::kBlocked) {
        knowledge_[m] = Knowledge::kBlocked;
        changed.push_back(static_cast<std::uint32_t>(m));
      }
    }
  }
  return changed;
}

std::vector<std::uint32_t> MapMemory::clear_marks() {
  std::vector<std::uint32_t> changed;
  for (std::size_t m = 0; m < marked_.size(); ++m) {
    if (!marked_[m]) continue;
    marked_[m] = 0;
    if (knowledge_[m] != observed_[m]) {
      knowledge_[m] = observed_[m];
      changed.push_back(static_cast<std::uint32_t>(m));
    }
  }
  return changed;
}

}  // namespace clfnav::global
