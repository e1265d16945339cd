#pragma once
// Gradient images and image upscaling on either back end (docs/COLOUR.md).

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <vulkan/vulkan_core.h>
#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include "vkinterp/buffer_region.hpp"
#include "vkinterp/colour.hpp"

namespace vkinterp {

class context;
namespace detail {
struct gradient_job;
struct upscale_job;
}  // namespace detail

// RGBA pixels, rows top to bottom; channel values 0..255 (bits 8) or 0..65535 (bits 16),
// sRGB-encoded, straight alpha.
struct image {
  std::uint32_t width = 0, height = 0;
  int bits = 8;
  std::vector<std::uint16_t> rgba;
};

// Largest width or height, and pixel count, of an image vkinterp makes or reads.
inline constexpr std::uint32_t max_image_side = 65536;
inline constexpr std::uint64_t max_image_pixels = std::uint64_t{1} << 28;
// Largest magnitude of a gradient's coordinates and radius, in pixels (2^24: where float
// positions still resolve a pixel).
inline constexpr float max_gradient_coordinate = 16777216.0f;

enum class gradient_shape : std::uint8_t { linear, radial };
enum class gradient_spread : std::uint8_t { pad, repeat, reflect };

struct gradient_spec {
  std::vector<colour_stop> stops;
  colour_method method = colour_method::artifact_free;
  colour_space space = colour_space::oklab;
  hue_interpolation hue = hue_interpolation::shorter;  // polar spaces only
  gamut_mapping gamut = gamut_mapping::clip;
  std::uint32_t width = 0, height = 0;
  gradient_shape shape = gradient_shape::linear;
  // Linear: position 0 at `from`, 1 at `to` (pixel coordinates, y down; both or neither; by
  // default the left and right edges' middles). Radial: 0 at `center` (default the image's
  // centre), 1 at `radius` (default the distance from the centre to the farthest corner).
  // Coordinates and the radius are at most max_gradient_coordinate in magnitude.
  std::optional<glm::vec2> from, to;
  std::optional<glm::vec2> center;
  std::optional<float> radius;
  // Radial: with it, an ellipse: `radius` across and `radius_y` down (both needed).
  std::optional<float> radius_y;
  gradient_spread spread = gradient_spread::pad;
  int bits = 8;      // 8 or 16
  bool raw = false;  // also return the float colours before clipping and quantization
  // When set and it becomes true, the work stops between chunks of rows with cancelled_error.
  const std::atomic<bool>* cancel = nullptr;
};

// A gradient of `width` x `height` pixels from CSS (CSS Images 3 and 4): linear-gradient(),
// radial-gradient(), repeating-linear-gradient() or repeating-radial-gradient(), with a direction
// (an angle or "to" a side or corner), a shape, size and "at" position, an interpolation method
// ("in oklch longer hue"; default oklab) and a colour stop list (positions as percentages,
// fractions or px). The method is linear, as a browser's. Throws input_error naming the part
// that does not parse; colour hints and conic gradients are not supported.
gradient_spec css_gradient(std::string_view css, std::uint32_t width, std::uint32_t height);

// How upscale interpolates between pixels: separably, the artifact-free one with one limited
// tangent per sample per axis.
enum class upscale_method : std::uint8_t { nearest, linear, cubic, artifact_free };

// The output's size: `width` x `height` pixels where both are given, else the input's size times
// `scale` (and `scale_y` down the columns, where it is not 0), rounded. Each axis is enlarged or
// kept, never reduced: these interpolations take no average over the pixels a smaller picture
// would merge, so a reduction would alias, and it is refused.
struct upscale_spec {
  float scale = 2;
  float scale_y = 0;  // 0: scale
  std::uint32_t width = 0, height = 0;
  upscale_method method = upscale_method::artifact_free;
  colour_space space = colour_space::linear;  // a rectangular space: pixels have no hue order
  gamut_mapping gamut = gamut_mapping::clip;
  int bits = 0;  // 0: the input's
  bool raw = false;
  const std::atomic<bool>* cancel = nullptr;  // as gradient_spec::cancel
};

struct image_result {
  image pixels;
  std::vector<glm::vec4> raw;  // (height, width) sRGB-encoded floats before clipping, when asked
  // Channel values outside [0, 1] that the output clipped, or (gamut css) brought into sRGB by
  // gamut mapping: those of the interpolated colours before either.
  std::uint64_t clipped = 0;
  double wall_seconds = 0;
  double device_seconds = -1;  // from timestamps, on a GPU that has them
};

// Threads: one gradient() or upscale() at a time per image engine; different image engines, and
// curve evaluators, on different threads at once (on one context or several).
class image_engine {
 public:
  virtual ~image_engine() = default;
  virtual std::string name() const = 0;

