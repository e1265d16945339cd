// Validation and preparation shared by the image back ends, and the CPU reference.
#include <algorithm>
#include <chrono>
#include <cmath>

#include <fmt/format.h>

#include "colour/image_jobs.hpp"
#include "cpu/image_kernels.hpp"
#include "vkinterp/error.hpp"
#include "vkinterp/image.hpp"

namespace vkinterp {

namespace {

constexpr std::string_view upscale_names[] = {"nearest", "linear", "cubic", "artifact-free"};

void check_size(std::uint64_t w, std::uint64_t h, const char* what) {
  if (w < 1 || w > max_image_side || h < 1 || h > max_image_side) {
    throw input_error(fmt::format("{}: {} x {} pixels is outside 1..{} on a side", what, w, h, max_image_side));
  }
  if (w * h > max_image_pixels) {
    throw input_error(
        fmt::format("{}: {} x {} pixels is more than the {} pixels supported", what, w, h, max_image_pixels));
  }
}

void check_bits(int bits, const char* what) {
  if (bits != 8 && bits != 16)
    throw input_error(fmt::format("{}: {} bits per channel; 8 or 16 are supported", what, bits));
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

constexpr float min_length = 1.0f / 1024;  // of a linear gradient's axis, or a radius

void check_coordinate(const std::optional<glm::vec2>& p, const char* field) {
  if (!p) return;
  for (float v : {p->x, p->y}) {
    if (!(std::fabs(v) <= max_gradient_coordinate)) {
      throw input_error(fmt::format("gradient: {} {},{}: coordinates must be finite and at most {} in magnitude", field,
                                    p->x, p->y, max_gradient_coordinate));
    }
  }
}

// Sizes `out` for a result, keeping its storage when it is large enough already: every value is
// then overwritten by the back end, so nothing is cleared.
void prepare(image_result& out, std::uint32_t width, std::uint32_t height, int bits, bool raw) {
  const std::uint64_t pixels = std::uint64_t{width} * height;
  out.pixels.width = width;
  out.pixels.height = height;
  out.pixels.bits = bits;
  out.pixels.rgba.resize(pixels * 4);
  if (raw) {
    out.raw.resize(pixels);
  } else {
    out.raw.clear();
  }
  out.clipped = 0;
  out.wall_seconds = 0;
  out.device_seconds = -1;
}

}  // namespace

image_result image_engine::gradient(const gradient_spec& spec) {
  image_result out;
  gradient(spec, out);
  return out;
}

image_result image_engine::upscale(const image& in, const upscale_spec& spec) {
  image_result out;
  upscale(in, spec, out);
  return out;
}

namespace detail {

gradient_job make_gradient_job(const gradient_spec& spec) {
  check_size(spec.width, spec.height, "gradient");
  check_bits(spec.bits, "gradient");
  if (static_cast<std::size_t>(spec.method) >= colour_method_count ||
      static_cast<std::size_t>(spec.space) >= colour_space_count || spec.hue > hue_interpolation::decreasing ||
      spec.gamut > gamut_mapping::css || spec.shape > gradient_shape::radial ||
      spec.spread > gradient_spread::reflect) {
    throw input_error(
        "gradient: the method, space, hue mode, gamut mapping, shape or spread is not one of its enumeration's values");
  }
  if (spec.hue != hue_interpolation::shorter && !is_polar(spec.space)) {
    throw input_error(fmt::format("gradient: hue {} is for the polar spaces (oklch, lch, hsl, hwb); {} has no hue",
                                  to_string(spec.hue), to_string(spec.space)));
  }
  gradient_job job;
  job.spec = &spec;
  job.table = build_stop_table(spec.stops, spec.method, spec.space, spec.hue);
  const float w = static_cast<float>(spec.width), h = static_cast<float>(spec.height);
  if (spec.shape == gradient_shape::linear) {
    if (spec.center || spec.radius || spec.radius_y)
      throw input_error("gradient: center and radius are for the radial shape");
    if (spec.from.has_value() != spec.to.has_value()) throw input_error("gradient: give both from and to, or neither");
    check_coordinate(spec.from, "from");
    check_coordinate(spec.to, "to");
    const glm::vec2 from = spec.from.value_or(glm::vec2(0, h / 2)), to = spec.to.value_or(glm::vec2(w, h / 2));
    const glm::vec2 d = to - from;
    const float length2 = d.x * d.x + d.y * d.y;
    if (!(length2 >= min_length * min_length)) {
      throw input_error(
          fmt::format("gradient: from {},{} and to {},{} must be two different points (at least 1/1024 of a "
                      "pixel apart)",
                      from.x, from.y, to.x, to.y));
    }
    job.origin = from;
    job.axis = d / length2;
  } else {
    if (spec.from || spec.to) throw input_error("gradient: from and to are for the linear shape");
    check_coordinate(spec.center, "center");
    const glm::vec2 centre = spec.center.value_or(glm::vec2(w / 2, h / 2));
    if (spec.radius && !(*spec.radius >= min_length && *spec.radius <= max_gradient_coordinate)) {
      throw input_error(fmt::format("gradient: radius {} must be positive, from 1/1024 of a pixel to {}", *spec.radius,
                                    max_gradient_coordinate));
    }
    if (spec.radius_y && !spec.radius) throw input_error("gradient: radius_y needs radius (an ellipse has both)");
    if (spec.radius_y && !(*spec.radius_y >= min_length && *spec.radius_y <= max_gradient_coordinate)) {
      throw input_error(fmt::format("gradient: radius_y {} must be positive, from 1/1024 of a pixel to {}",
                                    *spec.radius_y, max_gradient_coordinate));
    }
    const float dx = std::max(centre.x, w - centre.x), dy = std::max(centre.y, h - centre.y);
    const float radius = spec.radius.value_or(std::sqrt(dx * dx + dy * dy));
    job.origin = centre;
    // t = |((p - centre).x / radius, (p - centre).y / radius_y)|.
    job.axis = {1.0f / radius, 1.0f / spec.radius_y.value_or(radius)};
  }
  if (!std::isfinite(job.origin.x) || !std::isfinite(job.origin.y))
    throw input_error("gradient: the geometry is not finite");
  return job;
}

}  // namespace detail

void image_engine::gradient(const gradient_spec& spec, image_result& out) {
  const auto start = std::chrono::steady_clock::now();
  const detail::gradient_job job = detail::make_gradient_job(spec);
  prepare(out, spec.width, spec.height, spec.bits, spec.raw);
  run_gradient(job, out);
  out.wall_seconds = seconds_since(start);
}

recorded_gradient gpu_image_engine::prepare_gradient(const gradient_spec& spec) {
  if (spec.raw) throw input_error("prepare_gradient: raw colours are not returned in record mode; use gradient()");
  return prepare_recorded(detail::make_gradient_job(spec));
}

namespace detail {

upscale_job make_upscale_job(std::uint32_t width, std::uint32_t height, int bits, const upscale_spec& spec) {
  check_size(width, height, "upscale input");
  check_bits(bits, "upscale input");
  if (spec.method > upscale_method::artifact_free || static_cast<std::size_t>(spec.space) >= colour_space_count ||
      spec.gamut > gamut_mapping::css) {
    throw input_error("upscale: the method, space or gamut mapping is not one of its enumeration's values");
  }
  if (is_polar(spec.space)) {
    throw input_error(
        fmt::format("upscale: space {} is polar: a hue has no order across an image's pixels; upscale in "
                    "a rectangular space (oklab, lab, srgb-linear, ...)",
                    to_string(spec.space)));
  }
  double ow = spec.width, oh = spec.height;
  std::string asked;  // the request, in the words of the messages
  if ((spec.width == 0) != (spec.height == 0)) {
    throw input_error(
        fmt::format("upscale: size {} x {}: give both the width and the height", spec.width, spec.height));
  }
  if (spec.width > 0) {
    asked = fmt::format("size {} x {}", spec.width, spec.height);
    if (spec.width < width || spec.height < height) {
      throw input_error(
          fmt::format("upscale: {} is smaller than the input ({} x {}) on an axis: upscale does not reduce (it would "
                      "alias without an averaging prefilter)",
                      asked, width, height));
    }
  } else {
    const float sx = spec.scale, sy = spec.scale_y == 0.0f ? spec.scale : spec.scale_y;
    asked = spec.scale_y == 0.0f ? fmt::format("scale {}", sx) : fmt::format("scale {} x {}", sx, sy);
    for (const float s : {sx, sy}) {
      if (!std::isfinite(s) || !(s > 0.0f))
        throw input_error(fmt::format("upscale: {} must be a positive number", asked));
      if (s < 1.0f) {
        throw input_error(
            fmt::format("upscale: {} is below 1: upscale does not reduce (it would alias without an averaging "
                        "prefilter)",
                        asked));
      }
    }
    ow = std::round(static_cast<double>(width) * sx);
    oh = std::round(static_cast<double>(height) * sy);
  }
  if (ow > max_image_side || oh > max_image_side || ow * oh > static_cast<double>(max_image_pixels)) {
    throw input_error(
        fmt::format("upscale: {}: the output would be {:.0f} x {:.0f} pixels; at most {} on a side and {} "
                    "in all are supported",
                    asked, ow, oh, max_image_side, max_image_pixels));
  }
  upscale_job job;
  job.spec = &spec;
  job.in_width = width;
  job.in_height = height;
  job.out_width = static_cast<std::uint32_t>(ow);
  job.out_height = static_cast<std::uint32_t>(oh);
  job.bits = spec.bits ? spec.bits : bits;
  check_bits(job.bits, "upscale output");
  return job;
}

glm::vec4 decode_pixel(const std::uint16_t* rgba, float top, colour_space space) {
  glm::vec4 c(rgba[0] / top, rgba[1] / top, rgba[2] / top, rgba[3] / top);
  c = from_srgb(c, space);
  return {c.r * c.a, c.g * c.a, c.b * c.a, c.a};
}

}  // namespace detail

void image_engine::upscale(const image& in, const upscale_spec& spec, image_result& out) {
  const auto start = std::chrono::steady_clock::now();
  check_size(in.width, in.height, "upscale input");
  check_bits(in.bits, "upscale input");
  if (in.rgba.size() != std::uint64_t{in.width} * in.height * 4)
    throw input_error("upscale input: pixel data does not match its size");
  detail::upscale_job job = detail::make_upscale_job(in.width, in.height, in.bits, spec);
  const float top = in.bits == 16 ? 65535.0f : 255.0f;
  job.input.resize(std::uint64_t{in.width} * in.height);
  for (std::size_t i = 0; i < job.input.size(); ++i)
    job.input[i] = detail::decode_pixel(&in.rgba[4 * i], top, spec.space);
  prepare(out, job.out_width, job.out_height, job.bits, spec.raw);
  run_upscale(job, out);
  out.wall_seconds = seconds_since(start);
}

recorded_upscale gpu_image_engine::prepare_upscale(std::uint32_t width, std::uint32_t height,
                                                   const upscale_spec& spec) {
  // upscale()'s errors first (the size, the method, the space's range), then record mode's own.
  // An 8-bit input: spec.bits 0 means 8 bits out.
  const detail::upscale_job job = detail::make_upscale_job(width, height, 8, spec);
  if (spec.raw) throw input_error("prepare_upscale: raw colours are not returned in record mode; use upscale()");
  if (spec.space != colour_space::srgb && spec.space != colour_space::linear) {
    throw input_error(
        fmt::format("prepare_upscale: space {}: record mode decodes 8-bit sRGB on the device into "
                    "srgb or srgb-linear only (channel by channel); use upscale()",
                    to_string(spec.space)));
  }
  return prepare_recorded_upscale(job);
}

std::string_view to_string(upscale_method m) noexcept {
  const auto i = static_cast<std::size_t>(m);
  return i < std::size(upscale_names) ? upscale_names[i] : "unknown";
}

bool parse_upscale_method(std::string_view name, upscale_method& out) noexcept {
  for (std::size_t i = 0; i < std::size(upscale_names); ++i) {
    if (upscale_names[i] == name) {
      out = static_cast<upscale_method>(i);
      return true;
    }
  }
  return false;
}

namespace {

class cpu_image_engine final : public image_engine {
 public:
  std::string name() const override { return "cpu reference"; }

