// The Vulkan back end of gradients and upscales: rows of the output image in chunks that fit
// one binding and the memory budget; the stop table (or the input rows a chunk reads) uploaded
// with them. Gradients also in record mode, into an application's command buffer and buffers.
#include <algorithm>
#include <array>
#include <functional>
#include <map>
#include <numeric>
#include <span>
#include <tuple>

#include <fmt/format.h>

#include "colour/image_jobs.hpp"
#include "core/wire.hpp"
#include "gpu/context_state.hpp"
#include "gpu/handles.hpp"
#include "gpu/resources.hpp"
#include "gpu/shaders.hpp"
#include "vkinterp/context.hpp"
#include "vkinterp/error.hpp"

namespace vkinterp {

namespace {

using detail::check;

// Bindings of shaders/gradient.comp and upscale.comp (shaders/common/wire.h).
enum binding : std::uint32_t {
  b_stops = detail::wire::stops,
  b_source = detail::wire::source,
  b_out8 = detail::wire::out8,
  b_out16 = detail::wire::out16,
  b_raw = detail::wire::raw,
  b_counter = detail::wire::counter,
  b_between = detail::wire::between,
  b_source8 = detail::wire::source8,
  binding_count = detail::wire::image_bindings
};

constexpr std::uint32_t local_size = 64;
constexpr std::uint64_t default_chunk_bytes = 64ull << 20;  // of output per chunk

VkDescriptorType descriptor_type(std::uint32_t b) {
  if (b <= b_source || b == b_source8) return VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER;
  if (b == b_counter) return VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
  return VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER;
}
VkFormat format_of(std::uint32_t b) {
  return b == b_out8 || b == b_source8 ? VK_FORMAT_R32_UINT
         : b == b_out16                ? VK_FORMAT_R32G32_UINT
                                       : VK_FORMAT_R32G32B32A32_SFLOAT;
}
// Descriptors of each type for `sets` sets of the layout (every binding of binding_count).
std::array<VkDescriptorPoolSize, 3> pool_sizes(std::uint32_t sets) {
  std::array<VkDescriptorPoolSize, 3> sizes{{{VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER, 0},
                                             {VK_DESCRIPTOR_TYPE_STORAGE_TEXEL_BUFFER, 0},
                                             {VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, 0}}};
  for (std::uint32_t b = 0; b < binding_count; ++b) {
    for (VkDescriptorPoolSize& size : sizes) size.descriptorCount += size.type == descriptor_type(b) ? sets : 0;
  }
  return sizes;
}
std::uint64_t element_size(std::uint32_t b) {
  return b == b_out8 || b == b_source8 ? 4 : b == b_out16 ? 8 : b == b_counter ? 4 : 16;
}

using detail::wire::gradient_constants;
using detail::wire::upscale_constants;
// Specialization constant i is element i (shaders/common/wire.h).
using constants = std::array<std::uint32_t, detail::wire::image_constants>;

// Packed pixels as the kernels write them (8 bits: one word a pixel, R in the low byte; 16
// bits: two words, R and B in their low halves) into 16-bit channel values.
void unpack_pixels(const std::uint32_t* packed, std::uint64_t pixels, int bits, std::uint16_t* rgba) {
  if (bits == 16) {
    for (std::uint64_t i = 0; i < 2 * pixels; ++i) {
      rgba[2 * i] = static_cast<std::uint16_t>(packed[i] & 0xffffu);
      rgba[2 * i + 1] = static_cast<std::uint16_t>(packed[i] >> 16);
    }
  } else {
    for (std::uint64_t i = 0; i < pixels; ++i) {
      for (int k = 0; k < 4; ++k) rgba[4 * i + k] = static_cast<std::uint16_t>((packed[i] >> (8 * k)) & 0xffu);
    }
  }
}

// A recorded job's checks before it records: the command buffer, both regions, and once only.
template <class State>
void check_record(const char* caller, const char* what, const State& s, VkCommandBuffer commands,
                  const buffer_region& inputs, VkDeviceSize input_bytes, const buffer_region& outputs,
                  VkDeviceSize output_bytes) {
  if (!commands) throw input_error(fmt::format("{}: the command buffer is null", caller));
  const std::string job = fmt::format("the {}", what);
  detail::check_region(caller, inputs, "input", input_bytes, s.alignment, job.c_str());
  detail::check_region(caller, outputs, "output", output_bytes, s.alignment, job.c_str());
  if (!s.views.empty()) throw input_error(fmt::format("{}: {} is recorded already", caller, job));
}

// A host copy of a recorded job's output region as an image.
image unpack_image(const char* caller, std::uint32_t width, std::uint32_t height, int bits, const void* outputs) {
  if (!outputs) throw input_error(fmt::format("{}: the output bytes are null", caller));
  image out;
  out.width = width;
  out.height = height;
  out.bits = bits;
  out.rgba.resize(std::uint64_t{width} * height * 4);
  unpack_pixels(static_cast<const std::uint32_t*>(outputs), std::uint64_t{width} * height, bits, out.rgba.data());
  return out;
}

// The clip count of a recorded job's last completed run.
std::uint64_t read_counter(context& ctx, const detail::mapped_buffer& counter) {
  detail::watch_device(detail::state_of(ctx), [&] { detail::invalidate(detail::state_of(ctx), counter); });
  return *static_cast<const std::uint32_t*>(counter.mapped);
}

}  // namespace

// A recorded gradient: its stop table and dispatches, and once recorded the views, descriptor
// sets and clip counter the command buffer uses.
struct recorded_gradient::state {
  std::function<void(state&, VkCommandBuffer, buffer_region, buffer_region)> record;
  std::uint32_t width = 0, height = 0;
  int bits = 8;
  std::vector<glm::vec4> stops;
  std::vector<gradient_constants> chunks;  // one dispatch each
  VkDeviceSize alignment = 16;
  std::shared_ptr<context> ctx;
  detail::mapped_buffer counter;  // the clip counter, zeroed by the command buffer
  detail::mapped_buffer unused;   // a texel for the bindings this build does not write
  detail::unique_descriptor_pool descriptor_pool;
  std::vector<detail::unique_buffer_view> views;  // empty until recorded

