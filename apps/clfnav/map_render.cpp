#include "clfnav/map_render.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include <clfnav/core/angle.hpp>
#include <clfnav/map/terrain.hpp>

namespace clfnav::app {

namespace {

/// Every layer and its name, in the order of all_map_layers().
constexpr std::pair<MapLayer, std::string_view> kLayerNames[] = {
    {MapLayer::kElevation, "elevation"}, {MapLayer::kSlope, "slope"},
    {MapLayer::kObstacle, "obstacle"},   {MapLayer::kClearance, "clearance"},
    {MapLayer::kCost, "cost"},
};

}  // namespace

std::string_view to_string(MapLayer layer) noexcept {
  for (const auto& [l, name] : kLayerNames) {
    if (l == layer) return name;
  }
  return "unknown";
}

const std::vector<MapLayer>& all_map_layers() {
  static const std::vector<MapLayer> kAll = [] {
    std::vector<MapLayer> all;
    for (const auto& [l, name] : kLayerNames) all.push_back(l);
    return all;
  }();
  return kAll;
}

namespace {

viz::Color class_color(map::CellClass c) {
  switch (c) {
    case map::CellClass::kFree:
      return {1.0, 1.0, 1.0};
    case map::CellClass::kUnknown:
      return {0.98, 0.92, 0.62};
    case map::CellClass::kObstacle:
      return {0.12, 0.12, 0.12};
    case map::CellClass::kHole:
      return {0.60, 0.10, 0.10};
    case map::CellClass::kShadow:
      return {0.55, 0.45, 0.80};
    case map::CellClass::kOutside:
      return {0.70, 0.70, 0.70};
  }
  return {1.0, 0.0, 1.0};
}

/// Low and high percentiles (2 % and 98 %) of the finite values.
std::pair<double, double> value_range(std::span<const float> values, bool from_zero) {
  std::vector<float> finite;
  for (float v : values) {
    if (std::isfinite(v)) finite.push_back(v);
  }
  if (finite.empty()) return {0.0, 1.0};
  std::sort(finite.begin(), finite.end());
  const auto pick = [&](double q) {
    return static_cast<double>(
        finite[static_cast<std::size_t>(q * static_cast<double>(finite.size() - 1))]);
  };
  double lo = from_zero ? 0.0 : pick(0.0);
  double hi = pick(from_zero ? 0.98 : 1.0);
  if (!(hi > lo)) hi = lo + 1.0;
  return {lo, hi};
}

}  // namespace

namespace {
constexpr double kBar = 80.0;  ///< [px] right of the map: colour bar or class legend.
}  // namespace

viz::Bounds map_extent(const map::GridMap& m) noexcept {
  const map::GridGeometry& g = m.geometry();
  return {g.origin.x, g.origin.x + g.size_x(), g.origin.y, g.origin.y + g.size_y()};
}

viz::Bounds map_view(const map::GridMap& m, std::span<const Vec2> points, double pad) {
  const map::GridGeometry& g = m.geometry();
  const auto classes = m.layer(m.layer_id(map::layers::kClass));
  int lo_x = g.width, hi_x = -1, lo_y = g.height, hi_y = -1;
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const auto c = static_cast<map::CellClass>(static_cast<int>(classes[g.linear({x, y})]));
      if (c != map::CellClass::kFree && c != map::CellClass::kObstacle) continue;
      lo_x = std::min(lo_x, x);
      hi_x = std::max(hi_x, x);
      lo_y = std::min(lo_y, y);
      hi_y = std::max(hi_y, y);
    }
  }
  const viz::Bounds all = map_extent(m);
  std::vector<Vec2> corners(points.begin(), points.end());
  if (hi_x >= 0) {
    corners.push_back(g.center({lo_x, lo_y}));
    corners.push_back(g.center({hi_x, hi_y}));
  }
  if (corners.empty()) return all;
  const viz::Bounds b = viz::Bounds::around(corners).padded(pad + g.resolution);
  return {std::max(b.x_min, all.x_min), std::min(b.x_max, all.x_max), std::max(b.y_min, all.y_min),
          std::min(b.y_max, all.y_max)};
}

std::vector<Vec2> circle_points(Vec2 c, double r) {
  std::vector<Vec2> points;
  constexpr int kSides = 32;
  for (int i = 0; i < kSides; ++i) {
    const double a = 2.0 * kPi * static_cast<double>(i) / kSides;
    points.push_back(c + Vec2{r * std::cos(a), r * std::sin(a)});
  }
  return points;
}

viz::Axes map_axes(viz::Canvas& canvas, viz::PixelRect rect, const map::GridMap& m,
                   const std::string& title, std::optional<viz::Bounds> view) {
  viz::PixelRect plot = rect;
  plot.width -= kBar;
  return canvas.axes(plot, view ? *view : map_extent(m), {.equal_aspect = true, .title = title});
}

