#pragma once
/// @file
/// Decoding of the raster formats map files use: binary/ASCII PGM (P5/P2,
/// 8 or 16 bit) and PNG (any colour type, 8 or 16 bit, via libpng).

#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace clfnav::io {

/// A bad or unreadable input file: the message names the file and the problem.
class FormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Throws FormatError "<name>: <problem>".
[[noreturn]] void fail(std::string_view name, std::string_view problem);

/// A decoded image; row 0 is the top row.
struct Image {
  int width{0};
  int height{0};
  int channels{1};                     ///< 1 gray, 2 gray+alpha, 3 RGB, 4 RGBA.
  int max_value{255};                  ///< 255 or 65535 (or a PGM maxval).
  std::vector<std::uint16_t> samples;  ///< width * height * channels.

  [[nodiscard]] bool has_alpha() const noexcept { return channels == 2 || channels == 4; }
  /// Mean of the colour channels of pixel (x, y), in [0, max_value].
  [[nodiscard]] double color_mean(int x, int y) const noexcept;
  /// Alpha of pixel (x, y) in [0, 1] (1 without an alpha channel).
  [[nodiscard]] double alpha(int x, int y) const noexcept;
};

/// Largest accepted image: 2^26 pixels.
inline constexpr std::size_t kMaxImagePixels = std::size_t{1} << 26;

/// Decodes a P5 or P2 PGM. Throws FormatError naming @p name.
[[nodiscard]] Image decode_pgm(std::span<const std::uint8_t> bytes, std::string_view name);
/// Decodes a PNG. Throws FormatError naming @p name.
[[nodiscard]] Image decode_png(std::span<const std::uint8_t> bytes, std::string_view name);
/// Decodes by content (PNG signature, else "P5"/"P2").
[[nodiscard]] Image decode_image(std::span<const std::uint8_t> bytes, std::string_view name);

/// The bytes of a file (at most 1 GiB); throws FormatError naming the path.
[[nodiscard]] std::vector<std::uint8_t> read_file(const std::string& path);
/// The text of a file; throws FormatError naming the path.
[[nodiscard]] std::string read_text_file(const std::string& path);

}  // namespace clfnav::io
