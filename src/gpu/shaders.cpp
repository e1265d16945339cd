#include "gpu/shaders.hpp"

#include <cstdint>

// Generated into the build tree by vkinterp_compile_shaders (cmake/Shaders.cmake).
#include "bspline.spv.h"
#include "bspline_storage.spv.h"
#include "bspline_storage64.spv.h"
#include "cardinal.spv.h"
#include "cardinal_storage.spv.h"
#include "cardinal_storage64.spv.h"
#include "gradient.spv.h"
#include "hermite.spv.h"
#include "hermite_storage.spv.h"
#include "hermite_storage64.spv.h"
#include "kochanek_bartels.spv.h"
#include "kochanek_bartels_storage.spv.h"
#include "kochanek_bartels_storage64.spv.h"
#include "linear.spv.h"
#include "linear_storage.spv.h"
#include "linear_storage64.spv.h"
#include "matrix.spv.h"
#include "matrix_storage.spv.h"
#include "matrix_storage64.spv.h"
#include "monotone.spv.h"
#include "monotone_storage.spv.h"
#include "monotone_storage64.spv.h"
#include "natural.spv.h"
#include "natural_storage.spv.h"
#include "natural_storage64.spv.h"
#include "upscale.spv.h"

namespace vkinterp::detail {

namespace {

// Indexed by shader_id. The colour kernels have one build.
constexpr std::span<const std::uint32_t> texel_builds[shader_count] = {
    {vkinterp_spv_linear},   {vkinterp_spv_cardinal},         {vkinterp_spv_hermite},  {vkinterp_spv_bspline},
    {vkinterp_spv_matrix},   {vkinterp_spv_kochanek_bartels}, {vkinterp_spv_monotone}, {vkinterp_spv_natural},
    {vkinterp_spv_gradient}, {vkinterp_spv_upscale},
};
constexpr std::span<const std::uint32_t> storage_builds[shader_count] = {
    {vkinterp_spv_linear_storage},   {vkinterp_spv_cardinal_storage}, {vkinterp_spv_hermite_storage},
    {vkinterp_spv_bspline_storage},  {vkinterp_spv_matrix_storage},   {vkinterp_spv_kochanek_bartels_storage},
    {vkinterp_spv_monotone_storage}, {vkinterp_spv_natural_storage},  {vkinterp_spv_gradient},
    {vkinterp_spv_upscale},
};
constexpr std::span<const std::uint32_t> storage64_builds[shader_count] = {
    {vkinterp_spv_linear_storage64},   {vkinterp_spv_cardinal_storage64},
    {vkinterp_spv_hermite_storage64},  {vkinterp_spv_bspline_storage64},
    {vkinterp_spv_matrix_storage64},   {vkinterp_spv_kochanek_bartels_storage64},
    {vkinterp_spv_monotone_storage64}, {vkinterp_spv_natural_storage64},
    {vkinterp_spv_gradient},           {vkinterp_spv_upscale},
};

}  // namespace

std::span<const std::uint32_t> shader_code(shader_id id, output_binding output) noexcept {
  const auto i = static_cast<std::size_t>(id);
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
