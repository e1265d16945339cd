// Frames along curves on the CPU reference, against references in double precision written from
// the definitions: the Frenet formulas on the exact cubic of each Hermite segment, the analytic
// frame of a helix, and rotation-minimizing frames integrated as the ODE of a frame that does not
// turn about its tangent (dN/du = -(N . dT/du) T, fourth-order Runge-Kutta), with the angle by
// which such a frame misses itself after a lap of a closed curve.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>

#include "vkinterp/error.hpp"
#include "vkinterp/evaluator.hpp"
#include "vkinterp/frames.hpp"

namespace vkinterp::test {
namespace {

using glm::dvec3;

// A hermite curve and its exact cubics in double precision.
struct hermite_curve {
  std::vector<dvec3> p, m;  // points and tangents dP/du (dP/dx with abscissae)
  std::vector<double> x;    // empty: the parameter is u
  bool closed = false;

  std::size_t segments() const { return closed ? p.size() : p.size() - 1; }
  double width(std::size_t j) const { return x.empty() ? 1.0 : x[j + 1] - x[j]; }
  // The k-th u-derivative (k = 0..3) at (segment j, u).
  dvec3 at(std::size_t j, double u, int k) const {
    const std::size_t i1 = (j + 1) % p.size();
    const double w_j = width(j);
    const dvec3 p0 = p[j], p1 = p[i1], m0 = w_j * m[j], m1 = w_j * m[i1];
    double w[4];
    if (k == 0) {
      w[0] = 2 * u * u * u - 3 * u * u + 1, w[1] = -2 * u * u * u + 3 * u * u;
      w[2] = u * u * u - 2 * u * u + u, w[3] = u * u * u - u * u;
    } else if (k == 1) {
      w[0] = 6 * u * u - 6 * u, w[1] = -w[0], w[2] = 3 * u * u - 4 * u + 1, w[3] = 3 * u * u - 2 * u;
    } else if (k == 2) {
      w[0] = 12 * u - 6, w[1] = -w[0], w[2] = 6 * u - 4, w[3] = 6 * u - 2;
    } else {
      w[0] = 12, w[1] = -12, w[2] = 6, w[3] = 6;
    }
    return w[0] * p0 + w[1] * p1 + w[2] * m0 + w[3] * m1;
  }
  curve to_curve(std::uint32_t samples) const {
    curve c;
    c.type = curve_type::hermite;
    c.components = 3;
    c.closed = closed;
    c.samples_per_segment = samples;
    std::vector<float> points, tangents;
    for (std::size_t i = 0; i < p.size(); ++i) {
      for (int k = 0; k < 3; ++k) {
        points.push_back(static_cast<float>(p[i][k]));
        tangents.push_back(static_cast<float>(m[i][k]));
      }
    }
    c.points = points;
    c.tangents = tangents;
    if (!x.empty()) c.x = x;
    return c;
  }
};

// Samples of a helix (a cos t, a sin t, b t), t in [0, turns 2 pi], with exact tangents.
hermite_curve helix(double a, double b, double turns, std::size_t segments) {
  hermite_curve hc;
  const double step = turns * 2 * std::numbers::pi / static_cast<double>(segments);
  for (std::size_t i = 0; i <= segments; ++i) {
    const double t = step * static_cast<double>(i);
    hc.p.emplace_back(a * std::cos(t), a * std::sin(t), b * t);
    hc.m.push_back(step * dvec3(-a * std::sin(t), a * std::cos(t), b));
  }
  return hc;
}

// A (2, 3) torus knot, closed, with exact tangents: a loop whose rotation-minimizing frame does not
// close by itself.
hermite_curve torus_knot(std::size_t segments) {
  hermite_curve hc;
  hc.closed = true;
  const double step = 2 * std::numbers::pi / static_cast<double>(segments);
  for (std::size_t i = 0; i < segments; ++i) {
    const double t = step * static_cast<double>(i);
    const double r = 2 + std::cos(3 * t), dr = -3 * std::sin(3 * t);
    hc.p.emplace_back(r * std::cos(2 * t), r * std::sin(2 * t), std::sin(3 * t));
    hc.m.push_back(step * dvec3(dr * std::cos(2 * t) - 2 * r * std::sin(2 * t),
                                dr * std::sin(2 * t) + 2 * r * std::cos(2 * t), 3 * std::cos(3 * t)));
  }
  return hc;
}

struct where {
  std::size_t segment;
  double u;
};
// The rows of a curve sampled S per segment.
std::vector<where> rows_of(const hermite_curve& hc, std::uint32_t samples) {
  std::vector<where> out;
  for (std::size_t j = 0; j < hc.segments(); ++j) {
    for (std::uint32_t k = 0; k < samples; ++k) out.push_back({j, static_cast<double>(k) / samples});
  }
  out.push_back({hc.segments() - 1, 1.0});
  return out;
}

struct frame {
  dvec3 t, n, b;
  double curvature, torsion;
};
frame frenet(const hermite_curve& hc, where w) {
  const dvec3 d1 = hc.at(w.segment, w.u, 1), d2 = hc.at(w.segment, w.u, 2), d3 = hc.at(w.segment, w.u, 3);
  const dvec3 c = glm::cross(d1, d2);
  frame f;
  f.t = glm::normalize(d1);
  f.b = glm::normalize(c);
  f.n = glm::cross(f.b, f.t);
  f.curvature = glm::length(c) / std::pow(glm::length(d1), 3);
  f.torsion = glm::dot(c, d3) / glm::dot(c, c);
  return f;
}

double distance(const glm::vec3& a, const dvec3& b) {
  return glm::length(dvec3(a) - b);
}

// The rotation-minimizing normals at `rows`, from `n0` at the first, integrated along the cubics.
std::vector<dvec3> integrated_rmf(const hermite_curve& hc, const std::vector<where>& rows, dvec3 n0) {
  const auto tangent_rate = [&](std::size_t j, double u, dvec3& t) {
    const dvec3 d1 = hc.at(j, u, 1), d2 = hc.at(j, u, 2);
    t = glm::normalize(d1);
    return (d2 - glm::dot(d2, t) * t) / glm::length(d1);
  };
  const auto rate = [&](std::size_t j, double u, const dvec3& n) {
    dvec3 t;
    const dvec3 dt = tangent_rate(j, u, t);
    return -glm::dot(n, dt) * t;
  };
  std::vector<dvec3> out{n0};
  dvec3 n = n0;
  for (std::size_t r = 1; r < rows.size(); ++r) {
    // Rows of one segment, or from a row to its segment's end, which is the next one's start.
    const std::size_t j = rows[r - 1].segment;
    const double u0 = rows[r - 1].u, u1 = rows[r].segment == j ? rows[r].u : 1.0;
    const int steps = 64;
    const double du = (u1 - u0) / steps;
    for (int s = 0; s < steps; ++s) {
      const double u = u0 + du * s;
      const dvec3 k1 = rate(j, u, n), k2 = rate(j, u + du / 2, n + du / 2 * k1);
      const dvec3 k3 = rate(j, u + du / 2, n + du / 2 * k2), k4 = rate(j, u + du, n + du * k3);
      n += du / 6 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
      n = glm::normalize(n);
    }
    out.push_back(n);
  }
  return out;
}

// The frame's documented start: +z's part perpendicular to the first tangent.
dvec3 start_normal(const hermite_curve& hc) {
  const dvec3 t = glm::normalize(hc.at(0, 0, 1));
  return glm::normalize(dvec3(0, 0, 1) - t.z * t);
}

TEST(Frames, FrenetFramesEqualTheCubicsAndTheHelix) {
  const double a = 2, b = 0.5;
  const hermite_curve hc = helix(a, b, 2, 96);
  batch bt;
  bt.curves.push_back(hc.to_curve(8));
  const auto cpu = make_cpu_evaluator();
  const curve_frames f = compute_frames(*cpu, bt, {.type = frame_type::frenet});
  const std::vector<where> rows = rows_of(hc, 8);
  ASSERT_EQ(f.tangent.size(), rows.size());
  ASSERT_EQ(f.first, (std::vector<std::uint64_t>{0, rows.size()}));
  const double c2 = a * a + b * b, c = std::sqrt(c2);
  const double step = 4 * std::numbers::pi / 96;
  double worst_cubic = 0, worst_curvature = 0, worst_torsion = 0;
  double worst_helix = 0, worst_helix_curvature = 0, worst_helix_torsion = 0;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const frame e = frenet(hc, rows[r]);
    // Torsion takes r''' from two float32 rows of r'' half a segment apart; each row's rounding
    // is a few units of 2^-24 of its terms (weights up to 6 times points up to |P|), so the
    // third derivative is good to 4 * 2 * 6 * 2|P| * 2^-24 / 0.5 absolutely.
    const std::size_t j = rows[r].segment;
    const double scale = std::max(glm::length(hc.p[j]), glm::length(hc.p[j + 1]));
    const dvec3 d1 = hc.at(j, rows[r].u, 1), d2 = hc.at(j, rows[r].u, 2), d3 = hc.at(j, rows[r].u, 3);
    const double second_error = 4 * 2 * 6 * 2 * scale * std::ldexp(1.0, -24), jerk_error = second_error / 0.5;
    // The normal turns with the error in the part of r'' across the tangent.
    const double across = glm::length(glm::cross(d1, d2)) / glm::length(d1);
    worst_cubic =
        std::max({worst_cubic, distance(f.tangent[r], e.t) / (second_error / glm::length(d1)),
                  std::max(distance(f.normal[r], e.n), distance(f.binormal[r], e.b)) / (second_error / across)});
    worst_curvature = std::max(
        worst_curvature, std::fabs(f.curvature[r] - e.curvature) / e.curvature / (second_error / glm::length(d2)));
    const double budget = glm::length(glm::cross(d1, d2)) * jerk_error / std::fabs(glm::dot(glm::cross(d1, d2), d3));
    worst_torsion = std::max(worst_torsion, std::fabs(f.torsion[r] - e.torsion) / std::fabs(e.torsion) / budget);
    // The helix itself: T = (-a sin, a cos, b) / c, N = (-cos, -sin, 0), B = (b sin, -b cos, a) / c.
    const double t = step * (static_cast<double>(rows[r].segment) + rows[r].u);
    const dvec3 ht(-a * std::sin(t) / c, a * std::cos(t) / c, b / c), hn(-std::cos(t), -std::sin(t), 0);
    const dvec3 hb(b * std::sin(t) / c, -b * std::cos(t) / c, a / c);
    worst_helix =
        std::max({worst_helix, distance(f.tangent[r], ht), distance(f.normal[r], hn), distance(f.binormal[r], hb)});
    worst_helix_curvature = std::max(worst_helix_curvature, std::fabs(f.curvature[r] - a / c2) * c2 / a);
    worst_helix_torsion = std::max(worst_helix_torsion, std::fabs(f.torsion[r] - b / c2) * c2 / b);
    EXPECT_NEAR(f.position[r].x, hc.at(rows[r].segment, rows[r].u, 0).x, 1e-5);
  }
  // Float32 rows.
  EXPECT_LT(worst_cubic, 1.0);
  EXPECT_LT(worst_curvature, 1.0);
  EXPECT_LT(worst_torsion, 1.0);
  // The cubics' r'' is the helix's to step^2 / 12 (relative, here), r' to step^3 / 24, r''' to
  // step / 2 (Hermite interpolation's error bounds).
  EXPECT_LT(worst_helix, step * step / 12);
  EXPECT_LT(worst_helix_curvature, step * step / 12 + 3 * step * step * step / 24);
  EXPECT_LT(worst_helix_torsion, step / 2);
}

TEST(Frames, RotationMinimizingFramesFollowTheIntegratedFrame) {
  const hermite_curve hc = helix(1.5, 0.8, 1.5, 40);
  batch bt;
  bt.curves.push_back(hc.to_curve(12));
  const auto cpu = make_cpu_evaluator();
  const curve_frames f = compute_frames(*cpu, bt);
  const std::vector<where> rows = rows_of(hc, 12);
  const std::vector<dvec3> n = integrated_rmf(hc, rows, start_normal(hc));
  double worst = 0, worst_orthonormal = 0, frenet_gap = 0;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    worst = std::max(worst, distance(f.normal[r], n[r]));
    const dvec3 t(f.tangent[r]), nr(f.normal[r]), b(f.binormal[r]);
    worst_orthonormal = std::max({worst_orthonormal, std::fabs(glm::length(t) - 1), std::fabs(glm::length(nr) - 1),
                                  std::fabs(glm::length(b) - 1), std::fabs(glm::dot(t, nr)), std::fabs(glm::dot(t, b)),
                                  std::fabs(glm::dot(nr, b)), std::fabs(glm::dot(glm::cross(t, nr), b) - 1)});
    frenet_gap = std::max(frenet_gap, distance(f.normal[r], frenet(hc, rows[r]).n));
  }
  // Double reflection's error is O(hc^4) over the curve; carrying the normal by projection
  // instead would be O(hc), 1e-2 here.
  EXPECT_LT(worst, 2e-5);
  EXPECT_LT(worst_orthonormal, 1e-6);
  // The frame turns away from the Frenet frame at the torsion's rate: the test is not trivial.
  EXPECT_GT(frenet_gap, 0.5);
}

