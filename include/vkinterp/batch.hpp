#pragma once
// A batch: many curves of different lengths evaluated in one call, and the layout of its
// results.

#include <cstdint>
#include <memory>
#include <vector>

#include "vkinterp/curve.hpp"

namespace vkinterp {

struct batch {
  std::vector<curve> curves;
};

// Where each curve's samples land in the output: rows in job order, curve after curve. Immutable
// once made: any threads may read it.
class batch_layout {
 public:
  explicit batch_layout(const batch& b);

  std::uint64_t total_samples() const noexcept { return sample_offset_.back(); }
  std::uint64_t total_segments() const noexcept { return segment_offset_.back(); }
  std::uint64_t curve_count() const noexcept { return sample_offset_.size() - 1; }
  // First output row of curve c; c == curve_count() gives total_samples().
  std::uint64_t first_sample(std::uint64_t c) const noexcept { return sample_offset_[c]; }
  // Global index of the first segment of curve c.
  std::uint64_t first_segment(std::uint64_t c) const noexcept { return segment_offset_[c]; }
  // The curve that output row `row` belongs to.
  std::uint64_t curve_of_sample(std::uint64_t row) const noexcept;

 private:
  std::vector<std::uint64_t> sample_offset_;
  std::vector<std::uint64_t> segment_offset_;
};

// Row r of a curve with S samples per segment and `segments` segments lies in segment
// min(r / S, segments - 1) at u = k / S (k = r - segment * S, so the last row has u = 1).
struct sample_position {
  std::uint64_t segment;
  std::uint32_t k;
};
inline sample_position locate_sample(std::uint64_t row, std::uint32_t samples_per_segment,
                                     std::uint64_t segments) noexcept {
  std::uint64_t s = row / samples_per_segment;
  if (s >= segments) s = segments - 1;
  return {s, static_cast<std::uint32_t>(row - s * samples_per_segment)};
}
// u = k / S exactly as both back ends compute it.
inline float sample_u(std::uint32_t k, std::uint32_t samples_per_segment) noexcept {
  return static_cast<float>(k) / static_cast<float>(samples_per_segment);
}

// Throws input_error for the first curve that validate() rejects, or for an empty batch.
void validate(const batch& b);

class validated_batch;
namespace detail {
// For a reader that has validated every curve as it read it (the job file).
validated_batch adopt_validated(batch b);
}  // namespace detail

// A batch that validate() has accepted and that nothing can change since: it holds the batch
// read-only (copies share it). The evaluators' entry points take it without reading it again;
// given a plain batch, they validate it first. Made from a batch (which it validates, throwing
// input_error as validate() does) or by load_job and parse_job, which validate as they read.
// Threads: any number, on one object or its copies (it is read-only).
class validated_batch {
 public:
  explicit validated_batch(batch b);

  const batch& get() const noexcept { return *batch_; }
  const batch* operator->() const noexcept { return batch_.get(); }
  operator const batch&() const noexcept { return *batch_; }

 private:
  struct trusted {};
  validated_batch(batch b, trusted);
  friend validated_batch detail::adopt_validated(batch b);
  std::shared_ptr<const batch> batch_;
};

}  // namespace vkinterp
