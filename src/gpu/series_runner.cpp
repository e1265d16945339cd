#include "gpu/series_runner.hpp"

#include <algorithm>
#include <cstring>
#include <optional>

#include "gpu/shaders.hpp"
#include "vkinterp/error.hpp"

namespace vkinterp::gpu {

namespace {

using detail::check;

constexpr std::uint32_t local_size = 64;

VkFormat format_of(std::uint32_t b) {
  switch (b) {
    case VKI_SERIES_BINDING_ROWS:
    case VKI_SERIES_BINDING_WEIGHTS:
      return VK_FORMAT_R32G32B32A32_SFLOAT;
    case VKI_SERIES_BINDING_INTERVALS:
      return VK_FORMAT_R32_UINT;
    default:
      return VK_FORMAT_R32_SFLOAT;
  }
}

std::uint64_t element_size(std::uint32_t b) {
  return format_of(b) == VK_FORMAT_R32G32B32A32_SFLOAT ? 16 : 4;
}

VkDescriptorType descriptor_type(std::uint32_t b) {
  return b >= VKI_SERIES_BINDING_SOLVED ? VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER
                                        : VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
}

}  // namespace

series_runner::series_runner(detail::context_state& st, VkPipelineCache cache)
    : st_(st), vk_(st.vk), device_(st.device), cache_(cache), commands_(st) {
  memory_type_ = detail::choose_memory_type(st_, VK_MEMORY_PROPERTY_HOST_CACHED_BIT);
  std::array<VkDescriptorType, binding_count> types{};
  for (std::uint32_t b = 0; b < binding_count; ++b) types[b] = descriptor_type(b);
  set_layout_ = detail::make_set_layout(st_, types);
  pipeline_layout_ = detail::make_pipeline_layout(st_, set_layout_.get(), sizeof(detail::wire::series_constants));
  const VkDescriptorPoolSize sizes[] = {{VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, b_solved},
                                        {VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER, binding_count - b_solved}};
  set_ = detail::make_single_set(st_, set_layout_.get(), sizes);
  in_place_ = detail::make_single_set(st_, set_layout_.get(), sizes);
  for (std::uint32_t b = 0; b < binding_count; ++b) {
    if (b != b_solved) ensure(b, 1);
  }
}

std::uint64_t series_runner::chunk_series(const detail::series_plan& plan, std::uint64_t budget) const {
  const device_limits& limits = st_.info.limits;
  // Texel indices are 32-bit signed in the kernel.
  const std::uint64_t elements = std::min<std::uint64_t>(limits.max_texel_buffer_elements, (1ull << 31) - 1);
  if (plan.basis->n > elements || plan.queries > elements) return 0;
  const std::uint64_t shared = (plan.basis->solve ? plan.basis->n * 16 : 16) + plan.queries * 20;
  const std::uint64_t per_series = 4 * (2 * plan.basis->n + plan.queries + 2);
  if (budget <= shared) return 0;
  std::uint64_t count = (budget - shared) / per_series;
  count = std::min({count, elements / plan.basis->n, elements / plan.queries, elements / 2, plan.basis->series,
                    std::uint64_t{limits.max_compute_work_group_count[1]},
                    std::uint64_t{limits.max_compute_work_group_count[0]} * local_size});
  return count;
}

std::uint64_t series_runner::run(const detail::series_plan& plan, float* out, std::uint64_t budget,
                                 const std::atomic<bool>* cancel, double& device_seconds) {
  const std::uint64_t most = chunk_series(plan, budget);
  if (most == 0) return 0;
  if (st_.info.limits.timestamps && device_seconds < 0) device_seconds = 0;
  if (most >= plan.basis->series) {
    if (cancel && cancel->load(std::memory_order_relaxed)) throw cancelled_error();
    if (run_in_place(plan, out, device_seconds)) return 1;
  }
  const std::uint64_t n = plan.basis->n, q = plan.queries;
  fill_shared(plan);
  ensure(b_y, most * n);
  ensure(b_slopes, most * n);
  ensure(b_ends, 2 * most);
  ensure(b_out, most * q);
  for (std::uint64_t first = 0; first < plan.basis->series; first += most) {
    if (cancel && cancel->load(std::memory_order_relaxed)) throw cancelled_error();
    const std::uint64_t count = std::min(most, plan.basis->series - first);
    std::memcpy(buffers_[b_y].storage.mapped, plan.basis->y + first * n, count * n * sizeof(float));
    if (plan.basis->solve) {
      std::memcpy(buffers_[b_ends].storage.mapped, plan.basis->end_values.data() + 2 * first,
                  2 * count * sizeof(float));
    } else {
      std::memcpy(buffers_[b_slopes].storage.mapped, plan.basis->slopes.data() + first * n, count * n * sizeof(float));
    }
    for (const std::uint32_t b : {b_rows, b_intervals, b_weights, b_y, b_ends, b_slopes}) {
      detail::flush(st_, buffers_[b].storage);
    }
    dispatch(plan, static_cast<std::uint32_t>(count), set_.set, device_seconds);
    detail::invalidate(st_, buffers_[b_out].storage);
    std::memcpy(out + first * q, buffers_[b_out].storage.mapped, count * q * sizeof(float));
  }
  return (plan.basis->series + most - 1) / most;
}

void series_runner::fill_shared(const detail::series_plan& plan) {
  const std::uint64_t n = plan.basis->n, q = plan.queries;
  ensure(b_rows, plan.basis->solve ? n : 1);
  ensure(b_intervals, q);
  ensure(b_weights, q);
  if (plan.basis->solve) std::memcpy(buffers_[b_rows].storage.mapped, plan.basis->rows.data(), n * sizeof(glm::vec4));
  std::memcpy(buffers_[b_intervals].storage.mapped, plan.interval.data(), q * sizeof(std::uint32_t));
  std::memcpy(buffers_[b_weights].storage.mapped, plan.weights.data(), q * sizeof(glm::vec4));
}

bool series_runner::run_in_place(const detail::series_plan& plan, float* out, double& device_seconds) {
  const detail::series_basis& basis = *plan.basis;
  const std::uint64_t series = basis.series, n = basis.n, q = plan.queries;
  const VkDeviceSize align = st_.info.limits.min_texel_buffer_offset_alignment;
  // The device only reads the values and the slopes.
  const std::optional<detail::imported_array> y = detail::import_host_array(
      st_, const_cast<float*>(basis.y), series * n * sizeof(float), VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT, align);
  if (!y) return false;
  std::optional<detail::imported_array> slopes;
  if (!basis.solve) {
    slopes = detail::import_host_array(st_, const_cast<float*>(basis.slopes.data()), series * n * sizeof(float),
                                       VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT, align);
    if (!slopes) return false;
  }
  const std::optional<detail::imported_array> results =
      detail::import_host_array(st_, out, series * q * sizeof(float), VK_BUFFER_USAGE_STORAGE_TEXEL_BUFFER_BIT, align);
  if (!results) return false;
  fill_shared(plan);
  ensure(b_ends, basis.solve ? 2 * series : 1);
  ensure(b_slopes, basis.solve ? series * n : 1);  // a solve's slopes, written by the device
  if (basis.solve) {
    std::memcpy(buffers_[b_ends].storage.mapped, basis.end_values.data(), 2 * series * sizeof(float));
  }
  for (const std::uint32_t b : {b_rows, b_intervals, b_weights, b_ends}) detail::flush(st_, buffers_[b].storage);
  const auto view = [&](const detail::imported_array& a, std::uint32_t b, std::uint64_t elements) {
    return detail::make_view(st_, a.buffer.get(), format_of(b), a.offset, elements * element_size(b));
  };
  const detail::unique_buffer_view y_view = view(*y, b_y, series * n);
  const detail::unique_buffer_view slopes_view =
      slopes ? view(*slopes, b_slopes, series * n) : detail::unique_buffer_view{};
  const detail::unique_buffer_view out_view = view(*results, b_out, series * q);
  std::array<VkBufferView, binding_count> views{};
  for (std::uint32_t b = 0; b < binding_count; ++b) views[b] = buffers_[b].view.get();
  views[b_solved] = solved_view_.get();
  views[b_y] = y_view.get();
  if (slopes) views[b_slopes] = slopes_view.get();
  views[b_out] = out_view.get();
  std::array<VkWriteDescriptorSet, binding_count> writes{};
  for (std::uint32_t b = 0; b < binding_count; ++b) {
    writes[b] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    writes[b].dstSet = in_place_.set;
    writes[b].dstBinding = b;
    writes[b].descriptorCount = 1;
    writes[b].descriptorType = descriptor_type(b);
    writes[b].pTexelBufferView = &views[b];
  }
  vk_.vkUpdateDescriptorSets(device_, binding_count, writes.data(), 0, nullptr);
  dispatch(plan, static_cast<std::uint32_t>(series), in_place_.set, device_seconds);
  return true;
}

void series_runner::dispatch(const detail::series_plan& plan, std::uint32_t series, VkDescriptorSet set,
                             double& device_seconds) {
  const device_limits& limits = st_.info.limits;
  const VkCommandBuffer cmd = commands_.begin();
  vk_.vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_layout_.get(), 0, 1, &set, 0, nullptr);
  detail::wire::series_constants pc{static_cast<std::uint32_t>(plan.basis->n),
                                    series,
                                    static_cast<std::uint32_t>(plan.queries),
                                    0,
                                    {plan.basis->e_first, plan.basis->e_last}};
  if (plan.basis->solve) {
    vk_.vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline(true));
    vk_.vkCmdPushConstants(cmd, pipeline_layout_.get(), VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(pc), &pc);
    vk_.vkCmdDispatch(cmd, (series + local_size - 1) / local_size, 1, 1);
    VkMemoryBarrier solved{VK_STRUCTURE_TYPE_MEMORY_BARRIER};  // the slopes, for the values' dispatches
    solved.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
    solved.dstAccessMask = VK_ACCESS_SHADER_READ_BIT;
    vk_.vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, 0, 1,
                             &solved, 0, nullptr, 0, nullptr);
  }
  vk_.vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline(false));
  // Queries along x, in dispatches of at most the device's groups; series along y.
  const std::uint64_t per_dispatch = std::uint64_t{limits.max_compute_work_group_count[0]} * local_size;
  for (std::uint64_t base = 0; base < plan.queries; base += per_dispatch) {
    const std::uint64_t count = std::min(per_dispatch, plan.queries - base);
    pc.query_base = static_cast<std::uint32_t>(base);
    vk_.vkCmdPushConstants(cmd, pipeline_layout_.get(), VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(pc), &pc);
    vk_.vkCmdDispatch(cmd, static_cast<std::uint32_t>((count + local_size - 1) / local_size), series, 1);
  }
  commands_.submit_and_wait();
  if (const double seconds = commands_.seconds(); seconds >= 0) device_seconds += seconds;
}