TEST(Frames, AClosedLoopClosesItsFrameOnRequest) {
  const hermite_curve hc = torus_knot(48);
  batch bt;
  bt.curves.push_back(hc.to_curve(8));
  const auto cpu = make_cpu_evaluator();
  const std::vector<where> rows = rows_of(hc, 8);
  const std::vector<dvec3> n = integrated_rmf(hc, rows, start_normal(hc));
  const dvec3 t0 = glm::normalize(hc.at(0, 0, 1));
  // The reference's holonomy: the angle from the carried normal back to the first one.
  const double miss = std::atan2(glm::dot(glm::cross(n.back(), n[0]), t0), glm::dot(n.back(), n[0]));
  ASSERT_GT(std::fabs(miss), 0.05);

  const curve_frames open = compute_frames(*cpu, bt);
  EXPECT_LT(distance(open.normal.back(), n.back()), 2e-5);

  const curve_frames closed = compute_frames(*cpu, bt, {.close_loops = true});
  EXPECT_LT(glm::length(closed.normal.back() - closed.normal.front()), 2e-5);
  // Each row turned by its share of the miss, by distance along the loop.
  std::vector<double> d(rows.size(), 0.0);
  for (std::size_t r = 1; r < rows.size(); ++r)
    d[r] = d[r - 1] + glm::length(dvec3(closed.position[r] - closed.position[r - 1]));
  double worst = 0;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const dvec3 t = glm::normalize(hc.at(rows[r].segment, rows[r].u, 1));
    const double angle = miss * d[r] / d.back();
    const dvec3 expected = std::cos(angle) * n[r] + std::sin(angle) * glm::cross(t, n[r]);
    worst = std::max(worst, distance(closed.normal[r], expected));
  }
  EXPECT_LT(worst, 2e-5);
}

