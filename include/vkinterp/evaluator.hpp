#pragma once
// One evaluation API for both back ends: the scalar CPU reference and the Vulkan engine.

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "vkinterp/batch.hpp"
#include "vkinterp/samples.hpp"

namespace vkinterp {

namespace detail {
struct prepared_inputs;
struct arc_table;
struct series_plan;
struct series_basis;
}  // namespace detail

// Series on one abscissa prepared once (prepare_series) for evaluations at any number of query
// sets (evaluator::evaluate_series): their values copied, and what depends on x and the values
// alone made, as SciPy's interpolants do when they are built: every series' slopes, a natural
// spline's solved by the CPU reference's sweeps (docs/MATH.md section 17). Immutable; copies
// share it.
class prepared_series {
 public:
  std::uint64_t series() const noexcept;
  std::uint64_t points() const noexcept;
  explicit prepared_series(std::shared_ptr<const detail::series_basis> basis) : basis_(std::move(basis)) {}
  const std::shared_ptr<const detail::series_basis>& basis() const noexcept { return basis_; }

 private:
  std::shared_ptr<const detail::series_basis> basis_;
};

// The curves of `b` prepared as series on one abscissa, or nullopt where they are not the kind
// evaluate_series computes once for all (its conditions, but for at_x and the extrapolation,
// which each evaluation gives): evaluate them with evaluate_series(batch) then. Throws
// input_error naming the curve where `b` is not valid (validate()) or a slope does not fit
// float32, cancelled_error where `cancel` becomes true.
std::optional<prepared_series> prepare_series(const batch& b, const std::atomic<bool>* cancel = nullptr);

struct eval_options {
  // 0: positions only; 1: also the first derivative d/du; 2: also d2/du2.
  int derivatives = 0;
  // Upper bound on the segments evaluated per chunk; 0 lets the device limits and the memory
  // budget decide. Tests set it tiny to exercise chunking on small inputs.
  std::uint64_t max_chunk_segments = 0;
  // Bytes of buffer memory the chunks in flight may use; 0 picks a share of the device heap
  // (on a CPU-type device, at most 32 MiB for rows streamed to a sink through the engine's
  // buffers, which then stay in cache and fault in few pages).
  // A job of any size streams through this much memory. Rows the GPU back end writes straight
  // into the sink's arrays (sample_sink::destination, imported host memory) take none of it.
  std::uint64_t memory_budget = 0;
  // When set and it becomes true, the evaluation stops between chunks with cancelled_error.
  const std::atomic<bool>* cancel = nullptr;
};

// What the last evaluation measured.
struct eval_stats {
  std::uint64_t samples = 0;
  std::uint64_t chunks = 0;
  double wall_seconds = 0;
  // Time the device spent in the kernels, from timestamp queries; negative where the device
  // cannot time (and on the CPU reference).
  double device_seconds = -1;
  // Bytes of chunk buffers the back end holds after the evaluation (it keeps them for the next).
  std::uint64_t buffer_bytes = 0;
};

struct arc_length {
  double length = 0;
  double error_bound = 0;  // |length - the true arc length| is below this
};

// Threads: one evaluate(), arc_lengths() or parameters_at_lengths() at a time per evaluator (a second call while one
// runs, from another thread or from a sink, throws input_error and leaves the first running); different evaluators (CPU
// or GPU, on one context or several) may run on different threads at once. last_stats() describes the last call, for
// the thread that made it. gpu_evaluator adds submit() (gpu_evaluator.hpp).
class evaluator {
 public:
  virtual ~evaluator() = default;

  // "cpu reference" or the Vulkan device's name.
  virtual std::string name() const = 0;

  // Evaluates every curve of `b` and streams the rows to `sink` in job order. Throws
  // input_error for an invalid batch (nothing is delivered then), vulkan_error when a Vulkan
  // call fails, cancelled_error when cancelled. A plain batch is validated first (one pass over
  // its points); a validated_batch is trusted as it is.
  void evaluate(const batch& b, const eval_options& options, sample_sink& sink);
  void evaluate(const validated_batch& b, const eval_options& options, sample_sink& sink);

  // Same, collecting every row in memory.
  samples evaluate(const batch& b, const eval_options& options = {});
  samples evaluate(const validated_batch& b, const eval_options& options = {});