std::uint64_t series_runner::buffer_bytes() const {
  std::uint64_t bytes = 0;
  for (const buffer& b : buffers_) bytes += b.storage.bytes;
  return bytes;
}

VkPipeline series_runner::pipeline(bool solve) {
  detail::unique_pipeline& p = pipelines_[solve ? 1 : 0];
  if (p) return p.get();
  if (!module_) module_ = detail::make_shader_module(st_, detail::shader_code(detail::shader_id::series));
  const std::array<std::uint32_t, VKI_SERIES_CONSTANTS> constants = {local_size, solve ? 1u : 0u};
  p = detail::make_compute_pipeline(st_, module_.get(), pipeline_layout_.get(), constants, cache_);
  return p.get();
}

void series_runner::ensure(std::uint32_t b, std::uint64_t elements) {
  elements = std::max<std::uint64_t>(elements, 1);
  if (buffers_[b].capacity >= elements) return;
  // The new buffer is made before the old one goes: a failed allocation leaves the descriptors
  // pointing at live buffers.
  const std::uint64_t bytes = elements * element_size(b);
  const VkBufferUsageFlags usage =
      b == b_slopes ? VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT | VK_BUFFER_USAGE_STORAGE_TEXEL_BUFFER_BIT
      : descriptor_type(b) == VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER ? VK_BUFFER_USAGE_STORAGE_TEXEL_BUFFER_BIT
                                                                      : VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT;
  buffer fresh;
  fresh.storage = detail::make_mapped_buffer(st_, bytes, usage, memory_type_);
  fresh.capacity = elements;
  fresh.view = detail::make_view(st_, fresh.storage.buffer.get(), format_of(b), 0, bytes);
  detail::unique_buffer_view solved;
  if (b == b_slopes) solved = detail::make_view(st_, fresh.storage.buffer.get(), format_of(b_solved), 0, bytes);
  std::array<VkBufferView, 2> views = {fresh.view.get(), solved.get()};
  std::array<VkWriteDescriptorSet, 2> writes{};
  for (std::size_t k = 0; k < (b == b_slopes ? 2u : 1u); ++k) {
    writes[k] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    writes[k].dstSet = set_.set;
    writes[k].dstBinding = k == 0 ? b : static_cast<std::uint32_t>(b_solved);
    writes[k].descriptorCount = 1;
    writes[k].descriptorType = descriptor_type(writes[k].dstBinding);
    writes[k].pTexelBufferView = &views[k];
  }
  vk_.vkUpdateDescriptorSets(device_, b == b_slopes ? 2u : 1u, writes.data(), 0, nullptr);
  // The old views go before their buffer.
  if (b == b_slopes) solved_view_ = std::move(solved);
  buffers_[b].view = std::move(fresh.view);
  buffers_[b].storage = std::move(fresh.storage);
  buffers_[b].capacity = fresh.capacity;
}

}  // namespace vkinterp::gpu
