#include <algorithm>
#include <cmath>

#include <clfnav/core/angle.hpp>
#include <clfnav/core/random.hpp>
#include <clfnav/worlds/worlds.hpp>

namespace clfnav::worlds {
namespace {

constexpr float kNan = std::numeric_limits<float>::quiet_NaN();

/// A map covering [origin, origin + size) with elevation `base` and an
/// all-zero obstacle layer.
map::GridMap make_map(Vec2 origin, double size_x, double size_y, double resolution, float base) {
  map::GridGeometry g;
  g.resolution = resolution;
  g.origin = origin;
  g.width = std::max(1, static_cast<int>(std::lround(size_x / resolution)));
  g.height = std::max(1, static_cast<int>(std::lround(size_y / resolution)));
  map::GridMap m(g);
  m.add_layer(map::layers::kElevation, base);
  m.add_layer(map::layers::kObstacle, 0.0f);
  return m;
}

/// The world of generator P (its name, after validating @p p and @p c): a
/// size_x x size_y m map at @p origin of floor elevation @p base [m], with the
/// start and goals its designer suggests.
template <class P>
World new_world(const P& p, const CommonParams& c, Vec2 origin, double size_x, double size_y,
                float base, Pose2 start, std::vector<Vec2> goals) {
  throw_if_invalid(p.validate());
  throw_if_invalid(c.validate());
  return {std::string(P::kName), make_map(origin, size_x, size_y, c.resolution, base), start,
          std::move(goals)};
}

/// Calls f(cell, centre) for every cell whose centre lies in the rectangle.
template <class F>
void for_rect(const map::GridGeometry& g, Vec2 lo, Vec2 hi, F&& f) {
  const map::CellIndex a = g.cell_of(lo);
  const map::CellIndex b = g.cell_of(hi);
  for (int y = std::max(a.y, 0); y <= std::min(b.y, g.height - 1); ++y) {
    for (int x = std::max(a.x, 0); x <= std::min(b.x, g.width - 1); ++x) {
      const Vec2 c = g.center({x, y});
      if (c.x >= lo.x && c.x < hi.x && c.y >= lo.y && c.y < hi.y) f(map::CellIndex{x, y}, c);
    }
  }
}

void fill_rect(map::GridMap& m, Vec2 lo, Vec2 hi, float value) {
  const map::LayerId e = m.layer_id(map::layers::kElevation);
  for_rect(m.geometry(), lo, hi, [&](map::CellIndex c, Vec2) { m.at(e, c) = value; });
}

void fill_disc(map::GridMap& m, Vec2 center, double radius, float value) {
  const map::LayerId e = m.layer_id(map::layers::kElevation);
  for_rect(m.geometry(), center - Vec2{radius, radius}, center + Vec2{radius, radius},
           [&](map::CellIndex c, Vec2 p) {
             if ((p - center).squared_norm() <= radius * radius) m.at(e, c) = value;
           });
}

/// Carves a corridor of @p width centred on the segment a-b (axis-aligned
/// or not: a capsule), setting the floor to 0.
void carve(map::GridMap& m, Vec2 a, Vec2 b, double width) {
  const double r = 0.5 * width;
  const Vec2 lo{std::min(a.x, b.x) - r, std::min(a.y, b.y) - r};
  const Vec2 hi{std::max(a.x, b.x) + r, std::max(a.y, b.y) + r};
  const map::LayerId e = m.layer_id(map::layers::kElevation);
  const Vec2 d = b - a;
  const double len2 = std::max(d.squared_norm(), 1e-12);
  for_rect(m.geometry(), lo, hi, [&](map::CellIndex c, Vec2 p) {
    const double t = std::clamp(((p - a).x * d.x + (p - a).y * d.y) / len2, 0.0, 1.0);
    const Vec2 q = a + t * d;
    // Axis-aligned corridors are rectangles (Chebyshev), others capsules.
    const Vec2 off = p - q;
    const bool axis = std::abs(d.x) < 1e-12 || std::abs(d.y) < 1e-12;
    const bool inside = axis ? std::max(std::abs(off.x), std::abs(off.y)) <= r : off.norm() <= r;
    if (inside) m.at(e, c) = 0.0f;
  });
}

}  // namespace

ValidationError CommonParams::validate() const {
  return validate_fields(*this);
}

World wave_field(const WaveFieldParams& p, const CommonParams& c, std::uint64_t seed) {
  World w = new_world(p, c, {0.0, 0.0}, p.size_x, p.size_y, 0.0f, {1.0, 0.5 * p.size_y, 0.0},
                      {{p.size_x - 1.0, 0.5 * p.size_y}});
  Rng rng(seed);
  const map::LayerId e = w.map.layer_id(map::layers::kElevation);
  const map::GridGeometry& g = w.map.geometry();
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const Vec2 q = g.center({x, y});
      const double h = 0.5 * p.amplitude * std::sin(kTwoPi * q.x / p.wavelength) +
                       0.5 * p.ripple * std::sin(kTwoPi * q.y / p.ripple_wavelength) +
                       rng.uniform(-p.noise, p.noise);
      w.map.at(e, {x, y}) = static_cast<float>(h);
    }
  }
  return w;
}

