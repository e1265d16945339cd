#pragma once
// A Vulkan instance, device and compute queue for the engine to run on.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <vulkan/vulkan_core.h>

#include "vkinterp/devices.hpp"

namespace vkinterp {

class context;

namespace detail {
struct context_state;
// The engines' way into a context's Vulkan state (src/gpu/context_state.hpp): not for
// applications, whose handles are their own (borrow) or the context's to keep.
context_state& state_of(context& ctx) noexcept;
}  // namespace detail

struct context_options {
  // Load VK_LAYER_KHRONOS_validation (with synchronization validation) and record every
  // message it emits; creation throws input_error when the layer is not installed.
  bool validation = false;
  // Also called with each validation message, from whichever thread Vulkan reports it on,
  // until the context is destroyed (messages about leaks come during destruction). The message
  // is recorded before the call; an exception the callback throws is caught and dropped (it
  // cannot cross Vulkan's C frames).
  std::function<void(const std::string&)> validation_callback;
  // Which device; nullopt = the VKINTERP_DEVICE environment variable if set, else "auto".
  std::optional<device_choice> device;
};

// An application's own Vulkan objects for vkinterp to run on (docs/EMBEDDING.md). vkinterp
// destroys none of them; they must outlive the context and every engine made from it.
struct borrowed_device {
  VkInstance instance = VK_NULL_HANDLE;  // created for Vulkan 1.1 or later
  // The apiVersion `instance` was created with (VkApplicationInfo::apiVersion), which Vulkan
  // cannot be asked: below VK_API_VERSION_1_1, borrow() refuses the instance, whose 1.1 entry
  // points it may not call. 0: not stated (borrow() then checks only that they load).
  std::uint32_t api_version = 0;
  VkPhysicalDevice physical_device = VK_NULL_HANDLE;
  VkDevice device = VK_NULL_HANDLE;
  std::uint32_t queue_family = 0;  // must support compute
  VkQueue queue = VK_NULL_HANDLE;  // a queue of queue_family
  // For applications that load Vulkan themselves; null: the Vulkan loader's.
  PFN_vkGetInstanceProcAddr get_instance_proc_addr = nullptr;
  // The device extensions the application enabled on `device` (Vulkan cannot be asked). With
  // VK_EXT_external_memory_host among them, results go straight into the caller's arrays.
  std::vector<std::string> enabled_extensions;
  // Whether `device` was created with the timelineSemaphore feature (Vulkan 1.2, or
  // VK_KHR_timeline_semaphore in enabled_extensions); without it tickets wait on fences.
  bool timeline_semaphore = false;
  // Whether `device` was created with the shaderInt64 feature; with it the engine can also time
  // (and use) kernels that write their rows in 64-bit words.
  bool shader_int64 = false;
  // Called around every vkQueueSubmit to `queue` (lock before, unlock after), for an application
  // that submits to the same queue from other threads. Empty: vkinterp serializes only its own
  // submissions.
  std::function<void()> lock_queue, unlock_queue;
};

// Threads: create() and borrow() may be called from several threads at once, and every member
// of a context from any thread: engines on different threads share one context (their
// submissions take the context's queue lock). Destroy it after every engine made from it.
class context {
 public:
  // Creates an instance and a device of its own. Returns null, with the reason in *why, when
  // this machine has no Vulkan loader, driver or usable device: an expected outcome, not an
  // error. Throws input_error for a device index that does not exist, vulkan_error when a
  // Vulkan call fails.
  static std::shared_ptr<context> create(const context_options& options = {}, std::string* why = nullptr);

  // Runs on the application's device and queue. Checks what vkinterp needs (Vulkan 1.1, a
  // compute queue family, the texel formats of its kernels) and throws input_error naming what
  // is missing. validation_messages() stays empty: the application's own messenger sees them.
  static std::shared_ptr<context> borrow(const borrowed_device& device);

  // Whether the handles belong to the application (borrow) rather than to this context.
  bool borrowed() const noexcept;

  ~context();
  context(const context&) = delete;
  context& operator=(const context&) = delete;

  const device_info& device() const noexcept;

  // Validation-layer messages (warnings and errors) recorded since creation or the last
  // clear. Thread-safe.
  std::vector<std::string> validation_messages() const;
  std::size_t validation_message_count() const;
  void clear_validation_messages();
  bool validation_enabled() const noexcept;

  // Whether the device was lost (VK_ERROR_DEVICE_LOST). Once it is, every evaluation and image
  // job on this context throws device_lost_error at once, without touching the device; create
  // a new context.
  bool lost() const noexcept;

 private:
  friend detail::context_state& detail::state_of(context& ctx) noexcept;
  explicit context(std::unique_ptr<detail::context_state> state);
  std::unique_ptr<detail::context_state> state_;
};

}  // namespace vkinterp
