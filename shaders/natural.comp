#version 450
// Tangents of interpolating natural cubic splines (docs/MATH.md section 5), one invocation a curve
// (and the slopes of curves on abscissae, solve_x below):
// with unit knot spacing, D[i-1] + 4 D[i] + D[i+1] = 3 (P[i+1] - P[i-1]) inside, and at open ends
// either zero second derivative (2 D0 + D1 = 3 (P1 - P0), D[n-2] + 2 D[n-1] = 3 (P[n-1] - P[n-2]))
// or the given tangents. Solved by the Thomas algorithm; closed curves by the cyclic variant
// (Sherman-Morrison, as in Numerical Recipes' cyclic()). The tangents then feed hermite.comp.
// Long curves are solved in blocks instead (src/core/natural_blocks.hpp), by the two builds of
// VARIANT: VKI_VARIANT_NATURAL_REDUCE, an invocation a block, gives the block's first and last
// unknown in terms of the separator rows either side; the host solves the separators' system;
// VKI_VARIANT_NATURAL_BLOCKS, an invocation a block, solves its rows given them.
// CPU twin: src/cpu/natural.cpp and the templates of src/core/natural_blocks.hpp.
#extension GL_GOOGLE_include_directive : require
#include "common/wire.h"

layout(local_size_x_id = VKI_CONSTANT_LOCAL_SIZE) in;
layout(constant_id = VKI_CONSTANT_VARIANT) const uint VARIANT = 0u;
const bool blocked = VARIANT != 0u;

// (_, p0, x0, q0), (_, _, n, flags) a curve; blocked: (s, e, p0, x0), (lr, _, n, flags) a block
layout(set = 0, binding = VKI_BINDING_CURVES) uniform usamplerBuffer curves;
layout(set = 0, binding = VKI_BINDING_POINTS) uniform samplerBuffer points;
layout(set = 0, binding = VKI_BINDING_PARAMS) uniform samplerBuffer params;        // given end tangents
layout(set = 0, binding = VKI_BINDING_ABSCISSAE) uniform samplerBuffer abscissae;  // curves on x: x[0..n]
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
const uint flag_abscissae = VKI_CURVE_FLAG_ABSCISSAE;
const uint flag_not_a_knot = VKI_CURVE_FLAG_NOT_A_KNOT;

// P[i] for i in -1..n: the neighbours of a closed curve wrap around by a comparison (an integer
// division costs SIMD drivers a scalar divide per lane). A block's window holds its rows'
// neighbours at base + i, P[n] = P[0] included (base wraps around 2^32 below the window).
vec4 point(uint base, uint n, int i) {
  if (blocked) return texelFetch(points, int(base + uint(i)));
  int j = i < 0 ? i + int(n) : (i >= int(n) ? i - int(n) : i);
  return texelFetch(points, int(base) + j);
}

// ---- Curves on abscissae (flag_abscissae): SciPy's CubicSpline system in the slopes dy/dx,
// row i a[i] s[i-1] + b[i] s[i] + c[i] s[i+1] = r[i] (docs/MATH.md section 14), x[i] at
// xbase + i. CPU twin: natural_slopes() in src/cpu/natural.cpp, operation for operation.
struct row_x {
  float a;
  float b;
  float c;
  vec4 r;
};

float x_at(uint xbase, int i) {
  return texelFetch(abscissae, int(xbase + uint(i))).x;
}

// Interval j's width and chord slope; j = -1 wraps on closed curves (segments = n).
float width_x(uint xbase, int segments, int j) {
  int k = j < 0 ? j + segments : j;
  precise float h = x_at(xbase, k + 1) - x_at(xbase, k);
  return h;
}

vec4 chord_x(uint base, uint xbase, uint n, int segments, int j) {
  int k = j < 0 ? j + segments : j;
  precise vec4 s = (point(base, n, k + 1) - point(base, n, k)) / width_x(xbase, segments, k);
  return s;
}

