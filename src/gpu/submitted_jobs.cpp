// submit(): a job in buffers of its own (reused from finished jobs where one fits), every chunk
// packed at its offsets and submitted at once, waited for through its ticket.
#include <algorithm>
#include <cstring>
#include <memory>

#include <fmt/format.h>

#include "gpu/vulkan_evaluator.hpp"
#include "vkinterp/error.hpp"

namespace vkinterp::gpu {

ticket vulkan_evaluator::submit_valid(const batch& b, const eval_options& options) {
  const detail::prepared_inputs prepared = checked_prepare(b, options);
  return detail::watch_device(st_, [&] { return ticket(make_job(b, prepared, options)); });
}

detail::job_plan vulkan_evaluator::plan_job(const batch& b, const eval_options& options) {
  const batch_layout layout(b);
  const int d = options.derivatives;
  detail::job_plan plan;
  plan.total_samples = layout.total_samples();
  plan.derivatives = d;
  const VkDeviceSize align = job_alignment();
  for (const run_plan& rp : plan_runs(b, options, false, /*streamed=*/false)) {
    detail::chunk_planner planner(b, layout, rp.r, rp.cap);
    detail::chunk c;
    while (planner.next(c)) {
      detail::job_plan::chunk_layout l;
      l.r = rp.r;
      l.blocks = rp.blocks;
      l.group = group_size(rp.r, rp.blocks, c);
      l.c = c;
      const bool explicit_rows = rp.r.explicit_samples();
      std::uint64_t elements[binding_count] = {};
      elements[b_table] = c.entries;
      elements[b_at] = explicit_rows ? c.entries : 1;
      elements[b_curves] = 2 * c.curves;
      elements[b_points] = c.points;
      elements[b_point_data] = c.points;
      elements[b_abscissae] = c.points;
      elements[b_params] = c.params;
      elements[b_position] = c.samples;
      elements[b_first] = d >= 1 ? c.samples : 1;
      elements[b_second] = d >= 2 ? c.samples : 1;
      for (std::uint32_t k = 0; k < binding_count; ++k) {
        VkDeviceSize& end = k < first_output ? plan.input_bytes : plan.output_bytes;
        l.elements[k] = std::max<std::uint64_t>(elements[k], 1);
        l.at[k] = (end + align - 1) / align * align;
        end = l.at[k] + l.elements[k] * element_size(k);
      }
      plan.chunks.push_back(std::move(l));
    }
  }
  return plan;
}

VkDeviceSize vulkan_evaluator::job_alignment() const {
  VkDeviceSize a = std::max<VkDeviceSize>(st_.info.limits.min_texel_buffer_offset_alignment, 16);
  if (out_ != detail::output_binding::texel_buffer) {
    a = std::max<VkDeviceSize>(a, st_.info.limits.min_storage_buffer_offset_alignment);
  }
  return a;
}

void vulkan_evaluator::pack_job(const batch& b, const detail::prepared_inputs& prepared, detail::job_plan& plan,
                                unsigned char* inputs) {
  for (detail::job_plan::chunk_layout& l : plan.chunks) {
    auto at = [&](std::uint32_t k) { return inputs + l.at[k]; };
    if (l.r.explicit_samples()) l.rows.resize(l.c.samples);  // packing gives them in row order
    l.ranges = detail::pack_chunk(
        b, prepared, l.r, l.c,
        {reinterpret_cast<glm::uvec4*>(at(b_table)), reinterpret_cast<sample_parameter*>(at(b_at)),
         reinterpret_cast<glm::uvec4*>(at(b_curves)), reinterpret_cast<glm::vec4*>(at(b_points)),
         reinterpret_cast<glm::vec4*>(at(b_point_data)), reinterpret_cast<glm::vec4*>(at(b_params)),
         reinterpret_cast<float*>(at(b_abscissae)), l.r.explicit_samples() ? l.rows.data() : nullptr},
        l.group);
  }
}

std::shared_ptr<detail::gpu_job> vulkan_evaluator::make_job(const batch& b, const detail::prepared_inputs& prepared,
                                                            const eval_options& options) {
  auto job = std::make_shared<detail::gpu_job>();
  job->ctx = ctx_;
  job->st = &st_;
  job->plan = plan_job(b, options);
  detail::job_plan& plan = job->plan;
  const VkDeviceSize in_bytes = plan.input_bytes, out_bytes = plan.output_bytes;
  const std::uint64_t budget = options.memory_budget ? options.memory_budget : default_budget();
  const std::uint64_t need = (in_bytes + out_bytes) * (staging_ ? 2 : 1);
  if (need > budget) {
    throw input_error(
        fmt::format("submit: the job needs {} bytes of buffers, more than the memory budget of {} bytes; "
                    "evaluate() streams a job of any size",
                    need, budget));
  }

  job->cache = job_cache_;
  job->res = job_cache_->take(in_bytes, out_bytes);
  if (job->res) {
    // A finished job's: its command buffer is recorded again, its fence unsignalled.
    check(vk_.vkResetCommandPool(device_, job->res->command_pool.get(), 0), "vkResetCommandPool");
    if (job->res->fence) {
      const VkFence f = job->res->fence.get();
      check(vk_.vkResetFences(device_, 1, &f), "vkResetFences");
    }
  } else {
    job->res = make_job_resources(in_bytes, out_bytes);
  }
  detail::job_resources& res = *job->res;
  const VkBuffer kernel_in = (staging_ ? res.device_inputs : res.host_inputs).buffer.get();
  const VkBuffer kernel_out = (staging_ ? res.device_outputs : res.host_outputs).buffer.get();
  pack_job(b, prepared, plan, static_cast<unsigned char*>(res.host_inputs.mapped));
  detail::flush(st_, res.host_inputs);

  const VkCommandBuffer cmd = res.commands;
  VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  check(vk_.vkBeginCommandBuffer(cmd, &begin), "vkBeginCommandBuffer");
  if (staging_) {
    const VkBufferCopy whole{0, 0, in_bytes};
    vk_.vkCmdCopyBuffer(cmd, res.host_inputs.buffer.get(), kernel_in, 1, &whole);
    memory_barrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                   VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_READ_BIT);
  }
  record_job(cmd, plan, {kernel_in, 0, in_bytes}, {kernel_out, 0, out_bytes}, job->descriptor_pool, job->views);
  if (staging_) {
    memory_barrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                   VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT);
    const VkBufferCopy whole{0, 0, out_bytes};
    vk_.vkCmdCopyBuffer(cmd, kernel_out, res.host_outputs.buffer.get(), 1, &whole);
    memory_barrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_HOST_BIT,
                   VK_ACCESS_HOST_READ_BIT);
  } else {
    memory_barrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT, VK_PIPELINE_STAGE_HOST_BIT,
                   VK_ACCESS_HOST_READ_BIT);
  }
  check(vk_.vkEndCommandBuffer(cmd), "vkEndCommandBuffer");

  VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &cmd;
  VkTimelineSemaphoreSubmitInfo timeline_info{VK_STRUCTURE_TYPE_TIMELINE_SEMAPHORE_SUBMIT_INFO};
  const VkSemaphore semaphore = res.semaphore.get();
  const VkFence fence = res.fence.get();
  const std::uint64_t signal = res.value + 1;
  if (semaphore) {
    timeline_info.signalSemaphoreValueCount = 1;
    timeline_info.pSignalSemaphoreValues = &signal;
    submit.pNext = &timeline_info;
    submit.signalSemaphoreCount = 1;
    submit.pSignalSemaphores = &semaphore;
  }
  check(detail::queue_submit(st_, 1, &submit, fence), "vkQueueSubmit");
  res.value = signal;  // what this job's wait waits for
  job->submitted = true;
  jobs_.erase(std::remove_if(jobs_.begin(), jobs_.end(), [](const auto& w) { return w.expired(); }), jobs_.end());
  jobs_.push_back(job);
  return job;
}

