// The job file: what it accepts, its defaults, and one clear message per bad datum.
#include <gtest/gtest.h>

#include <bit>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>

#include <fmt/format.h>

#include "vkinterp/batch.hpp"
#include "vkinterp/error.hpp"
#include "vkinterp/job_file.hpp"
#include "vkinterp/npy.hpp"

namespace vkinterp::test {
namespace {

namespace fs = std::filesystem;

TEST(JobFile, ParsesCurvesWithTheirDefaults) {
  const batch b = parse_job(R"({"curves": [
      {"points": [[0, 0, 0], [1, 2, 3], [4, 5, 6]]},
      {"type": "cardinal", "tension": 0.25, "end": "duplicate", "samples_per_segment": 4,
       "points": [[1], [2]]},
      {"type": "hermite", "points": [[0, 0], [1, 1]], "tangents": [[1, 0], [0, 1]], "samples_per_segment": 1},
      {"points": [5, 6, 7]}]})",
                            ".");
  ASSERT_EQ(b.curves.size(), 4u);
  const curve& c0 = b.curves[0];
  EXPECT_EQ(c0.type, curve_type::cardinal);
  EXPECT_EQ(c0.components, 3u);
  EXPECT_EQ(c0.point_count(), 3u);
  EXPECT_EQ(c0.tension, 0.5f);
  EXPECT_EQ(c0.samples_per_segment, 16u);
  EXPECT_EQ(c0.end, end_condition::automatic);
  EXPECT_EQ(effective_end(c0.type, c0.end), end_condition::reflect);
  EXPECT_EQ(b.curves[1].tension, 0.25f);
  EXPECT_EQ(b.curves[1].end, end_condition::duplicate);
  EXPECT_EQ(b.curves[1].components, 1u);
  EXPECT_EQ(b.curves[2].type, curve_type::hermite);
  EXPECT_EQ(b.curves[2].tangents, (std::vector<float>{1, 0, 0, 1}));
  EXPECT_EQ(b.curves[3].components, 1u);
  EXPECT_EQ(b.curves[3].point_count(), 3u);
}

// The bits of every float in a batch's points, tangents and parameters, in order.
std::vector<std::uint32_t> float_bits(const batch& b) {
  std::vector<std::uint32_t> out;
  const auto add = [&](float v) { out.push_back(std::bit_cast<std::uint32_t>(v)); };
  for (const curve& c : b.curves) {
    for (float v : c.points) add(v);
    for (float v : c.tangents) add(v);
    for (float v : c.end_tangents) add(v);
    for (float v : c.tcb) add(v);
    for (float v : c.matrix) add(v);
    for (double v : c.at) add(static_cast<float>(v));
    add(c.tension);
    add(c.exponent);
  }
  return out;
}

TEST(JobFile, WritesJobsThatReadBackBitForBit) {
  // Every family and option, with values that are hard to write: -0 (which "-0" would turn into
  // the integer 0, found by fuzz_job), denormals, large values, values with long decimals.
  const batch b = parse_job(R"({"curves": [
      {"type": "linear", "samples_per_segment": 3, "points": [0, -0.0, 1e-45, 1.0000000150474662e30]},
      {"type": "cardinal", "tension": -0.0, "parameterization": "chordal", "end": "reflect",
       "points": [[0.1, 0.2, 0.3], [1, 2, -0.0], [3, 3, 1], [4, 0, 2]]},
      {"type": "cardinal", "exponent": 0.25, "closed": true, "samples_per_segment": 2,
       "points": [[0, 0], [1, 0], [1, 1], [0, 1]]},
      {"type": "hermite", "at": [0, 0.5, 1.25, 2], "points": [[0, 0], [1, 1], [2, 0]],
       "tangents": [[1, 0], [0, -0.0], [1, -1]]},
      {"type": "natural", "arc_length_samples": 12, "points": [[0, 0], [1, 3], [2, -1], [4, 0]]},
      {"type": "kochanek-bartels", "tension": [0, 0.5, -0.5, 0], "continuity": -0.0, "bias": [0, 0, 1, -1],
       "points": [[0, 0], [1, 2], [2, 2], [3, 0]]},
      {"type": "monotone", "end": "duplicate", "points": [0, 0.1, 0.1, 5, 5.5]},
      {"type": "matrix", "matrix": [[-0.5, 1.5, -1.5, 0.5], [1, -2.5, 2, -0.0], [-0.5, 0, 0.5, 0], [0, 1, 0, 0]],
       "points": [[0, 0], [1, 1], [2, 0], [3, 1]]},
      {"type": "cardinal", "end_tangents": [[1, 0], [-0.0, -1]], "points": [[0, 0], [1, 1], [2, 0]]}]})",
                            ".");
  const std::string once = job_to_json(b);
  const batch again = parse_job(once, ".");
  EXPECT_EQ(float_bits(again), float_bits(b));
  EXPECT_EQ(job_to_json(again), once);
  ASSERT_EQ(again.curves.size(), b.curves.size());
  for (std::size_t i = 0; i < b.curves.size(); ++i) {
    EXPECT_EQ(again.curves[i].type, b.curves[i].type) << i;
    EXPECT_EQ(again.curves[i].closed, b.curves[i].closed) << i;
    EXPECT_EQ(again.curves[i].samples_per_segment, b.curves[i].samples_per_segment) << i;
    EXPECT_EQ(again.curves[i].arc_length_samples, b.curves[i].arc_length_samples) << i;
  }
  EXPECT_EQ(std::bit_cast<std::uint32_t>(again.curves[0].points[1]), 0x80000000u) << "-0 stays -0";
}

struct bad_end {
  const char* json;
  const char* message;
};

