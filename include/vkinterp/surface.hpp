#pragma once
// Tensor-product bicubic surfaces over grids of control points, on either back end
// (docs/SURFACES.md; the formulas are in docs/MATH.md section 15).

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec4.hpp>

#include "vkinterp/curve.hpp"
#include "vkinterp/gpu_evaluator.hpp"

namespace vkinterp {

class context;
namespace detail {
struct surface_job;
}

// A surface's family: how its control grid makes bicubic patches.
enum class surface_type : std::uint8_t {
  bspline,   // uniform cubic B-spline in both directions: approximating, C2
  cardinal,  // cardinal with tension in both directions: interpolating, C1; uniform, centripetal
             // or chordal knots per direction
  bezier,    // bicubic Bezier patches from 4 x 4 control nets sharing their edges: C0
  hermite,   // interpolating, with the partials given at every point: C1
  natural,   // natural cubic spline in both directions: interpolating, C2
};
inline constexpr std::size_t surface_type_count = 5;

// A grid of rows x cols control points, row after row. Along a row the parameter is u (the
// columns), down a column it is v (the rows). Patch (i, j) spans rows i..i+1 and columns
// j..j+1 of the grid (bezier: rows 3i..3i+3 and columns 3j..3j+3); its local parameters u, v run
// over [0, 1].
struct surface {
  surface_type type = surface_type::bspline;
  std::uint32_t rows = 0, cols = 0;
  std::uint32_t components = 3;  // floats a point, 1 to 4
  std::vector<float> points;     // rows * cols * components
  // hermite: the partials dS/du, dS/dv and the twist d2S/dudv at every point, each laid out as
  // `points` (per unit of the local parameters). An empty twist is zero (a Ferguson patch).
  std::vector<float> du, dv, duv;
  // A closed direction wraps around: a patch joins the last row (column) to the first.
  bool closed_u = false, closed_v = false;
  // The open ends of each direction, as for curves: reflect (the default) or duplicate for
  // bspline and cardinal; natural (the default) for natural; bezier and hermite take none.
  end_condition end_u = end_condition::automatic, end_v = end_condition::automatic;
  // cardinal: the lecture's tension a (0.5: Catmull-Rom), and the knot exponent of each
  // direction (0 uniform, 0.5 centripetal, 1 chordal). The knots of a direction are shared by
  // all its lines: the interval between knots k and k+1 along u is the mean over the rows of
  // |P[r][k+1] - P[r][k]|^exponent.
  float tension = 0.5f;
  float exponent_u = 0.0f, exponent_v = 0.0f;
  // Sampling: a grid of samples_u x samples_v samples a patch (the rows of the output: (pv *
  // samples_v + 1) x (pu * samples_u + 1) points, shared along the patches' edges), or, when
  // `at_uv` is not empty, one sample at each (s, t) pair of global parameters: s = column patch
  // + u in [0, pu], t = row patch + v in [0, pv].
  std::uint32_t samples_u = 8, samples_v = 8;
  std::vector<double> at_uv;