TEST(Frames, ATwistTurnsTheFramesAlongTheCurve) {
  const hermite_curve hc = helix(1, 0.3, 1, 24);
  batch bt;
  bt.curves.push_back(hc.to_curve(10));
  const auto cpu = make_cpu_evaluator();
  const double twist = 2.5;
  const curve_frames f = compute_frames(*cpu, bt, {.twist = twist});
  const std::vector<where> rows = rows_of(hc, 10);
  const std::vector<dvec3> n = integrated_rmf(hc, rows, start_normal(hc));
  std::vector<double> d(rows.size(), 0.0);
  for (std::size_t r = 1; r < rows.size(); ++r) d[r] = d[r - 1] + glm::length(dvec3(f.position[r] - f.position[r - 1]));
  double worst = 0;
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const dvec3 t = glm::normalize(hc.at(rows[r].segment, rows[r].u, 1));
    const double angle = twist * d[r] / d.back();
    worst = std::max(worst, distance(f.normal[r], std::cos(angle) * n[r] + std::sin(angle) * glm::cross(t, n[r])));
  }
  EXPECT_LT(worst, 2e-5);
}

TEST(Frames, QuaternionsRotateTheAxesOntoTheFrame) {
  batch bt;
  bt.curves.push_back(torus_knot(20).to_curve(6));
  bt.curves.push_back(helix(1, -0.4, 1, 10).to_curve(5));
  const auto cpu = make_cpu_evaluator();
  for (const frame_type type : {frame_type::rotation_minimizing, frame_type::frenet}) {
    const curve_frames f = compute_frames(*cpu, bt, {.type = type});
    const std::vector<glm::vec4> q = frame_quaternions(f);
    ASSERT_EQ(q.size(), f.tangent.size());
    for (std::size_t r = 0; r < q.size(); ++r) {
      const glm::dquat rot(q[r].w, q[r].x, q[r].y, q[r].z);  // GLM's constructor takes w first
      EXPECT_NEAR(glm::length(glm::dvec4(q[r])), 1.0, 1e-6);
      EXPECT_LT(distance(f.tangent[r], rot * dvec3(1, 0, 0)), 2e-6) << r;
      EXPECT_LT(distance(f.normal[r], rot * dvec3(0, 1, 0)), 2e-6) << r;
      EXPECT_LT(distance(f.binormal[r], rot * dvec3(0, 0, 1)), 2e-6) << r;
      const glm::mat3 m = frame_matrix(f, r);
      EXPECT_EQ(m[1], f.normal[r]);
      const bool starts = r == f.first[0] || r == f.first[1];
      if (starts) {
        EXPECT_GE(q[r].w, 0.0f);
      } else {
        EXPECT_GE(glm::dot(q[r], q[r - 1]), 0.0f) << r;
      }
    }
  }
}

