// The layout of a long natural spline's blocks and the separators' system (natural_blocks.hpp).
#include "core/natural_blocks.hpp"

#include <cstddef>

#include <glm/gtc/type_precision.hpp>

#include "core/chunking.hpp"
#include "vkinterp/curve.hpp"

namespace vkinterp::detail {

natural_end_kinds natural_ends_of(const curve& c) {
  natural_end_kinds e;
  const end_condition kind[2] = {effective_end(c.type, c.end), effective_last_end(c)};
  for (std::size_t side = 0; side < 2; ++side) {
    e.clamped[side] = kind[side] == end_condition::tangents;
    e.not_a_knot[side] = c.uses_abscissae() && kind[side] == end_condition::not_a_knot;
    if (e.clamped[side]) {
      e.values[side] = load_point(c.end_tangents, c.components, side);
    } else if (!c.end_second.empty()) {
      e.values[side] = load_point(c.end_second, c.components, side);
    }
  }
  e.second = c.uses_abscissae() && !c.end_second.empty();
  return e;
}

natural_block_layout::natural_block_layout(std::uint64_t points, bool is_closed)
    : n(points), closed(is_closed), count((points + natural_block_rows) / (natural_block_rows + 1)) {
  // At least three blocks of at least one row each: solved_in_blocks() guarantees far more.
  if (count < 3) count = 3;
}

std::int64_t natural_block_layout::separator(std::uint64_t k) const {
  if (k >= count) return static_cast<std::int64_t>(n);
  if (k == 0 && !closed) return -1;
  // k n / count without overflow for any n below 2^32 and count below 2^32.
  return static_cast<std::int64_t>(k * n / count);
}

namespace {

// A tridiagonal system in double precision, a[i] x[i-1] + b[i] x[i] + c[i] x[i+1] = r[i], with a
// closed system's corners a[0] (on x[m-1]) and c[m-1] (on x[0]).
struct reduced_system {
  std::vector<double> a, b, c;
  std::vector<glm::dvec4> r;
};

// The Thomas algorithm over rows [0, m) of b' (b with the first and last diagonal adjusted),
// right-hand side r, into x.
void thomas(const reduced_system& s, const std::vector<double>& b, const std::vector<glm::dvec4>& r,
            std::vector<glm::dvec4>& x) {
  const std::size_t m = b.size();
  std::vector<double> cp(m);
  x.assign(m, glm::dvec4(0.0));
  double cprev = 0.0;
  glm::dvec4 dprev(0.0);
  for (std::size_t i = 0; i < m; ++i) {
    const double lower = i == 0 ? 0.0 : s.a[i];
    const double upper = i + 1 == m ? 0.0 : s.c[i];
    const double piv = b[i] - lower * cprev;
    cp[i] = upper / piv;
    x[i] = (r[i] - lower * dprev) / piv;
    cprev = cp[i];
    dprev = x[i];
  }
  for (std::size_t i = m - 1; i-- > 0;) x[i] -= cp[i] * x[i + 1];
}

}  // namespace

std::vector<glm::vec4> solve_separators(const natural_block_layout& layout, const std::vector<block_reduction>& blocks,
                                        const std::vector<natural_row>& rows) {
  const std::size_t m = rows.size();
  reduced_system s;
  s.a.resize(m), s.b.resize(m), s.c.resize(m), s.r.resize(m);
  for (std::size_t j = 0; j < m; ++j) {
    // Separator j lies between block `before` (its last row) and block `after` (its first).
    const std::size_t after = layout.closed ? j : j + 1;
    const std::size_t before = layout.closed ? (j + layout.count - 1) % layout.count : j;
    const block_reduction& p = blocks[before];
    const block_reduction& q = blocks[after];
    const double a = rows[j].a, c = rows[j].c;
    s.a[j] = a * p.last_left;
    s.b[j] = rows[j].b + a * p.last_right + c * q.first_left;
    s.c[j] = c * q.first_right;
    s.r[j] = glm::dvec4(rows[j].r) - a * glm::dvec4(p.last) - c * glm::dvec4(q.first);
  }
  std::vector<glm::dvec4> x;
  if (!layout.closed) {
    thomas(s, s.b, s.r, x);
  } else {
    // Cyclic: Sherman-Morrison with u = (gamma, 0, ..., 0, c[m-1]), v = (1, 0, ..., 0, a[0] / gamma).
    const double gamma = -s.b[0];
    std::vector<double> b = s.b;
    b[0] -= gamma;
    b[m - 1] -= s.a[0] * s.c[m - 1] / gamma;
    thomas(s, b, s.r, x);
    std::vector<glm::dvec4> u(m, glm::dvec4(0.0)), z;
    u[0] = glm::dvec4(gamma);
    u[m - 1] = glm::dvec4(s.c[m - 1]);
    thomas(s, b, u, z);
    const double factor_den = 1.0 + z[0].x + s.a[0] * z[m - 1].x / gamma;
    const glm::dvec4 factor = (x[0] + s.a[0] * x[m - 1] / gamma) / factor_den;
    for (std::size_t i = 0; i < m; ++i) x[i] -= factor * z[i].x;
  }
  std::vector<glm::vec4> out(m);
  for (std::size_t i = 0; i < m; ++i) out[i] = glm::vec4(x[i]);
  return out;
}

}  // namespace vkinterp::detail
