#pragma once
// A gradient or an upscale resolved for the kernels: validated, with its stop table or its
// input converted, shared by both image back ends.

#include <atomic>
#include <cstdint>
#include <vector>

#include <glm/vec4.hpp>

#include "colour/stop_table.hpp"
#include "vkinterp/error.hpp"
#include "vkinterp/image.hpp"

namespace vkinterp::detail {

// Throws cancelled_error when the caller's flag is set.
inline void throw_if_cancelled(const std::atomic<bool>* cancel) {
  if (cancel && cancel->load(std::memory_order_relaxed)) throw cancelled_error();
}

struct gradient_job {
  const gradient_spec* spec = nullptr;
  stop_table table;
  // Linear: t = dot(p - origin, axis); radial: t = |(p - origin) * axis| (a circle when axis.x = axis.y).
  glm::vec2 origin{0, 0}, axis{0, 0};
};

// Validates a gradient (input_error naming the field) and resolves it for the kernels; the job
// points at `spec`.
gradient_job make_gradient_job(const gradient_spec& spec);

struct upscale_job {
  const upscale_spec* spec = nullptr;
  std::uint32_t in_width = 0, in_height = 0, out_width = 0, out_height = 0;
  std::vector<glm::vec4> input;  // premultiplied, in the interpolation space
  int bits = 8;
};

// Validates an upscale of a width x height image of `bits` (input_error naming the field) and
// sizes its output; the input is left empty. The job points at `spec`.
upscale_job make_upscale_job(std::uint32_t width, std::uint32_t height, int bits, const upscale_spec& spec);

// One pixel of an upscale's input (4 channels of 0..top, sRGB-encoded, straight alpha) as the
// kernels take it: in `space`, premultiplied.
glm::vec4 decode_pixel(const std::uint16_t* rgba, float top, colour_space space);

}  // namespace vkinterp::detail
