// The CPU twins of every family against the independent double-precision reference, and the
// property that sets each family apart (docs/MATH.md sections 1-5, 9 and 10).
#include <gtest/gtest.h>

#include <cmath>

#include "support/family_checks.hpp"

namespace vkinterp::test {
namespace {

constexpr double h = 1.0 / 4096;  // one-sided distance of the joint probes

class Family : public ::testing::TestWithParam<curve_type> {};

TEST_P(Family, MatchesTheDoubleReference) {
  auto cpu = make_cpu_evaluator();
  for (std::uint32_t seed : {1u, 2u, 3u})
    expect_matches_reference(*cpu, GetParam(), seed * 10 + static_cast<int>(GetParam()));
}

TEST_P(Family, IsFiniteAndKeepsTheLayoutForCoincidentPoints) {
  // Every point of a curve equal, or runs of equal points: no NaN or Inf, one row per sample.
  batch b;
  for (int pattern = 0; pattern < 3; ++pattern) {
    batch one = random_batch(40 + pattern, [&] {
      batch_shape s = every_family(10);
      s.types = {GetParam()};
      s.at_fraction = 0;
      return s;
    }());
    for (curve& c : one.curves) {
      const std::uint32_t n = static_cast<std::uint32_t>(c.point_count());
      for (std::uint32_t i = 0; i < n; ++i) {
        const std::uint32_t from = pattern == 0 ? 0 : pattern == 1 ? i / 2 * 2 : i / 3 * 3;
        for (std::uint32_t k = 0; k < c.components; ++k)
          c.points.own()[i * c.components + k] = c.points[from * c.components + k];
      }
      b.curves.push_back(c);
    }
  }
  const samples s = evaluate(*make_cpu_evaluator(), b, 2);
  ASSERT_EQ(s.position.size(), batch_layout(b).total_samples());
  for (std::size_t r = 0; r < s.position.size(); ++r) {
    for (int k = 0; k < 4; ++k) {
      ASSERT_TRUE(std::isfinite(s.position[r][k]) && std::isfinite(s.derivative[r][k]) && std::isfinite(s.second[r][k]))
          << "row " << r;
    }
  }
  const deviation d = deviation_from_reference(b, s, true);
  EXPECT_TRUE(d.within_budget()) << d.position_ulps << " " << d.derivative_ulps << " " << d.second_ulps;
}

INSTANTIATE_TEST_SUITE_P(Every, Family, ::testing::ValuesIn(all_families()), [](const auto& param_info) {
  std::string name(to_string(param_info.param));
  std::replace(name.begin(), name.end(), '-', '_');
  return name;
});

// The largest |difference| of the value, first and second derivative across every joint.
struct jumps {
  double value = 0, first = 0, second = 0;
};
jumps joint_jumps(const curve& c) {
  const batch b{{joint_probe(c, h)}};
  const samples s = evaluate(*make_cpu_evaluator(), b, 2);
  jumps j;
  for (std::size_t r = 0; r + 1 < s.position.size(); r += 2) {
    for (std::uint32_t k = 0; k < c.components; ++k) {
      j.value = std::max(j.value, double(std::fabs(s.position[r + 1][k] - s.position[r][k])));
      j.first = std::max(j.first, double(std::fabs(s.derivative[r + 1][k] - s.derivative[r][k])));
      j.second = std::max(j.second, double(std::fabs(s.second[r + 1][k] - s.second[r][k])));
    }
  }
  return j;
}

curve unit_curve(curve_type type, std::uint32_t seed, bool closed = false) {
  batch_shape s = every_family(1, false);
  s.types = {type};
  s.min_points = 8;
  s.max_points = 12;
  s.min_components = 2;
  s.scale = 1.0f;
  s.closed_fraction = closed ? 1.0 : 0.0;
  s.at_fraction = 0;
  s.end_tangent_fraction = 0;
  curve c = random_batch(seed, s).curves[0];
  if (type == curve_type::kochanek_bartels) std::fill(c.tcb.begin(), c.tcb.end(), 0.0f);
  c.exponent = 0.0f;
  return c;
}

TEST(Continuity, EachFamilyHasTheSmoothnessItPromises) {
  // Across a joint the one-sided limits differ by O(h) where the family is smooth and by O(1)
  // where it is not; the tolerance sits in between.
  const double smooth = 0.02, rough = 0.1;
  for (std::uint32_t seed = 1; seed <= 4; ++seed) {
    for (bool closed : {false, true}) {
      // The continuity vkinterp/families.def gives each family.
      for (const family_traits& f : families) {
        if (f.continuity < 0) continue;  // depends on the curve (a matrix)
        const jumps j = joint_jumps(unit_curve(f.type, seed, closed));
        EXPECT_LT(j.value, smooth) << f.name;
        if (f.continuity == 0) {
          EXPECT_GT(j.first, rough) << f.name << " is only C0";
        } else {
          EXPECT_LT(j.first, smooth) << f.name << " is C1";
        }
        if (f.continuity == 1 && f.type == curve_type::cardinal) {
          EXPECT_GT(j.second, rough) << "Catmull-Rom is not C2, unlike the natural spline";
        }
        if (f.continuity >= 2) {
          EXPECT_LT(j.second, 10 * smooth) << f.name << " is C2";
        }
      }
    }
  }
}

TEST(Continuity, NonUniformKnotsAreC1InTheKnotParameter) {
  // d/du is d/dt times the segment's knot interval, so across a joint the tangents are parallel
  // and scale with the intervals |P[j] - P[j-1]|^e and |P[j+1] - P[j]|^e (Yuksel et al. 2011).
  for (float e : {0.5f, 1.0f, 0.3f}) {
    curve c = unit_curve(curve_type::cardinal, 17);
    c.exponent = e;
    c.tension = 0.5f;
    const samples s = evaluate(*make_cpu_evaluator(), batch{{joint_probe(c, 1e-6)}}, 1);
    for (std::uint64_t j = 1; j + 1 < c.point_count(); ++j) {
      auto interval = [&](std::uint64_t a) {
        double d = 0;
        for (std::uint32_t k = 0; k < c.components; ++k) {
          const double x = c.points[(a + 1) * c.components + k] - c.points[a * c.components + k];
          d += x * x;
        }
        return std::pow(std::sqrt(d), double(e));
      };
      const glm::vec4 left = s.derivative[2 * (j - 1)], right = s.derivative[2 * (j - 1) + 1];
      for (std::uint32_t k = 0; k < c.components; ++k) {
        EXPECT_NEAR(left[k] / interval(j - 1), right[k] / interval(j), 2e-4) << "e " << e << " joint " << j;
      }
    }
  }
}

TEST(Interpolation, InterpolatingFamiliesPassThroughEveryPointExactly) {
  for (curve_type t : families_where([](const family_traits& f) { return f.interpolates == 1; })) {
    for (bool closed : {false, true}) {
      curve c = unit_curve(t, 7, closed);
      c.samples_per_segment = 5;
      const samples s = evaluate(*make_cpu_evaluator(), batch{{c}}, 0);
      for (std::uint64_t j = 0; j <= c.segment_count(); ++j) {
        const std::uint64_t p = j % c.point_count();
        for (std::uint32_t k = 0; k < c.components; ++k) {
          ASSERT_EQ(s.position[j * 5][k], c.points[p * c.components + k]) << to_string(t) << " point " << p;
        }
      }
    }
  }
}

TEST(BSpline, ApproximatesButReflectedEndsMeetTheEndPoints) {
  curve c = unit_curve(curve_type::bspline, 3);
  c.end = end_condition::reflect;
  c.samples_per_segment = 4;
  const samples s = evaluate(*make_cpu_evaluator(), batch{{c}}, 0);
  const std::uint64_t last = s.position.size() - 1, n = c.point_count();
  for (std::uint32_t k = 0; k < c.components; ++k) {
    EXPECT_NEAR(s.position[0][k], c.points[k], 4e-7);
    EXPECT_NEAR(s.position[last][k], c.points[(n - 1) * c.components + k], 4e-7);
  }
  // Inside, the curve is the average (P[j-1] + 4 P[j] + P[j+1]) / 6, not P[j].
  const double expected = (c.points[0] + 4.0 * c.points[c.components] + c.points[2 * c.components]) / 6;
  EXPECT_NEAR(s.position[4].x, expected, 1e-6);
  EXPECT_GT(std::fabs(s.position[4].x - c.points[c.components]), 1e-4);
}

TEST(Natural, HasZeroCurvatureAtNaturalEndsAndTheGivenTangentsWhenClamped) {
  curve c = unit_curve(curve_type::natural, 5);
  c.end = end_condition::natural;
  c.samples_per_segment = 3;
  const samples s = evaluate(*make_cpu_evaluator(), batch{{c}}, 2);
  for (std::uint32_t k = 0; k < c.components; ++k) {
    EXPECT_NEAR(s.second[0][k], 0.0, 1e-5);
    EXPECT_NEAR(s.second.back()[k], 0.0, 1e-5);
  }
  c.end = end_condition::tangents;
  c.end_tangents.assign(2 * c.components, 0.0f);
  c.end_tangents[0] = 2.0f;
  c.end_tangents[c.components] = -1.0f;
  const samples t = evaluate(*make_cpu_evaluator(), batch{{c}}, 1);
  EXPECT_EQ(t.derivative[0].x, 2.0f);
  EXPECT_EQ(t.derivative.back().x, -1.0f);
  EXPECT_TRUE(deviation_from_reference(batch{{c}}, t, true).within_budget());
}

TEST(KochanekBartels, ZeroTensionContinuityAndBiasIsCatmullRom) {
  curve kb = unit_curve(curve_type::kochanek_bartels, 9);
  curve cr = kb;
  cr.type = curve_type::cardinal;
  cr.tcb.clear();
  cr.tension = 0.5f;
  const samples a = evaluate(*make_cpu_evaluator(), batch{{kb}}, 1),
                b = evaluate(*make_cpu_evaluator(), batch{{cr}}, 1);
  for (std::size_t r = 0; r < a.position.size(); ++r) {
    for (std::uint32_t k = 0; k < kb.components; ++k) {
      EXPECT_NEAR(a.position[r][k], b.position[r][k], 4 * spacing(3)) << r;
      EXPECT_NEAR(a.derivative[r][k], b.derivative[r][k], 8 * spacing(3)) << r;
    }
  }
}

TEST(KochanekBartels, ContinuityBreaksTheTangentByTheFormula) {
  // With c = 0.5 at P[2], the incoming and outgoing tangents there differ:
  // DD - DS = (1 - t)/2 [((1+b)(1+c) - (1+b)(1-c)) (P2 - P1) + ((1-b)(1-c) - (1-b)(1+c)) (P3 - P2)].
  curve c = unit_curve(curve_type::kochanek_bartels, 11);
  c.tcb[3 * 2 + 1] = 0.5f;
  c.at = {2.0 - 1e-7, 2.0};  // the end of segment 1, the start of segment 2
  const samples s = evaluate(*make_cpu_evaluator(), batch{{c}}, 1);
  const double P1 = c.points[1 * c.components], P2 = c.points[2 * c.components], P3 = c.points[3 * c.components];
  const double expected = 0.5 * ((1.5 - 0.5) * (P2 - P1) + (0.5 - 1.5) * (P3 - P2));
  EXPECT_NEAR(s.derivative[1].x - s.derivative[0].x, expected, 1e-4);
  EXPECT_GT(std::fabs(expected), 1e-2);
}

// Not by an ULP: every sample, S per segment or explicit, lies in the closed range of its
// segment's two points.
TEST(Monotone, NeverLeavesTheRangeOfTheNeighbouringPoints) {
  for (std::uint32_t seed = 1; seed <= 10; ++seed) {
    batch_shape shape = every_family(20);
    shape.types = {curve_type::monotone};
    shape.end_tangent_fraction = 0;
    shape.at_fraction = 0.3;
    shape.at_x_fraction = 0;  // extrapolated rows leave the range
    const batch b = random_batch(seed, shape);
    expect_within_segment_ranges(b, evaluate(*make_cpu_evaluator(), b, 0), "seed " + std::to_string(seed));
  }
}

// A hold in an animation: a segment between two equal points gives that value exactly, at every
// sample, and the curve around it never decreases.
TEST(Monotone, APlateauIsExactAndTheCurveAroundItNeverDecreases) {
  curve c;
  c.type = curve_type::monotone;
  c.components = 1;
  c.points = {13002.2724609375f, 13102.2724609375f, 13102.2724609375f, 13202.2724609375f};
  c.samples_per_segment = 7;
  const samples s = evaluate(*make_cpu_evaluator(), batch{{c}}, 1);
  ASSERT_EQ(s.position.size(), 22u);
  for (std::size_t q = 7; q <= 14; ++q) {
    EXPECT_EQ(s.position[q].x, 13102.2724609375f) << "sample " << q;
    EXPECT_EQ(s.derivative[q].x, 0.0f) << "sample " << q;
  }
  for (std::size_t q = 1; q < s.position.size(); ++q) EXPECT_GE(s.position[q].x, s.position[q - 1].x) << q;
}

TEST(Monotone, CatmullRomOvershootsWhereMonotoneDoesNot) {
  // A step: the monotone curve stays in [0, 1], Catmull-Rom rings past it.
  curve c;
  c.components = 1;
  c.points = {0, 0, 0, 1, 1, 1};
  c.samples_per_segment = 32;
  c.type = curve_type::monotone;
  const samples m = evaluate(*make_cpu_evaluator(), batch{{c}}, 0);
  c.type = curve_type::cardinal;
  const samples r = evaluate(*make_cpu_evaluator(), batch{{c}}, 0);
  float mmin = 1, mmax = 0, rmin = 1, rmax = 0;
  for (std::size_t i = 0; i < m.position.size(); ++i) {
    mmin = std::min(mmin, m.position[i].x), mmax = std::max(mmax, m.position[i].x);
    rmin = std::min(rmin, r.position[i].x), rmax = std::max(rmax, r.position[i].x);
  }
  EXPECT_GE(mmin, 0.0f);
  EXPECT_LE(mmax, 1.0f);
  EXPECT_LT(rmin, -0.01f);
  EXPECT_GT(rmax, 1.01f);
}

TEST(Matrix, TheCatmullRomAndBSplineMatricesGiveThoseFamilies) {
  curve base = unit_curve(curve_type::cardinal, 13);
  base.tension = 0.5f;
  base.end = end_condition::reflect;
  curve cr = base, bs = base, mcr = base, mbs = base;
  bs.type = curve_type::bspline;
  mcr.type = mbs.type = curve_type::matrix;
  // Rows u^3, u^2, u, 1; columns P-1, P0, P1, P2 (docs/MATH.md section 5).
  mcr.matrix = {-0.5f, 1.5f, -1.5f, 0.5f, 1.0f, -2.5f, 2.0f, -0.5f, -0.5f, 0.0f, 0.5f, 0.0f, 0.0f, 1.0f, 0.0f, 0.0f};
  const float s6 = 1.0f / 6.0f;
  mbs.matrix = {-s6, 3 * s6, -3 * s6, s6, 3 * s6, -6 * s6, 3 * s6, 0, -3 * s6, 0, 3 * s6, 0, s6, 4 * s6, s6, 0};
  auto cpu = make_cpu_evaluator();
  const samples a = evaluate(*cpu, batch{{cr}}, 2), b = evaluate(*cpu, batch{{mcr}}, 2);
  const samples c = evaluate(*cpu, batch{{bs}}, 2), d = evaluate(*cpu, batch{{mbs}}, 2);
  for (std::size_t r = 0; r < a.position.size(); ++r) {
    for (std::uint32_t k = 0; k < base.components; ++k) {
      EXPECT_NEAR(a.position[r][k], b.position[r][k], 8 * spacing(3)) << r;
      EXPECT_NEAR(a.derivative[r][k], b.derivative[r][k], 16 * spacing(3)) << r;
      EXPECT_NEAR(c.position[r][k], d.position[r][k], 8 * spacing(3)) << r;
      EXPECT_NEAR(c.second[r][k], d.second[r][k], 64 * spacing(3)) << r;
    }
  }
}

}  // namespace
}  // namespace vkinterp::test
