#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <clfnav/map/terrain.hpp>

#include "terrain_region.hpp"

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

namespace detail {

int smoothing_cells(double radius, double resolution) noexcept {
  return static_cast<int>(std::floor(radius / resolution + 1e-9));
}

int slope_cells(double half_baseline, double resolution) noexcept {
  return std::max(1, static_cast<int>(std::floor(half_baseline / resolution + 1e-9)));
}

void smooth_elevation_in(const GridGeometry& g, std::span<const float> raw, double radius,
                         double min_known_fraction, std::span<float> out,
                         std::span<const CellRect> rects) {
  const int w = g.width;
  const int h = g.height;
  const int k = smoothing_cells(radius, g.resolution);
  // Half-width in x of the disc's row at each dy.
  std::vector<int> half_width(static_cast<std::size_t>(2 * k + 1));
  for (int dy = -k; dy <= k; ++dy) {
    half_width[static_cast<std::size_t>(dy + k)] =
        static_cast<int>(std::floor(std::sqrt(static_cast<double>(k * k - dy * dy)) + 1e-9));
  }
  // A cell's sum adds, for dy = -k..k in order, the sum of its disc's row
  // segment of half-width hw, S_hw(x) = (S_hw-1(x) + v[x - hw]) + v[x + hw]
  // with S_0(x) = v[x] (terms beyond the grid's edge left out): a fixed order
  // over the cells around it, so that away from the edges the value does not
  // depend on where the grid begins (differences of prefix sums along the
  // rows would: they round with what lies before). Each row's S_hw are
  // computed once, then added up the column. Scratch kept between calls (one
  // set per thread: a fresh allocation of this size costs its page faults on
  // every local map).
  struct Scratch {
    std::vector<double> value, seg;
    std::vector<int> known, seg_known, total;
    std::vector<double> acc_sum;
    std::vector<int> acc_known, acc_total;
  };
  thread_local Scratch scratch;
  const auto cells = static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  const auto wn = static_cast<std::size_t>(w);
  scratch.value.resize(cells);
  scratch.known.resize(cells);
  double* const value = scratch.value.data();
  int* const known = scratch.known.data();
  // Bands of at most kBand rows, so that the scratch of the segment sums
  // stays small on a large grid.
  constexpr int kBand = 64;
  std::vector<CellRect> bands;
  for (const CellRect& rect : rects) {
    for (int y = std::max(rect.y0, 0); y < std::min(rect.y1, h); y += kBand)
      bands.push_back({rect.x0, y, rect.x1, std::min({y + kBand, rect.y1, h})});
  }
  for (const CellRect& rect : bands) {
    const int xa = std::max(rect.x0, 0);
    const int xb = std::min(rect.x1, w);
    const int ya = rect.y0;
    const int yb = rect.y1;
    if (xa >= xb || ya >= yb) continue;
    // S_hw for hw = 1..k of rows [r0, r1), columns [xa, xb), one plane per
    // half-width (S_0 is the row itself): plane hw, row r, column x at
    // (hw - 1) * plane + (r - r0) * cols + x - xa.
    const int r0 = std::max(ya - k, 0);
    const int r1 = std::min(yb + k, h);
    const auto cols = static_cast<std::size_t>(xb - xa);
    const auto plane = static_cast<std::size_t>(r1 - r0) * cols;
    const auto planes = static_cast<std::size_t>(k + 1);
    // The known values (unknown ones as 0) and the known flags as numbers,
    // of the cells the rectangle's discs reach.
    const int ca = std::max(xa - k, 0);
    const int cb = std::min(xb + k, w);
    for (int r = r0; r < r1; ++r) {
      const std::size_t row = static_cast<std::size_t>(r) * wn;
      for (int x = ca; x < cb; ++x) {
        const float e = raw[row + static_cast<std::size_t>(x)];
        const bool is_known = !std::isnan(e);
        value[row + static_cast<std::size_t>(x)] = is_known ? static_cast<double>(e) : 0.0;
        known[row + static_cast<std::size_t>(x)] = is_known ? 1 : 0;
      }
    }
    scratch.seg.resize(plane * static_cast<std::size_t>(std::max(k, 1)));
    scratch.seg_known.resize(plane * static_cast<std::size_t>(std::max(k, 1)));
    scratch.total.resize(cols * planes);
    for (int hw = 0; hw <= k; ++hw) {
      int* total = scratch.total.data() + static_cast<std::size_t>(hw) * cols;
      for (int x = xa; x < xb; ++x) {
        total[x - xa] = std::min(x + hw, w - 1) - std::max(x - hw, 0) + 1;
      }
    }
    for (int r = r0; r < r1; ++r) {
      const double* v = value + static_cast<std::size_t>(r) * wn;
      const int* kn = known + static_cast<std::size_t>(r) * wn;
      const std::size_t row = static_cast<std::size_t>(r - r0) * cols;
      for (int hw = 1; hw <= k; ++hw) {
        // S_0 is the row itself.
        const std::size_t at = static_cast<std::size_t>(hw - 1) * plane + row;
        const double* prev = hw == 1 ? v + xa : scratch.seg.data() + (at - plane);
        const int* prev_known = hw == 1 ? kn + xa : scratch.seg_known.data() + (at - plane);
        double* seg = scratch.seg.data() + at;
        int* seg_known = scratch.seg_known.data() + at;
        // Both terms inside the row for x in [lo, hi): there the loop
        // vectorises; at the ends the missing terms are left out.
        const int lo = std::clamp(hw, xa, xb);
        const int hi = std::clamp(w - hw, lo, xb);
        const auto edge = [&](int x) {
          const std::size_t i = static_cast<std::size_t>(x - xa);
          double sum = prev[i];
          int c = prev_known[i];
          if (x - hw >= 0) {
            sum += v[x - hw];
            c += kn[x - hw];
          }
          if (x + hw < w) {
            sum += v[x + hw];
            c += kn[x + hw];
          }
          seg[i] = sum;
          seg_known[i] = c;
        };
        for (int x = xa; x < lo; ++x) edge(x);
        for (int x = lo; x < hi; ++x) {
          const std::size_t i = static_cast<std::size_t>(x - xa);
          seg[i] = (prev[i] + v[x - hw]) + v[x + hw];
          seg_known[i] = prev_known[i] + kn[x - hw] + kn[x + hw];
        }
        for (int x = hi; x < xb; ++x) edge(x);
      }
    }
    scratch.acc_sum.resize(cols);
    scratch.acc_known.resize(cols);
    scratch.acc_total.resize(cols);
    double* const a_sum = scratch.acc_sum.data();
    int* const a_known = scratch.acc_known.data();
    int* const a_total = scratch.acc_total.data();
    for (int y = ya; y < yb; ++y) {
      std::fill(a_sum, a_sum + cols, 0.0);
      std::fill(a_known, a_known + cols, 0);
      std::fill(a_total, a_total + cols, 0);
      for (int dy = std::max(-k, -y); dy <= std::min(k, h - 1 - y); ++dy) {
        const int hw = half_width[static_cast<std::size_t>(dy + k)];
        const std::size_t at = hw == 0 ? 0
                                       : static_cast<std::size_t>(hw - 1) * plane +
                                             static_cast<std::size_t>(y + dy - r0) * cols;
        const std::size_t own =
            static_cast<std::size_t>(y + dy) * wn + static_cast<std::size_t>(xa);
        const double* seg = hw == 0 ? value + own : scratch.seg.data() + at;
        const int* seg_known = hw == 0 ? known + own : scratch.seg_known.data() + at;
        const int* total = scratch.total.data() + static_cast<std::size_t>(hw) * cols;
        for (std::size_t i = 0; i < cols; ++i) {
          a_sum[i] += seg[i];
          a_known[i] += seg_known[i];
          a_total[i] += total[i];
        }
      }
      float* out_row = out.data() + static_cast<std::size_t>(y) * wn + xa;
      for (std::size_t i = 0; i < cols; ++i) {
        // Branch-free (the mean of no value is computed and discarded).
        const int enough =
            static_cast<int>(a_known[i] > 0) &
            static_cast<int>(static_cast<double>(a_known[i]) >= min_known_fraction * a_total[i]);
        const auto mean = static_cast<float>(a_sum[i] / a_known[i]);
        out_row[i] = enough != 0 ? mean : std::numeric_limits<float>::quiet_NaN();
      }
    }
  }
}

}  // namespace detail

