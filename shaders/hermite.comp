#version 450
// Hermite segments with the tangents given per point (docs/MATH.md section 2), or solved by
// natural.comp for natural splines. CPU twin: src/cpu/hermite.cpp.
#extension GL_GOOGLE_include_directive : require
#include "common/chunk.glsl"
#include "common/sample.glsl"

void main() {
  segment_ref s;
  if (!locate_segment(s)) return;
  int p = int(s.point);
  vec4 p0 = texelFetch(points, p);
  vec4 p1 = texelFetch(points, p + 1);
  vec4 m0 = texelFetch(point_data, p);
  vec4 m1 = texelFetch(point_data, p + 1);
  emit_hermite(s, p0, p1, m0, m1);
}
