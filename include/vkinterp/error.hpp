#pragma once
// Errors raised by vkinterp. The library never exits or aborts the host process: every failure
// is one of these exceptions. "No Vulkan device here" is not an error; see context::create.

#include <stdexcept>
#include <string>

#include <vulkan/vulkan_core.h>

namespace vkinterp {

// Base of every vkinterp exception.
class error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The caller's data or options are invalid. The message names the datum, for example
// "curve 3, point 17: coordinate y is NaN".
class input_error : public error {
 public:
  using error::error;
};

// A Vulkan call failed. The message names the call and the VkResult,
// for example "vkAllocateMemory failed: VK_ERROR_OUT_OF_DEVICE_MEMORY".
class vulkan_error : public error {
 public:
  vulkan_error(const char* call, VkResult result);
  const char* call() const noexcept { return call_; }
  VkResult result() const noexcept { return result_; }

 protected:
  vulkan_error(const char* call, VkResult result, const std::string& message);

 private:
  const char* call_;
  VkResult result_;
};

// The device is lost (VK_ERROR_DEVICE_LOST), by this call or an earlier one. The context and
// every engine on it fail at once from then on, without touching the device: create a new
// context (context::lost() says whether one is).
class device_lost_error : public vulkan_error {
 public:
  device_lost_error(const char* call, const std::string& device, bool earlier);
};

// The evaluation was cancelled through eval_options::cancel.
class cancelled_error : public error {
 public:
  cancelled_error() : error("evaluation cancelled") {}
};

// The name of a VkResult value ("VK_ERROR_DEVICE_LOST"), or "VkResult(<n>)" if unknown.
std::string result_name(VkResult result);

}  // namespace vkinterp
