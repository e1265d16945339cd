// The Vulkan engine: chunking and streaming through bounded memory, device choice, errors,
// cancellation.
#include <gtest/gtest.h>

#include "support/sanitizers.hpp"
#if defined(VKINTERP_TEST_ASAN)
#include <sanitizer/lsan_interface.h>
#endif

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <limits>
#include <string>

#include "gpu/context_state.hpp"
#include "support/family_checks.hpp"
#include "support/gpu_fixture.hpp"
#include "support/random_batch.hpp"
#include "support/recording_sink.hpp"
#include "vkinterp/agreement.hpp"
#include "vkinterp/error.hpp"

namespace vkinterp::test {
namespace {

class Engine : public gpu_test {};

bool same_bits(const std::vector<glm::vec4>& a, const std::vector<glm::vec4>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(glm::vec4)) == 0;
}

TEST_F(Engine, ChunkingDoesNotChangeAnyResult) {
  // Chunks split curves anywhere; every segment reads the same inputs, so the bits are equal.
  auto e = gpu();
  const batch b = random_batch(301, {.curves = 40, .max_points = 60, .samples_per_segment = 5});
  eval_options whole;
  whole.derivatives = 1;
  const samples expected = e->evaluate(b, whole);
  EXPECT_EQ(e->last_stats().chunks, 1u);
  for (std::uint64_t chunk : {1ull, 2ull, 3ull, 64ull}) {
    eval_options o = whole;
    o.max_chunk_segments = chunk;
    recording_sink sink;
    e->evaluate(b, o, sink);
    EXPECT_TRUE(same_bits(sink.out.position, expected.position)) << "chunk " << chunk;
    EXPECT_TRUE(same_bits(sink.out.derivative, expected.derivative)) << "chunk " << chunk;
    EXPECT_EQ(sink.calls, e->last_stats().chunks);
    EXPECT_GT(sink.calls, 1u);
  }
}

TEST_F(Engine, StreamsAJobLargerThanItsMemoryBudget) {
  // 64 KiB of chunk memory for ~12 MiB of results: the job must stream through the two slots.
  auto e = gpu();
  const batch b = random_batch(
      302, {.curves = 20, .min_points = 2000, .max_points = 3000, .samples_per_segment = 16, .hermite_fraction = 0});
  eval_options o;
  o.memory_budget = 64 << 10;
  recording_sink sink;
  e->evaluate(b, o, sink);
  const std::uint64_t bytes = sink.out.position.size() * sizeof(glm::vec4);
  EXPECT_GT(bytes, 100 * o.memory_budget);
  EXPECT_GT(e->last_stats().chunks, 100u);
  // The buffers it holds stay within the budget (a few minimum-size bindings aside).
  EXPECT_LE(e->last_stats().buffer_bytes, o.memory_budget + 1024);
  EXPECT_GT(e->last_stats().buffer_bytes, 0u);
  // The bits of the same job in one chunk, and within the budget of the CPU reference.
  const samples whole = e->evaluate(b);
  EXPECT_EQ(e->last_stats().chunks, 1u);
  EXPECT_TRUE(same_bits(sink.out.position, whole.position));
  expect_agrees_with_cpu(b, {}, whole);
}

TEST_F(Engine, ASmallJobTakesNoMoreMemoryThanItNeeds) {
  // A huge budget must not turn into huge buffers for 17 samples.
  auto e = gpu();
  const batch b = random_batch(303, {.curves = 1, .min_points = 5, .max_points = 5, .samples_per_segment = 4});
  eval_options o;
  o.memory_budget = std::uint64_t{1} << 36;
  e->evaluate(b, o);
  EXPECT_LT(e->last_stats().buffer_bytes, 64u << 10);
  auto cpu = make_cpu_evaluator();
  cpu->evaluate(b, o);
  EXPECT_LT(cpu->last_stats().buffer_bytes, 64u << 10);
}

// Throws from consume() once `calls` chunks have been delivered.
class failing_sink final : public sample_sink {
 public:
  explicit failing_sink(std::size_t calls) : left_(calls) {}
  void consume(std::uint64_t, std::uint64_t, const sample_columns&) override {
    if (left_-- == 0) throw std::runtime_error("disk full");
  }

