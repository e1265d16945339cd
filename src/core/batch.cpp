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
  for (std::size_t i = 0; i < b.curves.size(); ++i) detail::validate(b.curves[i], i, i ? &b.curves[i - 1] : nullptr);
}

validated_batch::validated_batch(batch b) {
  validate(b);
  batch_ = std::make_shared<const batch>(std::move(b));
}

validated_batch::validated_batch(batch b, trusted) : batch_(std::make_shared<const batch>(std::move(b))) {}

validated_batch detail::adopt_validated(batch b) {
  return validated_batch(std::move(b), validated_batch::trusted{});
}

}  // namespace vkinterp
