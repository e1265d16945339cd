// Faults injected at the Vulkan call layer (the context's dispatch table): every memory
// allocation and every pipeline creation in turn fails, and the device is lost. Each gives a
// clean error naming the call, leaks nothing (the validation layer reports any object left at
// destruction, LeakSanitizer any memory), and leaves the engine usable, or clearly lost.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "gpu/context_state.hpp"
#include "support/gpu_fixture.hpp"
#include "vkinterp/vkinterp.hpp"

namespace vkinterp::test {
namespace {

// The real entry points, and how many calls to let through before one fails.
PFN_vkAllocateMemory real_allocate = nullptr;
PFN_vkCreateComputePipelines real_create_pipelines = nullptr;
PFN_vkQueueSubmit real_submit = nullptr;
PFN_vkWaitSemaphores real_wait_semaphores = nullptr;
PFN_vkWaitForFences real_wait_fences = nullptr;
enum class fault { allocate, create_pipelines, submit, wait, fence_wait };
std::atomic<fault> armed{fault::allocate};
std::atomic<int> calls_before_failure{-1};
std::atomic<int> failures{0};
std::atomic<int> allocations{0};  // vkAllocateMemory calls that went through

// Whether this call of kind `f` is the one to fail.
bool fail_now(fault f) {
  if (armed.load() != f || calls_before_failure.load() < 0) return false;
  if (calls_before_failure.fetch_sub(1) != 0) return false;
  ++failures;
  return true;
}

VKAPI_ATTR VkResult VKAPI_CALL failing_allocate(VkDevice device, const VkMemoryAllocateInfo* info,
                                                const VkAllocationCallbacks* callbacks, VkDeviceMemory* memory) {
  if (fail_now(fault::allocate)) return VK_ERROR_OUT_OF_DEVICE_MEMORY;
  ++allocations;
  return real_allocate(device, info, callbacks, memory);
}

VKAPI_ATTR VkResult VKAPI_CALL failing_create_pipelines(VkDevice device, VkPipelineCache cache, std::uint32_t count,
                                                        const VkComputePipelineCreateInfo* infos,
                                                        const VkAllocationCallbacks* callbacks, VkPipeline* pipelines) {
  if (fail_now(fault::create_pipelines)) {
    for (std::uint32_t i = 0; i < count; ++i) pipelines[i] = VK_NULL_HANDLE;
    return VK_ERROR_OUT_OF_HOST_MEMORY;
  }
  return real_create_pipelines(device, cache, count, infos, callbacks, pipelines);
}

VKAPI_ATTR VkResult VKAPI_CALL lost_submit(VkQueue queue, std::uint32_t count, const VkSubmitInfo* submits,
                                           VkFence fence) {
  if (fail_now(fault::submit)) return VK_ERROR_DEVICE_LOST;
  return real_submit(queue, count, submits, fence);
}

VKAPI_ATTR VkResult VKAPI_CALL lost_wait(VkDevice device, const VkSemaphoreWaitInfo* info, std::uint64_t timeout) {
  if (fail_now(fault::wait)) return VK_ERROR_DEVICE_LOST;
  return real_wait_semaphores(device, info, timeout);
}

VKAPI_ATTR VkResult VKAPI_CALL lost_fence_wait(VkDevice device, std::uint32_t count, const VkFence* fences,
                                               VkBool32 all, std::uint64_t timeout) {
  if (fail_now(fault::fence_wait)) return VK_ERROR_DEVICE_LOST;
  return real_wait_fences(device, count, fences, all, timeout);
}

class FaultInjection : public ::testing::Test {
 protected:
  void SetUp() override {
    context_options options;
    options.validation = true;
    options.validation_callback = [this](const std::string& m) {
      std::lock_guard lock(mutex_);
      messages_.push_back(m);
    };
    std::string why;
    ctx_ = context::create(options, &why);
    ASSERT_TRUE(ctx_) << "no Vulkan device: " << why;
    detail::vk_dispatch& vk = detail::state_of(*ctx_).vk;
    real_allocate = vk.vkAllocateMemory;
    real_create_pipelines = vk.vkCreateComputePipelines;
    real_submit = vk.vkQueueSubmit;
    vk.vkAllocateMemory = failing_allocate;
    vk.vkCreateComputePipelines = failing_create_pipelines;
    vk.vkQueueSubmit = lost_submit;
    real_wait_semaphores = vk.vkWaitSemaphores;
    vk.vkWaitSemaphores = lost_wait;
    real_wait_fences = vk.vkWaitForFences;
    vk.vkWaitForFences = lost_fence_wait;
    calls_before_failure = -1;
    failures = 0;
    allocations = 0;
  }
  void TearDown() override {
    RecordProperty("faults_injected", failures.load());
    calls_before_failure = -1;
    ctx_.reset();  // the validation layer reports any object an engine left behind
    std::lock_guard lock(mutex_);
    for (const std::string& m : messages_) ADD_FAILURE() << m;
  }