// The ends' kinds: bit 0 first end clamped, 1 last end clamped, 2 first not-a-knot, 3 last
// not-a-knot, 4 the natural ends' second derivatives given (in the params texels).
const uint end_clamped0 = 1u, end_clamped1 = 2u, end_knot0 = 4u, end_knot1 = 8u, end_values = 16u;

row_x equation_x(uint base, uint xbase, uint n, int segments, int i, bool closed, uint kinds, uint ends) {
  int last = int(n) - 1;
  row_x e = row_x(0.0, 1.0, 0.0, vec4(0.0));
  if (closed || (i > 0 && i < last)) {
    float h0 = width_x(xbase, segments, i - 1), h1 = width_x(xbase, segments, i);
    precise float b = 2.0 * (h0 + h1);
    precise vec4 r = 3.0 * (h1 * chord_x(base, xbase, n, segments, i - 1) + h0 * chord_x(base, xbase, n, segments, i));
    e = row_x(h1, b, h0, r);
  } else if ((kinds & (i == 0 ? end_clamped0 : end_clamped1)) != 0u) {
    e.r = texelFetch(params, int(ends) + (i == 0 ? 0 : 1));
  } else if (i == 0 && (kinds & end_knot0) != 0u) {
    float h0 = width_x(xbase, segments, 0), h1 = width_x(xbase, segments, 1);
    precise float d = x_at(xbase, 2) - x_at(xbase, 0);
    precise vec4 r =
        ((h0 + 2.0 * d) * h1 * chord_x(base, xbase, n, segments, 0) + h0 * h0 * chord_x(base, xbase, n, segments, 1)) /
        d;
    e = row_x(0.0, h1, d, r);
  } else if (i != 0 && (kinds & end_knot1) != 0u) {
    float h0 = width_x(xbase, segments, last - 2), h1 = width_x(xbase, segments, last - 1);
    precise float d = x_at(xbase, last) - x_at(xbase, last - 2);
    precise vec4 r = (h1 * h1 * chord_x(base, xbase, n, segments, last - 2) +
                      (2.0 * d + h1) * h0 * chord_x(base, xbase, n, segments, last - 1)) /
                     d;
    e = row_x(d, h0, 0.0, r);
  } else if (i == 0) {
    // 2 s0 + s1 = 3 chord - f'' h / 2 (f'' = 0 unless given)
    precise vec4 r = 3.0 * chord_x(base, xbase, n, segments, 0);
    if ((kinds & end_values) != 0u) {
      precise float half_h = 0.5 * width_x(xbase, segments, 0);
      r = r - texelFetch(params, int(ends)) * half_h;
    }
    e = row_x(0.0, 2.0, 1.0, r);
  } else {
    // s[n-2] + 2 s[n-1] = 3 chord + f'' h / 2
    precise vec4 r = 3.0 * chord_x(base, xbase, n, segments, last - 1);
    if ((kinds & end_values) != 0u) {
      precise float half_h = 0.5 * width_x(xbase, segments, last - 1);
      r = r + texelFetch(params, int(ends) + 1) * half_h;
    }
    e = row_x(1.0, 2.0, 0.0, r);
  }
  return e;
}

// Rows taken in order, each one's inner equation from its neighbours' widths and chords, the
// last row's kept: one point (and one x) fetched a row instead of up to 4 (and 8). The same
// operations as equation_x's and equation_u's inner rows, so the same bits.
struct row_stream {
  vec4 p_near, p_far;  // P[i] and P[i -/+ 1] (uniform: P[i - 1] and P[i] going up)
  float x_near;        // x[i]
  float h_far;         // width of the interval on the side already passed
  vec4 chord_far;      // its chord slope
};

// Ready for row i going up (step = 1) or down (step = -1).
row_stream stream_at(uint base, uint xbase, uint n, int segments, int i, int step, bool on_x) {
  row_stream t;
  t.p_near = point(base, n, i);
  t.p_far = point(base, n, i - step);
  t.x_near = 0.0;
  t.h_far = 0.0;
  t.chord_far = vec4(0.0);
  if (on_x) {
    t.x_near = x_at(xbase, i);
    int j = step > 0 ? i - 1 : i;  // the interval already passed
    t.h_far = width_x(xbase, segments, j);
    t.chord_far = chord_x(base, xbase, n, segments, j);
  }
  return t;
}

