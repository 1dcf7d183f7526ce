#pragma once
// Drawing of grid-map layers (shared by the verbs that show maps).

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <clfnav/global/cost_to_go.hpp>
#include <clfnav/global/memory.hpp>
#include <clfnav/map/grid.hpp>
#include <clfnav/viz/canvas.hpp>

namespace clfnav::app {

/// The layers `clfnav map --layer` can draw.
enum class MapLayer { kElevation, kSlope, kObstacle, kClearance, kCost };

/// "elevation", "slope", "obstacle", "clearance", "cost".
[[nodiscard]] std::string_view to_string(MapLayer layer) noexcept;
[[nodiscard]] const std::vector<MapLayer>& all_map_layers();

/// The whole extent of @p map.
[[nodiscard]] viz::Bounds map_extent(const map::GridMap& map) noexcept;

/// The part of @p map worth drawing: the bounding box of its free and
/// obstacle cells (a ROS map's unknown cells load as holes) and of @p points,
/// padded by @p pad [m] plus a cell and kept within the map. A SLAM map with
/// a wide unknown border or a small arena in a large grid is drawn at the
/// scale of what is in it.
[[nodiscard]] viz::Bounds map_view(const map::GridMap& map, std::span<const Vec2> points,
                                   double pad = 1.0);

/// The axes draw_map_layer() uses for @p map in @p rect, drawing nothing:
/// overlays on a copy of a drawn map. @p view: the part shown (default: all).
/// A circle of radius @p r [m] around @p c as a closed polygon (a mover's disc).
std::vector<Vec2> circle_points(Vec2 c, double r);

viz::Axes map_axes(viz::Canvas& canvas, viz::PixelRect rect, const map::GridMap& map,
                   const std::string& title = "", std::optional<viz::Bounds> view = {});

/// Draws @p layer of @p map (which must hold the derived layers of
/// map::compute_derived_layers) into @p rect with a colour bar (or a class
/// legend) and a grid every @p grid_spacing metres; returns the axes for
/// overlays. Call Axes::finish() after the overlays.
viz::Axes draw_map_layer(viz::Canvas& canvas, viz::PixelRect rect, const map::GridMap& map,
                         MapLayer layer, const std::string& title, double grid_spacing = 1.0,
                         std::optional<viz::Bounds> view = {});

/// Overlays the global layer on axes drawn by draw_map_layer(): unseen memory
/// cells under a white veil and contours of the cost-to-go every
/// @p contour_spacing metres (0: about 15 contours up to the value at
/// @p reference, the start, or over the field's range without one). A
/// contour is drawn where one level is crossed between neighbours, not
/// across the steep margin band (more than 5 m of cost per metre).
/// Returns the spacing used (0 when the field is empty).
double draw_global_overlay(viz::Axes& axes, const global::MapMemory& memory,
                           const global::CostToGoField& field, double contour_spacing = 0.0,
                           std::optional<Vec2> reference = std::nullopt);

}  // namespace clfnav::app
