// vkinterp eval: a job file in, a CSV or .npy table out.
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <optional>

#include <fmt/format.h>

#include "cli/cli.hpp"
#include "cli/output.hpp"
#include "vkinterp/error.hpp"

namespace vkinterp::cli {

int run_eval(const common_options& common, const eval_args& args) {
  const validated_batch b = read_job(args.job, common);
  // "--out -": standard output, in the format --format names (main checked it is given).
  const bool to_stdout = args.out == "-";
  const table_format format =
      !args.format.empty() ? (args.format == "npy" ? table_format::npy : table_format::csv) : format_for(args.out);
  check_writable(b, format);
  if (to_stdout && format == table_format::npy && ::isatty(STDOUT_FILENO)) {
    throw input_error("--out - --format npy: standard output is a terminal; redirect it to a file or a pipe");
  }
  std::optional<replacement_file> file;  // fails here, before any work, when the output is not writable
  if (!to_stdout) file.emplace(args.out);
  byte_writer out;
  if (to_stdout) {
    out = [](const void* data, std::size_t bytes) {
      if (bytes && std::fwrite(data, 1, bytes, stdout) != bytes) {
        throw input_error(fmt::format("cannot write to standard output: {}", std::strerror(errno)));
      }
    };
  } else {
    out = [&file](const void* data, std::size_t bytes) { file->write(data, bytes); };
  }
  backend be = open_backend(common);

  const std::uint64_t total = batch_layout(b).total_samples();
  auto writer = make_table_writer(b, format, args.derivatives, out);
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
  if (file) {
    file->commit();
  } else if (std::fflush(stdout) != 0) {
    throw input_error(fmt::format("cannot write to standard output: {}", std::strerror(errno)));
  }
  progress.finish();  // the summary goes on a line of its own
  if (!common.quiet) {
    const eval_stats& s = be.eval->last_stats();
    fmt::print(stderr, "vkinterp: {} samples of {} curve{} on {} in {:.3f} s -> {}\n", total, b->curves.size(),
               b->curves.size() == 1 ? "" : "s", be.description, s.wall_seconds,
               to_stdout ? "standard output" : args.out);
  }
  return exit_ok;
}

}  // namespace vkinterp::cli
