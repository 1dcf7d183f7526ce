#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <queue>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <png.h>

#include <clfnav/io/map_formats.hpp>

namespace clfnav::io {
namespace {

const std::string kShared = CLFNAV_SHARED_DATA_DIR;

bool have_shared() {
  return std::filesystem::exists(kShared + "/ros_maps/turtlebot3_world.yaml");
}

std::vector<std::uint8_t> bytes_of(std::string_view s) {
  return {s.begin(), s.end()};
}

/// Encodes a PNG with libpng (test-only writer, independent of the reader).
std::vector<std::uint8_t> encode_png(int w, int h, int color_type, int depth,
                                     const std::vector<std::uint16_t>& samples) {
  std::vector<std::uint8_t> out;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  png_set_write_fn(
      png, &out,
      [](png_structp p, png_bytep data, png_size_t n) {
        auto* v = static_cast<std::vector<std::uint8_t>*>(png_get_io_ptr(p));
        v->insert(v->end(), data, data + n);
      },
      nullptr);
  png_set_IHDR(png, info, static_cast<png_uint_32>(w), static_cast<png_uint_32>(h), depth,
               color_type, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  const int channels = color_type == PNG_COLOR_TYPE_GRAY         ? 1
                       : color_type == PNG_COLOR_TYPE_GRAY_ALPHA ? 2
                       : color_type == PNG_COLOR_TYPE_RGB        ? 3
                                                                 : 4;
  const int bytes = depth == 16 ? 2 : 1;
  std::vector<std::uint8_t> row(static_cast<std::size_t>(w * channels * bytes));
  for (int y = 0; y < h; ++y) {
    for (int i = 0; i < w * channels; ++i) {
      const std::uint16_t v = samples[static_cast<std::size_t>(y * w * channels + i)];
      if (bytes == 2) {
        row[static_cast<std::size_t>(2 * i)] = static_cast<std::uint8_t>(v >> 8U);
        row[static_cast<std::size_t>(2 * i + 1)] = static_cast<std::uint8_t>(v & 0xFFU);
      } else {
        row[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v);
      }
    }
    png_write_row(png, row.data());
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return out;
}

std::string expect_format_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const FormatError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a FormatError";
  return {};
}

TEST(Pgm, BinaryAsciiAndSixteenBit) {
  const std::string p5 =
      std::string("P5\n# comment\n3 2\n255\n") + std::string("\x00\x10\x20\x30\x40\xff", 6);
  const Image a = decode_pgm(bytes_of(p5), "a.pgm");
  EXPECT_EQ(a.width, 3);
  EXPECT_EQ(a.height, 2);
  EXPECT_EQ(a.samples[1], 0x10);
  EXPECT_EQ(a.samples[5], 0xff);
  const Image b = decode_pgm(bytes_of("P2 2 2 15\n0 3\n7 15\n"), "b.pgm");
  EXPECT_EQ(b.max_value, 15);
  EXPECT_EQ(b.samples[3], 15);
  const std::string p16 = std::string("P5 2 1 65535\n") + std::string("\x01\x02\xff\xfe", 4);
  const Image c = decode_pgm(bytes_of(p16), "c.pgm");
  EXPECT_EQ(c.samples[0], 0x0102);
  EXPECT_EQ(c.samples[1], 0xfffe);
}

TEST(Pgm, BadFilesNameTheFileAndProblem) {
  EXPECT_NE(expect_format_error([] {
              (void)decode_pgm(bytes_of("P6 1 1 255\n\x01"), "x.pgm");
            }).find("x.pgm: not a PGM"),
            std::string::npos);
  EXPECT_NE(expect_format_error([] {
              (void)decode_pgm(bytes_of("P5 4 4 255\n\x01\x02"), "t.pgm");
            }).find("t.pgm: truncated"),
            std::string::npos);
  // A short header that claims the largest image allowed is refused by its
  // length, before 2^26 samples are allocated (found by fuzz_pgm).
  EXPECT_NE(expect_format_error([] {
              (void)decode_pgm(bytes_of("P2 8192 8192 9\n1 2 3"), "big.pgm");
            }).find("big.pgm: truncated: 67108864 pixel values cannot fit in the 6 bytes left"),
            std::string::npos);
  EXPECT_NE(expect_format_error([] {
              (void)decode_pgm(bytes_of("P5 8192 8192 65535\n\x01"), "big.pgm");
            }).find("big.pgm: truncated: expected 134217728 bytes of pixels, found 1"),
            std::string::npos);
  EXPECT_NE(expect_format_error([] {
              (void)decode_pgm(bytes_of("P5 2 1 255"), "n.pgm");
            }).find("n.pgm: truncated"),
            std::string::npos);
  EXPECT_NE(expect_format_error([] {
              (void)decode_pgm(bytes_of("P5 0 4 255\n"), "z.pgm");
            }).find("at least 1"),
            std::string::npos);
  EXPECT_NE(expect_format_error([] {
              (void)decode_pgm(bytes_of("P5 1 1 70000\n\x01"), "m.pgm");
            }).find("maxval"),
            std::string::npos);
  EXPECT_NE(expect_format_error([] {
              (void)decode_pgm(bytes_of("P2 1 1 10\n11\n"), "v.pgm");
            }).find("exceeds maxval"),
            std::string::npos);
  EXPECT_NE(expect_format_error([] {
              (void)decode_pgm(bytes_of("P5 9999999999 1 255\n"), "l.pgm");
            }).find("too large"),
            std::string::npos);
}

TEST(Png, ColourTypesAndDepths) {
  const Image g8 =
      decode_png(encode_png(2, 2, PNG_COLOR_TYPE_GRAY, 8, {0, 100, 200, 255}), "g8.png");
  EXPECT_EQ(g8.channels, 1);
  EXPECT_EQ(g8.samples[2], 200);
  const Image g16 = decode_png(encode_png(2, 1, PNG_COLOR_TYPE_GRAY, 16, {1000, 65535}), "g16.png");
  EXPECT_EQ(g16.max_value, 65535);
  EXPECT_EQ(g16.samples[0], 1000);
  const Image ga = decode_png(encode_png(1, 1, PNG_COLOR_TYPE_GRAY_ALPHA, 8, {50, 0}), "ga.png");
  EXPECT_TRUE(ga.has_alpha());
  EXPECT_EQ(ga.alpha(0, 0), 0.0);
  const Image rgb = decode_png(encode_png(1, 1, PNG_COLOR_TYPE_RGB, 8, {30, 60, 90}), "rgb.png");
  EXPECT_DOUBLE_EQ(rgb.color_mean(0, 0), 60.0);
}

TEST(Png, BadFiles) {
  EXPECT_NE(expect_format_error([] {
              (void)decode_png(bytes_of("not a png at all"), "n.png");
            }).find("n.png: not a PNG"),
            std::string::npos);
  auto good = encode_png(4, 4, PNG_COLOR_TYPE_GRAY, 8, std::vector<std::uint16_t>(16, 7));
  good.resize(good.size() / 2);
  EXPECT_NE(expect_format_error([&] {
              (void)decode_png(good, "half.png");
            }).find("half.png: invalid PNG"),
            std::string::npos);
  EXPECT_NE(expect_format_error([] {
              (void)decode_image(bytes_of("GIF89a"), "g.gif");
            }).find("unknown image format"),
            std::string::npos);
  EXPECT_NE(expect_format_error([] {
              (void)read_file("/nonexistent/file.pgm");
            }).find("/nonexistent/file.pgm: cannot open"),
            std::string::npos);
}

TEST(RosMap, YamlKeysAndErrors) {
  const RosMapMetadata m = parse_ros_map_yaml(
      "image: a.pgm\nresolution: 0.1\norigin: [-1.0, 2.0, 0.0]\nnegate: 1\noccupied_thresh: "
      "0.7\nfree_thresh: 0.2\nmode: scale\n",
      "m.yaml");
  EXPECT_EQ(m.image, "a.pgm");
  EXPECT_EQ(m.resolution, 0.1);
  EXPECT_EQ(m.origin, (Vec2{-1.0, 2.0}));
  EXPECT_TRUE(m.negate);
  EXPECT_EQ(m.mode, "scale");
  EXPECT_NE(expect_format_error([] {
              (void)parse_ros_map_yaml("image: a.pgm\norigin: [0,0,0]\n", "m.yaml");
            }).find("missing required key 'resolution'"),
            std::string::npos);
  EXPECT_NE(expect_format_error([] {
              (void)parse_ros_map_yaml("image: a.pgm\nresolution: -1\norigin: [0,0,0]\n", "m.yaml");
            }).find("'resolution' must be > 0 (line 2)"),
            std::string::npos);
  EXPECT_NE(expect_format_error([] {
              (void)parse_ros_map_yaml("image: a.pgm\nresolution: 1\norigin: [0,0,0]\ncolour: 3\n",
                                       "m.yaml");
            }).find("unknown key 'colour' (line 4)"),
            std::string::npos);
  EXPECT_NE(expect_format_error([] {
              (void)parse_ros_map_yaml("image: a.pgm\nresolution: 1\norigin: [0,0,0.5]\n",
                                       "m.yaml");
            }).find("not supported"),
            std::string::npos);
  EXPECT_NE(expect_format_error([] {
              (void)parse_ros_map_yaml("image: a.pgm\nresolution: abc\norigin: [0,0,0]\n",
                                       "m.yaml");
            }).find("must be a number"),
            std::string::npos);
  EXPECT_NE(expect_format_error([] {
              (void)parse_ros_map_yaml("image: [\n", "m.yaml");
            }).find("invalid YAML"),
            std::string::npos);
  EXPECT_NE(expect_format_error([] {
              (void)parse_ros_map_yaml(
                  "image: a\nresolution: 1\norigin: [0,0,0]\nfree_thresh: 0.9\n", "m.yaml");
            }).find("thresholds"),
            std::string::npos);
}

// map_server's rule: p = (255 - value) / 255 (after negate); occupied when
// p > occupied_thresh, free when p < free_thresh, else unknown (trinary) or
// scaled to 1 + 98 (p - free) / (occ - free) (scale).
TEST(RosMap, ClassifiesPixelsLikeMapServer) {
  Image img{5, 1, 1, 255, {0, 254, 205, 100, 50}};
  RosMapMetadata meta;
  meta.resolution = 0.5;
  {
    const map::GridMap m = ros_map_from_image(meta, img, "t");
    const auto occ = m.layer(m.layer_id("occupancy"));
    const auto obstacle = m.layer(m.layer_id("obstacle"));
    const auto elevation = m.layer(m.layer_id("elevation"));
    EXPECT_EQ(occ[0], 100.0f);
    EXPECT_EQ(obstacle[0], 1.0f);
    EXPECT_EQ(occ[1], 0.0f);
    EXPECT_EQ(obstacle[1], 0.0f);
    EXPECT_EQ(elevation[1], 0.0f);
    EXPECT_TRUE(std::isnan(occ[2]));  // p = 0.196: between the thresholds
    EXPECT_TRUE(std::isnan(elevation[2]));
    EXPECT_TRUE(std::isnan(occ[3]));  // p = 0.608
    EXPECT_EQ(occ[4], 100.0f);        // p = 0.804
  }
  meta.mode = "scale";
  {
    const map::GridMap m = ros_map_from_image(meta, img, "t");
    const auto occ = m.layer(m.layer_id("occupancy"));
    const double p = (255.0 - 100.0) / 255.0;
    EXPECT_NEAR(occ[3], 1.0 + 98.0 * (p - 0.196) / (0.65 - 0.196), 1e-4);
  }
  meta.mode = "trinary";
  meta.negate = true;
  {
    const map::GridMap m = ros_map_from_image(meta, img, "t");
    const auto occ = m.layer(m.layer_id("occupancy"));
    EXPECT_EQ(occ[0], 0.0f);    // 0 negated is white: free
    EXPECT_EQ(occ[1], 100.0f);  // 254 negated is black: occupied
  }
}

TEST(RosMap, ImageRowZeroIsTheTopOfTheMap) {
  Image img{1, 2, 1, 255, {0, 254}};  // top black, bottom white
  RosMapMetadata meta;
  meta.resolution = 1.0;
  meta.origin = {10.0, 20.0};
  const map::GridMap m = ros_map_from_image(meta, img, "t");
  const map::LayerId obstacle = m.layer_id("obstacle");
  EXPECT_EQ(m.at(obstacle, m.geometry().cell_of({10.5, 20.5})), 0.0f);  // bottom row: y = 0
  EXPECT_EQ(m.at(obstacle, m.geometry().cell_of({10.5, 21.5})), 1.0f);
}

TEST(RosMap, RealTurtlebot3Map) {
  if (!have_shared()) GTEST_SKIP() << "shared data not found at " << kShared;
  const std::string yaml = kShared + "/ros_maps/turtlebot3_world.yaml";
  const map::GridMap m = load_ros_map(yaml);
  const map::GridGeometry& g = m.geometry();
  EXPECT_EQ(g.width, 384);
  EXPECT_EQ(g.height, 384);
  EXPECT_DOUBLE_EQ(g.resolution, 0.05);
  EXPECT_EQ(g.origin, (Vec2{-10.0, -10.0}));
  // Saved SLAM maps use 0 (occupied), 205 (unknown) and 254 (free): count
  // the raw pixels independently and compare with the classification.
  const Image img = decode_image(read_file(kShared + "/ros_maps/turtlebot3_world.pgm"), "tb3");
  std::size_t black = 0, white = 0, grey = 0;
  for (std::uint16_t v : img.samples) {
    black += v == 0 ? 1 : 0;
    white += v == 254 ? 1 : 0;
    grey += v == 205 ? 1 : 0;
  }
  EXPECT_EQ(black + white + grey, img.samples.size());
  std::size_t occupied = 0, free = 0, unknown = 0;
  for (float v : m.layer(m.layer_id("occupancy"))) {
    occupied += v == 100.0f ? 1 : 0;
    free += v == 0.0f ? 1 : 0;
    unknown += std::isnan(v) ? 1 : 0;
  }
  EXPECT_EQ(occupied, black);
  EXPECT_EQ(free, white);
  EXPECT_EQ(unknown, grey);
  EXPECT_GT(free, 5000u);
}

TEST(Heightmap, ScaleOffsetAndTransparency) {
  const Image img =
      decode_png(encode_png(2, 1, PNG_COLOR_TYPE_GRAY_ALPHA, 16, {65535, 65535, 0, 0}), "h.png");
  const map::GridMap m = heightmap_from_image(img, {0.1, {1.0, 2.0}, 3.0, -1.0}, "h.png");
  const auto e = m.layer(m.layer_id("elevation"));
  EXPECT_NEAR(e[0], 2.0, 1e-6);   // -1 + 3 * 1
  EXPECT_TRUE(std::isnan(e[1]));  // alpha 0
  EXPECT_NE(expect_format_error([&] {
              (void)heightmap_from_image(img, {-0.1, {}, 1.0, 0.0}, "h.png");
            }).find("resolution"),
            std::string::npos);
}

const char* kSmallMap =
    "type octile\nheight 3\nwidth 4\nmap\n"
    "..@.\n"
    ".T..\n"
    "....\n";

TEST(MovingAi, ParsesAndConvertsWithTopRowLast) {
  const MovingAiMap mai = parse_movingai_map(kSmallMap, "s.map");
  EXPECT_EQ(mai.width, 4);
  EXPECT_EQ(mai.height, 3);
  EXPECT_FALSE(mai.passable(2, 0));
  EXPECT_FALSE(mai.passable(1, 1));
  EXPECT_TRUE(mai.passable(0, 0));
  const map::GridMap m = movingai_to_grid(mai, 0.5, {0.0, 0.0});
  const map::LayerId o = m.layer_id("obstacle");
  EXPECT_EQ(m.at(o, {2, 2}), 1.0f);  // text row 0 is grid row 2
  EXPECT_EQ(m.at(o, {1, 1}), 1.0f);
  EXPECT_EQ(m.at(o, {2, 0}), 0.0f);
  const Vec2 c = movingai_cell_center(2, 0, 3, 0.5, {0.0, 0.0});
  EXPECT_EQ(m.at(o, m.geometry().cell_of(c)), 1.0f);
}

TEST(MovingAi, BadMapsAndScenarios) {
  EXPECT_NE(expect_format_error([] {
              (void)parse_movingai_map("type octile\nheight 3\n", "a.map");
            }).find("a.map: truncated"),
            std::string::npos);
  EXPECT_NE(expect_format_error([] {
              (void)parse_movingai_map("type octile\nheight 8192\nwidth 8192\nmap\n.\n", "c.map");
            }).find("c.map: truncated: 8192 x 8192 cells cannot fit"),
            std::string::npos);
  EXPECT_NE(expect_format_error([] {
              (void)parse_movingai_map("type hex\nheight 1\nwidth 1\nmap\n.\n", "b.map");
            }).find("unsupported map type"),
            std::string::npos);
  EXPECT_NE(expect_format_error([] {
              (void)parse_movingai_map("type octile\nheight 2\nwidth 2\nmap\n..\n", "c.map");
            }).find("expected 2 map rows, found 1"),
            std::string::npos);
  EXPECT_NE(expect_format_error([] {
              (void)parse_movingai_map("type octile\nheight 1\nwidth 2\nmap\n.\n", "d.map");
            }).find("line 5: expected 2 characters"),
            std::string::npos);
  EXPECT_NE(expect_format_error([] {
              (void)parse_movingai_map("type octile\nheight 1\nwidth 2\nmap\n.x\n", "e.map");
            }).find("unknown terrain character 'x'"),
            std::string::npos);
  EXPECT_NE(expect_format_error([] {
              (void)parse_movingai_scen("version 1\n0\tm.map\t4\t3\t0\t0\t9\t0\t3.0\n", "s.scen");
            }).find("line 2: start or goal outside"),
            std::string::npos);
  EXPECT_NE(expect_format_error([] {
              (void)parse_movingai_scen("version 1\n0\tm.map\t4\n", "s.scen");
            }).find("expected 9 fields"),
            std::string::npos);
  EXPECT_NE(expect_format_error([] {
              (void)parse_movingai_scen("version 1\n", "s.scen");
            }).find("no problems"),
            std::string::npos);
  const auto p =
      parse_movingai_scen("version 1\n2\tm.map\t4\t3\t0\t0\t3\t2\t3.82842712\n", "s.scen");
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].goal_x, 3);
  EXPECT_NEAR(p[0].optimal_length, 3.82842712, 1e-9);
}

/// Octile shortest path (diagonal sqrt(2), no corner cutting), as the Moving
/// AI benchmarks define it, by Dijkstra on the parsed map.
double octile_distance(const MovingAiMap& m, int sx, int sy, int gx, int gy) {
  const int w = m.width;
  std::vector<double> dist(static_cast<std::size_t>(w * m.height),
                           std::numeric_limits<double>::infinity());
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  dist[static_cast<std::size_t>(sy * w + sx)] = 0.0;
  queue.push({0.0, sy * w + sx});
  while (!queue.empty()) {
    const auto [d, i] = queue.top();
    queue.pop();
    if (d > dist[static_cast<std::size_t>(i)]) continue;
    const int x = i % w;
    const int y = i / w;
    if (x == gx && y == gy) return d;
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0) continue;
        const int nx = x + dx;
        const int ny = y + dy;
        if (nx < 0 || ny < 0 || nx >= w || ny >= m.height || !m.passable(nx, ny)) continue;
        if (dx != 0 && dy != 0 && (!m.passable(x + dx, y) || !m.passable(x, y + dy))) continue;
        const double nd = d + (dx != 0 && dy != 0 ? std::sqrt(2.0) : 1.0);
        if (nd < dist[static_cast<std::size_t>(ny * w + nx)]) {
          dist[static_cast<std::size_t>(ny * w + nx)] = nd;
          queue.push({nd, ny * w + nx});
        }
      }
    }
  }
  return std::numeric_limits<double>::infinity();
}

