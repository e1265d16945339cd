// Natural splines: one invocation per curve solves its tridiagonal system
// (shaders/natural.comp), curves going through slot 0 in groups that fit its buffers.
#include <algorithm>
#include <vector>

#include <fmt/format.h>

#include "core/abscissae.hpp"
#include "core/evaluator_support.hpp"
#include "gpu/vulkan_evaluator.hpp"
#include "vkinterp/error.hpp"

namespace vkinterp::gpu {

std::vector<std::vector<float>> vulkan_evaluator::solve_natural(const batch& b, const std::vector<std::size_t>& curves,
                                                                const eval_options& options) {
  return detail::watch_device(st_, [&] { return solve_natural_groups(b, curves, options); });
}

std::vector<std::vector<float>> vulkan_evaluator::solve_natural_groups(const batch& b,
                                                                       const std::vector<std::size_t>& curves,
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
    std::uint64_t points = 0, abscissae = 0;
    while (end < curves.size() && points + b.curves[curves[end]].point_count() <= max_points) {
      const curve& c = b.curves[curves[end]];
      points += c.point_count();
      if (c.uses_abscissae()) abscissae += c.point_count() + (c.closed ? 1 : 0);
      ++end;
    }
    if (end == next) {
      // The budget can be raised; the device's largest binding cannot.
      const curve& c = b.curves[curves[next]];
      if (budget / (3 * sizeof(glm::vec4)) >= max_elements_) {
        throw input_error(
            fmt::format("curve {}: its {} points exceed what one natural-spline solve can hold on "
                        "device '{}' ({} points, its largest binding)",
                        curves[next], c.point_count(), st_.info.name, max_points));
      }
      throw input_error(
          fmt::format("curve {}: its {} points exceed what one natural-spline solve can hold "
                      "({} points); raise the memory budget",
                      curves[next], c.point_count(), max_points));
    }
    slot_sizes sizes;
    sizes.elements[b_curves] = 2 * (end - next);
    sizes.elements[b_params] = 2 * (end - next);
    sizes.elements[b_points] = points;
    sizes.elements[b_position] = points;
    sizes.elements[b_first] = points;
    sizes.elements[b_abscissae] = std::max<std::uint64_t>(abscissae, 1);
    ensure_capacity(s, sizes);
    auto* table = static_cast<glm::uvec4*>(s.buffers[b_curves].storage.mapped);
    auto* pts = static_cast<glm::vec4*>(s.buffers[b_points].storage.mapped);
    auto* params = static_cast<glm::vec4*>(s.buffers[b_params].storage.mapped);
    auto* xs = static_cast<float*>(s.buffers[b_abscissae].storage.mapped);
    std::uint32_t at = 0, x_at = 0;
    for (std::size_t k = next; k < end; ++k) {
      const curve& c = b.curves[curves[k]];
      const auto n = static_cast<std::uint32_t>(c.point_count());
      const end_condition first = effective_end(c.type, c.end), last = effective_last_end(c);
      const bool clamped0 = first == end_condition::tangents, clamped1 = last == end_condition::tangents;
      const auto lc = static_cast<std::uint32_t>(k - next);
      std::uint32_t flags = (clamped0 ? detail::flag_start_tangent : 0u) | (clamped1 ? detail::flag_end_tangent : 0u) |
                            (c.closed ? detail::wire::curve_flag_closed : 0u);
      table[2 * lc] = glm::uvec4(0, at, x_at, 2 * lc);
      if (c.uses_abscissae()) {  // the slopes dy/dx, on x rounded as the kernels take it
        flags |= detail::wire::curve_flag_abscissae;
        if (first == end_condition::not_a_knot) flags |= detail::wire::curve_flag_not_a_knot;
        if (last == end_condition::not_a_knot) flags |= detail::wire::curve_flag_not_a_knot_end;
        if (!c.end_second.empty()) flags |= detail::wire::curve_flag_end_values;
        const values<double> x = detail::abscissae(c);
        for (const double v : x) xs[x_at++] = static_cast<float>(v);
      }
      table[2 * lc + 1] = glm::uvec4(0, 0, n, flags);
      detail::copy_points(c.points.data(), c.components, n, pts + at);
      // Each end's value: a clamped end's tangent, a natural end's second derivative.
      for (int side = 0; side < 2; ++side) {
        const bool clamped = side == 0 ? clamped0 : clamped1;
        if (clamped) {
          params[2 * lc + side] = load(c.end_tangents, c.components, side);
        } else if (!c.end_second.empty()) {
          params[2 * lc + side] = load(c.end_second, c.components, side);
        }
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

glm::vec4 vulkan_evaluator::load(std::span<const float> values, std::uint32_t components, std::uint64_t i) {
  glm::vec4 v(0.0f);
  for (std::uint32_t k = 0; k < components; ++k) v[k] = values[i * components + k];
  return v;
}

}  // namespace vkinterp::gpu
