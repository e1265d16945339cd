// Surfaces on the CPU reference against double-precision references written from each family's
// own definition, not from the Hermite form the library reduces them to: the B-spline and
// cardinal basis matrices over the stencil, the Barry-Goldman pyramid for non-uniform knots, de
// Casteljau for Bezier nets, the moment form of the natural spline, and bicubic polynomials
// that a hermite surface must reproduce. Derivatives by five-point differences of the
// references (exact for their polynomials up to rounding).
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <cstring>
#include <functional>
#include <random>
#include <stdexcept>

#include "vkinterp/error.hpp"
#include "vkinterp/surface.hpp"

namespace vkinterp::test {
namespace {

using vec3d = std::array<double, 3>;
vec3d operator+(vec3d a, vec3d b) {
  return {a[0] + b[0], a[1] + b[1], a[2] + b[2]};
}
vec3d operator-(vec3d a, vec3d b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
vec3d operator*(double s, vec3d a) {
  return {s * a[0], s * a[1], s * a[2]};
}

// A reference: the surface at patch (i, j), local (u, v); u and v may leave [0, 1] a little
// (the patch's polynomial continued), for the differences.
using reference = std::function<vec3d(std::uint32_t i, std::uint32_t j, double u, double v)>;

surface random_surface(surface_type type, std::uint32_t rows, std::uint32_t cols, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> d(-1.0f, 1.0f);
  surface s;
  s.type = type;
  s.rows = rows;
  s.cols = cols;
  for (std::uint32_t r = 0; r < rows; ++r) {
    for (std::uint32_t c = 0; c < cols; ++c) {
      // A wavy sheet: the grid's own position plus noise, so that knots and normals are sensible.
      s.points.push_back(static_cast<float>(c) + 0.3f * d(rng));
      s.points.push_back(static_cast<float>(r) + 0.3f * d(rng));
      s.points.push_back(d(rng));
    }
  }
  return s;
}

vec3d point(const surface& s, std::int64_t r, std::int64_t c) {
  const std::size_t at = (static_cast<std::size_t>(r) * s.cols + static_cast<std::size_t>(c)) * 3;
  return {s.points[at], s.points[at + 1], s.points[at + 2]};
}

// The control point at (r, c) with each open direction's ghosts (reflect or duplicate), the
// closed ones wrapped: the ghost rule along u first, then along v (the rules are linear, so the
// order does not matter).
vec3d padded(const surface& s, std::int64_t r, std::int64_t c) {
  const auto along = [](std::int64_t k, std::int64_t n, bool closed, end_condition e,
                        const std::function<vec3d(std::int64_t)>& at) -> vec3d {
    if (closed) return at(((k % n) + n) % n);
    const bool dup = e == end_condition::duplicate;
    if (k < 0) return dup ? at(0) : 2.0 * at(0) - at(1);
    if (k >= n) return dup ? at(n - 1) : 2.0 * at(n - 1) - at(n - 2);
    return at(k);
  };
  return along(r, s.rows, s.closed_v, s.end_v, [&](std::int64_t rr) {
    return along(c, s.cols, s.closed_u, s.end_u, [&](std::int64_t cc) { return point(s, rr, cc); });
  });
}

// The weights of the basis matrix M (rows u^3, u^2, u, 1) at u.
std::array<double, 4> matrix_weights(const std::array<std::array<double, 4>, 4>& m, double u) {
  std::array<double, 4> w{};
  const double p[4] = {u * u * u, u * u, u, 1.0};
  for (int col = 0; col < 4; ++col) {
    for (int row = 0; row < 4; ++row) w[col] += p[row] * m[row][col];
  }
  return w;
}

reference stencil_reference(const surface& s, const std::array<std::array<double, 4>, 4>& m) {
  return [s, m](std::uint32_t i, std::uint32_t j, double u, double v) {
    const auto wu = matrix_weights(m, u), wv = matrix_weights(m, v);
    vec3d sum{};
    for (int b = 0; b < 4; ++b) {
      for (int a = 0; a < 4; ++a)
        sum = sum + (wu[a] * wv[b]) * padded(s, std::int64_t{i} - 1 + b, std::int64_t{j} - 1 + a);
    }
    return sum;
  };
}

std::array<std::array<double, 4>, 4> bspline_matrix() {
  return {{{-1.0 / 6, 3.0 / 6, -3.0 / 6, 1.0 / 6},
           {3.0 / 6, -6.0 / 6, 3.0 / 6, 0},
           {-3.0 / 6, 0, 3.0 / 6, 0},
           {1.0 / 6, 4.0 / 6, 1.0 / 6, 0}}};
}
std::array<std::array<double, 4>, 4> cardinal_matrix(double a) {
  return {{{-a, 2 - a, a - 2, a}, {2 * a, a - 3, 3 - 2 * a, -a}, {-a, 0, a, 0}, {0, 1, 0, 0}}};
}

// Barry and Goldman's pyramid through p[0..3] at knots t[0..3], at t[1] + u (t[2] - t[1]).
vec3d barry_goldman(const std::array<vec3d, 4>& p, const std::array<double, 4>& t, double u) {
  const double x = t[1] + u * (t[2] - t[1]);
  const auto lerp = [&](vec3d a, vec3d b, double ta, double tb) {
    return ((tb - x) / (tb - ta)) * a + ((x - ta) / (tb - ta)) * b;
  };
  const vec3d a1 = lerp(p[0], p[1], t[0], t[1]), a2 = lerp(p[1], p[2], t[1], t[2]), a3 = lerp(p[2], p[3], t[2], t[3]);
  const vec3d b1 = lerp(a1, a2, t[0], t[2]), b2 = lerp(a2, a3, t[1], t[3]);
  return lerp(b1, b2, t[1], t[2]);
}

// A direction's knots, shared by its lines: intervals the mean of |dP|^e, open ends reflected.
std::vector<double> knots(const surface& s, int direction, double e) {
  const std::uint32_t n = direction == 0 ? s.cols : s.rows, lines = direction == 0 ? s.rows : s.cols;
  const bool closed = direction == 0 ? s.closed_u : s.closed_v;
  const std::uint32_t segments = closed ? n : n - 1;
  std::vector<double> interval(segments);
  for (std::uint32_t k = 0; k < segments; ++k) {
    double sum = 0;
    for (std::uint32_t l = 0; l < lines; ++l) {
      const vec3d d =
          direction == 0 ? point(s, l, (k + 1) % n) - point(s, l, k) : point(s, (k + 1) % n, l) - point(s, k, l);
      sum += std::pow(d[0] * d[0] + d[1] * d[1] + d[2] * d[2], e / 2);
    }
    interval[k] = sum / lines;
  }
  return interval;
}

reference centripetal_reference(const surface& s) {
  const std::vector<double> du = knots(s, 0, s.exponent_u), dv = knots(s, 1, s.exponent_v);
  // The four knots around segment k of a direction (its ghost intervals: the end's own).
  const auto around = [](const std::vector<double>& d, std::uint32_t k, bool closed) {
    const auto n = static_cast<std::int64_t>(d.size());
    const auto at = [&](std::int64_t m) {
      if (closed) return d[static_cast<std::size_t>(((m % n) + n) % n)];
      return d[static_cast<std::size_t>(std::clamp<std::int64_t>(m, 0, n - 1))];
    };
    const std::int64_t kk = k;
    return std::array<double, 4>{-at(kk - 1), 0.0, at(kk), at(kk) + at(kk + 1)};
  };
  return [s, du, dv, around](std::uint32_t i, std::uint32_t j, double u, double v) {
    std::array<vec3d, 4> rows;
    const auto tu = around(du, j, s.closed_u), tv = around(dv, i, s.closed_v);
    for (int b = 0; b < 4; ++b) {
      std::array<vec3d, 4> line;
      for (int a = 0; a < 4; ++a) line[a] = padded(s, std::int64_t{i} - 1 + b, std::int64_t{j} - 1 + a);
      rows[b] = barry_goldman(line, tu, u);
    }
    return barry_goldman(rows, tv, v);
  };
}

vec3d de_casteljau(std::array<vec3d, 4> p, double u) {
  for (int level = 3; level > 0; --level) {
    for (int k = 0; k < level; ++k) p[k] = (1 - u) * p[k] + u * p[k + 1];
  }
  return p[0];
}

reference bezier_reference(const surface& s) {
  return [s](std::uint32_t i, std::uint32_t j, double u, double v) {
    std::array<vec3d, 4> rows;
    for (int b = 0; b < 4; ++b) {
      std::array<vec3d, 4> line;
      for (int a = 0; a < 4; ++a) line[a] = point(s, 3 * i + b, 3 * j + a);
      rows[b] = de_casteljau(line, u);
    }
    return de_casteljau(rows, v);
  };
}

// The natural spline through y (x = 0, 1, ...) by its moments M (second derivatives): M = 0 at
// open ends, periodic when closed; solved densely (the grids here are small).
std::vector<double> moments(const std::vector<double>& y, bool closed) {
  const std::size_t n = y.size();
  std::vector<std::vector<double>> a(n, std::vector<double>(n + 1, 0.0));
  for (std::size_t k = 0; k < n; ++k) {
    if (!closed && (k == 0 || k == n - 1)) {
      a[k][k] = 1;
      continue;
    }
    const std::size_t prev = (k + n - 1) % n, next = (k + 1) % n;
    a[k][prev] += 1;
    a[k][k] += 4;
    a[k][next] += 1;
    a[k][n] = 6 * (y[next] - 2 * y[k] + y[prev]);
  }
  for (std::size_t c = 0; c < n; ++c) {  // Gauss-Jordan with partial pivoting
    std::size_t pivot = c;
    for (std::size_t r = c + 1; r < n; ++r) {
      if (std::abs(a[r][c]) > std::abs(a[pivot][c])) pivot = r;
    }
    std::swap(a[c], a[pivot]);
    for (std::size_t r = 0; r < n; ++r) {
      if (r == c) continue;
      const double f = a[r][c] / a[c][c];
      for (std::size_t k = c; k <= n; ++k) a[r][k] -= f * a[c][k];
    }
  }
  std::vector<double> m(n);
  for (std::size_t k = 0; k < n; ++k) m[k] = a[k][n] / a[k][k];
  return m;
}

double natural_at(const std::vector<double>& y, const std::vector<double>& m, std::uint32_t k, double u) {
  const std::size_t k1 = (k + 1) % y.size();
  const double w = 1 - u;
  return w * y[k] + u * y[k1] + ((w * w * w - w) * m[k] + (u * u * u - u) * m[k1]) / 6;
}

reference natural_reference(const surface& s) {
  // Each row's values and moments, per component, solved once.
  std::vector<std::vector<double>> rows, row_moments;
  for (int k = 0; k < 3; ++k) {
    for (std::uint32_t r = 0; r < s.rows; ++r) {
      std::vector<double> row(s.cols);
      for (std::uint32_t c = 0; c < s.cols; ++c) row[c] = point(s, r, c)[static_cast<std::size_t>(k)];
      row_moments.push_back(moments(row, s.closed_u));
      rows.push_back(std::move(row));
    }
  }
  return [s, rows, row_moments](std::uint32_t i, std::uint32_t j, double u, double v) {
    vec3d out{};
    for (std::uint32_t k = 0; k < 3; ++k) {
      std::vector<double> column(s.rows);
      for (std::uint32_t r = 0; r < s.rows; ++r)
        column[r] = natural_at(rows[k * s.rows + r], row_moments[k * s.rows + r], j, u);
      out[k] = natural_at(column, moments(column, s.closed_v), i, v);
    }
    return out;
  };
}

// d^(du + dv) / du^du dv^dv of f at (u, v) by five-point differences, exact for polynomials of
// degree 4 in each variable.
vec3d difference(const reference& f, std::uint32_t i, std::uint32_t j, double u, double v, int du, int dv) {
  const double h = 1.0 / 64;
  const double first[5] = {1, -8, 0, 8, -1}, second[5] = {-1, 16, -30, 16, -1};
  const double scale_first = 12 * h, scale_second = 12 * h * h;
  const auto weights = [&](int order, int k) {
    return order == 0 ? (k == 2 ? 1.0 : 0.0) : order == 1 ? first[k] / scale_first : second[k] / scale_second;
  };
  vec3d sum{};
  for (int a = 0; a < 5; ++a) {
    for (int b = 0; b < 5; ++b) {
      const double w = weights(du, a) * weights(dv, b);
      if (w != 0) sum = sum + w * f(i, j, u + (a - 2) * h, v + (b - 2) * h);
    }
  }
  return sum;
}

// Every sample of `s` (one surface, on its grid or at its pairs) against the reference.
void expect_matches(const surface& s, const reference& ref, const std::string& what, int derivatives = 2,
                    double tolerance = 2e-5) {
  surface_options o;
  o.derivatives = derivatives;
  o.normals = true;
  const surface_samples out = make_cpu_surface_engine()->evaluate({s}, o);
  ASSERT_EQ(out.position.size(), s.sample_count()) << what;
  const std::uint32_t pu = s.patches_u(), pv = s.patches_v();
  std::uint64_t row = 0;
  double worst = 0;
  const auto check = [&](std::uint32_t i, std::uint32_t j, double u, double v) {
    const std::pair<const std::vector<glm::vec4>*, std::array<int, 2>> fields[] = {
        {&out.position, {0, 0}}, {&out.su, {1, 0}},  {&out.sv, {0, 1}},
        {&out.suu, {2, 0}},      {&out.suv, {1, 1}}, {&out.svv, {0, 2}}};
    const int count = derivatives == 0 ? 1 : derivatives == 1 ? 3 : 6;
    for (int f = 0; f < count; ++f) {
      const vec3d expected = difference(ref, i, j, u, v, fields[f].second[0], fields[f].second[1]);
      const glm::vec4 got = (*fields[f].first)[row];
      for (int k = 0; k < 3; ++k) {
        const double e = std::abs(got[k] - expected[static_cast<std::size_t>(k)]);
        worst = std::max(worst, e / std::max(1.0, std::abs(expected[static_cast<std::size_t>(k)])));
        ASSERT_LE(e, tolerance * std::max(1.0, std::abs(expected[static_cast<std::size_t>(k)])))
            << what << ": field " << f << " component " << k << " at patch (" << i << ", " << j << ") u " << u << " v "
            << v;
      }
    }
    // The normal: Su x Sv of the reference's partials, normalized.
    const vec3d a = difference(ref, i, j, u, v, 1, 0), b = difference(ref, i, j, u, v, 0, 1);
    vec3d n{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (len > 1e-3) {
      for (int k = 0; k < 3; ++k) {
        EXPECT_NEAR(out.normal[row][k], n[static_cast<std::size_t>(k)] / len, 1e-4) << what << " normal " << row;
      }
    }
    ++row;
  };
  if (!s.at_uv.empty()) {
    for (std::size_t p = 0; p < s.at_uv.size() / 2; ++p) {
      const auto j = std::min(static_cast<std::uint32_t>(s.at_uv[2 * p]), pu - 1);
      const auto i = std::min(static_cast<std::uint32_t>(s.at_uv[2 * p + 1]), pv - 1);
      check(i, j, s.at_uv[2 * p] - j, s.at_uv[2 * p + 1] - i);
    }
  } else {
    for (std::uint64_t gr = 0; gr < s.grid_rows(); ++gr) {
      for (std::uint64_t gc = 0; gc < s.grid_cols(); ++gc) {
        const auto j = std::min(static_cast<std::uint32_t>(gc / s.samples_u), pu - 1);
        const auto i = std::min(static_cast<std::uint32_t>(gr / s.samples_v), pv - 1);
        check(i, j, double(gc - std::uint64_t{j} * s.samples_u) / s.samples_u,
              double(gr - std::uint64_t{i} * s.samples_v) / s.samples_v);
      }
    }
  }
  ::testing::Test::RecordProperty(what + "_worst_relative_error", std::to_string(worst));
}

TEST(Surfaces, BSplinesMatchTheirBasisOverTheStencil) {
  for (int closed = 0; closed < 4; ++closed) {
    for (end_condition e : {end_condition::reflect, end_condition::duplicate}) {
      surface s = random_surface(surface_type::bspline, 5, 6, 1 + static_cast<std::uint32_t>(closed));
      s.closed_u = closed & 1;
      s.closed_v = closed & 2;
      if (!s.closed_u) s.end_u = e;
      if (!s.closed_v) s.end_v = e;
      s.samples_u = 3;
      s.samples_v = 4;
      expect_matches(s, stencil_reference(s, bspline_matrix()),
                     fmt::format("bspline closed {}{} {}", int(s.closed_u), int(s.closed_v), to_string(e)));
    }
  }
}

TEST(Surfaces, UniformCardinalsMatchTheirBasisOverTheStencil) {
  for (float tension : {0.5f, 0.2f, 0.9f}) {
    for (int closed = 0; closed < 4; ++closed) {
      for (end_condition e : {end_condition::reflect, end_condition::duplicate}) {
        surface s = random_surface(surface_type::cardinal, 4, 5, 7 + static_cast<std::uint32_t>(closed));
        s.tension = tension;
        s.closed_u = closed & 1;
        s.closed_v = closed & 2;
        if (!s.closed_u) s.end_u = e;
        if (!s.closed_v) s.end_v = e;
        s.samples_u = 4;
        s.samples_v = 3;
        expect_matches(
            s, stencil_reference(s, cardinal_matrix(tension)),
            fmt::format("cardinal a {} closed {}{} {}", tension, int(s.closed_u), int(s.closed_v), to_string(e)));
      }
    }
  }
}

TEST(Surfaces, CentripetalAndChordalCardinalsMatchTheBarryGoldmanPyramid) {
  for (const auto& [eu, ev] :
       {std::pair{0.5f, 0.5f}, std::pair{1.0f, 0.0f}, std::pair{0.0f, 1.0f}, std::pair{0.5f, 1.0f}}) {
    for (int closed = 0; closed < 4; ++closed) {
      surface s = random_surface(surface_type::cardinal, 5, 5, 20 + static_cast<std::uint32_t>(closed));
      s.exponent_u = eu;
      s.exponent_v = ev;
      s.closed_u = closed & 1;
      s.closed_v = closed & 2;
      s.samples_u = 3;
      s.samples_v = 3;
      expect_matches(s, centripetal_reference(s),
                     fmt::format("cardinal e {} {} closed {}{}", eu, ev, int(s.closed_u), int(s.closed_v)), 2, 1e-4);
    }
  }
}

TEST(Surfaces, BezierNetsMatchDeCasteljau) {
  surface s = random_surface(surface_type::bezier, 7, 10, 3);  // 2 x 3 patches
  s.samples_u = 5;
  s.samples_v = 4;
  expect_matches(s, bezier_reference(s), "bezier");
}

TEST(Surfaces, NaturalSurfacesMatchTheMomentFormInEachDirection) {
  for (int closed = 0; closed < 4; ++closed) {
    surface s = random_surface(surface_type::natural, 5, 7, 30 + static_cast<std::uint32_t>(closed));
    s.closed_u = closed & 1;
    s.closed_v = closed & 2;
    s.samples_u = 3;
    s.samples_v = 3;
    expect_matches(s, natural_reference(s), fmt::format("natural closed {}{}", int(s.closed_u), int(s.closed_v)));
  }
  surface two = random_surface(surface_type::natural, 2, 2, 40);  // one bilinear patch
  expect_matches(two, natural_reference(two), "natural 2 x 2");
}

TEST(Surfaces, HermiteSurfacesReproduceBicubicPolynomials) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> d(-1, 1);
  double c[3][4][4];
  for (auto& k : c) {
    for (auto& m : k) {
      for (double& x : m) x = d(rng) / 4;
    }
  }
  // f(s, t) = sum c[m][n] s^m t^n and its partials, per component.
  const auto f = [&](int k, double s, double t, int ds, int dt) {
    double sum = 0;
    for (int m = ds; m < 4; ++m) {
      for (int n = dt; n < 4; ++n) {
        double coef = c[k][m][n];
        for (int q = 0; q < ds; ++q) coef *= m - q;
        for (int q = 0; q < dt; ++q) coef *= n - q;
        sum += coef * std::pow(s, m - ds) * std::pow(t, n - dt);
      }
    }
    return sum;
  };
  for (bool twist : {true, false}) {
    surface s;
    s.type = surface_type::hermite;
    s.rows = 3;
    s.cols = 4;
    for (std::uint32_t r = 0; r < s.rows; ++r) {
      for (std::uint32_t col = 0; col < s.cols; ++col) {
        for (int k = 0; k < 3; ++k) {
          s.points.push_back(static_cast<float>(f(k, col, r, 0, 0)));
          s.du.push_back(static_cast<float>(f(k, col, r, 1, 0)));
          s.dv.push_back(static_cast<float>(f(k, col, r, 0, 1)));
          if (twist) s.duv.push_back(static_cast<float>(f(k, col, r, 1, 1)));
        }
      }
    }
    s.samples_u = 4;
    s.samples_v = 5;
    const reference exact = [&](std::uint32_t i, std::uint32_t j, double u, double v) {
      return vec3d{f(0, j + u, i + v, 0, 0), f(1, j + u, i + v, 0, 0), f(2, j + u, i + v, 0, 0)};
    };
    if (twist) {
      expect_matches(s, exact, "hermite with twists");
    } else {
      // Without twists the patch is not the polynomial; it still passes through the corners with
      // their partials, exactly (the basis is exactly 0 or 1 there).
      const surface_samples out = make_cpu_surface_engine()->evaluate({s}, {.derivatives = 1});
      for (std::uint32_t r = 0; r < s.rows; ++r) {
        for (std::uint32_t col = 0; col < s.cols; ++col) {
          const std::uint64_t row = std::uint64_t{r} * s.samples_v * s.grid_cols() + col * s.samples_u;
          for (std::uint32_t k = 0; k < 3; ++k) {
            const std::size_t at = (std::size_t{r} * s.cols + col) * 3 + k;
            EXPECT_EQ(out.position[row][static_cast<int>(k)], s.points[at]);
            EXPECT_EQ(out.su[row][static_cast<int>(k)], s.du[at]);
            EXPECT_EQ(out.sv[row][static_cast<int>(k)], s.dv[at]);
          }
        }
      }
    }
  }
}

TEST(Surfaces, SamplesAtGivenPairsMatchTheGridsDefinition) {
  surface s = random_surface(surface_type::bspline, 5, 6, 50);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> su(0, s.patches_u()), sv(0, s.patches_v());
  for (int p = 0; p < 40; ++p) {
    s.at_uv.push_back(su(rng));
    s.at_uv.push_back(sv(rng));
  }
  s.at_uv.insert(s.at_uv.end(), {0.0, 0.0, double(s.patches_u()), double(s.patches_v()), 2.0, 1.0});
  expect_matches(s, stencil_reference(s, bspline_matrix()), "bspline at pairs");
}

TEST(Surfaces, AGridIsSharedAlongThePatchesEdges) {
  surface s = random_surface(surface_type::cardinal, 4, 4, 60);
  s.samples_u = 2;
  s.samples_v = 2;
  const surface_samples out = make_cpu_surface_engine()->evaluate({s});
  EXPECT_EQ(s.grid_rows(), 7u);
  EXPECT_EQ(s.grid_cols(), 7u);
  // Interpolating: the grid's even rows and columns are the control points.
  for (std::uint32_t r = 0; r < 4; ++r) {
    for (std::uint32_t c = 0; c < 4; ++c) {
      for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(out.position[(2 * r) * 7 + 2 * c][k], s.points[(r * 4 + c) * 3 + static_cast<std::uint32_t>(k)]);
      }
    }
  }
}

TEST(Surfaces, APoleHasTheLimitOfTheNormalsAroundIt) {
  // A cap: the first row of a natural grid collapsed to one point (the pole), the others rings
  // around it, closed along u. Su vanishes at the pole; the normal there must be the limit of
  // the normals as v goes to 0 (a cone's apex: it depends on u).
  surface s;
  s.type = surface_type::natural;
  s.rows = 4;
  s.cols = 8;
  s.closed_u = true;
  for (std::uint32_t r = 0; r < s.rows; ++r) {
    for (std::uint32_t c = 0; c < s.cols; ++c) {
      const double angle = 2 * 3.14159265358979 * c / s.cols, radius = 0.5 * r;
      s.points.push_back(static_cast<float>(radius * std::cos(angle)));
      s.points.push_back(static_cast<float>(radius * std::sin(angle)));
      s.points.push_back(static_cast<float>(-0.1 * r * r));
    }
  }
  s.samples_u = 4;
  s.samples_v = 8;
  const surface_samples out = make_cpu_surface_engine()->evaluate({s}, {.derivatives = 1, .normals = true});
  surface near = s;
  for (std::uint64_t c = 0; c < s.grid_cols(); ++c) {
    near.at_uv.push_back(double(c) / s.samples_u);
    near.at_uv.push_back(1e-4);
  }
  const surface_samples limit = make_cpu_surface_engine()->evaluate({near}, {.normals = true});
  for (std::uint64_t c = 0; c < s.grid_cols(); ++c) {
    const glm::vec4 pole = out.normal[c], n = limit.normal[c];
    EXPECT_EQ(out.su[c].x, 0.0f) << "Su vanishes at the pole";
    EXPECT_EQ(out.su[c].y, 0.0f) << "Su vanishes at the pole";
    EXPECT_NEAR(pole.x * pole.x + pole.y * pole.y + pole.z * pole.z, 1.0, 1e-6) << c;
    EXPECT_GT(pole.x * n.x + pole.y * n.y + pole.z * n.z, 0.9999) << "column " << c;
  }
  // A patch of one repeated point has neither: its normal is (0, 0, 1).
  surface flat = s;
  std::fill(flat.points.begin(), flat.points.end(), 0.25f);
  const surface_samples f = make_cpu_surface_engine()->evaluate({flat}, {.normals = true});
  EXPECT_EQ(f.normal[5], glm::vec4(0, 0, 1, 0));
}

// Collects a streamed evaluation's rows, checking that they come in order and whole.
class collecting_sink final : public surface_sink {
 public:
  explicit collecting_sink(const surface_options& o) : options_(o) {}
  void consume(std::uint64_t first_row, std::uint64_t count, const surface_columns& c) override {
    EXPECT_EQ(first_row, rows_seen) << "rows out of order";
    EXPECT_GT(count, 0u);
    ++calls;
    rows_seen = first_row + count;
    const auto take = [&](const glm::vec4* from, std::vector<glm::vec4>& to, bool wanted) {
      EXPECT_EQ(from != nullptr, wanted);
      if (from) to.insert(to.end(), from, from + count);
    };
    take(c.position, out.position, true);
    take(c.su, out.su, options_.derivatives >= 1);
    take(c.sv, out.sv, options_.derivatives >= 1);
    take(c.suu, out.suu, options_.derivatives >= 2);
    take(c.suv, out.suv, options_.derivatives >= 2);
    take(c.svv, out.svv, options_.derivatives >= 2);
    take(c.normal, out.normal, options_.normals);
  }
  surface_samples out;
  std::uint64_t rows_seen = 0, calls = 0;