TEST(JobFile, NaturalSplinesTakeADifferentConditionAtEachEnd) {
  // SciPy's bc_type ((1, 2.5), (2, -1)): a clamped first end, a natural last one with f'' = -1.
  const batch b = parse_job(R"({"curves": [
      {"type": "natural", "end": "clamped", "end_last": "natural", "end_tangents": [2.5, 0],
       "end_second": [0, -1], "x": [0, 1, 3, 4, 6], "points": [0, 1, -1, 2, 0], "at_x": [0.5, 5.5]}]})",
                            ".");
  ASSERT_EQ(b.curves.size(), 1u);
  const curve& c = b.curves[0];
  EXPECT_EQ(c.end, end_condition::tangents);
  EXPECT_EQ(c.end_last, end_condition::natural);
  EXPECT_EQ(effective_last_end(c), end_condition::natural);
  EXPECT_EQ(std::vector<float>(c.end_second.begin(), c.end_second.end()), (std::vector<float>{0, -1}));
  EXPECT_EQ(job_to_json(parse_job(job_to_json(b), ".")), job_to_json(b));
  // What the slopes must satisfy: s[0] = 2.5, and at the last point 2 s[n-1] + s[n-2] =
  // 3 chord + f'' h / 2, which the natural spline's second derivative there, -1, then shows.
  const samples r = make_cpu_evaluator()->evaluate(b, {.derivatives = 2});
  ASSERT_EQ(r.position.size(), 2u);
  curve at_ends = c;
  at_ends.at_x = values<double>(std::vector<double>{0.0, 6.0});
  const samples e = make_cpu_evaluator()->evaluate(batch{{at_ends}}, {.derivatives = 2});
  EXPECT_NEAR(e.derivative[0].x, 2.5, 1e-5);
  EXPECT_NEAR(e.second[1].x, -1.0, 1e-4);
  const bad_end refused[] = {
      {R"({"curves": [{"type": "cardinal", "end_last": "natural", "points": [0, 1, 2]}]})", "end_last"},
      {R"({"curves": [{"type": "natural", "end_last": "reflect", "points": [0, 1, 2]}]})",
       "end_last \"reflect\" does not apply to natural curves"},
      {R"({"curves": [{"type": "natural", "end_second": [1, 2], "end": "clamped", "end_tangents": [0, 0],
           "points": [0, 1, 2]}]})",
       "end_second is given but neither end is \"natural\""},
      {R"({"curves": [{"type": "natural", "end": "not-a-knot", "end_last": "natural", "points": [0, 1]}]})",
       "a not-a-knot end with another kind at the other needs 3 points, not 2"},
      {R"({"curves": [{"type": "natural", "closed": true, "end_second": [1, 2], "points": [0, 1, 2]}]})",
       "a closed curve has no ends for end_last or end_second"}};
  for (const auto& [json, message] : refused) {
    try {
      (void)parse_job(json, ".");
      ADD_FAILURE() << json;
    } catch (const input_error& err) {
      EXPECT_NE(std::string(err.what()).find(message), std::string::npos) << err.what();
    }
  }
}

struct bad_job {
  const char* json;
  const char* message;
};

// nlohmann's parser stops at a NUL byte: the garbage after one must still be refused.
TEST(JobFile, ANulByteIsRefusedRatherThanTakenForTheEnd) {
  using namespace std::string_literals;
  const std::string text = R"({"curves": [{"points": [[0, 0], [1, 1]]}]})"s + "\0garbage"s;
  try {
    parse_job(text, ".");
    FAIL() << "accepted a job with a NUL byte";
  } catch (const input_error& e) {
    EXPECT_EQ(std::string(e.what()), "malformed JSON: a NUL byte at offset 42");
  }
}

// User text quoted in a message is cut after 80 bytes, saying how long it was: a type name of a
// million bytes gives a message of a line.
TEST(JobFile, LongUserTextIsCutInMessages) {
  const std::string name(1000000, 'q');
  for (const std::string& job :
       {R"({"curves": [{"type": ")" + name + R"(", "points": [[0], [1]]}]})",
        R"({"curves": [{")" + name + R"(": 1, "points": [[0], [1]]}]})", R"({")" + name + R"(": []})"}) {
    try {
      parse_job(job, ".");
      ADD_FAILURE() << "accepted";
    } catch (const input_error& e) {
      const std::string message = e.what();
      EXPECT_LT(message.size(), 400u) << message.substr(0, 200);
      EXPECT_NE(message.find(std::string(80, 'q') + "... (1000000 bytes)"), std::string::npos)
          << message.substr(0, 200);
    }
  }
}

class JobFileErrors : public ::testing::TestWithParam<bad_job> {};

