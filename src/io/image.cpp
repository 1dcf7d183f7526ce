#include <cerrno>
#include <csetjmp>
#include <cstring>
#include <fstream>
#include <limits>
#include <memory>

#include <png.h>

#include <clfnav/io/image.hpp>

namespace clfnav::io {

void fail(std::string_view name, std::string_view problem) {
  std::string message(name);
  message += ": ";
  message += problem;
  throw FormatError(message);
}

double Image::color_mean(int x, int y) const noexcept {
  const std::size_t base = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                            static_cast<std::size_t>(x)) *
                           static_cast<std::size_t>(channels);
  const int colors = channels >= 3 ? 3 : 1;
  double sum = 0.0;
  for (int c = 0; c < colors; ++c) sum += samples[base + static_cast<std::size_t>(c)];
  return sum / colors;
}

double Image::alpha(int x, int y) const noexcept {
  if (!has_alpha()) return 1.0;
  const std::size_t base = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width) +
                            static_cast<std::size_t>(x)) *
                           static_cast<std::size_t>(channels);
  return samples[base + static_cast<std::size_t>(channels - 1)] / static_cast<double>(max_value);
}

namespace {

/// A cursor over PGM header tokens (whitespace and '#' comments skipped).
struct PgmReader {
  std::span<const std::uint8_t> bytes;
  std::size_t pos{0};
  std::string_view name;

  void skip_space() {
    while (pos < bytes.size()) {
      const auto c = static_cast<char>(bytes[pos]);
      if (c == '#') {
        while (pos < bytes.size() && bytes[pos] != '\n') ++pos;
      } else if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f') {
        ++pos;
      } else {
        return;
      }
    }
  }
  long number(std::string_view what) {
    skip_space();
    long value = 0;
    std::size_t digits = 0;
    while (pos < bytes.size() && bytes[pos] >= '0' && bytes[pos] <= '9') {
      value = value * 10 + (bytes[pos] - '0');
      ++pos;
      if (++digits > 9) fail(name, std::string(what) + " is too large");
    }
    if (digits == 0) fail(name, "expected " + std::string(what) + " in the PGM header");
    return value;
  }
};

}  // namespace

Image decode_pgm(std::span<const std::uint8_t> bytes, std::string_view name) {
  if (bytes.size() < 2 || bytes[0] != 'P' || (bytes[1] != '5' && bytes[1] != '2')) {
    fail(name, "not a PGM file (expected 'P5' or 'P2')");
  }
  const bool ascii = bytes[1] == '2';
  PgmReader r{bytes, 2, name};
  const long width = r.number("width");
  const long height = r.number("height");
  const long maxval = r.number("maxval");
  if (width < 1 || height < 1) fail(name, "width and height must be at least 1");
  if (static_cast<std::size_t>(width) * static_cast<std::size_t>(height) > kMaxImagePixels) {
    fail(name, "image of " + std::to_string(width) + " x " + std::to_string(height) +
                   " pixels is too large");
  }
  if (maxval < 1 || maxval > 65535)
    fail(name, "maxval " + std::to_string(maxval) + " is not in [1, 65535]");
  Image img;
  img.width = static_cast<int>(width);
  img.height = static_cast<int>(height);
  img.channels = 1;
  img.max_value = static_cast<int>(maxval);
  const std::size_t count = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  // The raster must be able to hold `count` samples before they are allocated,
  // so that a short header cannot claim a 128 MiB image (found by fuzz_pgm):
  // in text, n values take at least 2n - 1 bytes; in binary, exactly n or 2n.
  const std::size_t left = bytes.size() - r.pos;
  if (ascii && left + 1 < 2 * count) {
    fail(name, "truncated: " + std::to_string(count) + " pixel values cannot fit in the " +
                   std::to_string(left) + " bytes left");
  }
  const std::size_t bytes_per_sample = maxval > 255 ? 2 : 1;
  if (!ascii && (left == 0 || left - 1 < count * bytes_per_sample)) {
    fail(name, "truncated: expected " + std::to_string(count * bytes_per_sample) +
                   " bytes of pixels, found " + std::to_string(left == 0 ? 0 : left - 1));
  }
  img.samples.resize(count);
  if (ascii) {
    for (std::size_t i = 0; i < count; ++i) {
      const long v = r.number("pixel value");
      if (v > maxval) fail(name, "pixel value " + std::to_string(v) + " exceeds maxval");
      img.samples[i] = static_cast<std::uint16_t>(v);
    }
    return img;
  }
  // Exactly one whitespace byte separates the header from the raster.
  ++r.pos;
  for (std::size_t i = 0; i < count; ++i) {
    std::uint16_t v = bytes[r.pos + i * bytes_per_sample];
    if (bytes_per_sample == 2) v = static_cast<std::uint16_t>((v << 8U) | bytes[r.pos + 2 * i + 1]);
    if (v > maxval) fail(name, "pixel value " + std::to_string(v) + " exceeds maxval");
    img.samples[i] = v;
  }
  return img;
}

