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
#include "upscale.spv.h"

namespace vkinterp::detail {

std::span<const std::uint32_t> shader_code(shader_id id, output_binding output) noexcept {
  if (output == output_binding::storage_buffer_64) {
    switch (id) {
      case shader_id::linear:
        return vkinterp_spv_linear_storage64;
      case shader_id::cardinal:
        return vkinterp_spv_cardinal_storage64;
      case shader_id::hermite:
        return vkinterp_spv_hermite_storage64;
      case shader_id::bspline:
        return vkinterp_spv_bspline_storage64;
      case shader_id::matrix:
        return vkinterp_spv_matrix_storage64;
      case shader_id::kochanek_bartels:
        return vkinterp_spv_kochanek_bartels_storage64;
      case shader_id::monotone:
        return vkinterp_spv_monotone_storage64;
      case shader_id::natural:
        return vkinterp_spv_natural_storage;
      case shader_id::gradient:
      case shader_id::upscale:
        break;
    }
  }
  if (output == output_binding::storage_buffer) {
    switch (id) {
      case shader_id::linear:
        return vkinterp_spv_linear_storage;
      case shader_id::cardinal:
        return vkinterp_spv_cardinal_storage;
      case shader_id::hermite:
        return vkinterp_spv_hermite_storage;
      case shader_id::bspline:
        return vkinterp_spv_bspline_storage;
      case shader_id::matrix:
        return vkinterp_spv_matrix_storage;
      case shader_id::kochanek_bartels:
        return vkinterp_spv_kochanek_bartels_storage;
      case shader_id::monotone:
        return vkinterp_spv_monotone_storage;
      case shader_id::natural:
        return vkinterp_spv_natural_storage;
      case shader_id::gradient:
      case shader_id::upscale:
        break;
    }
  }
  switch (id) {
    case shader_id::linear:
      return vkinterp_spv_linear;
    case shader_id::cardinal:
      return vkinterp_spv_cardinal;
    case shader_id::hermite:
      return vkinterp_spv_hermite;
    case shader_id::bspline:
      return vkinterp_spv_bspline;
    case shader_id::matrix:
      return vkinterp_spv_matrix;
    case shader_id::kochanek_bartels:
      return vkinterp_spv_kochanek_bartels;
    case shader_id::monotone:
      return vkinterp_spv_monotone;
    case shader_id::natural:
      return vkinterp_spv_natural;
    case shader_id::gradient:
      return vkinterp_spv_gradient;
    case shader_id::upscale:
      return vkinterp_spv_upscale;
  }
  return {};
}

}  // namespace vkinterp::detail
