#version 450
// A user-supplied 4x4 basis matrix applied to P-1, P0, P1, P2 (docs/MATH.md section 5: the
// "own creation of interpolation methods" of Ogniewski's lecture on interpolation splines).
// CPU twin: src/cpu/matrix.cpp.
#extension GL_GOOGLE_include_directive : require
#include "common/chunk.glsl"
#include "common/sample.glsl"

void main() {
  segment_ref s;
  if (!locate_segment(s)) return;
  int p = int(s.point);
  int q = int(curve_params(s));
  emit_matrix(s, texelFetch(params, q), texelFetch(params, q + 1), texelFetch(params, q + 2), texelFetch(params, q + 3),
              1.0, texelFetch(points, p), texelFetch(points, p + 1), texelFetch(points, p + 2),
              texelFetch(points, p + 3));
}