  VkDeviceSize pixel_bytes() const { return bits == 16 ? 8 : 4; }
};

recorded_gradient::recorded_gradient(std::unique_ptr<state> s) noexcept : state_(std::move(s)) {}
recorded_gradient::~recorded_gradient() = default;
recorded_gradient::recorded_gradient(recorded_gradient&&) noexcept = default;
recorded_gradient& recorded_gradient::operator=(recorded_gradient&&) noexcept = default;

std::uint32_t recorded_gradient::width() const noexcept {
  return state_->width;
}
std::uint32_t recorded_gradient::height() const noexcept {
  return state_->height;
}
int recorded_gradient::bits() const noexcept {
  return state_->bits;
}
VkDeviceSize recorded_gradient::input_bytes() const noexcept {
  return state_->stops.size() * sizeof(glm::vec4);
}
VkDeviceSize recorded_gradient::output_bytes() const noexcept {
  return VkDeviceSize{state_->width} * state_->height * state_->pixel_bytes();
}
VkDeviceSize recorded_gradient::alignment() const noexcept {
  return state_->alignment;
}
VkBufferUsageFlags recorded_gradient::input_usage() const noexcept {
  return VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT;
}
VkBufferUsageFlags recorded_gradient::output_usage() const noexcept {
  return VK_BUFFER_USAGE_STORAGE_TEXEL_BUFFER_BIT;
}
const void* recorded_gradient::inputs() const noexcept {
  return state_->stops.data();
}

void recorded_gradient::record(VkCommandBuffer commands, const buffer_region& inputs, const buffer_region& outputs) {
  check_record("recorded_gradient::record", "gradient", *state_, commands, inputs, input_bytes(), outputs,
               output_bytes());
  state_->record(*state_, commands, inputs, outputs);
}

image recorded_gradient::unpack(const void* outputs) const {
  return unpack_image("recorded_gradient::unpack", state_->width, state_->height, state_->bits, outputs);
}

std::uint64_t recorded_gradient::clipped() const {
  return read_counter(*state_->ctx, state_->counter);
}

// A recorded upscale: its decoding table, the rows between its passes, its chunks' dispatches,
// and once recorded the views and descriptor sets the command buffer uses.
struct recorded_upscale::state {
  std::function<void(state&, VkCommandBuffer, buffer_region, buffer_region)> record;
  std::uint32_t width = 0, height = 0, in_width = 0, in_height = 0;
  int bits = 8;
  struct chunk {
    upscale_constants along_rows, down_columns;  // source_offset set at record()
  };
  std::vector<chunk> chunks;
  VkDeviceSize alignment = 16;
  std::shared_ptr<context> ctx;
  detail::mapped_buffer decode;   // 256 texels: (the value v in the space, v / 255)
  detail::mapped_buffer between;  // the widest chunk's band, between the passes
  detail::mapped_buffer counter;
  detail::mapped_buffer unused;
  detail::unique_descriptor_pool descriptor_pool;
  std::vector<detail::unique_buffer_view> views;  // empty until recorded

  VkDeviceSize pixel_bytes() const { return bits == 16 ? 8 : 4; }
};

recorded_upscale::recorded_upscale(std::unique_ptr<state> s) noexcept : state_(std::move(s)) {}
recorded_upscale::~recorded_upscale() = default;
recorded_upscale::recorded_upscale(recorded_upscale&&) noexcept = default;
recorded_upscale& recorded_upscale::operator=(recorded_upscale&&) noexcept = default;

std::uint32_t recorded_upscale::width() const noexcept {
  return state_->width;
}
std::uint32_t recorded_upscale::height() const noexcept {
  return state_->height;
}
std::uint32_t recorded_upscale::input_width() const noexcept {
  return state_->in_width;
}
std::uint32_t recorded_upscale::input_height() const noexcept {
  return state_->in_height;
}
int recorded_upscale::bits() const noexcept {
  return state_->bits;
}
VkDeviceSize recorded_upscale::input_bytes() const noexcept {
  return VkDeviceSize{state_->in_width} * state_->in_height * 4;
}
VkDeviceSize recorded_upscale::output_bytes() const noexcept {
  return VkDeviceSize{state_->width} * state_->height * state_->pixel_bytes();
}
VkDeviceSize recorded_upscale::alignment() const noexcept {
  return state_->alignment;
}
VkBufferUsageFlags recorded_upscale::input_usage() const noexcept {
  return VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT;
}
VkBufferUsageFlags recorded_upscale::output_usage() const noexcept {
  return VK_BUFFER_USAGE_STORAGE_TEXEL_BUFFER_BIT;
}

void recorded_upscale::record(VkCommandBuffer commands, const buffer_region& inputs, const buffer_region& outputs) {
  check_record("recorded_upscale::record", "upscale", *state_, commands, inputs, input_bytes(), outputs,
               output_bytes());
  state_->record(*state_, commands, inputs, outputs);
}

image recorded_upscale::unpack(const void* outputs) const {
  return unpack_image("recorded_upscale::unpack", state_->width, state_->height, state_->bits, outputs);
}

std::uint64_t recorded_upscale::clipped() const {
  return read_counter(*state_->ctx, state_->counter);
}

namespace {

class vulkan_image_engine final : public gpu_image_engine {
 public:
  vulkan_image_engine(std::shared_ptr<context> ctx, std::uint64_t chunk_bytes)
      : ctx_(std::move(ctx)),
        st_(detail::state_of(*ctx_)),
        vk_(st_.vk),
        device_(st_.device),
        chunk_bytes_(chunk_bytes ? chunk_bytes : default_chunk_bytes),
        commands_(st_) {
    const device_limits& lim = st_.info.limits;
    max_elements_ = std::min<std::uint64_t>(lim.max_texel_buffer_elements, lim.max_storage_buffer_range / 16);
    memory_type_ = detail::choose_memory_type(st_, VK_MEMORY_PROPERTY_HOST_CACHED_BIT);
    create_layouts();
  }

