#pragma once
// Changing an ongoing interpolation (docs/MATH.md section 3, the obstacle example of Ogniewski's
// lecture on interpolation splines): the motion is somewhere on a curve when new control points
// replace the upcoming ones; the new path starts where the motion is, with the velocity it has,
// and then continues as a Catmull-Rom spline through the new points.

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

// A Hermite curve through F(s) and the new points: its first tangent is F'(s) R, which keeps
// position and velocity in time continuous at the switch (C1); the others are the Catmull-Rom
// tangents a (P[i+1] - P[i-1]) through the new points (the old curve's tension a if it is
// cardinal, else 0.5; the last by reflection), so that after the first segment the motion is the
// normal Catmull-Rom. F is evaluated by `e`. Throws input_error for an s outside the curve, no new
// points, or points of the wrong size.
curve replan(evaluator& e, const curve& old, const replan_request& request);

}  // namespace vkinterp
