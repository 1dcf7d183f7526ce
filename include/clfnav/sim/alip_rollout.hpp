#pragma once
/// @file
/// The CLF closed loop executed by the ALIP biped: at every touchdown the
/// robot reads the CLF command for its current pose and holds it for the
/// step (Section VI-A). The result uses the rollout types of the clf module
/// so that the same tools plot and export it.

#include <clfnav/clf/rollout.hpp>
#include <clfnav/sim/alip.hpp>

namespace clfnav::sim {

/// Walks the ALIP robot from @p start_WB (at rest) towards @p p_WT under the
/// CLF law. From @p params it uses dt (sample spacing inside a step),
/// tolerance, max_length (checked at samples) and max_steps (cap on samples);
/// the step duration comes from @p alip (its mode and step_duration fields
/// are ignored). Throws ParameterError on invalid parameters.
[[nodiscard]] clf::Rollout alip_rollout(const Pose2& start_WB, Vec2 p_WT,
                                        const clf::ClfParams& clf_params,
                                        const clf::RolloutParams& params, const AlipParams& alip,
                                        std::uint64_t seed = 0);

}  // namespace clfnav::sim
