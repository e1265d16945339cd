#include "vkinterp/evaluator.hpp"

#include <algorithm>
#include <chrono>
#include <optional>

#include <fmt/format.h>

#include "core/abscissae.hpp"
#include "core/arc_length.hpp"
#include "core/chunking.hpp"
#include "core/evaluator_support.hpp"
#include "core/series.hpp"
#include "cpu/series.hpp"
#include "vkinterp/error.hpp"

namespace vkinterp {

namespace {

void check_options(const eval_options& options) {
  if (options.derivatives < 0 || options.derivatives > 2) {
    throw input_error(fmt::format("derivatives {} is not supported; use 0, 1 or 2", options.derivatives));
  }
}

// Marks an evaluator busy for one call, refusing a second call while one runs: the evaluators are
// for one thread at a time, and their statistics (and the CPU back end's buffers) would race.
class one_call {
 public:
  one_call(std::atomic<bool>& busy, const char* call) : busy_(busy) {
    if (busy_.exchange(true, std::memory_order_acquire)) {
      throw input_error(
          fmt::format("{}: the evaluator is already running a call (on another thread, or from a "
                      "sink); use one evaluator per thread (docs/EMBEDDING.md, \"Threads\")",
                      call));
    }
  }
  ~one_call() { busy_.store(false, std::memory_order_release); }
  one_call(const one_call&) = delete;
  one_call& operator=(const one_call&) = delete;

 private:
  std::atomic<bool>& busy_;
};

// Keeps only the derivatives, in row order.
class derivative_sink final : public sample_sink {
 public:
  explicit derivative_sink(std::uint64_t rows) : out(rows) {}
  void consume(std::uint64_t first_row, std::uint64_t count, const sample_columns& c) override {
    std::copy_n(c.derivative, count, out.data() + first_row);
  }
  std::vector<glm::vec4> out;
};

// Packs a back end's vec4 rows for a sink of packed rows: into the sink's own arrays when it
// offers them, else through a buffer per column.
class packing_sink final : public sample_sink {
 public:
  packing_sink(sample_sink& inner, std::uint32_t components, int derivatives)
      : inner_(inner), components_(components), derivatives_(derivatives) {}
  sample_destination destination(std::uint64_t rows) override {
    into_ = inner_.destination(rows);
    return {};
  }
  void consume(std::uint64_t first_row, std::uint64_t count, const sample_columns& c) override {
    const glm::vec4* from[3] = {c.position, c.derivative, c.second};
    sample_columns out;
    out.parameters = c.parameters;
    for (int k = 0; k <= derivatives_; ++k) {
      float* to = into_.packed[k];
      if (to) {
        to += first_row * components_;
      } else {
        buffer_[k].resize(count * components_);
        to = buffer_[k].data();
      }
      detail::copy_components(from[k], components_, count, to);
      out.packed[k] = to;
    }
    inner_.consume(first_row, count, out);
  }

