#pragma once
// `clfnav simulate --animate`: run.mp4, frames drawn with cairo and encoded
// by ffmpeg (the robot, its true path so far, the local map and the goal of
// the planning cycle in force).

#include <string>

#include <clfnav/scenario/scenario.hpp>
#include <clfnav/system/lockstep.hpp>
#include <clfnav/viz/canvas.hpp>

namespace clfnav::app {

/// The part of the world a run's pictures show: map_view() of @p truth's
/// free and obstacle cells with the start, the goals and the walked path.
[[nodiscard]] viz::Bounds run_view(const map::GridMap& truth, const scenario::LoadedWorld& world,
                                   const system::SimResult& r);

/// Writes @p path (MP4, H.264) of run @p r on @p truth: one frame per
/// @p frame_dt seconds of the run, played at @p fps. Throws
/// std::runtime_error when ffmpeg is missing or fails.
void write_animation(const std::string& path, const map::GridMap& truth,
                     const scenario::LoadedWorld& world, const system::SimResult& r,
                     const std::string& title, double frame_dt = 0.25, int fps = 20);

}  // namespace clfnav::app
