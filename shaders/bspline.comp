#version 450
// Uniform cubic B-spline (docs/MATH.md section 5): approximating, C2. With reflected ends the curve
// starts and ends at the end points. CPU twin: src/cpu/bspline.cpp.
#extension GL_GOOGLE_include_directive : require
#include "common/chunk.glsl"
#include "common/sample.glsl"

void main() {
  segment_ref s;
  if (!locate_segment(s)) return;
  int p = int(s.point);
  // 1/6 [[-1, 3, -3, 1], [3, -6, 3, 0], [-3, 0, 3, 0], [1, 4, 1, 0]], rows u^3, u^2, u, 1.
  emit_matrix(s, vec4(-1.0, 3.0, -3.0, 1.0), vec4(3.0, -6.0, 3.0, 0.0), vec4(-3.0, 0.0, 3.0, 0.0),
              vec4(1.0, 4.0, 1.0, 0.0), 1.0 / 6.0, texelFetch(points, p), texelFetch(points, p + 1),
              texelFetch(points, p + 2), texelFetch(points, p + 3));
}
