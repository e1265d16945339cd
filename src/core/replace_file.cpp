#include "core/replace_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>
#include <random>

#include <fmt/format.h>

namespace vkinterp::detail {

namespace fs = std::filesystem;

namespace {

// Creates a new file ".{name}.vkinterp-XXXXXX.tmp" beside `target`, so that one left behind
// (the process killed by SIGKILL) says what it was for; the name is cut to fit the file system's
// 255 bytes. Its mode is 0666 less the umask, as a plain create gives: mkstemp's 0600 would need
// the umask, and reading it means setting it, which races with the host's other threads.
// Returns the descriptor, or -1 with errno.
int create_temporary(const fs::path& target, std::string& path) {
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  constexpr std::size_t name_max = 255, suffix = sizeof(".vkinterp-XXXXXX.tmp") - 1;
  const std::string base = "." + target.filename().string().substr(0, name_max - suffix - 1);
  static std::atomic<std::uint64_t> calls{0};
  std::seed_seq seed{std::random_device{}(), static_cast<unsigned>(::getpid()),
                     static_cast<unsigned>(calls.fetch_add(1))};
  std::mt19937 rng(seed);
  static constexpr char letters[] = "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789";
  std::uniform_int_distribution<int> pick(0, sizeof(letters) - 2);
  for (int attempt = 0; attempt < 100; ++attempt) {
    std::string name = base + ".vkinterp-";
    for (int k = 0; k < 6; ++k) name += letters[pick(rng)];
    path = (dir / (name + ".tmp")).string();
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0 || errno != EEXIST) return fd;
  }
  return -1;  // errno is EEXIST
}

}  // namespace

replace_error::replace_error(const std::string& what, const std::string& name, std::string reason)
    : input_error(fmt::format("cannot write {} '{}': {}", what, name, reason)), reason_(std::move(reason)) {}

void replacement_file::fail(std::string reason) const {
  throw replace_error(what_, name_.string(), std::move(reason));
}

replacement_file::replacement_file(fs::path target, std::string what)
    : what_(std::move(what)), name_(target), target_(std::move(target)) {
  std::error_code ec;
  if (fs::is_directory(target_, ec)) fail("it is a directory");
  if (fs::symlink_status(target_, ec).type() == fs::file_type::symlink) {
    target_ = fs::weakly_canonical(target_, ec);
    if (ec) fail(ec.message());
  }
  struct stat existing {};
  if (::stat(target_.c_str(), &existing) == 0) {
    // Renaming onto a device (a link to /dev/null) or a pipe would replace it, not write to it.
    if (!S_ISREG(existing.st_mode)) fail("it is not a regular file");
    if (::access(target_.c_str(), W_OK) != 0) fail(std::strerror(errno));
    mode_ = existing.st_mode & 07777;
  }
  std::string temp;
  const int fd = create_temporary(target_, temp);
  if (fd < 0) fail(std::strerror(errno));
  temp_ = temp;
  file_ = ::fdopen(fd, "wb");
  if (!file_) {
    const int err = errno;
    ::close(fd);
    fs::remove(temp_, ec);
    fail(std::strerror(err));
  }
  std::setvbuf(file_, nullptr, _IOFBF, 1 << 20);
}

replacement_file::~replacement_file() {
  if (file_) std::fclose(file_);
  if (!committed_ && !temp_.empty()) {
    std::error_code ec;
    fs::remove(temp_, ec);
  }
}

void replacement_file::write(const void* data, std::size_t bytes) {
  if (bytes && std::fwrite(data, 1, bytes, file_) != bytes) fail(std::strerror(errno));
}

void replacement_file::finish() {
  if (!file_) return;
  const bool ok = std::fflush(file_) == 0 && ::fsync(::fileno(file_)) == 0;
  const int err = errno;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!ok || !closed) fail(std::strerror(err));
}

void replacement_file::commit() {
  finish();
  if (mode_) ::chmod(temp_.c_str(), mode_);  // the permissions of the file it replaces
  std::error_code ec;
  fs::rename(temp_, target_, ec);
  if (ec) fail(ec.message());
  committed_ = true;
}

}  // namespace vkinterp::detail
