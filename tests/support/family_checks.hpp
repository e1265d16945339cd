#pragma once
// Helpers of the family tests: evaluate on one back end, row ranges of each curve, and the
// one-sided limits at the joints.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <future>
#include <string>
#include <thread>

#include "support/check.hpp"
#include "support/random_batch.hpp"
#include "vkinterp/error.hpp"
#include "vkinterp/evaluator.hpp"

namespace vkinterp::test {

inline samples evaluate(evaluator& e, const batch& b, int derivatives) {
  eval_options o;
  o.derivatives = derivatives;
  return e.evaluate(b, o);
}

// What a curve is, for a failure message.
inline std::string describe(const curve& c) {
  std::string out = std::string(to_string(c.type)) + (c.closed ? " closed" : " open") + ", end " +
                    std::string(to_string(c.end)) + ", " + std::to_string(c.point_count()) + " points, " +
                    std::to_string(c.components) + " components";
  if (!c.x.empty()) out += ", x from " + std::to_string(c.x.front()) + " period " + std::to_string(c.period);
  if (!c.at_x.empty())
    out += ", " + std::to_string(c.at_x.size()) + " at_x, extrapolate " + std::string(to_string(c.extrapolate));
  if (!c.at.empty()) out += ", " + std::to_string(c.at.size()) + " at";
  return out;
}

// Every family evaluated on `e` stays within the budgets of the double reference.
inline void expect_matches_reference(evaluator& e, curve_type type, std::uint32_t seed, std::size_t curves = 30) {
  batch_shape shape = every_family(curves, true);
  shape.types = {type};
  const batch b = random_batch(seed, shape);
  const samples s = evaluate(e, b, 2);
  const deviation d = deviation_from_reference(b, s, true);
  EXPECT_LE(d.position_ulps, position_budget) << to_string(type) << " seed " << seed << ": row " << d.worst_row
                                              << " of curve " << batch_layout(b).curve_of_sample(d.worst_row) << ": "
                                              << describe(b.curves[batch_layout(b).curve_of_sample(d.worst_row)]);
  EXPECT_LE(d.derivative_ulps, derivative_budget) << to_string(type) << " seed " << seed;
  EXPECT_LE(d.second_ulps, second_budget) << to_string(type) << " seed " << seed;
}

// Every sample of every curve of `b` (S per segment or explicit) lies in the closed range of its
// segment's two points, compared as floats with no tolerance: the monotone family's bound.
inline void expect_within_segment_ranges(const batch& b, const samples& s, const std::string& what) {
  std::uint64_t row = 0;
  for (std::size_t i = 0; i < b.curves.size(); ++i) {
    const curve& c = b.curves[i];
    const std::uint64_t segments = c.segment_count();
    for (std::uint64_t q = 0; q < c.sample_count(); ++q) {
      // The segment of sample q: q / S, the last sample closing the last segment; or
      // min(floor(at), segments - 1) (docs/JOB_FORMAT.md).
      const std::uint64_t j =
          c.explicit_samples()
              ? std::min<std::uint64_t>(static_cast<std::uint64_t>(std::floor(std::max(c.at[q], 0.0))), segments - 1)
              : std::min<std::uint64_t>(q / c.samples_per_segment, segments - 1);
      for (std::uint32_t k = 0; k < c.components; ++k) {
        const float a = c.points[j * c.components + k], z = c.points[((j + 1) % c.point_count()) * c.components + k];
        const float v = s.position[row + q][k];
        ASSERT_TRUE(v >= std::min(a, z) && v <= std::max(a, z))
            << what << ": curve " << i << " segment " << j << " sample " << q << " component " << k << ": " << v
            << " outside [" << std::min(a, z) << ", " << std::max(a, z) << "]";
      }
    }
    row += c.sample_count();
  }
}

// Starts an evaluation on another thread that waits in its sink, then calls evaluate() and
// arc_lengths() on this one: both must throw input_error naming the rule, the first call must
// finish with every row, and the evaluator must work afterwards.
inline void expect_one_call_at_a_time(evaluator& e) {
  const batch b = random_batch(77, every_family(10));
  struct waiting_sink final : sample_sink {
    std::promise<void> entered;
    std::shared_future<void> release;
    std::uint64_t rows = 0;
    void consume(std::uint64_t, std::uint64_t count, const sample_columns&) override {
      if (rows == 0) {
        entered.set_value();
        release.wait();
      }
      rows += count;
    }
  } sink;
  std::promise<void> release;
  sink.release = release.get_future().share();
  std::future<void> entered = sink.entered.get_future();
  std::thread first([&] { e.evaluate(b, {}, sink); });
  entered.wait();
  for (const bool lengths : {false, true}) {
    try {
      if (lengths) {
        e.arc_lengths(b);
      } else {
        e.evaluate(b);
      }
      ADD_FAILURE() << "a second call while one runs was accepted";
    } catch (const input_error& err) {
      EXPECT_NE(std::string(err.what()).find("the evaluator is already running a call"), std::string::npos)
          << err.what();
    }
  }
  release.set_value();
  first.join();
  EXPECT_EQ(sink.rows, batch_layout(b).total_samples());
  EXPECT_EQ(e.evaluate(b).position.size(), batch_layout(b).total_samples());
}

// A curve sampled at the joints from both sides: at s = j - h and s = j, j = 1..segments-1 (and
// the wrap-around joint of a closed curve as s = segments - h and s = 0).
inline curve joint_probe(curve c, double h) {
  c.at.clear();
  c.arc_length_samples = 0;
  const auto segments = static_cast<double>(c.segment_count());
  for (double j = 1; j < segments; ++j) {
    c.at.push_back(j - h);
    c.at.push_back(j);
  }
  if (c.closed) {
    c.at.push_back(segments - h);
    c.at.push_back(0);
  }
  return c;
}

}  // namespace vkinterp::test
