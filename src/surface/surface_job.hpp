#pragma once
// A batch of surfaces resolved for the kernels, shared by both back ends: every patch in
// bicubic Hermite form, computed from the family's control grid in double precision and
// rounded once (docs/MATH.md section 15).

#include <cstdint>
#include <functional>
#include <vector>

#include <glm/ext/vector_uint4.hpp>
#include <glm/vec4.hpp>

#include "vkinterp/surface.hpp"

namespace vkinterp::detail {

// Vectors of a patch's geometry: G[b][a], b over (v0, v1, dv0, dv1) and a over (u0, u1, du0,
// du1) of its corners, so that S(u, v) = sum_b hv_b(v) sum_a hu_a(u) G[b][a] with the Hermite
// basis h = (h00, h01, h10, h11). Patch (i, j) of a surface starts at (i * pu + j) * 16.
inline constexpr std::uint32_t patch_vectors = 16;

struct resolved_surface {
  std::uint32_t pu = 0, pv = 0;  // patches along u and v
  std::uint32_t su = 0, sv = 0;  // samples a patch side (grid); 0 for at_uv
  std::uint64_t rows = 0, cols = 0;
  // Writes the geometry of patch rows [first, first + count) (count * pu * patch_vectors vectors,
  // the components past the surface's 0) into `out`; any threads may call it at once. The back
  // ends make the patch rows they need as they go, so that a surface's patches (256 MB for a
  // 1000 x 1000 grid) are never held whole.
  std::function<void(std::uint32_t first, std::uint32_t count, glm::vec4* out)> patch_rows;
  // at_uv pairs, which may read any patch: every patch, made once (pu * pv * patch_vectors).
  std::vector<glm::vec4> geometry;
  // Grid: u = k / su for k in [0, su] then v = k / sv for k in [0, sv], correctly rounded.
  std::vector<float> parameters;
  // at_uv: per pair (patch column j, patch row i, bits of u, bits of v).
  std::vector<glm::uvec4> pairs;
};

struct surface_job {
  const std::vector<surface>* surfaces = nullptr;
  surface_options options;
  std::vector<resolved_surface> resolved;
  std::vector<std::uint64_t> first;  // first output row of each surface, then the total
};

// Sizes `out`'s arrays to `rows` each, those the options ask for, the others to none.
void size_results(surface_samples& out, std::uint64_t rows, const surface_options& options);

// Validates every surface (input_error naming it) and resolves the batch.
surface_job make_surface_job(const std::vector<surface>& surfaces, const surface_options& options);

}  // namespace vkinterp::detail
