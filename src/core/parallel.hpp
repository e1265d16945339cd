#pragma once
// Work split over the host's threads.

#include <algorithm>
#include <cstdint>
#include <exception>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

namespace vkinterp::detail {

// Calls part(begin, end) on [0, count) cut into at most `threads` consecutive ranges, one a
// thread, this thread taking the first (and any range no thread could be had for). When parts
// throw, the exception of the first range that threw is rethrown once all have ended.
template <class Part>
void parallel_ranges(std::uint64_t count, std::uint64_t threads, Part&& part) {
  threads = std::clamp<std::uint64_t>(threads, 1, std::max<std::uint64_t>(count, 1));
  const std::uint64_t step = (count + threads - 1) / threads;
  std::exception_ptr failure;
  std::uint64_t failed_at = count;
  std::mutex failure_mutex;
  const auto run = [&](std::uint64_t begin, std::uint64_t end) {
    try {
      part(begin, end);
    } catch (...) {
      const std::lock_guard lock(failure_mutex);
      if (begin < failed_at) failure = std::current_exception(), failed_at = begin;
    }
  };
  std::vector<std::thread> pool;
  for (std::uint64_t at = step; at < count; at += step) {
    const std::uint64_t end = std::min(count, at + step);
    try {
      pool.emplace_back(run, at, end);
    } catch (const std::system_error&) {
      run(at, end);  // no thread to be had: this one does it
    }
  }
  run(0, std::min(count, step));
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace vkinterp::detail
