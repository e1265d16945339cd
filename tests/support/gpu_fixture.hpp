#pragma once
// Every GPU test runs on a context with the Vulkan validation layer, and any message it
// reports (during the test, or while the suite's context is destroyed) fails the test.

#include <gtest/gtest.h>

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "vkinterp/context.hpp"
#include "vkinterp/evaluator.hpp"
#include "vkinterp/gpu_engine.hpp"

namespace vkinterp::test {

class gpu_test : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    context_options options;
    options.validation = true;
    options.validation_callback = [](const std::string& m) {
      std::lock_guard lock(mutex());
      messages().push_back(m);
    };
    ctx_ = context::create(options, &why_);
  }
  static void TearDownTestSuite() {
    ctx_.reset();
    std::lock_guard lock(mutex());
    for (const std::string& m : messages()) ADD_FAILURE() << "while destroying the context: " << m;
    messages().clear();
  }
  void SetUp() override {
    ASSERT_TRUE(ctx_) << "no Vulkan device: " << why_ << " (cmake/setup.sh installs lavapipe)";
    std::lock_guard lock(mutex());
    messages().clear();
  }
  void TearDown() override {
    std::lock_guard lock(mutex());
    for (const std::string& m : messages()) ADD_FAILURE() << m;
    messages().clear();
  }

  // An engine on the suite's context. The tests name the output path rather than measure it in
  // every test process (measuring is tested on its own, and the family conformance tests run
  // both paths).
  static std::unique_ptr<gpu_engine> gpu(output_binding path = output_binding::storage_buffer) {
    gpu_options options;
    options.output_binding = path;
    return make_gpu_evaluator(ctx_, options);
  }

  static inline std::shared_ptr<context> ctx_;
  static inline std::string why_;

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  static std::vector<std::string>& messages() {
    static std::vector<std::string> m;
    return m;
  }
};

}  // namespace vkinterp::test
