// The Vulkan back end of surfaces: the samples in chunks, each a list of pieces (a band of one
// surface's sample rows, or a range of its at_uv pairs) with the patches they read, that fit
// the chunk size and one texel-buffer binding each.
#include <algorithm>
#include <array>
#include <cstring>
#include <exception>
#include <map>
#include <mutex>
#include <optional>
#include <system_error>
#include <thread>
#include <tuple>

#include <fmt/format.h>

#include "colour/image_jobs.hpp"
#include "core/parallel.hpp"
#include "core/wire.hpp"
#include "gpu/context_state.hpp"
#include "gpu/handles.hpp"
#include "gpu/output_path.hpp"
#include "gpu/resources.hpp"
#include "gpu/shaders.hpp"
#include "surface/surface_job.hpp"
#include "vkinterp/context.hpp"
#include "vkinterp/error.hpp"

namespace vkinterp {

namespace {

using detail::check;

enum binding : std::uint32_t {
  b_pieces = VKI_SURFACE_BINDING_PIECES,
  b_geometry = VKI_SURFACE_BINDING_GEOMETRY,
  b_parameters = VKI_SURFACE_BINDING_PARAMETERS,
  b_pairs = VKI_SURFACE_BINDING_PAIRS,
  b_position = VKI_SURFACE_BINDING_POSITION,
  b_su = VKI_SURFACE_BINDING_SU,
  b_sv = VKI_SURFACE_BINDING_SV,
  b_suu = VKI_SURFACE_BINDING_SUU,
  b_suv = VKI_SURFACE_BINDING_SUV,
  b_svv = VKI_SURFACE_BINDING_SVV,
  b_normal = VKI_SURFACE_BINDING_NORMAL,
  binding_count = VKI_SURFACE_BINDINGS
};
static_assert(b_position == 4 && binding_count == 11, "the outputs are bindings 4..10");

constexpr std::uint32_t local_size = 64;
constexpr std::uint64_t default_chunk_bytes = 64ull << 20;
constexpr std::uint64_t vec4_bytes = 16;

std::uint64_t element_size(std::uint32_t b) {
  return b == b_parameters ? 4 : 16;
}
// The inputs are uniform texel buffers, the results storage texel buffers or storage buffers.
VkDescriptorType descriptor_type(std::uint32_t b, detail::output_binding output) {
  if (b < b_position) return VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
  return output == detail::output_binding::texel_buffer ? VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER
                                                        : VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
}
VkFormat format_of(std::uint32_t b) {
  if (b == b_parameters) return VK_FORMAT_R32_SFLOAT;
  return b == b_pieces || b == b_pairs ? VK_FORMAT_R32G32B32A32_UINT : VK_FORMAT_R32G32B32A32_SFLOAT;
}

// A band of sample rows of one surface [start, start + count), or its pairs; with the patch rows
// [patch_row0, patch_row0 + patch_rows) it reads.
struct piece {
  std::uint32_t surface = 0;
  std::uint32_t start = 0, count = 0;
  std::uint32_t patch_row0 = 0, patch_rows = 0;
};

struct chunk {
  std::vector<piece> pieces;
  std::uint64_t first = 0;  // global output row
  std::uint64_t samples = 0;
  std::uint64_t invocations = 0;  // a patch's samples along a grid row, or a pair, each
  std::uint64_t vectors = 0;      // of geometry
  std::uint64_t parameters = 0;
  std::uint64_t pairs = 0;
};

class vulkan_surface_engine final : public surface_engine {
 public:
  vulkan_surface_engine(std::shared_ptr<context> ctx, std::uint64_t chunk_bytes, detail::output_binding output)
      : ctx_(std::move(ctx)),
        st_(detail::state_of(*ctx_)),
        vk_(st_.vk),
        device_(st_.device),
        chunk_bytes_(chunk_bytes ? chunk_bytes : default_chunk_bytes),
        output_(output),
        commands_(st_) {
    memory_type_ = detail::choose_memory_type(st_, VK_MEMORY_PROPERTY_HOST_CACHED_BIT);
    create_objects();
  }

