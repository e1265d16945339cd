// Bindings, specialization constants and the packed chunk layout shared by the curve kernels
// (the numbers are those of common/wire.h; src/core/chunking.hpp describes the layout;
// src/cpu/segment.hpp is the CPU twin).

#include "common/wire.h"

layout(local_size_x_id = VKI_CONSTANT_LOCAL_SIZE) in;
// S samples per segment, B samples per invocation (blocks of one segment), derivative order,
// and the sampling mode (VKI_MODE_*).
layout(constant_id = VKI_CONSTANT_S) const uint S = 8u;
layout(constant_id = VKI_CONSTANT_B) const uint B = 8u;
layout(constant_id = VKI_CONSTANT_DERIVATIVES) const uint DERIVATIVES = 0u;
layout(constant_id = VKI_CONSTANT_MODE) const uint MODE = VKI_MODE_PER_SEGMENT;
// A kernel's compile-time variant (VKI_VARIANT_*): its own bits (cardinal.comp: the knot
// exponent), where an entry of the dispatch takes a given end tangent, and for a dispatch of
// group records (below). SIMD drivers such as lavapipe run both sides of a branch, so what no
// entry needs is left out of the build.
layout(constant_id = VKI_CONSTANT_VARIANT) const uint VARIANT = 0u;
// The bits of u = k / S for k < S, segments of one block (S <= 16), as the host's correctly
// rounded float division gives them: a device may round a division differently (Vulkan allows
// 2.5 ULP) or multiply by 1 / S instead, which is another number for some k (docs/PRECISION.md).
// clang-format off
layout(constant_id = VKI_CONSTANT_U_BITS + 0) const uint U_BITS_0 = 0u;
layout(constant_id = VKI_CONSTANT_U_BITS + 1) const uint U_BITS_1 = 0u;
layout(constant_id = VKI_CONSTANT_U_BITS + 2) const uint U_BITS_2 = 0u;
layout(constant_id = VKI_CONSTANT_U_BITS + 3) const uint U_BITS_3 = 0u;
layout(constant_id = VKI_CONSTANT_U_BITS + 4) const uint U_BITS_4 = 0u;
layout(constant_id = VKI_CONSTANT_U_BITS + 5) const uint U_BITS_5 = 0u;
layout(constant_id = VKI_CONSTANT_U_BITS + 6) const uint U_BITS_6 = 0u;
layout(constant_id = VKI_CONSTANT_U_BITS + 7) const uint U_BITS_7 = 0u;
layout(constant_id = VKI_CONSTANT_U_BITS + 8) const uint U_BITS_8 = 0u;
layout(constant_id = VKI_CONSTANT_U_BITS + 9) const uint U_BITS_9 = 0u;
layout(constant_id = VKI_CONSTANT_U_BITS + 10) const uint U_BITS_10 = 0u;
layout(constant_id = VKI_CONSTANT_U_BITS + 11) const uint U_BITS_11 = 0u;
layout(constant_id = VKI_CONSTANT_U_BITS + 12) const uint U_BITS_12 = 0u;
layout(constant_id = VKI_CONSTANT_U_BITS + 13) const uint U_BITS_13 = 0u;
layout(constant_id = VKI_CONSTANT_U_BITS + 14) const uint U_BITS_14 = 0u;
layout(constant_id = VKI_CONSTANT_U_BITS + 15) const uint U_BITS_15 = 0u;
// clang-format on
layout(constant_id = VKI_CONSTANT_ROW_COMPONENTS) const uint ROW_COMPONENTS = 0u;
const uint KERNEL_VARIANT = VARIANT & VKI_VARIANT_KERNEL_MASK;
const bool END_TANGENTS = (VARIANT & VKI_VARIANT_END_TANGENTS) != 0u;
const bool GROUPED = (VARIANT & VKI_VARIANT_GROUPED) != 0u;
const uint BLOCKS = (S + B - 1u) / B;

