#include <clfnav/system/config.hpp>

namespace clfnav::system {

ValidationError SystemParams::validate() const {
  if (auto e = validate_fields(*this)) return e;
  if (!open_closed(0, 1e6).contains(time_limit))
    return range_error("", "time_limit", time_limit, open_closed(0, 1e6));
  return std::nullopt;
}

planning::StopCondition SystemParams::cycle_stop() const noexcept {
  planning::StopCondition stop;
  stop.stall_iterations = planner_stall_iterations;
  stop.stall_fraction = planner_stall_fraction;
  return stop;
}

void validate_config(const SimConfig& c) {
  throw_if_invalid(c.system.validate());
  throw_if_invalid(c.clf.validate());
  throw_if_invalid(c.robot.validate());
  throw_if_invalid(c.alip.validate());
  throw_if_invalid(c.map.validate());
  throw_if_invalid(c.planner.validate());
  throw_if_invalid(c.reactive.validate());
  throw_if_invalid(c.subgoal.validate());
  throw_if_invalid(c.branches.validate());
  throw_if_invalid(c.global.validate());
  throw_if_invalid(c.tracking.validate());
  throw_if_invalid(c.track_filter.validate());
  for (const worlds::MoverSpec& m : c.movers) throw_if_invalid(m.validate());
  if (c.world == nullptr) throw ParameterError("SimConfig.world is not set");
}

}  // namespace clfnav::system