TEST(Frames, PlaneCurvesHaveNoTorsionAndTheirBinormalIsZ) {
  // A circle of radius 3 in the x-y plane as a 2-component cardinal curve: its curvature against
  // the double-precision cubic of each segment (Catmull-Rom tangents (P[i+1] - P[i-1]) / 2).
  curve c;
  c.type = curve_type::cardinal;
  c.components = 2;
  c.closed = true;
  c.samples_per_segment = 7;
  hermite_curve ref;
  ref.closed = true;
  const std::size_t n = 12;
  std::vector<float> points;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = 2 * std::numbers::pi * static_cast<double>(i) / n;
    points.push_back(static_cast<float>(3 * std::cos(t)));
    points.push_back(static_cast<float>(3 * std::sin(t)));
    ref.p.emplace_back(points[points.size() - 2], points.back(), 0);
  }
  for (std::size_t i = 0; i < n; ++i) ref.m.push_back(0.5 * (ref.p[(i + 1) % n] - ref.p[(i + n - 1) % n]));
  c.points = points;
  batch bt;
  bt.curves.push_back(c);
  const auto cpu = make_cpu_evaluator();
  for (const frame_type type : {frame_type::rotation_minimizing, frame_type::frenet}) {
    const curve_frames f = compute_frames(*cpu, bt, {.type = type});
    const std::vector<where> rows = rows_of(ref, 7);
    for (std::size_t r = 0; r < rows.size(); ++r) {
      EXPECT_EQ(f.torsion[r], 0.0f);
      EXPECT_EQ(f.position[r].z, 0.0f);
      const frame e = frenet(ref, rows[r]);
      EXPECT_NEAR(f.curvature[r], e.curvature, 1e-6 * e.curvature);
      if (type == frame_type::frenet) {
        // Counter-clockwise: the binormal is +z, the normal toward the centre.
        EXPECT_LT(distance(f.binormal[r], dvec3(0, 0, 1)), 1e-6);
        EXPECT_LT(distance(f.normal[r], e.n), 2e-6);
      } else {
        // +z is perpendicular to every tangent: the rotation-minimizing normal stays +z.
        EXPECT_LT(distance(f.normal[r], dvec3(0, 0, 1)), 1e-6);
      }
    }
  }
  // A normal that starts out of the plane keeps its part along z (a plane curve's
  // rotation-minimizing frame turns only within the plane), while its part in the plane turns
  // with the tangent.
  const curve_frames tilted = compute_frames(*cpu, bt, {.up = {1, 0, 1}});
  const float z0 = tilted.normal[0].z;
  EXPECT_GT(z0, 0.1f);
  EXPECT_LT(z0, 0.99f);
  for (std::size_t r = 0; r < tilted.normal.size(); ++r) {
    EXPECT_NEAR(tilted.normal[r].z, z0, 2e-6) << r;
    EXPECT_NEAR(glm::dot(tilted.normal[r], tilted.tangent[r]), 0.0f, 1e-6) << r;
  }
}

