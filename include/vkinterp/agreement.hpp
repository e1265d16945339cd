#pragma once
// How closely two evaluations of the same batch agree, in ULPs of each curve's scale
// (docs/MATH.md section 8: relative ULPs are meaningless near zero after cancellation).

#include <cstdint>

#include "vkinterp/batch.hpp"
#include "vkinterp/samples.hpp"

namespace vkinterp {

// The largest disagreement between the GPU kernels and the CPU reference the conformance
// tests accept, in ULPs of the curve's scale (docs/PRECISION.md).
inline constexpr double gpu_ulp_budget = 4;

struct agreement {
  std::uint64_t values = 0;         // components compared
  std::uint64_t bit_identical = 0;  // of those, how many have the same bits
  double max_ulps = 0;              // largest |a - b| / ulp(scale of its curve)
  std::uint64_t worst_row = 0;      // the row where max_ulps occurs
  double bit_identical_fraction() const noexcept {
    return values ? static_cast<double>(bit_identical) / static_cast<double>(values) : 1.0;
  }
};

// The magnitude a curve's results are measured against: the largest |coordinate| of its
// control points, of its tangents (Hermite), or of the bound of its computed tangents: 2|a|
// max|P| (cardinal), |1-t|(1+|b|)(1+|c|) max|P| (Kochanek-Bartels), sum|M| max|P| (matrix).
double curve_scale(const curve& c);

// The spacing of float32 values at magnitude x (x > 0); the smallest normal spacing for 0.
double float_ulp(double x);

// Compares positions, and first and second derivatives where both have them, component by
// component over the components each curve has. Both must come from evaluating `b` with the
// same options.
agreement compare(const batch& b, const samples& x, const samples& y);

}  // namespace vkinterp
