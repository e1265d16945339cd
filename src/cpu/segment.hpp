#pragma once
// CPU twin of shaders/common/chunk.glsl and shaders/common/sample.glsl: the same operations in
// the same order, in GLM's GLSL vocabulary, compiled without FMA contraction.

#include <algorithm>
#include <bit>
#include <cstdint>

#include <glm/common.hpp>
#include <glm/ext/vector_uint4.hpp>
#include <glm/vec4.hpp>

#include "core/chunking.hpp"
#include "core/natural_blocks.hpp"

// The per-sample helpers must inline into each kernel's loop, as the shader compiler inlines
// them; left to its heuristics GCC keeps some as calls, which costs the reference 4x.
#if defined(__GNUC__)
#define VKINTERP_HOT inline __attribute__((always_inline))
#else
#define VKINTERP_HOT inline
#endif

namespace vkinterp::detail::cpu {

// A packed chunk (core/chunking.hpp) as the kernels read it, and the section of the table one
// dispatch covers: the entries of one kernel.
struct chunk_view {
  const glm::uvec4* table = nullptr;
  const sample_parameter* at = nullptr;
  const glm::uvec4* curves = nullptr;
  const glm::vec4* points = nullptr;
  const glm::vec4* point_data = nullptr;
  const glm::vec4* params = nullptr;
  const float* abscissae = nullptr;
  std::uint32_t table_begin = 0;
  std::uint32_t table_count = 0;
  std::uint32_t samples_per_segment = 1;  // S; 0 in explicit mode
  int derivatives = 0;
  bool explicit_mode() const noexcept { return samples_per_segment == 0; }
};

struct chunk_output {
  glm::vec4* position = nullptr;
  glm::vec4* first = nullptr;   // d/du, when derivatives >= 1
  glm::vec4* second = nullptr;  // d2/du2, when derivatives >= 2
};

struct segment_ref {
  std::uint32_t point;
  std::uint32_t row;
  std::uint32_t curve;  // lc
  std::uint32_t flags;  // the entry's bits
  bool first;
  bool last;
  float u;
  float tension;
};

VKINTERP_HOT segment_ref locate_segment(const chunk_view& in, std::uint32_t l) {
  const std::uint32_t t = in.table_begin + l;
  const glm::uvec4 e = in.table[t];
  segment_ref s{};
  s.point = e.x;
  s.row = e.y;
  s.curve = e.z & entry_curve_mask;
  s.flags = e.z;
  s.first = (e.z & entry_first) != 0u;
  s.last = (e.z & entry_last) != 0u;
  s.tension = std::bit_cast<float>(e.w);
  s.u = in.explicit_mode() ? in.at[t].u : 0.0f;
  return s;
}

// From the curve record, for the kernels that need it.
inline float knot_exponent(const chunk_view& in, const segment_ref& s) {
  return std::bit_cast<float>(in.curves[2 * s.curve + 1].y);
}
inline std::uint32_t curve_params(const chunk_view& in, const segment_ref& s) {
  return in.curves[2 * s.curve].w;
}

VKINTERP_HOT void apply_end_tangents(const chunk_view& in, const segment_ref& s, glm::vec4& m0, glm::vec4& m1) {
  if ((s.flags & entry_start_tangent) != 0u) m0 = in.params[curve_params(in, s)];
  if ((s.flags & entry_end_tangent) != 0u) m1 = in.params[curve_params(in, s) + 1];
}

struct weights {
  glm::vec4 w, dw, ddw;
};

VKINTERP_HOT weights hermite_weights(float u, int derivatives) {
  weights r{};
  const float um1 = u - 1.0f;
  const float h01 = u * u * (3.0f - 2.0f * u);
  const float h00 = 1.0f - h01;
  const float h10 = u * um1 * um1;
  const float h11 = u * u * um1;
  r.w = glm::vec4(h00, h01, h10, h11);
  if (derivatives >= 1) {
    const float d00 = 6.0f * u * um1;
    const float d10 = um1 * (3.0f * u - 1.0f);
    const float d11 = u * (3.0f * u - 2.0f);
    r.dw = glm::vec4(d00, -d00, d10, d11);
  }
  if (derivatives >= 2) {
    const float e00 = 12.0f * u - 6.0f;
    const float e10 = 6.0f * u - 4.0f;
    const float e11 = 6.0f * u - 2.0f;
    r.ddw = glm::vec4(e00, -e00, e10, e11);
  }
  return r;
}

VKINTERP_HOT weights matrix_weights(glm::vec4 m3, glm::vec4 m2, glm::vec4 m1, glm::vec4 m0, float scale, float u,
                                    int derivatives) {
  weights r{};
  r.w = (((m3 * u + m2) * u + m1) * u + m0) * scale;
  if (derivatives >= 1) r.dw = ((3.0f * m3 * u + 2.0f * m2) * u + m1) * scale;
  if (derivatives >= 2) r.ddw = (6.0f * m3 * u + 2.0f * m2) * scale;
  return r;
}

VKINTERP_HOT glm::vec4 combine(glm::vec4 w, glm::vec4 v0, glm::vec4 v1, glm::vec4 v2, glm::vec4 v3) {
  return w.x * v0 + w.y * v1 + w.z * v2 + w.w * v3;
}

VKINTERP_HOT void store_sample(const chunk_view& in, const chunk_output& out, std::uint32_t row, const weights& wt,
                               glm::vec4 v0, glm::vec4 v1, glm::vec4 v2, glm::vec4 v3) {
  out.position[row] = combine(wt.w, v0, v1, v2, v3);
  if (in.derivatives >= 1) out.first[row] = combine(wt.dw, v0, v1, v2, v3);
  if (in.derivatives >= 2) out.second[row] = combine(wt.ddw, v0, v1, v2, v3);
}

VKINTERP_HOT float sample_u(const chunk_view& in, std::uint32_t k) {
  return static_cast<float>(k) / static_cast<float>(in.samples_per_segment);
}

// All samples of one segment (the shader splits them into blocks; the values are the same).
VKINTERP_HOT void emit_hermite(const chunk_view& in, const chunk_output& out, const segment_ref& s, glm::vec4 p0,
                               glm::vec4 p1, glm::vec4 m0, glm::vec4 m1) {
  const int d = in.derivatives;
  if (in.explicit_mode()) {
    store_sample(in, out, s.row, hermite_weights(s.u, d), p0, p1, m0, m1);
    return;
  }
  const std::uint32_t S = in.samples_per_segment;
  for (std::uint32_t k = 0; k < S; ++k)
    store_sample(in, out, s.row + k, hermite_weights(sample_u(in, k), d), p0, p1, m0, m1);
  if (s.last) store_sample(in, out, s.row + S, hermite_weights(1.0f, d), p0, p1, m0, m1);
}

// emit_hermite with each position clamped to [lo, hi] per component (shaders/common/sample.glsl).
VKINTERP_HOT void store_sample_within(const chunk_view& in, const chunk_output& out, std::uint32_t row,
                                      const weights& wt, glm::vec4 p0, glm::vec4 p1, glm::vec4 m0, glm::vec4 m1,
                                      glm::vec4 lo, glm::vec4 hi) {
  out.position[row] = glm::clamp(combine(wt.w, p0, p1, m0, m1), lo, hi);
  if (in.derivatives >= 1) out.first[row] = combine(wt.dw, p0, p1, m0, m1);
  if (in.derivatives >= 2) out.second[row] = combine(wt.ddw, p0, p1, m0, m1);
}

VKINTERP_HOT void emit_hermite_within(const chunk_view& in, const chunk_output& out, const segment_ref& s, glm::vec4 p0,
                                      glm::vec4 p1, glm::vec4 m0, glm::vec4 m1, glm::vec4 lo, glm::vec4 hi) {
  const int d = in.derivatives;
  if (in.explicit_mode()) {
    store_sample_within(in, out, s.row, hermite_weights(s.u, d), p0, p1, m0, m1, lo, hi);
    return;
  }
  const std::uint32_t S = in.samples_per_segment;
  for (std::uint32_t k = 0; k < S; ++k)
    store_sample_within(in, out, s.row + k, hermite_weights(sample_u(in, k), d), p0, p1, m0, m1, lo, hi);
  if (s.last) store_sample_within(in, out, s.row + S, hermite_weights(1.0f, d), p0, p1, m0, m1, lo, hi);
}

VKINTERP_HOT void emit_matrix(const chunk_view& in, const chunk_output& out, const segment_ref& s, glm::vec4 m3,
                              glm::vec4 m2, glm::vec4 m1, glm::vec4 m0, float scale, glm::vec4 v0, glm::vec4 v1,
                              glm::vec4 v2, glm::vec4 v3) {
  const int d = in.derivatives;
  if (in.explicit_mode()) {
    store_sample(in, out, s.row, matrix_weights(m3, m2, m1, m0, scale, s.u, d), v0, v1, v2, v3);
    return;
  }
  const std::uint32_t S = in.samples_per_segment;
  for (std::uint32_t k = 0; k < S; ++k) {
    store_sample(in, out, s.row + k, matrix_weights(m3, m2, m1, m0, scale, sample_u(in, k), d), v0, v1, v2, v3);
  }
  if (s.last) store_sample(in, out, s.row + S, matrix_weights(m3, m2, m1, m0, scale, 1.0f, d), v0, v1, v2, v3);
}

// The kernels of core/kernels.def, indexed by kernel_id: kernel `id` is the twin of its shader's
// build with its VARIANT bits, in src/cpu/<shader>.cpp.
#define VKINTERP_KERNEL(id, shader, variant, neighbours) void id(const chunk_view& in, const chunk_output& out);
#include "core/kernels.def"

using kernel_fn = void (*)(const chunk_view&, const chunk_output&);
inline constexpr kernel_fn kernels[kernel_count] = {
#define VKINTERP_KERNEL(id, shader, variant, neighbours) &id,
#include "core/kernels.def"
};

// shaders/natural.comp: the tangents of the natural spline through `points` (n of them, 4
// floats each), written to `tangents`, with `scratch` of n vec4. end_tangents is null unless
// the ends are clamped.
void natural_tangents(const glm::vec4* points, std::uint32_t n, bool closed, const glm::vec4* end_tangents,
                      glm::vec4* tangents, glm::vec4* scratch);

// The ends of a natural spline on abscissae, each its own kind (core/natural_blocks.hpp).
using natural_ends = natural_end_kinds;

// The same on abscissae `x` (n floats, a closed curve's n + 1): the slopes dy/dx of SciPy's
// CubicSpline with natural, clamped, not-a-knot or periodic ends.
void natural_slopes(const glm::vec4* points, const float* x, std::uint32_t n, bool closed, const natural_ends& ends,
                    glm::vec4* slopes, glm::vec4* scratch);

// A long curve's tangents (x null) or slopes (x as natural_slopes takes it), solved in blocks
// as the device solves them (core/natural_blocks.hpp); `ends` as natural_slopes takes them
// (uniform curves: clamped or natural).
void natural_in_blocks(const glm::vec4* points, const float* x, std::uint64_t n, bool closed, const natural_ends& ends,
                       glm::vec4* tangents);

}  // namespace vkinterp::detail::cpu
