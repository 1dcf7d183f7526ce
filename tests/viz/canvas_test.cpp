#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include <clfnav/viz/canvas.hpp>
#include <clfnav/viz/path.hpp>

namespace clfnav::viz {
namespace {

TEST(Bounds, AroundAndPadding) {
  const std::vector<Vec2> pts{{1, 2}, {-3, 5}, {0, -1}};
  const Bounds b = Bounds::around(pts);
  EXPECT_EQ(b.x_min, -3.0);
  EXPECT_EQ(b.x_max, 1.0);
  EXPECT_EQ(b.y_min, -1.0);
  EXPECT_EQ(b.y_max, 5.0);
  const Bounds p = b.padded(1.0);
  EXPECT_EQ(p.x_min, -4.0);
  EXPECT_EQ(p.y_max, 6.0);
}

TEST(Axes, EqualAspectMapsOneMetreToTheSamePixelsOnBothAxes) {
  Canvas canvas(400, 300);
  Axes axes = canvas.axes({0, 0, 400, 300}, {0, 10, 0, 2});
  const Vec2 o = axes.to_pixel({0, 0});
  const Vec2 x1 = axes.to_pixel({1, 0});
  const Vec2 y1 = axes.to_pixel({0, 1});
  EXPECT_NEAR(x1.x - o.x, o.y - y1.y, 1e-9);  // y up in data is up on screen
  EXPECT_GT(o.y, y1.y);
}

TEST(Canvas, WritesAPngFile) {
  const std::string path = ::testing::TempDir() + "/clfnav_canvas_test.png";
  Canvas canvas(200, 150);
  Axes axes = canvas.axes({0, 0, 200, 150}, {-1, 1, -1, 1});
  axes.grid();
  const std::vector<Pose2> poses{{-0.5, -0.5, 0.0}, {0.0, 0.0, 0.5}, {0.5, 0.3, 1.0}};
  draw_posed_path(axes, poses, palette(0), 0.3, 0.2);
  axes.finish();
  canvas.save_png(path);
  std::ifstream file(path, std::ios::binary);
  char magic[8] = {};
  file.read(magic, 8);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  std::remove(path.c_str());
}

TEST(Canvas, BadSizeAndBadPathAreClearErrors) {
  EXPECT_THROW(Canvas(0, 100), std::invalid_argument);
  Canvas canvas(32, 32);
  try {
    canvas.save_png("/nonexistent-dir/x.png");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent-dir/x.png"), std::string::npos);
  }
}

}  // namespace
}  // namespace clfnav::viz