TEST_P(JobFileErrors, NameTheDatum) {
  try {
    parse_job(GetParam().json, ".");
    FAIL() << "accepted: " << GetParam().json;
  } catch (const input_error& e) {
    EXPECT_EQ(std::string(e.what()), GetParam().message);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Catalogue, JobFileErrors,
    ::testing::Values(
        bad_job{R"({"curves": [{"points": [[0, 0], [1, 1]],}]})",
                "malformed JSON: parse error at line 1, column 41: syntax error while parsing object key - "
                "unexpected '}'; expected string literal"},
        bad_job{"[1, 2]", "the job must be a JSON object, got an array"},
        // A \u0000 escape would cut the string: a path would name another file.
        bad_job{R"({"curves": [{"points_npy": "real.npy\u0000../x", "components": 2}]})",
                R"(field "points_npy": a string holds a NUL character (\u0000): "real.npy\x00../x")"},
        bad_job{R"({"curves": [{"ty\u0000pe": "linear", "points": [[0], [1]]}]})",
                R"(a field name holds a NUL character (\u0000): "ty\x00pe")"},
        bad_job{R"({"curve": []})", "unknown top-level field \"curve\"; did you mean \"curves\"?"},
        bad_job{R"({"job": []})", "unknown top-level field \"job\""}, bad_job{R"({})", "\"curves\" is missing"},
        bad_job{R"({"curves": []})", "\"curves\" is empty"},
        bad_job{R"({"curves": {"points": []}})", "\"curves\" must be an array, got an object"},
        bad_job{R"({"curves": [7]})", "curve 0: expected an object, got a number"},
        bad_job{R"({"curves": [{"points": [[0], [1]], "colour": 1}]})", "curve 0: unknown field \"colour\""},
        bad_job{R"({"curves": [{"type": "spline", "points": [[0], [1]]}]})",
                "curve 0: unknown type \"spline\" (did you mean \"bspline\"? expected linear, cardinal, hermite, "
                "bspline, natural, kochanek-bartels, monotone, matrix, pchip, akima or makima)"},
        bad_job{R"({"curves": [{"type": "catmull", "points": [[0], [1]]}]})",
                "curve 0: unknown type \"catmull\" (expected linear, cardinal, hermite, bspline, natural, "
                "kochanek-bartels, monotone, matrix, pchip, akima or makima)"},
        bad_job{R"({"curves": [{"parametrization": "centripetal", "points": [[0], [1]]}]})",
                "curve 0: unknown field \"parametrization\"; did you mean \"parameterization\"?"},
        bad_job{R"({"points": [[0], [1]]})",
                "unknown top-level field \"points\": \"points\" belongs to a curve, inside "
                "\"curves\": {\"curves\": [{\"points\": ...}]}"},
        bad_job{R"({"curves": [{"type": 3, "points": [[0], [1]]}]})",
                "curve 0: \"type\" must be a string, got a number"},
        bad_job{R"({"curves": [{"points": [[0], [1]]}, {"points": [[0, 1]]}]})",
                "curve 1: has 1 point; an open cardinal curve needs at least 2"},
        bad_job{R"({"curves": [{"points": []}]})", "curve 0: has 0 points; an open cardinal curve needs at least 2"},
        bad_job{R"({"curves": [{}]})", "curve 0: \"points\" is missing"},
        bad_job{R"({"curves": [{"points": "abc"}]})", "curve 0: \"points\" must be an array of points, got a string"},
        bad_job{R"({"curves": [{"points": [[0, 0], [1, 1], [2]]}]})",
                "curve 0: point 2: has 1 component, earlier ones have 2"},
        bad_job{R"({"curves": [{"points": [[0, 0, 0, 0, 0], [1, 1, 1, 1, 1]]}]})",
                "curve 0: point 0: has 5 components; 1 to 4 are supported"},
        bad_job{R"({"curves": [{"points": [[0, 0], [1, "y"]]}]})",
                "curve 0: point 1, coordinate y: expected a number, got a string"},
        bad_job{R"({"curves": [{"points": [[0, 0], [1e999, 0]]}]})", "malformed JSON: number overflow parsing '1e999'"},
        bad_job{R"({"curves": [{"points": [[0, 0], [0, 1e39]]}]})",
                "curve 0: point 1, coordinate y: 1e+39 overflows float32"},
        bad_job{R"({"curves": [{"points": [[0], [1]], "samples_per_segment": 0}]})",
                "curve 0: \"samples_per_segment\" 0 is outside 1..65536"},
        bad_job{R"({"curves": [{"points": [[0], [1]], "samples_per_segment": 65537}]})",
                "curve 0: \"samples_per_segment\" 65537 is outside 1..65536"},
        bad_job{R"({"curves": [{"points": [[0], [1]], "samples_per_segment": -3}]})",
                "curve 0: \"samples_per_segment\" -3 is outside 1..65536"},
        bad_job{R"({"curves": [{"points": [[0], [1]], "samples_per_segment": 2.5}]})",
                "curve 0: \"samples_per_segment\" must be an integer, got 2.5"},
        bad_job{R"({"curves": [{"points": [[0], [1]], "tension": "high"}]})",
                "curve 0: \"tension\": expected a number, got a string"},
        bad_job{R"({"curves": [{"points": [[0], [1]], "end": "wrap"}]})",
                "curve 0: unknown end \"wrap\" (expected reflect, duplicate, tangents (or clamped), natural or "
                "not-a-knot)"},
        bad_job{R"({"curves": [{"type": "hermite", "points": [[0], [1]]}]})",
                "curve 0: hermite curve needs \"tangents\" (or \"tangents_npy\"), one per point"},
        bad_job{R"({"curves": [{"type": "hermite", "points": [[0], [1]], "tangents": [[0]]}]})",
                "curve 0: 1 tangent for 2 points"},
        bad_job{R"({"curves": [{"type": "hermite", "points": [[0], [1]], "tangents": [[0, 1], [1, 0]]}]})",
                "curve 0: tangents have 2 components, points have 1"},
        bad_job{R"({"curves": [{"points": [[0], [1]], "tangents": [[0], [1]]}]})",
                "curve 0: \"tangents\" applies only to hermite curves"},
        bad_job{R"({"curves": [{"type": "hermite", "tension": 1, "points": [[0], [1]], "tangents": [[0], [1]]}]})",
                "curve 0: \"tension\" applies only to cardinal and kochanek-bartels curves"},
        bad_job{R"({"curves": [{"points": [[0], [1]], "points_npy": "p.npy"}]})",
                "curve 0: give \"points\" or \"points_npy\", not both"},
        bad_job{R"({"curves": [{"points": [[0], [1]], "points": [[2], [3]]}]})",
                "field \"points\" appears twice in one object"},
        bad_job{R"({"curves": [{"type": "hermite", "points": [[0], [1]], "tangents": []}]})",
                "curve 0: \"tangents\" is empty"},
        bad_job{R"({"curves": [{"points": [[0], [1]], "samples_per_segment": 18446744073709551616}]})",
                "curve 0: \"samples_per_segment\" 1.8446744073709552e+19 is outside 1..65536"},
        bad_job{R"({"curves": [{"points": [[0, 0], [3e37, 0]]}]})",
                "curve 0: its coordinates (up to 3e+37) and cardinal parameters can overflow float32 while it is "
                "evaluated (intermediate values up to 1.8e+38, limit 5.32e+36)"},
        bad_job{R"({"curves": [{"points": [[0], [1]], "exponent": 1.5}]})",
                "curve 0: \"exponent\" 1.5 is outside [0, 1]"},
        bad_job{R"({"curves": [{"points": [[0], [1]], "parameterization": "fast"}]})",
                "curve 0: \"parameterization\" \"fast\" is not uniform, centripetal or chordal"},
        bad_job{R"({"curves": [{"points": [[0], [1]], "parameterization": "chordal", "exponent": 1}]})",
                "curve 0: give \"parameterization\" or \"exponent\", not both"},
        bad_job{R"({"curves": [{"type": "bspline", "points": [[0], [1]], "exponent": 0.5}]})",
                "curve 0: \"exponent\" applies only to cardinal curves"},
        bad_job{R"({"curves": [{"type": "kochanek-bartels", "points": [[0], [1], [2]], "continuity": [1, 2]}]})",
                "curve 0: \"continuity\" has 2 values for 3 points"},
        bad_job{R"({"curves": [{"type": "kochanek-bartels", "points": [[0], [1], [2]], "bias": [1]}]})",
                "curve 0: \"bias\" has 1 value for 3 points"},
        bad_job{R"({"curves": [{"type": "kochanek-bartels", "points": [[0], [1]], "bias": "left"}]})",
                "curve 0: \"bias\": expected a number, got a string"},
        bad_job{R"({"curves": [{"type": "matrix", "points": [[0], [1]]}]})",
                "curve 0: matrix curve needs \"matrix\": 4 rows of 4 numbers (rows u^3, u^2, u, 1)"},
        bad_job{
            R"({"curves": [{"type": "matrix", "points": [[0], [1]], "matrix": [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1]]}]})",
            "curve 0: \"matrix\" must be 4 rows of 4 numbers"},
        bad_job{R"({"curves": [{"points": [[0], [1]], "closed": true}]})",
                "curve 0: has 2 points; a closed cardinal curve needs at least 3"},
        bad_job{R"({"curves": [{"points": [[0], [1]], "closed": "yes"}]})",
                "curve 0: \"closed\" must be true or false, got a string"},
        bad_job{R"({"curves": [{"points": [[0], [1], [2]], "at": [0.5, 2.5]}]})",
                "curve 0: \"at\"[1] = 2.5 is outside [0, 2]"},
        bad_job{R"({"curves": [{"points": [[0], [1]], "at": []}]})",
                "curve 0: \"at\" must be a non-empty array of parameters"},
        bad_job{R"({"curves": [{"points": [[0], [1]], "at": [0.5], "samples_per_segment": 4}]})",
                "curve 0: give one of \"samples_per_segment\", \"at\" (or \"at_npy\"), \"at_x\" (or \"at_x_npy\") and "
                "\"arc_length_samples\""},
        // Abscissae (docs/JOB_FORMAT.md, "Abscissae and queries at x").
        bad_job{R"({"curves": [{"type": "pchip", "points": [[0], [1], [2]], "x": [0, 2, 1]}]})",
                "curve 0: \"x\"[2] = 1 does not rise above \"x\"[1] = 2: abscissae must be strictly increasing"},
        bad_job{R"({"curves": [{"type": "pchip", "points": [[0], [1], [2]], "x": [0, 1]}]})",
                "curve 0: \"x\" has 2 values for 3 points"},
        bad_job{R"({"curves": [{"type": "bspline", "points": [[0], [1], [2]], "x": [0, 1, 2]}]})",
                "curve 0: \"x\" applies only to linear, cardinal, hermite, natural, monotone, pchip, akima and makima "
                "curves"},
        bad_job{R"({"curves": [{"type": "natural", "points": [[0], [1], [2]], "x": [0, 1, 2], "at_x": [0.5, 2.5]}]})",
                "curve 0: \"at_x\"[1] = 2.5 is outside [0, 2]; give \"extrapolate\": \"clamp\", \"linear\", "
                "\"cubic\" or \"periodic\" to evaluate there"},
        bad_job{R"({"curves": [{"type": "akima", "points": [[0], [1], [2]], "at_x": [1], "extrapolate": "mirror"}]})",
                "curve 0: unknown extrapolate \"mirror\" (expected error, clamp, linear, cubic or periodic)"},
        bad_job{R"({"curves": [{"type": "akima", "points": [[0], [1], [2]], "extrapolate": "cubic"}]})",
                "curve 0: \"extrapolate\" applies to \"at_x\" samples"},
        bad_job{R"({"curves": [{"type": "natural", "closed": true, "points": [[0], [1], [2]], "x": [0, 1, 2]}]})",
                "curve 0: closed curve with \"x\": \"period\" 0 must take x[0] = 0 past x[2] = 2 (or give 4 "
                "abscissae, the last closing the loop)"},
        bad_job{R"({"curves": [{"type": "natural", "points": [[0], [1], [2]], "x": [0, 1, 2], "period": 3}]})",
                "curve 0: \"period\" applies to closed curves (\"closed\": true)"},
        bad_job{R"({"curves": [{"points": [[0], [1], [2]], "x": [0, 1, 2], "exponent": 0.5}]})",
                "curve 0: \"x\" gives a cardinal curve its knots; drop \"exponent\" (or \"parameterization\")"},
        bad_job{R"({"curves": [{"type": "pchip", "points": [[0], [1]], "x": [0, 1], "at_x": [0.5], "at": [0.5]}]})",
                "curve 0: give one of \"samples_per_segment\", \"at\" (or \"at_npy\"), \"at_x\" (or \"at_x_npy\") and "
                "\"arc_length_samples\""},
        bad_job{R"({"curves": [{"type": "natural", "closed": true, "points": [[0], [1], [2]], "end": "not-a-knot"}]})",
                "curve 0: a closed curve has no ends for \"not-a-knot\""},
        bad_job{R"({"curves": [{"points": [[0], [1]], "arc_length_samples": 1}]})",
                "curve 0: \"arc_length_samples\" 1 is outside 2..1073741824"},
        bad_job{R"({"curves": [{"points": [[0], [1]], "end": "natural"}]})",
                "curve 0: end \"natural\" does not apply to cardinal curves (use reflect, duplicate or tangents)"},
        bad_job{R"({"curves": [{"points": [[0], [1]], "end": "tangents"}]})",
                "curve 0: end_tangents must be 2 tangents of 1 component"},
        bad_job{R"({"curves": [{"points": [[0, 0], [1, 1]], "end_tangents": [[1, 0]]}]})",
                "curve 0: \"end_tangents\" must be 2 tangents of 2 components"},
        bad_job{R"({"curves": [{"type": "natural", "points": [[0], [1]], "closed": true, "end": "tangents",
                                "end_tangents": [[1], [1]]}]})",
                "curve 0: has 2 points; a closed natural curve needs at least 3"},
        bad_job{R"({"curves": [{"type": "linear", "points": [[0], [1]], "end": "reflect"}]})",
                "curve 0: \"end\" applies only to cardinal, bspline, natural, kochanek-bartels, monotone and matrix "
                "curves"},
        bad_job{R"({"curves": [{"points_npy": "missing.npy"}]})",
                "curve 0: \"points_npy\": ./missing.npy: cannot open: No such file or directory"}));

class JobFileWithFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("vkinterp_job_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  void write(const std::string& name, const std::string& bytes) {
    std::ofstream(dir_ / name, std::ios::binary) << bytes;
  }
  fs::path dir_;
};

std::string float32_npy(std::uint64_t rows, std::uint64_t cols, const std::vector<float>& v) {
  std::string s = npy_header(rows, cols);
  s.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(float));
  return s;
}

TEST_F(JobFileWithFiles, ReadsPointsAndTangentsFromNpyFilesBesideTheJob) {
  write("p.npy", float32_npy(3, 2, {0, 0, 1, 2, 3, 4}));
  write("t.npy", float32_npy(3, 2, {1, 1, 1, 1, 1, 1}));
  write("job.json", R"({"curves": [{"type": "hermite", "points_npy": "p.npy", "tangents_npy": "t.npy"}]})");
  const batch b = load_job(dir_ / "job.json");
  ASSERT_EQ(b.curves.size(), 1u);
  EXPECT_EQ(b.curves[0].components, 2u);
  EXPECT_EQ(b.curves[0].points, (std::vector<float>{0, 0, 1, 2, 3, 4}));
  EXPECT_EQ(b.curves[0].tangents.size(), 6u);
}

std::string npy_of(const std::vector<std::uint64_t>& shape, const std::vector<float>& v) {
  std::string s = npy_header(shape);
  s.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(float));
  return s;
}

