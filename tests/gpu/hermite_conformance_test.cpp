// shaders/hermite.comp on the Vulkan device against its CPU twin and the power-basis Hermite
// form in double precision.
#include <gtest/gtest.h>

#include "support/check.hpp"
#include "support/gpu_fixture.hpp"
#include "support/random_batch.hpp"
#include "vkinterp/agreement.hpp"

namespace vkinterp::test {
namespace {

class HermiteGpu : public gpu_test {};

TEST_F(HermiteGpu, AgreesWithTheCpuReferenceAndTheDoubleReference) {
  auto e = gpu();
  for (std::uint32_t seed : {201u, 202u}) {
    const batch b = random_batch(seed, {.curves = 80, .hermite_fraction = 1});
    for (std::uint64_t chunk : {0ull, 5ull}) {
      eval_options o;
      o.derivatives = 1;
      o.max_chunk_segments = chunk;
      const samples cpu = make_cpu_evaluator()->evaluate(b, o);
      const samples dev = e->evaluate(b, o);
      const agreement a = compare(b, cpu, dev);
      EXPECT_LE(a.max_ulps, gpu_ulp_budget) << "seed " << seed << " chunk " << chunk;
      const deviation d = deviation_from_reference(b, dev, true);
      EXPECT_LE(d.position_ulps, position_budget);
      EXPECT_LE(d.derivative_ulps, derivative_budget);
    }
  }
}

TEST_F(HermiteGpu, HitsTheGivenPointsAndTangentsExactly) {
  const batch b = random_batch(203, {.curves = 30, .hermite_fraction = 1});
  eval_options o;
  o.derivatives = 1;
  const samples s = gpu()->evaluate(b, o);
  std::uint64_t row = 0;
  for (const curve& c : b.curves) {
    for (std::uint64_t j = 0; j < c.point_count(); ++j) {
      const std::uint64_t r = row + j * c.samples_per_segment;
      for (std::uint32_t k = 0; k < c.components; ++k) {
        ASSERT_EQ(s.position[r][k], c.points[j * c.components + k]);
        ASSERT_EQ(s.derivative[r][k], c.tangents[j * c.components + k]);
      }
    }
    row += c.sample_count();
  }
}

// For S <= 16 the kernels sample at the host's correctly rounded u = k / S, whatever the
// device's division gives: a segment from 0 to 1 with zero tangents is h01(u) = u^2 (3 - 2u),
// rounded in the kernels' order, bit for bit at every sample (one ULP of u off changes it).
TEST_F(HermiteGpu, SamplesAtTheCorrectlyRoundedParametersForUpToSixteenSamples) {
  batch b;
  for (std::uint32_t S = 1; S <= 16; ++S) {
    curve c;
    c.type = curve_type::hermite;
    c.components = 1;
    c.samples_per_segment = S;
    c.points = {0.0f, 1.0f};
    c.tangents = {0.0f, 0.0f};
    b.curves.push_back(c);
  }
  const samples got = gpu()->evaluate(b);
  std::uint64_t row = 0;
  for (std::uint32_t S = 1; S <= 16; ++S) {
    for (std::uint32_t k = 0; k < S; ++k) {
      volatile float u = static_cast<float>(k) / static_cast<float>(S);
      volatile float uu = u * u, three_minus = 3.0f - 2.0f * u;
      const float h01 = uu * three_minus;
      EXPECT_EQ(got.position[row + k].x, h01) << "S " << S << ", k " << k;
    }
    EXPECT_EQ(got.position[row + S].x, 1.0f) << "S " << S;
    row += S + 1;
  }
}

TEST_F(HermiteGpu, MixedBatchesOfBothTypesAgree) {
  // Cardinal and Hermite curves interleaved in one chunk: one dispatch per type.
  auto e = gpu();
  const batch b = random_batch(204, {.curves = 120, .samples_per_segment = 6, .hermite_fraction = 0.5});
  eval_options o;
  o.derivatives = 1;
  const samples cpu = make_cpu_evaluator()->evaluate(b, o);
  const samples dev = e->evaluate(b, o);
  EXPECT_LE(compare(b, cpu, dev).max_ulps, gpu_ulp_budget);
  EXPECT_EQ(e->last_stats().chunks, 1u);
}

}  // namespace
}  // namespace vkinterp::test
