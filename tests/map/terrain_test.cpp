#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include <clfnav/core/random.hpp>
#include <clfnav/map/terrain.hpp>

namespace clfnav::map {
namespace {

constexpr float kNan = std::numeric_limits<float>::quiet_NaN();

/// Naive disc average, written independently of the library's row spans.
std::vector<float> naive_smooth(const GridGeometry& g, const std::vector<float>& raw, double radius,
                                double fraction) {
  std::vector<float> out(g.cell_count());
  const int k = static_cast<int>(std::floor(radius / g.resolution + 1e-9));
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      double sum = 0.0;
      int known = 0;
      int total = 0;
      for (int dy = -k; dy <= k; ++dy) {
        for (int dx = -k; dx <= k; ++dx) {
          if (dx * dx + dy * dy > k * k) continue;
          const CellIndex c{x + dx, y + dy};
          if (!g.contains(c)) continue;
          ++total;
          const float v = raw[g.linear(c)];
          if (!std::isnan(v)) {
            sum += v;
            ++known;
          }
        }
      }
      out[g.linear({x, y})] =
          known > 0 && known >= fraction * total ? static_cast<float>(sum / known) : kNan;
    }
  }
  return out;
}

TEST(Smoothing, MatchesNaiveDiscAverage) {
  Rng rng(51);
  for (int trial = 0; trial < 20; ++trial) {
    const GridGeometry g{0.05, {0, 0}, 17 + trial, 23};
    std::vector<float> raw(g.cell_count());
    for (float& v : raw) v = rng.bernoulli(0.3) ? kNan : static_cast<float>(rng.uniform(-1, 1));
    const double radius = rng.uniform(0.0, 0.3);
    const double fraction = rng.uniform(0.0, 1.0);
    std::vector<float> out(g.cell_count());
    smooth_elevation(g, raw, radius, fraction, out);
    const std::vector<float> expected = naive_smooth(g, raw, radius, fraction);
    for (std::size_t i = 0; i < out.size(); ++i) {
      if (std::isnan(expected[i])) {
        ASSERT_TRUE(std::isnan(out[i])) << "trial " << trial << " cell " << i;
      } else {
        ASSERT_NEAR(out[i], expected[i], 1e-5) << "trial " << trial << " cell " << i;
      }
    }
  }
}

// What the incremental local map relies on: away from the border (k cells,
// k = floor(radius / resolution)), a smoothed value is a function of the cells
// around it, bit for bit, wherever the grid was cropped; so is the slope
// k + max(1, k) cells in.
TEST(Smoothing, InnerValuesDoNotDependOnWhereTheGridBegins) {
  Rng rng(52);
  for (int trial = 0; trial < 10; ++trial) {
    const GridGeometry big{0.05, {0, 0}, 60, 50};
    std::vector<float> raw(big.cell_count());
    for (float& v : raw) v = rng.bernoulli(0.2) ? kNan : static_cast<float>(rng.uniform(-3, 3));
    const double radius = rng.uniform(0.0, 0.3);
    const int x0 = 1 + trial;
    const int y0 = 2 + trial / 2;
    const GridGeometry crop{0.05, {0, 0}, 37, 31};
    std::vector<float> crop_raw(crop.cell_count());
    for (int y = 0; y < crop.height; ++y) {
      for (int x = 0; x < crop.width; ++x) {
        crop_raw[crop.linear({x, y})] = raw[big.linear({x0 + x, y0 + y})];
      }
    }
    std::vector<float> s_big(big.cell_count()), s_crop(crop.cell_count());
    std::vector<float> g_big(big.cell_count()), g_crop(crop.cell_count());
    smooth_elevation(big, raw, radius, 0.5, s_big);
    smooth_elevation(crop, crop_raw, radius, 0.5, s_crop);
    compute_slope(big, s_big, radius, g_big);
    compute_slope(crop, s_crop, radius, g_crop);
    const int k = static_cast<int>(std::floor(radius / 0.05 + 1e-9));
    const int m = k + std::max(1, k);
    for (int y = k; y < crop.height - k; ++y) {
      for (int x = k; x < crop.width - k; ++x) {
        const float a = s_crop[crop.linear({x, y})];
        const float b = s_big[big.linear({x0 + x, y0 + y})];
        ASSERT_TRUE(std::memcmp(&a, &b, sizeof a) == 0)
            << "trial " << trial << " " << x << "," << y;
        if (x < m || y < m || x >= crop.width - m || y >= crop.height - m) continue;
        const float c = g_crop[crop.linear({x, y})];
        const float d = g_big[big.linear({x0 + x, y0 + y})];
        ASSERT_TRUE(std::memcmp(&c, &d, sizeof c) == 0)
            << "trial " << trial << " " << x << "," << y;
      }
    }
  }
}