 private:
  std::size_t left_;
};

TEST_F(Engine, AnErrorInTheSinkMidJobLeavesTheEvaluatorUsable) {
  // With two chunks in flight when the sink fails, the evaluator must drain them and recover.
  auto e = gpu();
  const batch b = random_batch(304, {.curves = 20, .samples_per_segment = 6});
  eval_options o;
  o.max_chunk_segments = 5;
  const samples before = e->evaluate(b, o);
  expect_agrees_with_cpu(b, o, before);
  for (std::size_t calls : {0u, 1u, 3u}) {
    failing_sink sink(calls);
    EXPECT_THROW(e->evaluate(b, o, sink), std::runtime_error) << calls;
    const samples again = e->evaluate(b, o);
    EXPECT_TRUE(same_bits(again.position, before.position)) << calls;
  }
}

TEST_F(Engine, ReusesOneEvaluatorAcrossDifferentJobs) {
  auto e = gpu();
  for (std::uint32_t seed = 310; seed < 316; ++seed) {
    const batch b = random_batch(seed, {.curves = 10 + seed % 4 * 30});
    eval_options o;
    o.derivatives = static_cast<int>(seed % 2);
    const samples cpu = make_cpu_evaluator()->evaluate(b, o);
    const samples dev = e->evaluate(b, o);
    EXPECT_LE(compare(b, cpu, dev).max_ulps, gpu_ulp_budget) << "seed " << seed;
  }
}

TEST_F(Engine, InvalidInputIsRejectedBeforeAnyWork) {
  auto e = gpu();
  batch b = random_batch(320, {.curves = 5, .min_components = 2});
  b.curves[3].points.own()[5] = std::numeric_limits<float>::quiet_NaN();
  recording_sink sink;
  try {
    e->evaluate(b, {}, sink);
    FAIL() << "a NaN coordinate was accepted";
  } catch (const input_error& err) {
    const std::uint32_t n = b.curves[3].components;
    const std::string expected =
        "curve 3, point " + std::to_string(5 / n) + ": coordinate " + "xyzw"[5 % n] + " is NaN";
    EXPECT_EQ(std::string(err.what()), expected);
  }
  EXPECT_EQ(sink.calls, 0u);
  eval_options bad;
  bad.derivatives = 3;
  EXPECT_THROW(e->evaluate(random_batch(321, {.curves = 2}), bad, sink), input_error);
  EXPECT_THROW(e->evaluate(batch{}, {}, sink), input_error);
}

// Every fault in the values of points, tangents and end tangents fails with validate(b)'s
// message, the first bad curve's, before anything is delivered or written into the caller's
// arrays: in one chunk, in chunks of five segments, and next to faults of other kinds in earlier
// or later curves.
TEST_F(Engine, BadValuesFailAsValidationDoesBeforeAnyRowIsWritten) {
  auto e = gpu();
  constexpr float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  auto first_of = [](const batch& b, curve_type t) {
    for (std::size_t i = 0; i < b.curves.size(); ++i) {
      if (b.curves[i].type == t) return i;
    }
    return b.curves.size();
  };
  struct fault {
    const char* what;
    std::function<void(batch&)> make;
    const char* datum;  // what the message must name, written here independently of validate()
  };
  const fault faults[] = {
      {"a NaN point", [](batch& b) { b.curves[7].points.own()[4] = nan; }, "curve 7, point "},
      {"an infinite point of a closed curve",
       [](batch& b) {
         b.curves[3].closed = true;
         b.curves[3].end = end_condition::automatic;
         b.curves[3].end_tangents.clear();
         b.curves[3].points.own()[1] = -inf;
       },
       "curve 3, point "},
      {"points large enough to overflow", [](batch& b) { b.curves[9].points.own()[2] = 1e37f; },
       "curve 9: its coordinates (up to 1e+37)"},
      {"a NaN tangent",
       [&](batch& b) {
         const std::size_t h = first_of(b, curve_type::hermite);
         ASSERT_LT(h, b.curves.size());
         b.curves[h].tangents.own().back() = nan;
       },
       ", tangent "},
      {"a NaN end tangent",
       [&](batch& b) {
         const std::size_t k = first_of(b, curve_type::cardinal);
         ASSERT_LT(k, b.curves.size());
         b.curves[k].closed = false;
         b.curves[k].end = end_condition::tangents;
         b.curves[k].end_tangents.assign(2 * b.curves[k].components, 1.0f);
         b.curves[k].end_tangents[1] = nan;
       },
       ", end tangent 0: coordinate "},
      {"a NaN point after a curve with a bad sample count",
       [](batch& b) {
         b.curves[8].points.own()[0] = nan;
         b.curves[2].samples_per_segment = 0;
       },
       "curve 2: samples_per_segment 0"},
      {"a NaN point before a curve with a bad sample count",
       [](batch& b) {
         b.curves[1].points.own()[2] = nan;
         b.curves[6].samples_per_segment = 0;
       },
       "curve 1, point "},
  };
  for (const fault& f : faults) {
    for (std::uint64_t chunk : {0ull, 5ull}) {
      batch b = random_batch(322, {.curves = 12, .min_points = 4, .max_points = 30, .samples_per_segment = 3});
      f.make(b);
      std::string expected;
      try {
        validate(b);
      } catch (const input_error& err) {
        expected = err.what();
      }
      ASSERT_NE(expected.find(f.datum), std::string::npos) << f.what << ": " << expected;
      // A sink that offers its arrays, filled with a value no evaluation writes.
      struct offered final : sample_sink {
        std::vector<glm::vec4> rows;
        std::size_t calls = 0;
        sample_destination destination(std::uint64_t n) override {
          rows.assign(n, glm::vec4(-7.25f));
          return {rows.data(), nullptr, nullptr};
        }
        void consume(std::uint64_t, std::uint64_t, const sample_columns&) override { ++calls; }
      } sink;
      eval_options o;
      o.max_chunk_segments = chunk;
      try {
        e->evaluate(b, o, sink);
        ADD_FAILURE() << f.what << ": accepted";
      } catch (const input_error& err) {
        EXPECT_EQ(std::string(err.what()), expected) << f.what << ", chunks of " << chunk;
      }
      EXPECT_EQ(sink.calls, 0u) << f.what;
      EXPECT_TRUE(
          std::all_of(sink.rows.begin(), sink.rows.end(), [](const glm::vec4& v) { return v == glm::vec4(-7.25f); }))
          << f.what << ": the caller's rows were written";
    }
  }
}

// As on the CPU reference: a second evaluate() or arc_lengths() while one runs is refused at
// once (it does not wait for the engine's lock, which the first holds).
TEST_F(Engine, ASecondCallWhileOneRunsIsRefused) {
  expect_one_call_at_a_time(*gpu());
}

TEST_F(Engine, CancellationStopsBetweenChunksAndLeavesTheEvaluatorUsable) {
  auto e = gpu();
  const batch b = random_batch(330, {.curves = 30, .samples_per_segment = 4});
  std::atomic<bool> cancel{true};
  eval_options o;
  o.cancel = &cancel;
  o.max_chunk_segments = 8;
  recording_sink sink;
  EXPECT_THROW(e->evaluate(b, o, sink), cancelled_error);
  cancel = false;
  const samples again = e->evaluate(b, o);
  expect_agrees_with_cpu(b, o, again);
  EXPECT_TRUE(same_bits(again.position, gpu()->evaluate(b).position)) << "not the bits of a fresh engine";
}

TEST_F(Engine, BothOutputPathsWriteTheSameBitsUnderAnyStorageBufferAlignment) {
  // Results go straight into the caller's arrays, chunk by chunk at rows that are not aligned.
  // A storage buffer's descriptor starts at the aligned offset below and the kernels skip the
  // rows before the chunk; a stricter (larger) alignment than the device's exercises that.
  const batch b = random_batch(350, {.curves = 30, .max_points = 40, .samples_per_segment = 7});
  eval_options o;
  o.derivatives = 2;
  o.max_chunk_segments = 5;
  const samples texel = gpu(output_binding::texel_buffer)->evaluate(b, o);
  const samples cpu = make_cpu_evaluator()->evaluate(b, o);
  EXPECT_LE(compare(b, cpu, texel).max_ulps, gpu_ulp_budget);
  std::uint64_t& align = detail::state_of(*ctx_).info.limits.min_storage_buffer_offset_alignment;
  const std::uint64_t device_align = align;
  for (const auto& [path, a] : {std::pair{output_binding::storage_buffer, device_align},
                                std::pair{output_binding::storage_buffer, std::uint64_t{64}},
                                std::pair{output_binding::storage_buffer, std::uint64_t{256}},
                                std::pair{output_binding::storage_buffer_64, std::uint64_t{256}}}) {
    if (a < device_align) continue;
    if (path == output_binding::storage_buffer_64 && !detail::state_of(*ctx_).int64) continue;
    align = a;
    auto e = gpu(path);
    const samples storage = e->evaluate(b, o);
    EXPECT_GT(e->last_stats().chunks, 10u);
    EXPECT_TRUE(same_bits(storage.position, texel.position)) << to_string(path) << ", alignment " << a;
    EXPECT_TRUE(same_bits(storage.derivative, texel.derivative)) << to_string(path) << ", alignment " << a;
    EXPECT_TRUE(same_bits(storage.second, texel.second)) << to_string(path) << ", alignment " << a;
    // Through the engine's own buffers too (a sink that offers no arrays).
    recording_sink sink;
    e->evaluate(b, o, sink);
    EXPECT_TRUE(same_bits(sink.out.position, texel.position)) << to_string(path) << ", alignment " << a;
  }
  align = device_align;
}

TEST_F(Engine, ReportsKernelTimeFromTimestamps) {
  auto e = gpu();
  e->evaluate(random_batch(340, {.curves = 50}));
  const eval_stats& s = e->last_stats();
  if (ctx_->device().limits.timestamps) {
    EXPECT_GT(s.device_seconds, 0.0);
    EXPECT_LE(s.device_seconds, s.wall_seconds);
  } else {
    EXPECT_LT(s.device_seconds, 0.0);
  }
  EXPECT_GT(s.samples, 0u);
}

TEST(Devices, ListsAtLeastOneUsableDeviceAndOneDefault) {
  std::string why;
  const auto devices = list_devices(&why);
  ASSERT_FALSE(devices.empty()) << why;
  int defaults = 0;
  for (const device_info& d : devices) {
    defaults += d.is_default;
    EXPECT_FALSE(d.name.empty());
    EXPECT_GT(d.limits.max_texel_buffer_elements, 0u);
    EXPECT_GT(d.limits.max_compute_work_group_count[0], 0u);
    EXPECT_FALSE(d.heaps.empty());
  }
  EXPECT_EQ(defaults, 1);
}

TEST(Devices, ParsesDeviceChoices) {
  EXPECT_EQ(parse_device_choice("auto"), std::nullopt);
  EXPECT_EQ(parse_device_choice("gpu"), std::nullopt);
  EXPECT_EQ(parse_device_choice("gpu:2"), 2u);
  EXPECT_EQ(parse_device_choice("0"), 0u);
  for (const char* bad : {"gpu:", "gpu:x", "-1", "cpu0", "gpu:1:2"}) {
    EXPECT_THROW(parse_device_choice(bad), input_error) << bad;
  }
}

TEST(Devices, AMissingDeviceIndexIsAClearError) {
  context_options o;
  o.device = 999u;
  try {
    context::create(o);
    FAIL();
  } catch (const input_error& e) {
    EXPECT_NE(std::string(e.what()).find("device 999 does not exist"), std::string::npos) << e.what();
  }
}

// Sets an environment variable for one scope.
class scoped_env {
 public:
  scoped_env(const char* name, const char* value) : name_(name) { ::setenv(name, value, 1); }
  ~scoped_env() { ::unsetenv(name_); }
  scoped_env(const scoped_env&) = delete;
  scoped_env& operator=(const scoped_env&) = delete;

