// The curve engine's evaluate(): runs planned against the device's limits and the memory
// budget, chunks packed into the slots, the pipelines of each kernel and their dispatches.
#include <algorithm>
#include <array>
#include <vector>

#include <fmt/format.h>

#include "core/evaluator_support.hpp"
#include "gpu/vulkan_evaluator.hpp"
#include "vkinterp/error.hpp"

namespace vkinterp::gpu {

std::vector<vulkan_evaluator::run_plan> vulkan_evaluator::plan_runs(const batch& b, const eval_options& options,
                                                                    bool direct, bool streamed) {
  const device_limits& lim = st_.info.limits;
  const std::uint64_t budget = options.memory_budget ? options.memory_budget
                               : direct || !streamed ? default_budget()
                                                     : streaming_budget();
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
    p.sizes.elements[b_abscissae] = p.cap.points;
    p.sizes.elements[b_params] = 4 * p.cap.curves;
    p.sizes.elements[b_position] = p.cap.samples;
    p.sizes.elements[b_first] = d >= 1 ? p.cap.samples : 1;
    p.sizes.elements[b_second] = d >= 2 ? p.cap.samples : 1;
    plans.push_back(p);
  }
  return plans;
}

void vulkan_evaluator::evaluate_runs(const batch& b, const detail::prepared_inputs& prepared,
                                     const eval_options& options, sample_sink& sink) {
  const batch_layout layout(b);
  const int d = options.derivatives;
  // Packed rows for a sink that asks for them (packs_rows(): not on the texel path), reset on
  // every way out.
  row_components_ = sink.format().components;
  struct packed_rows {
    std::uint32_t& components;
    ~packed_rows() { components = 0; }
  } reset{row_components_};
  // Every run is checked against the device first (plan_runs throws before anything is
  // imported or submitted). Then write into the caller's arrays when it offers them and the
  // device can import them; the guard, declared after the imports, waits for the device
  // before they are released.
  std::vector<run_plan> plans = plan_runs(b, options);
  std::array<host_column, 3> columns;
  const bool direct = import_destination(sink.destination(layout.total_samples()), layout.total_samples(), d, columns);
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
      if (r.explicit_samples()) s.row_parameters.resize(c.samples);  // packing gives them in row order
      const detail::kernel_ranges ranges =
          detail::pack_chunk(b, prepared, r, c,
                             {static_cast<glm::uvec4*>(s.buffers[b_table].storage.mapped),
                              static_cast<sample_parameter*>(s.buffers[b_at].storage.mapped),
                              static_cast<glm::uvec4*>(s.buffers[b_curves].storage.mapped),
                              static_cast<glm::vec4*>(s.buffers[b_points].storage.mapped),
                              static_cast<glm::vec4*>(s.buffers[b_point_data].storage.mapped),
                              static_cast<glm::vec4*>(s.buffers[b_params].storage.mapped),
                              static_cast<float*>(s.buffers[b_abscissae].storage.mapped),
                              r.explicit_samples() ? s.row_parameters.data() : nullptr},
                             group_size(r, blocks, c));
      flush_inputs(s);
      s.work = c;
      s.derivatives = d;
      s.explicit_rows = r.explicit_samples();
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

void vulkan_evaluator::pipelines_for(const detail::run& r, const detail::kernel_ranges& ranges, int d) {
  const std::uint32_t spec_S = r.explicit_samples() ? 1 : r.samples_per_segment;
  const std::uint32_t mode = r.explicit_samples() ? detail::wire::mode_explicit : detail::wire::mode_per_segment;
  for (std::size_t k = 0; k < detail::kernel_count; ++k) {
    const auto id = static_cast<kernel_id>(k);
    for_each_section(ranges, k, [&](std::uint32_t, std::uint32_t, bool grouped) {
      get_pipeline(shader_for(id), spec_S, d, mode, variant_of(id, ranges, grouped));
    });
  }
}

std::uint32_t vulkan_evaluator::group_size(const detail::run& r, std::uint32_t blocks, const detail::chunk& c) const {
  return !r.explicit_samples() && blocks == 1 && c.entries >= min_grouped_chunk ? local_size_ : 0;
}

void vulkan_evaluator::record_dispatches(VkCommandBuffer cmd, const detail::run& r, const detail::kernel_ranges& ranges,
                                         int d, std::uint32_t blocks, const std::array<std::uint32_t, 3>& row_base) {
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

VkShaderModule vulkan_evaluator::get_module(detail::shader_id id, bool packed) {
  auto& module = (packed ? packed_modules_ : modules_)[static_cast<std::size_t>(id)];
  if (!module) {
    // Packed rows take 64-bit stores where the device has them (shaders/common/chunk.glsl).
    const detail::output_binding build = !packed     ? out_
                                         : st_.int64 ? detail::output_binding::storage_buffer_64
                                                     : detail::output_binding::storage_buffer;
    module = detail::make_shader_module(st_, detail::shader_code(id, build));
  }
  return module.get();
}

VkPipeline vulkan_evaluator::get_pipeline(detail::shader_id shader, std::uint32_t S, int derivatives,
                                          std::uint32_t mode, std::uint32_t variant) {
  const std::uint32_t packed = row_components_;
  const auto key = std::make_tuple(shader, S, derivatives, mode, variant, packed);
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
  values[wire::constant_row_components] = packed;
  for (std::uint32_t k = 0; k < max_block && k < S; ++k) {
    values[wire::constant_u_bits + k] = std::bit_cast<std::uint32_t>(static_cast<float>(k) / static_cast<float>(S));
  }
  return pipelines_
      .emplace(key, detail::make_compute_pipeline(st_, get_module(shader, packed != 0), pipeline_layout_.get(), values,
                                                  cache_.get()))
      .first->second.get();
}

}  // namespace vkinterp::gpu
