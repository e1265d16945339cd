// The vkinterp tool as a user runs it: exit statuses, messages, and no output left behind on
// failure.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <fmt/format.h>

#include "support/cli_fixture.hpp"
#include "support/reference.hpp"
#include "support/sanitizers.hpp"
#include "vkinterp/batch.hpp"
#include "vkinterp/job_file.hpp"
#include "vkinterp/npy.hpp"
#include "vkinterp/version.hpp"

namespace vkinterp::test {
namespace {

namespace fs = std::filesystem;

constexpr const char* two_curves = R"({"curves": [
  {"type": "cardinal", "tension": 0.5, "samples_per_segment": 4,
   "points": [[0, 0, 0], [1, 2, 0], [3, 3, 1], [4, 0, 2]]},
  {"type": "hermite", "samples_per_segment": 2, "points": [[0, 1], [2, 3]], "tangents": [[1, 0], [0, -1]]}]})";

std::vector<std::vector<std::string>> parse_csv(const std::string& text) {
  std::vector<std::vector<std::string>> rows;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    std::vector<std::string> fields;
    std::string field;
    std::istringstream l(line);
    while (std::getline(l, field, ',')) fields.push_back(field);
    if (!line.empty() && line.back() == ',') fields.push_back("");
    rows.push_back(fields);
  }
  return rows;
}

TEST_F(Cli, EvalWritesTheRowsOfEveryCurveAsCsv) {
  write("job.json", two_curves);
  const result r = run("eval --job job.json --out out.csv --derivatives 1");
  ASSERT_EQ(r.status, 0) << r.output;
  const auto rows = parse_csv(read("out.csv"));
  ASSERT_EQ(rows.size(), 1u + 13 + 3);  // header, 3 * 4 + 1 rows, 1 * 2 + 1 rows
  EXPECT_EQ(rows[0], (std::vector<std::string>{"curve", "segment", "u", "x", "y", "z", "dx", "dy", "dz"}));
  const auto reference = reference_rows(parse_job(two_curves, ".")->curves);
  ASSERT_EQ(reference.size(), rows.size() - 1);
  for (std::size_t i = 0; i < reference.size(); ++i) {
    const auto& f = rows[i + 1];
    const auto& ref = reference[i];
    ASSERT_EQ(f.size(), 9u) << "row " << i;
    EXPECT_EQ(std::stoul(f[0]), ref.curve);
    EXPECT_EQ(std::stoul(f[1]), ref.segment);
    EXPECT_FLOAT_EQ(std::stof(f[2]), static_cast<float>(ref.u));
    const std::uint32_t comps = ref.curve == 0 ? 3 : 2;
    for (std::uint32_t k = 0; k < 3; ++k) {
      if (k >= comps) {
        EXPECT_EQ(f[3 + k], "") << "row " << i;
        EXPECT_EQ(f[6 + k], "") << "row " << i;
        continue;
      }
      EXPECT_NEAR(std::stod(f[3 + k]), ref.position[k], 1e-5) << "row " << i;
      EXPECT_NEAR(std::stod(f[6 + k]), ref.derivative[k], 1e-5) << "row " << i;
    }
  }
  EXPECT_NE(r.output.find("16 samples of 2 curves"), std::string::npos) << r.output;
}

TEST_F(Cli, NpyOutputOnTheCpuAndTheGpuAgree) {
  write("job.json", R"({"curves": [{"points": [[0, 0], [1, 2], [3, 3], [4, 0]], "samples_per_segment": 5},
                                   {"points": [[1, 1], [2, 2]], "end": "duplicate"}]})");
  ASSERT_EQ(run("eval --job job.json --out cpu.npy --device cpu --derivatives 1 -q").status, 0);
  const result g = run("eval --job job.json --out gpu.npy --device gpu --derivatives 1 -q");
  ASSERT_EQ(g.status, 0) << g.output;
  EXPECT_EQ(g.output, "");  // --quiet
  const npy_matrix c = read_npy(dir_ / "cpu.npy"), d = read_npy(dir_ / "gpu.npy");
  EXPECT_EQ(c.rows, 16u + 17u);
  EXPECT_EQ(c.columns, 3u + 2 + 2);
  ASSERT_EQ(c.values.size(), d.values.size());
  for (std::size_t i = 0; i < c.values.size(); ++i) EXPECT_NEAR(c.values[i], d.values[i], 4e-6) << i;
}

struct bad_run {
  const char* job;  // written to job.json when not null
  const char* args;
  int status;
  const char* message;
};

class CliErrors : public Cli, public ::testing::WithParamInterface<bad_run> {};

TEST_P(CliErrors, FailCleanly) {
  const bad_run& c = GetParam();
  if (c.job) write("job.json", c.job);
  write("file", "not a directory");
  const result r = run(c.args);
  EXPECT_EQ(r.status, c.status) << r.output;
  EXPECT_NE(r.output.find(c.message), std::string::npos) << r.output;
  if (c.job) {
    expect_only({"job.json", "file"});
  } else {
    expect_only({"file"});
  }
}

constexpr const char* good = R"({"curves": [{"points": [[0, 0], [1, 1]]}]})";

