#version 450
// Image upscaling (docs/COLOUR.md), separably in two passes over a band of input rows
// (premultiplied, in the interpolation space): PASS 0 interpolates each input row at every
// output column into `between`; PASS 1 interpolates down the columns of `between` at every
// output row and finishes the pixel. Nearest, linear, Catmull-Rom, or the artifact-free scheme
// with one limited tangent per sample per axis. CPU twin: src/cpu/upscale.cpp.
#extension GL_GOOGLE_include_directive : require
#include "common/wire.h"
layout(local_size_x_id = VKI_CONSTANT_LOCAL_SIZE) in;
layout(constant_id = VKI_CONSTANT_METHOD) const uint METHOD = VKI_UPSCALE_ARTIFACT_FREE;
layout(constant_id = VKI_CONSTANT_SPACE) const uint SPACE = VKI_SPACE_LINEAR;
layout(constant_id = VKI_CONSTANT_PASS) const uint PASS = 0u;  // 0 along the rows, 1 down the columns
layout(constant_id = VKI_CONSTANT_BITS16) const uint BITS16 = 0u;
layout(constant_id = VKI_CONSTANT_RAW) const uint RAW = 0u;
layout(constant_id = VKI_CONSTANT_GAMUT) const uint GAMUT = VKI_GAMUT_CLIP;
layout(constant_id = VKI_CONSTANT_SOURCE8) const uint SOURCE8 = 0u;

layout(set = 0, binding = VKI_BINDING_SOURCE) uniform samplerBuffer source;  // input rows [band_first, ...)
// SOURCE8: the input's 8-bit sRGB pixels (R in the low byte), decoded by the table in `stops`:
// texel v is (the channel value v in the interpolation space, v / 255).
layout(set = 0, binding = VKI_BINDING_SOURCE8) uniform usamplerBuffer source8;
layout(set = 0, binding = VKI_BINDING_STOPS) uniform samplerBuffer decode8;
layout(set = 0, binding = VKI_BINDING_OUT8, r32ui) uniform writeonly uimageBuffer out8;
layout(set = 0, binding = VKI_BINDING_OUT16, rg32ui) uniform writeonly uimageBuffer out16;
layout(set = 0, binding = VKI_BINDING_RAW, rgba32f) uniform writeonly imageBuffer out_raw;
layout(set = 0, binding = VKI_BINDING_COUNTER) buffer clip_counter {
  uint clipped;
};
// (band rows, out_width): input rows [band_first, ...) at the output columns
layout(set = 0, binding = VKI_BINDING_BETWEEN, rgba32f) uniform imageBuffer between;

// clang-format off
layout(push_constant) uniform upscale_constants {
  VKI_UPSCALE_CONSTANTS
} pc;
// clang-format on

// The includes build on each other in this order.
// clang-format off
#include "common/ieee_math.glsl"
#include "common/colour.glsl"
#include "common/pixel.glsl"
#include "common/hermite_1d.glsl"
#include "common/upscale_1d.glsl"
// clang-format on

vec4 source_at(int x, uint band_row) {
  x = clamp(x, 0, int(pc.in_width) - 1);
  if (SOURCE8 != 0u) {
    // As the host decodes an image for upscale(): each channel's value, premultiplied by alpha.
    uint word = texelFetch(source8, int(pc.source_offset + band_row * pc.in_width) + x).x;
    float r = texelFetch(decode8, int(word & 0xffu)).x, g = texelFetch(decode8, int((word >> 8) & 0xffu)).x,
          b = texelFetch(decode8, int((word >> 16) & 0xffu)).x, a = texelFetch(decode8, int(word >> 24)).y;
    precise vec4 c = vec4(r * a, g * a, b * a, a);
    return c;
  }
  return texelFetch(source, int(band_row * pc.in_width) + x);
}

// The band row of input row y, clamped to the image like every tap.
uint band_row_of(int y) {
  return uint(clamp(y, 0, int(pc.in_height) - 1) - int(pc.band_first));
}

vec4 between_at(uint x, int y) {
  return imageLoad(between, int(band_row_of(y) * pc.out_width + x));
}

void along_rows(uint x, uint band_row) {
  precise float s = (float(x) + 0.5) * pc.ratio.x - 0.5;
  vec4 v;
  if (METHOD == VKI_UPSCALE_NEAREST) {
    v = source_at(int(floor(s + 0.5)), band_row);
  } else {
    precise float f0 = floor(s);
    int x0 = int(f0);
    precise float u = s - f0;
    if (METHOD == VKI_UPSCALE_LINEAR) {
      v = linear_1d(source_at(x0, band_row), source_at(x0 + 1, band_row), u);
    } else {
      vec4 cm1 = source_at(x0 - 1, band_row), c0 = source_at(x0, band_row), c1 = source_at(x0 + 1, band_row),
           c2 = source_at(x0 + 2, band_row);
      v = METHOD == VKI_UPSCALE_CUBIC ? catmull_rom_1d(cm1, c0, c1, c2, u) : artifact_free_1d(cm1, c0, c1, c2, u);
    }
  }
  imageStore(between, int(band_row * pc.out_width + x), v);
}

void down_columns(uint x, uint row) {
  precise float s = (float(pc.first_row + row) + 0.5) * pc.ratio.y - 0.5;
  vec4 v;
  if (METHOD == VKI_UPSCALE_NEAREST) {
    v = between_at(x, int(floor(s + 0.5)));
  } else {
    precise float f0 = floor(s);
    int y0 = int(f0);
    precise float u = s - f0;
    if (METHOD == VKI_UPSCALE_LINEAR) {
      v = linear_1d(between_at(x, y0), between_at(x, y0 + 1), u);
    } else {
      vec4 rm1 = between_at(x, y0 - 1), r0 = between_at(x, y0), r1 = between_at(x, y0 + 1), r2 = between_at(x, y0 + 2);
      v = METHOD == VKI_UPSCALE_CUBIC ? catmull_rom_1d(rm1, r0, r1, r2, u) : artifact_free_1d(rm1, r0, r1, r2, u);
    }
  }
  uint n;
  vec4 c = finish_pixel(v, SPACE, GAMUT, n);
  uint index = row * pc.out_width + x;
  if (RAW != 0u) imageStore(out_raw, int(index), c);
  if (n > 0u) atomicAdd(clipped, n);
  if (BITS16 != 0u) {
    imageStore(out16, int(index), uvec4(pack16(c), 0u, 0u));
  } else {
    imageStore(out8, int(index), uvec4(pack8(c), 0u, 0u, 0u));
  }
}

void main() {
  uint x = gl_GlobalInvocationID.x, row = gl_GlobalInvocationID.y;
  if (x >= pc.out_width || row >= pc.rows) return;
  if (PASS == 0u) {
    along_rows(x, row);
  } else {
    down_columns(x, row);
  }
}