  std::string name() const override { return st_.info.name; }

 protected:
  void run_gradient(const detail::gradient_job& job, image_result& out) override {
    detail::watch_device(st_, [&] { gradient_chunks(job, out); });
  }

  void run_upscale(const detail::upscale_job& job, image_result& out) override {
    detail::watch_device(st_, [&] { upscale_chunks(job, out); });
  }

  recorded_gradient prepare_recorded(const detail::gradient_job& job) override {
    return detail::watch_device(st_, [&] { return make_recorded(job); });
  }

  recorded_upscale prepare_recorded_upscale(const detail::upscale_job& job) override {
    return detail::watch_device(st_, [&] { return make_recorded_upscale(job); });
  }

 private:
  VkPipeline gradient_pipeline(const gradient_spec& spec) {
    namespace wire = detail::wire;
    constants values{};
    values[wire::constant_local_size] = local_size;
    values[wire::constant_method] = wire::value(spec.method);
    values[wire::constant_space] = wire::value(spec.space);
    values[wire::constant_shape] = wire::value(spec.shape);
    values[wire::constant_spread] = wire::value(spec.spread);
    values[wire::constant_bits16] = spec.bits == 16 ? 1u : 0u;
    values[wire::constant_raw] = spec.raw ? 1u : 0u;
    values[wire::constant_gamut] = wire::value(spec.gamut);
    return get_pipeline(detail::shader_id::gradient, values);
  }

  static gradient_constants gradient_pass(const detail::gradient_job& job, std::uint32_t first, std::uint32_t rows) {
    return {.width = job.spec->width,
            .first_row = first,
            .rows = rows,
            .stop_count = job.table.stops,
            .coefficients = job.table.coefficients,
            .pad0 = 0,
            .origin = {job.origin.x, job.origin.y},
            .axis = {job.axis.x, job.axis.y}};
  }

  void gradient_chunks(const detail::gradient_job& job, image_result& out) {
    const gradient_spec& spec = *job.spec;
    const std::uint32_t rows_per_chunk = chunk_rows(spec.width, spec.height, spec.bits, spec.raw);
    ensure(b_stops, job.table.texels.size());
    std::copy(job.table.texels.begin(), job.table.texels.end(),
              static_cast<glm::vec4*>(buffers_[b_stops].storage.mapped));
    detail::flush(st_, buffers_[b_stops].storage);
    ensure(b_source, 1);
    const VkPipeline pipeline = gradient_pipeline(spec);
    for (std::uint32_t first = 0; first < spec.height; first += rows_per_chunk) {
      detail::throw_if_cancelled(spec.cancel);
      const std::uint32_t rows = std::min(rows_per_chunk, spec.height - first);
      const gradient_constants pc = gradient_pass(job, first, rows);
      const pass passes[] = {{pipeline, &pc, sizeof(pc), spec.width, rows}};
      run(passes, spec.width * std::uint64_t{rows}, spec.bits, spec.raw);
      collect(out, first, rows, spec.width, spec.bits, spec.raw);
    }
  }

  // The pipelines of an upscale's two passes; source8: the input as 8-bit pixels (record mode).
  std::pair<VkPipeline, VkPipeline> upscale_pipelines(const detail::upscale_job& job, bool source8) {
    namespace wire = detail::wire;
    const upscale_spec& spec = *job.spec;
    constants values{};
    values[wire::constant_local_size] = local_size;
    values[wire::constant_method] = wire::value(spec.method);
    values[wire::constant_space] = wire::value(spec.space);
    values[wire::constant_pass] = 0u;
    values[wire::constant_bits16] = job.bits == 16 ? 1u : 0u;
    values[wire::constant_raw] = spec.raw && !source8 ? 1u : 0u;
    values[wire::constant_gamut] = wire::value(spec.gamut);
    values[wire::constant_source8] = source8 ? 1u : 0u;
    const VkPipeline along_rows = get_pipeline(detail::shader_id::upscale, values);
    values[wire::constant_pass] = 1u;
    return {along_rows, get_pipeline(detail::shader_id::upscale, values)};
  }

  // The input rows [lo, lo + count) that output rows [first, first + rows) read, with a margin
  // for rounding: those of the chunk's band.
  static std::pair<std::uint32_t, std::uint32_t> band_of(const detail::upscale_job& job, std::uint32_t first,
                                                         std::uint32_t rows) {
    const float ry = static_cast<float>(job.in_height) / static_cast<float>(job.out_height);
    const auto band_row = [&](std::uint32_t r) {
      return static_cast<std::int64_t>(std::floor((static_cast<float>(r) + 0.5f) * ry - 0.5f));
    };
    const auto lo = static_cast<std::uint32_t>(std::clamp<std::int64_t>(band_row(first) - 2, 0, job.in_height - 1));
    const auto hi =
        static_cast<std::uint32_t>(std::clamp<std::int64_t>(band_row(first + rows - 1) + 3, 0, job.in_height - 1));
    return {lo, hi - lo + 1};
  }

  // Whether a band of input rows fits one binding and one dispatch; `margin`: texels a binding
  // holds before the band (record mode's view offsets).
  bool band_fits(const detail::upscale_job& job, std::uint32_t band_rows, std::uint64_t margin = 0) const {
    const std::uint64_t widest = std::max(job.in_width, job.out_width);
    return band_rows * widest + margin <= max_elements_ && band_rows <= st_.info.limits.max_compute_work_group_count[1];
  }

  [[noreturn]] void refuse_band(const detail::upscale_job& job, std::uint32_t band_rows) const {
    throw input_error(
        fmt::format("upscale: {} input rows of {} pixels ({} output columns) exceed what device '{}' can "
                    "hold in one binding ({} texels) or one dispatch",
                    band_rows, job.in_width, job.out_width, st_.info.name, max_elements_));
  }

