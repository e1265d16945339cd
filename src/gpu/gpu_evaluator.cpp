// The Vulkan back end: chunks of a batch stream through two slots of host-visible buffers,
// so that packing the next chunk and reading back the previous one overlap the kernel.

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iterator>
#include <map>
#include <mutex>
#include <tuple>
#include <utility>

#include <fmt/format.h>

#include "core/chunking.hpp"
#include "core/evaluator_support.hpp"
#include "core/replace_file.hpp"
#include "gpu/context_state.hpp"
#include "gpu/handles.hpp"
#include "gpu/jobs.hpp"
#include "gpu/pipeline_cache.hpp"
#include "gpu/resources.hpp"
#include "gpu/shaders.hpp"
#include "vkinterp/context.hpp"
#include "vkinterp/error.hpp"
#include "vkinterp/evaluator.hpp"
#include "vkinterp/gpu_evaluator.hpp"

namespace vkinterp {

namespace {

using detail::check;
using detail::kernel_id;

// Bindings of the curve kernels (shaders/common/wire.h): 0-5 read as uniform texel buffers,
// 6-8 written as storage texel buffers or storage buffers.
enum binding : std::uint32_t {
  b_table = detail::wire::table,
  b_curves = detail::wire::curves,
  b_points = detail::wire::points,
  b_point_data = detail::wire::point_data,
  b_params = detail::wire::params,
  b_at = detail::wire::at,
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

std::uint32_t block_size(std::uint32_t S) {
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
detail::shader_id shader_for(kernel_id k) {
  return kernel_shader[static_cast<std::size_t>(k)];
}

// The VARIANT of kernel k's dispatch (shaders/common/wire.h): for shaders/cardinal.comp, the
// knot exponent's; plus the bit for a dispatch where an entry takes a given end tangent, or the
// one for a dispatch of group records (which never do).
std::uint32_t variant_of(kernel_id k, const detail::kernel_ranges& ranges, bool grouped = false) {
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
  const glm::vec4* direct[3] = {};          // the caller's rows of this chunk, when borrowed
  std::array<std::uint32_t, 3> row_base{};  // push constants: each output's rows before the chunk's
};

// The caller's result arrays imported as device memory (VK_EXT_external_memory_host).
struct host_column {
  detail::unique_memory memory;
  detail::unique_buffer buffer;
  VkDeviceSize offset = 0;  // of the array's first row within the imported pages
  glm::vec4* rows = nullptr;
};

// How big each buffer of a slot must be.
struct slot_sizes {
  std::uint64_t elements[binding_count] = {};
};

output_binding public_binding(detail::output_binding b) {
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
                   detail::cache_file file = {})
      : ctx_(std::move(ctx)), st_(detail::state_of(*ctx_)), vk_(st_.vk), device_(st_.device), out_(output) {
    const device_limits& lim = st_.info.limits;
    local_size_ =
        std::min({preferred_local_size, lim.max_compute_work_group_size[0], lim.max_compute_work_group_invocations});
    // Rows of one binding; a storage buffer's range may start up to one alignment early.
    const std::uint64_t early = out_ != detail::output_binding::texel_buffer ? job_alignment() : 0;
    max_elements_ = std::min<std::uint64_t>(lim.max_texel_buffer_elements,
                                            (lim.max_storage_buffer_range - early) / sizeof(glm::vec4));
    output_type_ = detail::choose_memory_type(st_, VK_MEMORY_PROPERTY_HOST_CACHED_BIT);
    input_type_ = detail::choose_memory_type(st_, VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT);
    create_layouts();
    create_slots();
    open_pipeline_cache(options, std::move(file));
    // Stage where the host-visible memory the kernels would read is not device-local but the
    // device has device-local memory: a discrete GPU without mappable video memory.
    bool device_local_exists = false;
    for (std::uint32_t i = 0; i < st_.memory.memoryTypeCount; ++i) {
      device_local_exists |= (st_.memory.memoryTypes[i].propertyFlags & VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT) != 0;
    }
    const bool input_local =
        (st_.memory.memoryTypes[input_type_].propertyFlags & VK_MEMORY_PROPERTY_DEVICE_LOCAL_BIT) != 0;
    staging_ = options.force_staging || (device_local_exists && !input_local);
    job_cache_->keep = options.reused_jobs;
    job_cache_->keep_bytes = default_budget();
  }

  ~vulkan_evaluator() override {
    abandon_pending();
    // Jobs still running use the pipelines.
    std::lock_guard lock(mutex_);
    for (const auto& weak : jobs_) {
      if (auto job = weak.lock()) job->retire();
    }
    save_pipeline_cache();
  }

  std::string name() const override { return st_.info.name; }

  bool uses_timeline() const noexcept override { return st_.timeline; }
  bool uses_staging() const noexcept override { return staging_; }
  output_binding output() const noexcept override { return public_binding(out_); }

  ticket submit_valid(const batch& b, const eval_options& options) override {
    const detail::prepared_inputs prepared = checked_prepare(b, options);
    return detail::watch_device(st_, [&] { return ticket(make_job(b, prepared, options)); });
  }

 protected:
  std::unique_lock<std::mutex> entry_lock() override { return std::unique_lock(mutex_); }

  void run(const batch& b, const detail::prepared_inputs& prepared, const eval_options& options,
           sample_sink& sink) override {
    if (stats_.device_seconds < 0 && st_.info.limits.timestamps) stats_.device_seconds = 0.0;
    detail::watch_device(st_, [&] {
      try {
        evaluate_runs(b, prepared, options, sink);
      } catch (...) {
        abandon_pending();
        throw;
      }
    });
  }

  // One invocation per curve solves its tridiagonal system (shaders/natural.comp); curves go
  // through slot 0 in groups that fit its buffers.
  std::vector<std::vector<float>> solve_natural(const batch& b, const std::vector<std::size_t>& curves,
                                                const eval_options& options) override {
    return detail::watch_device(st_, [&] { return solve_natural_groups(b, curves, options); });
  }

 private:
  std::vector<std::vector<float>> solve_natural_groups(const batch& b, const std::vector<std::size_t>& curves,
                                                       const eval_options& options) {
    abandon_pending();
    if (stats_.device_seconds < 0 && st_.info.limits.timestamps) stats_.device_seconds = 0.0;
    const std::uint64_t budget = (options.memory_budget ? options.memory_budget : default_budget()) / slots_.size();
    // Per point: the point, its tangent and the scratch; per curve 2 table texels and 2 tangents.
    const std::uint64_t max_points =
        std::max<std::uint64_t>(std::min<std::uint64_t>(budget / (3 * sizeof(glm::vec4)), max_elements_), 2);
    std::vector<std::vector<float>> out(curves.size());
    slot& s = slots_[0];
    std::size_t next = 0;
    while (next < curves.size()) {
      detail::throw_if_cancelled(options);
      std::size_t end = next;
      std::uint64_t points = 0;
      while (end < curves.size() && points + b.curves[curves[end]].point_count() <= max_points) {
        points += b.curves[curves[end]].point_count();
        ++end;
      }
      if (end == next) {
        throw input_error(
            fmt::format("curve {}: its {} points exceed what one natural-spline solve can hold "
                        "({} points); raise the memory budget",
                        curves[next], b.curves[curves[next]].point_count(), max_points));
      }
      slot_sizes sizes;
      sizes.elements[b_curves] = 2 * (end - next);
      sizes.elements[b_params] = 2 * (end - next);
      sizes.elements[b_points] = points;
      sizes.elements[b_position] = points;
      sizes.elements[b_first] = points;
      ensure_capacity(s, sizes);
      auto* table = static_cast<glm::uvec4*>(s.buffers[b_curves].storage.mapped);
      auto* pts = static_cast<glm::vec4*>(s.buffers[b_points].storage.mapped);
      auto* params = static_cast<glm::vec4*>(s.buffers[b_params].storage.mapped);
      std::uint32_t at = 0;
      for (std::size_t k = next; k < end; ++k) {
        const curve& c = b.curves[curves[k]];
        const auto n = static_cast<std::uint32_t>(c.point_count());
        const bool clamped = effective_end(c.type, c.end) == end_condition::tangents;
        const auto lc = static_cast<std::uint32_t>(k - next);
        table[2 * lc] = glm::uvec4(0, at, 0, 2 * lc);
        table[2 * lc + 1] = glm::uvec4(0, 0, n,
                                       (clamped ? detail::flag_start_tangent | detail::flag_end_tangent : 0u) |
                                           (c.closed ? detail::wire::curve_flag_closed : 0u));
        detail::copy_points(c.points.data(), c.components, n, pts + at);
        if (clamped) {
          params[2 * lc] = load(c.end_tangents, c.components, 0);
          params[2 * lc + 1] = load(c.end_tangents, c.components, 1);
        }
        at += n;
      }
      flush_inputs(s);
      const detail::wire::chunk_constants section{0, static_cast<std::uint32_t>(end - next), {0, 0, 0}};
      record_and_submit(s, [&](VkCommandBuffer cmd) {
        vk_.vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE,
                              get_pipeline(detail::shader_id::natural, 1, 0, detail::wire::mode_per_segment));
        vk_.vkCmdPushConstants(cmd, pipeline_layout_.get(), VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(section), &section);
        vk_.vkCmdDispatch(cmd, (section.table_count + local_size_ - 1) / local_size_, 1, 1);
      });
      wait(s);
      read_timestamps(s);
      invalidate_outputs(s, 0);
      const auto* tangents = static_cast<const glm::vec4*>(s.buffers[b_position].storage.mapped);
      at = 0;
      for (std::size_t k = next; k < end; ++k) {
        const curve& c = b.curves[curves[k]];
        std::vector<float>& t = out[k];
        t.resize(c.points.size());
        detail::copy_components(tangents + at, c.components, c.point_count(), t.data());
        at += static_cast<std::uint32_t>(c.point_count());
      }
      next = end;
    }
    return out;
  }

