// Frames along curves (vkinterp/frames.hpp): the rows' positions and derivatives from an
// evaluator, the frames carried along each curve on the host in double precision.
#include "vkinterp/frames.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <mutex>
#include <numeric>
#include <system_error>
#include <thread>

#include <fmt/format.h>
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "vkinterp/error.hpp"
#include "vkinterp/evaluator.hpp"

namespace vkinterp {

namespace {

using dvec3 = glm::dvec3;

// The segment a sample at abscissa v lies in, as the kernels' search finds it: wrapped into the
// period where the curve extrapolates periodically, the end segments beyond the ends.
std::uint32_t interval_of(const curve& c, double v) {
  const std::uint64_t n = c.point_count(), segments = c.segment_count();
  const auto x = [&](std::uint64_t i) { return c.x.empty() ? static_cast<double>(i) : c.x[i]; };
  if (effective_extrapolation(c) == extrapolation::periodic) {
    const double period = c.period > 0 ? c.period : static_cast<double>(n);
    v = x(0) + std::fmod(std::fmod(v - x(0), period) + period, period);
  }
  std::uint64_t lo = 0, hi = n;  // the first point above v
  while (lo < hi) {
    const std::uint64_t mid = (lo + hi) / 2;
    if (x(mid) <= v) {
      lo = mid + 1;
    } else {
      hi = mid;
    }
  }
  return static_cast<std::uint32_t>(std::min<std::uint64_t>(lo == 0 ? 0 : lo - 1, segments - 1));
}

// The rows of an evaluation with the segment each lies in.
class frame_input_sink final : public sample_sink {
 public:
  frame_input_sink(const batch& b, const batch_layout& layout) : batch_(b), layout_(layout) {
    const std::uint64_t rows = layout.total_samples();
    position.resize(rows);
    first.resize(rows);
    second.resize(rows);
    segment.resize(rows);
  }
  sample_destination destination(std::uint64_t rows) override {
    if (rows != position.size()) return {};
    return {position.data(), first.data(), second.data()};
  }
  void consume(std::uint64_t first_row, std::uint64_t count, const sample_columns& c) override {
    const auto take = [&](const glm::vec4* from, std::vector<glm::vec4>& to) {
      if (from != to.data() + first_row) std::copy_n(from, count, to.data() + first_row);
    };
    take(c.position, position);
    take(c.derivative, first);
    take(c.second, second);
    std::uint64_t ci = layout_.curve_of_sample(first_row);
    for (std::uint64_t k = 0; k < count; ++k) {
      const std::uint64_t row = first_row + k;
      while (row >= layout_.first_sample(ci + 1)) ++ci;
      const curve& cv = batch_.curves[ci];
      const std::uint64_t k_in_curve = row - layout_.first_sample(ci);
      if (!cv.at_x.empty()) {
        segment[row] = interval_of(cv, cv.at_x[k_in_curve]);  // rows at_x carry no parameters
      } else if (c.parameters) {
        segment[row] = c.parameters[k].segment;
      } else {
        segment[row] =
            static_cast<std::uint32_t>(locate_sample(k_in_curve, cv.samples_per_segment, cv.segment_count()).segment);
      }
    }
  }
  std::vector<glm::vec4> position, first, second;
  std::vector<std::uint32_t> segment;

