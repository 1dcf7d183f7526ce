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

}  // namespace

std::string to_json(const RunRecord& r, int indent) {
  json j;
  const BuildInfo build = build_info();
  j["clfnav"] = {{"version", build.version}, {"commit", build.commit}};
  j["scenario"] = r.scenario;
  j["seed"] = r.seed;
  j["mode"] = to_string(r.mode);
  j["status"] = to_string(r.status);
  j["reason"] = r.reason;
  j["reached_goal"] = r.reached_goal;
  j["mission_completed"] = r.mission_completed;
  j["goals"] = r.goals;
  j["goals_reached"] = r.goals_reached;
  j["time_s"] = r.time_s;
  j["wall_time_s"] = r.wall_time_s;
  j["distance_travelled_m"] = or_null(r.distance_travelled_m);
  j["collisions"] = or_null(r.collisions);
  j["min_clearance_m"] = or_null(r.min_clearance_m);
  j["mover_contacts"] = or_null(r.mover_contacts);
  j["min_mover_clearance_m"] = or_null(r.min_mover_clearance_m);
  j["planner_cycles"] = r.planner_cycles;
  j["planner_cycle_ms"] = quantiles_json(r.planner_cycle_ms);
  j["planner_iterations"] = quantiles_json(r.planner_iterations);
  json statuses = json::object();
  for (const auto& [name, count] : r.planner_statuses) statuses[name] = count;
  j["planner_statuses"] = statuses;
  j["reactive_ticks"] = r.reactive_ticks;
  j["reactive_tick_us"] = quantiles_json(r.reactive_tick_us);
  j["reactive_jitter_us"] = r.timing ? quantiles_json(r.timing->jitter_us) : json(nullptr);
  j["reactive_period_us"] = r.timing ? quantiles_json(r.timing->period_us) : json(nullptr);
  j["reactive_missed_deadlines"] = r.timing ? json(r.timing->missed_deadlines) : json(nullptr);
  j["planner_skipped_cycles"] = r.timing ? json(r.timing->planner_skipped_cycles) : json(nullptr);
  j["reactive_late_stops"] = r.timing ? json(r.timing->late_stops) : json(nullptr);
  j["stop_commands"] = r.stop_commands;
  j["max_abs_dvx"] = r.max_abs_dvx;
  j["max_abs_dvy"] = r.max_abs_dvy;
  j["max_abs_dyaw_rate"] = r.max_abs_dyaw_rate;
  j["waypose_switch_jumps"] = r.waypose_switch_jumps;
  j["stop_and_go_events"] = r.stop_and_go_events;
  j["global"] = r.global ? global_json(*r.global) : json(nullptr);
  j["link"] = r.link ? link_json(*r.link) : json(nullptr);
  return j.dump(indent);
}

}  // namespace clfnav::system