TEST(MovingAi, RealBerlinMapMatchesItsBenchmarkLengths) {
  if (!have_shared()) GTEST_SKIP() << "shared data not found at " << kShared;
  const std::string dir = kShared + "/movingai/";
  const MovingAiMap m = parse_movingai_map(read_text_file(dir + "Berlin_0_256.map"), "berlin");
  EXPECT_EQ(m.width, 256);
  EXPECT_EQ(m.height, 256);
  const auto problems = parse_movingai_scen(read_text_file(dir + "Berlin_0_256.map.scen"), "scen");
  ASSERT_EQ(problems.size(), 930u);
  for (std::size_t i = 0; i < problems.size(); ++i) {
    const auto& p = problems[i];
    ASSERT_TRUE(m.passable(p.start_x, p.start_y)) << "problem " << i;
    ASSERT_TRUE(m.passable(p.goal_x, p.goal_y)) << "problem " << i;
  }
  // The published optimal lengths, recomputed on our parse (every 31st problem).
  for (std::size_t i = 0; i < problems.size(); i += 31) {
    const auto& p = problems[i];
    EXPECT_NEAR(octile_distance(m, p.start_x, p.start_y, p.goal_x, p.goal_y), p.optimal_length,
                1e-4)
        << "problem " << i;
  }
}