 private:
  static glm::vec4 load(const std::vector<float>& values, std::uint32_t components, std::uint64_t i) {
    glm::vec4 v(0.0f);
    for (std::uint32_t k = 0; k < components; ++k) v[k] = values[i * components + k];
    return v;
  }

  struct run_plan {
    detail::run r;
    detail::chunk_capacity cap;
    slot_sizes sizes;
    std::uint32_t blocks = 1;
  };

  // Every run's chunk capacity, checked against the device before any work is submitted.
  // `direct`: the rows go straight into the caller's arrays, so they take none of the budget.
  std::vector<run_plan> plan_runs(const batch& b, const eval_options& options, bool direct = false) {
    const device_limits& lim = st_.info.limits;
    const std::uint64_t budget = options.memory_budget ? options.memory_budget : default_budget();
    const int d = options.derivatives;
    std::vector<run_plan> plans;
    for (const detail::run& r : detail::split_runs(b)) {
      const std::uint32_t S = r.samples_per_segment;
      if (!r.explicit_samples() && S + 1ull > max_elements_) {
        throw input_error(
            fmt::format("curve {}: samples_per_segment {} exceeds what device '{}' can hold "
                        "in one binding ({} texels)",
                        r.first_curve, S, st_.info.name, max_elements_));
      }
      run_plan p;
      p.r = r;
      p.blocks = r.explicit_samples() ? 1 : (S + block_size(S) - 1) / block_size(S);
      detail::capacity_limits limits;
      limits.budget_bytes = budget / slots_.size();
      limits.max_elements = max_elements_;
      limits.max_entries = std::uint64_t{lim.max_compute_work_group_count[0]} * local_size_ / p.blocks;
      limits.max_chunk_segments = options.max_chunk_segments;
      limits.outputs = !direct;
      p.cap = detail::compute_capacity(r, d, limits);
      if (r.explicit_samples() && r.largest_curve_points > p.cap.points) {
        throw input_error(
            fmt::format("a curve sampled at explicit parameters has {} points, more than device '{}' "
                        "can hold in one binding ({} texels)",
                        r.largest_curve_points, st_.info.name, p.cap.points));
      }
      p.sizes.elements[b_table] = p.cap.entries;
      p.sizes.elements[b_at] = r.explicit_samples() ? p.cap.entries : 1;
      p.sizes.elements[b_curves] = 2 * p.cap.curves;
      p.sizes.elements[b_points] = p.cap.points;
      p.sizes.elements[b_point_data] = p.cap.points;
      p.sizes.elements[b_params] = 4 * p.cap.curves;
      p.sizes.elements[b_position] = p.cap.samples;
      p.sizes.elements[b_first] = d >= 1 ? p.cap.samples : 1;
      p.sizes.elements[b_second] = d >= 2 ? p.cap.samples : 1;
      plans.push_back(p);
    }
    return plans;
  }

  void evaluate_runs(const batch& b, const detail::prepared_inputs& prepared, const eval_options& options,
                     sample_sink& sink) {
    const batch_layout layout(b);
    const int d = options.derivatives;
    // Every run is checked against the device first (plan_runs throws before anything is
    // imported or submitted). Then write into the caller's arrays when it offers them and the
    // device can import them; the guard, declared after the imports, waits for the device
    // before they are released.
    std::vector<run_plan> plans = plan_runs(b, options);
    std::array<host_column, 3> columns;
    const bool direct =
        import_destination(sink.destination(layout.total_samples()), layout.total_samples(), d, columns);
    if (direct) plans = plan_runs(b, options, true);
    struct drain {
      vulkan_evaluator& e;
      ~drain() { e.release_borrowed(); }
    } guard{*this};
    for (const run_plan& plan : plans) {
      const detail::run& r = plan.r;
      const detail::chunk_capacity& cap = plan.cap;
      slot_sizes sizes = plan.sizes;
      if (direct) sizes.elements[b_position] = sizes.elements[b_first] = sizes.elements[b_second] = 1;
      const std::uint32_t blocks = plan.blocks;

      detail::chunk_planner planner(b, layout, r, cap);
      detail::chunk c;
      while (planner.next(c)) {
        detail::throw_if_cancelled(options);
        slot& s = slots_[next_slot_];
        next_slot_ = (next_slot_ + 1) % slots_.size();
        if (s.pending) finish(s, sink);
        ensure_capacity(s, sizes);
        bind_outputs(s, direct ? &columns : nullptr, c, d);
        const detail::kernel_ranges ranges =
            detail::pack_chunk(b, prepared, r, c,
                               {static_cast<glm::uvec4*>(s.buffers[b_table].storage.mapped),
                                static_cast<sample_parameter*>(s.buffers[b_at].storage.mapped),
                                static_cast<glm::uvec4*>(s.buffers[b_curves].storage.mapped),
                                static_cast<glm::vec4*>(s.buffers[b_points].storage.mapped),
                                static_cast<glm::vec4*>(s.buffers[b_point_data].storage.mapped),
                                static_cast<glm::vec4*>(s.buffers[b_params].storage.mapped)},
                               group_size(r, blocks, c));
        flush_inputs(s);
        s.work = c;
        s.derivatives = d;
        s.explicit_rows = r.explicit_samples();
        if (s.explicit_rows) {
          s.row_parameters.resize(c.samples);
          detail::explicit_row_parameters(b, prepared, c, s.row_parameters.data());
        }
        record_and_submit(s, [&](VkCommandBuffer cmd) { record_dispatches(cmd, r, ranges, d, blocks, s.row_base); });
        ++stats_.chunks;
      }
    }
    // Deliver what is still in flight, oldest first.
    std::array<slot*, 2> order{&slots_[0], &slots_[1]};
    std::sort(order.begin(), order.end(), [](slot* x, slot* y) { return x->sequence < y->sequence; });
    for (slot* s : order) {
      if (s->pending) finish(*s, sink);
    }
    stats_.buffer_bytes = buffer_bytes();
  }

  // ---- submitted jobs ----