  // Series on one abscissa, as numpy holds them: the options.derivatives-th derivative alone of
  // every curve of `b` (d^k/dx^k on abscissae, d^k/du^k for curves without), one float a
  // sample, curve after curve into `out`, which holds every curve's samples. The curves must
  // have one component. Where they share their x and their at_x, are open, have the same ends
  // and are of one family among natural, pchip, akima, makima, monotone, cardinal and hermite
  // (docs/MATH.md section 17), what depends on x alone is computed once for all of them, in
  // chunks of whole series within options.memory_budget (max_chunk_segments does not apply); any
  // other batch is evaluated as evaluate() does. Throws as evaluate() does, cancelled_error
  // between chunks.
  void evaluate_series(const batch& b, const eval_options& options, float* out);
  // The same for prepared series, at the queries `at_x` (finite; outside the series' x only where
  // `ex` extrapolates there, extrapolation::automatic taking the family's default), into `out`,
  // which holds series() * at_x.size() floats. Throws input_error naming the query as
  // evaluate_series names a curve's at_x.
  void evaluate_series(const prepared_series& s, std::span<const double> at_x, extrapolation ex,
                       const eval_options& options, float* out);

  // The arc length of every curve of `b` with a bound on its error (docs/FAMILIES.md).
  std::vector<arc_length> arc_lengths(const batch& b);
  std::vector<arc_length> arc_lengths(const validated_batch& b);

  // The global parameter s = segment + u of curve `c` at each arc length of `lengths` from its
  // start, from the table arc_lengths() measures (docs/FAMILIES.md): 0 gives 0 and the whole
  // length the curve's end. A length below 0 or beyond the curve's (by more than its error
  // bound) throws input_error naming the value and the curve's length.
  std::vector<double> parameters_at_lengths(const curve& c, const std::vector<double>& lengths);

  const eval_stats& last_stats() const noexcept { return stats_; }

 protected:
  // Taken once by each public entry point (evaluate, arc_lengths; a back end's own, such as
  // submit, take it too) and held while it runs, so that the hooks below, which the entry points
  // call, never lock: a back end whose state its entry points share returns a lock on its mutex.
  // None by default.
  virtual std::unique_lock<std::mutex> entry_lock() { return {}; }

  // The hooks below get a batch that validate() has accepted.
  //
  // Evaluates the batch with its natural-spline tangents and arc-length parameters prepared.
  virtual void run(const batch& b, const detail::prepared_inputs& prepared, const eval_options& options,
                   sample_sink& sink) = 0;
  // Whether run() delivers packed rows (row_format) itself to a sink that asks for them; when
  // not, evaluate() packs the back end's vec4 rows on the host.
  virtual bool packs_rows() const { return false; }
  // Evaluates series on one abscissa as `plan` has them (core/series.hpp) into `out`; false,
  // with nothing written, where the back end cannot hold them (evaluate_series then takes the
  // batch path). By default the CPU reference's twins (src/cpu/series.cpp), on this thread.
  virtual bool run_series(const detail::series_plan& plan, const eval_options& options, float* out);
  // The tangents of natural curves `curves` of `b`, each point_count() * components floats.
  virtual std::vector<std::vector<float>> solve_natural(const batch& b, const std::vector<std::size_t>& curves,
                                                        const eval_options& options) = 0;
  // Checks `options` and prepares the batch as evaluate() does, for a back end's own entry points
  // (submit).
  detail::prepared_inputs checked_prepare(const batch& b, const eval_options& options);
  eval_stats stats_;

 private:
  // Set while evaluate() or arc_lengths() runs.
  std::atomic<bool> busy_{false};
  void evaluate_valid(const batch& b, const eval_options& options, sample_sink& sink);
  // evaluate_valid's work, once it holds the call and the lock.
  void evaluate_held(const batch& b, const eval_options& options, sample_sink& sink);
  samples evaluate_valid(const batch& b, const eval_options& options);
  std::vector<arc_length> arc_lengths_valid(const batch& b);
  detail::prepared_inputs prepare(const batch& b, const eval_options& options);
  // Per curve of `b`: a natural curve's solved tangents, empty for the others.
  std::vector<std::vector<float>> natural_tangents(const batch& b, const eval_options& options);
  // The tables of curves `which`; out of memory, an error naming the curve and the bytes.
  std::vector<detail::arc_table> arc_tables(const batch& b, const std::vector<std::size_t>& which,
                                            const std::vector<std::vector<float>>& natural_tangents,
                                            const eval_options& options);
  std::vector<detail::arc_table> arc_tables_unchecked(const batch& b, const std::vector<std::size_t>& which,
                                                      const std::vector<std::vector<float>>& natural_tangents,
                                                      const eval_options& options);
};

// The scalar CPU reference: one thread, the same definitions and operation order as the shaders.
std::unique_ptr<evaluator> make_cpu_evaluator();

}  // namespace vkinterp