// Inner row i, the stream moved on to row i + step.
row_x stream_next(inout row_stream t, uint base, uint xbase, uint n, int i, int step, bool on_x) {
  vec4 p = point(base, n, i + step);
  row_x e;
  if (on_x) {
    float xn = x_at(xbase, i + step);
    precise float h = step > 0 ? xn - t.x_near : t.x_near - xn;
    precise vec4 chord = step > 0 ? (p - t.p_near) / h : (t.p_near - p) / h;
    float h0 = step > 0 ? t.h_far : h, h1 = step > 0 ? h : t.h_far;
    vec4 c0 = step > 0 ? t.chord_far : chord, c1 = step > 0 ? chord : t.chord_far;
    precise float b = 2.0 * (h0 + h1);
    precise vec4 r = 3.0 * (h1 * c0 + h0 * c1);
    e = row_x(h1, b, h0, r);
    t.x_near = xn;
    t.h_far = h;
    t.chord_far = chord;
  } else {
    precise vec4 r = step > 0 ? 3.0 * (p - t.p_far) : 3.0 * (t.p_far - p);
    e = row_x(1.0, 4.0, 1.0, r);
  }
  t.p_far = t.p_near;
  t.p_near = p;
  return e;
}

void solve_x(uint base, uint xbase, uint n, bool closed, uint kinds, uint ends) {
  int last = int(n) - 1;
  int segments = closed ? int(n) : int(n) - 1;
  if (!closed && (kinds & (end_knot0 | end_knot1)) == (end_knot0 | end_knot1) &&
      n <= 3u) {  // a line (n = 2) or the parabola through three points
    vec4 s0 = chord_x(base, xbase, n, segments, 0);
    if (n == 2u) {
      STORE(tangents, base, s0);
      STORE(tangents, base + 1u, s0);
      return;
    }
    float h0 = width_x(xbase, segments, 0), h1 = width_x(xbase, segments, 1);
    vec4 s1 = chord_x(base, xbase, n, segments, 1);
    precise vec4 m = (h0 * s1 + h1 * s0) / (h0 + h1);
    precise vec4 first = 2.0 * s0 - m;
    precise vec4 third = 2.0 * s1 - m;
    STORE(tangents, base, first);
    STORE(tangents, base + 1u, m);
    STORE(tangents, base + 2u, third);
    return;
  }
  row_x first = equation_x(base, xbase, n, segments, 0, closed, kinds, ends);
  row_x final_row = equation_x(base, xbase, n, segments, last, closed, kinds, ends);
  float gamma = -first.b;
  precise float cprev = 0.0;
  precise vec4 dprev = vec4(0.0);
  precise float zprev = 0.0;
  row_stream inner = stream_at(base, xbase, n, segments, 1, 1, true);
  for (int i = 0; i <= last; ++i) {
    row_x e = i == 0 ? first : (i == last ? final_row : stream_next(inner, base, xbase, n, i, 1, true));
    float lower = i == 0 ? 0.0 : e.a;
    float upper = i == last ? 0.0 : e.c;
    precise float diag = e.b;
    float zrhs = 0.0;
    if (closed && i == 0) diag = e.b - gamma, zrhs = gamma;
    if (closed && i == last) diag = e.b - first.a * e.c / gamma, zrhs = e.c;
    precise float m = diag - lower * cprev;
    precise float c = upper / m;
    precise vec4 d = (e.r - lower * dprev) / m;
    precise float z = (zrhs - lower * zprev) / m;
    STORE2(scratch, base + uint(i), vec2(c, z));
    STORE(tangents, base + uint(i), d);
    cprev = c;
    dprev = d;
    zprev = z;
  }
  precise vec4 s = dprev;
  precise float zs = zprev;
  for (int i = last - 1; i >= 0; --i) {
    vec2 sc = LOAD2(scratch, base + uint(i));
    precise vec4 si = LOAD(tangents, base + uint(i)) - sc.x * s;
    precise float zi = sc.y - sc.x * zs;
    STORE(tangents, base + uint(i), si);
    if (closed) STORE2(scratch, base + uint(i), vec2(sc.x, zi));
    s = si;
    zs = zi;
  }
  if (!closed) return;
  STORE2(scratch, base + uint(last), vec2(0.0, zprev));
  vec4 s0 = LOAD(tangents, base);
  vec4 sl = LOAD(tangents, base + uint(last));
  float z0 = LOAD2(scratch, base).y;
  float zl = LOAD2(scratch, base + uint(last)).y;
  precise vec4 factor = (s0 + first.a * sl / gamma) / (1.0 + z0 + first.a * zl / gamma);
  for (int i = 0; i <= last; ++i) {
    precise vec4 si = LOAD(tangents, base + uint(i)) - factor * LOAD2(scratch, base + uint(i)).y;
    STORE(tangents, base + uint(i), si);
  }
}

