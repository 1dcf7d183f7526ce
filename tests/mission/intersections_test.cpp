#include <cmath>

#include <gtest/gtest.h>

#include <clfnav/core/angle.hpp>
#include <clfnav/core/random.hpp>
#include <clfnav/mission/intersections.hpp>
#include <clfnav/worlds/worlds.hpp>

namespace clfnav::mission {
namespace {

TEST(SingleLinkage, MatchesANaiveAgglomeration) {
  Rng rng(101);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<Vec2> pts;
    for (int i = 0; i < 40; ++i) pts.push_back({rng.uniform(0, 5), rng.uniform(0, 5)});
    const double cut = rng.uniform(0.2, 1.0);
    const auto label = single_linkage(pts, cut);
    // Naive agglomeration: merge the two closest clusters while their
    // single-linkage distance is within the cut.
    std::vector<std::vector<std::size_t>> clusters;
    for (std::size_t i = 0; i < pts.size(); ++i) clusters.push_back({i});
    while (true) {
      double best = 1e18;
      std::size_t a = 0, b = 0;
      for (std::size_t i = 0; i < clusters.size(); ++i) {
        for (std::size_t j = i + 1; j < clusters.size(); ++j) {
          for (std::size_t p : clusters[i]) {
            for (std::size_t q : clusters[j]) {
              const double d = (pts[p] - pts[q]).norm();
              if (d < best) {
                best = d;
                a = i;
                b = j;
              }
            }
          }
        }
      }
      if (clusters.size() < 2 || best > cut) break;
      clusters[a].insert(clusters[a].end(), clusters[b].begin(), clusters[b].end());
      clusters.erase(clusters.begin() + static_cast<std::ptrdiff_t>(b));
    }
    for (const auto& c : clusters) {
      for (std::size_t p : c) ASSERT_EQ(label[p], label[c.front()]) << "trial " << trial;
    }
    std::size_t distinct = 0;
    for (std::size_t i = 0; i < label.size(); ++i) distinct = std::max(distinct, label[i] + 1);
    ASSERT_EQ(distinct, clusters.size()) << "trial " << trial;
  }
}

std::size_t branches_at(const map::GridMap& world, Vec2 p, double max_elevation) {
  map::LocalMapParams lp;
  lp.side = 9.0;
  lp.terrain.max_elevation = max_elevation;
  const map::LocalMap local = map::LocalMapBuilder(lp).build(world, {p.x, p.y, 0.0});
  return detect_branches(local, p, 0.2, BranchParams{}).size();
}

// Hand-counted branches of the "+" corridors (crossings at x = 10 and 20
// along the corridor y = 10 of a 30 x 20 m map).
TEST(Branches, PlusCorridors) {
  const worlds::World w = worlds::plus_corridors({}, {}, 0);
  const double h = w.recommended_max_elevation;
  EXPECT_EQ(branches_at(w.map, {10.0, 10.0}, h), 4u);  // a crossing
  EXPECT_EQ(branches_at(w.map, {20.0, 10.0}, h), 4u);
  EXPECT_EQ(branches_at(w.map, {15.0, 10.0}, h), 2u);  // a straight corridor
  EXPECT_EQ(branches_at(w.map, {10.0, 5.0}, h), 2u);
}

// The four-block scene: a central cross, T junctions on the perimeter, and corners.
TEST(Branches, FourBlockLoop) {
  const worlds::World w = worlds::four_block_loop({}, {}, 0);
  const double h = w.recommended_max_elevation;
  EXPECT_EQ(branches_at(w.map, {-7.0, 4.5}, h), 4u);   // centre cross
  EXPECT_EQ(branches_at(w.map, {-7.0, 0.0}, h), 3u);   // T on the bottom corridor
  EXPECT_EQ(branches_at(w.map, {0.0, 4.5}, h), 3u);    // T on the right corridor
  EXPECT_EQ(branches_at(w.map, {0.0, 0.0}, h), 2u);    // a corner
  EXPECT_EQ(branches_at(w.map, {-10.5, 0.0}, h), 2u);  // a corridor
}

TEST(Branches, TurnChoiceAtACrossing) {
  const worlds::World w = worlds::plus_corridors({}, {}, 0);
  map::LocalMapParams lp;
  lp.side = 9.0;
  lp.terrain.max_elevation = w.recommended_max_elevation;
  const map::LocalMap local = map::LocalMapBuilder(lp).build(w.map, {10.0, 10.0, 0.0});
  const auto branches = detect_branches(local, {10.0, 10.0}, 0.2, BranchParams{});
  ASSERT_EQ(branches.size(), 4u);
  // Heading +x: left is +y (bearing +90 deg), right is -y.
  const auto left = choose_turn(branches, 0.0, TurnSide::kLeft, {});
  const auto right = choose_turn(branches, 0.0, TurnSide::kRight, {});
  ASSERT_TRUE(left && right);
  EXPECT_NEAR(left->bearing, kPi / 2, 0.1);
  EXPECT_NEAR(right->bearing, -kPi / 2, 0.1);
  // Coming down the vertical corridor (heading -y), a left turn goes +x.
  const auto from_north = choose_turn(branches, -kPi / 2, TurnSide::kLeft, {});
  ASSERT_TRUE(from_north);
  EXPECT_NEAR(from_north->bearing, 0.0, 0.1);
}

/// A flat floor of @p size metres at 0.05 m, with a wall along y = @p wall_y
/// (none when NaN).
map::GridMap hall(double size, double wall_y) {
  const int n = static_cast<int>(size / 0.05);
  map::GridMap m({0.05, {0.0, 0.0}, n, n});
  (void)m.add_layer(map::layers::kElevation, 0.0f);
  const map::LayerId o = m.add_layer(map::layers::kObstacle, 0.0f);
  for (int y = 0; y < n; ++y) {
    for (int x = 0; x < n; ++x) {
      if (std::abs(m.geometry().center({x, y}).y - wall_y) < 0.1) m.at(o, {x, y}) = 1.0f;
    }
  }
  return m;
}

// In an open hall every ring candidate is free: one open branch whose arc is
// the whole ring (its chord would be one candidate spacing, and the branch was
// dropped, so a turn mission found no way at all).
TEST(Branches, AnOpenHallIsOneOpenBranch) {
  const map::GridMap m = hall(12.0, NAN);
  const map::LocalMap local = map::LocalMapBuilder(map::LocalMapParams{}).build(m, {6.0, 6.0, 0.0});
  const BranchParams params;
  const auto branches = detect_branches(local, {6.0, 6.0}, 0.2, params);
  ASSERT_EQ(branches.size(), 1u);
  EXPECT_TRUE(branches[0].open);
  EXPECT_NEAR(branches[0].extent, kTwoPi, 2.0 * params.step);
  EXPECT_NEAR(branches[0].width, kTwoPi * params.radius, 2.0 * params.step * params.radius);
}

// Beside one wall the free candidates cover most of the ring: a branch is
// measured by its arc, so it is kept, and it is not open.
TEST(Branches, ABranchCoveringMostOfTheRingIsKept) {
  const map::GridMap m = hall(12.0, 5.0);  // a wall 1 m below the robot
  const map::LocalMap local = map::LocalMapBuilder(map::LocalMapParams{}).build(m, {6.0, 6.0, 0.0});
  const BranchParams params;
  const auto branches = detect_branches(local, {6.0, 6.0}, 0.2, params);
  ASSERT_EQ(branches.size(), 1u);
  EXPECT_FALSE(branches[0].open);
  // A candidate is free above the wall's top (5.1) + footprint (0.2) +
  // margin (0.1) + half a cell diagonal: sin(b) > -d / 1.8 with d the rest of
  // the robot's 1 m to the wall; the arc is pi + 2 asin(d / 1.8) (3.8 rad).
  const double d = 1.0 - 0.1 - 0.2 - params.margin - 0.5 * std::sqrt(2.0) * 0.05;
  EXPECT_NEAR(branches[0].extent, kPi + 2.0 * std::asin(d / params.radius), 0.05);
  EXPECT_NEAR(branches[0].bearing, kPi / 2, 0.1);  // the middle, straight up
}

}  // namespace
}  // namespace clfnav::mission
