// The colour commands as a user runs them: pictures written, the same on both back ends, and
// one clear message (and nothing left behind) per bad input.
#include <gtest/gtest.h>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/raster.hpp"
#include "support/cli_fixture.hpp"
#include "support/sanitizers.hpp"
#include "vkinterp/colour.hpp"

namespace vkinterp::test {
namespace {

class ColourCli : public Cli {};

constexpr const char* stops = "0:#1a2a6c,0.3:#b21f1f,0.35:#fdbb2d,0.7:#22c1c3,1:#fdfdfd";

TEST_F(ColourCli, GradientWritesThePictureAndTheRawFloats) {
  const result r = run(std::string("gradient --stops ") + stops + " --size 64x16 --out g.png --raw g.npy");
  ASSERT_EQ(r.status, 0) << r.output;
  const cli::raster png = cli::read_png(dir_ / "g.png");
  EXPECT_EQ(png.width, 64u);
  EXPECT_EQ(png.height, 16u);
  EXPECT_EQ(png.bits, 8);
  const std::string raw = read("g.npy");
  EXPECT_NE(raw.find("'shape': (16, 64, 4)"), std::string::npos);
  EXPECT_EQ(raw.size() % 64, (16 * 64 * 4 * 4) % 64);
  EXPECT_GE(raw.size(), 16u * 64 * 4 * 4);
  ASSERT_EQ(
      run(std::string("gradient --stops ") + stops + " --size 8x8 --bits 16 --shape radial --out h.png -q").status, 0);
  EXPECT_EQ(cli::read_png(dir_ / "h.png").bits, 16);
}

TEST_F(ColourCli, TheCpuAndTheGpuWriteTheSamePicture) {
  for (const char* method : {"artifact-free", "cubic", "trigonometric", "monotone"}) {
    const std::string args =
        std::string("gradient --stops ") + stops + " --size 80x20 --spread reflect --method " + method;
    ASSERT_EQ(run(args + " --device cpu -q --out cpu.png").status, 0);
    ASSERT_EQ(run(args + " --device gpu -q --out gpu.png").status, 0);
    EXPECT_EQ(cli::read_png(dir_ / "cpu.png").rgba, cli::read_png(dir_ / "gpu.png").rgba) << method;
  }
}

TEST_F(ColourCli, ACssGradientIsTheSameAsItsStopsAndGeometry) {
  // "to right in oklch longer hue" on 80 x 8 is --from 0,4 --to 80,4 with the same space and hue;
  // --css interpolates linearly unless --method says otherwise.
  const std::string css_stops = "\"red, oklch(70% 0.1 200) 40%, #00f\"";
  ASSERT_EQ(run("gradient --css \"linear-gradient(to right in oklch longer hue, red, oklch(70% 0.1 200) 40%, #00f)\" "
                "--size 80x8 -q --out css.png")
                .status,
            0);
  ASSERT_EQ(run("gradient --stops " + css_stops +
                " --space oklch --hue longer --method linear --from 0,4 --to 80,4 --size 80x8 -q --out stops.png")
                .status,
            0);
  EXPECT_EQ(cli::read_png(dir_ / "css.png").rgba, cli::read_png(dir_ / "stops.png").rgba);
  ASSERT_EQ(run("gradient --css \"radial-gradient(circle 30px at 10px 20px, red, blue)\" --method artifact-free "
                "--size 40x30 -q --out r.png")
                .status,
            0);
  ASSERT_EQ(run("gradient --stops \"red, blue\" --shape radial --center 10,20 --radius 30 --size 40x30 -q "
                "--out r2.png")
                .status,
            0);
  EXPECT_EQ(cli::read_png(dir_ / "r.png").rgba, cli::read_png(dir_ / "r2.png").rgba);
}

// An upscale writes the channels it read: grey, grey and alpha, RGB or RGBA (the PNG colour
// type in the header, byte 25). The same grey picture gives the same values in every layout.
TEST_F(ColourCli, UpscaleKeepsTheInputsChannels) {
  cli::raster grey{6, 4, 8, {}};
  grey.rgba.resize(6 * 4 * 4);
  for (std::uint32_t y = 0; y < 4; ++y) {
    for (std::uint32_t x = 0; x < 6; ++x) {
      std::uint16_t* p = grey.rgba.data() + 4 * (y * 6 + x);
      p[0] = p[1] = p[2] = static_cast<std::uint16_t>(40 * x + 10 * y);
      p[3] = static_cast<std::uint16_t>(255 - 30 * x);
    }
  }
  cli::raster opaque = grey;
  for (std::size_t i = 3; i < opaque.rgba.size(); i += 4) opaque.rgba[i] = 255;
  std::vector<cli::raster> out;
  for (int channels = 1; channels <= 4; ++channels) {
    const std::string in = "in" + std::to_string(channels) + ".png", up = "up" + std::to_string(channels) + ".png";
    {
      cli::replacement_file file(dir_ / in);
      cli::write_png(file, channels % 2 == 0 ? grey : opaque, 6, channels);
      file.commit();
    }
    const result r = run("upscale --in " + in + " --scale 3 --out " + up + " -q");
    ASSERT_EQ(r.status, 0) << r.output;
    const std::string bytes = read(up);
    ASSERT_GT(bytes.size(), 26u);
    constexpr int colour_type[] = {0, 4, 2, 6};  // grey, grey and alpha, RGB, RGBA
    EXPECT_EQ(static_cast<unsigned char>(bytes[25]), colour_type[channels - 1]) << channels;
    out.push_back(cli::read_png(dir_ / up));
    EXPECT_EQ(out.back().width, 18u);
    EXPECT_EQ(out.back().height, 12u);
  }
  EXPECT_EQ(out[0].rgba, out[2].rgba);  // grey as RGB, both opaque
  EXPECT_EQ(out[1].rgba, out[3].rgba);  // with alpha
  EXPECT_NE(out[0].rgba, out[1].rgba);
}

// The output's size may be given, or a scale per axis; an axis is never reduced.
TEST_F(ColourCli, UpscaleTakesASizeOrAScalePerAxis) {
  ASSERT_EQ(run(std::string("gradient --stops ") + stops + " --size 20x10 -q --out small.png").status, 0);
  ASSERT_EQ(run("upscale --in small.png --size 50x35 --out a.png -q").status, 0);
  EXPECT_EQ(cli::read_png(dir_ / "a.png").width, 50u);
  EXPECT_EQ(cli::read_png(dir_ / "a.png").height, 35u);
  ASSERT_EQ(run("upscale --in small.png --scale 2x3 --out b.png -q").status, 0);
  EXPECT_EQ(cli::read_png(dir_ / "b.png").width, 40u);
  EXPECT_EQ(cli::read_png(dir_ / "b.png").height, 30u);
  const result half = run("upscale --in small.png --scale 0.5 --out c.png");
  EXPECT_EQ(half.status, 1);
  EXPECT_NE(half.output.find("upscale: scale 0.5 is below 1: upscale does not reduce"), std::string::npos)
      << half.output;
  const result axis = run("upscale --in small.png --scale 2x0.9 --out c.png");
  EXPECT_EQ(axis.status, 1);
  EXPECT_NE(axis.output.find("upscale: scale 2 x 0.9 is below 1"), std::string::npos) << axis.output;
  const result zero = run("upscale --in small.png --scale 3x0 --out c.png");
  EXPECT_EQ(zero.status, 1);
  EXPECT_NE(zero.output.find("upscale: scale 3 x 0 must be a positive number"), std::string::npos) << zero.output;
  const result smaller = run("upscale --in small.png --size 10x40 --out c.png");
  EXPECT_EQ(smaller.status, 1);
  EXPECT_NE(smaller.output.find("upscale: size 10 x 40 is smaller than the input (20 x 10)"), std::string::npos)
      << smaller.output;
  EXPECT_EQ(run("upscale --in small.png --scale 2 --size 40x20 --out c.png").status, 2);
  const result neither = run("upscale --in small.png --out c.png");
  EXPECT_EQ(neither.status, 2);
  EXPECT_NE(neither.output.find("--scale or --size is required"), std::string::npos) << neither.output;
  expect_only({"small.png", "a.png", "b.png"});
}

TEST_F(ColourCli, UpscaleComparesAndAnalyzes) {
  ASSERT_EQ(run(std::string("gradient --stops ") + stops + " --size 20x10 -q --out small.png").status, 0);
  const result up = run("upscale --in small.png --scale 4 --out big.png");
  ASSERT_EQ(up.status, 0) << up.output;
  const cli::raster big = cli::read_png(dir_ / "big.png");
  EXPECT_EQ(big.width, 80u);
  EXPECT_EQ(big.height, 40u);
  ASSERT_EQ(run(std::string("compare --stops ") + stops + " --width 64 -q --out compare.png").status, 0);
  EXPECT_GT(cli::read_png(dir_ / "compare.png").height, vkinterp::colour_method_count * 40);
  const result a = run("analyze --stops 0:#000000,0.45:#000000,0.55:#ffffff,1:#ffffff --space srgb --json");
  ASSERT_EQ(a.status, 0) << a.output;
  const auto report = nlohmann::json::parse(a.output);
  ASSERT_EQ(report.size(), vkinterp::colour_method_count);
  for (const auto& m : report) {
    const double over = m["overshoot"]["r"].get<double>();
    const std::string name = m["method"];
    if (name == "cubic" || name == "trigonometric") {
      EXPECT_GT(over, 0.01) << name;
    } else {
      EXPECT_LT(over, 1e-6) << name;
    }
  }
  EXPECT_EQ(run("analyze --in small.png --scale 3 -q").status, 0);
  // An upscale is analysed in upscale's default space (linear) unless told otherwise.
  const result by_default = run("analyze --in small.png --scale 3 --method cubic --json -q");
  const result linear = run("analyze --in small.png --scale 3 --method cubic --space linear --json -q");
  const result oklab = run("analyze --in small.png --scale 3 --method cubic --space oklab --json -q");
  EXPECT_EQ(by_default.output, linear.output);
  EXPECT_NE(by_default.output, oklab.output);

  // compare --in: one panel per upscale method, artifact-free last, each the upscale itself.
  ASSERT_EQ(run("compare --in small.png --scale 4 -q --out panels.png").status, 0);
  const cli::raster panels = cli::read_png(dir_ / "panels.png");
  constexpr std::uint32_t gap = 8, left = gap + 3 * (80 + gap), top = 34 + 40;
  ASSERT_EQ(panels.width, gap + 4 * (80 + gap));
  ASSERT_EQ(panels.height, top + 40 + gap);
  std::uint32_t compared = 0;
  for (std::uint32_t y = 0; y < 40; ++y) {
    for (std::uint32_t x = 0; x < 80; ++x) {
      const std::size_t at = 4 * (std::size_t{y} * 80 + x), in = 4 * ((std::size_t{top} + y) * panels.width + left + x);
      if (big.rgba[at + 3] != 255) continue;  // composited over the checkerboard
      ++compared;
      for (int k = 0; k < 3; ++k) ASSERT_EQ(panels.rgba[in + k], big.rgba[at + k]) << x << "," << y;
    }
  }
  EXPECT_GT(compared, 1000u);
}

struct bad_colour_run {
  const char* args;
  const char* message;
};

class ColourCliErrors : public Cli, public ::testing::WithParamInterface<bad_colour_run> {};

TEST_P(ColourCliErrors, FailCleanly) {
  write("bad.png", "\x89PNG\r\n\x1a\nnot really");
  write("file", "x");
  const result r = run(GetParam().args);
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find(GetParam().message), std::string::npos) << r.output;
  expect_only({"bad.png", "file"});
}

INSTANTIATE_TEST_SUITE_P(
    Catalogue, ColourCliErrors,
    ::testing::Values(
        bad_colour_run{"gradient --stops 0:#ff0000 --size 8x8 --out g.png", "1 stop: at least 2 are needed"},
        bad_colour_run{"gradient --stops 0.5:#ff0000,0.2:#00ff00 --size 8x8 --out g.png",
                       "stop 1: position 0.2 comes before the previous stop's 0.5"},
        bad_colour_run{"gradient --stops 0:#ff0000,1.5:#00ff00 --size 8x8 --out g.png",
                       "stop 1: position 1.5 is outside [0, 1]"},
        bad_colour_run{"gradient --stops 0:#ff0000,1:#00ff0 --size 8x8 --out g.png",
                       "stop 1: colour '#00ff0' is not #rrggbb, #rrggbbaa, #rgb or #rgba"},
        bad_colour_run{"gradient --stops 0:#ff0000,1:reddish --size 8x8 --out g.png",
                       "stop 1: colour 'reddish' is not"},
        bad_colour_run{"gradient --stops '0:#ff0000,1:(255,0,0)' --size 8x8 --out g.png", "looks like 0-255 channels"},
        bad_colour_run{"gradient --stops 0:#ff0000,1:#00ff00 --size 0x8 --out g.png",
                       "--size '0x8': each side must be 1 to 65536 pixels"},
        bad_colour_run{"gradient --stops 0:#ff0000,1:#00ff00 --size 70000x8 --out g.png",
                       "--size '70000x8': each side must be 1 to 65536 pixels"},
        bad_colour_run{"gradient --stops 0:#ff0000,1:#00ff00 --size 65536x65536 --out g.png",
                       "gradient: 65536 x 65536 pixels is more than the 268435456 pixels supported"},
        bad_colour_run{"gradient --stops 0:#ff0000,1:#00ff00 --size 8 --out g.png", "--size '8' is not WIDTHxHEIGHT"},
        bad_colour_run{"gradient --stops 0:#ff0000,1:#00ff00 --size 8x8 --method bezier --out g.png",
                       "--method 'bezier' is not one of"},
        bad_colour_run{"gradient --stops 0:#ff0000,1:#00ff00 --size 8x8 --space hsv --out g.png",
                       "--space 'hsv' is not one of srgb, srgb-linear (or linear), oklab, oklch"},
        bad_colour_run{"gradient --stops 0:#ff0000,1:#00ff00 --size 8x8 --out g.jpg",
                       "--out 'g.jpg': the picture must be a .png file"},
        bad_colour_run{"gradient --stops 0:#ff0000,1:#00ff00 --size 8x8 --from 1,1 --to 1,1 --out g.png",
                       "must be two different points"},
        bad_colour_run{"gradient --stops 0:#ff0000,1:#00ff00 --size 8x8 --out file/g.png", "cannot write output"},
        bad_colour_run{"upscale --in bad.png --scale 2 --out big.png", "bad.png': invalid PNG data"},
        bad_colour_run{"upscale --in missing.png --scale 2 --out big.png", "cannot open"},
        bad_colour_run{"upscale --in file --scale 2 --out big.png", "is not a PNG file"},
        bad_colour_run{"compare --stops 0:#ff0000 --out c.png", "1 stop: at least 2 are needed"},
        bad_colour_run{"compare --stops 0:#ff0000,1:#00ff00 --in bad.png --out c.png",
                       "compare needs --stops (gradients) or --in (upscales)"},
        bad_colour_run{"compare --in missing.png --out c.png", "missing.png"},
        bad_colour_run{"analyze --stops 0:#ff0000,1:#00ff00 --in bad.png",
                       "analyze needs --stops (a gradient) or --in"},
        bad_colour_run{"analyze --stops 0:#ff0000,1:#00ff00 --space bogus",
                       "--space 'bogus' is not one of srgb, srgb-linear (or linear), oklab"},
        bad_colour_run{"gradient --stops 0:#ff0000,1:#00ff00 --size 8x8 --from 0,0 --to 0,0 --out g.png",
                       "must be two different points"},
        bad_colour_run{"gradient --stops 0:#ff0000,1:#00ff00 --size 8x8 --shape radial --center 1e20,0 "
                       "--spread repeat --out g.png",
                       "gradient: center 1e+20,0: coordinates must be finite and at most 16777216"},
        bad_colour_run{"gradient --stops 0:#ff0000,1:#00ff00 --size 8x8 --shape radial --radius 0 --out g.png",
                       "gradient: radius 0 must be positive"},
        bad_colour_run{"gradient --stops 0:#ff0000,1:#00ff00 --size 8x8 --out g.png --raw g.png",
                       "--raw 'g.png': the floats go to a .npy file"}));

TEST_F(ColourCli, AGivenCentreIsUsedEvenAtTheOrigin) {
  const std::string base = "gradient --stops 0:#000000,1:#ffffff --size 32x32 --shape radial -q";
  ASSERT_EQ(run(base + " --out default.png").status, 0);
  ASSERT_EQ(run(base + " --center 0,0 --out corner.png").status, 0);
  const cli::raster d = cli::read_png(dir_ / "default.png"), c = cli::read_png(dir_ / "corner.png");
  EXPECT_NE(d.rgba, c.rgba);
  EXPECT_LT(c.rgba[0], 16) << "the top-left pixel is next to the centre: nearly black";
  EXPECT_GT(d.rgba[0], 200) << "by default the corner is the far end: nearly white";
}

TEST_F(ColourCli, AnInterruptedRenderLeavesNoFile) {
  // A 4096 x 4096 CPU render takes seconds: interrupted while it runs, then while it writes
  // (2048 x 2048 under the sanitizers, which make it as slow).
  const std::string args =
      fmt::format("--device cpu gradient --stops 0:#000000,1:#ffffff --size {0}x{0} --out big.png --raw big.npy",
                  reduced_sweeps ? 2048 : 4096);
  const int early = run_and_signal(
      args, SIGINT, [] { return false; }, 1.0);
  EXPECT_TRUE(early == 130 || early == 128 + SIGINT) << early;
  expect_only({});
  const int writing_status = run_and_signal(
      args, SIGTERM, [&] { return writing(); }, 60);
  EXPECT_EQ(writing_status, 130);
  expect_only({});
}

TEST_F(ColourCli, AnUpscaleTooLargeIsRefusedBeforeAnyWork) {
  ASSERT_EQ(run("gradient --stops 0:#000000,1:#ffffff --size 64x64 -q --out small.png").status, 0);
  const result r = run("upscale --in small.png --scale 2000 --out big.png");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.output.find("upscale: scale 2000: the output would be 128000 x 128000 pixels"), std::string::npos)
      << r.output;
  expect_only({"small.png"});
}

