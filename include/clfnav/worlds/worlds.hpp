#pragma once
/// @file
/// Synthetic worlds in the spirit of the paper's Fig. 8 and the original
/// implementation's fake maps (REFERENCE.md section 7). Every generator is
/// deterministic from its parameters and seed and returns a global map with
/// an "elevation" layer (NaN: unknown) and an "obstacle" layer (all 0:
/// obstacles come from the terrain itself, so the thresholds must find them).

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include <clfnav/core/pose.hpp>
#include <clfnav/core/validate.hpp>
#include <clfnav/map/grid.hpp>

namespace clfnav::worlds {

/// A generated world and where its designer suggests to start and go.
struct World {
  std::string name;         ///< generator name.
  map::GridMap map;         ///< the global map.
  Pose2 start;              ///< suggested start pose.
  std::vector<Vec2> goals;  ///< suggested goal(s), in order.
  double recommended_max_elevation{
      std::numeric_limits<double>::infinity()};  ///< [m] obstacle threshold for indoor scenes.
};

/// Parameters every generator shares.
struct CommonParams {
  double resolution{0.05};  ///< [m/cell], [0.01, 1].
  [[nodiscard]] ValidationError validate() const;
};

/// The Wave Field: sinusoidal humps across x plus an orthogonal ripple.
struct WaveFieldParams {
  double size_x{30.0};            ///< [m] extent along x, [2, 200].
  double size_y{20.0};            ///< [m] extent along y, [2, 200].
  double amplitude{1.5};          ///< [m] valley-to-crest height of the humps, [0, 5].
  double wavelength{10.0};        ///< [m] crest-to-crest distance of the humps, [0.5, 100].
  double ripple{0.25};            ///< [m] valley-to-crest height of the orthogonal ripple, [0, 2].
  double ripple_wavelength{4.0};  ///< [m], [0.5, 100].
  double noise{0.02};             ///< [m] half-width of uniform elevation noise, [0, 0.5].
  [[nodiscard]] ValidationError validate() const;
};

/// Noisy, patchy undulating outdoor terrain: Gaussian humps, a few rocks,
/// unknown cells and unknown patches, uniform noise.
struct OutdoorParams {
  double size_x{30.0};      ///< [m], [2, 200].
  double size_y{30.0};      ///< [m], [2, 200].
  int humps{25};            ///< number of Gaussian humps, [0, 1000].
  double hump_height{0.8};  ///< [m] largest hump peak (peaks uniform in +-[0.3, 1] x this), [0, 5].
  double hump_sigma{
      2.0};       ///< [m] largest hump standard deviation (uniform in [0.4, 1] x this), [0.1, 20].
  int rocks{12};  ///< narrow 0.6 m rocks that are obstacles, [0, 1000].
  double unknown_fraction{0.01};  ///< fraction of single unknown cells, [0, 0.5].
  double unknown_patches{
      0.5};           ///< [1/m^2] unknown discs of radius U(0.05, 0.3) m per square metre, [0, 10].
  double noise{0.1};  ///< [m] half-width of uniform elevation noise, [0, 0.5].
  [[nodiscard]] ValidationError validate() const;
};

/// A cluttered indoor lab: a walled room with boxes and holes.
struct IndoorParams {
  double size_x{30.0};       ///< [m], [4, 200].
  double size_y{20.0};       ///< [m], [4, 200].
  int boxes{40};             ///< number of boxes, [0, 1000].
  double box_height{0.5};    ///< [m] box height, [0.05, 5].
  int holes{8};              ///< number of unknown pits (radius 0.3-0.6 m), [0, 1000].
  double wall_height{2.0};   ///< [m] height of the outer walls, [0.1, 10].
  double clear_radius{1.5};  ///< [m] kept free around the suggested start and goal, [0, 10].
  [[nodiscard]] ValidationError validate() const;
};

/// "+" corridors: a horizontal corridor crossed by vertical ones, in solid walls.
struct CorridorParams {
  double size_x{30.0};      ///< [m], [6, 200].
  double size_y{20.0};      ///< [m], [6, 200].
  double width{1.6};        ///< [m] corridor width, [0.5, 10] (the original used 1.2 m).
  int crossings{2};         ///< number of vertical corridors (intersections), [1, 20].
  double wall_height{2.0};  ///< [m], [0.1, 10].
  [[nodiscard]] ValidationError validate() const;
};

/// Four blocks with a central cross and perimeter corridors (the original's
/// loop: goals (0,0) -> (0,9) -> (-14,9) -> (-14,0) -> (-10,0)).
struct FourBlockParams {
  double width{2.0};        ///< [m] corridor width, [0.8, 5].
  double wall_height{2.0};  ///< [m], [0.1, 10].
  [[nodiscard]] ValidationError validate() const;
};

/// A nested square spiral maze with corridors of a given width.
struct SpiralParams {
  double size{30.0};           ///< [m] side of the square maze, [8, 200].
  double corridor{2.5};        ///< [m] corridor width, [0.8, 10].
  double wall_thickness{0.3};  ///< [m], [0.1, 2].
  double wall_height{2.0};     ///< [m], [0.1, 10].
  [[nodiscard]] ValidationError validate() const;
};

/// A corridor loop around a hollow block with thin (glass) walls: the floor
/// behind the walls is mapped as free, as when lidar beams pass through glass.
struct GlassLoopParams {
  double width{2.0};           ///< [m] corridor width, [0.8, 5].
  double wall_thickness{0.2};  ///< [m], [0.1, 1].
  double wall_height{2.0};     ///< [m], [0.1, 10].
  [[nodiscard]] ValidationError validate() const;
};

[[nodiscard]] World wave_field(const WaveFieldParams& p, const CommonParams& c, std::uint64_t seed);
[[nodiscard]] World outdoor(const OutdoorParams& p, const CommonParams& c, std::uint64_t seed);
[[nodiscard]] World indoor_lab(const IndoorParams& p, const CommonParams& c, std::uint64_t seed);
[[nodiscard]] World plus_corridors(const CorridorParams& p, const CommonParams& c,
                                   std::uint64_t seed);
[[nodiscard]] World four_block_loop(const FourBlockParams& p, const CommonParams& c,
                                    std::uint64_t seed);
[[nodiscard]] World spiral_maze(const SpiralParams& p, const CommonParams& c, std::uint64_t seed);
[[nodiscard]] World glass_loop(const GlassLoopParams& p, const CommonParams& c, std::uint64_t seed);

/// The generator names, in the order above: wave_field, outdoor, indoor_lab,
/// plus_corridors, four_block_loop, spiral_maze, glass_loop.
[[nodiscard]] const std::vector<std::string_view>& generator_names();

}  // namespace clfnav::worlds
