#include "core/chunking.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <span>
#include <utility>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <fmt/format.h>

#include "core/abscissae.hpp"
#include "core/evaluator_support.hpp"
#include "vkinterp/error.hpp"

namespace vkinterp::detail {

kernel_id kernel_for(const curve& c) noexcept {
  if (c.uses_abscissae()) {
    const bool search = !c.at_x.empty();
    if (c.type == curve_type::linear) return search ? kernel_id::linear_x_search : kernel_id::linear_x;
    return search ? kernel_id::hermite_x_search : kernel_id::hermite_x;
  }
  switch (c.type) {
    case curve_type::linear:
      return kernel_id::linear;
    case curve_type::cardinal:
      if (c.exponent == 0.0f) return kernel_id::cardinal;
      if (c.exponent == 0.5f) return kernel_id::cardinal_centripetal;
      if (c.exponent == 1.0f) return kernel_id::cardinal_chordal;
      return kernel_id::cardinal_knots;
    case curve_type::hermite:
    case curve_type::natural:
      return kernel_id::hermite;
    case curve_type::bspline:
      return kernel_id::bspline;
    case curve_type::matrix:
      return kernel_id::matrix;
    case curve_type::kochanek_bartels:
      return kernel_id::kochanek_bartels;
    case curve_type::monotone:
      return kernel_id::monotone;
    case curve_type::pchip:  // these use abscissae (above)
    case curve_type::akima:
    case curve_type::makima:
      break;
  }
  return kernel_id::hermite_x;
}

std::uint64_t param_count(const curve& c) noexcept {
  if (c.type == curve_type::matrix) return 4;
  return effective_end(c.type, c.end) == end_condition::tangents ? 2 : 0;
}

sample_parameter split_parameter(double s, std::uint64_t segments) {
  const auto j = static_cast<std::uint32_t>(std::min<double>(std::floor(s), static_cast<double>(segments - 1)));
  return {j, static_cast<float>(s - j)};
}

std::vector<run> split_runs(const batch& b) {
  std::vector<run> runs;
  for (std::size_t i = 0; i < b.curves.size(); ++i) {
    const curve& c = b.curves[i];
    const std::uint32_t S = c.explicit_samples() ? 0 : c.samples_per_segment;
    if (runs.empty() || runs.back().samples_per_segment != S) {
      runs.push_back({i, i + 1, S});
    } else {
      runs.back().end_curve = i + 1;
    }
    run& r = runs.back();
    const std::uint64_t points = c.segment_count() + extra_points(kernel_for(c));
    r.entries += S ? c.segment_count() : c.sample_count();
    r.points += points;
    r.samples += c.sample_count();
    r.largest_curve_points = std::max(r.largest_curve_points, points);
  }
  return runs;
}

namespace {

// Bytes per element of the packed arrays (the GPU's buffers have the same sizes).
constexpr std::uint64_t entry_bytes = 16, parameter_bytes = 8, curve_bytes = 2 * 16 + 4 * 16, point_bytes = 2 * 16 + 4;

}  // namespace

std::uint64_t capacity_bytes(const chunk_capacity& c, bool explicit_samples, int derivatives) {
  return c.entries * (entry_bytes + (explicit_samples ? parameter_bytes : 0)) + c.curves * curve_bytes +
         c.points * point_bytes + c.samples * sizeof(glm::vec4) * (1 + static_cast<std::uint64_t>(derivatives));
}

chunk_capacity compute_capacity(const run& r, int derivatives, const capacity_limits& limits) {
  const bool explicit_mode = r.explicit_samples();
  const std::uint64_t S = r.samples_per_segment;
  const double entries_total = static_cast<double>(std::max<std::uint64_t>(r.entries, 1));
  // What one entry needs on average in this run, with a quarter more for the chunk edges.
  const double per_points = 1.25 * static_cast<double>(r.points) / entries_total;
  const double per_curves = 1.25 * static_cast<double>(r.curves()) / entries_total;
  const double per_samples = 1.25 * static_cast<double>(r.samples) / entries_total;
  const double per_entry = static_cast<double>(entry_bytes + (explicit_mode ? parameter_bytes : 0)) +
                           per_curves * curve_bytes + per_points * point_bytes +
                           (limits.outputs ? per_samples * sizeof(glm::vec4) * (1.0 + derivatives) : 0.0);
  std::uint64_t entries = static_cast<std::uint64_t>(static_cast<double>(limits.budget_bytes) / per_entry);
  entries = std::clamp<std::uint64_t>(entries, 1, std::max<std::uint64_t>(r.entries, 1));
  entries = std::min(entries, std::max<std::uint64_t>(1, limits.max_entries));
  if (limits.max_chunk_segments) entries = std::min(entries, limits.max_chunk_segments);
  entries = std::min<std::uint64_t>(entries, entry_curve_mask);

  const auto scaled = [&](double per) { return static_cast<std::uint64_t>(per * static_cast<double>(entries)) + 1; };
  // The smallest chunk: one segment of the widest kernel, or one whole curve's points.
  const std::uint64_t min_points = explicit_mode ? r.largest_curve_points : 4;
  const std::uint64_t min_samples = explicit_mode ? 1 : S + 1;
  chunk_capacity c;
  c.entries = entries;
  c.points = std::clamp<std::uint64_t>(scaled(per_points), min_points, std::max(r.points, min_points));
  c.samples = std::clamp<std::uint64_t>(scaled(per_samples), min_samples, std::max(r.samples, min_samples));
  c.curves = std::clamp<std::uint64_t>(scaled(per_curves), 1, std::max<std::uint64_t>(r.curves(), 1));
  if (!explicit_mode) c.samples = std::min(c.samples, entries * (S + 1));
  c.samples = std::min(c.samples, std::max(limits.max_elements, min_samples));
  c.points = std::min(c.points, std::max(limits.max_elements, min_points));
  return c;
}

chunk_planner::chunk_planner(const batch& b, const batch_layout& layout, const run& r, const chunk_capacity& capacity)
    : batch_(b), layout_(layout), run_(r), capacity_(capacity), curve_(r.first_curve) {}

bool chunk_planner::next(chunk& out) {
  if (curve_ >= run_.end_curve) return false;
  out = chunk{};
  out.first_curve = curve_;
  out.first_item = item_;
  out.first_row = layout_.first_sample(curve_) + (run_.explicit_samples() ? item_ : item_ * run_.samples_per_segment);
  if (!(run_.explicit_samples() ? next_explicit(out) : next_regular(out)) || out.entries == 0) {
    throw error("internal error: a chunk's capacity cannot hold one segment");
  }
  return true;
}

bool chunk_planner::next_regular(chunk& out) {
  const std::uint64_t S = run_.samples_per_segment;
  while (curve_ < run_.end_curve && out.curves < capacity_.curves) {
    const curve& cv = batch_.curves[curve_];
    const std::uint64_t ghosts = extra_points(kernel_for(cv));
    const std::uint64_t remaining = cv.segment_count() - item_;
    std::uint64_t t = std::min(remaining, capacity_.entries - out.entries);
    const std::uint64_t point_room = capacity_.points - out.points;
    t = std::min(t, point_room > ghosts ? point_room - ghosts : 0);
    t = std::min(t, (capacity_.samples - out.samples) / S);
    // The curve's closing sample at u = 1 needs one more row.
    if (t == remaining && t > 0 && out.samples + t * S + 1 > capacity_.samples) --t;
    if (t == 0) break;
    const bool closes = t == remaining;
    out.entries += t;
    out.points += t + ghosts;
    out.samples += t * S + (closes ? 1 : 0);
    out.curves += 1;
    out.params += param_count(cv);
    out.end_curve = curve_ + 1;
    out.end_item = item_ + t;
    if (!closes) {
      item_ += t;
      break;
    }
    ++curve_;
    item_ = 0;
  }
  return true;
}

bool chunk_planner::next_explicit(chunk& out) {
  while (curve_ < run_.end_curve && out.curves < capacity_.curves) {
    const curve& cv = batch_.curves[curve_];
    const std::uint64_t points = cv.segment_count() + extra_points(kernel_for(cv));
    if (points > capacity_.points) {
      throw input_error(
          fmt::format("curve {}: its {} points do not fit in one chunk ({} points) as explicit "
                      "samples need; raise the memory budget or use samples_per_segment",
                      curve_, cv.point_count(), capacity_.points));
    }
    if (out.points + points > capacity_.points) break;
    const std::uint64_t remaining = cv.sample_count() - item_;
    const std::uint64_t t = std::min({remaining, capacity_.entries - out.entries, capacity_.samples - out.samples});
    if (t == 0) break;
    out.entries += t;
    out.points += points;
    out.samples += t;
    out.curves += 1;
    out.params += param_count(cv);
    out.end_curve = curve_ + 1;
    out.end_item = item_ + t;
    if (t < remaining) {
      item_ += t;
      break;
    }
    ++curve_;
    item_ = 0;
  }
  return true;
}

glm::vec4 load_point(std::span<const float> values, std::uint32_t components, std::uint64_t i) {
  glm::vec4 v(0.0f);
  for (std::uint32_t k = 0; k < components; ++k) v[k] = values[i * components + k];
  return v;
}

namespace {

// Point i of a curve, i in -1..n+1: wrapped on closed curves, ghosts beyond open ends.
glm::vec4 extended_point(const curve& c, std::int64_t i) {
  const auto n = static_cast<std::int64_t>(c.point_count());
  if (c.closed) return load_point(c.points, c.components, static_cast<std::uint64_t>((i % n + n) % n));
  if (i >= 0 && i < n) return load_point(c.points, c.components, static_cast<std::uint64_t>(i));
  const glm::vec4 e = load_point(c.points, c.components, i < 0 ? 0 : n - 1);
  if (effective_end(c.type, c.end) == end_condition::duplicate) return e;
  return 2.0f * e - load_point(c.points, c.components, i < 0 ? 1 : n - 2);
}

// Whether the kernels read per-point data for this curve.
bool has_point_data(const curve& c) {
  if (c.uses_abscissae()) return c.type != curve_type::linear;  // the slopes
  return c.type == curve_type::hermite || c.type == curve_type::natural || c.type == curve_type::kochanek_bartels;
}

// Monotone and PCHIP curves with abscissae stay within each segment's two points in exact
// arithmetic (unless given end tangents); the kernel clamps away the rounding that could leave
// by an ULP.
std::uint32_t bounded_flag(const curve& c) {
  const bool bounded = (c.type == curve_type::monotone && effective_end(c.type, c.end) != end_condition::tangents) ||
                       c.type == curve_type::pchip;
  return c.uses_abscissae() && bounded ? wire::curve_flag_bounded : 0u;
}

// The curve record's second word: the knot exponent's bits, or for curves with abscissae how
// a query outside them is evaluated (periodic queries arrive wrapped; errors were refused).
std::uint32_t exponent_word(const curve& c) {
  if (!c.uses_abscissae()) return std::bit_cast<std::uint32_t>(c.exponent);
  switch (effective_extrapolation(c)) {
    case extrapolation::linear:
      return wire::extrapolate_linear;
    case extrapolation::cubic:
      return wire::extrapolate_cubic;
    default:
      return wire::extrapolate_clamp;
  }
}

// Per-point data of point i, wrapped like the points; ghosts take their end point's.
glm::vec4 extended_data(const curve& c, const prepared_inputs& prepared, std::size_t ci, std::int64_t i) {
  const auto n = static_cast<std::int64_t>(c.point_count());
  const auto j = static_cast<std::uint64_t>(c.closed ? (i % n + n) % n : std::clamp<std::int64_t>(i, 0, n - 1));
  if (computes_slopes(c)) return load_point(prepared.slopes[ci], c.components, j);
  switch (c.type) {
    case curve_type::hermite:
      return load_point(c.tangents, c.components, j);
    case curve_type::natural:
      return load_point(prepared.natural_tangents[ci], c.components, j);
    case curve_type::kochanek_bartels:
      return glm::vec4(c.tcb[3 * j], c.tcb[3 * j + 1], c.tcb[3 * j + 2], 0.0f);
    default:
      return glm::vec4(0.0f);
  }
}

// The per-point data array of a curve that has one, and its floats per point.
std::pair<const float*, std::uint32_t> point_data_source(const curve& c, const prepared_inputs& prepared,
                                                         std::size_t ci) {
  if (computes_slopes(c)) return {prepared.slopes[ci].data(), c.components};
  switch (c.type) {
    case curve_type::hermite:
      return {c.tangents.data(), c.components};
    case curve_type::natural:
      return {prepared.natural_tangents[ci].data(), c.components};
    default:  // Kochanek-Bartels: (t, c, b)
      return {c.tcb.data(), 3u};
  }
}

// The flags of a table entry: the curve's first / last segment, and whether a given tangent
// replaces the computed one there.
std::uint32_t entry_bits(bool first, bool last, bool end_tangents) {
  return (first ? entry_first : 0u) | (last ? entry_last : 0u) | (first && end_tangents ? entry_start_tangent : 0u) |
         (last && end_tangents ? entry_end_tangent : 0u);
}

// The segments of [ib, ie) (of a curve with `segments`) that group records cover: from the
// first that is neither the last nor one with a given start tangent, whole groups only.
struct grouped_span {
  std::uint64_t first = 0;  // the first grouped segment
  std::uint64_t groups = 0;
};
grouped_span grouped(std::uint64_t ib, std::uint64_t ie, std::uint64_t segments, bool end_tangents,
                     std::uint32_t group) {
  if (group == 0 || ie <= ib) return {};
  const std::uint64_t gb = ib == 0 && end_tangents ? 1 : ib;
  const std::uint64_t ge = ie == segments ? ie - 1 : ie;
  return {gb, ge > gb ? (ge - gb) / group : 0};
}

}  // namespace

// The copies and scans below run over every point of a job (the GPU path copies and scans in
// one pass while packing; validate() scans), so they are written for SSE2, the x86-64 baseline,
// with plain loops elsewhere. With the sign bit cleared no value reaches 2^31, so a signed
// maximum (pcmpgtd) orders the bits as an unsigned one would.
namespace {

std::uint32_t magnitude_bits(float v) {
  return std::bit_cast<std::uint32_t>(v) & 0x7fffffffu;
}

#if defined(__SSE2__)
__m128i max_epi32(__m128i a, __m128i b) {
  const __m128i greater = _mm_cmpgt_epi32(b, a);
  return _mm_or_si128(_mm_and_si128(greater, b), _mm_andnot_si128(greater, a));
}
__m128i magnitudes(__m128 v) {
  return _mm_and_si128(_mm_castps_si128(v), _mm_set1_epi32(0x7fffffff));
}
std::uint32_t largest_lane(__m128i v) {
  alignas(16) std::int32_t lanes[4];
  _mm_store_si128(reinterpret_cast<__m128i*>(lanes), v);
  return static_cast<std::uint32_t>(std::max(std::max(lanes[0], lanes[1]), std::max(lanes[2], lanes[3])));
}

// Three-float points into vec4 rows, four points (three loads) at a time. Returns the points
// done (a multiple of four).
std::uint64_t copy_xyz(const float* from, std::uint64_t count, glm::vec4* to) {
  const __m128 keep_xyz = _mm_castsi128_ps(_mm_set_epi32(0, -1, -1, -1));
  std::uint64_t i = 0;
  for (; i + 4 <= count; i += 4) {
    const float* f = from + 3 * i;
    const __m128 a = _mm_loadu_ps(f);                                 // x0 y0 z0 x1
    const __m128 b = _mm_loadu_ps(f + 4);                             // y1 z1 x2 y2
    const __m128 c = _mm_loadu_ps(f + 8);                             // z2 x3 y3 z3
    const __m128 x1 = _mm_shuffle_ps(a, b, _MM_SHUFFLE(1, 0, 3, 3));  // x1 x1 y1 z1
    float* t = &to[i].x;
    _mm_storeu_ps(t, _mm_and_ps(a, keep_xyz));
    _mm_storeu_ps(t + 4, _mm_and_ps(_mm_shuffle_ps(x1, x1, _MM_SHUFFLE(0, 3, 2, 0)), keep_xyz));
    _mm_storeu_ps(t + 8, _mm_and_ps(_mm_shuffle_ps(b, c, _MM_SHUFFLE(0, 0, 3, 2)), keep_xyz));
    _mm_storeu_ps(t + 12, _mm_and_ps(_mm_shuffle_ps(c, c, _MM_SHUFFLE(0, 3, 2, 1)), keep_xyz));
  }
  return i;
}
#endif

}  // namespace

std::uint32_t max_magnitude_bits(const float* v, std::uint64_t count) {
  std::uint32_t largest = 0;
  std::uint64_t i = 0;
#if defined(__SSE2__)
  __m128i m0 = _mm_setzero_si128(), m1 = m0, m2 = m0, m3 = m0;
  for (; i + 16 <= count; i += 16) {
    m0 = max_epi32(m0, magnitudes(_mm_loadu_ps(v + i)));
    m1 = max_epi32(m1, magnitudes(_mm_loadu_ps(v + i + 4)));
    m2 = max_epi32(m2, magnitudes(_mm_loadu_ps(v + i + 8)));
    m3 = max_epi32(m3, magnitudes(_mm_loadu_ps(v + i + 12)));
  }
  largest = largest_lane(max_epi32(max_epi32(m0, m1), max_epi32(m2, m3)));
#endif
  for (; i < count; ++i) largest = std::max(largest, magnitude_bits(v[i]));
  return largest;
}

void copy_points(const float* from, std::uint32_t components, std::uint64_t count, glm::vec4* to) {
  switch (components) {
    case 1:
      for (std::uint64_t i = 0; i < count; ++i) to[i] = glm::vec4(from[i], 0.0f, 0.0f, 0.0f);
      break;
    case 2:
      for (std::uint64_t i = 0; i < count; ++i) to[i] = glm::vec4(from[2 * i], from[2 * i + 1], 0.0f, 0.0f);
      break;
    case 3: {
      std::uint64_t i = 0;
#if defined(__SSE2__)
      i = copy_xyz(from, count, to);
#endif
      for (; i < count; ++i) to[i] = glm::vec4(from[3 * i], from[3 * i + 1], from[3 * i + 2], 0.0f);
      break;
    }
    default:
      // memcpy's pointers may not be null even for no bytes, and an empty vector's data() may be.
      if (count > 0) std::memcpy(to, from, count * sizeof(glm::vec4));
      break;
  }
}

void copy_components(const glm::vec4* from, std::uint32_t components, std::uint64_t count, float* to) {
  switch (components) {
    case 1:
      for (std::uint64_t i = 0; i < count; ++i) to[i] = from[i].x;
      break;
    case 2:
      for (std::uint64_t i = 0; i < count; ++i) to[2 * i] = from[i].x, to[2 * i + 1] = from[i].y;
      break;
    case 3:
      for (std::uint64_t i = 0; i < count; ++i)
        to[3 * i] = from[i].x, to[3 * i + 1] = from[i].y, to[3 * i + 2] = from[i].z;
      break;
    default:
      // memcpy's pointers may not be null even for no bytes, and an empty vector's data() may be.
      if (count > 0) std::memcpy(to, from, count * sizeof(glm::vec4));
      break;
  }
}

void sample_parameters(const batch& b, const prepared_inputs& prepared, std::size_t ci, std::uint64_t first,
                       std::uint64_t end, sample_parameter* out) {
  const curve& c = b.curves[ci];
  if (ci < prepared.arc.size() && !prepared.arc[ci].cumulative.empty()) {
    arc_placer(c, prepared.arc[ci], c.arc_length_samples).place(first, end, out);
    return;
  }
  const std::vector<sample_parameter>& at = prepared.at[ci];
  std::copy(at.begin() + static_cast<std::ptrdiff_t>(first), at.begin() + static_cast<std::ptrdiff_t>(end), out);
}

kernel_ranges pack_chunk(const batch& b, const prepared_inputs& prepared, const run& r, const chunk& c,
                         const packed_chunk& out, std::uint32_t group) {
  const bool explicit_mode = r.explicit_samples();
  const std::uint64_t S = r.samples_per_segment;
  if (explicit_mode) group = 0;
  auto span_of = [&](const curve& cv, std::uint64_t ib, std::uint64_t ie) {
    return grouped(ib, ie, cv.segment_count(), effective_end(cv.type, cv.end) == end_condition::tangents, group);
  };
  auto item_range = [&](std::size_t ci) {
    const curve& cv = b.curves[ci];
    const std::uint64_t end = explicit_mode ? cv.sample_count() : cv.segment_count();
    return std::pair<std::uint64_t, std::uint64_t>{ci == c.first_curve ? c.first_item : 0,
                                                   ci + 1 == c.end_curve ? c.end_item : end};
  };

  // Each kernel's entries are contiguous; count them to place the sections.
  kernel_ranges ranges;
  std::uint32_t count[kernel_count] = {}, groups[kernel_count] = {};
  for (std::size_t ci = c.first_curve; ci < c.end_curve; ++ci) {
    const curve& cv = b.curves[ci];
    const auto [ib, ie] = item_range(ci);
    const auto k = static_cast<int>(kernel_for(cv));
    const grouped_span g = span_of(cv, ib, ie);
    count[k] += static_cast<std::uint32_t>(ie - ib - g.groups * group);
    groups[k] += static_cast<std::uint32_t>(g.groups);
  }
  std::uint32_t next[kernel_count], next_group[kernel_count];
  for (std::size_t k = 0, at = 0; k < kernel_count; ++k) {
    ranges.begin[k] = next[k] = static_cast<std::uint32_t>(at);
    at += count[k];
    ranges.end[k] = ranges.group_begin[k] = next_group[k] = static_cast<std::uint32_t>(at);
    at += groups[k];
    ranges.group_end[k] = static_cast<std::uint32_t>(at);
  }

  std::uint64_t pt = 0, row = 0, q = 0;
  std::vector<sample_parameter> placed;  // one curve's explicit rows in this chunk
  for (std::size_t ci = c.first_curve; ci < c.end_curve; ++ci) {
    const curve& cv = b.curves[ci];
    const kernel_id kernel = kernel_for(cv);
    const auto k = static_cast<int>(kernel);
    const auto lc = static_cast<std::uint32_t>(ci - c.first_curve);
    const std::uint64_t segments = cv.segment_count();
    const auto [ib, ie] = item_range(ci);
    const bool end_tangents = effective_end(cv.type, cv.end) == end_condition::tangents;
    if (end_tangents && ib < ie) ranges.end_tangents[k] = true;
    out.curves[2 * lc] = glm::uvec4(next[k], static_cast<std::uint32_t>(pt), static_cast<std::uint32_t>(row),
                                    static_cast<std::uint32_t>(q));
    const auto tension = std::bit_cast<std::uint32_t>(cv.tension);
    out.curves[2 * lc + 1] = glm::uvec4(tension, exponent_word(cv), static_cast<std::uint32_t>(segments),
                                        (end_tangents ? flag_start_tangent | flag_end_tangent : 0u) | bounded_flag(cv));

    // The points the entries read: a window of segments, or the whole curve for explicit samples.
    std::uint64_t jb = ib, je = ie;
    if (explicit_mode) {
      placed.resize(ie - ib);
      sample_parameters(b, prepared, ci, ib, ie, placed.data());
      if (out.rows) std::copy(placed.begin(), placed.end(), out.rows + row);
      for (std::uint64_t i = ib; i < ie; ++i) {
        const std::uint32_t j = placed[i - ib].segment;
        out.at[next[k]] = placed[i - ib];
        out.table[next[k]++] = glm::uvec4(static_cast<std::uint32_t>(pt) + j, static_cast<std::uint32_t>(row + i - ib),
                                          lc | entry_bits(j == 0, j + 1 == segments, end_tangents), tension);
      }
      row += ie - ib;
      jb = 0;
      je = segments;
    } else {
      const grouped_span g = span_of(cv, ib, ie);
      const std::uint64_t grouped_end = g.first + g.groups * group;
      // (An init-capture: clang 14 cannot capture a structured binding.)
      auto entry = [&, first_segment = ib](std::uint64_t j, std::uint32_t bits) {
        return glm::uvec4(static_cast<std::uint32_t>(pt + j - first_segment),
                          static_cast<std::uint32_t>(row + (j - first_segment) * S), lc | bits, tension);
      };
      for (std::uint64_t j = ib; j < ie; ++j) {
        if (j == g.first && g.groups > 0) {
          for (std::uint64_t i = 0; i < g.groups; ++i) out.table[next_group[k]++] = entry(j + i * group, 0u);
          j = grouped_end - 1;
          continue;
        }
        out.table[next[k]++] = entry(j, entry_bits(j == 0, j + 1 == segments, end_tangents));
      }
      row += (ie - ib) * S + (ie == segments ? 1 : 0);
    }
    const bool neighbours = reads_neighbours(kernel);
    const auto first = static_cast<std::int64_t>(jb) - (neighbours ? 1 : 0);
    const auto last = static_cast<std::int64_t>(je) + (neighbours ? 1 : 0);
    // Points inside an open curve copy straight across (the bulk of the work); ghosts and
    // wrapped neighbours go through extended_point.
    const auto n = static_cast<std::int64_t>(cv.point_count());
    const std::int64_t inner_first = cv.closed ? last + 1 : std::max<std::int64_t>(first, 0);
    const std::int64_t inner_last = cv.closed ? last : std::min<std::int64_t>(last, n - 1);
    for (std::int64_t i = first; i <= last; ++i) {
      if (i == inner_first) {
        const float* from = cv.points.data() + inner_first * cv.components;
        const auto inner = static_cast<std::uint64_t>(inner_last - inner_first + 1);
        copy_points(from, cv.components, inner, out.points + pt);
        pt += inner;
        i = inner_last;
        continue;
      }
      out.points[pt++] = extended_point(cv, i);
    }
    if (out.abscissae && cv.uses_abscissae()) {
      // x[first..last]: kernels with abscissae read no neighbours, and a closed curve's x holds
      // its closing abscissa x[n].
      const values<double>& x = prepared.x[ci];
      float* to = out.abscissae + (pt - static_cast<std::uint64_t>(last - first + 1));
      for (std::int64_t i = first; i <= last; ++i) *to++ = static_cast<float>(x[static_cast<std::size_t>(i)]);
    }
    if (has_point_data(cv)) {
      std::uint64_t at = pt - static_cast<std::uint64_t>(last - first + 1);
      const auto [data, stride] = point_data_source(cv, prepared, ci);
      for (std::int64_t i = first; i <= last; ++i) {
        if (i == inner_first) {
          const auto inner = static_cast<std::uint64_t>(inner_last - inner_first + 1);
          copy_points(data + inner_first * stride, stride, inner, out.point_data + at);
          at += inner;
          i = inner_last;
          continue;
        }
        out.point_data[at++] = extended_data(cv, prepared, ci, i);
      }
    }

    if (cv.type == curve_type::matrix) {
      for (int i = 0; i < 4; ++i) {
        out.params[q++] = glm::vec4(cv.matrix[4 * i], cv.matrix[4 * i + 1], cv.matrix[4 * i + 2], cv.matrix[4 * i + 3]);
      }
    } else if (end_tangents) {
      out.params[q++] = load_point(cv.end_tangents, cv.components, 0);
      out.params[q++] = load_point(cv.end_tangents, cv.components, 1);
    }
  }
  return ranges;
}

}  // namespace vkinterp::detail
