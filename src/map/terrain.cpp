#include <algorithm>
#include <cmath>
#include <vector>

#include <clfnav/map/terrain.hpp>

namespace clfnav::map {

ValidationError TerrainParams::validate() const {
  if (auto e = require_in_range("TerrainParams.smoothing_radius", smoothing_radius, 0.0, 2.0))
    return e;
  if (auto e = require_in_range("TerrainParams.min_known_fraction", min_known_fraction, 0.0, 1.0))
    return e;
  if (auto e = require_positive("TerrainParams.max_slope", max_slope)) return e;
  if (auto e = require_positive("TerrainParams.max_step_height", max_step_height)) return e;
  if (std::isnan(max_elevation)) {
    return std::string("TerrainParams.max_elevation = nan is invalid: must be a number (inf: off)");
  }
  if (auto e = require_in_range("TerrainParams.min_hole_radius", min_hole_radius, 0.0, 10.0))
    return e;
  if (auto e = require_non_negative("TerrainParams.k_s", k_s)) return e;
  if (auto e = require_non_negative("TerrainParams.k_r", k_r)) return e;
  if (auto e = require_non_negative("TerrainParams.unknown_cost", unknown_cost)) return e;
  if (auto e = require_non_negative("TerrainParams.blocked_cost", blocked_cost)) return e;
  return std::nullopt;
}

std::string_view to_string(CellClass c) noexcept {
  switch (c) {
    case CellClass::kFree:
      return "free";
    case CellClass::kUnknown:
      return "unknown";
    case CellClass::kObstacle:
      return "obstacle";
    case CellClass::kHole:
      return "hole";
    case CellClass::kShadow:
      return "shadow";
    case CellClass::kOutside:
      return "outside";
  }
  return "invalid";
}

void smooth_elevation(const GridGeometry& g, std::span<const float> raw, double radius,
                      double min_known_fraction, std::span<float> out) {
  const int w = g.width;
  const int h = g.height;
  const int k = static_cast<int>(std::floor(radius / g.resolution + 1e-9));
  // Half-width in x of the disc's row at each dy.
  std::vector<int> half_width(static_cast<std::size_t>(2 * k + 1));
  for (int dy = -k; dy <= k; ++dy) {
    half_width[static_cast<std::size_t>(dy + k)] =
        static_cast<int>(std::floor(std::sqrt(static_cast<double>(k * k - dy * dy)) + 1e-9));
  }
  // Prefix sums of known values and of known counts along each row, so that
  // every row segment of the disc costs O(1): O(cells x (2k + 1)) in all.
  const std::size_t stride = static_cast<std::size_t>(w) + 1;
  std::vector<double> sum(stride * static_cast<std::size_t>(h));
  std::vector<int> known(stride * static_cast<std::size_t>(h));
  for (int y = 0; y < h; ++y) {
    const float* row = raw.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(w);
    double* s_row = sum.data() + static_cast<std::size_t>(y) * stride;
    int* k_row = known.data() + static_cast<std::size_t>(y) * stride;
    s_row[0] = 0.0;
    k_row[0] = 0;
    for (int x = 0; x < w; ++x) {
      const bool is_known = !std::isnan(row[x]);
      s_row[x + 1] = s_row[x] + (is_known ? static_cast<double>(row[x]) : 0.0);
      k_row[x + 1] = k_row[x] + (is_known ? 1 : 0);
    }
  }
  for (int y = 0; y < h; ++y) {
    const int dy0 = std::max(-k, -y);
    const int dy1 = std::min(k, h - 1 - y);
    for (int x = 0; x < w; ++x) {
      double total_sum = 0.0;
      int total_known = 0;
      int total = 0;
      for (int dy = dy0; dy <= dy1; ++dy) {
        const int hw = half_width[static_cast<std::size_t>(dy + k)];
        const int x0 = std::max(x - hw, 0);
        const int x1 = std::min(x + hw, w - 1) + 1;
        const std::size_t base = static_cast<std::size_t>(y + dy) * stride;
        total_sum +=
            sum[base + static_cast<std::size_t>(x1)] - sum[base + static_cast<std::size_t>(x0)];
        total_known +=
            known[base + static_cast<std::size_t>(x1)] - known[base + static_cast<std::size_t>(x0)];
        total += x1 - x0;
      }
      const bool enough =
          total_known > 0 && static_cast<double>(total_known) >= min_known_fraction * total;
      out[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)] =
          enough ? static_cast<float>(total_sum / total_known)
                 : std::numeric_limits<float>::quiet_NaN();
    }
  }
}

