#pragma once
// Every GPU test runs on a context with the Vulkan validation layer, and any message it
// reports (during the test, or while the suite's context is destroyed) fails the test.

#include <gtest/gtest.h>

#include <cstring>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

#include "gpu/context_state.hpp"
#include "vkinterp/agreement.hpp"
#include "vkinterp/context.hpp"
#include "vkinterp/evaluator.hpp"
#include "vkinterp/gpu_evaluator.hpp"

namespace vkinterp::test {

class gpu_test : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    context_options options;
    options.validation = true;
    options.validation_callback = [](const std::string& m) {
      std::lock_guard lock(mutex());
      messages().push_back(m);
    };
    ctx_ = context::create(options, &why_);
  }
  static void TearDownTestSuite() {
    ctx_.reset();
    std::lock_guard lock(mutex());
    for (const std::string& m : messages()) ADD_FAILURE() << "while destroying the context: " << m;
    messages().clear();
  }
  void SetUp() override {
    ASSERT_TRUE(ctx_) << "no Vulkan device: " << why_ << " (cmake/setup.sh installs lavapipe)";
    std::lock_guard lock(mutex());
    messages().clear();
  }
  void TearDown() override {
    std::lock_guard lock(mutex());
    for (const std::string& m : messages()) ADD_FAILURE() << m;
    messages().clear();
  }

  // An engine on the suite's context. The tests name the output path rather than measure it in
  // every test process (measuring is tested on its own, and the family conformance tests run
  // both paths).
  static std::unique_ptr<gpu_evaluator> gpu(output_binding path = output_binding::storage_buffer) {
    gpu_options options;
    options.output_binding = path;
    return make_gpu_evaluator(ctx_, options);
  }

  static inline std::shared_ptr<context> ctx_;
  static inline std::string why_;

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  static std::vector<std::string>& messages() {
    static std::vector<std::string> m;
    return m;
  }
};

// A GPU result against the CPU reference: within gpu_ulp_budget ULPs of each curve's scale, the
// agreement docs/PRECISION.md promises on every device (lavapipe: bit-identical). Results of one
// engine by two paths are compared bit for bit instead, which holds on any device: the same
// kernels on the same inputs.
inline void expect_agrees_with_cpu(const batch& b, const eval_options& o, const samples& got) {
  const agreement a = compare(b, make_cpu_evaluator()->evaluate(b, o), got);
  EXPECT_LE(a.max_ulps, gpu_ulp_budget) << "worst row " << a.worst_row;
  EXPECT_GT(a.values, 0u);
}

// What a device offers, read from Vulkan here rather than from the engine under test.
struct device_facts {
  bool device_local = false;               // some memory type is device-local
  bool host_visible_device_local = false;  // some device-local type is host-visible
  bool timeline_semaphores = false;        // the timelineSemaphore feature (Vulkan 1.2 or the KHR extension)
};

inline device_facts facts_of(context& ctx) {
  const VkPhysicalDevice pd = detail::state_of(ctx).physical_device;
  device_facts f;
  VkPhysicalDeviceMemoryProperties memory{};
  vkGetPhysicalDeviceMemoryProperties(pd, &memory);
  for (std::uint32_t i = 0; i < memory.memoryTypeCount; ++i) {
    const VkMemoryPropertyFlags flags = memory.memoryTypes[i].propertyFlags;
    if (!(flags & VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT)) continue;
    f.device_local = true;
    f.host_visible_device_local |= (flags & VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT) != 0;
  }
  VkPhysicalDeviceProperties props{};
  vkGetPhysicalDeviceProperties(pd, &props);
  std::uint32_t count = 0;
  vkEnumerateDeviceExtensionProperties(pd, nullptr, &count, nullptr);
  std::vector<VkExtensionProperties> extensions(count);
  vkEnumerateDeviceExtensionProperties(pd, nullptr, &count, extensions.data());
  bool listed = props.apiVersion >= VK_API_VERSION_1_2;
  for (const VkExtensionProperties& e : extensions) {
    listed |= std::strcmp(e.extensionName, VK_KHR_TIMELINE_SEMAPHORE_EXTENSION_NAME) == 0;
  }
  if (listed) {
    VkPhysicalDeviceTimelineSemaphoreFeatures timeline{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_TIMELINE_SEMAPHORE_FEATURES};
    VkPhysicalDeviceFeatures2 features{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2};
    features.pNext = &timeline;
    vkGetPhysicalDeviceFeatures2(pd, &features);
    f.timeline_semaphores = timeline.timelineSemaphore == VK_TRUE;
  }
  return f;
}

}  // namespace vkinterp::test
