// The CPU twin of shaders/cardinal.comp against the formula of Ogniewski's lecture on
// interpolation splines in double precision, and the properties docs/MATH.md section 1 lists.
#include <gtest/gtest.h>

#include <cmath>

#include "support/check.hpp"
#include "support/random_batch.hpp"
#include "support/reference.hpp"
#include "vkinterp/evaluator.hpp"

namespace vkinterp::test {
namespace {

curve cardinal_curve(std::vector<float> points, std::uint32_t components, float a, std::uint32_t S,
                     end_condition end = end_condition::reflect) {
  curve c;
  c.components = components;
  c.points = std::move(points);
  c.tension = a;
  c.samples_per_segment = S;
  c.end = end;
  return c;
}

TEST(CardinalCpu, MatchesTheSeedsFormulaOnRandomBatches) {
  for (std::uint32_t seed : {1u, 2u, 3u}) {
    batch_shape shape;
    shape.hermite_fraction = 0;
    const batch b = random_batch(seed, shape);
    eval_options o;
    o.derivatives = 1;
    const samples s = make_cpu_evaluator()->evaluate(b, o);
    const deviation d = deviation_from_reference(b, s, true);
    EXPECT_LE(d.position_ulps, position_budget) << "seed " << seed;
    EXPECT_LE(d.derivative_ulps, derivative_budget) << "seed " << seed;
    RecordProperty("position_ulps_seed_" + std::to_string(seed), std::to_string(d.position_ulps));
  }
}

TEST(CardinalCpu, PassesThroughEveryControlPointExactly) {
  const batch b = random_batch(11, {.curves = 30, .hermite_fraction = 0});
  const samples s = make_cpu_evaluator()->evaluate(b);
  std::uint64_t row = 0;
  for (const curve& c : b.curves) {
    for (std::uint64_t j = 0; j < c.point_count(); ++j) {
      const std::uint64_t r = row + j * c.samples_per_segment;  // u = 0 of segment j, or u = 1 at the end
      for (std::uint32_t k = 0; k < c.components; ++k) {
        ASSERT_EQ(s.position[r][k], c.points[j * c.components + k]) << "point " << j << " component " << k;
      }
    }
    row += c.sample_count();
  }
}

TEST(CardinalCpu, ReproducesAStraightLine) {
  // Equally spaced collinear points; reflected ends keep the neighbours on the line.
  std::vector<float> pts;
  for (int i = 0; i < 9; ++i) {
    const auto t = static_cast<float>(i);
    pts.insert(pts.end(), {1.5f + 0.25f * t, -2.0f + 0.5f * t, 3.0f - 1.0f * t});
  }
  batch b{{cardinal_curve(pts, 3, 0.5f, 16)}};
  eval_options o;
  o.derivatives = 1;
  const samples s = make_cpu_evaluator()->evaluate(b, o);
  const double t_step[3] = {0.25, 0.5, -1.0}, origin[3] = {1.5, -2.0, 3.0};
  for (std::size_t r = 0; r < s.position.size(); ++r) {
    const double t = static_cast<double>(r) / 16;  // j + u
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(s.position[r][k], origin[k] + t * t_step[k], 2 * spacing(8)) << "row " << r;
      EXPECT_NEAR(s.derivative[r][k], t_step[k], 4 * spacing(8)) << "row " << r;
    }
  }
}

TEST(CardinalCpu, BlendingPolynomialsAreTheSeedsAndSumToOne) {
  // One-hot points: component q of the middle segment is the blending polynomial of point q - 1.
  for (float a : {0.5f, 0.0f, 0.25f, 1.0f}) {
    batch b{{cardinal_curve({1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1}, 4, a, 64)}};
    eval_options o;
    o.derivatives = 1;
    const samples s = make_cpu_evaluator()->evaluate(b, o);
    for (std::uint32_t k = 0; k < 64; ++k) {
      const std::size_t r = 64 + k;  // segment 1
      const double u = k / 64.0;
      const auto w = seed_blend(a, u), dw = seed_blend_derivative(a, u);
      double sum = 0, dsum = 0;
      for (int q = 0; q < 4; ++q) {
        EXPECT_NEAR(s.position[r][q], w[q], 2 * spacing(1)) << "a " << a << " u " << u << " point " << q - 1;
        EXPECT_NEAR(s.derivative[r][q], dw[q], 8 * spacing(1)) << "a " << a << " u " << u << " point " << q - 1;
        sum += s.position[r][q];
        dsum += s.derivative[r][q];
      }
      EXPECT_NEAR(sum, 1.0, 4 * spacing(1)) << "a " << a << " u " << u;
      EXPECT_NEAR(dsum, 0.0, 16 * spacing(1)) << "a " << a << " u " << u;
    }
    // At u = 0 every blending polynomial is exactly 0 or 1 (the lecture, slide 2).
    for (int q = 0; q < 4; ++q) EXPECT_EQ(s.position[64][q], q == 1 ? 1.0f : 0.0f);
  }
}

TEST(CardinalCpu, IsC1AcrossSegments) {
  // One-sided difference quotients of the positions on both sides of each joint agree up to
  // the O(h) curvature term; a tangent that changed at the joint would break this by O(1).
  const batch b = random_batch(5, {.curves = 6,
                                   .min_points = 5,
                                   .max_points = 9,
                                   .min_components = 2,
                                   .samples_per_segment = 1024,
                                   .hermite_fraction = 0,
                                   .scale = 1.0f});
  const samples s = make_cpu_evaluator()->evaluate(b);
  std::uint64_t row = 0;
  const double h = 1.0 / 1024;
  for (const curve& c : b.curves) {
    for (std::uint64_t j = 1; j + 1 < c.point_count(); ++j) {
      const std::uint64_t r = row + j * 1024;
      for (std::uint32_t k = 0; k < c.components; ++k) {
        const double left = (s.position[r][k] - s.position[r - 1][k]) / h;
        const double right = (s.position[r + 1][k] - s.position[r][k]) / h;
        EXPECT_NEAR(left, right, 0.05) << "joint " << j << " component " << k;
      }
    }
    row += c.sample_count();
  }
}

TEST(CardinalCpu, DuplicateEndsRepeatTheEndPoint) {
  // With P[-1] = P[0] the first tangent is a (P1 - P0); the reference builds the ghost itself.
  batch b{{cardinal_curve({0, 0, 4, 2, 8, 0}, 2, 0.5f, 8, end_condition::duplicate)}};
  eval_options o;
  o.derivatives = 1;
  const samples s = make_cpu_evaluator()->evaluate(b, o);
  EXPECT_FLOAT_EQ(s.derivative[0].x, 0.5f * 4);
  EXPECT_FLOAT_EQ(s.derivative[0].y, 0.5f * 2);
  EXPECT_FLOAT_EQ(s.derivative.back().x, 0.5f * 4);
  EXPECT_FLOAT_EQ(s.derivative.back().y, 0.5f * -2);
  EXPECT_LE(deviation_from_reference(b, s, true).position_ulps, position_budget);
}

TEST(CardinalCpu, ReflectedEndsOfATwoPointCurveGiveTheSegment) {
  // P[-1] = 2 P0 - P1 and P[2] = 2 P1 - P0: both tangents are 2a (P1 - P0); with a = 0.5 the
  // curve is the straight segment traversed at constant speed.
  batch b{{cardinal_curve({-1, 2, 3, 4}, 2, 0.5f, 8)}};
  const samples s = make_cpu_evaluator()->evaluate(b);
  ASSERT_EQ(s.position.size(), 9u);
  for (int k = 0; k <= 8; ++k) {
    EXPECT_NEAR(s.position[k].x, -1 + 4 * k / 8.0, 2 * spacing(4));
    EXPECT_NEAR(s.position[k].y, 2 + 2 * k / 8.0, 2 * spacing(4));
  }
}

}  // namespace
}  // namespace vkinterp::test