World outdoor(const OutdoorParams& p, const CommonParams& c, std::uint64_t seed) {
  World w = new_world(p, c, {0.0, 0.0}, p.size_x, p.size_y, 0.0f, {2.0, 2.0, kPi / 4.0},
                      {{p.size_x - 2.0, p.size_y - 2.0}});
  Rng rng(seed);
  struct Hump {
    Vec2 center;
    double height, sigma;
  };
  std::vector<Hump> humps;
  for (int i = 0; i < p.humps; ++i) {
    const double sign = rng.bernoulli(0.75) ? 1.0 : -1.0;
    humps.push_back({{rng.uniform(0, p.size_x), rng.uniform(0, p.size_y)},
                     sign * p.hump_height * rng.uniform(0.3, 1.0),
                     p.hump_sigma * rng.uniform(0.4, 1.0)});
  }
  const Vec2 keep[] = {w.start.position(), w.goals.front()};
  for (int i = 0; i < p.rocks; ++i) {
    Vec2 at;
    do {
      at = {rng.uniform(0, p.size_x), rng.uniform(0, p.size_y)};
    } while ((at - keep[0]).norm() < 2.0 || (at - keep[1]).norm() < 2.0);
    humps.push_back({at, 0.6, 0.15});
  }
  const map::LayerId e = w.map.layer_id(map::layers::kElevation);
  const map::GridGeometry& g = w.map.geometry();
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const Vec2 q = g.center({x, y});
      double h = 0.0;
      for (const Hump& hump : humps) {
        const double d2 = (q - hump.center).squared_norm();
        if (d2 < 16.0 * hump.sigma * hump.sigma)
          h += hump.height * std::exp(-0.5 * d2 / (hump.sigma * hump.sigma));
      }
      w.map.at(e, {x, y}) = static_cast<float>(h + rng.uniform(-p.noise, p.noise));
    }
  }
  // Unknown cells and unknown patches (REFERENCE.md section 7, with the
  // patch density per square metre so that it does not grow with resolution).
  for (std::size_t i = 0; i < g.cell_count(); ++i) {
    if (rng.bernoulli(p.unknown_fraction)) w.map.layer(e)[i] = kNan;
  }
  const auto patches = static_cast<int>(std::lround(p.unknown_patches * p.size_x * p.size_y));
  for (int i = 0; i < patches; ++i) {
    const Vec2 center{rng.uniform(0, p.size_x), rng.uniform(0, p.size_y)};
    const double radius = rng.uniform(0.05, 0.3);
    if ((center - keep[0]).norm() > 1.0 + radius && (center - keep[1]).norm() > 1.0 + radius) {
      fill_disc(w.map, center, radius, kNan);
    }
  }
  return w;
}

