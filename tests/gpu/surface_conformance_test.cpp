// shaders/surface.comp on the Vulkan device against its CPU twin, under validation: every family,
// open and closed directions, both ends, grids and at_uv pairs, 1 to 4 components, every
// derivative order with and without normals (a pole's too), through every output build (storage
// texel buffers, storage buffers, 64-bit words), in one chunk and in many.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>
#include <cstring>
#include <random>

#include "support/gpu_fixture.hpp"
#include "vkinterp/error.hpp"
#include "vkinterp/surface.hpp"

namespace vkinterp::test {
namespace {

class SurfaceGpu : public gpu_test {};

surface grid(surface_type type, std::uint32_t rows, std::uint32_t cols, std::uint32_t components, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> d(-1.0f, 1.0f);
  surface s;
  s.type = type;
  s.rows = rows;
  s.cols = cols;
  s.components = components;
  for (std::uint32_t r = 0; r < rows; ++r) {
    for (std::uint32_t c = 0; c < cols; ++c) {
      const float base[4] = {static_cast<float>(c), static_cast<float>(r), 0.0f, 1.0f};
      for (std::uint32_t k = 0; k < components; ++k) s.points.push_back(base[k] + 0.4f * d(rng));
    }
  }
  if (type == surface_type::hermite) {
    for (auto* field : {&s.du, &s.dv, &s.duv}) {
      for (std::size_t i = 0; i < s.points.size(); ++i) field->push_back(d(rng));
    }
  }
  return s;
}

// Every family in several shapes, `components` floats a point.
std::vector<surface> batch_of(std::uint32_t components) {
  std::vector<surface> b;
  std::uint32_t seed = 1;
  for (std::size_t t = 0; t < surface_type_count; ++t) {
    const auto type = static_cast<surface_type>(t);
    for (int closed = 0; closed < 4; ++closed) {
      if (type == surface_type::bezier && closed) continue;
      surface s = type == surface_type::bezier ? grid(type, 7, 4, components, seed++)
                                               : grid(type, 4 + closed, 5, components, seed++);
      s.closed_u = closed & 1;
      s.closed_v = closed & 2;
      s.samples_u = 3 + static_cast<std::uint32_t>(closed);
      s.samples_v = 5 - static_cast<std::uint32_t>(closed);
      if (type == surface_type::cardinal) {
        s.tension = 0.3f + 0.1f * static_cast<float>(closed);
        s.exponent_u = closed % 2 ? 0.5f : 0.0f;
        s.exponent_v = closed / 2 ? 1.0f : 0.5f;
      }
      if ((type == surface_type::bspline || type == surface_type::cardinal) && !s.closed_u && closed == 0) {
        s.end_u = end_condition::duplicate;
      }
      b.push_back(s);
    }
  }
  // Pairs, ends and corners included.
  surface pairs = grid(surface_type::natural, 5, 6, components, 99);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> su(0, pairs.patches_u()), sv(0, pairs.patches_v());
  for (int p = 0; p < 50; ++p) pairs.at_uv.insert(pairs.at_uv.end(), {su(rng), sv(rng)});
  pairs.at_uv.insert(pairs.at_uv.end(), {0, 0, double(pairs.patches_u()), double(pairs.patches_v())});
  b.push_back(pairs);
  return b;
}

// A cap whose first row is one point: the normals' fallback at the pole, and a flat patch's.
surface pole() {
  surface s;
  s.type = surface_type::bspline;
  s.rows = 4;
  s.cols = 6;
  s.closed_u = true;
  for (std::uint32_t r = 0; r < s.rows; ++r) {
    for (std::uint32_t c = 0; c < s.cols; ++c) {
      const double angle = 2 * 3.14159265358979 * c / s.cols;
      const float radius = r == 0 ? 0.0f : static_cast<float>(r);
      s.points.insert(s.points.end(), {radius * static_cast<float>(std::cos(angle)),
                                       radius * static_cast<float>(std::sin(angle)), -0.2f * radius * radius});
    }
  }
  s.end_v = end_condition::duplicate;
  return s;
}

bool bit_identical_device(const std::string& name) {
  return name.find("llvmpipe") != std::string::npos;
}

void expect_same(const std::vector<glm::vec4>& cpu, const std::vector<glm::vec4>& gpu, bool exact,
                 const std::string& what) {
  ASSERT_EQ(cpu.size(), gpu.size()) << what;
  if (exact) {
    for (std::size_t i = 0; i < cpu.size(); ++i) {
      ASSERT_EQ(std::memcmp(&cpu[i], &gpu[i], sizeof(glm::vec4)), 0)
          << what << " row " << i << ": (" << cpu[i].x << ", " << cpu[i].y << ", " << cpu[i].z << ", " << cpu[i].w
          << ") vs (" << gpu[i].x << ", " << gpu[i].y << ", " << gpu[i].z << ", " << gpu[i].w << ")";
    }
    return;
  }
  // Elsewhere: within 64 float ULPs of the row's scale (Vulkan's division and square root may
  // round within 2.5 and 3 ULP).
  for (std::size_t i = 0; i < cpu.size(); ++i) {
    const float scale = std::max({1.0f, std::abs(cpu[i].x), std::abs(cpu[i].y), std::abs(cpu[i].z)});
    for (int k = 0; k < 4; ++k) ASSERT_NEAR(cpu[i][k], gpu[i][k], 64 * 1.2e-7f * scale) << what << " row " << i;
  }
}

void expect_same(const surface_samples& cpu, const surface_samples& gpu, bool exact, const std::string& what) {
  EXPECT_EQ(cpu.first, gpu.first) << what;
  expect_same(cpu.position, gpu.position, exact, what + " position");
  expect_same(cpu.su, gpu.su, exact, what + " su");
  expect_same(cpu.sv, gpu.sv, exact, what + " sv");
  expect_same(cpu.suu, gpu.suu, exact, what + " suu");
  expect_same(cpu.suv, gpu.suv, exact, what + " suv");
  expect_same(cpu.svv, gpu.svv, exact, what + " svv");
  expect_same(cpu.normal, gpu.normal, exact, what + " normal");
}

TEST_F(SurfaceGpu, EveryFamilyMatchesTheCpuInEveryConfiguration) {
  auto cpu = make_cpu_surface_engine();
  const bool exact = bit_identical_device(ctx_->device().name);
  // Every output build the device runs, in one chunk, and the storage-buffer builds (whose results
  // are bound a chunk's range at a time) and the measured one in many.
  std::vector<std::pair<output_binding, std::uint64_t>> engines = {{output_binding::texel_buffer, 0},
                                                                   {output_binding::storage_buffer, 0},
                                                                   {output_binding::storage_buffer, 4 << 10},
                                                                   {output_binding::measured, 0},
                                                                   {output_binding::measured, 4 << 10}};
  if (detail::state_of(*ctx_).int64) {
    engines.emplace_back(output_binding::storage_buffer_64, 0);
    engines.emplace_back(output_binding::storage_buffer_64, 4 << 10);
  }
  for (const auto& [output, chunk] : engines) {
    auto gpu = make_gpu_surface_engine(ctx_, chunk, output);
    for (std::uint32_t components = 1; components <= 4; ++components) {
      if (chunk != 0 && components != 3) continue;  // the chunking does not depend on the components
      std::vector<surface> b = batch_of(components);
      if (components == 3) b.push_back(pole());
      for (int d = 0; d <= 2; ++d) {
        for (bool normals : {false, true}) {
          if (normals && components != 3) continue;
          const surface_options o{.derivatives = d, .normals = normals};
          const std::string what = fmt::format("{}: {} components, d{}{}, chunk {}", to_string(output), components, d,
                                               normals ? " normals" : "", chunk);
          expect_same(cpu->evaluate(b, o), gpu->evaluate(b, o), exact, what);
        }
      }
    }
  }
}

TEST_F(SurfaceGpu, ALargeGridInManyChunks) {
  surface s = grid(surface_type::bspline, 160, 120, 3, 5);
  s.samples_u = 6;
  s.samples_v = 5;
  const surface_options o{.derivatives = 1, .normals = true};
  const surface_samples a = make_cpu_surface_engine()->evaluate({s}, o);
  auto gpu = make_gpu_surface_engine(ctx_, 1 << 20);
  const surface_samples b = gpu->evaluate({s}, o);
  expect_same(a, b, bit_identical_device(ctx_->device().name), "160 x 120 grid");
  EXPECT_GE(b.device_seconds, 0.0);
  // Chunks change no bits: the same kernel on the same patches, in one chunk.
  const surface_samples whole = make_gpu_surface_engine(ctx_)->evaluate({s}, o);
  expect_same(whole, b, true, "one chunk and many");
}

TEST_F(SurfaceGpu, StreamedChunksAreTheRowsInOrder) {
  // Streamed from the staging buffers a chunk at a time: the rows the in-memory evaluation (which
  // writes them in place where the device imports host memory) gives.
  std::vector<surface> b = {grid(surface_type::bspline, 60, 50, 3, 7), grid(surface_type::natural, 5, 6, 3, 8)};
  b[1].at_uv = {0.5, 0.5, 4.9, 3.1, 0, 0};
  const surface_options o{.derivatives = 1, .normals = true};
  auto gpu = make_gpu_surface_engine(ctx_, 64 << 10);
  const surface_samples whole = gpu->evaluate(b, o);
  struct collecting final : surface_sink {
    surface_samples out;
    std::uint64_t next = 0, calls = 0;
    void consume(std::uint64_t first_row, std::uint64_t count, const surface_columns& c) override {
      EXPECT_EQ(first_row, next);
      next = first_row + count;
      ++calls;
      EXPECT_EQ(c.suu, nullptr);
      out.position.insert(out.position.end(), c.position, c.position + count);
      out.su.insert(out.su.end(), c.su, c.su + count);
      out.sv.insert(out.sv.end(), c.sv, c.sv + count);
      out.normal.insert(out.normal.end(), c.normal, c.normal + count);
    }
  } sink;
  const surface_stats stats = gpu->evaluate(b, o, sink);
  EXPECT_EQ(stats.first, whole.first);
  EXPECT_GT(sink.calls, 2u);
  sink.out.first = whole.first;
  expect_same(whole, sink.out, true, "streamed and in memory");
}

TEST_F(SurfaceGpu, BadInputIsRefusedAsOnTheCpu) {
  surface s = grid(surface_type::bezier, 5, 4, 3, 1);
  try {
    (void)make_gpu_surface_engine(ctx_)->evaluate({s});
    ADD_FAILURE() << "a 5-row bezier grid";
  } catch (const input_error& e) {
    EXPECT_NE(std::string(e.what()).find("surface 0: 5 rows: an open bezier surface needs 3m + 1"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace vkinterp::test
