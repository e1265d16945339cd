#pragma once
// Splitting a batch into chunks that fit the device, and packing a chunk into the buffer layout
// every kernel (GPU shader and CPU twin) reads. Shared by both back ends so that they see the
// same numbers. The bindings, bits and constants are those of shaders/common/wire.h.
//
// A chunk holds whole or partial curves of one sampling mode (one S, or explicit samples); lc
// is a curve's index within the chunk.
//   table[t]      one uvec4 per segment (regular mode) or per sample (explicit mode, its
//                 segment and u in at[t]): (first point it reads, its first output row,
//                 lc | start tangent << 28 | end tangent << 29 | first << 30 | last << 31,
//                 bits of the curve's tension). first / last: the curve's first / last segment;
//                 start / end tangent: and the curve's given tangent replaces the computed one
//                 there. One fetch tells a kernel all it needs of most segments; the curve record
//                 is read only for a knot exponent, a basis matrix or a given tangent. Entries
//                 are grouped by kernel: kernel K owns [begin[K], end[K]); one dispatch per
//                 kernel.
//   curves[2 lc]  (t0, p0, r0, q0): the table index of the curve's first entry, its first point,
//                 its first output row and its first parameter vector.
//   curves[2lc+1] (bits of tension, bits of knot exponent, segment count, flags).
//                 Regular mode: entry t is the curve's j = t - t0-th segment in the chunk; it
//                 reads points from p0 + j and writes rows r0 + j S + k, k = 0..S-1, and k = S
//                 on the last segment (the table holds p0 + j and r0 + j S). Explicit mode: the
//                 chunk holds all the curve's points; entry t writes row r0 + t - t0.
//   points[]      per curve, in curve order: for kernels that read neighbours, P[j-1]..P[j_end+1]
//                 (ghosts beyond open ends, wrapped neighbours on closed curves; a segment reads
//                 4 points), else P[j]..P[j_end] (a segment reads 2).
//   point_data[]  indexed like points: Hermite or solved natural tangents, or (t, c, b, 0) of
//                 Kochanek-Bartels curves.
//   params[]      per curve from q0: the 4 rows of a matrix curve's basis, or the given start
//                 and end tangents (flags bits 0 and 1).
// Output rows are in job order, curve after curve, so a chunk's rows are one contiguous range.

#include <cstdint>
#include <iterator>
#include <vector>

#include <glm/ext/vector_uint4.hpp>
#include <glm/vec4.hpp>

#include "core/arc_length.hpp"
#include "core/wire.hpp"
#include "vkinterp/batch.hpp"
#include "vkinterp/samples.hpp"

namespace vkinterp::detail {

// The kernels of core/kernels.def, one shader variant and one CPU twin each. Natural curves are
// evaluated by the Hermite kernel once their tangents are solved; cardinal curves with knot
// exponents other than 0 by variants of the cardinal shader, one for the centripetal exponent
// (0.5), one for the chordal (1) and one for any other (specialization constants: a runtime
// branch would cost every curve the arithmetic of all of them on SIMD drivers such as lavapipe,
// which run both sides).
enum class kernel_id : std::uint8_t {
#define VKINTERP_KERNEL(id, shader, variant, neighbours) id,
#include "core/kernels.def"
};
inline constexpr bool kernel_reads_neighbours[] = {
#define VKINTERP_KERNEL(id, shader, variant, neighbours) neighbours,
#include "core/kernels.def"
};
inline constexpr std::size_t kernel_count = std::size(kernel_reads_neighbours);
kernel_id kernel_for(const curve& c) noexcept;
// Kernels that read P[j-1]..P[j+2] for segment j; the others read P[j], P[j+1].
inline bool reads_neighbours(kernel_id k) noexcept {
  return kernel_reads_neighbours[static_cast<std::size_t>(k)];
}
// Points a curve adds to a chunk beyond one per segment (or per segment of the whole curve).
inline std::uint64_t extra_points(kernel_id k) noexcept {
  return reads_neighbours(k) ? 3 : 1;
}

// The bits of a curve record's flags and of a table entry (shaders/common/wire.h).
inline constexpr std::uint32_t flag_start_tangent = wire::curve_flag_start_tangent;
inline constexpr std::uint32_t flag_end_tangent = wire::curve_flag_end_tangent;
using wire::entry_curve_mask;
using wire::entry_end_tangent;
using wire::entry_first;
using wire::entry_last;
using wire::entry_start_tangent;

// Consecutive curves of one sampling mode: S samples per segment (a specialization constant of
// every kernel), or explicit samples (S = 0).
struct run {
  std::size_t first_curve = 0;
  std::size_t end_curve = 0;
  std::uint32_t samples_per_segment = 0;  // 0: explicit samples
  // Totals over the run's curves, to size chunks by what the job holds.
  std::uint64_t entries = 0;  // segments, or samples in explicit mode
  std::uint64_t points = 0;   // packed points (segments plus each curve's extra points)
  std::uint64_t samples = 0;
  std::uint64_t largest_curve_points = 0;
  bool explicit_samples() const noexcept { return samples_per_segment == 0; }
  std::uint64_t curves() const noexcept { return end_curve - first_curve; }
};
std::vector<run> split_runs(const batch& b);

// How much one chunk may hold, in elements of each packed array.
struct chunk_capacity {
  std::uint64_t entries = 0;  // table entries: segments, or samples in explicit mode
  std::uint64_t points = 0;
  std::uint64_t samples = 0;
  std::uint64_t curves = 0;
};

struct capacity_limits {
  std::uint64_t budget_bytes = 0;        // memory one chunk's buffers may take
  std::uint64_t max_elements = 0;        // largest array one binding can address
  std::uint64_t max_entries = 0;         // largest dispatch, in table entries
  std::uint64_t max_chunk_segments = 0;  // caller's cap on entries, 0 = none
  // Whether the chunk's output rows are among its buffers; not where the back end writes them
  // into the caller's memory.
  bool outputs = true;
};

// The capacity of one chunk for a run: its buffers take about budget_bytes in all, shared in
// the proportions the run's curves need, never more than the run itself needs, and never less
// than one segment of one curve (or, for explicit samples, one whole curve).
chunk_capacity compute_capacity(const run& r, int derivatives, const capacity_limits& limits);

// Bytes the packed buffers of a chunk of capacity `c` take.
std::uint64_t capacity_bytes(const chunk_capacity& c, bool explicit_samples, int derivatives);

struct chunk {
  std::size_t first_curve = 0;   // curve of the first entry
  std::uint64_t first_item = 0;  // its first segment (regular) or sample (explicit)
  std::size_t end_curve = 0;     // one past the last curve touched
  std::uint64_t end_item = 0;    // one past the last segment or sample, within curve end_curve - 1
  std::uint64_t entries = 0, points = 0, samples = 0, curves = 0, params = 0;
  std::uint64_t first_row = 0;  // global output row of the first sample
};

// Parameter vectors a curve takes in params[].
std::uint64_t param_count(const curve& c) noexcept;

// Cuts a run into chunks within a capacity, in job order. Throws input_error when a curve with
// explicit samples has more points than one chunk can hold.
class chunk_planner {
 public:
  chunk_planner(const batch& b, const batch_layout& layout, const run& r, const chunk_capacity& capacity);
  bool next(chunk& out);