layout(set = 0, binding = VKI_BINDING_TABLE) uniform usamplerBuffer table;    // (point, row, lc | bits, tension)
layout(set = 0, binding = VKI_BINDING_CURVES) uniform usamplerBuffer curves;  // 2 texels per curve
layout(set = 0, binding = VKI_BINDING_POINTS) uniform samplerBuffer points;
layout(set = 0, binding = VKI_BINDING_POINT_DATA) uniform samplerBuffer point_data;  // tangents, or (t, c, b, 0)
layout(set = 0, binding = VKI_BINDING_PARAMS) uniform samplerBuffer params;          // matrix rows, end tangents
layout(set = 0, binding = VKI_BINDING_AT) uniform usamplerBuffer at;                 // explicit (segment, bits of u)
// The results: position, d/du, d2/du2, one vec4 a row. Three builds of every kernel: storage
// texel buffers; (VKINTERP_STORAGE_OUTPUT) storage buffers, which lavapipe writes about 1.5x as
// fast in these kernels; and (also VKINTERP_STORE_64) storage buffers written in two 64-bit
// words a row, the same bits, for drivers that store each component separately (lavapipe: about
// 1.3x again). The engine measures which build a device runs fastest.
#ifdef VKINTERP_STORAGE_OUTPUT
#ifdef VKINTERP_STORE_64
#extension GL_ARB_gpu_shader_int64 : require
#define ROW u64vec2
#define ROW_VALUE(v) u64vec2(packUint2x32(floatBitsToUint((v).xy)), packUint2x32(floatBitsToUint((v).zw)))
#else
#define ROW vec4
#define ROW_VALUE(v) (v)
#endif
layout(set = 0, binding = VKI_BINDING_POSITION) writeonly buffer position_rows {
  ROW rows[];
}
out_position;
layout(set = 0, binding = VKI_BINDING_FIRST) writeonly buffer first_rows {
  ROW rows[];
}
out_first;
layout(set = 0, binding = VKI_BINDING_SECOND) writeonly buffer second_rows {
  ROW rows[];
}
out_second;
#define STORE_ROW(out, k, row, value) store_row(k, row, value)
#define VKI_PACKED_ROWS
#else
layout(set = 0, binding = VKI_BINDING_POSITION, rgba32f) uniform writeonly imageBuffer out_position;
layout(set = 0, binding = VKI_BINDING_FIRST, rgba32f) uniform writeonly imageBuffer out_first;
layout(set = 0, binding = VKI_BINDING_SECOND, rgba32f) uniform writeonly imageBuffer out_second;
#define STORE_ROW(out, k, row, value) imageStore(out, int(pc.row_base[k] + (row)), (value))
#endif

// This dispatch's section of the table (the entries of one kernel) and the row base of each
// output binding: position, d/du, d2/du2.
// clang-format off
layout(push_constant) uniform chunk_constants {
  VKI_CHUNK_CONSTANTS
} pc;
// clang-format on

#ifdef VKI_PACKED_ROWS
// Packed rows (ROW_COMPONENTS floats, no padding) through the same bindings seen as 32-bit words
// and, in the 64-bit build, 64-bit words, so that a row takes as few stores as its alignment
// allows: lavapipe's cost is per store and per component.
layout(set = 0, binding = VKI_BINDING_POSITION) writeonly buffer position_words {
  uint words[];
}
position_packed;
layout(set = 0, binding = VKI_BINDING_FIRST) writeonly buffer first_words {
  uint words[];
}
first_packed;
layout(set = 0, binding = VKI_BINDING_SECOND) writeonly buffer second_words {
  uint words[];
}
second_packed;
#ifdef VKINTERP_STORE_64
layout(set = 0, binding = VKI_BINDING_POSITION) writeonly buffer position_pairs {
  uint64_t pairs[];
}
position_pairs_;
layout(set = 0, binding = VKI_BINDING_FIRST) writeonly buffer first_pairs {
  uint64_t pairs[];
}
first_pairs_;
layout(set = 0, binding = VKI_BINDING_SECOND) writeonly buffer second_pairs {
  uint64_t pairs[];
}
second_pairs_;
#endif

// Float w of output k (a constant at every call).
void store_float(uint k, uint w, float v) {
  uint bits = floatBitsToUint(v);
  if (k == 0u) {
    position_packed.words[w] = bits;
  } else if (k == 1u) {
    first_packed.words[w] = bits;
  } else {
    second_packed.words[w] = bits;
  }
}

// Floats 2i and 2i + 1 of output k.
void store_pair(uint k, uint i, vec2 v) {
#ifdef VKINTERP_STORE_64
  uint64_t bits = packUint2x32(floatBitsToUint(v));
  if (k == 0u) {
    position_pairs_.pairs[i] = bits;
  } else if (k == 1u) {
    first_pairs_.pairs[i] = bits;
  } else {
    second_pairs_.pairs[i] = bits;
  }
#else
  store_float(k, 2u * i, v.x);
  store_float(k, 2u * i + 1u, v.y);
#endif
}

