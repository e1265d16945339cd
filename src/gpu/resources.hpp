#pragma once
// Host-visible buffers and their views, shader modules and compute pipelines, shared by the
// engines.

#include <cstdint>
#include <optional>
#include <span>

#include "gpu/context_state.hpp"
#include "gpu/handles.hpp"
#include "vkinterp/buffer_region.hpp"

namespace vkinterp::detail {

// The host-visible memory type with the most of `preferred` (coherent breaks ties). Throws
// vkinterp::error when the device has no host-visible memory.
std::uint32_t choose_memory_type(const context_state& st, VkMemoryPropertyFlags preferred);

struct mapped_buffer {
  // Destroyed in reverse: the buffer, then its memory.
  unique_memory memory;
  unique_buffer buffer;
  void* mapped = nullptr;
  VkDeviceSize bytes = 0;
  bool coherent = true;
};

// A buffer of `bytes`, bound to host-visible memory of `memory_type` (or any host-visible type
// the buffer can use) and mapped.
mapped_buffer make_mapped_buffer(const context_state& st, VkDeviceSize bytes, VkBufferUsageFlags usage,
                                 std::uint32_t memory_type);

// A buffer of `bytes` that only the device touches: in device-local memory where the device has
// it, not mapped.
mapped_buffer make_device_buffer(const context_state& st, VkDeviceSize bytes, VkBufferUsageFlags usage);

unique_buffer_view make_view(const context_state& st, VkBuffer buffer, VkFormat format, VkDeviceSize offset,
                             VkDeviceSize range);

// A caller's host array of `bytes` at `data` imported as device memory (VK_EXT_external_memory_host,
// the pages around it, in a host-coherent type) behind a buffer of `usage`; the array starts
// `offset` bytes into the buffer.
struct imported_array {
  unique_memory memory;
  unique_buffer buffer;
  VkDeviceSize offset = 0;
};
// nullopt where the context does not import host memory, the offset is not a multiple of
// `alignment`, or the driver refuses the pages (the caller copies instead). Throws vulkan_error
// when creating or binding the buffer fails.
std::optional<imported_array> import_host_array(const context_state& st, void* data, VkDeviceSize bytes,
                                                VkBufferUsageFlags usage, VkDeviceSize alignment);

// Flushes (host writes) or invalidates (device writes) a buffer's memory where it is not coherent.
void flush(const context_state& st, const mapped_buffer& b);
void invalidate(const context_state& st, const mapped_buffer& b);

// Record mode's check of a caller's region: `caller` (e.g. "recorded_job::record") throws
// input_error for a null buffer, an offset that is not a multiple of `alignment` or a range of
// fewer than `need` bytes, naming `what` ("input", "output") and `job` ("the job").
void check_region(const char* caller, const buffer_region& r, const char* what, VkDeviceSize need,
                  VkDeviceSize alignment, const char* job);

// A shader module of `code` (SPIR-V words).
unique_shader_module make_shader_module(const context_state& st, std::span<const std::uint32_t> code);

// A command pool on the context's queue family.
unique_command_pool make_command_pool(const context_state& st, VkCommandPoolCreateFlags flags);

// A descriptor set layout whose binding i is one descriptor of types[i], for the compute stage.
unique_descriptor_set_layout make_set_layout(const context_state& st, std::span<const VkDescriptorType> types);

// A pipeline layout of one descriptor set of `set_layout` and `push_bytes` of push constants for
// the compute stage.
unique_pipeline_layout make_pipeline_layout(const context_state& st, VkDescriptorSetLayout set_layout,
                                            std::uint32_t push_bytes);

// One descriptor set of `layout`, from a pool of its own holding `sizes`.
struct single_set {
  unique_descriptor_pool pool;
  VkDescriptorSet set = VK_NULL_HANDLE;
};
single_set make_single_set(const context_state& st, VkDescriptorSetLayout layout,
                           std::span<const VkDescriptorPoolSize> sizes);

// A command buffer of a pool of its own, recorded, submitted and waited for one use at a time,
// with a timestamp before and after its commands where the device has them: the image, surface
// and series engines' work.
class one_shot_commands {
 public:
  explicit one_shot_commands(context_state& st);
  // Resets the command buffer and begins it, with the first timestamp.
  VkCommandBuffer begin();
  // Writes the last timestamp, makes the shaders' writes visible to the host, ends the command
  // buffer, submits it and waits for it.
  void submit_and_wait();
  // The seconds between the last submission's timestamps, or -1 where the device has none.
  double seconds() const;

 private:
  context_state& st_;
  unique_command_pool pool_;
  VkCommandBuffer commands_ = VK_NULL_HANDLE;
  unique_fence fence_;
  unique_query_pool timestamps_;
};

// A compute pipeline of `module`'s main() with specialization constant i set to constants[i],
// through `cache` (VK_NULL_HANDLE for none). Throws vulkan_error naming vkCreateComputePipelines.
unique_pipeline make_compute_pipeline(const context_state& st, VkShaderModule module, VkPipelineLayout layout,
                                      std::span<const std::uint32_t> constants, VkPipelineCache cache);

}  // namespace vkinterp::detail
