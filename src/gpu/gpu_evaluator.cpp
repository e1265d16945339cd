// The Vulkan curve engine: construction, the evaluator's hooks, the pipeline cache file and
// the factory (gpu/vulkan_evaluator.hpp lists where the rest lives).
#include <algorithm>
#include <exception>
#include <string>
#include <utility>

#include <fmt/format.h>

#include "core/replace_file.hpp"
#include "gpu/output_path.hpp"
#include "gpu/vulkan_evaluator.hpp"
#include "vkinterp/error.hpp"

namespace vkinterp::gpu {

vulkan_evaluator::vulkan_evaluator(std::shared_ptr<context> ctx, const gpu_options& options,
                                   detail::output_binding output, detail::cache_file file)
    : ctx_(std::move(ctx)), st_(detail::state_of(*ctx_)), vk_(st_.vk), device_(st_.device), out_(output) {
  const device_limits& lim = st_.info.limits;
  local_size_ =
      std::min({preferred_local_size, lim.max_compute_work_group_size[0], lim.max_compute_work_group_invocations});
  // Rows of one binding; a storage buffer's range may start up to one alignment early.
  const std::uint64_t early = out_ != detail::output_binding::texel_buffer ? job_alignment() : 0;
  max_elements_ = std::min<std::uint64_t>(lim.max_texel_buffer_elements,
                                          (lim.max_storage_buffer_range - early) / sizeof(glm::vec4));
  output_type_ = detail::choose_memory_type(st_, VK_MEMORY_PROPERTY_HOST_CACHED_BIT);
  input_type_ = detail::choose_memory_type(st_, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
  create_layouts();
  create_slots();
  open_pipeline_cache(options, std::move(file));
  // Stage where the host-visible memory the kernels would read is not device-local but the
  // device has device-local memory: a discrete GPU without mappable video memory.
  bool device_local_exists = false;
  for (std::uint32_t i = 0; i < st_.memory.memoryTypeCount; ++i) {
    device_local_exists |= (st_.memory.memoryTypes[i].propertyFlags & VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT) != 0;
  }
  const bool input_local =
      (st_.memory.memoryTypes[input_type_].propertyFlags & VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT) != 0;
  staging_ = options.force_staging || (device_local_exists && !input_local);
  job_cache_->keep = options.reused_jobs;
  job_cache_->keep_bytes = default_budget();
}

vulkan_evaluator::~vulkan_evaluator() {
  abandon_pending();
  // Jobs still running use the pipelines.
  std::lock_guard lock(mutex_);
  for (const auto& weak : jobs_) {
    if (auto job = weak.lock()) job->retire();
  }
  save_pipeline_cache();
}

bool vulkan_evaluator::run_series(const detail::series_plan& plan, const eval_options& options, float* out) {
  return detail::watch_device(st_, [&] {
    abandon_pending();
    if (!series_) series_ = std::make_unique<series_runner>(st_, cache_.get());
    const std::uint64_t budget = options.memory_budget ? options.memory_budget : default_budget();
    stats_.chunks = series_->run(plan, out, budget, options.cancel, stats_.device_seconds);
    stats_.buffer_bytes = buffer_bytes() + series_->buffer_bytes();
    return stats_.chunks != 0;
  });
}

void vulkan_evaluator::run(const batch& b, const detail::prepared_inputs& prepared, const eval_options& options,
                           sample_sink& sink) {
  if (stats_.device_seconds < 0 && st_.info.limits.timestamps) stats_.device_seconds = 0.0;
  detail::watch_device(st_, [&] {
    try {
      evaluate_runs(b, prepared, options, sink);
    } catch (...) {
      abandon_pending();
      throw;
    }
  });
}

void vulkan_evaluator::warn(const std::string& message) const {
  if (warning_) warning_(message);
}

void vulkan_evaluator::open_pipeline_cache(const gpu_options& options, detail::cache_file file) {
  cache_path_ = options.pipeline_cache;
  warning_ = options.warning;
  if (!file.why.empty()) warn(fmt::format("pipeline cache '{}' ignored: {}", cache_path_, file.why));
  file_tuning_ = file.tuning;
  const std::vector<char>& data = file.data;
  VkPipelineCacheCreateInfo info{VK_STRUCTURE_TYPE_PIPELINE_CACHE_CREATE_INFO};
  info.initialDataSize = data.size();
  info.pInitialData = data.empty() ? nullptr : data.data();
  VkPipelineCache cache = VK_NULL_HANDLE;
  check(vk_.vkCreatePipelineCache(device_, &info, nullptr, &cache), "vkCreatePipelineCache");
  cache_ = {vk_, device_, cache};
}

void vulkan_evaluator::save_pipeline_cache() noexcept {
  if (cache_path_.empty() || !cache_ || st_.lost.load()) return;
  try {
    std::size_t size = 0;
    check(vk_.vkGetPipelineCacheData(device_, cache_.get(), &size, nullptr), "vkGetPipelineCacheData");
    std::vector<char> data(size);
    check(vk_.vkGetPipelineCacheData(device_, cache_.get(), &size, data.data()), "vkGetPipelineCacheData");
    data.resize(size);
    std::uint32_t tuning = file_tuning_;
    {
      std::lock_guard lock(st_.tuning_mutex);
      if (st_.measured_output) tuning = st_.measured_output;
    }
    const std::vector<char> file = detail::wrap_pipeline_cache(detail::identity_of(st_), data, tuning);
    // Only a cache (or nothing, or an empty file) is replaced: never the job, an output or a
    // device that the path names by mistake. A link is followed to the file it names.
    std::string why;
    const std::string target = detail::cache_write_target(cache_path_, why);
    if (target.empty()) {
      warn_noexcept("pipeline cache '{}' not written: {}", cache_path_, why);
      return;
    }
    detail::replacement_file out(target, "pipeline cache");
    out.write(file.data(), file.size());
    out.commit();
  } catch (const detail::replace_error& e) {
    warn_noexcept("pipeline cache '{}' not written: {}", cache_path_, e.reason());
  } catch (const std::exception& e) {
    warn_noexcept("pipeline cache '{}' not written: {}", cache_path_, e.what());
  } catch (...) {
    warn_noexcept("pipeline cache '{}' not written", cache_path_);
  }
}

}  // namespace vkinterp::gpu

namespace vkinterp {

const char* to_string(output_binding b) noexcept {
  switch (b) {
    case output_binding::measured:
      return "measured";
    case output_binding::texel_buffer:
      return "texel_buffer";
    case output_binding::storage_buffer:
      return "storage_buffer";
    case output_binding::storage_buffer_64:
      return "storage_buffer_64";
  }
  return "?";
}

ticket gpu_evaluator::submit(const batch& b, const eval_options& options) {
  validate(b);
  const std::unique_lock<std::mutex> lock = entry_lock();
  return submit_valid(b, options);
}

ticket gpu_evaluator::submit(const validated_batch& b, const eval_options& options) {
  const std::unique_lock<std::mutex> lock = entry_lock();
  return submit_valid(b.get(), options);
}

recorded_job gpu_evaluator::prepare_record(const batch& b, const eval_options& options) {
  validate(b);
  const std::unique_lock<std::mutex> lock = entry_lock();
  return prepare_record_valid(b, options);
}

recorded_job gpu_evaluator::prepare_record(const validated_batch& b, const eval_options& options) {
  const std::unique_lock<std::mutex> lock = entry_lock();
  return prepare_record_valid(b.get(), options);
}

std::unique_ptr<gpu_evaluator> make_gpu_evaluator(std::shared_ptr<context> ctx, const gpu_options& options) {
  if (!ctx) throw input_error("make_gpu_evaluator: the context is null");
  detail::context_state& st = detail::state_of(*ctx);
  detail::throw_if_lost(st);
  return detail::watch_device(st, [&] {
    // Read once: its tuning may decide the path, its data goes to the driver.
    detail::cache_file file =
        options.pipeline_cache.empty() ? detail::cache_file{} : detail::read_cache_file(st, options.pipeline_cache);
    const detail::output_binding path =
        gpu::chosen_output(ctx, options.output_binding, "make_gpu_evaluator",
                           file.data.empty() ? 0u : static_cast<std::uint32_t>(file.tuning));
    return std::make_unique<gpu::vulkan_evaluator>(ctx, options, path, std::move(file));
  });
}

}  // namespace vkinterp
