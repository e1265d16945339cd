#pragma once
// Curves as functions of abscissae (docs/MATH.md section 14): the slopes dy/dx every family
// takes at its points, computed once per curve in double precision on the host and rounded to
// float32 (natural splines: solved in float32 by the back end), which the hermite_x kernels
// (shaders/hermite_x.comp, src/cpu/hermite_x.cpp) then evaluate on both back ends.

#include <cstdint>
#include <span>
#include <vector>

#include "vkinterp/curve.hpp"

namespace vkinterp::detail {

// The abscissae of `c`: its x, or 0..n-1; a closed curve has one more, x[0] + period.
values<double> abscissae(const curve& c);

// Whether `c` uses abscissae with slopes of its family's computing: every family but linear
// (straight segments, no slopes) and hermite (its tangents are the slopes, read from the curve).
bool computes_slopes(const curve& c) noexcept;

// dy/dx at each point of `c`, where computes_slopes(c) (point_count() * components floats,
// point after point), for every family but natural: natural splines solve their system on the
// back end (shaders/natural.comp and its CPU twin). Throws input_error naming curve `index`
// when a slope does not fit float32.
std::vector<float> abscissa_slopes(const curve& c, std::uint64_t index);

// Throws that input_error where a slope of curve `index` is not finite.
void check_slopes(std::span<const float> slopes, std::uint32_t components, std::uint64_t index);

// The query of an at_x sample as the kernels take it: wrapped into [x[0], x[0] + period) where
// the curve extrapolates periodically (in double, before the rounding to float32).
double wrapped_query(const curve& c, std::span<const double> x, double q);

}  // namespace vkinterp::detail
