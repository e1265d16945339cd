#pragma once
// Output files, and the row writers of `vkinterp eval`.

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include "core/replace_file.hpp"
#include "vkinterp/batch.hpp"
#include "vkinterp/samples.hpp"

namespace vkinterp::cli {

// Outputs appear complete or not at all (core/replace_file.hpp).
using detail::replacement_file;

enum class table_format { csv, npy };

// Picks the format from the file extension; throws input_error naming --out otherwise.
table_format format_for(const std::filesystem::path& out);

// Throws input_error when `b` cannot be written as `format` (a .npy needs one component count,
// and curve and segment indices exactly representable in float32).
void check_writable(const batch& b, table_format format);

// Where a table's bytes go: a replacement file, or standard output. Throws input_error when a
// write fails.
using byte_writer = std::function<void(const void* data, std::size_t bytes)>;

// Streams evaluation rows to `out` as CSV or .npy: columns curve, segment, u, the components,
// then with derivatives their d/du and d2/du2 (docs/JOB_FORMAT.md).
std::unique_ptr<sample_sink> make_table_writer(const batch& b, table_format format, int derivatives, byte_writer out);

// The rows per curve of `b` when every curve has the same number of rows and components, for a
// dense (curves, rows, components) array; otherwise throws input_error naming the first curve
// that differs from curve 0.
std::uint64_t dense_rows(const batch& b);

// Streams evaluation rows as dense .npy arrays of shape (curves, rows, components): positions to
// `out[0]`, d/du to `out[1]` and d2/du2 to `out[2]` where `derivatives` asks (docs/JOB_FORMAT.md),
// in float32, or with `float16` in IEEE half precision rounded to nearest (a value beyond
// 65504 throws input_error naming the curve, the row and the array).
std::unique_ptr<sample_sink> make_dense_writer(const batch& b, int derivatives, std::vector<byte_writer> out,
                                               bool float16 = false);

// Reports the rows done on one line of `out` (a terminal; null: nothing), at most five times a
// second: the fraction, the count, the rate and the time left. finish() replaces it with the
// final line (100%, the rate over the whole job) and a newline, so that what is printed next
// starts a line of its own; destroyed without finish() (an error), it clears the line.
class progress_sink final : public sample_sink {
 public:
  progress_sink(sample_sink& inner, std::uint64_t total, const char* label, std::FILE* out);
  ~progress_sink() override;
  void consume(std::uint64_t first_row, std::uint64_t count, const sample_columns& columns) override;
  sample_destination destination(std::uint64_t rows) override { return inner_.destination(rows); }
  row_format format() const override { return inner_.format(); }
  void finish();

 private:
  void show(std::uint64_t done, bool final);

  sample_sink& inner_;
  std::uint64_t total_;
  const char* label_;
  std::FILE* out_;
  bool shown_ = false;
  std::uint64_t done_ = 0;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace vkinterp::cli
