#pragma once
// Output files that appear complete or not at all, and the row writers of `vkinterp eval`.

#include <sys/types.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "vkinterp/batch.hpp"
#include "vkinterp/samples.hpp"

namespace vkinterp::cli {

// Writes to a temporary file beside `target`, renamed onto it by commit(). Destroyed without
// commit (an error, an interruption), it removes the temporary: no half-written output is left.
class atomic_file {
 public:
  // Throws input_error naming the path when the file cannot be created there, or when an existing
  // file there is not writable (a read-only output is left as it is). A symbolic link is followed:
  // the file it names is replaced and the link stays.
  explicit atomic_file(std::filesystem::path target);
  ~atomic_file();
  atomic_file(const atomic_file&) = delete;
  atomic_file& operator=(const atomic_file&) = delete;

  void write(const void* data, std::size_t bytes);
  void write(const std::string& text) { write(text.data(), text.size()); }
  // Flushes and closes the temporary; throws input_error on a write error (disk full...).
  // Files that must appear together are all finished before any is committed.
  void finish();
  // Finishes and renames onto the target.
  void commit();
  const std::filesystem::path& target() const noexcept { return name_; }

 private:
  std::filesystem::path name_;    // as the user gave it, for messages
  std::filesystem::path target_;  // the file renamed onto: name_, or what a link there names
  std::filesystem::path temp_;
  mode_t mode_ = 0;  // an existing target's permissions, which the new file keeps (0: none)
  std::FILE* file_ = nullptr;
  bool committed_ = false;
};

enum class table_format { csv, npy };

// Picks the format from the file extension; throws input_error naming --out otherwise.
table_format format_for(const std::filesystem::path& out);

// Throws input_error when `b` cannot be written as `format` (a .npy needs one component count,
// and curve and segment indices exactly representable in float32).
void check_writable(const batch& b, table_format format);

// Streams evaluation rows into `file` as CSV or .npy: columns curve, segment, u, the
// components, then with derivatives their d/du and d2/du2 (docs/JOB_FORMAT.md).
std::unique_ptr<sample_sink> make_table_writer(const batch& b, table_format format, int derivatives, atomic_file& file);

// Reports the fraction of rows done on stderr, at most a few times a second, when enabled.
class progress_sink final : public sample_sink {
 public:
  progress_sink(sample_sink& inner, std::uint64_t total, const char* label, bool enabled);
  ~progress_sink() override;
  void consume(std::uint64_t first_row, std::uint64_t count, const sample_columns& columns) override;

 private:
  sample_sink& inner_;
  std::uint64_t total_;
  const char* label_;
  bool enabled_;
  bool shown_ = false;
  std::chrono::steady_clock::time_point last_;
};

}  // namespace vkinterp::cli
