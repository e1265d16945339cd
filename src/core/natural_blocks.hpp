#pragma once
// Long natural splines solved in blocks (docs/MATH.md section 5, "Long curves"): a curve of at
// least natural_block_min_points points is cut by separator rows into blocks of about
// natural_block_rows rows. Each block, on its own (an invocation, shaders/natural.comp's
// reduce and solve builds), expresses its first and last unknown in terms of the separators on
// either side of it; the separators' own rows then form a small tridiagonal system (cyclic on
// a closed curve), solved on the host in double precision; each block, given its separators,
// is then solved by the Thomas algorithm. The layout depends on the point count alone, so the
// CPU reference and the device solve the same blocks in the same order of operations.
//
// The rows' coefficients (natural_rows) are the float32 equations of shaders/natural.comp,
// operation for operation; a Source gives point(k) (vec4) and abscissa(k) (float) for k in [0, n)
// (abscissa: [0, n] on a closed curve).
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

namespace vkinterp {
struct curve;
}

namespace vkinterp::detail {

inline constexpr std::uint64_t natural_block_min_points = 1u << 16;
inline constexpr std::uint64_t natural_block_rows = 1024;

inline bool solved_in_blocks(std::uint64_t points) {
  return points >= natural_block_min_points;
}

// Row i of a tridiagonal system: a x[i-1] + b x[i] + c x[i+1] = r.
struct natural_row {
  float a = 0.0f, b = 1.0f, c = 0.0f;
  glm::vec4 r{0.0f};
};

// The ends of a natural spline, each its own kind: clamped (values: the tangent, or dy/dx),
// not-a-knot (curves on abscissae), or natural (values: d2y/dx2 where `second`, else 0).
struct natural_end_kinds {
  bool clamped[2] = {false, false};
  bool not_a_knot[2] = {false, false};
  bool second = false;
  glm::vec4 values[2] = {glm::vec4(0.0f), glm::vec4(0.0f)};
};

// A natural curve's ends as its system takes them (not-a-knot and given second derivatives only
// on abscissae, where they can be asked for).
natural_end_kinds natural_ends_of(const curve& c);

// The uniform system (unit knot spacing): D[i-1] + 4 D[i] + D[i+1] = 3 (P[i+1] - P[i-1]), with
// natural (2 D0 + D1 = 3 (P1 - P0)) or clamped ends; closed curves wrap.
template <class Source>
struct uniform_rows {
  const Source& src;
  std::int64_t n;
  bool closed;
  const natural_end_kinds& ends;

  glm::vec4 point(std::int64_t i) const { return src.point(i < 0 ? i + n : (i >= n ? i - n : i)); }
  natural_row operator()(std::int64_t i) const {
    const std::int64_t last = n - 1;
    natural_row e;
    if (closed || (i > 0 && i < last)) {
      e = {1.0f, 4.0f, 1.0f, 3.0f * (point(i + 1) - point(i - 1))};
    } else if (ends.clamped[i == 0 ? 0 : 1]) {
      e.r = ends.values[i == 0 ? 0 : 1];
    } else if (i == 0) {
      e = {0.0f, 2.0f, 1.0f, 3.0f * (point(1) - point(0))};
    } else {
      e = {1.0f, 2.0f, 0.0f, 3.0f * (point(last) - point(last - 1))};
    }
    return e;
  }
};

// On abscissae: SciPy's CubicSpline system in the slopes dy/dx (docs/MATH.md section 14).
template <class Source>
struct abscissa_rows {
  const Source& src;
  std::int64_t n;
  bool closed;
  const natural_end_kinds& ends;

  std::int64_t segments() const { return closed ? n : n - 1; }
  float width(std::int64_t j) const {
    const std::int64_t k = j < 0 ? j + segments() : j;
    return src.abscissa(k + 1) - src.abscissa(k);
  }
  glm::vec4 point(std::int64_t i) const { return src.point(i < 0 ? i + n : (i >= n ? i - n : i)); }
  glm::vec4 chord(std::int64_t j) const {
    const std::int64_t k = j < 0 ? j + segments() : j;
    return (point(k + 1) - point(k)) / width(k);
  }
  natural_row operator()(std::int64_t i) const {
    const std::int64_t last = n - 1;
    natural_row e;
    if (closed || (i > 0 && i < last)) {
      const float h0 = width(i - 1), h1 = width(i);
      e.a = h1;
      e.b = 2.0f * (h0 + h1);
      e.c = h0;
      e.r = 3.0f * (h1 * chord(i - 1) + h0 * chord(i));
    } else if (ends.clamped[i == 0 ? 0 : 1]) {
      e.r = ends.values[i == 0 ? 0 : 1];
    } else if (i == 0 && ends.not_a_knot[0]) {
      const float h0 = width(0), h1 = width(1), d = src.abscissa(2) - src.abscissa(0);
      e.b = h1;
      e.c = d;
      e.r = ((h0 + 2.0f * d) * h1 * chord(0) + h0 * h0 * chord(1)) / d;
    } else if (i != 0 && ends.not_a_knot[1]) {
      const float h0 = width(last - 2), h1 = width(last - 1), d = src.abscissa(last) - src.abscissa(last - 2);
      e.a = d;
      e.b = h0;
      e.r = (h1 * h1 * chord(last - 2) + (2.0f * d + h1) * h0 * chord(last - 1)) / d;
    } else if (i == 0) {  // 2 s0 + s1 = 3 chord - f'' h / 2
      e.b = 2.0f;
      e.c = 1.0f;
      e.r = 3.0f * chord(0);
      if (ends.second) {
        const float half_h = 0.5f * width(0);
        e.r = e.r - ends.values[0] * half_h;
      }
    } else {  // s[n-2] + 2 s[n-1] = 3 chord + f'' h / 2
      e.a = 1.0f;
      e.b = 2.0f;
      e.r = 3.0f * chord(last - 1);
      if (ends.second) {
        const float half_h = 0.5f * width(last - 1);
        e.r = e.r + ends.values[1] * half_h;
      }
    }
    return e;
  }
};

// Where a curve's separators and blocks lie. Open: separators t[k] = floor(k n / count) for
// k = 1 .. count - 1, block k the rows between t[k] and t[k + 1] (t[0] = -1, t[count] = n).
// Closed: separators for k = 0 .. count - 1 (t[0] = 0), block k between t[k] and t[k + 1]
// (t[count] = n, row n being row 0).
struct natural_block_layout {
  std::uint64_t n = 0;
  bool closed = false;
  std::uint64_t count = 0;  // blocks

