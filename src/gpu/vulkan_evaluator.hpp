#pragma once
// The Vulkan curve engine behind make_gpu_evaluator, a concept a file:
//   gpu_evaluator.cpp   construction, the evaluator's hooks, the pipeline cache file, the factory
//   curve_dispatch.cpp  runs planned against the device, pipelines, dispatches, evaluate()'s loop
//   streaming.cpp       two slots of host-visible buffers: descriptors, submission, results
//   direct_output.cpp   the caller's arrays imported as device memory and written in place
//   natural_solve.cpp   natural splines' tridiagonal systems on the device
//   submitted_jobs.cpp  submit(): a job's own buffers, packed and submitted at once
//   record_mode.cpp     prepare_record(): a job for the caller's command buffer
//   output_path.cpp     the output path timed once per context
// Chunks of a batch stream through the two slots, so that packing the next chunk and reading
// back the previous one overlap the kernel.

#include <algorithm>
#include <array>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <span>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "core/chunking.hpp"
#include "gpu/context_state.hpp"
#include "gpu/handles.hpp"
#include "gpu/jobs.hpp"
#include "gpu/pipeline_cache.hpp"
#include "gpu/resources.hpp"
#include "gpu/series_runner.hpp"
#include "gpu/shaders.hpp"
#include "vkinterp/gpu_evaluator.hpp"

namespace vkinterp::gpu {

using detail::check;
using detail::kernel_id;

// Bindings of the curve kernels (shaders/common/wire.h): 0-6 read as uniform texel buffers,
// 7-9 written as storage texel buffers or storage buffers.
enum binding : std::uint32_t {
  b_table = detail::wire::table,
  b_curves = detail::wire::curves,
  b_points = detail::wire::points,
  b_point_data = detail::wire::point_data,
  b_params = detail::wire::params,
  b_at = detail::wire::at,
  b_abscissae = detail::wire::abscissae,
  b_position = detail::wire::position,
  b_first = detail::wire::first,
  b_second = detail::wire::second,
  binding_count = detail::wire::curve_bindings
};
static_assert(b_position == detail::first_output_binding && b_first == b_position + 1 && b_second == b_position + 2);
constexpr std::uint32_t first_output = b_position;

constexpr std::uint32_t preferred_local_size = 64;
constexpr std::uint64_t min_grouped_chunk = 16384;               // segments; see group_size()
constexpr std::uint32_t max_block = detail::wire::u_bits_count;  // samples per invocation

inline std::uint32_t block_size(std::uint32_t S) {
  return std::min(S, max_block);
}

// The shader of each kernel, and its own VARIANT bits (core/kernels.def).
constexpr detail::shader_id kernel_shader[] = {
#define VKINTERP_KERNEL(id, shader, variant, neighbours) detail::shader_id::shader,
#include "core/kernels.def"
};
constexpr std::uint32_t kernel_variant[] = {
#define VKINTERP_KERNEL(id, shader, variant, neighbours) variant,
#include "core/kernels.def"
};
inline detail::shader_id shader_for(kernel_id k) {
  return kernel_shader[static_cast<std::size_t>(k)];
}

// The VARIANT of kernel k's dispatch (shaders/common/wire.h): for shaders/cardinal.comp, the
// knot exponent's; plus the bit for a dispatch where an entry takes a given end tangent, or the
// one for a dispatch of group records (which never do).
inline std::uint32_t variant_of(kernel_id k, const detail::kernel_ranges& ranges, bool grouped = false) {
  namespace wire = detail::wire;
  const auto i = static_cast<std::size_t>(k);
  const std::uint32_t dispatch = grouped                  ? wire::variant_grouped
                                 : ranges.end_tangents[i] ? wire::variant_end_tangents
                                                          : 0u;
  return kernel_variant[i] | dispatch;
}

// Kernel k's dispatches in a chunk, its entries then its group records: f(begin, count, grouped)
// for each that is not empty.
template <class F>
void for_each_section(const detail::kernel_ranges& ranges, std::size_t k, F&& f) {
  for (const bool grouped : {false, true}) {
    const std::uint32_t begin = grouped ? ranges.group_begin[k] : ranges.begin[k];
    const std::uint32_t count = (grouped ? ranges.group_end[k] : ranges.end[k]) - begin;
    if (count != 0) f(begin, count, grouped);
  }
}

struct gpu_buffer {
  detail::mapped_buffer storage;
  detail::unique_buffer_view view;  // destroyed first
  std::uint64_t capacity = 0;       // elements
};

struct slot {
  std::array<gpu_buffer, binding_count> buffers;
  VkDescriptorSet set = VK_NULL_HANDLE;
  VkCommandBuffer commands = VK_NULL_HANDLE;
  detail::unique_fence fence;
  detail::unique_query_pool timestamps;
  bool pending = false;
  std::uint64_t sequence = 0;
  detail::chunk work;
  int derivatives = 0;
  std::vector<sample_parameter> row_parameters;  // explicit chunks: (segment, u) of each row
  bool explicit_rows = false;
  // Views into the caller's imported memory, bound instead of the slot's own output buffers.
  std::array<detail::unique_buffer_view, 3> borrowed;
  bool outputs_borrowed = false;
  bool descriptors_stale = false;           // rewrite every binding before the next use
  const void* direct[3] = {};               // the caller's rows of this chunk, when borrowed
  std::array<std::uint32_t, 3> row_base{};  // push constants: each output's rows (packed: floats) before the chunk's
};

// The caller's result arrays imported as device memory (VK_EXT_external_memory_host).
struct host_column {
  detail::unique_memory memory;
  detail::unique_buffer buffer;
  VkDeviceSize offset = 0;  // of the array's first row within the imported pages
  void* rows = nullptr;
};

// How big each buffer of a slot must be.
struct slot_sizes {
  std::uint64_t elements[binding_count] = {};
};

inline output_binding public_binding(detail::output_binding b) {
  switch (b) {
    case detail::output_binding::texel_buffer:
      return output_binding::texel_buffer;
    case detail::output_binding::storage_buffer:
      return output_binding::storage_buffer;
    case detail::output_binding::storage_buffer_64:
      return output_binding::storage_buffer_64;
  }
  return output_binding::texel_buffer;
}

class vulkan_evaluator final : public gpu_evaluator {
 public:
  vulkan_evaluator(std::shared_ptr<context> ctx, const gpu_options& options, detail::output_binding output,
                   detail::cache_file file = {});
  ~vulkan_evaluator() override;

