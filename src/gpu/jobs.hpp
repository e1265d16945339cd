#pragma once
// Submitted and recorded jobs (gpu_evaluator::submit, prepare_record): the plan of a job's chunks
// within its buffers, the buffers and synchronization a job owns, the engine's cache of them
// for later jobs, and the job a ticket waits on.

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <vector>

#include "core/chunking.hpp"
#include "gpu/context_state.hpp"
#include "gpu/handles.hpp"
#include "gpu/resources.hpp"
#include "vkinterp/context.hpp"
#include "vkinterp/gpu_evaluator.hpp"
#include "vkinterp/samples.hpp"

namespace vkinterp {

namespace detail {

// The first output binding (shaders/common/wire.h): position, then d/du and d2/du2.
inline constexpr std::uint32_t first_output_binding = wire::position;

// A job laid out for one submission: every chunk's bindings at offsets within one input and one
// output region, and where its rows lie in the output region.
struct job_plan {
  struct chunk_layout {
    run r;
    std::uint32_t blocks = 1;
    std::uint32_t group = 0;  // segments per group record (detail::pack_chunk)
    chunk c;
    kernel_ranges ranges;                               // set by packing
    VkDeviceSize at[wire::curve_bindings] = {};         // byte offset of each binding in its region
    std::uint64_t elements[wire::curve_bindings] = {};  // texels of each binding (at least 1)
    std::vector<sample_parameter> rows;                 // explicit chunks: (segment, u) of each row
  };
  std::vector<chunk_layout> chunks;
  VkDeviceSize input_bytes = 0, output_bytes = 0;
  std::uint64_t total_samples = 0;
  int derivatives = 0;

  // The rows, from the output region's bytes.
  samples unpack(const unsigned char* outputs) const {
    samples out;
    samples_sink sink(out, total_samples, derivatives);
    for (const chunk_layout& l : chunks) {
      auto column = [&](int order) {
        return derivatives < order ? nullptr
                                   : reinterpret_cast<const glm::vec4*>(outputs + l.at[first_output_binding + order]);
      };
      sink.consume(l.c.first_row, l.c.samples,
                   {column(0), column(1), column(2), l.rows.empty() ? nullptr : l.rows.data()});
    }
    return out;
  }
};

// What a submitted job allocates and a later job can take over once the device is done with it:
// the buffers (the costly allocations), the command pool and its command buffer, and the
// timeline semaphore (signalled to `value` by the last job) or the fence.
struct job_resources {
  mapped_buffer host_inputs, host_outputs;      // mapped: packed inputs, the rows read back
  mapped_buffer device_inputs, device_outputs;  // what the kernels use, when staged
  unique_command_pool command_pool;
  VkCommandBuffer commands = VK_NULL_HANDLE;
  unique_semaphore semaphore;
  std::uint64_t value = 0;
  unique_fence fence;

  VkDeviceSize bytes() const noexcept {
    return host_inputs.bytes + host_outputs.bytes + device_inputs.bytes + device_outputs.bytes;
  }
};

// The resources of finished jobs, kept for the engine's later jobs (gpu_options::reused_jobs):
// shared by the engine and its jobs, which may outlive it.
struct job_cache {
  std::mutex mutex;
  std::vector<std::unique_ptr<job_resources>> idle;
  std::size_t keep = 0;         // sets at most
  VkDeviceSize keep_bytes = 0;  // bytes at most, all sets together

  // The smallest idle set whose buffers hold `in` and `out` bytes, or null (device twins, when
  // staged, are made the size of the host buffers).
  std::unique_ptr<job_resources> take(VkDeviceSize in, VkDeviceSize out) {
    std::lock_guard lock(mutex);
    std::size_t best = idle.size();
    for (std::size_t i = 0; i < idle.size(); ++i) {
      const job_resources& r = *idle[i];
      if (r.host_inputs.bytes < in || r.host_outputs.bytes < out) continue;
      if (best == idle.size() || r.bytes() < idle[best]->bytes()) best = i;
    }
    if (best == idle.size()) return nullptr;
    std::unique_ptr<job_resources> r = std::move(idle[best]);
    idle.erase(idle.begin() + static_cast<std::ptrdiff_t>(best));
    return r;
  }