  static std::array<upscale_constants, 2> upscale_passes(const detail::upscale_job& job, std::uint32_t first,
                                                         std::uint32_t rows, std::uint32_t lo,
                                                         std::uint32_t band_rows) {
    const float rx = static_cast<float>(job.in_width) / static_cast<float>(job.out_width);
    const float ry = static_cast<float>(job.in_height) / static_cast<float>(job.out_height);
    return {upscale_constants{job.in_width, job.in_height, job.out_width, first, band_rows, lo, 0, 0, {rx, ry}},
            upscale_constants{job.in_width, job.in_height, job.out_width, first, rows, lo, 0, 0, {rx, ry}}};
  }

  void upscale_chunks(const detail::upscale_job& job, image_result& out) {
    const upscale_spec& spec = *job.spec;
    const std::uint32_t rows_per_chunk = chunk_rows(job.out_width, job.out_height, job.bits, spec.raw);
    ensure(b_stops, 1);
    const auto [along_rows, down_columns] = upscale_pipelines(job, false);
    for (std::uint32_t first = 0; first < job.out_height;) {
      detail::throw_if_cancelled(spec.cancel);
      std::uint32_t rows = std::min(rows_per_chunk, job.out_height - first);
      // Fewer output rows where their band would not fit one binding or one dispatch, or its
      // buffers (input rows and rows between the passes) would pass the chunk size (a shrink).
      const auto too_big = [&](std::uint32_t n) {
        const std::uint64_t band_rows = band_of(job, first, n).second;
        return !band_fits(job, static_cast<std::uint32_t>(band_rows)) ||
               band_rows * (job.in_width + job.out_width) * sizeof(glm::vec4) > chunk_bytes_;
      };
      while (rows > 1 && too_big(rows)) rows /= 2;
      const auto [lo, band_rows] = band_of(job, first, rows);
      if (!band_fits(job, band_rows)) refuse_band(job, band_rows);
      const std::uint64_t band = std::uint64_t{band_rows} * job.in_width;
      ensure(b_source, band);
      std::copy_n(job.input.begin() + static_cast<std::ptrdiff_t>(std::uint64_t{lo} * job.in_width), band,
                  static_cast<glm::vec4*>(buffers_[b_source].storage.mapped));
      detail::flush(st_, buffers_[b_source].storage);
      ensure(b_between, std::uint64_t{band_rows} * job.out_width);
      const auto pcs = upscale_passes(job, first, rows, lo, band_rows);
      const pass passes[] = {{along_rows, &pcs[0], sizeof(pcs[0]), job.out_width, band_rows},
                             {down_columns, &pcs[1], sizeof(pcs[1]), job.out_width, rows}};
      run(passes, std::uint64_t{job.out_width} * rows, job.bits, spec.raw);
      collect(out, first, rows, job.out_width, job.bits, spec.raw);
      first += rows;
    }
  }

  // Record mode for an upscale: the decoding table, the rows between the passes and the chunks'
  // dispatches, each chunk's output at an offset the device can view.
  recorded_upscale make_recorded_upscale(const detail::upscale_job& job) {
    auto s = std::make_unique<recorded_upscale::state>();
    s->width = job.out_width;
    s->height = job.out_height;
    s->in_width = job.in_width;
    s->in_height = job.in_height;
    s->bits = job.bits;
    s->alignment = record_alignment();
    s->ctx = ctx_;
    const std::uint32_t step = aligned_rows(job.out_width, s->pixel_bytes(), s->alignment);
    // The largest margin a band's view can start before its first pixel, in texels.
    const std::uint64_t margin = s->alignment / 4;
    std::uint32_t rows_per_chunk = chunk_rows(job.out_width, job.out_height, job.bits, false);
    if (rows_per_chunk < job.out_height) rows_per_chunk = std::max(step, rows_per_chunk / step * step);
    std::uint64_t widest_band = 1;
    for (std::uint32_t first = 0; first < job.out_height;) {
      std::uint32_t rows = std::min(rows_per_chunk, job.out_height - first);
      const auto too_big = [&](std::uint32_t n) {
        const std::uint64_t band_rows = band_of(job, first, n).second;
        return !band_fits(job, static_cast<std::uint32_t>(band_rows), margin) ||
               band_rows * job.out_width * sizeof(glm::vec4) > chunk_bytes_;
      };
      while (rows > step && too_big(rows)) rows = std::max(step, rows / 2 / step * step);
      const auto [lo, band_rows] = band_of(job, first, rows);
      if (!band_fits(job, band_rows, margin)) refuse_band(job, band_rows);
      if (std::uint64_t{rows} * job.out_width > max_elements_) {
        throw input_error(
            fmt::format("prepare_upscale: rows of {} pixels cannot be split into dispatches at offsets device '{}' "
                        "can view (a multiple of {} bytes)",
                        job.out_width, st_.info.name, s->alignment));
      }
      const auto pcs = upscale_passes(job, first, rows, lo, band_rows);
      s->chunks.push_back({pcs[0], pcs[1]});
      widest_band = std::max<std::uint64_t>(widest_band, std::uint64_t{band_rows} * job.out_width);
      first += rows;
    }
    // Each 8-bit value as upscale() decodes it: the channel in the space, and the alpha.
    s->decode = detail::make_mapped_buffer(st_, 256 * sizeof(glm::vec4), VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT,
                                           memory_type_);
    auto* table = static_cast<glm::vec4*>(s->decode.mapped);
    for (std::uint16_t v = 0; v < 256; ++v) {
      const std::uint16_t grey[4] = {v, v, v, 255};
      const std::uint16_t alpha[4] = {0, 0, 0, v};
      table[v] = glm::vec4(detail::decode_pixel(grey, 255.0f, job.spec->space).x,
                           detail::decode_pixel(alpha, 255.0f, job.spec->space).w, 0.0f, 0.0f);
    }
    detail::flush(st_, s->decode);
    s->between =
        detail::make_device_buffer(st_, widest_band * sizeof(glm::vec4), VK_BUFFER_USAGE_STORAGE_TEXEL_BUFFER_BIT);
    s->counter = make_clip_counter();
    s->unused = detail::make_device_buffer(st_, sizeof(glm::vec4), VK_BUFFER_USAGE_STORAGE_TEXEL_BUFFER_BIT);
    const auto pipelines = upscale_pipelines(job, true);
    s->record = [this, pipelines, alive = std::weak_ptr<char>(alive_)](recorded_upscale::state& j, VkCommandBuffer cmd,
                                                                       buffer_region in, buffer_region out) {
      if (alive.expired()) {
        throw input_error("recorded_upscale::record: the image engine that prepared the upscale is destroyed");
      }
      detail::watch_device(st_, [&] { record_upscale_commands(j, pipelines, cmd, in, out); });
    };
    return recorded_upscale(std::move(s));
  }