TEST(Frames, AbscissaeAndExplicitSamplesGiveTheSameIntrinsicValues) {
  // A space curve as a function of uneven abscissae (tangents dy/dx); curvature and torsion are
  // intrinsic, so the cubics in u give them whatever the widths.
  hermite_curve hc = helix(1, 0.6, 1, 9);
  hc.x = {0, 0.4, 1.5, 1.9, 3.2, 3.5, 4.8, 5.0, 6.5, 7.0};
  for (std::size_t i = 0; i < hc.m.size(); ++i) {
    // Rescaled so that the curve stays smooth: dP/dx = (dP/du) / width (a mean of the two sides').
    const double w = i == 0                 ? hc.width(0)
                     : i + 1 == hc.m.size() ? hc.width(i - 1)
                                            : (hc.width(i - 1) + hc.width(i)) / 2;
    hc.m[i] /= w;
  }
  batch bt;
  bt.curves.push_back(hc.to_curve(6));
  curve at = hc.to_curve(6);
  at.at = {0.0, 0.3, 2.5, 4.75, 8.0, 9.0};
  bt.curves.push_back(at);
  const auto cpu = make_cpu_evaluator();
  const curve_frames f = compute_frames(*cpu, bt, {.type = frame_type::frenet});
  std::vector<where> rows = rows_of(hc, 6);
  for (const double s : at.at) {
    const std::size_t j = std::min<std::size_t>(static_cast<std::size_t>(s), 8);
    rows.push_back({j, s - static_cast<double>(j)});
  }
  ASSERT_EQ(f.tangent.size(), rows.size());
  for (std::size_t r = 0; r < rows.size(); ++r) {
    const frame e = frenet(hc, rows[r]);
    EXPECT_NEAR(f.curvature[r], e.curvature, 2e-5 * e.curvature) << r;
    EXPECT_NEAR(f.torsion[r], e.torsion, 1e-4 * std::fabs(e.torsion)) << r;
    EXPECT_LT(distance(f.normal[r], e.n), 5e-6) << r;
  }
}

