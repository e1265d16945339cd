// CPU twin of shaders/hermite.comp: Hermite segments with tangents given per point
// (docs/MATH.md section 2), or solved for natural splines (section 5).
#include "cpu/segment.hpp"

namespace vkinterp::detail::cpu {

void hermite(const chunk_view& in, const chunk_output& out) {
  for (std::uint32_t l = 0; l < in.table_count; ++l) {
    const segment_ref s = locate_segment(in, l);
    const std::uint32_t p = s.point;
    emit_hermite(in, out, s, in.points[p], in.points[p + 1], in.point_data[p], in.point_data[p + 1]);
  }
}

}  // namespace vkinterp::detail::cpu