  // Renders a gradient. Throws input_error naming the stop or field (size 0 or beyond the
  // maximum, bits other than 8 or 16, a radial radius or a linear axis of zero length).
  image_result gradient(const gradient_spec& spec);
  // The same into `out`, reusing its storage when it is large enough (an application that
  // renders repeatedly keeps one image_result and touches no new memory). Invalid input throws
  // before `out` is touched; after a later error (a device limit, a lost device) its contents are
  // unspecified.
  void gradient(const gradient_spec& spec, image_result& out);

  // Upscales `in` to the size spec gives (at most the maximum image size). Throws input_error
  // for an empty image, a scale that is not finite, a scale below 1 or a size smaller than the
  // input on either axis, or an output too large.
  image_result upscale(const image& in, const upscale_spec& spec);
  void upscale(const image& in, const upscale_spec& spec, image_result& out);

 protected:
  virtual void run_gradient(const detail::gradient_job& job, image_result& out) = 0;
  virtual void run_upscale(const detail::upscale_job& job, image_result& out) = 0;
};

// A gradient for the caller's own command buffer and buffers (record mode, docs/EMBEDDING.md):
//   1. upload inputs() (input_bytes() of them: the stop table) into a region of a buffer created
//      with input_usage() (VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT), at an offset that is a
//      multiple of alignment();
//   2. have a region of output_bytes() in a buffer created with output_usage()
//      (VK_BUFFER_USAGE_STORAGE_TEXEL_BUFFER_BIT), at such an offset too. It receives the pixels
//      row after row, top to bottom, tightly packed, sRGB-encoded with straight alpha: 4 bytes a
//      pixel (R, G, B, A) for 8 bits, the layout of VK_FORMAT_R8G8B8A8_SRGB; 8 bytes (four
//      16-bit channels) for 16 bits, that of VK_FORMAT_R16G16B16A16_UNORM. So
//      vkCmdCopyBufferToImage with bufferRowLength 0 copies it into an image of that format;
//   3. before record(): a barrier making the upload visible to compute-shader reads, and one
//      ordering earlier uses of the output region before compute-shader writes;
//   4. record(cmd, inputs, outputs) binds a compute pipeline and descriptor sets and dispatches.
//      It records no barrier on the caller's buffers: its dispatches write disjoint rows and
//      only read the inputs. It zeroes the job's own clip counter first (vkCmdFillBuffer between
//      barriers on that buffer) and makes it visible to the host after (another barrier on it);
//   5. after it: a barrier from COMPUTE_SHADER / SHADER_WRITE to whatever reads the pixels (a
//      copy into an image: TRANSFER / TRANSFER_READ);
//   6. unpack(bytes) turns a host copy of the output region into an image; clipped() counts the
//      channel values the last run of the command buffer clipped.
// The command buffer may be submitted again (every frame, say). The recorded_gradient and its
// engine must outlive the command buffer's execution, and record() must come before the engine
// is destroyed (input_error after); the bound pipeline and descriptor sets are not restored. Raw
// colours are not returned in record mode. Threads: as recorded_job (gpu_evaluator.hpp): one thread
// at a time, and record() not while another thread uses its engine.
class recorded_gradient {
 public:
  struct state;
  explicit recorded_gradient(std::unique_ptr<state> s) noexcept;
  ~recorded_gradient();
  recorded_gradient(recorded_gradient&&) noexcept;
  recorded_gradient& operator=(recorded_gradient&&) noexcept;

  std::uint32_t width() const noexcept;
  std::uint32_t height() const noexcept;
  int bits() const noexcept;
  VkDeviceSize input_bytes() const noexcept;
  VkDeviceSize output_bytes() const noexcept;
  VkDeviceSize alignment() const noexcept;
  VkBufferUsageFlags input_usage() const noexcept;
  VkBufferUsageFlags output_usage() const noexcept;
  const void* inputs() const noexcept;

  // Once per job. Throws input_error for a null handle, a misaligned offset or a short range.
  void record(VkCommandBuffer commands, const buffer_region& inputs, const buffer_region& outputs);

