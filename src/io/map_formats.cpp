#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>

#include <yaml-cpp/yaml.h>

#include <clfnav/io/map_formats.hpp>

namespace clfnav::io {
namespace {

constexpr float kNan = std::numeric_limits<float>::quiet_NaN();

std::string at_line(const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  return mark.line >= 0 ? " (line " + std::to_string(mark.line + 1) + ")" : "";
}

double yaml_number(const YAML::Node& node, std::string_view key, std::string_view name) {
  try {
    const double v = node.as<double>();
    if (!std::isfinite(v))
      fail(name, "'" + std::string(key) + "' must be a finite number" + at_line(node));
    return v;
  } catch (const YAML::Exception&) {
    fail(name, "'" + std::string(key) + "' must be a number" + at_line(node));
  }
}

map::GridMap empty_grid(int width, int height, double resolution, Vec2 origin,
                        std::string_view name) {
  map::GridGeometry g{resolution, origin, width, height};
  if (auto error = g.validate()) fail(name, *error);
  return map::GridMap(g);
}

}  // namespace

RosMapMetadata parse_ros_map_yaml(std::string_view text, std::string_view name) {
  YAML::Node root;
  try {
    root = YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    fail(name, "invalid YAML at line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (!root.IsMap()) fail(name, "a map_server YAML must be a mapping of keys");
  RosMapMetadata meta;
  static const char* const kKnown[] = {"image",           "resolution",  "origin", "negate",
                                       "occupied_thresh", "free_thresh", "mode"};
  for (const auto& entry : root) {
    const std::string key = entry.first.as<std::string>("");
    if (std::find(std::begin(kKnown), std::end(kKnown), key) == std::end(kKnown)) {
      fail(name, "unknown key '" + key + "'" + at_line(entry.first));
    }
  }
  for (const char* key : {"image", "resolution", "origin"}) {
    if (!root[key]) fail(name, std::string("missing required key '") + key + "'");
  }
  try {
    meta.image = root["image"].as<std::string>();
  } catch (const YAML::Exception&) {
    fail(name, "'image' must be a file name" + at_line(root["image"]));
  }
  if (meta.image.empty()) fail(name, "'image' must not be empty");
  meta.resolution = yaml_number(root["resolution"], "resolution", name);
  if (!(meta.resolution > 0.0))
    fail(name, "'resolution' must be > 0" + at_line(root["resolution"]));
  const YAML::Node origin = root["origin"];
  if (!origin.IsSequence() || origin.size() != 3) {
    fail(name, "'origin' must be a list [x, y, yaw]" + at_line(origin));
  }
  meta.origin = {yaml_number(origin[0], "origin[0]", name),
                 yaml_number(origin[1], "origin[1]", name)};
  meta.origin_yaw = yaml_number(origin[2], "origin[2]", name);
  if (std::abs(meta.origin_yaw) > 1e-9) {
    fail(name, "origin yaw " + std::to_string(meta.origin_yaw) +
                   " is not supported: rotated maps must be resampled first" + at_line(origin));
  }
  if (root["negate"]) {
    const double negate = yaml_number(root["negate"], "negate", name);
    if (negate != 0.0 && negate != 1.0)
      fail(name, "'negate' must be 0 or 1" + at_line(root["negate"]));
    meta.negate = negate == 1.0;
  }
  if (root["occupied_thresh"])
    meta.occupied_thresh = yaml_number(root["occupied_thresh"], "occupied_thresh", name);
  if (root["free_thresh"]) meta.free_thresh = yaml_number(root["free_thresh"], "free_thresh", name);
  if (!(meta.free_thresh >= 0.0 && meta.free_thresh < meta.occupied_thresh &&
        meta.occupied_thresh <= 1.0)) {
    fail(name, "thresholds must satisfy 0 <= free_thresh < occupied_thresh <= 1");
  }
  if (root["mode"]) {
    meta.mode = root["mode"].as<std::string>("");
    if (meta.mode != "trinary" && meta.mode != "scale" && meta.mode != "raw") {
      fail(name,
           "'mode' must be trinary, scale or raw, not '" + meta.mode + "'" + at_line(root["mode"]));
    }
  }
  return meta;
}

map::GridMap ros_map_from_image(const RosMapMetadata& meta, const Image& image,
                                std::string_view name) {
  map::GridMap m = empty_grid(image.width, image.height, meta.resolution, meta.origin, name);
  const map::LayerId occupancy = m.add_layer("occupancy");
  const map::LayerId elevation = m.add_layer(map::layers::kElevation);
  const map::LayerId obstacle = m.add_layer(map::layers::kObstacle);
  const double scale = 255.0 / image.max_value;
  for (int row = 0; row < image.height; ++row) {
    const int y = image.height - 1 - row;
    for (int x = 0; x < image.width; ++x) {
      // map_server: mean of the colour channels on a 0..255 scale.
      double color = image.color_mean(x, row) * scale;
      if (meta.negate) color = 255.0 - color;
      double value = 0.0;  // occupancy in [0, 100], or -1 unknown
      if (meta.mode == "raw") {
        value = color <= 100.0 ? std::round(color) : -1.0;
      } else {
        const double occ = (255.0 - color) / 255.0;
        if (occ > meta.occupied_thresh) {
          value = 100.0;
        } else if (occ < meta.free_thresh) {
          value = 0.0;
        } else if (meta.mode == "trinary" || image.alpha(x, row) < 1.0) {
          value = -1.0;
        } else {
          value = 1.0 + 98.0 * (occ - meta.free_thresh) / (meta.occupied_thresh - meta.free_thresh);
        }
      }
      const map::CellIndex c{x, y};
      if (value < 0.0) {
        m.at(occupancy, c) = kNan;
        m.at(elevation, c) = kNan;
        m.at(obstacle, c) = kNan;
      } else {
        m.at(occupancy, c) = static_cast<float>(value);
        m.at(elevation, c) = 0.0f;
        m.at(obstacle, c) = value >= 100.0 * meta.occupied_thresh ? 1.0f : 0.0f;
      }
    }
  }
  return m;
}

map::GridMap load_ros_map(const std::string& yaml_path) {
  const RosMapMetadata meta = parse_ros_map_yaml(read_text_file(yaml_path), yaml_path);
  std::filesystem::path image_path(meta.image);
  if (image_path.is_relative())
    image_path = std::filesystem::path(yaml_path).parent_path() / image_path;
  const std::string image_name = image_path.string();
  return ros_map_from_image(meta, decode_image(read_file(image_name), image_name), image_name);
}

map::GridMap heightmap_from_image(const Image& image, const HeightmapOptions& options,
                                  std::string_view name) {
  if (!(options.resolution > 0.0) || !std::isfinite(options.resolution))
    fail(name, "resolution must be > 0");
  if (!std::isfinite(options.height_scale) || !std::isfinite(options.height_offset)) {
    fail(name, "height scale and offset must be finite");
  }
  map::GridMap m = empty_grid(image.width, image.height, options.resolution, options.origin, name);
  const map::LayerId elevation = m.add_layer(map::layers::kElevation);
  for (int row = 0; row < image.height; ++row) {
    for (int x = 0; x < image.width; ++x) {
      const map::CellIndex c{x, image.height - 1 - row};
      m.at(elevation, c) = image.alpha(x, row) <= 0.0
                               ? kNan
                               : static_cast<float>(options.height_offset +
                                                    options.height_scale *
                                                        image.color_mean(x, row) / image.max_value);
    }
  }
  return m;
}

bool MovingAiMap::passable(int x, int y) const noexcept {
  const char c = cells[static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                       static_cast<std::size_t>(x)];
  return c == '.' || c == 'G' || c == 'S';
}

namespace {

/// Splits text into lines, dropping a trailing '\r'.
std::vector<std::string_view> split_lines(std::string_view text) {
  std::vector<std::string_view> lines;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string_view::npos) end = text.size();
    std::string_view line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    lines.push_back(line);
    if (end == text.size()) break;
    start = end + 1;
  }
  while (!lines.empty() && lines.back().empty()) lines.pop_back();
  return lines;
}

/// Whitespace-separated tokens of a line.
std::vector<std::string_view> tokens(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

bool parse_int(std::string_view s, int& out) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

bool parse_double(std::string_view s, double& out) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out);
  return r.ec == std::errc() && r.ptr == s.data() + s.size() && std::isfinite(out);
}

std::string line_ref(std::size_t index) {
  return "line " + std::to_string(index + 1) + ": ";
}

}  // namespace

