#include "gpu/resources.hpp"

#include <vector>

#include <fmt/format.h>

#include "vkinterp/error.hpp"

namespace vkinterp::detail {

std::uint32_t choose_memory_type(const context_state& st, VkMemoryPropertyFlags preferred) {
  int best = -1, best_score = -1;
  for (std::uint32_t i = 0; i < st.memory.memoryTypeCount; ++i) {
    const VkMemoryPropertyFlags f = st.memory.memoryTypes[i].propertyFlags;
    if (!(f & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT)) continue;
    const int score = ((f & preferred) == preferred ? 2 : 0) + ((f & VK_MEMORY_PROPERTY_HOST_COHERENT_BIT) ? 1 : 0);
    if (score > best_score) best = static_cast<int>(i), best_score = score;
  }
  if (best < 0) throw error(fmt::format("device '{}' has no host-visible memory", st.info.name));
  return static_cast<std::uint32_t>(best);
}

namespace {

// A buffer bound to memory of the type `pick` chooses among those its requirements allow
// (~0u: none fits, an error naming the kind, `what`).
template <class Pick>
mapped_buffer make_bound_buffer(const context_state& st, VkDeviceSize bytes, VkBufferUsageFlags usage, Pick pick,
                                const char* what, std::uint32_t& memory_type) {
  const vk_dispatch& vk = st.vk;
  mapped_buffer out;
  VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  info.size = bytes;
  info.usage = usage;
  info.sharingMode = VK_SHARING_MODE_EXCLUSIVE;
  VkBuffer buffer = VK_NULL_HANDLE;
  check(vk.vkCreateBuffer(st.device, &info, nullptr, &buffer), "vkCreateBuffer");
  out.buffer = {vk, st.device, buffer};
  VkMemoryRequirements req{};
  vk.vkGetBufferMemoryRequirements(st.device, buffer, &req);
  memory_type = pick(req.memoryTypeBits);
  if (memory_type == ~0u) throw error(fmt::format("no {}memory type can hold a vkinterp buffer", what));
  VkMemoryAllocateInfo alloc{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  alloc.allocationSize = req.size;
  alloc.memoryTypeIndex = memory_type;
  VkDeviceMemory memory = VK_NULL_HANDLE;
  check(vk.vkAllocateMemory(st.device, &alloc, nullptr, &memory), "vkAllocateMemory");
  out.memory = {vk, st.device, memory};
  check(vk.vkBindBufferMemory(st.device, buffer, memory, 0), "vkBindBufferMemory");
  out.bytes = bytes;
  return out;
}

}  // namespace

mapped_buffer make_mapped_buffer(const context_state& st, VkDeviceSize bytes, VkBufferUsageFlags usage,
                                 std::uint32_t memory_type) {
  // The preferred type, or where it does not fit this buffer any host-visible one that does.
  const auto pick = [&](std::uint32_t allowed) {
    if (allowed & (1u << memory_type)) return memory_type;
    for (std::uint32_t i = 0; i < st.memory.memoryTypeCount; ++i) {
      if ((allowed & (1u << i)) && (st.memory.memoryTypes[i].propertyFlags & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT))
        return i;
    }
    return ~0u;
  };
  std::uint32_t chosen = 0;
  mapped_buffer out = make_bound_buffer(st, bytes, usage, pick, "host-visible ", chosen);
  check(st.vk.vkMapMemory(st.device, out.memory.get(), 0, VK_WHOLE_SIZE, 0, &out.mapped), "vkMapMemory");
  out.coherent = (st.memory.memoryTypes[chosen].propertyFlags & VK_MEMORY_PROPERTY_HOST_COHERENT_BIT) != 0;
  return out;
}

mapped_buffer make_device_buffer(const context_state& st, VkDeviceSize bytes, VkBufferUsageFlags usage) {
  // The first device-local type the buffer allows, else the first it allows.
  const auto pick = [&](std::uint32_t allowed) {
    std::uint32_t any = ~0u;
    for (std::uint32_t i = 0; i < st.memory.memoryTypeCount; ++i) {
      if (!(allowed & (1u << i))) continue;
      if (st.memory.memoryTypes[i].propertyFlags & VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT) return i;
      if (any == ~0u) any = i;
    }
    return any;
  };
  std::uint32_t chosen = 0;
  return make_bound_buffer(st, bytes, usage, pick, "", chosen);
}

unique_buffer_view make_view(const context_state& st, VkBuffer buffer, VkFormat format, VkDeviceSize offset,
                             VkDeviceSize range) {
  VkBufferViewCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_VIEW_CREATE_INFO};
  info.buffer = buffer;
  info.format = format;
  info.offset = offset;
  info.range = range;
  VkBufferView view = VK_NULL_HANDLE;
  check(st.vk.vkCreateBufferView(st.device, &info, nullptr, &view), "vkCreateBufferView");
  return {st.vk, st.device, view};
}

void flush(const context_state& st, const mapped_buffer& b) {
  if (b.coherent) return;
  const VkMappedMemoryRange range{VK_STRUCTURE_TYPE_MAPPED_MEMORY_RANGE, nullptr, b.memory.get(), 0, VK_WHOLE_SIZE};
  check(st.vk.vkFlushMappedMemoryRanges(st.device, 1, &range), "vkFlushMappedMemoryRanges");
}

void invalidate(const context_state& st, const mapped_buffer& b) {
  if (b.coherent) return;
  const VkMappedMemoryRange range{VK_STRUCTURE_TYPE_MAPPED_MEMORY_RANGE, nullptr, b.memory.get(), 0, VK_WHOLE_SIZE};
  check(st.vk.vkInvalidateMappedMemoryRanges(st.device, 1, &range), "vkInvalidateMappedMemoryRanges");
}

void check_region(const char* caller, const buffer_region& r, const char* what, VkDeviceSize need,
                  VkDeviceSize alignment, const char* job) {
  if (!r.buffer) throw input_error(fmt::format("{}: the {} buffer is null", caller, what));
  if (r.offset % alignment != 0) {
    throw input_error(fmt::format("{}: the {} offset {} is not a multiple of {}", caller, what, r.offset, alignment));
  }
  if (r.range < need) {
    throw input_error(fmt::format("{}: the {} range holds {} bytes, {} needs {}", caller, what, r.range, job, need));
  }
}

unique_shader_module make_shader_module(const context_state& st, std::span<const std::uint32_t> code) {
  VkShaderModuleCreateInfo info{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  info.codeSize = code.size_bytes();
  info.pCode = code.data();
  VkShaderModule module = VK_NULL_HANDLE;
  check(st.vk.vkCreateShaderModule(st.device, &info, nullptr, &module), "vkCreateShaderModule");
  return {st.vk, st.device, module};
}

unique_command_pool make_command_pool(const context_state& st, VkCommandPoolCreateFlags flags) {
  VkCommandPoolCreateInfo info{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
  info.flags = flags;
  info.queueFamilyIndex = st.queue_family;
  VkCommandPool pool = VK_NULL_HANDLE;
  check(st.vk.vkCreateCommandPool(st.device, &info, nullptr, &pool), "vkCreateCommandPool");
  return {st.vk, st.device, pool};
}

unique_descriptor_set_layout make_set_layout(const context_state& st, std::span<const VkDescriptorType> types) {
  std::vector<VkDescriptorSetLayoutBinding> bindings(types.size());
  for (std::uint32_t i = 0; i < bindings.size(); ++i) {
    bindings[i] = {i, types[i], 1, VK_SHADER_STAGE_COMPUTE_BIT, nullptr};
  }
  VkDescriptorSetLayoutCreateInfo info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  info.bindingCount = static_cast<std::uint32_t>(bindings.size());
  info.pBindings = bindings.data();
  VkDescriptorSetLayout layout = VK_NULL_HANDLE;
  check(st.vk.vkCreateDescriptorSetLayout(st.device, &info, nullptr, &layout), "vkCreateDescriptorSetLayout");
  return {st.vk, st.device, layout};
}

unique_pipeline_layout make_pipeline_layout(const context_state& st, VkDescriptorSetLayout set_layout,
                                            std::uint32_t push_bytes) {
  const VkPushConstantRange push{VK_SHADER_STAGE_COMPUTE_BIT, 0, push_bytes};
  VkPipelineLayoutCreateInfo info{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  info.setLayoutCount = 1;
  info.pSetLayouts = &set_layout;
  info.pushConstantRangeCount = 1;
  info.pPushConstantRanges = &push;
  VkPipelineLayout layout = VK_NULL_HANDLE;
  check(st.vk.vkCreatePipelineLayout(st.device, &info, nullptr, &layout), "vkCreatePipelineLayout");
  return {st.vk, st.device, layout};
}

unique_pipeline make_compute_pipeline(const context_state& st, VkShaderModule module, VkPipelineLayout layout,
                                      std::span<const std::uint32_t> constants, VkPipelineCache cache) {
  std::vector<VkSpecializationMapEntry> entries(constants.size());
  for (std::uint32_t i = 0; i < entries.size(); ++i) entries[i] = {i, i * 4u, 4u};
  const VkSpecializationInfo spec{static_cast<std::uint32_t>(entries.size()), entries.data(), constants.size_bytes(),
                                  constants.data()};
  VkComputePipelineCreateInfo info{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
  info.stage.sType = VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO;
  info.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  info.stage.module = module;
  info.stage.pName = "main";
  info.stage.pSpecializationInfo = &spec;
  info.layout = layout;
  VkPipeline pipeline = VK_NULL_HANDLE;
  check(st.vk.vkCreateComputePipelines(st.device, cache, 1, &info, nullptr, &pipeline), "vkCreateComputePipelines");
  return {st.vk, st.device, pipeline};
}

std::optional<imported_array> import_host_array(const context_state& st, void* data, VkDeviceSize bytes,
                                                VkBufferUsageFlags usage, VkDeviceSize alignment) {
  if (!st.host_import || !data || bytes == 0) return std::nullopt;
  const vk_dispatch& vk = st.vk;
  const VkDeviceSize align = st.import_alignment;
  const auto address = reinterpret_cast<std::uintptr_t>(data);
  const std::uintptr_t page = address / align * align;
  imported_array out;
  out.offset = address - page;
  if (alignment == 0 || out.offset % alignment != 0) return std::nullopt;
  const VkDeviceSize size = (out.offset + bytes + align - 1) / align * align;
  VkMemoryHostPointerPropertiesEXT props{VK_STRUCTURE_TYPE_MEMORY_HOST_POINTER_PROPERTIES_EXT};
  if (vk.vkGetMemoryHostPointerPropertiesEXT(st.device, VK_EXTERNAL_MEMORY_HANDLE_TYPE_HOST_ALLOCATION_BIT_EXT,
                                             reinterpret_cast<void*>(page), &props) != VK_SUCCESS) {
    return std::nullopt;
  }
  VkExternalMemoryBufferCreateInfo external{VK_STRUCTURE_TYPE_EXTERNAL_MEMORY_BUFFER_CREATE_INFO};
  external.handleTypes = VK_EXTERNAL_MEMORY_HANDLE_TYPE_HOST_ALLOCATION_BIT_EXT;
  VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
  info.pNext = &external;
  info.size = size;
  info.usage = usage;
  VkBuffer buffer = VK_NULL_HANDLE;
  check(vk.vkCreateBuffer(st.device, &info, nullptr, &buffer), "vkCreateBuffer");
  out.buffer = {vk, st.device, buffer};
  VkMemoryRequirements req{};
  vk.vkGetBufferMemoryRequirements(st.device, buffer, &req);
  const std::uint32_t types = props.memoryTypeBits & req.memoryTypeBits;
  // Only a coherent type: imported memory is not mapped through Vulkan, so it could not be
  // invalidated (VkMappedMemoryRange needs mapped memory).
  int type = -1;
  for (std::uint32_t i = 0; i < st.memory.memoryTypeCount && type < 0; ++i) {
    if ((types & (1u << i)) && (st.memory.memoryTypes[i].propertyFlags & VK_MEMORY_PROPERTY_HOST_COHERENT_BIT)) {
      type = static_cast<int>(i);
    }
  }
  if (type < 0 || req.size > size) return std::nullopt;
  VkImportMemoryHostPointerInfoEXT import{VK_STRUCTURE_TYPE_IMPORT_MEMORY_HOST_POINTER_INFO_EXT};
  import.handleType = VK_EXTERNAL_MEMORY_HANDLE_TYPE_HOST_ALLOCATION_BIT_EXT;
  import.pHostPointer = reinterpret_cast<void*>(page);
  VkMemoryAllocateInfo alloc{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
  alloc.pNext = &import;
  alloc.allocationSize = size;
  alloc.memoryTypeIndex = static_cast<std::uint32_t>(type);
  VkDeviceMemory memory = VK_NULL_HANDLE;
  if (vk.vkAllocateMemory(st.device, &alloc, nullptr, &memory) != VK_SUCCESS) return std::nullopt;
  out.memory = {vk, st.device, memory};
  check(vk.vkBindBufferMemory(st.device, buffer, memory, 0), "vkBindBufferMemory");
  return out;
}

single_set make_single_set(const context_state& st, VkDescriptorSetLayout layout,
                           std::span<const VkDescriptorPoolSize> sizes) {
  const vk_dispatch& vk = st.vk;
  single_set out;
  VkDescriptorPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  pool_info.maxSets = 1;
  pool_info.poolSizeCount = static_cast<std::uint32_t>(sizes.size());
  pool_info.pPoolSizes = sizes.data();
  VkDescriptorPool pool = VK_NULL_HANDLE;
  check(vk.vkCreateDescriptorPool(st.device, &pool_info, nullptr, &pool), "vkCreateDescriptorPool");
  out.pool = {vk, st.device, pool};
  VkDescriptorSetAllocateInfo alloc{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
  alloc.descriptorPool = pool;
  alloc.descriptorSetCount = 1;
  alloc.pSetLayouts = &layout;
  check(vk.vkAllocateDescriptorSets(st.device, &alloc, &out.set), "vkAllocateDescriptorSets");
  return out;
}

one_shot_commands::one_shot_commands(context_state& st)
    : st_(st), pool_(make_command_pool(st, VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT)) {
  const vk_dispatch& vk = st.vk;
  VkCommandBufferAllocateInfo cb{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  cb.commandPool = pool_.get();
  cb.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  cb.commandBufferCount = 1;
  check(vk.vkAllocateCommandBuffers(st.device, &cb, &commands_), "vkAllocateCommandBuffers");
  VkFenceCreateInfo fence_info{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  VkFence fence = VK_NULL_HANDLE;
  check(vk.vkCreateFence(st.device, &fence_info, nullptr, &fence), "vkCreateFence");
  fence_ = {vk, st.device, fence};
  if (st.info.limits.timestamps) {
    VkQueryPoolCreateInfo q{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    q.queryType = VK_QUERY_TYPE_TIMESTAMP;
    q.queryCount = 2;
    VkQueryPool queries = VK_NULL_HANDLE;
    check(vk.vkCreateQueryPool(st.device, &q, nullptr, &queries), "vkCreateQueryPool");
    timestamps_ = {vk, st.device, queries};
  }
}

VkCommandBuffer one_shot_commands::begin() {
  const vk_dispatch& vk = st_.vk;
  check(vk.vkResetCommandBuffer(commands_, 0), "vkResetCommandBuffer");
  VkCommandBufferBeginInfo info{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  info.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  check(vk.vkBeginCommandBuffer(commands_, &info), "vkBeginCommandBuffer");
  if (timestamps_) {
    vk.vkCmdResetQueryPool(commands_, timestamps_.get(), 0, 2);
    vk.vkCmdWriteTimestamp(commands_, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, timestamps_.get(), 0);
  }
  return commands_;
}

void one_shot_commands::submit_and_wait() {
  const vk_dispatch& vk = st_.vk;
  if (timestamps_) vk.vkCmdWriteTimestamp(commands_, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, timestamps_.get(), 1);
  VkMemoryBarrier barrier{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  barrier.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
  barrier.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
  vk.vkCmdPipelineBarrier(commands_, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &barrier,
                          0, nullptr, 0, nullptr);
  check(vk.vkEndCommandBuffer(commands_), "vkEndCommandBuffer");
  VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  submit.commandBufferCount = 1;
  submit.pCommandBuffers = &commands_;
  const VkFence fence = fence_.get();
  check(queue_submit(st_, 1, &submit, fence), "vkQueueSubmit");
  check(vk.vkWaitForFences(st_.device, 1, &fence, VK_TRUE, UINT64_MAX), "vkWaitForFences");
  check(vk.vkResetFences(st_.device, 1, &fence), "vkResetFences");
}

double one_shot_commands::seconds() const {
  if (!timestamps_) return -1;
  std::uint64_t ticks[2] = {};
  check(st_.vk.vkGetQueryPoolResults(st_.device, timestamps_.get(), 0, 2, sizeof(ticks), ticks, sizeof(ticks[0]),
                                     VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT),
        "vkGetQueryPoolResults");
  return timestamp_seconds(st_.info.limits, ticks[0], ticks[1]);
}

}  // namespace vkinterp::detail
