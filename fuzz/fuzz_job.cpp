// libFuzzer target: the job file parser (docs/JOB_FORMAT.md). A job that parses must write back
// to a job that parses to the same text (job_to_json is a fixed point), must be what validate()
// accepts (the evaluators trust parse_job's result), and a small one must
// evaluate on the CPU reference to finite samples: the input's coordinates are finite, so the
// output must be.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <optional>
#include <string_view>

#include "vkinterp/job_file.hpp"
#include "vkinterp/vkinterp.hpp"

namespace {

[[noreturn]] void fail(const char* what) {
  std::fprintf(stderr, "fuzz_job: %s\n", what);
  __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::optional<vkinterp::validated_batch> parsed;
  try {
    parsed = vkinterp::parse_job(text, "/nonexistent-vkinterp-fuzz");
  } catch (const vkinterp::input_error&) {
    return 0;  // rejected with a message: fine
  }
  const vkinterp::validated_batch& b = *parsed;
  // The evaluators trust what parse_job returns: it must be what validate() accepts.
  try {
    vkinterp::validate(b.get());
  } catch (const vkinterp::input_error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    fail("parse_job returned a batch that validate() rejects");
  }
  const std::string once = vkinterp::job_to_json(b);
  std::string twice;
  try {
    twice = vkinterp::job_to_json(vkinterp::parse_job(once, "/nonexistent-vkinterp-fuzz"));
  } catch (const vkinterp::input_error& e) {
    std::fprintf(stderr, "%s\n", e.what());
    fail("a written job does not parse");
  }
  if (once != twice) fail("job_to_json(parse_job(job_to_json(b))) differs from job_to_json(b)");

  try {
    const vkinterp::batch_layout layout(b);
    if (layout.total_samples() > 4096) return 0;
    vkinterp::eval_options options;
    options.derivatives = 2;
    const vkinterp::samples s = vkinterp::make_cpu_evaluator()->evaluate(b, options);
    for (const auto& p : s.position) {
      for (int k = 0; k < 4; ++k) {
        if (!std::isfinite(p[k])) fail("a finite job evaluated to a position that is not finite");
      }
    }
  } catch (const vkinterp::input_error&) {
    // Refused at evaluation (a limit of the evaluator): fine, it says why.
  }
  return 0;
}
