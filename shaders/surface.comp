#version 450
// Tensor-product bicubic surfaces (docs/SURFACES.md, docs/MATH.md section 13): one invocation per
// sample finds its piece, its patch and its (u, v), and sums the patch's 16 Hermite-form vectors
// with the Hermite basis along u, then along v. Every family comes in that form from the host
// (src/surface/surface.cpp). CPU twin: src/cpu/surface.cpp.
#extension GL_GOOGLE_include_directive : require
#include "common/wire.h"
layout(local_size_x_id = VKI_CONSTANT_LOCAL_SIZE) in;
layout(constant_id = VKI_SURFACE_CONSTANT_DERIVATIVES) const uint OUTPUT_DERIVATIVES = 0u;
layout(constant_id = VKI_SURFACE_CONSTANT_NORMALS) const uint NORMALS = 0u;
// The orders the weights carry: normals need the first.
const uint DERIVATIVES = (NORMALS != 0u && OUTPUT_DERIVATIVES == 0u) ? 1u : OUTPUT_DERIVATIVES;

layout(std430, set = 0, binding = VKI_SURFACE_BINDING_PIECES) readonly buffer pieces_block {
  uvec4 pieces[];
};
layout(std430, set = 0, binding = VKI_SURFACE_BINDING_GEOMETRY) readonly buffer geometry_block {
  vec4 geometry[];
};
layout(std430, set = 0, binding = VKI_SURFACE_BINDING_PARAMETERS) readonly buffer parameters_block {
  float parameters[];
};
layout(std430, set = 0, binding = VKI_SURFACE_BINDING_PAIRS) readonly buffer pairs_block {
  uvec4 pairs[];
};
layout(std430, set = 0, binding = VKI_SURFACE_BINDING_POSITION) writeonly buffer position_block {
  vec4 out_position[];
};
layout(std430, set = 0, binding = VKI_SURFACE_BINDING_SU) writeonly buffer su_block {
  vec4 out_su[];
};
layout(std430, set = 0, binding = VKI_SURFACE_BINDING_SV) writeonly buffer sv_block {
  vec4 out_sv[];
};
layout(std430, set = 0, binding = VKI_SURFACE_BINDING_SUU) writeonly buffer suu_block {
  vec4 out_suu[];
};
layout(std430, set = 0, binding = VKI_SURFACE_BINDING_SUV) writeonly buffer suv_block {
  vec4 out_suv[];
};
layout(std430, set = 0, binding = VKI_SURFACE_BINDING_SVV) writeonly buffer svv_block {
  vec4 out_svv[];
};
layout(std430, set = 0, binding = VKI_SURFACE_BINDING_NORMAL) writeonly buffer normal_block {
  vec4 out_normal[];
};

// clang-format off
layout(push_constant) uniform surface_constants {
  VKI_SURFACE_CONSTANTS_BLOCK
} pc;
// clang-format on

#include "common/hermite_basis.glsl"

// The second-derivative weights alone, for a degenerate normal when DERIVATIVES < 2.
vec4 hermite_second(float u) {
  precise float e00 = 12.0 * u - 6.0;
  precise float e10 = 6.0 * u - 4.0;
  precise float e11 = 6.0 * u - 2.0;
  return vec4(e00, -e00, e10, e11);
}

vec4 cross3(vec4 a, vec4 b) {
  precise float x = a.y * b.z - a.z * b.y;
  precise float y = a.z * b.x - a.x * b.z;
  precise float z = a.x * b.y - a.y * b.x;
  return vec4(x, y, z, 0.0);
}

// n / |n|, scaled by its largest component first so that no square underflows; false where n is 0.
bool unit(vec4 n, out vec4 r) {
  r = vec4(0.0);
  float m = max(max(abs(n.x), abs(n.y)), abs(n.z));
  if (!(m > 0.0)) return false;
  precise vec4 s = n / m;
  precise float len = sqrt(s.x * s.x + s.y * s.y + s.z * s.z);
  precise vec4 q = s / len;
  r = vec4(q.xyz, 0.0);
  return true;
}

