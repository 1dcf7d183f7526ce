#include <algorithm>
#include <cmath>
#include <map>

#include <nlohmann/json.hpp>

#include <clfnav/core/version.hpp>
#include <clfnav/system/lockstep.hpp>
#include <clfnav/system/run_record.hpp>

namespace clfnav::system {

Quantiles quantiles(std::vector<double> values) {
  if (values.empty()) return {};
  std::sort(values.begin(), values.end());
  const auto at = [&](double q) {
    return values[static_cast<std::size_t>(q * static_cast<double>(values.size() - 1))];
  };
  return {at(0.5), at(0.99)};
}

RunRecord make_run_record(const SimConfig& config, const SimResult& r, std::string scenario,
                          double wall_time_s) {
  RunRecord record{.scenario = std::move(scenario),
                   .seed = config.seed,
                   .mode = r.mode,
                   .status = r.status,
                   .reason = r.reason,
                   .reached_goal = r.reached_goal,
                   .mission_completed = r.mission_completed,
                   .goals = mission_goals(config).size(),
                   .goals_reached = r.goals_reached,
                   .time_s = r.sim_time,
                   .wall_time_s = wall_time_s};
  if (r.true_path_measured) {
    record.distance_travelled_m = r.distance_travelled;
    record.collisions = r.collisions;
    if (std::isfinite(r.min_clearance)) record.min_clearance_m = r.min_clearance;
    if (!config.movers.empty()) {
      record.mover_contacts = r.mover_contacts;
      if (std::isfinite(r.min_mover_clearance))
        record.min_mover_clearance_m = r.min_mover_clearance;
    }
  }
  record.planner_cycles = r.planner_cycles;
  std::vector<double> cycle_ms, iterations;
  for (const CycleRecord& c : r.cycles) {
    cycle_ms.push_back(c.wall_ms);
    iterations.push_back(static_cast<double>(c.iterations));
  }
  record.planner_cycle_ms = quantiles(std::move(cycle_ms));
  record.planner_iterations = quantiles(std::move(iterations));
  record.planner_statuses = r.planner_statuses;
  record.reactive_ticks = r.reactive_ticks;
  record.reactive_tick_us = quantiles(r.tick_us);
  record.stop_commands = r.stop_commands;
  record.max_abs_dvx = r.max_abs_dvx;
  record.max_abs_dvy = r.max_abs_dvy;
  record.max_abs_dyaw_rate = r.max_abs_dyaw_rate;
  record.waypose_switch_jumps = r.waypose_switch_jumps;
  record.stop_and_go_events = r.stop_and_go_events;
  if (r.memory) {
    GlobalRecord& g = record.global.emplace();
    g.prior_map = config.global.prior_map;
    g.memory_cells = r.memory->geometry().cell_count();
    g.memory_resolution_m = r.memory->geometry().resolution;
    g.memory_seen_fraction = static_cast<double>(r.memory->seen_count()) /
                             static_cast<double>(std::max<std::size_t>(1, g.memory_cells));
    g.recoveries = r.recoveries;
  }
  return record;
}

namespace {

using nlohmann::json;

json quantiles_json(const Quantiles& q) {
  return {{"median", q.median}, {"p99", q.p99}};
}

template <typename T>
json or_null(const std::optional<T>& value) {
  return value ? json(*value) : json(nullptr);
}

json global_json(const GlobalRecord& g) {
  std::size_t backouts = 0;
  double spent = 0.0;
  json reasons = json::object();
  json list = json::array();
  for (const RecoveryRecord& rec : g.recoveries) {
    backouts += rec.backed_out ? 1 : 0;
    spent += rec.duration;
    reasons[rec.reason] = reasons.value(rec.reason, 0) + 1;
    list.push_back({{"t_s", rec.t},
                    {"duration_s", rec.duration},
                    {"position", {rec.position.x, rec.position.y}},
                    {"marked", {rec.marked.x, rec.marked.y}},
                    {"marked_blocked", rec.marks},
                    {"backed_out", rec.backed_out},
                    {"reason", rec.reason}});
  }
  return {{"prior_map", g.prior_map},
          {"memory_cells", g.memory_cells},
          {"memory_resolution_m", g.memory_resolution_m},
          {"memory_seen_fraction", g.memory_seen_fraction},
          {"recoveries",
           {{"count", g.recoveries.size()},
            {"backouts", backouts},
            {"time_s", spent},
            {"reasons", reasons},
            {"list", list}}}};
}

json link_json(const LinkRecord& l) {
  json refused = json::object();
  for (const auto& [cause, count] : l.refused) refused[cause] = count;
  return {{"end", l.end},
          {"received", l.received},
          {"accepted", l.accepted},
          {"refused", refused},
          {"refused_total", l.refused_total},
          {"timeouts", l.timeouts},
          {"sent", l.sent},
          {"peer", l.peer},
          {"authenticated", l.authenticated},
          {"unconfirmed", l.unconfirmed},
          {"stop_commands", l.stop_commands},
          {"unsafe_commands", l.unsafe_commands},
          {"restarts", l.restarts}};
}

/// The real-time loop's timing keys (docs/run_record.md), null in lockstep runs.
json timing_json(const std::optional<LoopTiming>& t) {
  if (!t) {
    return {{"reactive_jitter_us", nullptr},
            {"reactive_period_us", nullptr},
            {"reactive_missed_deadlines", nullptr},
            {"planner_skipped_cycles", nullptr},
            {"reactive_late_stops", nullptr}};
  }
  return {{"reactive_jitter_us", quantiles_json(t->jitter_us)},
          {"reactive_period_us", quantiles_json(t->period_us)},
          {"reactive_missed_deadlines", t->missed_deadlines},
          {"planner_skipped_cycles", t->planner_skipped_cycles},
          {"reactive_late_stops", t->late_stops}};
}

}  // namespace

std::string to_json(const RunRecord& r, int indent) {
  const BuildInfo build = build_info();
  json statuses = json::object();
  for (const auto& [name, count] : r.planner_statuses) statuses[name] = count;
  json j = {{"clfnav", {{"version", build.version}, {"commit", build.commit}}},
            {"scenario", r.scenario},
            {"seed", r.seed},
            {"mode", to_string(r.mode)},
            {"status", to_string(r.status)},
            {"reason", r.reason},
            {"reached_goal", r.reached_goal},
            {"mission_completed", r.mission_completed},
            {"goals", r.goals},
            {"goals_reached", r.goals_reached},
            {"time_s", r.time_s},
            {"wall_time_s", r.wall_time_s},
            {"distance_travelled_m", or_null(r.distance_travelled_m)},
            {"collisions", or_null(r.collisions)},
            {"min_clearance_m", or_null(r.min_clearance_m)},
            {"mover_contacts", or_null(r.mover_contacts)},
            {"min_mover_clearance_m", or_null(r.min_mover_clearance_m)},
            {"planner_cycles", r.planner_cycles},
            {"planner_cycle_ms", quantiles_json(r.planner_cycle_ms)},
            {"planner_iterations", quantiles_json(r.planner_iterations)},
            {"planner_statuses", statuses},
            {"reactive_ticks", r.reactive_ticks},
            {"reactive_tick_us", quantiles_json(r.reactive_tick_us)},
            {"stop_commands", r.stop_commands},
            {"max_abs_dvx", r.max_abs_dvx},
            {"max_abs_dvy", r.max_abs_dvy},
            {"max_abs_dyaw_rate", r.max_abs_dyaw_rate},
            {"waypose_switch_jumps", r.waypose_switch_jumps},
            {"stop_and_go_events", r.stop_and_go_events},
            {"global", r.global ? global_json(*r.global) : json(nullptr)},
            {"link", r.link ? link_json(*r.link) : json(nullptr)}};
  j.update(timing_json(r.timing));
  return j.dump(indent);
}

}  // namespace clfnav::system