// ---- Long curves in blocks (src/core/natural_blocks.hpp, operation for operation) ----

struct curve_rows {
  uint base, xbase, n, ends, kinds;
  bool closed, on_x, clamped;
};

// An end row of the open uniform system (natural_blocks.hpp's uniform_rows; its inner rows come
// from the stream).
row_x equation_u(curve_rows k, int i) {
  int last = int(k.n) - 1;
  row_x e = row_x(0.0, 1.0, 0.0, vec4(0.0));
  if (k.clamped) {
    e.r = texelFetch(params, int(k.ends) + (i == 0 ? 0 : 1));
  } else if (i == 0) {
    precise vec4 r = 3.0 * (point(k.base, k.n, 1) - point(k.base, k.n, 0));
    e = row_x(0.0, 2.0, 1.0, r);
  } else {
    precise vec4 r = 3.0 * (point(k.base, k.n, last) - point(k.base, k.n, last - 1));
    e = row_x(1.0, 2.0, 0.0, r);
  }
  return e;
}

// An end row (open curves' first and last).
row_x row_at(curve_rows k, int i) {
  if (k.on_x) {
    int segments = k.closed ? int(k.n) : int(k.n) - 1;
    return equation_x(k.base, k.xbase, k.n, segments, i, k.closed, k.kinds, k.ends);
  }
  return equation_u(k, i);
}

// Row i, from the stream where it is an inner row (ready: the stream is at row i).
row_x row_in_order(curve_rows k, int i, int step, inout row_stream t, inout bool ready) {
  int segments = k.closed ? int(k.n) : int(k.n) - 1;
  if (k.closed || (i > 0 && i < int(k.n) - 1)) {
    if (!ready) t = stream_at(k.base, k.xbase, k.n, segments, i, step, k.on_x);
    ready = true;
    return stream_next(t, k.base, k.xbase, k.n, i, step, k.on_x);
  }
  ready = false;
  return row_at(k, i);
}

// Rows [s, e]: the last unknown from a forward sweep, the first from a backward one, each in
// terms of the separators L (before s) and R (after e).
void reduce_block(curve_rows k, int s, int e, uint slot) {
  row_stream t;
  bool ready = false;
  precise float cprev = 0.0, gprev = 0.0;
  precise vec4 dprev = vec4(0.0);
  for (int i = s; i <= e; ++i) {
    row_x row = row_in_order(k, i, 1, t, ready);
    float lower = i == s ? 0.0 : row.a;
    precise float m = row.b - lower * cprev;
    precise float c = row.c / m;
    precise vec4 d = (row.r - lower * dprev) / m;
    precise float g = i == s ? -row.a / m : -lower * gprev / m;
    cprev = c;
    gprev = g;
    dprev = d;
  }
  precise float wprev = 0.0, qprev = 0.0;
  precise vec4 pprev = vec4(0.0);
  ready = false;
  for (int i = e; i >= s; --i) {
    row_x row = row_in_order(k, i, -1, t, ready);
    float upper = i == e ? 0.0 : row.c;
    precise float m = row.b - upper * wprev;
    precise float w = row.a / m;
    precise vec4 p = (row.r - upper * pprev) / m;
    precise float q = i == e ? -row.c / m : -upper * qprev / m;
    wprev = w;
    qprev = q;
    pprev = p;
  }
  STORE(tangents, 3u * slot, pprev);
  STORE(tangents, 3u * slot + 1u, dprev);
  STORE(tangents, 3u * slot + 2u, vec4(-wprev, qprev, gprev, -cprev));
}

