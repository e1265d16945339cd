// The chunk planner and packer shared by both back ends.
#include <gtest/gtest.h>

#include <bit>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "core/chunking.hpp"
#include "core/evaluator_support.hpp"
#include "support/random_batch.hpp"
#include "support/recording_sink.hpp"
#include "vkinterp/evaluator.hpp"

namespace vkinterp::test {
namespace {

using detail::chunk;
using detail::chunk_capacity;

TEST(Chunking, RunsBreakOnlyWhereSamplesPerSegmentChanges) {
  batch b = random_batch(1, {.curves = 6, .samples_per_segment = 4, .hermite_fraction = 0.5});
  b.curves[2].samples_per_segment = 9;
  b.curves[3].samples_per_segment = 9;
  b.curves[5].at = {0.5};
  const auto runs = detail::split_runs(b);
  ASSERT_EQ(runs.size(), 4u);
  EXPECT_EQ(runs[0].first_curve, 0u);
  EXPECT_EQ(runs[0].end_curve, 2u);
  EXPECT_EQ(runs[1].samples_per_segment, 9u);
  EXPECT_EQ(runs[2].first_curve, 4u);
  EXPECT_EQ(runs[2].end_curve, 5u);
  EXPECT_TRUE(runs[3].explicit_samples());
}

TEST(Chunking, ChunksCoverEverySegmentOnceInOrderWithinCapacity) {
  for (std::uint32_t seed : {2u, 3u, 4u}) {
    const batch b = random_batch(seed, {.curves = 40, .samples_per_segment = 3});
    const batch_layout layout(b);
    const auto runs = detail::split_runs(b);
    ASSERT_EQ(runs.size(), 1u);
    for (std::uint64_t segs : {1ull, 2ull, 5ull, 50ull}) {
      const chunk_capacity cap{segs, segs * 4, segs * 4, segs};
      detail::chunk_planner planner(b, layout, runs[0], cap);
      chunk c;
      std::uint64_t row = 0, segments = 0;
      std::size_t curve = 0;
      std::uint64_t segment = 0;
      while (planner.next(c)) {
        EXPECT_EQ(c.first_row, row);
        EXPECT_EQ(c.first_curve, curve);
        EXPECT_EQ(c.first_item, segment);
        EXPECT_LE(c.entries, cap.entries);
        EXPECT_LE(c.points, cap.points);
        EXPECT_LE(c.samples, cap.samples);
        EXPECT_LE(c.curves, cap.curves);
        row += c.samples;
        segments += c.entries;
        curve = c.end_item == b.curves[c.end_curve - 1].segment_count() ? c.end_curve : c.end_curve - 1;
        segment = curve == c.end_curve ? 0 : c.end_item;
      }
      EXPECT_EQ(row, layout.total_samples()) << "capacity " << segs;
      EXPECT_EQ(segments, layout.total_segments()) << "capacity " << segs;
    }
  }
}

TEST(Chunking, PackingGroupsEntriesByKernelAndAddsGhostPoints) {
  // Curve 0: cardinal, 3 points, reflected ends; curve 1: hermite, 2 points.
  batch b;
  curve c0;
  c0.components = 1;
  c0.points = {1, 2, 4};
  c0.samples_per_segment = 2;
  curve c1;
  c1.type = curve_type::hermite;
  c1.components = 1;
  c1.points = {5, 6};
  c1.tangents = {7, 8};
  c1.samples_per_segment = 2;
  b.curves = {c0, c1};
  const batch_layout layout(b);
  const auto runs = detail::split_runs(b);
  detail::chunk_planner planner(b, layout, runs[0], {100, 100, 100, 100});
  chunk c;
  ASSERT_TRUE(planner.next(c));
  std::vector<glm::uvec4> segments(c.entries);
  std::vector<glm::uvec4> curves(2 * c.curves);
  std::vector<glm::vec4> points(c.points), tangents(c.points), params(4 * c.curves);
  const detail::prepared_inputs none;
  const auto ranges = detail::pack_chunk(
      b, none, runs[0], c, {segments.data(), nullptr, curves.data(), points.data(), tangents.data(), params.data()});
  const auto cardinal = static_cast<int>(detail::kernel_id::cardinal);
  const auto hermite = static_cast<int>(detail::kernel_id::hermite);
  EXPECT_EQ(ranges.begin[cardinal], 0u);
  EXPECT_EQ(ranges.end[cardinal], 2u);
  EXPECT_EQ(ranges.begin[hermite], 2u);
  EXPECT_EQ(ranges.end[hermite], 3u);
  // (first point, first row, lc | bits, tension): curve 0's segments are the first (bit 30), then
  // the last (bit 31), reading points 0 and 1 (from its ghost) and writing rows 0 and 2; curve
  // 1's only segment is both, from point 5 (after curve 0's 5 points) and row 5.
  const std::uint32_t half = std::bit_cast<std::uint32_t>(0.5f);
  EXPECT_EQ(segments, (std::vector<glm::uvec4>{
                          {0, 0, 0x40000000u, half}, {1, 2, 0x80000000u, half}, {5, 5, 1u | 0xC0000000u, half}}));
  // Ghosts: 2*1 - 2 = 0 before, 2*4 - 2 = 6 after.
  const float expected_points[] = {0, 1, 2, 4, 6, 5, 6};
  ASSERT_EQ(points.size(), 7u);
  for (int i = 0; i < 7; ++i) EXPECT_EQ(points[i].x, expected_points[i]) << i;
  EXPECT_EQ(tangents[5].x, 7.0f);
  EXPECT_EQ(tangents[6].x, 8.0f);
  // Curve 1 starts at table entry 2, point 5, row 5 (curve 0 has 2 * 2 + 1 rows).
  EXPECT_EQ(curves[2], glm::uvec4(2, 5, 5, 0));
  EXPECT_EQ(curves[3], glm::uvec4(std::bit_cast<std::uint32_t>(0.5f), 0, 1, 0));
  EXPECT_EQ(curves[1], glm::uvec4(std::bit_cast<std::uint32_t>(0.5f), 0, 2, 0));
  EXPECT_FALSE(planner.next(c));
}

TEST(Chunking, GroupRecordsCoverWholeGroupsOfInnerSegments) {
  // Curve 0: 11 points, 10 segments, S = 2. Groups of 4 may take segments 0..8 (not the last):
  // two records (segments 0-3 and 4-7); segments 8 and 9 stay entries. Curve 1: 7 points,
  // 6 segments, given end tangents: segment 0 (start tangent) and 5 (last) stay entries, one
  // record takes 1-4.
  batch b;
  curve c0;
  c0.components = 1;
  for (int i = 0; i < 11; ++i) c0.points.push_back(static_cast<float>(i));
  c0.samples_per_segment = 2;
  curve c1 = c0;
  c1.points.resize(7);
  c1.end = end_condition::tangents;
  c1.end_tangents = {1, 1};
  c1.tension = 0.25f;
  b.curves = {c0, c1};
  const batch_layout layout(b);
  const auto runs = detail::split_runs(b);
  ASSERT_EQ(runs.size(), 1u);
  detail::chunk_planner planner(b, layout, runs[0], {100, 100, 100, 100});
  chunk c;
  ASSERT_TRUE(planner.next(c));
  std::vector<glm::uvec4> table(c.entries, glm::uvec4(~0u));
  std::vector<glm::uvec4> curves(2 * c.curves);
  std::vector<glm::vec4> points(c.points), data(c.points), params(4 * c.curves);
  const detail::prepared_inputs none;
  const auto ranges = detail::pack_chunk(
      b, none, runs[0], c, {table.data(), nullptr, curves.data(), points.data(), data.data(), params.data()}, 4);
  const auto k = static_cast<int>(detail::kernel_id::cardinal);
  EXPECT_EQ(ranges.begin[k], 0u);
  EXPECT_EQ(ranges.end[k], 4u);
  EXPECT_EQ(ranges.group_begin[k], 4u);
  EXPECT_EQ(ranges.group_end[k], 7u);
  EXPECT_TRUE(ranges.end_tangents[k]);
  // Curve 0's points are 0..12 (a ghost either side), rows 0..20; curve 1's points start at 13,
  // its rows at 21. Entries: (first point, first row, lc | bits, tension).
  const std::uint32_t half = std::bit_cast<std::uint32_t>(0.5f), quarter = std::bit_cast<std::uint32_t>(0.25f);
  const std::uint32_t last = 1u << 31, first = 1u << 30, start_tangent = 1u << 28, end_tangent = 1u << 29;
  // The table holds c.entries (16) elements; 7 are used.
  EXPECT_EQ(std::vector<glm::uvec4>(table.begin(), table.begin() + 7),
            (std::vector<glm::uvec4>{{8, 16, 0, half},
                                     {9, 18, last, half},
                                     {13, 21, 1u | first | start_tangent, quarter},
                                     {18, 31, 1u | last | end_tangent, quarter},
                                     {0, 0, 0, half},
                                     {4, 8, 0, half},
                                     {14, 23, 1u, quarter}}));
  // Without a group size the same chunk packs one entry a segment, as before.
  const auto plain = detail::pack_chunk(
      b, none, runs[0], c, {table.data(), nullptr, curves.data(), points.data(), data.data(), params.data()});
  EXPECT_EQ(plain.end[k], 16u);
  EXPECT_EQ(plain.group_begin[k], plain.group_end[k]);
}

TEST(Chunking, TheCpuReferenceGivesTheSameBitsForAnyChunkSize) {
  const batch b = random_batch(5, {.curves = 30, .samples_per_segment = 7});
  eval_options o;
  o.derivatives = 1;
  auto cpu = make_cpu_evaluator();
  const samples whole = cpu->evaluate(b, o);
  for (std::uint64_t chunk_segments : {1ull, 4ull, 33ull}) {
    o.max_chunk_segments = chunk_segments;
    recording_sink sink;
    cpu->evaluate(b, o, sink);
    ASSERT_EQ(sink.out.position.size(), whole.position.size());
    EXPECT_EQ(std::memcmp(sink.out.position.data(), whole.position.data(), whole.position.size() * 16), 0);
    EXPECT_EQ(std::memcmp(sink.out.derivative.data(), whole.derivative.data(), whole.derivative.size() * 16), 0);
    EXPECT_GT(cpu->last_stats().chunks, 1u);
  }
}

// The point copies and magnitude scans run in SIMD blocks with a scalar tail: every length from
// 0 to 41 (blocks of four points and of sixteen floats, and every remainder), for 1 to 4
// components, with the largest magnitude, a negative zero, an infinity or a NaN in each position
// in turn. The expected values are the plain definitions, one element at a time.
TEST(Chunking, PointCopiesAndScansMatchTheirDefinitionAtEveryLengthAndPosition) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> coord(-4.0f, 4.0f);
  const float specials[] = {-1e30f,
                            -0.0f,
                            std::numeric_limits<float>::infinity(),
                            -std::numeric_limits<float>::infinity(),
                            std::numeric_limits<float>::quiet_NaN(),
                            std::numeric_limits<float>::denorm_min()};
  const auto bits = [](float v) { return std::bit_cast<std::uint32_t>(v) & 0x7fffffffu; };
  for (std::uint32_t components = 1; components <= 4; ++components) {
    for (std::uint64_t count = 0; count <= 41; ++count) {
      std::vector<float> values(count * components);
      for (float& v : values) v = coord(rng);
      // No special value, then each special at each position.
      for (std::size_t at = 0; at <= values.size(); ++at) {
        for (const float special : specials) {
          std::vector<float> v = values;
          if (at < v.size()) v[at] = special;
          std::uint32_t expected = 0;
          for (const float x : v) expected = std::max(expected, bits(x));
          ASSERT_EQ(detail::max_magnitude_bits(v.data(), v.size()), expected) << count << " values, " << at;
          std::vector<glm::vec4> copied(count + 1, glm::vec4(7.0f));
          detail::copy_points(v.data(), components, count, copied.data());
          for (std::uint64_t i = 0; i < count; ++i) {
            for (std::uint32_t k = 0; k < 4; ++k) {
              const float want = k < components ? v[i * components + k] : 0.0f;
              ASSERT_EQ(std::bit_cast<std::uint32_t>(copied[i][k]), std::bit_cast<std::uint32_t>(want))
                  << components << " components, point " << i << " of " << count << ", component " << k;
            }
          }
          EXPECT_EQ(copied[count], glm::vec4(7.0f)) << "wrote past the end";
          if (at == v.size()) break;  // no special placed: once is enough
        }
      }
    }
  }
}

}  // namespace
}  // namespace vkinterp::test