 private:
  surface_options options_;
};

TEST(Surfaces, StreamedRowsAreTheSameRowsInOrder) {
  // Several surfaces, one large enough for many bands, pairs among them: streamed, in memory,
  // on one thread and on three, the same bits.
  std::vector<surface> b = {random_surface(surface_type::bspline, 200, 150, 3),
                            random_surface(surface_type::natural, 5, 6, 4),
                            random_surface(surface_type::cardinal, 40, 30, 5)};
  b[0].samples_u = b[0].samples_v = 6;
  b[1].at_uv = {0.5, 0.5, 4.9, 3.1, 0, 0};
  for (unsigned threads : {1u, 3u}) {
    const auto engine = make_cpu_surface_engine(threads);
    for (const surface_options o :
         {surface_options{.derivatives = 0, .normals = true}, surface_options{.derivatives = 2}}) {
      const surface_samples whole = engine->evaluate(b, o);
      collecting_sink sink(o);
      const surface_stats stats = engine->evaluate(b, o, sink);
      EXPECT_EQ(stats.first, whole.first);
      EXPECT_EQ(sink.rows_seen, whole.first.back());
      EXPECT_GT(sink.calls, 1u);
      const auto same = [](const std::vector<glm::vec4>& x, const std::vector<glm::vec4>& y) {
        return x.size() == y.size() &&
               (x.empty() || std::memcmp(x.data(), y.data(), x.size() * sizeof(glm::vec4)) == 0);
      };
      EXPECT_TRUE(same(sink.out.position, whole.position));
      EXPECT_TRUE(same(sink.out.su, whole.su));
      EXPECT_TRUE(same(sink.out.svv, whole.svv));
      EXPECT_TRUE(same(sink.out.normal, whole.normal));
    }
  }
  // A sink that throws ends the evaluation with its exception.
  struct failing final : surface_sink {
    void consume(std::uint64_t, std::uint64_t, const surface_columns&) override {
      throw std::runtime_error("disk full");
    }
  } fails;
  EXPECT_THROW((void)make_cpu_surface_engine()->evaluate(b, {}, fails), std::runtime_error);
}

TEST(Surfaces, BadInputNamesTheSurfaceAndThePoint) {
  const auto message = [](const surface& s) {
    try {
      (void)make_cpu_surface_engine()->evaluate({surface{}, s});
    } catch (const input_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  // The first surface of each batch is empty: the message must name the first bad one.
  EXPECT_EQ(message(random_surface(surface_type::bspline, 3, 3, 1)),
            "surface 0: 0 columns: an open bspline surface needs at least 2");
  const auto only = [](const surface& s) {
    try {
      (void)make_cpu_surface_engine()->evaluate({random_surface(surface_type::bspline, 2, 2, 1), s});
    } catch (const input_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  surface nan = random_surface(surface_type::bspline, 3, 4, 1);
  nan.points[(2 * 4 + 1) * 3 + 2] = std::nanf("");
  EXPECT_EQ(only(nan), "surface 1: point (row 2, column 1): its points component 2 is not finite");
  surface ragged = random_surface(surface_type::bspline, 3, 4, 1);
  ragged.points.pop_back();
  EXPECT_EQ(only(ragged), "surface 1: points holds 35 floats; 3 rows x 4 columns x 3 components need 36");
  surface small = random_surface(surface_type::natural, 1, 4, 1);
  EXPECT_EQ(only(small), "surface 1: 1 rows: an open natural surface needs at least 2");
  surface net = random_surface(surface_type::bezier, 4, 5, 1);
  EXPECT_EQ(only(net),
            "surface 1: 5 columns: an open bezier surface needs 3m + 1 of them (4, 7, 10, ...): 4 x 4 nets sharing "
            "their edges");
  surface repeated = random_surface(surface_type::cardinal, 3, 3, 1);
  repeated.exponent_u = 0.5f;
  for (std::uint32_t r = 0; r < 3; ++r) {
    for (int k = 0; k < 3; ++k)
      repeated.points[(r * 3 + 2) * 3 + static_cast<std::uint32_t>(k)] =
          repeated.points[(r * 3 + 1) * 3 + static_cast<std::uint32_t>(k)];
  }
  EXPECT_EQ(only(repeated),
            "surface 1: every row from column 1 to column 2 is a repeated point, so the u knots (exponent 0.5) do "
            "not advance there; use exponent 0 or remove the repeated column");
  surface pairs = random_surface(surface_type::bspline, 3, 3, 1);
  pairs.at_uv = {0.5, 0.5, 2.5, 0.1};
  EXPECT_EQ(only(pairs), "surface 1: at_uv pair 1: u 2.5 is outside [0, 2] (its 2 patches along u)");
  surface flat = random_surface(surface_type::bspline, 3, 3, 1);
  flat.components = 2;
  flat.points.resize(18);
  try {
    (void)make_cpu_surface_engine()->evaluate({flat}, {.normals = true});
    ADD_FAILURE() << "normals of 2 components";
  } catch (const input_error& e) {
    EXPECT_STREQ(e.what(), "surface 0: normals need 3 components; the surface has 2");
  }
  surface end = random_surface(surface_type::natural, 3, 3, 1);
  end.end_v = end_condition::reflect;
  EXPECT_EQ(only(end),
            "surface 1: end_v 'reflect' does not apply to an open natural direction (bspline and cardinal take "
            "reflect or duplicate, natural takes natural, on an open direction)");
}

}  // namespace
}  // namespace vkinterp::test
