#pragma once
// Series on one abscissa (evaluator::evaluate_series, docs/MATH.md section 17): curves of one
// component that share their x and their query points, as numpy and SciPy hold them. What
// depends on x alone is computed once, on the host, in double precision: the natural spline's
// factorization (its system's matrix is the same for every series) and each query's interval
// and Hermite weights. What is left per value is a few float32 operations, the same on both
// back ends: the sweeps of a solve (shaders/series.comp, src/cpu/series.cpp) and a sum of four
// products a value.

#include <atomic>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include <glm/glm.hpp>

#include "vkinterp/batch.hpp"

namespace vkinterp::detail {

// Bit of a query's interval word: the value is clamped to the range of its interval's two
// points (PCHIP and Steffen's monotone curves, which stay there in exact arithmetic).
inline constexpr std::uint32_t series_bounded_bit = 0x80000000u;

// What depends on the series' x and values alone: made once per call of evaluate_series, or
// once for many by prepare_series (vkinterp::prepared_series).
struct series_basis {
  series_basis() = default;
  series_basis(const series_basis&) = delete;  // `curves` point into it
  series_basis& operator=(const series_basis&) = delete;

  std::uint64_t series = 0;  // curves
  std::uint64_t n = 0;       // points a series
  // The series' values, series * n floats: borrowed from the batch where its curves lie one
  // after another in one array (for one call), else copied into `y_copy`.
  const float* y = nullptr;
  std::vector<float> y_copy;

  // Natural splines: the slopes solve in place of `slopes`. Row i of the factored system, with
  // D[j] = y[j + 1] - y[j]:
  //   d'[i] = a D[j] + b D[j + 1] + e v - g d'[i - 1]   (j = i - 1, 0 on row 0, n - 3 on row n - 1)
  //   m[n - 1] = d'[n - 1],  m[i] = d'[i] - c m[i + 1]
  // with rows[i] = (a, b, g, c), e the end rows' weight of each series' end value v (zero inside).
  bool solve = false;
  std::vector<glm::vec4> rows;
  float e_first = 0, e_last = 0;
  std::vector<float> end_values;  // series * 2: each series' first and last end value

  // The other families: dy/dx at every point, series * n floats, computed as the batch path
  // computes them (core/abscissae.hpp), or the hermite curves' given tangents. A basis with its
  // own copy of the values (prepare_series) holds a natural spline's slopes too, solved once by
  // the sweeps above (then `solve` is false).
  std::vector<float> slopes;

  // Whether values are clamped to their interval's two points (PCHIP, Steffen's curves).
  bool bounded = false;
  // Curve 0 without its points and queries: the family, x, the ends, the extrapolation.
  curve model;
  // A basis made with its own copy of the values: the curves as they were given, their points
  // (and a hermite curve's tangents) in this basis, x in one copy, no queries; for the batch
  // path, where a back end cannot hold the series. Natural curves are there as hermite curves
  // with their solved slopes (the batch path need not solve them again).
  std::vector<curve> curves;
};

struct series_plan {
  std::shared_ptr<const series_basis> basis;
  std::uint64_t queries = 0;  // values a series
  int nu = 0;                 // the derivative evaluated
  // Per query: its interval j (plus series_bounded_bit) and the weights of (y[j], y[j + 1], m[j],
  // m[j + 1]) in the nu-th derivative of the curve there, its extrapolation included.
  std::vector<std::uint32_t> interval;
  std::vector<glm::vec4> weights;
};

// Whether `b` (validated) is series on one abscissa that evaluate_series can take as a plan:
// curves of one component, none closed, of one family among natural (below the length that is
// solved in blocks, core/natural_blocks.hpp), pchip, akima, makima, monotone, cardinal and
// hermite, of at least 4 points each (and fewer than 2^31), with the same x, the same ends and,
// where `queries` asks, the same at_x (not empty) and the same extrapolation.
bool takes_as_series(const batch& b, bool queries = true);

// The basis of `b`, which takes_as_series(b, false) accepts; `copy` copies the values even where
// they could be borrowed. Throws input_error where a slope does not fit float32, as the batch
// path does, and cancelled_error.
std::shared_ptr<const series_basis> make_series_basis(const batch& b, bool copy, const std::atomic<bool>* cancel);

// The plan of the nu-th derivative of `basis` at the queries `at_x` (checked: finite, and inside
// x where `ex` does not extrapolate), extrapolated as `ex`.
series_plan plan_queries(std::shared_ptr<const series_basis> basis, const values<double>& at_x, extrapolation ex,
                         int nu);

// Both, for the batch's own queries; nullopt where takes_as_series(b) does not hold (the batch
// path evaluates it then).
std::optional<series_plan> plan_series(const batch& b, int nu, const std::atomic<bool>* cancel);

}  // namespace vkinterp::detail