  std::string name() const override { return st_.info.name; }

 protected:
  void run(const detail::surface_job& job, surface_samples& out, surface_sink* sink) override {
    detail::watch_device(st_, [&] { run_chunks(job, out, sink); });
  }

 private:
  std::uint64_t outputs(const detail::surface_job& job) const {
    return 1 + (job.options.derivatives >= 1 ? 2 : 0) + (job.options.derivatives >= 2 ? 3 : 0) +
           (job.options.normals ? 1 : 0);
  }

  // The chunks of the job, in output order.
  std::vector<chunk> plan(const detail::surface_job& job) const {
    // Every input is a texel buffer of at most this many elements; the results' bindings, storage
    // buffers on those paths, hold at most maxStorageBufferRange bytes.
    const std::uint64_t range = std::min<std::uint64_t>(st_.info.limits.max_texel_buffer_elements, 1ull << 31);
    const std::uint64_t result_range =
        output_ == detail::output_binding::texel_buffer
            ? range
            : std::min<std::uint64_t>(range,
                                      (st_.info.limits.max_storage_buffer_range - result_alignment()) / vec4_bytes);
    const std::uint64_t per_sample = outputs(job) * vec4_bytes;
    // The most invocations one dispatch takes.
    const std::uint64_t max_invocations =
        std::min<std::uint64_t>(std::uint64_t{st_.info.limits.max_compute_work_group_count[0]} * local_size *
                                    st_.info.limits.max_compute_work_group_count[1],
                                1ull << 31);
    const std::uint64_t max_samples = result_range, max_vectors = range;
    std::vector<chunk> chunks;
    chunk current;
    const auto bytes = [&](const chunk& c) {
      return c.samples * per_sample + c.vectors * vec4_bytes + c.parameters * 4 + c.pairs * vec4_bytes;
    };
    const auto flush = [&] {
      if (current.pieces.empty()) return;
      const std::uint64_t next = current.first + current.samples;
      chunks.push_back(std::move(current));
      current = chunk{};
      current.first = next;
    };
    for (std::size_t index = 0; index < job.resolved.size(); ++index) {
      const detail::resolved_surface& r = job.resolved[index];
      const bool pairs = !r.pairs.empty();
      const std::uint64_t units = pairs ? r.pairs.size() : r.rows;
      const std::uint64_t per_unit = pairs ? 1 : r.cols;
      for (std::uint64_t start = 0; start < units;) {
        // The piece of `n` units from `start` as it would join the current chunk.
        const auto make = [&](std::uint64_t n) {
          piece p;
          p.surface = static_cast<std::uint32_t>(index);
          p.start = static_cast<std::uint32_t>(start);
          p.count = static_cast<std::uint32_t>(n);
          if (pairs) {
            p.patch_row0 = 0;
            p.patch_rows = r.pv;
          } else {
            const auto row_of = [&](std::uint64_t gr) {
              return static_cast<std::uint32_t>(std::min<std::uint64_t>(gr / r.sv, r.pv - 1));
            };
            p.patch_row0 = row_of(start);
            p.patch_rows = row_of(start + n - 1) - p.patch_row0 + 1;
          }
          return p;
        };
        const auto with = [&](const piece& p) {
          chunk c = current;
          c.samples += std::uint64_t{p.count} * per_unit;
          c.invocations += std::uint64_t{p.count} * (pairs ? 1 : r.pu);
          c.vectors += std::uint64_t{p.patch_rows} * r.pu * detail::patch_vectors;
          c.parameters += r.parameters.size();
          c.pairs += pairs ? p.count : 0;
          return c;
        };
        const auto within_bindings = [&](const chunk& c) {
          return c.samples <= max_samples && c.invocations <= max_invocations && c.vectors <= max_vectors &&
                 c.pairs <= max_vectors && c.parameters <= range &&
                 c.pieces.size() + 1 <= max_vectors / VKI_PIECE_TEXELS;
        };
        const auto fits = [&](std::uint64_t n) {
          const chunk c = with(make(n));
          return within_bindings(c) && bytes(c) <= chunk_bytes_;
        };
        std::uint64_t n = 0;
        if (fits(1)) {  // the most units that fit, by bisection (the cost grows with n)
          std::uint64_t lo = 1, hi = units - start;
          while (lo < hi) {
            const std::uint64_t mid = lo + (hi - lo + 1) / 2;
            if (fits(mid)) {
              lo = mid;
            } else {
              hi = mid - 1;
            }
          }
          n = lo;
        } else if (!current.pieces.empty()) {
          flush();
          continue;
        } else if (within_bindings(with(make(1)))) {
          n = 1;  // one unit over the chunk size: it still fits the device
        } else {
          throw input_error(
              fmt::format("surface {}: {} exceeds what device '{}' holds in one binding ({} texels)", index,
                          pairs ? fmt::format("its {} x {} patches ({} bytes), which an at_uv sample may read,", r.pu,
                                              r.pv, std::uint64_t{r.pu} * r.pv * detail::patch_vectors * vec4_bytes)
                                : fmt::format("one row of its samples ({} samples, {} patches)", r.cols, r.pu),
                          st_.info.name, pairs ? range : max_samples));
        }
        const piece p = make(n);
        chunk c = with(p);
        c.pieces = current.pieces;
        c.pieces.push_back(p);
        current = std::move(c);
        start += n;
        if (start < units) flush();
      }
    }
    flush();
    return chunks;
  }

