// Frames along curves from the Vulkan engine's rows against the same from the CPU reference's,
// under validation: every family, 2 and 3 components, open and closed, explicit parameters and
// abscissae, both frame types. The frames are computed on the host from the rows either back end
// gives; where those rows are alike (lavapipe) the frames are too.
#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include "support/gpu_fixture.hpp"
#include "support/random_batch.hpp"
#include "vkinterp/frames.hpp"

namespace vkinterp::test {
namespace {

class FramesGpu : public gpu_test {};

TEST_F(FramesGpu, EveryFamilyMatchesTheCpu) {
  if (!ctx_) GTEST_SKIP() << why_;
  batch_shape shape = every_family(60, true);
  shape.min_components = 2;
  shape.max_components = 3;
  shape.closed_fraction = 0.3;
  shape.at_fraction = 0.2;
  shape.abscissa_fraction = 0.3;
  const batch b = random_batch(7, shape);
  const auto cpu = make_cpu_evaluator();
  const auto gpu_engine = gpu();
  const bool identical_rows =
      compare(b, cpu->evaluate(b, {.derivatives = 2}), gpu_engine->evaluate(b, {.derivatives = 2})).max_ulps == 0;
  for (const frame_type type : {frame_type::rotation_minimizing, frame_type::frenet}) {
    const frame_options o{.type = type, .close_loops = true, .twist = 0.5};
    const curve_frames want = compute_frames(*cpu, b, o), got = compute_frames(*gpu_engine, b, o);
    ASSERT_EQ(got.first, want.first);
    ASSERT_EQ(got.tangent.size(), want.tangent.size());
    const auto same = [&](const auto& x, const auto& y, const char* what) {
      ASSERT_EQ(x.size(), y.size()) << what;
      if (identical_rows) {
        for (std::size_t r = 0; r < x.size(); ++r) {
          if (!(x[r] == y[r])) {  // by value: the two builds of lavapipe may differ in a zero's sign
            ADD_FAILURE() << what << " row " << r << ": " << ::testing::PrintToString(x[r]) << " vs "
                          << ::testing::PrintToString(y[r]);
            break;
          }
        }
      }
    };
    same(got.position, want.position, "position");
    same(got.tangent, want.tangent, "tangent");
    same(got.normal, want.normal, "normal");
    same(got.binormal, want.binormal, "binormal");
    same(got.curvature, want.curvature, "curvature");
    same(got.torsion, want.torsion, "torsion");
    // Elsewhere the rows agree within the documented ULP budget, and so do the positions; how
    // much the frames move with them depends on the curve (near straight parts, Frenet's a lot).
    if (!identical_rows) {
      for (std::size_t r = 0; r < got.position.size(); ++r) {
        EXPECT_LT(glm::length(got.position[r] - want.position[r]), 1e-3f * (1 + glm::length(want.position[r]))) << r;
        // The tangent where the curve moves at all: r' is within the ULP budget of its scale.
        if (want.curvature[r] < 1e3f) {
          EXPECT_LT(glm::length(got.tangent[r] - want.tangent[r]), 1e-2f) << r;
        }
      }
    }
  }
}

}  // namespace
}  // namespace vkinterp::test