// An int64 .npy written by hand, as numpy writes np.array([...], dtype=np.int64).
std::string int64_npy(const std::vector<std::int64_t>& v) {
  std::string dict = "{'descr': '<i8', 'fortran_order': False, 'shape': (" + std::to_string(v.size()) + ",), }";
  while ((10 + dict.size() + 1) % 64 != 0) dict += ' ';
  dict += '\n';
  std::string s("\x93NUMPY\x01\x00", 8);
  s += static_cast<char>(dict.size() & 0xff);
  s += static_cast<char>(dict.size() >> 8);
  s += dict;
  s.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(std::int64_t));
  return s;
}

// "at_npy" gives the parameters in double, as inline "at" does; a batch shares them.
TEST_F(JobFileWithFiles, ParametersFromAnNpyKeepTheirDoublePrecision) {
  const std::vector<double> at = {0.5, 1.0000000001, 2.0};
  std::string dict = "{'descr': '<f8', 'fortran_order': False, 'shape': (3,), }";
  while ((10 + dict.size() + 1) % 64 != 0) dict += ' ';
  dict += '\n';
  std::string npy("\x93NUMPY\x01\x00", 8);
  npy += static_cast<char>(dict.size());
  npy += '\0';
  npy += dict;
  npy.append(reinterpret_cast<const char*>(at.data()), at.size() * sizeof(double));
  write("at.npy", npy);
  write("p.npy", npy_of({2, 3, 1}, {0, 1, 2, 3, 4, 5}));
  write("job.json", R"({"curves": [{"points_npy": "p.npy", "at_npy": "at.npy"}]})");
  const batch b = load_job(dir_ / "job.json");
  ASSERT_EQ(b.curves.size(), 2u);
  EXPECT_EQ(b.curves[0].at, at);
  EXPECT_EQ(b.curves[1].at, at);
  write("both.json", R"({"curves": [{"points_npy": "p.npy", "at_npy": "at.npy", "at": [1]}]})");
  EXPECT_THROW(load_job(dir_ / "both.json"), input_error);
}

// One entry with a (curves, n, components) array is those curves, each with the entry's other
// fields: the same batch as the curves written out one by one.
TEST_F(JobFileWithFiles, AThreeDimensionalArrayIsABatchOfEqualCurves) {
  std::vector<float> values(3 * 4 * 2);
  for (std::size_t i = 0; i < values.size(); ++i) values[i] = static_cast<float>(i % 7) * 0.5f - 1.0f;
  write("p.npy", npy_of({3, 4, 2}, values));
  write("job.json", R"({"curves": [{"points": [[9, 9], [8, 8]]},
                                   {"points_npy": "p.npy", "tension": 0.3, "samples_per_segment": 5}]})");
  const batch b = load_job(dir_ / "job.json");
  ASSERT_EQ(b.curves.size(), 4u);
  std::string inline_job = R"({"curves": [{"points": [[9, 9], [8, 8]]})";
  for (int c = 0; c < 3; ++c) {
    inline_job += R"(, {"tension": 0.3, "samples_per_segment": 5, "points": [)";
    for (int p = 0; p < 4; ++p) {
      inline_job += fmt::format("{}[{}, {}]", p ? ", " : "", values[(c * 4 + p) * 2], values[(c * 4 + p) * 2 + 1]);
    }
    inline_job += "]}";
  }
  const batch expected = parse_job(inline_job + "]}", dir_, {}).get();
  ASSERT_EQ(expected.curves.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(b.curves[i].points, expected.curves[i].points) << i;
    EXPECT_EQ(b.curves[i].components, expected.curves[i].components) << i;
    EXPECT_EQ(b.curves[i].tension, expected.curves[i].tension) << i;
    EXPECT_EQ(b.curves[i].samples_per_segment, expected.curves[i].samples_per_segment) << i;
  }
}