 protected:
  void run_gradient(const detail::gradient_job& job, image_result& out) override {
    // In bands of about a million pixels, checking for cancellation between them.
    const std::uint32_t band = std::max<std::uint32_t>(1, (1u << 20) / job.spec->width);
    out.clipped = 0;
    for (std::uint32_t first = 0; first < job.spec->height; first += band) {
      detail::throw_if_cancelled(job.spec->cancel);
      const std::uint32_t rows = std::min(band, job.spec->height - first);
      const std::uint64_t at = std::uint64_t{first} * job.spec->width;
      out.clipped += detail::cpu::gradient_rows(job, first, rows, out.pixels.rgba.data() + 4 * at,
                                                out.raw.empty() ? nullptr : out.raw.data() + at);
    }
  }
  void run_upscale(const detail::upscale_job& job, image_result& out) override {
    // In bands of about a million output pixels, which bounds the rows between the passes.
    const std::uint32_t band = std::max<std::uint32_t>(1, (1u << 20) / job.out_width);
    out.clipped = 0;
    for (std::uint32_t first = 0; first < job.out_height; first += band) {
      detail::throw_if_cancelled(job.spec->cancel);
      const std::uint32_t rows = std::min(band, job.out_height - first);
      const std::uint64_t at = std::uint64_t{first} * job.out_width;
      out.clipped += detail::cpu::upscale_rows(job, first, rows, out.pixels.rgba.data() + 4 * at,
                                               out.raw.empty() ? nullptr : out.raw.data() + at);
    }
  }
};

}  // namespace

std::unique_ptr<image_engine> make_cpu_image_engine() {
  return std::make_unique<cpu_image_engine>();
}

}  // namespace vkinterp
