// Long natural splines, solved in blocks (docs/MATH.md section 5, "Long curves"): the layout
// covers every row once; the tangents of curves on either side of the threshold match a
// double-precision solve of the whole system written here (a banded elimination, cyclic by
// Sherman-Morrison); and for every kind of end, on abscissae too, the blocks give what the
// whole-curve sweep gives (another algorithm) within rounding. tests/scipy checks curves on
// abscissae against SciPy.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "core/natural_blocks.hpp"
#include "cpu/segment.hpp"
#include "support/check.hpp"
#include "vkinterp/vkinterp.hpp"

namespace vkinterp::test {
namespace {

TEST(NaturalBlocks, TheLayoutCoversEveryRowOnce) {
  for (const std::uint64_t n : {65536ull, 65537ull, 70001ull, 1025ull * 64 + 1, 1000003ull}) {
    for (const bool closed : {false, true}) {
      const detail::natural_block_layout layout(n, closed);
      std::vector<int> seen(n, 0);
      for (std::uint64_t k = 0; k < layout.count; ++k) {
        const std::int64_t s = layout.first_row(k), e = layout.last_row(k);
        ASSERT_LE(s, e) << "n " << n << " block " << k << " is empty";
        EXPECT_LE(e - s + 1, static_cast<std::int64_t>(detail::natural_block_rows) + 1) << n << " block " << k;
        for (std::int64_t i = s; i <= e; ++i) ++seen[static_cast<std::size_t>(i)];
      }
      for (std::uint64_t k = layout.first_separator(); k < layout.count; ++k) {
        ++seen[static_cast<std::size_t>(layout.separator(k))];
      }
      for (std::uint64_t i = 0; i < n; ++i) ASSERT_EQ(seen[i], 1) << "n " << n << " closed " << closed << " row " << i;
      if (closed) {
        EXPECT_EQ(layout.separator(0), 0) << "row 0 of a closed curve is a separator: no block wraps";
      }
    }
  }
}

// The uniform system of docs/MATH.md section 5 in double precision: D[i-1] + 4 D[i] + D[i+1] =
// 3 (P[i+1] - P[i-1]), natural (2 D0 + D1 = 3 (P1 - P0)) or clamped ends, or closed.
std::vector<dvec4> tangents_in_double(const curve& c) {
  const auto n = static_cast<std::ptrdiff_t>(c.point_count());
  auto P = [&](std::ptrdiff_t i) {
    const std::ptrdiff_t j = (i + n) % n;
    dvec4 v{};
    for (std::uint32_t k = 0; k < c.components; ++k) v[k] = c.points[static_cast<std::size_t>(j) * c.components + k];
    return v;
  };
  std::vector<double> a(n, 1.0), b(n, 4.0), cc(n, 1.0);
  std::vector<dvec4> r(n);
  for (std::ptrdiff_t i = 0; i < n; ++i) r[i] = 3.0 * (P(i + 1) - P(i - 1));
  if (!c.closed) {
    a[0] = 0.0, cc[n - 1] = 0.0;
    if (c.end == end_condition::tangents) {
      b[0] = b[n - 1] = 1.0, cc[0] = a[n - 1] = 0.0;
      for (std::uint32_t k = 0; k < c.components; ++k) {
        r[0][k] = c.end_tangents[k];
        r[n - 1][k] = c.end_tangents[c.components + k];
      }
    } else {
      b[0] = b[n - 1] = 2.0;
      r[0] = 3.0 * (P(1) - P(0));
      r[n - 1] = 3.0 * (P(n - 1) - P(n - 2));
    }
  }
  // Elimination down the band, then back; a closed system's corners by Sherman-Morrison.
  auto banded = [&](std::vector<double> diag, std::vector<dvec4> rhs) {
    for (std::ptrdiff_t i = 1; i < n; ++i) {
      const double f = a[i] / diag[i - 1];
      diag[i] -= f * cc[i - 1];
      rhs[i] = rhs[i] - f * rhs[i - 1];
    }
    rhs[n - 1] = (1.0 / diag[n - 1]) * rhs[n - 1];
    for (std::ptrdiff_t i = n - 2; i >= 0; --i) rhs[i] = (1.0 / diag[i]) * (rhs[i] - cc[i] * rhs[i + 1]);
    return rhs;
  };
  if (!c.closed) return banded(b, r);
  // Corners 1 at (0, n-1) and (n-1, 0): A = A' + u v^T with u = (-4, 0.., 1), v = (1, 0.., -1/4).
  std::vector<double> d = b;
  d[0] += 4.0, d[n - 1] += 0.25;
  std::vector<dvec4> u(n, dvec4{});
  u[0] = dvec4{-4.0, -4.0, -4.0, -4.0};
  u[n - 1] = dvec4{1.0, 1.0, 1.0, 1.0};
  const std::vector<dvec4> y = banded(d, r), z = banded(d, u);
  std::vector<dvec4> x(n);
  for (std::uint32_t k = 0; k < 4; ++k) {
    const double f = (y[0][k] - y[n - 1][k] / 4.0) / (1.0 + z[0][k] - z[n - 1][k] / 4.0);
    for (std::ptrdiff_t i = 0; i < n; ++i) x[i][k] = y[i][k] - f * z[i][k];
  }
  return x;
}

// Bounded points, so that the tangents' errors are measured against their own size: a slow wave
// and noise in each component.
curve wave(std::uint64_t n, std::uint32_t components, bool closed, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> noise(-1.0f, 1.0f);
  curve c;
  c.type = curve_type::natural;
  c.components = components;
  c.closed = closed;
  c.samples_per_segment = 1;
  for (std::uint64_t i = 0; i < n; ++i) {
    for (std::uint32_t k = 0; k < components; ++k) {
      c.points.push_back(2.0f * std::sin(0.003f * static_cast<float>(i) + static_cast<float>(k)) + noise(rng));
    }
  }
  return c;
}

TEST(NaturalBlocks, LongUniformCurvesMatchADoublePrecisionSolve) {
  auto cpu = make_cpu_evaluator();
  // Either side of the threshold: the whole-curve sweep, then the blocks.
  for (const std::uint64_t n :
       {detail::natural_block_min_points - 1, detail::natural_block_min_points, std::uint64_t{70001}}) {
    for (int kind = 0; kind < 3; ++kind) {  // natural ends, clamped ends, closed
      curve c = wave(n, 3, kind == 2, static_cast<std::uint32_t>(n) + kind);
      if (kind == 1) {
        c.end = end_condition::tangents;
        c.end_tangents = {4.0f, -2.5f, 0.75f, -1.0f, 3.0f, 0.5f};
      }
      batch b;
      b.curves.push_back(c);
      eval_options o;
      o.derivatives = 1;
      const samples s = cpu->evaluate(b, o);
      const std::vector<dvec4> d = tangents_in_double(c);
      double scale = 0;
      for (const dvec4& v : d) {
        for (std::uint32_t k = 0; k < 3; ++k) scale = std::max(scale, std::fabs(v[k]));
      }
      for (const float v : c.points) scale = std::max(scale, double(std::fabs(v)));
      double worst = 0;
      std::uint64_t worst_row = 0;
      for (std::uint64_t i = 0; i < n; ++i) {  // row i is segment i's start: the tangent D[i]
        for (std::uint32_t k = 0; k < 3; ++k) {
          const double e = std::fabs(s.derivative[i][k] - d[i][k]) / spacing(scale);
          if (e > worst) worst = e, worst_row = i;
        }
      }
      EXPECT_LE(worst, derivative_budget) << "n " << n << " kind " << kind << " row " << worst_row;
      std::printf("  n %llu kind %d: tangents within %.2f ULPs of scale %.1f\n", static_cast<unsigned long long>(n),
                  kind, worst, scale);
    }
  }
}

// Every kind of end, uniform and on abscissae: the blocks against the whole-curve sweep of the
// same system (the Thomas algorithm over all rows, which a 70,001-point curve also takes).
TEST(NaturalBlocks, EveryKindOfEndGivesWhatTheWholeCurveSweepGives) {
  const std::uint32_t n = 70001;
  std::mt19937 rng(91);
  std::uniform_real_distribution<float> value(-3.0f, 3.0f), width(0.1f, 2.0f);
  std::vector<glm::vec4> points(n + 1);
  for (glm::vec4& p : points) p = glm::vec4(value(rng), value(rng), 0.0f, 0.0f);
  std::vector<float> x(n + 1);
  x[0] = -50.0f;
  for (std::uint32_t i = 1; i <= n; ++i) x[i] = x[i - 1] + width(rng);
  struct kind {
    const char* name;
    bool on_x, closed;
    detail::natural_end_kinds ends;
  };
  std::vector<kind> kinds;
  kinds.push_back({"uniform, natural", false, false, {}});
  kinds.push_back({"uniform, closed", false, true, {}});
  detail::natural_end_kinds clamped;
  clamped.clamped[0] = clamped.clamped[1] = true;
  clamped.values[0] = glm::vec4(1.5f, -2.0f, 0.0f, 0.0f);
  clamped.values[1] = glm::vec4(0.25f, 3.0f, 0.0f, 0.0f);
  kinds.push_back({"uniform, clamped", false, false, clamped});
  kinds.push_back({"x, natural", true, false, {}});
  kinds.push_back({"x, periodic", true, true, {}});
  detail::natural_end_kinds knots;
  knots.not_a_knot[0] = knots.not_a_knot[1] = true;
  kinds.push_back({"x, not-a-knot", true, false, knots});
  detail::natural_end_kinds mixed;  // clamped then natural with a given second derivative
  mixed.clamped[0] = true;
  mixed.values[0] = glm::vec4(0.5f, -1.0f, 0.0f, 0.0f);
  mixed.second = true;
  mixed.values[1] = glm::vec4(2.0f, -3.0f, 0.0f, 0.0f);
  kinds.push_back({"x, clamped and natural with f''", true, false, mixed});
  detail::natural_end_kinds knot_clamped;
  knot_clamped.not_a_knot[0] = true;
  knot_clamped.clamped[1] = true;
  knot_clamped.values[1] = glm::vec4(-0.75f, 0.5f, 0.0f, 0.0f);
  kinds.push_back({"x, not-a-knot and clamped", true, false, knot_clamped});
  for (const kind& k : kinds) {
    std::vector<glm::vec4> blocks(n), sweep(n), scratch(n);
    const float* xs = k.on_x ? x.data() : nullptr;
    detail::cpu::natural_in_blocks(points.data(), xs, n, k.closed, k.ends, blocks.data());
    if (k.on_x) {
      detail::cpu::natural_slopes(points.data(), xs, n, k.closed, k.ends, sweep.data(), scratch.data());
    } else {
      detail::cpu::natural_tangents(points.data(), n, k.closed, k.ends.clamped[0] ? k.ends.values : nullptr,
                                    sweep.data(), scratch.data());
    }
    double scale = 0, worst = 0;
    for (std::uint32_t i = 0; i < n; ++i) {
      for (int c = 0; c < 2; ++c)
        scale = std::max({scale, double(std::fabs(sweep[i][c])), double(std::fabs(points[i][c]))});
    }
    std::uint32_t worst_row = 0;
    for (std::uint32_t i = 0; i < n; ++i) {
      for (int c = 0; c < 2; ++c) {
        const double e = std::fabs(double(blocks[i][c]) - sweep[i][c]) / spacing(scale);
        if (e > worst) worst = e, worst_row = i;
      }
    }
    EXPECT_LE(worst, derivative_budget) << k.name << ", row " << worst_row;
    std::printf("  %s: within %.2f ULPs of scale %.1f of the sweep\n", k.name, worst, scale);
  }
}

}  // namespace
}  // namespace vkinterp::test