// A 2-D array with offsets is a ragged batch; tangents come in the same shape; per-point
// Kochanek-Bartels values are one number for all.
TEST_F(JobFileWithFiles, OffsetsSplitARaggedBatch) {
  const std::vector<float> points = {0, 0, 1, 1, 2, 0, 5, 5, 6, 6, 7, 5, 8, 8};  // 7 points of 2
  write("p.npy", npy_of({7, 2}, points));
  write("t.npy", npy_of({7, 2}, std::vector<float>(14, 1.0f)));
  write("o.npy", int64_npy({0, 3, 7}));
  write("job.json", R"({"curves": [{"type": "hermite", "points_npy": "p.npy", "offsets_npy": "o.npy",
                                     "tangents_npy": "t.npy"},
                                    {"type": "kochanek-bartels", "points_npy": "p.npy", "offsets_npy": "o.npy",
                                     "bias": 0.25}]})");
  const batch b = load_job(dir_ / "job.json");
  ASSERT_EQ(b.curves.size(), 4u);
  EXPECT_EQ(b.curves[0].points, (std::vector<float>{0, 0, 1, 1, 2, 0}));
  EXPECT_EQ(b.curves[1].points, (std::vector<float>{5, 5, 6, 6, 7, 5, 8, 8}));
  EXPECT_EQ(b.curves[1].tangents, std::vector<float>(8, 1.0f));
  EXPECT_EQ(b.curves[3].type, curve_type::kochanek_bartels);
  ASSERT_EQ(b.curves[3].tcb.size(), 12u);
  for (std::size_t p = 0; p < 4; ++p) EXPECT_EQ(b.curves[3].tcb[3 * p + 2], 0.25f) << p;
}

// A float64 .npy of any shape, as numpy writes it.
std::string float64_npy(const std::vector<std::uint64_t>& shape, const std::vector<double>& v) {
  std::string s = npy_header(shape, "<f8");
  s.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(double));
  return s;
}

// Abscissae and queries of a batch: shared (n,) and (m,), one row a curve, or for a ragged
// batch one abscissa a point; float64 kept in double; n + 1 abscissae close a loop.
TEST_F(JobFileWithFiles, AbscissaeAndQueriesComeInTheBatchShapes) {
  write("p.npy", npy_of({2, 3, 1}, {0, 1, 2, 3, 4, 5}));
  write("xs.npy", float64_npy({3}, {0.1, 0.25, 1.0}));
  write("xc.npy", float64_npy({2, 3}, {0, 1, 2, 10, 11, 13}));
  write("q.npy", float64_npy({2, 2}, {0.5, 0.125, 10.5, 12.0}));
  write("r.npy", npy_of({7, 1}, {0, 1, 2, 3, 4, 5, 6}));
  write("o.npy", int64_npy({0, 3, 7}));
  write("xr.npy", float64_npy({7}, {0, 1, 2, 5, 6, 7, 9}));
  write("job.json", R"({"curves": [
      {"type": "pchip", "points_npy": "p.npy", "x_npy": "xs.npy", "at_x": [0.2]},
      {"type": "natural", "points_npy": "p.npy", "x_npy": "xc.npy", "at_x_npy": "q.npy"},
      {"type": "akima", "points_npy": "r.npy", "offsets_npy": "o.npy", "x_npy": "xr.npy"},
      {"type": "natural", "closed": true, "points": [[0], [1], [2]], "x": [0, 1, 2, 3.5]}]})");
  const batch b = load_job(dir_ / "job.json");
  ASSERT_EQ(b.curves.size(), 7u);
  EXPECT_EQ(b.curves[0].x, (std::vector<double>{0.1, 0.25, 1.0}));
  EXPECT_EQ(b.curves[1].x, b.curves[0].x);
  EXPECT_EQ(b.curves[1].at_x, (std::vector<double>{0.2}));
  EXPECT_EQ(b.curves[3].x, (std::vector<double>{10, 11, 13}));
  EXPECT_EQ(b.curves[3].at_x, (std::vector<double>{10.5, 12.0}));
  EXPECT_EQ(b.curves[4].x, (std::vector<double>{0, 1, 2}));
  EXPECT_EQ(b.curves[5].x, (std::vector<double>{5, 6, 7, 9}));
  EXPECT_EQ(b.curves[6].x, (std::vector<double>{0, 1, 2}));
  EXPECT_EQ(b.curves[6].period, 3.5);
  // The curves of a batch borrow their rows of the one array read, and a shared x is held once.
  EXPECT_TRUE(b.curves[3].points.borrowed());
  EXPECT_EQ(b.curves[3].points.data(), b.curves[2].points.data() + 3);
  EXPECT_EQ(b.curves[5].points.data(), b.curves[4].points.data() + 3);
  EXPECT_EQ(b.curves[0].x.data(), b.curves[1].x.data());
  EXPECT_EQ(b.curves[3].x.data(), b.curves[2].x.data() + 3);
  write("bad.json", R"({"curves": [{"type": "natural", "points_npy": "p.npy", "x_npy": "xr.npy"}]})");
  try {
    load_job(dir_ / "bad.json");
    FAIL() << "7 abscissae for curves of 3 points were accepted";
  } catch (const input_error& e) {
    EXPECT_NE(std::string(e.what()).find("curve 0: \"x\" has 7 values for 3 points"), std::string::npos) << e.what();
  }
}