INSTANTIATE_TEST_SUITE_P(
    Catalogue, CliErrors,
    ::testing::Values(
        bad_run{"{\"curves\": [", "eval --job job.json --out out.csv", 1,
                "job.json: malformed JSON: parse error at line 1"},
        bad_run{R"({"curves": [{"points": [[0, 0], [1]]}]})", "eval --job job.json --out out.csv", 1,
                "job.json: curve 0: point 1: has 1 component, earlier ones have 2"},
        bad_run{good, "eval --job job.json --out out.txt", 1,
                "--out 'out.txt': unknown extension '.txt' (use .csv or .npy)"},
        bad_run{R"({"curves": [{"points": [[0, 0], [1, 1]]}, {"points": [[0], [1]]}]})",
                "eval --job job.json --out out.npy", 1,
                "curve 1 has 1 component, curve 0 has 2: a .npy output needs one component count"},
        bad_run{good, "eval --job job.json --out /nonexistent-dir/out.csv", 1,
                "cannot write output '/nonexistent-dir/out.csv': No such file or directory"},
        bad_run{good, "eval --job job.json --out file/out.csv", 1,
                "cannot write output 'file/out.csv': Not a directory"},
        bad_run{nullptr, "eval --job missing.json --out out.csv", 1, "cannot read job file 'missing.json'"},
        bad_run{good, "eval --job job.json --out out.csv --derivatives 3", 2, "--derivatives"},
        bad_run{good, "eval --job job.json", 2, "--out is required"},
        bad_run{good, "eval --job job.json --out out.csv --device gpu:99", 1, "device 99 does not exist"},
        bad_run{good, "eval --job job.json --out out.csv --device tpu", 2,
                "--device 'tpu' is not one of auto, cpu, gpu, gpu:N"},
        bad_run{good, "eval --job job.json --out out.csv --memory-budget -1", 2, "--memory-budget"},
        bad_run{good, "eval --job job.json --out out.csv --max-chunk-segments 99999999999999999999", 2,
                "--max-chunk-segments"},
        bad_run{nullptr, "frobnicate", 2,
                "unknown command 'frobnicate' (expected one of devices, eval, surface, frames, sweep, demo, plot"},
        bad_run{good, "replan --job job.json --at 1.5 --points [[2,2]] --out new.json", 1,
                "--at 1.5 is beyond curve 0, whose parameter runs over [0, 1]"},
        bad_run{good, "replan --job job.json --at 0.5 --points [] --out new.json", 1, "--points: no points"},
        bad_run{good, "replan --job job.json --at 0.5 --points [[1,2,3]] --out new.json", 1,
                "--points: points have 3 components, the curve has 2"},
        bad_run{good, "replan --job job.json --curve 3 --at 0.5 --points [[1,2]] --out new.json", 1,
                "--curve 3: the job has 1 curve"},
        bad_run{nullptr, "plot-basis --type natural --out b.svg", 1,
                "--type natural: its curve is not a fixed blend of four points"},
        bad_run{nullptr, "plot-basis --type matrix --out b.svg", 1, "--type matrix needs --matrix"},
        bad_run{nullptr, "plot-basis --type spline --out b.svg", 1, "--type 'spline' is not a family"}));

TEST_F(Cli, AnExistingOutputSurvivesAFailedRun) {
  write("out.csv", "precious");
  write("job.json", R"({"curves": [{"points": [[0, 0], [1]]}]})");
  EXPECT_EQ(run("eval --job job.json --out out.csv").status, 1);
  EXPECT_EQ(read("out.csv"), "precious");
}

