// The pipeline cache file: written when an engine is destroyed, reused by the next, and ignored
// with a warning when it is damaged, truncated, or made by another device or driver. It also
// keeps the output path measured on the device, so that later processes do not measure again.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

#include "gpu/context_state.hpp"
#include "gpu/pipeline_cache.hpp"
#include "support/gpu_fixture.hpp"
#include "support/random_batch.hpp"
#include "vkinterp/vkinterp.hpp"

namespace vkinterp::test {
namespace {

namespace fs = std::filesystem;

// What the engine hands to vkCreatePipelineCache: the dispatch table's entry records it.
PFN_vkCreatePipelineCache real_create_cache = nullptr;
std::size_t initial_data_bytes = 0;

VKAPI_ATTR VkResult VKAPI_CALL recording_create_cache(VkDevice device, const VkPipelineCacheCreateInfo* info,
                                                      const VkAllocationCallbacks* callbacks, VkPipelineCache* cache) {
  initial_data_bytes = info->initialDataSize;
  return real_create_cache(device, info, callbacks, cache);
}

// Pipelines compiled through a dispatch table whose entry counts them.
PFN_vkCreateComputePipelines real_create_pipelines = nullptr;
std::atomic<int> pipelines_made{0};

VKAPI_ATTR VkResult VKAPI_CALL counting_create_pipelines(VkDevice device, VkPipelineCache cache, std::uint32_t count,
                                                         const VkComputePipelineCreateInfo* infos,
                                                         const VkAllocationCallbacks* callbacks,
                                                         VkPipeline* pipelines) {
  pipelines_made += static_cast<int>(count);
  return real_create_pipelines(device, cache, count, infos, callbacks, pipelines);
}

detail::cache_identity some_device() {
  detail::cache_identity id;
  id.vendor_id = 0x10005;
  id.device_id = 7;
  id.driver_version = 42;
  for (std::size_t i = 0; i < id.uuid.size(); ++i) id.uuid[i] = static_cast<std::uint8_t>(3 * i + 1);
  return id;
}

TEST(PipelineCacheFile, ReadsBackWhatItWrote) {
  const std::vector<char> data = {'a', 'b', '\0', 'c', '\x7f', '\xff'};
  for (std::uint32_t tuning : {0u, 1u, 2u, 3u}) {
    const std::vector<char> file = detail::wrap_pipeline_cache(some_device(), data, tuning);
    EXPECT_EQ(file.size(), detail::cache_header_bytes + data.size());
    std::string why;
    std::uint32_t got = 99;
    EXPECT_EQ(detail::unwrap_pipeline_cache(file, some_device(), why, &got), data) << why;
    EXPECT_EQ(got, tuning);
  }
}

TEST(PipelineCacheFile, RefusesWhatItShouldNotTrust) {
  const std::vector<char> data(100, 'x');
  const std::vector<char> good = detail::wrap_pipeline_cache(some_device(), data);
  struct bad {
    const char* what;
    std::vector<char> file;
    detail::cache_identity id;
    const char* reason;
  };
  std::vector<bad> cases;
  cases.push_back({"empty", {}, some_device(), "not a vkinterp pipeline cache"});
  cases.push_back({"Vulkan's own blob", data, some_device(), "not a vkinterp pipeline cache"});
  std::vector<char> flipped = good;
  flipped.back() ^= 1;
  cases.push_back({"a flipped data bit", flipped, some_device(), "damaged"});
  std::vector<char> cut(good.begin(), good.end() - 1);
  cases.push_back({"one byte short", cut, some_device(), "truncated"});
  std::vector<char> header_only(good.begin(), good.begin() + detail::cache_header_bytes - 1);
  cases.push_back({"a partial header", header_only, some_device(), "not a vkinterp pipeline cache"});
  std::vector<char> tuning = good;
  tuning[24 + 4 * 4 + 16] ^= 3;  // the tuning is under the checksum
  cases.push_back({"a changed tuning", tuning, some_device(), "damaged"});
  std::vector<char> version = good;
  version[24] = 9;
  cases.push_back({"another format version", version, some_device(), "format version 9"});
  for (int field = 0; field < 4; ++field) {
    detail::cache_identity other = some_device();
    if (field == 0) other.vendor_id += 1;
    if (field == 1) other.device_id += 1;
    if (field == 2) other.driver_version += 1;
    if (field == 3) other.uuid[15] ^= 0x80;
    cases.push_back({"another device or driver", good, other, "made by another device or driver"});
  }
  for (const bad& c : cases) {
    std::string why;
    EXPECT_TRUE(detail::unwrap_pipeline_cache(c.file, c.id, why).empty()) << c.what;
    EXPECT_NE(why.find(c.reason), std::string::npos) << c.what << ": " << why;
  }
}

class PipelineCache : public gpu_test {
 protected:
  void SetUp() override {
    gpu_test::SetUp();
    real_create_cache = detail::state_of(*ctx_).vk.vkCreatePipelineCache;
    detail::state_of(*ctx_).vk.vkCreatePipelineCache = recording_create_cache;
    dir_ = fs::temp_directory_path() / ("vkinterp-cache-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    detail::state_of(*ctx_).vk.vkCreatePipelineCache = real_create_cache;
    fs::remove_all(dir_);
    gpu_test::TearDown();
  }
  gpu_options with_cache(std::vector<std::string>& warnings) const {
    gpu_options o;
    o.pipeline_cache = (dir_ / "pipelines.bin").string();
    o.warning = [&warnings](const std::string& w) { warnings.push_back(w); };
    return o;
  }
  // The identity a file made on this device must carry, from the device's own properties.
  static detail::cache_identity this_device() {
    VkPhysicalDeviceProperties props{};
    detail::state_of(*ctx_).vk.vkGetPhysicalDeviceProperties(detail::state_of(*ctx_).physical_device, &props);
    detail::cache_identity id;
    id.vendor_id = props.vendorID;
    id.device_id = props.deviceID;
    id.driver_version = props.driverVersion;
    std::copy(std::begin(props.pipelineCacheUUID), std::end(props.pipelineCacheUUID), id.uuid.begin());
    return id;
  }
  std::vector<char> file() const { return file_at(dir_ / "pipelines.bin"); }
  static std::vector<char> file_at(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
  // The rows of an engine without a cache file, checked against the CPU reference: what every
  // engine with one must give, bit for bit.
  static samples uncached(const batch& b) {
    const samples rows = make_gpu_evaluator(ctx_)->evaluate(b);
    expect_agrees_with_cpu(b, {}, rows);
    return rows;
  }
  void evaluate_with(const gpu_options& o, const batch& b, const samples& want) {
    auto engine = make_gpu_evaluator(ctx_, o);
    const samples got = engine->evaluate(b);
    ASSERT_EQ(got.position.size(), want.position.size());
    for (std::size_t i = 0; i < want.position.size(); ++i) ASSERT_EQ(got.position[i], want.position[i]) << i;
  }
  fs::path dir_;
};

TEST_F(PipelineCache, IsWrittenAndReusedAndABadFileIsIgnoredWithAWarning) {
  batch_shape shape;
  shape.types = {curve_type::cardinal, curve_type::bspline, curve_type::monotone};
  const batch b = random_batch(9, shape);
  const samples want = uncached(b);
  std::vector<std::string> warnings;

  evaluate_with(with_cache(warnings), b, want);  // no file yet: nothing to warn about
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  EXPECT_EQ(initial_data_bytes, 0u);
  const std::vector<char> first = file();
  ASSERT_GT(first.size(), detail::cache_header_bytes);
  std::string why;
  // The file names this device and driver, and holds data.
  const detail::cache_identity id = this_device();
  EXPECT_FALSE(detail::unwrap_pipeline_cache(first, id, why).empty()) << why;

  evaluate_with(with_cache(warnings), b, want);  // reused: the driver gets the file's data
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  EXPECT_EQ(initial_data_bytes, first.size() - detail::cache_header_bytes);

  for (const char* damage : {"flip", "truncate", "garbage"}) {
    SCOPED_TRACE(damage);
    std::vector<char> bad = file();
    if (std::string(damage) == "flip") bad[bad.size() / 2] ^= 0x10;
    if (std::string(damage) == "truncate") bad.resize(bad.size() / 2);
    if (std::string(damage) == "garbage") bad.assign(4096, '\x5a');
    std::ofstream(dir_ / "pipelines.bin", std::ios::binary | std::ios::trunc)
        .write(bad.data(), static_cast<std::streamsize>(bad.size()));
    warnings.clear();
    evaluate_with(with_cache(warnings), b, want);
    EXPECT_EQ(initial_data_bytes, 0u) << "a bad file reached the driver";
    ASSERT_GE(warnings.size(), 1u);
    EXPECT_NE(warnings[0].find("pipelines.bin' ignored"), std::string::npos) << warnings[0];
    if (std::string(damage) == "garbage") {
      // Not a cache at all: left as it is.
      ASSERT_EQ(warnings.size(), 2u);
      EXPECT_NE(warnings[1].find("is not a vkinterp pipeline cache; it is left as it is"), std::string::npos)
          << warnings[1];
      EXPECT_EQ(file(), bad);
    } else {
      // A damaged cache is rewritten whole.
      EXPECT_EQ(warnings.size(), 1u);
      EXPECT_FALSE(detail::unwrap_pipeline_cache(file(), id, why).empty()) << why;
    }
  }
}

// A path that names something else by mistake (the job, the output, /dev/null, a folder) is
// never replaced; a link is followed to the cache it names; an empty file becomes a cache.
TEST_F(PipelineCache, WhatIsNotACacheIsNeverReplaced) {
  const batch b = random_batch(11);
  const samples want = uncached(b);
  std::vector<std::string> warnings;
  gpu_options o = with_cache(warnings);
  const std::string job = "{\"curves\": [{\"points\": [[0, 0], [1, 1]]}]}\n";
  const auto read = [](const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  const auto contains = [&warnings](const std::string& text) {
    for (const std::string& w : warnings) {
      if (w.find(text) != std::string::npos) return true;
    }
    return false;
  };

  // A file that is there before the engine, and one the application writes while it runs.
  o.pipeline_cache = (dir_ / "job.json").string();
  std::ofstream(dir_ / "job.json") << job;
  evaluate_with(o, b, want);
  EXPECT_EQ(read(dir_ / "job.json"), job);
  EXPECT_TRUE(contains("job.json' is not a vkinterp pipeline cache; it is left as it is")) << warnings.size();
  warnings.clear();
  o.pipeline_cache = (dir_ / "out.csv").string();
  {
    auto engine = make_gpu_evaluator(ctx_, o);
    engine->evaluate(b);
    std::ofstream(dir_ / "out.csv") << "x,y\n";
  }
  EXPECT_EQ(read(dir_ / "out.csv"), "x,y\n");
  EXPECT_TRUE(contains("out.csv' is not a vkinterp pipeline cache")) << warnings.size();

  // A folder: warnings, no error, and still a folder.
  warnings.clear();
  fs::create_directories(dir_ / "folder");
  o.pipeline_cache = (dir_ / "folder").string();
  evaluate_with(o, b, want);
  EXPECT_TRUE(fs::is_directory(dir_ / "folder"));
  EXPECT_TRUE(contains("folder' ignored: not a regular file")) << warnings.size();
  EXPECT_TRUE(contains("is not a regular file; it is left as it is")) << warnings.size();

  // An empty file becomes a cache, which a link to it then reads and rewrites in place.
  warnings.clear();
  std::ofstream(dir_ / "empty.bin").close();
  o.pipeline_cache = (dir_ / "empty.bin").string();
  evaluate_with(o, b, want);
  std::string why;
  EXPECT_FALSE(detail::unwrap_pipeline_cache(file_at(dir_ / "empty.bin"), this_device(), why).empty()) << why;
  EXPECT_FALSE(contains("not written")) << warnings.size();
  warnings.clear();
  fs::create_symlink(dir_ / "empty.bin", dir_ / "link.bin");
  o.pipeline_cache = (dir_ / "link.bin").string();
  evaluate_with(o, b, want);
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  EXPECT_TRUE(fs::is_symlink(dir_ / "link.bin"));
  EXPECT_GT(initial_data_bytes, 0u) << "the linked cache's data did not reach the driver";
  EXPECT_FALSE(detail::unwrap_pipeline_cache(file_at(dir_ / "empty.bin"), this_device(), why).empty()) << why;
}

// The cache is written as the command line's outputs are (core/replace_file.hpp): whole, through
// a temporary that does not stay behind, a new file with the permissions a plain create gives,
// and a file it replaces keeping its own.
TEST_F(PipelineCache, IsReplacedWholeAndKeepsItsPermissions) {
  std::vector<std::string> warnings;
  gpu_options o = with_cache(warnings);
  o.pipeline_cache = (dir_ / "pipelines.bin").string();
  const batch b = random_batch(12);
  const samples want = uncached(b);
  evaluate_with(o, b, want);
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  const mode_t mask = ::umask(0);  // the test's one thread reads the umask
  ::umask(mask);
  const auto mode_of = [](const fs::path& p) {
    return static_cast<mode_t>(fs::status(p).permissions() & fs::perms::all);
  };
  EXPECT_EQ(mode_of(dir_ / "pipelines.bin"), 0666 & ~mask);
  fs::permissions(dir_ / "pipelines.bin", fs::perms::owner_read | fs::perms::owner_write);
  evaluate_with(o, b, want);
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  EXPECT_EQ(mode_of(dir_ / "pipelines.bin"), 0600u);
  std::string why;
  EXPECT_FALSE(detail::unwrap_pipeline_cache(file_at(dir_ / "pipelines.bin"), this_device(), why).empty()) << why;
  for (const auto& entry : fs::directory_iterator(dir_)) {
    EXPECT_EQ(entry.path().filename(), "pipelines.bin") << "left behind: " << entry.path();
  }
}

TEST_F(PipelineCache, AnUnwritableFileIsAWarningNotAnError) {
  std::vector<std::string> warnings;
  gpu_options o = with_cache(warnings);
  o.pipeline_cache = (dir_ / "missing-dir" / "pipelines.bin").string();
  const batch b = random_batch(10);
  evaluate_with(o, b, uncached(b));
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("not written"), std::string::npos) << warnings[0];
  EXPECT_FALSE(fs::exists(dir_ / "missing-dir"));
}

// The file is written while the engine is destroyed: a callback that throws there must not end
// the process (std::terminate from a noexcept destructor); the warning still reaches it.
TEST_F(PipelineCache, AWarningCallbackThatThrowsAtDestructionIsContained) {
  int calls = 0;
  gpu_options o;
  o.pipeline_cache = (dir_ / "missing-dir" / "pipelines.bin").string();
  o.warning = [&calls](const std::string& w) {
    ++calls;
    throw std::runtime_error("callback refused: " + w);
  };
  const batch b = random_batch(10);
  {
    auto engine = make_gpu_evaluator(ctx_, o);
    EXPECT_EQ(engine->evaluate(b).position.size(), make_cpu_evaluator()->evaluate(b).position.size());
  }
  EXPECT_EQ(calls, 1);
  EXPECT_FALSE(fs::exists(dir_ / "missing-dir"));
}

TEST_F(PipelineCache, KeepsTheMeasuredOutputPathSoThatLaterProcessesDoNotMeasure) {
  std::vector<std::string> warnings, messages;
  auto fresh_context = [&messages] {
    context_options o;
    o.validation = true;
    o.validation_callback = [&messages](const std::string& m) { messages.push_back(m); };
    auto ctx = context::create(o);
    real_create_pipelines = detail::state_of(*ctx).vk.vkCreateComputePipelines;
    detail::state_of(*ctx).vk.vkCreateComputePipelines = counting_create_pipelines;
    return ctx;
  };
  const batch b = random_batch(11);
  const samples want = uncached(b);
  const gpu_options o = with_cache(warnings);
  output_binding measured = output_binding::measured;
  {
    auto ctx = fresh_context();
    pipelines_made = 0;
    auto engine = make_gpu_evaluator(ctx, o);
    EXPECT_GE(pipelines_made, 2) << "every path was timed";
    measured = engine->output();
    EXPECT_NE(measured, output_binding::measured);
    // A second engine on the context takes the measurement it keeps.
    pipelines_made = 0;
    auto again = make_gpu_evaluator(ctx, o);
    EXPECT_EQ(pipelines_made, 0);
    EXPECT_EQ(again->output(), measured);
    const samples got = again->evaluate(b);
    ASSERT_EQ(got.position, want.position);
  }
  std::uint32_t tuning = 0;
  std::string why;
  const detail::cache_identity id = this_device();
  ASSERT_FALSE(detail::unwrap_pipeline_cache(file(), id, why, &tuning).empty()) << why;
  EXPECT_EQ(tuning, static_cast<std::uint32_t>(measured));  // 1, 2, 3: the paths in order
  {
    // A new context (a later process) reads the path from the file and times nothing; an
    // engine with a chosen path keeps the file's measurement when it rewrites the file.
    auto ctx = fresh_context();
    pipelines_made = 0;
    auto engine = make_gpu_evaluator(ctx, o);
    EXPECT_EQ(pipelines_made, 0);
    EXPECT_EQ(engine->output(), measured);
    gpu_options chosen = o;
    chosen.output_binding =
        measured == output_binding::texel_buffer ? output_binding::storage_buffer : output_binding::texel_buffer;
    auto other = make_gpu_evaluator(ctx, chosen);
    EXPECT_NE(other->output(), measured);
    const samples got = other->evaluate(b);
    ASSERT_EQ(got.position, want.position);
  }
  ASSERT_FALSE(detail::unwrap_pipeline_cache(file(), id, why, &tuning).empty()) << why;
  EXPECT_EQ(tuning, static_cast<std::uint32_t>(measured));
  EXPECT_TRUE(warnings.empty()) << warnings.front();
  EXPECT_TRUE(messages.empty()) << messages.front();
}

}  // namespace
}  // namespace vkinterp::test
