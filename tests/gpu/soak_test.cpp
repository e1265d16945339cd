// Soak: a thousand jobs through the library, spline evaluations, submitted jobs and image jobs on
// one engine each and engines made and dropped, with the resident memory and the live device
// memory allocations measured before and after: both must stay level once the engines have grown
// their buffers.
#include <gtest/gtest.h>

#include <malloc.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <random>

#include "support/gpu_fixture.hpp"
#include "support/sanitizers.hpp"
#include "vkinterp/vkinterp.hpp"

#ifdef VKINTERP_TEST_ASAN
// The sanitizer allocator's count of bytes the program holds (sanitizer/allocator_interface.h,
// which GCC does not ship).
extern "C" std::size_t __sanitizer_get_current_allocated_bytes();
#endif

namespace vkinterp::test {
namespace {

class Soak : public gpu_test {};

// vkAllocateMemory calls minus vkFreeMemory calls through the context's table while counted: on
// a GPU, device memory is not in the host allocator's figures.
std::atomic<long> live_allocations{0};
PFN_vkAllocateMemory real_allocate = nullptr;
PFN_vkFreeMemory real_free = nullptr;

VKAPI_ATTR VkResult VKAPI_CALL counted_allocate(VkDevice device, const VkMemoryAllocateInfo* info,
                                                const VkAllocationCallbacks* callbacks, VkDeviceMemory* memory) {
  const VkResult r = real_allocate(device, info, callbacks, memory);
  if (r == VK_SUCCESS) ++live_allocations;
  return r;
}

VKAPI_ATTR void VKAPI_CALL counted_free(VkDevice device, VkDeviceMemory memory,
                                        const VkAllocationCallbacks* callbacks) {
  if (memory != VK_NULL_HANDLE) --live_allocations;
  real_free(device, memory, callbacks);
}

// Counts for its lifetime on `ctx`'s table, then puts the real entries back.
class counting_allocations {
 public:
  explicit counting_allocations(context& ctx) : vk_(detail::state_of(ctx).vk) {
    real_allocate = vk_.vkAllocateMemory;
    real_free = vk_.vkFreeMemory;
    vk_.vkAllocateMemory = counted_allocate;
    vk_.vkFreeMemory = counted_free;
  }
  ~counting_allocations() {
    vk_.vkAllocateMemory = real_allocate;
    vk_.vkFreeMemory = real_free;
  }
  counting_allocations(const counting_allocations&) = delete;
  counting_allocations& operator=(const counting_allocations&) = delete;

