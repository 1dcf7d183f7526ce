#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <clfnav/core/version.hpp>
#include <clfnav/system/lockstep.hpp>
#include <clfnav/system/run_record.hpp>
#include <clfnav/system/run_status.hpp>

#include "support/mission.hpp"

namespace clfnav::system {
namespace {

constexpr RunStatus kStatuses[] = {RunStatus::kCompleted, RunStatus::kFailed, RunStatus::kTimeout,
                                   RunStatus::kCancelled, RunStatus::kInvalid};

TEST(RunStatus, EveryStatusRoundTripsThroughItsName) {
  std::set<std::string> names;
  for (const RunStatus s : kStatuses) {
    const std::string_view name = to_string(s);
    names.insert(std::string(name));
    ASSERT_EQ(parse_run_status(name), s) << name;
    std::ostringstream out;
    out << s;
    EXPECT_EQ(out.str(), name);
  }
  EXPECT_EQ(names,
            (std::set<std::string>{"completed", "failed", "timeout", "cancelled", "invalid"}));
  EXPECT_FALSE(parse_run_status("Completed"));
  EXPECT_FALSE(parse_run_status(""));
  EXPECT_FALSE(parse_run_status("unsupported"));  // the suite's, not a run's
  EXPECT_EQ(to_string(RunMode::kLockstep), "lockstep");
  EXPECT_EQ(to_string(RunMode::kRealtime), "realtime");
}

TEST(RunRecord, QuantilesAreTheNearestRankBelow) {
  const Quantiles q = quantiles({5.0, 1.0, 3.0, 2.0, 4.0});
  EXPECT_EQ(q.median, 3.0);
  EXPECT_EQ(q.p99, 4.0);
  EXPECT_EQ(quantiles({}).median, 0.0);
}

/// The keys of the run record, as docs/run_record.md lists them.
const std::set<std::string> kKeys{"clfnav",
                                  "scenario",
                                  "seed",
                                  "mode",
                                  "status",
                                  "reason",
                                  "reached_goal",
                                  "mission_completed",
                                  "goals",
                                  "goals_reached",
                                  "time_s",
                                  "wall_time_s",
                                  "distance_travelled_m",
                                  "collisions",
                                  "min_clearance_m",
                                  "mover_contacts",
                                  "min_mover_clearance_m",
                                  "planner_cycles",
                                  "planner_cycle_ms",
                                  "planner_iterations",
                                  "planner_statuses",
                                  "reactive_ticks",
                                  "reactive_tick_us",
                                  "reactive_jitter_us",
                                  "reactive_period_us",
                                  "reactive_missed_deadlines",
                                  "planner_skipped_cycles",
                                  "reactive_late_stops",
                                  "stop_commands",
                                  "max_abs_dvx",
                                  "max_abs_dvy",
                                  "max_abs_dyaw_rate",
                                  "waypose_switch_jumps",
                                  "stop_and_go_events",
                                  "global",
                                  "link"};

std::set<std::string> keys(const nlohmann::json& j) {
  std::set<std::string> out;
  for (const auto& [key, value] : j.items()) out.insert(key);
  return out;
}

SimConfig config(const map::GridMap& w) {
  return test::box_floor_mission(w, 7, 60.0);
}

TEST(RunRecord, ALockstepRunHasEveryKeyWithNullsForWhatItDoesNotMeasure) {
  const map::GridMap w = test::box_floor();
  const SimConfig c = config(w);
  const SimResult r = run_lockstep(c);
  ASSERT_EQ(r.status, RunStatus::kCompleted) << r.reason;
  const RunRecord record = make_run_record(c, r, "floor", 0.5);
  const nlohmann::json j = nlohmann::json::parse(to_json(record));
  EXPECT_EQ(keys(j), kKeys);
  // The code that made the record: this build's version and commit.
  EXPECT_EQ(j["clfnav"]["version"], std::string(build_info().version));
  EXPECT_EQ(j["clfnav"]["commit"], std::string(build_info().commit));
  EXPECT_FALSE(build_info().commit.empty());
  EXPECT_EQ(j["scenario"], "floor");
  EXPECT_EQ(j["seed"], 7);
  EXPECT_EQ(j["mode"], "lockstep");
  EXPECT_EQ(j["status"], "completed");
  EXPECT_EQ(j["goals"], 1);
  EXPECT_EQ(j["goals_reached"], 1);
  EXPECT_DOUBLE_EQ(j["time_s"].get<double>(), r.sim_time);
  EXPECT_DOUBLE_EQ(j["wall_time_s"].get<double>(), 0.5);
  EXPECT_EQ(j["collisions"], 0);
  EXPECT_GT(j["distance_travelled_m"].get<double>(), 3.0);
  EXPECT_TRUE(j["min_clearance_m"].is_number());
  EXPECT_EQ(j["planner_cycles"], r.cycles.size());
  EXPECT_EQ(j["reactive_ticks"], r.commands.size());
  EXPECT_TRUE(j["planner_cycle_ms"].contains("median") && j["planner_cycle_ms"].contains("p99"));
  // Lockstep: no real-time loop timing, no link; the global layer is on by default.
  EXPECT_TRUE(j["reactive_jitter_us"].is_null());
  EXPECT_TRUE(j["reactive_period_us"].is_null());
  EXPECT_TRUE(j["reactive_missed_deadlines"].is_null());
  EXPECT_TRUE(j["planner_skipped_cycles"].is_null());
  EXPECT_TRUE(j["reactive_late_stops"].is_null());
  EXPECT_TRUE(j["link"].is_null());
  ASSERT_TRUE(j["global"].is_object());
  EXPECT_EQ(keys(j["global"]),
            (std::set<std::string>{"prior_map", "memory_cells", "memory_resolution_m",
                                   "memory_seen_fraction", "recoveries"}));
  EXPECT_EQ(keys(j["global"]["recoveries"]),
            (std::set<std::string>{"count", "backouts", "time_s", "reasons", "list"}));
  // One line for stdout.
  EXPECT_EQ(to_json(record, -1).find('\n'), std::string::npos);
}

TEST(RunRecord, ARealTimeLinkEndWithoutTheTruePathWritesNulls) {
  RunRecord record;
  record.mode = RunMode::kRealtime;
  record.status = RunStatus::kCancelled;
  record.reason = "the run was cancelled";
  record.timing = LoopTiming{{10.0, 50.0}, {3333.0, 3400.0}, 2, 7, 3};
  record.link = LinkRecord{
      "serve", 100, 98, {{"checksum", 2}, {"size", 0}}, 2, 1, 300, "127.0.0.1:30000", true, 4,
      20,      0,   1};
  const nlohmann::json j = nlohmann::json::parse(to_json(record));
  EXPECT_EQ(keys(j), kKeys);
  EXPECT_EQ(j["mode"], "realtime");
  EXPECT_EQ(j["status"], "cancelled");
  EXPECT_TRUE(j["distance_travelled_m"].is_null());
  EXPECT_TRUE(j["collisions"].is_null());
  EXPECT_TRUE(j["min_clearance_m"].is_null());
  EXPECT_TRUE(j["global"].is_null());
  EXPECT_EQ(j["reactive_jitter_us"]["p99"], 50.0);
  EXPECT_EQ(j["reactive_period_us"]["median"], 3333.0);
  EXPECT_EQ(j["reactive_missed_deadlines"], 2);
  EXPECT_EQ(j["planner_skipped_cycles"], 7);
  EXPECT_EQ(j["reactive_late_stops"], 3);
  EXPECT_EQ(keys(j["link"]),
            (std::set<std::string>{"end", "received", "accepted", "refused", "refused_total",
                                   "timeouts", "sent", "peer", "authenticated", "unconfirmed",
                                   "stop_commands", "unsafe_commands", "restarts"}));
  EXPECT_EQ(j["link"]["stop_commands"], 20);
  EXPECT_EQ(j["link"]["unsafe_commands"], 0);
  EXPECT_EQ(j["link"]["restarts"], 1);
  EXPECT_EQ(j["link"]["end"], "serve");
  EXPECT_EQ(j["link"]["peer"], "127.0.0.1:30000");
  EXPECT_EQ(j["link"]["authenticated"], true);
  EXPECT_EQ(j["link"]["unconfirmed"], 4);
  EXPECT_EQ(j["link"]["refused"]["checksum"], 2);
  EXPECT_EQ(j["link"]["sent"], 300);
}

TEST(RunRecord, AnInvalidRunHasNoTruePath) {
  const map::GridMap w = test::box_floor();
  SimConfig c = config(w);
  c.goals = {{3.7, 4.0}};  // inside the box
  const SimResult r = run_lockstep(c);
  ASSERT_EQ(r.status, RunStatus::kInvalid);
  const nlohmann::json j = nlohmann::json::parse(to_json(make_run_record(c, r, "bad", 0.0)));
  EXPECT_EQ(j["status"], "invalid");
  EXPECT_NE(j["reason"].get<std::string>().find("in collision"), std::string::npos);
  EXPECT_TRUE(j["collisions"].is_null());
  EXPECT_EQ(j["planner_cycles"], 0);
}

TEST(RunRecord, EveryKeyIsDocumented) {
  std::ifstream in(std::string(CLFNAV_SOURCE_DIR) + "/docs/run_record.md");
  ASSERT_TRUE(in) << "docs/run_record.md";
  const std::string doc((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const std::string& key : kKeys)
    EXPECT_NE(doc.find("`" + key + "`"), std::string::npos) << key;
  for (const RunStatus s : kStatuses)
    EXPECT_NE(doc.find("`" + std::string(to_string(s)) + "`"), std::string::npos) << s;
}

}  // namespace
}  // namespace clfnav::system
