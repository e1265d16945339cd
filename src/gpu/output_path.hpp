#pragma once
// Which output build the kernels of an engine use: the one asked for, or the one measured on the
// context (once per context, or read from a pipeline cache file).
#include <memory>

#include "gpu/shaders.hpp"
#include "vkinterp/context.hpp"
#include "vkinterp/gpu_evaluator.hpp"

namespace vkinterp::gpu {

// Times each build the device can run on one curve job; the fastest (output_path.cpp).
detail::output_binding measure_output(const std::shared_ptr<context>& ctx);

// `asked`, or for output_binding::measured the context's measurement: from `file_tuning` (a
// pipeline cache file's, 0 for none) where the context has none yet, else measured now. Throws
// input_error naming `caller` for storage_buffer_64 on a device without shaderInt64.
detail::output_binding chosen_output(const std::shared_ptr<context>& ctx, output_binding asked, const char* caller,
                                     std::uint32_t file_tuning = 0);

}  // namespace vkinterp::gpu
