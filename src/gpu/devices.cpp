#include <charconv>
#include <cstring>

#include <fmt/format.h>

#include "gpu/context_state.hpp"
#include "vkinterp/devices.hpp"
#include "vkinterp/error.hpp"

namespace vkinterp {

namespace detail {

namespace {

bool has_buffer_feature(const vk_dispatch& vk, VkPhysicalDevice device, VkFormat format, VkFormatFeatureFlags needed) {
  VkFormatProperties props{};
  vk.vkGetPhysicalDeviceFormatProperties(device, format, &props);
  return (props.bufferFeatures & needed) == needed;
}

int type_rank(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU:
      return 0;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU:
      return 1;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU:
      return 2;
    case VK_PHYSICAL_DEVICE_TYPE_CPU:
      return 3;
    default:
      return 4;
  }
}

}  // namespace

device_info probe_device(const vk_dispatch& vk, VkPhysicalDevice device, std::uint32_t index,
                         std::uint32_t* queue_family) {
  device_info info;
  info.index = index;

  VkPhysicalDeviceProperties props{};
  vk.vkGetPhysicalDeviceProperties(device, &props);
  VkPhysicalDeviceDriverProperties driver{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES};
  VkPhysicalDeviceSubgroupProperties subgroup{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_SUBGROUP_PROPERTIES};
  VkPhysicalDeviceProperties2 props2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
  if (props.apiVersion >= VK_API_VERSION_1_1 && vk.vkGetPhysicalDeviceProperties2) {
    props2.pNext = &subgroup;
    if (props.apiVersion >= VK_API_VERSION_1_2) subgroup.pNext = &driver;
    vk.vkGetPhysicalDeviceProperties2(device, &props2);
  }
  info.name = props.deviceName;
  info.type = props.deviceType;
  info.api_version = props.apiVersion;
  info.vendor_id = props.vendorID;
  info.device_id = props.deviceID;
  info.driver_name = driver.driverName;
  info.driver_info = driver.driverInfo;

  const VkPhysicalDeviceLimits& l = props.limits;
  device_limits& out = info.limits;
  out.max_storage_buffer_range = l.maxStorageBufferRange;
  out.max_texel_buffer_elements = l.maxTexelBufferElements;
  std::memcpy(out.max_compute_work_group_count, l.maxComputeWorkGroupCount, sizeof(l.maxComputeWorkGroupCount));
  std::memcpy(out.max_compute_work_group_size, l.maxComputeWorkGroupSize, sizeof(l.maxComputeWorkGroupSize));
  out.max_compute_work_group_invocations = l.maxComputeWorkGroupInvocations;
  out.max_push_constants_size = l.maxPushConstantsSize;
  out.min_texel_buffer_offset_alignment = l.minTexelBufferOffsetAlignment;
  out.min_storage_buffer_offset_alignment = l.minStorageBufferOffsetAlignment;
  out.non_coherent_atom_size = l.nonCoherentAtomSize;
  out.subgroup_size = subgroup.subgroupSize;
  out.timestamp_period_ns = l.timestampPeriod;

  VkPhysicalDeviceMemoryProperties memory{};
  vk.vkGetPhysicalDeviceMemoryProperties(device, &memory);
  for (std::uint32_t i = 0; i < memory.memoryHeapCount; ++i) {
    info.heaps.push_back(
        {memory.memoryHeaps[i].size, (memory.memoryHeaps[i].flags & VK_MEMORY_HEAP_DEVICE_LOCAL_BIT) != 0});
  }

  std::uint32_t family_count = 0;
  vk.vkGetPhysicalDeviceQueueFamilyProperties(device, &family_count, nullptr);
  std::vector<VkQueueFamilyProperties> families(family_count);
  vk.vkGetPhysicalDeviceQueueFamilyProperties(device, &family_count, families.data());
  int chosen = -1;
  for (std::uint32_t i = 0; i < family_count; ++i) {
    if (!(families[i].queueFlags & VK_QUEUE_COMPUTE_BIT) || families[i].queueCount == 0) continue;
    // Prefer a family that can time the kernels.
    if (chosen < 0 || (families[chosen].timestampValidBits == 0 && families[i].timestampValidBits > 0)) {
      chosen = static_cast<int>(i);
    }
  }
  if (chosen < 0) {
    info.unusable_reason = "no queue family supports compute";
    return info;
  }
  if (queue_family) *queue_family = static_cast<std::uint32_t>(chosen);
  out.timestamps = families[chosen].timestampValidBits > 0 && l.timestampPeriod > 0;
  out.timestamp_valid_bits = families[chosen].timestampValidBits;

  const bool formats =
      has_buffer_feature(vk, device, VK_FORMAT_R32_UINT, VK_FORMAT_FEATURE_UNIFORM_TEXEL_BUFFER_BIT) &&
      has_buffer_feature(vk, device, VK_FORMAT_R32_SFLOAT, VK_FORMAT_FEATURE_UNIFORM_TEXEL_BUFFER_BIT) &&
      has_buffer_feature(vk, device, VK_FORMAT_R32G32_UINT, VK_FORMAT_FEATURE_UNIFORM_TEXEL_BUFFER_BIT) &&
      has_buffer_feature(vk, device, VK_FORMAT_R32G32B32A32_UINT, VK_FORMAT_FEATURE_UNIFORM_TEXEL_BUFFER_BIT) &&
      has_buffer_feature(vk, device, VK_FORMAT_R32G32B32A32_SFLOAT,
                         VK_FORMAT_FEATURE_UNIFORM_TEXEL_BUFFER_BIT | VK_FORMAT_FEATURE_STORAGE_TEXEL_BUFFER_BIT);
  if (!formats) {
    info.unusable_reason = "the texel buffer formats the kernels read and write are not supported";
    return info;
  }
  if (props.apiVersion < VK_API_VERSION_1_1) {
    info.unusable_reason = "Vulkan 1.1 is required";
    return info;
  }
  info.usable = true;
  return info;
}

int default_device(const std::vector<device_info>& devices) {
  int best = -1;
  for (std::size_t i = 0; i < devices.size(); ++i) {
    if (!devices[i].usable) continue;
    if (best < 0 || type_rank(devices[i].type) < type_rank(devices[best].type)) best = static_cast<int>(i);
  }
  return best;
}

}  // namespace detail

