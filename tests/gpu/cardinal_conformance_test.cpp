// shaders/cardinal.comp on the Vulkan device against its CPU twin (within gpu_ulp_budget,
// bit-identical fraction reported) and against the formula of Ogniewski's lecture on
// interpolation splines in double precision.
#include <gtest/gtest.h>

#include <cstdio>

#include "support/check.hpp"
#include "support/gpu_fixture.hpp"
#include "support/random_batch.hpp"
#include "vkinterp/agreement.hpp"

namespace vkinterp::test {
namespace {

class CardinalGpu : public gpu_test {};

void expect_conformance(const batch& b, evaluator& gpu, const eval_options& o, const char* what) {
  const samples cpu = make_cpu_evaluator()->evaluate(b, o);
  const samples dev = gpu.evaluate(b, o);
  const agreement a = compare(b, cpu, dev);
  EXPECT_LE(a.max_ulps, gpu_ulp_budget) << what << ": worst row " << a.worst_row;
  const deviation d = deviation_from_reference(b, dev, o.derivatives >= 1);
  EXPECT_LE(d.position_ulps, position_budget) << what;
  EXPECT_LE(d.derivative_ulps, derivative_budget) << what;
  std::printf("  %s: %llu values, max %.2f ULP vs CPU, %.4f%% bit-identical; vs double %.2f / %.2f ULP\n", what,
              static_cast<unsigned long long>(a.values), a.max_ulps, 100 * a.bit_identical_fraction(), d.position_ulps,
              d.derivative_ulps);
  ::testing::Test::RecordProperty(std::string(what) + "_bit_identical", std::to_string(a.bit_identical_fraction()));
}

TEST_F(CardinalGpu, AgreesWithTheCpuReferenceOnRandomBatches) {
  auto e = gpu();
  for (std::uint32_t seed : {101u, 102u, 103u}) {
    const batch b = random_batch(seed, {.curves = 80, .hermite_fraction = 0});
    for (int derivatives : {0, 1}) {
      eval_options o;
      o.derivatives = derivatives;
      expect_conformance(b, *e, o, derivatives ? "with d/du" : "positions");
    }
  }
}

TEST_F(CardinalGpu, AgreesWhenBatchesAreLargerThanTheChunk) {
  auto e = gpu();
  const batch b = random_batch(104, {.curves = 60, .max_points = 200, .samples_per_segment = 8, .hermite_fraction = 0});
  for (std::uint64_t chunk : {1ull, 7ull, 1000ull}) {
    eval_options o;
    o.derivatives = 1;
    o.max_chunk_segments = chunk;
    expect_conformance(b, *e, o, "chunked");
    EXPECT_GT(e->last_stats().chunks, 1u) << "chunk " << chunk;
  }
}

TEST_F(CardinalGpu, PassesThroughEveryControlPointExactly) {
  const batch b = random_batch(105, {.curves = 40, .hermite_fraction = 0});
  const samples s = gpu()->evaluate(b);
  std::uint64_t row = 0;
  for (const curve& c : b.curves) {
    for (std::uint64_t j = 0; j < c.point_count(); ++j) {
      for (std::uint32_t k = 0; k < c.components; ++k) {
        ASSERT_EQ(s.position[row + j * c.samples_per_segment][k], c.points[j * c.components + k]);
      }
    }
    row += c.sample_count();
  }
}

TEST_F(CardinalGpu, SamplesPerSegmentBeyondOneBlock) {
  // S above the 16 samples one invocation writes: partial blocks and many blocks per segment.
  auto e = gpu();
  for (std::uint32_t S : {17u, 33u, 1000u, max_samples_per_segment}) {
    const batch b = random_batch(106, {.curves = 3, .max_points = 5, .samples_per_segment = S, .hermite_fraction = 0});
    eval_options o;
    o.derivatives = 1;
    expect_conformance(b, *e, o, "large S");
  }
}

}  // namespace
}  // namespace vkinterp::test