TEST(Csv, ParsesRowsUnknownsAndErrors) {
  const map::GridMap m = parse_csv_grid("# heights\n1, 2, nan\n4,,6\n", "g.csv", 0.5, {0.0, 0.0});
  EXPECT_EQ(m.geometry().width, 3);
  EXPECT_EQ(m.geometry().height, 2);
  const map::LayerId e = m.layer_id("elevation");
  EXPECT_EQ(m.at(e, {0, 1}), 1.0f);  // first line is the top row
  EXPECT_EQ(m.at(e, {2, 0}), 6.0f);
  EXPECT_TRUE(std::isnan(m.at(e, {2, 1})));
  EXPECT_TRUE(std::isnan(m.at(e, {1, 0})));
  EXPECT_NE(expect_format_error([] {
              (void)parse_csv_grid("1,2\n3\n", "r.csv", 1.0, {});
            }).find("r.csv: line 2: expected 2 values, found 1"),
            std::string::npos);
  EXPECT_NE(expect_format_error([] {
              (void)parse_csv_grid("1,abc\n", "n.csv", 1.0, {});
            }).find("'abc' is not a number"),
            std::string::npos);
  EXPECT_NE(expect_format_error([] {
              (void)parse_csv_grid("# only\n", "e.csv", 1.0, {});
            }).find("no data rows"),
            std::string::npos);
  EXPECT_NE(expect_format_error([] {
              (void)parse_csv_grid("1\n", "z.csv", -1.0, {});
            }).find("resolution"),
            std::string::npos);
}

TEST(LoadMapFile, ByExtensionAndErrors) {
  const std::string dir = ::testing::TempDir();
  {
    std::ofstream(dir + "/g.csv") << "0,0\n0,0\n";
    std::ofstream(dir + "/s.map") << kSmallMap;
  }
  MapFileOptions o;
  o.resolution = 0.25;
  EXPECT_EQ(load_map_file(dir + "/g.csv", o).geometry().width, 2);
  EXPECT_EQ(load_map_file(dir + "/s.map", o).geometry().height, 3);
  EXPECT_NE(expect_format_error([&] {
              (void)load_map_file(dir + "/x.bmp", o);
            }).find("cannot tell the map format"),
            std::string::npos);
  EXPECT_NE(expect_format_error([&] {
              (void)load_map_file(dir + "/missing.csv", o);
            }).find("cannot open"),
            std::string::npos);
  EXPECT_EQ(parse_map_format("movingai"), MapFormat::kMovingAi);
  EXPECT_FALSE(parse_map_format("bmp"));
}

}  // namespace
}  // namespace clfnav::io
