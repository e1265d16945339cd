#pragma once
// What a context holds: the dispatch table, the handles (owned, or in a later mode borrowed),
// the chosen device's description and the validation messages.

#include <atomic>
#include <functional>
#include <mutex>
#include <string>
#include <vector>

#include "gpu/handles.hpp"
#include "gpu/vk_dispatch.hpp"
#include "vkinterp/devices.hpp"
#include "vkinterp/error.hpp"

namespace vkinterp::detail {

struct context_state {
  // Declared before the handles, so that they outlive them: the validation layer reports leaks
  // while the device and the instance are destroyed, through the table and into the messages.
  vk_dispatch vk;
  bool validation = false;
  mutable std::mutex messages_mutex;
  std::vector<std::string> messages;
  std::function<void(const std::string&)> message_callback;

  unique_instance owned_instance;
  unique_device owned_device;

  VkInstance instance = VK_NULL_HANDLE;
  VkPhysicalDevice physical_device = VK_NULL_HANDLE;
  VkDevice device = VK_NULL_HANDLE;
  std::uint32_t queue_family = 0;
  VkQueue queue = VK_NULL_HANDLE;
  // Vulkan requires external synchronization of a queue: every submission holds this, and
  // for a borrowed queue also the application's lock (queue_submit).
  std::mutex queue_mutex;
  std::function<void()> lock_queue, unlock_queue;
  bool borrowed = false;
  // Timeline semaphores are enabled (vkWaitSemaphores is loaded).
  bool timeline = false;
  // The shaderInt64 feature is enabled: the storage_buffer_64 output path can run.
  bool int64 = false;

  device_info info;
  VkPhysicalDeviceMemoryProperties memory{};
  // VK_EXT_external_memory_host is enabled: results can be written into the caller's memory.
  bool host_import = false;
  VkDeviceSize import_alignment = 0;

  // The kernels' output path measured on this device, as detail::tuning_of(path)
  // (gpu/shaders.hpp), 0 before the first measurement; the mutex serializes measuring.
  std::mutex tuning_mutex;
  std::uint8_t measured_output = 0;

  // Set by the first VK_ERROR_DEVICE_LOST; from then on nothing touches the device.
  std::atomic<bool> lost{false};
  std::atomic<const char*> lost_in{nullptr};  // the call that reported it
};

// Seconds between two timestamps, which wrap at the queue's valid bits.
inline double timestamp_seconds(const device_limits& limits, std::uint64_t first, std::uint64_t last) {
  const std::uint32_t bits = limits.timestamp_valid_bits;
  const std::uint64_t mask = bits >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << bits) - 1;
  return static_cast<double>((last - first) & mask) * limits.timestamp_period_ns * 1e-9;
}

// vkQueueSubmit on the context's queue, serialized with every other submission of vkinterp and,
// on a borrowed queue, inside the application's lock.
VkResult queue_submit(context_state& st, std::uint32_t count, const VkSubmitInfo* submits, VkFence fence);

// Throws device_lost_error when the device was lost earlier.
void throw_if_lost(const context_state& st);

// Runs f(); a VK_ERROR_DEVICE_LOST it throws marks the device lost and becomes a
// device_lost_error.
template <class F>
decltype(auto) watch_device(context_state& st, F&& f) {
  throw_if_lost(st);
  try {
    return f();
  } catch (const device_lost_error&) {
    throw;
  } catch (const vulkan_error& e) {
    if (e.result() != VK_ERROR_DEVICE_LOST) throw;
    st.lost_in = e.call();
    st.lost = true;
    throw device_lost_error(e.call(), st.info.name, false);
  }
}

// An instance for probing or for a context. Returns an empty owner, with the reason in *why,
// when no Vulkan loader or driver is present. With `messages` set, enables the validation
// layer and records its messages there.
unique_instance create_instance(vk_dispatch& vk, context_state* messages, std::string* why);

// Describes physical device `index` (limits, heaps, queue family, formats).
device_info probe_device(const vk_dispatch& vk, VkPhysicalDevice device, std::uint32_t index,
                         std::uint32_t* queue_family);

bool has_extension(const std::vector<VkExtensionProperties>& list, const char* name);

// Index of the device "auto" picks among `devices`, or -1 when none is usable.
int default_device(const std::vector<device_info>& devices);

}  // namespace vkinterp::detail
