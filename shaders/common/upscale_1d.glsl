// One axis of an upscale: the value between samples c0 and c1 at u in [0, 1), from the four
// samples around it at unit spacing. CPU twin: src/cpu/upscale.cpp.

// Ogniewski's limited tangent scale at a sample between the chords d0 and d1, per channel
// (docs/MATH.md section 7): min(1, |d0| / sigma, |d1| / sigma) with sigma the central difference,
// 0 where the channel turns or is flat on a side.
vec4 limited_scales(vec4 d0, vec4 d1) {
  vec4 scale = vec4(0.0);
  for (int k = 0; k < 4; ++k) {
    if (!((d0[k] > 0.0 && d1[k] > 0.0) || (d0[k] < 0.0 && d1[k] < 0.0))) continue;
    precise float central = abs((d0[k] + d1[k]) * 0.5);
    precise float a = min(abs(d0[k]) / central, abs(d1[k]) / central);
    scale[k] = min(1.0, a);
  }
  return scale;
}

vec4 artifact_free_1d(vec4 cm1, vec4 c0, vec4 c1, vec4 c2, float u) {
  precise vec4 dm = c0 - cm1;
  precise vec4 d = c1 - c0;
  precise vec4 dp = c2 - c1;
  vec4 a0 = limited_scales(dm, d);
  vec4 a1 = limited_scales(d, dp);
  precise vec4 m0 = a0 * ((c1 - cm1) * 0.5);
  precise vec4 m1 = a1 * ((c2 - c0) * 0.5);
  bool first = u <= 0.5;
  precise float b = first ? u : 1.0 - u;
  precise vec4 base = first ? c0 : c1;
  precise vec4 D = first ? d : -d;
  precise vec4 m = first ? m0 : -m1;
  precise vec4 K = first ? 1.0 + a0 - a1 : 1.0 + a1 - a0;
  precise float q = 3.0 * b * b - 4.0 * b * b * b;
  precise vec4 r = base + m * b + (D - m) * (b * b) + (K * D - m) * q;
  return r;
}

vec4 catmull_rom_1d(vec4 cm1, vec4 c0, vec4 c1, vec4 c2, float u) {
  precise vec4 m0 = (c1 - cm1) * 0.5;
  precise vec4 m1 = (c2 - c0) * 0.5;
  return hermite_1d(c0, c1, m0, m1, u);
}

vec4 linear_1d(vec4 c0, vec4 c1, float u) {
  precise vec4 r = c0 + (c1 - c0) * u;
  return r;
}
