// The embeddable API: asynchronous jobs (tickets on timeline semaphores or fences, waits that
// time out, several jobs in flight, two threads submitting, the forced staging path) and a
// context borrowed from an application that created its own instance, device and queue, with its
// own validation messenger: any message fails, and the application's handles must survive
// vkinterp and be destroyed by the application without a leak report.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <mutex>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "gpu/context_state.hpp"
#include "support/gpu_fixture.hpp"
#include "support/random_batch.hpp"
#include "vkinterp/vkinterp.hpp"

namespace vkinterp::test {
namespace {

using namespace std::chrono_literals;

batch mixed_batch(std::uint32_t seed, std::size_t curves = 40) {
  batch_shape shape;
  shape.curves = curves;
  shape.types = {curve_type::linear,  curve_type::cardinal,         curve_type::hermite,  curve_type::bspline,
                 curve_type::natural, curve_type::kochanek_bartels, curve_type::monotone, curve_type::matrix};
  shape.at_fraction = 0.2;
  shape.closed_fraction = 0.2;
  shape.exponents = true;
  return random_batch(seed, shape);
}

// Every value of `got` equals the one of `want`, up to the sign of a zero.
void expect_same(const samples& got, const samples& want, int derivatives) {
  ASSERT_EQ(got.position.size(), want.position.size());
  auto same = [](const std::vector<glm::vec4>& a, const std::vector<glm::vec4>& b, const char* what) {
    ASSERT_EQ(a.size(), b.size()) << what;
    for (std::size_t i = 0; i < a.size(); ++i) {
      for (int k = 0; k < 4; ++k) ASSERT_EQ(a[i][k], b[i][k]) << what << " row " << i << " component " << k;
    }
  };
  same(got.position, want.position, "position");
  if (derivatives >= 1) same(got.derivative, want.derivative, "d/du");
  if (derivatives >= 2) same(got.second, want.second, "d2/du2");
}

// What a job gives through a submitted ticket, staging or the caller's command buffer: the bits
// the same engine's evaluate() gives (the same kernels on the same inputs, on any device), and
// within gpu_ulp_budget of the CPU reference (docs/PRECISION.md; on lavapipe bit-identical).
void expect_reference(gpu_evaluator& engine, const batch& b, const eval_options& o, const samples& got) {
  expect_same(got, engine.evaluate(b, o), o.derivatives);
  expect_agrees_with_cpu(b, o, got);
}

class Submit : public gpu_test {};

TEST_F(Submit, ATicketGivesWhatTheCpuReferenceGives) {
  auto engine = make_gpu_evaluator(ctx_);
  for (int d = 0; d <= 2; ++d) {
    SCOPED_TRACE("derivatives " + std::to_string(d));
    eval_options o;
    o.derivatives = d;
    const batch b = mixed_batch(31 + d);
    ticket t = engine->submit(b, o);
    ASSERT_TRUE(t.valid());
    EXPECT_EQ(t.wait(std::chrono::seconds(60)), wait_status::ready);
    expect_reference(*engine, b, o, t.get());
    EXPECT_FALSE(t.valid());
  }
  // Timeline semaphores wherever the device has them; staging only where the device has
  // device-local memory and none of it is host-visible (a discrete GPU without mappable video
  // memory), read from the device here rather than from the engine.
  const device_facts facts = facts_of(*ctx_);
  EXPECT_EQ(engine->uses_timeline(), facts.timeline_semaphores);
  EXPECT_EQ(engine->uses_staging(), facts.device_local && !facts.host_visible_device_local);
}

TEST_F(Submit, SeveralJobsInFlightComeBackInAnyOrder) {
  auto engine = make_gpu_evaluator(ctx_);
  eval_options o;
  o.derivatives = 1;
  o.max_chunk_segments = 97;  // several chunks per job, each with its own descriptor set
  std::vector<batch> batches;
  std::vector<ticket> tickets;
  for (std::uint32_t i = 0; i < 6; ++i) {
    batches.push_back(mixed_batch(100 + i));
    tickets.push_back(engine->submit(batches.back(), o));
  }
  for (std::size_t i = tickets.size(); i-- > 0;) {
    SCOPED_TRACE("job " + std::to_string(i));
    expect_reference(*engine, batches[i], o, tickets[i].get());
  }
  // Synchronous evaluation on the same engine still works between submissions.
  const batch b = mixed_batch(7);
  ticket t = engine->submit(b, o);
  const samples between = engine->evaluate(b, o);
  expect_agrees_with_cpu(b, o, between);
  expect_same(t.get(), between, 1);
}

TEST_F(Submit, TheForcedStagingPathGivesTheSameRows) {
  gpu_options go;
  go.force_staging = true;
  auto engine = make_gpu_evaluator(ctx_, go);
  EXPECT_TRUE(engine->uses_staging());
  eval_options o;
  o.derivatives = 2;
  o.max_chunk_segments = 50;
  for (std::uint32_t seed : {3u, 4u}) {
    const batch b = mixed_batch(seed);
    expect_reference(*engine, b, o, engine->submit(b, o).get());
  }
}

TEST_F(Submit, AWaitThatTimesOutLosesNothing) {
  auto engine = make_gpu_evaluator(ctx_);
  // A job that takes this device at least 50 ms, found by doubling.
  batch b;
  curve c;
  c.components = 3;
  c.samples_per_segment = 64;
  for (int i = 0; i < 3 * 1024; ++i) c.points.push_back(static_cast<float>(i % 7));
  b.curves.push_back(c);
  eval_options o;
  o.memory_budget = 1ull << 30;
  engine->submit(b, o).get();  // the pipelines are made: what follows times the job alone
  // Doubled while the device takes under 50 ms after submit() returns (packing the job on the
  // host comes before), up to 512 curves (about 560 MB, within the budget; 256 where staging
  // buffers double it).
  const std::size_t most = engine->uses_staging() ? 256 : 512;
  auto elapsed = std::chrono::steady_clock::duration::zero();
  for (;;) {
    ticket running = engine->submit(b, o);
    const auto start = std::chrono::steady_clock::now();
    running.wait(std::chrono::seconds(60));
    elapsed = std::chrono::steady_clock::now() - start;
    if (elapsed > 50ms || b.curves.size() >= most) break;
    const std::size_t n = b.curves.size();
    for (std::size_t i = 0; i < n; ++i) b.curves.push_back(c);
  }
  // A wait that times out leaves the job running and its ticket whole. On a CPU device the
  // submitting thread can be kept off the cores until the job is done, so a job may be found
  // finished at once: try a few times, and require a poll to have timed out (a 1 ms wait that
  // times out is counted too, but on a loaded machine the job may end within it every time).
  int zero_timeouts = 0, short_timeouts = 0;
  samples s;
  for (int attempt = 0; attempt < 6 && (zero_timeouts == 0 || short_timeouts == 0); ++attempt) {
    ticket t = engine->submit(b, o);
    if (t.wait(0ns) == wait_status::timeout) {  // polled: still running
      ++zero_timeouts;
      if (t.wait(1ms) == wait_status::timeout) ++short_timeouts;
    }
    EXPECT_TRUE(t.valid());
    s = t.get();
    EXPECT_FALSE(t.valid());
    ASSERT_EQ(s.position.size(), batch_layout(b).total_samples());
  }
  if (elapsed > 50ms) {  // a device that never took 50 ms for the largest job is not asked to
    EXPECT_GT(zero_timeouts, 0);
  }
  std::printf("  %d polls and %d 1 ms waits timed out\n", zero_timeouts, short_timeouts);
  // The last sample of every curve is its last point.
  const std::uint64_t per_curve = batch_layout(b).total_samples() / b.curves.size();
  for (std::size_t k = 0; k < b.curves.size(); k += 97) {
    const glm::vec4 last = s.position[(k + 1) * per_curve - 1];
    for (int q = 0; q < 3; ++q) EXPECT_EQ(last[q], c.points[3 * 1023 + q]) << "curve " << k;
  }
}

TEST_F(Submit, TwoThreadsSubmitToOneEngine) {
  auto engine = make_gpu_evaluator(ctx_);
  std::vector<batch> batches;
  for (std::uint32_t i = 0; i < 16; ++i) batches.push_back(mixed_batch(200 + i, 10));
  std::vector<samples> results(batches.size());
  auto worker = [&](std::size_t first) {
    for (std::size_t i = first; i < batches.size(); i += 2) {
      eval_options o;
      o.derivatives = 1;
      ticket t = engine->submit(batches[i], o);
      while (t.wait(100us) == wait_status::timeout) {
      }
      results[i] = t.get();
    }
  };
  std::thread a(worker, 0), b(worker, 1);
  a.join();
  b.join();
  eval_options o;
  o.derivatives = 1;
  for (std::size_t i = 0; i < batches.size(); ++i) {
    SCOPED_TRACE("job " + std::to_string(i));
    expect_reference(*engine, batches[i], o, results[i]);
  }
}

// A validated_batch is taken as it is by submit(), evaluate() and arc_lengths(): the rows and
// lengths of the plain batch, which the reference checks.
TEST_F(Submit, AValidatedBatchGivesWhatThePlainBatchGives) {
  auto engine = make_gpu_evaluator(ctx_);
  eval_options o;
  o.derivatives = 1;
  const batch plain = mixed_batch(41);
  const validated_batch checked(plain);
  expect_reference(*engine, plain, o, engine->submit(checked, o).get());
  expect_same(engine->evaluate(checked, o), engine->evaluate(plain, o), o.derivatives);
  const std::vector<arc_length> lengths = engine->arc_lengths(checked), plain_lengths = engine->arc_lengths(plain);
  ASSERT_EQ(lengths.size(), plain_lengths.size());
  for (std::size_t i = 0; i < lengths.size(); ++i) EXPECT_EQ(lengths[i].length, plain_lengths[i].length) << i;
}

TEST_F(Submit, BadJobsAreRefusedBeforeAnythingIsSubmitted) {
  auto engine = make_gpu_evaluator(ctx_);
  batch b = mixed_batch(5);
  b.curves[3].points.pop_back();
  try {
    engine->submit(b);
    FAIL() << "a curve with a partial point was accepted";
  } catch (const input_error& e) {
    EXPECT_NE(std::string(e.what()).find("curve 3"), std::string::npos) << e.what();
  }
  eval_options small;
  small.memory_budget = 4096;
  try {
    engine->submit(mixed_batch(6), small);
    FAIL() << "a job beyond the memory budget was accepted";
  } catch (const input_error& e) {
    EXPECT_NE(std::string(e.what()).find("more than the memory budget of 4096 bytes"), std::string::npos) << e.what();
  }
  ticket empty;
  EXPECT_THROW(empty.wait(0ns), input_error);
  EXPECT_THROW(empty.get(), input_error);
  // The engine is still usable.
  const batch good = mixed_batch(8);
  expect_reference(*engine, good, {}, engine->submit(good).get());
}

TEST_F(Submit, DroppingTicketsAndTheEngineWithJobsRunningIsSafe) {
  auto engine = make_gpu_evaluator(ctx_);
  std::vector<ticket> tickets;
  for (std::uint32_t i = 0; i < 4; ++i) tickets.push_back(engine->submit(mixed_batch(300 + i)));
  tickets.erase(tickets.begin());  // waits for that job
  engine.reset();                  // waits for the others
  const samples s = tickets.back().get();
  EXPECT_EQ(s.position.size(), batch_layout(mixed_batch(303)).total_samples());
}

// ---- a borrowed context ----

// An application's own Vulkan set-up, with the validation layer and a messenger of its own.
class Application {
 public:
  explicit Application(bool timeline) {
    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.apiVersion = VK_API_VERSION_1_2;
    const char* layers[] = {"VK_LAYER_KHRONOS_validation"};
    const char* extensions[] = {VK_EXT_DEBUG_UTILS_EXTENSION_NAME, VK_EXT_VALIDATION_FEATURES_EXTENSION_NAME};
    VkDebugUtilsMessengerCreateInfoEXT messenger{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
    messenger.messageSeverity =
        VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT | VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
    messenger.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                            VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                            VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
    messenger.pfnUserCallback = &Application::on_message;
    messenger.pUserData = this;
    // Synchronization validation too: a barrier missing around recorded work is reported.
    const VkValidationFeatureEnableEXT enables[] = {VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT};
    VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
    features.enabledValidationFeatureCount = 1;
    features.pEnabledValidationFeatures = enables;
    messenger.pNext = &features;
    VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    info.pNext = &messenger;
    info.pApplicationInfo = &app;
    info.enabledLayerCount = 1;
    info.ppEnabledLayerNames = layers;
    info.enabledExtensionCount = 2;
    info.ppEnabledExtensionNames = extensions;
    if (vkCreateInstance(&info, nullptr, &instance) != VK_SUCCESS) return;
    auto create_messenger = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance, "vkCreateDebugUtilsMessengerEXT"));
    messenger.pNext = nullptr;
    create_messenger(instance, &messenger, nullptr, &debug);