TEST(Smoothing, FlatStaysFlatAndMostlyUnknownBecomesUnknown) {
  const GridGeometry g{0.05, {0, 0}, 20, 20};
  std::vector<float> raw(g.cell_count(), 1.5f);
  std::vector<float> out(g.cell_count());
  smooth_elevation(g, raw, 0.1, 0.2, out);
  for (float v : out) ASSERT_FLOAT_EQ(v, 1.5f);
  // One known cell amid unknowns: 1 of 13 disc cells known < 20 %.
  std::fill(raw.begin(), raw.end(), kNan);
  raw[g.linear({10, 10})] = 1.0f;
  smooth_elevation(g, raw, 0.1, 0.2, out);
  EXPECT_TRUE(std::isnan(out[g.linear({10, 10})]));
}

TEST(Slope, PlaneHasItsGradientMagnitude) {
  const GridGeometry g{0.1, {0, 0}, 30, 20};
  std::vector<float> e(g.cell_count());
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const Vec2 c = g.center({x, y});
      e[g.linear({x, y})] = static_cast<float>(0.3 * c.x - 0.4 * c.y + 2.0);
    }
  }
  std::vector<float> s(g.cell_count());
  for (double baseline : {0.0, 0.1, 0.3}) {
    compute_slope(g, e, baseline, s);
    for (float v : s) ASSERT_NEAR(v, 0.5, 1e-4);  // includes one-sided borders
  }
  e[g.linear({5, 5})] = kNan;
  compute_slope(g, e, 0.0, s);
  EXPECT_TRUE(std::isnan(s[g.linear({5, 5})]));
  EXPECT_NEAR(s[g.linear({6, 5})], 0.5, 1e-4);  // one-sided next to the unknown
}

struct Scene {
  GridGeometry g{0.05, {0, 0}, 60, 60};
  std::vector<float> raw, smoothed, slope, explicit_obstacle;
  std::vector<CellClass> classes;
  void derive(const TerrainParams& p) {
    smoothed.resize(g.cell_count());
    slope.resize(g.cell_count());
    classes.resize(g.cell_count());
    smooth_elevation(g, raw, p.smoothing_radius, p.min_known_fraction, smoothed);
    compute_slope(g, smoothed, p.smoothing_radius, slope);
    classify_cells(g, raw, smoothed, slope, explicit_obstacle, p, classes);
  }
  CellClass at(int x, int y) const { return classes[g.linear({x, y})]; }
};

TEST(Classification, BoxesHolesStepsAndUnknowns) {
  Scene s;
  s.raw.assign(s.g.cell_count(), 0.0f);
  // A 0.5 m box in [10, 20) x [10, 20).
  for (int y = 10; y < 20; ++y) {
    for (int x = 10; x < 20; ++x) s.raw[s.g.linear({x, y})] = 0.5f;
  }
  // An unknown pit of radius 6 cells at (40, 40).
  for (int y = 0; y < 60; ++y) {
    for (int x = 0; x < 60; ++x) {
      if ((x - 40) * (x - 40) + (y - 40) * (y - 40) <= 36) s.raw[s.g.linear({x, y})] = kNan;
    }
  }
  // One isolated unknown cell: filled in by smoothing, walkable at a cost.
  s.raw[s.g.linear({5, 50})] = kNan;
  s.explicit_obstacle.assign(s.g.cell_count(), 0.0f);
  s.explicit_obstacle[s.g.linear({50, 5})] = 1.0f;
  TerrainParams p;
  s.derive(p);
  EXPECT_EQ(s.at(10, 15), CellClass::kObstacle);  // box edge: step 0.5 > 0.3
  EXPECT_EQ(s.at(9, 15), CellClass::kObstacle);   // floor next to it
  EXPECT_EQ(s.at(40, 40), CellClass::kHole);
  EXPECT_EQ(s.at(5, 50), CellClass::kUnknown);
  EXPECT_EQ(s.at(50, 5), CellClass::kObstacle);
  EXPECT_EQ(s.at(2, 2), CellClass::kFree);
  EXPECT_EQ(s.at(30, 5), CellClass::kFree);
  // The box top is only blocked as a whole with an absolute elevation limit.
  EXPECT_EQ(s.at(15, 15), CellClass::kFree);
  p.max_elevation = 0.3;
  s.derive(p);
  EXPECT_EQ(s.at(15, 15), CellClass::kObstacle);
}

