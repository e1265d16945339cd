#pragma once
// A range of one of the caller's Vulkan buffers, for the record modes (docs/EMBEDDING.md).

#include <vulkan/vulkan_core.h>

namespace vkinterp {

struct buffer_region {
  VkBuffer buffer = VK_NULL_HANDLE;
  VkDeviceSize offset = 0;
  VkDeviceSize range = 0;
};

}  // namespace vkinterp
