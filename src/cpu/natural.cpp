// CPU twin of shaders/natural.comp: natural-spline tangents by the (cyclic) Thomas algorithm.
#include "cpu/segment.hpp"

#include <vector>

#include "core/natural_blocks.hpp"

namespace vkinterp::detail::cpu {

namespace {

// A curve's points and abscissae as natural_blocks.hpp's rows read them.
struct arrays {
  const glm::vec4* points;
  const float* x;
  glm::vec4 point(std::int64_t k) const { return points[k]; }
  float abscissa(std::int64_t k) const { return x[k]; }
};

// The Thomas sweep's back substitution over x (d' in, the solution out) with scratch (c', z) of
// the forward sweep, ending in dprev and zprev; on a closed system the Sherman-Morrison
// correction with u = (gamma, 0, ..., 0, c[n-1]) and corner a0 (shaders/natural.comp's order).
void back_substitute(glm::vec4* x, glm::vec4* scratch, int last, bool closed, float a0, float gamma, glm::vec4 dprev,
                     float zprev) {
  glm::vec4 s = dprev;
  float zs = zprev;
  for (int i = last - 1; i >= 0; --i) {
    const glm::vec4 sc = scratch[i];
    const glm::vec4 si = x[i] - sc.x * s;
    const float zi = sc.y - sc.x * zs;
    x[i] = si;
    if (closed) scratch[i] = glm::vec4(sc.x, zi, 0.0f, 0.0f);
    s = si;
    zs = zi;
  }
  if (!closed) return;
  scratch[last] = glm::vec4(0.0f, zprev, 0.0f, 0.0f);
  const glm::vec4 factor = (x[0] + a0 * x[last] / gamma) / (1.0f + scratch[0].y + a0 * scratch[last].y / gamma);
  for (int i = 0; i <= last; ++i) x[i] = x[i] - factor * scratch[i].y;
}

}  // namespace

void natural_tangents(const glm::vec4* points, std::uint32_t n, bool closed, const glm::vec4* end_tangents,
                      glm::vec4* tangents, glm::vec4* scratch) {
  const int last = static_cast<int>(n) - 1;
  auto point = [&](int i) { return points[(i + static_cast<int>(n)) % static_cast<int>(n)]; };
  const float gamma = -4.0f;
  float cprev = 0.0f, zprev = 0.0f;
  glm::vec4 dprev(0.0f);
  for (int i = 0; i <= last; ++i) {
    float lower = i == 0 ? 0.0f : 1.0f;
    float upper = i == last ? 0.0f : 1.0f;
    float diag = 4.0f;
    glm::vec4 rhs = 3.0f * (point(i + 1) - point(i - 1));
    float zrhs = 0.0f;
    if (closed) {
      if (i == 0) diag = 4.0f - gamma, zrhs = gamma;
      if (i == last) diag = 4.0f - 1.0f / gamma, zrhs = 1.0f;
    } else if (end_tangents && (i == 0 || i == last)) {
      lower = 0.0f;
      upper = 0.0f;
      diag = 1.0f;
      rhs = end_tangents[i == 0 ? 0 : 1];
    } else if (i == 0) {
      diag = 2.0f;
      rhs = 3.0f * (point(1) - point(0));
    } else if (i == last) {
      diag = 2.0f;
      rhs = 3.0f * (point(last) - point(last - 1));
    }
    const float m = diag - lower * cprev;
    const float c = upper / m;
    const glm::vec4 d = (rhs - lower * dprev) / m;
    const float z = (zrhs - lower * zprev) / m;
    scratch[i] = glm::vec4(c, z, 0.0f, 0.0f);
    tangents[i] = d;
    cprev = c;
    dprev = d;
    zprev = z;
  }
  back_substitute(tangents, scratch, last, closed, 1.0f, gamma, dprev, zprev);
}

// On abscissae: SciPy's CubicSpline system in the slopes (docs/MATH.md section 14), row i
// a[i] s[i-1] + b[i] s[i] + c[i] s[i+1] = r[i] (core/natural_blocks.hpp's abscissa_rows), solved
// like the uniform one. x holds n floats (a closed curve's n + 1).
void natural_slopes(const glm::vec4* points, const float* x, std::uint32_t n, bool closed, const natural_ends& ends,
                    glm::vec4* slopes, glm::vec4* scratch) {
  const int count = static_cast<int>(n), last = count - 1;
  const arrays src{points, x};
  const abscissa_rows<arrays> equation{src, count, closed, ends};
  if (!closed && ends.not_a_knot[0] && ends.not_a_knot[1] && n <= 3) {  // a line or a parabola
    if (n == 2) {
      slopes[0] = slopes[1] = equation.chord(0);
      return;
    }
    const float h0 = equation.width(0), h1 = equation.width(1);
    const glm::vec4 s0 = equation.chord(0), s1 = equation.chord(1);
    const glm::vec4 m = (h0 * s1 + h1 * s0) / (h0 + h1);
    slopes[0] = 2.0f * s0 - m;
    slopes[1] = m;
    slopes[2] = 2.0f * s1 - m;
    return;
  }
  // A closed curve's corners a[0] (row 0, on s[n-1]) and c[n-1] (row n-1, on s[0]) go to the
  // Sherman-Morrison correction, u = (gamma, 0, ..., 0, c[n-1]).
  const natural_row first = equation(0), final_row = equation(last);
  const float gamma = -first.b;
  float cprev = 0.0f, zprev = 0.0f;
  glm::vec4 dprev(0.0f);
  for (int i = 0; i <= last; ++i) {
    const natural_row e = i == 0 ? first : i == last ? final_row : equation(i);
    float lower = i == 0 ? 0.0f : e.a;
    float upper = i == last ? 0.0f : e.c;
    float diag = e.b;
    float zrhs = 0.0f;
    if (closed && i == 0) diag = e.b - gamma, zrhs = gamma;
    if (closed && i == last) diag = e.b - first.a * e.c / gamma, zrhs = e.c;
    const float m = diag - lower * cprev;
    const float c = upper / m;
    const glm::vec4 d = (e.r - lower * dprev) / m;
    const float z = (zrhs - lower * zprev) / m;
    scratch[i] = glm::vec4(c, z, 0.0f, 0.0f);
    slopes[i] = d;
    cprev = c;
    dprev = d;
    zprev = z;
  }
  back_substitute(slopes, scratch, last, closed, first.a, gamma, dprev, zprev);
}

namespace {

template <class Rows>
void solve_in_blocks(const Rows& rows, const natural_block_layout& layout, glm::vec4* out) {
  std::vector<block_reduction> reductions(layout.count);
  for (std::uint64_t k = 0; k < layout.count; ++k) {
    reductions[k] = reduce_block(rows, layout.first_row(k), layout.last_row(k));
  }
  const std::vector<glm::vec4> sep = solve_separators(layout, reductions, separator_rows(layout, rows));
  std::vector<float> scratch;
  for (std::uint64_t k = 0; k < layout.count; ++k) {
    const std::int64_t s = layout.first_row(k), e = layout.last_row(k);
    scratch.resize(static_cast<std::size_t>(e - s + 1));
    solve_block(rows, s, e, left_of(layout, sep, k), right_of(layout, sep, k), out + s, scratch.data());
  }
  for (std::uint64_t k = layout.first_separator(); k < layout.count; ++k) {
    out[layout.separator(k)] = sep[k - layout.first_separator()];
  }
}

}  // namespace

void natural_in_blocks(const glm::vec4* points, const float* x, std::uint64_t n, bool closed, const natural_ends& ends,
                       glm::vec4* tangents) {
  const arrays src{points, x};
  const natural_block_layout layout(n, closed);
  const auto count = static_cast<std::int64_t>(n);
  if (x) {
    solve_in_blocks(abscissa_rows<arrays>{src, count, closed, ends}, layout, tangents);
  } else {
    solve_in_blocks(uniform_rows<arrays>{src, count, closed, ends}, layout, tangents);
  }
}

}  // namespace vkinterp::detail::cpu
