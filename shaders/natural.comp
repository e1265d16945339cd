#version 450
// Tangents of interpolating natural cubic splines (docs/MATH.md section 5), one invocation a curve:
// with unit knot spacing, D[i-1] + 4 D[i] + D[i+1] = 3 (P[i+1] - P[i-1]) inside, and at open ends
// either zero second derivative (2 D0 + D1 = 3 (P1 - P0), D[n-2] + 2 D[n-1] = 3 (P[n-1] - P[n-2]))
// or the given tangents. Solved by the Thomas algorithm; closed curves by the cyclic variant
// (Sherman-Morrison, as in Numerical Recipes' cyclic()). The tangents then feed hermite.comp.
// CPU twin: src/cpu/natural.cpp.
#extension GL_GOOGLE_include_directive : require
#include "common/wire.h"

layout(local_size_x_id = VKI_CONSTANT_LOCAL_SIZE) in;

layout(set = 0, binding = VKI_BINDING_CURVES) uniform usamplerBuffer curves;  // (_, p0, _, q0), (_, _, n, flags)
layout(set = 0, binding = VKI_BINDING_POINTS) uniform samplerBuffer points;
layout(set = 0, binding = VKI_BINDING_PARAMS) uniform samplerBuffer params;  // given end tangents
// The tangents, and the scratch (x: c', y: z of the cyclic solve): storage texel buffers, or
// storage buffers in the builds with VKINTERP_STORAGE_OUTPUT (as in common/chunk.glsl).
#ifdef VKINTERP_STORAGE_OUTPUT
#ifdef VKINTERP_STORE_64
// The same bits in 64-bit words: two a tangent, one a scratch pair (half the stores and loads on
// drivers that move each component separately).
#extension GL_ARB_gpu_shader_int64 : require
#define TANGENT u64vec2
#define PAIR uint64_t
#define TO_TANGENT(v) u64vec2(packUint2x32(floatBitsToUint((v).xy)), packUint2x32(floatBitsToUint((v).zw)))
#define FROM_TANGENT(w) vec4(uintBitsToFloat(unpackUint2x32((w).x)), uintBitsToFloat(unpackUint2x32((w).y)))
#define TO_PAIR(v) packUint2x32(floatBitsToUint(v))
#define FROM_PAIR(w) uintBitsToFloat(unpackUint2x32(w))
#else
#define TANGENT vec4
#define PAIR vec2
#define TO_TANGENT(v) (v)
#define FROM_TANGENT(w) (w)
#define TO_PAIR(v) (v)
#define FROM_PAIR(w) (w)
#endif
layout(set = 0, binding = VKI_BINDING_POSITION) buffer tangent_rows {
  TANGENT rows[];
}
tangents;
layout(set = 0, binding = VKI_BINDING_FIRST) buffer scratch_rows {
  PAIR rows[];
}
scratch;
#define LOAD(b, i) FROM_TANGENT(b.rows[i])
#define STORE(b, i, value) b.rows[i] = TO_TANGENT(value)
#define LOAD2(b, i) FROM_PAIR(b.rows[i])
#define STORE2(b, i, value) b.rows[i] = TO_PAIR(value)
#else
layout(set = 0, binding = VKI_BINDING_POSITION, rgba32f) uniform imageBuffer tangents;
layout(set = 0, binding = VKI_BINDING_FIRST, rgba32f) uniform imageBuffer scratch;
#define LOAD(b, i) imageLoad(b, int(i))
#define STORE(b, i, value) imageStore(b, int(i), (value))
#define LOAD2(b, i) imageLoad(b, int(i)).xy
#define STORE2(b, i, value) imageStore(b, int(i), vec4((value), 0.0, 0.0))
#endif

// clang-format off
layout(push_constant) uniform chunk_constants {
  VKI_CHUNK_CONSTANTS  // row_base is unused here: the solve's buffers are bound whole
} pc;
// clang-format on

const uint flag_start_tangent = VKI_CURVE_FLAG_START_TANGENT;
const uint flag_closed = VKI_CURVE_FLAG_CLOSED;

