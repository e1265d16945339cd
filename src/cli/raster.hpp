#pragma once
// RGBA pictures in memory, read from and written to PNG files, with text drawn into them.

#include <array>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "cli/output.hpp"
#include "vkinterp/image.hpp"

struct FT_LibraryRec_;
struct FT_FaceRec_;

namespace vkinterp::cli {

// 4 channels (R, G, B, A) per pixel, row-major, top row first. Values are 0..255 when
// bits == 8 and 0..65535 when bits == 16: the library's image.
using raster = vkinterp::image;

// The largest picture read_png accepts, in pixels (2 GiB of rgba at 8 bytes a pixel).
inline constexpr std::uint64_t max_png_pixels = vkinterp::max_image_pixels;

// Reads any PNG as RGBA: 16-bit files stay 16-bit, all others become 8-bit. Throws input_error
// naming the file when it cannot be opened, is not a PNG, is truncated or corrupt, or has a
// width or height of 0 or more than max_png_pixels pixels. Where `channels` is given, it gets
// the file's own layout: 1 grey, 2 grey and alpha, 3 RGB, 4 RGBA (a palette is RGB, or RGBA
// with a transparency chunk; grey with one is grey and alpha).
raster read_png(const std::filesystem::path& path, int* channels = nullptr);
// The same from an open stream, which stays the caller's; `name` names it in errors.
raster read_png(std::FILE* file, const std::string& name, int* channels = nullptr);

// Writes `image` as an 8- or 16-bit PNG into `file` (the caller commits it) with `channels` as
// read_png gives them: RGBA by default; RGB drops alpha; grey is the rounded mean of R, G and B
// (equal for a grey picture, within a unit where an interpolation space mixed them). Throws
// input_error when the raster is malformed (bits, size, a value above 255 at 8 bits), the
// compression level is outside 0..9, channels is outside 1..4, or libpng or the file fails.
void write_png(replacement_file& file, const raster& image, int compression_level = 6, int channels = 4);

// Draws anti-aliased text in DejaVu Sans (FreeType) into rasters. Each byte of the text is one
// character: ASCII, with bytes above 0x7f read as Latin-1. Move-only.
class text_painter {
 public:
  // Loads the font at `pixel_height` pixels per em. Throws input_error when pixel_height is
  // outside 1..max_pixel_height, error when the font is missing (naming the path and the Debian
  // package fonts-dejavu-core) or FreeType fails.
  explicit text_painter(int pixel_height);

  // Blends the glyphs' coverage in colour `rgb` (in the raster's range: 0..255 or 0..65535)
  // over `image`, the pen starting at column x on row baseline_y; what falls outside is
  // clipped. Throws input_error for a malformed raster or a colour above its range.
  void draw(raster& image, int x, int baseline_y, std::string_view text, std::array<std::uint16_t, 3> rgb);

  // The advance width of `text` in pixels: how far draw() moves the pen.
  int width(std::string_view text) const;

  static constexpr int max_pixel_height = 1024;

 private:
  struct library_deleter {
    void operator()(FT_LibraryRec_* library) const noexcept;
  };
  struct face_deleter {
    void operator()(FT_FaceRec_* face) const noexcept;
  };

  // Declared in this order so that the face is released before its library.
  std::unique_ptr<FT_LibraryRec_, library_deleter> library_;
  std::unique_ptr<FT_FaceRec_, face_deleter> face_;
};

}  // namespace vkinterp::cli