namespace {

struct PngContext {
  std::span<const std::uint8_t> bytes;
  std::size_t pos{0};
  char error[256]{};
};

void png_error_fn(png_structp png, png_const_charp message) {
  auto* ctx = static_cast<PngContext*>(png_get_error_ptr(png));
  std::snprintf(ctx->error, sizeof(ctx->error), "%s", message);
  png_longjmp(png, 1);
}

void png_warning_fn(png_structp, png_const_charp) {}

void png_read_fn(png_structp png, png_bytep out, png_size_t length) {
  auto* ctx = static_cast<PngContext*>(png_get_io_ptr(png));
  if (ctx->bytes.size() - ctx->pos < length) png_error(png, "truncated PNG data");
  std::memcpy(out, ctx->bytes.data() + ctx->pos, length);
  ctx->pos += length;
}

}  // namespace

Image decode_png(std::span<const std::uint8_t> bytes, std::string_view name) {
  if (bytes.size() < 8 || png_sig_cmp(bytes.data(), 0, 8) != 0)
    fail(name, "not a PNG file (bad signature)");
  // Everything libpng's longjmp may interrupt lives on the heap, behind a
  // pointer that is not modified after setjmp, so no automatic object has an
  // indeterminate value when the error branch runs.
  struct State {
    PngContext ctx;
    Image img;
    std::vector<png_bytep> rows;
    std::vector<std::uint8_t> raw;
    bool ok{false};
    bool too_large{false};
  };
  const auto state = std::make_unique<State>();
  state->ctx.bytes = bytes;
  png_structp png =
      png_create_read_struct(PNG_LIBPNG_VER_STRING, &state->ctx, png_error_fn, png_warning_fn);
  if (png == nullptr) fail(name, "cannot initialise libpng");
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    fail(name, "cannot initialise libpng");
  }
  if (setjmp(png_jmpbuf(png)) == 0) {
    png_set_read_fn(png, &state->ctx, png_read_fn);
    png_set_user_limits(png, 1U << 16, 1U << 16);
    png_read_info(png, info);
    const png_uint_32 width = png_get_image_width(png, info);
    const png_uint_32 height = png_get_image_height(png, info);
    const int color_type = png_get_color_type(png, info);
    const int bit_depth = png_get_bit_depth(png, info);
    if (static_cast<std::size_t>(width) * height > kMaxImagePixels) {
      state->too_large = true;
    } else {
      if (color_type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
      if (color_type == PNG_COLOR_TYPE_GRAY && bit_depth < 8) png_set_expand_gray_1_2_4_to_8(png);
      if (png_get_valid(png, info, PNG_INFO_tRNS)) png_set_tRNS_to_alpha(png);
      png_read_update_info(png, info);
      const int channels = png_get_channels(png, info);
      const int depth = png_get_bit_depth(png, info);
      const std::size_t row_bytes = png_get_rowbytes(png, info);
      state->raw.resize(row_bytes * height);
      state->rows.resize(height);
      for (png_uint_32 y = 0; y < height; ++y) state->rows[y] = state->raw.data() + y * row_bytes;
      png_read_image(png, state->rows.data());
      state->img.width = static_cast<int>(width);
      state->img.height = static_cast<int>(height);
      state->img.channels = channels;
      state->img.max_value = depth == 16 ? 65535 : 255;
      state->ok = true;
    }
  }
  png_destroy_read_struct(&png, &info, nullptr);
  if (state->too_large) fail(name, "PNG image is too large");
  if (!state->ok) fail(name, std::string("invalid PNG: ") + state->ctx.error);
  Image img = std::move(state->img);
  const std::vector<std::uint8_t>& raw = state->raw;
  const std::size_t count = static_cast<std::size_t>(img.width) *
                            static_cast<std::size_t>(img.height) *
                            static_cast<std::size_t>(img.channels);
  img.samples.resize(count);
  if (img.max_value == 65535) {
    for (std::size_t i = 0; i < count; ++i) {
      img.samples[i] = static_cast<std::uint16_t>((raw[2 * i] << 8U) | raw[2 * i + 1]);
    }
  } else {
    for (std::size_t i = 0; i < count; ++i) img.samples[i] = raw[i];
  }
  return img;
}

Image decode_image(std::span<const std::uint8_t> bytes, std::string_view name) {
  if (bytes.size() >= 8 && png_sig_cmp(bytes.data(), 0, 8) == 0) return decode_png(bytes, name);
  if (bytes.size() >= 2 && bytes[0] == 'P' && (bytes[1] == '5' || bytes[1] == '2'))
    return decode_pgm(bytes, name);
  fail(name, "unknown image format (expected PNG or PGM)");
}

std::vector<std::uint8_t> read_file(const std::string& path) {
  std::ifstream file(path, std::ios::binary | std::ios::ate);
  if (!file) fail(path, std::string("cannot open: ") + std::strerror(errno));
  const std::streamoff size = file.tellg();
  if (size < 0) fail(path, "cannot determine the file size");
  if (size > (std::streamoff{1} << 30)) fail(path, "file is larger than 1 GiB");
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
  file.seekg(0);
  if (size > 0 && !file.read(reinterpret_cast<char*>(bytes.data()), size)) fail(path, "read error");
  return bytes;
}

std::string read_text_file(const std::string& path) {
  const std::vector<std::uint8_t> bytes = read_file(path);
  return {bytes.begin(), bytes.end()};
}

}  // namespace clfnav::io
