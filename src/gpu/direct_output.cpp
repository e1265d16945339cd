// Results written in place: the caller's result arrays imported as device memory
// (VK_EXT_external_memory_host) and bound as the slots' outputs.
#include <algorithm>
#include <array>
#include <cstdint>
#include <optional>

#include <fmt/format.h>

#include "gpu/resources.hpp"
#include "gpu/vulkan_evaluator.hpp"
#include "vkinterp/error.hpp"

namespace vkinterp::gpu {

bool vulkan_evaluator::import_destination(const sample_destination& dest, std::uint64_t rows, int derivatives,
                                          std::array<host_column, 3>& out) {
  // Packed rows (row_components_) never take the texel path (packs_rows()).
  const std::uint64_t row_bytes = row_format{row_components_}.row_bytes();
  void* arrays[3] = {dest.position, dest.derivative, dest.second};
  if (row_components_) std::copy_n(dest.packed, 3, arrays);
  if (!st_.host_import || !arrays[0] || rows == 0) return false;
  const bool views = out_ == detail::output_binding::texel_buffer;
  if (views && 16 % st_.info.limits.min_texel_buffer_offset_alignment != 0) return false;
  for (int k = 0; k <= derivatives; ++k) {
    if (!arrays[k]) return false;
  }
  for (int k = 0; k <= derivatives; ++k) {
    // Packed rows of 2 and 4 floats are stored in pairs, from even floats.
    const VkDeviceSize row_align = row_components_ == 0 ? 16 : row_components_ % 2 ? 4 : 8;
    std::optional<detail::imported_array> imported =
        detail::import_host_array(st_, arrays[k], rows * row_bytes, output_usage(),
                                  views ? st_.info.limits.min_texel_buffer_offset_alignment : row_align);
    if (!imported) {
      for (auto& c : out) c = {};
      return false;
    }
    out[k].memory = std::move(imported->memory);
    out[k].buffer = std::move(imported->buffer);
    out[k].offset = imported->offset;
    out[k].rows = arrays[k];
  }
  return true;
}

void vulkan_evaluator::bind_outputs(slot& s, const std::array<host_column, 3>* columns, const detail::chunk& c,
                                    int derivatives) {
  if (!columns && !s.outputs_borrowed) return;
  std::array<binding_descriptor, 3> descriptors{};
  s.row_base = {};
  for (std::uint32_t k = 0; k < 3; ++k) {
    s.borrowed[k].reset();
    s.direct[k] = nullptr;
    const std::uint32_t b = b_position + k;
    if (columns && static_cast<int>(k) <= derivatives) {
      const host_column& col = (*columns)[k];
      const std::uint64_t row_bytes = row_format{row_components_}.row_bytes();
      const VkDeviceSize offset = col.offset + c.first_row * row_bytes;
      if (uses_view(b)) {
        s.borrowed[k] = detail::make_view(st_, col.buffer.get(), VK_FORMAT_R32G32B32A32_SFLOAT, offset,
                                          c.samples * sizeof(glm::vec4));
        descriptors[k].view = s.borrowed[k].get();
      } else {
        // A storage buffer's offset is rounded down to the device's alignment; the kernels
        // skip the rows (packed: the floats) before the chunk's first (the offsets within the
        // pages are multiples of 16, of 4 for packed rows).
        // Packed rows: from a multiple of 16 bytes, so that the whole vec4s the range covers
        // end within the imported pages (a multiple of 16 bytes).
        const VkDeviceSize align = row_components_ ? std::max<VkDeviceSize>(job_alignment(), 16) : job_alignment();
        const VkDeviceSize start = offset / align * align;
        s.row_base[k] = static_cast<std::uint32_t>((offset - start) / (row_components_ ? 4 : sizeof(glm::vec4)));
        // Whole vec4s: the kernels' arrays are of vec4 (packed rows are floats within them).
        const VkDeviceSize bytes = (offset - start + c.samples * row_bytes + 15) / 16 * 16;
        descriptors[k].range = {col.buffer.get(), start, bytes};
      }
      s.direct[k] = static_cast<const std::byte*>(col.rows) + c.first_row * row_bytes;
    } else {
      descriptors[k] = own_descriptor(s, b);
    }
  }
  std::array<VkWriteDescriptorSet, 3> writes{};
  for (std::uint32_t k = 0; k < 3; ++k) writes[k] = descriptor_write(s.set, b_position + k, descriptors[k]);
  vk_.vkUpdateDescriptorSets(device_, 3, writes.data(), 0, nullptr);
  s.outputs_borrowed = columns != nullptr;
}

void vulkan_evaluator::release_borrowed() noexcept {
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

}  // namespace vkinterp::gpu