World indoor_lab(const IndoorParams& p, const CommonParams& c, std::uint64_t seed) {
  World w = new_world(p, c, {0.0, 0.0}, p.size_x, p.size_y, 0.0f, {1.5, 1.5, 0.0},
                      {{p.size_x - 1.5, p.size_y - 1.5}});
  w.recommended_max_elevation = 0.5 * p.box_height;
  Rng rng(seed);
  const auto wall = static_cast<float>(p.wall_height);
  constexpr double kWall = 0.3;
  fill_rect(w.map, {0, 0}, {p.size_x, kWall}, wall);
  fill_rect(w.map, {0, p.size_y - kWall}, {p.size_x, p.size_y}, wall);
  fill_rect(w.map, {0, 0}, {kWall, p.size_y}, wall);
  fill_rect(w.map, {p.size_x - kWall, 0}, {p.size_x, p.size_y}, wall);
  const auto near_keep = [&](Vec2 q, double margin) {
    return (q - w.start.position()).norm() < p.clear_radius + margin ||
           (q - w.goals.front()).norm() < p.clear_radius + margin;
  };
  for (int i = 0; i < p.boxes; ++i) {
    const double sx = rng.uniform(0.4, 1.2);
    const double sy = rng.uniform(0.4, 1.2);
    Vec2 lo;
    int tries = 0;
    do {
      lo = {rng.uniform(kWall, p.size_x - kWall - sx), rng.uniform(kWall, p.size_y - kWall - sy)};
    } while (near_keep(lo + Vec2{0.5 * sx, 0.5 * sy}, 0.9) && ++tries < 100);
    if (tries < 100) fill_rect(w.map, lo, lo + Vec2{sx, sy}, static_cast<float>(p.box_height));
  }
  for (int i = 0; i < p.holes; ++i) {
    const double r = rng.uniform(0.3, 0.6);
    Vec2 at;
    int tries = 0;
    do {
      at = {rng.uniform(kWall + r, p.size_x - kWall - r),
            rng.uniform(kWall + r, p.size_y - kWall - r)};
    } while (near_keep(at, r) && ++tries < 100);
    if (tries < 100) fill_disc(w.map, at, r, kNan);
  }
  return w;
}

World plus_corridors(const CorridorParams& p, const CommonParams& c, std::uint64_t) {
  const double mid_y = 0.5 * p.size_y;
  World w = new_world(p, c, {0.0, 0.0}, p.size_x, p.size_y, static_cast<float>(p.wall_height),
                      {1.5, mid_y, 0.0}, {{p.size_x - 1.5, mid_y}});
  w.recommended_max_elevation = 0.5 * p.wall_height;
  const double margin = 0.5;
  carve(w.map, {margin + 0.5 * p.width, mid_y}, {p.size_x - margin - 0.5 * p.width, mid_y},
        p.width);
  for (int i = 0; i < p.crossings; ++i) {
    const double x = p.size_x * (i + 1) / (p.crossings + 1);
    carve(w.map, {x, margin + 0.5 * p.width}, {x, p.size_y - margin - 0.5 * p.width}, p.width);
  }
  return w;
}

World four_block_loop(const FourBlockParams& p, const CommonParams& c, std::uint64_t) {
  World w = new_world(p, c, {-16.0, -2.0}, 18.0, 13.0, static_cast<float>(p.wall_height),
                      {-10.0, 0.0, 0.0},
                      {{0.0, 0.0}, {0.0, 9.0}, {-14.0, 9.0}, {-14.0, 0.0}, {-10.0, 0.0}});
  w.recommended_max_elevation = 0.5 * p.wall_height;
  // Perimeter corridors through the goals and a central cross.
  carve(w.map, {-14.0, 0.0}, {0.0, 0.0}, p.width);
  carve(w.map, {-14.0, 9.0}, {0.0, 9.0}, p.width);
  carve(w.map, {-14.0, 0.0}, {-14.0, 9.0}, p.width);
  carve(w.map, {0.0, 0.0}, {0.0, 9.0}, p.width);
  carve(w.map, {-7.0, 0.0}, {-7.0, 9.0}, p.width);
  carve(w.map, {-14.0, 4.5}, {0.0, 4.5}, p.width);
  return w;
}