  // Record mode: the stop table for the application to upload, and the chunks' dispatches, each
  // at an output offset the device can view (a multiple of its texel-buffer alignment).
  recorded_gradient make_recorded(const detail::gradient_job& job) {
    const gradient_spec& spec = *job.spec;
    auto s = std::make_unique<recorded_gradient::state>();
    s->width = spec.width;
    s->height = spec.height;
    s->bits = spec.bits;
    s->stops = job.table.texels;
    s->alignment = record_alignment();
    s->ctx = ctx_;
    const VkDeviceSize step = aligned_rows(spec.width, s->pixel_bytes(), s->alignment);
    std::uint32_t rows_per_chunk = chunk_rows(spec.width, spec.height, spec.bits, false);
    if (rows_per_chunk < spec.height) {
      rows_per_chunk = static_cast<std::uint32_t>(
          std::min<VkDeviceSize>(std::max<VkDeviceSize>(step, rows_per_chunk / step * step), spec.height));
      if (std::uint64_t{rows_per_chunk} * spec.width > max_elements_ ||
          rows_per_chunk > st_.info.limits.max_compute_work_group_count[1]) {
        throw input_error(
            fmt::format("prepare_gradient: rows of {} pixels cannot be split into dispatches at "
                        "offsets device '{}' can view (a multiple of {} bytes)",
                        spec.width, st_.info.name, s->alignment));
      }
    }
    for (std::uint32_t first = 0; first < spec.height; first += rows_per_chunk) {
      s->chunks.push_back(gradient_pass(job, first, std::min(rows_per_chunk, spec.height - first)));
    }
    const VkPipeline pipeline = gradient_pipeline(spec);
    s->counter = make_clip_counter();
    s->unused = detail::make_device_buffer(st_, sizeof(glm::vec4), VK_BUFFER_USAGE_STORAGE_TEXEL_BUFFER_BIT);
    s->record = [this, pipeline, alive = std::weak_ptr<char>(alive_)](recorded_gradient::state& j, VkCommandBuffer cmd,
                                                                      buffer_region in, buffer_region out) {
      if (alive.expired()) {
        throw input_error("recorded_gradient::record: the image engine that prepared the gradient is destroyed");
      }
      detail::watch_device(st_, [&] { record_commands(j, pipeline, cmd, in, out); });
    };
    return recorded_gradient(std::move(s));
  }

  void record_commands(recorded_gradient::state& j, VkPipeline pipeline, VkCommandBuffer cmd, buffer_region in,
                       buffer_region out) {
    // Everything is made before anything is recorded, so that a failure records nothing.
    const auto sets_count = static_cast<std::uint32_t>(j.chunks.size());
    detail::unique_descriptor_pool owned_pool;
    const std::vector<VkDescriptorSet> sets = allocate_sets(sets_count, owned_pool);

    std::vector<detail::unique_buffer_view> views;
    views.push_back(
        detail::make_view(st_, in.buffer, format_of(b_stops), in.offset, j.stops.size() * sizeof(glm::vec4)));
    const VkBuffer unused = j.unused.buffer.get();
    const std::uint32_t written = j.bits == 16 ? b_out16 : b_out8, idle = j.bits == 16 ? b_out8 : b_out16;
    views.push_back(detail::make_view(st_, unused, format_of(idle), 0, element_size(idle)));
    views.push_back(detail::make_view(st_, unused, format_of(b_raw), 0, element_size(b_raw)));
    const VkBufferView stops_view = views[0].get(), idle_view = views[1].get(), raw_view = views[2].get();
    const VkDeviceSize row_bytes = VkDeviceSize{j.width} * j.pixel_bytes();
    const VkDescriptorBufferInfo counter_info{j.counter.buffer.get(), 0, VK_WHOLE_SIZE};
    for (std::uint32_t k = 0; k < sets_count; ++k) {
      const gradient_constants& c = j.chunks[k];
      views.push_back(detail::make_view(st_, out.buffer, format_of(written), out.offset + c.first_row * row_bytes,
                                        c.rows * row_bytes));
      const VkBufferView out_view = views.back().get();
      VkWriteDescriptorSet writes[5];
      const std::pair<std::uint32_t, const VkBufferView*> texels[] = {
          {b_stops, &stops_view}, {written, &out_view}, {idle, &idle_view}, {b_raw, &raw_view}};
      for (int w = 0; w < 4; ++w) {
        writes[w] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
        writes[w].dstSet = sets[k];
        writes[w].dstBinding = texels[w].first;
        writes[w].descriptorCount = 1;
        writes[w].descriptorType = descriptor_type(texels[w].first);
        writes[w].pTexelBufferView = texels[w].second;
      }
      writes[4] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
      writes[4].dstSet = sets[k];
      writes[4].dstBinding = b_counter;
      writes[4].descriptorCount = 1;
      writes[4].descriptorType = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
      writes[4].pBufferInfo = &counter_info;
      vk_.vkUpdateDescriptorSets(device_, 5, writes, 0, nullptr);
    }

    // The counter is zeroed, counted into and made visible to the host by the command buffer.
    // (The first barrier orders an earlier run's counting before the zeroing; a host read of it
    // comes before the next submission, which orders it.)
    const VkBuffer counter = j.counter.buffer.get();
    zero_counter(cmd, counter);
    vk_.vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline);
    for (std::uint32_t k = 0; k < sets_count; ++k) {
      vk_.vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_layout_.get(), 0, 1, &sets[k], 0,
                                  nullptr);
      vk_.vkCmdPushConstants(cmd, pipeline_layout_.get(), VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(gradient_constants),
                             &j.chunks[k]);
      vk_.vkCmdDispatch(cmd, (j.width + local_size - 1) / local_size, j.chunks[k].rows, 1);
    }
    buffer_barrier(cmd, counter, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                   VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_READ_BIT);
    j.descriptor_pool = std::move(owned_pool);
    j.views = std::move(views);
  }

