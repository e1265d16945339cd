#include "core/arc_length.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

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

// The integral of the speed on [a, b] by 5-point Gauss-Legendre: exact for polynomials of
// degree 9.
double gauss_legendre(const std::array<double, 12>& d, std::uint32_t n, double a, double b) {
  constexpr double x1 = 0.5384693101056831, x2 = 0.9061798459386640;
  constexpr double w0 = 0.5688888888888889, w1 = 0.4786286704993665, w2 = 0.2369268850561891;
  const double m = 0.5 * (a + b), h = 0.5 * (b - a);
  return h * (w0 * speed(d, n, m) + w1 * (speed(d, n, m - h * x1) + speed(d, n, m + h * x1)) +
              w2 * (speed(d, n, m - h * x2) + speed(d, n, m + h * x2)));
}

struct integral {
  double value = 0;
  double error = 0;  // sum of |G(halves) - G(whole)| over the accepted intervals
};

// The intervals an integration from 0 accepted: each one's end and the integral up to it.
using accepted_pieces = std::vector<std::array<double, 2>>;

// Adaptive Gauss-Legendre of the speed on [a, b] to an absolute tolerance: an interval is
// accepted where the rule on its halves agrees with the rule on the whole. The speed is smooth
// but where F' vanishes (a cusp: a kink like |x|), which the bisection closes in on.
void adaptive(const std::array<double, 12>& d, std::uint32_t n, double a, double b, double whole, double tolerance,
              int depth, integral& out, accepted_pieces* pieces) {
  const double m = 0.5 * (a + b);
  const double left = gauss_legendre(d, n, a, m), right = gauss_legendre(d, n, m, b);
  const double diff = left + right - whole;
  if (depth >= 48 || std::fabs(diff) <= tolerance) {
    out.value += left + right;
    out.error += std::fabs(diff);
    if (pieces) pieces->push_back({b, out.value});
    return;
  }
  adaptive(d, n, a, m, left, tolerance / 2, depth + 1, out, pieces);
  adaptive(d, n, m, b, right, tolerance / 2, depth + 1, out, pieces);
}

// An insertion sort for the few cuts of a segment (std::sort's small-range path trips GCC 12's
// -Warray-bounds on arrays shorter than its threshold).
void sort_few(double* first, double* last) {
  for (double* i = first; i < last; ++i) {
    for (double* j = i; j > first && *(j - 1) > *j; --j) std::swap(*(j - 1), *j);
  }
}

// Where the speed has its minima on (0, 1): the sign changes from - to + of the cubic
// (|F'|^2)' / 2 = F' . F'', found by bisection between the cubic's own turning points. There a
// speed that touches zero has a kink, and one that nearly does a sharp dip; either may hide
// between the nodes of a Gauss rule, never at a panel's end.
int speed_minima(const std::array<double, 12>& d, std::uint32_t n, double* out) {
  // F' = a u^2 + b u + c per component: F' . F'' = 2A u^3 + 3B u^2 + (C + 2D) u + E.
  double A = 0, B = 0, C = 0, D = 0, E = 0;
  for (std::uint32_t k = 0; k < n; ++k) {
    const double a = d[k], b = d[4 + k], c = d[8 + k];
    A += a * a, B += a * b, C += b * b, D += a * c, E += b * c;
  }
  const double g3 = 2 * A, g2 = 3 * B, g1 = C + 2 * D, g0 = E;
  const auto g = [&](double u) { return ((g3 * u + g2) * u + g1) * u + g0; };
  // The cubic's turning points split (0, 1) into pieces where it is monotone.
  double cuts[4] = {0, 0, 0, 1};
  int count = 1;
  const double qa = 3 * g3, qb = 2 * g2, qc = g1;  // g'(u)
  if (qa != 0) {
    const double disc = qb * qb - 4 * qa * qc;
    if (disc > 0) {
      const double r = std::sqrt(disc), q = -0.5 * (qb + std::copysign(r, qb));
      double r1 = q / qa, r2 = q != 0 ? qc / q : r1;
      if (r1 > r2) std::swap(r1, r2);
      if (r1 > 0 && r1 < 1) cuts[count++] = r1;
      if (r2 > 0 && r2 < 1) cuts[count++] = r2;
    }
  } else if (qb != 0) {
    const double r = -qc / qb;
    if (r > 0 && r < 1) cuts[count++] = r;
  }
  cuts[count++] = 1;
  sort_few(cuts + 1, cuts + count - 1);
  int found = 0;
  for (int i = 0; i + 1 < count; ++i) {
    double lo = cuts[i], hi = cuts[i + 1];
    if (!(g(lo) < 0 && g(hi) > 0)) continue;
    for (int iter = 0; iter < 64 && hi - lo > 1e-16; ++iter) {
      const double m = 0.5 * (lo + hi);
      (g(m) < 0 ? lo : hi) = m;
    }
    out[found++] = 0.5 * (lo + hi);
  }
  return found;
}

