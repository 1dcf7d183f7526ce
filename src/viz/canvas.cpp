#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <cairo.h>

#include <clfnav/viz/canvas.hpp>

namespace clfnav::viz {

struct Canvas::Impl {
  cairo_surface_t* surface{nullptr};
  cairo_t* cr{nullptr};
  int width{0};
  int height{0};
};

namespace {

constexpr double kMarginLeft = 62.0;
constexpr double kMarginRight = 14.0;
constexpr double kMarginTop = 30.0;
constexpr double kMarginBottom = 44.0;

void set_color(cairo_t* cr, Color c) {
  cairo_set_source_rgba(cr, c.r, c.g, c.b, c.a);
}

/// A "nice" tick spacing (1, 2 or 5 times a power of ten) giving about
/// @p target ticks over @p span.
double nice_step(double span, double target) {
  if (!(span > 0.0) || !std::isfinite(span)) return 1.0;
  const double raw = span / target;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  const double fraction = raw / power;
  const double nice = fraction < 1.5 ? 1.0 : fraction < 3.5 ? 2.0 : fraction < 7.5 ? 5.0 : 10.0;
  return nice * power;
}

std::string tick_text(double value, double step) {
  char buffer[32];
  const int decimals = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  std::snprintf(buffer, sizeof(buffer), "%.*f", decimals, std::abs(value) < 1e-12 ? 0.0 : value);
  return buffer;
}

void show_text(cairo_t* cr, double x, double y, std::string_view text, double size,
               double align_x = 0.0, double align_y = 0.0) {
  const std::string s(text);
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size);
  cairo_text_extents_t extents;
  cairo_text_extents(cr, s.c_str(), &extents);
  cairo_move_to(cr, x - align_x * extents.width - extents.x_bearing, y + align_y * extents.height);
  cairo_show_text(cr, s.c_str());
}

}  // namespace

Color palette(std::size_t index) noexcept {
  static constexpr Color kColors[] = {{0.12, 0.47, 0.71}, {0.84, 0.15, 0.16}, {0.17, 0.63, 0.17},
                                      {1.00, 0.50, 0.05}, {0.58, 0.40, 0.74}, {0.55, 0.34, 0.29},
                                      {0.89, 0.47, 0.76}, {0.50, 0.50, 0.50}, {0.74, 0.74, 0.13},
                                      {0.09, 0.75, 0.81}};
  return kColors[index % (sizeof(kColors) / sizeof(kColors[0]))];
}

Color colormap(Colormap map, double t) noexcept {
  // Control points sampled from matplotlib's viridis and magma.
  static constexpr Color kViridis[] = {
      {0.267, 0.005, 0.329}, {0.283, 0.141, 0.458}, {0.254, 0.265, 0.530}, {0.207, 0.372, 0.553},
      {0.164, 0.471, 0.558}, {0.128, 0.567, 0.551}, {0.135, 0.659, 0.518}, {0.267, 0.749, 0.441},
      {0.478, 0.821, 0.318}, {0.741, 0.873, 0.150}, {0.993, 0.906, 0.144}};
  static constexpr Color kMagma[] = {
      {0.001, 0.000, 0.014}, {0.078, 0.054, 0.211}, {0.232, 0.060, 0.438}, {0.390, 0.100, 0.502},
      {0.550, 0.161, 0.506}, {0.716, 0.215, 0.475}, {0.868, 0.288, 0.409}, {0.967, 0.439, 0.360},
      {0.994, 0.624, 0.427}, {0.995, 0.812, 0.573}, {0.987, 0.991, 0.750}};
  if (!(t >= 0.0)) t = 0.0;
  if (t > 1.0) t = 1.0;
  if (map == Colormap::kGray) return {t, t, t};
  const Color* table = map == Colormap::kViridis ? kViridis : kMagma;
  const double x = t * 10.0;
  const int i = std::min(9, static_cast<int>(x));
  const double f = x - i;
  const Color a = table[i];
  const Color b = table[i + 1];
  return {a.r + f * (b.r - a.r), a.g + f * (b.g - a.g), a.b + f * (b.b - a.b)};
}

ColorRaster colorize(std::span<const float> values, int width, int height, Colormap map, double lo,
                     double hi, Color unknown) {
  ColorRaster raster{width, height, {}};
  raster.pixels.resize(values.size());
  const double span = hi > lo ? hi - lo : 1.0;
  for (std::size_t i = 0; i < values.size(); ++i) {
    const float v = values[i];
    raster.pixels[i] =
        std::isnan(v) ? unknown : colormap(map, (static_cast<double>(v) - lo) / span);
  }
  return raster;
}