  // Fails the n-th call (from 0) of kind f from now on.
  static void fail_call(fault f, int n) {
    armed = f;
    calls_before_failure = n;
  }

  std::shared_ptr<context> ctx_;
  std::mutex mutex_;
  std::vector<std::string> messages_;
};

batch small_batch() {
  batch b;
  for (curve_type type : {curve_type::cardinal, curve_type::natural, curve_type::bspline}) {
    curve c;
    c.type = type;
    c.components = 2;
    c.samples_per_segment = 5;
    c.points = {0, 0, 1, 2, 3, 3, 4, 0, 6, 1};
    b.curves.push_back(c);
  }
  return b;
}

gradient_spec small_gradient() {
  gradient_spec g;
  g.stops = parse_stops("0:#1a2a6c,0.3:#b21f1f,0.35:#fdbb2d,1:#fdfdfd");
  g.width = 64;
  g.height = 8;
  return g;
}

// Runs `work` with the n-th call of the injected kind failing, for n = 0, 1, ... until a run
// reaches no n-th call: every such call site fails once. Each failure must be a vulkan_error
// naming `call`, or be absorbed (importing the caller's memory falls back to copying); after it,
// the same engine must still give the right answer.
void sweep(fault f, const char* call, const std::function<void()>& prepare, const std::function<void()>& work,
           const std::function<void()>& check_usable) {
  for (int n = 0;; ++n) {
    SCOPED_TRACE(std::string(call) + " failing at call " + std::to_string(n));
    ASSERT_LT(n, 200) << "the work never completed";
    prepare();
    armed = f;
    calls_before_failure = n;
    const int injected = failures.load();
    bool failed = false;
    try {
      work();
    } catch (const vulkan_error& e) {
      failed = true;
      EXPECT_NE(std::string(e.what()).find(call), std::string::npos) << e.what();
      EXPECT_NE(e.result(), VK_ERROR_DEVICE_LOST);
    }
    calls_before_failure = -1;
    const bool reached = failures.load() > injected;
    check_usable();
    if (!failed && !reached) {
      EXPECT_GT(n, 0) << "the fault was never reached";
      return;
    }
  }
}

// What the device gives without faults: after a fault it must give the same.
TEST_F(FaultInjection, EveryAllocationCanFailAndTheEvaluatorRecovers) {
  const batch b = small_batch();
  const samples want = make_gpu_evaluator(ctx_)->evaluate(b);
  std::unique_ptr<evaluator> gpu;
  const auto usable = [&] {
    if (!gpu) gpu = make_gpu_evaluator(ctx_);
    const samples got = gpu->evaluate(b);
    ASSERT_EQ(got.position.size(), want.position.size());
    ASSERT_EQ(got.position, want.position);
  };
  // A fresh evaluator each round: its creation and its first evaluation allocate.
  sweep(
      fault::allocate, "vkAllocateMemory", [&] { gpu.reset(); },
      [&] {
        gpu = make_gpu_evaluator(ctx_);
        gpu->evaluate(b);
      },
      usable);
  EXPECT_GT(failures.load(), 1);
}

TEST_F(FaultInjection, EveryPipelineCreationCanFailAndTheEvaluatorRecovers) {
  const batch b = small_batch();
  const samples want = make_gpu_evaluator(ctx_)->evaluate(b);
  std::unique_ptr<evaluator> gpu;
  sweep(
      fault::create_pipelines, "vkCreateComputePipelines", [&] { gpu = make_gpu_evaluator(ctx_); },
      [&] { gpu->evaluate(b); },
      [&] {
        const samples got = gpu->evaluate(b);
        ASSERT_EQ(got.position, want.position);
      });
  EXPECT_GE(failures.load(), 2) << "three families: at least the first two pipelines failed in turn";
}

TEST_F(FaultInjection, ImageJobsRecoverFromFailedAllocationsAndPipelines) {
  const gradient_spec g = small_gradient();
  const image_result want = make_gpu_image_engine(ctx_)->gradient(g);
  std::unique_ptr<image_engine> gpu;
  const auto usable = [&] {
    if (!gpu) gpu = make_gpu_image_engine(ctx_);
    ASSERT_EQ(gpu->gradient(g).pixels.rgba, want.pixels.rgba);
  };
  sweep(
      fault::allocate, "vkAllocateMemory", [&] { gpu.reset(); },
      [&] {
        gpu = make_gpu_image_engine(ctx_);
        gpu->gradient(g);
      },
      usable);
  sweep(
      fault::create_pipelines, "vkCreateComputePipelines", [&] { gpu = make_gpu_image_engine(ctx_); },
      [&] { gpu->gradient(g); }, usable);
}

TEST_F(FaultInjection, ALostDeviceFailsEveryLaterCallAtOnce) {
  const batch b = small_batch();
  auto gpu = make_gpu_evaluator(ctx_);
  auto images = make_gpu_image_engine(ctx_);
  gpu->evaluate(b);  // works
  EXPECT_FALSE(ctx_->lost());
  fail_call(fault::submit, 0);
  try {
    gpu->evaluate(b);
    FAIL() << "a lost device went unnoticed";
  } catch (const device_lost_error& e) {
    EXPECT_NE(std::string(e.what()).find("vkQueueSubmit failed: VK_ERROR_DEVICE_LOST"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("create a new context"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(ctx_->lost());
  // The device "works" again (the fault is gone), but the context stays lost: every engine on
  // it, old or new, fails at once without touching the device.
  const int submits_before = failures.load();
  for (int i = 0; i < 3; ++i) {
    EXPECT_THROW(gpu->evaluate(b), device_lost_error);
    EXPECT_THROW(images->gradient(small_gradient()), device_lost_error);
  }
  EXPECT_THROW(make_gpu_evaluator(ctx_), device_lost_error);
  EXPECT_THROW(make_gpu_image_engine(ctx_), device_lost_error);
  try {
    gpu->evaluate(b);
  } catch (const device_lost_error& e) {
    EXPECT_NE(std::string(e.what()).find("was lost earlier (VK_ERROR_DEVICE_LOST in vkQueueSubmit)"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(failures.load(), submits_before);
  // A new context is a new device.
  gpu.reset();
  images.reset();
  auto fresh = context::create({});
  ASSERT_TRUE(fresh);
  EXPECT_FALSE(fresh->lost());
  const samples again = make_gpu_evaluator(fresh)->evaluate(b);
  EXPECT_EQ(again.position.size(), batch_layout(b).total_samples());
}

TEST_F(FaultInjection, ALostDeviceFailsSubmittedJobsWithoutHanging) {
  const batch b = small_batch();
  auto gpu = make_gpu_evaluator(ctx_);
  if (!gpu->uses_timeline()) GTEST_SKIP() << "the device has no timeline semaphores (the fence test below covers it)";
  EXPECT_EQ(gpu->submit(b).get().position.size(), batch_layout(b).total_samples());  // works
  // Three jobs in flight; the device is lost while the first is waited for.
  std::vector<ticket> tickets;
  for (int i = 0; i < 3; ++i) tickets.push_back(gpu->submit(b));
  fail_call(fault::wait, 0);
  try {
    tickets[0].get();
    FAIL() << "a lost device went unnoticed";
  } catch (const device_lost_error& e) {
    EXPECT_NE(std::string(e.what()).find("vkWaitSemaphores failed: VK_ERROR_DEVICE_LOST"), std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(ctx_->lost());
  // Every other ticket, and every later submission, fails at once.
  const int failed_before = failures.load();
  EXPECT_THROW(tickets[1].wait(std::chrono::hours(1)), device_lost_error);
  EXPECT_THROW(tickets[2].get(), device_lost_error);
  EXPECT_THROW(gpu->submit(b), device_lost_error);
  EXPECT_THROW(gpu->evaluate(b), device_lost_error);
  EXPECT_EQ(failures.load(), failed_before);
  // The lost jobs, the engine and the context are released without waiting on the device.
  tickets.clear();
  gpu.reset();
}

TEST_F(FaultInjection, ALostDeviceFailsTicketsOnFencesToo) {
  detail::state_of(*ctx_).timeline = false;  // as on a device without timeline semaphores
  const batch b = small_batch();
  auto gpu = make_gpu_evaluator(ctx_);
  ASSERT_FALSE(gpu->uses_timeline());
  EXPECT_EQ(gpu->submit(b).get().position.size(), batch_layout(b).total_samples());  // works
  ticket first = gpu->submit(b), second = gpu->submit(b);
  fail_call(fault::fence_wait, 0);
  try {
    first.get();
    FAIL() << "a lost device went unnoticed";
  } catch (const device_lost_error& e) {
    EXPECT_NE(std::string(e.what()).find("vkWaitForFences failed: VK_ERROR_DEVICE_LOST"), std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(ctx_->lost());
  EXPECT_THROW(second.wait(std::chrono::hours(1)), device_lost_error);
  EXPECT_THROW(gpu->submit(b), device_lost_error);
}

TEST_F(FaultInjection, ALostDeviceAtSubmissionIsReported) {
  auto gpu = make_gpu_evaluator(ctx_);
  fail_call(fault::submit, 0);
  EXPECT_THROW(gpu->submit(small_batch()), device_lost_error);
  EXPECT_TRUE(ctx_->lost());
  EXPECT_THROW(gpu->submit(small_batch()), device_lost_error);
}

TEST_F(FaultInjection, EveryAllocationOfASubmittedJobCanFail) {
  const batch b = small_batch();
  auto gpu = make_gpu_evaluator(ctx_);
  // Pipelines and slots exist after this: what follows allocates per job only.
  const samples want = gpu->submit(b).get();
  expect_agrees_with_cpu(b, {}, want);
  for (bool staged : {false, true}) {
    gpu_options go;
    go.force_staging = staged;
    go.reused_jobs = 0;  // every job allocates its own buffers
    auto engine = make_gpu_evaluator(ctx_, go);
    engine->submit(b).get();
    int n = 0;
    for (;; ++n) {
      SCOPED_TRACE(std::string(staged ? "staged" : "direct") + ": vkAllocateMemory failing at call " +
                   std::to_string(n));
      ASSERT_LT(n, 50);
      fail_call(fault::allocate, n);
      const int before = failures.load();
      try {
        const samples got = engine->submit(b).get();
        calls_before_failure = -1;
        if (failures.load() == before) {
          ASSERT_EQ(got.position.size(), want.position.size());
          break;
        }
        FAIL() << "an allocation failed but the job succeeded";
      } catch (const vulkan_error& e) {
        calls_before_failure = -1;
        EXPECT_NE(std::string(e.what()).find("vkAllocateMemory"), std::string::npos) << e.what();
        const samples again = engine->submit(b).get();  // usable after the failure
        ASSERT_EQ(again.position.size(), want.position.size());
        for (std::size_t i = 0; i < want.position.size(); ++i) ASSERT_EQ(again.position[i], want.position[i]) << i;
      }
    }
    EXPECT_EQ(n, staged ? 4 : 2) << "allocations per job: inputs and outputs, and their device twins when staged";
  }
}

// Finished jobs' buffers serve later jobs that fit in them: no allocation per job once warm,
// new ones only for a job larger than any kept or while the kept ones are in use, none kept with
// reused_jobs = 0; the rows are the same bits whichever buffers they went through.
TEST_F(FaultInjection, SubmittedJobsReuseTheBuffersOfFinishedOnes) {
  const batch small = small_batch();
  batch large = small;
  for (int i = 0; i < 8; ++i) large.curves.insert(large.curves.end(), small.curves.begin(), small.curves.end());
  auto engine = make_gpu_evaluator(ctx_);
  // Inputs and outputs, and their device-local twins when staged.
  const int per_job = engine->uses_staging() ? 4 : 2;
  const samples want_small = engine->evaluate(small), want_large = engine->evaluate(large);
  expect_agrees_with_cpu(small, {}, want_small);
  expect_agrees_with_cpu(large, {}, want_large);
  auto same = [](const samples& a, const samples& b) {
    return a.position.size() == b.position.size() &&
           std::memcmp(a.position.data(), b.position.data(), a.position.size() * sizeof(glm::vec4)) == 0;
  };
  EXPECT_TRUE(same(engine->submit(small).get(), want_small));  // warm: pipelines, one set of buffers
  int before = allocations.load();
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(same(engine->submit(small).get(), want_small)) << i;
  EXPECT_EQ(allocations.load(), before) << "a job of the same size allocated";
  EXPECT_TRUE(same(engine->submit(large).get(), want_large));
  EXPECT_EQ(allocations.load(), before + per_job) << "a larger job: buffers of its own";
  before = allocations.load();
  // Two jobs in flight at once: the second cannot take the buffers the first holds.
  ticket a = engine->submit(small), b = engine->submit(small);
  EXPECT_TRUE(same(a.get(), want_small));
  EXPECT_TRUE(same(b.get(), want_small));
  EXPECT_EQ(allocations.load(), before) << "two kept sets serve two jobs in flight";
  // Three in flight: the small set, the large set (a small job in a large job's buffers), a new set.
  ticket c = engine->submit(small), d = engine->submit(small), e = engine->submit(large);
  EXPECT_TRUE(same(e.get(), want_large));
  EXPECT_TRUE(same(d.get(), want_small));
  EXPECT_TRUE(same(c.get(), want_small));

  gpu_options none;
  none.reused_jobs = 0;
  auto fresh = make_gpu_evaluator(ctx_, none);
  fresh->submit(small).get();
  before = allocations.load();
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(same(fresh->submit(small).get(), want_small)) << i;
  EXPECT_EQ(allocations.load(), before + 3 * per_job) << "reused_jobs = 0 kept buffers";
}

TEST_F(FaultInjection, ALostDeviceDuringAnImageJobIsReported) {
  auto images = make_gpu_image_engine(ctx_);
  fail_call(fault::submit, 0);
  EXPECT_THROW(images->gradient(small_gradient()), device_lost_error);
  EXPECT_TRUE(ctx_->lost());
  EXPECT_THROW(make_gpu_evaluator(ctx_)->evaluate(small_batch()), device_lost_error);
}

}  // namespace
}  // namespace vkinterp::test
