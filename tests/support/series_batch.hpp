#pragma once
// Batches of series on one abscissa (evaluator::evaluate_series): `count` curves of one family
// and one component on a shared, uneven x, sampled at shared queries that reach beyond both ends
// (and include the knots); the values of all the curves lie in one array, one after another.

#include <algorithm>
#include <cstdint>
#include <memory>
#include <random>
#include <vector>

#include "vkinterp/batch.hpp"

namespace vkinterp::test {

struct series_shape {
  curve_type type = curve_type::natural;
  std::size_t count = 20, points = 30, queries = 90;
  extrapolation extrapolate = extrapolation::cubic;
  end_condition first = end_condition::automatic, last = end_condition::automatic;
  bool end_second = false;  // natural ends with given second derivatives
};

inline batch series_batch(std::uint32_t seed, const series_shape& s) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> width(0.1, 2.0), offset(-20.0, 100.0);
  std::normal_distribution<float> step(0.0f, 1.0f);
  std::vector<double> x(s.points);
  x[0] = offset(rng);
  for (std::size_t i = 1; i < s.points; ++i) x[i] = x[i - 1] + width(rng);
  const double span = x.back() - x.front();
  std::uniform_real_distribution<double> query(x.front() - 0.2 * span, x.back() + 0.2 * span);
  std::vector<double> q(s.queries);
  for (double& v : q) v = query(rng);
  for (std::size_t i = 0; i < std::min<std::size_t>(s.points, s.queries / 3); ++i) q[i] = x[i];  // the knots too
  auto y = std::make_shared<std::vector<float>>(s.count * s.points);
  auto t = std::make_shared<std::vector<float>>(s.count * s.points);
  for (std::size_t c = 0; c < s.count; ++c) {
    float v = step(rng);
    for (std::size_t i = 0; i < s.points; ++i) {
      (*y)[c * s.points + i] = v += step(rng);
      (*t)[c * s.points + i] = step(rng);
    }
  }
  // Every curve borrows the one x and the one at_x, as a numpy caller's do.
  const auto xs = std::make_shared<const std::vector<double>>(std::move(x));
  const auto qs = std::make_shared<const std::vector<double>>(std::move(q));
  batch b;
  b.curves.resize(s.count);
  for (std::size_t c = 0; c < s.count; ++c) {
    curve& k = b.curves[c];
    k.type = s.type;
    k.components = 1;
    k.points = values<float>::borrow(y->data() + c * s.points, s.points, y);
    if (s.type == curve_type::hermite) k.tangents = values<float>::borrow(t->data() + c * s.points, s.points, t);
    k.x = values<double>::borrow(xs->data(), xs->size(), xs);
    k.at_x = values<double>::borrow(qs->data(), qs->size(), qs);
    k.extrapolate = s.extrapolate;
    k.end = s.first;
    k.end_last = s.last;
    if (s.first == end_condition::tangents || s.last == end_condition::tangents)
      k.end_tangents = {step(rng), step(rng)};
    if (s.end_second) k.end_second = {step(rng), step(rng)};
  }
  return b;
}

// Every family the series path takes, with the ends that reach each of its rows: a natural
// spline's not-a-knot, natural (with given second derivatives) and clamped ends, and given end
// slopes where a family takes them. The tests set the rest of each shape.
inline std::vector<series_shape> series_families() {
  using e = end_condition;
  const auto shape = [](curve_type type, e first = e::automatic, e last = e::automatic, bool second = false) {
    series_shape s;
    s.type = type, s.first = first, s.last = last, s.end_second = second;
    return s;
  };
  return {shape(curve_type::natural),
          shape(curve_type::natural, e::natural, e::tangents, true),
          shape(curve_type::natural, e::tangents, e::not_a_knot),
          shape(curve_type::pchip),
          shape(curve_type::akima),
          shape(curve_type::makima),
          shape(curve_type::monotone),
          shape(curve_type::monotone, e::tangents),
          shape(curve_type::cardinal),
          shape(curve_type::cardinal, e::tangents),
          shape(curve_type::hermite)};
}

}  // namespace vkinterp::test
