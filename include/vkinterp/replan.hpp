#pragma once
// Changing an ongoing interpolation (docs/MATH.md section 3, the obstacle example of Ogniewski's
// lecture on interpolation splines): the motion is somewhere on a curve when new control points
// replace the upcoming ones; the new path starts where the motion is, with the velocity it has,
// and then continues through the new points as the old curve would.

#include <cstdint>
#include <vector>

#include "vkinterp/curve.hpp"

namespace vkinterp {

class evaluator;

struct replan_request {
  double at = 0;                // global parameter s = segment + u of the motion on the old curve
  std::vector<float> points;    // the new upcoming control points, old.components floats each
  double duration_ratio = 1.0;  // R = the new segments' duration over the old segment's
};

// The new path through F(s) and the new points, its first tangent F'(s) R, which keeps position
// and velocity in time continuous at the switch (C1). A cardinal (with its tension and knot
// exponent), Kochanek-Bartels (TCB 0 at the new points), monotone or natural curve stays in its
// family: open, with end tangents F'(s) R and, at the last point, the tangent the family's own
// end gives there (the old curve's end condition: reflect, duplicate or natural). Any other family becomes a Hermite
// curve whose other tangents are the Catmull-Rom ones 0.5 (P[i+1] - P[i-1]) (the last by reflection). The sampling is
// kept: S per segment, or equal arc length at the old number of samples per segment (16 a segment replace explicit
// parameters, which name places on the old curve). F is evaluated by `e`. Throws input_error for an s outside the
// curve, no new points, or points of the wrong size.
curve replan(evaluator& e, const curve& old, const replan_request& request);

}  // namespace vkinterp
