// Sampling modes: S per segment (open and closed), explicit parameters, and equal arc length
// with its error bound, against independent computations.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <string>

#include "core/arc_length.hpp"
#include "support/family_checks.hpp"
#include "support/recording_sink.hpp"
#include "vkinterp/error.hpp"

namespace vkinterp::test {
namespace {

TEST(Sampling, ClosedCurvesHaveOneMoreSegmentAndEndWhereTheyStart) {
  batch_shape shape = every_family(40);
  shape.closed_fraction = 1;
  shape.at_fraction = 0;
  const batch b = random_batch(3, shape);
  const samples s = evaluate(*make_cpu_evaluator(), b, 1);
  std::uint64_t row = 0;
  for (const curve& c : b.curves) {
    ASSERT_EQ(c.sample_count(), c.point_count() * c.samples_per_segment + 1);
    const std::uint64_t last = row + c.sample_count() - 1;
    // A random basis matrix need not join its segments; the other families do. Their tangents
    // join too, except where a family is not C1 in u: linear, Kochanek-Bartels with continuity,
    // non-uniform knots (C1 in t only).
    const bool joins = c.type != curve_type::matrix;
    const bool smooth = joins && c.type != curve_type::linear && c.type != curve_type::kochanek_bartels &&
                        !(c.type == curve_type::cardinal && c.exponent != 0.0f);
    for (std::uint32_t k = 0; k < c.components; ++k) {
      if (joins) {
        EXPECT_NEAR(s.position[last][k], s.position[row][k], 4 * spacing(input_scale(c))) << to_string(c.type);
      }
      if (smooth) {
        EXPECT_NEAR(s.derivative[last][k], s.derivative[row][k], 16 * spacing(input_scale(c))) << to_string(c.type);
      }
    }
    row += c.sample_count();
  }
  EXPECT_TRUE(deviation_from_reference(b, s, true).within_budget());
}

TEST(Sampling, ExplicitParametersComeOutInTheirOrderAndMatchRegularSamples) {
  // The same curve sampled at s = j + k/S in shuffled order gives the regular rows, bit for bit.
  batch_shape shape = every_family(16);
  shape.at_fraction = 0;
  shape.samples_per_segment = 4;
  const batch regular = random_batch(5, shape);
  batch explicit_batch = regular;
  std::vector<std::vector<std::uint64_t>> order(regular.curves.size());
  for (std::size_t i = 0; i < explicit_batch.curves.size(); ++i) {
    curve& c = explicit_batch.curves[i];
    const std::uint64_t rows = c.sample_count();
    for (std::uint64_t r = 0; r < rows; ++r) order[i].push_back((r * 7 + 3) % rows);
    for (std::uint64_t r : order[i]) c.at.push_back(static_cast<double>(r) / 4.0);  // the last is s = segments
  }
  auto cpu = make_cpu_evaluator();
  const samples a = evaluate(*cpu, regular, 2);
  recording_sink sink;
  eval_options o;
  o.derivatives = 2;
  cpu->evaluate(explicit_batch, o, sink);
  const samples& b = sink.out;
  ASSERT_EQ(b.position.size(), a.position.size());
  ASSERT_EQ(sink.parameters.size(), a.position.size());
  std::uint64_t base = 0, row = 0;
  for (std::size_t i = 0; i < regular.curves.size(); ++i) {
    for (std::uint64_t q = 0; q < order[i].size(); ++q, ++row) {
      const std::uint64_t r = base + order[i][q];
      EXPECT_EQ(std::memcmp(&a.position[r], &b.position[row], 16), 0) << "curve " << i << " row " << q;
      EXPECT_EQ(std::memcmp(&a.second[r], &b.second[row], 16), 0) << "curve " << i << " row " << q;
      const auto expected = locate_sample(order[i][q], 4, regular.curves[i].segment_count());
      EXPECT_EQ(sink.parameters[row].segment, expected.segment);
      EXPECT_EQ(sink.parameters[row].u, static_cast<float>(expected.k) / 4.0f);
    }
    base += regular.curves[i].sample_count();
  }
}

// Arc length from `from` to (j, u) of the reference curve by adaptive Simpson in double.
double reference_length(const curve& c, std::uint64_t j_end, double u_end) {
  const bool x_curve = c.uses_abscissae();
  const std::vector<dvec4> natural =
      c.type == curve_type::natural && !x_curve ? natural_tangents(c) : std::vector<dvec4>{};
  const std::vector<double> x = x_curve ? reference_abscissae(c) : std::vector<double>{};
  const std::vector<dvec4> slopes = x_curve ? reference_slope_vectors(c, x) : std::vector<dvec4>{};
  // |dF/du|: a curve with abscissae gives d/dx, over a segment of width x[j+1] - x[j].
  auto speed = [&](std::uint64_t j, double u) {
    if (x_curve) return norm(abscissa_segment(c, x, slopes, j, u).derivative) * (x[j + 1] - x[j]);
    return norm(evaluate_segment(c, natural, static_cast<std::int64_t>(j), u).derivative);
  };
  std::function<double(std::uint64_t, double, double, double, double, double, double, int)> simpson =
      [&](std::uint64_t j, double a, double b, double fa, double fm, double fb, double whole, int depth) {
        const double m = 0.5 * (a + b), lm = 0.5 * (a + m), rm = 0.5 * (m + b);
        const double flm = speed(j, lm), frm = speed(j, rm);
        const double left = (m - a) / 6 * (fa + 4 * flm + fm), right = (b - m) / 6 * (fm + 4 * frm + fb);
        if (depth > 40 || std::fabs(left + right - whole) < 1e-13) return left + right;
        return simpson(j, a, m, fa, flm, fm, left, depth + 1) + simpson(j, m, b, fm, frm, fb, right, depth + 1);
      };
  // 64 panels per segment before adapting, so that no kink of the speed hides between the first
  // samples of a panel.
  double total = 0;
  for (std::uint64_t j = 0; j <= j_end; ++j) {
    const double end = j == j_end ? u_end : 1.0;
    for (int p = 0; p < 64; ++p) {
      const double a = end * p / 64, b = end * (p + 1) / 64;
      if (b <= a) continue;
      const double fa = speed(j, a), fm = speed(j, 0.5 * (a + b)), fb = speed(j, b);
      total += simpson(j, a, b, fa, fm, fb, (b - a) / 6 * (fa + 4 * fm + fb), 0);
    }
  }
  return total;
}

// Every family's length lies within its stated bound of an independent double quadrature, and the
// bound says something. Also far from the origin, where float32 derivatives carry rounding errors
// of the coordinates' size: the bound must be of the curve's own size, not of its distance from
// the origin, for offsets up to a million (the case, a curve of length 4.5 at (10000,
// 10000), among them).
TEST(ArcLength, LengthsAreWithinTheirStatedBound) {
  batch_shape shape = every_family(24);
  shape.at_fraction = 0;
  shape.max_points = 12;
  shape.scale = 10;
  const batch near = random_batch(8, shape);
  auto cpu = make_cpu_evaluator();
  for (const float offset : {0.0f, 1e4f, -3e5f, 1e6f}) {
    batch b = near;
    for (curve& c : b.curves) {
      for (float& v : c.points.own()) v += offset;
    }
    const auto lengths = cpu->arc_lengths(b);
    ASSERT_EQ(lengths.size(), b.curves.size());
    for (std::size_t i = 0; i < b.curves.size(); ++i) {
      const curve& c = b.curves[i];
      const double truth = reference_length(c, c.segment_count() - 1, 1.0);
      EXPECT_LE(std::fabs(lengths[i].length - truth), lengths[i].error_bound)
          << "offset " << offset << " curve " << i << " " << to_string(c.type);
      // A matrix whose weights do not sum to 1 is reshaped by a translation, so it is measured
      // where it is: informative at the origin only. Every other family is measured where it starts.
      if (offset == 0.0f || c.type != curve_type::matrix) {
        EXPECT_LT(lengths[i].error_bound, 2e-2 * truth + 1e-6)
            << "a bound that says nothing: offset " << offset << " curve " << i;
      }
    }
  }
}

TEST(ArcLength, SamplesAreEquallySpacedWithinTheBound) {
  batch_shape shape = every_family(12);
  shape.at_fraction = 0;
  shape.max_points = 10;
  shape.scale = 10;
  batch b = random_batch(9, shape);
  auto cpu = make_cpu_evaluator();
  const auto lengths = cpu->arc_lengths(b);
  for (curve& c : b.curves) c.arc_length_samples = 33;
  recording_sink sink;
  cpu->evaluate(b, {}, sink);
  ASSERT_EQ(sink.parameters.size(), 33 * b.curves.size());
  for (std::size_t i = 0; i < b.curves.size(); ++i) {
    const curve& c = b.curves[i];
    const double L = reference_length(c, c.segment_count() - 1, 1.0);
    for (int k = 0; k < 33; ++k) {
      const sample_parameter p = sink.parameters[i * 33 + k];
      const double at = reference_length(c, p.segment, p.u);
      EXPECT_NEAR(at, L * k / 32, lengths[i].error_bound + 4e-7 * L) << "curve " << i << " sample " << k;
    }
  }
}

// The parameter at a given arc length lands within the bound of it, by an independent
// integration of the reference curve; a length outside the curve is refused.
TEST(ArcLength, ParametersAtLengthsLandWithinTheBound) {
  batch_shape shape = every_family(12);
  shape.at_fraction = 0;
  shape.max_points = 10;
  shape.scale = 10;
  const batch b = random_batch(13, shape);
  auto cpu = make_cpu_evaluator();
  const auto lengths = cpu->arc_lengths(b);
  for (std::size_t i = 0; i < b.curves.size(); ++i) {
    const curve& c = b.curves[i];
    const double L = reference_length(c, c.segment_count() - 1, 1.0);
    const std::vector<double> targets = {0.0, 0.25 * L, 0.6 * L, 0.9 * L, lengths[i].length};
    const std::vector<double> s = cpu->parameters_at_lengths(c, targets);
    ASSERT_EQ(s.size(), targets.size());
    EXPECT_EQ(s.front(), 0.0);
    EXPECT_EQ(s.back(), static_cast<double>(c.segment_count()));
    for (std::size_t k = 0; k < targets.size(); ++k) {
      const auto segment = std::min<std::uint64_t>(static_cast<std::uint64_t>(s[k]), c.segment_count() - 1);
      const double at = reference_length(c, segment, s[k] - static_cast<double>(segment));
      EXPECT_NEAR(at, targets[k], 2 * lengths[i].error_bound + 1e-9 * L) << "curve " << i << " target " << k;
    }
    EXPECT_THROW(cpu->parameters_at_lengths(c, {-1.0}), input_error);
    EXPECT_THROW(cpu->parameters_at_lengths(c, {1.01 * L + 1}), input_error);
  }
}

// A job cancelled before it starts stops with no row, even one asking for a billion equally
// spaced samples (that they stream in bounded memory is Cli.ArcLengthSamplesStreamInBoundedMemory).
TEST(ArcLength, ACancelledJobPlacesNoSamples) {
  curve c;
  c.components = 2;
  c.points = {0, 0, 1, 0, 2, 0};
  c.arc_length_samples = 1u << 30;
  std::atomic<bool> cancel{true};
  eval_options o;
  o.cancel = &cancel;
  recording_sink sink;
  EXPECT_THROW(make_cpu_evaluator()->evaluate(batch{{c}}, o, sink), cancelled_error);
  EXPECT_TRUE(sink.parameters.empty());
}

// The rows of a range do not depend on where the range starts: placed in pieces of any size (as
// chunks place them), they are the rows placed at once, bit for bit.
TEST(ArcLength, PlacementDoesNotDependOnTheChunks) {
  batch_shape shape = every_family(6);
  shape.at_fraction = 0;
  shape.max_points = 9;
  batch b = random_batch(21, shape);
  auto cpu = make_cpu_evaluator();
  for (curve& c : b.curves) c.arc_length_samples = 1000;
  recording_sink whole;
  cpu->evaluate(b, {}, whole);
  for (std::uint64_t chunk : {1u, 7u, 333u}) {
    eval_options o;
    o.max_chunk_segments = chunk;
    recording_sink pieces;
    cpu->evaluate(b, o, pieces);
    ASSERT_EQ(pieces.parameters.size(), whole.parameters.size());
    for (std::size_t r = 0; r < whole.parameters.size(); ++r) {
      ASSERT_EQ(pieces.parameters[r].segment, whole.parameters[r].segment) << chunk << " " << r;
      ASSERT_EQ(pieces.parameters[r].u, whole.parameters[r].u) << chunk << " " << r;
    }
  }
}

// The first row of an arc-length curve is its start, (segment 0, u = 0) exactly, and the last
// its end, (last segment, u = 1); an interior target that falls on a segment's start stays there.
TEST(ArcLength, TheFirstAndLastRowsAreTheCurvesEnds) {
  curve c;
  c.components = 2;
  c.points = {0, 0, 1, 0, 2, 0, 3, 0, 4, 0};  // equal chords on a line: row k of 9 at s = k / 2
  c.arc_length_samples = 9;
  recording_sink sink;
  make_cpu_evaluator()->evaluate(batch{{c}}, {}, sink);
  ASSERT_EQ(sink.parameters.size(), 9u);
  EXPECT_EQ(sink.parameters.front().segment, 0u);
  EXPECT_EQ(sink.parameters.front().u, 0.0f);
  EXPECT_EQ(sink.parameters.back().segment, 3u);
  EXPECT_EQ(sink.parameters.back().u, 1.0f);
  for (std::uint32_t k = 0; k < 9; ++k) EXPECT_NEAR(sink.out.position[k].x, 0.5 * k, 1e-6) << k;
}

// A second call while one runs (here from another thread, while the first waits in its sink) is
// refused with input_error; the first finishes, and the evaluator is usable afterwards.
TEST(Threads, ASecondCallWhileOneRunsIsRefused) {
  expect_one_call_at_a_time(*make_cpu_evaluator());
}

TEST(ArcLength, AStraightLineGetsEqualSteps) {
  // Unequal control-point spacing on a line: uniform Catmull-Rom speeds up and slows down, the
  // arc-length samples do not.
  curve c;
  c.components = 2;
  c.points = {0, 0, 1, 0, 1.5f, 0, 4, 0, 10, 0};
  c.arc_length_samples = 11;
  const samples s = evaluate(*make_cpu_evaluator(), batch{{c}}, 0);
  for (int k = 0; k <= 10; ++k) EXPECT_NEAR(s.position[k].x, k, 2e-5) << k;
}

// A validated_batch is made only from a batch validate() accepts, with validate()'s message
// otherwise; copies share the one batch; every entry point gives for it what it gives for the
// plain batch, bit for bit (the plain batch's rows are checked against the independent reference
// elsewhere).
TEST(ValidatedBatch, IsMadeOnlyFromAValidBatchAndEvaluatesAsThePlainOne) {
  batch_shape shape = every_family(30);
  shape.at_fraction = 0.2;
  batch bad = random_batch(41, shape);
  bad.curves[5].points.own()[0] = std::numeric_limits<float>::quiet_NaN();
  std::string expected;
  try {
    validate(bad);
  } catch (const input_error& e) {
    expected = e.what();
  }
  ASSERT_EQ(expected, "curve 5, point 0: coordinate x is NaN");
  try {
    validated_batch rejected(bad);
    ADD_FAILURE() << "a NaN point was accepted";
  } catch (const input_error& e) {
    EXPECT_EQ(std::string(e.what()), expected);
  }

  const batch plain = random_batch(42, shape);
  const validated_batch checked(plain);
  const validated_batch copy = checked;
  EXPECT_EQ(&copy.get(), &checked.get());
  auto same = [](const std::vector<glm::vec4>& a, const std::vector<glm::vec4>& b) {
    return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(glm::vec4)) == 0);
  };
  auto cpu = make_cpu_evaluator();
  eval_options o;
  o.derivatives = 2;
  const samples want = cpu->evaluate(plain, o);
  const samples got = cpu->evaluate(copy, o);
  EXPECT_TRUE(same(got.position, want.position));
  EXPECT_TRUE(same(got.derivative, want.derivative));
  EXPECT_TRUE(same(got.second, want.second));
  recording_sink sink;
  cpu->evaluate(checked, o, sink);
  EXPECT_TRUE(same(sink.out.position, want.position));
  EXPECT_TRUE(same(sink.out.second, want.second));
  const std::vector<arc_length> lengths = cpu->arc_lengths(checked), plain_lengths = cpu->arc_lengths(plain);
  ASSERT_EQ(lengths.size(), plain_lengths.size());
  for (std::size_t i = 0; i < lengths.size(); ++i) {
    EXPECT_EQ(lengths[i].length, plain_lengths[i].length) << "curve " << i;
    EXPECT_EQ(lengths[i].error_bound, plain_lengths[i].error_bound) << "curve " << i;
  }
}

}  // namespace
}  // namespace vkinterp::test