  // The offsets a record mode job's views start at: a multiple of 16 (one vec4) the device's
  // texel views allow.
  VkDeviceSize record_alignment() const {
    return std::max<VkDeviceSize>(st_.info.limits.min_texel_buffer_offset_alignment, 16);
  }

  // Rows of `width` pixels between two offsets aligned to `alignment`.
  static std::uint32_t aligned_rows(std::uint32_t width, VkDeviceSize pixel_bytes, VkDeviceSize alignment) {
    return static_cast<std::uint32_t>(alignment / std::gcd(VkDeviceSize{width} * pixel_bytes, alignment));
  }

  // A record mode job's clip counter, zero until its command buffer first runs.
  detail::mapped_buffer make_clip_counter() {
    detail::mapped_buffer counter =
        detail::make_mapped_buffer(st_, sizeof(std::uint32_t),
                                   VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT, memory_type_);
    *static_cast<std::uint32_t*>(counter.mapped) = 0;
    detail::flush(st_, counter);
    return counter;
  }

  // A record mode job's descriptor sets, in a pool of their own.
  std::vector<VkDescriptorSet> allocate_sets(std::uint32_t count, detail::unique_descriptor_pool& owner) {
    // Sized for the whole layout: a pool may count the descriptors of every binding a set has.
    const auto sizes = pool_sizes(count);
    VkDescriptorPoolCreateInfo pool_info{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
    pool_info.maxSets = count;
    pool_info.poolSizeCount = static_cast<std::uint32_t>(sizes.size());
    pool_info.pPoolSizes = sizes.data();
    VkDescriptorPool pool = VK_NULL_HANDLE;
    check(vk_.vkCreateDescriptorPool(device_, &pool_info, nullptr, &pool), "vkCreateDescriptorPool");
    owner = detail::unique_descriptor_pool{vk_, device_, pool};
    std::vector<VkDescriptorSetLayout> layouts(count, set_layout_.get());
    std::vector<VkDescriptorSet> sets(count);
    VkDescriptorSetAllocateInfo alloc{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
    alloc.descriptorPool = pool;
    alloc.descriptorSetCount = count;
    alloc.pSetLayouts = layouts.data();
    check(vk_.vkAllocateDescriptorSets(device_, &alloc, sets.data()), "vkAllocateDescriptorSets");
    return sets;
  }

  // The clip counter zeroed by the command buffer. (The first barrier orders an earlier run's
  // counting before the zeroing; a host read of it comes before the next submission.)
  void zero_counter(VkCommandBuffer cmd, VkBuffer counter) const {
    buffer_barrier(cmd, counter, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                   VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT);
    vk_.vkCmdFillBuffer(cmd, counter, 0, VK_WHOLE_SIZE, 0);
    buffer_barrier(cmd, counter, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                   VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_READ_BIT | VK_ACCESS_SHADER_WRITE_BIT);
  }

  void record_upscale_commands(recorded_upscale::state& j, std::pair<VkPipeline, VkPipeline> pipelines,
                               VkCommandBuffer cmd, buffer_region in, buffer_region out) {
    // Everything is made before anything is recorded, so that a failure records nothing.
    const auto sets_count = static_cast<std::uint32_t>(j.chunks.size());
    detail::unique_descriptor_pool owned_pool;
    const std::vector<VkDescriptorSet> sets = allocate_sets(sets_count, owned_pool);
    std::vector<detail::unique_buffer_view> views;
    const VkBuffer unused = j.unused.buffer.get();
    const std::uint32_t written = j.bits == 16 ? b_out16 : b_out8, idle = j.bits == 16 ? b_out8 : b_out16;
    views.push_back(detail::make_view(st_, j.decode.buffer.get(), format_of(b_stops), 0, 256 * sizeof(glm::vec4)));
    // The float source of upscale() is not read by this build: the table, read-only, stands in.
    views.push_back(detail::make_view(st_, j.decode.buffer.get(), format_of(b_source), 0, element_size(b_source)));
    views.push_back(detail::make_view(st_, unused, format_of(idle), 0, element_size(idle)));
    views.push_back(detail::make_view(st_, unused, format_of(b_raw), 0, element_size(b_raw)));
    views.push_back(detail::make_view(st_, j.between.buffer.get(), format_of(b_between), 0, VK_WHOLE_SIZE));
    const VkBufferView shared[] = {views[0].get(), views[1].get(), views[2].get(), views[3].get(), views[4].get()};
    const std::uint32_t shared_bindings[] = {b_stops, b_source, idle, b_raw, b_between};
    const VkDeviceSize row_bytes = VkDeviceSize{j.width} * j.pixel_bytes();
    const VkDescriptorBufferInfo counter_info{j.counter.buffer.get(), 0, VK_WHOLE_SIZE};
    std::vector<std::array<upscale_constants, 2>> constants_of(sets_count);
    for (std::uint32_t k = 0; k < sets_count; ++k) {
      upscale_constants rows_pc = j.chunks[k].along_rows;
      // The band's pixels from the aligned offset at or before its first one.
      const VkDeviceSize first_byte = VkDeviceSize{rows_pc.band_first} * j.in_width * 4;
      const VkDeviceSize start = first_byte / j.alignment * j.alignment;
      rows_pc.source_offset = static_cast<std::uint32_t>((first_byte - start) / 4);
      views.push_back(detail::make_view(st_, in.buffer, format_of(b_source8), in.offset + start,
                                        first_byte - start + VkDeviceSize{rows_pc.rows} * j.in_width * 4));
      const VkBufferView source_view = views.back().get();
      const upscale_constants& columns_pc = j.chunks[k].down_columns;
      views.push_back(detail::make_view(st_, out.buffer, format_of(written),
                                        out.offset + columns_pc.first_row * row_bytes, columns_pc.rows * row_bytes));
      const VkBufferView out_view = views.back().get();
      constants_of[k] = {rows_pc, columns_pc};
      VkWriteDescriptorSet writes[8];
      for (int w = 0; w < 8; ++w) {
        writes[w] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
        writes[w].dstSet = sets[k];
        writes[w].descriptorCount = 1;
      }
      for (int w = 0; w < 5; ++w) {
        writes[w].dstBinding = shared_bindings[w];
        writes[w].pTexelBufferView = &shared[w];
      }
      writes[5].dstBinding = b_source8;
      writes[5].pTexelBufferView = &source_view;
      writes[6].dstBinding = written;
      writes[6].pTexelBufferView = &out_view;
      writes[7].dstBinding = b_counter;
      writes[7].pBufferInfo = &counter_info;
      for (VkWriteDescriptorSet& w : writes) w.descriptorType = descriptor_type(w.dstBinding);
      vk_.vkUpdateDescriptorSets(device_, 8, writes, 0, nullptr);
    }

    const VkBuffer counter = j.counter.buffer.get(), between = j.between.buffer.get();
    zero_counter(cmd, counter);
    for (std::uint32_t k = 0; k < sets_count; ++k) {
      vk_.vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_layout_.get(), 0, 1, &sets[k], 0,
                                  nullptr);
      // The rows between the passes: the last chunk's reads (and an earlier run's) before this
      // chunk's writes, then its writes before its reads.
      buffer_barrier(cmd, between, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_READ_BIT,
                     VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT);
      for (int p = 0; p < 2; ++p) {
        if (p == 1) {
          buffer_barrier(cmd, between, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                         VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_READ_BIT);
        }
        const upscale_constants& pc = constants_of[k][p];
        vk_.vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, p == 0 ? pipelines.first : pipelines.second);
        vk_.vkCmdPushConstants(cmd, pipeline_layout_.get(), VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(pc), &pc);
        vk_.vkCmdDispatch(cmd, (j.width + local_size - 1) / local_size, pc.rows, 1);
      }
    }
    buffer_barrier(cmd, counter, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                   VK_PIPELINE_STAGE_HOST_BIT, VK_ACCESS_HOST_READ_BIT);
    j.descriptor_pool = std::move(owned_pool);
    j.views = std::move(views);
  }