device_choice parse_device_choice(const std::string& text, const char* what) {
  if (text.empty() || text == "auto" || text == "gpu") return std::nullopt;
  std::string_view digits = text;
  if (digits.rfind("gpu:", 0) == 0) digits.remove_prefix(4);
  std::uint32_t index = 0;
  auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), index);
  if (digits.empty() || ec != std::errc() || end != digits.data() + digits.size()) {
    throw input_error(fmt::format("{} '{}' is not one of auto, gpu, gpu:N", what, text));
  }
  return index;
}

std::vector<device_info> list_devices(std::string* why) {
  detail::vk_dispatch vk;
  detail::unique_instance instance = detail::create_instance(vk, nullptr, why);
  if (!instance.get()) return {};
  std::uint32_t count = 0;
  detail::check(vk.vkEnumeratePhysicalDevices(instance.get(), &count, nullptr), "vkEnumeratePhysicalDevices");
  std::vector<VkPhysicalDevice> physical(count);
  detail::check(vk.vkEnumeratePhysicalDevices(instance.get(), &count, physical.data()), "vkEnumeratePhysicalDevices");
  std::vector<device_info> devices;
  for (std::uint32_t i = 0; i < count; ++i) devices.push_back(detail::probe_device(vk, physical[i], i, nullptr));
  const int best = detail::default_device(devices);
  if (best >= 0) devices[best].is_default = true;
  if (devices.empty() && why) *why = "the Vulkan loader found no physical device";
  return devices;
}

const char* to_string(VkPhysicalDeviceType type) noexcept {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU:
      return "discrete-gpu";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU:
      return "integrated-gpu";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU:
      return "virtual-gpu";
    case VK_PHYSICAL_DEVICE_TYPE_CPU:
      return "cpu";
    default:
      return "other";
  }
}

std::uint32_t vulkan_loader_version() {
  detail::vk_dispatch vk;
  if (!vk.load_global(&::vkGetInstanceProcAddr) || !vk.vkEnumerateInstanceVersion) return 0;
  std::uint32_t version = 0;
  return vk.vkEnumerateInstanceVersion(&version) == VK_SUCCESS ? version : 0;
}

}  // namespace vkinterp
