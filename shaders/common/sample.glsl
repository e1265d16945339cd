// Sampling a segment given as four vectors and the weights of a basis (docs/MATH.md sections 2, 5):
// F(u) = w0 v0 + w1 v1 + w2 v2 + w3 v3, and its derivatives with the weights' derivatives.
// CPU twin: src/cpu/segment.hpp.

#include "common/hermite_basis.glsl"

// The basis of the 4x4 matrix `scale` M (rows u^3, u^2, u, 1; columns the four vectors), by
// Horner, scaled last so that a matrix of small integers stays exact until then.
weights matrix_weights(vec4 m3, vec4 m2, vec4 m1, vec4 m0, float scale, float u) {
  weights r;
  precise vec4 w = (((m3 * u + m2) * u + m1) * u + m0) * scale;
  r.w = w;
  if (DERIVATIVES >= 1u) {
    precise vec4 dw = ((3.0 * m3 * u + 2.0 * m2) * u + m1) * scale;
    r.dw = dw;
  }
  if (DERIVATIVES >= 2u) {
    precise vec4 ddw = (6.0 * m3 * u + 2.0 * m2) * scale;
    r.ddw = ddw;
  }
  return r;
}

void store_sample(uint row, weights wt, vec4 v0, vec4 v1, vec4 v2, vec4 v3) {
  STORE_ROW(out_position, 0, row, combine(wt.w, v0, v1, v2, v3));
  if (DERIVATIVES >= 1u) STORE_ROW(out_first, 1, row, combine(wt.dw, v0, v1, v2, v3));
  if (DERIVATIVES >= 2u) STORE_ROW(out_second, 2, row, combine(wt.ddw, v0, v1, v2, v3));
}

// The parameter of sample k < S: from the host's bits where a segment is one block, else divided
// here (correctly rounded on lavapipe; within 2.5 ULP elsewhere).
float sample_u(uint k) {
  if (BLOCKS == 1u) {
    // A chain of selects, not an indexed constant array: lavapipe gives such an array to every
    // invocation and fills it each time, which cost the derivative kernels two thirds of their
    // speed.
    uint bits = U_BITS_15;
    bits = k == 14u ? U_BITS_14 : bits;
    bits = k == 13u ? U_BITS_13 : bits;
    bits = k == 12u ? U_BITS_12 : bits;
    bits = k == 11u ? U_BITS_11 : bits;
    bits = k == 10u ? U_BITS_10 : bits;
    bits = k == 9u ? U_BITS_9 : bits;
    bits = k == 8u ? U_BITS_8 : bits;
    bits = k == 7u ? U_BITS_7 : bits;
    bits = k == 6u ? U_BITS_6 : bits;
    bits = k == 5u ? U_BITS_5 : bits;
    bits = k == 4u ? U_BITS_4 : bits;
    bits = k == 3u ? U_BITS_3 : bits;
    bits = k == 2u ? U_BITS_2 : bits;
    bits = k == 1u ? U_BITS_1 : bits;
    bits = k == 0u ? U_BITS_0 : bits;
    return uintBitsToFloat(bits);
  }
  precise float u = float(k) / float(S);
  return u;
}

// Writes this invocation's samples of a Hermite-form segment: a block of B in mode 0 (and the
// closing u = 1 on the curve's last segment), the one explicit sample in mode 1.
void emit_hermite(segment_ref s, vec4 p0, vec4 p1, vec4 m0, vec4 m1) {
  if (MODE == VKI_MODE_EXPLICIT) {
    store_sample(s.row, hermite_weights(s.u), p0, p1, m0, m1);
    return;
  }
  uint k0 = s.block * B;
  for (uint i = 0u; i < B; ++i) {
    uint k = k0 + i;
    if (k < S) store_sample(s.row + k, hermite_weights(sample_u(k)), p0, p1, m0, m1);
  }
  if (s.last && s.block == BLOCKS - 1u) store_sample(s.row + S, hermite_weights(1.0), p0, p1, m0, m1);
}

// emit_hermite with each position clamped to [lo, hi] per component (monotone: the range of the
// segment's two points, which the rounding of the basis may leave by an ULP).
void store_sample_within(uint row, weights wt, vec4 p0, vec4 p1, vec4 m0, vec4 m1, vec4 lo, vec4 hi) {
  STORE_ROW(out_position, 0, row, clamp(combine(wt.w, p0, p1, m0, m1), lo, hi));
  if (DERIVATIVES >= 1u) STORE_ROW(out_first, 1, row, combine(wt.dw, p0, p1, m0, m1));
  if (DERIVATIVES >= 2u) STORE_ROW(out_second, 2, row, combine(wt.ddw, p0, p1, m0, m1));
}

void emit_hermite_within(segment_ref s, vec4 p0, vec4 p1, vec4 m0, vec4 m1, vec4 lo, vec4 hi) {
  if (MODE == VKI_MODE_EXPLICIT) {
    store_sample_within(s.row, hermite_weights(s.u), p0, p1, m0, m1, lo, hi);
    return;
  }
  uint k0 = s.block * B;
  for (uint i = 0u; i < B; ++i) {
    uint k = k0 + i;
    if (k < S) store_sample_within(s.row + k, hermite_weights(sample_u(k)), p0, p1, m0, m1, lo, hi);
  }
  if (s.last && s.block == BLOCKS - 1u) store_sample_within(s.row + S, hermite_weights(1.0), p0, p1, m0, m1, lo, hi);
}

// The same for a segment in matrix form: the basis rows m3 (u^3) .. m0 (1), times `scale`,
// weight v0..v3.
void emit_matrix(segment_ref s, vec4 m3, vec4 m2, vec4 m1, vec4 m0, float scale, vec4 v0, vec4 v1, vec4 v2, vec4 v3) {
  if (MODE == VKI_MODE_EXPLICIT) {
    store_sample(s.row, matrix_weights(m3, m2, m1, m0, scale, s.u), v0, v1, v2, v3);
    return;
  }
  uint k0 = s.block * B;
  for (uint i = 0u; i < B; ++i) {
    uint k = k0 + i;
    if (k < S) store_sample(s.row + k, matrix_weights(m3, m2, m1, m0, scale, sample_u(k)), v0, v1, v2, v3);
  }
  if (s.last && s.block == BLOCKS - 1u) {
    store_sample(s.row + S, matrix_weights(m3, m2, m1, m0, scale, 1.0), v0, v1, v2, v3);
  }
}
