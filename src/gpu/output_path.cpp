// The output path timed once per context: each build the device can run, on one job.
#include <algorithm>
#include <chrono>
#include <memory>
#include <vector>

#include "gpu/output_path.hpp"

#include <fmt/format.h>

#include "gpu/context_state.hpp"
#include "gpu/vulkan_evaluator.hpp"
#include "vkinterp/error.hpp"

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

detail::output_binding chosen_output(const std::shared_ptr<context>& ctx, output_binding asked, const char* caller,
                                     std::uint32_t file_tuning) {
  detail::context_state& st = detail::state_of(*ctx);
  switch (asked) {
    case output_binding::texel_buffer:
      return detail::output_binding::texel_buffer;
    case output_binding::storage_buffer:
      return detail::output_binding::storage_buffer;
    case output_binding::storage_buffer_64:
      if (!st.int64) {
        throw input_error(
            fmt::format("{}: output_binding storage_buffer_64 needs the shaderInt64 feature, which "
                        "device '{}' {}",
                        caller, st.info.name, st.borrowed ? "was not created with" : "does not have"));
      }
      return detail::output_binding::storage_buffer_64;
    case output_binding::measured:
      break;
  }
  std::lock_guard lock(st.tuning_mutex);
  // A path this context cannot run (64-bit words without shaderInt64) is measured again.
  if (st.measured_output == 0 && file_tuning != 0 &&
      (file_tuning != detail::tuning_of(detail::output_binding::storage_buffer_64) || st.int64)) {
    st.measured_output = static_cast<std::uint8_t>(file_tuning);
  }
  if (st.measured_output == 0) st.measured_output = static_cast<std::uint8_t>(detail::tuning_of(measure_output(ctx)));
  return detail::binding_of_tuning(st.measured_output);
}

}  // namespace vkinterp::gpu