    std::uint32_t count = 0;
    vkEnumeratePhysicalDevices(instance, &count, nullptr);
    std::vector<VkPhysicalDevice> devices(count);
    vkEnumeratePhysicalDevices(instance, &count, devices.data());
    // The device the suite's own contexts run on (VKINTERP_DEVICE, else the one "auto" picks),
    // where a machine has several.
    std::uint32_t wanted = 0;
    for (const device_info& d : list_devices()) {
      if (d.is_default) wanted = d.index;
    }
    if (const char* env = std::getenv("VKINTERP_DEVICE"); env && *env) {
      if (const device_choice choice = parse_device_choice(env, "VKINTERP_DEVICE")) wanted = *choice;
    }
    if (wanted < devices.size()) std::swap(devices[0], devices[wanted]);
    for (VkPhysicalDevice d : devices) {
      std::uint32_t families = 0;
      vkGetPhysicalDeviceQueueFamilyProperties(d, &families, nullptr);
      std::vector<VkQueueFamilyProperties> props(families);
      vkGetPhysicalDeviceQueueFamilyProperties(d, &families, props.data());
      for (std::uint32_t f = 0; f < families; ++f) {
        if (props[f].queueFlags & VK_QUEUE_COMPUTE_BIT) {
          physical = d;
          family = f;
          break;
        }
      }
      if (physical) break;
    }
    if (!physical) return;
    const float priority = 1;
    VkDeviceQueueCreateInfo queue_info{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    queue_info.queueFamilyIndex = family;
    queue_info.queueCount = 1;
    queue_info.pQueuePriorities = &priority;
    VkPhysicalDeviceTimelineSemaphoreFeatures timeline_feature{
        VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_TIMELINE_SEMAPHORE_FEATURES};
    timeline_feature.timelineSemaphore = VK_TRUE;
    VkDeviceCreateInfo device_info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
    if (timeline) device_info.pNext = &timeline_feature;
    device_info.queueCreateInfoCount = 1;
    device_info.pQueueCreateInfos = &queue_info;
    if (vkCreateDevice(physical, &device_info, nullptr, &device) != VK_SUCCESS) return;
    vkGetDeviceQueue(device, family, 0, &queue);
  }

