// Changing an ongoing interpolation (docs/MATH.md section 3): position and velocity are
// continuous across the switch, and the new path is the normal Catmull-Rom after its first
// segment.
#include <gtest/gtest.h>

#include "support/family_checks.hpp"
#include "vkinterp/error.hpp"
#include "vkinterp/replan.hpp"

namespace vkinterp::test {
namespace {

TEST(Replan, KeepsPositionAndVelocityAcrossTheSwitch) {
  auto cpu = make_cpu_evaluator();
  batch_shape shape = every_family(40);
  shape.at_fraction = 0;
  const batch b = random_batch(700, shape);
  std::mt19937 rng(701);
  for (const curve& old : b.curves) {
    const double s = std::uniform_real_distribution<double>(0, static_cast<double>(old.segment_count()))(rng);
    const double ratio = std::uniform_real_distribution<double>(0.5, 2.0)(rng);
    replan_request r;
    r.at = s;
    r.duration_ratio = ratio;
    for (int i = 0; i < 3 * static_cast<int>(old.components); ++i)
      r.points.push_back(std::uniform_real_distribution<float>(-50, 50)(rng));
    const curve next = replan(*cpu, old, r);
    const bool keeps = old.type == curve_type::cardinal || old.type == curve_type::kochanek_bartels ||
                       old.type == curve_type::monotone || old.type == curve_type::natural;
    ASSERT_EQ(next.type, keeps ? old.type : curve_type::hermite) << to_string(old.type);
    ASSERT_EQ(next.point_count(), 4u);
    if (keeps) {
      EXPECT_EQ(next.tension, old.tension);
      EXPECT_EQ(next.exponent, old.exponent);
    }
    EXPECT_EQ(next.samples_per_segment, old.samples_per_segment);
    // Through the new points: each is the start of a segment.
    const samples through = evaluate(*cpu, batch{{next}}, 0);
    for (std::uint64_t i = 1; i < 4; ++i) {
      for (std::uint32_t k = 0; k < old.components; ++k) {
        EXPECT_NEAR(through.position[i * next.samples_per_segment][k], r.points[(i - 1) * old.components + k],
                    position_budget * spacing(50.0f))
            << to_string(old.type) << " point " << i;
      }
    }
    // The old curve at s, evaluated independently in double.
    curve probe = old;
    probe.at = {s};
    const reference_row where = reference_rows({probe})[0];
    const samples start = evaluate(*cpu, batch{{next}}, 1);
    const double ulp = spacing(input_scale(old));
    for (std::uint32_t k = 0; k < old.components; ++k) {
      EXPECT_NEAR(start.position[0][k], where.position[k], position_budget * ulp) << to_string(old.type);
      EXPECT_NEAR(start.derivative[0][k], where.derivative[k] * ratio, 2 * derivative_budget * ulp)
          << to_string(old.type);
    }
  }
}

// A Catmull-Rom curve replanned stays one: after the first segment, the new path is the normal
// Catmull-Rom curve through its points (a reflected end at the last).
TEST(Replan, ContinuesAsCatmullRomThroughTheNewPoints) {
  auto cpu = make_cpu_evaluator();
  curve old;
  old.components = 2;
  old.points = {0, 0, 2, 1.5f, 4, 1.5f, 6, 0};
  old.samples_per_segment = 8;
  replan_request r;
  r.at = 1.3;
  r.points = {4.2f, 2.6f, 6, 1, 8, 0};
  const curve next = replan(*cpu, old, r);
  ASSERT_EQ(next.type, curve_type::cardinal);
  // Segments 1 and 2 of the new path are those of a Catmull-Rom curve through its points.
  curve cr = next;
  cr.end = end_condition::automatic;
  cr.end_tangents.clear();
  const samples a = evaluate(*cpu, batch{{next}}, 1), b = evaluate(*cpu, batch{{cr}}, 1);
  for (std::size_t row = 8; row < a.position.size(); ++row) {
    EXPECT_NEAR(a.position[row].x, b.position[row].x, 1e-5) << row;
    EXPECT_NEAR(a.position[row].y, b.position[row].y, 1e-5) << row;
  }
  // And the first segment is not: it leaves with the old velocity.
  EXPECT_GT(std::fabs(a.derivative[0].y - b.derivative[0].y), 0.1);
}

TEST(Replan, RejectsWhatCannotBeReplanned) {
  auto cpu = make_cpu_evaluator();
  curve old;
  old.components = 2;
  old.points = {0, 0, 1, 1, 2, 0};
  auto error = [&](replan_request r) {
    try {
      replan(*cpu, old, r);
    } catch (const input_error& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_EQ(error({2.5, {3, 3}, 1}), "replan: at = 2.5 is outside the curve's [0, 2]");
  EXPECT_EQ(error({std::nan(""), {3, 3}, 1}), "replan: at = nan is outside the curve's [0, 2]");
  EXPECT_EQ(error({1, {}, 1}), "replan: no new points");
  EXPECT_EQ(error({1, {3, 3, 4}, 1}), "replan: the new points have 3 values, not a whole number of 2-component points");
  EXPECT_EQ(error({1, {3, 3}, 0}), "replan: duration ratio 0 must be a positive number");
  // A ratio that scales the velocity at the switch beyond float32 is named as the cause.
  const std::string huge = error({0.5, {3, 3}, 1e39});
  EXPECT_EQ(huge.rfind("replan: duration ratio 1e+39 makes the velocity at the switch (", 0), 0u) << huge;
  EXPECT_NE(huge.find("too large for the new path: "), std::string::npos) << huge;
}

}  // namespace
}  // namespace vkinterp::test