  // Where a storage-buffer result binding may start: a multiple of the device's alignment and of a row.
  VkDeviceSize result_alignment() const {
    return std::max<VkDeviceSize>(st_.info.limits.min_storage_buffer_offset_alignment, vec4_bytes);
  }

  void run_chunks(const detail::surface_job& job, surface_samples& out, surface_sink* sink) {
    namespace wire = detail::wire;
    const std::array<std::uint32_t, VKI_SURFACE_CONSTANTS> values = {
        local_size, static_cast<std::uint32_t>(job.options.derivatives), job.options.normals ? 1u : 0u};
    const VkPipeline pipeline = get_pipeline(values);
    // The results asked for, their bindings, and the arrays evaluate() sized (null when streamed
    // to a sink, from the staging buffers a chunk at a time).
    const int d = job.options.derivatives;
    std::vector<std::pair<std::uint32_t, std::vector<glm::vec4>*>> written;
    for (const auto& [b, to, wanted] :
         {std::tuple{b_position, &out.position, true}, std::tuple{b_su, &out.su, d >= 1},
          std::tuple{b_sv, &out.sv, d >= 1}, std::tuple{b_suu, &out.suu, d >= 2}, std::tuple{b_suv, &out.suv, d >= 2},
          std::tuple{b_svv, &out.svv, d >= 2}, std::tuple{b_normal, &out.normal, job.options.normals}}) {
      if (wanted) written.emplace_back(b, sink ? nullptr : to);
    }
    // On the storage-buffer paths the results' own arrays are imported where the device allows
    // it, and the kernels write into them: no copy out (a 1000 x 1000 grid's 2 GB of positions
    // and normals at 8 x 8 samples a patch). Elsewhere, each chunk's rows are copied out.
    std::vector<std::optional<detail::imported_array>> direct(written.size());
    if (output_ != detail::output_binding::texel_buffer && !sink) {
      for (std::size_t w = 0; w < written.size(); ++w) {
        std::vector<glm::vec4>& to = *written[w].second;
        direct[w] = detail::import_host_array(st_, to.data(), to.size() * vec4_bytes,
                                              VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vec4_bytes);
      }
    }
    // The imported bindings back on their staging buffers when the run ends, however it ends:
    // the imported buffers go with it. (The others stay on theirs throughout.)
    struct restore_bindings {
      vulkan_surface_engine& engine;
      const std::vector<std::pair<std::uint32_t, std::vector<glm::vec4>*>>& written;
      const std::vector<std::optional<detail::imported_array>>& direct;
      ~restore_bindings() {
        for (std::size_t w = 0; w < written.size(); ++w) {
          if (direct[w]) engine.bind_staging(written[w].first);
        }
      }
    } restore{*this, written, direct};
    std::array<std::uint32_t, 7> row_base{};
    for (const chunk& c : plan(job)) {
      detail::throw_if_cancelled(job.options.cancel);
      ensure(b_pieces, c.pieces.size() * VKI_PIECE_TEXELS);
      ensure(b_geometry, c.vectors);
      ensure(b_parameters, c.parameters);
      ensure(b_pairs, c.pairs);
      for (std::size_t w = 0; w < written.size(); ++w) {
        const std::uint32_t b = written[w].first;
        if (!direct[w]) {
          ensure(b, c.samples);  // binds a grown buffer
          continue;
        }
        const VkDeviceSize offset = direct[w]->offset + c.first * vec4_bytes;
        const VkDeviceSize start = offset / result_alignment() * result_alignment();
        row_base[b - b_position] = static_cast<std::uint32_t>((offset - start) / vec4_bytes);
        write_descriptor(b, direct[w]->buffer.get(), start, offset - start + c.samples * vec4_bytes);
      }
      auto* table = static_cast<std::uint32_t*>(buffers_[b_pieces].storage.mapped);
      auto* geometry = static_cast<glm::vec4*>(buffers_[b_geometry].storage.mapped);
      auto* parameters = static_cast<float*>(buffers_[b_parameters].storage.mapped);
      auto* pairs = static_cast<glm::uvec4*>(buffers_[b_pairs].storage.mapped);
      std::uint64_t sample = 0, vector = 0, parameter = 0, pair = 0, invocation = 0;
      for (std::size_t k = 0; k < c.pieces.size(); ++k) {
        const piece& p = c.pieces[k];
        const detail::resolved_surface& r = job.resolved[p.surface];
        const bool at_pairs = !r.pairs.empty();
        const std::uint64_t patch_vectors = std::uint64_t{p.patch_rows} * r.pu * detail::patch_vectors;
        if (at_pairs) {
          std::copy_n(r.geometry.begin() +
                          static_cast<std::ptrdiff_t>(std::uint64_t{p.patch_row0} * r.pu * detail::patch_vectors),
                      patch_vectors, geometry + vector);
        } else {
          make_patch_rows(r, p.patch_row0, p.patch_rows, geometry + vector);
        }
        std::copy(r.parameters.begin(), r.parameters.end(), parameters + parameter);
        if (at_pairs) {
          std::copy_n(r.pairs.begin() + p.start, p.count, pairs + pair);
        }
        const std::uint32_t words[12] = {static_cast<std::uint32_t>(sample),
                                         at_pairs ? 0u : static_cast<std::uint32_t>(r.cols),
                                         r.pu,
                                         r.pv,
                                         at_pairs ? 0u : p.start,
                                         r.su,
                                         r.sv,
                                         p.patch_row0,
                                         static_cast<std::uint32_t>(vector),
                                         static_cast<std::uint32_t>(at_pairs ? pair : parameter),
                                         static_cast<std::uint32_t>(invocation),
                                         0u};
        std::memcpy(table + 12 * k, words, sizeof(words));
        sample += std::uint64_t{p.count} * (at_pairs ? 1 : r.cols);
        invocation += std::uint64_t{p.count} * (at_pairs ? 1 : r.pu);
        vector += patch_vectors;
        parameter += r.parameters.size();
        if (at_pairs) pair += p.count;
      }
      for (std::uint32_t b : {b_pieces, b_geometry, b_parameters, b_pairs}) detail::flush(st_, buffers_[b].storage);
      dispatch(pipeline, static_cast<std::uint32_t>(c.pieces.size()), c.invocations, row_base);
      surface_columns columns;
      const glm::vec4** column[] = {&columns.position, &columns.su,  &columns.sv,    &columns.suu,
                                    &columns.suv,      &columns.svv, &columns.normal};
      for (std::size_t w = 0; w < written.size(); ++w) {
        if (direct[w]) continue;  // written in place (host-coherent memory, after the fence)
        const auto& [b, to] = written[w];
        detail::invalidate(st_, buffers_[b].storage);
        const auto* rows = static_cast<const glm::vec4*>(buffers_[b].storage.mapped);
        if (to) std::memcpy(to->data() + c.first, rows, c.samples * vec4_bytes);
        *column[b - b_position] = rows;
      }
      if (sink) sink->consume(c.first, c.samples, columns);
      if (const double seconds = commands_.seconds(); seconds >= 0) {
        if (out.device_seconds < 0) out.device_seconds = 0;
        out.device_seconds += seconds;
      }
    }
  }