  // The image, from output_bytes() bytes read back from the output region.
  image unpack(const void* outputs) const;
  // Channel values beyond [0, 1] that the last completed run of the command buffer clipped.
  std::uint64_t clipped() const;

 private:
  std::unique_ptr<state> state_;
};

// An upscale for the caller's own command buffer and buffers (record mode, docs/EMBEDDING.md),
// decoding its input on the device. The steps are recorded_gradient's, with these regions:
//   - input: input_bytes() of 8-bit sRGB-encoded pixels with straight alpha, rows top to bottom,
//     tightly packed, 4 bytes a pixel (R, G, B, A): the layout of VK_FORMAT_R8G8B8A8_SRGB (or
//     _UNORM), as vkCmdCopyImageToBuffer with bufferRowLength 0 writes an image of that format.
//     Made with input_usage() (VK_BUFFER_USAGE_UNIFORM_TEXEL_BUFFER_BIT), at an offset that is a
//     multiple of alignment(); the application writes it (a copy, a render) before record()'s
//     dispatches, behind a barrier to compute-shader reads;
//   - output: output_bytes() of pixels as recorded_gradient writes them (R8G8B8A8_SRGB or
//     R16G16B16A16_UNORM layout).
// The job owns its decoding table, the rows between its two passes and its clip counter; its
// dispatches order their own use of them. The pixels are upscale()'s on the same device, bit for
// bit: the decoding is exact (a table of each 8-bit value's float, as upscale() converts it).
// Spaces: srgb and linear, which decode channel by channel. Lifetimes and threads as for
// recorded_gradient.
class recorded_upscale {
 public:
  struct state;
  explicit recorded_upscale(std::unique_ptr<state> s) noexcept;
  ~recorded_upscale();
  recorded_upscale(recorded_upscale&&) noexcept;
  recorded_upscale& operator=(recorded_upscale&&) noexcept;

  std::uint32_t width() const noexcept;  // the output's
  std::uint32_t height() const noexcept;
  std::uint32_t input_width() const noexcept;
  std::uint32_t input_height() const noexcept;
  int bits() const noexcept;  // the output's: 8 or 16
  VkDeviceSize input_bytes() const noexcept;
  VkDeviceSize output_bytes() const noexcept;
  VkDeviceSize alignment() const noexcept;
  VkBufferUsageFlags input_usage() const noexcept;
  VkBufferUsageFlags output_usage() const noexcept;

  // Once per job. Throws input_error for a null handle, a misaligned offset or a short range.
  void record(VkCommandBuffer commands, const buffer_region& inputs, const buffer_region& outputs);

  image unpack(const void* outputs) const;
  std::uint64_t clipped() const;

 private:
  std::unique_ptr<state> state_;
};

// The Vulkan image engine, which also records gradients and upscales into an application's
// command buffer.
class gpu_image_engine : public image_engine {
 public:
  // Validates `spec` as gradient() does (input_error) and prepares it for record mode (above).
  // spec.raw is refused; spec.cancel is not consulted.
  recorded_gradient prepare_gradient(const gradient_spec& spec);
  // Validates an upscale of a `width` x `height` 8-bit image as upscale() does (input_error) and
  // prepares it for record mode (above). spec.raw is refused, and spaces other than srgb and
  // linear; spec.bits 0 means 8; spec.cancel is not consulted.
  recorded_upscale prepare_upscale(std::uint32_t width, std::uint32_t height, const upscale_spec& spec);

 protected:
  virtual recorded_gradient prepare_recorded(const detail::gradient_job& job) = 0;
  virtual recorded_upscale prepare_recorded_upscale(const detail::upscale_job& job) = 0;
};

// The scalar CPU reference, one thread: the twin of shaders/gradient.comp and upscale.comp.
std::unique_ptr<image_engine> make_cpu_image_engine();
// The Vulkan engine on `ctx`. It works through the output in chunks of rows of at most
// `chunk_bytes` of results (0: 64 MiB; tests make it small to exercise the chunking), and so do
// its recorded gradients' dispatches.
std::unique_ptr<gpu_image_engine> make_gpu_image_engine(std::shared_ptr<context> ctx, std::uint64_t chunk_bytes = 0);

std::string_view to_string(upscale_method m) noexcept;
bool parse_upscale_method(std::string_view name, upscale_method& out) noexcept;

}  // namespace vkinterp
