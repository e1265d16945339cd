// CPU twin of shaders/cardinal.comp: cardinal spline with the tension a of Ogniewski's lecture
// on interpolation splines (docs/MATH.md section 1) and knot exponent e (section 4).
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>

#include <glm/common.hpp>

#include "cpu/ieee_math.hpp"
#include "cpu/segment.hpp"

namespace vkinterp::detail::cpu {

namespace {

// VARIANT: 1 any knot exponent, 2 centripetal, 3 chordal.
template <int variant>
float knot_interval(glm::vec4 v, float e) {
  const glm::vec4 a = glm::abs(v);
  const float m = glm::max(glm::max(a.x, a.y), glm::max(a.z, a.w));
  const float r = 1.0f / glm::max(m, 1e-37f);
  const glm::vec4 q = v * r;
  const float dd = q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w;
  const float d = std::sqrt(dd) / r;
  if constexpr (variant == 3) return d;
  const float c = std::sqrt(d);
  if constexpr (variant == 2) return c;
  return ieee_pow(d, e);
}

}  // namespace

// variant 0: uniform knots.
template <int variant>
void cardinal_kernel(const chunk_view& in, const chunk_output& out) {
  for (std::uint32_t l = 0; l < in.table_count; ++l) {
    const segment_ref s = locate_segment(in, l);
    const std::uint32_t p = s.point;
    glm::vec4 pm1 = in.points[p];
    const glm::vec4 p0 = in.points[p + 1];
    glm::vec4 p1 = in.points[p + 2];
    glm::vec4 p2 = in.points[p + 3];
    const float a = s.tension;
    glm::vec4 m0, m1;
    if constexpr (variant == 0) {
      m0 = a * (p1 - pm1);
      m1 = a * (p2 - p0);
    } else {
      const float e = knot_exponent(in, s);
      float d0 = knot_interval<variant>(p0 - pm1, e);
      const float d1 = knot_interval<variant>(p1 - p0, e);
      float d2 = knot_interval<variant>(p2 - p1, e);
      if (d1 == 0.0f) {
        m0 = glm::vec4(0.0f);
        m1 = glm::vec4(0.0f);
        p1 = p0;
      } else {
        if (d0 == 0.0f) {
          pm1 = 2.0f * p0 - p1;
          d0 = d1;
        }
        if (d2 == 0.0f) {
          p2 = 2.0f * p1 - p0;
          d2 = d1;
        }
        const float scale = 2.0f * a * d1;
        m0 = scale * ((p0 - pm1) / d0 - (p1 - pm1) / (d0 + d1) + (p1 - p0) / d1);
        m1 = scale * ((p1 - p0) / d1 - (p2 - p0) / (d1 + d2) + (p2 - p1) / d2);
      }
    }
    apply_end_tangents(in, s, m0, m1);
    emit_hermite(in, out, s, p0, p1, m0, m1);
  }
}

void cardinal(const chunk_view& in, const chunk_output& out) {
  cardinal_kernel<0>(in, out);
}
void cardinal_knots(const chunk_view& in, const chunk_output& out) {
  cardinal_kernel<1>(in, out);
}
void cardinal_centripetal(const chunk_view& in, const chunk_output& out) {
  cardinal_kernel<2>(in, out);
}
void cardinal_chordal(const chunk_view& in, const chunk_output& out) {
  cardinal_kernel<3>(in, out);
}

}  // namespace vkinterp::detail::cpu
