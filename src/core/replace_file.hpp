#pragma once
// Files that appear complete or not at all: written beside their target and renamed onto it.
// The command line's outputs and the pipeline cache file both go through it.

#include <sys/types.h>

#include <cstdio>
#include <filesystem>
#include <string>

#include "vkinterp/error.hpp"

namespace vkinterp::detail {

// "cannot write {what} '{name}': {reason}", with the reason alone for a caller that words its
// own message (the pipeline cache's warnings).
class replace_error : public input_error {
 public:
  replace_error(const std::string& what, const std::string& name, std::string reason);
  const std::string& reason() const noexcept { return reason_; }

 private:
  std::string reason_;
};

// Writes to a temporary file beside `target` (".{name}.vkinterp-XXXXXX.tmp"), renamed onto it by
// commit(). Destroyed without commit (an error, an interruption), it removes the temporary: no
// half-written file is left, unless the process is killed outright (SIGKILL).
// A symbolic link is followed: the file it names is replaced and the link stays. The new file
// keeps the permissions of the one it replaces, or gets those a plain create would.
class replacement_file {
 public:
  // Throws replace_error, naming the path as `what` (messages say "cannot write {what} ..."),
  // when the file cannot be created there, or when what is there is a directory, not a regular
  // file (a link to /dev/null: renaming would replace the device), or a file that is not
  // writable (a read-only output is left as it is).
  explicit replacement_file(std::filesystem::path target, std::string what = "output");
  ~replacement_file();
  replacement_file(const replacement_file&) = delete;
  replacement_file& operator=(const replacement_file&) = delete;

  void write(const void* data, std::size_t bytes);
  void write(const std::string& text) { write(text.data(), text.size()); }
  // Flushes, syncs and closes the temporary; throws replace_error on a write error (disk
  // full...). Files that must appear together are all finished before any is committed.
  void finish();
  // Finishes and renames onto the target.
  void commit();
  // As the caller gave it, and the file renamed onto (what a link there names).
  const std::filesystem::path& target() const noexcept { return name_; }
  const std::filesystem::path& resolved() const noexcept { return target_; }

 private:
  [[noreturn]] void fail(std::string reason) const;

  std::string what_;
  std::filesystem::path name_;
  std::filesystem::path target_;
  std::filesystem::path temp_;
  mode_t mode_ = 0;  // an existing target's permissions, which the new file keeps (0: none)
  std::FILE* file_ = nullptr;
  bool committed_ = false;
};

}  // namespace vkinterp::detail
