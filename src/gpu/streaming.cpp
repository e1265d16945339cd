// The curve engine's two slots of host-visible buffers: layouts and descriptors, buffers grown
// on demand, submission, and the results handed to the sink in row order.
#include <algorithm>
#include <array>
#include <chrono>
#include <cstring>

#include <fmt/format.h>

#include "gpu/vulkan_evaluator.hpp"
#include "vkinterp/error.hpp"

namespace vkinterp::gpu {

std::uint64_t vulkan_evaluator::buffer_bytes() const {
  std::uint64_t total = 0;
  for (const slot& s : slots_) {
    for (std::uint32_t b = 0; b < binding_count; ++b) total += s.buffers[b].capacity * element_size(b);
  }
  return total;
}

std::uint64_t vulkan_evaluator::default_budget() const {
  const std::uint64_t heap = st_.memory.memoryHeaps[st_.memory.memoryTypes[output_type_].heapIndex].size;
  return std::clamp<std::uint64_t>(heap / 8, 8ull << 20, 256ull << 20);
}

std::uint64_t vulkan_evaluator::streaming_budget() const {
  // On a CPU-type device the chunk buffers are the host's memory, and a process's first use of
  // each page costs a fault: chunks of a few MiB, reused, keep that small and stay in cache
  // (`vkinterp eval` of 192 MB: kernels 0.068-0.077 s against 0.089-0.119 s with 256 MiB).
  constexpr std::uint64_t cpu_device_streaming = 32ull << 20;
  return st_.info.type == VK_PHYSICAL_DEVICE_TYPE_CPU ? std::min(default_budget(), cpu_device_streaming)
                                                      : default_budget();
}

VkDescriptorType vulkan_evaluator::output_descriptor_type() const {
  return out_ == detail::output_binding::texel_buffer ? VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER
                                                      : VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
}

VkDescriptorType vulkan_evaluator::descriptor_type(std::uint32_t b) const {
  return b < first_output ? VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER : output_descriptor_type();
}

VkBufferUsageFlags vulkan_evaluator::output_usage() const {
  return out_ == detail::output_binding::texel_buffer ? VK_BUFFER_USAGE_STORAGE_TEXEL_BUFFER_BIT
                                                      : VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
}

VkWriteDescriptorSet vulkan_evaluator::descriptor_write(VkDescriptorSet set, std::uint32_t b,
                                                        const binding_descriptor& d) const {
  VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
  w.dstSet = set;
  w.dstBinding = b;
  w.descriptorCount = 1;
  w.descriptorType = descriptor_type(b);
  if (uses_view(b)) {
    w.pTexelBufferView = &d.view;
  } else {
    w.pBufferInfo = &d.range;
  }
  return w;
}

vulkan_evaluator::binding_descriptor vulkan_evaluator::own_descriptor(const slot& s, std::uint32_t b) const {
  const gpu_buffer& buf = s.buffers[b];
  binding_descriptor d;
  if (uses_view(b)) {
    d.view = buf.view.get();
  } else {
    d.range = {buf.storage.buffer.get(), 0, buf.capacity * element_size(b)};
  }
  return d;
}

void vulkan_evaluator::create_layouts() {
  std::array<VkDescriptorType, binding_count> types{};
  for (std::uint32_t i = 0; i < binding_count; ++i) types[i] = descriptor_type(i);
  set_layout_ = detail::make_set_layout(st_, types);

  pipeline_layout_ = detail::make_pipeline_layout(st_, set_layout_.get(), sizeof(detail::wire::chunk_constants));
}

void vulkan_evaluator::create_slots() {
  const VkDescriptorPoolSize sizes[] = {
      {VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, first_output * static_cast<std::uint32_t>(slots_.size())},
      {output_descriptor_type(), (binding_count - first_output) * static_cast<std::uint32_t>(slots_.size())}};
  VkDescriptorPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  pool_info.maxSets = static_cast<std::uint32_t>(slots_.size());
  pool_info.poolSizeCount = 2;
  pool_info.pPoolSizes = sizes;
  VkDescriptorPool pool = VK_NULL_HANDLE;
  check(vk_.vkCreateDescriptorPool(device_, &pool_info, nullptr, &pool), "vkCreateDescriptorPool");
  descriptor_pool_ = {vk_, device_, pool};

  command_pool_ = detail::make_command_pool(st_, VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT);
  const VkCommandPool cmd_pool = command_pool_.get();

  for (slot& s : slots_) {
    VkDescriptorSetAllocateInfo set_info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    set_info.descriptorPool = pool;
    set_info.descriptorSetCount = 1;
    const VkDescriptorSetLayout layout = set_layout_.get();
    set_info.pSetLayouts = &layout;
    check(vk_.vkAllocateDescriptorSets(device_, &set_info, &s.set), "vkAllocateDescriptorSets");

    VkCommandBufferAllocateInfo cb_info{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    cb_info.commandPool = cmd_pool;
    cb_info.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    cb_info.commandBufferCount = 1;
    check(vk_.vkAllocateCommandBuffers(device_, &cb_info, &s.commands), "vkAllocateCommandBuffers");

    VkFenceCreateInfo fence_info{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    VkFence fence = VK_NULL_HANDLE;
    check(vk_.vkCreateFence(device_, &fence_info, nullptr, &fence), "vkCreateFence");
    s.fence = {vk_, device_, fence};

    if (st_.info.limits.timestamps) {
      VkQueryPoolCreateInfo q_info{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
      q_info.queryType = VK_QUERY_TYPE_TIMESTAMP;
      q_info.queryCount = 2;
      VkQueryPool queries = VK_NULL_HANDLE;
      check(vk_.vkCreateQueryPool(device_, &q_info, nullptr, &queries), "vkCreateQueryPool");
      s.timestamps = {vk_, device_, queries};
    }
  }
}

VkFormat vulkan_evaluator::format_of(std::uint32_t b) {
  switch (b) {
    case b_table:
    case b_curves:
      return VK_FORMAT_R32G32B32A32_UINT;
    case b_at:
      return VK_FORMAT_R32G32_UINT;
    case b_abscissae:
      return VK_FORMAT_R32_SFLOAT;
    default:
      return VK_FORMAT_R32G32B32A32_SFLOAT;
  }
}

gpu_buffer vulkan_evaluator::make_buffer(std::uint32_t b, std::uint64_t elements) {
  const bool output = b >= first_output;
  gpu_buffer out;
  out.storage =
      detail::make_mapped_buffer(st_, elements * element_size(b),
                                 output ? output_usage() : VkBufferUsageFlags{VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT},
                                 output ? output_type_ : input_type_);
  if (uses_view(b)) {
    out.view = detail::make_view(st_, out.storage.buffer.get(), format_of(b), 0, elements * element_size(b));
  }
  out.capacity = elements;
  return out;
}

void vulkan_evaluator::ensure_capacity(slot& s, const slot_sizes& sizes) {
  bool changed = false;
  for (std::uint32_t b = 0; b < binding_count; ++b) {
    gpu_buffer& buf = s.buffers[b];
    const std::uint64_t need = std::max<std::uint64_t>(sizes.elements[b], 1);
    if (buf.capacity >= need) continue;
    buf = {};  // free the old one first: the budget is for the new one
    buf = make_buffer(b, need);
    changed = true;
  }
  if (!changed && !s.descriptors_stale) return;
  s.descriptors_stale = false;
  std::array<binding_descriptor, binding_count> descriptors{};
  std::array<VkWriteDescriptorSet, binding_count> writes{};
  for (std::uint32_t i = 0; i < binding_count; ++i) {
    descriptors[i] = own_descriptor(s, i);
    writes[i] = descriptor_write(s.set, i, descriptors[i]);
  }
  vk_.vkUpdateDescriptorSets(device_, binding_count, writes.data(), 0, nullptr);
}

void vulkan_evaluator::flush_inputs(slot& s) {
  std::array<VkMappedMemoryRange, first_output> ranges{};
  std::uint32_t count = 0;
  for (std::uint32_t b = 0; b < first_output; ++b) {
    if (s.buffers[b].storage.coherent) continue;
    ranges[count++] = {VK_STRUCTURE_TYPE_MAPPED_MEMORY_RANGE, nullptr, s.buffers[b].storage.memory.get(), 0,
                       VK_WHOLE_SIZE};
  }
  if (count) check(vk_.vkFlushMappedMemoryRanges(device_, count, ranges.data()), "vkFlushMappedMemoryRanges");
}

void vulkan_evaluator::invalidate_outputs(slot& s, int derivatives) {
  std::array<VkMappedMemoryRange, binding_count - first_output> ranges{};
  std::uint32_t count = 0;
  for (std::uint32_t b = first_output; b <= first_output + static_cast<std::uint32_t>(derivatives); ++b) {
    if (s.buffers[b].storage.coherent) continue;
    ranges[count++] = {VK_STRUCTURE_TYPE_MAPPED_MEMORY_RANGE, nullptr, s.buffers[b].storage.memory.get(), 0,
                       VK_WHOLE_SIZE};
  }
  if (count) {
    check(vk_.vkInvalidateMappedMemoryRanges(device_, count, ranges.data()), "vkInvalidateMappedMemoryRanges");
  }
}

void vulkan_evaluator::wait(slot& s) {
  const VkFence fence = s.fence.get();
  s.pending = false;
  check(vk_.vkWaitForFences(device_, 1, &fence, VK_TRUE, UINT64_MAX), "vkWaitForFences");
  check(vk_.vkResetFences(device_, 1, &fence), "vkResetFences");
}

void vulkan_evaluator::read_timestamps(slot& s) {
  if (!s.timestamps) return;
  std::uint64_t ticks[2] = {};
  check(vk_.vkGetQueryPoolResults(device_, s.timestamps.get(), 0, 2, sizeof(ticks), ticks, sizeof(ticks[0]),
                                  VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT),
        "vkGetQueryPoolResults");
  stats_.device_seconds += detail::timestamp_seconds(st_.info.limits, ticks[0], ticks[1]);
}

void vulkan_evaluator::finish(slot& s, sample_sink& sink) {
  wait(s);
  read_timestamps(s);
  if (!s.outputs_borrowed) invalidate_outputs(s, s.derivatives);  // imports are coherent
  auto column = [&](std::uint32_t b, int order) -> const void* {
    if (s.derivatives < order) return nullptr;
    if (s.outputs_borrowed) return s.direct[b - b_position];
    return s.buffers[b].storage.mapped;
  };
  sample_columns c;
  c.parameters = s.explicit_rows ? s.row_parameters.data() : nullptr;
  for (std::uint32_t k = 0; k < 3; ++k) {
    const void* rows = column(b_position + k, static_cast<int>(k));
    if (row_components_) {  // finish() runs within evaluate_runs(), which sets it
      c.packed[k] = static_cast<const float*>(rows);
    } else {
      (k == 0 ? c.position : k == 1 ? c.derivative : c.second) = static_cast<const glm::vec4*>(rows);
    }
  }
  sink.consume(s.work.first_row, s.work.samples, c);
}

void vulkan_evaluator::abandon_pending() noexcept {
  for (slot& s : slots_) {
    if (!s.pending) continue;
    if (st_.lost.load()) {
      s.pending = false;
      continue;
    }
    const VkFence fence = s.fence.get();
    vk_.vkWaitForFences(device_, 1, &fence, VK_TRUE, UINT64_MAX);
    vk_.vkResetFences(device_, 1, &fence);
    s.pending = false;
  }
}

void vulkan_evaluator::memory_barrier(VkCommandBuffer cmd, VkPipelineStageFlags src_stage, VkAccessFlags src,
                                      VkPipelineStageFlags dst_stage, VkAccessFlags dst) {
  VkMemoryBarrier barrier{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  barrier.srcAccessMask = src;
  barrier.dstAccessMask = dst;
  vk_.vkCmdPipelineBarrier(cmd, src_stage, dst_stage, 0, 1, &barrier, 0, nullptr, 0, nullptr);
}

void vulkan_evaluator::record_and_submit(slot& s, const std::function<void(VkCommandBuffer)>& record) {
  const VkCommandBuffer cmd = s.commands;
  check(vk_.vkResetCommandBuffer(cmd, 0), "vkResetCommandBuffer");
  VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  check(vk_.vkBeginCommandBuffer(cmd, &begin), "vkBeginCommandBuffer");
  if (s.timestamps) {
    vk_.vkCmdResetQueryPool(cmd, s.timestamps.get(), 0, 2);
    vk_.vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, s.timestamps.get(), 0);
  }
  vk_.vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_layout_.get(), 0, 1, &s.set, 0, nullptr);
  record(cmd);
  if (s.timestamps) {
    vk_.vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, s.timestamps.get(), 1);
  }
  // The host reads the results once the fence signals: order the shaders' texel writes
  // before host reads. (Write-after-read on the inputs needs nothing: the host rewrites them
  // only after waiting for this submission's fence.)
  VkMemoryBarrier barrier{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  barrier.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
  barrier.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
  vk_.vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &barrier, 0,
                           nullptr, 0, nullptr);
  check(vk_.vkEndCommandBuffer(cmd), "vkEndCommandBuffer");

  VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &cmd;
  check(detail::queue_submit(st_, 1, &submit, s.fence.get()), "vkQueueSubmit");
  s.pending = true;
  s.sequence = ++sequence_;
}

}  // namespace vkinterp::gpu