/// classify_cells' reference, cell by cell and written from the documented
/// rules: explicit obstacles; unknown after smoothing -> hole; too steep, too
/// high or a step to a 4-neighbour -> obstacle; raw unknown -> unknown; then
/// holes whose every cell has a known cell closer than min_hole_radius (by
/// the distance transform) become unknown, and holes grow over raw-unknown
/// unknown cells.
std::vector<CellClass> naive_classify(const Scene& s, const TerrainParams& p) {
  const GridGeometry& g = s.g;
  std::vector<CellClass> out(g.cell_count());
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const std::size_t i = g.linear({x, y});
      const float v = s.raw[i];
      bool step = false;
      for (const CellIndex n :
           {CellIndex{x - 1, y}, CellIndex{x + 1, y}, CellIndex{x, y - 1}, CellIndex{x, y + 1}}) {
        if (!g.contains(n) || std::isnan(v)) continue;
        const float nv = s.raw[g.linear(n)];
        if (!std::isnan(nv) && std::abs(nv - v) > static_cast<float>(p.max_step_height))
          step = true;
      }
      const bool too_high = static_cast<double>(s.smoothed[i]) > p.max_elevation ||
                            (!std::isnan(v) && static_cast<double>(v) > p.max_elevation);
      if (!s.explicit_obstacle.empty() && s.explicit_obstacle[i] > 0.5f) {
        out[i] = CellClass::kObstacle;
      } else if (std::isnan(s.smoothed[i])) {
        out[i] = CellClass::kHole;
      } else if (static_cast<double>(s.slope[i]) > p.max_slope || too_high || step) {
        out[i] = CellClass::kObstacle;
      } else {
        out[i] = std::isnan(v) ? CellClass::kUnknown : CellClass::kFree;
      }
    }
  }
  std::vector<std::uint8_t> known(g.cell_count());
  for (std::size_t i = 0; i < known.size(); ++i) known[i] = std::isnan(s.smoothed[i]) ? 0 : 1;
  std::vector<float> depth(g.cell_count());
  distance_to_sites(g, known, depth);
  // Regions by repeated relabelling (slow and obvious).
  std::vector<int> label(g.cell_count(), -1);
  for (std::size_t i = 0; i < label.size(); ++i)
    if (out[i] == CellClass::kHole) label[i] = static_cast<int>(i);
  for (bool changed = true; changed;) {
    changed = false;
    for (int y = 0; y < g.height; ++y) {
      for (int x = 0; x < g.width; ++x) {
        const std::size_t i = g.linear({x, y});
        if (label[i] < 0) continue;
        for (const CellIndex n :
             {CellIndex{x - 1, y}, CellIndex{x + 1, y}, CellIndex{x, y - 1}, CellIndex{x, y + 1}}) {
          if (g.contains(n) && label[g.linear(n)] >= 0 && label[g.linear(n)] < label[i]) {
            label[i] = label[g.linear(n)];
            changed = true;
          }
        }
      }
    }
  }
  std::vector<float> widest(g.cell_count(), 0.0f);
  for (std::size_t i = 0; i < label.size(); ++i) {
    if (label[i] >= 0) {
      auto& w = widest[static_cast<std::size_t>(label[i])];
      w = std::max(w, depth[i]);
    }
  }
  for (std::size_t i = 0; i < label.size(); ++i) {
    if (label[i] >= 0 &&
        static_cast<double>(widest[static_cast<std::size_t>(label[i])]) < p.min_hole_radius)
      out[i] = CellClass::kUnknown;
  }
  for (bool changed = true; changed;) {
    changed = false;
    for (int y = 0; y < g.height; ++y) {
      for (int x = 0; x < g.width; ++x) {
        const std::size_t i = g.linear({x, y});
        if (out[i] != CellClass::kUnknown || !std::isnan(s.raw[i])) continue;
        for (const CellIndex n :
             {CellIndex{x - 1, y}, CellIndex{x + 1, y}, CellIndex{x, y - 1}, CellIndex{x, y + 1}}) {
          if (g.contains(n) && out[g.linear(n)] == CellClass::kHole) {
            out[i] = CellClass::kHole;
            changed = true;
            break;
          }
        }
      }
    }
  }
  return out;
}