Bounds Bounds::around(std::span<const Vec2> points) {
  if (points.empty()) return {};
  Bounds b{points[0].x, points[0].x, points[0].y, points[0].y};
  for (const Vec2& p : points) b = b.including(p);
  return b;
}

Bounds Bounds::padded(double margin) const noexcept {
  return {x_min - margin, x_max + margin, y_min - margin, y_max + margin};
}

Bounds Bounds::including(Vec2 p) const noexcept {
  if (!p.is_finite()) return *this;
  return {std::min(x_min, p.x), std::max(x_max, p.x), std::min(y_min, p.y), std::max(y_max, p.y)};
}

Canvas::Canvas(int width_px, int height_px) : impl_(std::make_unique<Impl>()) {
  if (width_px < 16 || height_px < 16 || width_px > 16384 || height_px > 16384) {
    throw std::invalid_argument("Canvas: size " + std::to_string(width_px) + " x " +
                                std::to_string(height_px) +
                                " px is invalid: each must be in [16, 16384]");
  }
  impl_->width = width_px;
  impl_->height = height_px;
  impl_->surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, width_px, height_px);
  impl_->cr = cairo_create(impl_->surface);
  cairo_set_source_rgb(impl_->cr, 1.0, 1.0, 1.0);
  cairo_paint(impl_->cr);
}

Canvas::~Canvas() {
  cairo_destroy(impl_->cr);
  cairo_surface_destroy(impl_->surface);
}

int Canvas::width() const noexcept {
  return impl_->width;
}
int Canvas::height() const noexcept {
  return impl_->height;
}

Axes Canvas::axes(PixelRect rect, Bounds bounds, AxesStyle style) {
  return Axes(*this, rect, bounds, std::move(style));
}

void Canvas::text(double x_px, double y_px, std::string_view text, double size_px, Color color) {
  set_color(impl_->cr, color);
  show_text(impl_->cr, x_px, y_px, text, size_px);
}

void Canvas::swatch(PixelRect rect, Color color) {
  cairo_t* cr = impl_->cr;
  set_color(cr, color);
  cairo_rectangle(cr, rect.left, rect.top, rect.width, rect.height);
  cairo_fill_preserve(cr);
  cairo_set_source_rgba(cr, 0.0, 0.0, 0.0, 0.6);
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);
}

void Canvas::colorbar(PixelRect rect, Colormap map, double lo, double hi, std::string_view label) {
  cairo_t* cr = impl_->cr;
  const double bar_w = std::min(18.0, rect.width * 0.4);
  const double top = rect.top + 20.0;
  const double height = std::max(10.0, rect.height - 40.0);
  const int steps = static_cast<int>(height);
  for (int i = 0; i < steps; ++i) {
    const Color c = colormap(map, 1.0 - static_cast<double>(i) / std::max(1, steps - 1));
    set_color(cr, c);
    cairo_rectangle(cr, rect.left, top + i, bar_w, 1.5);
    cairo_fill(cr);
  }
  cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, rect.left + 0.5, top + 0.5, bar_w, height);
  cairo_stroke(cr);
  const double span = hi > lo ? hi - lo : 1.0;
  const double step = nice_step(span, 5.0);
  for (double v = std::ceil(lo / step) * step; v <= hi + 1e-9 * step; v += step) {
    const double y = top + height * (1.0 - (v - lo) / span);
    cairo_move_to(cr, rect.left + bar_w, y);
    cairo_line_to(cr, rect.left + bar_w + 4.0, y);
    cairo_stroke(cr);
    show_text(cr, rect.left + bar_w + 6.0, y, tick_text(v, step), 11.0, 0.0, 0.4);
  }
  show_text(cr, rect.left, rect.top + 12.0, label, 12.0);
}

void Canvas::save_png(const std::string& path) const {
  cairo_surface_flush(impl_->surface);
  const cairo_status_t status = cairo_surface_write_to_png(impl_->surface, path.c_str());
  if (status != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error("cannot write PNG '" + path + "': " + cairo_status_to_string(status));
  }
}

void Canvas::copy_from(const Canvas& other) {
  if (other.width() != width() || other.height() != height()) {
    throw std::invalid_argument("Canvas::copy_from: sizes differ");
  }
  cairo_surface_flush(other.impl_->surface);
  cairo_save(impl_->cr);
  cairo_set_source_surface(impl_->cr, other.impl_->surface, 0.0, 0.0);
  cairo_set_operator(impl_->cr, CAIRO_OPERATOR_SOURCE);
  cairo_paint(impl_->cr);
  cairo_restore(impl_->cr);
}

