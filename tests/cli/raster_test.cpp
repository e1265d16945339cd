// PNG reading and writing, and text drawing. The PNG inputs are built here byte by byte (stored
// deflate blocks, no filtering), independently of libpng, so that expected pixels are known.
#include "cli/raster.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "cli/svg.hpp"
#include "vkinterp/error.hpp"

namespace vkinterp::test {
namespace {

namespace fs = std::filesystem;
using cli::raster;

// ---- A minimal PNG encoder (ISO/IEC 15948, RFC 1950 and 1951) ----------------------------------

std::uint32_t crc32(const std::string& bytes) {
  std::uint32_t crc = 0xffffffffu;
  for (const char byte : bytes) {
    crc ^= static_cast<unsigned char>(byte);
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
  }
  return ~crc;
}

void put32(std::string& out, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) out.push_back(static_cast<char>((v >> shift) & 0xff));
}

std::string chunk(const std::string& type, const std::string& data) {
  std::string out;
  put32(out, static_cast<std::uint32_t>(data.size()));
  out += type + data;
  put32(out, crc32(type + data));
  return out;
}

// A zlib stream of stored (uncompressed) deflate blocks.
std::string zlib_stored(const std::string& raw) {
  std::string out = "\x78\x01";
  std::size_t at = 0;
  do {
    const std::size_t n = std::min<std::size_t>(raw.size() - at, 65535);
    out.push_back(at + n == raw.size() ? '\x01' : '\x00');
    for (const std::size_t v : {n, n ^ 0xffff}) {
      out.push_back(static_cast<char>(v & 0xff));
      out.push_back(static_cast<char>((v >> 8) & 0xff));
    }
    out += raw.substr(at, n);
    at += n;
  } while (at < raw.size());
  std::uint32_t a = 1, b = 0;
  for (const char byte : raw) {
    a = (a + static_cast<unsigned char>(byte)) % 65521;
    b = (b + a) % 65521;
  }
  put32(out, b << 16 | a);
  return out;
}

struct png_spec {
  std::uint32_t width = 0, height = 0;
  int depth = 8;
  int colour = 6;  // 0 grey, 2 RGB, 3 palette, 4 grey+alpha, 6 RGBA
  bool interlaced = false;
  std::string before_idat;  // PLTE, tRNS... chunks, already encoded
};

int channels_of(int colour) {
  return colour == 0 || colour == 3 ? 1 : colour == 4 ? 2 : colour == 2 ? 3 : 4;
}

// Scanlines (filter type 0) of the pixels at x0 + i * dx, y0 + j * dy, samples packed at `depth` bits.
std::string scanlines(const png_spec& spec, const std::vector<unsigned>& samples, std::uint32_t x0, std::uint32_t y0,
                      std::uint32_t dx, std::uint32_t dy) {
  const int channels = channels_of(spec.colour);
  std::string out;
  for (std::uint32_t y = y0; y < spec.height; y += dy) {
    if (x0 >= spec.width) break;
    out.push_back('\0');
    unsigned bits = 0, pending = 0;
    for (std::uint32_t x = x0; x < spec.width; x += dx) {
      for (int c = 0; c < channels; ++c) {
        const unsigned v = samples[(std::size_t{y} * spec.width + x) * channels + c];
        if (spec.depth == 16) {
          out.push_back(static_cast<char>(v >> 8));
          out.push_back(static_cast<char>(v & 0xff));
        } else {
          pending = (pending << spec.depth) | v;
          bits += static_cast<unsigned>(spec.depth);
          if (bits == 8) {
            out.push_back(static_cast<char>(pending));
            bits = pending = 0;
          }
        }
      }
    }
    if (bits) out.push_back(static_cast<char>(pending << (8 - bits)));
  }
  return out;
}

// A complete PNG file of `samples` (height rows of width * channels values).
std::string encode_png(const png_spec& spec, const std::vector<unsigned>& samples) {
  std::string raw;
  if (!spec.interlaced) {
    raw = scanlines(spec, samples, 0, 0, 1, 1);
  } else {
    // Adam7: the seven passes' first pixel and steps.
    constexpr std::uint32_t passes[7][4] = {{0, 0, 8, 8}, {4, 0, 8, 8}, {0, 4, 4, 8}, {2, 0, 4, 4},
                                            {0, 2, 2, 4}, {1, 0, 2, 2}, {0, 1, 1, 2}};
    for (const auto& p : passes) raw += scanlines(spec, samples, p[0], p[1], p[2], p[3]);
  }
  std::string header;
  put32(header, spec.width);
  put32(header, spec.height);
  header.push_back(static_cast<char>(spec.depth));
  header.push_back(static_cast<char>(spec.colour));
  header += std::string("\0\0", 2);
  header.push_back(spec.interlaced ? '\1' : '\0');
  return "\x89PNG\r\n\x1a\n" + chunk("IHDR", header) + spec.before_idat + chunk("IDAT", zlib_stored(raw)) +
         chunk("IEND", "");
}

std::string bytes(std::initializer_list<unsigned> values) {
  std::string out;
  for (const unsigned v : values) out.push_back(static_cast<char>(v));
  return out;
}

// ---- Fixture -----------------------------------------------------------------------------------

class Raster : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("vkinterp_raster_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write_file(const std::string& name, const std::string& contents) {
    std::ofstream(dir_ / name, std::ios::binary) << contents;
    return dir_ / name;
  }
  std::string read_file(const std::string& name) {
    std::ifstream in(dir_ / name, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }
  fs::path save(const std::string& name, const raster& image, int level = 6) {
    cli::replacement_file file(dir_ / name);
    cli::write_png(file, image, level);
    file.commit();
    return dir_ / name;
  }
  std::vector<std::string> files() {
    std::vector<std::string> found;
    for (const auto& e : fs::directory_iterator(dir_)) found.push_back(e.path().filename().string());
    return found;
  }
  // The message of the input_error that `f` throws.
  template <typename F>
  static std::string input_error_of(F&& f) {
    try {
      f();
    } catch (const input_error& e) {
      return e.what();
    }
    ADD_FAILURE() << "no input_error was thrown";
    return {};
  }

  fs::path dir_;
};

raster pattern(std::uint32_t width, std::uint32_t height, int bits) {
  raster image{width, height, bits, std::vector<std::uint16_t>(std::size_t{width} * height * 4)};
  const std::uint32_t modulus = bits == 16 ? 65536 : 256;
  // Distinct high and low bytes, so that a byte-order mistake shows.
  for (std::size_t i = 0; i < image.rgba.size(); ++i) {
    image.rgba[i] = static_cast<std::uint16_t>((i * 40503 + 4660) % modulus);
  }
  return image;
}

// The RGBA value of pixel (x, y).
std::vector<std::uint16_t> pixel(const raster& image, std::uint32_t x, std::uint32_t y) {
  const auto* p = image.rgba.data() + (std::size_t{y} * image.width + x) * 4;
  return {p[0], p[1], p[2], p[3]};
}

// ---- Round trips ---------------------------------------------------------------------------------

TEST_F(Raster, RoundTrips8BitExactly) {
  for (const int level : {0, 6, 9}) {
    const raster image = pattern(13, 7, 8);
    const raster back = cli::read_png(save("a.png", image, level));
    EXPECT_EQ(back.width, 13u);
    EXPECT_EQ(back.height, 7u);
    EXPECT_EQ(back.bits, 8);
    EXPECT_EQ(back.rgba, image.rgba) << "level " << level;
  }
}

TEST_F(Raster, RoundTrips16BitExactly) {
  const raster image = pattern(9, 11, 16);
  const raster back = cli::read_png(save("a.png", image));
  EXPECT_EQ(back.width, 9u);
  EXPECT_EQ(back.height, 11u);
  EXPECT_EQ(back.bits, 16);
  EXPECT_EQ(back.rgba, image.rgba);
}

TEST_F(Raster, RoundTripsASinglePixel) {
  const raster image{1, 1, 16, {0, 1, 65534, 65535}};
  EXPECT_EQ(cli::read_png(save("a.png", image)).rgba, image.rgba);
}

TEST_F(Raster, WritesAnRgbaPng) {
  save("a.png", pattern(4, 4, 8));
  const std::string file = read_file("a.png");
  ASSERT_GE(file.size(), 33u);
  EXPECT_EQ(file.substr(0, 8), "\x89PNG\r\n\x1a\n");
  EXPECT_EQ(file.substr(12, 4), "IHDR");
  EXPECT_EQ(file[24], '\x08');                            // bit depth
  EXPECT_EQ(file[25], '\x06');                            // colour type RGBA
  EXPECT_EQ(files(), std::vector<std::string>{"a.png"});  // no temporary left
}

// ---- Expansion of the other formats to RGBA --------------------------------------------------------

TEST_F(Raster, ExpandsGrey8) {
  const auto path = write_file("g.png", encode_png({3, 2, 8, 0}, {0, 17, 255, 128, 1, 254}));
  const raster image = cli::read_png(path);
  ASSERT_EQ(image.width, 3u);
  ASSERT_EQ(image.height, 2u);
  EXPECT_EQ(image.bits, 8);
  EXPECT_EQ(pixel(image, 1, 0), (std::vector<std::uint16_t>{17, 17, 17, 255}));
  EXPECT_EQ(pixel(image, 2, 1), (std::vector<std::uint16_t>{254, 254, 254, 255}));
  EXPECT_EQ(pixel(image, 0, 1), (std::vector<std::uint16_t>{128, 128, 128, 255}));
}

TEST_F(Raster, ExpandsLowBitGreyToFullRange) {
  // 10 pixels a row: the last byte of each row is partly padding.
  for (const int depth : {1, 2, 4}) {
    const unsigned top = (1u << depth) - 1;
    std::vector<unsigned> samples;
    for (unsigned i = 0; i < 20; ++i) samples.push_back(i % (top + 1));
    const raster image = cli::read_png(write_file("g.png", encode_png({10, 2, depth, 0}, samples)));
    ASSERT_EQ(image.rgba.size(), 80u) << "depth " << depth;
    EXPECT_EQ(image.bits, 8);
    for (unsigned i = 0; i < 20; ++i) {
      const auto v = static_cast<std::uint16_t>(samples[i] * 255 / top);
      EXPECT_EQ(pixel(image, i % 10, i / 10), (std::vector<std::uint16_t>{v, v, v, 255}))
          << "depth " << depth << ", pixel " << i;
    }
  }
}

TEST_F(Raster, KeepsGrey16As16BitBigEndian) {
  const raster image = cli::read_png(write_file("g.png", encode_png({2, 1, 16, 0}, {0x1234, 0xfedc})));
  EXPECT_EQ(image.bits, 16);
  EXPECT_EQ(pixel(image, 0, 0), (std::vector<std::uint16_t>{0x1234, 0x1234, 0x1234, 0xffff}));
  EXPECT_EQ(pixel(image, 1, 0), (std::vector<std::uint16_t>{0xfedc, 0xfedc, 0xfedc, 0xffff}));
}

TEST_F(Raster, ExpandsGreyAlpha) {
  const raster image = cli::read_png(write_file("ga.png", encode_png({2, 1, 8, 4}, {10, 200, 250, 0})));
  EXPECT_EQ(image.bits, 8);
  EXPECT_EQ(pixel(image, 0, 0), (std::vector<std::uint16_t>{10, 10, 10, 200}));
  EXPECT_EQ(pixel(image, 1, 0), (std::vector<std::uint16_t>{250, 250, 250, 0}));

  const raster wide = cli::read_png(write_file("ga16.png", encode_png({1, 1, 16, 4}, {0xabcd, 0x0102})));
  EXPECT_EQ(wide.bits, 16);
  EXPECT_EQ(pixel(wide, 0, 0), (std::vector<std::uint16_t>{0xabcd, 0xabcd, 0xabcd, 0x0102}));
}

TEST_F(Raster, ExpandsPaletteWithTransparency) {
  png_spec spec{3, 2, 8, 3};
  spec.before_idat = chunk("PLTE", bytes({255, 0, 0, 0, 128, 0, 1, 2, 3})) + chunk("tRNS", bytes({0, 77}));
  const raster image = cli::read_png(write_file("p.png", encode_png(spec, {0, 1, 2, 2, 1, 0})));
  EXPECT_EQ(image.bits, 8);
  EXPECT_EQ(pixel(image, 0, 0), (std::vector<std::uint16_t>{255, 0, 0, 0}));
  EXPECT_EQ(pixel(image, 1, 0), (std::vector<std::uint16_t>{0, 128, 0, 77}));
  EXPECT_EQ(pixel(image, 2, 0), (std::vector<std::uint16_t>{1, 2, 3, 255}));  // past tRNS: opaque
  EXPECT_EQ(pixel(image, 0, 1), (std::vector<std::uint16_t>{1, 2, 3, 255}));
}

TEST_F(Raster, ExpandsTwoBitPaletteWithoutTransparency) {
  png_spec spec{5, 1, 2, 3};
  spec.before_idat = chunk("PLTE", bytes({10, 20, 30, 40, 50, 60, 70, 80, 90, 100, 110, 120}));
  const raster image = cli::read_png(write_file("p.png", encode_png(spec, {3, 2, 1, 0, 3})));
  EXPECT_EQ(pixel(image, 0, 0), (std::vector<std::uint16_t>{100, 110, 120, 255}));
  EXPECT_EQ(pixel(image, 1, 0), (std::vector<std::uint16_t>{70, 80, 90, 255}));
  EXPECT_EQ(pixel(image, 3, 0), (std::vector<std::uint16_t>{10, 20, 30, 255}));
  EXPECT_EQ(pixel(image, 4, 0), (std::vector<std::uint16_t>{100, 110, 120, 255}));
}

TEST_F(Raster, ExpandsRgbWithAColourKey) {
  png_spec spec{2, 1, 8, 2};
  spec.before_idat = chunk("tRNS", bytes({0, 1, 0, 2, 0, 3}));  // 16-bit samples even at 8 bits
  const raster image = cli::read_png(write_file("k.png", encode_png(spec, {1, 2, 3, 1, 2, 4})));
  EXPECT_EQ(pixel(image, 0, 0), (std::vector<std::uint16_t>{1, 2, 3, 0}));
  EXPECT_EQ(pixel(image, 1, 0), (std::vector<std::uint16_t>{1, 2, 4, 255}));
}

TEST_F(Raster, DeinterlacesAdam7) {
  png_spec spec{11, 9, 8, 6};
  spec.interlaced = true;
  const raster expected = pattern(11, 9, 8);
  const std::vector<unsigned> samples(expected.rgba.begin(), expected.rgba.end());
  const raster image = cli::read_png(write_file("i.png", encode_png(spec, samples)));
  EXPECT_EQ(image.rgba, expected.rgba);
}

// ---- Read errors ---------------------------------------------------------------------------------

TEST_F(Raster, RejectsAMissingFile) {
  const std::string message = input_error_of([&] { cli::read_png(dir_ / "nothing.png"); });
  EXPECT_NE(message.find("cannot open"), std::string::npos) << message;
  EXPECT_NE(message.find("nothing.png"), std::string::npos) << message;
}

TEST_F(Raster, RejectsADirectory) {
  const std::string message = input_error_of([&] { cli::read_png(dir_); });
  EXPECT_NE(message.find("cannot open"), std::string::npos) << message;
}

TEST_F(Raster, RejectsAFileThatIsNotAPng) {
  for (const std::string& contents : {std::string("P6\n1 1\n255\nabc"), std::string(), std::string("\x89PNG")}) {
    const auto path = write_file("text.png", contents);
    const std::string message = input_error_of([&] { cli::read_png(path); });
    EXPECT_NE(message.find("not a PNG file"), std::string::npos) << message;
    EXPECT_NE(message.find("text.png"), std::string::npos) << message;
  }
}

TEST_F(Raster, RejectsATruncatedFile) {
  const std::string whole = read_file(save("whole.png", pattern(40, 30, 8)).filename().string());
  for (const std::size_t size : {whole.size() / 2, std::size_t{20}, std::size_t{33}, whole.size() - 1}) {
    const auto path = write_file("cut.png", whole.substr(0, size));
    const std::string message = input_error_of([&] { cli::read_png(path); });
    EXPECT_NE(message.find("truncated"), std::string::npos) << size << " bytes: " << message;
    EXPECT_NE(message.find("cut.png"), std::string::npos) << message;
  }
}

TEST_F(Raster, RejectsCorruptData) {
  std::string file = read_file(save("a.png", pattern(40, 30, 8)).filename().string());
  const std::size_t idat = file.find("IDAT");
  ASSERT_NE(idat, std::string::npos);
  file[idat + 10] = static_cast<char>(file[idat + 10] ^ 0x55);  // the CRC no longer matches
  const std::string message = input_error_of([&] { cli::read_png(write_file("bad.png", file)); });
  EXPECT_NE(message.find("invalid PNG data"), std::string::npos) << message;
  EXPECT_NE(message.find("bad.png"), std::string::npos) << message;

  // A broken zlib stream under a valid CRC.
  const std::string broken = "\x89PNG\r\n\x1a\n" + chunk("IHDR", bytes({0, 0, 0, 2, 0, 0, 0, 2, 8, 6, 0, 0, 0})) +
                             chunk("IDAT", bytes({0x78, 0x01, 0xff, 0xff, 0xff, 0xff})) + chunk("IEND", "");
  const std::string zlib_message = input_error_of([&] { cli::read_png(write_file("zlib.png", broken)); });
  EXPECT_NE(zlib_message.find("invalid PNG data"), std::string::npos) << zlib_message;
}

TEST_F(Raster, RejectsAZeroSizeHeader) {
  // A valid file with its IHDR width set to 0 (CRC left stale: the size is checked first).
  std::string file = read_file(save("a.png", pattern(4, 3, 8)).filename().string());
  ASSERT_EQ(file.substr(12, 4), "IHDR");
  file.replace(16, 4, std::string(4, '\0'));
  const std::string message = input_error_of([&] { cli::read_png(write_file("zero.png", file)); });
  EXPECT_NE(message.find("is 0 x 3 pixels"), std::string::npos) << message;
  EXPECT_NE(message.find("zero.png"), std::string::npos) << message;

  // And a zero height under a valid CRC.
  const std::string zero_height = encode_png({5, 0, 8, 6}, {});
  const std::string height_message = input_error_of([&] { cli::read_png(write_file("flat.png", zero_height)); });
  EXPECT_NE(height_message.find("is 5 x 0 pixels"), std::string::npos) << height_message;
}

TEST_F(Raster, RejectsAnImageAboveThePixelLimit) {
  // Only the header: the size is refused before any pixel is read.
  const std::string header =
      "\x89PNG\r\n\x1a\n" + chunk("IHDR", bytes({0, 0, 0x4e, 0x20, 0, 0, 0x4e, 0x20, 8, 6, 0, 0, 0}));
  const std::string message = input_error_of([&] { cli::read_png(write_file("huge.png", header)); });
  EXPECT_NE(message.find("is 20000 x 20000 pixels; at most 268435456 are supported"), std::string::npos) << message;
}

// ---- Write errors --------------------------------------------------------------------------------

TEST_F(Raster, RefusesMalformedRastersAndLeavesNothing) {
  raster twelve = pattern(2, 2, 8);
  twelve.bits = 12;
  raster short_of_values = pattern(2, 2, 8);
  short_of_values.rgba.pop_back();
  raster too_bright = pattern(2, 2, 8);
  std::fill(too_bright.rgba.begin(), too_bright.rgba.end(), std::uint16_t{0});
  too_bright.rgba[4 * 3 + 1] = 256;  // pixel (1, 1), green
  const raster empty{0, 0, 8, {}};
  const std::vector<std::pair<raster, std::string>> cases = {
      {twelve, "12 bits per channel"},
      {short_of_values, "needs 16 rgba values, but holds 15"},
      {too_bright, "pixel (1, 1) channel G is 256"},
      {empty, "0 x 0 pixels"},
  };
  for (const auto& c : cases) {
    const raster& image = c.first;
    const std::string& expected = c.second;
    const std::string message = input_error_of([&] {
      cli::replacement_file file(dir_ / "out.png");
      cli::write_png(file, image);
      file.commit();
    });
    EXPECT_NE(message.find(expected), std::string::npos) << message;
    EXPECT_NE(message.find("out.png"), std::string::npos) << message;
    EXPECT_TRUE(files().empty());
  }
  const std::string message = input_error_of([&] {
    cli::replacement_file file(dir_ / "out.png");
    cli::write_png(file, pattern(2, 2, 8), 10);
  });
  EXPECT_NE(message.find("compression level 10 is outside 0..9"), std::string::npos) << message;
  EXPECT_TRUE(files().empty());
}

// ---- Text ----------------------------------------------------------------------------------------

raster filled(std::uint32_t width, std::uint32_t height, int bits, std::array<std::uint16_t, 4> rgba) {
  raster image{width, height, bits, {}};
  for (std::size_t i = 0; i < std::size_t{width} * height; ++i)
    image.rgba.insert(image.rgba.end(), rgba.begin(), rgba.end());
  return image;
}

TEST(TextPainter, DrawsWithinTheTextBox) {
  cli::text_painter painter(20);
  raster image = filled(120, 40, 8, {255, 255, 255, 255});
  const int x = 10, baseline = 28;
  painter.draw(image, x, baseline, "Hg", {0, 0, 0});
  const int advance = painter.width("Hg");
  ASSERT_GT(advance, 10);
  ASSERT_LT(advance, 40);
  int inked = 0, dark = 0;
  for (std::uint32_t py = 0; py < image.height; ++py) {
    for (std::uint32_t px = 0; px < image.width; ++px) {
      const auto p = pixel(image, px, py);
      if (p == std::vector<std::uint16_t>{255, 255, 255, 255}) continue;
      ++inked;
      if (p[0] < 64) ++dark;
      EXPECT_TRUE(p[0] == p[1] && p[1] == p[2] && p[3] == 255) << px << ", " << py;
      // The em box, with a pixel of slack: ascent and descent stay within 20 pixels.
      EXPECT_GE(static_cast<int>(px), x - 1);
      EXPECT_LE(static_cast<int>(px), x + advance + 1);
      EXPECT_GE(static_cast<int>(py), baseline - 20);
      EXPECT_LE(static_cast<int>(py), baseline + 7);
    }
  }
  EXPECT_GT(inked, 40);
  EXPECT_GT(dark, 0);
  // The H stands on the baseline, the g descends below it.
  const auto row_inked = [&](std::uint32_t py) {
    for (std::uint32_t px = 0; px < image.width; ++px) {
      if (pixel(image, px, py)[0] < 128) return true;
    }
    return false;
  };
  EXPECT_TRUE(row_inked(baseline - 1));
  EXPECT_TRUE(row_inked(baseline + 3));
  EXPECT_FALSE(row_inked(baseline - 17));
}

TEST(TextPainter, Blends16BitOverTransparency) {
  cli::text_painter painter(48);  // stems several pixels wide: some pixels fully covered
  raster image = filled(80, 60, 16, {0, 0, 0, 0});
  painter.draw(image, 2, 50, "Il", {65535, 1000, 0});
  std::uint16_t most = 0;
  for (std::uint32_t py = 0; py < image.height; ++py) {
    for (std::uint32_t px = 0; px < image.width; ++px) {
      const auto p = pixel(image, px, py);
      if (p[3] == 0) continue;
      most = std::max(most, p[3]);
      // Over a transparent pixel the colour is the text's, the coverage becomes alpha.
      EXPECT_EQ(p[0], 65535);
      EXPECT_EQ(p[1], 1000);
      EXPECT_EQ(p[2], 0);
    }
  }
  EXPECT_EQ(most, 65535);
}

TEST(TextPainter, ClipsAtTheEdges) {
  cli::text_painter painter(30);
  raster image = filled(6, 5, 8, {255, 255, 255, 255});
  for (const auto& [x, y] : std::vector<std::pair<int, int>>{
           {-12, 3}, {3, 40}, {4, -2}, {-100000, 0}, {100000, 3}, {2, 1 << 30}, {-(1 << 30), -(1 << 30)}}) {
    painter.draw(image, x, y, "WMgjq", {0, 0, 0});
  }
  EXPECT_EQ(image.rgba.size(), 6u * 5u * 4u);

  // A window drawn shifted is exactly that part of the whole: clipping drops nothing inside.
  raster whole = filled(40, 40, 8, {255, 255, 255, 255});
  painter.draw(whole, 0, 30, "M", {0, 0, 0});
  raster window = filled(10, 10, 8, {255, 255, 255, 255});
  painter.draw(window, -5, 23, "M", {0, 0, 0});
  bool inked = false;
  for (std::uint32_t py = 0; py < 10; ++py) {
    for (std::uint32_t px = 0; px < 10; ++px) {
      EXPECT_EQ(pixel(window, px, py), pixel(whole, px + 5, py + 7)) << px << ", " << py;
      inked = inked || pixel(window, px, py)[0] < 255;
    }
  }
  EXPECT_TRUE(inked);
}

TEST(TextPainter, MeasuresTheAdvance) {
  const cli::text_painter painter(16);
  EXPECT_EQ(painter.width(""), 0);
  EXPECT_GT(painter.width("a"), 0);
  EXPECT_GT(painter.width("ab"), painter.width("a"));
  EXPECT_GT(painter.width("WWWW"), painter.width("iiii"));
}

TEST(TextPainter, DrawingNothingChangesNothing) {
  cli::text_painter painter(16);
  raster image = filled(8, 8, 8, {1, 2, 3, 4});
  const raster before = image;
  painter.draw(image, 1, 6, "", {0, 0, 0});
  painter.draw(image, 1, 6, "   ", {0, 0, 0});
  EXPECT_EQ(image.rgba, before.rgba);
}

TEST(TextPainter, IsMoveOnly) {
  static_assert(!std::is_copy_constructible_v<cli::text_painter>);
  static_assert(std::is_nothrow_move_constructible_v<cli::text_painter>);
  cli::text_painter first(12);
  const int a = first.width("abc");
  cli::text_painter second(std::move(first));
  EXPECT_EQ(second.width("abc"), a);
}

TEST(TextPainter, RejectsBadArguments) {
  EXPECT_THROW(cli::text_painter(0), input_error);
  EXPECT_THROW(cli::text_painter(-3), input_error);
  cli::text_painter painter(12);
  raster image = filled(4, 4, 8, {0, 0, 0, 255});
  try {
    painter.draw(image, 0, 3, "a", {256, 0, 0});
    ADD_FAILURE() << "no input_error";
  } catch (const input_error& e) {
    EXPECT_NE(std::string(e.what()).find("colour channel R is 256"), std::string::npos) << e.what();
  }
  image.rgba.pop_back();
  EXPECT_THROW(painter.draw(image, 0, 3, "a", {0, 0, 0}), input_error);
}

// Plot ticks are 1, 2 or 5 times a power of ten apart, cover the range, and never read -0.
TEST(Svg, TicksAreRoundAndCoverTheRange) {
  EXPECT_EQ(cli::ticks(0, 4.3), (std::vector<double>{0, 1, 2, 3, 4}));
  EXPECT_EQ(cli::ticks(-0.07, 0.33), (std::vector<double>{0, 0.1, 0.2, 0.30000000000000004}));
  EXPECT_EQ(cli::ticks(-1250, 1250, 5), (std::vector<double>{-1000, -500, 0, 500, 1000}));
  const std::vector<double> far = cli::ticks(13102.2, 13102.8, 3), expected = {13102.2, 13102.4, 13102.6, 13102.8};
  ASSERT_EQ(far.size(), expected.size());
  for (std::size_t i = 0; i < far.size(); ++i) EXPECT_NEAR(far[i], expected[i], 1e-9) << i;
  EXPECT_EQ(cli::ticks(-5, -1), (std::vector<double>{-5, -4, -3, -2, -1}));  // round ends, below 0 too
  EXPECT_EQ(cli::ticks(7e-15, 99).front(), 0.0);                             // an end a rounding away
  EXPECT_TRUE(cli::ticks(1e300, 1e300 * (1 + 1e-15)).empty());               // steps k + 1 cannot count
  EXPECT_TRUE(cli::ticks(1, 1).empty());
  EXPECT_TRUE(cli::ticks(0, std::numeric_limits<double>::infinity()).empty());
  for (const double v : cli::ticks(-3e-7, 2e-7)) EXPECT_FALSE(std::signbit(v) && v == 0);
}

}  // namespace
}  // namespace vkinterp::test
