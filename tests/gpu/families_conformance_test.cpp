// Every family's shader on the Vulkan device against its CPU twin (within gpu_ulp_budget, the
// bit-identical fraction reported) and against the double-precision reference, in every
// sampling mode, with chunking; the natural-spline solve and arc length on the device. The
// agreement test runs each family through every output path (storage texel buffers, storage
// buffers, storage buffers in 64-bit words).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>
#include <random>
#include <string>
#include <tuple>

#include "core/natural_blocks.hpp"
#include "gpu/context_state.hpp"
#include "support/family_checks.hpp"
#include "support/gpu_fixture.hpp"
#include "support/recording_sink.hpp"
#include "vkinterp/agreement.hpp"

namespace vkinterp::test {
namespace {

class FamilyGpu : public gpu_test, public ::testing::WithParamInterface<std::tuple<curve_type, output_binding>> {};

TEST_P(FamilyGpu, AgreesWithTheCpuReferenceAndTheDoubleReference) {
  const curve_type type = std::get<0>(GetParam());
  if (std::get<1>(GetParam()) == output_binding::storage_buffer_64 && !detail::state_of(*ctx_).int64) {
    GTEST_SKIP() << "the device has no shaderInt64";
  }
  auto e = gpu(std::get<1>(GetParam()));
  ASSERT_EQ(e->output(), std::get<1>(GetParam()));
  auto cpu = make_cpu_evaluator();
  for (std::uint32_t seed : {1u, 2u}) {
    batch_shape shape = every_family(40, true);
    shape.types = {type};
    const batch b = random_batch(500 + seed * 10 + static_cast<std::uint32_t>(type), shape);
    for (std::uint64_t chunk : {0ull, 3ull}) {
      eval_options o;
      o.derivatives = 2;
      o.max_chunk_segments = chunk;
      const samples c = cpu->evaluate(b, o);
      const samples g = e->evaluate(b, o);
      const agreement a = compare(b, c, g);
      EXPECT_LE(a.max_ulps, gpu_ulp_budget) << "seed " << seed << " chunk " << chunk << " row " << a.worst_row;
      const deviation d = deviation_from_reference(b, g, true);
      EXPECT_TRUE(d.within_budget()) << d.position_ulps << " " << d.derivative_ulps << " " << d.second_ulps;
      std::printf("  %s: %llu values, max %.2f ULP vs CPU, %.4f%% bit-identical\n",
                  std::string(to_string(type)).c_str(), static_cast<unsigned long long>(a.values), a.max_ulps,
                  100 * a.bit_identical_fraction());
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Every, FamilyGpu,
                         ::testing::Combine(::testing::ValuesIn(all_families()),
                                            ::testing::Values(output_binding::texel_buffer,
                                                              output_binding::storage_buffer,
                                                              output_binding::storage_buffer_64)),
                         [](const auto& param_info) {
                           std::string name(to_string(std::get<0>(param_info.param)));
                           std::replace(name.begin(), name.end(), '-', '_');
                           return name + "_" + to_string(std::get<1>(param_info.param));
                         });

class MixedGpu : public gpu_test {};

TEST_F(MixedGpu, EveryFamilyInOneBatchThroughTinyChunksAndBudgets) {
  auto e = gpu();
  batch b = random_batch(600, every_family(120, true));
  eval_options o;
  o.derivatives = 2;
  const samples c = make_cpu_evaluator()->evaluate(b, o);
  for (std::uint64_t budget : {0ull, 64ull << 10}) {
    o.memory_budget = budget;
    const samples g = e->evaluate(b, o);
    EXPECT_LE(compare(b, c, g).max_ulps, gpu_ulp_budget) << "budget " << budget;
    if (budget) {
      EXPECT_GT(e->last_stats().chunks, 10u);
    }
  }
}

TEST_F(MixedGpu, CoincidentPointsGiveTheCpuResultsOnTheDevice) {
  batch_shape shape = every_family(60);
  shape.at_fraction = 0;
  batch b = random_batch(601, shape);
  for (curve& c : b.curves) {
    for (std::size_t i = c.components; i < c.points.size(); ++i) {
      if ((i / c.components) % 2) c.points.own()[i] = c.points[i - c.components];
    }
  }
  eval_options o;
  o.derivatives = 2;
  const samples c = make_cpu_evaluator()->evaluate(b, o), g = gpu()->evaluate(b, o);
  EXPECT_LE(compare(b, c, g).max_ulps, gpu_ulp_budget);
}

TEST_F(MixedGpu, ArcLengthsAndEqualSpacingMatchTheCpu) {
  batch_shape shape = every_family(30);
  shape.at_fraction = 0;
  shape.max_points = 16;
  batch b = random_batch(602, shape);
  auto e = gpu();
  auto cpu = make_cpu_evaluator();
  const auto lg = e->arc_lengths(b), lc = cpu->arc_lengths(b);
  // Each length is within its own error bound of the true one, so the two are within the sum of
  // the bounds of each other (on lavapipe they are equal).
  for (std::size_t i = 0; i < b.curves.size(); ++i) {
    EXPECT_NEAR(lg[i].length, lc[i].length, lc[i].error_bound + lg[i].error_bound) << "curve " << i;
  }
  for (curve& c : b.curves) c.arc_length_samples = 25;
  // Each engine inverts its own length table, so where a device rounds the lengths differently
  // the parameters may differ slightly: within 16 ULPs of u = 1 of each other, and the rows at
  // the GPU's parameters must be what the CPU gives at them (on lavapipe both are the same bits).
  recording_sink on_gpu, on_cpu;
  e->evaluate(b, {}, on_gpu);
  cpu->evaluate(b, {}, on_cpu);
  ASSERT_EQ(on_gpu.parameters.size(), on_cpu.parameters.size());
  batch at_gpu = b;
  std::size_t row = 0;
  for (curve& c : at_gpu.curves) {
    c.arc_length_samples = 0;
    for (std::uint32_t k = 0; k < 25; ++k, ++row) {
      const sample_parameter g = on_gpu.parameters[row], p = on_cpu.parameters[row];
      const double sg = g.segment + static_cast<double>(g.u), sc = p.segment + static_cast<double>(p.u);
      EXPECT_NEAR(sg, sc, 16 * 0x1p-23) << "row " << row;
      c.at.push_back(sg);
    }
  }
  EXPECT_LE(compare(at_gpu, cpu->evaluate(at_gpu), on_gpu.out).max_ulps, gpu_ulp_budget);
}

// Curves long enough for group records (whole work groups of one curve's segments, one table
// record each) next to lengths around the group boundaries, about 19,000 segments: records are
// packed for chunks of 16384 segments and more. Work groups have at most 64 invocations, so
// chunks of 63 segments never hold a group: they take the one-entry-a-segment path that the
// tests above cover. Both must give the same bits, and agree with the CPU reference.
TEST_F(MixedGpu, GroupRecordsGiveTheBitsOfOneEntryPerSegment) {
  auto e = gpu();
  auto cpu = make_cpu_evaluator();
  for (std::uint32_t S : {1u, 8u, 16u}) {
    batch_shape shape = every_family(0);
    shape.at_fraction = 0;
    shape.samples_per_segment = S;
    shape.end_tangent_fraction = 0.5;
    batch b;
    std::uint32_t seed = 700 + S;
    for (int points : {2, 3, 63, 64, 65, 66, 67, 129, 130, 131, 200, 300}) {
      shape.curves = 16;
      shape.min_points = shape.max_points = points;
      for (curve& c : random_batch(seed++, shape).curves) b.curves.push_back(std::move(c));
    }
    eval_options o;
    o.derivatives = 2;
    const samples grouped = e->evaluate(b, o);
    o.max_chunk_segments = 63;
    const samples single = e->evaluate(b, o);
    ASSERT_EQ(grouped.position.size(), single.position.size());
    EXPECT_EQ(std::memcmp(grouped.position.data(), single.position.data(), grouped.position.size() * 16), 0) << S;
    EXPECT_EQ(std::memcmp(grouped.derivative.data(), single.derivative.data(), grouped.derivative.size() * 16), 0) << S;
    EXPECT_EQ(std::memcmp(grouped.second.data(), single.second.data(), grouped.second.size() * 16), 0) << S;
    o.max_chunk_segments = 0;
    EXPECT_LE(compare(b, cpu->evaluate(b, o), grouped).max_ulps, gpu_ulp_budget) << S;
    if (S == 8) {
      // Positions only: the records' build the benchmarks run, a pipeline of its own.
      o.derivatives = 0;
      const samples grouped0 = e->evaluate(b, o);
      ASSERT_EQ(grouped0.position.size(), grouped.position.size());
      EXPECT_EQ(std::memcmp(grouped0.position.data(), single.position.data(), grouped0.position.size() * 16), 0);
    }
  }
}

// The monotone bound holds on the device with no tolerance, whatever its rounding: in entries,
// in group records (curves long enough for them), for explicit samples, and on a plateau, which
// gives its value exactly.
TEST_F(MixedGpu, MonotoneCurvesNeverLeaveTheirSegmentsRange) {
  auto e = gpu();
  batch_shape shape = every_family(80);
  shape.types = {curve_type::monotone};
  shape.end_tangent_fraction = 0;
  shape.at_fraction = 0.3;
  shape.min_points = 2;
  shape.max_points = 800;  // about 32,000 segments: chunks large enough for group records
  batch b = random_batch(731, shape);
  curve hold;
  hold.type = curve_type::monotone;
  hold.components = 1;
  hold.points = {13002.2724609375f, 13102.2724609375f, 13102.2724609375f, 13202.2724609375f};
  hold.samples_per_segment = 7;
  b.curves.push_back(hold);
  for (const int d : {0, 1}) {
    eval_options o;
    o.derivatives = d;
    const samples s = e->evaluate(b, o);
    expect_within_segment_ranges(b, s, "derivatives " + std::to_string(d));
    const std::uint64_t first = s.position.size() - hold.sample_count();
    for (std::uint64_t q = 7; q <= 14; ++q) EXPECT_EQ(s.position[first + q].x, 13102.2724609375f) << q;
  }
}

TEST_F(MixedGpu, NaturalSplinesSolveInGroupsWhenTheBudgetIsSmall) {
  batch_shape shape;
  shape.curves = 40;
  shape.min_points = 50;
  shape.max_points = 400;
  shape.types = {curve_type::natural};
  shape.closed_fraction = 0.3;
  const batch b = random_batch(603, shape);
  eval_options o;
  o.derivatives = 1;
  o.memory_budget = 64 << 10;
  const samples c = make_cpu_evaluator()->evaluate(b, o), g = gpu()->evaluate(b, o);
  EXPECT_LE(compare(b, c, g).max_ulps, gpu_ulp_budget);
}

// Long natural curves, solved in blocks (core/natural_blocks.hpp): every kind of end, uniform and
// on abscissae, through every output path, in one range and in many (a small budget), against
// the CPU reference, which solves the same blocks.
TEST_F(MixedGpu, LongNaturalCurvesSolveInBlocksInAnyNumberOfRanges) {
  std::mt19937 rng(604);
  std::uniform_real_distribution<double> width(0.1, 2.0);
  std::normal_distribution<float> step(0.0f, 1.0f);
  batch b;
  for (int kind = 0; kind < 7; ++kind) {
    curve c;
    c.type = curve_type::natural;
    c.components = 2;
    c.samples_per_segment = 2;
    const std::uint64_t n = detail::natural_block_min_points + 4321 * static_cast<std::uint64_t>(kind);
    float p[2] = {0.0f, 0.0f};
    for (std::uint64_t i = 0; i < n; ++i) {
      for (float& v : p) c.points.push_back(v += step(rng));
    }
    c.closed = kind == 2 || kind == 6;
    if (kind == 1) {
      c.end = end_condition::tangents;
      c.end_tangents = {1.5f, -2.0f, 0.25f, 3.0f};
    }
    if (kind >= 3) {  // on uneven abscissae: natural, not-a-knot, clamped then natural, periodic
      std::vector<double> x{-40.0};
      for (std::uint64_t i = 1; i < n; ++i) x.push_back(x.back() + width(rng));
      if (c.closed) c.period = x.back() + width(rng) - x.front();
      c.x = std::move(x);
      if (kind == 4) c.end = end_condition::not_a_knot;
      if (kind == 5) {
        c.end = end_condition::tangents;
        c.end_last = end_condition::natural;
        c.end_tangents = {0.5f, -1.0f, 0.0f, 0.0f};
        c.end_second = {0.0f, 0.0f, 2.0f, -3.0f};
      }
    }
    b.curves.push_back(std::move(c));
  }
  eval_options o;
  o.derivatives = 1;
  const samples c = make_cpu_evaluator()->evaluate(b, o);
  for (const output_binding path :
       {output_binding::texel_buffer, output_binding::storage_buffer, output_binding::storage_buffer_64}) {
    if (path == output_binding::storage_buffer_64 && !detail::state_of(*ctx_).int64) continue;
    auto e = gpu(path);
    for (const std::uint64_t budget : {0ull, 1ull << 20}) {
      o.memory_budget = budget;
      const samples g = e->evaluate(b, o);
      const agreement a = compare(b, c, g);
      EXPECT_LE(a.max_ulps, gpu_ulp_budget) << to_string(path) << " budget " << budget << " row " << a.worst_row;
      if (detail::state_of(*ctx_).info.type == VK_PHYSICAL_DEVICE_TYPE_CPU) {  // lavapipe: the same operations
        EXPECT_EQ(a.bit_identical_fraction(), 1.0) << to_string(path) << " budget " << budget;
      }
      std::printf("  %s, budget %llu: max %.2f ULP vs CPU, %.4f%% bit-identical\n", to_string(path),
                  static_cast<unsigned long long>(budget), a.max_ulps, 100 * a.bit_identical_fraction());
    }
  }
  // A budget too small for one block's window is refused by name, before any row is written.
  o.memory_budget = 16 << 10;
  try {
    gpu()->evaluate(b, o);
    ADD_FAILURE() << "a budget below one block was accepted";
  } catch (const input_error& err) {
    EXPECT_NE(std::string(err.what()).find("curve 0: a block of its natural-spline solve"), std::string::npos)
        << err.what();
  }
}

}  // namespace
}  // namespace vkinterp::test
