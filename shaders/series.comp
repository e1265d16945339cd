#version 450
// Series on one abscissa (docs/MATH.md section 17, src/core/series.hpp). SOLVE: one invocation a
// series sweeps the natural spline's system, factored on the host, forward and back; its slopes
// go to `solved`. Otherwise one invocation a value: the query's interval and Hermite weights,
// computed on the host, times the series' two values and two slopes there, clamped to the two
// values where the query's word says so. Queries run along x (neighbouring invocations read
// neighbouring points), series along y. CPU twin: src/cpu/series.cpp.
#extension GL_GOOGLE_include_directive : require
#include "common/wire.h"
layout(local_size_x_id = VKI_CONSTANT_LOCAL_SIZE) in;
layout(constant_id = VKI_SERIES_CONSTANT_SOLVE) const uint SOLVE = 0u;

layout(set = 0, binding = VKI_SERIES_BINDING_Y) uniform samplerBuffer values;
layout(set = 0, binding = VKI_SERIES_BINDING_ROWS) uniform samplerBuffer rows;
layout(set = 0, binding = VKI_SERIES_BINDING_ENDS) uniform samplerBuffer ends;
layout(set = 0, binding = VKI_SERIES_BINDING_SLOPES) uniform samplerBuffer slopes;
layout(set = 0, binding = VKI_SERIES_BINDING_INTERVALS) uniform usamplerBuffer intervals;
layout(set = 0, binding = VKI_SERIES_BINDING_WEIGHTS) uniform samplerBuffer weights;
layout(set = 0, binding = VKI_SERIES_BINDING_SOLVED, r32f) uniform imageBuffer solved;
layout(set = 0, binding = VKI_SERIES_BINDING_OUT, r32f) writeonly uniform imageBuffer result;

// clang-format off
layout(push_constant) uniform series_constants {
  VKI_SERIES_CONSTANTS_BLOCK
} pc;
// clang-format on

const uint BOUNDED = 0x80000000u;

float y_at(int i) {
  return texelFetch(values, i).x;
}

void solve(uint s) {
  int n = int(pc.n), base = int(s) * n;
  precise float before = y_at(base + 1) - y_at(base);
  precise float after = y_at(base + 2) - y_at(base + 1);
  vec4 r = texelFetch(rows, 0);
  precise float t = r.x * before + r.y * after;
  precise float d = t + pc.end_weights.x * texelFetch(ends, int(2u * s)).x;
  imageStore(solved, base, vec4(d));
  float next = y_at(base + 2);  // y[i + 1] of row i - 1
  for (int i = 1; i < n - 1; ++i) {
    if (i > 1) {
      float y1 = y_at(base + i + 1);
      before = after;
      after = y1 - next;
      next = y1;
    }
    r = texelFetch(rows, i);
    t = r.x * before + r.y * after;
    d = t - r.z * d;
    imageStore(solved, base + i, vec4(d));
  }
  r = texelFetch(rows, n - 1);
  t = r.x * before + r.y * after;
  t = t + pc.end_weights.y * texelFetch(ends, int(2u * s + 1u)).x;
  d = t - r.z * d;
  imageStore(solved, base + n - 1, vec4(d));
  for (int i = n - 2; i >= 0; --i) {
    d = imageLoad(solved, base + i).x - texelFetch(rows, i).w * d;
    imageStore(solved, base + i, vec4(d));
  }
}

void main() {
  if (SOLVE != 0u) {
    uint s = gl_GlobalInvocationID.x;
    if (s < pc.series) solve(s);
    return;
  }
  uint q = pc.query_base + gl_GlobalInvocationID.x, s = gl_GlobalInvocationID.y;
  if (q >= pc.queries) return;
  uint word = texelFetch(intervals, int(q)).x;
  int p = int(s * pc.n + (word & ~BOUNDED));
  vec4 w = texelFetch(weights, int(q));
  float y0 = y_at(p), y1 = y_at(p + 1);
  precise float v = w.x * y0 + w.y * y1 + w.z * texelFetch(slopes, p).x + w.w * texelFetch(slopes, p + 1).x;
  if ((word & BOUNDED) != 0u) v = clamp(v, min(y0, y1), max(y0, y1));
  imageStore(result, int(s * pc.queries + q), vec4(v));
}
