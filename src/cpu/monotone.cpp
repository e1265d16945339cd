// CPU twin of shaders/monotone.comp: Steffen's monotone cubic, per component, its positions
// clamped to the range of the segment's two points unless an end tangent is given.
#include <limits>

#include <glm/common.hpp>
#include <glm/vector_relational.hpp>

#include "cpu/segment.hpp"

namespace vkinterp::detail::cpu {

namespace {

glm::vec4 sign_of(glm::vec4 v) {
  return glm::vec4(glm::greaterThan(v, glm::vec4(0.0f))) - glm::vec4(glm::lessThan(v, glm::vec4(0.0f)));
}

glm::vec4 steffen_slope(glm::vec4 before, glm::vec4 after) {
  const glm::vec4 half_mean = glm::abs(before + after) * 0.25f;
  return (sign_of(before) + sign_of(after)) * glm::min(glm::min(glm::abs(before), glm::abs(after)), half_mean);
}

}  // namespace

void monotone(const chunk_view& in, const chunk_output& out) {
  for (std::uint32_t l = 0; l < in.table_count; ++l) {
    const segment_ref s = locate_segment(in, l);
    const std::uint32_t p = s.point;
    const glm::vec4 pm1 = in.points[p], p0 = in.points[p + 1], p1 = in.points[p + 2], p2 = in.points[p + 3];
    const glm::vec4 c0 = p0 - pm1, c1 = p1 - p0, c2 = p2 - p1;
    glm::vec4 m0 = steffen_slope(c0, c1);
    glm::vec4 m1 = steffen_slope(c1, c2);
    apply_end_tangents(in, s, m0, m1);
    const bool given = (s.flags & (entry_start_tangent | entry_end_tangent)) != 0u;
    const glm::vec4 unbounded(std::numeric_limits<float>::infinity());
    emit_hermite_within(in, out, s, p0, p1, m0, m1, given ? -unbounded : glm::min(p0, p1),
                        given ? unbounded : glm::max(p0, p1));
  }
}

}  // namespace vkinterp::detail::cpu