TEST(Classification, MatchesANaiveReferenceOnRandomTerrain) {
  // Unknown blobs of every size (some narrower than min_hole_radius, some
  // touching the border), steps, spikes and explicit obstacles.
  Rng rng(91);
  std::size_t holes = 0;
  std::size_t demoted_somewhere = 0;
  for (int trial = 0; trial < 30; ++trial) {
    Scene s;
    s.raw.resize(s.g.cell_count());
    for (std::size_t i = 0; i < s.raw.size(); ++i)
      s.raw[i] = static_cast<float>(rng.uniform(-0.02, 0.02));
    for (int blob = 0; blob < 6; ++blob) {
      const double cx = rng.uniform(0.0, 60.0);
      const double cy = rng.uniform(0.0, 60.0);
      const double r = rng.uniform(0.5, 9.0);
      const double h = rng.uniform01() < 0.3 ? rng.uniform(0.2, 0.6) : kNan;
      for (int y = 0; y < 60; ++y) {
        for (int x = 0; x < 60; ++x) {
          if ((x - cx) * (x - cx) + (y - cy) * (y - cy) <= r * r)
            s.raw[s.g.linear({x, y})] = static_cast<float>(h);
        }
      }
    }
    s.explicit_obstacle.assign(s.g.cell_count(), 0.0f);
    for (int k = 0; k < 20; ++k) s.explicit_obstacle[rng.uniform_index(s.g.cell_count())] = 1.0f;
    TerrainParams p;
    p.min_hole_radius = rng.uniform(0.0, 0.4);
    s.derive(p);
    const std::vector<CellClass> expected = naive_classify(s, p);
    for (std::size_t i = 0; i < expected.size(); ++i) {
      ASSERT_EQ(s.classes[i], expected[i])
          << "trial " << trial << " cell (" << i % 60 << ", " << i / 60 << ")";
    }
    for (CellClass c : expected) holes += c == CellClass::kHole ? 1 : 0;
    for (std::size_t i = 0; i < expected.size(); ++i)
      demoted_somewhere += (std::isnan(s.smoothed[i]) && expected[i] == CellClass::kUnknown);
  }
  EXPECT_GT(holes, 1000u);
  EXPECT_GT(demoted_somewhere, 20u);
}

TEST(Classification, NoiseAndModerateSlopesStayFree) {
  Scene s;
  Rng rng(52);
  s.raw.resize(s.g.cell_count());
  for (int y = 0; y < 60; ++y) {
    for (int x = 0; x < 60; ++x) {
      // 0.5 slope plus +-0.1 m uniform noise (REFERENCE.md section 7).
      s.raw[s.g.linear({x, y})] = static_cast<float>(0.5 * x * 0.05 + rng.uniform(-0.1, 0.1));
    }
  }
  s.derive(TerrainParams{});
  std::size_t blocked = 0;
  for (CellClass c : s.classes) blocked += is_walkable(c) ? 0 : 1;
  EXPECT_EQ(blocked, 0u);
}

/// Brute-force clearance: distance to the nearest blocked centre.
std::vector<float> naive_clearance(const GridGeometry& g, const std::vector<CellClass>& classes) {
  std::vector<float> out(g.cell_count(), std::numeric_limits<float>::infinity());
  for (std::size_t i = 0; i < g.cell_count(); ++i) {
    const CellIndex a = g.cell(i);
    for (std::size_t j = 0; j < g.cell_count(); ++j) {
      if (is_walkable(classes[j])) continue;
      const CellIndex b = g.cell(j);
      const double d = std::hypot(a.x - b.x, a.y - b.y) * g.resolution;
      out[i] = std::min(out[i], static_cast<float>(d));
    }
  }
  return out;
}

