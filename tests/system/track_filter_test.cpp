// system::TrackFilter: the moving obstacles' tracks smoothed across planning
// cycles (a constant-velocity Kalman filter per track).
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include <clfnav/core/random.hpp>
#include <clfnav/system/track_filter.hpp>

namespace clfnav::system {
namespace {

using planning::MovingObstacle;

/// A person walking at constant velocity, reported every 0.2 s with the
/// filter's own noise model.
struct Walker {
  Vec2 start{1.0, 2.0};
  Vec2 velocity{-0.7, 0.1};
  Vec2 at(double t) const { return start + t * velocity; }
};

TEST(TrackFilter, SmoothsTheVelocityOfAConstantVelocityObstacle) {
  const TrackFilterParams params;
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    Rng rng(seed);
    TrackFilter filter(params);
    const Walker w;
    double raw = 0.0;
    double smoothed = 0.0;
    int n = 0;
    for (int k = 0; k < 60; ++k) {
      const double t = 0.2 * k;
      const MovingObstacle report{w.at(t) + Vec2{rng.normal(0.0, params.position_noise),
                                                 rng.normal(0.0, params.position_noise)},
                                  w.velocity + Vec2{rng.normal(0.0, params.velocity_noise),
                                                    rng.normal(0.0, params.velocity_noise)},
                                  0.3, 7};
      const std::vector<MovingObstacle> out = filter.update(t, std::vector{report});
      ASSERT_EQ(out.size(), 1U);
      EXPECT_EQ(out[0].id, 7U);
      EXPECT_EQ(out[0].radius, 0.3);
      if (k < 10) continue;  // settled
      raw += (report.velocity - w.velocity).squared_norm();
      smoothed += (out[0].velocity - w.velocity).squared_norm();
      ++n;
    }
    EXPECT_EQ(filter.size(), 1U);
    // The filtered velocity's error is well below the report's.
    EXPECT_LT(std::sqrt(smoothed / n), 0.7 * std::sqrt(raw / n)) << "seed " << seed;
  }
}

TEST(TrackFilter, FollowsAChangeOfVelocity) {
  TrackFilter filter;
  // Exact reports: 2 s at +x, then 3 s at +y; the filter catches up.
  Vec2 p{0.0, 0.0};
  Vec2 out_v;
  for (int k = 0; k <= 25; ++k) {
    const double t = 0.2 * k;
    const Vec2 v = t < 2.0 ? Vec2{0.7, 0.0} : Vec2{0.0, 0.7};
    if (k > 0) p = p + 0.2 * v;
    out_v = filter.update(t, std::vector{MovingObstacle{p, v, 0.3, 1}})[0].velocity;
  }
  EXPECT_LT((out_v - Vec2{0.0, 0.7}).norm(), 0.05);
}

TEST(TrackFilter, AssociatesReportsWithoutIdsByNearestNeighbour) {
  TrackFilter filter;
  // Two people without ids walking apart, reported in either order.
  const Walker a{{0.0, 0.0}, {0.5, 0.0}};
  const Walker b{{0.0, 3.0}, {-0.5, 0.0}};
  std::uint64_t id_a = 0;
  std::uint64_t id_b = 0;
  for (int k = 0; k < 20; ++k) {
    const double t = 0.2 * k;
    std::vector<MovingObstacle> reports{{a.at(t), a.velocity, 0.3}, {b.at(t), b.velocity, 0.3}};
    const bool swapped = k % 2 == 1;
    if (swapped) std::swap(reports[0], reports[1]);
    const std::vector<MovingObstacle> out = filter.update(t, reports);
    const MovingObstacle& oa = out[swapped ? 1 : 0];
    const MovingObstacle& ob = out[swapped ? 0 : 1];
    if (k == 0) {
      id_a = oa.id;
      id_b = ob.id;
      EXPECT_NE(id_a, 0U);
      EXPECT_NE(id_a, id_b);
    }
    EXPECT_EQ(oa.id, id_a) << "cycle " << k;
    EXPECT_EQ(ob.id, id_b) << "cycle " << k;
  }
  EXPECT_EQ(filter.size(), 2U);
  // A report far from both starts a third track.
  const std::vector<MovingObstacle> far{{{10.0, 10.0}, {0.0, 0.0}, 0.3}};
  const std::uint64_t id_c = filter.update(4.0, far)[0].id;
  EXPECT_NE(id_c, id_a);
  EXPECT_NE(id_c, id_b);
  EXPECT_EQ(filter.size(), 3U);
  // Tracks not reported for max_age are dropped.
  (void)filter.update(4.0 + 2.0 * TrackFilterParams{}.max_age, far);
  EXPECT_EQ(filter.size(), 1U);
}

TEST(TrackFilter, DisabledPassesTheReportsThrough) {
  TrackFilterParams off;
  off.enabled = false;
  TrackFilter filter(off);
  const std::vector<MovingObstacle> reports{{{1.0, 2.0}, {0.3, -0.4}, 0.25, 3},
                                            {{4.0, 2.0}, {0.0, 0.1}, 0.3, 0}};
  for (double t : {0.0, 0.2, 0.4}) {
    const std::vector<MovingObstacle> out = filter.update(t, reports);
    ASSERT_EQ(out.size(), 2U);
    for (std::size_t i = 0; i < 2; ++i) {
      EXPECT_EQ(out[i].position, reports[i].position);
      EXPECT_EQ(out[i].velocity, reports[i].velocity);
      EXPECT_EQ(out[i].id, reports[i].id);
    }
  }
}

TEST(TrackFilter, RejectsBadInput) {
  TrackFilter filter;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<MovingObstacle> ok{{{0.0, 0.0}, {0.5, 0.0}, 0.3, 1}};
  (void)filter.update(1.0, ok);
  EXPECT_THROW((void)filter.update(0.5, ok), std::invalid_argument);  // back in time
  EXPECT_THROW((void)filter.update(nan, ok), std::invalid_argument);
  const std::vector<MovingObstacle> bad{{{0.0, nan}, {0.5, 0.0}, 0.3, 1}};
  EXPECT_THROW((void)filter.update(2.0, bad), std::invalid_argument);
  // The track survives the rejected calls.
  EXPECT_EQ(filter.size(), 1U);
  TrackFilterParams wrong;
  wrong.velocity_noise = -1.0;
  EXPECT_THROW(TrackFilter{wrong}, ParameterError);
}

}  // namespace
}  // namespace clfnav::system
