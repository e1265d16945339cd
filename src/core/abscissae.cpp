#include "core/abscissae.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "vkinterp/error.hpp"

namespace vkinterp::detail {

namespace {

double sign(double v) {
  return v > 0 ? 1.0 : v < 0 ? -1.0 : 0.0;
}

// One component of a curve: values y[0..n-1] at x[0..n-1] (closed: y[n] = y[0] at x[n]), the
// chords' slopes s[j] over h[j] = x[j+1] - x[j], j over the segments.
struct series {
  values<double> x;
  std::vector<double> y, h, s;
  bool closed = false;
  std::size_t n = 0;  // points
  std::size_t segments() const { return h.size(); }
  // Segment j's chord slope and width, wrapped on closed curves.
  double slope(std::ptrdiff_t j) const { return s[wrap(j)]; }
  double width(std::ptrdiff_t j) const { return h[wrap(j)]; }
  // (Indices stay within a few segments of the curve: a step or two, not a division.)
  std::size_t wrap(std::ptrdiff_t j) const {
    const auto m = static_cast<std::ptrdiff_t>(h.size());
    while (j < 0) j += m;
    while (j >= m) j -= m;
    return static_cast<std::size_t>(j);
  }
};

// SciPy's PchipInterpolator: the weighted harmonic mean of the neighbouring chords (Fritsch and
// Butland), zero where they differ in sign or one is flat; its three-point end rule.
std::vector<double> pchip_slopes(const series& v) {
  const std::size_t n = v.n;
  std::vector<double> d(n, 0.0);
  if (!v.closed && n == 2) return {v.s[0], v.s[0]};
  const std::size_t first = v.closed ? 0 : 1, last = v.closed ? n : n - 1;
  for (std::size_t i = first; i < last; ++i) {
    const auto k = static_cast<std::ptrdiff_t>(i);
    const double m0 = v.slope(k - 1), m1 = v.slope(k), h0 = v.width(k - 1), h1 = v.width(k);
    if (sign(m0) != sign(m1) || m0 == 0 || m1 == 0) continue;
    const double w1 = 2 * h1 + h0, w2 = h1 + 2 * h0;
    d[i] = (w1 + w2) / (w1 / m0 + w2 / m1);
  }
  if (v.closed) return d;
  auto edge = [](double h0, double h1, double m0, double m1) {
    double e = ((2 * h0 + h1) * m0 - h0 * m1) / (h0 + h1);
    if (sign(e) != sign(m0)) {
      e = 0;
    } else if (sign(m0) != sign(m1) && std::fabs(e) > 3 * std::fabs(m0)) {
      e = 3 * m0;
    }
    return e;
  };
  d[0] = edge(v.h[0], v.h[1], v.s[0], v.s[1]);
  d[n - 1] = edge(v.h[n - 2], v.h[n - 3], v.s[n - 2], v.s[n - 3]);
  return d;
}

// The chords' slopes with two more on each side, m[k + 2] = s[k] (SciPy's Akima1DInterpolator:
// continued linearly on open curves, wrapped on closed ones).
std::vector<double> extended_slopes(const series& v) {
  const std::size_t segs = v.segments();
  std::vector<double> m(segs + 4);
  for (std::size_t k = 0; k < segs + 4; ++k) {
    const auto j = static_cast<std::ptrdiff_t>(k) - 2;
    if (v.closed || (j >= 0 && j < static_cast<std::ptrdiff_t>(segs))) m[k] = v.slope(j);
  }
  if (!v.closed) {
    m[1] = 2 * m[2] - m[3];
    m[0] = 2 * m[1] - m[2];
    m[segs + 2] = 2 * m[segs + 1] - m[segs];
    m[segs + 3] = 2 * m[segs + 2] - m[segs + 1];
  }
  return m;
}

// Akima's weights f1 = |m[i+1] - m[i]|, f2 = |m[i-1] - m[i-2]| (makima: plus half of
// |m[i+1] + m[i]| and |m[i-1] + m[i-2]|), per point before the threshold of SciPy.
struct akima_terms {
  std::vector<double> f1, f2, m;
};
akima_terms akima_weights(const series& v, bool modified) {
  akima_terms t;
  t.m = extended_slopes(v);
  const std::size_t n = v.n;
  t.f1.resize(n);
  t.f2.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    // Point i sits between m[i+1] (its left chord) and m[i+2] (its right chord).
    const double a = t.m[i], b = t.m[i + 1], c = t.m[i + 2], d = t.m[i + 3];
    t.f1[i] = std::fabs(d - c) + (modified ? 0.5 * std::fabs(d + c) : 0.0);
    t.f2[i] = std::fabs(b - a) + (modified ? 0.5 * std::fabs(b + a) : 0.0);
  }
  return t;
}

std::vector<double> akima_slopes(const akima_terms& t, double threshold) {
  const std::size_t n = t.f1.size();
  std::vector<double> d(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double f12 = t.f1[i] + t.f2[i];
    d[i] = f12 > threshold ? (t.f1[i] * t.m[i + 1] + t.f2[i] * t.m[i + 2]) / f12 : 0.5 * (t.m[i + 3] + t.m[i]);
  }
  return d;
}

// Steffen (1990) on uneven intervals: p = (s[i-1] h[i] + s[i] h[i-1]) / (h[i-1] + h[i]) and
// dy/dx = (sign s[i-1] + sign s[i]) min(|s[i-1]|, |s[i]|, |p| / 2). Open ends take the ghost
// point of the end condition at the mirrored abscissa (reflect: the end chord continued;
// duplicate: a flat chord), or the given tangents.
std::vector<double> steffen_slopes(const series& v, end_condition end, double start_slope, double end_slope) {
  const std::size_t n = v.n;
  std::vector<double> d(n);
  auto steffen = [](double s0, double s1, double h0, double h1) {
    const double p = (s0 * h1 + s1 * h0) / (h0 + h1);
    return (sign(s0) + sign(s1)) * std::min({std::fabs(s0), std::fabs(s1), 0.5 * std::fabs(p)});
  };
  for (std::size_t i = 0; i < n; ++i) {
    const auto k = static_cast<std::ptrdiff_t>(i);
    if (!v.closed && (i == 0 || i + 1 == n)) {
      const double chord = i == 0 ? v.s[0] : v.s[n - 2], h = i == 0 ? v.h[0] : v.h[n - 2];
      const double ghost = end == end_condition::duplicate ? 0.0 : chord;
      d[i] = i == 0 ? steffen(ghost, chord, h, h) : steffen(chord, ghost, h, h);
      continue;
    }
    d[i] = steffen(v.slope(k - 1), v.slope(k), v.width(k - 1), v.width(k));
  }
  if (!v.closed && end == end_condition::tangents) d[0] = start_slope, d[n - 1] = end_slope;
  return d;
}

// The Barry-Goldman (Catmull-Rom) curve on knots x: its derivative at x[i],
// (P[i] - P[i-1]) / (x[i] - x[i-1]) - (P[i+1] - P[i-1]) / (x[i+1] - x[i-1]) +
// (P[i+1] - P[i]) / (x[i+1] - x[i]), times 2a. Open ends take the ghost point of the end
// condition at the mirrored knot, or the given tangents.
std::vector<double> cardinal_slopes(const series& v, double tension, end_condition end, double start_slope,
                                    double end_slope) {
  const std::size_t n = v.n;
  std::vector<double> d(n);
  auto bg = [](double s0, double s1, double h0, double h1) {
    // s0, s1: the chords before and after; (P[i+1] - P[i-1]) / (h0 + h1) from them.
    return s0 - (s0 * h0 + s1 * h1) / (h0 + h1) + s1;
  };
  for (std::size_t i = 0; i < n; ++i) {
    const auto k = static_cast<std::ptrdiff_t>(i);
    if (!v.closed && (i == 0 || i + 1 == n)) {
      const double chord = i == 0 ? v.s[0] : v.s[n - 2], h = i == 0 ? v.h[0] : v.h[n - 2];
      const double ghost = end == end_condition::duplicate ? 0.0 : chord;
      d[i] = 2 * tension * (i == 0 ? bg(ghost, chord, h, h) : bg(chord, ghost, h, h));
      continue;
    }
    d[i] = 2 * tension * bg(v.slope(k - 1), v.slope(k), v.width(k - 1), v.width(k));
  }
  if (!v.closed && end == end_condition::tangents) d[0] = start_slope, d[n - 1] = end_slope;
  return d;
}

}  // namespace

