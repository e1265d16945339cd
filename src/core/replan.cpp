#include "vkinterp/replan.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "core/echo.hpp"
#include "vkinterp/error.hpp"
#include "vkinterp/evaluator.hpp"

namespace vkinterp {

curve replan(evaluator& e, const curve& old, const replan_request& request) {
  validate(old, 0);
  const std::uint32_t n = old.components;
  const auto segments = static_cast<double>(old.segment_count());
  if (!(request.at >= 0 && request.at <= segments)) {
    throw input_error(fmt::format("replan: at = {} is outside the curve's [0, {}]", request.at, old.segment_count()));
  }
  if (request.points.empty()) throw input_error("replan: no new points");
  if (request.points.size() % n != 0) {
    throw input_error(fmt::format("replan: the new points have {}, not a whole number of {}-component points",
                                  detail::counted(request.points.size(), "value", "values"), n));
  }
  if (!(std::isfinite(request.duration_ratio) && request.duration_ratio > 0)) {
    throw input_error(fmt::format("replan: duration ratio {} must be a positive number", request.duration_ratio));
  }

  // Where the motion is, and its velocity per unit of the old parameter.
  curve probe = old;
  probe.at = {request.at};
  probe.arc_length_samples = 0;
  eval_options options;
  options.derivatives = 1;
  const samples now = e.evaluate(batch{{probe}}, options);

  // The new path's sampling: S per segment as the old curve had it; equal arc length at the old
  // density (samples per segment); 16 a segment in place of explicit parameters, which name
  // places on the old curve.
  const auto new_segments = static_cast<double>(request.points.size() / n);
  const auto sample = [&](curve& c) {
    c.at.clear();
    c.arc_length_samples = 0;
    c.samples_per_segment = old.explicit_samples() ? 16 : old.samples_per_segment;
    if (old.arc_length_samples > 0) {
      c.arc_length_samples =
          static_cast<std::uint32_t>(std::clamp<double>(std::round(old.arc_length_samples * new_segments / segments),
                                                        2.0, double(1u << 30)));  // the job file's range
    }
  };
  std::vector<float> through;
  for (std::uint32_t k = 0; k < n; ++k) through.push_back(now.position[0][k]);
  through.insert(through.end(), request.points.begin(), request.points.end());
  std::vector<float> start(n);
  for (std::uint32_t k = 0; k < n; ++k) start[k] = static_cast<float>(now.derivative[0][k] * request.duration_ratio);

  curve next;
  const bool keeps_family = old.type == curve_type::cardinal || old.type == curve_type::kochanek_bartels ||
                            old.type == curve_type::monotone || old.type == curve_type::natural;
  if (keeps_family) {
    // The old family through F(s) and the new points, open, its first tangent R F'(s) and its last
    // the one the old curve's end condition gives there (evaluated on the same curve with it).
    next.type = old.type;
    next.components = n;
    next.tension = old.tension;
    next.exponent = old.exponent;
    next.points = through;
    if (old.type == curve_type::kochanek_bartels) next.tcb.assign(3 * next.point_count(), 0.0f);
    curve free_end = next;  // with the old curve's own end (given end tangents belong to the old ends)
    free_end.end = old.end == end_condition::tangents ? end_condition::automatic : old.end;
    free_end.samples_per_segment = 1;
    free_end.at = {static_cast<double>(free_end.segment_count())};
    const samples end = e.evaluate(batch{{free_end}}, options);
    next.end = end_condition::tangents;
    next.end_tangents = start;
    for (std::uint32_t k = 0; k < n; ++k) next.end_tangents.push_back(end.derivative[0][k]);
  } else {
    next.type = curve_type::hermite;
    next.components = n;
    next.points = through;
    const std::uint64_t count = next.point_count();
    const float a = 0.5f;
    auto P = [&](std::uint64_t i, std::uint32_t k) { return next.points[i * n + k]; };
    next.tangents.resize(next.points.size());
    for (std::uint32_t k = 0; k < n; ++k) next.tangents.own()[k] = start[k];
    for (std::uint64_t i = 1; i < count; ++i) {
      for (std::uint32_t k = 0; k < n; ++k) {
        // The neighbour after the last point is its reflection: 2 P[n-1] - P[n-2].
        const float after = i + 1 < count ? P(i + 1, k) : 2.0f * P(i, k) - P(i - 1, k);
        next.tangents.own()[i * n + k] = a * (after - P(i - 1, k));
      }
    }
  }
  sample(next);
  try {
    validate(next, 0);
  } catch (const input_error& cause) {
    // The velocity at the switch is the only value the ratio scales: name it when it is the cause.
    if (request.duration_ratio == 1.0) throw;
    std::string velocity;
    for (std::uint32_t k = 0; k < n; ++k) velocity += fmt::format("{}{:.6g}", k ? ", " : "", start[k]);
    throw input_error(
        fmt::format("replan: duration ratio {} makes the velocity at the switch ({}) too large for the "
                    "new path: {}",
                    request.duration_ratio, velocity, cause.what()));
  }
  return next;
}

}  // namespace vkinterp