void main() {
  uint l = gl_GlobalInvocationID.y * pc.row_width + gl_GlobalInvocationID.x;
  if (l >= pc.sample_count) return;
  // The last piece that starts at or before l.
  uint lo = 0u, hi = pc.piece_count - 1u;
  while (lo < hi) {
    uint mid = (lo + hi + 1u) >> 1;
    if (pieces[VKI_PIECE_TEXELS * mid].x <= l) {
      lo = mid;
    } else {
      hi = mid - 1u;
    }
  }
  uvec4 t0 = pieces[VKI_PIECE_TEXELS * lo], t1 = pieces[VKI_PIECE_TEXELS * lo + 1u],
        t2 = pieces[VKI_PIECE_TEXELS * lo + 2u];
  uint q = l - t0.x;
  uint pu = t0.z;
  uint i, j;
  float u, v;
  if (t0.y == 0u) {  // at_uv pairs
    uvec4 p = pairs[t2.y + t1.x + q];
    j = p.x;
    i = p.y;
    u = uintBitsToFloat(p.z);
    v = uintBitsToFloat(p.w);
  } else {
    uint r = t1.x + q / t0.y, c = q % t0.y;
    j = min(c / t1.y, pu - 1u);
    i = min(r / t1.z, t0.w - 1u);
    u = parameters[t2.y + c - j * t1.y];
    v = parameters[t2.y + t1.y + 1u + r - i * t1.z];
    i -= t1.w;
  }
  uint g = t2.x + (i * pu + j) * 16u;

  bool first = DERIVATIVES >= 1u, second = DERIVATIVES >= 2u;
  weights bu = hermite_weights(u), bv = hermite_weights(v);
  vec4 qv[4], qd[4], qdd[4];
  for (uint b = 0u; b < 4u; ++b) {
    vec4 r0 = geometry[g + 4u * b], r1 = geometry[g + 4u * b + 1u], r2 = geometry[g + 4u * b + 2u],
         r3 = geometry[g + 4u * b + 3u];
    qv[b] = combine(bu.w, r0, r1, r2, r3);
    qd[b] = first ? combine(bu.dw, r0, r1, r2, r3) : vec4(0.0);
    qdd[b] = second ? combine(bu.ddw, r0, r1, r2, r3) : vec4(0.0);
  }
  out_position[l] = combine(bv.w, qv[0], qv[1], qv[2], qv[3]);
  vec4 su = vec4(0.0), sv = vec4(0.0), suu = vec4(0.0), suv = vec4(0.0), svv = vec4(0.0);
  if (first) {
    su = combine(bv.w, qd[0], qd[1], qd[2], qd[3]);
    sv = combine(bv.dw, qv[0], qv[1], qv[2], qv[3]);
  }
  if (second) {
    suu = combine(bv.w, qdd[0], qdd[1], qdd[2], qdd[3]);
    suv = combine(bv.dw, qd[0], qd[1], qd[2], qd[3]);
    svv = combine(bv.ddw, qv[0], qv[1], qv[2], qv[3]);
  }
  if (OUTPUT_DERIVATIVES >= 1u) {
    out_su[l] = su;
    out_sv[l] = sv;
  }
  if (OUTPUT_DERIVATIVES >= 2u) {
    out_suu[l] = suu;
    out_suv[l] = suv;
    out_svv[l] = svv;
  }
  if (NORMALS != 0u) {
    vec4 n;
    if (!unit(cross3(su, sv), n)) {
      // d/du + d/dv of Su x Sv: the limit direction at a pole or a cusp.
      if (!second) {
        vec4 ddu = hermite_second(u), ddv = hermite_second(v);
        vec4 e[4];
        for (uint b = 0u; b < 4u; ++b) {
          e[b] = combine(ddu, geometry[g + 4u * b], geometry[g + 4u * b + 1u], geometry[g + 4u * b + 2u],
                         geometry[g + 4u * b + 3u]);
        }
        suu = combine(bv.w, e[0], e[1], e[2], e[3]);
        suv = combine(bv.dw, qd[0], qd[1], qd[2], qd[3]);
        svv = combine(ddv, qv[0], qv[1], qv[2], qv[3]);
      }
      precise vec4 f = cross3(suu, sv) + cross3(su, suv) + cross3(suv, sv) + cross3(su, svv);
      if (!unit(f, n)) n = vec4(0.0, 0.0, 1.0, 0.0);
    }
    out_normal[l] = n;
  }
}
