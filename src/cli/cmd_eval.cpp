// vkinterp eval: a job file in, a CSV or .npy table out.
#include <unistd.h>

#include <fmt/format.h>

#include "cli/cli.hpp"
#include "cli/output.hpp"
#include "vkinterp/job_file.hpp"

namespace vkinterp::cli {

int run_eval(const common_options& common, const eval_args& args) {
  const validated_batch b = load_job(args.job, {.confine_inputs = common.confine_inputs});
  const table_format format = format_for(args.out);
  check_writable(b, format);
  replacement_file file(args.out);  // fails here, before any work, when the output is not writable
  backend be = open_backend(common);

  const std::uint64_t total = batch_layout(b).total_samples();
  auto writer = make_table_writer(b, format, args.derivatives, file);
  progress_sink progress(*writer, total, "eval", !common.quiet && ::isatty(STDERR_FILENO) ? stderr : nullptr);
  eval_options options;
  options.derivatives = args.derivatives;
  options.max_chunk_segments = args.max_chunk_segments;
  options.memory_budget = args.memory_budget;
  options.cancel = &interrupted;
  try {
    be.eval->evaluate(b, options, progress);
  } catch (...) {
    // The layer's messages often explain the failure; an interruption is not one.
    report_validation(be);
    throw;
  }
  if (report_validation(be)) return exit_validation;
  file.commit();
  progress.finish();  // the summary goes on a line of its own
  if (!common.quiet) {
    const eval_stats& s = be.eval->last_stats();
    fmt::print(stderr, "vkinterp: {} samples of {} curve{} on {} in {:.3f} s -> {}\n", total, b->curves.size(),
               b->curves.size() == 1 ? "" : "s", be.description, s.wall_seconds, args.out);
  }
  return exit_ok;
}

}  // namespace vkinterp::cli