bool Canvas::write_bgrx(std::FILE* out) const {
  cairo_surface_flush(impl_->surface);
  const unsigned char* data = cairo_image_surface_get_data(impl_->surface);
  const int stride = cairo_image_surface_get_stride(impl_->surface);
  const auto row = static_cast<std::size_t>(impl_->width) * 4;
  for (int y = 0; y < impl_->height; ++y) {
    if (std::fwrite(data + static_cast<std::ptrdiff_t>(y) * stride, 1, row, out) != row)
      return false;
  }
  return true;
}

Axes::Axes(Canvas& canvas, PixelRect rect, Bounds bounds, AxesStyle style)
    : canvas_(&canvas), style_(std::move(style)) {
  rect_ = {rect.left + kMarginLeft, rect.top + kMarginTop,
           std::max(1.0, rect.width - kMarginLeft - kMarginRight),
           std::max(1.0, rect.height - kMarginTop - kMarginBottom)};
  if (!(bounds.x_max > bounds.x_min)) bounds.x_max = bounds.x_min + 1.0;
  if (!(bounds.y_max > bounds.y_min)) bounds.y_max = bounds.y_min + 1.0;
  if (style_.equal_aspect) {
    // Grow the data range along one axis so that the pixel area is filled.
    const double scale = std::min(rect_.width / (bounds.x_max - bounds.x_min),
                                  rect_.height / (bounds.y_max - bounds.y_min));
    const double cx = 0.5 * (bounds.x_min + bounds.x_max);
    const double cy = 0.5 * (bounds.y_min + bounds.y_max);
    bounds = {cx - 0.5 * rect_.width / scale, cx + 0.5 * rect_.width / scale,
              cy - 0.5 * rect_.height / scale, cy + 0.5 * rect_.height / scale};
  }
  bounds_ = bounds;
  scale_x_ = rect_.width / (bounds_.x_max - bounds_.x_min);
  scale_y_ = rect_.height / (bounds_.y_max - bounds_.y_min);
}

Vec2 Axes::to_pixel(Vec2 p) const noexcept {
  return {rect_.left + (p.x - bounds_.x_min) * scale_x_,
          rect_.top + rect_.height - (p.y - bounds_.y_min) * scale_y_};
}

namespace {
void clip_to(cairo_t* cr, const PixelRect& r) {
  cairo_save(cr);
  cairo_rectangle(cr, r.left, r.top, r.width, r.height);
  cairo_clip(cr);
}
}  // namespace

void Axes::grid(double spacing) {
  cairo_t* cr = canvas_->impl_->cr;
  clip_to(cr, rect_);
  const double sx = spacing > 0.0 ? spacing : nice_step(bounds_.x_max - bounds_.x_min, 8.0);
  const double sy = spacing > 0.0 ? spacing : nice_step(bounds_.y_max - bounds_.y_min, 8.0);
  cairo_set_source_rgba(cr, 0.0, 0.0, 0.0, 0.12);
  cairo_set_line_width(cr, 1.0);
  for (double x = std::ceil(bounds_.x_min / sx) * sx; x <= bounds_.x_max; x += sx) {
    const double px = std::round(to_pixel({x, 0.0}).x) + 0.5;
    cairo_move_to(cr, px, rect_.top);
    cairo_line_to(cr, px, rect_.top + rect_.height);
  }
  for (double y = std::ceil(bounds_.y_min / sy) * sy; y <= bounds_.y_max; y += sy) {
    const double py = std::round(to_pixel({0.0, y}).y) + 0.5;
    cairo_move_to(cr, rect_.left, py);
    cairo_line_to(cr, rect_.left + rect_.width, py);
  }
  cairo_stroke(cr);
  cairo_restore(cr);
}

void Axes::line(std::span<const Vec2> points, Color color, double width_px) {
  if (points.size() < 2) return;
  cairo_t* cr = canvas_->impl_->cr;
  clip_to(cr, rect_);
  set_color(cr, color);
  cairo_set_line_width(cr, width_px);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  bool pen_down = false;
  for (const Vec2& p : points) {
    if (!p.is_finite()) {
      pen_down = false;
      continue;
    }
    const Vec2 q = to_pixel(p);
    if (pen_down) {
      cairo_line_to(cr, q.x, q.y);
    } else {
      cairo_move_to(cr, q.x, q.y);
      pen_down = true;
    }
  }
  cairo_stroke(cr);
  cairo_restore(cr);
}

