// CPU twin of shaders/hermite_x.comp: curves as functions of abscissae (docs/MATH.md section 14).
#include "cpu/segment.hpp"

namespace vkinterp::detail::cpu {

namespace {

template <bool Linear>
VKINTERP_HOT void store_x(const chunk_view& in, const chunk_output& out, std::uint32_t row, float u, float h,
                          glm::vec4 p0, glm::vec4 p1, glm::vec4 m0, glm::vec4 m1, bool within) {
  const int d = in.derivatives;
  if constexpr (Linear) {
    const float v = 1.0f - u;
    out.position[row] = v * p0 + u * p1;
    if (d >= 1) out.first[row] = (p1 - p0) / h;
    if (d >= 2) out.second[row] = glm::vec4(0.0f);
    return;
  } else {
    const glm::vec4 t0 = m0 * h, t1 = m1 * h;
    const weights w = hermite_weights(u, d);
    const glm::vec4 position = combine(w.w, p0, p1, t0, t1);
    out.position[row] = within ? glm::clamp(position, glm::min(p0, p1), glm::max(p0, p1)) : position;
    if (d >= 1) out.first[row] = combine(w.dw, p0, p1, t0, t1) / h;
    if (d >= 2) {
      const float hh = h * h;
      out.second[row] = combine(w.ddw, p0, p1, t0, t1) / hh;
    }
  }
}

VKINTERP_HOT void store_outside(const chunk_view& in, const chunk_output& out, std::uint32_t row, std::uint32_t mode,
                                glm::vec4 p, glm::vec4 slope, float dx) {
  const int d = in.derivatives;
  if (mode == wire::extrapolate_clamp) {
    out.position[row] = p;
    if (d >= 1) out.first[row] = glm::vec4(0.0f);
  } else {
    out.position[row] = p + slope * dx;
    if (d >= 1) out.first[row] = slope;
  }
  if (d >= 2) out.second[row] = glm::vec4(0.0f);
}

template <bool Linear, bool Search>
void evaluate(const chunk_view& in, const chunk_output& out) {
  const float* x = in.abscissae;
  for (std::uint32_t l = 0; l < in.table_count; ++l) {
    const segment_ref s = locate_segment(in, l);
    if constexpr (Search) {
      const glm::uvec4 record = in.curves[2 * s.curve + 1];
      const std::uint32_t segments = record.z, mode = record.y;
      const std::uint32_t base = s.point;
      const float q = s.u;
      std::uint32_t lo = 0, hi = segments;
      while (hi - lo > 1) {
        const std::uint32_t mid = (lo + hi) >> 1;
        if (x[base + mid] <= q) {
          lo = mid;
        } else {
          hi = mid;
        }
      }
      const std::uint32_t p = base + lo;
      const float x0 = x[p], x1 = x[p + 1];
      const glm::vec4 p0 = in.points[p], p1 = in.points[p + 1];
      const glm::vec4 m0 = Linear ? glm::vec4(0.0f) : in.point_data[p];
      const glm::vec4 m1 = Linear ? glm::vec4(0.0f) : in.point_data[p + 1];
      const float h = x1 - x0;
      const bool below = q<x0, above = q> x1;
      if (mode != wire::extrapolate_cubic && (below || above)) {
        const glm::vec4 chord = (p1 - p0) / h;
        const glm::vec4 slope = Linear ? chord : (above ? m1 : m0);
        store_outside(in, out, s.row, mode, above ? p1 : p0, slope, q - (above ? x1 : x0));
        continue;
      }
      const float u = (q - x0) / h;
      store_x<Linear>(in, out, s.row, u, h, p0, p1, m0, m1,
                      !below && !above && (record.w & wire::curve_flag_bounded) != 0u);
    } else {
      const std::uint32_t p = s.point;
      const glm::vec4 p0 = in.points[p], p1 = in.points[p + 1];
      const glm::vec4 m0 = Linear ? glm::vec4(0.0f) : in.point_data[p];
      const glm::vec4 m1 = Linear ? glm::vec4(0.0f) : in.point_data[p + 1];
      const float h = x[p + 1] - x[p];
      const bool within = !Linear && (in.curves[2 * s.curve + 1].w & wire::curve_flag_bounded) != 0u;
      if (in.explicit_mode()) {
        store_x<Linear>(in, out, s.row, s.u, h, p0, p1, m0, m1, within);
        continue;
      }
      const std::uint32_t S = in.samples_per_segment;
      for (std::uint32_t k = 0; k < S; ++k) {
        store_x<Linear>(in, out, s.row + k, sample_u(in, k), h, p0, p1, m0, m1, within);
      }
      if (s.last) store_x<Linear>(in, out, s.row + S, 1.0f, h, p0, p1, m0, m1, within);
    }
  }
}

}  // namespace

void hermite_x(const chunk_view& in, const chunk_output& out) {
  evaluate<false, false>(in, out);
}
void hermite_x_search(const chunk_view& in, const chunk_output& out) {
  evaluate<false, true>(in, out);
}
void linear_x(const chunk_view& in, const chunk_output& out) {
  evaluate<true, false>(in, out);
}
void linear_x_search(const chunk_view& in, const chunk_output& out) {
  evaluate<true, true>(in, out);
}

}  // namespace vkinterp::detail::cpu
