#version 450
// Tensor-product bicubic surfaces (docs/SURFACES.md, docs/MATH.md section 15). On a grid, one
// invocation takes one patch's samples along one row of the grid: it reads the patch's 16
// Hermite-form vectors once, sums them with the Hermite basis along v, then each sample sums those
// four along u. At at_uv pairs, one invocation per pair does the same. Every family comes in that
// form from the host (src/surface/surface.cpp). Inputs are read through uniform texel buffers and
// results written through storage texel buffers: on lavapipe, storage-buffer loads cost several
// times more. CPU twin: src/cpu/surface.cpp.
#extension GL_GOOGLE_include_directive : require
#ifdef VKINTERP_STORE_64
#extension GL_ARB_gpu_shader_int64 : require
#endif
#include "common/wire.h"
layout(local_size_x_id = VKI_CONSTANT_LOCAL_SIZE) in;
layout(constant_id = VKI_SURFACE_CONSTANT_DERIVATIVES) const uint OUTPUT_DERIVATIVES = 0u;
layout(constant_id = VKI_SURFACE_CONSTANT_NORMALS) const uint NORMALS = 0u;
// The orders the weights carry: normals need the first.
const uint DERIVATIVES = (NORMALS != 0u && OUTPUT_DERIVATIVES == 0u) ? 1u : OUTPUT_DERIVATIVES;

layout(set = 0, binding = VKI_SURFACE_BINDING_PIECES) uniform usamplerBuffer pieces;
layout(set = 0, binding = VKI_SURFACE_BINDING_GEOMETRY) uniform samplerBuffer geometry;
layout(set = 0, binding = VKI_SURFACE_BINDING_PARAMETERS) uniform samplerBuffer parameters;
layout(set = 0, binding = VKI_SURFACE_BINDING_PAIRS) uniform usamplerBuffer pairs;
// The results: storage texel buffers, or (VKINTERP_STORAGE_OUTPUT) storage buffers, written a
// vec4 a row or (also VKINTERP_STORE_64) two 64-bit words a row with the same bits, as the curve
// kernels' builds (shaders/common/chunk.glsl); the engine takes the build its context measured.
#ifdef VKINTERP_STORAGE_OUTPUT
#ifdef VKINTERP_STORE_64
#define ROW u64vec2
#define ROW_VALUE(v) u64vec2(packUint2x32(floatBitsToUint((v).xy)), packUint2x32(floatBitsToUint((v).zw)))
#else
#define ROW vec4
#define ROW_VALUE(v) (v)
#endif
#define OUTPUT(binding_, name)                                       \
  layout(set = 0, binding = binding_) writeonly buffer name##_rows { \
    ROW rows[];                                                      \
  }                                                                  \
  name
OUTPUT(VKI_SURFACE_BINDING_POSITION, out_position);
OUTPUT(VKI_SURFACE_BINDING_SU, out_su);
OUTPUT(VKI_SURFACE_BINDING_SV, out_sv);
OUTPUT(VKI_SURFACE_BINDING_SUU, out_suu);
OUTPUT(VKI_SURFACE_BINDING_SUV, out_suv);
OUTPUT(VKI_SURFACE_BINDING_SVV, out_svv);
OUTPUT(VKI_SURFACE_BINDING_NORMAL, out_normal);
// Storage buffers may be bound from below the chunk's first row (an imported array's offset is
// rounded down to the device's alignment): pc.row_base[k] rows come first in output k.
#define STORE(out, k, row, value) out.rows[pc.row_base[k] + (row)] = ROW_VALUE(value)
#else
layout(set = 0, binding = VKI_SURFACE_BINDING_POSITION, rgba32f) uniform writeonly imageBuffer out_position;
layout(set = 0, binding = VKI_SURFACE_BINDING_SU, rgba32f) uniform writeonly imageBuffer out_su;
layout(set = 0, binding = VKI_SURFACE_BINDING_SV, rgba32f) uniform writeonly imageBuffer out_sv;
layout(set = 0, binding = VKI_SURFACE_BINDING_SUU, rgba32f) uniform writeonly imageBuffer out_suu;
layout(set = 0, binding = VKI_SURFACE_BINDING_SUV, rgba32f) uniform writeonly imageBuffer out_suv;
layout(set = 0, binding = VKI_SURFACE_BINDING_SVV, rgba32f) uniform writeonly imageBuffer out_svv;
layout(set = 0, binding = VKI_SURFACE_BINDING_NORMAL, rgba32f) uniform writeonly imageBuffer out_normal;
#define STORE(out, k, row, value) imageStore(out, int(row), (value))
#endif

