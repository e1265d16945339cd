// The progress line of `vkinterp eval`, written to a memory stream instead of a terminal.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "cli/output.hpp"

namespace vkinterp::test {
namespace {

struct counting_sink final : sample_sink {
  void consume(std::uint64_t, std::uint64_t count, const sample_columns&) override { rows += count; }
  std::uint64_t rows = 0;
};

struct memory_stream {
  memory_stream() : file(open_memstream(&data, &size)) {}
  ~memory_stream() {
    if (file) std::fclose(file);
    std::free(data);
  }
  std::string text() {
    std::fflush(file);
    return std::string(data, size);
  }
  char* data = nullptr;
  std::size_t size = 0;
  std::FILE* file;
};

// A line while the rows come, with the rate and the time left; then the last line at 100% and a
// newline, so that the summary printed next starts a line of its own.
TEST(Progress, ShowsRateAndTimeLeftAndEndsAtAHundredPercentOnItsOwnLine) {
  memory_stream out;
  ASSERT_NE(out.file, nullptr);
  counting_sink rows;
  {
    cli::progress_sink progress(rows, 100, "eval", out.file);
    progress.consume(0, 10, {});
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
    progress.consume(10, 40, {});
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
    progress.consume(50, 50, {});
    progress.finish();
  }
  EXPECT_EQ(rows.rows, 100u);
  const std::string text = out.text();
  EXPECT_NE(text.find("eval:  50.0% (50 of 100 samples, "), std::string::npos) << text;
  EXPECT_NE(text.find(" s left)"), std::string::npos) << text;
  const std::size_t last = text.rfind("\r\033[K");
  ASSERT_NE(last, std::string::npos) << text;
  const std::string final_line = text.substr(last + 4);
  EXPECT_EQ(final_line.rfind("eval: 100.0% (100 of 100 samples, ", 0), 0u) << final_line;
  EXPECT_EQ(final_line.back(), '\n') << final_line;
  EXPECT_EQ(final_line.find("left"), std::string::npos) << final_line;
}

// Nothing at all for a job done before the first line is due, and no stream: nothing either way.
TEST(Progress, AQuickJobPrintsNothing) {
  memory_stream out;
  counting_sink rows;
  {
    cli::progress_sink progress(rows, 10, "eval", out.file);
    progress.consume(0, 10, {});
    progress.finish();
  }
  EXPECT_EQ(out.text(), "");
  cli::progress_sink silent(rows, 10, "eval", nullptr);
  silent.consume(0, 10, {});
  silent.finish();
  EXPECT_EQ(rows.rows, 20u);
}

// An evaluation that fails leaves no progress on the line the error message will take.
TEST(Progress, DestroyedWithoutFinishItClearsTheLine) {
  memory_stream out;
  counting_sink rows;
  {
    cli::progress_sink progress(rows, 100, "eval", out.file);
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
    progress.consume(0, 10, {});
  }
  const std::string text = out.text();
  ASSERT_GE(text.size(), 4u);
  EXPECT_EQ(text.substr(text.size() - 4), "\r\033[K") << text;
}

}  // namespace
}  // namespace vkinterp::test
