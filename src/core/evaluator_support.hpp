#pragma once
// Helpers shared by the back ends.

#include <cstdint>
#include <vector>

#include "vkinterp/batch.hpp"
#include "vkinterp/error.hpp"
#include "vkinterp/evaluator.hpp"

namespace vkinterp::detail {

// vkinterp::validate(c, index), where `previous`, when not null, is a curve that passed it: the
// checks of x and at_x are not repeated where c shares their arrays (the same memory) with it.
void validate(const curve& c, std::uint64_t index, const curve* previous);

// The largest |x| of `count` floats as bits with the sign cleared: finite floats order like those
// bits, and NaN and the infinities lie at or above 0x7f800000 (core/chunking.cpp).
std::uint32_t max_magnitude_bits(const float* v, std::uint64_t count);

inline void throw_if_cancelled(const eval_options& options) {
  if (options.cancel && options.cancel->load(std::memory_order_relaxed)) throw cancelled_error();
}

}  // namespace vkinterp::detail