// clang-format off
layout(push_constant) uniform surface_constants {
  VKI_SURFACE_CONSTANTS_BLOCK
} pc;
// clang-format on

#include "common/hermite_basis.glsl"

// The second-derivative weights alone, for a degenerate normal when DERIVATIVES < 2.
vec4 hermite_second(float u) {
  precise float e00 = 12.0 * u - 6.0;
  precise float e10 = 6.0 * u - 4.0;
  precise float e11 = 6.0 * u - 2.0;
  return vec4(e00, -e00, e10, e11);
}

vec4 cross3(vec4 a, vec4 b) {
  precise float x = a.y * b.z - a.z * b.y;
  precise float y = a.z * b.x - a.x * b.z;
  precise float z = a.x * b.y - a.y * b.x;
  return vec4(x, y, z, 0.0);
}

// n / |n|, scaled by its largest component first so that no square underflows; false where n is 0.
bool unit(vec4 n, out vec4 r) {
  r = vec4(0.0);
  float m = max(max(abs(n.x), abs(n.y)), abs(n.z));
  if (!(m > 0.0)) return false;
  precise vec4 s = n / m;
  precise float len = sqrt(s.x * s.x + s.y * s.y + s.z * s.z);
  precise vec4 q = s / len;
  r = vec4(q.xyz, 0.0);
  return true;
}

// A patch summed along v: for each of its four columns a (u0, u1, du0, du1), the vectors b (v0,
// v1, dv0, dv1) weighted by the basis at v (w), its derivative (d) and its second (e; also for a
// degenerate normal).
struct along_v {
  vec4 w0, w1, w2, w3, d0, d1, d2, d3, e0, e1, e2, e3;
};

along_v sum_along_v(uint g, float v) {
  weights bv = hermite_weights(v);
  along_v r;
  vec4 g00 = texelFetch(geometry, int(g)), g01 = texelFetch(geometry, int(g + 1u));
  vec4 g02 = texelFetch(geometry, int(g + 2u)), g03 = texelFetch(geometry, int(g + 3u));
  vec4 g10 = texelFetch(geometry, int(g + 4u)), g11 = texelFetch(geometry, int(g + 5u));
  vec4 g12 = texelFetch(geometry, int(g + 6u)), g13 = texelFetch(geometry, int(g + 7u));
  vec4 g20 = texelFetch(geometry, int(g + 8u)), g21 = texelFetch(geometry, int(g + 9u));
  vec4 g22 = texelFetch(geometry, int(g + 10u)), g23 = texelFetch(geometry, int(g + 11u));
  vec4 g30 = texelFetch(geometry, int(g + 12u)), g31 = texelFetch(geometry, int(g + 13u));
  vec4 g32 = texelFetch(geometry, int(g + 14u)), g33 = texelFetch(geometry, int(g + 15u));
  r.w0 = combine(bv.w, g00, g10, g20, g30);
  r.w1 = combine(bv.w, g01, g11, g21, g31);
  r.w2 = combine(bv.w, g02, g12, g22, g32);
  r.w3 = combine(bv.w, g03, g13, g23, g33);
  r.d0 = vec4(0.0);
  r.d1 = vec4(0.0);
  r.d2 = vec4(0.0);
  r.d3 = vec4(0.0);
  r.e0 = vec4(0.0);
  r.e1 = vec4(0.0);
  r.e2 = vec4(0.0);
  r.e3 = vec4(0.0);
  if (DERIVATIVES >= 1u) {
    r.d0 = combine(bv.dw, g00, g10, g20, g30);
    r.d1 = combine(bv.dw, g01, g11, g21, g31);
    r.d2 = combine(bv.dw, g02, g12, g22, g32);
    r.d3 = combine(bv.dw, g03, g13, g23, g33);
  }
  if (DERIVATIVES >= 2u || NORMALS != 0u) {
    vec4 e = DERIVATIVES >= 2u ? bv.ddw : hermite_second(v);
    r.e0 = combine(e, g00, g10, g20, g30);
    r.e1 = combine(e, g01, g11, g21, g31);
    r.e2 = combine(e, g02, g12, g22, g32);
    r.e3 = combine(e, g03, g13, g23, g33);
  }
  return r;
}

