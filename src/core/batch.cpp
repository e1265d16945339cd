#include "vkinterp/batch.hpp"

#include <algorithm>

#include "core/evaluator_support.hpp"
#include "vkinterp/error.hpp"

namespace vkinterp {

batch_layout::batch_layout(const batch& b) {
  sample_offset_.reserve(b.curves.size() + 1);
  segment_offset_.reserve(b.curves.size() + 1);
  std::uint64_t samples = 0, segments = 0;
  for (const curve& c : b.curves) {
    sample_offset_.push_back(samples);
    segment_offset_.push_back(segments);
    samples += c.sample_count();
    segments += c.segment_count();
  }
  sample_offset_.push_back(samples);
  segment_offset_.push_back(segments);
}

std::uint64_t batch_layout::curve_of_sample(std::uint64_t row) const noexcept {
  auto it = std::upper_bound(sample_offset_.begin(), sample_offset_.end(), row);
  return static_cast<std::uint64_t>(it - sample_offset_.begin()) - 1;
}

void validate(const batch& b) {
  if (b.curves.empty()) throw input_error("the batch has no curves");
  for (std::size_t i = 0; i < b.curves.size(); ++i) validate(b.curves[i], i);
}

namespace detail {

namespace {

// Runs a step of the two-step validation; whatever it finds, the error raised is validate(b)'s,
// which may name an earlier curve or another datum than the step met first.
template <class Step>
void as_validate(const batch& b, Step&& step) {
  try {
    step();
  } catch (const input_error&) {
    validate(b);
    throw;  // not reached: validate(b) finds the same fault
  }
}

}  // namespace

void validate_structure(const batch& b) {
  as_validate(b, [&] {
    if (b.curves.empty()) throw input_error("the batch has no curves");
    for (std::size_t i = 0; i < b.curves.size(); ++i) validate_curve(b.curves[i], i, false);
  });
}

void check_values(const batch& b, const std::vector<std::uint32_t>& point_bits) {
  as_validate(b, [&] {
    for (std::size_t i = 0; i < b.curves.size(); ++i) {
      check_values(b.curves[i], i, i < point_bits.size() ? point_bits[i] : ~0u);
    }
  });
}

}  // namespace detail

}  // namespace vkinterp
