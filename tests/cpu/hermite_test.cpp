// The CPU twin of shaders/hermite.comp against the power-basis Hermite form in double
// precision (docs/MATH.md section 2).
#include <gtest/gtest.h>

#include "support/check.hpp"
#include "support/random_batch.hpp"
#include "vkinterp/evaluator.hpp"

namespace vkinterp::test {
namespace {

TEST(HermiteCpu, MatchesThePowerBasisOnRandomBatches) {
  for (std::uint32_t seed : {21u, 22u, 23u}) {
    const batch b = random_batch(seed, {.hermite_fraction = 1});
    eval_options o;
    o.derivatives = 1;
    const samples s = make_cpu_evaluator()->evaluate(b, o);
    const deviation d = deviation_from_reference(b, s, true);
    EXPECT_LE(d.position_ulps, position_budget) << "seed " << seed;
    EXPECT_LE(d.derivative_ulps, derivative_budget) << "seed " << seed;
  }
}

TEST(HermiteCpu, HitsTheGivenPointsAndTangentsExactly) {
  const batch b = random_batch(31, {.curves = 20, .hermite_fraction = 1});
  eval_options o;
  o.derivatives = 1;
  const samples s = make_cpu_evaluator()->evaluate(b, o);
  std::uint64_t row = 0;
  for (const curve& c : b.curves) {
    for (std::uint64_t j = 0; j < c.point_count(); ++j) {
      const std::uint64_t r = row + j * c.samples_per_segment;
      for (std::uint32_t k = 0; k < c.components; ++k) {
        ASSERT_EQ(s.position[r][k], c.points[j * c.components + k]) << "point " << j;
        ASSERT_EQ(s.derivative[r][k], c.tangents[j * c.components + k]) << "tangent " << j;
      }
    }
    row += c.sample_count();
  }
}

TEST(HermiteCpu, ZeroTangentsGiveTheSmoothstepBlend) {
  // m0 = m1 = 0 leaves F = P0 + (3u^2 - 2u^3)(P1 - P0), the "zero derivative" blend of
  // Ogniewski's lecture on interpolation splines.
  curve c;
  c.type = curve_type::hermite;
  c.components = 1;
  c.points = {2, 6};
  c.tangents = {0, 0};
  c.samples_per_segment = 10;
  const samples s = make_cpu_evaluator()->evaluate(batch{{c}});
  for (int k = 0; k <= 10; ++k) {
    const double u = k / 10.0;
    EXPECT_NEAR(s.position[k].x, 2 + 4 * (3 * u * u - 2 * u * u * u), 2 * spacing(6)) << "u " << u;
  }
}

}  // namespace
}  // namespace vkinterp::test
