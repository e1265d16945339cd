#include "cli/raster.hpp"

#include <sys/stat.h>

#include <png.h>

#include <ft2build.h>
#include FT_FREETYPE_H

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>

#include <fmt/format.h>

#include "vkinterp/error.hpp"

namespace vkinterp::cli {

namespace fs = std::filesystem;

namespace {

// ---- libpng ------------------------------------------------------------------------------------
//
// libpng reports an error by calling on_error, which must not return. It leaves by longjmp to the
// setjmp in read_header, read_pixels or write_rows; those hold no object with a destructor, and
// neither do the callbacks, so the jump skips none. The libpng structures belong to RAII guards
// in read_png and write_png, outside the jump.

// The reader's state, shared with the callbacks through libpng's error and io pointers.
struct png_reader {
  std::FILE* file = nullptr;
  unsigned char prefix[18] = {};  // the bytes after the signature, read before libpng started
  std::size_t prefix_size = 0;
  std::size_t prefix_used = 0;
  char detail[128] = {};
  char message[256] = {};
};

// The writer's state, shared with the callbacks through libpng's error and io pointers.
struct png_writer {
  replacement_file* file = nullptr;
  std::exception_ptr failure;  // what replacement_file::write threw, rethrown by write_png
  char message[256] = {};
};

template <typename State>
[[noreturn]] void on_error(png_structp png, png_const_charp message) {
  auto* state = static_cast<State*>(png_get_error_ptr(png));
  std::snprintf(state->message, sizeof state->message, "%s", message ? message : "unknown libpng error");
  png_longjmp(png, 1);
}

void on_warning(png_structp, png_const_charp) {}

void read_bytes(png_structp png, png_bytep data, std::size_t size) {
  auto* in = static_cast<png_reader*>(png_get_io_ptr(png));
  const std::size_t from_prefix = std::min(size, in->prefix_size - in->prefix_used);
  std::memcpy(data, in->prefix + in->prefix_used, from_prefix);
  in->prefix_used += from_prefix;
  const std::size_t rest = size - from_prefix;
  if (rest && std::fread(data + from_prefix, 1, rest, in->file) != rest) {
    if (!std::ferror(in->file)) png_error(png, "the file is truncated");
    std::snprintf(in->detail, sizeof in->detail, "read error: %s", std::strerror(errno));
    png_error(png, in->detail);
  }
}

void write_bytes(png_structp png, png_bytep data, std::size_t size) {
  auto* out = static_cast<png_writer*>(png_get_io_ptr(png));
  bool failed = false;
  try {
    out->file->write(data, size);
  } catch (...) {
    out->failure = std::current_exception();
    failed = true;
  }
  // Outside the handler: a longjmp must not leave a catch block.
  if (failed) png_error(png, "the output file failed");
}

void flush_bytes(png_structp) {}  // replacement_file::commit flushes

class png_read_guard {
 public:
  explicit png_read_guard(png_reader& state)
      : png_(png_create_read_struct(PNG_LIBPNG_VER_STRING, &state, on_error<png_reader>, on_warning)) {
    if (png_) info_ = png_create_info_struct(png_);
    if (!info_) {
      png_destroy_read_struct(&png_, nullptr, nullptr);
      throw std::bad_alloc();
    }
  }
  ~png_read_guard() { png_destroy_read_struct(&png_, &info_, nullptr); }
  png_read_guard(const png_read_guard&) = delete;
  png_read_guard& operator=(const png_read_guard&) = delete;
  png_structp png() const noexcept { return png_; }
  png_infop info() const noexcept { return info_; }

 private:
  png_structp png_ = nullptr;
  png_infop info_ = nullptr;
};

class png_write_guard {
 public:
  explicit png_write_guard(png_writer& state)
      : png_(png_create_write_struct(PNG_LIBPNG_VER_STRING, &state, on_error<png_writer>, on_warning)) {
    if (png_) info_ = png_create_info_struct(png_);
    if (!info_) {
      png_destroy_write_struct(&png_, nullptr);
      throw std::bad_alloc();
    }
  }
  ~png_write_guard() { png_destroy_write_struct(&png_, &info_); }
  png_write_guard(const png_write_guard&) = delete;
  png_write_guard& operator=(const png_write_guard&) = delete;
  png_structp png() const noexcept { return png_; }
  png_infop info() const noexcept { return info_; }