values<double> abscissae(const curve& c) {
  const std::uint64_t n = c.point_count();
  if (!c.x.empty() && !c.closed) return values<double>::borrow(c.x.span());
  std::vector<double> x = c.x.to_vector();
  if (x.empty()) {
    x.resize(n);
    for (std::uint64_t i = 0; i < n; ++i) x[i] = static_cast<double>(i);
  }
  if (c.closed) x.push_back(x.front() + (c.x.empty() ? static_cast<double>(n) : c.period));
  return x;
}

double wrapped_query(const curve& c, std::span<const double> x, double q) {
  if (effective_extrapolation(c) != extrapolation::periodic) return q;
  const double lo = x.front(), period = x.back() - x.front();
  double r = std::fmod(q - lo, period);
  if (r < 0) r += period;
  return lo + r;
}

bool computes_slopes(const curve& c) noexcept {
  return c.uses_abscissae() && c.type != curve_type::linear && c.type != curve_type::hermite;
}

std::vector<float> abscissa_slopes(const curve& c, std::uint64_t index) {
  const std::uint32_t k_count = c.components;
  const std::size_t n = c.point_count();
  std::vector<float> out(n * k_count, 0.0f);
  const end_condition end = effective_end(c.type, c.end);

  series v;
  v.closed = c.closed;
  v.n = n;
  v.x = abscissae(c);
  const std::size_t segments = c.segment_count();
  v.h.resize(segments);
  for (std::size_t j = 0; j < segments; ++j) v.h[j] = v.x[j + 1] - v.x[j];
  v.y.resize(n);
  v.s.resize(segments);

  // Akima's threshold is relative to the largest weight over every component (SciPy's np.max
  // over the whole array).
  std::vector<akima_terms> terms;
  double largest = -std::numeric_limits<double>::infinity();
  for (std::uint32_t k = 0; k < k_count; ++k) {
    for (std::size_t i = 0; i < n; ++i) v.y[i] = c.points[i * k_count + k];
    for (std::size_t j = 0; j < segments; ++j) v.s[j] = (v.y[(j + 1) % n] - v.y[j]) / v.h[j];
    const double e0 = c.end_tangents.empty() ? 0.0 : c.end_tangents[k];
    const double e1 = c.end_tangents.empty() ? 0.0 : c.end_tangents[k_count + k];
    std::vector<double> d;
    switch (c.type) {
      case curve_type::pchip:
        d = pchip_slopes(v);
        break;
      case curve_type::akima:
      case curve_type::makima:
        if (!c.closed && n == 2) {
          d = {v.s[0], v.s[0]};
          break;
        }
        terms.push_back(akima_weights(v, c.type == curve_type::makima));
        for (std::size_t i = 0; i < n; ++i) largest = std::max(largest, terms.back().f1[i] + terms.back().f2[i]);
        continue;  // solved below, once the threshold is known
      case curve_type::monotone:
        d = steffen_slopes(v, end, e0, e1);
        break;
      case curve_type::cardinal:
        d = cardinal_slopes(v, c.tension, end, e0, e1);
        break;
      default:
        throw error(fmt::format("internal error: curve {}: {} curves compute no slopes", index, to_string(c.type)));
    }
    for (std::size_t i = 0; i < n; ++i) out[i * k_count + k] = static_cast<float>(d[i]);
  }
  for (std::size_t k = 0; k < terms.size(); ++k) {
    const std::vector<double> d = akima_slopes(terms[k], 1e-9 * largest);
    for (std::size_t i = 0; i < n; ++i) out[i * k_count + k] = static_cast<float>(d[i]);
  }
  check_slopes(out, k_count, index);
  return out;
}

void check_slopes(std::span<const float> slopes, std::uint32_t components, std::uint64_t index) {
  for (std::size_t i = 0; i < slopes.size(); ++i) {
    if (!std::isfinite(slopes[i])) {
      throw input_error(
          fmt::format("curve {}, point {}: its slope dy/dx does not fit float32 (the abscissae are too "
                      "close for the values' changes)",
                      index, i / components));
    }
  }
}

}  // namespace vkinterp::detail