  // Every chunk's bindings, each at an offset its texel views allow.
  detail::job_plan plan_job(const batch& b, const eval_options& options) {
    const batch_layout layout(b);
    const int d = options.derivatives;
    detail::job_plan plan;
    plan.total_samples = layout.total_samples();
    plan.derivatives = d;
    const VkDeviceSize align = job_alignment();
    for (const run_plan& rp : plan_runs(b, options)) {
      detail::chunk_planner planner(b, layout, rp.r, rp.cap);
      detail::chunk c;
      while (planner.next(c)) {
        detail::job_plan::chunk_layout l;
        l.r = rp.r;
        l.blocks = rp.blocks;
        l.group = group_size(rp.r, rp.blocks, c);
        l.c = c;
        const bool explicit_rows = rp.r.explicit_samples();
        std::uint64_t elements[binding_count] = {};
        elements[b_table] = c.entries;
        elements[b_at] = explicit_rows ? c.entries : 1;
        elements[b_curves] = 2 * c.curves;
        elements[b_points] = c.points;
        elements[b_point_data] = c.points;
        elements[b_params] = c.params;
        elements[b_position] = c.samples;
        elements[b_first] = d >= 1 ? c.samples : 1;
        elements[b_second] = d >= 2 ? c.samples : 1;
        for (std::uint32_t k = 0; k < binding_count; ++k) {
          VkDeviceSize& end = k < first_output ? plan.input_bytes : plan.output_bytes;
          l.elements[k] = std::max<std::uint64_t>(elements[k], 1);
          l.at[k] = (end + align - 1) / align * align;
          end = l.at[k] + l.elements[k] * element_size(k);
        }
        plan.chunks.push_back(std::move(l));
      }
    }
    return plan;
  }

  // The offsets every chunk's bindings start at: a multiple of 16 (one vec4) that texel views,
  // and in the storage-buffer build the output descriptors, allow.
  VkDeviceSize job_alignment() const {
    VkDeviceSize a = std::max<VkDeviceSize>(st_.info.limits.min_texel_buffer_offset_alignment, 16);
    if (out_ != detail::output_binding::texel_buffer) {
      a = std::max<VkDeviceSize>(a, st_.info.limits.min_storage_buffer_offset_alignment);
    }
    return a;
  }

  // Packs every chunk's inputs at its offsets in `inputs`.
  static void pack_job(const batch& b, const detail::prepared_inputs& prepared, detail::job_plan& plan,
                       unsigned char* inputs) {
    for (detail::job_plan::chunk_layout& l : plan.chunks) {
      auto at = [&](std::uint32_t k) { return inputs + l.at[k]; };
      l.ranges = detail::pack_chunk(
          b, prepared, l.r, l.c,
          {reinterpret_cast<glm::uvec4*>(at(b_table)), reinterpret_cast<sample_parameter*>(at(b_at)),
           reinterpret_cast<glm::uvec4*>(at(b_curves)), reinterpret_cast<glm::vec4*>(at(b_points)),
           reinterpret_cast<glm::vec4*>(at(b_point_data)), reinterpret_cast<glm::vec4*>(at(b_params))},
          l.group);
      if (l.r.explicit_samples()) {
        l.rows.resize(l.c.samples);
        detail::explicit_row_parameters(b, prepared, l.c, l.rows.data());
      }
    }
  }

  // Views of every chunk's bindings in the two regions, a descriptor set each, and the
  // dispatches, recorded into `cmd`.
  // Every object is made before the first command is recorded, and handed to the owners only
  // then: a failure leaves `cmd` as it was and the owners empty, so the job can be retried.
  void record_job(VkCommandBuffer cmd, const detail::job_plan& plan, const buffer_region& in, const buffer_region& out,
                  detail::unique_descriptor_pool& pool_owner, std::vector<detail::unique_buffer_view>& view_owners) {
    detail::unique_descriptor_pool pool_made;
    std::vector<detail::unique_buffer_view> views_made;
    std::vector<VkDescriptorSet> sets_made;
    const auto sets = static_cast<std::uint32_t>(plan.chunks.size());
    const VkDescriptorPoolSize pool_sizes[] = {{VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, first_output * sets},
                                               {output_descriptor_type(), (binding_count - first_output) * sets}};
    VkDescriptorPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    pool_info.maxSets = sets;
    pool_info.poolSizeCount = 2;
    pool_info.pPoolSizes = pool_sizes;
    VkDescriptorPool pool = VK_NULL_HANDLE;
    check(vk_.vkCreateDescriptorPool(device_, &pool_info, nullptr, &pool), "vkCreateDescriptorPool");
    pool_made = {vk_, device_, pool};
    views_made.reserve(plan.chunks.size() * binding_count);
    for (const detail::job_plan::chunk_layout& l : plan.chunks) {
      VkDescriptorSetAllocateInfo set_info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
      set_info.descriptorPool = pool;
      set_info.descriptorSetCount = 1;
      const VkDescriptorSetLayout set_layout = set_layout_.get();
      set_info.pSetLayouts = &set_layout;
      VkDescriptorSet set = VK_NULL_HANDLE;
      check(vk_.vkAllocateDescriptorSets(device_, &set_info, &set), "vkAllocateDescriptorSets");
      std::array<binding_descriptor, binding_count> descriptors{};
      std::array<VkWriteDescriptorSet, binding_count> writes{};
      for (std::uint32_t k = 0; k < binding_count; ++k) {
        const buffer_region& region = k < first_output ? in : out;
        const VkDeviceSize offset = region.offset + l.at[k], bytes = l.elements[k] * element_size(k);
        if (uses_view(k)) {
          views_made.push_back(detail::make_view(st_, region.buffer, format_of(k), offset, bytes));
          descriptors[k].view = views_made.back().get();
        } else {
          descriptors[k].range = {region.buffer, offset, bytes};
        }
        writes[k] = descriptor_write(set, k, descriptors[k]);
      }
      vk_.vkUpdateDescriptorSets(device_, binding_count, writes.data(), 0, nullptr);
      sets_made.push_back(set);
      pipelines_for(l.r, l.ranges, plan.derivatives);  // compiled now, not while recording
    }
    for (std::size_t i = 0; i < plan.chunks.size(); ++i) {
      const detail::job_plan::chunk_layout& l = plan.chunks[i];
      vk_.vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_layout_.get(), 0, 1, &sets_made[i], 0,
                                  nullptr);
      record_dispatches(cmd, l.r, l.ranges, plan.derivatives, l.blocks, {});
    }
    pool_owner = std::move(pool_made);
    view_owners = std::move(views_made);
  }

  // Makes the pipelines a chunk's dispatches bind.
  void pipelines_for(const detail::run& r, const detail::kernel_ranges& ranges, int d) {
    const std::uint32_t spec_S = r.explicit_samples() ? 1 : r.samples_per_segment;
    const std::uint32_t mode = r.explicit_samples() ? detail::wire::mode_explicit : detail::wire::mode_per_segment;
    for (std::size_t k = 0; k < detail::kernel_count; ++k) {
      const auto id = static_cast<kernel_id>(k);
      for_each_section(ranges, k, [&](std::uint32_t, std::uint32_t, bool grouped) {
        get_pipeline(shader_for(id), spec_S, d, mode, variant_of(id, ranges, grouped));
      });
    }
  }

  // Segments a group record of chunk c covers: one work group's, where each invocation takes
  // one whole segment and the chunk is large enough; 0 (no records) otherwise. The records'
  // dispatch costs about 20 us on lavapipe and saves about 2 ns a segment, so smaller chunks
  // (a small job's) keep one dispatch of entries.
  std::uint32_t group_size(const detail::run& r, std::uint32_t blocks, const detail::chunk& c) const {
    return !r.explicit_samples() && blocks == 1 && c.entries >= min_grouped_chunk ? local_size_ : 0;
  }

