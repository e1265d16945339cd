#include "vkinterp/context.hpp"

#include <algorithm>
#include <cstdlib>
#include <cstring>

#include <fmt/format.h>

#include "gpu/context_state.hpp"
#include "vkinterp/error.hpp"

namespace vkinterp {

namespace detail {

namespace {

constexpr const char* validation_layer = "VK_LAYER_KHRONOS_validation";

VKAPI_ATTR VkBool32 VKAPI_CALL record_message(VkDebugUtilsMessageSeverityFlagBitsEXT severity,
                                              VkDebugUtilsMessageTypeFlagsEXT /*types*/,
                                              const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
  // Nothing may unwind through the driver's C frames: the message is recorded first, and an
  // exception from the caller's callback (or from running out of memory) is dropped.
  auto* state = static_cast<context_state*>(user);
  try {
    const char* level = severity >= VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT ? "error" : "warning";
    std::string message = fmt::format("validation {}: {}", level, data && data->pMessage ? data->pMessage : "?");
    {
      std::lock_guard lock(state->messages_mutex);
      state->messages.push_back(message);
    }
    if (state->message_callback) state->message_callback(message);
  } catch (...) {
  }
  return VK_FALSE;
}

std::vector<VkExtensionProperties> instance_extensions(const vk_dispatch& vk, const char* layer) {
  std::uint32_t count = 0;
  if (vk.vkEnumerateInstanceExtensionProperties(layer, &count, nullptr) != VK_SUCCESS) return {};
  std::vector<VkExtensionProperties> list(count);
  if (vk.vkEnumerateInstanceExtensionProperties(layer, &count, list.data()) != VK_SUCCESS) return {};
  list.resize(count);
  return list;
}

}  // namespace

bool has_extension(const std::vector<VkExtensionProperties>& list, const char* name) {
  return std::any_of(list.begin(), list.end(),
                     [&](const VkExtensionProperties& e) { return std::strcmp(e.extensionName, name) == 0; });
}

unique_instance create_instance(vk_dispatch& vk, context_state* messages, std::string* why) {
  auto unavailable = [&](std::string reason) {
    if (why) *why = std::move(reason);
    return unique_instance{};
  };
  if (!vk.load_global(&::vkGetInstanceProcAddr)) return unavailable("the Vulkan loader is incomplete");

  std::uint32_t version = VK_API_VERSION_1_0;
  if (vk.vkEnumerateInstanceVersion) vk.vkEnumerateInstanceVersion(&version);
  if (version < VK_API_VERSION_1_1) return unavailable("the Vulkan loader supports only Vulkan 1.0");

  const auto available = instance_extensions(vk, nullptr);
  std::vector<const char*> extensions;
  std::vector<const char*> layers;
  VkInstanceCreateFlags flags = 0;
  if (has_extension(available, VK_KHR_PORTABILITY_ENUMERATION_EXTENSION_NAME)) {
    extensions.push_back(VK_KHR_PORTABILITY_ENUMERATION_EXTENSION_NAME);
    flags |= VK_INSTANCE_CREATE_ENUMERATE_PORTABILITY_BIT_KHR;
  }

  VkDebugUtilsMessengerCreateInfoEXT messenger_info{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
  messenger_info.messageSeverity =
      VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
  messenger_info.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                               VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                               VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
  messenger_info.pfnUserCallback = &record_message;
  messenger_info.pUserData = messages;
  const VkValidationFeatureEnableEXT enables[] = {VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT};
  VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
  features.enabledValidationFeatureCount = 1;
  features.pEnabledValidationFeatures = enables;

  const void* next = nullptr;
  if (messages) {
    std::uint32_t count = 0;
    vk.vkEnumerateInstanceLayerProperties(&count, nullptr);
    std::vector<VkLayerProperties> props(count);
    vk.vkEnumerateInstanceLayerProperties(&count, props.data());
    const bool present = std::any_of(props.begin(), props.begin() + count, [](const VkLayerProperties& p) {
      return std::strcmp(p.layerName, validation_layer) == 0;
    });
    if (!present) {
      throw input_error(
          fmt::format("validation was requested but {} is not installed "
                      "(Debian package vulkan-validationlayers)",
                      validation_layer));
    }
    layers.push_back(validation_layer);
    const auto from_layer = instance_extensions(vk, validation_layer);
    if (!has_extension(available, VK_EXT_DEBUG_UTILS_EXTENSION_NAME) &&
        !has_extension(from_layer, VK_EXT_DEBUG_UTILS_EXTENSION_NAME)) {
      throw input_error("validation was requested but VK_EXT_debug_utils is not available");
    }
    extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
    next = &messenger_info;
    if (has_extension(from_layer, VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME)) {
      extensions.push_back(VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME);
      messenger_info.pNext = &features;
    }
  }

  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.pApplicationName = "vkinterp";
  app.pEngineName = "vkinterp";
  app.apiVersion = std::min<std::uint32_t>(version, VK_API_VERSION_1_3);
  VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  info.pNext = next;
  info.flags = flags;
  info.pApplicationInfo = &app;
  info.enabledLayerCount = static_cast<std::uint32_t>(layers.size());
  info.ppEnabledLayerNames = layers.data();
  info.enabledExtensionCount = static_cast<std::uint32_t>(extensions.size());
  info.ppEnabledExtensionNames = extensions.data();

  VkInstance instance = VK_NULL_HANDLE;
  const VkResult r = vk.vkCreateInstance(&info, nullptr, &instance);
  if (r == VK_ERROR_INCOMPATIBLE_DRIVER || r == VK_ERROR_INITIALIZATION_FAILED) {
    return unavailable(fmt::format("no Vulkan driver is installed (vkCreateInstance: {})", result_name(r)));
  }
  check(r, "vkCreateInstance");
  vk.load_instance(instance);
  unique_instance owner(vk, instance);
  if (messages) {
    VkDebugUtilsMessengerEXT messenger = VK_NULL_HANDLE;
    messenger_info.pNext = nullptr;
    check(vk.vkCreateDebugUtilsMessengerEXT(instance, &messenger_info, nullptr, &messenger),
          "vkCreateDebugUtilsMessengerEXT");
    owner.set_messenger(messenger);
  }
  return owner;
}

}  // namespace detail

context::context(std::unique_ptr<detail::context_state> state) : state_(std::move(state)) {}

detail::context_state& detail::state_of(context& ctx) noexcept {
  return *ctx.state_;
}
context::~context() = default;

std::shared_ptr<context> context::create(const context_options& options, std::string* why) {
  device_choice choice;
  std::string source = "device";
  if (options.device) {
    choice = *options.device;
  } else if (const char* env = std::getenv("VKINTERP_DEVICE"); env && *env) {
    if (std::strcmp(env, "cpu") == 0) {
      if (why) *why = "VKINTERP_DEVICE=cpu selects the CPU reference";
      return nullptr;
    }
    choice = parse_device_choice(env, "VKINTERP_DEVICE");
    source = fmt::format("VKINTERP_DEVICE={}: device", env);
  }

  auto state = std::make_unique<detail::context_state>();
  detail::vk_dispatch& vk = state->vk;
  state->validation = options.validation;
  state->message_callback = options.validation_callback;
  state->owned_instance = detail::create_instance(vk, options.validation ? state.get() : nullptr, why);
  if (!state->owned_instance.get()) return nullptr;
  state->instance = state->owned_instance.get();

  std::uint32_t count = 0;
  detail::check(vk.vkEnumeratePhysicalDevices(state->instance, &count, nullptr), "vkEnumeratePhysicalDevices");
  std::vector<VkPhysicalDevice> physical(count);
  detail::check(vk.vkEnumeratePhysicalDevices(state->instance, &count, physical.data()), "vkEnumeratePhysicalDevices");
  std::vector<device_info> devices;
  std::vector<std::uint32_t> families(count);
  for (std::uint32_t i = 0; i < count; ++i) {
    devices.push_back(detail::probe_device(vk, physical[i], i, &families[i]));
  }
  const int best = detail::default_device(devices);
  int index = best;
  if (choice) {
    if (*choice >= count) {
      throw input_error(
          fmt::format("{} {} does not exist: this machine has {} Vulkan device{} "
                      "(see 'vkinterp devices')",
                      source, *choice, count, count == 1 ? "" : "s"));
    }
    index = static_cast<int>(*choice);
    if (!devices[index].usable) {
      throw input_error(fmt::format("{} {} ({}) cannot run vkinterp: {}", source, index, devices[index].name,
                                    devices[index].unusable_reason));
    }
  } else if (best < 0) {
    if (why) {
      *why = count == 0 ? "the Vulkan loader found no physical device"
                        : "no Vulkan device supports what vkinterp needs (see 'vkinterp devices')";
    }
    return nullptr;
  }

  state->physical_device = physical[index];
  state->queue_family = families[index];
  state->info = devices[index];
  state->info.is_default = index == best;
  vk.vkGetPhysicalDeviceMemoryProperties(state->physical_device, &state->memory);

  const float priority = 1.0f;
  VkDeviceQueueCreateInfo queue_info{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  queue_info.queueFamilyIndex = state->queue_family;
  queue_info.queueCount = 1;
  queue_info.pQueuePriorities = &priority;
  // Writing results straight into host memory, where the device can import it.
  std::uint32_t extension_count = 0;
  vk.vkEnumerateDeviceExtensionProperties(state->physical_device, nullptr, &extension_count, nullptr);
  std::vector<VkExtensionProperties> available(extension_count);
  vk.vkEnumerateDeviceExtensionProperties(state->physical_device, nullptr, &extension_count, available.data());
  std::vector<const char*> extensions;
  if (detail::has_extension(available, VK_EXT_EXTERNAL_MEMORY_HOST_EXTENSION_NAME)) {
    VkPhysicalDeviceExternalMemoryHostPropertiesEXT host{
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_EXTERNAL_MEMORY_HOST_PROPERTIES_EXT};
    VkPhysicalDeviceProperties2 props{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
    props.pNext = &host;
    vk.vkGetPhysicalDeviceProperties2(state->physical_device, &props);
    if (host.minImportedHostPointerAlignment > 0) {
      extensions.push_back(VK_EXT_EXTERNAL_MEMORY_HOST_EXTENSION_NAME);
      state->host_import = true;
      state->import_alignment = host.minImportedHostPointerAlignment;
    }
  }
  // Timeline semaphores back the tickets of submit(); fences where the device has none.
  VkPhysicalDeviceTimelineSemaphoreFeatures timeline{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_TIMELINE_SEMAPHORE_FEATURES};
  const bool core_timeline = state->info.api_version >= VK_API_VERSION_1_2;
  if (core_timeline || detail::has_extension(available, VK_KHR_TIMELINE_SEMAPHORE_EXTENSION_NAME)) {
    VkPhysicalDeviceFeatures2 features{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
    features.pNext = &timeline;
    vk.vkGetPhysicalDeviceFeatures2(state->physical_device, &features);
    timeline.pNext = nullptr;
    if (timeline.timelineSemaphore && !core_timeline) extensions.push_back(VK_KHR_TIMELINE_SEMAPHORE_EXTENSION_NAME);
  }
  // 64-bit integers let the kernels write a row in two stores instead of four on drivers that
  // store scalars (the storage_buffer_64 output path); enabled where the device has them.
  VkPhysicalDeviceFeatures supported{};
  vk.vkGetPhysicalDeviceFeatures(state->physical_device, &supported);
  VkPhysicalDeviceFeatures enabled{};
  enabled.shaderInt64 = supported.shaderInt64;
  state->int64 = supported.shaderInt64 == VK_TRUE;
  VkDeviceCreateInfo device_info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
  if (timeline.timelineSemaphore) device_info.pNext = &timeline;
  device_info.pEnabledFeatures = &enabled;
  device_info.queueCreateInfoCount = 1;
  device_info.pQueueCreateInfos = &queue_info;
  device_info.enabledExtensionCount = static_cast<std::uint32_t>(extensions.size());
  device_info.ppEnabledExtensionNames = extensions.data();
  VkDevice device = VK_NULL_HANDLE;
  detail::check(vk.vkCreateDevice(state->physical_device, &device_info, nullptr, &device), "vkCreateDevice");
  state->owned_device = detail::unique_device(vk, device);
  state->device = device;
  vk.load_device(device);
  vk.vkGetDeviceQueue(device, state->queue_family, 0, &state->queue);
  state->timeline = timeline.timelineSemaphore && vk.vkWaitSemaphores && vk.vkGetSemaphoreCounterValue;
  return std::shared_ptr<context>(new context(std::move(state)));
}

std::shared_ptr<context> context::borrow(const borrowed_device& from) {
  auto missing = [](const char* what) { throw input_error(fmt::format("context::borrow: {} is null", what)); };
  if (!from.instance) missing("instance");
  if (!from.physical_device) missing("physical_device");
  if (!from.device) missing("device");
  if (!from.queue) missing("queue");
  if (static_cast<bool>(from.lock_queue) != static_cast<bool>(from.unlock_queue)) {
    throw input_error("context::borrow: give both lock_queue and unlock_queue, or neither");
  }
  if (from.api_version != 0 && from.api_version < VK_API_VERSION_1_1) {
    throw input_error(
        fmt::format("context::borrow: the instance was created for Vulkan {}.{} (api_version); "
                    "vkinterp needs 1.1 or later",
                    VK_API_VERSION_MAJOR(from.api_version), VK_API_VERSION_MINOR(from.api_version)));
  }

  auto state = std::make_unique<detail::context_state>();
  detail::vk_dispatch& vk = state->vk;
  if (!vk.load_global(from.get_instance_proc_addr ? from.get_instance_proc_addr : &::vkGetInstanceProcAddr)) {
    throw input_error("context::borrow: get_instance_proc_addr does not give vkCreateInstance");
  }
  vk.load_instance(from.instance);
  if (!vk.vkGetPhysicalDeviceProperties2 || !vk.vkGetDeviceProcAddr) {
    throw input_error(
        "context::borrow: the instance does not offer Vulkan 1.1 (create it with apiVersion 1.1 or later)");
  }
  state->borrowed = true;
  state->instance = from.instance;
  state->physical_device = from.physical_device;
  state->device = from.device;
  state->queue = from.queue;
  state->queue_family = from.queue_family;
  state->lock_queue = from.lock_queue;
  state->unlock_queue = from.unlock_queue;

  state->info = detail::probe_device(vk, from.physical_device, 0, nullptr);
  if (!state->info.usable) {
    throw input_error(fmt::format("context::borrow: device '{}' cannot run vkinterp: {}", state->info.name,
                                  state->info.unusable_reason));
  }
  std::uint32_t family_count = 0;
  vk.vkGetPhysicalDeviceQueueFamilyProperties(from.physical_device, &family_count, nullptr);
  std::vector<VkQueueFamilyProperties> families(family_count);
  vk.vkGetPhysicalDeviceQueueFamilyProperties(from.physical_device, &family_count, families.data());
  if (from.queue_family >= family_count) {
    throw input_error(fmt::format("context::borrow: queue family {} does not exist: device '{}' has {}",
                                  from.queue_family, state->info.name, family_count));
  }
  const VkQueueFamilyProperties& family = families[from.queue_family];
  if (!(family.queueFlags & VK_QUEUE_COMPUTE_BIT)) {
    throw input_error(fmt::format("context::borrow: queue family {} of device '{}' does not support compute",
                                  from.queue_family, state->info.name));
  }
  device_limits& limits = state->info.limits;
  limits.timestamps = family.timestampValidBits > 0 && limits.timestamp_period_ns > 0;
  limits.timestamp_valid_bits = family.timestampValidBits;
  vk.vkGetPhysicalDeviceMemoryProperties(from.physical_device, &state->memory);

  auto enabled = [&](const char* name) {
    return std::find(from.enabled_extensions.begin(), from.enabled_extensions.end(), name) !=
           from.enabled_extensions.end();
  };
  vk.load_device(from.device);
  if (enabled(VK_EXT_EXTERNAL_MEMORY_HOST_EXTENSION_NAME) && vk.vkGetMemoryHostPointerPropertiesEXT) {
    VkPhysicalDeviceExternalMemoryHostPropertiesEXT host{
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_EXTERNAL_MEMORY_HOST_PROPERTIES_EXT};
    VkPhysicalDeviceProperties2 props{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2};
    props.pNext = &host;
    vk.vkGetPhysicalDeviceProperties2(from.physical_device, &props);
    state->host_import = host.minImportedHostPointerAlignment > 0;
    state->import_alignment = host.minImportedHostPointerAlignment;
  }
  if (from.timeline_semaphore) {
    if (!vk.vkWaitSemaphores || !vk.vkGetSemaphoreCounterValue) {
      throw input_error(
          "context::borrow: timeline_semaphore is set but the device has no vkWaitSemaphores (Vulkan 1.2 or "
          "VK_KHR_timeline_semaphore)");
    }
    state->timeline = true;
  }
  state->int64 = from.shader_int64;
  return std::shared_ptr<context>(new context(std::move(state)));
}

bool context::borrowed() const noexcept {
  return state_->borrowed;
}

const device_info& context::device() const noexcept {
  return state_->info;
}

std::vector<std::string> context::validation_messages() const {
  std::lock_guard lock(state_->messages_mutex);
  return state_->messages;
}

std::size_t context::validation_message_count() const {
  std::lock_guard lock(state_->messages_mutex);
  return state_->messages.size();
}

void context::clear_validation_messages() {
  std::lock_guard lock(state_->messages_mutex);
  state_->messages.clear();
}

bool context::validation_enabled() const noexcept {
  return state_->validation;
}

bool context::lost() const noexcept {
  return state_->lost.load();
}

namespace detail {

VkResult queue_submit(context_state& st, std::uint32_t count, const VkSubmitInfo* submits, VkFence fence) {
  std::lock_guard lock(st.queue_mutex);
  if (!st.lock_queue) return st.vk.vkQueueSubmit(st.queue, count, submits, fence);
  st.lock_queue();
  struct unlock {
    const std::function<void()>& f;
    ~unlock() { f(); }
  } guard{st.unlock_queue};
  return st.vk.vkQueueSubmit(st.queue, count, submits, fence);
}

void throw_if_lost(const context_state& st) {
  if (st.lost.load()) {
    const char* call = st.lost_in.load();
    throw device_lost_error(call ? call : "a Vulkan call", st.info.name, true);
  }
}

}  // namespace detail

}  // namespace vkinterp