 private:
  bool next_regular(chunk& out);
  bool next_explicit(chunk& out);
  const batch& batch_;
  const batch_layout& layout_;
  run run_;
  chunk_capacity capacity_;
  std::size_t curve_;
  std::uint64_t item_ = 0;
};

// What the kernels read besides the batch, per curve (empty where unused): the solved tangents
// of natural curves, the (segment, u) of each "at" sample, and the arc-length table from which
// the rows of an arc_length_samples curve are placed as their chunks are packed (never held all
// at once: a curve may ask for a billion). A curve with no table takes its rows from `at`.
struct prepared_inputs {
  std::vector<std::vector<float>> natural_tangents;
  // Curves that use abscissae: their x (closed curves one more) and, where the family computes
  // them (detail::computes_slopes), their slopes dy/dx.
  std::vector<values<double>> x;  // borrowing the curve's own x where they are the same
  std::vector<std::vector<float>> slopes;
  std::vector<std::vector<sample_parameter>> at;
  std::vector<arc_table> arc;
};

// The (segment, u) of samples [first, end) of explicit curve `ci`, in order.
void sample_parameters(const batch& b, const prepared_inputs& prepared, std::size_t ci, std::uint64_t first,
                       std::uint64_t end, sample_parameter* out);

// s = segment + u, with segment = min(floor(s), segments - 1) (docs/JOB_FORMAT.md).
sample_parameter split_parameter(double s, std::uint64_t segments);

struct packed_chunk {
  glm::uvec4* table = nullptr;
  sample_parameter* at = nullptr;  // explicit mode only
  glm::uvec4* curves = nullptr;
  glm::vec4* points = nullptr;
  glm::vec4* point_data = nullptr;
  glm::vec4* params = nullptr;
  float* abscissae = nullptr;        // indexed like points
  sample_parameter* rows = nullptr;  // explicit mode, where not null: each row's (segment, u), in row order
};

// Where each kernel's entries lie in the table: [begin[K], end[K]); and whether any of them
// takes a given end tangent (the shaders read those only in a build that may need them).
// Packed with a group size G, each kernel's section is followed by its group records
// [group_begin[K], group_end[K]): one per G consecutive segments of one curve, none of them the
// curve's last segment nor a segment with a given tangent, laid out as an entry of the first of
// them with no flag bits. A work group of G invocations evaluates each; everything else stays in
// the entries.
struct kernel_ranges {
  std::uint32_t begin[kernel_count] = {};
  std::uint32_t end[kernel_count] = {};
  bool end_tangents[kernel_count] = {};
  std::uint32_t group_begin[kernel_count] = {};
  std::uint32_t group_end[kernel_count] = {};
};

// Point i of `components` floats as a vec4, zero-padded.
glm::vec4 load_point(std::span<const float> values, std::uint32_t components, std::uint64_t i);

// `count` points of `components` floats into vec4s, zero-padded; and back (the first
// `components` of each vec4).
void copy_points(const float* from, std::uint32_t components, std::uint64_t count, glm::vec4* to);
void copy_components(const glm::vec4* from, std::uint32_t components, std::uint64_t count, float* to);

// Writes chunk `c` of run `r` into the packed arrays, with group records of `group` segments
// where `group` is not 0 (S samples per segment only; explicit runs never group). The table
// needs at most c.entries elements either way.
kernel_ranges pack_chunk(const batch& b, const prepared_inputs& prepared, const run& r, const chunk& c,
                         const packed_chunk& out, std::uint32_t group = 0);

}  // namespace vkinterp::detail