  ~Application() { destroy(); }

  // Destroys the device (the layer reports any object vkinterp left on it) and the instance;
  // returns every message the layer gave.
  std::vector<std::string> destroy() {
    if (device) vkDestroyDevice(device, nullptr);
    if (debug) {
      reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
          vkGetInstanceProcAddr(instance, "vkDestroyDebugUtilsMessengerEXT"))(instance, debug, nullptr);
    }
    if (instance) vkDestroyInstance(instance, nullptr);
    device = VK_NULL_HANDLE;
    debug = VK_NULL_HANDLE;
    instance = VK_NULL_HANDLE;
    return messages();
  }

  borrowed_device handles() const {
    borrowed_device b;
    b.instance = instance;
    b.api_version = VK_API_VERSION_1_2;  // as created above
    b.physical_device = physical;
    b.device = device;
    b.queue_family = family;
    b.queue = queue;
    return b;
  }

  std::vector<std::string> messages() {
    std::lock_guard lock(mutex);
    return log;
  }

  // A buffer in host-visible, coherent memory, mapped.
  struct buffer {
    VkBuffer handle = VK_NULL_HANDLE;
    VkDeviceMemory memory = VK_NULL_HANDLE;
    void* mapped = nullptr;
  };
  buffer make_buffer(VkDeviceSize size, VkBufferUsageFlags usage) {
    buffer b;
    VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    info.size = size;
    info.usage = usage;
    vkCreateBuffer(device, &info, nullptr, &b.handle);
    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(device, b.handle, &req);
    VkPhysicalDeviceMemoryProperties props;
    vkGetPhysicalDeviceMemoryProperties(physical, &props);
    const VkMemoryPropertyFlags want = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
    VkMemoryAllocateInfo alloc{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    alloc.allocationSize = req.size;
    for (std::uint32_t i = 0; i < props.memoryTypeCount; ++i) {
      if ((req.memoryTypeBits & (1u << i)) && (props.memoryTypes[i].propertyFlags & want) == want) {
        alloc.memoryTypeIndex = i;
        break;
      }
    }
    vkAllocateMemory(device, &alloc, nullptr, &b.memory);
    vkBindBufferMemory(device, b.handle, b.memory, 0);
    vkMapMemory(device, b.memory, 0, VK_WHOLE_SIZE, 0, &b.mapped);
    return b;
  }
  void free(buffer& b) {
    vkDestroyBuffer(device, b.handle, nullptr);
    vkFreeMemory(device, b.memory, nullptr);
  }

  // A command pool (the caller destroys it) and a command buffer from it, begun; null on failure.
  VkCommandBuffer begin_commands(VkCommandPool& pool) {
    VkCommandPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pool_info.queueFamilyIndex = family;
    if (vkCreateCommandPool(device, &pool_info, nullptr, &pool) != VK_SUCCESS) return VK_NULL_HANDLE;
    VkCommandBufferAllocateInfo cb_info{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    cb_info.commandPool = pool;
    cb_info.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    cb_info.commandBufferCount = 1;
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    if (vkAllocateCommandBuffers(device, &cb_info, &cmd) != VK_SUCCESS) return VK_NULL_HANDLE;
    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    vkBeginCommandBuffer(cmd, &begin);
    return cmd;
  }

  // Submits `cmd` alone and waits for it; false where a call fails.
  bool submit_and_wait(VkCommandBuffer cmd) {
    VkFenceCreateInfo fence_info{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    VkFence fence = VK_NULL_HANDLE;
    if (vkCreateFence(device, &fence_info, nullptr, &fence) != VK_SUCCESS) return false;
    VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    submit.commandBufferCount = 1;
    submit.pCommandBuffers = &cmd;
    const bool ok = vkQueueSubmit(queue, 1, &submit, fence) == VK_SUCCESS &&
                    vkWaitForFences(device, 1, &fence, VK_TRUE, UINT64_MAX) == VK_SUCCESS;
    vkDestroyFence(device, fence, nullptr);
    return ok;
  }

  VkInstance instance = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT debug = VK_NULL_HANDLE;
  VkPhysicalDevice physical = VK_NULL_HANDLE;
  std::uint32_t family = 0;
  VkDevice device = VK_NULL_HANDLE;
  VkQueue queue = VK_NULL_HANDLE;

 private:
  static VKAPI_ATTR VkBool32 VKAPI_CALL on_message(VkDebugUtilsMessageSeverityFlagBitsEXT,
                                                   VkDebugUtilsMessageTypeFlagsEXT,
                                                   const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
    auto* self = static_cast<Application*>(user);
    std::lock_guard lock(self->mutex);
    self->log.emplace_back(data && data->pMessageIdName ? data->pMessageIdName : "?");
    self->log.back() += std::string(": ") + (data && data->pMessage ? data->pMessage : "");
    return VK_FALSE;
  }
  std::mutex mutex;
  std::vector<std::string> log;
};

// Every vkQueueSubmit of a borrowed context must come inside the application's lock: the
// dispatch table's entry is replaced by one that checks.
PFN_vkQueueSubmit real_queue_submit = nullptr;
std::atomic<bool> application_lock_held{false};
std::atomic<int> submits_inside{0}, submits_outside{0};

VKAPI_ATTR VkResult VKAPI_CALL checked_submit(VkQueue queue, std::uint32_t count, const VkSubmitInfo* submits,
                                              VkFence fence) {
  ++(application_lock_held.load() ? submits_inside : submits_outside);
  return real_queue_submit(queue, count, submits, fence);
}

void borrowed_round(bool timeline) {
  std::vector<std::string> messages;
  std::atomic<int> locks{0}, unlocks{0};
  submits_inside = 0;
  submits_outside = 0;
  {
    Application app(timeline);
    ASSERT_TRUE(app.device) << "no Vulkan device with a compute queue";
    borrowed_device handles = app.handles();
    handles.timeline_semaphore = timeline;
    handles.lock_queue = [&] {
      ++locks;
      EXPECT_FALSE(application_lock_held.exchange(true)) << "the lock was taken twice";
    };
    handles.unlock_queue = [&] {
      ++unlocks;
      EXPECT_TRUE(application_lock_held.exchange(false)) << "unlocked without a lock";
    };
    {
      std::shared_ptr<context> ctx = context::borrow(handles);
      real_queue_submit = detail::state_of(*ctx).vk.vkQueueSubmit;
      detail::state_of(*ctx).vk.vkQueueSubmit = checked_submit;
      EXPECT_TRUE(ctx->borrowed());
      EXPECT_FALSE(ctx->validation_enabled());
      auto engine = make_gpu_evaluator(ctx);
      EXPECT_EQ(engine->uses_timeline(), timeline);
      eval_options o;
      o.derivatives = 1;
      const batch b = mixed_batch(77);
      ticket t = engine->submit(b, o);
      expect_reference(*engine, b, o, t.get());
      // Later jobs run in the first one's buffers, command buffer and semaphore or fence.
      const samples first = engine->evaluate(b, o);
      for (std::uint32_t i = 0; i < 3; ++i) {
        const batch smaller = mixed_batch(78 + i, 20);
        ticket u = engine->submit(smaller, o);
        expect_same(u.get(), engine->evaluate(smaller, o), 1);
      }
      expect_same(engine->submit(b, o).get(), first, 1);
      auto images = make_gpu_image_engine(ctx);
      gradient_spec g;
      g.stops = parse_stops("0:#000,1:#fff");
      g.width = 32;
      g.height = 2;
      EXPECT_EQ(images->gradient(g).pixels.rgba.size(), 32u * 2 * 4);
    }
    EXPECT_GT(locks.load(), 2);
    EXPECT_EQ(locks.load(), unlocks.load());
    EXPECT_EQ(submits_outside.load(), 0) << "submissions outside the application's lock";
    EXPECT_EQ(submits_inside.load(), locks.load());
    // The application's handles are intact: it can still use its device and queue.
    EXPECT_EQ(vkQueueWaitIdle(app.queue), VK_SUCCESS);
    VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    info.size = 256;
    info.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
    VkBuffer buffer = VK_NULL_HANDLE;
    EXPECT_EQ(vkCreateBuffer(app.device, &info, nullptr, &buffer), VK_SUCCESS);
    vkDestroyBuffer(app.device, buffer, nullptr);
    messages = app.destroy();
  }
  for (const std::string& m : messages) ADD_FAILURE() << m;
}

TEST(Borrowed, TheSixtyFourBitPathNeedsTheDeviceToHaveBeenCreatedWithShaderInt64) {
  Application app(true);
  ASSERT_TRUE(app.device);
  {
    borrowed_device handles = app.handles();  // shader_int64 not told: the device lacks it
    auto ctx = context::borrow(handles);
    gpu_options o;
    o.output_binding = output_binding::storage_buffer_64;
    try {
      make_gpu_evaluator(ctx, o);
      ADD_FAILURE() << "no error";
    } catch (const input_error& e) {
      EXPECT_NE(std::string(e.what()).find("needs the shaderInt64 feature, which device '"), std::string::npos)
          << e.what();
      EXPECT_NE(std::string(e.what()).find("was not created with"), std::string::npos) << e.what();
    }
    // Measured, it times only the paths the device can run.
    auto engine = make_gpu_evaluator(ctx);
    EXPECT_NE(engine->output(), output_binding::storage_buffer_64);
    const batch b = mixed_batch(3);
    const samples got = engine->evaluate(b);
    EXPECT_LE(compare(b, make_cpu_evaluator()->evaluate(b), got).max_ulps, gpu_ulp_budget);
  }
  for (const std::string& m : app.destroy()) ADD_FAILURE() << m;
}

TEST(Borrowed, RunsOnTheApplicationsDeviceWithTimelineSemaphores) {
  borrowed_round(true);
}

TEST(Borrowed, RunsOnTheApplicationsDeviceWithFences) {
  borrowed_round(false);
}

TEST(Borrowed, LeavesNoObjectBehindForTheApplicationsLayerToReport) {
  Application app(true);
  ASSERT_TRUE(app.device);
  {
    borrowed_device handles = app.handles();
    handles.timeline_semaphore = true;
    auto ctx = context::borrow(handles);
    auto engine = make_gpu_evaluator(ctx);
    auto images = make_gpu_image_engine(ctx);
    engine->evaluate(mixed_batch(1));
    ticket running = engine->submit(mixed_batch(2));  // dropped with the engine, unread
    gradient_spec g;
    g.stops = parse_stops("0:#000,1:#fff");
    g.width = 16;
    g.height = 1;
    images->gradient(g);
  }
  for (const std::string& m : app.destroy()) ADD_FAILURE() << m;
}

void barrier(VkCommandBuffer cmd, VkPipelineStageFlags src_stage, VkAccessFlags src, VkPipelineStageFlags dst_stage,
             VkAccessFlags dst) {
  VkMemoryBarrier b{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  b.srcAccessMask = src;
  b.dstAccessMask = dst;
  vkCmdPipelineBarrier(cmd, src_stage, dst_stage, 0, 1, &b, 0, nullptr, 0, nullptr);
}

// `call` must throw an input_error whose message contains `text` (and nothing else happen).
template <class Call>
void expect_refused(Call call, const std::string& text) {
  try {
    call();
    ADD_FAILURE() << "accepted; expected an error with: " << text;
  } catch (const input_error& e) {
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
  }
}

TEST(Borrowed, RecordsIntoTheApplicationsCommandBufferAndBuffers) {
  Application app(true);
  ASSERT_TRUE(app.device);
  {
    auto ctx = context::borrow(app.handles());
    auto engine = make_gpu_evaluator(ctx);
    for (int d = 0; d <= 2; ++d) {
      SCOPED_TRACE("derivatives " + std::to_string(d));
      eval_options o;
      o.derivatives = d;
      o.max_chunk_segments = 61;  // several chunks, each with its own descriptor set
      const batch b = mixed_batch(400 + d);
      // Derivatives 1 through the validated_batch overload, which takes the batch as it is.
      recorded_job job = d == 1 ? engine->prepare_record(validated_batch(b), o) : engine->prepare_record(b, o);
      ASSERT_GT(job.input_bytes(), 0u);
      ASSERT_GT(job.output_bytes(), 0u);
      // The application's buffers: an upload buffer, the input and output regions at offsets
      // within larger buffers, and a readback buffer.
      const VkDeviceSize in_at = 3 * job.alignment(), out_at = 5 * job.alignment();
      Application::buffer upload = app.make_buffer(job.input_bytes(), VK_BUFFER_USAGE_TRANSFER_SRC_BIT);
      Application::buffer in =
          app.make_buffer(in_at + job.input_bytes() + 64, VK_BUFFER_USAGE_TRANSFER_DST_BIT | job.input_usage());
      Application::buffer out =
          app.make_buffer(out_at + job.output_bytes(), job.output_usage() | VK_BUFFER_USAGE_TRANSFER_SRC_BIT);
      Application::buffer readback = app.make_buffer(job.output_bytes(), VK_BUFFER_USAGE_TRANSFER_DST_BIT);
      std::memcpy(upload.mapped, job.inputs(), job.input_bytes());

      VkCommandPool pool = VK_NULL_HANDLE;
      const VkCommandBuffer cmd = app.begin_commands(pool);
      ASSERT_TRUE(cmd);
      const VkBufferCopy to_input{0, in_at, job.input_bytes()};
      vkCmdCopyBuffer(cmd, upload.handle, in.handle, 1, &to_input);
      // The barriers docs/EMBEDDING.md asks for, before and after.
      barrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
              VK_ACCESS_SHADER_READ_BIT);
      job.record(cmd, {in.handle, in_at, job.input_bytes()}, {out.handle, out_at, job.output_bytes()});
      barrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT,
              VK_ACCESS_TRANSFER_READ_BIT);
      const VkBufferCopy to_readback{out_at, 0, job.output_bytes()};
      vkCmdCopyBuffer(cmd, out.handle, readback.handle, 1, &to_readback);
      barrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_HOST_BIT,
              VK_ACCESS_HOST_READ_BIT);
      vkEndCommandBuffer(cmd);
      ASSERT_TRUE(app.submit_and_wait(cmd));
      expect_reference(*engine, b, o, job.unpack(readback.mapped));

      // A second record of the same job, and regions that do not fit, are refused.
      EXPECT_THROW(job.record(cmd, {in.handle, in_at, job.input_bytes()}, {out.handle, out_at, job.output_bytes()}),
                   input_error);
      recorded_job other = engine->prepare_record(b, o);
      expect_refused(
          [&] {
            other.record(cmd, {in.handle, in_at + 4, job.input_bytes()}, {out.handle, out_at, job.output_bytes()});
          },
          "the input offset");
      expect_refused(
          [&] {
            other.record(cmd, {in.handle, in_at, job.input_bytes()}, {out.handle, out_at, job.output_bytes() - 16});
          },
          "the output range holds");
      auto doomed = make_gpu_evaluator(ctx);
      recorded_job orphan = doomed->prepare_record(b, o);
      doomed.reset();
      expect_refused(
          [&] {
            orphan.record(cmd, {in.handle, in_at, job.input_bytes()}, {out.handle, out_at, job.output_bytes()});
          },
          "engine that prepared the job is destroyed");
      vkDestroyCommandPool(app.device, pool, nullptr);
      for (Application::buffer* buf : {&upload, &in, &out, &readback}) app.free(*buf);
    }
  }
  for (const std::string& m : app.destroy()) ADD_FAILURE() << m;
}

// A gradient recorded into the application's command buffer: its pixels copied from the output
// region into an image of the format the layout is documented as (R8G8B8A8_SRGB, or
// R16G16B16A16_UNORM) and back, then read byte by byte as that format; the command buffer
// submitted twice, the clip counter zeroed each time.
TEST(Borrowed, RecordsAGradientIntoTheApplicationsImage) {
  Application app(true);
  ASSERT_TRUE(app.device);
  {
    auto ctx = context::borrow(app.handles());
    auto engine = make_gpu_image_engine(ctx, 16 << 10);  // 16 KiB chunks: several dispatches
    for (int bits : {8, 16}) {
      SCOPED_TRACE("bits " + std::to_string(bits));
      gradient_spec g;
      // Catmull-Rom through close stops overshoots: some values are clipped.
      g.stops = {{0.0f, {0, 0, 0, 1}}, {0.3f, {1, 1, 1, 1}}, {0.35f, {0, 0, 0, 1}}, {1.0f, {1, 0.5f, 0, 0.5f}}};
      g.method = colour_method::cubic;
      g.space = colour_space::srgb;
      // Rows of an odd byte count: dispatches start only at rows whose offset is aligned, at most
      // every 64 rows for a 256-byte alignment, so that 533 rows are several dispatches anywhere.
      g.width = 97;
      g.height = 533;
      g.bits = bits;
      const image_result want = engine->gradient(g);
      ASSERT_GT(want.clipped, 0u);
      recorded_gradient job = engine->prepare_gradient(g);
      ASSERT_EQ(job.output_bytes(), std::uint64_t{97} * 533 * (bits == 16 ? 8 : 4));
      const VkDeviceSize in_at = 2 * job.alignment(), out_at = 3 * job.alignment();
      Application::buffer upload = app.make_buffer(job.input_bytes(), VK_BUFFER_USAGE_TRANSFER_SRC_BIT);
      Application::buffer in =
          app.make_buffer(in_at + job.input_bytes(), VK_BUFFER_USAGE_TRANSFER_DST_BIT | job.input_usage());
      Application::buffer out =
          app.make_buffer(out_at + job.output_bytes(), job.output_usage() | VK_BUFFER_USAGE_TRANSFER_SRC_BIT);
      Application::buffer readback = app.make_buffer(job.output_bytes(), VK_BUFFER_USAGE_TRANSFER_DST_BIT);
      std::memcpy(upload.mapped, job.inputs(), job.input_bytes());

      const VkFormat format = bits == 16 ? VK_FORMAT_R16G16B16A16_UNORM : VK_FORMAT_R8G8B8A8_SRGB;
      VkImageCreateInfo image_info{VK_STRUCTURE_TYPE_IMAGE_CREATE_INFO};
      image_info.imageType = VK_IMAGE_TYPE_2D;
      image_info.format = format;
      image_info.extent = {g.width, g.height, 1};
      image_info.mipLevels = 1;
      image_info.arrayLayers = 1;
      image_info.samples = VK_SAMPLE_COUNT_1_BIT;
      image_info.tiling = VK_IMAGE_TILING_OPTIMAL;
      image_info.usage = VK_IMAGE_USAGE_TRANSFER_DST_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
      VkImage picture = VK_NULL_HANDLE;
      ASSERT_EQ(vkCreateImage(app.device, &image_info, nullptr, &picture), VK_SUCCESS);
      VkMemoryRequirements req;
      vkGetImageMemoryRequirements(app.device, picture, &req);
      VkMemoryAllocateInfo alloc{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
      alloc.allocationSize = req.size;
      while (!(req.memoryTypeBits & (1u << alloc.memoryTypeIndex))) ++alloc.memoryTypeIndex;
      VkDeviceMemory picture_memory = VK_NULL_HANDLE;
      ASSERT_EQ(vkAllocateMemory(app.device, &alloc, nullptr, &picture_memory), VK_SUCCESS);
      vkBindImageMemory(app.device, picture, picture_memory, 0);

      VkCommandPool pool = VK_NULL_HANDLE;
      const VkCommandBuffer cmd = app.begin_commands(pool);
      ASSERT_TRUE(cmd);
      const VkBufferCopy to_input{0, in_at, job.input_bytes()};
      vkCmdCopyBuffer(cmd, upload.handle, in.handle, 1, &to_input);
      // The previous run's copy out of the output region, then the upload, come before the kernels.
      barrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT | VK_ACCESS_TRANSFER_READ_BIT,
              VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT);
      job.record(cmd, {in.handle, in_at, job.input_bytes()}, {out.handle, out_at, job.output_bytes()});
      VkImageMemoryBarrier to_dst{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER};
      to_dst.srcAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
      to_dst.dstAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
      to_dst.oldLayout = VK_IMAGE_LAYOUT_UNDEFINED;
      to_dst.newLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
      to_dst.srcQueueFamilyIndex = to_dst.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
      to_dst.image = picture;
      to_dst.subresourceRange = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 1, 0, 1};
      VkMemoryBarrier pixels_written{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
      pixels_written.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
      pixels_written.dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
      vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                           VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 1, &pixels_written, 0, nullptr, 1, &to_dst);
      VkBufferImageCopy region{};
      region.bufferOffset = out_at;  // bufferRowLength and bufferImageHeight 0: tightly packed
      region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
      region.imageExtent = {g.width, g.height, 1};
      vkCmdCopyBufferToImage(cmd, out.handle, picture, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
      VkImageMemoryBarrier to_src = to_dst;
      to_src.srcAccessMask = VK_ACCESS_TRANSFER_WRITE_BIT;
      to_src.dstAccessMask = VK_ACCESS_TRANSFER_READ_BIT;
      to_src.oldLayout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
      to_src.newLayout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
      vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_PIPELINE_STAGE_TRANSFER_BIT, 0, 0, nullptr, 0,
                           nullptr, 1, &to_src);
      region.bufferOffset = 0;
      vkCmdCopyImageToBuffer(cmd, picture, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback.handle, 1, &region);
      barrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_HOST_BIT,
              VK_ACCESS_HOST_READ_BIT);
      vkEndCommandBuffer(cmd);
      for (int run = 0; run < 2; ++run) {
        SCOPED_TRACE("run " + std::to_string(run));
        std::memset(readback.mapped, 0xab, job.output_bytes());
        std::memset(static_cast<unsigned char*>(out.mapped) + out_at, 0xcd, job.output_bytes());
        ASSERT_TRUE(app.submit_and_wait(cmd));
        // The image's texels as its format lays them out: channels in order, little-endian.
        const auto* bytes = static_cast<const unsigned char*>(readback.mapped);
        std::size_t differing = 0;
        for (std::size_t i = 0; i < want.pixels.rgba.size(); ++i) {
          const unsigned texel = bits == 16 ? bytes[2 * i] | (bytes[2 * i + 1] << 8) : bytes[i];
          differing += texel != want.pixels.rgba[i];
        }
        EXPECT_EQ(differing, 0u) << "channel values differing from gradient()'s";
        EXPECT_EQ(job.unpack(readback.mapped).rgba, want.pixels.rgba);
        EXPECT_EQ(job.clipped(), want.clipped);
      }

      // Raw colours, a second record, null handles and regions that do not fit are refused, on
      // a command buffer that is recording (and records nothing).
      gradient_spec raw = g;
      raw.raw = true;
      EXPECT_THROW(engine->prepare_gradient(raw), input_error);
      VkCommandPool refusals_pool = VK_NULL_HANDLE;
      const VkCommandBuffer refusals = app.begin_commands(refusals_pool);
      ASSERT_TRUE(refusals);
      const buffer_region in_region{in.handle, in_at, job.input_bytes()},
          out_region{out.handle, out_at, job.output_bytes()};
      EXPECT_THROW(job.record(refusals, in_region, out_region), input_error);
      recorded_gradient other = engine->prepare_gradient(g);
      const struct {
        VkCommandBuffer cmd;
        buffer_region in, out;
        const char* message;
      } refused[] = {
          {VK_NULL_HANDLE, in_region, out_region, "the command buffer is null"},
          {refusals, {VK_NULL_HANDLE, in_at, job.input_bytes()}, out_region, "the input buffer is null"},
          {refusals, in_region, {VK_NULL_HANDLE, out_at, job.output_bytes()}, "the output buffer is null"},
          {refusals, {in.handle, in_at + 4, job.input_bytes()}, out_region, "the input offset"},
          {refusals, in_region, {out.handle, out_at + 4, job.output_bytes()}, "the output offset"},
          {refusals, {in.handle, in_at, job.input_bytes() - 16}, out_region, "the input range holds"},
          {refusals, in_region, {out.handle, out_at, job.output_bytes() - 4}, "the output range holds"},
      };
      for (const auto& r : refused) expect_refused([&] { other.record(r.cmd, r.in, r.out); }, r.message);
      // A gradient whose engine is gone refuses too, rather than reach into the freed engine.
      auto doomed = make_gpu_image_engine(ctx);
      recorded_gradient orphan = doomed->prepare_gradient(g);
      doomed.reset();
      expect_refused([&] { orphan.record(refusals, in_region, out_region); },
                     "engine that prepared the gradient is destroyed");
      vkEndCommandBuffer(refusals);
      vkDestroyCommandPool(app.device, refusals_pool, nullptr);
      vkDestroyCommandPool(app.device, pool, nullptr);
      vkDestroyImage(app.device, picture, nullptr);
      vkFreeMemory(app.device, picture_memory, nullptr);
      for (Application::buffer* buf : {&upload, &in, &out, &readback}) app.free(*buf);
    }
  }
  for (const std::string& m : app.destroy()) ADD_FAILURE() << m;
}