  std::string name() const override { return st_.info.name; }
  bool uses_timeline() const noexcept override { return st_.timeline; }
  bool uses_staging() const noexcept override { return staging_; }
  output_binding output() const noexcept override { return public_binding(out_); }

 protected:
  std::unique_lock<std::mutex> entry_lock() override { return std::unique_lock(mutex_); }
  void run(const batch& b, const detail::prepared_inputs& prepared, const eval_options& options,
           sample_sink& sink) override;
  std::vector<std::vector<float>> solve_natural(const batch& b, const std::vector<std::size_t>& curves,
                                                const eval_options& options) override;
  ticket submit_valid(const batch& b, const eval_options& options) override;
  // Packed rows come from the storage-buffer build's kernels; the texel path packs on the host.
  bool packs_rows() const override { return out_ != detail::output_binding::texel_buffer; }
  recorded_job prepare_record_valid(const batch& b, const eval_options& options) override;
  bool run_series(const detail::series_plan& plan, const eval_options& options, float* out) override;

 private:
  // ---- evaluate(): runs, pipelines and dispatches (curve_dispatch.cpp) ----

  struct run_plan {
    detail::run r;
    detail::chunk_capacity cap;
    slot_sizes sizes;
    std::uint32_t blocks = 1;
  };
  // Every run's chunk capacity, checked against the device before any work is submitted.
  // `direct`: the rows go straight into the caller's arrays, so they take none of the budget.
  // `streamed`: the rows go through the slots to a sink (streaming_budget() by default), not
  // into a submitted job's own buffers (default_budget()).
  std::vector<run_plan> plan_runs(const batch& b, const eval_options& options, bool direct = false,
                                  bool streamed = true);
  // Streams every chunk of every run through the slots to `sink`.
  void evaluate_runs(const batch& b, const detail::prepared_inputs& prepared, const eval_options& options,
                     sample_sink& sink);
  // Segments a group record of chunk c covers: one work group's, where each invocation takes
  // one whole segment and the chunk is large enough; 0 (no records) otherwise. The records'
  // dispatch costs about 20 us on lavapipe and saves about 2 ns a segment, so smaller chunks
  // (a small job's) keep one dispatch of entries.
  std::uint32_t group_size(const detail::run& r, std::uint32_t blocks, const detail::chunk& c) const;
  // Makes the pipelines a chunk's dispatches bind.
  void pipelines_for(const detail::run& r, const detail::kernel_ranges& ranges, int d);
  // The module of the engine's output path, or (packed rows) of the storage-buffer build.
  VkShaderModule get_module(detail::shader_id id, bool packed = false);
  VkPipeline get_pipeline(detail::shader_id shader, std::uint32_t S, int derivatives, std::uint32_t mode,
                          std::uint32_t variant = 0);
  // Up to two dispatches per kernel present in the chunk, its entries and its group records;
  // their writes are disjoint.
  void record_dispatches(VkCommandBuffer cmd, const detail::run& r, const detail::kernel_ranges& ranges, int d,
                         std::uint32_t blocks, const std::array<std::uint32_t, 3>& row_base);