  // The piece's patch rows straight into the mapped buffer, on the host's threads.
  static void make_patch_rows(const detail::resolved_surface& r, std::uint32_t first, std::uint32_t count,
                              glm::vec4* to) {
    const std::uint32_t threads = std::min<std::uint32_t>(count, std::max(1u, std::thread::hardware_concurrency()));
    if (threads <= 1 || std::uint64_t{count} * r.pu < 4096) {
      r.patch_rows(first, count, to);
      return;
    }
    detail::parallel_ranges(count, threads, [&](std::uint64_t at, std::uint64_t end) {
      r.patch_rows(first + static_cast<std::uint32_t>(at), static_cast<std::uint32_t>(end - at),
                   to + at * r.pu * detail::patch_vectors);
    });
  }

  void dispatch(VkPipeline pipeline, std::uint32_t piece_count, std::uint64_t invocations,
                const std::array<std::uint32_t, 7>& row_base) {
    const std::uint64_t groups = (invocations + local_size - 1) / local_size;
    const std::uint32_t gx =
        static_cast<std::uint32_t>(std::min<std::uint64_t>(groups, st_.info.limits.max_compute_work_group_count[0]));
    const auto gy = static_cast<std::uint32_t>((groups + gx - 1) / gx);
    detail::wire::surface_constants pc{piece_count, static_cast<std::uint32_t>(invocations), gx * local_size, {}};
    std::copy(row_base.begin(), row_base.end(), pc.row_base);
    const VkCommandBuffer cmd = commands_.begin();
    vk_.vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline);
    vk_.vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_layout_.get(), 0, 1, &set_.set, 0,
                                nullptr);
    vk_.vkCmdPushConstants(cmd, pipeline_layout_.get(), VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(pc), &pc);
    vk_.vkCmdDispatch(cmd, gx, gy, 1);
    commands_.submit_and_wait();
  }