// An upscale recorded into the application's command buffer, reading its 8-bit sRGB pixels
// (the R8G8B8A8 layout, copied into the input region) and decoding them on the device: the
// pixels and the clip count are upscale()'s on the same device, bit for bit, in both spaces it
// records, 8- and 16-bit out, several dispatches (16 KiB chunks), the command buffer run twice.
TEST(Borrowed, RecordsAnUpscaleOfTheApplicationsPixels) {
  Application app(true);
  ASSERT_TRUE(app.device);
  {
    auto ctx = context::borrow(app.handles());
    auto engine = make_gpu_image_engine(ctx, 16 << 10);
    image source;
    source.width = 61;
    source.height = 37;
    source.bits = 8;
    std::mt19937 rng(77);
    std::uniform_int_distribution<int> level(0, 255);
    for (std::uint32_t i = 0; i < source.width * source.height; ++i) {
      for (int k = 0; k < 3; ++k) source.rgba.push_back(static_cast<std::uint16_t>(level(rng)));
      // Opaque, transparent and in between: premultiplication is part of the decoding.
      const int a = level(rng);
      source.rgba.push_back(static_cast<std::uint16_t>(a < 40 ? 0 : a > 180 ? 255 : a));
    }
    std::vector<std::uint8_t> bytes(source.rgba.begin(), source.rgba.end());
    for (const colour_space space : {colour_space::srgb, colour_space::linear}) {
      for (const int bits : {8, 16}) {
        SCOPED_TRACE(std::string(to_string(space)) + ", bits " + std::to_string(bits));
        upscale_spec spec;
        spec.space = space;
        spec.bits = bits;
        spec.width = 213;  // ratios that are not whole numbers
        spec.height = 100;
        spec.method = bits == 8 ? upscale_method::artifact_free : upscale_method::cubic;
        const image_result want = engine->upscale(source, spec);
        recorded_upscale job = engine->prepare_upscale(source.width, source.height, spec);
        ASSERT_EQ(job.input_bytes(), bytes.size());
        ASSERT_EQ(job.output_bytes(), std::uint64_t{213} * 100 * (bits == 16 ? 8 : 4));
        const VkDeviceSize in_at = 3 * job.alignment(), out_at = 2 * job.alignment();
        Application::buffer upload = app.make_buffer(job.input_bytes(), VK_BUFFER_USAGE_TRANSFER_SRC_BIT);
        Application::buffer in =
            app.make_buffer(in_at + job.input_bytes(), VK_BUFFER_USAGE_TRANSFER_DST_BIT | job.input_usage());
        Application::buffer out = app.make_buffer(out_at + job.output_bytes(), job.output_usage());
        std::memcpy(upload.mapped, bytes.data(), bytes.size());
        VkCommandPool pool = VK_NULL_HANDLE;
        const VkCommandBuffer cmd = app.begin_commands(pool);
        ASSERT_TRUE(cmd);
        const VkBufferCopy to_input{0, in_at, job.input_bytes()};
        vkCmdCopyBuffer(cmd, upload.handle, in.handle, 1, &to_input);
        barrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT | VK_PIPELINE_STAGE_HOST_BIT,
                VK_ACCESS_TRANSFER_WRITE_BIT | VK_ACCESS_HOST_WRITE_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
                VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT);
        job.record(cmd, {in.handle, in_at, job.input_bytes()}, {out.handle, out_at, job.output_bytes()});
        barrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT, VK_PIPELINE_STAGE_HOST_BIT,
                VK_ACCESS_HOST_READ_BIT);
        vkEndCommandBuffer(cmd);
        for (int run = 0; run < 2; ++run) {
          SCOPED_TRACE("run " + std::to_string(run));
          std::memset(static_cast<unsigned char*>(out.mapped) + out_at, 0xcd, job.output_bytes());
          ASSERT_TRUE(app.submit_and_wait(cmd));
          const image got = job.unpack(static_cast<const unsigned char*>(out.mapped) + out_at);
          EXPECT_EQ(got.width, want.pixels.width);
          EXPECT_EQ(got.height, want.pixels.height);
          std::size_t differing = 0;
          for (std::size_t i = 0; i < want.pixels.rgba.size(); ++i) differing += got.rgba[i] != want.pixels.rgba[i];
          EXPECT_EQ(differing, 0u) << "channel values differing from upscale()'s";
          EXPECT_EQ(job.clipped(), want.clipped);
        }

        // A second record, regions that do not fit, and a job whose engine is gone are refused.
        VkCommandPool refusals_pool = VK_NULL_HANDLE;
        const VkCommandBuffer refusals = app.begin_commands(refusals_pool);
        ASSERT_TRUE(refusals);
        const buffer_region in_region{in.handle, in_at, job.input_bytes()},
            out_region{out.handle, out_at, job.output_bytes()};
        expect_refused([&] { job.record(refusals, in_region, out_region); }, "the upscale is recorded already");
        recorded_upscale other = engine->prepare_upscale(source.width, source.height, spec);
        expect_refused(
            [&] {
              other.record(refusals, {in.handle, in_at + 4, job.input_bytes()}, out_region);
            },
            "the input offset");
        expect_refused(
            [&] {
              other.record(refusals, {in.handle, in_at, job.input_bytes() - 4}, out_region);
            },
            "the input range holds");
        expect_refused(
            [&] {
              other.record(refusals, in_region, {out.handle, out_at, job.output_bytes() - 4});
            },
            "the output range holds");
        auto doomed = make_gpu_image_engine(ctx);
        recorded_upscale orphan = doomed->prepare_upscale(source.width, source.height, spec);
        doomed.reset();
        expect_refused([&] { orphan.record(refusals, in_region, out_region); },
                       "engine that prepared the upscale is destroyed");
        vkEndCommandBuffer(refusals);
        vkDestroyCommandPool(app.device, refusals_pool, nullptr);
        vkDestroyCommandPool(app.device, pool, nullptr);
        for (Application::buffer* buf : {&upload, &in, &out}) app.free(*buf);
      }
    }
    // What record mode does not decode, and what upscale() refuses, are refused by name.
    upscale_spec oklab;
    oklab.space = colour_space::oklab;
    expect_refused([&] { engine->prepare_upscale(8, 8, oklab); }, "space oklab: record mode decodes 8-bit sRGB");
    upscale_spec raw;
    raw.raw = true;
    expect_refused([&] { engine->prepare_upscale(8, 8, raw); }, "raw colours are not returned in record mode");
    upscale_spec smaller;
    smaller.scale = 0.5f;
    expect_refused([&] { engine->prepare_upscale(8, 8, smaller); }, "is below 1: upscale does not reduce");
    expect_refused([&] { engine->prepare_upscale(0, 8, upscale_spec{}); }, "upscale input");
  }
  for (const std::string& m : app.destroy()) ADD_FAILURE() << m;
}