 private:
  const batch& batch_;
  const batch_layout& layout_;
};

dvec3 xyz(const glm::vec4& v) {
  return {v.x, v.y, v.z};
}

// `c` with its arrays borrowed, not copied: every field (a new field of curve goes here too).
curve borrowed(const curve& c) {
  const auto floats = [](const values<float>& v) { return values<float>::borrow(v.data(), v.size()); };
  const auto doubles = [](const values<double>& v) { return values<double>::borrow(v.data(), v.size()); };
  curve j;
  j.type = c.type;
  j.components = c.components;
  j.points = floats(c.points);
  j.tangents = floats(c.tangents);
  j.closed = c.closed;
  j.tension = c.tension;
  j.exponent = c.exponent;
  j.tcb = c.tcb;
  j.matrix = c.matrix;
  j.end = c.end;
  j.end_last = c.end_last;
  j.end_tangents = c.end_tangents;
  j.end_second = c.end_second;
  j.samples_per_segment = c.samples_per_segment;
  j.at = doubles(c.at);
  j.arc_length_samples = c.arc_length_samples;
  j.x = doubles(c.x);
  j.period = c.period;
  j.at_x = doubles(c.at_x);
  j.extrapolate = c.extrapolate;
  return j;
}

// The batch as it is, without a copy of its arrays, trusted: compute_frames has validated it.
validated_batch trusted_view(const batch& b) {
  batch view;
  view.curves.reserve(b.curves.size());
  for (const curve& c : b.curves) view.curves.push_back(borrowed(c));
  return detail::adopt_validated(std::move(view));
}

// The curve sampled at `at` instead, its arrays borrowed.
curve sampled_at(const curve& c, std::vector<double> at) {
  curve j = borrowed(c);
  j.at_x = {};
  j.arc_length_samples = 0;
  j.extrapolate = extrapolation::automatic;
  if (c.uses_abscissae() && c.x.empty()) {
    // A curve of abscissae it does not give (at_x alone): x[i] = i and period n, given outright,
    // so that the copy is evaluated as the curve is.
    std::vector<double> x(c.point_count());
    std::iota(x.begin(), x.end(), 0.0);
    j.x = std::move(x);
    if (c.closed && j.period == 0) j.period = static_cast<double>(c.point_count());
  }
  j.at = std::move(at);
  return j;
}

// The length in abscissa units of segment s of a curve that uses abscissae (x[i] = i when none are given).
double segment_width(const curve& c, std::uint64_t s) {
  if (c.x.empty()) return 1;
  const std::uint64_t n = c.point_count();
  if (s + 1 < n) return c.x[s + 1] - c.x[s];
  // The closing segment: to x[0] + period.
  const double period = c.period > 0 ? c.period : 0;
  return c.x[0] + period - c.x[n - 1];
}

// The third derivative of every segment of every curve: r'' is linear on a segment of a cubic,
// so two of its values a segment give it.
std::vector<std::vector<dvec3>> third_derivatives(evaluator& e, const batch& b, const frame_options& o) {
  batch jerk;
  jerk.curves.reserve(b.curves.size());
  for (const curve& c : b.curves) {
    std::vector<double> at;
    at.reserve(2 * c.segment_count());
    for (std::uint64_t s = 0; s < c.segment_count(); ++s) {
      at.push_back(static_cast<double>(s) + 0.25);
      at.push_back(static_cast<double>(s) + 0.75);
    }
    jerk.curves.push_back(sampled_at(c, std::move(at)));
  }
  // Valid by construction (the batch's own curves, at parameters inside their segments).
  const samples r = e.evaluate(detail::adopt_validated(std::move(jerk)), {.derivatives = 2, .cancel = o.cancel});
  std::vector<std::vector<dvec3>> out(b.curves.size());
  std::uint64_t row = 0;
  for (std::size_t i = 0; i < b.curves.size(); ++i) {
    const curve& c = b.curves[i];
    out[i].resize(c.segment_count());
    for (std::uint64_t s = 0; s < c.segment_count(); ++s, row += 2) {
      const double du = c.uses_abscissae() ? 0.5 * segment_width(c, s) : 0.5;
      out[i][s] = (xyz(r.second[row + 1]) - xyz(r.second[row])) / du;
    }
  }
  return out;
}

dvec3 unit(const dvec3& v) {
  return v / glm::length(v);
}

// The part of `v` perpendicular to unit `t`, made unit; zero when there is none to speak of.
dvec3 perpendicular(const dvec3& v, const dvec3& t) {
  const dvec3 p = v - glm::dot(v, t) * t;
  const double n = glm::length(p);
  return n > 1e-3 * glm::length(v) ? p / n : dvec3(0);
}

// The first normal of a rotation-minimizing frame (frame_options::up).
dvec3 first_normal(const dvec3& t, const glm::vec3& up) {
  const dvec3 reference = up == glm::vec3(0) ? dvec3(0, 0, 1) : dvec3(up);
  dvec3 n = perpendicular(reference, t);
  if (n != dvec3(0)) return n;
  int axis = 0;
  for (int k = 1; k < 3; ++k) {
    if (std::fabs(t[k]) < std::fabs(t[axis])) axis = k;
  }
  dvec3 e(0);
  e[axis] = 1;
  return perpendicular(e, t);
}

// Double reflection: the frame normal `r` at (x0, t0) carried to (x1, t1).
dvec3 carry(const dvec3& x0, const dvec3& t0, const dvec3& r, const dvec3& x1, const dvec3& t1) {
  const dvec3 v1 = x1 - x0;
  const double c1 = glm::dot(v1, v1);
  dvec3 rl = r, tl = t0;
  // Two rows at one point up to float32 rounding (a closed curve's end and start, from two
  // segments) have a chord of rounding alone, whose reflection plane is arbitrary: skipped, as
  // for a repeated point.
  const double scale = std::max(glm::dot(x0, x0), glm::dot(x1, x1));
  if (c1 > 1e-12 * scale && c1 > 0) {
    rl = r - (2 / c1) * glm::dot(v1, r) * v1;
    tl = t0 - (2 / c1) * glm::dot(v1, t0) * v1;
  }
  const dvec3 v2 = t1 - tl;
  const double c2 = glm::dot(v2, v2);
  dvec3 next = c2 > 0 ? rl - (2 / c2) * glm::dot(v2, rl) * v2 : rl;
  // Rounding only: keep the normal unit and perpendicular to the tangent.
  next = perpendicular(next, t1);
  return next != dvec3(0) ? next : first_normal(t1, glm::vec3(0));
}

// The Frenet frame is undefined at a row where the part of r'' across the tangent is below this
// much of the curve's largest |r''| (so r' and r'' are nearly parallel too): there it is the
// rows' rounding, not the curve's turn.
constexpr double frenet_threshold = 1e-5;

struct curve_rows {
  std::uint64_t first, count;
};

void frames_of_curve(const curve& c, const std::vector<dvec3>& jerk, const frame_input_sink& in, curve_rows rows,
                     const frame_options& o, curve_frames& out) {
  const std::uint64_t n = rows.count, f = rows.first;
  std::vector<dvec3> x(n), t(n), nrm(n);
  std::vector<double> distance(n, 0.0);
  dvec3 previous_t(0);
  double largest_second = 0;
  for (std::uint64_t k = 0; k < n; ++k) largest_second = std::max(largest_second, glm::length(xyz(in.second[f + k])));
  for (std::uint64_t k = 0; k < n; ++k) {
    const std::uint64_t r = f + k;
    x[k] = xyz(in.position[r]);
    const dvec3 d1 = xyz(in.first[r]), d2 = xyz(in.second[r]);
    const double speed = glm::length(d1);
    dvec3 tk;
    if (speed > 0) {
      tk = d1 / speed;
    } else if (glm::length(d2) > 0) {
      // A cusp: the tangent's limit is along r'', on the side of the tangent before it.
      tk = unit(d2);
      if (previous_t != dvec3(0) && glm::dot(tk, previous_t) < 0) tk = -tk;
    } else {
      tk = previous_t != dvec3(0) ? previous_t : dvec3(1, 0, 0);
    }
    t[k] = previous_t = tk;
    const dvec3 b = glm::cross(d1, d2);
    const double bn = glm::length(b);
    out.curvature[r] = speed > 0 ? static_cast<float>(bn / (speed * speed * speed)) : 0.0f;
    const std::uint32_t s = std::min<std::uint32_t>(in.segment[r], static_cast<std::uint32_t>(jerk.size() - 1));
    const bool turns = bn > 0 && bn > frenet_threshold * speed * largest_second;
    out.torsion[r] = turns ? static_cast<float>(glm::dot(b, jerk[s]) / (bn * bn)) : 0.0f;
    if (o.type == frame_type::frenet && turns) {
      nrm[k] = glm::cross(b / bn, tk);
    }
    if (k > 0) distance[k] = distance[k - 1] + glm::length(x[k] - x[k - 1]);
  }
  if (o.type == frame_type::frenet) {
    // Undefined rows: the frame before them turned onto their tangent; before the first defined
    // row, the first defined frame; on a straight curve, the rotation-minimizing start.
    std::uint64_t defined = 0;
    while (defined < n && nrm[defined] == dvec3(0)) ++defined;
    dvec3 carried = defined < n ? nrm[defined] : first_normal(t[0], o.up);
    for (std::uint64_t k = 0; k < n; ++k) {
      if (nrm[k] == dvec3(0)) {
        dvec3 p = perpendicular(carried, t[k]);
        nrm[k] = p != dvec3(0) ? p : first_normal(t[k], glm::vec3(0));
      }
      carried = nrm[k];
    }
  } else {
    nrm[0] = first_normal(t[0], o.up);
    for (std::uint64_t k = 1; k < n; ++k) nrm[k] = carry(x[k - 1], t[k - 1], nrm[k - 1], x[k], t[k]);
  }
  // The turns about the tangent: the closing angle and the twist, spread along the distance.
  double length = n > 0 ? distance[n - 1] : 0;
  double closing = 0;
  if (c.closed && o.close_loops && o.type == frame_type::rotation_minimizing && n > 1) {
    const dvec3 wrapped = carry(x[n - 1], t[n - 1], nrm[n - 1], x[0], t[0]);
    const dvec3 seen = perpendicular(wrapped, t[0]);
    if (seen != dvec3(0)) closing = std::atan2(glm::dot(glm::cross(seen, nrm[0]), t[0]), glm::dot(seen, nrm[0]));
    length += glm::length(x[0] - x[n - 1]);
  }
  for (std::uint64_t k = 0; k < n; ++k) {
    const std::uint64_t r = f + k;
    dvec3 nk = nrm[k];
    const double share = length > 0 ? distance[k] / length : 0;
    const double angle = (closing + o.twist) * share;
    dvec3 bk = glm::cross(t[k], nk);
    if (angle != 0) {
      const dvec3 turned = std::cos(angle) * nk + std::sin(angle) * bk;
      nk = turned;
      bk = glm::cross(t[k], nk);
    }
    out.position[r] = glm::vec3(x[k]);
    out.tangent[r] = glm::vec3(t[k]);
    out.normal[r] = glm::vec3(nk);
    out.binormal[r] = glm::vec3(bk);
  }
}

}  // namespace

curve_frames compute_frames(evaluator& e, const batch& b, const frame_options& o) {
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < b.curves.size(); ++i) {
    const std::uint32_t k = b.curves[i].components;
    if (k != 2 && k != 3) {
      throw input_error(
          fmt::format("curve {}: frames are for curves of 2 or 3 components (x, y[, z]); the curve has {}", i, k));
    }
  }
  if (!std::isfinite(o.up.x) || !std::isfinite(o.up.y) || !std::isfinite(o.up.z)) {
    throw input_error(fmt::format("frames: up ({}, {}, {}) is not finite", o.up.x, o.up.y, o.up.z));
  }
  if (!std::isfinite(o.twist)) throw input_error(fmt::format("frames: twist {} is not finite", o.twist));
  validate(b);  // once: the two evaluations take the batch as validated
  const batch_layout layout(b);
  frame_input_sink in(b, layout);
  e.evaluate(trusted_view(b), {.derivatives = 2, .cancel = o.cancel}, in);
  const std::vector<std::vector<dvec3>> jerk = third_derivatives(e, b, o);
  curve_frames out;
  const std::uint64_t rows = layout.total_samples();
  out.position.resize(rows);
  out.tangent.resize(rows);
  out.normal.resize(rows);
  out.binormal.resize(rows);
  out.curvature.resize(rows);
  out.torsion.resize(rows);
  out.first.resize(b.curves.size() + 1);
  for (std::size_t i = 0; i <= b.curves.size(); ++i) out.first[i] = layout.first_sample(i);
  // Curves are independent: threads take them in turn, each writing its own rows.
  const std::size_t threads =
      std::min<std::size_t>(b.curves.size(), o.threads ? o.threads : std::max(1u, std::thread::hardware_concurrency()));
  std::atomic<std::size_t> next{0};
  std::atomic<bool> stopped{false};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  const auto work = [&] {
    try {
      for (std::size_t i = next++; i < b.curves.size() && !stopped; i = next++) {
        if (o.cancel && o.cancel->load(std::memory_order_relaxed)) throw cancelled_error();
        frames_of_curve(b.curves[i], jerk[i], in, {out.first[i], out.first[i + 1] - out.first[i]}, o, out);
      }
    } catch (...) {
      const std::lock_guard lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      stopped = true;
    }
  };
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < threads; ++t) {
    try {
      pool.emplace_back(work);
    } catch (const std::system_error&) {
      break;  // no more threads to be had: this one and those started take every curve
    }
  }
  work();
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