// Replacing an output keeps what the user set on it: its permissions, and a link stays a link
// to the file it names, which receives the rows.
TEST_F(Cli, ReplacingAnOutputKeepsItsPermissionsAndLinks) {
  write("job.json", R"({"curves": [{"points": [[0, 0], [1, 1], [2, 0]], "samples_per_segment": 4}]})");
  write("out.csv", "old");
  fs::permissions(dir_ / "out.csv", fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  ASSERT_EQ(run("--device cpu eval --job job.json --out out.csv").status, 0);
  EXPECT_NE(read("out.csv").find("curve,"), std::string::npos) << read("out.csv");
  EXPECT_EQ(fs::status(dir_ / "out.csv").permissions() & fs::perms::all,
            fs::perms::owner_read | fs::perms::owner_write | fs::perms::group_read);
  // A new output gets what a plain create gives: 0666 less the umask.
  const mode_t mask = ::umask(0);  // the test's one thread reads the umask
  ::umask(mask);
  ASSERT_EQ(run("--device cpu eval --job job.json --out new.csv").status, 0);
  EXPECT_EQ(static_cast<mode_t>(fs::status(dir_ / "new.csv").permissions() & fs::perms::all), 0666 & ~mask);

  fs::create_directories(dir_ / "results");
  write("results/rows.csv", "old");
  fs::create_symlink("results/rows.csv", dir_ / "link.csv");
  ASSERT_EQ(run("--device cpu eval --job job.json --out link.csv").status, 0);
  EXPECT_TRUE(fs::is_symlink(dir_ / "link.csv"));
  EXPECT_EQ(read("results/rows.csv"), read("out.csv"));

  // A link to a device is refused: renaming onto it would replace the device.
  fs::create_symlink("/dev/null", dir_ / "null.csv");
  const result to_device = run("--device cpu eval --job job.json --out null.csv");
  EXPECT_EQ(to_device.status, 1) << to_device.output;
  EXPECT_NE(to_device.output.find("cannot write output 'null.csv': it is not a regular file"), std::string::npos)
      << to_device.output;
  EXPECT_TRUE(fs::is_character_file("/dev/null"));
}

// An error is one line of valid UTF-8 whatever the user typed: a newline or a byte that is not
// UTF-8 in a value is written as an escape.
TEST_F(Cli, AnErrorIsOneLineWhateverTheInput) {
  const result newline = run("--device cpu gradient --stops '0:#000,1:#ffg\n' --size 4x4 --out g.png");
  EXPECT_EQ(newline.status, 1) << newline.output;
  EXPECT_EQ(newline.output, "vkinterp: error: stop 1: colour '#ffg\\n' has a bad hex digit\n");
  const result bytes = run("--device cpu gradient --stops '0:#000,1:\xff\xc3\xa9' --size 4x4 --out g.png");
  EXPECT_EQ(bytes.status, 1) << bytes.output;
  EXPECT_NE(bytes.output.find("colour '\\xff\xc3\xa9' is not"), std::string::npos) << bytes.output;
  EXPECT_EQ(std::count(bytes.output.begin(), bytes.output.end(), '\n'), 1) << bytes.output;
  expect_only({});
}

// A device chosen by the environment is named by it in the error.
TEST_F(Cli, ADeviceThatDoesNotExistIsNamedByWhereItWasChosen) {
  write("job.json", R"({"curves": [{"points": [[0, 0], [1, 1]]}]})");
  ::setenv("VKINTERP_DEVICE", "gpu:4000", 1);
  const result from_env = run("eval --job job.json --out out.csv");
  ::unsetenv("VKINTERP_DEVICE");
  EXPECT_EQ(from_env.status, 1) << from_env.output;
  EXPECT_NE(from_env.output.find("VKINTERP_DEVICE=gpu:4000: device 4000 does not exist"), std::string::npos)
      << from_env.output;
  const result from_option = run("--device gpu:4000 eval --job job.json --out out.csv");
  EXPECT_EQ(from_option.status, 1) << from_option.output;
  EXPECT_NE(from_option.output.find("error: device 4000 does not exist"), std::string::npos) << from_option.output;
  expect_only({"job.json"});
}

TEST_F(Cli, AWriteThatFailsMidwayLeavesNothingBehind) {
  // A 4 KiB file-size limit makes the writes fail after the output has been started (the tool
  // ignores the SIGXFSZ that would otherwise end it there).
  write("out.csv", "precious");
  write("job.json", R"({"curves": [{"points": [[0, 0], [1, 1], [2, 0]], "samples_per_segment": 5000}]})");
  const std::string cmd =
      "cd '" + dir_.string() + "' && sh -c \"ulimit -f 4; '" VKINTERP_CLI "' eval --job job.json --out out.csv\" 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  ASSERT_TRUE(p);
  std::string output;
  char buf[512];
  std::size_t n;
  while ((n = std::fread(buf, 1, sizeof(buf), p)) > 0) output.append(buf, n);
  const int status = ::pclose(p);
  ASSERT_TRUE(WIFEXITED(status)) << "ended by a signal: " << output;
  EXPECT_EQ(WEXITSTATUS(status), 1) << output;
  EXPECT_NE(output.find("cannot write output 'out.csv'"), std::string::npos) << output;
  EXPECT_EQ(read("out.csv"), "precious");
  expect_only({"job.json", "out.csv"});
}

TEST_F(Cli, AJobKilledWhileItWritesLeavesTheOldOutputAndNoTemporary) {
  // 40 million rows of CSV: seconds of writing, interrupted once the temporary exists.
  std::string points = "[0, 0]";
  for (int i = 1; i <= 640; ++i) points += ", [" + std::to_string(i) + ", " + std::to_string(i % 3) + "]";
  write("job.json", R"({"curves": [{"samples_per_segment": 65536, "points": [)" + points + "]}]}");
  for (int signal : {SIGINT, SIGTERM, SIGHUP, SIGPIPE, SIGALRM, SIGUSR1, SIGUSR2}) {
    write("out.csv", "precious");
    std::string temporary;
    const int status = run_and_signal(
        "eval --job job.json --out out.csv", signal,
        [&] {
          temporary = this->temporary();
          return !temporary.empty();
        },
        20);
    EXPECT_EQ(status, 130) << "signal " << signal;
    // Named after its target, so that one left by SIGKILL says what it was.
    EXPECT_TRUE(temporary.starts_with(".out.csv.vkinterp-")) << temporary;
    EXPECT_EQ(read("out.csv"), "precious") << "signal " << signal;
    expect_only({"job.json", "out.csv"});
  }
}

// --confine-inputs keeps a job from reading files outside its folder.
TEST_F(Cli, ConfinedInputsRefuseAFileOutsideTheJobsFolder) {
  write("job.json", R"({"curves": [{"points_npy": "/dev/null"}]})");
  const result r = run("--device cpu --confine-inputs eval --job job.json --out out.csv");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("job.json: curve 0: \"points_npy\": '/dev/null' is outside the job's folder"),
            std::string::npos)
      << r.output;
  expect_only({"job.json"});
}