 private:
  png_structp png_ = nullptr;
  png_infop info_ = nullptr;
};

// Reads the header and sets the transformations to RGBA at 8 or 16 bits, and `channels` to the
// file's own layout; false on a libpng error.
bool read_header(png_structp png, png_infop info, int& channels) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_info(png, info);
  const int colour = png_get_color_type(png, info);
  const int depth = png_get_bit_depth(png, info);
  const bool transparency = png_get_valid(png, info, PNG_INFO_tRNS) != 0;
  const bool grey = (colour & PNG_COLOR_MASK_COLOR) == 0;
  const bool alpha = (colour & PNG_COLOR_MASK_ALPHA) != 0 || transparency;
  channels = (grey ? 1 : 3) + (alpha ? 1 : 0);
  if (colour == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (colour == PNG_COLOR_TYPE_GRAY && depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (transparency) png_set_tRNS_to_alpha(png);
  if ((colour & PNG_COLOR_MASK_COLOR) == 0) png_set_gray_to_rgb(png);
  if ((colour & PNG_COLOR_MASK_ALPHA) == 0 && !transparency) {
    png_set_add_alpha(png, depth == 16 ? 0xffff : 0xff, PNG_FILLER_AFTER);
  }
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  return true;
}

// Decodes the pixels into `rows` and checks the rest of the file; false on a libpng error.
bool read_pixels(png_structp png, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_image(png, rows);
  png_read_end(png, nullptr);
  return true;
}

std::uint32_t big_endian_32(const unsigned char* p) {
  return std::uint32_t{p[0]} << 24 | std::uint32_t{p[1]} << 16 | std::uint32_t{p[2]} << 8 | p[3];
}

void check_size(const std::string& name, std::uint64_t width, std::uint64_t height) {
  if (width == 0 || height == 0) {
    throw input_error(
        fmt::format("'{}' is {} x {} pixels: a PNG's width and height must be at least 1", name, width, height));
  }
  if (width * height > max_png_pixels) {
    throw input_error(
        fmt::format("'{}' is {} x {} pixels; at most {} are supported", name, width, height, max_png_pixels));
  }
}

struct file_closer {
  void operator()(std::FILE* file) const noexcept { std::fclose(file); }
};

// Row y of `image` with `channels` of its four values a pixel: into `packed` (a row's worth) unless
// all four are kept.
const std::uint16_t* pack_row(const raster& image, std::uint32_t y, int channels, std::uint16_t* packed) {
  const std::uint16_t* v = image.rgba.data() + std::size_t{y} * image.width * 4;
  if (channels == 4) return v;
  for (std::uint32_t x = 0; x < image.width; ++x, v += 4) {
    std::uint16_t* p = packed + std::size_t{x} * channels;
    if (channels >= 3) {
      p[0] = v[0], p[1] = v[1], p[2] = v[2];
    } else {
      p[0] = static_cast<std::uint16_t>((std::uint32_t{v[0]} + v[1] + v[2] + 1) / 3);
      if (channels == 2) p[1] = v[3];
    }
  }
  return packed;
}

// Empty when `image` is well formed, else what is wrong with it.
std::string raster_problem(const raster& image) {
  if (image.bits != 8 && image.bits != 16) {
    return fmt::format("the raster has {} bits per channel (8 or 16 are supported)", image.bits);
  }
  const std::uint64_t values = std::uint64_t{image.width} * image.height * 4;
  if (image.rgba.size() != values) {
    return fmt::format("the raster is {} x {} pixels, which needs {} rgba values, but holds {}", image.width,
                       image.height, values, image.rgba.size());
  }
  return {};
}

// Writes the header and the pixels, packed a row at a time into `row` (`channels` of the pixels'
// four, through `packed`); false on a libpng error.
bool write_rows(png_structp png, png_infop info, const raster& image, int compression_level, int channels,
                std::uint16_t* packed, png_bytep row) {
  if (setjmp(png_jmpbuf(png))) return false;
  constexpr int colour_types[] = {PNG_COLOR_TYPE_GRAY, PNG_COLOR_TYPE_GRAY_ALPHA, PNG_COLOR_TYPE_RGB,
                                  PNG_COLOR_TYPE_RGB_ALPHA};
  png_set_IHDR(png, info, image.width, image.height, image.bits, colour_types[channels - 1], PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, compression_level);
  png_write_info(png, info);
  const std::size_t values = std::size_t{image.width} * channels;
  for (std::uint32_t y = 0; y < image.height; ++y) {
    const std::uint16_t* v = pack_row(image, y, channels, packed);
    if (image.bits == 16) {
      // PNG stores 16-bit samples most significant byte first.
      for (std::size_t i = 0; i < values; ++i) {
        row[2 * i] = static_cast<png_byte>(v[i] >> 8);
        row[2 * i + 1] = static_cast<png_byte>(v[i] & 0xff);
      }
    } else {
      for (std::size_t i = 0; i < values; ++i) row[i] = static_cast<png_byte>(v[i]);
    }
    png_write_row(png, row);
  }
  png_write_end(png, nullptr);
  return true;
}

}  // namespace

raster read_png(const fs::path& path, int* channels) {
  const std::string name = path.string();
  const std::unique_ptr<std::FILE, file_closer> file(std::fopen(path.c_str(), "rb"));
  if (!file) throw input_error(fmt::format("cannot open '{}': {}", name, std::strerror(errno)));
  return read_png(file.get(), name, channels);
}

raster read_png(std::FILE* file, const std::string& name, int* channels) {
  png_reader in;
  in.file = file;
  unsigned char signature[8];
  const std::size_t signature_size = std::fread(signature, 1, sizeof signature, file);
  if (signature_size < sizeof signature && std::ferror(file)) {
    throw input_error(fmt::format("cannot open '{}': {}", name, std::strerror(errno)));
  }
  if (signature_size < sizeof signature || png_sig_cmp(signature, 0, sizeof signature) != 0) {
    throw input_error(fmt::format("'{}' is not a PNG file (it does not start with the PNG signature)", name));
  }
  // The IHDR chunk must come first: its length, type, width and height. Check the size before
  // libpng allocates anything, and with a clearer message than libpng's.
  in.prefix_size = std::fread(in.prefix, 1, sizeof in.prefix, file);
  if (in.prefix_size == sizeof in.prefix && std::memcmp(in.prefix + 4, "IHDR", 4) == 0) {
    const std::uint32_t w = big_endian_32(in.prefix + 8), h = big_endian_32(in.prefix + 12);
    check_size(name, w, h);
    // Deflate packs at most about 1032 bytes into one, so a file far smaller than its pixels'
    // filtered rows over that cannot hold them: refuse it before allocating the picture (a
    // 141-byte file claiming 16384 x 16384 would otherwise cost gigabytes first).
    const int depth = in.prefix[16], colour = in.prefix[17];
    const int stored = colour == 2 ? 3 : colour == 4 ? 2 : colour == 6 ? 4 : 1;  // samples a pixel
    const std::uint64_t row_bytes = (std::uint64_t{w} * stored * std::max(depth, 1) + 7) / 8;
    const std::uint64_t least = std::uint64_t{h} * (1 + row_bytes) / 1040;
    struct stat st {};
    if (::fstat(::fileno(file), &st) == 0 && S_ISREG(st.st_mode) && static_cast<std::uint64_t>(st.st_size) < least) {
      throw input_error(
          fmt::format("'{}': invalid PNG data: {} x {} pixels need at least {} bytes of compressed "
                      "data, and the file has {}",
                      name, w, h, least, st.st_size));
    }
  }

  const png_read_guard guard(in);
  png_set_read_fn(guard.png(), &in, read_bytes);
  png_set_sig_bytes(guard.png(), sizeof signature);
  png_set_user_limits(guard.png(), PNG_UINT_31_MAX, PNG_UINT_31_MAX);  // max_png_pixels rules
  int layout = 4;
  if (!read_header(guard.png(), guard.info(), layout)) {
    throw input_error(fmt::format("'{}': invalid PNG data: {}", name, in.message));
  }
  if (channels) *channels = layout;
  const std::uint32_t width = png_get_image_width(guard.png(), guard.info());
  const std::uint32_t height = png_get_image_height(guard.png(), guard.info());
  check_size(name, width, height);
  const int bits = png_get_bit_depth(guard.png(), guard.info());
  if ((bits != 8 && bits != 16) || png_get_channels(guard.png(), guard.info()) != 4 ||
      png_get_rowbytes(guard.png(), guard.info()) != std::size_t{width} * 4 * (bits / 8)) {
    throw error(fmt::format("'{}': libpng did not expand the image to 8- or 16-bit RGBA", name));
  }

  raster image{width, height, bits, {}};
  image.rgba.resize(std::size_t{width} * height * 4);
  const std::size_t values = std::size_t{width} * 4;
  // Each row decodes into the first half (8 bits) or the whole (16 bits) of its own storage,
  // then widens in place.
  std::vector<png_bytep> rows(height);
  for (std::uint32_t y = 0; y < height; ++y) rows[y] = reinterpret_cast<png_bytep>(image.rgba.data() + y * values);
  if (!read_pixels(guard.png(), rows.data())) {
    throw input_error(fmt::format("'{}': invalid PNG data: {}", name, in.message));
  }
  for (std::uint32_t y = 0; y < height; ++y) {
    const png_bytep bytes = rows[y];
    std::uint16_t* v = image.rgba.data() + y * values;
    if (bits == 16) {
      // Value i overwrites bytes 2i and 2i+1, which it has just read.
      for (std::size_t i = 0; i < values; ++i) v[i] = static_cast<std::uint16_t>(bytes[2 * i] << 8 | bytes[2 * i + 1]);
    } else {
      // Backwards: value i overwrites bytes 2i and 2i+1, never a byte j < i still to be read.
      for (std::size_t i = values; i-- > 0;) v[i] = bytes[i];
    }
  }
  return image;
}

void write_png(replacement_file& file, const raster& image, int compression_level, int channels) {
  const std::string name = file.target().string();
  if (const std::string problem = raster_problem(image); !problem.empty()) {
    throw input_error(fmt::format("cannot write PNG '{}': {}", name, problem));
  }
  if (image.width == 0 || image.height == 0 || image.width > PNG_UINT_31_MAX || image.height > PNG_UINT_31_MAX) {
    throw input_error(fmt::format("cannot write PNG '{}': the raster is {} x {} pixels; a PNG needs 1 to {} each way",
                                  name, image.width, image.height, PNG_UINT_31_MAX));
  }
  if (compression_level < 0 || compression_level > 9) {
    throw input_error(
        fmt::format("cannot write PNG '{}': compression level {} is outside 0..9", name, compression_level));
  }
  if (channels < 1 || channels > 4) {
    throw input_error(fmt::format("cannot write PNG '{}': {} channels (1 to 4 are supported)", name, channels));
  }
  if (image.bits == 8) {
    const auto high = std::find_if(image.rgba.begin(), image.rgba.end(), [](std::uint16_t v) { return v > 255; });
    if (high != image.rgba.end()) {
      const std::size_t i = static_cast<std::size_t>(high - image.rgba.begin());
      const std::size_t pixel = i / 4;
      throw input_error(
          fmt::format("cannot write PNG '{}': pixel ({}, {}) channel {} is {}, above 255 in an 8-bit raster", name,
                      pixel % image.width, pixel / image.width, "RGBA"[i % 4], *high));
    }
  }

  png_writer out;
  out.file = &file;
  const png_write_guard guard(out);
  png_set_write_fn(guard.png(), &out, write_bytes, flush_bytes);
  png_set_user_limits(guard.png(), PNG_UINT_31_MAX, PNG_UINT_31_MAX);
  std::vector<png_byte> row(std::size_t{image.width} * 4 * (image.bits / 8));
  std::vector<std::uint16_t> packed(channels < 4 ? std::size_t{image.width} * channels : 0);
  if (!write_rows(guard.png(), guard.info(), image, compression_level, channels, packed.data(), row.data())) {
    if (out.failure) std::rethrow_exception(out.failure);
    throw input_error(fmt::format("cannot write PNG '{}': libpng: {}", name, out.message));
  }
}

// ---- FreeType ----------------------------------------------------------------------------------

namespace {

// Where distributions install DejaVu Sans, Debian's fonts-dejavu-core first.
constexpr const char* font_paths[] = {
    "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf",
    "/usr/share/fonts/TTF/DejaVuSans.ttf",
    "/usr/share/fonts/dejavu/DejaVuSans.ttf",
};

// FreeType's description of an error code (fterrors.h documents this way of getting them).
const char* freetype_message(FT_Error code) {
#undef FTERRORS_H_
#define FT_ERROR_START_LIST switch (code) {
#define FT_ERRORDEF(e, v, s) \
  case v:                    \
    return s;
#define FT_ERROR_END_LIST }
#include FT_ERRORS_H
  return "unknown error";
}

std::string describe(FT_Error code) {
  return fmt::format("{} (FreeType error {})", freetype_message(code), code);
}

// Advances and hinting for both measuring and drawing, so that width() matches draw().
constexpr FT_Int32 load_flags = FT_LOAD_TARGET_LIGHT;

// Loads each character's glyph in turn and calls visit(pen, glyph), pen being the glyph's origin
// in 26.6 fixed point from the start of the text; returns the advance of the whole text.
template <typename Visit>
FT_Pos lay_out(FT_Face face, std::string_view text, FT_Int32 flags, Visit&& visit) {
  FT_Pos pen = 0;
  FT_UInt previous = 0;
  for (const char c : text) {
    const FT_ULong code = static_cast<unsigned char>(c);
    const FT_UInt index = FT_Get_Char_Index(face, code);
    FT_Vector kerning{};
    if (previous && index && FT_HAS_KERNING(face) &&
        FT_Get_Kerning(face, previous, index, FT_KERNING_DEFAULT, &kerning) == 0) {
      pen += kerning.x;
    }
    if (const FT_Error e = FT_Load_Glyph(face, index, flags)) {
      throw error(fmt::format("FreeType cannot load the glyph of character {:#04x}: {}", code, describe(e)));
    }
    visit(pen, face->glyph);
    pen += face->glyph->advance.x;
    previous = index;
  }
  return pen;
}

// Composites colour `rgb` at opacity `coverage` (0..255) over the pixel at `p`, straight alpha
// ("over", Porter and Duff 1984).
void blend(std::uint16_t* p, unsigned coverage, const std::array<std::uint16_t, 3>& rgb, double max) {
  const double source_alpha = coverage / 255.0;
  const double target_alpha = p[3] / max;
  const double alpha = source_alpha + target_alpha * (1 - source_alpha);
  for (int c = 0; c < 3; ++c) {
    const double value = (rgb[c] * source_alpha + p[c] * target_alpha * (1 - source_alpha)) / alpha;
    p[c] = static_cast<std::uint16_t>(std::lround(std::clamp(value, 0.0, max)));
  }
  p[3] = static_cast<std::uint16_t>(std::lround(std::clamp(alpha * max, 0.0, max)));
}

}  // namespace

void text_painter::library_deleter::operator()(FT_LibraryRec_* library) const noexcept {
  FT_Done_FreeType(library);
}

void text_painter::face_deleter::operator()(FT_FaceRec_* face) const noexcept {
  FT_Done_Face(face);
}

text_painter::text_painter(int pixel_height) {
  if (pixel_height < 1 || pixel_height > max_pixel_height) {
    throw input_error(fmt::format("text pixel height {} is outside 1..{}", pixel_height, max_pixel_height));
  }
  const char* path = nullptr;
  for (const char* candidate : font_paths) {
    std::error_code ec;
    if (fs::is_regular_file(candidate, ec)) {
      path = candidate;
      break;
    }
  }
  if (!path) {
    throw error(fmt::format(
        "the font DejaVu Sans is not installed: {} does not exist (install the Debian package fonts-dejavu-core)",
        font_paths[0]));
  }
  FT_Library library = nullptr;
  if (const FT_Error e = FT_Init_FreeType(&library)) {
    throw error(fmt::format("FreeType cannot start: {}", describe(e)));
  }
  library_.reset(library);
  FT_Face face = nullptr;
  if (const FT_Error e = FT_New_Face(library, path, 0, &face)) {
    throw error(fmt::format("FreeType cannot load the font '{}': {}", path, describe(e)));
  }
  face_.reset(face);
  if (const FT_Error e = FT_Set_Pixel_Sizes(face, 0, static_cast<FT_UInt>(pixel_height))) {
    throw error(fmt::format("FreeType cannot size the font '{}' to {} pixels: {}", path, pixel_height, describe(e)));
  }
}

void text_painter::draw(raster& image, int x, int baseline_y, std::string_view text, std::array<std::uint16_t, 3> rgb) {
  if (!face_) throw error("text_painter::draw on a moved-from painter");
  if (const std::string problem = raster_problem(image); !problem.empty()) {
    throw input_error(fmt::format("cannot draw text: {}", problem));
  }
  const std::uint16_t max = image.bits == 16 ? 65535 : 255;
  for (int c = 0; c < 3; ++c) {
    if (rgb[c] > max) {
      throw input_error(fmt::format("cannot draw text: colour channel {} is {}, above {} in a {}-bit raster", "RGB"[c],
                                    rgb[c], max, image.bits));
    }
  }
  const std::int64_t width = image.width, height = image.height;
  lay_out(face_.get(), text, load_flags | FT_LOAD_RENDER, [&](FT_Pos pen, FT_GlyphSlot glyph) {
    const FT_Bitmap& bitmap = glyph->bitmap;
    if (bitmap.width == 0 || bitmap.rows == 0) return;
    if (bitmap.pixel_mode != FT_PIXEL_MODE_GRAY && bitmap.pixel_mode != FT_PIXEL_MODE_MONO) {
      throw error(fmt::format("FreeType rendered a glyph in pixel mode {}, not grey levels", bitmap.pixel_mode));
    }
    const std::int64_t left = std::int64_t{x} + ((pen + 32) >> 6) + glyph->bitmap_left;
    const std::int64_t top = std::int64_t{baseline_y} - glyph->bitmap_top;
    const unsigned levels = bitmap.pixel_mode == FT_PIXEL_MODE_GRAY ? std::max<unsigned>(bitmap.num_grays, 2u) - 1 : 1;
    for (unsigned r = 0; r < bitmap.rows; ++r) {
      const std::int64_t y = top + r;
      if (y < 0 || y >= height) continue;
      // A negative pitch means the rows are stored bottom first.
      const unsigned char* source =
          bitmap.buffer + (bitmap.pitch >= 0 ? std::int64_t{r} * bitmap.pitch
                                             : std::int64_t{bitmap.rows - 1 - r} * -std::int64_t{bitmap.pitch});
      for (unsigned c = 0; c < bitmap.width; ++c) {
        const std::int64_t px = left + c;
        if (px < 0 || px >= width) continue;
        const unsigned level =
            bitmap.pixel_mode == FT_PIXEL_MODE_GRAY ? source[c] : (source[c >> 3] >> (7 - (c & 7))) & 1u;
        if (level == 0) continue;
        blend(image.rgba.data() + (y * width + px) * 4, std::min(level, levels) * 255 / levels, rgb, max);
      }
    }
  });
}

int text_painter::width(std::string_view text) const {
  if (!face_) throw error("text_painter::width on a moved-from painter");
  const FT_Pos advance = lay_out(face_.get(), text, load_flags, [](FT_Pos, FT_GlyphSlot) {});
  return static_cast<int>((advance + 32) >> 6);
}

}  // namespace vkinterp::cli
