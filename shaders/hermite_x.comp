#version 450
// Curves as functions of abscissae (docs/MATH.md section 14): segment j spans [x[j], x[j+1]]
// with the slopes dy/dx of src/core/abscissae.cpp at its ends (the Hermite tangents in u are
// the slopes times h = x[j+1] - x[j]), or is straight (VKI_VARIANT_LINEAR). Derivatives are
// d/dx and d2/dx2. With VKI_VARIANT_SEARCH each explicit sample is an abscissa, its interval
// found by a binary search over the curve's x, and queries outside [x[0], x[n]] take the
// curve's extrapolation (VKI_EXTRAPOLATE_*). CPU twin: src/cpu/hermite_x.cpp.
#extension GL_GOOGLE_include_directive : require
#include "common/chunk.glsl"
#include "common/sample.glsl"

layout(set = 0, binding = VKI_BINDING_ABSCISSAE) uniform samplerBuffer abscissae;

const bool LINEAR = (KERNEL_VARIANT & VKI_VARIANT_LINEAR) != 0u;
const bool SEARCH = (KERNEL_VARIANT & VKI_VARIANT_SEARCH) != 0u;

float x_at(int i) {
  return texelFetch(abscissae, i).x;
}

bool bounded(segment_ref s) {
  return (texelFetch(curves, int(2u * s.curve + 1u)).w & VKI_CURVE_FLAG_BOUNDED) != 0u;
}

// The sample at u of the segment from p0 to p1 of width h, with slopes m0, m1; `within`: its
// position clamped to the range of p0 and p1.
void store_x(uint row, float u, float h, vec4 p0, vec4 p1, vec4 m0, vec4 m1, bool within) {
  if (LINEAR) {
    precise float v = 1.0 - u;
    precise vec4 position = v * p0 + u * p1;
    STORE_ROW(out_position, 0, row, position);
    if (DERIVATIVES >= 1u) {
      precise vec4 d = (p1 - p0) / h;
      STORE_ROW(out_first, 1, row, d);
    }
    if (DERIVATIVES >= 2u) STORE_ROW(out_second, 2, row, vec4(0.0));
    return;
  }
  precise vec4 t0 = m0 * h;
  precise vec4 t1 = m1 * h;
  weights w = hermite_weights(u);
  vec4 position = combine(w.w, p0, p1, t0, t1);
  if (within) position = clamp(position, min(p0, p1), max(p0, p1));
  STORE_ROW(out_position, 0, row, position);
  if (DERIVATIVES >= 1u) {
    precise vec4 d = combine(w.dw, p0, p1, t0, t1) / h;
    STORE_ROW(out_first, 1, row, d);
  }
  if (DERIVATIVES >= 2u) {
    precise float hh = h * h;
    precise vec4 dd = combine(w.ddw, p0, p1, t0, t1) / hh;
    STORE_ROW(out_second, 2, row, dd);
  }
}

// Queries outside the curve that are not continued by the end interval's cubic.
void store_outside(uint row, uint mode, vec4 p, vec4 slope, float dx) {
  if (mode == VKI_EXTRAPOLATE_CLAMP) {
    STORE_ROW(out_position, 0, row, p);
    if (DERIVATIVES >= 1u) STORE_ROW(out_first, 1, row, vec4(0.0));
  } else {
    precise vec4 position = p + slope * dx;
    STORE_ROW(out_position, 0, row, position);
    if (DERIVATIVES >= 1u) STORE_ROW(out_first, 1, row, slope);
  }
  if (DERIVATIVES >= 2u) STORE_ROW(out_second, 2, row, vec4(0.0));
}

void search_sample(segment_ref s) {
  uvec4 record = texelFetch(curves, int(2u * s.curve + 1u));
  uint segments = record.z;
  uint mode = record.y;
  int base = int(s.point);
  float q = s.u;  // the abscissa, in place of u
  // The last j with x[j] <= q, within 0..segments-1.
  uint lo = 0u, hi = segments;
  while (hi - lo > 1u) {
    uint mid = (lo + hi) >> 1u;
    if (x_at(base + int(mid)) <= q) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  int p = base + int(lo);
  float x0 = x_at(p), x1 = x_at(p + 1);
  vec4 p0 = texelFetch(points, p), p1 = texelFetch(points, p + 1);
  vec4 m0 = LINEAR ? vec4(0.0) : texelFetch(point_data, p);
  vec4 m1 = LINEAR ? vec4(0.0) : texelFetch(point_data, p + 1);
  precise float h = x1 - x0;
  bool below = q<x0, above = q> x1;
  if (mode != VKI_EXTRAPOLATE_CUBIC && (below || above)) {
    precise vec4 chord = (p1 - p0) / h;
    vec4 end = above ? p1 : p0;
    vec4 slope = LINEAR ? chord : (above ? m1 : m0);
    precise float dx = q - (above ? x1 : x0);
    store_outside(s.row, mode, end, slope, dx);
    return;
  }
  precise float u = (q - x0) / h;
  store_x(s.row, u, h, p0, p1, m0, m1, !below && !above && (record.w & VKI_CURVE_FLAG_BOUNDED) != 0u);
}

void main() {
  segment_ref s;
  if (!locate_segment(s)) return;
  if (SEARCH) {
    search_sample(s);
    return;
  }
  int p = int(s.point);
  vec4 p0 = texelFetch(points, p);
  vec4 p1 = texelFetch(points, p + 1);
  vec4 m0 = LINEAR ? vec4(0.0) : texelFetch(point_data, p);
  vec4 m1 = LINEAR ? vec4(0.0) : texelFetch(point_data, p + 1);
  precise float h = x_at(p + 1) - x_at(p);
  bool within = !LINEAR && bounded(s);
  if (MODE == VKI_MODE_EXPLICIT) {
    store_x(s.row, s.u, h, p0, p1, m0, m1, within);
    return;
  }
  uint k0 = s.block * B;
  for (uint i = 0u; i < B; ++i) {
    uint k = k0 + i;
    if (k < S) store_x(s.row + k, sample_u(k), h, p0, p1, m0, m1, within);
  }
  if (s.last && s.block == BLOCKS - 1u) store_x(s.row + S, 1.0, h, p0, p1, m0, m1, within);
}