// What a batch cannot be, each named by its curve and field; nothing is read past the error.
TEST_F(JobFileWithFiles, BadBatchesNameTheCurveAndTheField) {
  write("p.npy", npy_of({7, 2}, std::vector<float>(14, 1.0f)));
  write("p4.npy", npy_of({1, 2, 2, 2}, std::vector<float>(8, 1.0f)));
  write("p5.npy", npy_of({2, 3, 5}, std::vector<float>(30, 1.0f)));
  write("up.npy", int64_npy({0, 4, 3, 7}));
  write("short.npy", int64_npy({0, 3, 6}));
  write("late.npy", int64_npy({1, 7}));
  write("ok.npy", int64_npy({0, 3, 7}));
  write("p3.npy", npy_of({2, 3, 2}, std::vector<float>(12, 1.0f)));
  write("f.npy", npy_of({3}, {0, 3, 7}));
  const auto error_of = [&](const std::string& job) {
    write("job.json", job);
    try {
      load_job(dir_ / "job.json");
    } catch (const input_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string one = R"({"curves": [{"points": [[0, 0], [1, 1]]}, )";
  EXPECT_NE(
      error_of(one + R"({"points_npy": "p.npy", "offsets_npy": "up.npy"}]})")
          .find("curve 1: \"offsets_npy\"[2] = 3 is not above [1] = 4: curve 1 of the batch would have no points"),
      std::string::npos);
  EXPECT_NE(error_of(one + R"({"points_npy": "p.npy", "offsets_npy": "short.npy"}]})")
                .find("curve 1: \"offsets_npy\" ends at 6, but \"points_npy\" has 7 points"),
            std::string::npos);
  EXPECT_NE(error_of(one + R"({"points_npy": "p.npy", "offsets_npy": "late.npy"}]})")
                .find("curve 1: \"offsets_npy\" must start at 0, got 1"),
            std::string::npos);
  EXPECT_NE(error_of(one + R"({"points_npy": "p.npy", "offsets_npy": "f.npy"}]})")
                .find("dtype '<f4' is not supported; use little-endian int64 (numpy: a.astype(np.int64))"),
            std::string::npos);
  EXPECT_NE(error_of(one + R"({"points": [[0, 0], [1, 1]], "offsets_npy": "up.npy"}]})")
                .find("curve 1: \"offsets_npy\" splits \"points_npy\", which is missing"),
            std::string::npos);
  EXPECT_NE(error_of(one + R"({"points_npy": "p4.npy"}]})").find("has 4 dimensions; points are (n, components)"),
            std::string::npos);
  EXPECT_NE(error_of(one + R"({"points_npy": "p5.npy"}]})").find("has 5 components a point; points need 1 to 4"),
            std::string::npos);
  EXPECT_NE(error_of(one + R"({"type": "hermite", "points_npy": "p3.npy", "tangents": [[1, 1]]}]})")
                .find("\"tangents\" cannot be shared by the curves of a batch"),
            std::string::npos);
  EXPECT_NE(error_of(one + R"({"type": "kochanek-bartels", "points_npy": "p.npy", "offsets_npy": "ok.npy",
                              "tension": [0, 0, 0]}]})")
                .find("curve 1: \"tension\": give one number for all the points of a batch"),
            std::string::npos);
  // A bad point inside the batch names its own curve: the third curve of the entry is curve 3.
  std::vector<float> values(3 * 2 * 2, 1.0f);
  values[2 * 2 * 2 + 1] = std::numeric_limits<float>::quiet_NaN();
  write("nan.npy", npy_of({3, 2, 2}, values));
  EXPECT_NE(error_of(one + R"({"points_npy": "nan.npy"}]})").find("curve 3, point 0: coordinate y is NaN"),
            std::string::npos);
}

// With confine_inputs, an input outside the job's folder is refused however it is named (a
// parent folder, an absolute path, a link out of the folder); a path that leaves and comes back
// in, and a file inside, are read. Without it, every one of them is read.
TEST_F(JobFileWithFiles, ConfinedInputsMustLieInTheJobsFolder) {
  fs::create_directories(dir_ / "job");
  write("outside.npy", float32_npy(2, 1, {0, 1}));
  write("job/inside.npy", float32_npy(2, 1, {2, 3}));
  fs::create_symlink(dir_ / "outside.npy", dir_ / "job" / "link.npy");
  const auto job_with = [&](const std::string& name) {
    write("job/job.json", R"({"curves": [{"points_npy": ")" + name + R"("}]})");
    return dir_ / "job" / "job.json";
  };
  const job_read_options confined{.confine_inputs = true};
  const std::string folder = (dir_ / "job").string();
  for (const std::string& name :
       {std::string("../outside.npy"), (dir_ / "outside.npy").string(), std::string("link.npy")}) {
    EXPECT_EQ(load_job(job_with(name))->curves[0].points, (std::vector<float>{0, 1})) << name;
    try {
      load_job(job_with(name), confined);
      ADD_FAILURE() << name << " was read";
    } catch (const input_error& e) {
      EXPECT_EQ(std::string(e.what()), (dir_ / "job" / "job.json").string() + ": curve 0: \"points_npy\": '" + name +
                                           "' is outside the job's folder '" + folder +
                                           "' (inputs are confined to it)");
    }
  }
  for (const std::string name : {"inside.npy", "../job/inside.npy"}) {
    EXPECT_EQ(load_job(job_with(name), confined)->curves[0].points, (std::vector<float>{2, 3})) << name;
  }
}