 private:
  sample_sink& inner_;
  std::uint32_t components_;
  int derivatives_;
  sample_destination into_;
  std::vector<float> buffer_[3];
};

void check_format(const batch& b, const row_format& format) {
  if (format.components > 4) {
    throw input_error(
        fmt::format("rows of {} components are not supported; use 1 to 4, or 0 for vec4 rows", format.components));
  }
  if (format.components == 0) return;
  for (std::size_t i = 0; i < b.curves.size(); ++i) {
    if (b.curves[i].components > format.components) {
      throw input_error(fmt::format("curve {} has {} components, more than the {} of each row the output takes", i,
                                    b.curves[i].components, format.components));
    }
  }
}

}  // namespace

samples_sink::samples_sink(samples& out, std::uint64_t rows, int derivatives) : out_(out) {
  out_.position.resize(rows);
  out_.derivative.resize(derivatives >= 1 ? rows : 0);
  out_.second.resize(derivatives >= 2 ? rows : 0);
}

void samples_sink::consume(std::uint64_t first_row, std::uint64_t count, const sample_columns& c) {
  // Rows written in place by the back end need no copy.
  auto take = [&](const glm::vec4* from, std::vector<glm::vec4>& to) {
    if (from && from != to.data() + first_row) std::copy_n(from, count, to.data() + first_row);
  };
  take(c.position, out_.position);
  take(c.derivative, out_.derivative);
  take(c.second, out_.second);
}

sample_destination column_sink::destination(std::uint64_t) {
  sample_destination d;
  if (nu_ == 0) d.packed[0] = out_;
  return d;
}

void column_sink::consume(std::uint64_t first_row, std::uint64_t count, const sample_columns& c) {
  const float* from = c.packed[nu_];
  float* to = out_ + first_row * components_;
  if (from != to) std::copy_n(from, count * components_, to);
}

sample_destination samples_sink::destination(std::uint64_t rows) {
  if (out_.position.size() != rows) return {};
  return {out_.position.data(), out_.derivative.empty() ? nullptr : out_.derivative.data(),
          out_.second.empty() ? nullptr : out_.second.data()};
}

namespace {

// About what the arc-length work for curve c holds at its peak: the curve moved to the origin,
// its nodes' parameters and derivatives, and its table.
std::uint64_t arc_table_bytes(const curve& c) {
  const std::uint64_t segments = c.segment_count(), nodes = segments * detail::arc_nodes_per_segment;
  return c.points.size() * sizeof(float) + nodes * (sizeof(sample_parameter) + sizeof(glm::vec4)) +
         segments * (sizeof(std::array<double, 12>) + sizeof(double));
}

}  // namespace

std::vector<detail::arc_table> evaluator::arc_tables(const batch& b, const std::vector<std::size_t>& which,
                                                     const std::vector<std::vector<float>>& natural_tangents,
                                                     const eval_options& options) {
  try {
    return arc_tables_unchecked(b, which, natural_tangents, options);
  } catch (const std::bad_alloc&) {
    std::uint64_t total = 0, largest = 0;
    std::size_t which_largest = 0;
    for (std::size_t i : which) {
      const std::uint64_t bytes = arc_table_bytes(b.curves[i]);
      total += bytes;
      if (bytes > largest) largest = bytes, which_largest = i;
    }
    if (which.size() == 1) {
      throw error(fmt::format("curve {}: its arc-length table needs about {} bytes, more than could be allocated",
                              which_largest, total));
    }
    throw error(
        fmt::format("the arc-length tables of {} curves need about {} bytes, more than could be allocated "
                    "(curve {}, the largest, about {})",
                    which.size(), total, which_largest, largest));
  }
}

std::vector<detail::arc_table> evaluator::arc_tables_unchecked(const batch& b, const std::vector<std::size_t>& which,
                                                               const std::vector<std::vector<float>>& natural_tangents,
                                                               const eval_options& options) {
  // Each curve again, sampled at its quadrature nodes, its speeds from this back end's kernels.
  batch nodes;
  detail::prepared_inputs inputs;
  for (std::size_t i : which) {
    curve c = detail::moved_to_origin(b.curves[i]);  // derivative errors of the curve's size
    // A curve with abscissae keeps them (x[i] = i where it had none); its kernels give d/dx,
    // which is d/du over each segment's width.
    const bool x_curve = c.uses_abscissae();
    if (x_curve && c.x.empty()) {
      c.x = detail::abscissae(c).to_vector();
      if (c.closed) c.x.pop_back(), c.period = static_cast<double>(c.point_count());
    }
    c.at.clear();
    c.at_x.clear();
    c.extrapolate = extrapolation::automatic;
    inputs.at.push_back(detail::arc_length_nodes(c));  // explicit rows, with no table to place them
    c.arc_length_samples = static_cast<std::uint32_t>(inputs.at.back().size());
    const bool solved = c.type == curve_type::natural;  // tangents, or on abscissae slopes, solved once
    inputs.natural_tangents.push_back(solved && !x_curve ? natural_tangents[i] : std::vector<float>{});
    inputs.x.emplace_back(x_curve ? detail::abscissae(c).to_vector() : std::vector<double>{});  // c moves below
    inputs.slopes.push_back(!detail::computes_slopes(c) ? std::vector<float>{}
                            : solved                    ? natural_tangents[i]
                                                        : detail::abscissa_slopes(c, i));
    nodes.curves.push_back(std::move(c));
  }
  derivative_sink speeds(batch_layout(nodes).total_samples());
  eval_options o = options;
  o.derivatives = 1;
  run(nodes, inputs, o, speeds);
  for (std::size_t k = 0, row = 0; k < nodes.curves.size(); row += nodes.curves[k].sample_count(), ++k) {
    const values<double>& x = inputs.x[k];
    if (x.empty()) continue;
    for (std::size_t r = 0; r < inputs.at[k].size(); ++r) {
      const std::uint32_t j = inputs.at[k][r].segment;
      speeds.out[row + r] *= static_cast<float>(x[j + 1] - x[j]);
    }
  }
  std::vector<detail::arc_table> tables;
  std::uint64_t row = 0;
  for (const curve& c : nodes.curves) {
    tables.push_back(detail::build_arc_table(c, speeds.out.data() + row));
    row += c.sample_count();
  }
  return tables;
}

std::vector<std::vector<float>> evaluator::natural_tangents(const batch& b, const eval_options& options) {
  std::vector<std::size_t> natural;
  for (std::size_t i = 0; i < b.curves.size(); ++i) {
    if (b.curves[i].type == curve_type::natural) natural.push_back(i);
  }
  std::vector<std::vector<float>> tangents(b.curves.size());
  if (!natural.empty()) {
    auto solved = solve_natural(b, natural, options);
    for (std::size_t i = 0; i < natural.size(); ++i) {
      const curve& c = b.curves[natural[i]];
      if (c.uses_abscissae()) detail::check_slopes(solved[i], c.components, natural[i]);
      tangents[natural[i]] = std::move(solved[i]);
    }
  }
  return tangents;
}

detail::prepared_inputs evaluator::prepare(const batch& b, const eval_options& options) {
  detail::prepared_inputs p;
  std::vector<std::size_t> by_length;
  for (std::size_t i = 0; i < b.curves.size(); ++i) {
    if (b.curves[i].arc_length_samples > 0) by_length.push_back(i);
  }
  p.natural_tangents = natural_tangents(b, options);
  p.arc.resize(b.curves.size());
  if (!by_length.empty()) {
    auto tables = arc_tables(b, by_length, p.natural_tangents, options);
    for (std::size_t k = 0; k < by_length.size(); ++k) p.arc[by_length[k]] = std::move(tables[k]);
  }
  p.at.resize(b.curves.size());
  p.x.resize(b.curves.size());
  p.slopes.resize(b.curves.size());
  for (std::size_t i = 0; i < b.curves.size(); ++i) {
    const curve& c = b.curves[i];
    for (double s : c.at) p.at[i].push_back(detail::split_parameter(s, c.segment_count()));
    if (!c.uses_abscissae()) continue;
    detail::throw_if_cancelled(options);
    p.x[i] = detail::abscissae(c);
    if (c.type == curve_type::natural) {
      p.slopes[i] = std::move(p.natural_tangents[i]);  // solved on abscissae: the slopes
    } else if (detail::computes_slopes(c)) {
      p.slopes[i] = detail::abscissa_slopes(c, i);
    }
    p.at[i].reserve(c.at_x.size());
    for (double q : c.at_x) p.at[i].push_back({0, static_cast<float>(detail::wrapped_query(c, p.x[i], q))});
  }
  return p;
}

std::vector<arc_length> evaluator::arc_lengths(const batch& b) {
  validate(b);
  return arc_lengths_valid(b);
}

std::vector<arc_length> evaluator::arc_lengths(const validated_batch& b) {
  return arc_lengths_valid(b.get());
}

std::vector<arc_length> evaluator::arc_lengths_valid(const batch& b) {
  const one_call once(busy_, "arc_lengths");  // before the lock: a second call fails, not waits
  const std::unique_lock<std::mutex> lock = entry_lock();
  std::vector<std::size_t> all(b.curves.size());
  for (std::size_t i = 0; i < b.curves.size(); ++i) all[i] = i;
  std::vector<arc_length> out;
  for (const detail::arc_table& t : arc_tables(b, all, natural_tangents(b, {}), {})) {
    out.push_back({t.length, t.error_bound});
  }
  return out;
}

std::vector<double> evaluator::parameters_at_lengths(const curve& c, const std::vector<double>& lengths) {
  const batch b{{c}};
  validate(b);
  const one_call once(busy_, "parameters_at_lengths");
  const std::unique_lock<std::mutex> lock = entry_lock();
  const std::vector<detail::arc_table> tables = arc_tables(b, {0}, natural_tangents(b, {}), {});
  const detail::arc_table& t = tables[0];
  const detail::arc_placer placer(c, t, 2);
  std::vector<double> out;
  out.reserve(lengths.size());
  for (std::size_t i = 0; i < lengths.size(); ++i) {
    const double l = lengths[i];
    if (!(l >= 0 && l <= t.length + t.error_bound)) {
      throw input_error(fmt::format("arc length {} is outside the curve, whose length is {:.9g} (error below {:.2g})",
                                    l, t.length, t.error_bound));
    }
    const auto [segment, u] = placer.at_length(l);
    out.push_back(static_cast<double>(segment) + u);
  }
  return out;
}

detail::prepared_inputs evaluator::checked_prepare(const batch& b, const eval_options& options) {
  check_options(options);
  return prepare(b, options);
}

void evaluator::evaluate(const batch& b, const eval_options& options, sample_sink& sink) {
  check_options(options);
  validate(b);
  evaluate_valid(b, options, sink);
}

void evaluator::evaluate(const validated_batch& b, const eval_options& options, sample_sink& sink) {
  check_options(options);
  evaluate_valid(b.get(), options, sink);
}

samples evaluator::evaluate(const batch& b, const eval_options& options) {
  check_options(options);
  validate(b);
  return evaluate_valid(b, options);
}

samples evaluator::evaluate(const validated_batch& b, const eval_options& options) {
  check_options(options);
  return evaluate_valid(b.get(), options);
}

void evaluator::evaluate_series(const batch& b, const eval_options& options, float* out) {
  check_options(options);
  validate(b);
  for (std::size_t i = 0; i < b.curves.size(); ++i) {
    if (b.curves[i].components != 1) {
      throw input_error(
          fmt::format("curve {}: evaluate_series takes curves of one component, not {}", i, b.curves[i].components));
    }
  }
  const one_call once(busy_, "evaluate_series");
  const std::unique_lock<std::mutex> lock = entry_lock();
  const auto start = std::chrono::steady_clock::now();
  std::optional<detail::series_plan> plan = detail::plan_series(b, options.derivatives, options.cancel);
  stats_ = {};
  if (!plan || !run_series(*plan, options, out)) {
    column_sink sink(out, options.derivatives, 1);
    evaluate_held(b, options, sink);
    return;
  }
  stats_.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  stats_.samples = plan->basis->series * plan->queries;
}

void evaluator::evaluate_series(const prepared_series& s, std::span<const double> at_x, extrapolation ex,
                                const eval_options& options, float* out) {
  check_options(options);
  if (!s.basis() || s.basis()->curves.empty()) {
    throw input_error("evaluate_series: the prepared series hold nothing (moved from, or not made by prepare_series)");
  }
  const detail::series_basis& basis = *s.basis();
  // The queries are every series' own: curve 0 stands for them all.
  const values<double> queries = values<double>::borrow(at_x);
  curve probe = basis.curves.front();
  probe.at_x = queries;
  probe.extrapolate = ex;
  detail::validate(probe, 0, nullptr);
  const one_call once(busy_, "evaluate_series");
  const std::unique_lock<std::mutex> lock = entry_lock();
  const auto start = std::chrono::steady_clock::now();
  stats_ = {};
  if (at_x.empty()) return;
  const detail::series_plan plan = detail::plan_queries(s.basis(), queries, ex, options.derivatives);
  if (!run_series(plan, options, out)) {
    batch b;
    b.curves = basis.curves;
    for (curve& c : b.curves) {
      c.at_x = queries;
      c.extrapolate = ex;
    }
    column_sink sink(out, options.derivatives, 1);
    evaluate_held(b, options, sink);
    return;
  }
  stats_.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  stats_.samples = basis.series * plan.queries;
}

std::uint64_t prepared_series::series() const noexcept {
  return basis_->series;
}

std::uint64_t prepared_series::points() const noexcept {
  return basis_->n;
}

std::optional<prepared_series> prepare_series(const batch& b, const std::atomic<bool>* cancel) {
  // The batch's own queries are not used: not checked either.
  batch series = b;
  for (curve& c : series.curves) {
    c.at_x = {};
    c.extrapolate = extrapolation::automatic;
  }
  validate(series);
  if (!detail::takes_as_series(series, false)) return std::nullopt;
  return prepared_series(detail::make_series_basis(series, true, cancel));
}

bool evaluator::run_series(const detail::series_plan& plan, const eval_options& options, float* out) {
  const detail::series_basis& basis = *plan.basis;
  std::vector<float> solved(basis.solve ? basis.n : 0);
  for (std::uint64_t s = 0; s < basis.series; ++s) {
    if (s % 256 == 0) detail::throw_if_cancelled(options);
    const float* m = basis.solve ? solved.data() : basis.slopes.data() + s * basis.n;
    if (basis.solve) detail::cpu::series_solve(basis, s, solved.data());
    detail::cpu::series_evaluate(plan, basis.y + s * basis.n, m, out + s * plan.queries);
  }
  stats_.chunks = 1;
  return true;
}

void evaluator::evaluate_valid(const batch& b, const eval_options& options, sample_sink& sink) {
  const one_call once(busy_, "evaluate");  // before the lock: a second call fails, not waits
  const std::unique_lock<std::mutex> lock = entry_lock();
  evaluate_held(b, options, sink);
}

void evaluator::evaluate_held(const batch& b, const eval_options& options, sample_sink& sink) {
  const auto start = std::chrono::steady_clock::now();
  stats_ = {};
  const row_format format = sink.format();
  check_format(b, format);
  const detail::prepared_inputs prepared = prepare(b, options);
  if (format.components != 0 && !packs_rows()) {
    packing_sink packed(sink, format.components, options.derivatives);
    run(b, prepared, options, packed);
  } else {
    run(b, prepared, options, sink);
  }
  stats_.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  stats_.samples = batch_layout(b).total_samples();
}

samples evaluator::evaluate_valid(const batch& b, const eval_options& options) {
  samples out;
  samples_sink sink(out, batch_layout(b).total_samples(), options.derivatives);
  evaluate_valid(b, options, sink);
  return out;
}

}  // namespace vkinterp