  natural_block_layout(std::uint64_t points, bool is_closed);
  std::int64_t separator(std::uint64_t k) const;  // t[k], with t[count] = n and an open t[0] = -1
  std::int64_t first_row(std::uint64_t k) const { return separator(k) + 1; }
  std::int64_t last_row(std::uint64_t k) const { return separator(k + 1) - 1; }
  // The separators' indices: open 1 .. count - 1, closed 0 .. count - 1.
  std::uint64_t first_separator() const { return closed ? 0 : 1; }
};

// A block's first and last unknown in terms of the separator before it (left) and after it
// (right): x[s] = first + first_left L + first_right R, x[e] the same with last.
struct block_reduction {
  glm::vec4 first{0.0f}, last{0.0f};
  float first_left = 0.0f, first_right = 0.0f, last_left = 0.0f, last_right = 0.0f;
};

// shaders/natural.comp's reduce build for rows [s, e]: a forward sweep gives the last row, a
// backward one the first.
template <class Rows>
block_reduction reduce_block(const Rows& rows, std::int64_t s, std::int64_t e) {
  block_reduction out;
  {  // x[i] = d[i] + g[i] L - c[i] x[i + 1]
    float cprev = 0.0f, gprev = 0.0f;
    glm::vec4 dprev(0.0f);
    for (std::int64_t i = s; i <= e; ++i) {
      const natural_row row = rows(i);
      const float lower = i == s ? 0.0f : row.a;
      const float m = row.b - lower * cprev;
      const float c = row.c / m;
      const glm::vec4 d = (row.r - lower * dprev) / m;
      const float g = i == s ? -row.a / m : -lower * gprev / m;
      cprev = c, gprev = g, dprev = d;
    }
    out.last = dprev;
    out.last_left = gprev;
    out.last_right = -cprev;
  }
  {  // x[i] = p[i] + q[i] R - w[i] x[i - 1]
    float wprev = 0.0f, qprev = 0.0f;
    glm::vec4 pprev(0.0f);
    for (std::int64_t i = e; i >= s; --i) {
      const natural_row row = rows(i);
      const float upper = i == e ? 0.0f : row.c;
      const float m = row.b - upper * wprev;
      const float w = row.a / m;
      const glm::vec4 p = (row.r - upper * pprev) / m;
      const float q = i == e ? -row.c / m : -upper * qprev / m;
      wprev = w, qprev = q, pprev = p;
    }
    out.first = pprev;
    out.first_left = -wprev;
    out.first_right = qprev;
  }
  return out;
}

// shaders/natural.comp's solve build: rows [s, e] given the separators either side, into
// x[0 .. e - s] (scratch: e - s + 1 floats).
template <class Rows>
void solve_block(const Rows& rows, std::int64_t s, std::int64_t e, glm::vec4 left, glm::vec4 right, glm::vec4* x,
                 float* scratch) {
  float cprev = 0.0f;
  glm::vec4 dprev(0.0f);
  for (std::int64_t i = s; i <= e; ++i) {
    const natural_row row = rows(i);
    const float lower = i == s ? 0.0f : row.a;
    const float upper = i == e ? 0.0f : row.c;
    glm::vec4 r = row.r;
    if (i == s) r = r - row.a * left;
    if (i == e) r = r - row.c * right;
    const float m = row.b - lower * cprev;
    const float c = upper / m;
    const glm::vec4 d = (r - lower * dprev) / m;
    scratch[i - s] = c;
    x[i - s] = d;
    cprev = c, dprev = d;
  }
  for (std::int64_t i = e - 1; i >= s; --i) x[i - s] = x[i - s] - scratch[i - s] * x[i + 1 - s];
}

// The separators' values from every block's reduction and the separators' own rows (in the
// order of their indices), solved in double precision and rounded to float.
std::vector<glm::vec4> solve_separators(const natural_block_layout& layout, const std::vector<block_reduction>& blocks,
                                        const std::vector<natural_row>& separator_rows);

// Every separator's row, from the curve's rows.
template <class Rows>
std::vector<natural_row> separator_rows(const natural_block_layout& layout, const Rows& rows) {
  std::vector<natural_row> out;
  for (std::uint64_t k = layout.first_separator(); k < layout.count; ++k) out.push_back(rows(layout.separator(k)));
  return out;
}

// The separator on each side of block k, from solve_separators' values (zero where the curve
// ends instead).
inline glm::vec4 left_of(const natural_block_layout& layout, const std::vector<glm::vec4>& sep, std::uint64_t k) {
  if (layout.closed) return sep[k];
  return k == 0 ? glm::vec4(0.0f) : sep[k - 1];
}
inline glm::vec4 right_of(const natural_block_layout& layout, const std::vector<glm::vec4>& sep, std::uint64_t k) {
  if (layout.closed) return sep[(k + 1) % layout.count];
  return k + 1 == layout.count ? glm::vec4(0.0f) : sep[k];
}

}  // namespace vkinterp::detail
