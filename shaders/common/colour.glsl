// sRGB encoding and OKLab (Ottosson 2020, "A perceptual color space for image processing"),
// from basic operations only (common/ieee_math.glsl). CPU twin: src/colour/colour.cpp.
// Negative values are extended symmetrically (as CSS Color 4 does), so out-of-gamut colours
// survive a round trip.

#include "common/wire.h"
const uint space_srgb = VKI_SPACE_SRGB;
const uint space_linear = VKI_SPACE_LINEAR;
const uint space_oklab = VKI_SPACE_OKLAB;

float srgb_decode(float c) {
  float a = abs(c);
  precise float r = a <= 0.04045 ? a / 12.92 : ieee_pow((a + 0.055) / 1.055, 2.4);
  return c < 0.0 ? -r : r;
}

float srgb_encode(float c) {
  float a = abs(c);
  precise float r = a <= 0.0031308 ? 12.92 * a : 1.055 * ieee_pow(a, 0.416666667) - 0.055;
  return c < 0.0 ? -r : r;
}

float signed_cbrt(float x) {
  float r = ieee_pow(abs(x), 0.333333333);
  return x < 0.0 ? -r : r;
}

vec3 linear_to_oklab(vec3 c) {
  precise float l = 0.4122214708 * c.r + 0.5363325363 * c.g + 0.0514459929 * c.b;
  precise float m = 0.2119034982 * c.r + 0.6806995451 * c.g + 0.1073969566 * c.b;
  precise float s = 0.0883024619 * c.r + 0.2817188376 * c.g + 0.6299787005 * c.b;
  float l_ = signed_cbrt(l), m_ = signed_cbrt(m), s_ = signed_cbrt(s);
  precise float L = 0.2104542553 * l_ + 0.7936177850 * m_ - 0.0040720468 * s_;
  precise float A = 1.9779984951 * l_ - 2.4285922050 * m_ + 0.4505937099 * s_;
  precise float B = 0.0259040371 * l_ + 0.7827717662 * m_ - 0.8086757660 * s_;
  return vec3(L, A, B);
}

vec3 oklab_to_linear(vec3 c) {
  precise float l_ = c.x + 0.3963377774 * c.y + 0.2158037573 * c.z;
  precise float m_ = c.x - 0.1055613458 * c.y - 0.0638541728 * c.z;
  precise float s_ = c.x - 0.0894841775 * c.y - 1.2914855480 * c.z;
  precise float l = l_ * l_ * l_, m = m_ * m_ * m_, s = s_ * s_ * s_;
  precise float r = 4.0767416621 * l - 3.3077115913 * m + 0.2309699292 * s;
  precise float g = -1.2684380046 * l + 2.6097574011 * m - 0.3413193965 * s;
  precise float b = -0.0041960863 * l - 0.7034186147 * m + 1.7076147010 * s;
  return vec3(r, g, b);
}

vec4 from_srgb(vec4 c, uint space) {
  if (space == space_srgb) return c;
  vec3 linear = vec3(srgb_decode(c.r), srgb_decode(c.g), srgb_decode(c.b));
  if (space == space_linear) return vec4(linear, c.a);
  return vec4(linear_to_oklab(linear), c.a);
}

vec4 to_srgb(vec4 c, uint space) {
  if (space == space_srgb) return c;
  vec3 linear = space == space_linear ? c.rgb : oklab_to_linear(c.rgb);
  return vec4(srgb_encode(linear.r), srgb_encode(linear.g), srgb_encode(linear.b), c.a);
}