MovingAiMap parse_movingai_map(std::string_view text, std::string_view name) {
  const auto lines = split_lines(text);
  if (lines.size() < 4) fail(name, "truncated header (expected type, height, width and map lines)");
  const auto t0 = tokens(lines[0]);
  if (t0.size() != 2 || t0[0] != "type") fail(name, line_ref(0) + "expected 'type octile'");
  if (t0[1] != "octile")
    fail(name, line_ref(0) + "unsupported map type '" + std::string(t0[1]) + "'");
  MovingAiMap m;
  for (std::size_t i = 1; i <= 2; ++i) {
    const auto t = tokens(lines[i]);
    int value = 0;
    if (t.size() != 2 || !parse_int(t[1], value) || value < 1 || value > 65536) {
      fail(name, line_ref(i) + "expected 'height N' or 'width N' with N in [1, 65536]");
    }
    if (t[0] == "height") {
      m.height = value;
    } else if (t[0] == "width") {
      m.width = value;
    } else {
      fail(name, line_ref(i) + "unknown header key '" + std::string(t[0]) + "'");
    }
  }
  if (m.width == 0 || m.height == 0) fail(name, "header must give both height and width");
  if (tokens(lines[3]) != std::vector<std::string_view>{"map"})
    fail(name, line_ref(3) + "expected 'map'");
  if (static_cast<std::size_t>(m.width) * static_cast<std::size_t>(m.height) > kMaxImagePixels) {
    fail(name, "map is too large");
  }
  if (text.size() < static_cast<std::size_t>(m.width) * static_cast<std::size_t>(m.height)) {
    fail(name, "truncated: " + std::to_string(m.width) + " x " + std::to_string(m.height) +
                   " cells cannot fit in " + std::to_string(text.size()) + " bytes");
  }
  if (lines.size() - 4 != static_cast<std::size_t>(m.height)) {
    fail(name, "expected " + std::to_string(m.height) + " map rows, found " +
                   std::to_string(lines.size() - 4));
  }
  m.cells.reserve(static_cast<std::size_t>(m.width) * static_cast<std::size_t>(m.height));
  for (int y = 0; y < m.height; ++y) {
    const std::string_view row = lines[4 + static_cast<std::size_t>(y)];
    if (row.size() != static_cast<std::size_t>(m.width)) {
      fail(name, line_ref(4 + static_cast<std::size_t>(y)) + "expected " + std::to_string(m.width) +
                     " characters, found " + std::to_string(row.size()));
    }
    for (char c : row) {
      if (std::string_view(".GS@OTW").find(c) == std::string_view::npos) {
        fail(name, line_ref(4 + static_cast<std::size_t>(y)) + "unknown terrain character '" +
                       std::string(1, c) + "'");
      }
      m.cells.push_back(c);
    }
  }
  return m;
}

