#pragma once
/// @file
/// Synthetic worlds in the spirit of the paper's Fig. 8 and the original
/// implementation's fake maps (REFERENCE.md section 7). Every generator is
/// deterministic from its parameters and seed and returns a global map with
/// an "elevation" layer (NaN: unknown) and an "obstacle" layer (all 0:
/// obstacles come from the terrain itself, so the thresholds must find them).

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include <clfnav/core/fields.hpp>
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
  /// [m] obstacle threshold for indoor scenes.
  double recommended_max_elevation{std::numeric_limits<double>::infinity()};
};

/// Parameters every generator shares.
struct CommonParams {
  double resolution{0.05};

  static constexpr std::string_view kSection = "world";
  template <class Self, class V>
  static void fields(Self& p, V&& v) {
    v.number("resolution", p.resolution, "m/cell", closed(0.01, 1),
             "cell size of a generated world");
  }
  [[nodiscard]] ValidationError validate() const;
};

// Each generator's parameters: its name (kName), its fields (in the scenario
// section world.params) and its function below. A new generator is a struct
// like these, its function, and one entry in GeneratorParams and in
// generate() (worlds.cpp; the compiler checks that every alternative has one).

/// The Wave Field: sinusoidal humps across x plus an orthogonal ripple.
struct WaveFieldParams {
  double size_x{30.0};
  double size_y{20.0};
  double amplitude{1.5};
  double wavelength{10.0};
  double ripple{0.25};
  double ripple_wavelength{4.0};
  double noise{0.02};

  static constexpr std::string_view kName = "wave_field";
  static constexpr std::string_view kSection = "world.params";
  template <class Self, class V>
  static void fields(Self& p, V&& v) {
    v.number("size_x", p.size_x, "m", closed(2, 200), "extent along x");
    v.number("size_y", p.size_y, "m", closed(2, 200), "extent along y");
    v.number("amplitude", p.amplitude, "m", closed(0, 5), "valley-to-crest height of the humps");
    v.number("wavelength", p.wavelength, "m", closed(0.5, 100),
             "crest-to-crest distance of the humps");
    v.number("ripple", p.ripple, "m", closed(0, 2),
             "valley-to-crest height of the orthogonal ripple");
    v.number("ripple_wavelength", p.ripple_wavelength, "m", closed(0.5, 100), "ripple wavelength");
    v.number("noise", p.noise, "m", closed(0, 0.5), "half-width of uniform elevation noise");
  }
  [[nodiscard]] ValidationError validate() const { return validate_fields(*this); }
};

/// Noisy, patchy undulating outdoor terrain: Gaussian humps, a few rocks,
/// unknown cells and unknown patches, uniform noise.
struct OutdoorParams {
  double size_x{30.0};
  double size_y{30.0};
  int humps{25};
  double hump_height{0.8};
  double hump_sigma{2.0};
  int rocks{12};
  double unknown_fraction{0.01};
  double unknown_patches{0.5};
  double noise{0.1};

  static constexpr std::string_view kName = "outdoor";
  static constexpr std::string_view kSection = "world.params";
  template <class Self, class V>
  static void fields(Self& p, V&& v) {
    v.number("size_x", p.size_x, "m", closed(2, 200), "extent along x");
    v.number("size_y", p.size_y, "m", closed(2, 200), "extent along y");
    v.number("humps", p.humps, "-", closed(0, 1000), "number of Gaussian humps");
    v.number("hump_height", p.hump_height, "m", closed(0, 5),
             "largest hump peak (peaks uniform in +-[0.3, 1] x this)");
    v.number("hump_sigma", p.hump_sigma, "m", closed(0.1, 20),
             "largest hump standard deviation (uniform in [0.4, 1] x this)");
    v.number("rocks", p.rocks, "-", closed(0, 1000), "narrow 0.6 m rocks (obstacles)");
    v.number("unknown_fraction", p.unknown_fraction, "1", closed(0, 0.5),
             "fraction of single unknown cells");
    v.number("unknown_patches", p.unknown_patches, "1/m^2", closed(0, 10),
             "unknown discs (radius 0.05-0.3 m) per square metre");
    v.number("noise", p.noise, "m", closed(0, 0.5), "half-width of uniform elevation noise");
  }
  [[nodiscard]] ValidationError validate() const { return validate_fields(*this); }
};

/// A cluttered indoor lab: a walled room with boxes and holes.
struct IndoorParams {
  double size_x{30.0};
  double size_y{20.0};
  int boxes{40};
  double box_height{0.5};
  int holes{8};
  double wall_height{2.0};
  double clear_radius{1.5};