// P[i] for i in -1..n: the neighbours of a closed curve wrap around by a comparison (an integer
// division costs SIMD drivers a scalar divide per lane).
vec4 point(uint base, uint n, int i) {
  int j = i < 0 ? i + int(n) : (i >= int(n) ? i - int(n) : i);
  return texelFetch(points, int(base) + j);
}

void main() {
  uint lc = gl_GlobalInvocationID.x;
  if (lc >= pc.table_count) return;
  uvec4 a = texelFetch(curves, int(2u * lc));
  uvec4 b = texelFetch(curves, int(2u * lc + 1u));
  uint base = a.y;
  uint n = b.z;
  int last = int(n) - 1;
  bool closed = (b.w & flag_closed) != 0u;
  bool clamped = (b.w & flag_start_tangent) != 0u;

  // Forward sweep: c'[i] in scratch.x, d'[i] in tangents (and for closed curves the sweep of the
  // correction vector u = (gamma, 0, ..., 0, 1) in scratch.y).
  const float gamma = -4.0;
  precise float cprev = 0.0;
  precise vec4 dprev = vec4(0.0);
  precise float zprev = 0.0;
  // The sweep's window P[i-1], P[i], P[i+1]: one fetch a step.
  vec4 previous = point(base, n, -1);
  vec4 current = point(base, n, 0);
  for (int i = 0; i <= last; ++i) {
    vec4 following = point(base, n, i + 1);
    float lower = i == 0 ? 0.0 : 1.0;
    float upper = i == last ? 0.0 : 1.0;
    float diag = 4.0;
    precise vec4 rhs = 3.0 * (following - previous);
    float zrhs = 0.0;
    if (closed) {
      if (i == 0) diag = 4.0 - gamma, zrhs = gamma;
      if (i == last) diag = 4.0 - 1.0 / gamma, zrhs = 1.0;
    } else if (clamped && (i == 0 || i == last)) {
      lower = 0.0;
      upper = 0.0;
      diag = 1.0;
      rhs = texelFetch(params, int(a.w) + (i == 0 ? 0 : 1));
    } else if (i == 0) {
      diag = 2.0;
      rhs = 3.0 * (following - current);
    } else if (i == last) {
      diag = 2.0;
      rhs = 3.0 * (current - previous);
    }
    precise float m = diag - lower * cprev;
    precise float c = upper / m;
    precise vec4 d = (rhs - lower * dprev) / m;
    precise float z = (zrhs - lower * zprev) / m;
    STORE2(scratch, base + uint(i), vec2(c, z));
    STORE(tangents, base + uint(i), d);
    cprev = c;
    dprev = d;
    zprev = z;
    previous = current;
    current = following;
  }
  // Back substitution.
  precise vec4 x = dprev;
  precise float zx = zprev;
  for (int i = last - 1; i >= 0; --i) {
    vec2 sc = LOAD2(scratch, base + uint(i));
    precise vec4 xi = LOAD(tangents, base + uint(i)) - sc.x * x;
    precise float zi = sc.y - sc.x * zx;
    STORE(tangents, base + uint(i), xi);
    if (closed) STORE2(scratch, base + uint(i), vec2(sc.x, zi));
    x = xi;
    zx = zi;
  }
  if (!closed) return;
  STORE2(scratch, base + uint(last), vec2(0.0, zprev));
  // x -= (x0 + x[n-1] / gamma) / (1 + z0 + z[n-1] / gamma) z
  vec4 x0 = LOAD(tangents, base);
  vec4 xl = LOAD(tangents, base + uint(last));
  float z0 = LOAD2(scratch, base).y;
  float zl = LOAD2(scratch, base + uint(last)).y;
  precise vec4 factor = (x0 + xl / gamma) / (1.0 + z0 + zl / gamma);
  for (int i = 0; i <= last; ++i) {
    precise vec4 xi = LOAD(tangents, base + uint(i)) - factor * LOAD2(scratch, base + uint(i)).y;
    STORE(tangents, base + uint(i), xi);
  }
}
