#include "gpu/shaders.hpp"

#include <cstdint>

// Generated into the build tree by vkinterp_compile_shaders (cmake/Shaders.cmake): each includes
// the SPIR-V of every shader built with that suffix.
#include "shaders.spv.h"
#include "shaders_storage.spv.h"
#include "shaders_storage64.spv.h"

namespace vkinterp::detail {

namespace {

// Indexed by shader_id. The colour kernels have one build.
constexpr std::span<const std::uint32_t> texel_builds[] = {
#define VKINTERP_CURVE_SHADER(name) {vkinterp_spv_##name},
#define VKINTERP_IMAGE_SHADER(name) {vkinterp_spv_##name},
#include "core/kernels.def"
};
constexpr std::span<const std::uint32_t> storage_builds[] = {
#define VKINTERP_CURVE_SHADER(name) {vkinterp_spv_##name##_storage},
#define VKINTERP_IMAGE_SHADER(name) {vkinterp_spv_##name},
#include "core/kernels.def"
};
constexpr std::span<const std::uint32_t> storage64_builds[] = {
#define VKINTERP_CURVE_SHADER(name) {vkinterp_spv_##name##_storage64},
#define VKINTERP_IMAGE_SHADER(name) {vkinterp_spv_##name},
#include "core/kernels.def"
};
static_assert(std::size(texel_builds) == shader_count && std::size(storage_builds) == shader_count &&
              std::size(storage64_builds) == shader_count);

}  // namespace

std::span<const std::uint32_t> shader_code(shader_id id, output_binding output) noexcept {
  const auto i = static_cast<std::size_t>(id);
  // The surface kernel is an image shader with the curve kernels' three output builds.
  if (id == shader_id::surface && output == output_binding::storage_buffer) return vkinterp_spv_surface_storage;
  if (id == shader_id::surface && output == output_binding::storage_buffer_64) return vkinterp_spv_surface_storage64;
  switch (output) {
    case output_binding::storage_buffer:
      return storage_builds[i];
    case output_binding::storage_buffer_64:
      return storage64_builds[i];
    case output_binding::texel_buffer:
      break;
  }
  return texel_builds[i];
}

}  // namespace vkinterp::detail
