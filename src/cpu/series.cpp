// CPU twin of shaders/series.comp: the same operations in the same order (no contraction).
#include "cpu/series.hpp"

#include <algorithm>

namespace vkinterp::detail::cpu {

void series_solve(const series_basis& basis, std::uint64_t s, float* m) {
  const std::uint64_t n = basis.n;
  const float* y = basis.y + s * n;
  const glm::vec4* r = basis.rows.data();
  float before = y[1] - y[0], after = y[2] - y[1];  // D[j], D[j + 1] of the row
  float t = r[0].x * before + r[0].y * after;
  float d = t + basis.e_first * basis.end_values[2 * s];
  m[0] = d;
  for (std::uint64_t i = 1; i + 1 < n; ++i) {
    if (i > 1) {
      before = after;
      after = y[i + 1] - y[i];
    }
    t = r[i].x * before + r[i].y * after;
    d = t - r[i].z * d;
    m[i] = d;
  }
  t = r[n - 1].x * before + r[n - 1].y * after;
  t = t + basis.e_last * basis.end_values[2 * s + 1];
  d = t - r[n - 1].z * d;
  m[n - 1] = d;
  for (std::uint64_t i = n - 1; i-- > 0;) {
    d = m[i] - r[i].w * d;
    m[i] = d;
  }
}

void series_evaluate(const series_plan& plan, const float* y, const float* m, float* out) {
  for (std::uint64_t q = 0; q < plan.queries; ++q) {
    const std::uint32_t word = plan.interval[q];
    const std::uint32_t j = word & ~series_bounded_bit;
    const glm::vec4 w = plan.weights[q];
    const float y0 = y[j], y1 = y[j + 1];
    float v = w.x * y0 + w.y * y1 + w.z * m[j] + w.w * m[j + 1];
    if ((word & series_bounded_bit) != 0u) {
      // std::clamp(v, std::min(y0, y1), std::max(y0, y1)), written on values so that the
      // compiler makes minss and maxss of it, not branches on the data.
      const float lo = y1 < y0 ? y1 : y0, hi = y0 < y1 ? y1 : y0;
      v = v < lo ? lo : v;
      v = hi < v ? hi : v;
    }
    out[q] = v;
  }
}

}  // namespace vkinterp::detail::cpu
