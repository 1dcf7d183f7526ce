#include <clfnav/system/config.hpp>

namespace clfnav::system {

ValidationError SystemParams::validate() const {
  if (auto e = validate_fields(*this)) return e;
  if (!kTimeLimitRange.contains(time_limit))
    return range_error("", "time_limit", time_limit, kTimeLimitRange);
  return std::nullopt;
}

planning::StopCondition SystemParams::cycle_stop() const noexcept {
  planning::StopCondition stop;
  stop.stall_iterations = planner_stall_iterations;
  stop.stall_fraction = planner_stall_fraction;
  return stop;
}

ValidationError RunParameters::validate() const {
  ValidationError error;
  for_each_section(*this, [&](std::string_view, std::string_view, const auto&... parts) {
    ((error = error ? error : parts.validate()), ...);
  });
  return error;
}

void validate_config(const SimConfig& c) {
  throw_if_invalid(c.validate());
  for (const worlds::MoverSpec& m : c.movers) throw_if_invalid(m.validate());
  if (c.world == nullptr) throw ParameterError("sim_config.world is not set");
}

}  // namespace clfnav::system