  void buffer_barrier(VkCommandBuffer cmd, VkBuffer target, VkPipelineStageFlags src_stage, VkAccessFlags src,
                      VkPipelineStageFlags dst_stage, VkAccessFlags dst) const {
    VkBufferMemoryBarrier b{VK_STRUCTURE_TYPE_BUFFER_MEMORY_BARRIER};
    b.srcAccessMask = src;
    b.dstAccessMask = dst;
    b.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
    b.buffer = target;
    b.offset = 0;
    b.size = VK_WHOLE_SIZE;
    vk_.vkCmdPipelineBarrier(cmd, src_stage, dst_stage, 0, 0, nullptr, 1, &b, 0, nullptr);
  }

 private:
  struct buffer {
    detail::mapped_buffer storage;
    detail::unique_buffer_view view;
    std::uint64_t capacity = 0;
  };

  std::uint32_t chunk_rows(std::uint32_t width, std::uint32_t height, int bits, bool raw) const {
    const std::uint64_t per_pixel = (bits == 16 ? 8 : 4) + (raw ? 16 : 0);
    std::uint64_t rows = std::max<std::uint64_t>(1, chunk_bytes_ / (per_pixel * width));
    rows = std::min<std::uint64_t>({rows, height, std::max<std::uint64_t>(1, max_elements_ / width),
                                    st_.info.limits.max_compute_work_group_count[1]});
    if (width > max_elements_ ||
        (width + local_size - 1) / local_size > st_.info.limits.max_compute_work_group_count[0]) {
      throw input_error(
          fmt::format("{} pixels in a row exceed what device '{}' can write in one dispatch", width, st_.info.name));
    }
    return static_cast<std::uint32_t>(rows);
  }

  void create_layouts() {
    std::array<VkDescriptorType, binding_count> types{};
    for (std::uint32_t i = 0; i < binding_count; ++i) types[i] = descriptor_type(i);
    set_layout_ = detail::make_set_layout(st_, types);
    pipeline_layout_ = detail::make_pipeline_layout(
        st_, set_layout_.get(),
        static_cast<std::uint32_t>(std::max(sizeof(gradient_constants), sizeof(upscale_constants))));

    const auto sizes = pool_sizes(1);
    set_ = detail::make_single_set(st_, set_layout_.get(), sizes);
    for (std::uint32_t b = b_out8; b < binding_count; ++b) ensure(b, 1);
  }

  VkPipeline get_pipeline(detail::shader_id shader, const constants& values) {
    const auto key = std::make_tuple(shader, std::vector<std::uint32_t>(std::begin(values), std::end(values)));
    if (auto it = pipelines_.find(key); it != pipelines_.end()) return it->second.get();
    if (!modules_[shader]) modules_[shader] = detail::make_shader_module(st_, detail::shader_code(shader));
    // Colour pipelines are few and quick to build; only the curve engine keeps a pipeline cache.
    return pipelines_
        .emplace(key, detail::make_compute_pipeline(st_, modules_[shader].get(), pipeline_layout_.get(), values,
                                                    VK_NULL_HANDLE))
        .first->second.get();
  }

