#include "core/arc_length.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "vkinterp/error.hpp"

namespace vkinterp::detail {

namespace {

double speed(const std::array<double, 12>& d, std::uint32_t components, double u) {
  double s = 0;
  for (std::uint32_t k = 0; k < components; ++k) {
    const double v = (d[k] * u + d[4 + k]) * u + d[8 + k];
    s += v * v;
  }
  return std::sqrt(s);
}

struct integral {
  double value = 0;
  double error = 0;  // sum of |S(halves) - S(whole)| over the accepted intervals
};

// Adaptive Simpson of the speed on [a, b] to an absolute tolerance.
void simpson(const std::array<double, 12>& d, std::uint32_t n, double a, double b, double fa, double fm, double fb,
             double whole, double tolerance, int depth, integral& out) {
  const double m = 0.5 * (a + b), lm = 0.5 * (a + m), rm = 0.5 * (m + b);
  const double flm = speed(d, n, lm), frm = speed(d, n, rm);
  const double left = (m - a) / 6 * (fa + 4 * flm + fm), right = (b - m) / 6 * (fm + 4 * frm + fb);
  const double diff = left + right - whole;
  if (depth >= 48 || std::fabs(diff) <= 15 * tolerance) {
    out.value += left + right + diff / 15;
    out.error += std::fabs(diff);
    return;
  }
  simpson(d, n, a, m, fa, flm, fm, left, tolerance / 2, depth + 1, out);
  simpson(d, n, m, b, fm, frm, fb, right, tolerance / 2, depth + 1, out);
}

integral integrate(const std::array<double, 12>& d, std::uint32_t n, double a, double b, double tolerance) {
  integral out;
  if (b <= a) return out;
  const double fa = speed(d, n, a), fm = speed(d, n, 0.5 * (a + b)), fb = speed(d, n, b);
  // Start from 4 panels so that a kink near the middle of a segment is never skipped.
  const double h = (b - a) / 4;
  for (int i = 0; i < 4; ++i) {
    const double x0 = a + i * h, x1 = i == 3 ? b : x0 + h;
    const double f0 = i == 0 ? fa : speed(d, n, x0), f1 = i == 3 ? fb : speed(d, n, x1);
    const double fx = speed(d, n, 0.5 * (x0 + x1));
    simpson(d, n, x0, x1, f0, fx, f1, (x1 - x0) / 6 * (f0 + 4 * fx + f1), tolerance / 4, 0, out);
  }
  (void)fm;
  return out;
}

}  // namespace

std::vector<sample_parameter> arc_length_nodes(const curve& c) {
  const std::uint64_t segments = c.segment_count();
  std::vector<sample_parameter> out;
  out.reserve(segments * arc_nodes_per_segment);
  for (std::uint64_t j = 0; j < segments; ++j) {
    for (float u : {0.0f, 0.5f, 1.0f}) out.push_back({static_cast<std::uint32_t>(j), u});
  }
  return out;
}

curve moved_to_origin(curve c) {
  if (c.type == curve_type::matrix) {
    // F(u) = [u^3 u^2 u 1] M P: a translation of P moves F alike when M 1 = (0, 0, 0, 1).
    for (int r = 0; r < 4; ++r) {
      double sum = 0;
      for (int k = 0; k < 4; ++k) sum += c.matrix[4 * r + k];
      if (sum != (r == 3 ? 1.0 : 0.0)) return c;
    }
  }
  const std::vector<float> origin(c.points.begin(), c.points.begin() + c.components);
  for (std::size_t i = 0; i < c.points.size(); ++i) c.points[i] -= origin[i % c.components];
  return c;
}

namespace {

// The largest |coordinate| among the points segment j reads (P[j-1] to P[j+2], wrapped on a
// closed curve, clamped on an open one: ghost points are combinations of these).
double window_magnitude(const curve& c, std::uint64_t j) {
  const auto n = static_cast<std::int64_t>(c.point_count());
  double m = 0;
  for (std::int64_t i = static_cast<std::int64_t>(j) - 1; i <= static_cast<std::int64_t>(j) + 2; ++i) {
    const std::int64_t at = c.closed ? ((i % n) + n) % n : std::clamp<std::int64_t>(i, 0, n - 1);
    for (std::uint32_t k = 0; k < c.components; ++k) {
      m = std::max(m, static_cast<double>(std::fabs(c.points[static_cast<std::size_t>(at) * c.components + k])));
    }
  }
  return m;
}

}  // namespace

arc_table build_arc_table(const curve& c, const glm::vec4* derivatives) {
  const std::uint64_t segments = c.segment_count();
  arc_table t;
  t.components = c.components;
  t.derivative.resize(segments);
  t.cumulative.reserve(segments + 1);
  t.cumulative.push_back(0.0);
  double max_speed = 0, scale = 0, rounding = 0;
  // ULPs of a segment's largest input the float32 derivative may be off by, per component: the
  // derivative weights sum to at most 3 for the point terms and 1 for each tangent term, the
  // tangents themselves are combinations of points with factors up to 4 (Kochanek-Bartels), and
  // each product and sum rounds. A user matrix adds its own weights.
  double weight = 16;
  if (c.type == curve_type::matrix) {
    for (const float m : c.matrix) weight += 4 * std::fabs(m);
  }
  for (std::uint64_t j = 0; j < segments; ++j) {
    const glm::vec4* d = derivatives + j * arc_nodes_per_segment;
    auto& q = t.derivative[j];
    double input = window_magnitude(c, j);
    for (int node = 0; node < arc_nodes_per_segment; ++node) {
      for (std::uint32_t k = 0; k < c.components; ++k) input = std::max(input, std::fabs(double(d[node][k])));
    }
    rounding += weight * input;
    for (std::uint32_t k = 0; k < 4; ++k) {
      // The quadratic through (0, d0), (1/2, dm), (1, d1).
      const double d0 = d[0][k], dm = d[1][k], d1 = d[2][k];
      q[k] = 2 * d0 - 4 * dm + 2 * d1;
      q[4 + k] = -3 * d0 + 4 * dm - d1;
      q[8 + k] = d0;
      scale = std::max({scale, std::fabs(d0), std::fabs(dm), std::fabs(d1)});
    }
    max_speed =
        std::max({max_speed, speed(q, c.components, 0), speed(q, c.components, 0.5), speed(q, c.components, 1)});
  }
  const double tolerance = 1e-12 * std::max(scale, std::numeric_limits<double>::min());
  double quadrature = 0;
  for (std::uint64_t j = 0; j < segments; ++j) {
    const integral i = integrate(t.derivative[j], c.components, 0, 1, tolerance);
    t.cumulative.push_back(t.cumulative.back() + i.value);
    quadrature += i.error;
  }
  t.length = t.cumulative.back();
  // The quadrature's own estimate, the float32 rounding of the derivatives the kernels return
  // (relative eps on each, so about 2 eps of the length, and the ULPs of each segment's inputs,
  // over a segment's unit parameter interval), and of the sample parameters u.
  const double eps = std::numeric_limits<float>::epsilon();
  t.error_bound = quadrature + 2 * eps * t.length + eps * max_speed + eps * std::sqrt(double(c.components)) * rounding;
  return t;
}

std::vector<sample_parameter> equal_arc_parameters(const curve& c, const arc_table& table, std::uint32_t count,
                                                   const std::atomic<bool>* cancel) {
  const std::uint64_t segments = c.segment_count();
  std::vector<sample_parameter> out(count);
  for (std::uint32_t k = 0; k < count; ++k) {
    if (k % 4096 == 0 && cancel && cancel->load(std::memory_order_relaxed)) throw cancelled_error();
    if (k == 0 || k + 1 == count) {  // the ends exactly
      out[k] = k == 0 ? sample_parameter{0, 0.0f} : sample_parameter{static_cast<std::uint32_t>(segments - 1), 1.0f};
      continue;
    }
    const double target = table.length * k / (count - 1);
    const auto it = std::upper_bound(table.cumulative.begin(), table.cumulative.end(), target);
    const auto j = std::min<std::uint64_t>(
        static_cast<std::uint64_t>(std::max<std::ptrdiff_t>(it - table.cumulative.begin() - 1, 0)), segments - 1);
    const auto& d = table.derivative[j];
    const double want = target - table.cumulative[j];
    const double seg = table.cumulative[j + 1] - table.cumulative[j];
    const double tolerance = 1e-13 * std::max(seg, 1e-300);
    // Solve integral(0, u) = want: Newton on the speed, kept inside a shrinking bracket.
    double lo = 0, hi = 1, u = seg > 0 ? std::clamp(want / seg, 0.0, 1.0) : 0.0;
    for (int iter = 0; iter < 100 && hi - lo > 1e-15; ++iter) {
      const double f = integrate(d, table.components, 0, u, tolerance).value - want;
      if (f == 0) break;  // u is the solution (a bisection step would leave it)
      if (f > 0) {
        hi = u;
      } else {
        lo = u;
      }
      const double v = speed(d, table.components, u);
      double next = v > 0 ? u - f / v : 0.5 * (lo + hi);
      if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
      if (std::fabs(next - u) < 1e-15) break;
      u = next;
    }
    out[k] = {static_cast<std::uint32_t>(j), static_cast<float>(std::clamp(u, 0.0, 1.0))};
  }
  return out;
}

}  // namespace vkinterp::detail