  // Patches along u and along v: closed, one per point; open, one fewer than the points
  // (bezier: a third of one fewer).
  std::uint32_t patches_u() const noexcept;
  std::uint32_t patches_v() const noexcept;
  // The output rows: samples down and across for a grid, (pairs, 1) for at_uv.
  std::uint64_t grid_rows() const noexcept;
  std::uint64_t grid_cols() const noexcept;
  std::uint64_t sample_count() const noexcept { return grid_rows() * grid_cols(); }
};

// Largest grid side, and samples per patch side, that a surface takes.
inline constexpr std::uint32_t max_surface_side = 1u << 20;
inline constexpr std::uint32_t max_surface_samples = 1024;

// Throws input_error naming surface `index` and the row, column or field that cannot be
// evaluated (docs/SURFACES.md lists the rules).
void validate(const surface& s, std::uint64_t index);

struct surface_options {
  // 0: positions; 1: also Su and Sv; 2: also Suu, Suv and Svv (per unit of u and v).
  int derivatives = 0;
  // Also the unit normal Su x Sv / |Su x Sv| (3 components only). Where Su x Sv vanishes (a
  // pole, a cusp) the normal is the direction of its derivative d/du + d/dv there, and where
  // that vanishes too (a flat, degenerate patch), (0, 0, 1).
  bool normals = false;
  // When set and it becomes true, the work stops between chunks with cancelled_error.
  const std::atomic<bool>* cancel = nullptr;
};

// The samples of a batch of surfaces, row after row of each surface's grid, surface after
// surface. Each array is empty unless the options asked for it.
struct surface_samples {
  std::vector<glm::vec4> position, su, sv, suu, suv, svv, normal;
  std::vector<std::uint64_t> first;  // first row of each surface; the last entry: all rows
  double wall_seconds = 0;
  double device_seconds = -1;  // from timestamps, on a GPU that has them
};

// One block of consecutive rows of a streamed evaluation; a pointer is null unless the options
// asked for its array. Valid only during surface_sink::consume.
struct surface_columns {
  const glm::vec4* position = nullptr;
  const glm::vec4 *su = nullptr, *sv = nullptr;
  const glm::vec4 *suu = nullptr, *suv = nullptr, *svv = nullptr;
  const glm::vec4* normal = nullptr;
};

// Takes a job's rows as they are made, for jobs whose results do not fit in memory. consume()
// is called with consecutive row ranges in increasing order, on the thread that called
// evaluate(), one call at a time; an exception from it ends the evaluation.
class surface_sink {
 public:
  virtual ~surface_sink() = default;
  virtual void consume(std::uint64_t first_row, std::uint64_t count, const surface_columns& columns) = 0;
};

// What a streamed evaluation measured.
struct surface_stats {
  std::vector<std::uint64_t> first;  // first row of each surface; the last entry: all rows
  double wall_seconds = 0;
  double device_seconds = -1;
};

// Threads: one evaluate() at a time per surface engine; different engines on different threads.
class surface_engine {
 public:
  virtual ~surface_engine() = default;
  virtual std::string name() const = 0;

  // Evaluates every surface. Throws input_error naming the surface and the row, column or field
  // before any work; cancelled_error when cancelled; vulkan_error when a Vulkan call fails.
  surface_samples evaluate(const std::vector<surface>& surfaces, const surface_options& options = {});
  // The same into `out`, reusing its storage. Invalid input throws before `out` is touched; after
  // a later error (cancelled, a device limit, a lost device) its contents are unspecified.
  void evaluate(const std::vector<surface>& surfaces, const surface_options& options, surface_samples& out);
  // The same streamed to `sink` in bounded memory: the GPU engine a chunk at a time, the CPU
  // engine a few bands of rows per thread at a time.
  surface_stats evaluate(const std::vector<surface>& surfaces, const surface_options& options, surface_sink& sink);

 protected:
  // Evaluates the job into `out` (sized by evaluate()), or, with a sink, streams it there; `out`
  // is then the engine's to use as scratch. Sets out.device_seconds where the device times.
  virtual void run(const detail::surface_job& job, surface_samples& out, surface_sink* sink) = 0;
};

// The scalar CPU reference: the twin of shaders/surface.comp, on one thread, or on `threads`
// threads taking bands of about 65,536 samples in turn (the same bits).
std::unique_ptr<surface_engine> make_cpu_surface_engine(unsigned threads = 1);
// The Vulkan engine on `ctx`, in chunks of at most `chunk_bytes` of results and patches (0: 64
// MiB; tests make it small to exercise the chunking). Its results go out through the build of
// the kernel `output` names; measured (the default): the one the context measured for its curve
// kernels (gpu_options::output_binding), measuring it now if no engine has (docs/EMBEDDING.md,
// "Output path"). Throws input_error for storage_buffer_64 on a device without shaderInt64.
std::unique_ptr<surface_engine> make_gpu_surface_engine(std::shared_ptr<context> ctx, std::uint64_t chunk_bytes = 0,
                                                        output_binding output = output_binding::measured);

std::string_view to_string(surface_type t) noexcept;
bool parse_surface_type(std::string_view name, surface_type& out) noexcept;

}  // namespace vkinterp
