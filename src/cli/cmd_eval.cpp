// vkinterp eval: a job file in, a CSV or .npy table out.
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include <fmt/format.h>

#include "cli/cli.hpp"
#include "cli/output.hpp"
#include "core/series.hpp"
#include "vkinterp/error.hpp"

namespace vkinterp::cli {

namespace {

// Series on one abscissa into dense arrays (docs/MATH.md section 17): each array's derivative by
// evaluate_series, for groups of whole series of about 4 M values at a time (prepared once for
// all derivatives), handed to `sink` as packed rows of one float. Returns the calls' statistics, summed.
eval_stats eval_series(evaluator& e, const batch& b, const eval_options& options, sample_sink& sink) {
  const std::uint64_t queries = b.curves[0].at_x.size();
  const std::uint64_t group = std::max<std::uint64_t>(1, (std::uint64_t{4} << 20) / queries);
  std::vector<std::vector<float>> columns(static_cast<std::size_t>(options.derivatives) + 1);
  eval_stats total;
  for (std::uint64_t first = 0; first < b.curves.size(); first += group) {
    const std::uint64_t count = std::min<std::uint64_t>(group, b.curves.size() - first);
    batch part;
    part.curves.assign(b.curves.begin() + static_cast<std::ptrdiff_t>(first),
                       b.curves.begin() + static_cast<std::ptrdiff_t>(first + count));
    sample_columns rows;
    // Prepared once for every derivative asked: the slopes are made once (and counted in the
    // evaluation's time).
    const auto start = std::chrono::steady_clock::now();
    const std::optional<prepared_series> prepared =
        options.derivatives > 0 ? prepare_series(part, options.cancel) : std::nullopt;
    total.wall_seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    for (int nu = 0; nu <= options.derivatives; ++nu) {
      std::vector<float>& column = columns[static_cast<std::size_t>(nu)];
      column.resize(count * queries);
      eval_options o = options;
      o.derivatives = nu;
      if (prepared) {
        e.evaluate_series(*prepared, part.curves[0].at_x.span(), part.curves[0].extrapolate, o, column.data());
      } else {
        e.evaluate_series(part, o, column.data());
      }
      const eval_stats& s = e.last_stats();
      total.wall_seconds += s.wall_seconds;
      if (s.device_seconds >= 0) total.device_seconds = std::max(total.device_seconds, 0.0) + s.device_seconds;
      total.chunks += s.chunks;
      rows.packed[nu] = column.data();
    }
    total.samples += count * queries;
    sink.consume(first * queries, count * queries, rows);
  }
  return total;
}

}  // namespace

int run_eval(const common_options& common, const eval_args& args) {
  const validated_batch b = read_job(args.job, common);
  // "--out -": standard output, in the format --format names (main checked it is given).
  const bool to_stdout = args.out == "-";
  const table_format format =
      !args.format.empty() ? (args.format == "npy" ? table_format::npy : table_format::csv) : format_for(args.out);
  check_writable(b, format);
  if (args.dense) {
    if (format != table_format::npy) throw input_error("--dense writes .npy arrays: give --out FILE.npy");
    if (to_stdout && args.derivatives > 0) {
      throw input_error("--dense --derivatives writes more than one file: give --out FILE.npy, not -");
    }
    dense_rows(b);
  } else if (args.dtype != "float32") {
    throw input_error("--dtype float16 applies to --dense arrays");
  }
  if (to_stdout && format == table_format::npy && ::isatty(STDOUT_FILENO)) {
    throw input_error("--out - --format npy: standard output is a terminal; redirect it to a file or a pipe");
  }
  std::optional<replacement_file> file;  // fails here, before any work, when the output is not writable
  if (!to_stdout) file.emplace(args.out);
  // --dense --derivatives: FILE.d1.npy and FILE.d2.npy beside FILE.npy, committed together.
  std::vector<std::unique_ptr<replacement_file>> extra;
  if (args.dense) {
    for (int d = 1; d <= args.derivatives; ++d) {
      extra.push_back(std::make_unique<replacement_file>(
          std::filesystem::path(args.out).replace_extension(fmt::format(".d{}.npy", d))));
    }
  }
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
  std::unique_ptr<sample_sink> writer;
  if (args.dense) {
    std::vector<byte_writer> arrays = {out};
    for (auto& f : extra) {
      arrays.push_back([file = f.get()](const void* data, std::size_t bytes) { file->write(data, bytes); });
    }
    writer = make_dense_writer(b, args.derivatives, std::move(arrays), args.dtype == "float16");
  } else {
    writer = make_table_writer(b, format, args.derivatives, out);
  }
  progress_sink progress(*writer, total, "eval", !common.quiet && ::isatty(STDERR_FILENO) ? stderr : nullptr);
  eval_options options;
  options.derivatives = args.derivatives;
  options.max_chunk_segments = args.max_chunk_segments;
  options.memory_budget = args.memory_budget;
  options.cancel = &interrupted;
  // A dense output of series on one abscissa takes evaluate_series: what depends on x alone is
  // made once for all of them.
  const bool series = args.dense && detail::takes_as_series(b.get());
  eval_stats stats;
  try {
    if (series) {
      stats = eval_series(*be.eval, b.get(), options, progress);
    } else {
      be.eval->evaluate(b, options, progress);
      stats = be.eval->last_stats();
    }
  } catch (...) {
    // The layer's messages often explain the failure; an interruption is not one.
    report_validation(be);
    throw;
  }
  if (report_validation(be)) return exit_validation;
  if (file) {
    file->finish();
    for (auto& f : extra) f->finish();
    file->commit();
    for (auto& f : extra) f->commit();
  } else if (std::fflush(stdout) != 0) {
    throw input_error(fmt::format("cannot write to standard output: {}", std::strerror(errno)));
  }
  progress.finish();  // the summary goes on a line of its own
  if (!common.quiet) {
    const eval_stats& s = stats;
    const std::string kernels = s.device_seconds >= 0 ? fmt::format(" (kernels {:.3f} s)", s.device_seconds) : "";
    fmt::print(stderr, "vkinterp: {} samples of {} curve{} on {} in {:.3f} s{} -> {}\n", total, b->curves.size(),
               b->curves.size() == 1 ? "" : "s", be.description, s.wall_seconds, kernels,
               to_stdout ? "standard output" : args.out);
  }
  return exit_ok;
}

}  // namespace vkinterp::cli