// Rows [s, e] given the separators: the Thomas algorithm, c' in scratch.x.
void solve_block(curve_rows k, int s, int e, vec4 left, vec4 right) {
  row_stream t;
  bool ready = false;
  precise float cprev = 0.0;
  precise vec4 dprev = vec4(0.0);
  for (int i = s; i <= e; ++i) {
    row_x row = row_in_order(k, i, 1, t, ready);
    float lower = i == s ? 0.0 : row.a;
    float upper = i == e ? 0.0 : row.c;
    precise vec4 r = row.r;
    if (i == s) r = r - row.a * left;
    if (i == e) r = r - row.c * right;
    precise float m = row.b - lower * cprev;
    precise float c = upper / m;
    precise vec4 d = (r - lower * dprev) / m;
    STORE2(scratch, k.base + uint(i), vec2(c, 0.0));
    STORE(tangents, k.base + uint(i), d);
    cprev = c;
    dprev = d;
  }
  precise vec4 x = dprev;
  for (int i = e - 1; i >= s; --i) {
    float c = LOAD2(scratch, k.base + uint(i)).x;
    precise vec4 xi = LOAD(tangents, k.base + uint(i)) - c * x;
    STORE(tangents, k.base + uint(i), xi);
    x = xi;
  }
}

uint end_kinds(uint flags) {
  return ((flags & flag_start_tangent) != 0u ? end_clamped0 : 0u) |
         ((flags & VKI_CURVE_FLAG_END_TANGENT) != 0u ? end_clamped1 : 0u) |
         ((flags & flag_not_a_knot) != 0u ? end_knot0 : 0u) |
         ((flags & VKI_CURVE_FLAG_NOT_A_KNOT_END) != 0u ? end_knot1 : 0u) |
         ((flags & VKI_CURVE_FLAG_END_VALUES) != 0u ? end_values : 0u);
}

void main_blocked(uint lc) {
  uvec4 a = texelFetch(curves, int(2u * lc));
  uvec4 b = texelFetch(curves, int(2u * lc + 1u));
  curve_rows k;
  k.base = a.z;
  k.xbase = a.w;
  k.n = b.z;
  k.ends = b.y;
  k.kinds = end_kinds(b.w);
  k.closed = (b.w & flag_closed) != 0u;
  k.on_x = (b.w & flag_abscissae) != 0u;
  k.clamped = (b.w & flag_start_tangent) != 0u;
  if (VARIANT == VKI_VARIANT_NATURAL_REDUCE) {
    reduce_block(k, int(a.x), int(a.y), lc);
  } else {
    solve_block(k, int(a.x), int(a.y), texelFetch(params, int(b.x)), texelFetch(params, int(b.x) + 1));
  }
}

void main() {
  uint lc = gl_GlobalInvocationID.x;
  if (lc >= pc.table_count) return;
  if (blocked) {
    main_blocked(lc);
    return;
  }
  uvec4 a = texelFetch(curves, int(2u * lc));
  uvec4 b = texelFetch(curves, int(2u * lc + 1u));
  uint base = a.y;
  uint n = b.z;
  int last = int(n) - 1;
  bool closed = (b.w & flag_closed) != 0u;
  bool clamped = (b.w & flag_start_tangent) != 0u;
  if ((b.w & flag_abscissae) != 0u) {
    solve_x(base, a.z, n, closed, end_kinds(b.w), a.w);
    return;
  }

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
