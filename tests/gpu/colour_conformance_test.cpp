// shaders/gradient.comp and shaders/upscale.comp on the Vulkan device against their CPU twins,
// under validation: every method, space, shape, spread and depth, chunked.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cstring>
#include <random>

#include "support/gpu_fixture.hpp"
#include "support/sanitizers.hpp"
#include "vkinterp/colour.hpp"
#include "vkinterp/error.hpp"
#include "vkinterp/image.hpp"

namespace vkinterp::test {
namespace {

class ColourGpu : public gpu_test {};

// Raw colours within this many float32 ULPs of 1.0, and quantized pixels off by at most one
// step where a value sits on a rounding edge. Measured on lavapipe: 0 (bit-identical).
constexpr double raw_budget = 4 * 1.1920928955078125e-7;

// The code a channel value quantizes to: clamped to [0, 1], scaled, rounded half up (NaN: 0).
std::uint32_t code_of(float v, int bits) {
  const float top = bits == 16 ? 65535.0f : 255.0f;
  volatile float clamped = v > 0.0f ? std::min(v, 1.0f) : 0.0f;
  volatile float q = clamped * top;
  return static_cast<std::uint32_t>(q + 0.5f);
}

void expect_same(const image_result& cpu, const image_result& gpu, const std::string& what) {
  ASSERT_EQ(cpu.pixels.rgba.size(), gpu.pixels.rgba.size()) << what;
  std::uint64_t off = 0, identical = 0;
  for (std::size_t i = 0; i < cpu.pixels.rgba.size(); ++i) {
    const int d = std::abs(int(cpu.pixels.rgba[i]) - int(gpu.pixels.rgba[i]));
    EXPECT_LE(d, 1) << what << " value " << i;
    off += d != 0;
  }
  // With the raw colours, every code is its own back end's raw value quantized: a code that
  // differs is then one whose raw values (within raw_budget of each other, below) lie on either
  // side of a rounding edge, however many such values a device's rounding makes.
  const bool explained = !cpu.raw.empty() && cpu.raw.size() * 4 == cpu.pixels.rgba.size();
  if (explained) {
    for (std::size_t i = 0; i < cpu.pixels.rgba.size(); ++i) {
      const float c = cpu.raw[i / 4][static_cast<int>(i % 4)];
      const float g = i / 4 < gpu.raw.size() ? gpu.raw[i / 4][static_cast<int>(i % 4)] : 0.0f;
      ASSERT_EQ(cpu.pixels.rgba[i], code_of(c, cpu.pixels.bits)) << what << " value " << i << " (CPU)";
      ASSERT_EQ(gpu.pixels.rgba[i], code_of(g, gpu.pixels.bits)) << what << " value " << i << " (GPU)";
    }
  }
  ASSERT_EQ(cpu.raw.size(), gpu.raw.size()) << what;
  for (std::size_t i = 0; i < cpu.raw.size(); ++i) {
    for (int k = 0; k < 4; ++k) {
      EXPECT_NEAR(cpu.raw[i][k], gpu.raw[i][k], raw_budget) << what << " pixel " << i;
      identical += std::memcmp(&cpu.raw[i][k], &gpu.raw[i][k], 4) == 0;
    }
  }
  // A value on the clip margin may land on either side on a device whose division rounds
  // differently (Vulkan allows 2.5 ULP); on lavapipe the counts are equal.
  const std::uint64_t clip_difference =
      cpu.clipped > gpu.clipped ? cpu.clipped - gpu.clipped : gpu.clipped - cpu.clipped;
  EXPECT_LE(clip_difference, cpu.pixels.rgba.size() / 1000)
      << what << ": clipped " << cpu.clipped << " vs " << gpu.clipped;
  ::testing::Test::RecordProperty(
      what + "_bit_identical",
      std::to_string(double(identical) / std::max(1.0, 4.0 * static_cast<double>(cpu.raw.size()))));
  if (!explained) {
    EXPECT_LT(off, cpu.pixels.rgba.size() / 1000 + 1) << what;
  }
}

TEST_F(ColourGpu, GradientsMatchTheCpuInEveryConfiguration) {
  auto gpu = make_gpu_image_engine(ctx_, 8 << 10);  // 8 KiB chunks: many per image
  auto cpu = make_cpu_image_engine();
  // The last set: greys (a powerless hue in polar spaces), none components carried forward, a
  // colour beyond sRGB.
  const char* stop_sets[] = {"0:#ff0000,0.3:#00ff0080,0.31:#0000ff,1:(1,1,0.2)",
                             "0:#000000,0.45:#000000,0.55:#ffffff,1:#ffffff",
                             "0.1:(0.2,0.9,0.4,0.5),0.4:(1.2,-0.1,0.5),0.4:#123456,0.9:#fedcba80",
                             ("red, oklch(0.7 0.1 none) 30%, #808080 45%, lch(50% none 200 / 0.6) 70%, "
                              "color(display-p3 0 1 0.2)")};
  int set = 0;
  for (const char* stops : stop_sets) {
    for (std::size_t m = 0; m < colour_method_count; ++m) {
      for (std::size_t space = 0; space < colour_space_count; ++space) {
        // srgb, srgb-linear and oklab with every set; each other space with one of them.
        if (space >= 3 && (space + static_cast<std::size_t>(set)) % std::size(stop_sets) != 0) continue;
        if (reduced_sweeps && (m + space + static_cast<std::size_t>(set)) % 3 != 0) continue;
        gradient_spec g;
        g.stops = parse_stops(stops);
        g.method = static_cast<colour_method>(m);
        g.space = static_cast<colour_space>(space);
        if (is_polar(g.space)) g.hue = static_cast<hue_interpolation>((m + space) % 4);
        g.gamut = (m + space + static_cast<std::size_t>(set)) % 2 ? gamut_mapping::css : gamut_mapping::clip;
        g.width = 97;
        g.height = 31;
        g.raw = true;
        g.shape = static_cast<gradient_shape>((m + space) % 2);
        g.spread = static_cast<gradient_spread>((m + space + static_cast<std::size_t>(set)) % 3);
        if (g.shape == gradient_shape::radial && m % 2) {  // an ellipse
          g.radius = 41.0f;
          g.radius_y = 17.5f;
        }
        g.bits = (m + set) % 2 ? 16 : 8;
        const std::string what = fmt::format("{}/{}/{} hue/{} gamut/set {}", to_string(g.method), to_string(g.space),
                                             to_string(g.hue), to_string(g.gamut), set);
        if (g.method == colour_method::trigonometric && set == 2) {
          EXPECT_THROW(cpu->gradient(g), input_error) << what;  // hard stops have no cosine series
          EXPECT_THROW(gpu->gradient(g), input_error) << what;
          continue;
        }
        expect_same(cpu->gradient(g), gpu->gradient(g), what);
      }
    }
    ++set;
  }
}

TEST_F(ColourGpu, UpscalesMatchTheCpuInEveryConfiguration) {
  std::mt19937 rng(9);
  for (int bits : {8, 16}) {
    image in{37, 23, bits, {}};
    const int top = bits == 16 ? 65535 : 255;
    for (std::uint32_t i = 0; i < in.width * in.height; ++i) {
      for (int k = 0; k < 4; ++k)
        in.rgba.push_back(static_cast<std::uint16_t>(k == 3 && i % 3 ? top : rng() % (top + 1)));
    }
    auto gpu = make_gpu_image_engine(ctx_, 4 << 10);
    auto cpu = make_cpu_image_engine();
    for (int m = 0; m < 4; ++m) {
      for (std::size_t space = 0; space < colour_space_count; ++space) {
        if (is_polar(static_cast<colour_space>(space))) continue;  // refused: pixels have no hue order
        if (reduced_sweeps && (static_cast<std::size_t>(m + bits / 8) + space) % 2 != 0) continue;
        // Kept, even and uneven factors, and per axis (the spaces after the first three: one).
        int factors = 0;
        for (const auto& [scale, scale_y] : {std::pair{3.5f, 0.0f}, std::pair{4.0f, 1.3f}, std::pair{1.0f, 0.0f},
                                             std::pair{2.0f, 0.0f}, std::pair{1.0f, 2.7f}}) {
          if (space >= 3 && ++factors > 1) break;
          upscale_spec s;
          s.scale = scale;
          s.scale_y = scale_y;
          s.method = static_cast<upscale_method>(m);
          s.space = static_cast<colour_space>(space);
          s.gamut = (space + static_cast<std::size_t>(m)) % 2 ? gamut_mapping::css : gamut_mapping::clip;
          s.raw = true;
          expect_same(cpu->upscale(in, s), gpu->upscale(in, s),
                      fmt::format("{}/{}/{} gamut/{} bits/x{} x{}", to_string(s.method), to_string(s.space),
                                  to_string(s.gamut), bits, scale, scale_y));
        }
      }
    }
  }
}

TEST_F(ColourGpu, ALargeUpscaleInManyBands) {
  // 1.3 million output pixels: the CPU reference in two bands, the GPU in several chunks.
  std::mt19937 rng(5);
  image in{300, 270, 8, {}};
  for (std::uint32_t i = 0; i < in.width * in.height * 4; ++i)
    in.rgba.push_back(static_cast<std::uint16_t>(rng() % 256));
  upscale_spec s;
  s.scale = 4;
  s.raw = true;
  expect_same(make_cpu_image_engine()->upscale(in, s), make_gpu_image_engine(ctx_, 1 << 20)->upscale(in, s),
              "artifact-free x4 in bands");
}

TEST_F(ColourGpu, ALargeGradientInManyChunks) {
  gradient_spec g;
  g.stops = parse_stops("0:#1a2a6c,0.3:#b21f1f,0.35:#fdbb2d,0.7:#22c1c3,1:#fdfdfd");
  g.width = 1000;
  g.height = 700;
  g.shape = gradient_shape::radial;
  g.raw = true;
  auto gpu = make_gpu_image_engine(ctx_, 256 << 10);
  const image_result a = make_cpu_image_engine()->gradient(g), b = gpu->gradient(g);
  expect_same(a, b, "radial gradient in chunks");
  EXPECT_GE(b.device_seconds, 0.0);
  // Chunks change no bits on any device: the same kernel on the same rows, in one chunk.
  const image_result whole = make_gpu_image_engine(ctx_)->gradient(g);
  EXPECT_EQ(whole.pixels.rgba, b.pixels.rgba);
  EXPECT_EQ(std::memcmp(whole.raw.data(), b.raw.data(), b.raw.size() * sizeof(glm::vec4)), 0);
}

}  // namespace
}  // namespace vkinterp::test
