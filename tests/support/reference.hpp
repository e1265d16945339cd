#pragma once
// Independent double-precision evaluation of the curves, written from the formulas of
// docs/MATH.md and the papers it cites, not from the library's code: the four blending
// polynomials of Ogniewski's lecture on interpolation splines for uniform cardinal curves, the
// Barry-Goldman pyramid for other knot exponents, the power-basis Hermite form, a dense Gaussian
// elimination for natural splines, the classic B-spline blending functions, the Kochanek-Bartels
// tangents, Steffen's branches, and the sampling contract of docs/JOB_FORMAT.md.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <vector>

#include "vkinterp/curve.hpp"

namespace vkinterp::test {

using dvec4 = std::array<double, 4>;

inline dvec4 operator+(dvec4 a, const dvec4& b) {
  for (int k = 0; k < 4; ++k) a[k] += b[k];
  return a;
}
inline dvec4 operator-(dvec4 a, const dvec4& b) {
  for (int k = 0; k < 4; ++k) a[k] -= b[k];
  return a;
}
inline dvec4 operator*(double s, dvec4 a) {
  for (double& v : a) v *= s;
  return a;
}
inline double norm(const dvec4& a) {
  return std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2] + a[3] * a[3]);
}

struct reference_row {
  std::size_t curve;
  std::uint64_t segment;
  double u;
  dvec4 position{};
  dvec4 derivative{};  // d/du
  dvec4 second{};      // d2/du2
};

// The lecture's blending polynomials of P-1, P0, P1, P2 at u for tension a, and their derivatives.
inline std::array<double, 4> seed_blend(double a, double u) {
  const double u2 = u * u, u3 = u2 * u;
  return {-a * u3 + 2 * a * u2 - a * u, (2 - a) * u3 + (a - 3) * u2 + 1, (a - 2) * u3 + (3 - 2 * a) * u2 + a * u,
          a * u3 - a * u2};
}
inline std::array<double, 4> seed_blend_derivative(double a, double u) {
  const double u2 = u * u;
  return {-3 * a * u2 + 4 * a * u - a, 3 * (2 - a) * u2 + 2 * (a - 3) * u, 3 * (a - 2) * u2 + 2 * (3 - 2 * a) * u + a,
          3 * a * u2 - 2 * a * u};
}
inline std::array<double, 4> seed_blend_second(double a, double u) {
  return {-6 * a * u + 4 * a, 6 * (2 - a) * u + 2 * (a - 3), 6 * (a - 2) * u + 2 * (3 - 2 * a), 6 * a * u - 2 * a};
}

// Power-basis Hermite weights of P0, m0, P1, m1 and their derivatives.
inline std::array<double, 4> hermite_power(double u) {
  const double u2 = u * u, u3 = u2 * u;
  return {2 * u3 - 3 * u2 + 1, u3 - 2 * u2 + u, -2 * u3 + 3 * u2, u3 - u2};
}
inline std::array<double, 4> hermite_power_derivative(double u) {
  const double u2 = u * u;
  return {6 * u2 - 6 * u, 3 * u2 - 4 * u + 1, -6 * u2 + 6 * u, 3 * u2 - 2 * u};
}
inline std::array<double, 4> hermite_power_second(double u) {
  return {12 * u - 6, 6 * u - 4, -12 * u + 6, 6 * u - 2};
}

inline dvec4 point(const curve& c, const std::vector<float>& v, std::int64_t i) {
  dvec4 p{0, 0, 0, 0};
  for (std::uint32_t k = 0; k < c.components; ++k) p[k] = v[static_cast<std::size_t>(i) * c.components + k];
  return p;
}

inline std::int64_t wrap(const curve& c, std::int64_t i) {
  const auto n = static_cast<std::int64_t>(c.point_count());
  return ((i % n) + n) % n;
}

// P[i] for i in -1..n+1: wrapped on closed curves; beyond open ends the reflection of the
// neighbour (the default) or the end point itself (end "duplicate").
inline dvec4 extended_point(const curve& c, std::int64_t i) {
  const auto n = static_cast<std::int64_t>(c.point_count());
  if (c.closed) return point(c, c.points, wrap(c, i));
  if (i >= 0 && i < n) return point(c, c.points, i);
  const std::int64_t end = i < 0 ? 0 : n - 1, inner = i < 0 ? 1 : n - 2;
  const dvec4 e = point(c, c.points, end);
  if (c.end == end_condition::duplicate) return e;
  return 2 * e - point(c, c.points, inner);
}

