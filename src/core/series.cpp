#include "core/series.hpp"

#include <algorithm>
#include <cstring>
#include <thread>

#include "core/abscissae.hpp"
#include "core/natural_blocks.hpp"
#include "core/parallel.hpp"
#include "cpu/series.hpp"
#include "vkinterp/error.hpp"

namespace vkinterp::detail {

namespace {

bool same(const values<double>& a, const values<double>& b) {
  return a.size() == b.size() && (a.data() == b.data() || std::equal(a.data(), a.data() + a.size(), b.data()));
}

// The Hermite weights of (y0, y1, m0, m1) in the nu-th derivative d^nu/dx^nu at t = (q - x0) / h.
glm::dvec4 hermite_weights_at(double t, double h, int nu) {
  const double s = 1 - t;
  if (nu == 0) return {(1 + 2 * t) * s * s, t * t * (3 - 2 * t), h * t * s * s, h * t * t * (t - 1)};
  if (nu == 1) {
    const double d = 6 * t * (t - 1) / h;
    return {d, -d, s * (1 - 3 * t), t * (3 * t - 2)};
  }
  const double e = (12 * t - 6) / (h * h);
  return {e, -e, (6 * t - 4) / h, (6 * t - 2) / h};
}

// The factored system of SciPy's CubicSpline on x with ends `first` and `last` (natural,
// not-a-knot or tangents): see series_plan.
void factor_natural(std::span<const double> x, end_condition first, end_condition last, series_basis& p) {
  const std::size_t n = x.size();
  std::vector<double> h(n - 1);
  for (std::size_t j = 0; j + 1 < n; ++j) h[j] = x[j + 1] - x[j];
  // Row i: lower L, diagonal D, upper U, the weights A and B of its two differences and E of
  // the end value.
  struct row {
    double L = 0, D = 0, U = 0, A = 0, B = 0, E = 0;
  };
  std::vector<row> r(n);
  if (first == end_condition::tangents) {
    r[0] = {0, 1, 0, 0, 0, 1};
  } else if (first == end_condition::not_a_knot) {
    const double d = h[0] + h[1];
    r[0] = {0, h[1], d, (h[0] + 2 * d) * h[1] / (d * h[0]), h[0] * h[0] / (d * h[1]), 0};
  } else {
    r[0] = {0, 2, 1, 3 / h[0], 0, -h[0] / 2};
  }
  for (std::size_t i = 1; i + 1 < n; ++i) {
    r[i] = {h[i], 2 * (h[i - 1] + h[i]), h[i - 1], 3 * h[i] / h[i - 1], 3 * h[i - 1] / h[i], 0};
  }
  const double hp = h[n - 2], hq = h[n - 3];
  if (last == end_condition::tangents) {
    r[n - 1] = {0, 1, 0, 0, 0, 1};
  } else if (last == end_condition::not_a_knot) {
    const double d = hq + hp;
    r[n - 1] = {d, hq, 0, hp * hp / (d * hq), (2 * d + hp) * hq / (d * hp), 0};
  } else {
    r[n - 1] = {1, 2, 0, 0, 3 / hp, hp / 2};
  }
  p.rows.resize(n);
  double c = 0;  // the previous row's c'
  for (std::size_t i = 0; i < n; ++i) {
    const double den = r[i].D - r[i].L * c;
    c = r[i].U / den;
    p.rows[i] = glm::vec4(glm::dvec4(r[i].A / den, r[i].B / den, r[i].L / den, c));
    if (i == 0) p.e_first = static_cast<float>(r[i].E / den);
    if (i + 1 == n) p.e_last = static_cast<float>(r[i].E / den);
  }
}

// Each query's interval and weights.
void plan_each_query(const curve& c, std::span<const double> x, int nu, bool bounded, series_plan& p) {
  const std::size_t n = x.size();
  const extrapolation ex = effective_extrapolation(c);
  p.interval.resize(c.at_x.size());
  p.weights.resize(c.at_x.size());
  for (std::size_t k = 0; k < c.at_x.size(); ++k) {
    const double q = wrapped_query(c, x, c.at_x[k]);
    const bool below = q<x.front(), above = q> x.back();
    std::size_t j = static_cast<std::size_t>(std::upper_bound(x.begin(), x.end(), q) - x.begin());
    j = std::clamp<std::size_t>(j, 1, n - 1) - 1;
    glm::dvec4 w(0.0);
    if ((below || above) && ex == extrapolation::clamp) {
      if (nu == 0) w = above ? glm::dvec4(0, 1, 0, 0) : glm::dvec4(1, 0, 0, 0);
    } else if ((below || above) && ex == extrapolation::linear) {
      const double dx = q - (above ? x.back() : x.front());
      const double end = nu == 0 ? 1 : 0, slope = nu == 0 ? dx : nu == 1 ? 1 : 0;
      w = above ? glm::dvec4(0, end, 0, slope) : glm::dvec4(end, 0, slope, 0);
    } else {
      const double h = x[j + 1] - x[j];
      w = hermite_weights_at((q - x[j]) / h, h, nu);
    }
    p.interval[k] = static_cast<std::uint32_t>(j) | (bounded && nu == 0 && !below && !above ? series_bounded_bit : 0u);
    p.weights[k] = glm::vec4(w);
  }
}

// plan.slopes: every curve's slopes as the batch path computes them, on the host's threads.
void compute_slopes(const batch& b, std::uint64_t n, const std::atomic<bool>* cancel, series_basis& p) {
  p.slopes.resize(b.curves.size() * n);
  const auto part = [&](std::uint64_t begin, std::uint64_t end) {
    for (std::uint64_t i = begin; i < end; ++i) {
      if (cancel && cancel->load(std::memory_order_relaxed)) throw cancelled_error();
      const curve& c = b.curves[i];
      float* to = p.slopes.data() + i * n;
      if (c.type == curve_type::hermite) {
        std::copy_n(c.tangents.data(), n, to);
      } else {
        const std::vector<float> s = abscissa_slopes(c, i);
        std::copy(s.begin(), s.end(), to);
      }
    }
  };
  // (A batch this small is done before a thread would start.)
  const std::uint64_t threads = b.curves.size() * n < 65536 ? 1 : std::min(8u, std::thread::hardware_concurrency());
  parallel_ranges(b.curves.size(), threads, part);  // the first curve's error, as the batch path's
}

}  // namespace

bool takes_as_series(const batch& b, bool queries) {
  if (b.curves.empty()) return false;
  const curve& c0 = b.curves.front();
  const curve_type type = c0.type;
  switch (type) {
    case curve_type::natural:
    case curve_type::pchip:
    case curve_type::akima:
    case curve_type::makima:
    case curve_type::monotone:
    case curve_type::cardinal:
    case curve_type::hermite:
      break;
    default:
      return false;
  }
  const std::uint64_t n = c0.point_count();
  // (The queries' intervals are 31-bit; a long natural curve is solved in blocks on the batch path,
  // where the device takes many invocations to it, not one.)
  if (n < 4 || n >= series_bounded_bit || c0.x.empty() || (queries && c0.at_x.empty())) return false;
  if (type == curve_type::natural && solved_in_blocks(n)) return false;
  const extrapolation ex = effective_extrapolation(c0);
  const end_condition first = effective_end(type, c0.end), last = effective_last_end(c0);
  for (const curve& c : b.curves) {
    if (c.type != type || c.components != 1 || c.closed || c.point_count() != n || !same(c.x, c0.x)) return false;
    if (!c.at.empty() || c.arc_length_samples != 0) return false;  // sampled in the parameter, not at x
    if (queries && (!same(c.at_x, c0.at_x) || effective_extrapolation(c) != ex)) return false;
    // One factorization, one bounded bit a query: the ends of every curve alike.
    if (effective_end(type, c.end) != first || effective_last_end(c) != last) return false;
    if (type == curve_type::hermite && c.tangents.size() != n) return false;
  }
  if (type == curve_type::natural) {
    for (const end_condition e : {first, last}) {
      if (e != end_condition::natural && e != end_condition::not_a_knot && e != end_condition::tangents) {
        return false;
      }
    }
  }

  return true;
}

std::shared_ptr<const series_basis> make_series_basis(const batch& b, bool copy, const std::atomic<bool>* cancel) {
  const curve& c0 = b.curves.front();
  const curve_type type = c0.type;
  const std::uint64_t n = c0.point_count();
  const end_condition first = effective_end(type, c0.end), last = effective_last_end(c0);
  auto p = std::make_shared<series_basis>();
  p->series = b.curves.size();
  p->n = n;
  bool contiguous = !copy;
  for (std::size_t i = 0; i < b.curves.size() && contiguous; ++i) {
    contiguous = b.curves[i].points.data() == c0.points.data() + i * n;
  }
  if (contiguous) {
    p->y = c0.points.data();
  } else {
    p->y_copy.resize(p->series * n);
    for (std::size_t i = 0; i < b.curves.size(); ++i) std::copy_n(b.curves[i].points.data(), n, &p->y_copy[i * n]);
    p->y = p->y_copy.data();
  }
  const std::span<const double> x = c0.x.span();
  if (type == curve_type::natural) {
    p->solve = true;
    factor_natural(x, first, last, *p);
    p->end_values.resize(2 * p->series);
    for (std::size_t i = 0; i < b.curves.size(); ++i) {
      const natural_end_kinds e = natural_ends_of(b.curves[i]);
      p->end_values[2 * i] = e.values[0].x;
      p->end_values[2 * i + 1] = e.values[1].x;
    }
  } else {
    compute_slopes(b, n, cancel, *p);
  }
  p->bounded = type == curve_type::pchip || (type == curve_type::monotone && first != end_condition::tangents);
  p->model = c0;
  p->model.points = {};
  p->model.tangents = {};
  p->model.at_x = {};
  if (copy && p->solve) {
    // Solved once, here, for every later evaluation: the CPU twin's sweeps (the device's on
    // lavapipe give the same bits), on the host's threads.
    p->slopes.resize(p->series * n);
    const std::uint64_t threads = p->series * n < 65536 ? 1 : std::min(8u, std::thread::hardware_concurrency());
    parallel_ranges(p->series, threads, [&](std::uint64_t begin, std::uint64_t end) {
      for (std::uint64_t s = begin; s < end; ++s) {
        if (s % 256 == 0 && cancel && cancel->load(std::memory_order_relaxed)) throw cancelled_error();
        cpu::series_solve(*p, s, p->slopes.data() + s * n);
      }
    });
    p->solve = false;
  }
  if (copy) {
    // The curves' points and tangents are borrowed from the basis without a keeper (the basis
    // holds them; a keeper would be a cycle); x is one copy with its own keeper.
    auto xs = std::make_shared<const std::vector<double>>(c0.x.begin(), c0.x.end());
    p->model.x = values<double>::borrow(xs->data(), xs->size(), xs);
    p->curves.reserve(b.curves.size());
    for (std::size_t i = 0; i < b.curves.size(); ++i) {
      curve c = b.curves[i];
      c.points = values<float>::borrow(p->y + i * n, n);
      if (type == curve_type::hermite) c.tangents = values<float>::borrow(p->slopes.data() + i * n, n);
      if (type == curve_type::natural) {  // solved above: the batch path takes its slopes as given
        c.type = curve_type::hermite;
        c.tangents = values<float>::borrow(p->slopes.data() + i * n, n);
        c.end = c.end_last = end_condition::automatic;
        c.end_tangents.clear();
        c.end_second.clear();
      }
      c.x = p->model.x;
      c.at_x = {};
      p->curves.push_back(std::move(c));
    }
  }
  return p;
}

series_plan plan_queries(std::shared_ptr<const series_basis> basis, const values<double>& at_x, extrapolation ex,
                         int nu) {
  curve c = basis->model;
  c.at_x = at_x;
  c.extrapolate = ex;
  series_plan p;
  p.queries = at_x.size();
  p.nu = nu;
  plan_each_query(c, c.x.span(), nu, basis->bounded, p);
  p.basis = std::move(basis);
  return p;
}

std::optional<series_plan> plan_series(const batch& b, int nu, const std::atomic<bool>* cancel) {
  if (!takes_as_series(b)) return std::nullopt;
  const curve& c0 = b.curves.front();
  return plan_queries(make_series_basis(b, false, cancel), c0.at_x, c0.extrapolate, nu);
}

}  // namespace vkinterp::detail
