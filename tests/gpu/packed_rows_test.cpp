// Packed rows (row_format): on every output path, in one chunk or many, into the sink's own
// arrays or through the engine's buffers, each row is the first `components` floats of the vec4
// row the same kernels write, bit for bit, and nothing is written past the last row.
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "gpu/context_state.hpp"
#include "support/gpu_fixture.hpp"
#include "support/random_batch.hpp"
#include "support/sanitizers.hpp"
#include "vkinterp/error.hpp"

namespace vkinterp::test {
namespace {

class PackedRows : public gpu_test {};

constexpr float unwritten = -7.25f;
constexpr std::uint64_t guard = 16;  // floats after the last row that must stay unwritten

// Keeps packed rows in arrays of its own (offered to the back end or filled from consume()),
// checking the streaming contract.
class packed_sink final : public sample_sink {
 public:
  packed_sink(std::uint32_t components, std::uint64_t rows, int derivatives, bool offer)
      : components_(components), rows_(rows), derivatives_(derivatives), offer_(offer) {
    for (int k = 0; k <= derivatives_; ++k) arrays[k].assign(rows * components + guard, unwritten);
  }
  row_format format() const override { return {components_}; }
  sample_destination destination(std::uint64_t n) override {
    sample_destination d;
    EXPECT_EQ(n, rows_);
    if (!offer_) return d;
    for (int k = 0; k <= derivatives_; ++k) d.packed[k] = arrays[k].data();
    return d;
  }
  void consume(std::uint64_t first_row, std::uint64_t count, const sample_columns& c) override {
    EXPECT_EQ(first_row, next_) << "rows must arrive in order, without gaps";
    EXPECT_EQ(c.position, nullptr);
    for (int k = 0; k < 3; ++k) {
      if (k > derivatives_) {
        EXPECT_EQ(c.packed[k], nullptr);
        continue;
      }
      ASSERT_NE(c.packed[k], nullptr) << "column " << k;
      float* to = arrays[k].data() + first_row * components_;
      if (c.packed[k] != to) std::memcpy(to, c.packed[k], count * components_ * sizeof(float));
    }
    next_ += count;
    ++calls;
  }
  std::vector<float> arrays[3];
  std::size_t calls = 0;

