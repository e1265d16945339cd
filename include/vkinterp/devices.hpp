#pragma once
// The Vulkan devices of this machine and the limits vkinterp shapes its work by.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <vulkan/vulkan_core.h>

namespace vkinterp {

// Limits queried from the device; the engine never assumes them.
struct device_limits {
  std::uint64_t max_storage_buffer_range = 0;
  std::uint64_t max_texel_buffer_elements = 0;
  std::uint32_t max_compute_work_group_count[3] = {};
  std::uint32_t max_compute_work_group_size[3] = {};
  std::uint32_t max_compute_work_group_invocations = 0;
  std::uint32_t max_push_constants_size = 0;
  std::uint64_t min_texel_buffer_offset_alignment = 0;
  std::uint64_t min_storage_buffer_offset_alignment = 0;
  std::uint64_t non_coherent_atom_size = 0;
  std::uint32_t subgroup_size = 0;
  bool timestamps = false;  // the compute queue can write timestamps
  float timestamp_period_ns = 0;
  std::uint32_t timestamp_valid_bits = 0;  // of the compute queue's timestamps (they wrap there)
};

struct memory_heap {
  std::uint64_t size = 0;
  bool device_local = false;
};

struct device_info {
  std::uint32_t index = 0;  // position in vkEnumeratePhysicalDevices
  std::string name;
  VkPhysicalDeviceType type = VK_PHYSICAL_DEVICE_TYPE_OTHER;
  std::string driver_name;  // empty where the device cannot report it
  std::string driver_info;
  std::uint32_t api_version = 0;
  std::uint32_t vendor_id = 0;
  std::uint32_t device_id = 0;
  device_limits limits;
  std::vector<memory_heap> heaps;
  bool usable = false;  // has a compute queue and the formats the kernels need
  std::string unusable_reason;
  bool is_default = false;  // the device "auto" picks
};

// Which device to use: nullopt means "auto" (discrete, then integrated, then virtual, then CPU
// devices such as lavapipe; ties by index).
using device_choice = std::optional<std::uint32_t>;

// Parses "auto", "N" or "gpu:N". Throws input_error naming `what` otherwise.
device_choice parse_device_choice(const std::string& text, const char* what = "device");

// Lists the Vulkan devices; empty (with the reason in *why) where Vulkan or a device is missing.
// Throws vulkan_error only when a Vulkan call fails in an unexpected way.
std::vector<device_info> list_devices(std::string* why = nullptr);

// The instance-level Vulkan version the loader supports (VK_MAKE_API_VERSION), 0 where it has no
// vkEnumerateInstanceVersion (Vulkan 1.0).
std::uint32_t vulkan_loader_version();

// "discrete-gpu", "integrated-gpu", "virtual-gpu", "cpu", "other".
const char* to_string(VkPhysicalDeviceType type) noexcept;

}  // namespace vkinterp
