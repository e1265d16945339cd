// CPU twin of shaders/bspline.comp: the uniform cubic B-spline (docs/MATH.md section 5).
#include "cpu/segment.hpp"

namespace vkinterp::detail::cpu {

void bspline(const chunk_view& in, const chunk_output& out) {
  const glm::vec4 m3(-1.0f, 3.0f, -3.0f, 1.0f), m2(3.0f, -6.0f, 3.0f, 0.0f), m1(-3.0f, 0.0f, 3.0f, 0.0f),
      m0(1.0f, 4.0f, 1.0f, 0.0f);
  for (std::uint32_t l = 0; l < in.table_count; ++l) {
    const segment_ref s = locate_segment(in, l);
    const std::uint32_t p = s.point;
    emit_matrix(in, out, s, m3, m2, m1, m0, 1.0f / 6.0f, in.points[p], in.points[p + 1], in.points[p + 2],
                in.points[p + 3]);
  }
}

}  // namespace vkinterp::detail::cpu