  void create_objects() {
    std::array<VkDescriptorType, binding_count> types{};
    for (std::uint32_t b = 0; b < binding_count; ++b) types[b] = descriptor_type(b, output_);
    set_layout_ = detail::make_set_layout(st_, types);
    pipeline_layout_ = detail::make_pipeline_layout(st_, set_layout_.get(), sizeof(detail::wire::surface_constants));
    const VkDescriptorPoolSize sizes[] = {{VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, b_position},
                                          {descriptor_type(b_position, output_), binding_count - b_position}};
    set_ = detail::make_single_set(st_, set_layout_.get(), sizes);
    for (std::uint32_t b = 0; b < binding_count; ++b) ensure(b, 1);
  }

  VkPipeline get_pipeline(const std::array<std::uint32_t, VKI_SURFACE_CONSTANTS>& values) {
    if (auto it = pipelines_.find(values); it != pipelines_.end()) return it->second.get();
    if (!module_) module_ = detail::make_shader_module(st_, detail::shader_code(detail::shader_id::surface, output_));
    return pipelines_
        .emplace(values,
                 detail::make_compute_pipeline(st_, module_.get(), pipeline_layout_.get(), values, VK_NULL_HANDLE))
        .first->second.get();
  }

  // Grows binding b's buffer to `elements` and points the descriptor at it.
  void ensure(std::uint32_t b, std::uint64_t elements) {
    elements = std::max<std::uint64_t>(elements, 1);
    if (buffers_[b].capacity >= elements) return;
    // The new buffer is made before the old one goes: a failed allocation leaves the descriptor
    // pointing at a live buffer.
    buffer fresh;
    const VkDescriptorType type = descriptor_type(b, output_);
    const VkBufferUsageFlags usage =
        type == VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER   ? VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT
        : type == VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER ? VK_BUFFER_USAGE_STORAGE_TEXEL_BUFFER_BIT
                                                          : VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
    const std::uint64_t bytes = elements * element_size(b);
    fresh.storage = detail::make_mapped_buffer(st_, bytes, usage, memory_type_);
    fresh.capacity = elements;
    if (type != VK_DESCRIPTOR_TYPE_STORAGE_BUFFER) {
      fresh.view = detail::make_view(st_, fresh.storage.buffer.get(), format_of(b), 0, bytes);
    }
    buffers_[b] = std::move(fresh);
    bind_staging(b);
  }