TEST_F(JobFileWithFiles, NaNInAnNpyFileNamesThePoint) {
  write("p.npy", float32_npy(3, 2, {0, 0, 1, std::numeric_limits<float>::quiet_NaN(), 3, 4}));
  write("job.json", R"({"curves": [{"points_npy": "p.npy"}]})");
  try {
    load_job(dir_ / "job.json");
    FAIL();
  } catch (const input_error& e) {
    EXPECT_EQ(std::string(e.what()), (dir_ / "job.json").string() + ": curve 0, point 1: coordinate y is NaN");
  }
}

TEST_F(JobFileWithFiles, AMissingJobFileIsAClearError) {
  EXPECT_THROW(load_job(dir_ / "nope.json"), input_error);
  try {
    load_job(dir_);
    FAIL();
  } catch (const input_error& e) {
    EXPECT_NE(std::string(e.what()).find("is not a regular file"), std::string::npos) << e.what();
  }
}

TEST(JobFile, ReadsSurfacesInlineAndFromNpy) {
  const std::vector<surface> inline_grid = parse_surfaces(
      R"({"surfaces": [{"type": "cardinal", "grid": [[[0, 0, 0], [1, 0, 1]], [[0, 1, 0], [1, 1, 2]]],
                        "closed_u": false, "exponent": 0.5, "tension": 0.25, "samples": 3, "end_v": "duplicate"}],
          "curves": [{"points": [[0, 0], [1, 1]]}]})",
      ".");
  ASSERT_EQ(inline_grid.size(), 1u);
  const surface& s = inline_grid[0];
  EXPECT_EQ(s.type, surface_type::cardinal);
  EXPECT_EQ(s.rows, 2u);
  EXPECT_EQ(s.cols, 2u);
  EXPECT_EQ(s.components, 3u);
  EXPECT_EQ(s.points, (std::vector<float>{0, 0, 0, 1, 0, 1, 0, 1, 0, 1, 1, 2}));
  EXPECT_EQ(s.exponent_u, 0.5f);
  EXPECT_EQ(s.exponent_v, 0.5f);
  EXPECT_EQ(s.tension, 0.25f);
  EXPECT_EQ(s.samples_u, 3u);
  EXPECT_EQ(s.samples_v, 3u);
  EXPECT_EQ(s.end_v, end_condition::duplicate);

  const fs::path dir = fs::temp_directory_path() / "vkinterp_surface_job";
  fs::create_directories(dir);
  {
    std::ofstream f(dir / "grid.npy", std::ios::binary);
    f << npy_header(std::vector<std::uint64_t>{3, 4, 2});
    for (int i = 0; i < 24; ++i) {
      const float v = static_cast<float>(i);
      f.write(reinterpret_cast<const char*>(&v), 4);
    }
  }
  const std::vector<surface> from_npy =
      parse_surfaces(R"({"surfaces": [{"type": "natural", "grid_npy": "grid.npy", "at_uv": [[0.5, 1.5]]}]})", dir);
  ASSERT_EQ(from_npy.size(), 1u);
  EXPECT_EQ(from_npy[0].rows, 3u);
  EXPECT_EQ(from_npy[0].cols, 4u);
  EXPECT_EQ(from_npy[0].components, 2u);
  EXPECT_EQ(from_npy[0].points[23], 23.0f);
  EXPECT_EQ(from_npy[0].at_uv, (std::vector<double>{0.5, 1.5}));
  fs::remove_all(dir);
}

TEST(JobFile, ABadSurfaceIsNamedWithItsRowAndColumn) {
  const auto message = [](const std::string& json) {
    try {
      (void)parse_surfaces(json, ".");
    } catch (const input_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string ok = R"({"type": "bspline", "grid": [[[0, 0, 0], [1, 0, 0]], [[0, 1, 0], [1, 1, 0]]]})";
  EXPECT_EQ(message(R"({"surfaces": [)" + ok +
                    R"(, {"type": "bspline", "grid": [[[0, 0, 0], [1, 0, 0]], [[0, 1, 0], [1, 1, "z"]]]}]})"),
            "surface 1: \"grid\" row 1, column 1, coordinate z: expected a number, got a string");
  EXPECT_EQ(message(R"({"surfaces": [{"type": "bspline", "gird": []}]})"),
            "surface 0: unknown field \"gird\"; did you mean \"grid\"?");
  EXPECT_EQ(message(R"({"surfaces": [{"type": "nurbs", "grid": []}]})"),
            "surface 0: \"type\" must be one of bspline, cardinal, bezier, hermite or natural, got \"nurbs\"");
  EXPECT_EQ(message(R"({"surfaces": [{"type": "hermite", "grid": [[[0, 0, 0], [1, 0, 0]], [[0, 1, 0], [1, 1, 0]]],
                       "du": [[[0, 0, 0], [1, 0, 0]]], "dv": [[[0, 0, 0], [1, 0, 0]], [[0, 1, 0], [1, 1, 0]]]}]})"),
            "surface 0: \"du\" is 1 x 2 x 3; the grid is 2 x 2 x 3");
  EXPECT_EQ(message(R"({"surfaces": [{"type": "bspline", "grid_npy": "missing.npy"}]})")
                .rfind("surface 0: \"grid_npy\": ", 0),
            0u);
  EXPECT_EQ(message(R"({"curves": [{"points": [[0, 0], [1, 1]]}]})"),
            "\"surfaces\" is missing: the job has \"curves\" only, which `vkinterp eval` evaluates");
  EXPECT_EQ(message(R"({"surfaces": [], "sufraces": 1})"),
            "unknown top-level field \"sufraces\"; did you mean \"surfaces\"?");
  try {
    (void)parse_job(R"({"surfaces": [)" + ok + "]}", ".");
    ADD_FAILURE() << "a job of surfaces only";
  } catch (const input_error& e) {
    EXPECT_STREQ(e.what(), "\"curves\" is missing: the job has \"surfaces\" only, which `vkinterp surface` evaluates");
  }
}

}  // namespace
}  // namespace vkinterp::test