namespace {
/// One gradient component from the values a and b k cells before and after
/// a cell of value c, spacing res; unknown neighbours fall back to one-sided.
double derivative(float a, float c, float b, double span) {
  const bool has_a = !std::isnan(a);
  const bool has_b = !std::isnan(b);
  if (has_a && has_b) return (static_cast<double>(b) - static_cast<double>(a)) / (2.0 * span);
  if (has_b) return (static_cast<double>(b) - static_cast<double>(c)) / span;
  if (has_a) return (static_cast<double>(c) - static_cast<double>(a)) / span;
  return 0.0;
}
}  // namespace

void compute_slope(const GridGeometry& g, std::span<const float> e, double half_baseline,
                   std::span<float> out) {
  const int w = g.width;
  const int h = g.height;
  const int k = std::max(1, static_cast<int>(std::floor(half_baseline / g.resolution + 1e-9)));
  const double span = k * g.resolution;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::size_t row = static_cast<std::size_t>(w) * static_cast<std::size_t>(k);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t i = g.linear({x, y});
      const float c = e[i];
      if (std::isnan(c)) {
        out[i] = nan;
        continue;
      }
      const float left = x - k >= 0 ? e[i - static_cast<std::size_t>(k)] : nan;
      const float right = x + k < w ? e[i + static_cast<std::size_t>(k)] : nan;
      const float down = y - k >= 0 ? e[i - row] : nan;
      const float up = y + k < h ? e[i + row] : nan;
      const double gx = derivative(left, c, right, span);
      const double gy = derivative(down, c, up, span);
      out[i] = static_cast<float>(std::sqrt(gx * gx + gy * gy));
    }
  }
}

namespace {

/// Unknown regions narrower than min_radius are walkable unknowns, not holes:
/// label 4-connected regions of kHole cells and keep the label only when the
/// region's largest distance to a known cell reaches min_radius.
void demote_narrow_holes(const GridGeometry& g, std::span<const float> smoothed, double min_radius,
                         std::span<CellClass> classes) {
  const std::size_t n = g.cell_count();
  bool any = false;
  for (CellClass c : classes) any = any || c == CellClass::kHole;
  if (!any) return;
  std::vector<std::uint8_t> known(n);
  for (std::size_t i = 0; i < n; ++i) known[i] = std::isnan(smoothed[i]) ? 0 : 1;
  std::vector<float> depth(n);
  distance_to_sites(g, known, depth);
  std::vector<std::uint8_t> visited(n, 0);
  std::vector<std::size_t> region;
  std::vector<std::size_t> stack;
  const auto w = static_cast<std::size_t>(g.width);
  for (std::size_t seed = 0; seed < n; ++seed) {
    if (visited[seed] || classes[seed] != CellClass::kHole) continue;
    region.clear();
    stack.assign(1, seed);
    visited[seed] = 1;
    float widest = 0.0f;
    while (!stack.empty()) {
      const std::size_t i = stack.back();
      stack.pop_back();
      region.push_back(i);
      widest = std::max(widest, depth[i]);
      const std::size_t x = i % w;
      const auto push = [&](std::size_t j) {
        if (!visited[j] && classes[j] == CellClass::kHole) {
          visited[j] = 1;
          stack.push_back(j);
        }
      };
      if (x > 0) push(i - 1);
      if (x + 1 < w) push(i + 1);
      if (i >= w) push(i - w);
      if (i + w < n) push(i + w);
    }
    // A region touching no known cell at all (widest = inf) is a hole.
    if (static_cast<double>(widest) < min_radius) {
      for (std::size_t i : region) classes[i] = CellClass::kUnknown;
    }
  }
}

/// Smoothing fills the rim of an unknown pit from its known surroundings;
/// the rim's raw cells are still unknown, so they belong to the hole: flood
/// each hole into 4-connected raw-unknown kUnknown cells.
void grow_holes_over_unknown_rims(const GridGeometry& g, std::span<const float> raw,
                                  std::span<CellClass> classes) {
  const std::size_t n = g.cell_count();
  const auto w = static_cast<std::size_t>(g.width);
  std::vector<std::size_t> stack;
  for (std::size_t i = 0; i < n; ++i) {
    if (classes[i] == CellClass::kHole) stack.push_back(i);
  }
  while (!stack.empty()) {
    const std::size_t i = stack.back();
    stack.pop_back();
    const std::size_t x = i % w;
    const auto grow = [&](std::size_t j) {
      if (classes[j] == CellClass::kUnknown && std::isnan(raw[j])) {
        classes[j] = CellClass::kHole;
        stack.push_back(j);
      }
    };
    if (x > 0) grow(i - 1);
    if (x + 1 < w) grow(i + 1);
    if (i >= w) grow(i - w);
    if (i + w < n) grow(i + w);
  }
}

}  // namespace

