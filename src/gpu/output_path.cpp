// The output path timed once per context: each build the device can run, on one job.
#include <algorithm>
#include <chrono>
#include <memory>
#include <vector>

#include "gpu/vulkan_evaluator.hpp"

namespace vkinterp::gpu {

// The kernel time of a uniform Catmull-Rom job (S = 8, 3-D, 64 curves of 1024 segments: half a
// million rows) on an engine of each output path the device can run, best of three warm runs
// each, the paths taking turns (a shared machine's speed drifts); the fastest path.
detail::output_binding measure_output(const std::shared_ptr<context>& ctx) {
  batch b;
  for (std::uint32_t c = 0; c < 64; ++c) {
    curve cv;
    cv.samples_per_segment = 8;
    cv.points.resize(3 * 1025);
    for (std::size_t i = 0; i < cv.points.size(); ++i) {
      cv.points.own()[i] = static_cast<float>((i * 2654435761u + c) % 1000) * 0.01f;
    }
    b.curves.push_back(std::move(cv));
  }
  std::vector<detail::output_binding> paths = {detail::output_binding::texel_buffer,
                                               detail::output_binding::storage_buffer};
  if (detail::state_of(*ctx).int64) paths.push_back(detail::output_binding::storage_buffer_64);
  std::vector<double> best(paths.size(), 1e300);
  const std::uint64_t rows = batch_layout(b).total_samples();
  samples out;
  std::vector<std::unique_ptr<vulkan_evaluator>> engines;
  for (const detail::output_binding p : paths)
    engines.push_back(std::make_unique<vulkan_evaluator>(ctx, gpu_options{}, p));
  for (int rep = 0; rep < 4; ++rep) {
    for (std::size_t k = 0; k < paths.size(); ++k) {
      samples_sink sink(out, rows, 0);
      const auto t0 = std::chrono::steady_clock::now();
      engines[k]->evaluate(b, {}, sink);
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double device = engines[k]->last_stats().device_seconds;
      if (rep > 0) best[k] = std::min(best[k], device > 0 ? device : wall);  // the first compiles
    }
  }
  return paths[static_cast<std::size_t>(std::min_element(best.begin(), best.end()) - best.begin())];
}

}  // namespace vkinterp::gpu
