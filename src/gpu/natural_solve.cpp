// Natural splines: one invocation per curve solves its tridiagonal system
// (shaders/natural.comp), curves going through slot 0 in groups that fit its buffers; long
// curves are solved in blocks (core/natural_blocks.hpp), an invocation a block, in ranges of
// blocks that fit them.
#include <algorithm>
#include <vector>

#include <fmt/format.h>

#include "core/abscissae.hpp"
#include "core/evaluator_support.hpp"
#include "core/natural_blocks.hpp"
#include "gpu/vulkan_evaluator.hpp"
#include "vkinterp/error.hpp"

namespace vkinterp::gpu {

namespace {

// The flags of a natural curve's record (or of each of its blocks' records).
std::uint32_t natural_flags(const curve& c) {
  namespace wire = detail::wire;
  const end_condition first = effective_end(c.type, c.end), last = effective_last_end(c);
  std::uint32_t flags = (first == end_condition::tangents ? detail::flag_start_tangent : 0u) |
                        (last == end_condition::tangents ? detail::flag_end_tangent : 0u) |
                        (c.closed ? wire::curve_flag_closed : 0u);
  if (c.uses_abscissae()) {
    flags |= wire::curve_flag_abscissae;
    if (first == end_condition::not_a_knot) flags |= wire::curve_flag_not_a_knot;
    if (last == end_condition::not_a_knot) flags |= wire::curve_flag_not_a_knot_end;
    if (!c.end_second.empty()) flags |= wire::curve_flag_end_values;
  }
  return flags;
}

// A curve's points and float abscissae as the separators' rows read them on the host.
struct curve_source {
  const curve& c;
  const std::vector<float>& x;
  glm::vec4 point(std::int64_t k) const {
    return detail::load_point(c.points, c.components, static_cast<std::uint64_t>(k));
  }
  float abscissa(std::int64_t k) const { return x[static_cast<std::size_t>(k)]; }
};

// Blocks [begin, end) of a long curve, and the window of points (and abscissae) they read.
struct block_range {
  std::uint64_t begin = 0, end = 0;
  std::int64_t first = 0, last = 0;  // window rows, inclusive (last = n: a closed curve's P[0])
  std::uint64_t points() const { return static_cast<std::uint64_t>(last - first + 1); }
};

block_range range_of(const detail::natural_block_layout& layout, std::uint64_t begin, std::uint64_t end) {
  const auto n = static_cast<std::int64_t>(layout.n);
  block_range r{begin, end, std::max<std::int64_t>(layout.first_row(begin) - 1, 0),
                std::min<std::int64_t>(layout.last_row(end - 1) + 1, layout.closed ? n : n - 1)};
  return r;
}

}  // namespace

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
  // Long curves in blocks, the others (by their place in `curves`) an invocation each.
  std::vector<std::size_t> whole;
  for (std::size_t k = 0; k < curves.size(); ++k) {
    const curve& c = b.curves[curves[k]];
    if (detail::solved_in_blocks(c.point_count())) {
      detail::throw_if_cancelled(options);
      out[k] = solve_in_blocks(c, curves[k], max_points, options);
    } else {
      whole.push_back(k);
    }
  }
  slot& s = slots_[0];
  std::size_t next = 0;
  while (next < whole.size()) {
    detail::throw_if_cancelled(options);
    std::size_t end = next;
    std::uint64_t points = 0, abscissae = 0;
    while (end < whole.size() && points + b.curves[curves[whole[end]]].point_count() <= max_points) {
      const curve& c = b.curves[curves[whole[end]]];
      points += c.point_count();
      if (c.uses_abscissae()) abscissae += c.point_count() + (c.closed ? 1 : 0);
      ++end;
    }
    if (end == next) {
      // The budget can be raised; the device's largest binding cannot.
      const curve& c = b.curves[curves[whole[next]]];
      if (budget / (3 * sizeof(glm::vec4)) >= max_elements_) {
        throw input_error(
            fmt::format("curve {}: its {} points exceed what one natural-spline solve can hold on "
                        "device '{}' ({} points, its largest binding)",
                        curves[whole[next]], c.point_count(), st_.info.name, max_points));
      }
      throw input_error(
          fmt::format("curve {}: its {} points exceed what one natural-spline solve can hold "
                      "({} points); raise the memory budget",
                      curves[whole[next]], c.point_count(), max_points));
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
      const curve& c = b.curves[curves[whole[k]]];
      const auto n = static_cast<std::uint32_t>(c.point_count());
      const auto lc = static_cast<std::uint32_t>(k - next);
      const std::uint32_t flags = natural_flags(c);
      table[2 * lc] = glm::uvec4(0, at, x_at, 2 * lc);
      if (c.uses_abscissae()) {  // the slopes dy/dx, on x rounded as the kernels take it
        const values<double> x = detail::abscissae(c);
        for (const double v : x) xs[x_at++] = static_cast<float>(v);
      }
      table[2 * lc + 1] = glm::uvec4(0, 0, n, flags);
      detail::copy_points(c.points.data(), c.components, n, pts + at);
      // Each end's value: a clamped end's tangent, a natural end's second derivative.
      const detail::natural_end_kinds ends = detail::natural_ends_of(c);
      params[2 * lc] = ends.values[0];
      params[2 * lc + 1] = ends.values[1];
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
      const curve& c = b.curves[curves[whole[k]]];
      std::vector<float>& t = out[whole[k]];
      t.resize(c.points.size());
      detail::copy_components(tangents + at, c.components, c.point_count(), t.data());
      at += static_cast<std::uint32_t>(c.point_count());
    }
    next = end;
  }
  return out;
}