struct value {
  dvec4 position{}, derivative{}, second{};
};

inline value hermite_value(const dvec4& p0, const dvec4& m0, const dvec4& p1, const dvec4& m1, double u) {
  const auto w = hermite_power(u), dw = hermite_power_derivative(u), ddw = hermite_power_second(u);
  const dvec4 in[4] = {p0, m0, p1, m1};
  value v;
  for (int q = 0; q < 4; ++q) {
    v.position = v.position + w[q] * in[q];
    v.derivative = v.derivative + dw[q] * in[q];
    v.second = v.second + ddw[q] * in[q];
  }
  return v;
}

// Derivatives of a cubic f in u by 5-point central differences: exact for cubics up to rounding.
inline value differentiate(const std::function<dvec4(double)>& f, double u) {
  const double h = 1e-2;
  const dvec4 fm2 = f(u - 2 * h), fm1 = f(u - h), f0 = f(u), fp1 = f(u + h), fp2 = f(u + 2 * h);
  value v;
  v.position = f0;
  v.derivative = (1 / (12 * h)) * ((fm2 - fp2) + 8 * (fp1 - fm1));
  v.second = (1 / (12 * h * h)) * ((-1.0 * fm2 - fp2) + 16 * (fm1 + fp1) - 30 * f0);
  return v;
}

// Barry-Goldman pyramid (docs/MATH.md section 4) for the segment P1..P2 at u in [0, 1].
inline dvec4 barry_goldman(const dvec4& P0, const dvec4& P1, const dvec4& P2, const dvec4& P3, double t0, double t1,
                           double t2, double t3, double u) {
  const double t = t1 + u * (t2 - t1);
  auto lerp = [&](const dvec4& a, const dvec4& b, double ta, double tb) {
    return (1 / (tb - ta)) * ((tb - t) * a + (t - ta) * b);
  };
  const dvec4 A1 = lerp(P0, P1, t0, t1), A2 = lerp(P1, P2, t1, t2), A3 = lerp(P2, P3, t2, t3);
  const dvec4 B1 = lerp(A1, A2, t0, t2), B2 = lerp(A2, A3, t1, t3);
  return lerp(B1, B2, t1, t2);
}

// Natural-spline tangents with unit knot spacing, by dense Gaussian elimination with partial
// pivoting of the full system (not the Thomas algorithm the library uses).
inline std::vector<dvec4> natural_tangents(const curve& c) {
  const auto n = static_cast<int>(c.point_count());
  std::vector<std::vector<double>> A(n, std::vector<double>(n, 0.0));
  std::vector<dvec4> rhs(n);
  auto P = [&](int i) { return point(c, c.points, wrap(c, i)); };
  const bool clamped = c.end == end_condition::tangents;
  for (int i = 0; i < n; ++i) {
    if (c.closed) {
      A[i][wrap(c, i - 1)] += 1;
      A[i][i] += 4;
      A[i][wrap(c, i + 1)] += 1;
      rhs[i] = 3 * (P(i + 1) - P(i - 1));
    } else if (i == 0 || i == n - 1) {
      if (clamped) {
        A[i][i] = 1;
        rhs[i] = point(c, c.end_tangents, i == 0 ? 0 : 1);
      } else if (i == 0) {
        A[0][0] = 2, A[0][1] = 1, rhs[0] = 3 * (P(1) - P(0));
      } else {
        A[i][i - 1] = 1, A[i][i] = 2, rhs[i] = 3 * (P(i) - P(i - 1));
      }
    } else {
      A[i][i - 1] = 1, A[i][i] = 4, A[i][i + 1] = 1;
      rhs[i] = 3 * (P(i + 1) - P(i - 1));
    }
  }
  for (int col = 0; col < n; ++col) {
    int pivot = col;
    for (int r = col + 1; r < n; ++r) {
      if (std::fabs(A[r][col]) > std::fabs(A[pivot][col])) pivot = r;
    }
    std::swap(A[col], A[pivot]);
    std::swap(rhs[col], rhs[pivot]);
    for (int r = col + 1; r < n; ++r) {
      const double f = A[r][col] / A[col][col];
      for (int k = col; k < n; ++k) A[r][k] -= f * A[col][k];
      rhs[r] = rhs[r] - f * rhs[col];
    }
  }
  std::vector<dvec4> x(n);
  for (int i = n - 1; i >= 0; --i) {
    dvec4 s = rhs[i];
    for (int k = i + 1; k < n; ++k) s = s - A[i][k] * x[k];
    x[i] = (1 / A[i][i]) * s;
  }
  return x;
}