  recorded_job prepare_record_valid(const batch& b, const eval_options& options) override {
    const detail::prepared_inputs prepared = checked_prepare(b, options);
    auto s = std::make_unique<recorded_job::state>();
    s->plan = plan_job(b, options);
    s->inputs.assign(s->plan.input_bytes, 0);
    pack_job(b, prepared, s->plan, s->inputs.data());
    s->alignment = job_alignment();
    s->output_usage = output_usage();
    s->ctx = ctx_;
    s->record = [this, alive = std::weak_ptr<char>(alive_)](recorded_job::state& st, VkCommandBuffer cmd,
                                                            buffer_region in, buffer_region out) {
      if (alive.expired()) throw input_error("recorded_job::record: the engine that prepared the job is destroyed");
      std::lock_guard relock(mutex_);
      detail::watch_device(st_, [&] { record_job(cmd, st.plan, in, out, st.descriptor_pool, st.views); });
    };
    return recorded_job(std::move(s));
  }

  std::shared_ptr<detail::gpu_job> make_job(const batch& b, const detail::prepared_inputs& prepared,
                                            const eval_options& options) {
    auto job = std::make_shared<detail::gpu_job>();
    job->ctx = ctx_;
    job->st = &st_;
    job->plan = plan_job(b, options);
    detail::job_plan& plan = job->plan;
    const VkDeviceSize in_bytes = plan.input_bytes, out_bytes = plan.output_bytes;
    const std::uint64_t budget = options.memory_budget ? options.memory_budget : default_budget();
    const std::uint64_t need = (in_bytes + out_bytes) * (staging_ ? 2 : 1);
    if (need > budget) {
      throw input_error(
          fmt::format("submit: the job needs {} bytes of buffers, more than the memory budget of {} bytes; "
                      "evaluate() streams a job of any size",
                      need, budget));
    }

    job->cache = job_cache_;
    job->res = job_cache_->take(in_bytes, out_bytes);
    if (job->res) {
      // A finished job's: its command buffer is recorded again, its fence unsignalled.
      check(vk_.vkResetCommandPool(device_, job->res->command_pool.get(), 0), "vkResetCommandPool");
      if (job->res->fence) {
        const VkFence f = job->res->fence.get();
        check(vk_.vkResetFences(device_, 1, &f), "vkResetFences");
      }
    } else {
      job->res = make_job_resources(in_bytes, out_bytes);
    }
    detail::job_resources& res = *job->res;
    const VkBuffer kernel_in = (staging_ ? res.device_inputs : res.host_inputs).buffer.get();
    const VkBuffer kernel_out = (staging_ ? res.device_outputs : res.host_outputs).buffer.get();
    pack_job(b, prepared, plan, static_cast<unsigned char*>(res.host_inputs.mapped));
    detail::flush(st_, res.host_inputs);

    const VkCommandBuffer cmd = res.commands;
    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    check(vk_.vkBeginCommandBuffer(cmd, &begin), "vkBeginCommandBuffer");
    if (staging_) {
      const VkBufferCopy whole{0, 0, in_bytes};
      vk_.vkCmdCopyBuffer(cmd, res.host_inputs.buffer.get(), kernel_in, 1, &whole);
      memory_barrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                     VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_READ_BIT);
    }
    record_job(cmd, plan, {kernel_in, 0, in_bytes}, {kernel_out, 0, out_bytes}, job->descriptor_pool, job->views);
    if (staging_) {
      memory_barrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                     VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT);
      const VkBufferCopy whole{0, 0, out_bytes};
      vk_.vkCmdCopyBuffer(cmd, kernel_out, res.host_outputs.buffer.get(), 1, &whole);
      memory_barrier(cmd, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_HOST_BIT,
                     VK_ACCESS_HOST_READ_BIT);
    } else {
      memory_barrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT, VK_PIPELINE_STAGE_HOST_BIT,
                     VK_ACCESS_HOST_READ_BIT);
    }
    check(vk_.vkEndCommandBuffer(cmd), "vkEndCommandBuffer");

    VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    submit.commandBufferCount = 1;
    submit.pCommandBuffers = &cmd;
    VkTimelineSemaphoreSubmitInfo timeline_info{VK_STRUCTURE_TYPE_TIMELINE_SEMAPHORE_SUBMIT_INFO};
    const VkSemaphore semaphore = res.semaphore.get();
    const VkFence fence = res.fence.get();
    const std::uint64_t signal = res.value + 1;
    if (semaphore) {
      timeline_info.signalSemaphoreValueCount = 1;
      timeline_info.pSignalSemaphoreValues = &signal;
      submit.pNext = &timeline_info;
      submit.signalSemaphoreCount = 1;
      submit.pSignalSemaphores = &semaphore;
    }
    check(detail::queue_submit(st_, 1, &submit, fence), "vkQueueSubmit");
    res.value = signal;  // what this job's wait waits for
    job->submitted = true;
    jobs_.erase(std::remove_if(jobs_.begin(), jobs_.end(), [](const auto& w) { return w.expired(); }), jobs_.end());
    jobs_.push_back(job);
    return job;
  }

  // A new set of job resources: buffers of exactly `in` and `out` bytes (and their device-local
  // twins when staging), a transient command pool with one command buffer, and a timeline
  // semaphore or, without timelines, a fence.
  std::unique_ptr<detail::job_resources> make_job_resources(VkDeviceSize in, VkDeviceSize out) {
    auto r = std::make_unique<detail::job_resources>();
    const VkBufferUsageFlags in_use =
        staging_ ? VK_BUFFER_USAGE_TRANSFER_SRC_BIT : VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT;
    const VkBufferUsageFlags out_use = staging_ ? VkBufferUsageFlags{VK_BUFFER_USAGE_TRANSFER_DST_BIT} : output_usage();
    r->host_inputs = detail::make_mapped_buffer(st_, in, in_use, input_type_);
    r->host_outputs = detail::make_mapped_buffer(st_, out, out_use, output_type_);
    if (staging_) {
      r->device_inputs = detail::make_device_buffer(
          st_, in, VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT);
      r->device_outputs = detail::make_device_buffer(st_, out, output_usage() | VK_BUFFER_USAGE_TRANSFER_SRC_BIT);
    }
    VkCommandPoolCreateInfo cmd_info{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    cmd_info.flags = VK_COMMAND_POOL_CREATE_TRANSIENT_BIT;
    cmd_info.queueFamilyIndex = st_.queue_family;
    VkCommandPool cmd_pool = VK_NULL_HANDLE;
    check(vk_.vkCreateCommandPool(device_, &cmd_info, nullptr, &cmd_pool), "vkCreateCommandPool");
    r->command_pool = {vk_, device_, cmd_pool};
    VkCommandBufferAllocateInfo cb_info{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    cb_info.commandPool = cmd_pool;
    cb_info.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    cb_info.commandBufferCount = 1;
    check(vk_.vkAllocateCommandBuffers(device_, &cb_info, &r->commands), "vkAllocateCommandBuffers");
    if (st_.timeline) {
      VkSemaphoreTypeCreateInfo type{VK_STRUCTURE_TYPE_SEMAPHORE_TYPE_CREATE_INFO};
      type.semaphoreType = VK_SEMAPHORE_TYPE_TIMELINE;
      VkSemaphoreCreateInfo info{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
      info.pNext = &type;
      VkSemaphore semaphore = VK_NULL_HANDLE;
      check(vk_.vkCreateSemaphore(device_, &info, nullptr, &semaphore), "vkCreateSemaphore");
      r->semaphore = {vk_, device_, semaphore};
    } else {
      VkFenceCreateInfo info{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
      VkFence fence = VK_NULL_HANDLE;
      check(vk_.vkCreateFence(device_, &info, nullptr, &fence), "vkCreateFence");
      r->fence = {vk_, device_, fence};
    }
    return r;
  }

  void memory_barrier(VkCommandBuffer cmd, VkPipelineStageFlags src_stage, VkAccessFlags src,
                      VkPipelineStageFlags dst_stage, VkAccessFlags dst) {
    VkMemoryBarrier barrier{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    barrier.srcAccessMask = src;
    barrier.dstAccessMask = dst;
    vk_.vkCmdPipelineBarrier(cmd, src_stage, dst_stage, 0, 1, &barrier, 0, nullptr, 0, nullptr);
  }

  // Up to two dispatches per kernel present in the chunk, its entries and its group records;
  // their writes are disjoint.
  void record_dispatches(VkCommandBuffer cmd, const detail::run& r, const detail::kernel_ranges& ranges, int d,
                         std::uint32_t blocks, const std::array<std::uint32_t, 3>& row_base) {
    const std::uint32_t spec_S = r.explicit_samples() ? 1 : r.samples_per_segment;
    const std::uint32_t mode = r.explicit_samples() ? detail::wire::mode_explicit : detail::wire::mode_per_segment;
    for (std::size_t k = 0; k < detail::kernel_count; ++k) {
      const auto id = static_cast<kernel_id>(k);
      for_each_section(ranges, k, [&](std::uint32_t begin, std::uint32_t count, bool grouped) {
        const detail::wire::chunk_constants section{begin, count, {row_base[0], row_base[1], row_base[2]}};
        vk_.vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE,
                              get_pipeline(shader_for(id), spec_S, d, mode, variant_of(id, ranges, grouped)));
        vk_.vkCmdPushConstants(cmd, pipeline_layout_.get(), VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(section), &section);
        // A work group per record, or enough for every entry's blocks.
        const std::uint64_t invocations = std::uint64_t{count} * blocks;
        vk_.vkCmdDispatch(
            cmd, grouped ? count : static_cast<std::uint32_t>((invocations + local_size_ - 1) / local_size_), 1, 1);
      });
    }
  }

  std::uint64_t buffer_bytes() const {
    std::uint64_t total = 0;
    for (const slot& s : slots_) {
      for (std::uint32_t b = 0; b < binding_count; ++b) total += s.buffers[b].capacity * element_size(b);
    }
    return total;
  }

  std::uint64_t default_budget() const {
    const std::uint64_t heap = st_.memory.memoryHeaps[st_.memory.memoryTypes[output_type_].heapIndex].size;
    return std::clamp<std::uint64_t>(heap / 8, 8ull << 20, 256ull << 20);
  }

  // ---- results written in place ----

  // Imports the caller's arrays as device memory; false (and nothing imported) when the device
  // cannot, the arrays are not all there, their alignment does not allow texel views, or no
  // coherent memory type can import them.
  bool import_destination(const sample_destination& dest, std::uint64_t rows, int derivatives,
                          std::array<host_column, 3>& out) {
    glm::vec4* arrays[3] = {dest.position, dest.derivative, dest.second};
    if (!st_.host_import || !dest.position || rows == 0) return false;
    const bool views = out_ == detail::output_binding::texel_buffer;
    if (views && 16 % st_.info.limits.min_texel_buffer_offset_alignment != 0) return false;
    for (int k = 0; k <= derivatives; ++k) {
      if (!arrays[k]) return false;
    }
    const VkDeviceSize align = st_.import_alignment;
    for (int k = 0; k <= derivatives; ++k) {
      const auto address = reinterpret_cast<std::uintptr_t>(arrays[k]);
      const std::uintptr_t page = address / align * align;
      const VkDeviceSize offset = address - page;
      if (offset % (views ? st_.info.limits.min_texel_buffer_offset_alignment : 16) != 0) return false;
      const VkDeviceSize size = (offset + rows * sizeof(glm::vec4) + align - 1) / align * align;
      VkMemoryHostPointerPropertiesEXT props{VK_STRUCTURE_TYPE_MEMORY_HOST_POINTER_PROPERTIES_EXT};
      if (vk_.vkGetMemoryHostPointerPropertiesEXT(device_, VK_EXTERNAL_MEMORY_HANDLE_TYPE_HOST_ALLOCATION_BIT_EXT,
                                                  reinterpret_cast<void*>(page), &props) != VK_SUCCESS) {
        return false;
      }
      VkExternalMemoryBufferCreateInfo external{VK_STRUCTURE_TYPE_EXTERNAL_MEMORY_BUFFER_CREATE_INFO};
      external.handleTypes = VK_EXTERNAL_MEMORY_HANDLE_TYPE_HOST_ALLOCATION_BIT_EXT;
      VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
      info.pNext = &external;
      info.size = size;
      info.usage = output_usage();
      VkBuffer buffer = VK_NULL_HANDLE;
      check(vk_.vkCreateBuffer(device_, &info, nullptr, &buffer), "vkCreateBuffer");
      out[k].buffer = {vk_, device_, buffer};
      VkMemoryRequirements req{};
      vk_.vkGetBufferMemoryRequirements(device_, buffer, &req);
      const std::uint32_t types = props.memoryTypeBits & req.memoryTypeBits;
      // Only a coherent type: imported memory is not mapped through Vulkan, so it could not be
      // invalidated (VkMappedMemoryRange needs mapped memory). Without one, rows are copied.
      int type = -1;
      for (std::uint32_t i = 0; i < st_.memory.memoryTypeCount && type < 0; ++i) {
        if ((types & (1u << i)) && (st_.memory.memoryTypes[i].propertyFlags & VK_MEMORY_PROPERTY_HOST_COHERENT_BIT)) {
          type = static_cast<int>(i);
        }
      }
      if (type < 0 || req.size > size) {
        for (auto& c : out) c = {};
        return false;
      }
      VkImportMemoryHostPointerInfoEXT import{VK_STRUCTURE_TYPE_IMPORT_MEMORY_HOST_POINTER_INFO_EXT};
      import.handleType = VK_EXTERNAL_MEMORY_HANDLE_TYPE_HOST_ALLOCATION_BIT_EXT;
      import.pHostPointer = reinterpret_cast<void*>(page);
      VkMemoryAllocateInfo alloc{VK_STRUCTURE_TYPE_MEMORY_ALLOCATE_INFO};
      alloc.pNext = &import;
      alloc.allocationSize = size;
      alloc.memoryTypeIndex = static_cast<std::uint32_t>(type);
      VkDeviceMemory memory = VK_NULL_HANDLE;
      if (vk_.vkAllocateMemory(device_, &alloc, nullptr, &memory) != VK_SUCCESS) {
        for (auto& c : out) c = {};
        return false;
      }
      out[k].memory = {vk_, device_, memory};
      check(vk_.vkBindBufferMemory(device_, buffer, memory, 0), "vkBindBufferMemory");
      out[k].offset = offset;
      out[k].rows = arrays[k];
    }
    return true;
  }

  // Points the slot's output bindings at the caller's rows of chunk c, or back at its own
  // buffers. The slot is idle.
  void bind_outputs(slot& s, const std::array<host_column, 3>* columns, const detail::chunk& c, int derivatives) {
    if (!columns && !s.outputs_borrowed) return;
    std::array<binding_descriptor, 3> descriptors{};
    s.row_base = {};
    for (std::uint32_t k = 0; k < 3; ++k) {
      s.borrowed[k].reset();
      s.direct[k] = nullptr;
      const std::uint32_t b = b_position + k;
      if (columns && static_cast<int>(k) <= derivatives) {
        const host_column& col = (*columns)[k];
        const VkDeviceSize offset = col.offset + c.first_row * sizeof(glm::vec4);
        if (uses_view(b)) {
          s.borrowed[k] = detail::make_view(st_, col.buffer.get(), VK_FORMAT_R32G32B32A32_SFLOAT, offset,
                                            c.samples * sizeof(glm::vec4));
          descriptors[k].view = s.borrowed[k].get();
        } else {
          // A storage buffer's offset is rounded down to the device's alignment; the kernels
          // skip the rows before the chunk's first (the offsets within the pages are multiples
          // of 16).
          const VkDeviceSize align = job_alignment();
          const VkDeviceSize start = offset / align * align;
          s.row_base[k] = static_cast<std::uint32_t>((offset - start) / sizeof(glm::vec4));
          descriptors[k].range = {col.buffer.get(), start, offset - start + c.samples * sizeof(glm::vec4)};
        }
        s.direct[k] = col.rows + c.first_row;
      } else {
        descriptors[k] = own_descriptor(s, b);
      }
    }
    std::array<VkWriteDescriptorSet, 3> writes{};
    for (std::uint32_t k = 0; k < 3; ++k) writes[k] = descriptor_write(s.set, b_position + k, descriptors[k]);
    vk_.vkUpdateDescriptorSets(device_, 3, writes.data(), 0, nullptr);
    s.outputs_borrowed = columns != nullptr;
  }

  // After an evaluation (or its failure): nothing may still write into the caller's memory, and
  // no view may outlive the imports.
  void release_borrowed() noexcept {
    abandon_pending();
    for (slot& s : slots_) {
      if (!s.outputs_borrowed) continue;
      try {
        bind_outputs(s, nullptr, {}, 0);
      } catch (...) {
        s.descriptors_stale = true;  // the views go below; the next use rewrites the bindings
      }
      for (auto& v : s.borrowed) v.reset();
      s.outputs_borrowed = false;
    }
  }

  // ---- set-up ----

  // Inputs are uniform texel buffers; outputs storage texel buffers or storage buffers, by build.
  VkDescriptorType output_descriptor_type() const {
    return out_ == detail::output_binding::texel_buffer ? VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER
                                                        : VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
  }
  VkDescriptorType descriptor_type(std::uint32_t b) const {
    return b < first_output ? VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER : output_descriptor_type();
  }
  VkBufferUsageFlags output_usage() const {
    return out_ == detail::output_binding::texel_buffer ? VK_BUFFER_USAGE_STORAGE_TEXEL_BUFFER_BIT
                                                        : VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
  }
  bool uses_view(std::uint32_t b) const { return b < first_output || out_ == detail::output_binding::texel_buffer; }

  // One binding's descriptor: a texel view, or a range of a storage buffer.
  struct binding_descriptor {
    VkBufferView view = VK_NULL_HANDLE;
    VkDescriptorBufferInfo range{};
  };

  // The write of `d` into binding `b` of `set`; `d` must outlive the update.
  VkWriteDescriptorSet descriptor_write(VkDescriptorSet set, std::uint32_t b, const binding_descriptor& d) const {
    VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    w.dstSet = set;
    w.dstBinding = b;
    w.descriptorCount = 1;
    w.descriptorType = descriptor_type(b);
    if (uses_view(b)) {
      w.pTexelBufferView = &d.view;
    } else {
      w.pBufferInfo = &d.range;
    }
    return w;
  }

  // The descriptor of the slot's own buffer for binding `b`.
  binding_descriptor own_descriptor(const slot& s, std::uint32_t b) const {
    const gpu_buffer& buf = s.buffers[b];
    binding_descriptor d;
    if (uses_view(b)) {
      d.view = buf.view.get();
    } else {
      d.range = {buf.storage.buffer.get(), 0, buf.capacity * element_size(b)};
    }
    return d;
  }

  void create_layouts() {
    std::array<VkDescriptorSetLayoutBinding, binding_count> bindings{};
    for (std::uint32_t i = 0; i < binding_count; ++i) {
      bindings[i].binding = i;
      bindings[i].descriptorType = descriptor_type(i);
      bindings[i].descriptorCount = 1;
      bindings[i].stageFlags = VK_SHADER_STAGE_COMPUTE_BIT;
    }
    VkDescriptorSetLayoutCreateInfo set_info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
    set_info.bindingCount = binding_count;
    set_info.pBindings = bindings.data();
    VkDescriptorSetLayout set_layout = VK_NULL_HANDLE;
    check(vk_.vkCreateDescriptorSetLayout(device_, &set_info, nullptr, &set_layout), "vkCreateDescriptorSetLayout");
    set_layout_ = {vk_, device_, set_layout};

    VkPushConstantRange push{VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(detail::wire::chunk_constants)};
    VkPipelineLayoutCreateInfo layout_info{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
    layout_info.setLayoutCount = 1;
    layout_info.pSetLayouts = &set_layout;
    layout_info.pushConstantRangeCount = 1;
    layout_info.pPushConstantRanges = &push;
    VkPipelineLayout pipeline_layout = VK_NULL_HANDLE;
    check(vk_.vkCreatePipelineLayout(device_, &layout_info, nullptr, &pipeline_layout), "vkCreatePipelineLayout");
    pipeline_layout_ = {vk_, device_, pipeline_layout};
  }

  void create_slots() {
    const VkDescriptorPoolSize sizes[] = {
        {VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, first_output * static_cast<std::uint32_t>(slots_.size())},
        {output_descriptor_type(), (binding_count - first_output) * static_cast<std::uint32_t>(slots_.size())}};
    VkDescriptorPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    pool_info.maxSets = static_cast<std::uint32_t>(slots_.size());
    pool_info.poolSizeCount = 2;
    pool_info.pPoolSizes = sizes;
    VkDescriptorPool pool = VK_NULL_HANDLE;
    check(vk_.vkCreateDescriptorPool(device_, &pool_info, nullptr, &pool), "vkCreateDescriptorPool");
    descriptor_pool_ = {vk_, device_, pool};

    VkCommandPoolCreateInfo cmd_info{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    cmd_info.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    cmd_info.queueFamilyIndex = st_.queue_family;
    VkCommandPool cmd_pool = VK_NULL_HANDLE;
    check(vk_.vkCreateCommandPool(device_, &cmd_info, nullptr, &cmd_pool), "vkCreateCommandPool");
    command_pool_ = {vk_, device_, cmd_pool};

    for (slot& s : slots_) {
      VkDescriptorSetAllocateInfo set_info{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
      set_info.descriptorPool = pool;
      set_info.descriptorSetCount = 1;
      const VkDescriptorSetLayout layout = set_layout_.get();
      set_info.pSetLayouts = &layout;
      check(vk_.vkAllocateDescriptorSets(device_, &set_info, &s.set), "vkAllocateDescriptorSets");

      VkCommandBufferAllocateInfo cb_info{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
      cb_info.commandPool = cmd_pool;
      cb_info.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
      cb_info.commandBufferCount = 1;
      check(vk_.vkAllocateCommandBuffers(device_, &cb_info, &s.commands), "vkAllocateCommandBuffers");

      VkFenceCreateInfo fence_info{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
      VkFence fence = VK_NULL_HANDLE;
      check(vk_.vkCreateFence(device_, &fence_info, nullptr, &fence), "vkCreateFence");
      s.fence = {vk_, device_, fence};

      if (st_.info.limits.timestamps) {
        VkQueryPoolCreateInfo q_info{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
        q_info.queryType = VK_QUERY_TYPE_TIMESTAMP;
        q_info.queryCount = 2;
        VkQueryPool queries = VK_NULL_HANDLE;
        check(vk_.vkCreateQueryPool(device_, &q_info, nullptr, &queries), "vkCreateQueryPool");
        s.timestamps = {vk_, device_, queries};
      }
    }
  }

  VkShaderModule get_module(detail::shader_id id) {
    auto& module = modules_[static_cast<std::size_t>(id)];
    if (!module) module = detail::make_shader_module(st_, detail::shader_code(id, out_));
    return module.get();
  }

  VkPipeline get_pipeline(detail::shader_id shader, std::uint32_t S, int derivatives, std::uint32_t mode,
                          std::uint32_t variant = 0) {
    const auto key = std::make_tuple(shader, S, derivatives, mode, variant);
    if (auto it = pipelines_.find(key); it != pipelines_.end()) return it->second.get();

    // The constants of shaders/common/wire.h, the last ones the bits of k / S for k < min(S, 16),
    // divided here, correctly rounded, which the kernels take where S <= 16 so that every device
    // samples at the CPU reference's parameters. Constant i is values[i].
    namespace wire = detail::wire;
    constexpr std::uint32_t count = wire::curve_constants;
    std::uint32_t values[count] = {};
    values[wire::constant_local_size] = local_size_;
    values[wire::constant_s] = S;
    values[wire::constant_b] = block_size(S);
    values[wire::constant_derivatives] = static_cast<std::uint32_t>(derivatives);
    values[wire::constant_mode] = mode;
    values[wire::constant_variant] = variant;
    for (std::uint32_t k = 0; k < max_block && k < S; ++k) {
      values[wire::constant_u_bits + k] = std::bit_cast<std::uint32_t>(static_cast<float>(k) / static_cast<float>(S));
    }
    return pipelines_
        .emplace(key,
                 detail::make_compute_pipeline(st_, get_module(shader), pipeline_layout_.get(), values, cache_.get()))
        .first->second.get();
  }

  // ---- the pipeline cache ----

  void warn(const std::string& message) const {
    if (warning_) warning_(message);
  }
  // For the destructor's path: an exception from the caller's callback (or from formatting the
  // message) is dropped, since nothing may leave a noexcept function.
  template <typename... Args>
  void warn_noexcept(fmt::format_string<Args...> format, Args&&... args) const noexcept {
    try {
      warn(fmt::format(format, std::forward<Args>(args)...));
    } catch (...) {
    }
  }

  void open_pipeline_cache(const gpu_options& options, detail::cache_file file) {
    cache_path_ = options.pipeline_cache;
    warning_ = options.warning;
    if (!file.why.empty()) warn(fmt::format("pipeline cache '{}' ignored: {}", cache_path_, file.why));
    file_tuning_ = file.tuning;
    const std::vector<char>& data = file.data;
    VkPipelineCacheCreateInfo info{VK_STRUCTURE_TYPE_PIPELINE_CACHE_CREATE_INFO};
    info.initialDataSize = data.size();
    info.pInitialData = data.empty() ? nullptr : data.data();
    VkPipelineCache cache = VK_NULL_HANDLE;
    check(vk_.vkCreatePipelineCache(device_, &info, nullptr, &cache), "vkCreatePipelineCache");
    cache_ = {vk_, device_, cache};
  }

  // Writes the cache file through a temporary renamed onto it; a failure is only a warning.
  void save_pipeline_cache() noexcept {
    if (cache_path_.empty() || !cache_ || st_.lost.load()) return;
    try {
      std::size_t size = 0;
      check(vk_.vkGetPipelineCacheData(device_, cache_.get(), &size, nullptr), "vkGetPipelineCacheData");
      std::vector<char> data(size);
      check(vk_.vkGetPipelineCacheData(device_, cache_.get(), &size, data.data()), "vkGetPipelineCacheData");
      data.resize(size);
      std::uint32_t tuning = file_tuning_;
      {
        std::lock_guard lock(st_.tuning_mutex);
        if (st_.measured_output) tuning = st_.measured_output;
      }
      const std::vector<char> file = detail::wrap_pipeline_cache(detail::identity_of(st_), data, tuning);
      // Only a cache (or nothing, or an empty file) is replaced: never the job, an output or a
      // device that the path names by mistake. A link is followed to the file it names.
      std::string why;
      const std::string target = detail::cache_write_target(cache_path_, why);
      if (target.empty()) {
        warn_noexcept("pipeline cache '{}' not written: {}", cache_path_, why);
        return;
      }
      detail::replacement_file out(target, "pipeline cache");
      out.write(file.data(), file.size());
      out.commit();
    } catch (const detail::replace_error& e) {
      warn_noexcept("pipeline cache '{}' not written: {}", cache_path_, e.reason());
    } catch (const std::exception& e) {
      warn_noexcept("pipeline cache '{}' not written: {}", cache_path_, e.what());
    } catch (...) {
      warn_noexcept("pipeline cache '{}' not written", cache_path_);
    }
  }

  // ---- buffers ----

  static VkFormat format_of(std::uint32_t b) {
    switch (b) {
      case b_table:
      case b_curves:
        return VK_FORMAT_R32G32B32A32_UINT;
      case b_at:
        return VK_FORMAT_R32G32_UINT;
      default:
        return VK_FORMAT_R32G32B32A32_SFLOAT;
    }
  }
  static std::uint64_t element_size(std::uint32_t b) { return b == b_at ? 8 : 16; }

  gpu_buffer make_buffer(std::uint32_t b, std::uint64_t elements) {
    const bool output = b >= first_output;
    gpu_buffer out;
    out.storage = detail::make_mapped_buffer(
        st_, elements * element_size(b),
        output ? output_usage() : VkBufferUsageFlags{VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT},
        output ? output_type_ : input_type_);
    if (uses_view(b)) {
      out.view = detail::make_view(st_, out.storage.buffer.get(), format_of(b), 0, elements * element_size(b));
    }
    out.capacity = elements;
    return out;
  }

  // Grows the slot's buffers to `sizes`; every binding keeps at least one element so that its
  // descriptor stays valid. The slot must be idle.
  void ensure_capacity(slot& s, const slot_sizes& sizes) {
    bool changed = false;
    for (std::uint32_t b = 0; b < binding_count; ++b) {
      gpu_buffer& buf = s.buffers[b];
      const std::uint64_t need = std::max<std::uint64_t>(sizes.elements[b], 1);
      if (buf.capacity >= need) continue;
      buf = {};  // free the old one first: the budget is for the new one
      buf = make_buffer(b, need);
      changed = true;
    }
    if (!changed && !s.descriptors_stale) return;
    s.descriptors_stale = false;
    std::array<binding_descriptor, binding_count> descriptors{};
    std::array<VkWriteDescriptorSet, binding_count> writes{};
    for (std::uint32_t i = 0; i < binding_count; ++i) {
      descriptors[i] = own_descriptor(s, i);
      writes[i] = descriptor_write(s.set, i, descriptors[i]);
    }
    vk_.vkUpdateDescriptorSets(device_, binding_count, writes.data(), 0, nullptr);
  }

  void flush_inputs(slot& s) {
    std::array<VkMappedMemoryRange, first_output> ranges{};
    std::uint32_t count = 0;
    for (std::uint32_t b = 0; b < first_output; ++b) {
      if (s.buffers[b].storage.coherent) continue;
      ranges[count++] = {VK_STRUCTURE_TYPE_MAPPED_MEMORY_RANGE, nullptr, s.buffers[b].storage.memory.get(), 0,
                         VK_WHOLE_SIZE};
    }
    if (count) check(vk_.vkFlushMappedMemoryRanges(device_, count, ranges.data()), "vkFlushMappedMemoryRanges");
  }

  void invalidate_outputs(slot& s, int derivatives) {
    std::array<VkMappedMemoryRange, binding_count - first_output> ranges{};
    std::uint32_t count = 0;
    for (std::uint32_t b = first_output; b <= first_output + static_cast<std::uint32_t>(derivatives); ++b) {
      if (s.buffers[b].storage.coherent) continue;
      ranges[count++] = {VK_STRUCTURE_TYPE_MAPPED_MEMORY_RANGE, nullptr, s.buffers[b].storage.memory.get(), 0,
                         VK_WHOLE_SIZE};
    }
    if (count) {
      check(vk_.vkInvalidateMappedMemoryRanges(device_, count, ranges.data()), "vkInvalidateMappedMemoryRanges");
    }
  }

  // ---- submission ----

  template <typename Record>
  void record_and_submit(slot& s, Record&& record) {
    const VkCommandBuffer cmd = s.commands;
    check(vk_.vkResetCommandBuffer(cmd, 0), "vkResetCommandBuffer");
    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    begin.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
    check(vk_.vkBeginCommandBuffer(cmd, &begin), "vkBeginCommandBuffer");
    if (s.timestamps) {
      vk_.vkCmdResetQueryPool(cmd, s.timestamps.get(), 0, 2);
      vk_.vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, s.timestamps.get(), 0);
    }
    vk_.vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_layout_.get(), 0, 1, &s.set, 0, nullptr);
    record(cmd);
    if (s.timestamps) {
      vk_.vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, s.timestamps.get(), 1);
    }
    // The host reads the results once the fence signals: order the shaders' texel writes
    // before host reads. (Write-after-read on the inputs needs nothing: the host rewrites them
    // only after waiting for this submission's fence.)
    VkMemoryBarrier barrier{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    barrier.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
    barrier.dstAccessMask = VK_ACCESS_HOST_READ_BIT;
    vk_.vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_HOST_BIT, 0, 1, &barrier, 0,
                             nullptr, 0, nullptr);
    check(vk_.vkEndCommandBuffer(cmd), "vkEndCommandBuffer");

    VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    submit.commandBufferCount = 1;
    submit.pCommandBuffers = &cmd;
    check(detail::queue_submit(st_, 1, &submit, s.fence.get()), "vkQueueSubmit");
    s.pending = true;
    s.sequence = ++sequence_;
  }

  void wait(slot& s) {
    const VkFence fence = s.fence.get();
    s.pending = false;
    check(vk_.vkWaitForFences(device_, 1, &fence, VK_TRUE, UINT64_MAX), "vkWaitForFences");
    check(vk_.vkResetFences(device_, 1, &fence), "vkResetFences");
  }

  void read_timestamps(slot& s) {
    if (!s.timestamps) return;
    std::uint64_t ticks[2] = {};
    check(vk_.vkGetQueryPoolResults(device_, s.timestamps.get(), 0, 2, sizeof(ticks), ticks, sizeof(ticks[0]),
                                    VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT),
          "vkGetQueryPoolResults");
    stats_.device_seconds += detail::timestamp_seconds(st_.info.limits, ticks[0], ticks[1]);
  }

  void finish(slot& s, sample_sink& sink) {
    wait(s);
    read_timestamps(s);
    if (!s.outputs_borrowed) invalidate_outputs(s, s.derivatives);  // imports are coherent
    auto column = [&](std::uint32_t b, int order) -> const glm::vec4* {
      if (s.derivatives < order) return nullptr;
      if (s.outputs_borrowed) return s.direct[b - b_position];
      return static_cast<const glm::vec4*>(s.buffers[b].storage.mapped);
    };
    sink.consume(s.work.first_row, s.work.samples,
                 {column(b_position, 0), column(b_first, 1), column(b_second, 2),
                  s.explicit_rows ? s.row_parameters.data() : nullptr});
  }

  // Waits for whatever is in flight and drops its results (after an error).
  // Waits for what is in flight (nothing is, on a lost device: its fences may never signal).
  void abandon_pending() noexcept {
    for (slot& s : slots_) {
      if (!s.pending) continue;
      if (st_.lost.load()) {
        s.pending = false;
        continue;
      }
      const VkFence fence = s.fence.get();
      vk_.vkWaitForFences(device_, 1, &fence, VK_TRUE, UINT64_MAX);
      vk_.vkResetFences(device_, 1, &fence);
      s.pending = false;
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
  std::array<detail::unique_shader_module, detail::shader_count> modules_;
  std::map<std::tuple<detail::shader_id, std::uint32_t, int, std::uint32_t, std::uint32_t>, detail::unique_pipeline>
      pipelines_;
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
  // Expires with the engine: a job prepared for record mode refuses to record after that.
  std::shared_ptr<char> alive_ = std::make_shared<char>();
};

// The kernel time of a uniform Catmull-Rom job (S = 8, 3-D, 64 curves of 1024 segments: half a
// million rows) on an engine of each output path the device can run, best of three warm runs
// each, the paths taking turns (a shared machine's speed drifts); the fastest path.
detail::output_binding measure_output(const std::shared_ptr<context>& ctx) {
  batch b;
  for (std::uint32_t c = 0; c < 64; ++c) {
    curve cv;
    cv.samples_per_segment = 8;
    cv.points.resize(3 * 1025);
    for (std::size_t i = 0; i < cv.points.size(); ++i) {
      cv.points[i] = static_cast<float>((i * 2654435761u + c) % 1000) * 0.01f;
    }
    b.curves.push_back(std::move(cv));
  }
  std::vector<detail::output_binding> paths = {detail::output_binding::texel_buffer,
                                               detail::output_binding::storage_buffer};
  if (detail::state_of(*ctx).int64) paths.push_back(detail::output_binding::storage_buffer_64);
  std::vector<double> best(paths.size(), 1e300);
  const std::uint64_t rows = batch_layout(b).total_samples();
  samples out;
  std::vector<std::unique_ptr<vulkan_evaluator>> engines;
  for (const detail::output_binding p : paths)
    engines.push_back(std::make_unique<vulkan_evaluator>(ctx, gpu_options{}, p));
  for (int rep = 0; rep < 4; ++rep) {
    for (std::size_t k = 0; k < paths.size(); ++k) {
      samples_sink sink(out, rows, 0);
      const auto t0 = std::chrono::steady_clock::now();
      engines[k]->evaluate(b, {}, sink);
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double device = engines[k]->last_stats().device_seconds;
      if (rep > 0) best[k] = std::min(best[k], device > 0 ? device : wall);  // the first compiles
    }
  }
  return paths[static_cast<std::size_t>(std::min_element(best.begin(), best.end()) - best.begin())];
}

}  // namespace

const char* to_string(output_binding b) noexcept {
  switch (b) {
    case output_binding::measured:
      return "measured";
    case output_binding::texel_buffer:
      return "texel_buffer";
    case output_binding::storage_buffer:
      return "storage_buffer";
    case output_binding::storage_buffer_64:
      return "storage_buffer_64";
  }
  return "?";
}

ticket gpu_evaluator::submit(const batch& b, const eval_options& options) {
  validate(b);
  const std::unique_lock<std::mutex> lock = entry_lock();
  return submit_valid(b, options);
}

ticket gpu_evaluator::submit(const validated_batch& b, const eval_options& options) {
  const std::unique_lock<std::mutex> lock = entry_lock();
  return submit_valid(b.get(), options);
}

recorded_job gpu_evaluator::prepare_record(const batch& b, const eval_options& options) {
  validate(b);
  const std::unique_lock<std::mutex> lock = entry_lock();
  return prepare_record_valid(b, options);
}

recorded_job gpu_evaluator::prepare_record(const validated_batch& b, const eval_options& options) {
  const std::unique_lock<std::mutex> lock = entry_lock();
  return prepare_record_valid(b.get(), options);
}

std::unique_ptr<gpu_evaluator> make_gpu_evaluator(std::shared_ptr<context> ctx, const gpu_options& options) {
  if (!ctx) throw input_error("make_gpu_evaluator: the context is null");
  detail::context_state& st = detail::state_of(*ctx);
  detail::throw_if_lost(st);
  return detail::watch_device(st, [&] {
    // Read once: its tuning may decide the path, its data goes to the driver.
    detail::cache_file file =
        options.pipeline_cache.empty() ? detail::cache_file{} : detail::read_cache_file(st, options.pipeline_cache);
    detail::output_binding path = detail::output_binding::texel_buffer;
    switch (options.output_binding) {
      case output_binding::texel_buffer:
        break;
      case output_binding::storage_buffer:
        path = detail::output_binding::storage_buffer;
        break;
      case output_binding::storage_buffer_64:
        if (!st.int64) {
          throw input_error(
              fmt::format("make_gpu_evaluator: output_binding storage_buffer_64 needs the shaderInt64 "
                          "feature, which device '{}' {}",
                          st.info.name, st.borrowed ? "was not created with" : "does not have"));
        }
        path = detail::output_binding::storage_buffer_64;
        break;
      case output_binding::measured: {
        std::lock_guard lock(st.tuning_mutex);
        // A path this context cannot run (64-bit words without shaderInt64) is measured again.
        if (st.measured_output == 0 && !file.data.empty() &&
            (file.tuning != detail::tuning_of(detail::output_binding::storage_buffer_64) || st.int64)) {
          st.measured_output = static_cast<std::uint8_t>(file.tuning);
        }
        if (st.measured_output == 0)
          st.measured_output = static_cast<std::uint8_t>(detail::tuning_of(measure_output(ctx)));
        path = detail::binding_of_tuning(st.measured_output);
        break;
      }
    }
    return std::make_unique<vulkan_evaluator>(ctx, options, path, std::move(file));
  });
}

}  // namespace vkinterp
