#pragma once
// The wire layout between the host and the kernels (shaders/common/wire.h, which the shaders
// include too) as C++: the values come from there, never from here.

#include <array>
#include <cstdint>

#include "../../shaders/common/wire.h"
#include "vkinterp/colour.hpp"
#include "vkinterp/image.hpp"

namespace vkinterp::detail::wire {

// The curve kernels' bindings, in binding order.
enum binding : std::uint32_t {
  table = VKI_BINDING_TABLE,
  curves = VKI_BINDING_CURVES,
  points = VKI_BINDING_POINTS,
  point_data = VKI_BINDING_POINT_DATA,
  params = VKI_BINDING_PARAMS,
  at = VKI_BINDING_AT,
  abscissae = VKI_BINDING_ABSCISSAE,
  position = VKI_BINDING_POSITION,
  first = VKI_BINDING_FIRST,
  second = VKI_BINDING_SECOND,
};
inline constexpr std::uint32_t curve_bindings = VKI_CURVE_BINDINGS;
static_assert(table == 0 && curves == 1 && points == 2 && point_data == 3 && params == 4 && at == 5 && abscissae == 6 &&
                  position == 7 && first == 8 && second == 9 && curve_bindings == 10,
              "the engine indexes its bindings 0..9 in this order, outputs last");

inline constexpr std::uint32_t constant_local_size = VKI_CONSTANT_LOCAL_SIZE;
inline constexpr std::uint32_t constant_s = VKI_CONSTANT_S;
inline constexpr std::uint32_t constant_b = VKI_CONSTANT_B;
inline constexpr std::uint32_t constant_derivatives = VKI_CONSTANT_DERIVATIVES;
inline constexpr std::uint32_t constant_mode = VKI_CONSTANT_MODE;
inline constexpr std::uint32_t constant_variant = VKI_CONSTANT_VARIANT;
inline constexpr std::uint32_t constant_u_bits = VKI_CONSTANT_U_BITS;
inline constexpr std::uint32_t u_bits_count = VKI_U_BITS_COUNT;
inline constexpr std::uint32_t constant_row_components = VKI_CONSTANT_ROW_COMPONENTS;
inline constexpr std::uint32_t curve_constants = VKI_CURVE_CONSTANTS;
static_assert(constant_u_bits + u_bits_count == constant_row_components &&
              constant_row_components + 1 == curve_constants);

inline constexpr std::uint32_t mode_per_segment = VKI_MODE_PER_SEGMENT;
inline constexpr std::uint32_t mode_explicit = VKI_MODE_EXPLICIT;

inline constexpr std::uint32_t variant_uniform = VKI_VARIANT_UNIFORM;
inline constexpr std::uint32_t variant_knots = VKI_VARIANT_KNOTS;
inline constexpr std::uint32_t variant_centripetal = VKI_VARIANT_CENTRIPETAL;
inline constexpr std::uint32_t variant_chordal = VKI_VARIANT_CHORDAL;
inline constexpr std::uint32_t variant_linear = VKI_VARIANT_LINEAR;
inline constexpr std::uint32_t variant_search = VKI_VARIANT_SEARCH;
inline constexpr std::uint32_t variant_end_tangents = VKI_VARIANT_END_TANGENTS;
inline constexpr std::uint32_t variant_grouped = VKI_VARIANT_GROUPED;
inline constexpr std::uint32_t variant_natural_reduce = VKI_VARIANT_NATURAL_REDUCE;
inline constexpr std::uint32_t variant_natural_blocks = VKI_VARIANT_NATURAL_BLOCKS;

inline constexpr std::uint32_t entry_start_tangent = VKI_ENTRY_START_TANGENT;
inline constexpr std::uint32_t entry_end_tangent = VKI_ENTRY_END_TANGENT;
inline constexpr std::uint32_t entry_first = VKI_ENTRY_FIRST;
inline constexpr std::uint32_t entry_last = VKI_ENTRY_LAST;
inline constexpr std::uint32_t entry_curve_mask = VKI_ENTRY_CURVE_MASK;

inline constexpr std::uint32_t curve_flag_start_tangent = VKI_CURVE_FLAG_START_TANGENT;
inline constexpr std::uint32_t curve_flag_end_tangent = VKI_CURVE_FLAG_END_TANGENT;
inline constexpr std::uint32_t curve_flag_closed = VKI_CURVE_FLAG_CLOSED;
inline constexpr std::uint32_t curve_flag_bounded = VKI_CURVE_FLAG_BOUNDED;
inline constexpr std::uint32_t curve_flag_abscissae = VKI_CURVE_FLAG_ABSCISSAE;
inline constexpr std::uint32_t curve_flag_not_a_knot = VKI_CURVE_FLAG_NOT_A_KNOT;
inline constexpr std::uint32_t curve_flag_not_a_knot_end = VKI_CURVE_FLAG_NOT_A_KNOT_END;
inline constexpr std::uint32_t curve_flag_end_values = VKI_CURVE_FLAG_END_VALUES;
inline constexpr std::uint32_t extrapolate_clamp = VKI_EXTRAPOLATE_CLAMP;
inline constexpr std::uint32_t extrapolate_linear = VKI_EXTRAPOLATE_LINEAR;
inline constexpr std::uint32_t extrapolate_cubic = VKI_EXTRAPOLATE_CUBIC;

struct chunk_constants {
  VKI_CHUNK_CONSTANTS
};
static_assert(sizeof(chunk_constants) == 20, "std430: five 32-bit words");

// The image kernels.
enum image_binding : std::uint32_t {
  stops = VKI_BINDING_STOPS,
  source = VKI_BINDING_SOURCE,
  out8 = VKI_BINDING_OUT8,
  out16 = VKI_BINDING_OUT16,
  raw = VKI_BINDING_RAW,
  counter = VKI_BINDING_COUNTER,
  between = VKI_BINDING_BETWEEN,
  source8 = VKI_BINDING_SOURCE8,
};
inline constexpr std::uint32_t image_bindings = VKI_IMAGE_BINDINGS;
static_assert(stops == 0 && source == 1 && out8 == 2 && out16 == 3 && raw == 4 && counter == 5 && between == 6 &&
                  source8 == 7 && image_bindings == 8,
              "the image engine indexes its bindings 0..7 in this order");

inline constexpr std::uint32_t constant_method = VKI_CONSTANT_METHOD;
inline constexpr std::uint32_t constant_space = VKI_CONSTANT_SPACE;
inline constexpr std::uint32_t constant_gamut = VKI_CONSTANT_GAMUT;
inline constexpr std::uint32_t constant_shape = VKI_CONSTANT_SHAPE;
inline constexpr std::uint32_t constant_pass = VKI_CONSTANT_PASS;
inline constexpr std::uint32_t constant_spread = VKI_CONSTANT_SPREAD;
inline constexpr std::uint32_t constant_bits16 = VKI_CONSTANT_BITS16;
inline constexpr std::uint32_t constant_raw = VKI_CONSTANT_RAW;
inline constexpr std::uint32_t constant_source8 = VKI_CONSTANT_SOURCE8;
inline constexpr std::uint32_t image_constants = VKI_IMAGE_CONSTANTS;

struct gradient_constants {
  VKI_GRADIENT_CONSTANTS
};
struct upscale_constants {
  VKI_UPSCALE_CONSTANTS
};
static_assert(sizeof(gradient_constants) == 40 && sizeof(upscale_constants) == 40,
              "std430: 32-bit words, each vec2 at a multiple of 8 bytes");

// The surface kernel.
struct surface_constants {
  VKI_SURFACE_CONSTANTS_BLOCK
};
static_assert(sizeof(surface_constants) == 40, "std430: ten 32-bit words");

// The series kernels.
struct series_constants {
  VKI_SERIES_CONSTANTS_BLOCK
};
static_assert(sizeof(series_constants) == 24, "std430: six 32-bit words");

// The enums the image kernels switch on, by the numbers the kernels give them.
template <class E>
constexpr std::uint32_t value(E e) noexcept {
  return static_cast<std::uint32_t>(e);
}
static_assert(value(colour_space::srgb) == VKI_SPACE_SRGB && value(colour_space::linear) == VKI_SPACE_LINEAR &&
              value(colour_space::oklab) == VKI_SPACE_OKLAB && value(colour_space::oklch) == VKI_SPACE_OKLCH &&
              value(colour_space::lab) == VKI_SPACE_LAB && value(colour_space::lch) == VKI_SPACE_LCH &&
              value(colour_space::hsl) == VKI_SPACE_HSL && value(colour_space::hwb) == VKI_SPACE_HWB &&
              value(colour_space::display_p3) == VKI_SPACE_DISPLAY_P3 &&
              value(colour_space::a98_rgb) == VKI_SPACE_A98_RGB &&
              value(colour_space::prophoto_rgb) == VKI_SPACE_PROPHOTO_RGB &&
              value(colour_space::rec2020) == VKI_SPACE_REC2020 && value(colour_space::xyz_d65) == VKI_SPACE_XYZ_D65 &&
              value(colour_space::xyz_d50) == VKI_SPACE_XYZ_D50 && colour_space_count == 14);
static_assert(value(gamut_mapping::clip) == VKI_GAMUT_CLIP && value(gamut_mapping::css) == VKI_GAMUT_CSS);
static_assert(value(colour_method::linear) == VKI_METHOD_LINEAR && value(colour_method::cubic) == VKI_METHOD_CUBIC &&
              value(colour_method::trigonometric) == VKI_METHOD_TRIGONOMETRIC &&
              value(colour_method::smoothstep) == VKI_METHOD_SMOOTHSTEP &&
              value(colour_method::cosine) == VKI_METHOD_COSINE &&
              value(colour_method::artifact_free) == VKI_METHOD_ARTIFACT_FREE &&
              value(colour_method::monotone) == VKI_METHOD_MONOTONE &&
              value(colour_method::artifact_free_direction) == VKI_METHOD_ARTIFACT_FREE_DIRECTION &&
              colour_method_count == 8);
static_assert(value(gradient_shape::linear) == VKI_SHAPE_LINEAR && value(gradient_shape::radial) == VKI_SHAPE_RADIAL);
static_assert(value(gradient_spread::pad) == VKI_SPREAD_PAD && value(gradient_spread::repeat) == VKI_SPREAD_REPEAT &&
              value(gradient_spread::reflect) == VKI_SPREAD_REFLECT);
static_assert(value(upscale_method::nearest) == VKI_UPSCALE_NEAREST &&
              value(upscale_method::linear) == VKI_UPSCALE_LINEAR &&
              value(upscale_method::cubic) == VKI_UPSCALE_CUBIC &&
              value(upscale_method::artifact_free) == VKI_UPSCALE_ARTIFACT_FREE);

}  // namespace vkinterp::detail::wire