void Axes::arrow(Vec2 from, double heading, double length, Color color, double width_px) {
  cairo_t* cr = canvas_->impl_->cr;
  clip_to(cr, rect_);
  const Vec2 a = to_pixel(from);
  const Vec2 b = to_pixel(from + length * Vec2{std::cos(heading), std::sin(heading)});
  const double angle = std::atan2(b.y - a.y, b.x - a.x);
  const double head = std::clamp(0.35 * std::hypot(b.x - a.x, b.y - a.y), 3.0, 9.0);
  set_color(cr, color);
  cairo_set_line_width(cr, width_px);
  cairo_move_to(cr, a.x, a.y);
  cairo_line_to(cr, b.x, b.y);
  cairo_stroke(cr);
  cairo_move_to(cr, b.x, b.y);
  cairo_line_to(cr, b.x - head * std::cos(angle - 0.45), b.y - head * std::sin(angle - 0.45));
  cairo_line_to(cr, b.x - head * std::cos(angle + 0.45), b.y - head * std::sin(angle + 0.45));
  cairo_close_path(cr);
  cairo_fill(cr);
  cairo_restore(cr);
}

void Axes::dot(Vec2 at, double radius_px, Color color) {
  cairo_t* cr = canvas_->impl_->cr;
  clip_to(cr, rect_);
  const Vec2 q = to_pixel(at);
  set_color(cr, color);
  cairo_arc(cr, q.x, q.y, radius_px, 0.0, 2.0 * M_PI);
  cairo_fill(cr);
  cairo_restore(cr);
}

void Axes::cross(Vec2 at, double size_px, Color color, double width_px) {
  cairo_t* cr = canvas_->impl_->cr;
  clip_to(cr, rect_);
  const Vec2 q = to_pixel(at);
  const double h = 0.5 * size_px;
  set_color(cr, color);
  cairo_set_line_width(cr, width_px);
  cairo_move_to(cr, q.x - h, q.y - h);
  cairo_line_to(cr, q.x + h, q.y + h);
  cairo_move_to(cr, q.x - h, q.y + h);
  cairo_line_to(cr, q.x + h, q.y - h);
  cairo_stroke(cr);
  cairo_restore(cr);
}

void Axes::label(Vec2 at, std::string_view text, Color color, double dx_px, double dy_px) {
  cairo_t* cr = canvas_->impl_->cr;
  clip_to(cr, rect_);
  const Vec2 q = to_pixel(at);
  set_color(cr, color);
  show_text(cr, q.x + dx_px, q.y + dy_px, text, 12.0);
  cairo_restore(cr);
}

void Axes::image(const ColorRaster& raster, const Bounds& extent) {
  if (raster.width <= 0 || raster.height <= 0 ||
      raster.pixels.size() !=
          static_cast<std::size_t>(raster.width) * static_cast<std::size_t>(raster.height)) {
    throw std::invalid_argument("Axes::image: raster size does not match its pixels");
  }
  cairo_surface_t* surface =
      cairo_image_surface_create(CAIRO_FORMAT_ARGB32, raster.width, raster.height);
  cairo_surface_flush(surface);
  unsigned char* data = cairo_image_surface_get_data(surface);
  const int stride = cairo_image_surface_get_stride(surface);
  const auto channel = [](double v) {
    return static_cast<std::uint32_t>(std::lround(std::clamp(v, 0.0, 1.0) * 255.0));
  };
  for (int y = 0; y < raster.height; ++y) {
    // Image row 0 is the top: data row height - 1.
    auto* row = reinterpret_cast<std::uint32_t*>(data + static_cast<std::ptrdiff_t>(y) * stride);
    const std::size_t src_row =
        static_cast<std::size_t>(raster.height - 1 - y) * static_cast<std::size_t>(raster.width);
    for (int x = 0; x < raster.width; ++x) {
      const Color c = raster.pixels[src_row + static_cast<std::size_t>(x)];
      const std::uint32_t a = channel(c.a);
      row[x] = (a << 24U) | ((channel(c.r * c.a)) << 16U) | ((channel(c.g * c.a)) << 8U) |
               channel(c.b * c.a);
    }
  }
  cairo_surface_mark_dirty(surface);
  cairo_t* cr = canvas_->impl_->cr;
  clip_to(cr, rect_);
  const Vec2 top_left = to_pixel({extent.x_min, extent.y_max});
  const Vec2 bottom_right = to_pixel({extent.x_max, extent.y_min});
  cairo_translate(cr, top_left.x, top_left.y);
  cairo_scale(cr, (bottom_right.x - top_left.x) / raster.width,
              (bottom_right.y - top_left.y) / raster.height);
  cairo_set_source_surface(cr, surface, 0.0, 0.0);
  cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_NEAREST);
  cairo_paint(cr);
  cairo_restore(cr);
  cairo_surface_destroy(surface);
}