  // ---- natural splines (natural_solve.cpp) ----

  std::vector<std::vector<float>> solve_natural_groups(const batch& b, const std::vector<std::size_t>& curves,
                                                       const eval_options& options);
  // A long curve's tangents (or slopes), solved in blocks (core/natural_blocks.hpp) in ranges of
  // at most max_points points a range.
  std::vector<float> solve_in_blocks(const curve& c, std::size_t index, std::uint64_t max_points,
                                     const eval_options& options);

  // ---- submitted jobs (submitted_jobs.cpp) ----

  // Every chunk's bindings, each at an offset its texel views allow.
  detail::job_plan plan_job(const batch& b, const eval_options& options);
  // The offsets every chunk's bindings start at: a multiple of 16 (one vec4) that texel views,
  // and in the storage-buffer build the output descriptors, allow.
  VkDeviceSize job_alignment() const;
  // Packs every chunk's inputs at its offsets in `inputs`.
  static void pack_job(const batch& b, const detail::prepared_inputs& prepared, detail::job_plan& plan,
                       unsigned char* inputs);
  std::shared_ptr<detail::gpu_job> make_job(const batch& b, const detail::prepared_inputs& prepared,
                                            const eval_options& options);
  // A new set of job resources: buffers of exactly `in` and `out` bytes (and their device-local
  // twins when staging), a transient command pool with one command buffer, and a timeline
  // semaphore or, without timelines, a fence.
  std::unique_ptr<detail::job_resources> make_job_resources(VkDeviceSize in, VkDeviceSize out);

  // ---- record mode (record_mode.cpp) ----

  // Views of every chunk's bindings in the two regions, a descriptor set each, and the
  // dispatches, recorded into `cmd`.
  // Every object is made before the first command is recorded, and handed to the owners only
  // then: a failure leaves `cmd` as it was and the owners empty, so the job can be retried.
  void record_job(VkCommandBuffer cmd, const detail::job_plan& plan, const buffer_region& in, const buffer_region& out,
                  detail::unique_descriptor_pool& pool_owner, std::vector<detail::unique_buffer_view>& view_owners);

  // ---- results written in place (direct_output.cpp) ----

  // Imports the caller's arrays as device memory; false (and nothing imported) when the device
  // cannot, the arrays are not all there, their alignment does not allow texel views, or no
  // coherent memory type can import them.
  bool import_destination(const sample_destination& dest, std::uint64_t rows, int derivatives,
                          std::array<host_column, 3>& out);
  // Points the slot's output bindings at the caller's rows of chunk c, or back at its own
  // buffers. The slot is idle.
  void bind_outputs(slot& s, const std::array<host_column, 3>* columns, const detail::chunk& c, int derivatives);
  // After an evaluation (or its failure): nothing may still write into the caller's memory, and
  // no view may outlive the imports.
  void release_borrowed() noexcept;

  // ---- the slots: layouts, descriptors, buffers, submission (streaming.cpp) ----

  void create_layouts();
  void create_slots();
  // Inputs are uniform texel buffers; outputs storage texel buffers or storage buffers, by build.
  VkDescriptorType output_descriptor_type() const;
  VkDescriptorType descriptor_type(std::uint32_t b) const;
  VkBufferUsageFlags output_usage() const;
  bool uses_view(std::uint32_t b) const { return b < first_output || out_ == detail::output_binding::texel_buffer; }
  // One binding's descriptor: a texel view, or a range of a storage buffer.
  struct binding_descriptor {
    VkBufferView view = VK_NULL_HANDLE;
    VkDescriptorBufferInfo range{};
  };
  // The write of `d` into binding `b` of `set`; `d` must outlive the update.
  VkWriteDescriptorSet descriptor_write(VkDescriptorSet set, std::uint32_t b, const binding_descriptor& d) const;
  // The descriptor of the slot's own buffer for binding `b`.
  binding_descriptor own_descriptor(const slot& s, std::uint32_t b) const;