// One sample at u of a patch summed along v, into row `row`.
void emit(uint row, float u, along_v a) {
  weights bu = hermite_weights(u);
  STORE(out_position, 0u, row, combine(bu.w, a.w0, a.w1, a.w2, a.w3));
  vec4 su = vec4(0.0), sv = vec4(0.0);
  if (DERIVATIVES >= 1u) {
    su = combine(bu.dw, a.w0, a.w1, a.w2, a.w3);
    sv = combine(bu.w, a.d0, a.d1, a.d2, a.d3);
  }
  if (OUTPUT_DERIVATIVES >= 1u) {
    STORE(out_su, 1u, row, su);
    STORE(out_sv, 2u, row, sv);
  }
  if (OUTPUT_DERIVATIVES >= 2u) {
    STORE(out_suu, 3u, row, combine(bu.ddw, a.w0, a.w1, a.w2, a.w3));
    STORE(out_suv, 4u, row, combine(bu.dw, a.d0, a.d1, a.d2, a.d3));
    STORE(out_svv, 5u, row, combine(bu.w, a.e0, a.e1, a.e2, a.e3));
  }
  if (NORMALS != 0u) {
    vec4 n;
    if (!unit(cross3(su, sv), n)) {
      // d/du + d/dv of Su x Sv: the limit direction at a pole or a cusp.
      vec4 suu = combine(hermite_second(u), a.w0, a.w1, a.w2, a.w3);
      vec4 suv = combine(bu.dw, a.d0, a.d1, a.d2, a.d3);
      vec4 svv = combine(bu.w, a.e0, a.e1, a.e2, a.e3);
      precise vec4 f = cross3(suu, sv) + cross3(su, suv) + cross3(suv, sv) + cross3(su, svv);
      if (!unit(f, n)) n = vec4(0.0, 0.0, 1.0, 0.0);
    }
    STORE(out_normal, 6u, row, n);
  }
}

void main() {
  uint l = gl_GlobalInvocationID.y * pc.row_width + gl_GlobalInvocationID.x;
  if (l >= pc.invocation_count) return;
  // The last piece whose first invocation is at or before l.
  uint lo = 0u, hi = pc.piece_count - 1u;
  while (lo < hi) {
    uint mid = (lo + hi + 1u) >> 1;
    if (texelFetch(pieces, int(VKI_PIECE_TEXELS * mid + 2u)).z <= l) {
      lo = mid;
    } else {
      hi = mid - 1u;
    }
  }
  uvec4 t0 = texelFetch(pieces, int(VKI_PIECE_TEXELS * lo)), t1 = texelFetch(pieces, int(VKI_PIECE_TEXELS * lo + 1u)),
        t2 = texelFetch(pieces, int(VKI_PIECE_TEXELS * lo + 2u));
  uint q = l - t2.z;
  uint pu = t0.z;
  if (t0.y == 0u) {  // at_uv pairs
    uvec4 p = texelFetch(pairs, int(t2.y + q));
    uint g = t2.x + (p.y * pu + p.x) * 16u;
    emit(t0.x + q, uintBitsToFloat(p.z), sum_along_v(g, uintBitsToFloat(p.w)));
    return;
  }
  // Grid row r of the surface, patch column j: samples k = 0 .. su - 1 of the patch, and the
  // row's last sample (u = 1) in the last patch.
  uint r = t1.x + q / pu, j = q % pu;
  uint su = t1.y, sv = t1.z;
  uint i = min(r / sv, t0.w - 1u);
  float v = texelFetch(parameters, int(t2.y + su + 1u + r - i * sv)).x;
  uint g = t2.x + ((i - t1.w) * pu + j) * 16u;
  along_v a = sum_along_v(g, v);
  uint row = t0.x + (r - t1.x) * t0.y + j * su;
  uint count = j == pu - 1u ? su + 1u : su;
  for (uint k = 0u; k < count; ++k) {
    emit(row + k, texelFetch(parameters, int(t2.y + k)).x, a);
  }
}
