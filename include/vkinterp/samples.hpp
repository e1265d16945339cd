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

// How a sink takes its rows. components 0 (the default): one glm::vec4 a row, through the vec4
// pointers of sample_columns and sample_destination. components 1-4: packed rows of that many
// floats, without padding (3-D positions in 12 bytes, a series' values in 4), through their
// `packed` pointers; every curve of the batch must have at most that many components (a curve
// with fewer has 0 in the rest). The GPU back end writes packed rows from its kernels on the
// storage-buffer output paths, and packs them on the host on the texel-buffer path and the CPU
// back end: each row is the first components of the vec4 row the same kernels give
// (docs/EMBEDDING.md, "Packed rows out").
struct row_format {
  std::uint32_t components = 0;
  std::uint64_t row_bytes() const { return components ? 4ull * components : 16; }
};

// One block of consecutive rows; the derivative pointers are null unless requested.
// `parameters` is set for rows of curves sampled at explicit parameters ("at", arc length) and
// null for rows sampled S per segment, whose segment and u follow from the row (batch.hpp).
struct sample_columns {
  const glm::vec4* position = nullptr;
  const glm::vec4* derivative = nullptr;
  const glm::vec4* second = nullptr;
  const sample_parameter* parameters = nullptr;
  // Packed rows (row_format::components > 0; then the vec4 pointers are null): position, d/du,
  // d2/du2, `components` floats a row.
  const float* packed[3] = {};
};

// Arrays of a whole batch's rows that a back end may write into directly.
struct sample_destination {
  glm::vec4* position = nullptr;
  glm::vec4* derivative = nullptr;
  glm::vec4* second = nullptr;
  // For a sink of packed rows: position, d/du, d2/du2, `components` floats a row.
  float* packed[3] = {};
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
  // The rows this sink takes; asked once per evaluation, before destination().
  virtual row_format format() const { return {}; }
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

// A sink that writes one column of every row (the position, or the derivative `nu`) as packed
// rows of `components` floats into `out`, which holds the whole batch's rows: in place where the
// back end writes the sink's array (the position), else copied from each block.
class column_sink final : public sample_sink {
 public:
  column_sink(float* out, int nu, std::uint32_t components) : out_(out), nu_(nu), components_(components) {}
  row_format format() const override { return {components_}; }
  sample_destination destination(std::uint64_t rows) override;
  void consume(std::uint64_t first_row, std::uint64_t count, const sample_columns& columns) override;

 private:
  float* out_;
  int nu_;
  std::uint32_t components_;
};

}  // namespace vkinterp