// Row `row` of output k: a vec4, or ROW_COMPONENTS floats from float pc.row_base[k] + row *
// ROW_COMPONENTS on (even for 2 and 4 components: the host aligns them so). Three floats take a
// pair and a float, the pair first or last by the row's parity, without a branch.
void store_row(uint k, uint row, vec4 value) {
  if (ROW_COMPONENTS == 0u) {
    if (k == 0u) {
      out_position.rows[pc.row_base[0] + row] = ROW_VALUE(value);
    } else if (k == 1u) {
      out_first.rows[pc.row_base[1] + row] = ROW_VALUE(value);
    } else {
      out_second.rows[pc.row_base[2] + row] = ROW_VALUE(value);
    }
    return;
  }
  uint w = pc.row_base[k] + row * ROW_COMPONENTS;
  if (ROW_COMPONENTS == 1u) {
    store_float(k, w, value.x);
  } else if (ROW_COMPONENTS == 2u) {
    store_pair(k, w >> 1u, value.xy);
  } else if (ROW_COMPONENTS == 3u) {
    bool odd = (w & 1u) != 0u;
    store_pair(k, (w + 1u) >> 1u, odd ? value.yz : value.xy);
    store_float(k, odd ? w : w + 2u, odd ? value.x : value.z);
  } else {
    store_pair(k, w >> 1u, value.xy);
    store_pair(k, (w >> 1u) + 1u, value.zw);
  }
}
#endif

const uint entry_start_tangent = VKI_ENTRY_START_TANGENT;
const uint entry_end_tangent = VKI_ENTRY_END_TANGENT;
const uint entry_first = VKI_ENTRY_FIRST;
const uint entry_last = VKI_ENTRY_LAST;
const uint entry_curve_mask = VKI_ENTRY_CURVE_MASK;

struct segment_ref {
  uint point;  // index of the segment's first point (P[j-1] or P[j], by kernel)
  uint row;    // output row of its sample at u = 0, or of the explicit sample
  uint block;  // which B samples of the segment this invocation writes (mode 0)
  bool first;  // the curve's first segment
  bool last;   // the curve's last segment: in mode 0 also writes the sample at u = 1
  float u;     // mode 1: the sample's local parameter
  float tension;
  uint curve;  // lc
  uint flags;  // the entry's bits
};

// False for the invocations past the end of the section.
bool locate_segment(out segment_ref s) {
  if (GROUPED) {
    // One record per work group: its invocations take the consecutive segments of one curve
    // that follow the record's (points and rows one segment apart), none of them the curve's
    // last or one with a given tangent, and every invocation has one (no bounds test, no
    // closing sample, no fetch per invocation beyond the record).
    uvec4 e = texelFetch(table, int(pc.table_begin + gl_WorkGroupID.x));
    uint i = gl_LocalInvocationID.x;
    s.point = e.x + i;
    s.row = e.y + i * S;
    s.block = 0u;
    s.curve = e.z & entry_curve_mask;
    s.flags = 0u;
    s.first = false;
    s.last = false;
    s.tension = uintBitsToFloat(e.w);
    s.u = 0.0;
    return true;
  }
  uint invocation = gl_GlobalInvocationID.x;
  uint l = MODE == VKI_MODE_PER_SEGMENT ? invocation / BLOCKS : invocation;
  s.block = invocation - l * (MODE == VKI_MODE_PER_SEGMENT ? BLOCKS : 1u);
  if (l >= pc.table_count) return false;
  uint t = pc.table_begin + l;
  // One fetch: what a segment needs, resolved when the chunk was packed.
  uvec4 e = texelFetch(table, int(t));
  s.point = e.x;
  s.row = e.y;
  s.curve = e.z & entry_curve_mask;
  s.flags = e.z;
  s.first = (e.z & entry_first) != 0u;
  s.last = (e.z & entry_last) != 0u;
  s.tension = uintBitsToFloat(e.w);
  s.u = MODE == VKI_MODE_PER_SEGMENT ? 0.0 : uintBitsToFloat(texelFetch(at, int(t)).y);
  return true;
}

// From the curve record, for the kernels that need it.
float knot_exponent(segment_ref s) {
  return uintBitsToFloat(texelFetch(curves, int(2u * s.curve + 1u)).y);
}
uint curve_params(segment_ref s) {
  return texelFetch(curves, int(2u * s.curve)).w;
}

// The given tangents at the ends of an open curve replace the computed ones.
void apply_end_tangents(segment_ref s, inout vec4 m0, inout vec4 m1) {
  if (!END_TANGENTS) return;
  if ((s.flags & entry_start_tangent) != 0u) m0 = texelFetch(params, int(curve_params(s)));
  if ((s.flags & entry_end_tangent) != 0u) m1 = texelFetch(params, int(curve_params(s) + 1u));
}