std::vector<MovingAiProblem> parse_movingai_scen(std::string_view text, std::string_view name) {
  const auto lines = split_lines(text);
  if (lines.empty()) fail(name, "empty scenario file");
  std::size_t first = 0;
  const auto header = tokens(lines[0]);
  if (!header.empty() && header[0] == "version") {
    double version = 0.0;
    if (header.size() != 2 || !parse_double(header[1], version) ||
        (version != 1.0 && version != 0.0)) {
      fail(name, line_ref(0) + "unsupported scenario version");
    }
    first = 1;
  }
  std::vector<MovingAiProblem> problems;
  for (std::size_t i = first; i < lines.size(); ++i) {
    if (lines[i].empty()) continue;
    // Fields are tab-separated; the map name may not contain tabs.
    std::vector<std::string_view> f;
    std::size_t start = 0;
    const std::string_view line = lines[i];
    while (true) {
      const std::size_t tab = line.find('\t', start);
      f.push_back(
          line.substr(start, tab == std::string_view::npos ? std::string_view::npos : tab - start));
      if (tab == std::string_view::npos) break;
      start = tab + 1;
    }
    if (f.size() != 9) f = tokens(line);
    if (f.size() != 9)
      fail(name, line_ref(i) + "expected 9 fields, found " + std::to_string(f.size()));
    MovingAiProblem p;
    p.map = std::string(f[1]);
    if (!parse_int(f[0], p.bucket) || !parse_int(f[2], p.map_width) ||
        !parse_int(f[3], p.map_height) || !parse_int(f[4], p.start_x) ||
        !parse_int(f[5], p.start_y) || !parse_int(f[6], p.goal_x) || !parse_int(f[7], p.goal_y) ||
        !parse_double(f[8], p.optimal_length)) {
      fail(name, line_ref(i) + "malformed number");
    }
    if (p.map_width < 1 || p.map_height < 1 || p.start_x < 0 || p.start_y < 0 || p.goal_x < 0 ||
        p.goal_y < 0 || p.start_x >= p.map_width || p.goal_x >= p.map_width ||
        p.start_y >= p.map_height || p.goal_y >= p.map_height || p.optimal_length < 0.0) {
      fail(name, line_ref(i) + "start or goal outside the map, or negative length");
    }
    problems.push_back(std::move(p));
  }
  if (problems.empty()) fail(name, "no problems in the scenario file");
  return problems;
}