void smooth_elevation(const GridGeometry& g, std::span<const float> raw, double radius,
                      double min_known_fraction, std::span<float> out) {
  const detail::CellRect all{0, 0, g.width, g.height};
  detail::smooth_elevation_in(g, raw, radius, min_known_fraction, out, {&all, 1});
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

namespace detail {

void compute_slope_in(const GridGeometry& g, std::span<const float> e, double half_baseline,
                      std::span<float> out, std::span<const CellRect> rects) {
  const int w = g.width;
  const int h = g.height;
  const int k = slope_cells(half_baseline, g.resolution);
  const double inv_span = 1.0 / (k * g.resolution);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const auto wn = static_cast<std::size_t>(w);
  // Rows k above or below the map read as unknown.
  const std::vector<float> unknown_row(wn, nan);
  for (const CellRect& rect : rects) {
    const int xa = std::max(rect.x0, 0);
    const int xb = std::min(rect.x1, w);
    const int inner_lo = std::clamp(k, xa, std::max(xa, xb));
    const int inner_hi = std::clamp(w - k, inner_lo, std::max(inner_lo, xb));
    for (int y = std::max(rect.y0, 0); y < std::min(rect.y1, h); ++y) {
      const float* r = e.data() + static_cast<std::size_t>(y) * wn;
      const float* down = y - k >= 0 ? r - static_cast<std::ptrdiff_t>(k) * w : unknown_row.data();
      const float* up = y + k < h ? r + static_cast<std::ptrdiff_t>(k) * w : unknown_row.data();
      float* o = out.data() + static_cast<std::size_t>(y) * wn;
      const auto edge = [&](int x) {
        const float left = x - k >= 0 ? r[x - k] : nan;
        const float right = x + k < w ? r[x + k] : nan;
        o[x] = slope_of(left, r[x], right, down[x], up[x], inv_span);
      };
      for (int x = xa; x < inner_lo; ++x) edge(x);
      for (int x = inner_lo; x < inner_hi; ++x)
        o[x] = slope_of(r[x - k], r[x], r[x + k], down[x], up[x], inv_span);
      for (int x = inner_hi; x < xb; ++x) edge(x);
    }
  }
}

}  // namespace detail

void compute_slope(const GridGeometry& g, std::span<const float> e, double half_baseline,
                   std::span<float> out) {
  const detail::CellRect all{0, 0, g.width, g.height};
  detail::compute_slope_in(g, e, half_baseline, out, {&all, 1});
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
