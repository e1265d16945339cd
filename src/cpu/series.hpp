#pragma once
// CPU twin of shaders/series.comp: series on one abscissa (core/series.hpp).

#include <cstdint>

#include "core/series.hpp"

namespace vkinterp::detail::cpu {

// The slopes of series s of a natural basis into m (basis.n floats): the forward sweep of the
// factored system, then the backward one.
void series_solve(const series_basis& basis, std::uint64_t s, float* m);

// The plan's value of series s at every query into out (plan.queries floats), from its values
// and its slopes m (plan.n floats each).
void series_evaluate(const series_plan& plan, const float* y, const float* m, float* out);

}  // namespace vkinterp::detail::cpu