  static constexpr std::string_view kName = "indoor_lab";
  static constexpr std::string_view kSection = "world.params";
  template <class Self, class V>
  static void fields(Self& p, V&& v) {
    v.number("size_x", p.size_x, "m", closed(4, 200), "room extent along x");
    v.number("size_y", p.size_y, "m", closed(4, 200), "room extent along y");
    v.number("boxes", p.boxes, "-", closed(0, 1000), "number of boxes");
    v.number("box_height", p.box_height, "m", closed(0.05, 5), "box height");
    v.number("holes", p.holes, "-", closed(0, 1000), "number of unknown pits (radius 0.3-0.6 m)");
    v.number("wall_height", p.wall_height, "m", closed(0.1, 10), "outer wall height");
    v.number("clear_radius", p.clear_radius, "m", closed(0, 10),
             "kept free around the suggested start and goal");
  }
  [[nodiscard]] ValidationError validate() const { return validate_fields(*this); }
};

/// "+" corridors: a horizontal corridor crossed by vertical ones, in solid walls.
struct CorridorParams {
  double size_x{30.0};
  double size_y{20.0};
  double width{1.6};  // the original used 1.2 m
  int crossings{2};
  double wall_height{2.0};

  static constexpr std::string_view kName = "plus_corridors";
  static constexpr std::string_view kSection = "world.params";
  template <class Self, class V>
  static void fields(Self& p, V&& v) {
    v.number("size_x", p.size_x, "m", closed(6, 200), "extent along x");
    v.number("size_y", p.size_y, "m", closed(6, 200), "extent along y");
    v.number("width", p.width, "m", closed(0.5, 10), "corridor width");
    v.number("crossings", p.crossings, "-", closed(1, 20),
             "number of crossing corridors (intersections)");
    v.number("wall_height", p.wall_height, "m", closed(0.1, 10), "wall height");
  }
  [[nodiscard]] ValidationError validate() const { return validate_fields(*this); }
};

/// Four blocks with a central cross and perimeter corridors (the original's
/// loop: goals (0,0) -> (0,9) -> (-14,9) -> (-14,0) -> (-10,0)).
struct FourBlockParams {
  double width{2.0};
  double wall_height{2.0};

  static constexpr std::string_view kName = "four_block_loop";
  static constexpr std::string_view kSection = "world.params";
  template <class Self, class V>
  static void fields(Self& p, V&& v) {
    v.number("width", p.width, "m", closed(0.8, 5), "corridor width");
    v.number("wall_height", p.wall_height, "m", closed(0.1, 10), "block height");
  }
  [[nodiscard]] ValidationError validate() const { return validate_fields(*this); }
};

/// A nested square spiral maze with corridors of a given width.
struct SpiralParams {
  double size{30.0};
  double corridor{2.5};
  double wall_thickness{0.3};
  double wall_height{2.0};

  static constexpr std::string_view kName = "spiral_maze";
  static constexpr std::string_view kSection = "world.params";
  template <class Self, class V>
  static void fields(Self& p, V&& v) {
    v.number("size", p.size, "m", closed(8, 200), "side of the square maze");
    v.number("corridor", p.corridor, "m", closed(0.8, 10), "corridor width");
    v.number("wall_thickness", p.wall_thickness, "m", closed(0.1, 2), "wall thickness");
    v.number("wall_height", p.wall_height, "m", closed(0.1, 10), "wall height");
  }
  [[nodiscard]] ValidationError validate() const { return validate_fields(*this); }
};

/// A corridor loop around a hollow block with thin (glass) walls: the floor
/// behind the walls is mapped as free, as when lidar beams pass through glass.
struct GlassLoopParams {
  double width{2.0};
  double wall_thickness{0.2};
  double wall_height{2.0};

  static constexpr std::string_view kName = "glass_loop";
  static constexpr std::string_view kSection = "world.params";
  template <class Self, class V>
  static void fields(Self& p, V&& v) {
    v.number("width", p.width, "m", closed(0.8, 5), "corridor width");
    v.number("wall_thickness", p.wall_thickness, "m", closed(0.1, 1), "glass wall thickness");
    v.number("wall_height", p.wall_height, "m", closed(0.1, 10), "wall height");
  }
  [[nodiscard]] ValidationError validate() const { return validate_fields(*this); }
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

/// The registry of generators: the parameters of one, any of them. Its
/// alternatives, in order, are the generators (generator_names()).
using GeneratorParams = std::variant<WaveFieldParams, OutdoorParams, IndoorParams, CorridorParams,
                                     FourBlockParams, SpiralParams, GlassLoopParams>;

/// The generator names, in the order of GeneratorParams: wave_field, outdoor,
/// indoor_lab, plus_corridors, four_block_loop, spiral_maze, glass_loop.
[[nodiscard]] const std::vector<std::string_view>& generator_names();

/// The default parameters of generator @p name; none for an unknown name.
[[nodiscard]] std::optional<GeneratorParams> generator_defaults(std::string_view name);

/// The name of the generator @p params are for.
[[nodiscard]] std::string_view generator_name(const GeneratorParams& params);

/// Runs the generator @p params are for.
[[nodiscard]] World generate(const GeneratorParams& params, const CommonParams& common,
                             std::uint64_t seed);

}  // namespace clfnav::worlds