std::vector<float> vulkan_evaluator::solve_in_blocks(const curve& c, std::size_t index, std::uint64_t max_points,
                                                     const eval_options& options) {
  namespace wire = detail::wire;
  // The kernels index a curve's rows as 32-bit signed integers (a closed curve's row n too).
  if (c.point_count() >= (std::uint64_t{1} << 31) - 1) {
    throw input_error(
        fmt::format("curve {}: its {} points exceed what the device's natural-spline solve indexes "
                    "({} points)",
                    index, c.point_count(), (std::uint64_t{1} << 31) - 2));
  }
  const detail::natural_block_layout layout(c.point_count(), c.closed);
  // Ranges of blocks whose windows (and reductions, 3 texels a block) fit the slot's bindings.
  std::vector<block_range> ranges;
  for (std::uint64_t k = 0; k < layout.count;) {
    std::uint64_t end = k + 1;
    if (range_of(layout, k, end).points() > max_points) {
      throw input_error(
          fmt::format("curve {}: a block of its natural-spline solve needs {} points, more than the "
                      "memory budget holds ({} points); raise the memory budget",
                      index, range_of(layout, k, end).points(), max_points));
    }
    while (end < layout.count && range_of(layout, k, end + 1).points() <= max_points &&
           3 * (end + 1 - k) <= max_points) {
      ++end;
    }
    ranges.push_back(range_of(layout, k, end));
    k = end;
  }
  std::vector<float> x;
  if (c.uses_abscissae()) {  // the slopes dy/dx, on x rounded as the kernels take it
    for (const double v : detail::abscissae(c)) x.push_back(static_cast<float>(v));
  }
  const std::uint32_t flags = natural_flags(c);
  const detail::natural_end_kinds ends = detail::natural_ends_of(c);
  slot& s = slots_[0];
  // Packs range r's blocks, window and separators (`sep`, once known) into slot 0.
  auto pack = [&](const block_range& r, const std::vector<glm::vec4>* sep) {
    const std::uint64_t blocks = r.end - r.begin, window = r.points();
    slot_sizes sizes;
    sizes.elements[b_curves] = 2 * blocks;
    sizes.elements[b_params] = 2 + 2 * blocks;
    sizes.elements[b_points] = window;
    sizes.elements[b_position] = std::max(window, 3 * blocks);
    sizes.elements[b_first] = window;
    sizes.elements[b_abscissae] = x.empty() ? 1 : window;
    ensure_capacity(s, sizes);
    auto* table = static_cast<glm::uvec4*>(s.buffers[b_curves].storage.mapped);
    auto* pts = static_cast<glm::vec4*>(s.buffers[b_points].storage.mapped);
    auto* params = static_cast<glm::vec4*>(s.buffers[b_params].storage.mapped);
    // Row i of the window at base + i (mod 2^32).
    const auto base = static_cast<std::uint32_t>(-r.first);
    for (std::uint64_t k = r.begin; k < r.end; ++k) {
      const auto lc = static_cast<std::uint32_t>(k - r.begin);
      table[2 * lc] = glm::uvec4(static_cast<std::uint32_t>(layout.first_row(k)),
                                 static_cast<std::uint32_t>(layout.last_row(k)), base, base);
      table[2 * lc + 1] = glm::uvec4(2 + 2 * lc, 0, static_cast<std::uint32_t>(layout.n), flags);
      if (sep) {
        params[2 + 2 * lc] = detail::left_of(layout, *sep, k);
        params[3 + 2 * lc] = detail::right_of(layout, *sep, k);
      }
    }
    params[0] = ends.values[0];
    params[1] = ends.values[1];
    const auto n = static_cast<std::int64_t>(layout.n);
    const std::int64_t inside = std::min(r.last, n - 1);
    detail::copy_points(c.points.data() + static_cast<std::size_t>(r.first) * c.components, c.components,
                        static_cast<std::uint64_t>(inside - r.first + 1), pts);
    if (r.last == n) detail::copy_points(c.points.data(), c.components, 1, pts + (n - r.first));
    if (!x.empty()) {
      std::copy(x.begin() + r.first, x.begin() + r.last + 1,
                static_cast<float*>(s.buffers[b_abscissae].storage.mapped));
    }
    flush_inputs(s);
  };
  auto run = [&](const block_range& r, std::uint32_t variant) {
    const wire::chunk_constants section{0, static_cast<std::uint32_t>(r.end - r.begin), {0, 0, 0}};
    record_and_submit(s, [&](VkCommandBuffer cmd) {
      vk_.vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE,
                            get_pipeline(detail::shader_id::natural, 1, 0, wire::mode_per_segment, variant));
      vk_.vkCmdPushConstants(cmd, pipeline_layout_.get(), VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(section), &section);
      vk_.vkCmdDispatch(cmd, (section.table_count + local_size_ - 1) / local_size_, 1, 1);
    });
    wait(s);
    read_timestamps(s);
    invalidate_outputs(s, 0);
    return static_cast<const glm::vec4*>(s.buffers[b_position].storage.mapped);
  };
  std::vector<detail::block_reduction> reductions(layout.count);
  for (const block_range& r : ranges) {
    detail::throw_if_cancelled(options);
    pack(r, nullptr);
    const glm::vec4* texels = run(r, wire::variant_natural_reduce);
    for (std::uint64_t k = r.begin; k < r.end; ++k) {
      const glm::vec4* t = texels + 3 * (k - r.begin);
      reductions[k] = {t[0], t[1], t[2].x, t[2].y, t[2].z, t[2].w};
    }
  }
  const curve_source src{c, x};
  const auto n = static_cast<std::int64_t>(layout.n);
  const std::vector<glm::vec4> sep =
      x.empty() ? detail::solve_separators(
                      layout, reductions,
                      detail::separator_rows(layout, detail::uniform_rows<curve_source>{src, n, c.closed, ends}))
                : detail::solve_separators(
                      layout, reductions,
                      detail::separator_rows(layout, detail::abscissa_rows<curve_source>{src, n, c.closed, ends}));
  std::vector<float> out(c.points.size());
  for (const block_range& r : ranges) {
    detail::throw_if_cancelled(options);
    pack(r, &sep);
    const glm::vec4* rows = run(r, wire::variant_natural_blocks);
    const std::int64_t first = layout.first_row(r.begin), last = layout.last_row(r.end - 1);
    detail::copy_components(rows + (first - r.first), c.components, static_cast<std::uint64_t>(last - first + 1),
                            out.data() + static_cast<std::size_t>(first) * c.components);
  }
  for (std::uint64_t k = layout.first_separator(); k < layout.count; ++k) {
    const auto row = static_cast<std::size_t>(layout.separator(k));
    detail::copy_components(&sep[k - layout.first_separator()], c.components, 1, out.data() + row * c.components);
  }
  return out;
}

}  // namespace vkinterp::gpu