// Steffen (1990) slope at a point from the chords on either side, unit spacing, as its branches.
inline double steffen(double before, double after) {
  if (before * after <= 0) return 0;
  const double p = 0.5 * (before + after);
  if (std::fabs(p) > 2 * std::fabs(before) || std::fabs(p) > 2 * std::fabs(after)) {
    return 2 * (before > 0 ? 1 : -1) * std::min(std::fabs(before), std::fabs(after));
  }
  return p;
}

inline value evaluate_segment(const curve& c, const std::vector<dvec4>& natural, std::int64_t j, double u) {
  auto P = [&](std::int64_t i) { return extended_point(c, i); };
  const auto segments = static_cast<std::int64_t>(c.segment_count());
  const bool first = j == 0 && !c.closed, last = j == segments - 1 && !c.closed;
  const bool given = c.end == end_condition::tangents;
  auto override_ends = [&](dvec4& m0, dvec4& m1) {
    if (given && first) m0 = point(c, c.end_tangents, 0);
    if (given && last) m1 = point(c, c.end_tangents, 1);
  };
  switch (c.type) {
    case curve_type::linear: {
      const dvec4 p0 = P(j), p1 = P(j + 1);
      return {(1 - u) * p0 + u * p1, p1 - p0, {}};
    }
    case curve_type::hermite: {
      const auto t = [&](std::int64_t i) { return point(c, c.tangents, wrap(c, i)); };
      return hermite_value(P(j), t(j), P(j + 1), t(j + 1), u);
    }
    case curve_type::natural:
      return hermite_value(P(j), natural[wrap(c, j)], P(j + 1), natural[wrap(c, j + 1)], u);
    case curve_type::bspline: {
      // The classic blending functions (1-u)^3, 3u^3 - 6u^2 + 4, -3u^3 + 3u^2 + 3u + 1, u^3, over 6.
      const double w[4] = {(1 - u) * (1 - u) * (1 - u), 3 * u * u * u - 6 * u * u + 4,
                           -3 * u * u * u + 3 * u * u + 3 * u + 1, u * u * u};
      const double dw[4] = {-3 * (1 - u) * (1 - u), 9 * u * u - 12 * u, -9 * u * u + 6 * u + 3, 3 * u * u};
      const double ddw[4] = {6 * (1 - u), 18 * u - 12, -18 * u + 6, 6 * u};
      value v;
      for (int q = 0; q < 4; ++q) {
        v.position = v.position + (w[q] / 6) * P(j - 1 + q);
        v.derivative = v.derivative + (dw[q] / 6) * P(j - 1 + q);
        v.second = v.second + (ddw[q] / 6) * P(j - 1 + q);
      }
      return v;
    }
    case curve_type::matrix: {
      value v;
      for (int q = 0; q < 4; ++q) {
        const auto m = [&](int i) { return double(c.matrix[i]); };
        const double w = ((m(q) * u + m(4 + q)) * u + m(8 + q)) * u + m(12 + q);
        const double dw = (3 * m(q) * u + 2 * m(4 + q)) * u + m(8 + q);
        const double ddw = 6 * m(q) * u + 2 * m(4 + q);
        v.position = v.position + w * P(j - 1 + q);
        v.derivative = v.derivative + dw * P(j - 1 + q);
        v.second = v.second + ddw * P(j - 1 + q);
      }
      return v;
    }
    case curve_type::kochanek_bartels: {
      auto tcb = [&](std::int64_t i, int k) { return double(c.tcb[3 * wrap(c, i) + k]); };
      const double t0 = tcb(j, 0), c0 = tcb(j, 1), b0 = tcb(j, 2);
      const double t1 = tcb(j + 1, 0), c1 = tcb(j + 1, 1), b1 = tcb(j + 1, 2);
      // Outgoing tangent DD at P[j], incoming DS at P[j+1] (Kochanek and Bartels 1984).
      dvec4 m0 = ((1 - t0) * (1 + b0) * (1 + c0) / 2) * (P(j) - P(j - 1)) +
                 ((1 - t0) * (1 - b0) * (1 - c0) / 2) * (P(j + 1) - P(j));
      dvec4 m1 = ((1 - t1) * (1 + b1) * (1 - c1) / 2) * (P(j + 1) - P(j)) +
                 ((1 - t1) * (1 - b1) * (1 + c1) / 2) * (P(j + 2) - P(j + 1));
      override_ends(m0, m1);
      return hermite_value(P(j), m0, P(j + 1), m1, u);
    }
    case curve_type::monotone: {
      dvec4 m0{}, m1{};
      for (int k = 0; k < 4; ++k) {
        m0[k] = steffen(P(j)[k] - P(j - 1)[k], P(j + 1)[k] - P(j)[k]);
        m1[k] = steffen(P(j + 1)[k] - P(j)[k], P(j + 2)[k] - P(j + 1)[k]);
      }
      override_ends(m0, m1);
      return hermite_value(P(j), m0, P(j + 1), m1, u);
    }
    case curve_type::cardinal:
      break;
  }
  const double a = c.tension, e = c.exponent;
  dvec4 pm1 = P(j - 1), p0 = P(j), p1 = P(j + 1), p2 = P(j + 2);
  if (e == 0) {
    if (given && (first || last)) {
      dvec4 m0 = a * (p1 - pm1), m1 = a * (p2 - p0);
      override_ends(m0, m1);
      return hermite_value(p0, m0, p1, m1, u);
    }
    const auto w = seed_blend(a, u), dw = seed_blend_derivative(a, u), ddw = seed_blend_second(a, u);
    const dvec4 in[4] = {pm1, p0, p1, p2};
    value v;
    for (int q = 0; q < 4; ++q) {
      v.position = v.position + w[q] * in[q];
      v.derivative = v.derivative + dw[q] * in[q];
      v.second = v.second + ddw[q] * in[q];
    }
    return v;
  }
  // Coincident points (docs/FAMILIES.md): a zero-length segment stays at its point; a
  // coincident neighbour is replaced by the reflection of the far point.
  if (norm(p1 - p0) == 0) {
    dvec4 m0{}, m1{};
    override_ends(m0, m1);  // given end tangents still apply
    return hermite_value(p0, m0, p0, m1, u);
  }
  if (norm(p0 - pm1) == 0) pm1 = 2 * p0 - p1;
  if (norm(p2 - p1) == 0) p2 = 2 * p1 - p0;
  const double t0 = 0, t1 = t0 + std::pow(norm(p0 - pm1), e), t2 = t1 + std::pow(norm(p1 - p0), e),
               t3 = t2 + std::pow(norm(p2 - p1), e);
  auto curve_at = [&](double x) { return barry_goldman(pm1, p0, p1, p2, t0, t1, t2, t3, x); };
  if (a == 0.5 && !(given && (first || last))) return differentiate(curve_at, u);
  // Other tensions scale the pyramid's end tangents by 2a (docs/MATH.md section 4).
  dvec4 m0 = (2 * a) * differentiate(curve_at, 0).derivative, m1 = (2 * a) * differentiate(curve_at, 1).derivative;
  override_ends(m0, m1);
  return hermite_value(p0, m0, p1, m1, u);
}

inline std::vector<reference_row> reference_rows(const std::vector<curve>& curves) {
  std::vector<reference_row> rows;
  for (std::size_t ci = 0; ci < curves.size(); ++ci) {
    const curve& c = curves[ci];
    const std::vector<dvec4> natural = c.type == curve_type::natural ? natural_tangents(c) : std::vector<dvec4>{};
    const auto segments = static_cast<std::int64_t>(c.segment_count());
    auto add = [&](std::int64_t j, double u) {
      const value v = evaluate_segment(c, natural, j, u);
      rows.push_back({ci, static_cast<std::uint64_t>(j), u, v.position, v.derivative, v.second});
    };
    if (!c.at.empty()) {
      for (double s : c.at) {
        const auto j = std::min<std::int64_t>(static_cast<std::int64_t>(std::floor(s)), segments - 1);
        add(j, s - static_cast<double>(j));
      }
      continue;
    }
    const std::uint32_t S = c.samples_per_segment;
    for (std::int64_t j = 0; j < segments; ++j) {
      for (std::uint32_t k = 0; k < S; ++k) add(j, static_cast<double>(k) / S);
    }
    add(segments - 1, 1.0);
  }
  return rows;
}

}  // namespace vkinterp::test
