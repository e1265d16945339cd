#pragma once
// The Vulkan engine: synchronous evaluate() of every evaluator, and asynchronous jobs, submit()
// returning a ticket at once (docs/EMBEDDING.md).

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include <vulkan/vulkan_core.h>

#include "vkinterp/batch.hpp"
#include "vkinterp/buffer_region.hpp"
#include "vkinterp/context.hpp"
#include "vkinterp/evaluator.hpp"
#include "vkinterp/samples.hpp"

namespace vkinterp {

namespace detail {
struct gpu_job;
}

// How the curve kernels write their rows: through storage texel buffers (imageStore), storage
// buffers, or storage buffers in two 64-bit words a row (the same bits; needs the device's
// shaderInt64). Which is fastest depends on the device: lavapipe, which stores each component
// separately, writes storage buffers about 1.5x as fast as texel buffers in the curve kernels
// and 64-bit words faster again; GPUs differ by driver.
enum class output_binding : std::uint8_t {
  // Each path the device can run is timed once per context, on the first engine made without a
  // choice, and the fastest is kept for every later engine of that context
  // (docs/EMBEDDING.md, "Output path").
  measured,
  texel_buffer,
  storage_buffer,
  storage_buffer_64
};

struct gpu_options {
  // Keep the kernels' buffers of submitted jobs in device-only memory and copy inputs in and
  // results out through host-visible staging buffers, as a GPU whose device-local memory the
  // host cannot map needs. Chosen by itself there; true forces it anywhere (tests run it on
  // lavapipe).
  bool force_staging = false;
  // A file the compiled pipelines persist in between processes: read at creation when this
  // device and driver made it and it is intact (otherwise ignored, with a warning), written back
  // when the engine is destroyed, through a temporary renamed into place. Empty: no file.
  std::string pipeline_cache;
  // Receives warnings: a cache file ignored or not written. Empty: they are dropped. An
  // exception it throws leaves make_gpu_evaluator (a file ignored at creation) but is dropped
  // when the file is written at destruction, which cannot throw.
  std::function<void(const std::string&)> warning;
  // The kernels' output path, measured or chosen.
  vkinterp::output_binding output_binding = output_binding::measured;
  // Finished submitted jobs whose buffers, command buffer and semaphore the engine keeps for
  // later submit() calls instead of allocating new ones (a job takes the smallest kept set that
  // holds it), at most this many and at most one memory budget's bytes (eval_options) in all.
  // 0: every job allocates its own and frees them when its ticket is done with.
  std::uint32_t reused_jobs = 4;
};

enum class wait_status { ready, timeout };

// A submitted job. Move-only; destroying a ticket whose job is still running waits for the
// device to finish it (its buffers are in use), unless the device was lost. Threads: one thread
// at a time per ticket; different tickets, of one engine or several, from any threads.
class ticket {
 public:
  ticket() = default;
  explicit ticket(std::shared_ptr<detail::gpu_job> job) noexcept;
  ~ticket();
  ticket(ticket&&) noexcept;
  ticket& operator=(ticket&&) noexcept;
  ticket(const ticket&) = delete;
  ticket& operator=(const ticket&) = delete;

  bool valid() const noexcept { return job_ != nullptr; }

  // Waits at most `timeout` for the device. wait_status::timeout leaves the job running, to wait
  // for again; a zero timeout polls. Throws device_lost_error when the device is lost (also
  // when another job lost it), at once and without waiting.
  wait_status wait(std::chrono::nanoseconds timeout);

  // Waits as long as it takes and hands over the rows; the ticket is empty afterwards.
  samples get();

