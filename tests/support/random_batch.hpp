#pragma once
// Random batches with fixed seeds: ragged lengths, 1 to 4 components, every family, closed and
// open curves with their end conditions, knot exponents, end tangents and explicit parameters.

#include <algorithm>
#include <cmath>
#include <random>

#include "vkinterp/batch.hpp"

namespace vkinterp::test {

struct batch_shape {
  std::size_t curves = 50;
  int min_points = 2, max_points = 40;
  std::uint32_t min_components = 1, max_components = 4;
  std::uint32_t samples_per_segment = 0;  // 0: random per curve in 1..20
  // Families to draw from; empty: cardinal and hermite with hermite_fraction.
  std::vector<curve_type> types;
  double hermite_fraction = 0.3;
  double closed_fraction = 0;
  double at_fraction = 0;  // curves sampled at explicit parameters
  bool exponents = false;  // cardinal knot exponents other than 0
  double end_tangent_fraction = 0;
  float scale = 100.0f;
  // Curves of the families that take abscissae given uneven x (multiples of 1/16, spacings 0.5
  // to 2, so that float32 holds them and their differences exactly), and sampled at x
  // (multiples of 1/1024, some beyond the ends, with every extrapolation).
  double abscissa_fraction = 0;
  double at_x_fraction = 0;
};

inline bool takes_abscissae(curve_type t) {
  switch (t) {
    case curve_type::bspline:
    case curve_type::kochanek_bartels:
    case curve_type::matrix:
      return false;
    default:
      return true;
  }
}

inline batch random_batch(std::uint32_t seed, const batch_shape& shape = {}) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> length(shape.min_points, shape.max_points);
  std::uniform_int_distribution<std::uint32_t> comps(shape.min_components, shape.max_components), spp(1, 20);
  std::uniform_real_distribution<float> coord(-shape.scale, shape.scale), tension(-0.5f, 1.5f), unit(0.0f, 1.0f),
      tcb(-0.8f, 0.8f);
  batch b;
  for (std::size_t i = 0; i < shape.curves; ++i) {
    curve c;
    c.components = comps(rng);
    c.closed = unit(rng) < shape.closed_fraction;
    const auto n = static_cast<std::size_t>(std::max(length(rng), c.closed ? 3 : 2));
    c.samples_per_segment = shape.samples_per_segment ? shape.samples_per_segment : spp(rng);
    if (shape.types.empty()) {
      c.type = unit(rng) < shape.hermite_fraction ? curve_type::hermite : curve_type::cardinal;
    } else {
      c.type = shape.types[std::uniform_int_distribution<std::size_t>(0, shape.types.size() - 1)(rng)];
    }
    c.points.resize(n * c.components);
    for (float& v : c.points.own()) v = coord(rng);
    switch (c.type) {
      case curve_type::hermite:
        c.tangents.resize(c.points.size());
        for (float& v : c.tangents.own()) v = coord(rng);
        break;
      case curve_type::cardinal:
        c.tension = tension(rng);
        if (shape.exponents) {
          const float choices[] = {0.0f, 0.5f, 1.0f, 0.25f, 0.7f};
          c.exponent = choices[std::uniform_int_distribution<int>(0, 4)(rng)];
        }
        break;
      case curve_type::kochanek_bartels:
        c.tcb.resize(3 * n);
        for (float& v : c.tcb) v = tcb(rng);
        break;
      case curve_type::matrix:
        for (float& v : c.matrix) v = std::uniform_real_distribution<float>(-2.0f, 2.0f)(rng);
        break;
      default:
        break;
    }
    auto ends = end_conditions_for(c.type);
    // not-a-knot makes a natural curve one with abscissae (x[i] = i): only where asked for.
    if (shape.abscissa_fraction == 0 && shape.at_x_fraction == 0) {
      ends.erase(std::remove(ends.begin(), ends.end(), end_condition::not_a_knot), ends.end());
    }
    if (!c.closed && !ends.empty()) {
      const bool wants_tangents = unit(rng) < shape.end_tangent_fraction;
      if (wants_tangents && std::find(ends.begin(), ends.end(), end_condition::tangents) != ends.end()) {
        c.end = end_condition::tangents;
        c.end_tangents.resize(2 * c.components);
        for (float& v : c.end_tangents) v = coord(rng);
      } else {
        c.end = ends[std::uniform_int_distribution<std::size_t>(0, ends.size() - 1)(rng)];
        if (c.end == end_condition::tangents) c.end = ends.front();
      }
    }
    const bool abscissae_allowed = takes_abscissae(c.type) && !(c.type == curve_type::cardinal && c.exponent != 0.0f);
    if (shape.abscissa_fraction > 0 && abscissae_allowed && unit(rng) < shape.abscissa_fraction) {
      std::uniform_int_distribution<int> step(8, 32), start(-64, 64);
      double x = start(rng) / 16.0;
      for (std::size_t k = 0; k < n; ++k, x += step(rng) / 16.0) c.x.push_back(x);
      if (c.closed) c.period = c.x.back() - c.x.front() + step(rng) / 16.0;
    }
    if (shape.at_x_fraction > 0 && abscissae_allowed && unit(rng) < shape.at_x_fraction) {
      const double lo = c.x.empty() ? 0.0 : c.x.front();
      const double hi =
          c.closed ? lo + (c.x.empty() ? double(n) : c.period) : (c.x.empty() ? double(n - 1) : c.x.back());
      const extrapolation modes[] = {extrapolation::automatic, extrapolation::clamp, extrapolation::linear,
                                     extrapolation::cubic, extrapolation::periodic};
      c.extrapolate = modes[std::uniform_int_distribution<int>(0, 4)(rng)];
      const bool outside = effective_extrapolation(c) != extrapolation::error;
      const double margin = outside ? 0.25 * (hi - lo) : 0.0;
      std::uniform_real_distribution<double> q(lo - margin, hi + margin);
      const int count = std::uniform_int_distribution<int>(1, 40)(rng);
      for (int k = 0; k < count; ++k) c.at_x.push_back(std::round(q(rng) * 1024.0) / 1024.0);
      if (!outside) {
        for (double& v : c.at_x.own()) v = std::clamp(v, lo, hi);
      }
      c.at_x.push_back(lo);
      c.at_x.push_back(hi);
      if (!c.x.empty()) c.at_x.push_back(c.x[n / 2]);  // a knot
    } else if (unit(rng) < shape.at_fraction) {
      std::uniform_real_distribution<double> s(0.0, static_cast<double>(c.segment_count()));
      const int count = std::uniform_int_distribution<int>(1, 40)(rng);
      for (int k = 0; k < count; ++k) c.at.push_back(s(rng));
      c.at.push_back(static_cast<double>(c.segment_count()));  // the very end, u = 1
    }
    b.curves.push_back(std::move(c));
  }
  return b;
}

// The families of vkinterp/families.def whose traits satisfy `keep`, in table order.
template <class Keep>
std::vector<curve_type> families_where(Keep keep) {
  std::vector<curve_type> out;
  for (const family_traits& f : families) {
    if (keep(f)) out.push_back(f.type);
  }
  return out;
}
inline std::vector<curve_type> all_families() {
  return families_where([](const family_traits&) { return true; });
}

// Every family, with closed curves, explicit parameters, knot exponents, end tangents, and
// abscissae with samples at x where the family takes them (`abscissae`).
inline batch_shape every_family(std::size_t curves = 80, bool abscissae = false) {
  batch_shape s;
  if (abscissae) s.abscissa_fraction = 0.3, s.at_x_fraction = 0.25;
  s.curves = curves;
  s.types = all_families();
  s.closed_fraction = 0.25;
  s.at_fraction = 0.2;
  s.exponents = true;
  s.end_tangent_fraction = 0.25;
  return s;
}

}  // namespace vkinterp::test
