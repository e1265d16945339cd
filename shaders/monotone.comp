#version 450
// Per-component monotone cubic (Steffen 1990, "A simple method for monotonic interpolation in
// one dimension", unit spacing): at each point, with the chords s- and s+ on either side,
//   y' = (sign(s-) + sign(s+)) min(|s-|, |s+|, |s- + s+| / 4)
// so no component leaves the range of its two neighbouring points. The positions are clamped to
// that range, which the rounding of the basis would leave by an ULP (a plateau would wobble),
// except on a segment with a given end tangent, which may rightly leave it. CPU twin:
// src/cpu/monotone.cpp.
#extension GL_GOOGLE_include_directive : require
#include "common/chunk.glsl"
#include "common/sample.glsl"

// sign() from comparisons: +0 for both zeros, as on the CPU twin (drivers differ for -0).
vec4 sign_of(vec4 v) {
  return vec4(greaterThan(v, vec4(0.0))) - vec4(lessThan(v, vec4(0.0)));
}

vec4 steffen_slope(vec4 before, vec4 after) {
  precise vec4 half_mean = abs(before + after) * 0.25;
  precise vec4 y = (sign_of(before) + sign_of(after)) * min(min(abs(before), abs(after)), half_mean);
  return y;
}

void main() {
  segment_ref s;
  if (!locate_segment(s)) return;
  int p = int(s.point);
  vec4 pm1 = texelFetch(points, p);
  vec4 p0 = texelFetch(points, p + 1);
  vec4 p1 = texelFetch(points, p + 2);
  vec4 p2 = texelFetch(points, p + 3);
  precise vec4 c0 = p0 - pm1;
  precise vec4 c1 = p1 - p0;
  precise vec4 c2 = p2 - p1;
  vec4 m0 = steffen_slope(c0, c1);
  vec4 m1 = steffen_slope(c1, c2);
  apply_end_tangents(s, m0, m1);
  const bool given = END_TANGENTS && (s.flags & (entry_start_tangent | entry_end_tangent)) != 0u;
  const vec4 unbounded = vec4(uintBitsToFloat(0x7f800000u));
  emit_hermite_within(s, p0, p1, m0, m1, given ? -unbounded : min(p0, p1), given ? unbounded : max(p0, p1));
}
