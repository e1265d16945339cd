#pragma once
// The results of an evaluation: one row per sample, in job order, the same layout on every
// back end.

#include <cstdint>
#include <vector>

#include <glm/vec4.hpp>

namespace vkinterp {

// Positions and, on request, the first and second derivatives d/du and d2/du2, one vec4 per
// output row. Components a curve does not have are 0. Row r belongs to the curve batch_layout
// names.
struct samples {
  std::vector<glm::vec4> position;
  std::vector<glm::vec4> derivative;  // empty unless eval_options::derivatives >= 1
  std::vector<glm::vec4> second;      // empty unless eval_options::derivatives >= 2
};

// Where an explicitly requested sample lies: segment j and u in [0, 1].
struct sample_parameter {
  std::uint32_t segment = 0;
  float u = 0;
};

// One block of consecutive rows; the derivative pointers are null unless requested.
// `parameters` is set for rows of curves sampled at explicit parameters ("at", arc length) and
// null for rows sampled S per segment, whose segment and u follow from the row (batch.hpp).
struct sample_columns {
  const glm::vec4* position = nullptr;
  const glm::vec4* derivative = nullptr;
  const glm::vec4* second = nullptr;
  const sample_parameter* parameters = nullptr;
};

// Arrays of a whole batch's rows that a back end may write into directly.
struct sample_destination {
  glm::vec4* position = nullptr;
  glm::vec4* derivative = nullptr;
  glm::vec4* second = nullptr;
};

// Receives results as they stream out of an evaluation, for jobs whose output does not fit in
// memory. consume() is called with consecutive row ranges in increasing order; the pointers
// are valid only during the call. Threads: destination() and consume() are called on the thread
// that called evaluate(), one call at a time.
class sample_sink {
 public:
  virtual ~sample_sink() = default;
  virtual void consume(std::uint64_t first_row, std::uint64_t count, const sample_columns& columns) = 0;
  // Where all `rows` rows may be written directly, saving a copy (the GPU imports the memory
  // where the device allows it); null pointers (the default) for none. consume() is still called,
  // then with pointers into these arrays.
  virtual sample_destination destination(std::uint64_t rows) {
    (void)rows;
    return {};
  }
};

// A sink that writes every row into a samples object, resized once to hold the whole batch.
class samples_sink final : public sample_sink {
 public:
  samples_sink(samples& out, std::uint64_t rows, int derivatives);
  void consume(std::uint64_t first_row, std::uint64_t count, const sample_columns& columns) override;
  sample_destination destination(std::uint64_t rows) override;

 private:
  samples& out_;
};

}  // namespace vkinterp
