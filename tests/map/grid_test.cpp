#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include <clfnav/core/random.hpp>
#include <clfnav/map/grid.hpp>

namespace clfnav::map {
namespace {

GridGeometry geometry() {
  return {0.1, {-1.0, 2.0}, 40, 30};
}

TEST(GridGeometry, Validation) {
  EXPECT_FALSE(geometry().validate());
  GridGeometry g = geometry();
  g.resolution = -0.1;
  EXPECT_NE(g.validate()->find("grid_geometry.resolution = -0.1"), std::string::npos);
  g = geometry();
  g.width = 0;
  EXPECT_EQ(g.validate(), "grid_geometry.width = 0 is invalid: must be in [1, 65536]");
  g = geometry();
  g.origin.x = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(g.validate());
  EXPECT_THROW(GridMap{g}, ParameterError);
}

TEST(GridGeometry, CellSquaresAreHalfOpen) {
  const GridGeometry g = geometry();
  // The origin is the outer corner of cell (0, 0).
  EXPECT_EQ(g.cell_of({-1.0, 2.0}), (CellIndex{0, 0}));
  EXPECT_EQ(g.cell_of({-0.95, 2.05}), (CellIndex{0, 0}));
  EXPECT_EQ(g.cell_of({-0.9, 2.0}), (CellIndex{1, 0}));
  EXPECT_EQ(g.cell_of({-1.0 - 1e-6, 2.0}), (CellIndex{-1, 0}));
  // Within 1e-9 cell of a boundary snaps onto it (decimal coordinates).
  EXPECT_EQ(g.cell_of({std::nextafter(-1.0, -2.0), 2.0}), (CellIndex{0, 0}));
  // The far edges belong to no cell of the grid.
  EXPECT_TRUE(g.cell_at({-1.0 + 4.0 - 1e-9, 2.0 + 3.0 - 1e-9}).has_value());
  EXPECT_FALSE(g.cell_at({-1.0 + 4.0, 2.5}).has_value());
  EXPECT_FALSE(g.cell_at({0.0, 2.0 + 3.0}).has_value());
  EXPECT_FALSE(g.cell_at({-1.0001, 2.5}).has_value());
}

TEST(GridGeometry, CentersAndLinearIndices) {
  const GridGeometry g = geometry();
  const Vec2 c = g.center({0, 0});
  EXPECT_NEAR(c.x, -0.95, 1e-12);
  EXPECT_NEAR(c.y, 2.05, 1e-12);
  EXPECT_EQ(g.linear({3, 2}), 2u * 40u + 3u);
  EXPECT_EQ(g.cell(83), (CellIndex{3, 2}));
  EXPECT_NEAR(g.size_x(), 4.0, 1e-12);
  EXPECT_NEAR(g.size_y(), 3.0, 1e-12);
}

TEST(GridGeometry, RoundTrips) {
  const GridGeometry g = geometry();
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const CellIndex c{x, y};
      ASSERT_EQ(g.cell_of(g.center(c)), c);
      ASSERT_EQ(g.cell(g.linear(c)), c);
    }
  }
  Rng rng(41);
  for (int i = 0; i < 10000; ++i) {
    const Vec2 p{rng.uniform(-1.0, 3.0), rng.uniform(2.0, 5.0)};
    const auto c = g.cell_at(p);
    ASSERT_TRUE(c.has_value());
    const Vec2 center = g.center(*c);
    ASSERT_LE(std::abs(center.x - p.x), 0.05 + 1e-12);
    ASSERT_LE(std::abs(center.y - p.y), 0.05 + 1e-12);
  }
}

TEST(GridGeometry, NonFiniteAndFarPositionsAreOutside) {
  const GridGeometry g = geometry();
  EXPECT_FALSE(g.cell_at({std::numeric_limits<double>::quiet_NaN(), 2.5}).has_value());
  EXPECT_FALSE(g.cell_at({1e300, 2.5}).has_value());
  EXPECT_FALSE(g.cell_at({-1e300, -1e300}).has_value());
}

TEST(GridMap, LayersByNameAndId) {
  GridMap m(geometry());
  const LayerId e = m.add_layer("elevation");
  const LayerId o = m.add_layer("obstacle", 0.0f);
  EXPECT_TRUE(std::isnan(m.at(e, {1, 1})));
  EXPECT_EQ(m.at(o, {1, 1}), 0.0f);
  m.at(e, {1, 1}) = 2.5f;
  EXPECT_EQ(m.layer(e)[m.geometry().linear({1, 1})], 2.5f);
  EXPECT_EQ(m.layer_id("obstacle"), o);
  EXPECT_EQ(m.ensure_layer("obstacle"), o);
  EXPECT_FALSE(m.find_layer("nope"));
  EXPECT_THROW(m.add_layer("elevation"), std::invalid_argument);
  EXPECT_THROW(m.add_layer(""), std::invalid_argument);
  try {
    (void)m.layer_id("slope");
    FAIL();
  } catch (const std::out_of_range& err) {
    EXPECT_NE(std::string(err.what()).find("no layer 'slope' (layers: elevation, obstacle)"),
              std::string::npos);
  }
  EXPECT_EQ(m.layer_names().size(), 2u);
}

}  // namespace
}  // namespace clfnav::map
