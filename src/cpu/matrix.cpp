// CPU twin of shaders/matrix.comp: a user-supplied 4x4 basis matrix (docs/MATH.md section 5).
#include "cpu/segment.hpp"

namespace vkinterp::detail::cpu {

void matrix(const chunk_view& in, const chunk_output& out) {
  for (std::uint32_t l = 0; l < in.table_count; ++l) {
    const segment_ref s = locate_segment(in, l);
    const std::uint32_t p = s.point, q = curve_params(in, s);
    emit_matrix(in, out, s, in.params[q], in.params[q + 1], in.params[q + 2], in.params[q + 3], 1.0f, in.points[p],
                in.points[p + 1], in.points[p + 2], in.points[p + 3]);
  }
}

}  // namespace vkinterp::detail::cpu
