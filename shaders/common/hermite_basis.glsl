// The Hermite basis and the sum of four vectors by weights, shared by the curve kernels
// (common/sample.glsl) and the surface kernel; the includer defines DERIVATIVES, the orders of
// derivative the weights carry. CPU twin: src/cpu/segment.hpp.

struct weights {
  vec4 w;    // the basis at u
  vec4 dw;   // d/du
  vec4 ddw;  // d2/du2
};

// Hermite basis of (P0, P1, m0, m1): h00 = 1 - h01, h01 = u^2 (3 - 2u), h10 = u (u - 1)^2,
// h11 = u^2 (u - 1). At u = 0 and u = 1 every value is exactly 0 or 1, so the segment passes
// through P0 and P1 exactly, with derivatives exactly m0 and m1.
// Every intermediate is `precise` (no contraction into FMA): the CPU twin rounds the same way.
weights hermite_weights(float u) {
  weights r;
  precise float um1 = u - 1.0;
  precise float h01 = u * u * (3.0 - 2.0 * u);
  precise float h00 = 1.0 - h01;
  precise float h10 = u * um1 * um1;
  precise float h11 = u * u * um1;
  r.w = vec4(h00, h01, h10, h11);
  if (DERIVATIVES >= 1u) {
    precise float d00 = 6.0 * u * um1;  // h00' = 6u (u - 1) = -h01'
    precise float d10 = um1 * (3.0 * u - 1.0);
    precise float d11 = u * (3.0 * u - 2.0);
    r.dw = vec4(d00, -d00, d10, d11);
  }
  if (DERIVATIVES >= 2u) {
    precise float e00 = 12.0 * u - 6.0;  // h00'' = 12u - 6 = -h01''
    precise float e10 = 6.0 * u - 4.0;
    precise float e11 = 6.0 * u - 2.0;
    r.ddw = vec4(e00, -e00, e10, e11);
  }
  return r;
}

vec4 combine(vec4 w, vec4 v0, vec4 v1, vec4 v2, vec4 v3) {
  precise vec4 r = w.x * v0 + w.y * v1 + w.z * v2 + w.w * v3;
  return r;
}
