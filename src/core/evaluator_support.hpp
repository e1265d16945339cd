#pragma once
// Helpers shared by the back ends.

#include <cstdint>
#include <vector>

#include "vkinterp/batch.hpp"
#include "vkinterp/error.hpp"
#include "vkinterp/evaluator.hpp"

namespace vkinterp::detail {

// Validation in two steps, for a back end that reads every point while packing anyway:
// validate_structure(b) is validate(b) without reading the values of points, tangents and end
// tangents; check_values(b, bits) then checks those (finite, and small enough not to overflow),
// given the largest magnitude of each curve's points as float bits (~0u where not known: it reads
// them). Both raise exactly validate(b)'s error, the first bad curve's, whatever they find.
void validate_curve(const curve& c, std::uint64_t index, bool values);
void check_values(const curve& c, std::uint64_t index, std::uint32_t point_bits);
void validate_structure(const batch& b);
void check_values(const batch& b, const std::vector<std::uint32_t>& point_bits);

// The largest |x| of `count` floats as bits with the sign cleared: finite floats order like those
// bits, and NaN and the infinities lie at or above 0x7f800000 (core/chunking.cpp).
std::uint32_t max_magnitude_bits(const float* v, std::uint64_t count);

inline void throw_if_cancelled(const eval_options& options) {
  if (options.cancel && options.cancel->load(std::memory_order_relaxed)) throw cancelled_error();
}

}  // namespace vkinterp::detail
