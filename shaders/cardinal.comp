#version 450
// Cardinal spline with the tension a of Ogniewski's lecture on interpolation splines
// (docs/MATH.md section 1) and knot exponent e (section 4: 0 uniform, 0.5 centripetal, 1 chordal),
// as a Hermite segment per invocation block. KERNEL_VARIANT: 0 uniform, 1 any other exponent,
// 2 centripetal, 3 chordal (compile-time, so that no curve pays for another exponent's
// arithmetic).
// CPU twin: src/cpu/cardinal.cpp.
#extension GL_GOOGLE_include_directive : require
#include "common/chunk.glsl"
#include "common/ieee_math.glsl"
#include "common/sample.glsl"

// |v|^e for a knot interval: sqrt for the chordal and centripetal exponents, ieee_pow (basic
// operations only, so that every device rounds it like the CPU twin) for the others. v is scaled
// by the reciprocal of its largest component (at least 1e-37, so that the reciprocal is finite)
// first, so that neither huge (1e30) nor tiny coordinates overflow or underflow the squares.
float knot_interval(vec4 v, float e) {
  vec4 a = abs(v);
  float m = max(max(a.x, a.y), max(a.z, a.w));
  precise float r = 1.0 / max(m, 1e-37);
  precise vec4 q = v * r;
  precise float dd = q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w;
  precise float d = sqrt(dd) / r;
  if (KERNEL_VARIANT == VKI_VARIANT_CHORDAL) return d;
  precise float c = sqrt(d);
  if (KERNEL_VARIANT == VKI_VARIANT_CENTRIPETAL) return c;
  return ieee_pow(d, e);
}

void main() {
  segment_ref s;
  if (!locate_segment(s)) return;
  int p = int(s.point);
  vec4 pm1 = texelFetch(points, p);
  vec4 p0 = texelFetch(points, p + 1);
  vec4 p1 = texelFetch(points, p + 2);
  vec4 p2 = texelFetch(points, p + 3);
  float a = s.tension;
  precise vec4 m0, m1;
  if (KERNEL_VARIANT == VKI_VARIANT_UNIFORM) {
    // Uniform knots: the lecture's formula, m0 = a (P1 - P-1), m1 = a (P2 - P0).
    m0 = a * (p1 - pm1);
    m1 = a * (p2 - p0);
  } else {
    // Yuksel et al. 2011, the Barry-Goldman pyramid as a Hermite segment on [t1, t2], tangents
    // scaled by 2a. A zero knot interval (coincident points) never divides: a coincident
    // neighbour is replaced by the reflection of the far point, and a segment of length zero
    // stays at its point.
    float e = knot_exponent(s);
    precise float d0 = knot_interval(p0 - pm1, e);
    precise float d1 = knot_interval(p1 - p0, e);
    precise float d2 = knot_interval(p2 - p1, e);
    if (d1 == 0.0) {
      m0 = vec4(0.0);
      m1 = vec4(0.0);
      p1 = p0;
    } else {
      if (d0 == 0.0) {
        pm1 = 2.0 * p0 - p1;
        d0 = d1;
      }
      if (d2 == 0.0) {
        p2 = 2.0 * p1 - p0;
        d2 = d1;
      }
      // Divisions, not products with reciprocals or ratios of intervals: with intervals 1e-40
      // and 1e20 apart those overflow where these quotients do not.
      precise float scale = 2.0 * a * d1;
      m0 = scale * ((p0 - pm1) / d0 - (p1 - pm1) / (d0 + d1) + (p1 - p0) / d1);
      m1 = scale * ((p1 - p0) / d1 - (p2 - p0) / (d1 + d2) + (p2 - p1) / d2);
    }
  }
  apply_end_tangents(s, m0, m1);
  emit_hermite(s, p0, p1, m0, m1);
}