TEST(Borrowed, WhatIsMissingIsNamed) {
  Application app(false);
  ASSERT_TRUE(app.device);
  struct bad {
    std::function<void(borrowed_device&)> change;
    const char* message;
  };
  const bad cases[] = {
      {[](borrowed_device& b) { b.device = VK_NULL_HANDLE; }, "context::borrow: device is null"},
      {[](borrowed_device& b) { b.queue = VK_NULL_HANDLE; }, "context::borrow: queue is null"},
      {[](borrowed_device& b) { b.instance = VK_NULL_HANDLE; }, "context::borrow: instance is null"},
      {[](borrowed_device& b) { b.physical_device = VK_NULL_HANDLE; }, "context::borrow: physical_device is null"},
      {[](borrowed_device& b) { b.queue_family = 99; }, "context::borrow: queue family 99 does not exist"},
      {[](borrowed_device& b) { b.lock_queue = [] {}; }, "give both lock_queue and unlock_queue, or neither"},
      {[](borrowed_device& b) { b.api_version = VK_API_VERSION_1_0; },
       "context::borrow: the instance was created for Vulkan 1.0 (api_version); vkinterp needs 1.1 or later"},
  };
  for (const bad& c : cases) {
    borrowed_device b = app.handles();
    c.change(b);
    try {
      context::borrow(b);
      ADD_FAILURE() << "accepted; expected: " << c.message;
    } catch (const input_error& e) {
      EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << e.what();
    }
  }
  for (const std::string& m : app.destroy()) ADD_FAILURE() << m;
}

}  // namespace
}  // namespace vkinterp::test
