// The bad-input catalogue of the command line, option by option: every option of every command
// with the bad values a user gives it (missing, wrong type, NaN, Inf, negative, zero, huge, out
// of range, duplicated, empty, a wrong file kind), and every image input broken in each way
// (empty, truncated, bad checksum, zero or huge dimensions, missing rows). Each must fail with a
// message that names the option or file, a non-zero exit status, and nothing written.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "support/cli_fixture.hpp"

namespace vkinterp::test {
namespace {

// Exit statuses (docs/CLI.md): 1 for an input the tool refused, 2 for a command line the
// parser refused.
constexpr int refused = 1;
constexpr int usage = 2;

struct bad_option {
  const char* args;
  int status;
  const char* message;
};

void PrintTo(const bad_option& b, std::ostream* os) {
  *os << "vkinterp " << b.args;
}

std::string from_hex(const char* hex) {
  std::string bytes;
  for (const char* p = hex; p[0] && p[1]; p += 2)
    bytes.push_back(static_cast<char>(std::stoi(std::string(p, 2), nullptr, 16)));
  return bytes;
}

// PNG files written byte by byte (independently of the tool's writer): a good 4 x 4 RGBA image,
// then broken ones.
constexpr const char* ok_png =
    "89504e470d0a1a0a0000000d4948445200000004000000040806000000a9f19e7e0000003049444154789c0dc19102c0200005c0c7e378"
    "1c8fe3f1781c8fc771dcf7767709078593542e1a377978e97ce46730596c9cd312c1b0a19c2c0000000049454e44ae426082";
// IHDR says 100000 x 100000, then the image ends.
constexpr const char* huge_png =
    "89504e470d0a1a0a0000000d49484452000186a0000186a00806000000a8520bc80000000049454e44ae426082";
// IHDR says 16384 x 16384 16-bit RGBA (2 GiB of pixels), then the image ends: 45 bytes.
constexpr const char* claims_png =
    "89504e470d0a1a0a0000000d4948445200004000000040001006000000f958ccc70000000049454e44ae426082";
// IHDR says 4 x 8; IDAT holds 4 rows.
constexpr const char* short_png =
    "89504e470d0a1a0a0000000d4948445200000004000000080806000000de335e050000000f49444154789c636840030ca40b000040802001"
    "ca8176bb0000000049454e44ae426082";
// IHDR says 0 x 4.
constexpr const char* zero_png =
    "89504e470d0a1a0a0000000d4948445200000000000000040806000000a01a3e040000000049454e44ae426082";
// The last chunk's type and checksum overwritten with zeros.
constexpr const char* bad_chunk_png =
    "89504e470d0a1a0a0000000d4948445200000004000000040806000000a9f19e7e0000000f49444154789c636840030ca40b000040802001"
    "ca8176bb0000000049454e0000000000";

class OptionErrors : public Cli, public ::testing::WithParamInterface<bad_option> {
 protected:
  void SetUp() override {
    Cli::SetUp();
    write("job.json", R"({"curves": [{"points": [[0, 0], [1, 1], [2, 0]]}]})");
    write("ok.png", from_hex(ok_png));
    write("huge.png", from_hex(huge_png));
    write("claims.png", from_hex(claims_png));
    write("short.png", from_hex(short_png));
    write("zero.png", from_hex(zero_png));
    write("chunk.png", from_hex(bad_chunk_png));
    write("sig.png", from_hex("89504e470d0a1a0a"));
    write("cut.png", from_hex(ok_png).substr(0, 60));
    write("empty.png", "");
    write("empty.json", "");
    write("file", "not a directory");
  }
};

TEST_P(OptionErrors, FailCleanly) {
  const bad_option& c = GetParam();
  const result r = run(c.args);
  EXPECT_EQ(r.status, c.status) << r.output;
  EXPECT_NE(r.output.find(c.message), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("vkinterp: error: "), std::string::npos) << r.output;
  expect_only({"job.json", "ok.png", "huge.png", "claims.png", "short.png", "zero.png", "chunk.png", "sig.png",
               "cut.png", "empty.png", "empty.json", "file"});
}

#define GRADIENT "gradient --stops 0:#000,1:#fff --size 8x8 "
#define UPSCALE "upscale --in ok.png --scale 2 "

INSTANTIATE_TEST_SUITE_P(
    Global, OptionErrors,
    ::testing::Values(
        bad_option{"", usage, "A subcommand is required"},
        bad_option{"--bogus eval --job job.json --out o.csv", usage, "--bogus"},
        bad_option{"--device '' eval --job job.json --out o.csv", usage, "--device '' is not one of"},
        bad_option{"--device gpu:-1 eval --job job.json --out o.csv", usage, "--device 'gpu:-1' is not one of"},
        bad_option{"--device gpu:x eval --job job.json --out o.csv", usage, "--device 'gpu:x' is not one of"},
        bad_option{"--device gpu:4294967296 eval --job job.json --out o.csv", usage,
                   "--device 'gpu:4294967296' is not one of"},
        bad_option{"--device gpu:7 eval --job job.json --out o.csv", refused, "device 7 does not exist"},
        bad_option{"--device cpu demo", refused, "--device cpu: this command needs a Vulkan device"},
        bad_option{"--device cpu upscale --in ok.png --scale 2 --out u.png --device gpu", usage, "--device"}));

INSTANTIATE_TEST_SUITE_P(
    Eval, OptionErrors,
    ::testing::Values(
        bad_option{"eval --out o.csv", usage, "--job is required"},
        bad_option{"eval --out o.csv --job", usage, "--job"},
        bad_option{"eval --job '' --out o.csv", refused, "cannot read job file ''"},
        bad_option{"eval --job missing.json --out o.csv", refused, "cannot read job file 'missing.json'"},
        bad_option{"eval --job . --out o.csv", refused, "cannot read job file '.'"},
        bad_option{"eval --job empty.json --out o.csv", refused, "empty.json: malformed JSON"},
        bad_option{"eval --job ok.png --out o.csv", refused, "ok.png: malformed JSON"},
        bad_option{"eval --job job.json --job job.json --out o.csv", usage, "--job"},
        bad_option{"eval --job job.json --out ''", refused, "--out '': unknown extension"},
        bad_option{"eval --job job.json --out o.json", refused, "--out 'o.json': unknown extension '.json'"},
        bad_option{"eval --job job.json --out .", refused, "--out '.'"},
        bad_option{"eval --job job.json --out file/o.csv", refused, "cannot write output 'file/o.csv'"},
        bad_option{"eval --job job.json --out o.csv --derivatives", usage, "--derivatives"},
        bad_option{"eval --job job.json --out o.csv --derivatives -1", usage, "--derivatives"},
        bad_option{"eval --job job.json --out o.csv --derivatives 3", usage, "--derivatives"},
        bad_option{"eval --job job.json --out o.csv --derivatives 1.5", usage, "--derivatives"},
        bad_option{"eval --job job.json --out o.csv --derivatives nan", usage, "--derivatives"},
        bad_option{"eval --job job.json --out o.csv --memory-budget -1", usage,
                   "--memory-budget: '-1' is not a byte count from 0 to 1099511627776 (a whole number, or one with "
                   "a unit of 1024s: 64M, 2G)"},
        bad_option{"eval --job job.json --out o.csv --memory-budget x", usage,
                   "--memory-budget: 'x' is not a byte count"},
        bad_option{"eval --job job.json --out o.csv --memory-budget 1e99", usage,
                   "--memory-budget: '1e99' is not a byte count"},
        bad_option{"eval --job job.json --out o.csv --memory-budget inf", usage,
                   "--memory-budget: 'inf' is not a byte count"},
        bad_option{"eval --job job.json --out o.csv --memory-budget 2T", usage,
                   "--memory-budget: '2T' is not a byte count"},
        bad_option{"eval --job job.json --out o.csv --memory-budget 16Q", usage,
                   "--memory-budget: '16Q' is not a byte count"},
        bad_option{"eval --job job.json --out o.csv --memory-budget M", usage,
                   "--memory-budget: 'M' is not a byte count"},
        bad_option{"eval --job job.json --out o.csv --max-chunk-segments -5", usage,
                   "--max-chunk-segments: '-5' is not a whole number from 0 to 1073741824"},
        bad_option{"eval --job job.json --out o.csv --max-chunk-segments 2147483648", usage,
                   "--max-chunk-segments: '2147483648' is not a whole number from 0 to 1073741824"},
        bad_option{"eval --job job.json --out o.csv --max-chunk-segments 5k", usage,
                   "--max-chunk-segments: '5k' is not a whole number"},
        bad_option{"eval --job job.json --out o.csv extra", usage, "extra"}));

INSTANTIATE_TEST_SUITE_P(
    Demo, OptionErrors,
    ::testing::Values(
        bad_option{"demo --segments 0", usage, "--segments"}, bad_option{"demo --segments -5", usage, "--segments"},
        bad_option{"demo --segments 999", usage, "--segments"}, bad_option{"demo --segments 1e99", usage, "--segments"},
        bad_option{"demo --segments nan", usage, "--segments"}, bad_option{"demo --samples 0", usage, "--samples"},
        bad_option{"demo --samples 257", usage, "--samples"}, bad_option{"demo --samples x", usage, "--samples"},
        bad_option{"demo --seed x", usage, "--seed"}, bad_option{"demo --seed 1.5", usage, "--seed"},
        bad_option{"demo --seed -1", usage, "--seed: '-1' is not a whole number from 0 to 18446744073709551615"},
        bad_option{"demo --seed 18446744073709551616", usage, "--seed: '18446744073709551616' is not a whole number"},
        bad_option{"demo --seed ''", usage, "--seed: '' is not a whole number"},
        bad_option{"demo --out ''", usage, "--out: the value is empty"},
        bad_option{"demo --out demo.png", refused, "--out 'demo.png': the picture must be a .svg file"},
        bad_option{"demo --out demo.svg --out demo.svg", usage, "--out"}));

INSTANTIATE_TEST_SUITE_P(
    Plot, OptionErrors,
    ::testing::Values(bad_option{"plot --out p.svg", usage, "--job is required"},
                      bad_option{"plot --job job.json", usage, "--out is required"},
                      bad_option{"plot --job missing.json --out p.svg", refused, "cannot read job file 'missing.json'"},
                      bad_option{"plot --job empty.json --out p.svg", refused, "empty.json: malformed JSON"},
                      bad_option{"plot --job job.json --out p.png", refused,
                                 "--out 'p.png': a PNG is a shaded view of a job's surfaces, and 'job.json' has none"},
                      bad_option{"plot --job job.json --out p.jpg", refused,
                                 "--out 'p.jpg': the picture must be a .svg file"},
                      bad_option{"plot --job job.json --out file/p.svg", refused, "cannot write output 'file/p.svg'"},
                      bad_option{"plot --job job.json --out p.svg --samples 0", usage, "--samples"},
                      bad_option{"plot --job job.json --out p.svg --samples -1", usage, "--samples"},
                      bad_option{"plot --job job.json --out p.svg --samples 65537", usage, "--samples"},
                      bad_option{"plot --job job.json --out p.svg --samples nan", usage, "--samples"}));

INSTANTIATE_TEST_SUITE_P(
    PlotBasis, OptionErrors,
    ::testing::Values(
        bad_option{"plot-basis", usage, "--out is required"},
        bad_option{"plot-basis --out b.png", refused, "--out 'b.png': the picture must be a .svg file"},
        bad_option{"plot-basis --type '' --out b.svg", refused, "--type '' is not a family"},
        bad_option{"plot-basis --tension 1e300 --out b.svg", usage, "--tension: '1e300' is beyond float32's range"},
        bad_option{"plot-basis --type kochanek-bartels --tcb 1e39 0 0 --out b.svg", usage,
                   "--tcb: '1e39' is beyond float32's range"},
        bad_option{"plot-basis --type spline --out b.svg", refused, "--type 'spline' is not a family"},
        bad_option{"plot-basis --type natural --out b.svg", refused, "--type natural"},
        bad_option{"plot-basis --type monotone --out b.svg", refused, "--type monotone"},
        bad_option{"plot-basis --tension nan --out b.svg", refused, "tension is not finite"},
        bad_option{"plot-basis --tension inf --out b.svg", refused, "tension is not finite"},
        bad_option{"plot-basis --tension x --out b.svg", usage, "--tension"},
        bad_option{"plot-basis --type kochanek-bartels --tcb 0 0 --out b.svg", usage, "--tcb"},
        bad_option{"plot-basis --type kochanek-bartels --tcb nan 0 0 --out b.svg", refused, "tension is NaN"},
        bad_option{"plot-basis --type kochanek-bartels --tcb 0 inf 0 --out b.svg", refused, "continuity"},
        bad_option{"plot-basis --type matrix --out b.svg", refused, "--type matrix needs --matrix"},
        bad_option{"plot-basis --type matrix --matrix '[[1,2,3,4]]' --out b.svg", refused,
                   "--matrix must be 4 rows of 4 numbers"},
        bad_option{"plot-basis --type matrix --matrix '[[1,2,3],[1,2,3],[1,2,3],[1,2,3]]' --out b.svg", refused,
                   "--matrix"},
        bad_option{"plot-basis --type matrix --matrix '1 2 3 4' --out b.svg", refused, "--matrix: malformed JSON"},
        bad_option{"plot-basis --type matrix --matrix '[[1,2,3,4],[1,2,3,4],[1,2,3,4],[1,2,3,1e39]]' --out b.svg",
                   refused, "--matrix"}));

INSTANTIATE_TEST_SUITE_P(
    Replan, OptionErrors,
    ::testing::Values(
        bad_option{"replan --job job.json --points [[2,2]] --out n.json", usage, "--at or --at-length is required"},
        bad_option{"replan --job job.json --at 0.5 --out n.json", usage, "--points or --points-npy is required"},
        bad_option{"replan --job job.json --at 0.5 --points [[2,2]]", usage, "--out is required"},
        bad_option{"replan --job missing.json --at 0.5 --points [[2,2]] --out n.json", refused, "missing.json"},
        bad_option{"replan --job job.json --at 0.5 --points [[2,2]] --out n.json --plot ''", usage,
                   "--plot: the value is empty"},
        bad_option{"replan --job job.json --curve -1 --at 0.5 --points [[2,2]] --out n.json", usage, "--curve"},
        bad_option{"replan --job job.json --curve 1 --at 0.5 --points [[2,2]] --out n.json", refused,
                   "--curve 1: the job has 1 curve"},
        bad_option{"replan --job job.json --curve x --at 0.5 --points [[2,2]] --out n.json", usage, "--curve"},
        bad_option{"replan --job job.json --at nan --points [[2,2]] --out n.json", refused,
                   "--at nan is not a finite number"},
        bad_option{"replan --job job.json --at inf --points [[2,2]] --out n.json", refused,
                   "--at inf is not a finite number"},
        bad_option{"replan --job job.json --at -0.5 --points [[2,2]] --out n.json", refused,
                   "--at -0.5 is beyond curve 0, whose parameter runs over [0, 2]"},
        bad_option{"replan --job job.json --at 2.5 --points [[2,2]] --out n.json", refused,
                   "--at 2.5 is beyond curve 0"},
        bad_option{"replan --job job.json --at x --points [[2,2]] --out n.json", usage, "--at"},
        bad_option{"replan --job job.json --at-length nan --points [[2,2]] --out n.json", refused,
                   "--at-length nan is not a finite number"},
        bad_option{"replan --job job.json --at-length -1 --points [[2,2]] --out n.json", refused,
                   "--at-length: curve 0: arc length -1 is outside the curve"},
        bad_option{"replan --job job.json --at 1 --at-length 1 --points [[2,2]] --out n.json", usage, "--at"},
        bad_option{"replan --job job.json --at 0.5 --points '' --out n.json", refused, "--points"},
        bad_option{"replan --job job.json --at 0.5 --points [] --out n.json", refused, "--points: no points"},
        bad_option{"replan --job job.json --at 0.5 --points [[2]] --out n.json", refused,
                   "--points: points have 1 component, the curve has 2"},
        bad_option{"replan --job job.json --at 0.5 --points [[2,2],[3]] --out n.json", refused, "--points"},
        bad_option{"replan --job job.json --at 0.5 --points '[[2,\"a\"]]' --out n.json", refused, "--points"},
        bad_option{"replan --job job.json --at 0.5 --points [[2,1e39]] --out n.json", refused, "--points"},
        bad_option{"replan --job job.json --at 0.5 --points [[2,1e400]] --out n.json", refused, "--points"},
        bad_option{"replan --job job.json --at 0.5 --points [[2,2]] --duration-ratio 0 --out n.json", refused,
                   "duration ratio 0 must be a positive number"},
        bad_option{"replan --job job.json --at 0.5 --points [[2,2]] --duration-ratio -1 --out n.json", refused,
                   "duration ratio -1 must be a positive number"},
        bad_option{"replan --job job.json --at 0.5 --points [[2,2]] --duration-ratio nan --out n.json", refused,
                   "duration ratio nan must be a positive number"},
        bad_option{"replan --job job.json --at 0.5 --points [[2,2]] --duration-ratio inf --out n.json", refused,
                   "duration ratio inf must be a positive number"},
        bad_option{"replan --job job.json --at 0.5 --points [[2,2]] --out n.csv", refused,
                   "--out 'n.csv': the new path (a job file) must be a .json file"},
        bad_option{"replan --job job.json --at 0.5 --points [[2,2]] --out n.json --plot p.png", refused,
                   "--plot 'p.png': the picture must be a .svg file"},
        bad_option{"replan --job job.json --at 0.5 --points [[2,2]] --out file/n.json", refused,
                   "cannot write output 'file/n.json'"}));

INSTANTIATE_TEST_SUITE_P(Length, OptionErrors,
                         ::testing::Values(bad_option{"length", usage, "--job is required"},
                                           bad_option{"length --job missing.json", refused,
                                                      "cannot read job file 'missing.json'"},
                                           bad_option{"length --job empty.json", refused, "empty.json: malformed JSON"},
                                           bad_option{"length --job job.json extra", usage, "extra"}));

INSTANTIATE_TEST_SUITE_P(
    Gradient, OptionErrors,
    ::testing::Values(
        bad_option{"gradient --size 8x8 --out g.png", usage, "--stops or --css is required"},
        bad_option{"gradient --stops 0:#000,1:#fff --out g.png", usage, "--size is required"},
        bad_option{"gradient --stops 0:#000,1:#fff --size 8x8", usage, "--out is required"},
        bad_option{GRADIENT "--out g.png --from 1e50,0 --to 4,0", refused,
                   "--from '1e50,0': 1e50 is beyond float32's range"},
        bad_option{"gradient --stops '0:(1e39,0,0),1:#fff' --size 8x8 --out g.png", refused,
                   "stop 0: channel '1e39' is beyond float32's range"},
        bad_option{GRADIENT "--out g.png --out h.png", usage, "--out"},
        bad_option{"gradient --stops '' --size 8x8 --out g.png", refused, "stop 0: '' is not position:colour"},
        bad_option{"gradient --stops 0:#000,,1:#fff --size 8x8 --out g.png", refused,
                   "stop 1: '' is not position:colour"},
        bad_option{"gradient --stops nan:#000,1:#fff --size 8x8 --out g.png", refused,
                   "stop 0: position 'nan' is not a finite number"},
        bad_option{"gradient --stops 0:#000,inf:#fff --size 8x8 --out g.png", refused,
                   "stop 1: position 'inf' is not a finite number"},
        bad_option{"gradient --stops '0:(nan,0,0),1:#fff' --size 8x8 --out g.png", refused,
                   "stop 0: channel 'nan' is not a finite number"},
        bad_option{"gradient --stops 0:#000,1:#ff --size 8x8 --out g.png", refused, "stop 1: colour '#ff'"},
        bad_option{GRADIENT "--size 0x8 --out g.png", usage, "--size"},
        bad_option{"gradient --stops 0:#000,1:#fff --size 8x0 --out g.png", refused,
                   "--size '8x0': each side must be 1 to 65536 pixels"},
        bad_option{"gradient --stops 0:#000,1:#fff --size -8x8 --out g.png", refused,
                   "--size '-8x8' is not WIDTHxHEIGHT"},
        bad_option{"gradient --stops 0:#000,1:#fff --size 8.5x8 --out g.png", refused,
                   "--size '8.5x8' is not WIDTHxHEIGHT"},
        bad_option{"gradient --stops 0:#000,1:#fff --size 8x8x8 --out g.png", refused,
                   "--size '8x8x8' is not WIDTHxHEIGHT"},
        bad_option{"gradient --stops 0:#000,1:#fff --size 99999999999x8 --out g.png", refused,
                   "--size '99999999999x8'"},
        bad_option{GRADIENT "--method '' --out g.png", refused, "--method '' is not one of"},
        bad_option{GRADIENT "--method nearest --out g.png", refused, "--method 'nearest' is not one of"},
        bad_option{GRADIENT "--space hsv --out g.png", refused, "--space 'hsv' is not one of srgb, srgb-linear"},
        bad_option{GRADIENT "--space srgb --hue longer --out g.png", refused,
                   "--hue longer is for the polar spaces (oklch, lch, hsl, hwb); --space srgb has no hue"},
        bad_option{GRADIENT "--space oklch --hue short --out g.png", refused,
                   "--hue 'short' is not one of shorter, longer, increasing, decreasing"},
        bad_option{GRADIENT "--gamut map --out g.png", refused, "--gamut 'map' is not clip or css"},
        bad_option{"gradient --css \"linear-gradient(red, blue)\" --space srgb --size 8x8 --out g.png", refused,
                   "--space and --css: the CSS gradient gives its own stops"},
        bad_option{"gradient --css \"conic-gradient(red, blue)\" --size 8x8 --out g.png", refused,
                   "--css: 'conic-gradient()' is not linear-gradient"},
        bad_option{"gradient --css \"linear-gradient(red, 40%, blue)\" --size 8x8 --out g.png", refused,
                   "stop 1: '40%' is a colour hint"},
        bad_option{GRADIENT "--shape square --out g.png", refused, "--shape 'square' is not linear or radial"},
        bad_option{GRADIENT "--spread mirror --out g.png", refused, "--spread 'mirror' is not pad, repeat or reflect"},
        bad_option{GRADIENT "--bits 12 --out g.png", usage, "--bits"},
        bad_option{GRADIENT "--bits x --out g.png", usage, "--bits"},
        bad_option{GRADIENT "--from nan,0 --out g.png", refused, "--from 'nan,0' is not x,y"},
        bad_option{GRADIENT "--from 1 --out g.png", refused, "--from '1' is not x,y"},
        bad_option{GRADIENT "--to 1,2,3 --out g.png", refused, "--to '1,2,3' is not x,y"},
        bad_option{GRADIENT "--to inf,0 --out g.png", refused, "--to 'inf,0' is not x,y"},
        bad_option{GRADIENT "--from 1e20,0 --to 1,1 --out g.png", refused,
                   "gradient: from 1e+20,0: coordinates must be finite"},
        bad_option{GRADIENT "--from 3,3 --to 3,3 --out g.png", refused, "must be two different points"},
        bad_option{GRADIENT "--shape radial --from 0,0 --out g.png", refused, "--from and --to are for --shape linear"},
        bad_option{GRADIENT "--center 0,0 --out g.png", refused,
                   "--center, --radius and --radius-y are for --shape radial"},
        bad_option{GRADIENT "--shape radial --center x,y --out g.png", refused, "--center 'x,y' is not x,y"},
        bad_option{GRADIENT "--shape radial --radius 0 --out g.png", refused, "gradient: radius 0 must be positive"},
        bad_option{GRADIENT "--shape radial --radius -1 --out g.png", refused, "gradient: radius -1 must be positive"},
        bad_option{GRADIENT "--shape radial --radius nan --out g.png", refused,
                   "gradient: radius nan must be positive"},
        bad_option{GRADIENT "--shape radial --radius inf --out g.png", refused,
                   "gradient: radius inf must be positive"},
        bad_option{GRADIENT "--shape radial --radius 1e30 --out g.png", refused,
                   "gradient: radius 1e+30 must be positive"},
        bad_option{GRADIENT "--shape radial --radius x --out g.png", usage, "--radius"},
        bad_option{GRADIENT "--out ''", refused, "--out '': the picture must be a .png file"},
        bad_option{GRADIENT "--out g.svg", refused, "--out 'g.svg': the picture must be a .png file"},
        bad_option{GRADIENT "--out file/g.png", refused, "cannot write output 'file/g.png'"},
        bad_option{GRADIENT "--out g.png --raw g.csv", refused, "--raw 'g.csv': the floats go to a .npy file"},
        bad_option{GRADIENT "--out g.png --raw ''", usage, "--raw: the value is empty"},
        bad_option{GRADIENT "--out g.png --raw file/g.npy", refused, "cannot write output 'file/g.npy'"}));

INSTANTIATE_TEST_SUITE_P(
    Upscale, OptionErrors,
    ::testing::Values(
        bad_option{"upscale --scale 2 --out u.png", usage, "--in is required"},
        bad_option{"upscale --in ok.png --out u.png", usage, "--scale or --size is required"},
        bad_option{"upscale --in ok.png --scale 2x --out u.png", usage, "--scale: '2x' is not a factor or SXxSY"},
        bad_option{"upscale --in ok.png --size 2 --out u.png", refused, "--size '2' is not WIDTHxHEIGHT"},
        bad_option{"upscale --in ok.png --scale 2", usage, "--out is required"},
        bad_option{"upscale --in ok.png --scale 1e300 --out u.png", usage,
                   "--scale: '1e300' is beyond float32's range"},
        bad_option{"upscale --in ok.png --scale 1e-300 --out u.png", usage,
                   "--scale: '1e-300' is too small for float32 (it would be 0)"},
        bad_option{UPSCALE "--out u.png --in ok.png", usage, "--in"},
        bad_option{"upscale --in '' --scale 2 --out u.png", refused, "cannot open ''"},
        bad_option{"upscale --in missing.png --scale 2 --out u.png", refused, "cannot open 'missing.png'"},
        bad_option{"upscale --in . --scale 2 --out u.png", refused, "cannot open '.'"},
        bad_option{"upscale --in empty.png --scale 2 --out u.png", refused, "'empty.png' is not a PNG file"},
        bad_option{"upscale --in file --scale 2 --out u.png", refused, "'file' is not a PNG file"},
        bad_option{"upscale --in job.json --scale 2 --out u.png", refused, "'job.json' is not a PNG file"},
        bad_option{"upscale --in sig.png --scale 2 --out u.png", refused, "'sig.png': invalid PNG data"},
        bad_option{"upscale --in cut.png --scale 2 --out u.png", refused, "'cut.png': invalid PNG data"},
        bad_option{"upscale --in chunk.png --scale 2 --out u.png", refused, "'chunk.png': invalid PNG data"},
        bad_option{"upscale --in short.png --scale 2 --out u.png", refused, "'short.png': invalid PNG data"},
        bad_option{"upscale --in zero.png --scale 2 --out u.png", refused,
                   "'zero.png' is 0 x 4 pixels: a PNG's width and height must be at least 1"},
        bad_option{"upscale --in huge.png --scale 2 --out u.png", refused,
                   "'huge.png' is 100000 x 100000 pixels; at most 268435456 are supported"},
        bad_option{"upscale --in claims.png --scale 2 --out u.png", refused,
                   "'claims.png': invalid PNG data: 16384 x 16384 pixels need at least 2064903 bytes of compressed "
                   "data, and the file has 45"},
        bad_option{"upscale --in ok.png --scale 0 --out u.png", refused, "upscale: scale 0 must be a positive number"},
        bad_option{"upscale --in ok.png --scale -2 --out u.png", refused,
                   "upscale: scale -2 must be a positive number"},
        bad_option{"upscale --in ok.png --scale nan --out u.png", refused,
                   "upscale: scale nan must be a positive number"},
        bad_option{"upscale --in ok.png --scale inf --out u.png", refused,
                   "upscale: scale inf must be a positive number"},
        bad_option{"upscale --in ok.png --scale 1e30 --out u.png", refused,
                   "upscale: scale 1e+30: the output would be"},
        bad_option{"upscale --in ok.png --scale x --out u.png", usage, "--scale"},
        bad_option{UPSCALE "--method bogus --out u.png", refused, "--method 'bogus' is not one of nearest, linear"},
        bad_option{UPSCALE "--method trigonometric --out u.png", refused, "--method 'trigonometric' is not one of"},
        bad_option{UPSCALE "--space hsv --out u.png", refused, "--space 'hsv' is not one of srgb, srgb-linear"},
        bad_option{UPSCALE "--space oklch --out u.png", refused,
                   "upscale: space oklch is polar: a hue has no order across an image's pixels"},
        bad_option{UPSCALE "--bits 4 --out u.png", usage, "--bits"},
        bad_option{UPSCALE "--out u.jpg", refused, "--out 'u.jpg': the picture must be a .png file"},
        bad_option{UPSCALE "--out file/u.png", refused, "cannot write output 'file/u.png'"},
        bad_option{UPSCALE "--out u.png --raw u.csv", refused, "--raw 'u.csv': the floats go to a .npy file"},
        bad_option{"upscale --in ok.png --scale '' --out u.png", usage, "--scale: the value is empty"}));

INSTANTIATE_TEST_SUITE_P(
    Compare, OptionErrors,
    ::testing::Values(
        bad_option{"compare --stops 0:#000,1:#fff", usage, "--out is required"},
        bad_option{"compare --out c.png", refused, "compare needs --stops (gradients) or --in (upscales)"},
        bad_option{"compare --stops 0:#000,1:#fff --in ok.png --out c.png", refused, "compare needs --stops"},
        bad_option{"compare --stops 0:#000 --out c.png", refused, "1 stop: at least 2 are needed"},
        bad_option{"compare --stops 0:#000,1:#fff --out c.svg", refused, "--out 'c.svg': the picture must be a .png"},
        bad_option{"compare --stops 0:#000,1:#fff --width 8 --out c.png", usage, "--width"},
        bad_option{"compare --stops 0:#000,1:#fff --width 9000 --out c.png", usage, "--width"},
        bad_option{"compare --stops 0:#000,1:#fff --width -1 --out c.png", usage, "--width"},
        bad_option{"compare --stops 0:#000,1:#fff --space x --out c.png", refused, "--space 'x' is not one of"},
        bad_option{"compare --in missing.png --out c.png", refused, "cannot open 'missing.png'"},
        bad_option{"compare --in cut.png --out c.png", refused, "'cut.png': invalid PNG data"},
        bad_option{"compare --in ok.png --scale 0 --out c.png", refused, "upscale: scale 0 must be a positive number"},
        bad_option{"compare --in ok.png --scale nan --out c.png", refused,
                   "upscale: scale nan must be a positive number"},
        bad_option{"compare --in ok.png --out file/c.png", refused, "cannot write output 'file/c.png'"}));

INSTANTIATE_TEST_SUITE_P(
    Analyze, OptionErrors,
    ::testing::Values(
        bad_option{"analyze", refused, "analyze needs --stops (a gradient) or --in (an upscale)"},
        bad_option{"analyze --stops 0:#000,1:#fff --in ok.png", refused, "analyze needs --stops"},
        bad_option{"analyze --stops 0:#000", refused, "1 stop: at least 2 are needed"},
        bad_option{"analyze --stops 0:#000,1:#fff --method bogus", refused, "--method 'bogus' is not one of"},
        bad_option{"analyze --stops 0:#000,1:#fff --space bogus", refused, "--space 'bogus' is not one of"},
        bad_option{"analyze --stops 0:#000,1:#fff --samples 1", usage, "--samples"},
        bad_option{"analyze --stops 0:#000,1:#fff --samples 0", usage, "--samples"},
        bad_option{"analyze --stops 0:#000,1:#fff --samples 99999999", usage, "--samples"},
        bad_option{"analyze --in missing.png", refused, "cannot open 'missing.png'"},
        bad_option{"analyze --in sig.png", refused, "'sig.png': invalid PNG data"},
        bad_option{"analyze --in ok.png --scale 0", refused, "upscale: scale 0 must be a positive number"},
        bad_option{"analyze --in ok.png --scale inf", refused, "upscale: scale inf must be a positive number"},
        bad_option{"analyze --in ok.png --method trigonometric", refused, "--method 'trigonometric'"}));

INSTANTIATE_TEST_SUITE_P(Devices, OptionErrors,
                         ::testing::Values(bad_option{"devices extra", usage, "extra"},
                                           bad_option{"devices --bogus", usage, "--bogus"}));

}  // namespace
}  // namespace vkinterp::test