 private:
  std::uint32_t components_;
  std::uint64_t rows_;
  int derivatives_;
  bool offer_;
  std::uint64_t next_ = 0;
};

// The rows against the CPU reference's vec4 rows: the first `components` floats of each, then
// the guard.
void expect_packed(const samples& expected, const packed_sink& sink, std::uint32_t components, int derivatives,
                   const std::string& what) {
  const std::vector<glm::vec4>* columns[] = {&expected.position, &expected.derivative, &expected.second};
  for (int k = 0; k <= derivatives; ++k) {
    const std::vector<glm::vec4>& rows = *columns[k];
    const std::vector<float>& got = sink.arrays[k];
    ASSERT_EQ(got.size(), rows.size() * components + guard);
    std::uint64_t differing = 0, first = 0;
    for (std::uint64_t r = 0; r < rows.size(); ++r) {
      if (std::memcmp(&rows[r], got.data() + r * components, components * sizeof(float)) != 0 && !differing++) {
        first = r;
      }
    }
    EXPECT_EQ(differing, 0u) << what << ", column " << k << ": first differing row " << first;
    for (std::uint64_t i = rows.size() * components; i < got.size(); ++i) {
      ASSERT_EQ(got[i], unwritten) << what << ", column " << k << ": float " << i << " past the rows was written";
    }
  }
}

TEST_F(PackedRows, EqualTheVec4RowsOnEveryPath) {
  const auto cpu = make_cpu_evaluator();
  for (const output_binding path :
       {output_binding::texel_buffer, output_binding::storage_buffer, output_binding::storage_buffer_64}) {
    if (path == output_binding::storage_buffer_64 && !detail::state_of(*ctx_).int64) continue;
    auto e = gpu(path);
    // The kernels of packed rows are the 64-bit storage build where the device has 64-bit
    // integers, else the storage build, whatever the engine's path; the texel path packs its own
    // rows on the host. Their vec4 rows are the expected bits (the builds may differ in the sign
    // of a zero, which the conformance tests' comparison by value allows).
    const bool int64 = detail::state_of(*ctx_).int64;
    const output_binding build = int64 ? output_binding::storage_buffer_64 : output_binding::storage_buffer;
    auto other = path == output_binding::texel_buffer || path == build ? nullptr : gpu(build);
    gpu_evaluator& packer = other ? *other : *e;
    // Every count on the path whose build writes packed rows; 3 on the others (the texel path
    // packs on the host, as the CPU reference does for every count below).
    for (const std::uint32_t components : {4u, 3u, 2u, 1u}) {
      if (path != build && components != 3) continue;
      // Curves of every family with at most `components` components, some closed, some sampled
      // at explicit parameters, some at abscissae.
      const batch b =
          random_batch(900 + components,
                       {.curves = 24,
                        .max_components = components,
                        .types = {curve_type::cardinal, curve_type::hermite, curve_type::bspline, curve_type::natural,
                                  curve_type::kochanek_bartels, curve_type::monotone, curve_type::linear},
                        .closed_fraction = 0.2,
                        .at_fraction = 0.2,
                        .exponents = true,
                        .abscissa_fraction = 0.2,
                        .at_x_fraction = 0.1});
      for (const int d : {0, 1, 2}) {
        // Compiling pipelines is most of the time: every order for 3 components on the packed
        // build's path; else d2/du2, which writes all three outputs.
        if (d != 2 && (components != 3 || path != build)) continue;
        eval_options o;
        o.derivatives = d;
        // The vec4 rows of the same kernels (the conformance tests hold them to the CPU reference).
        const samples expected = packer.evaluate(b, o);
        const samples reference_rows = cpu->evaluate(b, o);
        for (const std::uint64_t chunk : {0ull, 7ull}) {
          for (const bool offer : {false, true}) {
            if (reduced_sweeps && offer != (chunk == 0)) continue;  // offered arrays whole, engine buffers chunked
            o.max_chunk_segments = chunk;
            const std::string what =
                fmt::format("path {}, {} components, derivatives {}, chunks of {}, {}", static_cast<int>(path),
                            components, d, chunk, offer ? "offered arrays" : "engine buffers");
            packed_sink sink(components, expected.position.size(), d, offer);
            e->evaluate(b, o, sink);
            EXPECT_GE(sink.calls, 1u) << what;
            expect_packed(expected, sink, components, d, what);
            // The CPU reference packs the same rows.
            packed_sink reference(components, expected.position.size(), d, offer);
            cpu->evaluate(b, o, reference);
            expect_packed(reference_rows, reference, components, d, what + ", cpu reference");
          }
        }
      }
    }
  }
}

TEST_F(PackedRows, ACurveWithMoreComponentsThanARowIsRefusedByName) {
  batch b = random_batch(902, {.curves = 3, .min_components = 2, .max_components = 2, .types = {curve_type::cardinal}});
  curve& c = b.curves[2];
  const std::uint64_t n = c.point_count();
  c.points.own().resize(n * 3);
  c.components = 3;
  for (const bool on_gpu : {false, true}) {
    std::unique_ptr<evaluator> e = on_gpu ? std::unique_ptr<evaluator>(gpu()) : make_cpu_evaluator();
    packed_sink sink(2, batch_layout(b).total_samples(), 0, true);
    try {
      e->evaluate(b, {}, sink);
      ADD_FAILURE() << "accepted";
    } catch (const input_error& err) {
      EXPECT_STREQ(err.what(), "curve 2 has 3 components, more than the 2 of each row the output takes");
    }
    EXPECT_EQ(sink.calls, 0u);
    EXPECT_EQ(sink.arrays[0].front(), unwritten);
  }
}

}  // namespace
}  // namespace vkinterp::test
