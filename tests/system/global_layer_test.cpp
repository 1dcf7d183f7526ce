#include <cmath>

#include <gtest/gtest.h>

#include <clfnav/core/kinematics.hpp>
#include <clfnav/map/local_map.hpp>
#include <clfnav/mission/subgoal.hpp>
#include <clfnav/reactive/controller.hpp>
#include <clfnav/system/components.hpp>
#include <clfnav/system/global_layer.hpp>
#include <clfnav/system/lockstep.hpp>

#include "support/floor_world.hpp"
#include "support/mission.hpp"

namespace clfnav::system {
namespace {

/// 30 x 20 m floor with a U-shaped block that opens towards the start
/// (3, 10): a straight line to the goal (27, 10) runs into its bottom.
map::GridMap u_pocket() {
  map::GridMap m = test::floor_world(30.0, 20.0);
  test::add_box(m, {18.0, 18.6, 4.0, 16.0});   // bottom of the U
  test::add_box(m, {11.0, 18.6, 4.0, 4.6});    // lower arm
  test::add_box(m, {11.0, 18.6, 15.4, 16.0});  // upper arm
  return m;
}

SimConfig pocket_config(const map::GridMap& w) {
  SimConfig c = test::sim_config(w, {3.0, 10.0, 0.0}, {{27.0, 10.0}});
  c.system.time_limit = 300.0;
  c.map.side = 8.0;
  c.seed = 5;
  return c;
}

/// A global layer over @p w seeded with it (the prior map), as the system makes it.
GlobalLayer prior_layer(const map::GridMap& w, const SimConfig& c) {
  GlobalParams gp;
  gp.prior_map = true;
  return GlobalLayer(gp, w, c.map.terrain, c.robot.footprint_radius, 0.35);
}

/// The robot halfway to the pocket, where the local map (8 m) does not see the
/// pocket's bottom, and the prior layer.
struct HalfwayToThePocket {
  const map::GridMap w = u_pocket();
  const SimConfig c = pocket_config(w);
  GlobalLayer layer = prior_layer(w, c);
  const Pose2 pose{8.0, 10.0, 0.0};
  const map::LocalMap local = map::LocalMapBuilder(c.map).build(w, pose);
};

TEST(GlobalParams, ValidatesEveryField) {
  EXPECT_FALSE(GlobalParams{}.validate());
  GlobalParams p;
  p.resolution = 0.0;
  ASSERT_TRUE(p.validate());
  EXPECT_NE(p.validate()->find("global.resolution"), std::string::npos);
  p = {};
  p.recovery_time = -1.0;
  EXPECT_TRUE(p.validate());
  p = {};
  p.margin_penalty = std::nan("");
  EXPECT_TRUE(p.validate());
}

TEST(FieldSubgoal, LeadsRoundThePocketWhereTheStraightLineLeadsIn) {
  HalfwayToThePocket halfway;
  auto& [w, c, layer, pose, local] = halfway;
  layer.update(local, pose, c.goals.front(), 1.5);
  const auto field = layer.choose(local, pose, c.goals.front(), c.subgoal, std::nullopt);
  ASSERT_TRUE(field);
  EXPECT_FALSE(field->is_final);
  // Round an arm: the sub-goal leaves the pocket's mouth (y in (4.6, 15.4)).
  const double off = std::abs(field->goal.y - 10.0);
  EXPECT_GT(off, 1.5) << field->goal.x << ", " << field->goal.y;
  const auto straight = mission::find_subgoal(local, pose, c.goals.front(),
                                              c.robot.footprint_radius, c.subgoal, std::nullopt);
  ASSERT_TRUE(straight);
  EXPECT_LT(std::abs(straight->goal.y - 10.0), 0.5);  // the paper's rule walks into the U
  // The field's cost-to-go decreases along its own descent path.
  const auto path = layer.field().path_from(pose.position());
  ASSERT_GT(path.size(), 10u);
  double last = std::numeric_limits<double>::infinity();
  for (const Vec2& q : path) {
    const double v = layer.field().at(q);
    EXPECT_LT(v, last);
    last = v;
  }
  EXPECT_NEAR(last, 0.0, 1e-9);
  // The planner's sampling guide: that way while it stays in the local map.
  const std::vector<Vec2> route = layer.route(local, pose.position());
  const std::vector<Vec2>& whole = path;
  ASSERT_GT(route.size(), 10u);
  ASSERT_LT(route.size(), whole.size());  // the goal is 19 m away
  const double res = layer.field().geometry().resolution;
  EXPECT_LE((route.front() - pose.position()).norm(), res);
  for (std::size_t i = 0; i < route.size(); ++i) {
    EXPECT_EQ(route[i], whole[i]);                     // a prefix of the field's way ...
    EXPECT_TRUE(local.geometry().contains(route[i]));  // ... inside the local map
  }
  EXPECT_FALSE(local.geometry().contains(whole[route.size()]));  // up to where it leaves
  // It leads round an arm of the U, not into it.
  EXPECT_GT(std::abs(route.back().y - 10.0), 1.5);
  EXPECT_TRUE(layer.route(local, {100.0, 100.0}).empty());  // no value there
}

TEST(FieldSubgoal, FinalGoalOnlyWhenItsRouteStaysInTheLocalMap) {
  // Goal 3 m away, but behind a wall that reaches past the local map's edge.
  map::GridMap w = test::floor_world(20.0, 20.0);
  test::add_box(w, {10.0, 10.5, 0.0, 17.0});
  SimConfig c;
  c.world = &w;
  c.map.side = 8.0;
  GlobalParams gp;
  gp.prior_map = true;
  GlobalLayer layer(gp, w, c.map.terrain, 0.2, 0.35);
  const Pose2 pose{8.8, 6.0, 0.0};
  const Vec2 goal{11.8, 6.0};
  const map::LocalMap local = map::LocalMapBuilder(c.map).build(w, pose);
  layer.update(local, pose, goal, 1.5);
  const auto sub = layer.choose(local, pose, goal, c.subgoal, std::nullopt);
  ASSERT_TRUE(sub);
  EXPECT_FALSE(sub->is_final);
  EXPECT_GT(sub->goal.y, 7.5);  // up, towards the wall's end at y = 17
  // Without the wall the goal itself is the planner's goal.
  map::GridMap open = test::floor_world(20.0, 20.0);
  GlobalLayer free_layer(gp, open, c.map.terrain, 0.2, 0.35);
  const map::LocalMap local_open = map::LocalMapBuilder(c.map).build(open, pose);
  free_layer.update(local_open, pose, goal, 1.5);
  const auto direct = free_layer.choose(local_open, pose, goal, c.subgoal, std::nullopt);
  ASSERT_TRUE(direct);
  EXPECT_TRUE(direct->is_final);
}

TEST(FieldSubgoal, AChoiceIsKeptForTheReplanPeriodWhileUsable) {
  HalfwayToThePocket halfway;
  auto& [w, c, layer, pose, local] = halfway;
  // (A lambda names the members: clang 14 cannot capture structured bindings.)
  const auto at = [&halfway](double t, const Pose2& q, const map::LocalMap& l) {
    const Vec2 goal = halfway.c.goals.front();
    halfway.layer.update(l, q, goal, 1.5);
    return halfway.layer.choose(l, q, goal, halfway.c.subgoal, std::nullopt, t);
  };
  const auto first = at(0.0, pose, local);
  ASSERT_TRUE(first);
  EXPECT_FALSE(first->candidates.empty());  // chosen on the arc
  // Within the period the choice stands (no arc is scored).
  const auto kept = at(0.6, pose, local);
  ASSERT_TRUE(kept);
  EXPECT_TRUE(kept->candidates.empty());
  EXPECT_EQ(kept->goal, first->goal);
  // After the period it is chosen anew.
  const auto anew = at(1.2, pose, local);
  ASSERT_TRUE(anew);
  EXPECT_FALSE(anew->candidates.empty());
  // Within the period, but the robot came within half the arc radius of it: anew.
  const Pose2 near{anew->goal.x - 0.5, anew->goal.y, 0.0};
  const map::LocalMap local_near = map::LocalMapBuilder(c.map).build(w, near);
  const auto closer = at(1.4, near, local_near);
  ASSERT_TRUE(closer);
  EXPECT_FALSE(closer->candidates.empty());
  EXPECT_GT((closer->goal - anew->goal).norm(), 1.0);
}

TEST(PlanningCycle, AStartInCollisionHasItsOwnStatus) {
  map::GridMap w = test::floor_world(12.0, 8.0, test::Box{5.0, 7.0, 3.0, 5.0});
  SimConfig c = test::sim_config(w, {6.0, 4.0, 0.0}, {{10.0, 4.0}});  // start inside the box
  PlanningCycle cycle(c);
  CycleRecord record;
  planning::StopCondition stop;
  stop.max_iterations = 100;
  const auto plan = cycle.run(0.0, c.start, c.goals.front(), nullptr, 0, stop, 1, record);
  EXPECT_EQ(plan, nullptr);
  EXPECT_EQ(record.status, planning::PlanStatus::kStartInCollision);
  EXPECT_NE(cycle.last_plan().reason.find("in collision"), std::string::npos)
      << cycle.last_plan().reason;
}

/// Where a reactive loop following @p plan for 4 s from @p start stands.
Pose2 walk(const SimConfig& c, const std::shared_ptr<const planning::Plan>& plan, Pose2 start) {
  reactive::ReactiveController controller(c.reactive, c.clf, c.robot);
  Pose2 pose = start;
  for (int k = 0; k < 300 * 4; ++k) {
    const double t = k / 300.0;
    pose =
        integrate_constant_command(pose, controller.tick(pose, t, t, plan, t).command, 1.0 / 300.0);
  }
  return pose;
}

TEST(PlanningCycle, AStartOverlappingAWallStepsOutOfIt) {
  // Pushed against a wall (its disc into it): the cycle keeps the status and
  // hands over the way out; the reactive loop walks it and stands free, and
  // the next cycle plans from there. Beside a box, and in a 0.6 m street
  // whose middle is less than the loop's arrival tolerance away.
  map::GridMap box = test::floor_world(12.0, 8.0, test::Box{5.0, 7.0, 3.0, 5.0});
  map::GridMap street = test::floor_world(12.0, 8.0, test::Box{0.0, 12.0, 0.0, 3.7});
  test::add_box(street, test::Box{0.0, 12.0, 4.3, 8.0});
  const std::vector<std::pair<const map::GridMap*, Pose2>> cases{{&box, {4.9, 4.0, 0.3}},
                                                                 {&street, {6.0, 3.88, 0.1}}};
  for (const auto& [world, start] : cases) {
    SimConfig c = test::sim_config(*world, start, {{1.0, 4.0}});
    PlanningCycle cycle(c);
    CycleRecord record;
    planning::StopCondition stop;
    stop.max_iterations = 100;
    const auto out = cycle.run(0.0, start, c.goals.front(), nullptr, 0, stop, 1, record);
    EXPECT_EQ(record.status, planning::PlanStatus::kStartInCollision);
    ASSERT_NE(out, nullptr);
    EXPECT_EQ(out->status, planning::PlanStatus::kApproximate);
    EXPECT_NE(out->reason.find("steps out"), std::string::npos) << out->reason;
    ASSERT_NE(out->clearance, nullptr);  // the safety filter has its barrier
    EXPECT_EQ(out->wayposes.back().theta, start.theta);
    const Pose2 stood = walk(c, out, start);
    EXPECT_GT((stood.position() - start.position()).norm(), 0.02);
    CycleRecord next;
    const auto plan = cycle.run(4.0, stood, c.goals.front(), out, 1, stop, 2, next);
    EXPECT_NE(next.status, planning::PlanStatus::kStartInCollision)
        << stood.x << " " << stood.y << ": " << cycle.last_plan().reason;
  }
}

TEST(PlanningCycle, AFineWorldIsPlannedOnCellsOfAThirdOfTheFootprint) {
  // A 0.025 m floor with a box between start and goal.
  map::GridMap w({0.025, {0.0, 0.0}, 480, 320});
  w.add_layer(map::layers::kElevation, 0.0f);
  w.add_layer(map::layers::kObstacle, 0.0f);
  test::add_box(w, {5.0, 6.0, 3.0, 5.0});
  const auto cell_of_cycle = [&](double footprint, double cell_size) {
    SimConfig c = test::sim_config(w, {2.0, 4.0, 0.0}, {{10.0, 4.0}});
    c.robot.footprint_radius = footprint;
    c.map.cell_size = cell_size;
    PlanningCycle cycle(c);
    CycleRecord record;
    planning::StopCondition stop;
    stop.max_iterations = 300;
    const auto plan = cycle.run(0.0, c.start, c.goals.front(), nullptr, 0, stop, 1, record);
    EXPECT_TRUE(plan != nullptr && plan->status == planning::PlanStatus::kExact)
        << cycle.last_plan().reason;
    EXPECT_EQ(cycle.planning_world().geometry().resolution,
              cycle.local_map().geometry().resolution);
    return cycle.local_map().geometry().resolution;
  };
  EXPECT_DOUBLE_EQ(cell_of_cycle(0.2, 0.0), 0.05);     // floor(0.0667 / 0.025) = 2
  EXPECT_DOUBLE_EQ(cell_of_cycle(0.3, 0.0), 0.1);      // floor(0.1 / 0.025) = 4
  EXPECT_DOUBLE_EQ(cell_of_cycle(0.2, 0.001), 0.025);  // the world's own cells
  EXPECT_DOUBLE_EQ(cell_of_cycle(0.2, 0.08), 0.075);   // floor(0.08 / 0.025) = 3
}

TEST(MissionProgress, FieldMeasureCountsADetourAsProgress) {
  // Walking away from the goal round a pocket: the straight-line distance
  // grows while the cost-to-go falls.
  MissionProgress plain({{10.0, 0.0}}, MissionProgress::GoalKind::kGoal, test::rules(0.5, 5.0));
  MissionProgress field({{10.0, 0.0}}, MissionProgress::GoalKind::kGoal, test::rules(0.5, 5.0));
  bool plain_failed = false;
  for (int k = 0; k <= 20; ++k) {
    const double t = k;
    const Vec2 p{-0.5 * t, 0.0};
    if (plain.update(t, p) == MissionProgress::Event::kFailed) plain_failed = true;
    field.field_measure(t, 40.0 - t, 1);
    ASSERT_NE(field.update(t, p), MissionProgress::Event::kFailed) << "t = " << t;
  }
  EXPECT_TRUE(plain_failed);
  // A cost-to-go that stays put fails after the set time.
  for (int k = 21; k <= 30; ++k) field.field_measure(k, 20.0, 1);
  EXPECT_EQ(field.update(30.0, {-10.0, 0.0}), MissionProgress::Event::kFailed);
}

TEST(MissionProgress, AFieldThatGrewIsMeasuredFromItsNewValue) {
  MissionProgress m({{10.0, 0.0}}, MissionProgress::GoalKind::kGoal, test::rules(0.5, 5.0));
  EXPECT_EQ(m.update(0.0, {0.0, 0.0}), MissionProgress::Event::kNone);
  m.field_measure(0.0, 10.0, 1);
  m.field_measure(1.0, 30.0, 2);  // a wall was seen: the way is longer now
  m.field_measure(4.0, 29.0, 2);  // 1 m of progress on the new field
  EXPECT_EQ(m.update(8.0, {0.0, 0.0}), MissionProgress::Event::kNone);
  EXPECT_EQ(m.update(9.5, {0.0, 0.0}), MissionProgress::Event::kFailed);
}

TEST(MissionProgress, LearningThatTheWayIsLongerIsProgressWhileExploring) {
  // Walls keep showing up along a way thought open: the cost-to-go climbs
  // faster than walking lowers it. That is exploring, not being stuck.
  MissionProgress m({{10.0, 0.0}}, MissionProgress::GoalKind::kGoal, test::rules(0.5, 5.0));
  EXPECT_EQ(m.update(0.0, {0.0, 0.0}), MissionProgress::Event::kNone);
  m.field_measure(0.0, 10.0, 1);
  double value = 10.0;
  for (int k = 1; k <= 40; ++k) {  // 20 s, the value 0.1 m higher each cycle
    value += 0.1;
    m.field_measure(0.5 * k, value, static_cast<std::uint64_t>(k + 1));
    ASSERT_EQ(m.update(0.5 * k, {0.0, 0.0}), MissionProgress::Event::kNone) << "t " << 0.5 * k;
  }
  // Small rises (below 0.25 m) are not learning: with them alone it fails.
  MissionProgress n({{10.0, 0.0}}, MissionProgress::GoalKind::kGoal, test::rules(0.5, 5.0));
  EXPECT_EQ(n.update(0.0, {0.0, 0.0}), MissionProgress::Event::kNone);
  n.field_measure(0.0, 10.0, 1);
  n.field_measure(1.0, 10.2, 2);
  n.field_measure(2.0, 10.1, 3);
  EXPECT_EQ(n.update(4.0, {0.0, 0.0}), MissionProgress::Event::kNone);
  EXPECT_EQ(n.update(5.5, {0.0, 0.0}), MissionProgress::Event::kFailed);
}

TEST(GlobalRecovery, AStuckRobotWithoutAPlanBacksOutAlongItsWalkedPath) {
  const map::GridMap w = test::floor_world(20.0, 10.0);
  SimConfig c = test::sim_config(w, {2.0, 5.0, 0.0}, {{18.0, 5.0}});
  GlobalLayer layer = prior_layer(w, c);
  const map::LocalMapBuilder builder(c.map);
  const Vec2 goal = c.goals.front();
  double t = 0.0;
  const auto cycle = [&](const Pose2& pose, planning::PlanStatus status, bool have_plan) {
    const map::LocalMap local = builder.build(w, pose);
    layer.update(local, pose, goal, 1.5);
    const auto sub = layer.choose(local, pose, goal, c.subgoal, std::nullopt, t);
    layer.watch(t, local, pose, status, sub ? sub->goal : goal, have_plan);
    t += 0.2;
    return sub;
  };
  // Walk 4 m towards the goal, then stand at (6, 5) without a plan.
  for (double x = 2.0; x <= 6.0 + 1e-9; x += 0.1) {
    (void)cycle({x, 5.0, 0.0}, planning::PlanStatus::kExact, true);
  }
  const Pose2 stuck{6.0, 5.0, 0.0};
  const double recovery_time = GlobalParams{}.recovery_time;
  while (layer.recoveries().empty() && t < 60.0) {
    (void)cycle(stuck, planning::PlanStatus::kNoSolution, false);
  }
  ASSERT_EQ(layer.recoveries().size(), 1u);
  const RecoveryRecord& r = layer.recoveries().front();
  EXPECT_GE(r.t, 0.8 * 4.0 + recovery_time - 0.5);  // only after recovery_time at a stand-still
  EXPECT_EQ(r.reason, "unreachable sub-goal");
  EXPECT_TRUE(r.backed_out);
  // The next choices lead back along the walked path, backout_distance back ...
  const auto back = cycle(stuck, planning::PlanStatus::kNoSolution, false);
  ASSERT_TRUE(back);
  EXPECT_FALSE(back->is_final);
  EXPECT_NEAR(back->goal.y, 5.0, 1e-6);
  // (a breadcrumb of the walked path, which has one every 0.25 m or more)
  EXPECT_LE(back->goal.x, 6.0 - GlobalParams{}.backout_distance + 0.1);
  EXPECT_GE(back->goal.x, 6.0 - GlobalParams{}.backout_distance - 0.7);
  // ... until the robot gets there; then the field guides again.
  (void)cycle({back->goal.x, 5.0, 0.0}, planning::PlanStatus::kExact, true);
  const auto after = cycle({back->goal.x, 5.0, 0.0}, planning::PlanStatus::kExact, true);
  ASSERT_TRUE(after);
  EXPECT_GT(after->goal.x, back->goal.x + 1.0);
}

TEST(GlobalLayerSystem, CompletesTheUPocketWithAndWithoutAPriorMap) {
  const map::GridMap w = u_pocket();
  SimConfig c = pocket_config(w);
  c.global.prior_map = true;
  const SimResult prior = run_lockstep(c);
  EXPECT_EQ(prior.status, RunStatus::kCompleted) << prior.reason;
  EXPECT_EQ(prior.collisions, 0u);
  ASSERT_TRUE(prior.memory);
  ASSERT_TRUE(prior.field);
  c.global.prior_map = false;
  const SimResult explore = run_lockstep(c);
  EXPECT_EQ(explore.status, RunStatus::kCompleted) << explore.reason;
  EXPECT_EQ(explore.collisions, 0u);
  // Exploring sees less than the whole world, and walks at least as far.
  EXPECT_LT(explore.memory->seen_count(), explore.memory->geometry().cell_count());
  EXPECT_GE(explore.distance_travelled, prior.distance_travelled - 1.0);
  // The paper's straight-line sub-goals walk into the pocket and stay there.
  c.global.enabled = false;
  c.system.no_progress_time = 30.0;
  const SimResult straight = run_lockstep(c);
  EXPECT_NE(straight.status, RunStatus::kCompleted);
  EXPECT_FALSE(straight.memory);
}

TEST(GlobalLayerSystem, RecoversFromAPassageTheLocalPlannerCannotTake) {
  // A wall across the floor with a 0.5 m gap in line with the goal: the
  // footprint (0.4 m) fits, and with margin_penalty 0 the field is blind to
  // the planner's margin and goes through; the local planner does not, so the
  // robot stalls there until a recovery marks the gap and the field leads
  // round the wall's end.
  map::GridMap w = test::floor_world(24.0, 20.0);
  test::add_box(w, {12.0, 12.5, -1.0, 9.75});
  test::add_box(w, {12.0, 12.5, 10.25, 17.0});
  SimConfig c = test::sim_config(w, {6.0, 10.0, 0.0}, {{18.0, 10.0}});
  c.system.time_limit = 400.0;
  c.system.no_progress_time = 60.0;
  c.global.prior_map = true;
  c.global.margin_penalty = 0.0;
  c.seed = 9;
  const SimResult r = run_lockstep(c);
  EXPECT_EQ(r.status, RunStatus::kCompleted) << r.reason;
  EXPECT_EQ(r.collisions, 0u);
  ASSERT_FALSE(r.recoveries.empty());
  EXPECT_EQ(r.recoveries.front().reason, "narrow passage");
  EXPECT_NEAR(r.recoveries.front().marked.x, 12.25, 1.0);
  EXPECT_NEAR(r.recoveries.front().marked.y, 10.0, 1.0);
  for (const RecoveryRecord& rec : r.recoveries) {
    EXPECT_GT((rec.marked - c.goals.front()).norm(), 0.5);  // never the mission goal
    EXPECT_GT(rec.duration, 0.0);
  }
  // With the band's penalty the field knows the planner's margin: it never
  // leads into the gap. (Rounding the wall's end may still stall long enough
  // for a "no progress" recovery on some seeds: 2-3 of seeds 1-10.)
  c.global.margin_penalty = GlobalParams{}.margin_penalty;
  const SimResult aware = run_lockstep(c);
  EXPECT_EQ(aware.status, RunStatus::kCompleted) << aware.reason;
  for (const RecoveryRecord& rec : aware.recoveries) {
    EXPECT_NE(rec.reason, "narrow passage") << "at " << rec.position.x << ", " << rec.position.y;
  }
  EXPECT_LT(aware.sim_time, r.sim_time);
}

}  // namespace
}  // namespace clfnav::system