glm::mat3 frame_matrix(const curve_frames& f, std::uint64_t row) {
  return glm::mat3(f.tangent[row], f.normal[row], f.binormal[row]);
}

std::vector<glm::vec4> frame_quaternions(const curve_frames& f) {
  std::vector<glm::vec4> out(f.tangent.size());
  std::size_t curve = 0;
  for (std::uint64_t r = 0; r < out.size(); ++r) {
    // The rotation's matrix m[column][row], columns T, N, B, in double.
    const dvec3 c0(f.tangent[r]), c1(f.normal[r]), c2(f.binormal[r]);
    const double m00 = c0.x, m11 = c1.y, m22 = c2.z;
    double x, y, z, w;
    const double trace = m00 + m11 + m22;
    if (trace > 0) {
      const double s = 2 * std::sqrt(1 + trace);
      w = s / 4;
      x = (c1.z - c2.y) / s;
      y = (c2.x - c0.z) / s;
      z = (c0.y - c1.x) / s;
    } else if (m00 >= m11 && m00 >= m22) {
      const double s = 2 * std::sqrt(1 + m00 - m11 - m22);
      w = (c1.z - c2.y) / s;
      x = s / 4;
      y = (c1.x + c0.y) / s;
      z = (c2.x + c0.z) / s;
    } else if (m11 >= m22) {
      const double s = 2 * std::sqrt(1 + m11 - m00 - m22);
      w = (c2.x - c0.z) / s;
      x = (c1.x + c0.y) / s;
      y = s / 4;
      z = (c2.y + c1.z) / s;
    } else {
      const double s = 2 * std::sqrt(1 + m22 - m00 - m11);
      w = (c0.y - c1.x) / s;
      x = (c2.x + c0.z) / s;
      y = (c2.y + c1.z) / s;
      z = s / 4;
    }
    const double len = std::sqrt(x * x + y * y + z * z + w * w);
    glm::dvec4 q(x / len, y / len, z / len, w / len);
    while (curve + 1 < f.first.size() && r >= f.first[curve + 1]) ++curve;
    const bool starts = r == f.first[curve];
    if (starts ? q.w < 0 : glm::dot(q, glm::dvec4(out[r - 1])) < 0) q = -q;
    out[r] = glm::vec4(q);
  }
  return out;
}

}  // namespace vkinterp
