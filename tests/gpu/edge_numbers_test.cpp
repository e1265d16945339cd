// Numbers at the edges: huge coordinates, denormals, tiny knot intervals and points that nearly
// coincide, for every family and parameterization, on the CPU reference and the device. The
// inputs are finite, so the outputs (positions and both derivatives, arc lengths) must be too,
// or the curve must be refused with a message naming it.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "support/gpu_fixture.hpp"
#include "support/random_batch.hpp"
#include "vkinterp/vkinterp.hpp"

namespace vkinterp::test {
namespace {

class EdgeNumbers : public gpu_test {};

struct edge_case {
  const char* name;
  std::vector<float> points;  // 2-D
};

std::vector<edge_case> edge_cases() {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> unit(-1.0f, 1.0f);
  std::vector<edge_case> cases;
  const auto scaled = [&](const char* name, float scale) {
    edge_case c{name, {}};
    for (int i = 0; i < 12; ++i) c.points.push_back(unit(rng) * scale);
    cases.push_back(c);
  };
  scaled("huge (1e30)", 1e30f);
  scaled("large (1e18, squares overflow)", 1e18f);
  scaled("denormal (1e-40)", 1e-40f);
  scaled("tiny (1e-20, squares underflow)", 1e-20f);
  // Tiny knot intervals among ordinary ones, and points one ULP apart.
  const float one_up = std::nextafter(1.0f, 2.0f);
  cases.push_back({"tiny intervals", {0, 0, 1e-30f, 0, 1, 1, 1, 1 + 1e-30f, 2, 0, 3, 1}});
  cases.push_back({"one ULP apart", {1, 1, one_up, 1, one_up, one_up, 3, 2, 3, std::nextafter(2.0f, 3.0f), 5, 0}});
  cases.push_back({"mixed scales", {0, 0, 1e-38f, 1e-38f, 1e20f, -1e20f, 1e20f, 1e-20f, -1e25f, 0, 1e-45f, 1}});
  return cases;
}

std::vector<curve> curves_for(const edge_case& e) {
  std::vector<curve> out;
  const auto add = [&](curve_type type, float exponent, bool closed) {
    curve c;
    c.type = type;
    c.components = 2;
    c.points = e.points;
    c.exponent = exponent;
    c.closed = closed;
    c.samples_per_segment = 7;
    if (type == curve_type::hermite) {
      c.tangents.resize(c.points.size());
      for (std::size_t i = 0; i < c.points.size(); ++i) c.tangents.own()[i] = c.points[(i + 2) % c.points.size()];
    }
    if (type == curve_type::kochanek_bartels) c.tcb.assign(3 * c.point_count(), 0.25f);
    if (type == curve_type::matrix) {
      c.matrix = {-0.5f, 1.5f, -1.5f, 0.5f, 1, -2.5f, 2, -0.5f, -0.5f, 0, 0.5f, 0, 0, 1, 0, 0};
    }
    out.push_back(c);
  };
  for (float exponent : {0.0f, 0.5f, 1.0f}) {
    add(curve_type::cardinal, exponent, false);
    add(curve_type::cardinal, exponent, true);
  }
  for (curve_type t : families_where([](const family_traits& f) { return f.type != curve_type::cardinal; })) {
    add(t, 0.0f, false);
  }
  add(curve_type::natural, 0.0f, true);
  return out;
}

// The first value that is not finite in the samples, or an empty string.
std::string first_non_finite(const samples& s) {
  for (std::size_t i = 0; i < s.position.size(); ++i) {
    for (int k = 0; k < 4; ++k) {
      if (!std::isfinite(s.position[i][k])) return "position row " + std::to_string(i);
      if (!s.derivative.empty() && !std::isfinite(s.derivative[i][k])) return "derivative row " + std::to_string(i);
      if (!s.second.empty() && !std::isfinite(s.second[i][k])) {
        return "second derivative row " + std::to_string(i);
      }
    }
  }
  return {};
}

TEST_F(EdgeNumbers, FiniteInputsGiveFiniteOutputsOrAClearRefusal) {
  auto gpu_eval = gpu();
  auto cpu_eval = make_cpu_evaluator();
  eval_options o;
  o.derivatives = 2;
  int evaluated = 0, refused = 0;
  for (const edge_case& e : edge_cases()) {
    for (const curve& c : curves_for(e)) {
      const std::string what = std::string(e.name) + ", " + std::string(to_string(c.type)) +
                               (c.type == curve_type::cardinal ? " exponent " + std::to_string(c.exponent) : "") +
                               (c.closed ? " closed" : "");
      batch b;
      b.curves.push_back(c);
      try {
        validate(b);
      } catch (const input_error& error) {
        ++refused;
        EXPECT_NE(std::string(error.what()).find("curve 0"), std::string::npos) << what << ": " << error.what();
        continue;
      }
      ++evaluated;
      for (evaluator* ev : {cpu_eval.get(), static_cast<evaluator*>(gpu_eval.get())}) {
        const samples s = ev->evaluate(b, o);
        EXPECT_EQ(first_non_finite(s), "") << what << " on " << ev->name();
        for (const arc_length& l : ev->arc_lengths(b)) {
          EXPECT_TRUE(std::isfinite(l.length) && std::isfinite(l.error_bound)) << what << " on " << ev->name();
        }
      }
    }
  }
  EXPECT_GT(evaluated, 50);
  RecordProperty("evaluated", evaluated);
  RecordProperty("refused", refused);
}

}  // namespace
}  // namespace vkinterp::test