  // Binding b on its own buffer, whole.
  void bind_staging(std::uint32_t b) {
    const buffer& own = buffers_[b];
    if (!own.storage.buffer) return;
    if (own.view) {
      const VkBufferView view = own.view.get();
      VkWriteDescriptorSet write{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
      write.dstSet = set_.set;
      write.dstBinding = b;
      write.descriptorCount = 1;
      write.descriptorType = descriptor_type(b, output_);
      write.pTexelBufferView = &view;
      vk_.vkUpdateDescriptorSets(device_, 1, &write, 0, nullptr);
      return;
    }
    write_descriptor(b, own.storage.buffer.get(), 0, own.capacity * element_size(b));
  }

  // Storage-buffer binding b on [offset, offset + range) of `target`.
  void write_descriptor(std::uint32_t b, VkBuffer target, VkDeviceSize offset, VkDeviceSize range) {
    const VkDescriptorBufferInfo info{target, offset, range};
    VkWriteDescriptorSet write{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    write.dstSet = set_.set;
    write.dstBinding = b;
    write.descriptorCount = 1;
    write.descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    write.pBufferInfo = &info;
    vk_.vkUpdateDescriptorSets(device_, 1, &write, 0, nullptr);
  }

  struct buffer {
    detail::mapped_buffer storage;
    detail::unique_buffer_view view;
    std::uint64_t capacity = 0;
  };

  std::shared_ptr<context> ctx_;
  detail::context_state& st_;
  const detail::vk_dispatch& vk_;
  VkDevice device_;
  std::uint64_t chunk_bytes_;
  detail::output_binding output_;
  std::uint32_t memory_type_ = 0;
  detail::unique_descriptor_set_layout set_layout_;
  detail::unique_pipeline_layout pipeline_layout_;
  detail::single_set set_;
  detail::one_shot_commands commands_;
  detail::unique_shader_module module_;
  std::map<std::array<std::uint32_t, VKI_SURFACE_CONSTANTS>, detail::unique_pipeline> pipelines_;
  std::array<buffer, binding_count> buffers_;
};

}  // namespace

std::unique_ptr<surface_engine> make_gpu_surface_engine(std::shared_ptr<context> ctx, std::uint64_t chunk_bytes,
                                                        output_binding output) {
  if (!ctx) throw input_error("make_gpu_surface_engine: the context is null");
  detail::context_state& st = detail::state_of(*ctx);
  detail::throw_if_lost(st);
  return detail::watch_device(st, [&]() -> std::unique_ptr<surface_engine> {
    return std::make_unique<vulkan_surface_engine>(ctx, chunk_bytes,
                                                   gpu::chosen_output(ctx, output, "make_gpu_surface_engine"));
  });
}

}  // namespace vkinterp
