#pragma once
// Series on one abscissa on the device (core/series.hpp, shaders/series.comp): the Vulkan
// engine's run_series. Chunks of whole series go through one set of host-visible buffers: the
// values (and the slopes, or the end values for a solve) copied in, the natural solve and the
// values' dispatches, the values copied out. Where every series fits one chunk and the device
// imports host memory, the values, the slopes and the results are read and written in place.

#include <array>
#include <atomic>
#include <cstdint>

#include "core/series.hpp"
#include "core/wire.hpp"
#include "gpu/context_state.hpp"
#include "gpu/handles.hpp"
#include "gpu/resources.hpp"

namespace vkinterp::gpu {

class series_runner {
 public:
  // Pipelines go through `cache` (the engine's pipeline cache, or VK_NULL_HANDLE).
  series_runner(detail::context_state& st, VkPipelineCache cache);

  // Evaluates `plan` into `out` (plan.series * plan.queries floats) in chunks of at most
  // `budget` bytes of buffers, and returns the number of chunks; 0, with nothing evaluated, where
  // one series does not fit the budget or the device's bindings. Adds the kernels' time to
  // `device_seconds` where the device has timestamps (from 0 where it is negative).
  std::uint64_t run(const detail::series_plan& plan, float* out, std::uint64_t budget, const std::atomic<bool>* cancel,
                    double& device_seconds);
  // The bytes of the buffers it keeps for the next evaluation.
  std::uint64_t buffer_bytes() const;

 private:
  enum binding : std::uint32_t {
    b_y = VKI_SERIES_BINDING_Y,
    b_rows = VKI_SERIES_BINDING_ROWS,
    b_ends = VKI_SERIES_BINDING_ENDS,
    b_slopes = VKI_SERIES_BINDING_SLOPES,
    b_intervals = VKI_SERIES_BINDING_INTERVALS,
    b_weights = VKI_SERIES_BINDING_WEIGHTS,
    b_solved = VKI_SERIES_BINDING_SOLVED,
    b_out = VKI_SERIES_BINDING_OUT,
    binding_count = VKI_SERIES_BINDINGS
  };
  struct buffer {
    detail::mapped_buffer storage;
    detail::unique_buffer_view view;  // destroyed first (and replaced first: ensure())
    std::uint64_t capacity = 0;       // elements
  };

  // The most series a chunk holds; 0 where not even one fits.
  std::uint64_t chunk_series(const detail::series_plan& plan, std::uint64_t budget) const;
  // Grows binding b's buffer (the slopes' serves b_solved too) to `elements` and points the
  // descriptors at it.
  void ensure(std::uint32_t b, std::uint64_t elements);
  VkPipeline pipeline(bool solve);
  // Records and submits the chunk's dispatches with the descriptors of `set`, and waits for them.
  void dispatch(const detail::series_plan& plan, std::uint32_t series, VkDescriptorSet set, double& device_seconds);
  // The whole plan in one chunk with the values, the slopes (but a solve's) and `out` imported
  // (VK_EXT_external_memory_host) through in_place_ (the rest through the buffers, filled);
  // false, with nothing done, where the device does not take the arrays.
  bool run_in_place(const detail::series_plan& plan, float* out, double& device_seconds);
  // Copies the plan's rows, intervals and weights into their buffers (grown to fit).
  void fill_shared(const detail::series_plan& plan);

  detail::context_state& st_;
  const detail::vk_dispatch& vk_;
  VkDevice device_;
  VkPipelineCache cache_;
  std::uint32_t memory_type_ = 0;
  detail::unique_descriptor_set_layout set_layout_;
  detail::unique_pipeline_layout pipeline_layout_;
  detail::single_set set_;
  detail::single_set in_place_;  // run_in_place's descriptors, written at each use
  detail::one_shot_commands commands_;
  detail::unique_shader_module module_;
  std::array<detail::unique_pipeline, 2> pipelines_;  // values, solve
  std::array<buffer, binding_count> buffers_;
  detail::unique_buffer_view solved_view_;  // the slopes' buffer as binding b_solved
};

}  // namespace vkinterp::gpu