void Axes::polygon(std::span<const Vec2> points, Color color, double width_px) {
  if (points.size() < 2) return;
  std::vector<Vec2> closed(points.begin(), points.end());
  closed.push_back(points.front());
  line(closed, color, width_px);
}

void Axes::legend(const std::vector<std::pair<std::string, Color>>& entries) {
  if (entries.empty()) return;
  cairo_t* cr = canvas_->impl_->cr;
  constexpr double kRow = 18.0;
  double width = 0.0;
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 12.0);
  for (const auto& [text, color] : entries) {
    cairo_text_extents_t extents;
    cairo_text_extents(cr, text.c_str(), &extents);
    width = std::max(width, extents.x_advance);
  }
  const double left = rect_.left + 8.0;
  const double top = rect_.top + 8.0;
  cairo_set_source_rgba(cr, 1.0, 1.0, 1.0, 0.85);
  cairo_rectangle(cr, left, top, width + 44.0, kRow * static_cast<double>(entries.size()) + 8.0);
  cairo_fill_preserve(cr);
  cairo_set_source_rgba(cr, 0.0, 0.0, 0.0, 0.4);
  cairo_set_line_width(cr, 1.0);
  cairo_stroke(cr);
  for (std::size_t i = 0; i < entries.size(); ++i) {
    const double y = top + 4.0 + kRow * (static_cast<double>(i) + 0.5);
    set_color(cr, entries[i].second);
    cairo_set_line_width(cr, 3.0);
    cairo_move_to(cr, left + 6.0, y);
    cairo_line_to(cr, left + 30.0, y);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
    show_text(cr, left + 36.0, y, entries[i].first, 12.0, 0.0, 0.4);
  }
}

void Axes::finish() {
  cairo_t* cr = canvas_->impl_->cr;
  cairo_set_source_rgb(cr, 0.0, 0.0, 0.0);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, std::round(rect_.left) + 0.5, std::round(rect_.top) + 0.5,
                  std::round(rect_.width), std::round(rect_.height));
  cairo_stroke(cr);
  const double sx = nice_step(bounds_.x_max - bounds_.x_min, 7.0);
  const double sy = nice_step(bounds_.y_max - bounds_.y_min, 7.0);
  for (double x = std::ceil(bounds_.x_min / sx) * sx; x <= bounds_.x_max + 1e-9 * sx; x += sx) {
    const double px = to_pixel({x, 0.0}).x;
    const double bottom = rect_.top + rect_.height;
    cairo_move_to(cr, px, bottom);
    cairo_line_to(cr, px, bottom + 4.0);
    cairo_stroke(cr);
    show_text(cr, px, bottom + 17.0, tick_text(x, sx), 11.0, 0.5, 0.0);
  }
  for (double y = std::ceil(bounds_.y_min / sy) * sy; y <= bounds_.y_max + 1e-9 * sy; y += sy) {
    const double py = to_pixel({0.0, y}).y;
    cairo_move_to(cr, rect_.left - 4.0, py);
    cairo_line_to(cr, rect_.left, py);
    cairo_stroke(cr);
    show_text(cr, rect_.left - 7.0, py, tick_text(y, sy), 11.0, 1.0, 0.4);
  }
  show_text(cr, rect_.left + 0.5 * rect_.width, rect_.top + rect_.height + 36.0, style_.x_label,
            12.0, 0.5, 0.0);
  cairo_save(cr);
  cairo_translate(cr, rect_.left - 48.0, rect_.top + 0.5 * rect_.height);
  cairo_rotate(cr, -M_PI / 2.0);
  show_text(cr, 0.0, 0.0, style_.y_label, 12.0, 0.5, 0.0);
  cairo_restore(cr);
  if (!style_.title.empty()) {
    show_text(cr, rect_.left + 0.5 * rect_.width, rect_.top - 10.0, style_.title, 14.0, 0.5, 0.0);
  }
}

}  // namespace clfnav::viz