  // Grows binding b's buffer to `elements` and points the descriptor at it.
  void ensure(std::uint32_t b, std::uint64_t elements) {
    elements = std::max<std::uint64_t>(elements, 1);
    if (buffers_[b].capacity >= elements) return;
    // The new buffer is made before the old one goes, so that a failed allocation leaves the
    // descriptor pointing at a live buffer.
    buffer fresh;
    const VkBufferUsageFlags usage = b == b_counter ? VK_BUFFER_USAGE_STORAGE_BUFFER_BIT
                                     : descriptor_type(b) == VK_DESCRIPTOR_TYPE_UNIFORM_TEXEL_BUFFER
                                         ? VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT
                                         : VK_BUFFER_USAGE_STORAGE_TEXEL_BUFFER_BIT;
    fresh.storage = b == b_between ? detail::make_device_buffer(st_, elements * element_size(b), usage)
                                   : detail::make_mapped_buffer(st_, elements * element_size(b), usage, memory_type_);
    VkWriteDescriptorSet write{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    write.dstSet = set_.set;
    write.dstBinding = b;
    write.descriptorCount = 1;
    write.descriptorType = descriptor_type(b);
    VkDescriptorBufferInfo info{fresh.storage.buffer.get(), 0, VK_WHOLE_SIZE};
    VkBufferView view = VK_NULL_HANDLE;
    if (b == b_counter) {
      write.pBufferInfo = &info;
    } else {
      fresh.view = detail::make_view(st_, fresh.storage.buffer.get(), format_of(b), 0, elements * element_size(b));
      view = fresh.view.get();
      write.pTexelBufferView = &view;
    }
    fresh.capacity = elements;
    vk_.vkUpdateDescriptorSets(device_, 1, &write, 0, nullptr);
    buffers_[b] = std::move(fresh);
  }

  // One dispatch of a pipeline over width x rows invocations.
  struct pass {
    VkPipeline pipeline;
    const void* constants;
    std::uint32_t constants_size, width, rows;
  };

  // Runs the passes in order, each seeing the previous one's writes, into output buffers of
  // `pixels`, and waits for them.
  void run(std::span<const pass> passes, std::uint64_t pixels, int bits, bool raw) {
    ensure(bits == 16 ? b_out16 : b_out8, pixels);
    if (raw) ensure(b_raw, pixels);
    *static_cast<std::uint32_t*>(buffers_[b_counter].storage.mapped) = 0;
    detail::flush(st_, buffers_[b_counter].storage);
    const VkCommandBuffer cmd = commands_.begin();
    vk_.vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_layout_.get(), 0, 1, &set_.set, 0,
                                nullptr);
    for (std::size_t i = 0; i < passes.size(); ++i) {
      const pass& p = passes[i];
      if (i > 0) {
        VkMemoryBarrier between{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
        between.srcAccessMask = VK_ACCESS_SHADER_WRITE_BIT;
        between.dstAccessMask = VK_ACCESS_SHADER_READ_BIT;
        vk_.vkCmdPipelineBarrier(cmd, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, 0, 1,
                                 &between, 0, nullptr, 0, nullptr);
      }
      vk_.vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, p.pipeline);
      vk_.vkCmdPushConstants(cmd, pipeline_layout_.get(), VK_SHADER_STAGE_COMPUTE_BIT, 0, p.constants_size,
                             p.constants);
      vk_.vkCmdDispatch(cmd, (p.width + local_size - 1) / local_size, p.rows, 1);
    }
    // The results, then the clip counter, become visible to the host.
    commands_.submit_and_wait();
  }

  // Unpacks a finished chunk into the result.
  void collect(image_result& out, std::uint32_t first_row, std::uint32_t rows, std::uint32_t width, int bits,
               bool raw) {
    const std::uint64_t pixels = std::uint64_t{width} * rows, base = std::uint64_t{first_row} * width;
    for (std::uint32_t b : {b_out8, b_out16, b_raw, b_counter}) detail::invalidate(st_, buffers_[b].storage);
    if (const double seconds = commands_.seconds(); seconds >= 0) {
      if (out.device_seconds < 0) out.device_seconds = 0;
      out.device_seconds += seconds;
    }
    unpack_pixels(static_cast<const std::uint32_t*>(buffers_[bits == 16 ? b_out16 : b_out8].storage.mapped), pixels,
                  bits, out.pixels.rgba.data() + 4 * base);
    if (raw) {
      const auto* values = static_cast<const glm::vec4*>(buffers_[b_raw].storage.mapped);
      std::copy_n(values, pixels, out.raw.begin() + static_cast<std::ptrdiff_t>(base));
    }
    out.clipped += *static_cast<const std::uint32_t*>(buffers_[b_counter].storage.mapped);
  }

  std::shared_ptr<context> ctx_;
  detail::context_state& st_;
  const detail::vk_dispatch& vk_;
  VkDevice device_;
  std::uint64_t chunk_bytes_;
  std::uint64_t max_elements_ = 0;
  std::uint32_t memory_type_ = 0;
  detail::unique_descriptor_set_layout set_layout_;
  detail::unique_pipeline_layout pipeline_layout_;
  detail::single_set set_;
  detail::one_shot_commands commands_;
  std::map<detail::shader_id, detail::unique_shader_module> modules_;
  std::map<std::tuple<detail::shader_id, std::vector<std::uint32_t>>, detail::unique_pipeline> pipelines_;
  std::array<buffer, binding_count> buffers_;
  // Expires with the engine: a gradient prepared by it refuses to record after that.
  std::shared_ptr<char> alive_ = std::make_shared<char>();
};

}  // namespace

std::unique_ptr<gpu_image_engine> make_gpu_image_engine(std::shared_ptr<context> ctx, std::uint64_t chunk_bytes) {
  if (!ctx) throw input_error("make_gpu_image_engine: the context is null");
  detail::throw_if_lost(detail::state_of(*ctx));
  return std::make_unique<vulkan_image_engine>(std::move(ctx), chunk_bytes);
}

}  // namespace vkinterp