 private:
  const char* name_;
};

TEST(Devices, TheEnvironmentVariablePicksTheDevice) {
  scoped_env env("VKINTERP_DEVICE", "gpu:999");
  EXPECT_THROW(context::create(), input_error);
  ::setenv("VKINTERP_DEVICE", "cpu", 1);  // the guard unsets it
  std::string why;
  EXPECT_EQ(context::create({}, &why), nullptr);
  EXPECT_NE(why.find("CPU reference"), std::string::npos);
  ::setenv("VKINTERP_DEVICE", "gpu:0", 1);
  auto ctx = context::create();
  ASSERT_TRUE(ctx);
  EXPECT_EQ(ctx->device().index, 0u);
}

TEST(Devices, MessagesDuringDestructionReachTheCallback) {
  // A Vulkan object left alive makes the layer report it while the device is destroyed; the
  // callback and the message store must still exist then.
  auto messages = std::make_shared<std::vector<std::string>>();
  {
    context_options o;
    o.validation = true;
    o.validation_callback = [messages](const std::string& m) { messages->push_back(m); };
    auto ctx = context::create(o);
    ASSERT_TRUE(ctx);
    detail::context_state& st = detail::state_of(*ctx);
    VkBufferCreateInfo info{VK_STRUCTURE_TYPE_BUFFER_CREATE_INFO};
    info.size = 64;
    info.usage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
    VkBuffer leaked = VK_NULL_HANDLE;
    // The driver's memory for the buffer is never freed, on purpose: not a leak to report.
#if defined(VKINTERP_TEST_ASAN)
    __lsan_disable();
#endif
    const VkResult created = st.vk.vkCreateBuffer(st.device, &info, nullptr, &leaked);
#if defined(VKINTERP_TEST_ASAN)
    __lsan_enable();
#endif
    ASSERT_EQ(created, VK_SUCCESS);
  }
  ASSERT_FALSE(messages->empty());
  EXPECT_NE(messages->front().find("VkBuffer"), std::string::npos) << messages->front();
}

TEST(Errors, VulkanErrorsNameTheCallAndTheResult) {
  const vulkan_error e("vkQueueSubmit", VK_ERROR_DEVICE_LOST);
  EXPECT_STREQ(e.what(), "vkQueueSubmit failed: VK_ERROR_DEVICE_LOST");
  EXPECT_EQ(e.result(), VK_ERROR_DEVICE_LOST);
  EXPECT_EQ(result_name(static_cast<VkResult>(-12345)), "VkResult(-12345)");
}

}  // namespace
}  // namespace vkinterp::test