std::unique_ptr<detail::job_resources> vulkan_evaluator::make_job_resources(VkDeviceSize in, VkDeviceSize out) {
  auto r = std::make_unique<detail::job_resources>();
  const VkBufferUsageFlags in_use =
      staging_ ? VK_BUFFER_USAGE_TRANSFER_SRC_BIT : VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT;
  const VkBufferUsageFlags out_use = staging_ ? VkBufferUsageFlags{VK_BUFFER_USAGE_TRANSFER_DST_BIT} : output_usage();
  r->host_inputs = detail::make_mapped_buffer(st_, in, in_use, input_type_);
  r->host_outputs = detail::make_mapped_buffer(st_, out, out_use, output_type_);
  if (staging_) {
    r->device_inputs = detail::make_device_buffer(
        st_, in, VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT);
    r->device_outputs = detail::make_device_buffer(st_, out, output_usage() | VK_BUFFER_USAGE_TRANSFER_SRC_BIT);
  }
  r->command_pool = detail::make_command_pool(st_, VK_COMMAND_POOL_CREATE_TRANSIENT_BIT);
  const VkCommandPool cmd_pool = r->command_pool.get();
  VkCommandBufferAllocateInfo cb_info{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  cb_info.commandPool = cmd_pool;
  cb_info.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  cb_info.commandBufferCount = 1;
  check(vk_.vkAllocateCommandBuffers(device_, &cb_info, &r->commands), "vkAllocateCommandBuffers");
  if (st_.timeline) {
    VkSemaphoreTypeCreateInfo type{VK_STRUCTURE_TYPE_SEMAPHORE_TYPE_CREATE_INFO};
    type.semaphoreType = VK_SEMAPHORE_TYPE_TIMELINE;
    VkSemaphoreCreateInfo info{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
    info.pNext = &type;
    VkSemaphore semaphore = VK_NULL_HANDLE;
    check(vk_.vkCreateSemaphore(device_, &info, nullptr, &semaphore), "vkCreateSemaphore");
    r->semaphore = {vk_, device_, semaphore};
  } else {
    VkFenceCreateInfo info{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    VkFence fence = VK_NULL_HANDLE;
    check(vk_.vkCreateFence(device_, &info, nullptr, &fence), "vkCreateFence");
    r->fence = {vk_, device_, fence};
  }
  return r;
}

}  // namespace vkinterp::gpu