TEST_F(Cli, AnOutputNameNearTheFileSystemLimitWorks) {
  write("job.json", R"({"curves": [{"points": [[0, 0], [1, 1]]}]})");
  for (const std::size_t length : {234u, 235u, 251u}) {  // the temporary's name is cut from 235 on
    const std::string name = std::string(length, 'o') + ".csv";
    EXPECT_EQ(run("eval --job job.json -q --out " + name).status, 0) << length;
    EXPECT_FALSE(read(name).empty()) << length;
  }
}

// "help CMD" is "CMD --help"; --version names what a bug report needs: the version, the Vulkan
// loader's, and the default device with its driver.
TEST_F(Cli, HelpForACommandAndAVersionForABugReport) {
  const result help = run("help eval");
  EXPECT_EQ(help.status, 0) << help.output;
  EXPECT_NE(help.output.find("eval [OPTIONS]"), std::string::npos) << help.output;
  EXPECT_NE(help.output.find("--job"), std::string::npos) << help.output;
  EXPECT_EQ(run("help").status, 0);
  const result unknown = run("help nope");
  EXPECT_EQ(unknown.status, 2) << unknown.output;
  EXPECT_NE(unknown.output.find("unknown command 'nope'"), std::string::npos) << unknown.output;
  const result version = run("--version");
  EXPECT_EQ(version.status, 0) << version.output;
  EXPECT_EQ(version.output.rfind(std::string("vkinterp ") + vkinterp::version_string + "\n", 0), 0u) << version.output;
  EXPECT_NE(version.output.find("\nVulkan loader: 1."), std::string::npos) << version.output;
  EXPECT_NE(version.output.find("\ndefault device: "), std::string::npos) << version.output;
}

// Every command's --help ends with an example, and each example runs as printed (from the
// source tree's examples) and succeeds.
TEST_F(Cli, EveryCommandsHelpHasAnExampleThatWorks) {
  for (const char* command : {"devices", "eval", "surface", "frames", "sweep", "demo", "plot", "plot-basis", "replan",
                              "length", "gradient", "upscale", "compare", "analyze"}) {
    const result help = run(std::string(command) + " --help");
    ASSERT_EQ(help.status, 0) << command;
    const std::size_t at = help.output.find("Example:\n  vkinterp ");
    ASSERT_NE(at, std::string::npos) << command << ": " << help.output;
    std::string example = help.output.substr(at + 20);
    example = example.substr(0, example.find('\n'));
    for (std::size_t p = example.find("examples/"); p != std::string::npos; p = example.find("examples/", p + 1)) {
      example.insert(p, std::string(VKINTERP_SOURCE_DIR) + "/");
      p += std::string(VKINTERP_SOURCE_DIR).size() + 1;
    }
    EXPECT_EQ(help.output.find("UINT:"), std::string::npos) << command;  // no validator text
    EXPECT_EQ(help.output.find("NONNEGATIVE"), std::string::npos) << command;
    const result r = run("-q " + example);
    EXPECT_EQ(r.status, 0) << command << ": vkinterp " << example << "\n" << r.output;
  }
}

// "--job -" reads the job from standard input and "--out -" writes the table to standard output,
// in the format --format names: the bytes a file output gets. Without --format, or with one the
// file's extension contradicts, it is a usage error.
TEST_F(Cli, StandardInputAndOutputLikeAUnixTool) {
  write("job.json", R"({"curves": [{"points": [[0, 0], [1, 1], [2, 0]], "samples_per_segment": 4}]})");
  for (const std::string format : {"csv", "npy"}) {
    ASSERT_EQ(run("-q --device cpu eval --job job.json --derivatives 1 --out file." + format).status, 0);
    const result piped = run("-q --device cpu eval --job - --derivatives 1 --out - --format " + format +
                             " < job.json > piped." + format);
    ASSERT_EQ(piped.status, 0) << piped.output;
    EXPECT_EQ(read("piped." + format), read("file." + format)) << format;
  }
  const result no_format = run("eval --job job.json --out -");
  EXPECT_EQ(no_format.status, 2) << no_format.output;
  EXPECT_NE(no_format.output.find("--out -: give --format csv or npy for standard output"), std::string::npos)
      << no_format.output;
  const result mismatch = run("eval --job job.json --out x.csv --format npy");
  EXPECT_EQ(mismatch.status, 2) << mismatch.output;
  EXPECT_NE(mismatch.output.find("--format npy does not match --out 'x.csv'"), std::string::npos) << mismatch.output;
  const result bad = run("eval --job - --out y.csv < /dev/null");
  EXPECT_EQ(bad.status, 1) << bad.output;
  EXPECT_NE(bad.output.find("vkinterp: error: standard input: malformed JSON"), std::string::npos) << bad.output;
}

