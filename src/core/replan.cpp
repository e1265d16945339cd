#include "vkinterp/replan.hpp"

#include <cmath>

#include <fmt/format.h>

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
    throw input_error(fmt::format("replan: the new points have {} values, not a whole number of {}-component points",
                                  request.points.size(), n));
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

  curve next;
  next.type = curve_type::hermite;
  next.components = n;
  next.samples_per_segment = old.explicit_samples() ? 16 : old.samples_per_segment;
  for (std::uint32_t k = 0; k < n; ++k) next.points.push_back(now.position[0][k]);
  next.points.insert(next.points.end(), request.points.begin(), request.points.end());
  const std::uint64_t count = next.point_count();
  const float a = old.type == curve_type::cardinal ? old.tension : 0.5f;
  auto P = [&](std::uint64_t i, std::uint32_t k) { return next.points[i * n + k]; };
  next.tangents.resize(next.points.size());
  for (std::uint32_t k = 0; k < n; ++k) {
    next.tangents[k] = static_cast<float>(now.derivative[0][k] * request.duration_ratio);
  }
  for (std::uint64_t i = 1; i < count; ++i) {
    for (std::uint32_t k = 0; k < n; ++k) {
      // The neighbour after the last point is its reflection: 2 P[n-1] - P[n-2].
      const float after = i + 1 < count ? P(i + 1, k) : 2.0f * P(i, k) - P(i - 1, k);
      next.tangents[i * n + k] = a * (after - P(i - 1, k));
    }
  }
  try {
    validate(next, 0);
  } catch (const input_error& cause) {
    // The velocity at the switch is the only value the ratio scales: name it when it is the cause.
    if (request.duration_ratio == 1.0) throw;
    std::string velocity;
    for (std::uint32_t k = 0; k < n; ++k) velocity += fmt::format("{}{:.6g}", k ? ", " : "", next.tangents[k]);
    throw input_error(
        fmt::format("replan: duration ratio {} makes the velocity at the switch ({}) too large for the "
                    "new path: {}",
                    request.duration_ratio, velocity, cause.what()));
  }
  return next;
}

}  // namespace vkinterp
