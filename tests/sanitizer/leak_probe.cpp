// Shows what LeakSanitizer reports in the sanitizer builds (tests/CMakeLists.txt runs it through
// tests/sanitizer/check_leak_report.sh):
//   leak_probe module <path>       has module_loader (a shared library, as the Vulkan loader is)
//                                  load a module that keeps a heap block in a global, as a driver
//                                  does, and unload it, as the loader does in vkDestroyInstance
//   leak_probe module-leak <path>  the same with a module that loses a block
//   leak_probe gpu                 evaluates a batch on the default device, validation layer on,
//                                  and checks it against the CPU reference
//   leak_probe gpu-leak            the same, then loses an evaluator that vkinterp allocated
// Exit status 0 when the run did what it should (LeakSanitizer then decides), 1 when it did not,
// 77 when the build has no LeakSanitizer or the machine no Vulkan device.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include "support/sanitizers.hpp"
#include "vkinterp/context.hpp"
#include "vkinterp/evaluator.hpp"
#include "vkinterp/gpu_evaluator.hpp"

extern "C" int vkinterp_test_load_call_unload(const char* path, const char* function);  // module_loader.cpp

namespace {

constexpr int skipped = 77;

int evaluate_on_the_device(bool lose_an_evaluator) {
  vkinterp::context_options options;
  options.validation = true;
  int messages = 0;
  options.validation_callback = [&messages](const std::string& m) {
    ++messages;
    std::fprintf(stderr, "leak_probe: validation: %s\n", m.c_str());
  };
  std::string why;
  {
    std::shared_ptr<vkinterp::context> ctx = vkinterp::context::create(options, &why);
    if (!ctx) {
      std::fprintf(stderr, "leak_probe: no Vulkan device: %s\n", why.c_str());
      return skipped;
    }
    vkinterp::batch b;
    vkinterp::curve c;
    c.type = vkinterp::curve_type::cardinal;
    c.components = 2;
    c.points = {0, 0, 1, 2, 3, 1, 4, 4, 6, 2};
    c.samples_per_segment = 8;
    b.curves.push_back(c);
    c.exponent = 0.5f;
    b.curves.push_back(c);
    vkinterp::eval_options eval;
    eval.derivatives = 1;
    const vkinterp::samples gpu = vkinterp::make_gpu_evaluator(ctx)->evaluate(b, eval);
    const vkinterp::samples cpu = vkinterp::make_cpu_evaluator()->evaluate(b, eval);
    if (gpu.position.size() != cpu.position.size() || gpu.position.empty()) {
      std::fprintf(stderr, "leak_probe: %zu rows from the device, %zu from the CPU reference\n", gpu.position.size(),
                   cpu.position.size());
      return 1;
    }
    for (std::size_t i = 0; i < gpu.position.size(); ++i) {
      for (int k = 0; k < 2; ++k) {
        if (std::fabs(gpu.position[i][k] - cpu.position[i][k]) > 1e-5f) {
          std::fprintf(stderr, "leak_probe: row %zu differs from the CPU reference\n", i);
          return 1;
        }
      }
    }
  }
  if (messages > 0) return 1;
  if (lose_an_evaluator) {
    // Allocated in vkinterp's code, never freed: LeakSanitizer must name it.
    static_cast<void>(vkinterp::make_cpu_evaluator().release());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
#if !defined(VKINTERP_TEST_ASAN)
  std::fprintf(stderr, "leak_probe: built without AddressSanitizer: nothing to show\n");
  return skipped;
#endif
  if (argc == 3 && std::strcmp(argv[1], "module") == 0) {
    return vkinterp_test_load_call_unload(argv[2], "vkinterp_test_hold_block");
  }
  if (argc == 3 && std::strcmp(argv[1], "module-leak") == 0) {
    return vkinterp_test_load_call_unload(argv[2], "vkinterp_test_lose_block");
  }
  if (argc == 2 && std::strcmp(argv[1], "gpu") == 0) return evaluate_on_the_device(false);
  if (argc == 2 && std::strcmp(argv[1], "gpu-leak") == 0) return evaluate_on_the_device(true);
  std::fprintf(stderr, "usage: leak_probe module <path> | module-leak <path> | gpu | gpu-leak\n");
  return 2;
}
