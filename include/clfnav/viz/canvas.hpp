#pragma once
/// @file
/// Raster figures (PNG) drawn with cairo: a Canvas holds one image; Axes map
/// a world rectangle [m] (or any two quantities) onto a pixel rectangle of
/// it, with ticks, a grid and labels. Cairo stays out of this header.

#include <cstdio>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <clfnav/core/pose.hpp>

namespace clfnav::viz {

/// An RGBA colour, each channel in [0, 1].
struct Color {
  double r{0.0};
  double g{0.0};
  double b{0.0};
  double a{1.0};
};

/// A qualitative palette colour by index (cycles), for families of curves.
[[nodiscard]] Color palette(std::size_t index) noexcept;

/// Continuous colour maps for raster layers.
enum class Colormap {
  kViridis,  ///< perceptually uniform, dark blue to yellow (elevation).
  kMagma,    ///< black to light yellow (cost).
  kGray,     ///< black to white (clearance).
};

/// The colour of @p t in [0, 1] (clamped) on @p map.
[[nodiscard]] Color colormap(Colormap map, double t) noexcept;

/// A raster of colours, row 0 at the bottom (data y up), for Axes::image.
struct ColorRaster {
  int width{0};
  int height{0};
  std::vector<Color> pixels;  ///< width * height, row-major from the bottom row.
};

/// Maps @p values (row-major, row 0 at the bottom) through @p map over
/// [lo, hi]; NaN cells get @p unknown.
[[nodiscard]] ColorRaster colorize(std::span<const float> values, int width, int height,
                                   Colormap map, double lo, double hi,
                                   Color unknown = {0.75, 0.75, 0.75});

/// An axis-aligned rectangle in data coordinates.
struct Bounds {
  double x_min{0.0};
  double x_max{1.0};
  double y_min{0.0};
  double y_max{1.0};

  /// The smallest bounds holding every point (unit box at the origin when empty).
  [[nodiscard]] static Bounds around(std::span<const Vec2> points);
  /// These bounds grown by @p margin on every side.
  [[nodiscard]] Bounds padded(double margin) const noexcept;
  /// These bounds grown to also hold @p p.
  [[nodiscard]] Bounds including(Vec2 p) const noexcept;
};

/// A rectangle of pixels, y pointing down.
struct PixelRect {
  double left{0.0};
  double top{0.0};
  double width{0.0};
  double height{0.0};
};

/// How an Axes maps data to pixels.
struct AxesStyle {
  bool equal_aspect{true};  ///< one data unit is as long on x as on y (maps, paths).
  std::string title;        ///< drawn above the axes.
  std::string x_label{"x [m]"};
  std::string y_label{"y [m]"};
};

class Canvas;

/// A data-coordinate view onto part of a canvas. Created by Canvas::axes();
/// valid while its canvas lives.
class Axes {
 public:
  /// Grid lines every @p spacing data units on both axes (<= 0: automatic).
  void grid(double spacing = 0.0);
  /// A polyline through @p points.
  void line(std::span<const Vec2> points, Color color, double width_px = 1.5);
  /// An arrow of @p length data units from @p from along @p heading [rad].
  void arrow(Vec2 from, double heading, double length, Color color, double width_px = 1.2);
  /// A filled circle of @p radius_px pixels.
  void dot(Vec2 at, double radius_px, Color color);
  /// A cross marker of @p size_px pixels.
  void cross(Vec2 at, double size_px, Color color, double width_px = 2.0);
  /// A text label anchored at data point @p at, offset by (dx, dy) pixels.
  void label(Vec2 at, std::string_view text, Color color, double dx_px = 6.0, double dy_px = -6.0);
  /// Paints @p raster so that it covers @p extent in data coordinates
  /// (nearest-neighbour, no smoothing).
  void image(const ColorRaster& raster, const Bounds& extent);
  /// A polygon outline through @p points (closed).
  void polygon(std::span<const Vec2> points, Color color, double width_px = 1.5);
  /// A legend box in the top-left corner of the axes.
  void legend(const std::vector<std::pair<std::string, Color>>& entries);
  /// Frame, ticks, tick labels, axis labels and title; call last.
  void finish();

  /// Data point to pixel.
  [[nodiscard]] Vec2 to_pixel(Vec2 p) const noexcept;
  [[nodiscard]] const Bounds& bounds() const noexcept { return bounds_; }

 private:
  friend class Canvas;
  Axes(Canvas& canvas, PixelRect rect, Bounds bounds, AxesStyle style);

  Canvas* canvas_;
  PixelRect rect_;
  Bounds bounds_;
  AxesStyle style_;
  double scale_x_{1.0};
  double scale_y_{1.0};
};

/// An RGB raster image to draw on; saved as PNG.
class Canvas {
 public:
  /// A white canvas of the given size in pixels (each in [16, 16384]);
  /// throws std::invalid_argument otherwise.
  Canvas(int width_px, int height_px);
  ~Canvas();
  Canvas(const Canvas&) = delete;
  Canvas& operator=(const Canvas&) = delete;

  [[nodiscard]] int width() const noexcept;
  [[nodiscard]] int height() const noexcept;

  /// Axes drawn inside @p rect (tick labels take a margin inside it).
  [[nodiscard]] Axes axes(PixelRect rect, Bounds bounds, AxesStyle style = {});

  /// Text at pixel position (x, y) (baseline-left), @p size_px high.
  void text(double x_px, double y_px, std::string_view text, double size_px = 14.0,
            Color color = {});

  /// A filled rectangle in pixels with a thin dark outline (legend swatches).
  void swatch(PixelRect rect, Color color);

  /// A vertical colour bar for @p map over [lo, hi] in @p rect, with ticks and a label.
  void colorbar(PixelRect rect, Colormap map, double lo, double hi, std::string_view label);

  /// Writes the canvas as PNG; throws std::runtime_error naming the path on failure.
  void save_png(const std::string& path) const;

  /// Paints @p other (of the same size) over this canvas: a background drawn
  /// once, reused for every frame of an animation. Throws
  /// std::invalid_argument when the sizes differ.
  void copy_from(const Canvas& other);

  /// Writes the pixels as raw 8-bit BGRX rows, top row first (ffmpeg's
  /// -f rawvideo -pix_fmt bgr0); returns false when the stream fails.
  [[nodiscard]] bool write_bgrx(std::FILE* out) const;

 private:
  friend class Axes;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace clfnav::viz