// plot --out FILE.png: a shaded view of a job's surfaces, one colour a surface, lit by the normals.
TEST_F(ColourCli, SurfacesArePlottedShaded) {
  const std::string job = std::string(VKINTERP_SOURCE_DIR) + "/examples/jobs/surfaces.json";
  ASSERT_EQ(run("-q plot --job " + job + " --out view.png").status, 0);
  const cli::raster v = cli::read_png(dir_ / "view.png");
  ASSERT_EQ(v.width, 960u);
  ASSERT_EQ(v.height, 720u);
  std::uint64_t blue = 0, orange = 0, levels = 0;
  std::vector<bool> seen(256, false);
  for (std::uint64_t i = 0; i < std::uint64_t{v.width} * v.height; ++i) {
    const int r = v.rgba[4 * i], g = v.rgba[4 * i + 1], b = v.rgba[4 * i + 2];
    if (r == 255 && g == 255 && b == 255) continue;
    blue += b > r;
    orange += r > b;
    if (!seen[static_cast<std::size_t>(r)]) ++levels;
    seen[static_cast<std::size_t>(r)] = true;
  }
  // Both surfaces drawn, each over a sizeable area, and shaded (many levels, not flat fills).
  EXPECT_GT(blue, 960u * 720u / 20) << "the terrain";
  EXPECT_GT(orange, 960u * 720u / 40) << "the vase";
  EXPECT_GT(levels, 40u);
}

}  // namespace
}  // namespace vkinterp::test