 private:
  detail::vk_dispatch& vk_;
};

// The process's resident set, in bytes (/proc/self/statm).
std::uint64_t resident_bytes() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (!f) return 0;
  unsigned long long size = 0, resident = 0;
  const int n = std::fscanf(f, "%llu %llu", &size, &resident);
  std::fclose(f);
  return n == 2 ? resident * static_cast<std::uint64_t>(::sysconf(_SC_PAGESIZE)) : 0;
}

// The bytes of memory the program holds from the allocator: every malloc, new and driver
// allocation still live (lavapipe's device memory included). Under AddressSanitizer its
// allocator's count; elsewhere glibc's (in use in the heap, plus mmapped blocks). The resident
// set is bounded too, more loosely: transparent huge pages and per-thread arenas move it by
// megabytes without a leak (khugepaged may collapse pages at any moment).
std::uint64_t held_bytes() {
#ifdef VKINTERP_TEST_ASAN
  return __sanitizer_get_current_allocated_bytes();
#else
  const struct mallinfo2 m = ::mallinfo2();
  return m.uordblks + m.hblkhd;
#endif
}

batch job(std::mt19937& rng) {
  std::uniform_real_distribution<float> coord(-5, 5);
  std::uniform_int_distribution<int> points(2, 40), family(0, 7);
  batch b;
  for (int k = 0; k < 4; ++k) {
    curve c;
    c.type = static_cast<curve_type>(family(rng));
    c.components = 3;
    c.samples_per_segment = 9;
    const int n = c.type == curve_type::bspline || c.type == curve_type::matrix ? 4 + points(rng) : points(rng);
    for (int i = 0; i < 3 * n; ++i) c.points.push_back(coord(rng));
    if (c.type == curve_type::hermite) c.tangents = c.points;
    if (c.type == curve_type::kochanek_bartels) c.tcb.assign(3 * static_cast<std::size_t>(n), 0.1f);
    if (c.type == curve_type::matrix)
      c.matrix = {-0.5f, 1.5f, -1.5f, 0.5f, 1, -2.5f, 2, -0.5f, -0.5f, 0, 0.5f, 0, 0, 1, 0, 0};
    b.curves.push_back(std::move(c));
  }
  return b;
}

TEST_F(Soak, AThousandJobsKeepTheResidentMemoryLevel) {
  std::mt19937 rng(17);
  auto gpu_eval = gpu();
  auto images = make_gpu_image_engine(ctx_);
  gradient_spec g;
  g.stops = parse_stops("0:#1a2a6c,0.3:#b21f1f,0.35:#fdbb2d,1:#fdfdfd");
  g.width = 256;
  g.height = 16;
  image in{16, 16, 8, std::vector<std::uint16_t>(16 * 16 * 4, 200)};
  upscale_spec up;
  up.scale = 3;
  eval_options o;
  o.derivatives = 1;
  const auto round = [&](int i) {
    const batch b = job(rng);
    const samples s = gpu_eval->evaluate(b, o);
    ASSERT_EQ(s.position.size(), batch_layout(b).total_samples());
    if (i % 4 == 1) {  // through submit(), whose finished jobs' buffers serve later ones
      ASSERT_EQ(gpu_eval->submit(b, o).get().position.size(), s.position.size());
    }
    if (i % 4 == 0) {
      ASSERT_EQ(images->gradient(g).pixels.rgba.size(), 256u * 16 * 4);
    }
    if (i % 4 == 2) {
      ASSERT_EQ(images->upscale(in, up).pixels.width, 48u);
    }
    if (i % 50 == 0) {  // engines made and dropped
      make_gpu_evaluator(ctx_)->evaluate(b);
      make_gpu_image_engine(ctx_)->gradient(g);
    }
  };
  const counting_allocations counting(*ctx_);
  for (int i = 0; i < 100; ++i) round(i);  // warm: pipelines, buffers at their size
  const std::uint64_t before = held_bytes();
  const std::uint64_t resident_before = resident_bytes();
  const long live_before = live_allocations.load();
  for (int i = 0; i < 1000; ++i) round(i);
  const std::uint64_t after = held_bytes();
  const std::uint64_t resident_after = resident_bytes();
  // The engine keeps at most gpu_options::reused_jobs (4) finished jobs' sets of 2 allocations
  // (4 when staged); a leak of one allocation per job would be hundreds.
  const long kept = 4 * (gpu_eval->uses_staging() ? 4 : 2);
  EXPECT_LE(live_allocations.load(), live_before + kept) << "device memory allocations still live";
  RecordProperty("live_allocations_before", static_cast<int>(live_before));
  RecordProperty("live_allocations_after", static_cast<int>(live_allocations.load()));
  ASSERT_GT(before, 0u);
  RecordProperty("held_before_kib", static_cast<int>(before / 1024));
  RecordProperty("held_after_kib", static_cast<int>(after / 1024));
  RecordProperty("resident_before_kib", static_cast<int>(resident_before / 1024));
  RecordProperty("resident_after_kib", static_cast<int>(resident_after / 1024));
  // A leak of one buffer or pipeline per job would be megabytes here. Measured on the resident
  // set: 2.4 MiB over the first 1000 jobs, 1.2 MiB over the next 3500 (the validation layer's and
  // the allocator's bookkeeping levelling off), and once 18 MiB on a loaded machine with the held
  // bytes level.
  EXPECT_LT(after, before + (4u << 20)) << "held " << before / 1024 << " KiB -> " << after / 1024 << " KiB";
#ifndef VKINTERP_TEST_ASAN  // where the quarantine fills the resident set by design
  EXPECT_LT(resident_after, resident_before + (48u << 20))
      << "resident " << resident_before / 1024 << " KiB -> " << resident_after / 1024 << " KiB";
#endif
}

}  // namespace
}  // namespace vkinterp::test
