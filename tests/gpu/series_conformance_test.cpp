// Series on one abscissa (evaluator::evaluate_series) on the device against the CPU reference:
// every family, derivative and extrapolation, in one chunk and in many; the bits are the CPU's
// on a CPU-type device (lavapipe), within gpu_ulp_budget of scale elsewhere.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "gpu/context_state.hpp"
#include "support/gpu_fixture.hpp"
#include "support/series_batch.hpp"
#include "vkinterp/error.hpp"

namespace vkinterp::test {
namespace {

class SeriesGpu : public gpu_test {
 protected:
  static std::vector<float> run(evaluator& e, const batch& b, int nu, std::uint64_t budget) {
    std::vector<float> out(b.curves.size() * b.curves[0].at_x.size(), -1.0f);
    eval_options o;
    o.derivatives = nu;
    o.memory_budget = budget;
    e.evaluate_series(b, o, out.data());
    return out;
  }
  // The largest difference in ULPs of the largest |value|.
  static double ulps_of_scale(const std::vector<float>& a, const std::vector<float>& b) {
    double gap = 0, scale = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      gap = std::max(gap, std::fabs(static_cast<double>(a[i]) - b[i]));
      scale = std::max(scale, std::fabs(static_cast<double>(b[i])));
    }
    return gap / (scale * 0x1p-23);
  }
};

TEST_F(SeriesGpu, EveryFamilyAndExtrapolationMatchesTheCpuInOneChunkAndInMany) {
  auto g = gpu();
  auto cpu = make_cpu_evaluator();
  const bool cpu_device = ctx_->device().type == VK_PHYSICAL_DEVICE_TYPE_CPU;
  std::uint32_t seed = 200;
  for (const series_shape& f : series_families()) {
    for (const extrapolation ex : {extrapolation::cubic, extrapolation::clamp, extrapolation::linear}) {
      series_shape s = f;
      s.extrapolate = ex;
      s.count = 300, s.points = 50, s.queries = 130;
      const batch b = series_batch(++seed, s);
      for (int nu = 0; nu <= 2; ++nu) {
        const std::vector<float> want = run(*cpu, b, nu, 0);
        // Default budget: one chunk. 32 KiB: a few dozen series a chunk.
        for (const std::uint64_t budget : {0ull, 32ull << 10}) {
          const std::vector<float> got = run(*g, b, nu, budget);
          const std::string what = std::string(to_string(f.type)) + " " + std::string(to_string(ex)) + " nu " +
                                   std::to_string(nu) + " budget " + std::to_string(budget);
          if (cpu_device) {
            EXPECT_EQ(got, want) << what;
          } else {
            EXPECT_LE(ulps_of_scale(got, want), gpu_ulp_budget) << what;
          }
          EXPECT_EQ(g->last_stats().chunks, budget ? 10u : 1u) << what;
          EXPECT_EQ(g->last_stats().samples, want.size()) << what;
        }
      }
    }
  }
}

TEST_F(SeriesGpu, SeriesBeyondTheBudgetTakeTheBatchPath) {
  auto g = gpu();
  auto cpu = make_cpu_evaluator();
  series_shape s;
  s.type = curve_type::pchip, s.count = 8, s.points = 4000, s.queries = 50;
  const batch b = series_batch(300, s);
  // 16 KiB holds no series of 4,000 points (their values and slopes take 32,000 bytes): the
  // batch path evaluates them, in its own chunks.
  const std::vector<float> got = run(*g, b, 1, 16 << 10);
  eval_options o;
  o.derivatives = 1;
  std::vector<float> want;
  for (const glm::vec4& v : cpu->evaluate(b, o).derivative) want.push_back(v.x);
  EXPECT_LE(ulps_of_scale(got, want), gpu_ulp_budget);
  EXPECT_GT(g->last_stats().chunks, 1u);
}

// Prepared series (prepare_series) on the device: the CPU's bits for each query set on a
// CPU-type device, in one chunk and in many; beyond the budget the batch path, from the
// preparation's own copy of the values.
TEST_F(SeriesGpu, PreparedSeriesMatchTheCpuAndTakeTheBatchPathBeyondTheBudget) {
  auto g = gpu();
  auto cpu = make_cpu_evaluator();
  const bool cpu_device = ctx_->device().type == VK_PHYSICAL_DEVICE_TYPE_CPU;
  std::uint32_t seed = 320;
  for (const curve_type type : {curve_type::natural, curve_type::pchip, curve_type::hermite}) {
    series_shape s;
    s.type = type, s.count = 300, s.points = 50, s.queries = 130;
    const batch b = series_batch(++seed, s);
    const std::optional<prepared_series> p = prepare_series(b);
    ASSERT_TRUE(p);
    const std::vector<double> other = series_batch(++seed, s).curves[0].at_x.to_vector();
    for (const std::vector<double>& queries : {b.curves[0].at_x.to_vector(), other}) {
      for (const std::uint64_t budget : {0ull, 32ull << 10}) {
        eval_options o;
        o.derivatives = 1;
        o.memory_budget = budget;
        std::vector<float> got(b.curves.size() * queries.size()), want(got.size());
        g->evaluate_series(*p, queries, extrapolation::cubic, o, got.data());
        EXPECT_EQ(g->last_stats().chunks, budget ? 10u : 1u);
        cpu->evaluate_series(*p, queries, extrapolation::cubic, o, want.data());
        if (cpu_device) {
          EXPECT_EQ(got, want) << to_string(type) << " budget " << budget;
        } else {
          EXPECT_LE(ulps_of_scale(got, want), gpu_ulp_budget) << to_string(type) << " budget " << budget;
        }
      }
    }
  }
  for (const curve_type type : {curve_type::pchip, curve_type::natural, curve_type::hermite}) {
    series_shape s;
    s.type = type, s.count = 8, s.points = 4000, s.queries = 50;
    const batch b = series_batch(330, s);
    const std::optional<prepared_series> p = prepare_series(b);
    ASSERT_TRUE(p);
    eval_options o;
    o.derivatives = 1;
    o.memory_budget = 16 << 10;  // no series fits: the batch path, in its own chunks
    std::vector<float> got(s.count * s.queries);
    g->evaluate_series(*p, b.curves[0].at_x.span(), b.curves[0].extrapolate, o, got.data());
    EXPECT_GT(g->last_stats().chunks, 1u) << to_string(type);
    // The CPU reference's batch path on the same curves; a natural curve's fallback takes the
    // slopes its preparation solved, as a hermite curve: those slopes, the prepared d/dx at the
    // knots (exactly: the weights there are 0, 0, 1 and 0), are its tangents.
    batch same = b;
    if (type == curve_type::natural) {
      const std::vector<double> knots = b.curves[0].x.to_vector();
      std::vector<float> slopes(s.count * s.points);
      cpu->evaluate_series(*p, knots, extrapolation::cubic, o, slopes.data());
      for (std::size_t i = 0; i < same.curves.size(); ++i) {
        curve& c = same.curves[i];
        c.type = curve_type::hermite;
        c.end = c.end_last = end_condition::automatic;
        c.end_tangents.clear();
        c.end_second.clear();
        c.tangents =
            values<float>(std::vector<float>(slopes.begin() + i * s.points, slopes.begin() + (i + 1) * s.points));
      }
    }
    std::vector<float> want;
    for (const glm::vec4& v : cpu->evaluate(same, o).derivative) want.push_back(v.x);
    EXPECT_LE(ulps_of_scale(got, want), gpu_ulp_budget) << to_string(type);
  }
}

// Where the device imports host memory, series in one chunk are read and written in place: the
// engine's buffers do not grow to hold them.
TEST_F(SeriesGpu, SeriesInOneChunkAreReadAndWrittenInPlace) {
  if (!detail::state_of(*ctx_).host_import) GTEST_SKIP() << "the device does not import host memory";
  auto g = gpu();
  series_shape s;
  s.type = curve_type::pchip, s.count = 400, s.points = 500, s.queries = 300;
  const batch b = series_batch(340, s);
  const std::optional<prepared_series> p = prepare_series(b);
  ASSERT_TRUE(p);
  std::vector<float> out(s.count * s.queries);
  for (int prepared = 0; prepared < 2; ++prepared) {
    if (prepared) {
      g->evaluate_series(*p, b.curves[0].at_x.span(), b.curves[0].extrapolate, {}, out.data());
    } else {
      g->evaluate_series(b, {}, out.data());
    }
    EXPECT_EQ(g->last_stats().chunks, 1u);
    // The values alone would take 800 KB, the results 480 KB.
    EXPECT_LT(g->last_stats().buffer_bytes, s.count * s.queries * sizeof(float)) << prepared;
  }
}

TEST_F(SeriesGpu, ACancelledEvaluationThrowsBetweenChunks) {
  auto g = gpu();
  series_shape s;
  s.count = 300, s.points = 50, s.queries = 130;
  const batch b = series_batch(310, s);
  std::vector<float> out(b.curves.size() * s.queries);
  const std::atomic<bool> cancel{true};
  eval_options o;
  o.cancel = &cancel;
  o.memory_budget = 32 << 10;
  EXPECT_THROW(g->evaluate_series(b, o, out.data()), cancelled_error);
  // The engine goes on: the next evaluation is whole.
  EXPECT_EQ(run(*g, b, 0, 0), run(*make_cpu_evaluator(), b, 0, 0));
}

}  // namespace
}  // namespace vkinterp::test