World spiral_maze(const SpiralParams& p, const CommonParams& c, std::uint64_t) {
  World w = new_world(p, c, {0.0, 0.0}, p.size, p.size, static_cast<float>(p.wall_height), {}, {});
  w.recommended_max_elevation = 0.5 * p.wall_height;
  // A square spiral of corridor centre lines, shrinking by one pitch
  // (corridor + wall) every two legs.
  const double pitch = p.corridor + p.wall_thickness;
  const double h = p.wall_thickness + 0.5 * p.corridor;
  std::vector<Vec2> path{{h, h}};
  double lo_x = h, lo_y = h, hi_x = p.size - h, hi_y = p.size - h;
  for (int leg = 0; leg < 400; ++leg) {
    const Vec2 last = path.back();
    Vec2 next = last;
    switch (leg % 4) {
      case 0:
        next.x = hi_x;
        break;
      case 1:
        next.y = hi_y;
        break;
      case 2:
        next.x = lo_x;
        lo_y += pitch;
        break;
      case 3:
        next.y = lo_y;
        lo_x += pitch;
        hi_x -= pitch;
        hi_y -= pitch;
        break;
    }
    if ((next - last).norm() < p.corridor) break;
    carve(w.map, last, next, p.corridor);
    path.push_back(next);
  }
  w.start = {path.front().x, path.front().y, 0.0};
  w.goals = {path.back()};
  return w;
}

World glass_loop(const GlassLoopParams& p, const CommonParams& c, std::uint64_t) {
  // Free floor everywhere; thin walls: an outer ring 1.5 m inside the map
  // border and a hollow central block. Both sides of each wall read as free.
  constexpr double kSizeX = 22.0;
  constexpr double kSizeY = 16.0;
  constexpr double kMargin = 1.5;
  World w = new_world(p, c, {0.0, 0.0}, kSizeX, kSizeY, 0.0f, {}, {});
  w.recommended_max_elevation = 0.5 * p.wall_height;
  const auto wall = static_cast<float>(p.wall_height);
  const double t = p.wall_thickness;
  const auto ring = [&](Vec2 lo, Vec2 hi) {
    fill_rect(w.map, lo, {hi.x, lo.y + t}, wall);
    fill_rect(w.map, {lo.x, hi.y - t}, hi, wall);
    fill_rect(w.map, lo, {lo.x + t, hi.y}, wall);
    fill_rect(w.map, {hi.x - t, lo.y}, hi, wall);
  };
  ring({kMargin, kMargin}, {kSizeX - kMargin, kSizeY - kMargin});
  const double inner = kMargin + t + p.width;
  ring({inner, inner}, {kSizeX - inner, kSizeY - inner});
  const double lane = kMargin + t + 0.5 * p.width;
  w.start = {lane, lane, 0.0};
  w.goals = {
      {kSizeX - lane, lane}, {kSizeX - lane, kSizeY - lane}, {lane, kSizeY - lane}, {lane, lane}};
  return w;
}

namespace {
template <std::size_t... I>
std::vector<std::string_view> names_of(std::index_sequence<I...>) {
  return {std::variant_alternative_t<I, GeneratorParams>::kName...};
}
}  // namespace

const std::vector<std::string_view>& generator_names() {
  static const std::vector<std::string_view> kNames =
      names_of(std::make_index_sequence<std::variant_size_v<GeneratorParams>>{});
  return kNames;
}

std::optional<GeneratorParams> generator_defaults(std::string_view name) {
  const auto& names = generator_names();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] != name) continue;
    // The i-th alternative, value-initialised (its defaults).
    return [&]<std::size_t... I>(std::index_sequence<I...>) {
      static const GeneratorParams kDefaults[] = {GeneratorParams{std::in_place_index<I>}...};
      return kDefaults[i];
    }
    (std::make_index_sequence<std::variant_size_v<GeneratorParams>>{});
  }
  return std::nullopt;
}

std::string_view generator_name(const GeneratorParams& params) {
  return std::visit([](const auto& p) { return std::decay_t<decltype(p)>::kName; }, params);
}

World generate(const GeneratorParams& params, const CommonParams& common, std::uint64_t seed) {
  struct Run {
    const CommonParams& c;
    std::uint64_t seed;
    World operator()(const WaveFieldParams& p) const { return wave_field(p, c, seed); }
    World operator()(const OutdoorParams& p) const { return outdoor(p, c, seed); }
    World operator()(const IndoorParams& p) const { return indoor_lab(p, c, seed); }
    World operator()(const CorridorParams& p) const { return plus_corridors(p, c, seed); }
    World operator()(const FourBlockParams& p) const { return four_block_loop(p, c, seed); }
    World operator()(const SpiralParams& p) const { return spiral_maze(p, c, seed); }
    World operator()(const GlassLoopParams& p) const { return glass_loop(p, c, seed); }
  };
  return std::visit(Run{common, seed}, params);
}

}  // namespace clfnav::worlds