void classify_cells(const GridGeometry& g, std::span<const float> raw,
                    std::span<const float> smoothed, std::span<const float> slope,
                    std::span<const float> explicit_obstacle, const TerrainParams& params,
                    std::span<CellClass> out) {
  const int w = g.width;
  const int h = g.height;
  const float max_step = static_cast<float>(params.max_step_height);
  const auto step_to = [&](float v, std::size_t j) {
    const float n = raw[j];
    return !std::isnan(n) && std::abs(n - v) > max_step;
  };
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::size_t i = g.linear({x, y});
      CellClass c = CellClass::kFree;
      if (!explicit_obstacle.empty() && explicit_obstacle[i] > 0.5f) {
        c = CellClass::kObstacle;
      } else if (std::isnan(smoothed[i])) {
        c = CellClass::kHole;
      } else {
        const float v = raw[i];
        bool blocked = static_cast<double>(slope[i]) > params.max_slope ||
                       static_cast<double>(smoothed[i]) > params.max_elevation;
        if (!blocked && !std::isnan(v)) {
          blocked = (x > 0 && step_to(v, i - 1)) || (x < w - 1 && step_to(v, i + 1)) ||
                    (y > 0 && step_to(v, i - static_cast<std::size_t>(w))) ||
                    (y < h - 1 && step_to(v, i + static_cast<std::size_t>(w))) ||
                    static_cast<double>(v) > params.max_elevation;
        }
        if (blocked) {
          c = CellClass::kObstacle;
        } else if (std::isnan(v)) {
          c = CellClass::kUnknown;
        }
      }
      out[i] = c;
    }
  }
  demote_narrow_holes(g, smoothed, params.min_hole_radius, out);
  grow_holes_over_unknown_rims(g, raw, out);
}

namespace {
/// 1D squared distance transform (Felzenszwalb & Huttenlocher 2012) of f
/// (0 at sites, +inf elsewhere) into d; v, z are scratch of sizes n, n + 1.
void distance_transform_1d(const float* f, int n, float* d, int* v, float* z) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (f[q] == kInf) continue;
    while (k >= 0) {
      const int p = v[k];
      const float s = ((f[q] + static_cast<float>(q) * static_cast<float>(q)) -
                       (f[p] + static_cast<float>(p) * static_cast<float>(p))) /
                      (2.0f * static_cast<float>(q - p));
      if (s > z[k]) break;
      --k;
    }
    ++k;
    v[k] = q;
    z[k] = k == 0 ? -kInf
                  : ((f[q] + static_cast<float>(q) * static_cast<float>(q)) -
                     (f[v[k - 1]] + static_cast<float>(v[k - 1]) * static_cast<float>(v[k - 1]))) /
                        (2.0f * static_cast<float>(q - v[k - 1]));
  }
  if (k < 0) {
    std::fill(d, d + n, kInf);
    return;
  }
  z[k + 1] = kInf;
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (z[j + 1] < static_cast<float>(q)) ++j;
    const float diff = static_cast<float>(q - v[j]);
    d[q] = diff * diff + f[v[j]];
  }
}
}  // namespace

