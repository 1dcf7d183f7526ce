#pragma once
/// @file
/// Loaders for the map formats users already have. Each turns a file into a
/// GridMap with an "elevation" layer (NaN: unknown) and, where the format
/// knows obstacles, an "obstacle" layer; image row 0 (the top) becomes the
/// grid's last row y = height - 1. Every bad file gives a FormatError naming
/// the file and the problem.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <clfnav/core/pose.hpp>
#include <clfnav/io/image.hpp>
#include <clfnav/map/grid.hpp>

namespace clfnav::io {

// ---------------------------------------------------------------- ROS map_server

/// The YAML of a ROS map_server map.
struct RosMapMetadata {
  std::string image;       ///< image path, relative to the YAML's folder unless absolute.
  double resolution{0.0};  ///< [m/pixel].
  Vec2 origin;             ///< [m] world position of the lower-left pixel's corner.
  double origin_yaw{0.0};  ///< [rad] must be 0 (rotated maps are rejected).
  bool negate{false};
  double occupied_thresh{0.65};
  double free_thresh{0.196};
  std::string mode{"trinary"};  ///< trinary, scale or raw.
};

/// Parses the YAML text. Throws FormatError naming @p name and the key.
[[nodiscard]] RosMapMetadata parse_ros_map_yaml(std::string_view text, std::string_view name);

/// Classifies pixels exactly as map_server does and returns a map with
/// layers "occupancy" ([0, 100], NaN unknown), "elevation" (0 or NaN) and
/// "obstacle" (1 occupied, 0 free, NaN unknown).
[[nodiscard]] map::GridMap ros_map_from_image(const RosMapMetadata& meta, const Image& image,
                                              std::string_view name);

/// Loads a map_server YAML and its PGM or PNG image.
[[nodiscard]] map::GridMap load_ros_map(const std::string& yaml_path);

// ---------------------------------------------------------------- heightmaps

/// How a heightmap image becomes elevation.
struct HeightmapOptions {
  double resolution{0.05};    ///< [m/pixel], > 0.
  Vec2 origin;                ///< [m] lower-left corner.
  double height_scale{1.0};   ///< [m] elevation of the brightest value above height_offset.
  double height_offset{0.0};  ///< [m] elevation of value 0.
};

/// elevation = height_offset + height_scale * value / max_value (colour
/// images: the channel mean); fully transparent pixels are unknown.
[[nodiscard]] map::GridMap heightmap_from_image(const Image& image, const HeightmapOptions& options,
                                                std::string_view name);

// ---------------------------------------------------------------- Moving AI

/// A Moving AI grid map (octile format); row 0 is the top line.
struct MovingAiMap {
  int width{0};
  int height{0};
  std::vector<char> cells;  ///< width * height terrain characters.
  /// '.', 'G' and 'S' are passable; '@', 'O', 'T' and 'W' are not.
  [[nodiscard]] bool passable(int x, int y) const noexcept;
};

/// One line of a .scen file.
struct MovingAiProblem {
  int bucket{0};
  std::string map;
  int map_width{0};
  int map_height{0};
  int start_x{0}, start_y{0}, goal_x{0}, goal_y{0};  ///< cells, (0, 0) top-left.
  double optimal_length{0.0};  ///< [cells] 8-connected, diagonal sqrt(2), no corner cutting.
};

[[nodiscard]] MovingAiMap parse_movingai_map(std::string_view text, std::string_view name);
[[nodiscard]] std::vector<MovingAiProblem> parse_movingai_scen(std::string_view text,
                                                               std::string_view name);
/// Elevation 0 everywhere, "obstacle" 1 on blocked cells.
[[nodiscard]] map::GridMap movingai_to_grid(const MovingAiMap& m, double resolution, Vec2 origin);
/// World centre of Moving AI cell (x, y) (y counted from the top line).
[[nodiscard]] Vec2 movingai_cell_center(int x, int y, int map_height, double resolution,
                                        Vec2 origin);

// ---------------------------------------------------------------- CSV grids

/// Parses comma-separated elevations [m]: one line per row, the first line
/// the top row; "nan" or an empty field is unknown; lines starting with '#'
/// are comments. Every row must have the same number of fields.
[[nodiscard]] map::GridMap parse_csv_grid(std::string_view text, std::string_view name,
                                          double resolution, Vec2 origin);

// ---------------------------------------------------------------- any format

/// Which loader to use.
enum class MapFormat { kAuto, kRos, kHeightmap, kMovingAi, kCsv };

/// Options of load_map_file (resolution and origin are ignored by ROS maps,
/// whose YAML carries them).
struct MapFileOptions {
  /// kAuto: by extension (.yaml/.yml ROS, .map Moving AI, .csv, .png/.pgm heightmap).
  MapFormat format{MapFormat::kAuto};
  double resolution{0.05};    ///< [m/cell].
  Vec2 origin;                ///< [m].
  double height_scale{1.0};   ///< [m] heightmaps only.
  double height_offset{0.0};  ///< [m] heightmaps only.
};

/// Parses "auto", "ros", "heightmap", "movingai", "csv"; nothing otherwise.
[[nodiscard]] std::optional<MapFormat> parse_map_format(std::string_view text) noexcept;

/// Loads @p path with the chosen or detected format.
[[nodiscard]] map::GridMap load_map_file(const std::string& path, const MapFileOptions& options);

}  // namespace clfnav::io