TEST_F(Cli, DevicesListsTheDefaultDevice) {
  const result r = run("devices");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("(default)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("maxStorageBufferRange"), std::string::npos);
  const result j = run("devices --json");
  ASSERT_EQ(j.status, 0);
  EXPECT_NE(j.output.find("\"max_texel_buffer_elements\""), std::string::npos);
}

TEST_F(Cli, TheDemoChecksTheGpuAndDrawsAPicture) {
  const result r = run("--validation demo --segments 20000 --out demo.svg");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("bit-identical"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(": ok"), std::string::npos) << r.output;
  EXPECT_EQ(read("demo.svg").rfind("<svg", 0), 0u);
}

TEST_F(Cli, PlotsJobsAndBases) {
  write("job.json", R"({"curves": [{"parameterization": "centripetal", "points": [[0, 0], [1, 3], [1.3, 3.1], [4, 0]]},
                                   {"type": "monotone", "points": [1, 3, 2, 5]}]})");
  ASSERT_EQ(run("plot --job job.json --out curves.svg -q").status, 0);
  EXPECT_EQ(read("curves.svg").rfind("<svg", 0), 0u);
  EXPECT_NE(read("curves.svg").find("centripetal"), std::string::npos);
  for (const char* family : {"linear", "cardinal", "hermite", "bspline", "kochanek-bartels"}) {
    const result r = run(std::string("plot-basis --type ") + family + " --out basis.svg -q");
    ASSERT_EQ(r.status, 0) << family << ": " << r.output;
    EXPECT_NE(read("basis.svg").find("polyline"), std::string::npos);
  }
  ASSERT_EQ(
      run("plot-basis --type matrix --matrix [[0,0,0,0],[0,0,0,0],[0,-1,1,0],[0,1,0,0]] --out basis.svg -q").status, 0);
}

// --dense writes (curves, rows, components) arrays, the derivatives beside them, with the
// values of the table; curves of different row counts, a CSV, or several arrays to standard
// output are refused, and nothing is written.
TEST_F(Cli, EvalWritesDenseArraysOfABatch) {
  std::vector<float> values(2 * 4 * 2);
  for (std::size_t i = 0; i < values.size(); ++i) values[i] = static_cast<float>((i * 7) % 5) - 2.0f;
  std::string npy = npy_header({2, 4, 2});
  npy.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(float));
  write("p.npy", npy);
  write("job.json", R"({"curves": [{"points_npy": "p.npy", "samples_per_segment": 3}]})");
  ASSERT_EQ(run("eval --job job.json --out table.npy --derivatives 1 -q").status, 0);
  const result r = run("eval --job job.json --out dense.npy --dense --derivatives 1 -q");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(read("dense.npy").find("'shape': (2, 10, 2)"), std::string::npos);
  EXPECT_NE(read("dense.d1.npy").find("'shape': (2, 10, 2)"), std::string::npos);
  const npy_matrix table = read_npy(dir_ / "table.npy");  // curve, segment, u, x, y, dx, dy
  const npy_array dense = read_npy_array(dir_ / "dense.npy"), d1 = read_npy_array(dir_ / "dense.d1.npy");
  ASSERT_EQ(table.rows, 20u);
  ASSERT_EQ(dense.values.size(), 40u);
  for (std::uint64_t row = 0; row < 20; ++row) {
    for (std::uint64_t k = 0; k < 2; ++k) {
      EXPECT_EQ(dense.values[row * 2 + k], table.values[row * 7 + 3 + k]) << row;
      EXPECT_EQ(d1.values[row * 2 + k], table.values[row * 7 + 5 + k]) << row;
    }
  }
  write("ragged.json", R"({"curves": [{"points": [[0, 0], [1, 1]]}, {"points": [[0, 0], [1, 1], [2, 0]]}]})");
  const result ragged = run("eval --job ragged.json --out x.npy --dense");
  EXPECT_EQ(ragged.status, 1);
  EXPECT_NE(ragged.output.find("--dense: curve 1 has 33 rows, curve 0 has 17"), std::string::npos) << ragged.output;
  EXPECT_EQ(run("eval --job job.json --out x.csv --dense").status, 1);
  const result piped = run("eval --job job.json --out - --format npy --dense --derivatives 1");
  EXPECT_EQ(piped.status, 1);
  EXPECT_NE(piped.output.find("--dense --derivatives writes more than one file"), std::string::npos) << piped.output;
  expect_only({"p.npy", "job.json", "table.npy", "dense.npy", "dense.d1.npy", "ragged.json"});
}

// IEEE binary16 bits to double, by the definition (sign, 5-bit exponent biased by 15, 10 bits).
double from_half(std::uint16_t h) {
  const int exponent = (h >> 10) & 0x1f, fraction = h & 0x3ff;
  const double magnitude = exponent == 0 ? std::ldexp(fraction, -24) : std::ldexp(1024 + fraction, exponent - 25);
  return (h & 0x8000) ? -magnitude : magnitude;
}