TEST(Clearance, MatchesBruteForceOnRandomMaps) {
  Rng rng(53);
  for (int trial = 0; trial < 30; ++trial) {
    const GridGeometry g{0.05,
                         {0, 0},
                         5 + static_cast<int>(rng.uniform_index(40)),
                         5 + static_cast<int>(rng.uniform_index(40))};
    std::vector<CellClass> classes(g.cell_count(), CellClass::kFree);
    const double density = rng.uniform(0.0, 0.2);
    for (auto& c : classes) {
      if (rng.bernoulli(density))
        c = rng.bernoulli(0.5) ? CellClass::kObstacle : CellClass::kHole;
      else if (rng.bernoulli(0.1))
        c = CellClass::kUnknown;
    }
    std::vector<float> out(g.cell_count());
    clearance_transform(g, classes, out);
    const std::vector<float> expected = naive_clearance(g, classes);
    for (std::size_t i = 0; i < out.size(); ++i) {
      if (std::isinf(expected[i])) {
        ASSERT_TRUE(std::isinf(out[i]));
      } else {
        ASSERT_NEAR(out[i], expected[i], 1e-5) << "trial " << trial << " cell " << i;
      }
    }
  }
}

TEST(Traversability, IsTheDocumentedIntegrand) {
  const GridGeometry g{0.1, {0, 0}, 3, 1};
  const std::vector<float> e{1.0f, 2.0f, 3.0f};
  const std::vector<float> s{0.1f, 0.2f, 0.3f};
  const std::vector<CellClass> c{CellClass::kFree, CellClass::kUnknown, CellClass::kObstacle};
  TerrainParams p;
  p.k_s = 2.0;
  p.k_r = 0.5;
  std::vector<float> out(3);
  traversability_cost(g, e, s, c, p, out);
  // (1 + k_r)(C_e - e_ref) + k_s C_s, e_ref = 1 (the lowest walkable cell).
  EXPECT_NEAR(out[0], 0.0 + 2.0 * 0.1, 1e-6);
  EXPECT_NEAR(out[1], 1.5 * 1.0 + 2.0 * 0.2 + 2.0, 1e-6);
  EXPECT_EQ(out[2], 10.0f);
  for (float v : out) EXPECT_GE(v, 0.0f);
}

// The paper's term C_e + k_r (C_e - z_r) ranks cells the same whatever the robot's
// height: lower ground is cheaper whether the robot stands above or below
// it, and differences between cells are (1 + k_r) times their elevation
// differences (the valley preference the absolute value |C_e - z_r| lost).
TEST(Traversability, CellsDifferByOnePlusKrTimesTheirElevations) {
  Rng rng(11);
  for (int trial = 0; trial < 50; ++trial) {
    const int n = 16;
    const GridGeometry g{0.1, {0, 0}, n, 1};
    std::vector<float> e(n);
    for (float& v : e) v = static_cast<float>(rng.uniform(-2.0, 2.0));
    const std::vector<float> s(n, 0.0f);
    const std::vector<CellClass> c(n, CellClass::kFree);
    TerrainParams p;
    p.k_r = rng.uniform(0.0, 3.0);
    std::vector<float> out(n);
    traversability_cost(g, e, s, c, p, out);
    for (int i = 0; i < n; ++i) {
      ASSERT_GE(out[i], 0.0f);
      for (int j = 0; j < n; ++j) {
        const double paper_difference = (e[i] + p.k_r * e[i]) - (e[j] + p.k_r * e[j]);
        ASSERT_NEAR(out[i] - out[j], paper_difference, 1e-4) << "trial " << trial;
      }
    }
  }
}

TEST(TerrainParams, Validation) {
  TerrainParams p;
  EXPECT_FALSE(p.validate());
  p.max_slope = 0.0;
  EXPECT_NE(p.validate()->find("map.max_slope = 0"), std::string::npos);
  p = {};
  p.k_r = -1.0;
  EXPECT_NE(p.validate()->find("map.k_r = -1"), std::string::npos);
  EXPECT_EQ(to_string(CellClass::kShadow), "shadow");
}

}  // namespace
}  // namespace clfnav::map