viz::Axes draw_map_layer(viz::Canvas& canvas, viz::PixelRect rect, const map::GridMap& m,
                         MapLayer layer, const std::string& title, double grid_spacing,
                         std::optional<viz::Bounds> view) {
  const map::GridGeometry& g = m.geometry();
  const viz::Bounds extent = map_extent(m);
  viz::Axes axes = map_axes(canvas, rect, m, title, view);
  const viz::PixelRect bar{rect.left + rect.width - kBar + 6.0, rect.top + 30.0, kBar - 10.0,
                           rect.height - 80.0};
  if (layer == MapLayer::kObstacle) {
    const auto classes = m.layer(m.layer_id(map::layers::kClass));
    viz::ColorRaster raster{g.width, g.height, {}};
    raster.pixels.reserve(classes.size());
    for (float v : classes)
      raster.pixels.push_back(class_color(static_cast<map::CellClass>(static_cast<int>(v))));
    axes.image(raster, extent);
    double y = bar.top + 10.0;
    for (auto c : {map::CellClass::kFree, map::CellClass::kUnknown, map::CellClass::kObstacle,
                   map::CellClass::kHole, map::CellClass::kShadow, map::CellClass::kOutside}) {
      canvas.swatch({bar.left, y - 9.0, 12.0, 12.0}, class_color(c));
      canvas.text(bar.left + 17.0, y + 1.0, std::string(map::to_string(c)), 11.0);
      y += 20.0;
    }
  } else {
    const std::string_view name = layer == MapLayer::kElevation   ? map::layers::kElevation
                                  : layer == MapLayer::kSlope     ? map::layers::kSlope
                                  : layer == MapLayer::kClearance ? map::layers::kClearance
                                                                  : map::layers::kCost;
    // Cost and slope are drawn on walkable cells only; blocked cells take the
    // "unknown" grey so that their placeholder values do not set the scale.
    std::vector<float> values(m.layer(m.layer_id(name)).begin(), m.layer(m.layer_id(name)).end());
    if (layer == MapLayer::kCost || layer == MapLayer::kSlope) {
      const auto classes = m.layer(m.layer_id(map::layers::kClass));
      for (std::size_t i = 0; i < values.size(); ++i) {
        if (!map::is_walkable(static_cast<map::CellClass>(static_cast<int>(classes[i])))) {
          values[i] = std::numeric_limits<float>::quiet_NaN();
        }
      }
    }
    const viz::Colormap cmap = layer == MapLayer::kClearance ? viz::Colormap::kGray
                               : layer == MapLayer::kCost    ? viz::Colormap::kMagma
                                                             : viz::Colormap::kViridis;
    const auto [lo, hi] = value_range(values, layer != MapLayer::kElevation);
    axes.image(viz::colorize(values, g.width, g.height, cmap, lo, hi), extent);
    const char* unit = layer == MapLayer::kElevation   ? "[m]"
                       : layer == MapLayer::kSlope     ? "[1]"
                       : layer == MapLayer::kClearance ? "[m]"
                                                       : "[m]";
    canvas.colorbar(bar, cmap, lo, hi, std::string(to_string(layer)) + " " + unit);
  }
  // A 1 m grid, or coarser when cells of 1 m would be under 6 pixels.
  const double pixels_per_m = (axes.to_pixel({1.0, 0.0}).x - axes.to_pixel({0.0, 0.0}).x);
  double spacing = grid_spacing;
  while (spacing * pixels_per_m < 6.0) spacing *= 5.0;
  axes.grid(spacing);
  return axes;
}

double draw_global_overlay(viz::Axes& axes, const global::MapMemory& memory,
                           const global::CostToGoField& field, double contour_spacing,
                           std::optional<Vec2> reference) {
  const map::GridGeometry& g = memory.geometry();
  const auto values = field.values();
  const bool has_field = field.valid() && values.size() == g.cell_count();
  double spacing = contour_spacing;
  if (has_field && !(spacing > 0.0)) {
    double hi = reference ? field.at(*reference) : 0.0;
    if (!(std::isfinite(hi) && hi > 0.0)) {
      hi = 0.0;
      for (double v : values) {
        if (std::isfinite(v)) hi = std::max(hi, v);
      }
    }
    // A 1-2-5 step giving about 15 contours.
    const double raw = std::max(hi / 15.0, 0.1);
    const double decade = std::pow(10.0, std::floor(std::log10(raw)));
    spacing = raw <= decade       ? decade
              : raw <= 2 * decade ? 2 * decade
              : raw <= 5 * decade ? 5 * decade
                                  : 10 * decade;
  }
  const auto band = [&](std::size_t i) {
    return std::floor(values[i] / spacing);
  };
  viz::ColorRaster raster{g.width, g.height, {}};
  raster.pixels.assign(g.cell_count(), viz::Color{0, 0, 0, 0});
  const auto knowledge = memory.knowledge();
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const std::size_t i = g.linear({x, y});
      if (knowledge[i] == global::Knowledge::kUnseen) raster.pixels[i] = {1.0, 1.0, 1.0, 0.55};
      if (memory.marked()[i] != 0) raster.pixels[i] = {0.9, 0.1, 0.9, 0.8};
      if (!has_field || !std::isfinite(values[i])) continue;
      const double b = band(i);
      bool edge = false;
      for (const map::CellIndex n : {map::CellIndex{x + 1, y}, map::CellIndex{x, y + 1}}) {
        if (!g.contains(n)) continue;
        const std::size_t j = g.linear(n);
        // Not where the value climbs more than 5 m per metre (the margin
        // band's penalty): level lines would crowd into a solid ring there.
        if (std::isfinite(values[j]) && std::abs(band(j) - b) == 1.0 &&
            std::abs(values[j] - values[i]) <= 5.0 * g.resolution)
          edge = true;
      }
      if (edge) raster.pixels[i] = {0.0, 0.75, 0.85, 0.9};
    }
  }
  axes.image(raster, {g.origin.x, g.origin.x + g.size_x(), g.origin.y, g.origin.y + g.size_y()});
  return has_field ? spacing : 0.0;
}

}  // namespace clfnav::app
