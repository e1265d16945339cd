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
#include <span>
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

inline dvec4 point(const curve& c, std::span<const float> v, std::int64_t i) {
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

// ---- Curves as functions of abscissae (docs/MATH.md section 14) ----
// The slopes from the definitions: the natural spline through its second derivatives (the
// moments M, a dense solve, where the library solves for the slopes), Fritsch-Butland as SciPy's
// PchipInterpolator, Akima (1970) and the modified Akima weights as SciPy's
// Akima1DInterpolator, Steffen (1990) on uneven intervals, and the Barry-Goldman curve's
// derivative at its knots for cardinal curves.

// x of every point, and a closed curve's closing x[n].
inline std::vector<double> reference_abscissae(const curve& c) {
  const auto n = static_cast<std::size_t>(c.point_count());
  std::vector<double> x = c.x.to_vector();
  if (x.empty()) {
    for (std::size_t i = 0; i < n; ++i) x.push_back(double(i));
  }
  if (c.closed) x.push_back(x.front() + (c.x.empty() ? double(n) : c.period));
  return x;
}

// Dense Gaussian elimination with partial pivoting, one right-hand side.
inline std::vector<double> dense_solve(std::vector<std::vector<double>> A, std::vector<double> r) {
  const std::size_t n = r.size();
  for (std::size_t col = 0; col < n; ++col) {
    std::size_t pivot = col;
    for (std::size_t i = col + 1; i < n; ++i) {
      if (std::fabs(A[i][col]) > std::fabs(A[pivot][col])) pivot = i;
    }
    std::swap(A[col], A[pivot]);
    std::swap(r[col], r[pivot]);
    for (std::size_t i = col + 1; i < n; ++i) {
      const double f = A[i][col] / A[col][col];
      for (std::size_t k = col; k < n; ++k) A[i][k] -= f * A[col][k];
      r[i] -= f * r[col];
    }
  }
  std::vector<double> out(n);
  for (std::size_t i = n; i-- > 0;) {
    double s = r[i];
    for (std::size_t k = i + 1; k < n; ++k) s -= A[i][k] * out[k];
    out[i] = s / A[i][i];
  }
  return out;
}

inline double sgn(double v) {
  return v > 0 ? 1.0 : v < 0 ? -1.0 : 0.0;
}

// dy/dx of component k at every point.
inline std::vector<double> reference_slopes(const curve& c, const std::vector<double>& x, std::uint32_t k) {
  const auto n = static_cast<std::size_t>(c.point_count());
  const std::size_t segs = c.segment_count();
  auto y = [&](std::size_t i) { return double(c.points[(i % n) * c.components + k]); };
  std::vector<double> h(segs), s(segs);
  for (std::size_t j = 0; j < segs; ++j) h[j] = x[j + 1] - x[j], s[j] = (y(j + 1) - y(j)) / h[j];
  auto H = [&](std::ptrdiff_t j) {
    return h[static_cast<std::size_t>((j + std::ptrdiff_t(segs)) % std::ptrdiff_t(segs))];
  };
  auto S = [&](std::ptrdiff_t j) {
    return s[static_cast<std::size_t>((j + std::ptrdiff_t(segs)) % std::ptrdiff_t(segs))];
  };
  const bool given_ends = c.end == end_condition::tangents && !c.closed;
  const double e0 = given_ends ? double(c.end_tangents[k]) : 0,
               e1 = given_ends ? double(c.end_tangents[c.components + k]) : 0;
  std::vector<double> d(n);
  switch (c.type) {
    case curve_type::linear:
      return d;
    case curve_type::hermite:
      for (std::size_t i = 0; i < n; ++i) d[i] = c.tangents[i * c.components + k];
      return d;
    case curve_type::natural: {
      // Moments: h[i-1] M[i-1] + 2 (h[i-1] + h[i]) M[i] + h[i] M[i+1] = 6 (s[i] - s[i-1]).
      std::vector<std::vector<double>> A(n, std::vector<double>(n, 0.0));
      std::vector<double> r(n, 0.0);
      auto inner = [&](std::size_t i) {
        const auto j = static_cast<std::ptrdiff_t>(i);
        A[i][(i + n - 1) % n] += H(j - 1);
        A[i][i] += 2 * (H(j - 1) + H(j));
        A[i][(i + 1) % n] += H(j);
        r[i] = 6 * (S(j) - S(j - 1));
      };
      const bool knot = c.end == end_condition::not_a_knot;
      if (c.closed) {
        for (std::size_t i = 0; i < n; ++i) inner(i);
      } else if (knot && n <= 3) {
        // A line (n = 2: no curvature), or the parabola through three points (one second
        // derivative, M0 = M1 = M2, with the inner row).
        for (std::size_t i = 0; i < n; ++i) A[i][i] = 1;
        if (n == 3) {
          A[1][1] = 0;
          inner(1);
          A[0][1] = -1;
          A[2][1] = -1;
        }
      } else {
        for (std::size_t i = 1; i + 1 < n; ++i) inner(i);
        if (knot) {  // the third derivative continuous at x[1] and x[n-2]
          A[0][0] = -1 / h[0], A[0][1] = 1 / h[0] + 1 / h[1], A[0][2] = -1 / h[1];
          A[n - 1][n - 3] = -1 / h[n - 3], A[n - 1][n - 2] = 1 / h[n - 3] + 1 / h[n - 2],
                       A[n - 1][n - 1] = -1 / h[n - 2];
        } else if (given_ends) {
          A[0][0] = 2 * h[0], A[0][1] = h[0], r[0] = 6 * (s[0] - e0);
          A[n - 1][n - 2] = h[n - 2], A[n - 1][n - 1] = 2 * h[n - 2], r[n - 1] = 6 * (e1 - s[n - 2]);
        } else {
          A[0][0] = 1, A[n - 1][n - 1] = 1;
        }
      }
      const std::vector<double> M = dense_solve(A, r);
      for (std::size_t i = 0; i < n; ++i) {
        if (i < segs) {
          d[i] = s[i] - h[i] * (2 * M[i] + M[(i + 1) % n]) / 6;
        } else {
          d[i] = s[i - 1] + h[i - 1] * (M[i - 1] + 2 * M[i]) / 6;
        }
      }
      return d;
    }
    case curve_type::pchip: {
      if (!c.closed && n == 2) return {s[0], s[0]};
      for (std::size_t i = 0; i < n; ++i) {
        const auto j = static_cast<std::ptrdiff_t>(i);
        if (!c.closed && (i == 0 || i + 1 == n)) {
          // The three-point end formula, kept to the chord's sign and three times its size.
          const double h0 = i == 0 ? h[0] : h[n - 2], h1 = i == 0 ? h[1] : h[n - 3];
          const double m0 = i == 0 ? s[0] : s[n - 2], m1 = i == 0 ? s[1] : s[n - 3];
          double e = ((2 * h0 + h1) * m0 - h0 * m1) / (h0 + h1);
          if (sgn(e) != sgn(m0))
            e = 0;
          else if (sgn(m0) != sgn(m1) && std::fabs(e) > 3 * std::fabs(m0))
            e = 3 * m0;
          d[i] = e;
          continue;
        }
        const double a = S(j - 1), b = S(j);
        if (a * b <= 0) {
          d[i] = 0;
          continue;
        }
        const double w1 = 2 * H(j) + H(j - 1), w2 = H(j) + 2 * H(j - 1);
        d[i] = (w1 + w2) / (w1 / a + w2 / b);
      }
      return d;
    }
    case curve_type::akima:
    case curve_type::makima:
      break;  // below: the threshold needs every component
    case curve_type::monotone:
    case curve_type::cardinal:
      for (std::size_t i = 0; i < n; ++i) {
        const auto j = static_cast<std::ptrdiff_t>(i);
        double a, b, ha, hb;
        if (!c.closed && i == 0) {
          b = s[0], hb = ha = h[0], a = c.end == end_condition::duplicate ? 0.0 : s[0];
        } else if (!c.closed && i + 1 == n) {
          a = s[n - 2], ha = hb = h[n - 2], b = c.end == end_condition::duplicate ? 0.0 : s[n - 2];
        } else {
          a = S(j - 1), b = S(j), ha = H(j - 1), hb = H(j);
        }
        if (c.type == curve_type::monotone) {
          const double p = (a * hb + b * ha) / (ha + hb);
          d[i] = a * b <= 0 ? 0.0 : 2 * sgn(a) * std::min({std::fabs(a), std::fabs(b), 0.5 * std::fabs(p)});
        } else {
          // The Barry-Goldman curve's derivative at x[i], from the points around it.
          const double pm = -a * ha, pp = b * hb;  // P[i-1] - P[i] and P[i+1] - P[i]
          d[i] = 2 * double(c.tension) * ((0 - pm) / ha - (pp - pm) / (ha + hb) + pp / hb);
        }
      }
      if (given_ends) d[0] = e0, d[n - 1] = e1;
      return d;
    default:
      break;
  }
  return d;
}

// Akima slopes of every component (the threshold is over all of them, as SciPy's).
inline std::vector<std::vector<double>> reference_akima(const curve& c, const std::vector<double>& x) {
  const auto n = static_cast<std::size_t>(c.point_count());
  const std::size_t segs = c.segment_count();
  const bool modified = c.type == curve_type::makima;
  std::vector<std::vector<double>> out(c.components, std::vector<double>(n));
  std::vector<std::vector<double>> f1(c.components), f2(c.components), ext(c.components);
  double largest = 0;
  for (std::uint32_t k = 0; k < c.components; ++k) {
    auto y = [&](std::size_t i) { return double(c.points[(i % n) * c.components + k]); };
    std::vector<double> s(segs);
    for (std::size_t j = 0; j < segs; ++j) s[j] = (y(j + 1) - y(j)) / (x[j + 1] - x[j]);
    if (!c.closed && n == 2) {
      out[k] = {s[0], s[0]};
      continue;
    }
    // m[q] = s[q - 2], two more each side.
    std::vector<double> m(segs + 4);
    for (std::size_t q = 0; q < segs + 4; ++q) {
      const auto j = static_cast<std::ptrdiff_t>(q) - 2;
      if (c.closed)
        m[q] = s[static_cast<std::size_t>((j + 2 * std::ptrdiff_t(segs)) % std::ptrdiff_t(segs))];
      else if (j >= 0 && j < std::ptrdiff_t(segs))
        m[q] = s[static_cast<std::size_t>(j)];
    }
    if (!c.closed) {
      m[1] = 2 * s[0] - s[1];
      m[0] = 2 * m[1] - s[0];
      m[segs + 2] = 2 * s[segs - 1] - s[segs - 2];
      m[segs + 3] = 2 * m[segs + 2] - s[segs - 1];
    }
    for (std::size_t i = 0; i < n; ++i) {
      double a = std::fabs(m[i + 3] - m[i + 2]), b = std::fabs(m[i + 1] - m[i]);
      if (modified) a += 0.5 * std::fabs(m[i + 3] + m[i + 2]), b += 0.5 * std::fabs(m[i + 1] + m[i]);
      f1[k].push_back(a);
      f2[k].push_back(b);
      largest = std::max(largest, a + b);
    }
    ext[k] = m;
  }
  for (std::uint32_t k = 0; k < c.components; ++k) {
    if (ext[k].empty()) continue;
    const std::vector<double>& m = ext[k];
    for (std::size_t i = 0; i < n; ++i) {
      const double sum = f1[k][i] + f2[k][i];
      out[k][i] = sum > 1e-9 * largest ? (f1[k][i] * m[i + 1] + f2[k][i] * m[i + 2]) / sum : 0.5 * (m[i] + m[i + 3]);
    }
  }
  return out;
}

// Slopes of every point as vectors.
inline std::vector<dvec4> reference_slope_vectors(const curve& c, const std::vector<double>& x) {
  const auto n = static_cast<std::size_t>(c.point_count());
  std::vector<dvec4> d(n, dvec4{0, 0, 0, 0});
  if (c.type == curve_type::akima || c.type == curve_type::makima) {
    const auto a = reference_akima(c, x);
    for (std::uint32_t k = 0; k < c.components; ++k)
      for (std::size_t i = 0; i < n; ++i) d[i][k] = a[k][i];
    return d;
  }
  for (std::uint32_t k = 0; k < c.components; ++k) {
    const std::vector<double> s = reference_slopes(c, x, k);
    for (std::size_t i = 0; i < n; ++i) d[i][k] = s[i];
  }
  return d;
}

// The curve at u of segment j, derivatives in x.
inline value abscissa_segment(const curve& c, const std::vector<double>& x, const std::vector<dvec4>& d, std::size_t j,
                              double u) {
  const auto n = static_cast<std::size_t>(c.point_count());
  const dvec4 p0 = point(c, c.points, static_cast<std::int64_t>(j)),
              p1 = point(c, c.points, static_cast<std::int64_t>((j + 1) % n));
  const double h = x[j + 1] - x[j];
  if (c.type == curve_type::linear) return {(1 - u) * p0 + u * p1, (1 / h) * (p1 - p0), {}};
  value v = hermite_value(p0, h * d[j], p1, h * d[(j + 1) % n], u);
  v.derivative = (1 / h) * v.derivative;
  v.second = (1 / (h * h)) * v.second;
  return v;
}

// The curve at abscissa q, with its extrapolation beyond the ends.
inline value abscissa_query(const curve& c, const std::vector<double>& x, const std::vector<dvec4>& d, double q) {
  const std::size_t segs = c.segment_count();
  const double lo = x.front(), hi = x.back();
  extrapolation e = c.extrapolate;
  if (e == extrapolation::automatic) e = c.closed ? extrapolation::periodic : extrapolation::error;
  if (e == extrapolation::periodic) {
    q = lo + std::fmod(q - lo, hi - lo);
    if (q < lo) q += hi - lo;
  }
  if ((q < lo || q > hi) && (e == extrapolation::clamp || e == extrapolation::linear)) {
    const bool above = q > hi;
    const std::size_t j = above ? segs - 1 : 0;
    const value end = abscissa_segment(c, x, d, j, above ? 1.0 : 0.0);
    if (e == extrapolation::clamp) return {end.position, {}, {}};
    return {end.position + (q - (above ? hi : lo)) * end.derivative, end.derivative, {}};
  }
  std::size_t j = 0;
  while (j + 1 < segs && x[j + 1] <= q) ++j;
  return abscissa_segment(c, x, d, j, (q - x[j]) / (x[j + 1] - x[j]));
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
    case curve_type::pchip:  // these use abscissae (reference_rows)
    case curve_type::akima:
    case curve_type::makima:
      return {};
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
    if (c.uses_abscissae()) {
      const std::vector<double> x = reference_abscissae(c);
      const std::vector<dvec4> d = reference_slope_vectors(c, x);
      auto add = [&](std::size_t j, double u, const value& v) {
        rows.push_back({ci, static_cast<std::uint64_t>(j), u, v.position, v.derivative, v.second});
      };
      const std::size_t segs = c.segment_count();
      if (!c.at_x.empty()) {
        for (double q : c.at_x) add(0, q, abscissa_query(c, x, d, q));
      } else if (!c.at.empty()) {
        for (double s : c.at) {
          const std::size_t j = std::min<std::size_t>(static_cast<std::size_t>(std::floor(s)), segs - 1);
          add(j, s - double(j), abscissa_segment(c, x, d, j, s - double(j)));
        }
      } else {
        const std::uint32_t S = c.samples_per_segment;
        for (std::size_t j = 0; j < segs; ++j) {
          for (std::uint32_t k = 0; k < S; ++k) add(j, double(k) / S, abscissa_segment(c, x, d, j, double(k) / S));
        }
        add(segs - 1, 1.0, abscissa_segment(c, x, d, segs - 1, 1.0));
      }
      continue;
    }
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