// --dtype float16 halves the dense arrays' bytes: each value is the float16 nearest the float32
// one (no neighbour is nearer); a value beyond float16's range is refused, naming where it is.
TEST_F(Cli, DenseArraysInHalfPrecisionAreTheNearestHalves) {
  write("job.json", R"({"curves": [{"points": [[0, 0.001], [1, -3], [200.5, 1e-6], [7, 6000]]},
                                   {"points": [[1, 1], [2, 0.25], [3, -1], [4, 5]]}]})");
  ASSERT_EQ(run("eval --job job.json --out f32.npy --dense --derivatives 1 -q").status, 0);
  const result r = run("eval --job job.json --out f16.npy --dense --derivatives 1 --dtype float16 -q");
  ASSERT_EQ(r.status, 0) << r.output;
  for (const std::string suffix : {"", ".d1"}) {
    const std::string half = read("f16" + suffix + ".npy");
    EXPECT_NE(half.find("'descr': '<f2'"), std::string::npos);
    EXPECT_NE(half.find("'shape': (2, 49, 2)"), std::string::npos);
    const npy_array single = read_npy_array(dir_ / ("f32" + suffix + ".npy"));
    const std::size_t data = half.size() - single.values.size() * 2;
    ASSERT_EQ(data % 64, 0u);  // the header's padded length
    for (std::size_t i = 0; i < single.values.size(); ++i) {
      std::uint16_t h = 0;
      std::memcpy(&h, half.data() + data + 2 * i, 2);
      const double x = single.values[i], got = from_half(h), error = std::fabs(got - x);
      if ((h & 0x7fff) != 0x7bff) {
        EXPECT_LE(error, std::fabs(from_half(static_cast<std::uint16_t>(h + 1)) - x)) << i;
      }
      if ((h & 0x7fff) != 0) {
        EXPECT_LE(error, std::fabs(from_half(static_cast<std::uint16_t>(h - 1)) - x)) << i;
      }
    }
  }
  write("big.json", R"({"curves": [{"points": [[0], [1e5]]}]})");
  const result big = run("eval --job big.json --out big.npy --dense --dtype float16");
  EXPECT_EQ(big.status, 1);
  EXPECT_NE(big.output.find("--dtype float16: curve 0, row "), std::string::npos) << big.output;
  EXPECT_NE(big.output.find("is beyond float16's range (65504)"), std::string::npos) << big.output;
  EXPECT_EQ(run("eval --job job.json --out t.npy --dtype float16").status, 1);
  expect_only({"job.json", "f32.npy", "f32.d1.npy", "f16.npy", "f16.d1.npy", "big.json"});
}

// A job of 1-component and 3-component curves: two panels with ticks, a note on the projection,
// a selection by --curves that names a bad index, and messages that count in words.
TEST_F(Cli, PlotsGraphsProjectionsAndSelections) {
  write("job.json", R"({"curves": [{"points": [[0, 0, 0], [2, 1, 5], [3, 3, 1]]},
                                   {"type": "monotone", "points": [1, 3, 2, 5], "at": [0, 0.5, 1.2, 2.9]},
                                   {"points": [[0, 0], [1, 1], [2, 0]]}]})");
  const result all = run("plot --job job.json --out all.svg");
  ASSERT_EQ(all.status, 0) << all.output;
  EXPECT_NE(all.output.find("vkinterp: 3 curves -> all.svg"), std::string::npos) << all.output;
  const std::string svg = read("all.svg");
  EXPECT_NE(svg.find("2 curves in the x-y plane"), std::string::npos);
  EXPECT_NE(svg.find("1 1-component curve"), std::string::npos);
  EXPECT_NE(svg.find("x-y projection"), std::string::npos);
  EXPECT_NE(svg.find(">s = segment + u</text>"), std::string::npos);
  EXPECT_NE(svg.find("text-anchor=\"middle\">2.5</text>"), std::string::npos);  // a tick of the graph's s axis
  const result one = run("plot --job job.json --curves 2 --out one.svg");
  ASSERT_EQ(one.status, 0) << one.output;
  EXPECT_NE(one.output.find("vkinterp: 1 curve -> one.svg"), std::string::npos) << one.output;
  const std::string only = read("one.svg");
  EXPECT_NE(only.find("curve 2: cardinal"), std::string::npos);
  EXPECT_EQ(only.find("curve 0:"), std::string::npos);
  EXPECT_EQ(only.find("projection"), std::string::npos);
  for (const auto& [selection, message] :
       {std::pair{"5", "--curves '5': curve 5 is beyond the job's 3 curves"},
        std::pair{"2-1", "--curves '2-1': the range 2-1 runs backwards"},
        std::pair{"0,x", "--curves '0,x': 'x' is not a curve number or a range like 5-9"},
        std::pair{"1,", "--curves '1,': '' is not a curve number"}}) {
    const result r = run(std::string("plot --job job.json --curves '") + selection + "' --out bad.svg");
    EXPECT_EQ(r.status, 1) << selection;
    EXPECT_NE(r.output.find(message), std::string::npos) << r.output;
  }
  std::string many = R"({"curves": [)";
  for (int i = 0; i < 201; ++i) many += std::string(i ? "," : "") + R"({"points": [[0, 0], [1, 1]]})";
  write("many.json", many + "]}");
  const result warned = run("plot --job many.json --out many.svg");
  ASSERT_EQ(warned.status, 0) << warned.output;
  EXPECT_NE(warned.output.find("warning: drawing 201 curves"), std::string::npos) << warned.output;
  EXPECT_NE(read("many.svg").find("... and 189 more"), std::string::npos);
  expect_only({"job.json", "all.svg", "one.svg", "many.json", "many.svg"});
}