TEST(Frames, SamplesAtAbscissaeAloneAreTheCurvesAtTheSameParameters) {
  // A closed curve sampled at_x without abscissae takes x[i] = i and period n: its frames at x
  // are those at the global parameters s = x, and beyond the period those of x wrapped into it
  // (the third derivative of the segment the kernels' search finds, and its copy of the curve
  // keeps the abscissae).
  curve c = torus_knot(12).to_curve(4);
  c.tangents = {};
  c.type = curve_type::cardinal;
  curve by_x = c;
  by_x.at_x = {0.3, 2.5, 7.75, 11.5, 13.25};
  by_x.period = 12;
  curve by_s = c;
  by_s.at = {0.3, 2.5, 7.75, 11.5, 1.25};
  batch bt;
  bt.curves = {by_x, by_s};
  const auto cpu = make_cpu_evaluator();
  const curve_frames f = compute_frames(*cpu, bt, {.type = frame_type::frenet});
  ASSERT_EQ(f.first, (std::vector<std::uint64_t>{0, 5, 10}));
  for (std::uint64_t r = 0; r < 5; ++r) {
    EXPECT_LT(glm::length(f.position[r] - f.position[r + 5]), 1e-5f) << r;
    EXPECT_LT(glm::length(f.normal[r] - f.normal[r + 5]), 1e-4f) << r;
    EXPECT_NEAR(f.curvature[r], f.curvature[r + 5], 1e-4f * f.curvature[r + 5]) << r;
    EXPECT_NEAR(f.torsion[r], f.torsion[r + 5], 1e-3f * (std::fabs(f.torsion[r + 5]) + 1e-3f)) << r;
    EXPECT_NE(f.torsion[r], 0.0f) << r;
  }
}