void distance_to_sites(const GridGeometry& g, std::span<const std::uint8_t> is_site,
                       std::span<float> out) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  const int w = g.width;
  const int h = g.height;
  const int n = std::max(w, h);
  std::vector<float> f(static_cast<std::size_t>(n));
  std::vector<float> d(static_cast<std::size_t>(n));
  std::vector<int> v(static_cast<std::size_t>(n));
  std::vector<float> z(static_cast<std::size_t>(n) + 1);
  // Columns: distance along y (in cells) to the nearest site, by a forward
  // and a backward sweep over rows (cache friendly, no division).
  constexpr float kFar = 1e15f;
  for (int y = 0; y < h; ++y) {
    float* row = out.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(w);
    const std::uint8_t* site =
        is_site.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(w);
    const float* below = y > 0 ? row - w : nullptr;
    for (int x = 0; x < w; ++x) {
      row[x] = site[x] != 0 ? 0.0f : (below != nullptr ? std::min(below[x] + 1.0f, kFar) : kFar);
    }
  }
  for (int y = h - 2; y >= 0; --y) {
    float* row = out.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(w);
    const float* above = row + w;
    for (int x = 0; x < w; ++x) row[x] = std::min(row[x], above[x] + 1.0f);
  }
  for (std::size_t i = 0; i < g.cell_count(); ++i) {
    out[i] = out[i] >= kFar ? kInf : out[i] * out[i];
  }
  // Rows: combine, then convert to metres.
  const auto res = static_cast<float>(g.resolution);
  for (int y = 0; y < h; ++y) {
    float* row = out.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(w);
    std::copy(row, row + w, f.begin());
    distance_transform_1d(f.data(), w, d.data(), v.data(), z.data());
    for (int x = 0; x < w; ++x) {
      const float d2 = d[static_cast<std::size_t>(x)];
      row[x] = d2 == kInf ? kInf : std::sqrt(d2) * res;
    }
  }
}

void clearance_transform(const GridGeometry& g, std::span<const CellClass> classes,
                         std::span<float> out) {
  std::vector<std::uint8_t> blocked(g.cell_count());
  for (std::size_t i = 0; i < blocked.size(); ++i) blocked[i] = is_walkable(classes[i]) ? 0 : 1;
  distance_to_sites(g, blocked, out);
}

void traversability_cost(const GridGeometry& g, std::span<const float> smoothed,
                         std::span<const float> slope, std::span<const CellClass> classes,
                         double z_robot, const TerrainParams& params, std::span<float> out) {
  float reference = std::numeric_limits<float>::infinity();
  for (std::size_t i = 0; i < g.cell_count(); ++i) {
    if (is_walkable(classes[i])) reference = std::min(reference, smoothed[i]);
  }
  for (std::size_t i = 0; i < g.cell_count(); ++i) {
    const CellClass c = classes[i];
    if (!is_walkable(c)) {
      out[i] = static_cast<float>(params.blocked_cost);
      continue;
    }
    const double e = static_cast<double>(smoothed[i]);
    if (std::isnan(e)) {
      // A narrow unknown patch: nothing is known but that it is unknown.
      out[i] = static_cast<float>(params.unknown_cost);
      continue;
    }
    double cost = (e - static_cast<double>(reference)) +
                  params.k_s * static_cast<double>(slope[i]) + params.k_r * std::abs(e - z_robot);
    if (c == CellClass::kUnknown) cost += params.unknown_cost;
    out[i] = static_cast<float>(cost);
  }
}

}  // namespace clfnav::map
