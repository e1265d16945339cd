#pragma once
// The SPIR-V of the compute shaders in shaders/, compiled by glslang at build time.

#include <cstddef>
#include <cstdint>
#include <iterator>
#include <span>

#include "core/wire.hpp"

namespace vkinterp::detail {

// The curve kernels' shaders, the natural-spline solve, and the colour kernels: the shaders of
// core/kernels.def, in its order.
enum class shader_id : std::uint8_t {
#define VKINTERP_CURVE_SHADER(name) name,
#define VKINTERP_IMAGE_SHADER(name) name,
#include "core/kernels.def"
};
inline constexpr bool shader_has_output_builds[] = {
#define VKINTERP_CURVE_SHADER(name) true,
#define VKINTERP_IMAGE_SHADER(name) false,
#include "core/kernels.def"
};
inline constexpr std::size_t shader_count = std::size(shader_has_output_builds);

// How the curve kernels and the natural-spline solve write their results: storage texel buffers
// (imageStore), storage buffers, or storage buffers in 64-bit words. The colour kernels have one
// build.
enum class output_binding : std::uint8_t { texel_buffer, storage_buffer, storage_buffer_64 };

// An output path as the context and the pipeline cache file keep a measurement of it: 0 none
// yet, else 1 + the path.
inline constexpr std::uint32_t tuning_of(output_binding b) noexcept {
  return static_cast<std::uint32_t>(b) + 1;
}
inline constexpr std::uint32_t largest_tuning = tuning_of(output_binding::storage_buffer_64);
inline constexpr output_binding binding_of_tuning(std::uint32_t tuning) noexcept {
  return static_cast<output_binding>(tuning - 1);
}

std::span<const std::uint32_t> shader_code(shader_id id, output_binding output = output_binding::texel_buffer) noexcept;

}  // namespace vkinterp::detail