  static VkFormat format_of(std::uint32_t b);
  static std::uint64_t element_size(std::uint32_t b) { return b == b_at ? 8 : b == b_abscissae ? 4 : 16; }
  gpu_buffer make_buffer(std::uint32_t b, std::uint64_t elements);
  // Grows the slot's buffers to `sizes`; every binding keeps at least one element so that its
  // descriptor stays valid. The slot must be idle.
  void ensure_capacity(slot& s, const slot_sizes& sizes);
  void flush_inputs(slot& s);
  void invalidate_outputs(slot& s, int derivatives);
  // The bytes of the slots' buffers, and the memory budget when eval_options gives none.
  std::uint64_t buffer_bytes() const;
  std::uint64_t default_budget() const;
  // The budget of a curve evaluation whose results go through the engine's buffers to the sink
  // (not into imported arrays): default_budget(), at most 32 MiB on a CPU-type device.
  std::uint64_t streaming_budget() const;

  void memory_barrier(VkCommandBuffer cmd, VkPipelineStageFlags src_stage, VkAccessFlags src,
                      VkPipelineStageFlags dst_stage, VkAccessFlags dst);
  // Records the slot's commands around `record` (its dispatches), and submits them.
  void record_and_submit(slot& s, const std::function<void(VkCommandBuffer)>& record);
  void wait(slot& s);
  void read_timestamps(slot& s);
  // Waits for the slot's chunk and hands its rows to `sink`.
  void finish(slot& s, sample_sink& sink);
  // Waits for whatever is in flight and drops its results (after an error); nothing is in
  // flight on a lost device, whose fences may never signal.
  void abandon_pending() noexcept;

  // ---- the pipeline cache file (gpu_evaluator.cpp) ----

  void open_pipeline_cache(const gpu_options& options, detail::cache_file file);
  // Writes the cache file through a temporary renamed onto it; a failure is only a warning.
  void save_pipeline_cache() noexcept;
  void warn(const std::string& message) const;
  // For the destructor's path: an exception from the caller's callback (or from formatting the
  // message) is dropped, since nothing may leave a noexcept function.
  template <typename... Args>
  void warn_noexcept(fmt::format_string<Args...> format, Args&&... args) const noexcept {
    try {
      warn(fmt::format(format, std::forward<Args>(args)...));
    } catch (...) {
    }
  }

  std::shared_ptr<context> ctx_;
  detail::context_state& st_;
  const detail::vk_dispatch& vk_;
  VkDevice device_;
  std::uint32_t local_size_ = preferred_local_size;
  detail::output_binding out_;
  std::uint64_t max_elements_ = 0;
  std::uint32_t output_type_ = 0, input_type_ = 0;
  detail::unique_descriptor_set_layout set_layout_;
  detail::unique_pipeline_layout pipeline_layout_;
  std::array<detail::unique_shader_module, detail::shader_count> modules_, packed_modules_;
  std::map<std::tuple<detail::shader_id, std::uint32_t, int, std::uint32_t, std::uint32_t, std::uint32_t>,
           detail::unique_pipeline>
      pipelines_;
  // Floats a packed row holds while evaluate() runs for a sink of packed rows; 0 (vec4 rows)
  // otherwise, and for submit(), record mode and the natural solve.
  std::uint32_t row_components_ = 0;
  detail::unique_descriptor_pool descriptor_pool_;
  detail::unique_command_pool command_pool_;
  std::array<slot, 2> slots_;
  std::size_t next_slot_ = 0;
  std::uint64_t sequence_ = 0;
  bool staging_ = false;
  detail::unique_pipeline_cache cache_;
  std::string cache_path_;
  std::uint32_t file_tuning_ = 0;  // what the cache file said, kept when this engine measured nothing
  std::function<void(const std::string&)> warning_;
  // Held by each public entry point (entry_lock: evaluate, arc_lengths; submit, prepare_record,
  // recorded_job::record), never by the hooks they call: the pipelines, slots and job list are
  // shared.
  std::mutex mutex_;
  std::vector<std::weak_ptr<detail::gpu_job>> jobs_;
  // Finished jobs' resources for later jobs; goes before the context, and jobs that outlive the
  // engine free their own.
  std::shared_ptr<detail::job_cache> job_cache_ = std::make_shared<detail::job_cache>();
  // Series on one abscissa (series_runner.cpp), made at their first evaluation.
  std::unique_ptr<series_runner> series_;
  // Expires with the engine: a job prepared for record mode refuses to record after that.
  std::shared_ptr<char> alive_ = std::make_shared<char>();
};

// The output path whose kernels run fastest on the device of `ctx` (output_path.cpp).

}  // namespace vkinterp::gpu