TEST(Frames, AStraightLineTakesTheDocumentedStart) {
  batch bt;
  curve along_x;
  along_x.type = curve_type::linear;
  along_x.points = std::vector<float>{0, 0, 0, 1, 0, 0, 3, 0, 0};
  curve along_z = along_x;
  along_z.points = std::vector<float>{0, 0, 0, 0, 0, 2};
  bt.curves = {along_x, along_z};
  const auto cpu = make_cpu_evaluator();
  for (const frame_type type : {frame_type::rotation_minimizing, frame_type::frenet}) {
    const curve_frames f = compute_frames(*cpu, bt, {.type = type});
    for (std::uint64_t r = f.first[0]; r < f.first[1]; ++r) {
      EXPECT_EQ(f.normal[r], glm::vec3(0, 0, 1));
      EXPECT_EQ(f.binormal[r], glm::vec3(0, -1, 0));
      EXPECT_EQ(f.curvature[r], 0.0f);
      EXPECT_EQ(f.torsion[r], 0.0f);
    }
    // Along +z, +z has no perpendicular part: the axis least aligned with the tangent, x.
    for (std::uint64_t r = f.first[1]; r < f.first[2]; ++r) EXPECT_EQ(f.normal[r], glm::vec3(1, 0, 0));
  }
  // A given reference: its part perpendicular to the tangent.
  const curve_frames up = compute_frames(*cpu, bt, {.up = {0, 3, 1}});
  EXPECT_LT(distance(up.normal[0], glm::normalize(dvec3(0, 3, 1))), 1e-7);
}

TEST(Frames, ANaturalSplinesEndsHaveNoFrenetFrame) {
  // r'' is 0 at a natural spline's ends; the float rows hold only rounding there, which must not
  // give a frame or a torsion.
  curve c;
  c.type = curve_type::natural;
  c.samples_per_segment = 5;
  std::vector<float> points;
  for (int i = 0; i < 10; ++i) {
    const double t = 0.9 * i;
    points.insert(points.end(),
                  {static_cast<float>(std::cos(t)), static_cast<float>(std::sin(t)), static_cast<float>(0.3 * t)});
  }
  c.points = points;
  batch bt;
  bt.curves.push_back(c);
  const auto cpu = make_cpu_evaluator();
  const curve_frames f = compute_frames(*cpu, bt, {.type = frame_type::frenet});
  const std::uint64_t last = f.tangent.size() - 1;
  EXPECT_EQ(f.torsion[0], 0.0f);
  EXPECT_EQ(f.torsion[last], 0.0f);
  // Their frames are the neighbours' turned onto their tangents: close to the neighbours'.
  EXPECT_GT(glm::dot(f.normal[0], f.normal[1]), 0.9f);
  EXPECT_GT(glm::dot(f.normal[last], f.normal[last - 1]), 0.9f);
  for (std::uint64_t r = 1; r < last; ++r) EXPECT_LT(std::fabs(f.torsion[r]), 10.0f) << r;
}

TEST(Frames, BadInputNamesTheCurve) {
  const auto cpu = make_cpu_evaluator();
  batch bt;
  bt.curves.push_back(helix(1, 1, 1, 4).to_curve(4));
  curve series;
  series.type = curve_type::cardinal;
  series.components = 1;
  series.points = std::vector<float>{0, 1, 2};
  bt.curves.push_back(series);
  try {
    (void)compute_frames(*cpu, bt);
    FAIL() << "no error";
  } catch (const input_error& e) {
    EXPECT_NE(std::string(e.what()).find("curve 1: frames are for curves of 2 or 3 components"), std::string::npos)
        << e.what();
  }
  bt.curves.pop_back();
  EXPECT_THROW((void)compute_frames(*cpu, bt, {.up = {0, NAN, 0}}), input_error);
  EXPECT_THROW((void)compute_frames(*cpu, bt, {.twist = INFINITY}), input_error);
  bt.curves[0].points.own()[4] = NAN;
  try {
    (void)compute_frames(*cpu, bt);
    FAIL() << "no error";
  } catch (const input_error& e) {
    EXPECT_NE(std::string(e.what()).find("curve 0"), std::string::npos) << e.what();
  }
  std::atomic<bool> cancel{true};
  bt.curves[0].points.own()[4] = 0;
  EXPECT_THROW((void)compute_frames(*cpu, bt, {.cancel = &cancel}), cancelled_error);
}

}  // namespace
}  // namespace vkinterp::test
