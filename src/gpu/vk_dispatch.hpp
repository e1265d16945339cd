#pragma once
// Every Vulkan entry point the engine calls, loaded through vkGetInstanceProcAddr and
// vkGetDeviceProcAddr. Calling through one table keeps the engine independent of how the
// application loads Vulkan and gives tests one place to inject faults.

#include <vulkan/vulkan_core.h>

namespace vkinterp::detail {

#define VKINTERP_GLOBAL_FUNCTIONS(X)        \
  X(vkCreateInstance)                       \
  X(vkEnumerateInstanceExtensionProperties) \
  X(vkEnumerateInstanceLayerProperties)     \
  X(vkEnumerateInstanceVersion)

#define VKINTERP_INSTANCE_FUNCTIONS(X)        \
  X(vkDestroyInstance)                        \
  X(vkEnumeratePhysicalDevices)               \
  X(vkGetPhysicalDeviceProperties)            \
  X(vkGetPhysicalDeviceProperties2)           \
  X(vkGetPhysicalDeviceQueueFamilyProperties) \
  X(vkGetPhysicalDeviceMemoryProperties)      \
  X(vkGetPhysicalDeviceFeatures)              \
  X(vkGetPhysicalDeviceFeatures2)             \
  X(vkGetPhysicalDeviceFormatProperties)      \
  X(vkEnumerateDeviceExtensionProperties)     \
  X(vkCreateDevice)                           \
  X(vkGetDeviceProcAddr)

#define VKINTERP_DEBUG_FUNCTIONS(X) \
  X(vkCreateDebugUtilsMessengerEXT) \
  X(vkDestroyDebugUtilsMessengerEXT)

#define VKINTERP_DEVICE_FUNCTIONS(X) \
  X(vkDestroyDevice)                 \
  X(vkGetDeviceQueue)                \
  X(vkDeviceWaitIdle)                \
  X(vkQueueSubmit)                   \
  X(vkCreateBuffer)                  \
  X(vkDestroyBuffer)                 \
  X(vkGetBufferMemoryRequirements)   \
  X(vkAllocateMemory)                \
  X(vkFreeMemory)                    \
  X(vkBindBufferMemory)              \
  X(vkMapMemory)                     \
  X(vkUnmapMemory)                   \
  X(vkFlushMappedMemoryRanges)       \
  X(vkInvalidateMappedMemoryRanges)  \
  X(vkCreateBufferView)              \
  X(vkDestroyBufferView)             \
  X(vkCreateShaderModule)            \
  X(vkDestroyShaderModule)           \
  X(vkCreateDescriptorSetLayout)     \
  X(vkDestroyDescriptorSetLayout)    \
  X(vkCreatePipelineLayout)          \
  X(vkDestroyPipelineLayout)         \
  X(vkCreateComputePipelines)        \
  X(vkCreatePipelineCache)           \
  X(vkDestroyPipelineCache)          \
  X(vkGetPipelineCacheData)          \
  X(vkDestroyPipeline)               \
  X(vkCreateDescriptorPool)          \
  X(vkDestroyDescriptorPool)         \
  X(vkAllocateDescriptorSets)        \
  X(vkUpdateDescriptorSets)          \
  X(vkCreateCommandPool)             \
  X(vkResetCommandPool)              \
  X(vkDestroyCommandPool)            \
  X(vkAllocateCommandBuffers)        \
  X(vkResetCommandBuffer)            \
  X(vkBeginCommandBuffer)            \
  X(vkEndCommandBuffer)              \
  X(vkCmdBindPipeline)               \
  X(vkCmdBindDescriptorSets)         \
  X(vkCmdPushConstants)              \
  X(vkCmdDispatch)                   \
  X(vkCmdCopyBuffer)                 \
  X(vkCmdFillBuffer)                 \
  X(vkCmdPipelineBarrier)            \
  X(vkCmdWriteTimestamp)             \
  X(vkCmdResetQueryPool)             \
  X(vkCreateQueryPool)               \
  X(vkDestroyQueryPool)              \
  X(vkGetQueryPoolResults)           \
  X(vkCreateFence)                   \
  X(vkDestroyFence)                  \
  X(vkResetFences)                   \
  X(vkWaitForFences)                 \
  X(vkGetFenceStatus)                \
  X(vkCreateSemaphore)               \
  X(vkDestroySemaphore)              \
  X(vkWaitSemaphores)                \
  X(vkGetSemaphoreCounterValue)      \
  X(vkGetMemoryHostPointerPropertiesEXT)

struct vk_dispatch {
#define VKINTERP_MEMBER(name) PFN_##name name = nullptr;
  VKINTERP_GLOBAL_FUNCTIONS(VKINTERP_MEMBER)
  VKINTERP_INSTANCE_FUNCTIONS(VKINTERP_MEMBER)
  VKINTERP_DEBUG_FUNCTIONS(VKINTERP_MEMBER)
  VKINTERP_DEVICE_FUNCTIONS(VKINTERP_MEMBER)
#undef VKINTERP_MEMBER

  // Loads the global functions; false when the loader lacks vkCreateInstance.
  bool load_global(PFN_vkGetInstanceProcAddr get_instance_proc_addr);
  // Loads the instance functions (and the debug-utils ones where the extension is enabled).
  void load_instance(VkInstance instance);
  void load_device(VkDevice device);

  PFN_vkGetInstanceProcAddr get_instance_proc_addr = nullptr;
};

// Throws vulkan_error(call, result) unless result is VK_SUCCESS.
void check(VkResult result, const char* call);

}  // namespace vkinterp::detail