 private:
  std::shared_ptr<detail::gpu_job> job_;
};

// A job for the caller's own command buffer and buffers (record mode, docs/EMBEDDING.md):
//   1. upload inputs() (input_bytes() of them) into a region of a buffer created with
//      input_usage() (VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT), at an offset that is a
//      multiple of alignment();
//   2. have a region of output_bytes() in a buffer created with output_usage()
//      (VK_BUFFER_USAGE_STORAGE_TEXEL_BUFFER_BIT or VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, by the
//      engine's output path), at such an offset too;
//   3. before record(): a barrier making the upload visible to compute-shader reads
//      (e.g. TRANSFER_WRITE -> COMPUTE_SHADER / SHADER_READ), and one ordering earlier uses of
//      the output region before compute-shader writes;
//   4. record(cmd, inputs, outputs) binds a compute pipeline and descriptor sets and dispatches;
//      it records no barrier, as its dispatches write disjoint rows and only read the inputs;
//   5. after it: a barrier from COMPUTE_SHADER / SHADER_WRITE to whatever reads the results
//      (a copy, a vertex fetch, HOST / HOST_READ);
//   6. unpack(bytes) turns a host copy of the output region into rows.
// The recorded_job and the engine must outlive the command buffer's execution. The bound
// pipeline and descriptor sets are not restored. Threads: one thread at a time per recorded_job,
// and record() not while another thread uses its engine; its getters from any thread.
class recorded_job {
 public:
  struct state;
  explicit recorded_job(std::unique_ptr<state> s) noexcept;
  ~recorded_job();
  recorded_job(recorded_job&&) noexcept;
  recorded_job& operator=(recorded_job&&) noexcept;

  VkDeviceSize input_bytes() const noexcept;
  VkDeviceSize output_bytes() const noexcept;
  VkDeviceSize alignment() const noexcept;
  VkBufferUsageFlags input_usage() const noexcept;
  VkBufferUsageFlags output_usage() const noexcept;
  const void* inputs() const noexcept;

  // Once per job. Throws input_error for a null handle, a misaligned offset or a short range.
  void record(VkCommandBuffer commands, const buffer_region& inputs, const buffer_region& outputs);

  // The rows of the job, from output_bytes() bytes read back from the output region.
  samples unpack(const void* outputs) const;

 private:
  std::unique_ptr<state> state_;
};

// The Vulkan engine on a context (owned or borrowed). Keeps its pipelines and chunk buffers
// between evaluations, so reuse one engine for many jobs.
//
// Threads: evaluate() and arc_lengths() are for one thread at a time. submit() may be called
// from several threads at once, also while other jobs of the engine run; each ticket is for one
// thread at a time. Destroying the engine waits for the jobs still running.
class gpu_evaluator : public evaluator {
 public:
  // Validates `b` (input_error, nothing submitted; a validated_batch is trusted as it is),
  // solves its natural splines and arc-length tables on the device, packs every chunk into
  // buffers of the job's own, submits them all in one vkQueueSubmit and returns without waiting.
  // A job holds its inputs and all its rows until its ticket is done with, so its buffers must
  // fit options.memory_budget (input_error naming the bytes otherwise); evaluate() streams jobs
  // of any size instead.
  ticket submit(const batch& b, const eval_options& options = {});
  ticket submit(const validated_batch& b, const eval_options& options = {});

  // Validates and packs `b` for the caller's command buffer and buffers (record mode, above).
  // Natural splines and arc-length tables are prepared on the device first, as for submit().
  recorded_job prepare_record(const batch& b, const eval_options& options = {});
  recorded_job prepare_record(const validated_batch& b, const eval_options& options = {});

  // Whether submitted jobs wait on timeline semaphores (else on fences), and whether they go
  // through staging buffers.
  virtual bool uses_timeline() const noexcept = 0;
  virtual bool uses_staging() const noexcept = 0;
  // The output path the kernels use (never measured).
  virtual vkinterp::output_binding output() const noexcept = 0;

 protected:
  // submit() and prepare_record() of a batch that validate() has accepted, under entry_lock().
  virtual ticket submit_valid(const batch& b, const eval_options& options) = 0;
  virtual recorded_job prepare_record_valid(const batch& b, const eval_options& options) = 0;
};

// The pipeline cache file the command line and the Python package use when none is named:
// $VKINTERP_PIPELINE_CACHE where it is set (empty or "none": no file), else pipeline-cache.bin
// in $XDG_CACHE_HOME/vkinterp (or ~/.cache/vkinterp), the folder made if need be; empty (no
// file) where there is no such folder (no home, a read-only one).
std::string default_pipeline_cache();

// "measured", "texel_buffer", "storage_buffer", "storage_buffer_64".
const char* to_string(output_binding b) noexcept;

std::unique_ptr<gpu_evaluator> make_gpu_evaluator(std::shared_ptr<context> ctx, const gpu_options& options = {});

}  // namespace vkinterp