// The speed's integral over the segment, u in [0, 1]: panels of a quarter, also cut at the
// speed's minima, each integrated adaptively.
integral integrate(const std::array<double, 12>& d, std::uint32_t n, double tolerance,
                   accepted_pieces* pieces = nullptr) {
  double cuts[8] = {0, 0.25, 0.5, 0.75, 1};
  int count = 5 + speed_minima(d, n, cuts + 5);
  sort_few(cuts, cuts + count);
  integral out;
  for (int i = 0; i + 1 < count; ++i) {
    const double x0 = cuts[i], x1 = cuts[i + 1];
    if (x1 > x0) adaptive(d, n, x0, x1, gauss_legendre(d, n, x0, x1), tolerance / 4, 0, out, pieces);
  }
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
  std::vector<float>& points = c.points.own();
  for (std::size_t i = 0; i < points.size(); ++i) points[i] -= origin[i % c.components];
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
  // A segment's quadrature to 1e-9 of the curve's largest derivative: far below the float32
  // terms of the bound (eps = 1.2e-7 of each value), and about half the work of 1e-12.
  const double tolerance = 1e-9 * std::max(scale, std::numeric_limits<double>::min());
  t.tolerance = tolerance;
  double quadrature = 0;
  for (std::uint64_t j = 0; j < segments; ++j) {
    const integral i = integrate(t.derivative[j], c.components, tolerance);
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

arc_placer::arc_placer(const curve& c, const arc_table& table, std::uint32_t count)
    : table_(&table), segments_(c.segment_count()), count_(count) {}

namespace {

// Nodes along segment j where the samples are placed: the ends of the intervals its adaptive
// quadrature accepted (where the speed is smooth), each cut into equal steps, about one step per
// few samples the segment will hold (at most a few ten thousand), so that a sample's first guess
// is already close.
void segment_nodes(const arc_table& t, std::uint64_t j, double samples, std::vector<arc_node>& nodes) {
  const auto& d = t.derivative[j];
  accepted_pieces pieces;
  integrate(d, t.components, t.tolerance, &pieces);
  const double length = pieces.back()[1];
  const double steps = std::clamp(samples / 4, 1.0, 16384.0);
  nodes.assign(1, {0.0, 0.0, speed(d, t.components, 0)});
  double a = 0, sa = 0;
  for (const auto& [b, sb] : pieces) {
    const double share = length > 0 ? (sb - sa) / length : 1.0 / static_cast<double>(pieces.size());
    const int m = static_cast<int>(std::clamp(std::ceil(steps * share), 1.0, 4096.0));
    double s = sa;
    for (int i = 1; i <= m; ++i) {
      const double x0 = a + (b - a) * (i - 1) / m, x1 = i == m ? b : a + (b - a) * i / m;
      s = i == m ? sb : s + gauss_legendre(d, t.components, x0, x1);
      nodes.push_back({x1, s, speed(d, t.components, x1)});
    }
    a = b;
    sa = sb;
  }
}

}  // namespace

void arc_placer::place(std::uint64_t first, std::uint64_t end, sample_parameter* out) const {
  cursor at;
  for (std::uint64_t k = first; k < end; ++k) {
    if (k == 0 || k + 1 == count_) {  // the ends exactly
      *out++ = k == 0 ? sample_parameter{0, 0.0f} : sample_parameter{static_cast<std::uint32_t>(segments_ - 1), 1.0f};
      continue;
    }
    const auto [j, u] = locate(table_->length * static_cast<double>(k) / static_cast<double>(count_ - 1), at);
    *out++ = {static_cast<std::uint32_t>(j), static_cast<float>(u)};
  }
}

std::pair<std::uint64_t, double> arc_placer::at_length(double target) const {
  if (target <= 0) return {0, 0.0};
  if (target >= table_->length) return {segments_ - 1, 1.0};
  cursor at;
  return locate(target, at);
}

std::pair<std::uint64_t, double> arc_placer::locate(double target, cursor& at) const {
  const arc_table& t = *table_;
  // The last segment starting at or before the target: searched once, then walked (targets
  // only grow), which finds the same one.
  std::uint64_t s = at.segment;
  if (s == no_segment) {
    const auto it = std::upper_bound(t.cumulative.begin(), t.cumulative.end(), target);
    s = static_cast<std::uint64_t>(std::max<std::ptrdiff_t>(it - t.cumulative.begin() - 1, 0));
    s = std::min(s, segments_ - 1);
  } else {
    while (s + 1 < segments_ && t.cumulative[s + 1] <= target) ++s;
  }
  const std::uint64_t j = s;
  std::vector<arc_node>& nodes = at.nodes;
  if (j != at.segment) {
    at.segment = j;
    const double share = t.length > 0 ? (t.cumulative[j + 1] - t.cumulative[j]) / t.length : 1.0;
    segment_nodes(t, j, share * count_, nodes);
    at.step = 0;
  }
  // The first step whose end reaches the rest of the length.
  const double want = target - t.cumulative[j];
  std::size_t& q = at.step;
  while (q + 2 < nodes.size() && nodes[q + 1].s < want) ++q;
  const arc_node& n0 = nodes[q];
  const arc_node& n1 = nodes[q + 1];
  double u = n0.u;
  if (want >= n1.s) {
    u = n1.u;
  } else if (want > n0.s) {
    // The inverse u(s) as a cubic Hermite on the step (du/ds = 1 / speed at its ends) for a
    // first guess, then Newton on s0 + integral(u0, u) = want inside a shrinking bracket:
    // usually one step confirms the guess to double precision.
    const auto& d = t.derivative[j];
    const double h = n1.s - n0.s, x = (want - n0.s) / h;
    if (n0.speed > 0 && n1.speed > 0) {
      const double x2 = x * x, x3 = x2 * x;
      u = (2 * x3 - 3 * x2 + 1) * n0.u + (x3 - 2 * x2 + x) * h / n0.speed + (3 * x2 - 2 * x3) * n1.u +
          (x3 - x2) * h / n1.speed;
    }
    if (!(u > n0.u && u < n1.u)) u = n0.u + (n1.u - n0.u) * x;
    double lo = n0.u, hi = n1.u;
    for (int iter = 0; iter < 60; ++iter) {
      const double f = n0.s + gauss_legendre(d, t.components, n0.u, u) - want;
      if (f == 0) break;
      (f > 0 ? hi : lo) = u;
      const double v = speed(d, t.components, u);
      double next = v > 0 ? u - f / v : 0.5 * (lo + hi);
      if (std::fabs(next - u) < 1e-10) {  // the last step: Newton's error is now its square
        if (next > lo && next < hi) u = next;
        break;
      }
      if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
      u = next;
      if (hi - lo <= 1e-15) break;
    }
  }
  return {j, std::clamp(u, 0.0, 1.0)};
}

}  // namespace vkinterp::detail