// A centripetal curve sampled by arc length stays centripetal and sampled by arc length.
TEST_F(Cli, ReplanWritesAJobOfTheSameFamilyAndSamplingAndAPicture) {
  write("job.json", R"({"curves": [{"points": [[0, 0], [2, 1.5], [4, 1.5], [6, 0]], "arc_length_samples": 31,
                                     "parameterization": "centripetal", "tension": 0.4}]})");
  const result r =
      run("replan --job job.json --at 1.4 --points [[4.2,2.6],[6,0]] --duration-ratio 2 --out "
          "new.json --plot replan.svg");
  ASSERT_EQ(r.status, 0) << r.output;
  const batch next = load_job(dir_ / "new.json");
  ASSERT_EQ(next.curves.size(), 1u);
  EXPECT_EQ(next.curves[0].type, curve_type::cardinal);
  EXPECT_EQ(next.curves[0].exponent, 0.5f);
  EXPECT_EQ(next.curves[0].tension, 0.4f);
  EXPECT_EQ(next.curves[0].arc_length_samples, 21u);  // 31 over 3 segments, at that density over 2
  EXPECT_EQ(next.curves[0].point_count(), 3u);
  EXPECT_EQ(next.curves[0].points[2], 4.2f);
  EXPECT_EQ(read("replan.svg").rfind("<svg", 0), 0u);
  // The new file is a job in its own right.
  EXPECT_EQ(run("eval --job new.json --out new.csv -q").status, 0);
}

// The new points may come from a .npy, with the same result as inline; one of the two is needed,
// not both, and the .npy's columns must be the curve's components.
TEST_F(Cli, ReplanTakesItsPointsFromANpyFile) {
  write("job.json", R"({"curves": [{"points": [[0, 0], [2, 1.5], [4, 1.5], [6, 0]]}]})");
  const std::vector<float> points = {4.2f, 2.6f, 6, 0};
  std::string npy = npy_header(2, 2);
  npy.append(reinterpret_cast<const char*>(points.data()), points.size() * sizeof(float));
  write("points.npy", npy);
  std::string one = npy_header(4, 1);
  one.append(reinterpret_cast<const char*>(points.data()), points.size() * sizeof(float));
  write("column.npy", one);
  ASSERT_EQ(run("-q replan --job job.json --at 1.4 --points [[4.2,2.6],[6,0]] --out inline.json").status, 0);
  ASSERT_EQ(run("-q replan --job job.json --at 1.4 --points-npy points.npy --out npy.json").status, 0);
  EXPECT_EQ(read("npy.json"), read("inline.json"));
  EXPECT_EQ(run("replan --job job.json --at 1.4 --out x.json").status, 2);
  EXPECT_EQ(run("replan --job job.json --at 1.4 --points [[1,1]] --points-npy points.npy --out x.json").status, 2);
  const result columns = run("replan --job job.json --at 1.4 --points-npy column.npy --out x.json");
  EXPECT_EQ(columns.status, 1) << columns.output;
  EXPECT_NE(columns.output.find("--points-npy column.npy: points have 1 component, the curve has 2"), std::string::npos)
      << columns.output;
}

// Where the motion is may be given as the arc length from the curve's start: on a polyline of
// chords 5 and 6, 8 is halfway along the second, at (3, 7).
TEST_F(Cli, ReplanTakesThePositionAsAnArcLength) {
  write("job.json", R"({"curves": [{"type": "linear", "points": [[0, 0], [3, 4], [3, 10]]}]})");
  const result r = run("replan --job job.json --at-length 8 --points [[6,10]] --out new.json");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("replanned at s = 1.5 "), std::string::npos) << r.output;
  const batch next = load_job(dir_ / "new.json");
  ASSERT_EQ(next.curves.size(), 1u);
  EXPECT_NEAR(next.curves[0].points[0], 3.0, 1e-5);
  EXPECT_NEAR(next.curves[0].points[1], 7.0, 1e-5);
  const result beyond = run("replan --job job.json --at-length 12 --points [[6,10]] --out x.json");
  EXPECT_EQ(beyond.status, 1) << beyond.output;
  EXPECT_NE(beyond.output.find("--at-length: curve 0: arc length 12 is outside the curve, whose length is 11 "),
            std::string::npos)
      << beyond.output;
  EXPECT_EQ(run("replan --job job.json --points [[6,10]] --out x.json").status, 2);
  EXPECT_EQ(run("replan --job job.json --at 1 --at-length 8 --points [[6,10]] --out x.json").status, 2);
  expect_only({"job.json", "new.json"});
}

