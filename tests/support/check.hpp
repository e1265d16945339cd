#pragma once
// Comparing evaluations with the double-precision reference, in ULPs of each curve's scale.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "support/reference.hpp"
#include "vkinterp/batch.hpp"
#include "vkinterp/samples.hpp"

namespace vkinterp::test {

// Budgets of every kernel against the double-precision reference, in ULPs of the curve's
// scale (docs/PRECISION.md). Largest measured over 88 random batches of every family: 3.3,
// 13.2 and 68.8.
constexpr double position_budget = 5;
constexpr double derivative_budget = 16;
constexpr double second_budget = 96;

// Largest |coordinate| of the inputs the curve's values are built from.
inline double input_scale(const curve& c) {
  double s = 0;
  for (float v : c.points) s = std::max(s, std::fabs(double(v)));
  double t = 0;
  for (float v : c.tangents) t = std::max(t, std::fabs(double(v)));
  if (c.type == curve_type::cardinal) t = 2 * std::fabs(double(c.tension)) * s;
  if (c.type == curve_type::matrix) {
    double sum = 0;
    for (float m : c.matrix) sum += std::fabs(double(m));
    t = sum * s;
  }
  if (c.uses_abscissae() && c.type != curve_type::linear) {
    // The Hermite tangents the kernels combine: slope times interval.
    const std::vector<double> x = reference_abscissae(c);
    const std::vector<dvec4> d = reference_slope_vectors(c, x);
    for (std::size_t i = 0; i < d.size(); ++i) {
      const double h = std::max(i > 0 ? x[i] - x[i - 1] : 0.0, i + 1 < x.size() ? x[i + 1] - x[i] : 0.0);
      for (double v : d[i]) t = std::max(t, std::fabs(v) * h);
    }
  }
  for (std::size_t i = 0; i + 2 < c.tcb.size(); i += 3) {
    t = std::max(t, std::fabs(1.0 - c.tcb[i]) * (1.0 + std::fabs(c.tcb[i + 2])) * (1.0 + std::fabs(c.tcb[i + 1])) * s);
  }
  return std::max(s, t);
}

// For curves with abscissae, how much d/dx and d2/dx2 magnify the errors of d/du: 1 / h and
// 1 / h^2 for the narrowest interval h (below 1).
inline double abscissa_magnification(const curve& c) {
  if (c.x.empty()) return 1;
  double h = 1;
  for (std::size_t i = 1; i < c.x.size(); ++i) h = std::min(h, c.x[i] - c.x[i - 1]);
  return 1 / h;
}

// For a query at q beyond the ends of a curve that continues its end cubic, how much the cubic
// in u = (q - x[j]) / h magnifies the rounding of its coefficients: (1 + t)^3 for t intervals
// beyond the end.
inline double extrapolation_magnification(const curve& c, double q) {
  if (c.at_x.empty() || c.extrapolate != extrapolation::cubic) return 1;
  const std::vector<double> x = reference_abscissae(c);
  const std::size_t n = x.size();
  double t = 0;
  if (q < x.front()) t = (x.front() - q) / (x[1] - x[0]);
  if (q > x.back()) t = (q - x.back()) / (x[n - 1] - x[n - 2]);
  return (1 + t) * (1 + t) * (1 + t);
}

// Spacing of float32 just above |x|.
inline double spacing(double x) {
  const float f = static_cast<float>(std::fabs(x));
  if (f < std::numeric_limits<float>::min()) return std::numeric_limits<float>::denorm_min();
  return double(std::nextafter(f, std::numeric_limits<float>::infinity())) - double(f);
}

struct deviation {
  double position_ulps = 0, derivative_ulps = 0, second_ulps = 0;
  std::size_t worst_row = 0;  // of the largest position deviation
  bool within_budget() const {
    return position_ulps <= position_budget && derivative_ulps <= derivative_budget && second_ulps <= second_budget;
  }
};

// Checks the layout (one row per reference row) and returns the largest deviations.
inline deviation deviation_from_reference(const batch& b, const samples& s, bool derivatives) {
  ::testing::ScopedTrace trace(__FILE__, __LINE__, "deviation from the double-precision reference");
  const auto rows = reference_rows(b.curves);
  deviation d;
  EXPECT_EQ(s.position.size(), rows.size());
  if (derivatives) {
    EXPECT_EQ(s.derivative.size(), rows.size());
  }
  if (s.position.size() != rows.size()) return {1e30, 1e30, 1e30};
  const bool second = !s.second.empty();
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const curve& c = b.curves[rows[r].curve];
    // A query extrapolated beyond the ends has values of its own size.
    double scale = input_scale(c);
    for (std::uint32_t k = 0; k < c.components; ++k) scale = std::max(scale, std::fabs(rows[r].position[k]));
    const double ulp = spacing(scale) * extrapolation_magnification(c, rows[r].u), g = abscissa_magnification(c);
    for (std::uint32_t k = 0; k < 4; ++k) {
      if (k >= c.components) {
        EXPECT_EQ(s.position[r][k], 0.0f) << "row " << r << ": unused component " << k;
        if (derivatives) {
          EXPECT_EQ(s.derivative[r][k], 0.0f) << "row " << r << ": unused component " << k;
        }
        continue;
      }
      const double p = std::fabs(s.position[r][k] - rows[r].position[k]) / ulp;
      if (p > d.position_ulps) d.position_ulps = p, d.worst_row = r;
      if (derivatives) {
        d.derivative_ulps =
            std::max(d.derivative_ulps, std::fabs(s.derivative[r][k] - rows[r].derivative[k]) / (ulp * g));
      }
      if (second)
        d.second_ulps = std::max(d.second_ulps, std::fabs(s.second[r][k] - rows[r].second[k]) / (ulp * g * g));
    }
  }
  return d;
}

}  // namespace vkinterp::test
