// An application that owns its Vulkan instance, device and queue, and lends them to vkinterp:
// it evaluates a Catmull-Rom camera path in submit mode (a ticket) and in record mode (into its
// own command buffer and buffers), and checks both against the interpolated points and against
// vkinterp's CPU reference; in the same command buffer it records a sky gradient, checked against
// the CPU reference's picture. Exit status 0 when every check holds.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <vector>

#include <vulkan/vulkan.h>

#include <vkinterp/vkinterp.hpp>

namespace {

void check(VkResult r, const char* call) {
  if (r != VK_SUCCESS) throw std::runtime_error(std::string(call) + " failed: " + std::to_string(r));
}

struct app_vulkan {
  VkInstance instance = VK_NULL_HANDLE;
  VkPhysicalDevice physical = VK_NULL_HANDLE;
  std::uint32_t family = 0;
  VkDevice device = VK_NULL_HANDLE;
  VkQueue queue = VK_NULL_HANDLE;

  app_vulkan() {
    VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
    app.pApplicationName = "embedding";
    app.apiVersion = VK_API_VERSION_1_2;
    VkInstanceCreateInfo info{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
    info.pApplicationInfo = &app;
    check(vkCreateInstance(&info, nullptr, &instance), "vkCreateInstance");
    std::uint32_t count = 0;
    vkEnumeratePhysicalDevices(instance, &count, nullptr);
    std::vector<VkPhysicalDevice> devices(count);
    vkEnumeratePhysicalDevices(instance, &count, devices.data());
    for (VkPhysicalDevice d : devices) {
      std::uint32_t n = 0;
      vkGetPhysicalDeviceQueueFamilyProperties(d, &n, nullptr);
      std::vector<VkQueueFamilyProperties> families(n);
      vkGetPhysicalDeviceQueueFamilyProperties(d, &n, families.data());
      for (std::uint32_t f = 0; f < n && !physical; ++f) {
        if (families[f].queueFlags & VK_QUEUE_COMPUTE_BIT) physical = d, family = f;
      }
    }
    if (!physical) throw std::runtime_error("no Vulkan device with a compute queue");
    const float priority = 1;
    VkDeviceQueueCreateInfo queue_info{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
    queue_info.queueFamilyIndex = family;
    queue_info.queueCount = 1;
    queue_info.pQueuePriorities = &priority;
    VkPhysicalDeviceTimelineSemaphoreFeatures timeline{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_TIMELINE_SEMAPHORE_FEATURES};
    timeline.timelineSemaphore = VK_TRUE;
    VkDeviceCreateInfo device_info{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO};
    device_info.pNext = &timeline;
    device_info.queueCreateInfoCount = 1;
    device_info.pQueueCreateInfos = &queue_info;
    check(vkCreateDevice(physical, &device_info, nullptr, &device), "vkCreateDevice");
    vkGetDeviceQueue(device, family, 0, &queue);
  }
  ~app_vulkan() {
    if (device) vkDestroyDevice(device, nullptr);
    if (instance) vkDestroyInstance(instance, nullptr);
  }

  // A host-visible, coherent, mapped buffer.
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
    check(vkCreateBuffer(device, &info, nullptr, &b.handle), "vkCreateBuffer");
    VkMemoryRequirements req;
    vkGetBufferMemoryRequirements(device, b.handle, &req);
    VkPhysicalDeviceMemoryProperties props;
    vkGetPhysicalDeviceMemoryProperties(physical, &props);
    const VkMemoryPropertyFlags want = VK_MEMORY_PROPERTY_HOST_VISIBLE_BIT | VK_MEMORY_PROPERTY_HOST_COHERENT_BIT;
    VkMemoryAllocateInfo alloc{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
    alloc.allocationSize = req.size;
    alloc.memoryTypeIndex = ~0u;
    for (std::uint32_t i = 0; i < props.memoryTypeCount && alloc.memoryTypeIndex == ~0u; ++i) {
      if ((req.memoryTypeBits & (1u << i)) && (props.memoryTypes[i].propertyFlags & want) == want) {
        alloc.memoryTypeIndex = i;
      }
    }
    if (alloc.memoryTypeIndex == ~0u) throw std::runtime_error("no host-visible coherent memory");
    check(vkAllocateMemory(device, &alloc, nullptr, &b.memory), "vkAllocateMemory");
    check(vkBindBufferMemory(device, b.handle, b.memory, 0), "vkBindBufferMemory");
    check(vkMapMemory(device, b.memory, 0, VK_WHOLE_SIZE, 0, &b.mapped), "vkMapMemory");
    return b;
  }
  void destroy(buffer& b) {
    vkDestroyBuffer(device, b.handle, nullptr);
    vkFreeMemory(device, b.memory, nullptr);
  }
};

void barrier(VkCommandBuffer cmd, VkPipelineStageFlags src_stage, VkAccessFlags src, VkPipelineStageFlags dst_stage,
             VkAccessFlags dst) {
  VkMemoryBarrier b{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
  b.srcAccessMask = src;
  b.dstAccessMask = dst;
  vkCmdPipelineBarrier(cmd, src_stage, dst_stage, 0, 1, &b, 0, nullptr, 0, nullptr);
}

// A camera path through 6 points, 32 samples per segment, with velocities.
vkinterp::batch camera_path() {
  vkinterp::curve c;
  c.type = vkinterp::curve_type::cardinal;
  c.components = 3;
  c.samples_per_segment = 32;
  c.points = {0, 1, 0, 4, 2, 1, 8, 1, 3, 10, 3, 6, 7, 2, 9, 3, 1, 10};
  vkinterp::batch b;
  b.curves.push_back(c);
  return b;
}

int failures = 0;

void expect(bool ok, const char* what) {
  if (!ok) {
    std::fprintf(stderr, "embedding: FAILED: %s\n", what);
    ++failures;
  }
}

// Each sample at u = 0 is its segment's first point; everything equals the CPU reference.
void check_rows(const char* mode, const vkinterp::batch& b, const vkinterp::samples& s,
                const vkinterp::samples& reference) {
  const vkinterp::curve& c = b.curves[0];
  bool knots = s.position.size() == reference.position.size();
  for (std::uint64_t j = 0; knots && j < c.segment_count(); ++j) {
    for (int k = 0; k < 3; ++k) knots &= s.position[j * c.samples_per_segment][k] == c.points[3 * j + k];
  }
  expect(knots, "the path passes through its points");
  bool same = s.position.size() == reference.position.size() && s.derivative.size() == reference.derivative.size();
  for (std::size_t i = 0; same && i < s.position.size(); ++i) {
    same = s.position[i] == reference.position[i] && s.derivative[i] == reference.derivative[i];
  }
  expect(same, "the rows equal the CPU reference's");
  std::printf("%s mode: %zu samples%s\n", mode, s.position.size(), knots && same ? ", checked" : "");
}

// A 640 x 360 sky, dusk to day, 8-bit sRGB: what an application would copy into an
// R8G8B8A8_SRGB image behind its scene.
vkinterp::gradient_spec sky_gradient() {
  vkinterp::gradient_spec g;
  g.stops = {{0.0f, {0.98f, 0.55f, 0.25f, 1}}, {0.4f, {0.55f, 0.45f, 0.75f, 1}}, {1.0f, {0.15f, 0.35f, 0.8f, 1}}};
  g.width = 640;
  g.height = 360;
  g.from = glm::vec2(320, 360);  // the horizon at the bottom
  g.to = glm::vec2(320, 0);
  return g;
}

// The device's picture is the CPU reference's within one code value a channel (devices may
// round the last bit of a colour conversion differently; lavapipe gives the same codes).
void check_picture(const vkinterp::image& got, const vkinterp::image& want) {
  bool close = got.rgba.size() == want.rgba.size();
  for (std::size_t i = 0; close && i < got.rgba.size(); ++i) close = std::abs(got.rgba[i] - want.rgba[i]) <= 1;
  expect(close, "the gradient equals the CPU reference's picture");
  std::printf("record mode: a %u x %u gradient%s\n", got.width, got.height, close ? ", checked" : "");
}

}  // namespace

int main() try {
  app_vulkan app;
  vkinterp::borrowed_device lent;
  lent.instance = app.instance;
  lent.api_version = VK_API_VERSION_1_2;  // as app_vulkan creates it
  lent.physical_device = app.physical;
  lent.device = app.device;
  lent.queue_family = app.family;
  lent.queue = app.queue;
  lent.timeline_semaphore = true;
  const vkinterp::batch path = camera_path();
  vkinterp::eval_options options;
  options.derivatives = 1;
  const vkinterp::samples reference = vkinterp::make_cpu_evaluator()->evaluate(path, options);
  {
    auto ctx = vkinterp::context::borrow(lent);
    auto engine = vkinterp::make_gpu_evaluator(ctx);
    std::printf("device: %s\n", ctx->device().name.c_str());

    // Submit mode: a ticket, waited for with a timeout, then the rows.
    vkinterp::ticket t = engine->submit(path, options);
    while (t.wait(std::chrono::milliseconds(1)) == vkinterp::wait_status::timeout) {
    }
    check_rows("submit", path, t.get(), reference);

    // Record mode: the application's buffers and command buffer, for the path and a gradient.
    vkinterp::recorded_job job = engine->prepare_record(path, options);
    auto images = vkinterp::make_gpu_image_engine(ctx);
    const vkinterp::gradient_spec sky = sky_gradient();
    vkinterp::recorded_gradient background = images->prepare_gradient(sky);
    auto stops = app.make_buffer(background.input_bytes(), background.input_usage());
    auto pixels = app.make_buffer(background.output_bytes(), background.output_usage());
    std::memcpy(stops.mapped, background.inputs(), background.input_bytes());
    auto upload = app.make_buffer(job.input_bytes(), VK_BUFFER_USAGE_TRANSFER_SRC_BIT);
    auto input = app.make_buffer(job.input_bytes(), VK_BUFFER_USAGE_TRANSFER_DST_BIT | job.input_usage());
    auto output = app.make_buffer(job.output_bytes(), job.output_usage() | VK_BUFFER_USAGE_TRANSFER_SRC_BIT);
    auto readback = app.make_buffer(job.output_bytes(), VK_BUFFER_USAGE_TRANSFER_DST_BIT);
    std::memcpy(upload.mapped, job.inputs(), job.input_bytes());
    VkCommandPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pool_info.queueFamilyIndex = app.family;
    VkCommandPool pool = VK_NULL_HANDLE;
    check(vkCreateCommandPool(app.device, &pool_info, nullptr, &pool), "vkCreateCommandPool");
    VkCommandBufferAllocateInfo cb_info{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    cb_info.commandPool = pool;
    cb_info.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    cb_info.commandBufferCount = 1;
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    check(vkAllocateCommandBuffers(app.device, &cb_info, &cmd), "vkAllocateCommandBuffers");
    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    check(vkBeginCommandBuffer(cmd, &begin), "vkBeginCommandBuffer");
    const VkBufferCopy in_copy{0, 0, job.input_bytes()};
    vkCmdCopyBuffer(cmd, upload.handle, input.handle, 1, &in_copy);
    barrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT,
            VK_ACCESS_SHADER_READ_BIT);
    job.record(cmd, {input.handle, 0, job.input_bytes()}, {output.handle, 0, job.output_bytes()});
    // The stops were written by the host before the submission, which makes them visible; the
    // pixels go to the host below, with the rows.
    background.record(cmd, {stops.handle, 0, background.input_bytes()}, {pixels.handle, 0, background.output_bytes()});
    barrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
            VK_PIPELINE_STAGE_TRANSFER_BIT | VK_PIPELINE_STAGE_HOST_BIT,
            VK_ACCESS_TRANSFER_READ_BIT | VK_ACCESS_HOST_READ_BIT);
    const VkBufferCopy out_copy{0, 0, job.output_bytes()};
    vkCmdCopyBuffer(cmd, output.handle, readback.handle, 1, &out_copy);
    barrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_HOST_BIT,
            VK_ACCESS_HOST_READ_BIT);
    check(vkEndCommandBuffer(cmd), "vkEndCommandBuffer");
    VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    submit.commandBufferCount = 1;
    submit.pCommandBuffers = &cmd;
    check(vkQueueSubmit(app.queue, 1, &submit, VK_NULL_HANDLE), "vkQueueSubmit");
    check(vkQueueWaitIdle(app.queue), "vkQueueWaitIdle");
    check_rows("record", path, job.unpack(readback.mapped), reference);
    check_picture(background.unpack(pixels.mapped), vkinterp::make_cpu_image_engine()->gradient(sky).pixels);
    vkDestroyCommandPool(app.device, pool, nullptr);
    for (auto* b : {&upload, &input, &output, &readback, &stops, &pixels}) app.destroy(*b);
  }
  std::printf("%s\n", failures ? "embedding: checks failed" : "embedding: ok");
  return failures ? 1 : 0;
} catch (const std::exception& e) {
  std::fprintf(stderr, "embedding: error: %s\n", e.what());
  return 1;
}