TEST_F(Cli, LengthPrintsEachCurveWithItsBound) {
  write("job.json", R"({"curves": [{"type": "linear", "points": [[0, 0], [3, 4]]}]})");
  const result r = run("length --job job.json");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("curve 0: length 5 (error below"), std::string::npos) << r.output;
}

TEST_F(Cli, EvalWritesSecondDerivativesAndExplicitParameters) {
  write("job.json", R"({"curves": [{"type": "natural", "points": [[0, 0], [1, 2], [3, 3]], "at": [1.5, 0, 2]}]})");
  ASSERT_EQ(run("eval --job job.json --out out.csv --derivatives 2 -q").status, 0);
  const auto rows = parse_csv(read("out.csv"));
  ASSERT_EQ(rows.size(), 4u);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"curve", "segment", "u", "x", "y", "dx", "dy", "ddx", "ddy"}));
  EXPECT_EQ(rows[1][1], "1");
  EXPECT_EQ(rows[1][2], "0.5");
  EXPECT_EQ(rows[3][1], "1");
  EXPECT_EQ(rows[3][2], "1");
  EXPECT_NEAR(std::stod(rows[2][7]), 0.0, 1e-5);  // natural end: no curvature
}

TEST_F(Cli, EvalUnderTheValidationLayerIsClean) {
  write("job.json", two_curves);
  const result r = run("--validation eval --job job.json --out out.csv --max-chunk-segments 1");
  EXPECT_EQ(r.status, 0) << r.output;
}

// --memory-budget takes units of 1024s: the same budget, written three ways, gives the same
// refusal of a natural curve too long for one solve within it (the points it could hold scale
// with the budget), and 1000000 bytes another.
TEST_F(Cli, MemoryBudgetTakesUnitsOf1024s) {
  std::string points;
  for (int i = 0; i < 20000; ++i) points += fmt::format("{}[{}, {}]", i ? ", " : "", i, i % 7);
  write("job.json", R"({"curves": [{"type": "natural", "points": [)" + points + "]}]}");
  const auto refusal = [&](const char* budget) {
    const result r = run(fmt::format("eval --job job.json --out out.npy --memory-budget {}", budget));
    EXPECT_EQ(r.status, 1) << budget << ": " << r.output;
    EXPECT_NE(r.output.find("exceed what one natural-spline solve can hold"), std::string::npos) << r.output;
    return r.output;
  };
  const std::string bytes = refusal("1048576");
  EXPECT_EQ(refusal("1M"), bytes);
  EXPECT_EQ(refusal("1MiB"), bytes);
  EXPECT_EQ(refusal("1024kb"), bytes);
  EXPECT_NE(refusal("1000000"), bytes);
  EXPECT_FALSE(fs::exists(dir_ / "out.npy"));
}

// A billion equally spaced rows stream within a 1 GB address-space limit: rows reach the
// output file (so their placement did not need 8 GB held first), and an interruption then
// leaves nothing. (Not under AddressSanitizer, whose shadow memory needs more address space.)
TEST_F(Cli, ArcLengthSamplesStreamInBoundedMemory) {
#if defined(VKINTERP_TEST_ASAN)
  GTEST_SKIP() << "an address-space limit and AddressSanitizer do not mix";
#else
  write("job.json", R"({"curves": [{"points": [[0, 0], [1, 2], [3, 1], [4, 4]], "arc_length_samples": 1073741824}]})");
  const auto streamed = [&] {
    const std::string t = temporary();
    std::error_code ec;
    return !t.empty() && fs::file_size(dir_ / t, ec) > (8u << 20) && !ec;  // 8 MB of rows written
  };
  const int status =
      run_and_signal("--device cpu eval --job job.json --out out.npy", SIGTERM, streamed, 60.0, "ulimit -v 1000000");
  EXPECT_EQ(status, 130);
  expect_only({"job.json"});
#endif
}

// Out of memory for a curve's arc-length table (here under a 500 MB address-space limit), the
// refusal names the curve and the bytes, and nothing is written. (Not under AddressSanitizer,
// whose shadow memory needs more address space than the limit.)
TEST_F(Cli, ArcLengthsOutOfMemoryNameTheCurveAndTheBytes) {
#if defined(VKINTERP_TEST_ASAN)
  GTEST_SKIP() << "an address-space limit and AddressSanitizer do not mix";
#else
  const std::uint64_t n = 4'000'000;  // the table takes about 180 bytes a point
  std::string npy = npy_header(n, 1);
  std::vector<float> points(n);
  for (std::uint64_t i = 0; i < n; ++i) points[i] = static_cast<float>(i % 7);
  npy.append(reinterpret_cast<const char*>(points.data()), points.size() * sizeof(float));
  write("big.npy", npy);
  write("job.json", R"({"curves": [{"points_npy": "big.npy", "arc_length_samples": 3}]})");
  const result r = run_under("ulimit -v 500000", "--device cpu eval --job job.json --out out.npy");
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("curve 0: its arc-length table needs about "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(" bytes"), std::string::npos) << r.output;
  expect_only({"big.npy", "job.json"});
#endif
}

}  // namespace
}  // namespace vkinterp::test
