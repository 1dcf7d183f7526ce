#pragma once
/// @file
/// Drawing helpers for paths of poses (closed-loop rollouts, plans).

#include <span>

#include <clfnav/core/pose.hpp>
#include <clfnav/viz/canvas.hpp>

namespace clfnav::viz {

/// Draws the polyline through @p poses and a heading arrow of @p arrow_length
/// data units every @p arrow_spacing units of path length (and at the start).
void draw_posed_path(Axes& axes, std::span<const Pose2> poses, Color color, double arrow_spacing,
                     double arrow_length, double width_px = 1.8);

}  // namespace clfnav::viz