  // Keeps `r` if there is room, else lets it go.
  void give(std::unique_ptr<job_resources> r) {
    std::lock_guard lock(mutex);
    VkDeviceSize held = r->bytes();
    for (const auto& i : idle) held += i->bytes();
    if (idle.size() < keep && held <= keep_bytes) idle.push_back(std::move(r));
  }
};

// A submitted job: its resources, descriptor sets and views, alive until its ticket is done
// with. The views and descriptors go before the resources whose buffers they view; the
// resources then go back to the engine's cache when the device has finished with them.
struct gpu_job {
  std::shared_ptr<context> ctx;
  context_state* st = nullptr;
  std::unique_ptr<job_resources> res;
  std::weak_ptr<job_cache> cache;
  unique_descriptor_pool descriptor_pool;
  std::vector<unique_buffer_view> views;

  job_plan plan;
  bool submitted = false;         // until then there is nothing to wait for
  std::atomic<bool> done{false};  // the engine's destructor may retire a job a ticket waits on
  std::atomic<bool> retired{false};

  VkResult wait_raw(std::uint64_t timeout_ns) const {
    if (res->semaphore) {
      const VkSemaphore s = res->semaphore.get();
      VkSemaphoreWaitInfo info{VK_STRUCTURE_TYPE_SEMAPHORE_WAIT_INFO};
      info.semaphoreCount = 1;
      info.pSemaphores = &s;
      info.pValues = &res->value;
      return st->vk.vkWaitSemaphores(st->device, &info, timeout_ns);
    }
    const VkFence f = res->fence.get();
    return st->vk.vkWaitForFences(st->device, 1, &f, VK_TRUE, timeout_ns);
  }

  // True once the device has finished, false after `timeout_ns` without.
  bool wait(std::uint64_t timeout_ns) {
    if (done) return true;
    throw_if_lost(*st);
    return watch_device(*st, [&] {
      const VkResult r = wait_raw(timeout_ns);
      if (r == VK_TIMEOUT) return false;
      check(r, res->semaphore ? "vkWaitSemaphores" : "vkWaitForFences");
      done = true;
      return true;
    });
  }

  // Before the buffers go: the device must be done with them. On a lost device the wait is
  // bounded (a lost device reports at once; work it still runs ends in finite time).
  void retire() noexcept {
    if (!submitted || done) return;
    if (retired.exchange(true)) return;  // once: the engine's destructor, then the job's
    if (st->lost.load()) {
      wait_raw(std::uint64_t{2'000'000'000});
      return;
    }
    try {
      wait(UINT64_MAX);
    } catch (...) {
      wait_raw(std::uint64_t{2'000'000'000});
    }
  }

  samples collect() {
    wait(UINT64_MAX);
    invalidate(*st, res->host_outputs);
    return plan.unpack(static_cast<const unsigned char*>(res->host_outputs.mapped));
  }

  ~gpu_job() {
    retire();
    views.clear();
    descriptor_pool = {};
    // Only what the device has certainly finished with is used again.
    if (!res || !done || st->lost.load()) return;
    if (auto home = cache.lock()) home->give(std::move(res));
  }
};

}  // namespace detail

// The record-mode job: the packed inputs, and once recorded the views and descriptor sets the
// command buffer uses.
struct recorded_job::state {
  std::function<void(state&, VkCommandBuffer, buffer_region, buffer_region)> record;
  detail::job_plan plan;
  std::vector<unsigned char> inputs;
  VkDeviceSize alignment = 16;
  VkBufferUsageFlags output_usage = VK_BUFFER_USAGE_STORAGE_TEXEL_BUFFER_BIT;
  std::shared_ptr<context> ctx;
  detail::unique_descriptor_pool descriptor_pool;
  std::vector<detail::unique_buffer_view> views;
};

}  // namespace vkinterp