map::GridMap movingai_to_grid(const MovingAiMap& mai, double resolution, Vec2 origin) {
  map::GridMap m = empty_grid(mai.width, mai.height, resolution, origin, "moving ai map");
  const map::LayerId elevation = m.add_layer(map::layers::kElevation, 0.0f);
  (void)elevation;
  const map::LayerId obstacle = m.add_layer(map::layers::kObstacle, 0.0f);
  for (int row = 0; row < mai.height; ++row) {
    for (int x = 0; x < mai.width; ++x) {
      if (!mai.passable(x, row)) m.at(obstacle, {x, mai.height - 1 - row}) = 1.0f;
    }
  }
  return m;
}

Vec2 movingai_cell_center(int x, int y, int map_height, double resolution, Vec2 origin) {
  return {origin.x + (x + 0.5) * resolution, origin.y + (map_height - 1 - y + 0.5) * resolution};
}

map::GridMap parse_csv_grid(std::string_view text, std::string_view name, double resolution,
                            Vec2 origin) {
  std::vector<std::vector<float>> rows;
  const auto lines = split_lines(text);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    std::string_view line = lines[i];
    if (line.empty() || line.front() == '#') continue;
    std::vector<float> row;
    std::size_t start = 0;
    while (true) {
      const std::size_t comma = line.find(',', start);
      std::string_view field = line.substr(
          start, comma == std::string_view::npos ? std::string_view::npos : comma - start);
      while (!field.empty() && (field.front() == ' ' || field.front() == '\t'))
        field.remove_prefix(1);
      while (!field.empty() && (field.back() == ' ' || field.back() == '\t'))
        field.remove_suffix(1);
      double v = 0.0;
      if (field.empty() || field == "nan" || field == "NaN" || field == "NAN") {
        row.push_back(kNan);
      } else if (parse_double(field, v)) {
        row.push_back(static_cast<float>(v));
      } else {
        fail(name, line_ref(i) + "'" + std::string(field) + "' is not a number");
      }
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    if (!rows.empty() && row.size() != rows.front().size()) {
      fail(name, line_ref(i) + "expected " + std::to_string(rows.front().size()) +
                     " values, found " + std::to_string(row.size()));
    }
    rows.push_back(std::move(row));
    if (rows.size() * rows.front().size() > kMaxImagePixels) fail(name, "grid is too large");
  }
  if (rows.empty()) fail(name, "no data rows");
  if (!(resolution > 0.0)) fail(name, "resolution must be > 0");
  map::GridMap m = empty_grid(static_cast<int>(rows.front().size()), static_cast<int>(rows.size()),
                              resolution, origin, name);
  const map::LayerId elevation = m.add_layer(map::layers::kElevation);
  const int h = static_cast<int>(rows.size());
  for (int r = 0; r < h; ++r) {
    for (std::size_t x = 0; x < rows[static_cast<std::size_t>(r)].size(); ++x) {
      m.at(elevation, {static_cast<int>(x), h - 1 - r}) = rows[static_cast<std::size_t>(r)][x];
    }
  }
  return m;
}

std::optional<MapFormat> parse_map_format(std::string_view text) noexcept {
  if (text == "auto") return MapFormat::kAuto;
  if (text == "ros") return MapFormat::kRos;
  if (text == "heightmap") return MapFormat::kHeightmap;
  if (text == "movingai") return MapFormat::kMovingAi;
  if (text == "csv") return MapFormat::kCsv;
  return std::nullopt;
}

map::GridMap load_map_file(const std::string& path, const MapFileOptions& options) {
  MapFormat format = options.format;
  if (format == MapFormat::kAuto) {
    std::string ext = std::filesystem::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (ext == ".yaml" || ext == ".yml") {
      format = MapFormat::kRos;
    } else if (ext == ".map") {
      format = MapFormat::kMovingAi;
    } else if (ext == ".csv") {
      format = MapFormat::kCsv;
    } else if (ext == ".png" || ext == ".pgm") {
      format = MapFormat::kHeightmap;
    } else {
      fail(path, "cannot tell the map format from the extension '" + ext +
                     "' (use .yaml, .map, .csv, .png or .pgm, or name the format)");
    }
  }
  switch (format) {
    case MapFormat::kRos:
      return load_ros_map(path);
    case MapFormat::kMovingAi:
      return movingai_to_grid(parse_movingai_map(read_text_file(path), path), options.resolution,
                              options.origin);
    case MapFormat::kCsv:
      return parse_csv_grid(read_text_file(path), path, options.resolution, options.origin);
    case MapFormat::kHeightmap:
      return heightmap_from_image(
          decode_image(read_file(path), path),
          {options.resolution, options.origin, options.height_scale, options.height_offset}, path);
    case MapFormat::kAuto:
      break;
  }
  fail(path, "no loader for this format");
}

}  // namespace clfnav::io
