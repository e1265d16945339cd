// Series on one abscissa (evaluator::evaluate_series) on the CPU reference: natural splines
// against a double-precision solve of SciPy's system written here (Gaussian elimination with
// partial pivoting, not the factorization the library makes once for every series), every
// family against the double-precision reference of the batch path's tests, and the batches that
// are not such series.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "core/series.hpp"
#include "support/check.hpp"
#include "support/series_batch.hpp"
#include "vkinterp/error.hpp"
#include "vkinterp/evaluator.hpp"

namespace vkinterp::test {
namespace {

// SciPy's CubicSpline slopes of (x, y) with the ends of `s` (values v0, v1: a clamped end's
// slope, a natural end's second derivative), by dense elimination.
std::vector<double> scipy_slopes(const std::vector<double>& x, const std::vector<double>& y, end_condition first,
                                 end_condition last, double v0, double v1) {
  const std::size_t n = x.size();
  std::vector<double> h(n - 1), d(n - 1);
  for (std::size_t j = 0; j + 1 < n; ++j) h[j] = x[j + 1] - x[j], d[j] = (y[j + 1] - y[j]) / h[j];
  std::vector<std::vector<double>> a(n, std::vector<double>(n + 1, 0.0));
  for (std::size_t i = 1; i + 1 < n; ++i) {
    a[i][i - 1] = h[i];
    a[i][i] = 2 * (h[i - 1] + h[i]);
    a[i][i + 1] = h[i - 1];
    a[i][n] = 3 * (h[i] * d[i - 1] + h[i - 1] * d[i]);
  }
  if (first == end_condition::tangents) {
    a[0][0] = 1, a[0][n] = v0;
  } else if (first == end_condition::natural) {
    a[0][0] = 2, a[0][1] = 1, a[0][n] = 3 * d[0] - 0.5 * v0 * h[0];
  } else {
    const double w = x[2] - x[0];
    a[0][0] = h[1], a[0][1] = w, a[0][n] = ((h[0] + 2 * w) * h[1] * d[0] + h[0] * h[0] * d[1]) / w;
  }
  if (last == end_condition::tangents) {
    a[n - 1][n - 1] = 1, a[n - 1][n] = v1;
  } else if (last == end_condition::natural) {
    a[n - 1][n - 2] = 1, a[n - 1][n - 1] = 2, a[n - 1][n] = 3 * d[n - 2] + 0.5 * v1 * h[n - 2];
  } else {
    const double w = x[n - 1] - x[n - 3];
    a[n - 1][n - 2] = w, a[n - 1][n - 1] = h[n - 3];
    a[n - 1][n] = (h[n - 2] * h[n - 2] * d[n - 3] + (2 * w + h[n - 2]) * h[n - 3] * d[n - 2]) / w;
  }
  for (std::size_t k = 0; k < n; ++k) {
    std::size_t p = k;
    for (std::size_t i = k + 1; i < n; ++i) {
      if (std::fabs(a[i][k]) > std::fabs(a[p][k])) p = i;
    }
    std::swap(a[k], a[p]);
    for (std::size_t i = k + 1; i < n; ++i) {
      const double f = a[i][k] / a[k][k];
      for (std::size_t j = k; j <= n; ++j) a[i][j] -= f * a[k][j];
    }
  }
  std::vector<double> m(n);
  for (std::size_t k = n; k-- > 0;) {
    double r = a[k][n];
    for (std::size_t j = k + 1; j < n; ++j) r -= a[k][j] * m[j];
    m[k] = r / a[k][k];
  }
  return m;
}

// The nu-th derivative at q of the piecewise cubic Hermite interpolant of (x, y, m), its end
// intervals continued.
double hermite_at(const std::vector<double>& x, const std::vector<double>& y, const std::vector<double>& m, double q,
                  int nu) {
  std::size_t j = 0;
  while (j + 2 < x.size() && q >= x[j + 1]) ++j;
  const double h = x[j + 1] - x[j], d = (y[j + 1] - y[j]) / h;
  // y0 + m0 s + c2 s^2 + c3 s^3 in s = q - x[j]
  const double c2 = (3 * d - 2 * m[j] - m[j + 1]) / h, c3 = (m[j] + m[j + 1] - 2 * d) / (h * h), s = q - x[j];
  if (nu == 0) return y[j] + s * (m[j] + s * (c2 + s * c3));
  if (nu == 1) return m[j] + s * (2 * c2 + 3 * s * c3);
  return 2 * c2 + 6 * s * c3;
}

std::vector<float> run_series(evaluator& e, const batch& b, int nu, std::uint64_t budget = 0) {
  std::uint64_t rows = 0;
  for (const curve& c : b.curves) rows += c.sample_count();
  std::vector<float> out(rows, -1.0f);
  eval_options o;
  o.derivatives = nu;
  o.memory_budget = budget;
  e.evaluate_series(b, o, out.data());
  return out;
}

// The nu-th column of the batch path's rows.
std::vector<float> batch_path(evaluator& e, const batch& b, int nu) {
  eval_options o;
  o.derivatives = nu;
  const samples s = e.evaluate(b, o);
  const std::vector<glm::vec4>& column = nu == 0 ? s.position : nu == 1 ? s.derivative : s.second;
  std::vector<float> out;
  for (const glm::vec4& v : column) out.push_back(v.x);
  return out;
}

// The largest |a - b| over the largest |b|.
double relative_gap(const std::vector<float>& a, const std::vector<double>& b) {
  double gap = 0, scale = 0;
  for (std::size_t i = 0; i < a.size(); ++i)
    gap = std::max(gap, std::fabs(a[i] - b[i])), scale = std::max(scale, std::fabs(b[i]));
  return gap / scale;
}

TEST(Series, NaturalSplinesMatchADoublePrecisionSolveOfScipysSystem) {
  auto cpu = make_cpu_evaluator();
  const end_condition kinds[] = {end_condition::natural, end_condition::not_a_knot, end_condition::tangents};
  for (const end_condition first : kinds) {
    for (const end_condition last : kinds) {
      for (const bool second : {false, true}) {
        if (second && first != end_condition::natural && last != end_condition::natural) continue;
        series_shape s;
        s.first = first, s.last = last, s.end_second = second;
        const batch b = series_batch(40 + static_cast<std::uint32_t>(first) * 3 + static_cast<std::uint32_t>(last), s);
        ASSERT_TRUE(detail::plan_series(b, 0, nullptr)) << "not taken as series";
        for (int nu = 0; nu <= 2; ++nu) {
          const std::vector<float> got = run_series(*cpu, b, nu);
          std::vector<double> want;
          for (const curve& c : b.curves) {
            const std::vector<double> x(c.x.data(), c.x.data() + c.x.size());
            const std::vector<double> y(c.points.data(), c.points.data() + c.points.size());
            const auto value = [&](std::size_t side, end_condition kind) -> double {
              if (kind == end_condition::tangents) return c.end_tangents[side];
              return c.end_second.empty() ? 0.0 : c.end_second[side];
            };
            const std::vector<double> m = scipy_slopes(x, y, first, last, value(0, first), value(1, last));
            for (const double q : c.at_x) want.push_back(hermite_at(x, y, m, q, nu));
          }
          // float32 data, float32 sweeps: a few hundred ULPs of scale at most on 30 uneven points
          // with queries 20% beyond the ends; a wrong row is several orders more.
          EXPECT_LT(relative_gap(got, want), 2e-5)
              << to_string(first) << "/" << to_string(last) << " second " << second << " nu " << nu;
        }
      }
    }
  }
}

TEST(Series, EveryFamilyAndExtrapolationMatchesTheDoubleReference) {
  auto cpu = make_cpu_evaluator();
  const extrapolation modes[] = {extrapolation::cubic, extrapolation::clamp, extrapolation::linear,
                                 extrapolation::periodic};
  std::uint32_t seed = 70;
  for (const series_shape& f : series_families()) {
    // Natural ends given values (slopes, second derivatives): the test above, against SciPy's
    // system; the batch path's reference takes the default ends.
    if (f.type == curve_type::natural && (f.first != end_condition::automatic || f.last != end_condition::automatic)) {
      continue;
    }
    for (const extrapolation ex : modes) {
      series_shape s = f;
      s.extrapolate = ex;
      const batch b = series_batch(++seed, s);
      const std::string what = std::string(to_string(f.type)) + " " + std::string(to_string(f.first)) + "/" +
                               std::string(to_string(f.last)) + " " + std::string(to_string(ex));
      ASSERT_TRUE(detail::plan_series(b, 0, nullptr)) << what << ": not taken as series";
      // The three columns of rows as the batch path's samples hold them, for the reference's check.
      samples got;
      std::vector<glm::vec4>* columns[] = {&got.position, &got.derivative, &got.second};
      for (int nu = 0; nu <= 2; ++nu) {
        for (const float v : run_series(*cpu, b, nu)) columns[nu]->push_back(glm::vec4(v, 0, 0, 0));
      }
      const deviation d = deviation_from_reference(b, got, true);
      EXPECT_TRUE(d.within_budget()) << what << ": " << d.position_ulps << " " << d.derivative_ulps << " "
                                     << d.second_ulps << " ULPs";
      // PCHIP and Steffen's curves (without given end slopes) never leave an interval's values.
      if (f.type != curve_type::pchip && !(f.type == curve_type::monotone && f.first != end_condition::tangents)) {
        continue;
      }
      std::size_t row = 0;
      for (const curve& c : b.curves) {
        for (double q : c.at_x) {
          const float v = got.position[row++].x;
          if (ex == extrapolation::periodic) {  // as the curve takes it: wrapped into [x[0], x[0] + period)
            const double period = c.x.back() - c.x.front();
            double r = std::fmod(q - c.x.front(), period);
            if (r < 0) r += period;
            q = c.x.front() + r;
          }
          if (q < c.x.front() || q > c.x.back()) continue;
          std::size_t j = 0;
          while (j + 2 < c.x.size() && q >= c.x[j + 1]) ++j;
          const float y0 = c.points[j], y1 = c.points[j + 1];
          ASSERT_TRUE(v >= std::min(y0, y1) && v <= std::max(y0, y1)) << what << ": " << v << " at " << q;
        }
      }
    }
  }
}

TEST(Series, SeriesInArraysOfTheirOwnGiveTheSameBits) {
  auto cpu = make_cpu_evaluator();
  for (const curve_type type : {curve_type::natural, curve_type::akima}) {
    series_shape s;
    s.type = type;
    const batch together = series_batch(80, s);
    batch apart = together;
    for (curve& c : apart.curves) c.points = values<float>(c.points.to_vector());
    ASSERT_TRUE(detail::plan_series(apart, 1, nullptr));
    EXPECT_EQ(run_series(*cpu, apart, 1), run_series(*cpu, together, 1)) << to_string(type);
  }
}

TEST(Series, ACancelledEvaluationThrowsAndWritesNothing) {
  auto cpu = make_cpu_evaluator();
  const batch b = series_batch(81, {});
  std::vector<float> out(b.curves.size() * b.curves[0].at_x.size(), -1.0f);
  const std::atomic<bool> cancel{true};
  eval_options o;
  o.cancel = &cancel;
  EXPECT_THROW(cpu->evaluate_series(b, o, out.data()), cancelled_error);
  EXPECT_EQ(std::count(out.begin(), out.end(), -1.0f), static_cast<std::ptrdiff_t>(out.size()));
}

TEST(Series, BatchesThatAreNotSeriesOnOneAbscissaTakeTheBatchPath) {
  auto cpu = make_cpu_evaluator();
  series_shape s;
  s.type = curve_type::pchip;
  batch different_x = series_batch(90, s);
  std::vector<double> x = different_x.curves[3].x.to_vector();
  x.back() += 0.5;
  different_x.curves[3].x = values<double>(x);
  batch closed = series_batch(91, s);
  for (curve& c : closed.curves) c.closed = true, c.period = c.x.back() - c.x.front() + 1.0;
  s.type = curve_type::monotone;
  batch mixed_ends = series_batch(93, s);
  mixed_ends.curves[4].end = end_condition::duplicate;
  s.points = 3;
  batch short_curves = series_batch(92, s);
  for (batch* b : {&different_x, &closed, &mixed_ends, &short_curves}) {
    ASSERT_FALSE(detail::plan_series(*b, 0, nullptr));
    for (int nu = 0; nu <= 2; ++nu) EXPECT_EQ(run_series(*cpu, *b, nu), batch_path(*cpu, *b, nu)) << nu;
  }
}

TEST(Series, BadSeriesAreRefusedByName) {
  auto cpu = make_cpu_evaluator();
  batch b = series_batch(93, {});
  std::vector<float> y = b.curves[2].points.to_vector();
  y[5] = NAN;
  b.curves[2].points = values<float>(y);
  std::vector<float> out(b.curves.size() * b.curves[0].at_x.size());
  EXPECT_THROW(
      {
        try {
          cpu->evaluate_series(b, {}, out.data());
        } catch (const input_error& e) {
          EXPECT_STREQ(e.what(), "curve 2, point 5: coordinate x is NaN");
          throw;
        }
      },
      input_error);
  // The curves before share x and at_x (checked once); this one has an at_x of its own beyond x.
  series_shape inside;
  inside.extrapolate = extrapolation::error;
  inside.queries = 0;
  batch own = series_batch(95, inside);
  const auto at_start = std::make_shared<const std::vector<double>>(1, own.curves[0].x.front());
  for (curve& c : own.curves) c.at_x = values<double>::borrow(at_start->data(), 1, at_start);
  own.curves[7].at_x = values<double>(std::vector<double>{own.curves[7].x.back() + 1.0});
  try {
    cpu->evaluate_series(own, {}, out.data());
    ADD_FAILURE() << "a query beyond x with extrapolation 'error' was taken";
  } catch (const input_error& e) {
    EXPECT_NE(std::string(e.what()).find("curve 7: \"at_x\"[0]"), std::string::npos) << e.what();
  }
  batch two = series_batch(94, {});
  two.curves[1].components = 2;
  two.curves[1].points = values<float>(std::vector<float>(60, 1.0f));
  EXPECT_THROW(cpu->evaluate_series(two, {}, out.data()), input_error);
}

// Prepared series (prepare_series): each evaluation at a set of queries gives the bits that
// evaluate_series of the same series at those queries gives (which the tests above hold to the
// references), for every family, end, extrapolation and derivative; and the values are the
// preparation's own: changing the caller's array afterwards changes nothing.
TEST(Series, PreparedSeriesGiveTheBitsOfEachEvaluation) {
  auto cpu = make_cpu_evaluator();
  const extrapolation modes[] = {extrapolation::cubic, extrapolation::clamp, extrapolation::linear,
                                 extrapolation::periodic};
  std::uint32_t seed = 120;
  for (const series_shape& s : series_families()) {
    batch b = series_batch(seed += 2, s);
    // Two query sets of their own: the batch's, and another drawn from the same range.
    const std::vector<double> first_queries = b.curves[0].at_x.to_vector();
    const std::vector<double> second_queries = series_batch(seed + 1, s).curves[0].at_x.to_vector();
    std::optional<prepared_series> p = prepare_series(b);
    ASSERT_TRUE(p) << to_string(s.type) << ": not prepared";
    EXPECT_EQ(p->series(), b.curves.size());
    EXPECT_EQ(p->points(), b.curves[0].point_count());
    for (const extrapolation ex : modes) {
      for (const std::vector<double>* queries :
           std::initializer_list<const std::vector<double>*>{&first_queries, &second_queries}) {
        batch asked = b;
        for (curve& c : asked.curves) c.at_x = values<double>(*queries), c.extrapolate = ex;
        for (int nu = 0; nu <= 2; ++nu) {
          std::vector<float> got(b.curves.size() * queries->size(), -1.0f);
          eval_options o;
          o.derivatives = nu;
          cpu->evaluate_series(*p, *queries, ex, o, got.data());
          EXPECT_EQ(got, run_series(*cpu, asked, nu)) << to_string(s.type) << " " << to_string(ex) << " nu " << nu;
        }
      }
    }
  }
  // The values were copied: the caller's array changed after preparing changes nothing.
  series_shape s;
  s.type = curve_type::pchip;
  batch b = series_batch(130, s);
  const std::vector<float> before = run_series(*cpu, b, 0);
  std::optional<prepared_series> p = prepare_series(b);
  ASSERT_TRUE(p);
  std::fill_n(const_cast<float*>(b.curves[0].points.data()), b.curves.size() * s.points, 3.0f);
  std::vector<float> got(before.size());
  cpu->evaluate_series(*p, b.curves[0].at_x.span(), b.curves[0].extrapolate, {}, got.data());
  EXPECT_EQ(got, before);
}

TEST(Series, WhatCannotBePreparedIsSaidAndBadQueriesAreRefusedByName) {
  auto cpu = make_cpu_evaluator();
  series_shape s;
  s.type = curve_type::pchip;
  batch closed = series_batch(140, s);
  for (curve& c : closed.curves) c.closed = true, c.period = c.x.back() - c.x.front() + 1.0;
  EXPECT_FALSE(prepare_series(closed));
  s.points = 3;
  EXPECT_FALSE(prepare_series(series_batch(141, s)));
  s.points = 30;
  // Sampled in the parameter, not at x: not series.
  batch at = series_batch(143, s);
  for (curve& c : at.curves) c.at_x = {}, c.at = {0.5, 1.25};
  EXPECT_FALSE(prepare_series(at));
  for (curve& c : at.curves) c.at = {}, c.arc_length_samples = 7;
  EXPECT_FALSE(prepare_series(at));
  // The batch's own queries are neither used nor checked: one beyond x with extrapolation
  // "error" does not stop the preparation.
  batch stale = series_batch(144, s);
  for (curve& c : stale.curves)
    c.at_x = values<double>(std::vector<double>{c.x.back() + 5.0}), c.extrapolate = extrapolation::error;
  EXPECT_TRUE(prepare_series(stale));
  // Queries are not needed to prepare; the batch's own are not used.
  batch no_queries = series_batch(142, s);
  for (curve& c : no_queries.curves) c.at_x = {};
  std::optional<prepared_series> p = prepare_series(no_queries);
  ASSERT_TRUE(p);
  // A bad value is refused by name, as evaluate() refuses it.
  batch bad = no_queries;
  std::vector<float> y = bad.curves[4].points.to_vector();
  y[2] = INFINITY;
  bad.curves[4].points = values<float>(y);
  try {
    prepare_series(bad);
    ADD_FAILURE() << "an infinite value was prepared";
  } catch (const input_error& e) {
    EXPECT_STREQ(e.what(), "curve 4, point 2: coordinate x is infinite");
  }
  // Queries: finite, and inside x where the extrapolation does not reach beyond it.
  const double beyond = no_queries.curves[0].x.back() + 1.0;
  std::vector<float> out(p->series() * 2, -1.0f);
  for (const auto& [queries, ex, message] :
       {std::tuple{std::vector<double>{beyond - 1.0, NAN}, extrapolation::cubic, "curve 0: \"at_x\"[1] is NaN"},
        std::tuple{std::vector<double>{beyond, 0.0}, extrapolation::error, "curve 0: \"at_x\"[0] = "}}) {
    try {
      cpu->evaluate_series(*p, queries, ex, {}, out.data());
      ADD_FAILURE() << message;
    } catch (const input_error& e) {
      EXPECT_EQ(std::string(e.what()).rfind(message, 0), 0u) << e.what();
    }
    EXPECT_EQ(std::count(out.begin(), out.end(), -1.0f), static_cast<std::ptrdiff_t>(out.size()));
  }
  // Cancelled: nothing written.
  const std::atomic<bool> cancel{true};
  eval_options o;
  o.cancel = &cancel;
  const std::vector<double> inside{no_queries.curves[0].x.front(), beyond - 1.0};
  EXPECT_THROW(cpu->evaluate_series(*p, inside, extrapolation::cubic, o, out.data()), cancelled_error);
  EXPECT_EQ(std::count(out.begin(), out.end(), -1.0f), static_cast<std::ptrdiff_t>(out.size()));
  // Moved from: refused, not a crash.
  prepared_series moved = std::move(*p);
  EXPECT_THROW(cpu->evaluate_series(*p, inside, extrapolation::cubic, {}, out.data()), input_error);
  EXPECT_NO_THROW(cpu->evaluate_series(moved, inside, extrapolation::cubic, {}, out.data()));
}

}  // namespace
}  // namespace vkinterp::test
