#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <clfnav/map/terrain.hpp>

namespace clfnav::map {

ValidationError TerrainParams::validate() const {
  return validate_fields(*this);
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
  // Scratch kept between calls (one set per thread): a fresh allocation of
  // this size costs its page faults on every local map. The loops work on
  // plain pointers into it, taken once.
  struct Scratch {
    std::vector<double> sum, acc_sum;
    std::vector<int> known, acc_known, acc_total;
  };
  thread_local Scratch scratch;
  const std::size_t stride = static_cast<std::size_t>(w) + 1;
  scratch.sum.resize(stride * static_cast<std::size_t>(h));
  scratch.known.resize(stride * static_cast<std::size_t>(h));
  scratch.acc_sum.resize(static_cast<std::size_t>(w));
  scratch.acc_known.resize(static_cast<std::size_t>(w));
  scratch.acc_total.resize(static_cast<std::size_t>(w));
  double* const sum = scratch.sum.data();
  int* const known = scratch.known.data();
  double* const a_sum = scratch.acc_sum.data();
  int* const a_known = scratch.acc_known.data();
  int* const a_total = scratch.acc_total.data();
  for (int y = 0; y < h; ++y) {
    const float* row = raw.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(w);
    double* s_row = sum + static_cast<std::size_t>(y) * stride;
    int* k_row = known + static_cast<std::size_t>(y) * stride;
    double s_acc = 0.0;
    int k_acc = 0;
    s_row[0] = 0.0;
    k_row[0] = 0;
    for (int x = 0; x < w; ++x) {
      const bool is_known = !std::isnan(row[x]);
      s_acc += is_known ? static_cast<double>(row[x]) : 0.0;
      k_acc += is_known ? 1 : 0;
      s_row[x + 1] = s_acc;
      k_row[x + 1] = k_acc;
    }
  }
  // Row by row, each row segment of the disc is added to every cell at once;
  // away from the borders the segment needs no clamping and the loop
  // vectorises. The sums run over dy in the same order as cell by cell.
  for (int y = 0; y < h; ++y) {
    std::fill(a_sum, a_sum + w, 0.0);
    std::fill(a_known, a_known + w, 0);
    std::fill(a_total, a_total + w, 0);
    const int dy0 = std::max(-k, -y);
    const int dy1 = std::min(k, h - 1 - y);
    for (int dy = dy0; dy <= dy1; ++dy) {
      const int hw = half_width[static_cast<std::size_t>(dy + k)];
      const double* s_row = sum + static_cast<std::size_t>(y + dy) * stride;
      const int* k_row = known + static_cast<std::size_t>(y + dy) * stride;
      const auto clamped = [&](int x) {
        const int x0 = std::max(x - hw, 0);
        const int x1 = std::min(x + hw, w - 1) + 1;
        a_sum[x] += s_row[x1] - s_row[x0];
        a_known[x] += k_row[x1] - k_row[x0];
        a_total[x] += x1 - x0;
      };
      const int lo = std::min(hw, w);
      const int hi = std::max(w - hw, lo);
      for (int x = 0; x < lo; ++x) clamped(x);
      const int span = 2 * hw + 1;
      for (int x = lo; x < hi; ++x) {
        a_sum[x] += s_row[x + hw + 1] - s_row[x - hw];
        a_known[x] += k_row[x + hw + 1] - k_row[x - hw];
        a_total[x] += span;
      }
      for (int x = hi; x < w; ++x) clamped(x);
    }
    float* out_row = out.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(w);
    for (int x = 0; x < w; ++x) {
      // Branch-free (the mean of no value is computed and discarded).
      const int enough =
          static_cast<int>(a_known[x] > 0) &
          static_cast<int>(static_cast<double>(a_known[x]) >= min_known_fraction * a_total[x]);
      const auto mean = static_cast<float>(a_sum[x] / a_known[x]);
      out_row[x] = enough != 0 ? mean : std::numeric_limits<float>::quiet_NaN();
    }
  }
}

namespace {
/// One gradient component from the values a and b k cells before and after
/// a cell of value c, spacing span: central where both are known, one-sided
/// where one is, 0 where neither is (then hi = lo = c). Branch-free, so that
/// the loops over a row vectorise; inv_span = 1 / span.
inline double derivative(float a, float c, float b, double inv_span) {
  const bool has_a = a == a;  // not NaN
  const bool has_b = b == b;
  const double hi = static_cast<double>(has_b ? b : c);
  const double lo = static_cast<double>(has_a ? a : c);
  const int both = static_cast<int>(has_a) & static_cast<int>(has_b);
  return (hi - lo) * (both != 0 ? 0.5 * inv_span : inv_span);
}
inline float slope_of(float left, float c, float right, float down, float up, double inv_span) {
  const double gx = derivative(left, c, right, inv_span);
  const double gy = derivative(down, c, up, inv_span);
  const auto s = static_cast<float>(std::sqrt(gx * gx + gy * gy));
  return c == c ? s : std::numeric_limits<float>::quiet_NaN();
}
}  // namespace

void compute_slope(const GridGeometry& g, std::span<const float> e, double half_baseline,
                   std::span<float> out) {
  const int w = g.width;
  const int h = g.height;
  const int k = std::max(1, static_cast<int>(std::floor(half_baseline / g.resolution + 1e-9)));
  const double inv_span = 1.0 / (k * g.resolution);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const auto wn = static_cast<std::size_t>(w);
  // Rows k above or below the map read as unknown.
  const std::vector<float> unknown_row(wn, nan);
  const int inner_lo = std::min(k, w);
  const int inner_hi = std::max(w - k, inner_lo);
  for (int y = 0; y < h; ++y) {
    const float* r = e.data() + static_cast<std::size_t>(y) * wn;
    const float* down = y - k >= 0 ? r - static_cast<std::ptrdiff_t>(k) * w : unknown_row.data();
    const float* up = y + k < h ? r + static_cast<std::ptrdiff_t>(k) * w : unknown_row.data();
    float* o = out.data() + static_cast<std::size_t>(y) * wn;
    const auto edge = [&](int x) {
      const float left = x - k >= 0 ? r[x - k] : nan;
      const float right = x + k < w ? r[x + k] : nan;
      o[x] = slope_of(left, r[x], right, down[x], up[x], inv_span);
    };
    for (int x = 0; x < inner_lo; ++x) edge(x);
    for (int x = inner_lo; x < inner_hi; ++x)
      o[x] = slope_of(r[x - k], r[x], r[x + k], down[x], up[x], inv_span);
    for (int x = inner_hi; x < w; ++x) edge(x);
  }
}

namespace {

/// Unknown regions narrower than min_radius are walkable unknowns, not holes:
/// label 4-connected regions of kHole cells and keep the label only when some
/// cell of the region has no known cell closer than min_radius (measured as
/// distance_to_sites would: centre to centre, in float). The search looks at
/// the disc of offsets nearest first and stops at the first deep cell.
/// Returns true when some hole remains.
bool demote_narrow_holes(const GridGeometry& g, std::span<const float> smoothed, double min_radius,
                         std::span<CellClass> classes) {
  const std::size_t n = g.cell_count();
  const int w = g.width;
  const int h = g.height;
  struct Offset {
    int dx, dy, d2;
  };
  std::vector<Offset> disc;
  const auto res = static_cast<float>(g.resolution);
  const int reach = static_cast<int>(std::ceil(min_radius / g.resolution)) + 1;
  for (int dy = -reach; dy <= reach; ++dy) {
    for (int dx = -reach; dx <= reach; ++dx) {
      const int d2 = dx * dx + dy * dy;
      if (static_cast<double>(std::sqrt(static_cast<float>(d2)) * res) < min_radius)
        disc.push_back({dx, dy, d2});
    }
  }
  std::sort(disc.begin(), disc.end(), [](const Offset& a, const Offset& b) { return a.d2 < b.d2; });
  const auto deep = [&](std::size_t i) {
    const int x = static_cast<int>(i % static_cast<std::size_t>(w));
    const int y = static_cast<int>(i / static_cast<std::size_t>(w));
    for (const Offset& o : disc) {
      const int nx = x + o.dx;
      const int ny = y + o.dy;
      if (nx < 0 || ny < 0 || nx >= w || ny >= h) continue;
      if (!std::isnan(smoothed[static_cast<std::size_t>(ny) * static_cast<std::size_t>(w) +
                               static_cast<std::size_t>(nx)]))
        return false;
    }
    return true;
  };
  thread_local std::vector<std::uint8_t> visited_scratch;
  std::vector<std::uint8_t>& visited = visited_scratch;
  visited.assign(n, 0);
  std::vector<std::size_t> region;
  std::vector<std::size_t> stack;
  const auto wn = static_cast<std::size_t>(w);
  bool remains = false;
  for (std::size_t seed = 0; seed < n; ++seed) {
    if (visited[seed] || classes[seed] != CellClass::kHole) continue;
    region.clear();
    stack.assign(1, seed);
    visited[seed] = 1;
    bool has_deep = false;
    while (!stack.empty()) {
      const std::size_t i = stack.back();
      stack.pop_back();
      region.push_back(i);
      has_deep = has_deep || deep(i);
      const std::size_t x = i % wn;
      const auto push = [&](std::size_t j) {
        if (!visited[j] && classes[j] == CellClass::kHole) {
          visited[j] = 1;
          stack.push_back(j);
        }
      };
      if (x > 0) push(i - 1);
      if (x + 1 < wn) push(i + 1);
      if (i >= wn) push(i - wn);
      if (i + wn < n) push(i + wn);
    }
    if (!has_deep) {
      for (std::size_t i : region) classes[i] = CellClass::kUnknown;
    }
    remains = remains || has_deep;
  }
  return remains;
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
  const auto wn = static_cast<std::size_t>(w);
  const float max_step = static_cast<float>(params.max_step_height);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  // Rows beyond the map read as unknown, and no explicit layer as none.
  const std::vector<float> unknown_row(wn, nan);
  const std::vector<float> no_obstacle_row(explicit_obstacle.empty() ? wn : 0, 0.0f);
  // A step to a neighbour: both known and more than max_step apart (every
  // comparison with NaN is false, so unknown cells never make a step). The
  // rules are written as int flags and selects, without branches, so that
  // the loop over a row's inner cells vectorises.
  const auto one = [&](float v, float left, float right, float down, float up, float smooth,
                       float slope_i, float obstacle) {
    const auto flag = [](bool b) {
      return static_cast<int>(b);
    };
    const int stepped = flag(std::abs(left - v) > max_step) | flag(std::abs(right - v) > max_step) |
                        flag(std::abs(down - v) > max_step) | flag(std::abs(up - v) > max_step);
    const int blocked = flag(static_cast<double>(slope_i) > params.max_slope) |
                        flag(static_cast<double>(smooth) > params.max_elevation) | stepped |
                        flag(static_cast<double>(v) > params.max_elevation);
    const CellClass known = blocked != 0 ? CellClass::kObstacle
                            : v != v     ? CellClass::kUnknown
                                         : CellClass::kFree;
    const CellClass c = smooth != smooth ? CellClass::kHole : known;
    return obstacle > 0.5f ? CellClass::kObstacle : c;
  };
  std::size_t holes = 0;
  const int inner_lo = std::min(1, w);
  const int inner_hi = std::max(w - 1, inner_lo);
  for (int y = 0; y < h; ++y) {
    const std::size_t row = static_cast<std::size_t>(y) * wn;
    const float* r = raw.data() + row;
    const float* down = y > 0 ? r - w : unknown_row.data();
    const float* up = y < h - 1 ? r + w : unknown_row.data();
    const float* sm = smoothed.data() + row;
    const float* sl = slope.data() + row;
    const float* ob =
        explicit_obstacle.empty() ? no_obstacle_row.data() : explicit_obstacle.data() + row;
    CellClass* o = out.data() + row;
    const auto edge = [&](int x) {
      o[x] = one(r[x], x > 0 ? r[x - 1] : nan, x < w - 1 ? r[x + 1] : nan, down[x], up[x], sm[x],
                 sl[x], ob[x]);
    };
    for (int x = 0; x < inner_lo; ++x) edge(x);
    for (int x = inner_lo; x < inner_hi; ++x)
      o[x] = one(r[x], r[x - 1], r[x + 1], down[x], up[x], sm[x], sl[x], ob[x]);
    for (int x = inner_hi; x < w; ++x) edge(x);
    for (int x = 0; x < w; ++x) holes += o[x] == CellClass::kHole ? 1 : 0;
  }
  if (holes == 0) return;
  if (demote_narrow_holes(g, smoothed, params.min_hole_radius, out))
    grow_holes_over_unknown_rims(g, raw, out);
}

void classify_terrain(const GridGeometry& g, std::span<const float> raw,
                      std::span<const float> explicit_obstacle, const TerrainParams& params,
                      std::span<float> smoothed, std::span<float> slope,
                      std::span<CellClass> classes) {
  smooth_elevation(g, raw, params.smoothing_radius, params.min_known_fraction, smoothed);
  compute_slope(g, smoothed, params.smoothing_radius, slope);
  classify_cells(g, raw, smoothed, slope, explicit_obstacle, params, classes);
}

namespace {

/// 1D squared distance transform (Felzenszwalb & Huttenlocher 2012) of f
/// (squared distances in cells^2, no_site where there is none) into d. All
/// values are integers, so the lower envelope is built exactly: a parabola
/// intersection z = zn / zd (zd > 0) is kept as a fraction and compared by
/// cross-multiplication (in 64 bits), without a division. v, zn, zd are
/// scratch of size n. Int holds every squared distance of the grid.
template <class Int>
void distance_transform_1d(const Int* f, int n, Int* d, int* v, std::int64_t* zn, std::int64_t* zd,
                           Int no_site) {
  const auto lifted = [f](int q) {
    return static_cast<std::int64_t>(f[q]) + static_cast<std::int64_t>(q) * q;
  };
  int k = -1;
  for (int q = 0; q < n; ++q) {
    if (f[q] == no_site) continue;
    // Pop the parabolas that the new one hides: while s(q, v[k]) <= z[k]
    // (the first one, whose z is -inf, always stays).
    for (; k > 0; --k) {
      const int p = v[k];
      const std::int64_t num = lifted(q) - lifted(p);
      const std::int64_t den = 2 * static_cast<std::int64_t>(q - p);
      if (num * zd[k] > zn[k] * den) break;
    }
    ++k;
    v[k] = q;
    if (k > 0) {
      zn[k] = lifted(q) - lifted(v[k - 1]);
      zd[k] = 2 * static_cast<std::int64_t>(q - v[k - 1]);
    }
  }
  if (k < 0) {
    std::fill(d, d + n, no_site);
    return;
  }
  int j = 0;
  for (int q = 0; q < n; ++q) {
    while (j < k && zn[j + 1] < static_cast<std::int64_t>(q) * zd[j + 1]) ++j;
    const auto diff = static_cast<Int>(q - v[j]);
    d[q] = static_cast<Int>(diff * diff + f[v[j]]);
  }
}

/// distance_to_sites with squared distances in Int (which must hold
/// (width - 1)^2 + (height - 1)^2 and its sentinel).
template <class Int>
void distance_to_sites_as(const GridGeometry& g, std::span<const std::uint8_t> is_site,
                          std::span<float> out) {
  constexpr float kInf = std::numeric_limits<float>::infinity();
  constexpr Int kNoSite = std::numeric_limits<Int>::max();
  const int w = g.width;
  const int h = g.height;
  const auto wn = static_cast<std::size_t>(w);
  std::vector<Int> f(wn);
  std::vector<Int> d(wn);
  std::vector<int> v(wn);
  std::vector<std::int64_t> zn(wn);
  std::vector<std::int64_t> zd(wn);
  // Columns: distance along y (in cells) to the nearest site, by a forward
  // and a backward sweep over rows (cache friendly, no division).
  constexpr float kFar = 1e9f;  // no site in the column (exact in float, above any distance)
  {
    float* row = out.data();
    for (int x = 0; x < w; ++x) row[x] = is_site[static_cast<std::size_t>(x)] != 0 ? 0.0f : kFar;
  }
  for (int y = 1; y < h; ++y) {
    float* row = out.data() + static_cast<std::size_t>(y) * wn;
    const std::uint8_t* site = is_site.data() + static_cast<std::size_t>(y) * wn;
    const float* below = row - w;
    for (int x = 0; x < w; ++x) row[x] = site[x] != 0 ? 0.0f : std::min(below[x] + 1.0f, kFar);
  }
  for (int y = h - 2; y >= 0; --y) {
    float* row = out.data() + static_cast<std::size_t>(y) * wn;
    const float* above = row + w;
    for (int x = 0; x < w; ++x) row[x] = std::min(row[x], above[x] + 1.0f);
  }
  // Rows: combine the squared column distances, then convert to metres.
  const auto res = static_cast<float>(g.resolution);
  for (int y = 0; y < h; ++y) {
    float* row = out.data() + static_cast<std::size_t>(y) * wn;
    for (std::size_t x = 0; x < wn; ++x) {
      const auto cells = static_cast<Int>(row[x]);
      f[x] = row[x] >= kFar ? kNoSite : static_cast<Int>(cells * cells);
    }
    distance_transform_1d(f.data(), w, d.data(), v.data(), zn.data(), zd.data(), kNoSite);
    for (std::size_t x = 0; x < wn; ++x) {
      const float metres = std::sqrt(static_cast<float>(d[x])) * res;
      row[x] = d[x] == kNoSite ? kInf : metres;
    }
  }
}

}  // namespace

void distance_to_sites(const GridGeometry& g, std::span<const std::uint8_t> is_site,
                       std::span<float> out) {
  if (g.width <= 0 || g.height <= 0) return;
  // 32-bit squares (the row loops vectorise) whenever they fit.
  if (std::max(g.width, g.height) <= 32767) {
    distance_to_sites_as<std::int32_t>(g, is_site, out);
  } else {
    distance_to_sites_as<std::int64_t>(g, is_site, out);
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
                         const TerrainParams& params, std::span<float> out) {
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
    // C_e + k_r (C_e - z_r) less the cycle's constant (1 + k_r) e_ref - k_r z_r.
    double cost = (1.0 + params.k_r) * (e - static_cast<double>(reference)) +
                  params.k_s * static_cast<double>(slope[i]);
    if (c == CellClass::kUnknown) cost += params.unknown_cost;
    out[i] = static_cast<float>(cost);
  }
}

}  // namespace clfnav::map
