#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include <clfnav/core/validate.hpp>
#include <clfnav/worlds/movers.hpp>

namespace clfnav::worlds {
namespace {

TEST(MoverPath, WalksItsWaypointsAtItsSpeedInEachMode) {
  const std::vector<Vec2> pts{{0.0, 0.0}, {4.0, 0.0}, {4.0, 2.0}};
  const MoverPath loop(pts, 0.3, 1.0, MoverMode::kLoop, 0.0);
  EXPECT_EQ(loop.position(0.0), (Vec2{0.0, 0.0}));
  EXPECT_EQ(loop.position(5.0), (Vec2{4.0, 1.0}));
  // The loop closes back to the first point: length 4 + 2 + sqrt(20).
  const double length = 6.0 + std::sqrt(20.0);
  EXPECT_NEAR((loop.position(length) - Vec2{0.0, 0.0}).norm(), 0.0, 1e-9);
  EXPECT_NEAR((loop.position(length + 1.0) - Vec2{1.0, 0.0}).norm(), 0.0, 1e-9);
  const MoverPath back(pts, 0.3, 1.0, MoverMode::kBackAndForth, 0.0);
  EXPECT_NEAR((back.position(7.0) - Vec2{4.0, 1.0}).norm(), 0.0, 1e-9);  // on its way back
  EXPECT_NEAR((back.velocity(7.0) - Vec2{0.0, -1.0}).norm(), 0.0, 1e-9);
  const MoverPath once(pts, 0.3, 1.0, MoverMode::kOnce, 2.0);
  EXPECT_EQ(once.position(1.0), (Vec2{0.0, 0.0}));  // waits until its start time
  EXPECT_EQ(once.velocity(1.0), (Vec2{0.0, 0.0}));
  EXPECT_EQ(once.position(100.0), (Vec2{4.0, 2.0}));  // then stands at its end
  EXPECT_EQ(once.velocity(100.0), (Vec2{0.0, 0.0}));
  // Property: between samples it moves at its speed (or less, at corners).
  for (double t = 0.0; t < 30.0; t += 0.37) {
    const double step = (loop.position(t + 0.01) - loop.position(t)).norm();
    ASSERT_LE(step, 0.01 + 1e-9) << "t = " << t;
    ASSERT_NEAR(loop.velocity(t).norm(), 1.0, 1e-9) << "t = " << t;
  }
}

TEST(MoverSpec, RefusesBadEntriesWithTheirField) {
  MoverSpec s;
  EXPECT_NE(s.validate()->find("at least 2 waypoints"), std::string::npos);
  s.waypoints = {{0.0, 0.0}, {1.0, 0.0}};
  EXPECT_FALSE(s.validate());
  s.radius = 0.0;
  EXPECT_NE(s.validate()->find("movers.radius = 0"), std::string::npos);
  s.radius = 0.3;
  s.speed = -1.0;
  EXPECT_NE(s.validate()->find("movers.speed = -1"), std::string::npos);
  MoverSpec r;
  r.mode = MoverMode::kRandom;
  EXPECT_NE(r.validate()->find("movers.region"), std::string::npos);
  r.region_max = {5.0, 5.0};
  EXPECT_FALSE(r.validate());
  EXPECT_THROW((void)make_movers({s}, {}, 10.0, 1), ParameterError);
}

// Random walkers: inside their region, every leg free by the predicate,
// long enough for the run, the same for the same seed, others for another.
TEST(MakeMovers, RandomWalkersStayFreeAndAreSeeded) {
  MoverSpec r;
  r.mode = MoverMode::kRandom;
  r.count = 3;
  r.speed = 0.5;
  r.region_min = {0.0, 0.0};
  r.region_max = {10.0, 10.0};
  // A wall along x = 5 for y < 8: legs may not cross it there.
  const SegmentFree free = [](Vec2 a, Vec2 b, double) {
    for (int i = 0; i <= 50; ++i) {
      const Vec2 p = a + (i / 50.0) * (b - a);
      if (std::abs(p.x - 5.0) < 0.3 && p.y < 8.0) return false;
    }
    return true;
  };
  const std::vector<MoverPath> a = make_movers({r}, free, 60.0, 7);
  const std::vector<MoverPath> b = make_movers({r}, free, 60.0, 7);
  const std::vector<MoverPath> c = make_movers({r}, free, 60.0, 8);
  ASSERT_EQ(a.size(), 3u);
  for (std::size_t k = 0; k < a.size(); ++k) {
    const auto& pts = a[k].points();
    EXPECT_EQ(pts, b[k].points());
    double length = 0.0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      EXPECT_GE(pts[i].x, 0.0);
      EXPECT_LT(pts[i].x, 10.0);
      if (i > 0) {
        EXPECT_TRUE(free(pts[i - 1], pts[i], 0.3));
        length += (pts[i] - pts[i - 1]).norm();
      }
    }
    EXPECT_GE(length, 0.5 * 60.0);
  }
  EXPECT_NE(a[0].points(), c[0].points());
  const SegmentFree nowhere = [](Vec2, Vec2, double) {
    return false;
  };
  EXPECT_THROW((void)make_movers({r}, nowhere, 60.0, 7), ParameterError);
}

}  // namespace
}  // namespace clfnav::worlds
