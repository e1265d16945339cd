#pragma once
// Running the vkinterp tool as a user does, in a fresh directory per test.

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace vkinterp::test {

namespace fs = std::filesystem;

struct result {
  int status = -1;
  std::string output;  // stdout and stderr
};

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    // Unique per suite, test and process: ctest runs tests of the same name in parallel.
    const ::testing::TestInfo* test = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(test->test_suite_name()) + "." + test->name();
    std::replace(name.begin(), name.end(), '/', '_');
    dir_ = fs::temp_directory_path() / ("vkinterp_cli_" + name + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  result run(const std::string& args) { return run_under("true", args); }
  // The same after shell command `prefix` (a ulimit, say) in the same shell.
  result run_under(const std::string& prefix, const std::string& args) {
    const std::string cmd = "cd '" + dir_.string() + "' && " + prefix + " && '" VKINTERP_CLI "' " + args + " 2>&1";
    result r;
    FILE* p = ::popen(cmd.c_str(), "r");
    if (!p) return r;
    char buf[4096];
    std::size_t n;
    while ((n = std::fread(buf, 1, sizeof(buf), p)) > 0) r.output.append(buf, n);
    const int status = ::pclose(p);
    r.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
  }
  void write(const std::string& name, const std::string& text) { std::ofstream(dir_ / name, std::ios::binary) << text; }
  std::string read(const std::string& name) {
    std::ifstream in(dir_ / name, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
  }
  // Starts the tool with `args` in the test's directory, waits until `ready()` holds (or
  // `seconds` pass), sends `signal`, and returns the exit status (128 + n when the signal itself
  // ended it before the tool's handler was in place), or -1 when it had finished already.
  // `prefix`, a shell command (a ulimit), runs first in the same shell.
  template <class Ready>
  int run_and_signal(const std::string& args, int signal, Ready ready, double seconds,
                     const std::string& prefix = "true") {
    const std::string cmd =
        "cd '" + dir_.string() + "' && " + prefix + " && exec '" VKINTERP_CLI "' " + args + " >/dev/null 2>&1";
    const pid_t pid = ::fork();
    if (pid == 0) {
      ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
    const auto start = std::chrono::steady_clock::now();
    int status = 0;
    while (std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() < seconds && !ready()) {
      if (::waitpid(pid, &status, WNOHANG) == pid) return -1;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    ::kill(pid, signal);
    ::waitpid(pid, &status, 0);
    if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  }
  // Whether a temporary output file (.{name}.vkinterp-XXXXXX.tmp) exists: the tool is writing.
  bool writing() const { return !temporary().empty(); }
  std::string temporary() const {
    for (const auto& e : fs::directory_iterator(dir_)) {
      const std::string name = e.path().filename().string();
      if (name.find(".vkinterp-") != std::string::npos && name.ends_with(".tmp")) return name;
    }
    return {};
  }

  // Nothing but the inputs the test wrote: no output, no temporary.
  void expect_only(std::initializer_list<std::string> names) {
    std::vector<std::string> found;
    for (const auto& e : fs::directory_iterator(dir_)) found.push_back(e.path().filename().string());
    std::sort(found.begin(), found.end());
    std::vector<std::string> expected(names);
    std::sort(expected.begin(), expected.end());
    EXPECT_EQ(found, expected);
  }
  fs::path dir_;
};

}  // namespace vkinterp::test
