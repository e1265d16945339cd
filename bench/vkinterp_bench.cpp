// vkinterp_bench: the CPU reference on one thread and on every core, the Vulkan engine on the
// default device, and the peers a user would pick instead (Boost.Math's catmull_rom, GLM's
// catmullRom, ImageMagick), in one run (docs/PERFORMANCE.md). Results land in one preallocated
// host buffer for every back end, written in place, so the end-to-end figures compare like with
// like; the GPU's kernel time comes from timestamp queries.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <boost/math/interpolators/catmull_rom.hpp>
#include <glm/gtx/spline.hpp>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>
#include <vulkan/vulkan.h>

#include "gpu/context_state.hpp"
#include "gpu/resources.hpp"
#include "vkinterp/image.hpp"
#include "vkinterp/vkinterp.hpp"

namespace {

using namespace vkinterp;

// `segments` segments of 3-D curves of one family in curves of 1001 points (fewer for the last):
// uniform Catmull-Rom by default.
batch catmull_rom_3d(std::uint64_t segments, std::uint32_t S, curve_type type = curve_type::cardinal,
                     float exponent = 0.0f) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> coord(-10.0f, 10.0f);
  batch b;
  while (segments > 0) {
    const std::uint64_t n = std::min<std::uint64_t>(segments, 1000) + 1;
    curve c;
    c.type = type;
    c.exponent = exponent;
    c.components = 3;
    c.samples_per_segment = S;
    c.points.resize(n * 3);
    for (float& v : c.points.own()) v = coord(rng);
    segments -= n - 1;
    b.curves.push_back(std::move(c));
  }
  return b;
}

// Keeps the rows in a buffer allocated once, like an application's destination array: vec4 rows,
// or (components > 0) packed rows of that many floats.
class buffer_sink final : public sample_sink {
 public:
  buffer_sink(std::uint64_t rows, bool derivatives, std::uint32_t components = 0)
      : components_(components),
        position_(components ? 0 : rows),
        derivative_(derivatives && !components ? rows : 0),
        packed_{std::vector<float>(rows * components), std::vector<float>(derivatives ? rows * components : 0)} {}
  row_format format() const override { return {components_}; }
  // The back ends write into the buffer directly (the GPU through imported host memory where the
  // device allows it); consume() then has nothing left to copy.
  sample_destination destination(std::uint64_t rows) override {
    if (components_) {
      sample_destination d;
      if (rows * components_ != packed_[0].size()) return d;
      d.packed[0] = packed_[0].data();
      d.packed[1] = packed_[1].empty() ? nullptr : packed_[1].data();
      return d;
    }
    if (rows != position_.size()) return {};
    return {position_.data(), derivative_.empty() ? nullptr : derivative_.data(), nullptr};
  }
  void consume(std::uint64_t first, std::uint64_t count, const sample_columns& c) override {
    if (components_) {
      for (int k = 0; k < 2; ++k) {
        float* to = packed_[k].data() + first * components_;
        if (c.packed[k] && c.packed[k] != to) std::memcpy(to, c.packed[k], count * components_ * sizeof(float));
      }
      return;
    }
    if (c.position != position_.data() + first) {
      std::memcpy(position_.data() + first, c.position, count * sizeof(glm::vec4));
    }
    if (c.derivative && c.derivative != derivative_.data() + first) {
      std::memcpy(derivative_.data() + first, c.derivative, count * sizeof(glm::vec4));
    }
  }
  const void* data() const { return components_ ? static_cast<const void*>(packed_[0].data()) : position_.data(); }
  std::uint32_t components_;
  std::vector<glm::vec4> position_, derivative_;
  std::vector<float> packed_[2];
};

std::shared_ptr<context> gpu_context() {
  static std::shared_ptr<context> ctx = [] {
    std::string why;
    auto c = context::create({}, &why);
    if (c) benchmark::AddCustomContext("device", fmt::format("{} ({})", c->device().name, c->device().driver_info));
    return c;
  }();
  return ctx;
}

// The CPU reference on every core: the batch's curves cut once into one contiguous group per
// thread, each evaluated by its own CPU evaluator into its rows of the shared buffer. The parallel
// loop a user would write around the reference.
class cpu_parallel {
 public:
  cpu_parallel() : threads_(std::max(1u, std::thread::hardware_concurrency())) {
    for (unsigned i = 0; i < threads_; ++i) evaluators_.push_back(make_cpu_evaluator());
  }
  unsigned threads() const { return threads_; }

  // The groups of `b`, made once per batch.
  struct plan {
    std::vector<batch> parts;
    std::vector<std::uint64_t> first_row;
  };
  plan split(const batch& b) const {
    plan p;
    const std::uint64_t share = (batch_layout(b).total_samples() + threads_ - 1) / threads_;
    std::uint64_t rows = 0;
    p.parts.emplace_back();
    p.first_row.push_back(0);
    for (const curve& c : b.curves) {
      if (rows >= share * p.parts.size() && p.parts.size() < threads_) {
        p.parts.emplace_back();
        p.first_row.push_back(rows);
      }
      p.parts.back().curves.push_back(c);
      rows += batch_layout(batch{{c}}).total_samples();
    }
    return p;
  }

  void evaluate(const plan& p, const eval_options& options, glm::vec4* position, glm::vec4* derivative) {
    std::vector<std::thread> pool;
    for (std::size_t i = 0; i < p.parts.size(); ++i) {
      pool.emplace_back([&, i] {
        span_sink sink(position + p.first_row[i], derivative ? derivative + p.first_row[i] : nullptr);
        evaluators_[i]->evaluate(p.parts[i], options, sink);
      });
    }
    for (std::thread& th : pool) th.join();
  }

 private:
  // Rows written in place into the caller's arrays.
  struct span_sink final : sample_sink {
    span_sink(glm::vec4* p, glm::vec4* d) : position(p), derivative(d) {}
    sample_destination destination(std::uint64_t) override { return {position, derivative, nullptr}; }
    void consume(std::uint64_t first, std::uint64_t count, const sample_columns& c) override {
      if (c.position != position + first) std::memcpy(position + first, c.position, count * sizeof(glm::vec4));
      if (derivative && c.derivative && c.derivative != derivative + first) {
        std::memcpy(derivative + first, c.derivative, count * sizeof(glm::vec4));
      }
    }
    glm::vec4* position;
    glm::vec4* derivative;
  };
  unsigned threads_;
  std::vector<std::unique_ptr<evaluator>> evaluators_;
};

// `row_bytes`: 16 for vec4 rows, 4 a float for packed ones.
void set_rates(benchmark::State& state, std::uint64_t rows, int derivatives, std::uint64_t row_bytes = 16) {
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * rows));
  state.SetBytesProcessed(
      static_cast<std::int64_t>(state.iterations() * rows * row_bytes * (derivatives >= 1 ? 2 : 1)));
}

struct workload {
  curve_type type = curve_type::cardinal;
  float exponent = 0.0f;
  bool arc_length = false;           // each curve's rows equally spaced in arc length, as many as with S per segment
  std::uint32_t row_components = 0;  // packed rows of this many floats; 0: vec4 rows
};

batch workload_batch(std::uint64_t samples, std::uint32_t S, workload w) {
  batch b = catmull_rom_3d(std::max<std::uint64_t>(1, samples / S), S, w.type, w.exponent);
  if (w.arc_length) {
    for (curve& c : b.curves) c.arc_length_samples = static_cast<std::uint32_t>(c.segment_count() * S + 1);
  }
  return b;
}

void run_parallel(benchmark::State& state, cpu_parallel& e, std::uint32_t S, int derivatives, workload w = {}) {
  const std::uint64_t samples = static_cast<std::uint64_t>(state.range(0));
  const batch b = catmull_rom_3d(std::max<std::uint64_t>(1, samples / S), S, w.type, w.exponent);
  const std::uint64_t rows = batch_layout(b).total_samples();
  std::vector<glm::vec4> position(rows), derivative(derivatives >= 1 ? rows : 0);
  eval_options options;
  options.derivatives = derivatives;
  const cpu_parallel::plan plan = e.split(b);
  e.evaluate(plan, options, position.data(), derivative.empty() ? nullptr : derivative.data());  // warm
  for (auto _ : state) {
    e.evaluate(plan, options, position.data(), derivative.empty() ? nullptr : derivative.data());
    benchmark::DoNotOptimize(position.data());
  }
  set_rates(state, rows, derivatives);
  state.counters["threads"] = e.threads();
}

// Boost.Math's catmull_rom (alpha 0: uniform, 0.5: centripetal) on the same curves, sampled at
// the same S parameters per segment between its knots, positions (and prime() with derivatives)
// into the same kind of buffer. One thread, as its users call it.
// Boost.Math's catmull_rom over the curves of a batch, sampled at the S parameters of each
// segment between its knots, into a buffer of vec4 rows.
class boost_curves {
 public:
  boost_curves(const batch& b, std::uint32_t S, float alpha, int derivatives)
      : b_(b), S_(S), derivatives_(derivatives) {
    for (const curve& c : b.curves) {
      std::vector<point> pts(c.point_count());
      for (std::size_t i = 0; i < pts.size(); ++i) pts[i] = {c.points[3 * i], c.points[3 * i + 1], c.points[3 * i + 2]};
      curves_.emplace_back(std::move(pts), false, alpha);
      rows_ += (c.point_count() - 1) * S + 1;
    }
    position_.resize(rows_);
    derivative_.resize(derivatives >= 1 ? rows_ : 0);
  }
  std::uint64_t rows() const { return rows_; }
  void pass() {
    std::uint64_t row = 0;
    for (std::size_t k = 0; k < curves_.size(); ++k) {
      const auto& cr = curves_[k];
      const std::size_t n = b_.curves[k].point_count();
      for (std::size_t j = 0; j + 1 < n; ++j) {
        const float s0 = cr.parameter_at_point(j), s1 = cr.parameter_at_point(j + 1);
        for (std::uint32_t i = 0; i < S_ + (j + 2 == n ? 1u : 0u); ++i) {
          const float s =
              std::min(s0 + (s1 - s0) * (static_cast<float>(i) / static_cast<float>(S_)), cr.max_parameter());
          const point p = cr(s);
          position_[row] = glm::vec4(p[0], p[1], p[2], 0);
          if (derivatives_ >= 1) {
            const point d = cr.prime(s);
            derivative_[row] = glm::vec4(d[0], d[1], d[2], 0);
          }
          ++row;
        }
      }
    }
    benchmark::DoNotOptimize(position_.data());
  }

 private:
  using point = std::array<float, 3>;
  const batch& b_;
  std::uint32_t S_;
  int derivatives_;
  std::vector<boost::math::catmull_rom<point>> curves_;
  std::uint64_t rows_ = 0;
  std::vector<glm::vec4> position_, derivative_;
};

void run_boost(benchmark::State& state, std::uint32_t S, float alpha, int derivatives) {
  const std::uint64_t samples = static_cast<std::uint64_t>(state.range(0));
  const batch b = catmull_rom_3d(std::max<std::uint64_t>(1, samples / S), S);
  boost_curves curves(b, S, alpha, derivatives);
  curves.pass();
  for (auto _ : state) curves.pass();
  set_rates(state, curves.rows(), derivatives);
}

// The GPU and another back end on the same batch in turn, the order alternating: each pair runs
// within a few tens of milliseconds (a Boost pass within a quarter of a second), so the ratio of
// its two times is not moved by the machine's drift between runs seconds apart. Reports the
// median of the pairs' ratios (other's time over the GPU's) as paired_ratio.
void run_paired(benchmark::State& state, evaluator& gpu,
                const std::function<std::function<void()>(const validated_batch&)>& other, std::uint32_t S,
                workload w) {
  const std::uint64_t samples = static_cast<std::uint64_t>(state.range(0));
  const validated_batch b(workload_batch(samples, S, w));
  const std::uint64_t rows = batch_layout(b).total_samples();
  buffer_sink sink(rows, false);
  const std::function<void()> other_pass = other(b);
  const auto gpu_pass = [&] { gpu.evaluate(b, {}, sink); };
  gpu_pass();  // warm both
  other_pass();
  const auto seconds = [](const auto& f) {
    const auto start = std::chrono::steady_clock::now();
    f();
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  std::vector<double> ratios;
  for (auto _ : state) {
    const bool gpu_first = ratios.size() % 2 == 0;
    const double t0 = gpu_first ? seconds(gpu_pass) : seconds(other_pass);
    const double t1 = gpu_first ? seconds(other_pass) : seconds(gpu_pass);
    ratios.push_back(gpu_first ? t1 / t0 : t0 / t1);
  }
  std::sort(ratios.begin(), ratios.end());
  state.counters["paired_ratio"] = ratios.empty() ? 0.0 : ratios[ratios.size() / 2];
  state.counters["pairs"] = static_cast<double>(ratios.size());
}

// GLM's catmullRom(v1, v2, v3, v4, s) (uniform) on the same curves, ends duplicated, into the
// same kind of buffer.
void run_glm(benchmark::State& state, std::uint32_t S) {
  const std::uint64_t samples = static_cast<std::uint64_t>(state.range(0));
  const batch b = catmull_rom_3d(std::max<std::uint64_t>(1, samples / S), S);
  const std::uint64_t rows = batch_layout(b).total_samples();
  std::vector<glm::vec4> position(rows);
  auto pass = [&] {
    std::uint64_t row = 0;
    for (const curve& c : b.curves) {
      const auto n = static_cast<std::int64_t>(c.point_count());
      auto p = [&](std::int64_t i) {
        i = std::clamp<std::int64_t>(i, 0, n - 1);
        return glm::vec3(c.points[3 * i], c.points[3 * i + 1], c.points[3 * i + 2]);
      };
      for (std::int64_t j = 0; j + 1 < n; ++j) {
        const glm::vec3 p0 = p(j - 1), p1 = p(j), p2 = p(j + 1), p3 = p(j + 2);
        for (std::uint32_t i = 0; i < S + (j + 2 == n ? 1u : 0u); ++i) {
          position[row++] =
              glm::vec4(glm::catmullRom(p0, p1, p2, p3, static_cast<float>(i) / static_cast<float>(S)), 0);
        }
      }
    }
  };
  pass();
  for (auto _ : state) {
    pass();
    benchmark::DoNotOptimize(position.data());
  }
  set_rates(state, rows, 0);
}

// This machine's memory-copy bandwidth: memcpy of 256 MiB, bytes written per second. Every
// workload's bytes per second is reported as a fraction of it.
void run_memcpy(benchmark::State& state) {
  const std::size_t bytes = static_cast<std::size_t>(state.range(0));
  std::vector<char> from(bytes, 1), to(bytes, 0);
  for (auto _ : state) {
    std::memcpy(to.data(), from.data(), bytes);
    benchmark::DoNotOptimize(to.data());
    benchmark::ClobberMemory();
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes));
}

// A warm 1,000-sample job end to end through the submit API: submit, wait, rows in hand.
void run_submit_latency(benchmark::State& state, gpu_evaluator& e) {
  const batch b = catmull_rom_3d(125, 8);  // 125 segments x 8 + 1 = 1001 samples
  e.submit(b).get();                       // warm: pipelines
  for (auto _ : state) {
    samples s = e.submit(b).get();
    benchmark::DoNotOptimize(s.position.data());
  }
  set_rates(state, batch_layout(b).total_samples(), 0);
}

// A warm pass (pipelines, chunk buffers, the output's first touch), then the timed passes of
// `b` into `sink`: rows and bytes per second, and the kernels' rate where the device times them.
// A batch the back end refuses (a device limit) ends the benchmark with the error.
void time_passes(benchmark::State& state, evaluator& e, const validated_batch& b, const eval_options& options,
                 buffer_sink& sink, std::uint64_t rows, std::uint64_t row_bytes) {
  try {
    e.evaluate(b, options, sink);
  } catch (const input_error& err) {
    state.SkipWithError(err.what());
    return;
  }
  double device_seconds = 0;
  for (auto _ : state) {
    e.evaluate(b, options, sink);
    device_seconds += e.last_stats().device_seconds;
    benchmark::DoNotOptimize(sink.data());
  }
  set_rates(state, rows, options.derivatives, row_bytes);
  if (device_seconds > 0) {
    state.counters["kernel_items_per_second"] =
        benchmark::Counter(static_cast<double>(state.iterations() * rows) / device_seconds);
  }
}

void run(benchmark::State& state, evaluator& e, std::uint32_t S, int derivatives, workload w = {}) {
  const std::uint64_t samples = static_cast<std::uint64_t>(state.range(0));
  // Validated once, as a job file is when it is read: each pass is the evaluation alone.
  const validated_batch b(workload_batch(samples, S, w));
  const std::uint64_t rows = batch_layout(b).total_samples();
  buffer_sink sink(rows, derivatives >= 1, w.row_components);
  eval_options options;
  options.derivatives = derivatives;
  time_passes(state, e, b, options, sink, rows, row_format{w.row_components}.row_bytes());
}

// --- One long natural curve (natural_long_1d) ---

// One 1-D natural spline of `points` points (a random walk), S = 1: the tridiagonal solve of one
// long system is the work; rows of one float (row_format).
void run_natural_long(benchmark::State& state, evaluator& e) {
  const auto n = static_cast<std::uint64_t>(state.range(0));
  std::mt19937 rng(13);
  std::normal_distribution<float> step(0.0f, 1.0f);
  curve c;
  c.type = curve_type::natural;
  c.components = 1;
  c.samples_per_segment = 1;
  c.points.resize(n);
  float y = 0.0f;
  for (float& v : c.points.own()) v = y += step(rng);
  batch b;
  b.curves.push_back(std::move(c));
  const validated_batch vb(std::move(b));
  const std::uint64_t rows = batch_layout(vb).total_samples();
  buffer_sink sink(rows, false, 1);
  // The default budget holds about 2.8 M points of one solve on lavapipe; the device's largest
  // binding 8 M points (an error says so, and the GPU run reports it).
  eval_options options;
  options.memory_budget = 2ull << 30;
  time_passes(state, e, vb, options, sink, rows, 4);
}

// --- Series at abscissae: SciPy's use (natural_x_1d, pchip_x_1d) ---

// `curves` series of 1,000 values at one array of uneven abscissae (steps drawn in [0.5, 1.5)),
// each evaluated at the same 1,000 uneven query points inside the range (sorted, as a user's
// times are): CubicSpline(x, y, axis=1)(xq) in SciPy's terms, a 1-D y of shape (curves, 1000).
// The curves borrow the shared x and queries (vkinterp::values), as a numpy caller's would; the
// values are each curve's own, and the results come as packed rows of one float (row_format).
// Each pass is construction (the slopes) and evaluation.
struct abscissa_series {
  std::shared_ptr<const std::vector<double>> x, queries;
  std::vector<float> y;
};

abscissa_series abscissa_data(std::uint64_t curves, std::uint32_t n, std::uint32_t queries) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> step(0.5, 1.5), unit(0.0, 1.0);
  std::uniform_real_distribution<float> value(-10.0f, 10.0f);
  std::vector<double> x(n), q(queries);
  for (std::uint32_t i = 1; i < n; ++i) x[i] = x[i - 1] + step(rng);
  for (double& v : q) v = x.back() * unit(rng);
  std::sort(q.begin(), q.end());
  abscissa_series d;
  d.x = std::make_shared<const std::vector<double>>(std::move(x));
  d.queries = std::make_shared<const std::vector<double>>(std::move(q));
  d.y.resize(curves * n);
  for (float& v : d.y) v = value(rng);
  return d;
}

batch abscissa_batch(const abscissa_series& d, curve_type type) {
  const std::size_t n = d.x->size();
  batch b;
  for (std::size_t k = 0; k < d.y.size() / n; ++k) {
    curve c;
    c.type = type;
    c.components = 1;
    c.points = values<float>::borrow(d.y.data() + k * n, n);
    c.x = values<double>::borrow(d.x->data(), n, d.x);
    c.at_x = values<double>::borrow(d.queries->data(), d.queries->size(), d.queries);
    b.curves.push_back(std::move(c));
  }
  return b;
}

void run_abscissae(benchmark::State& state, evaluator& e, curve_type type) {
  const abscissa_series d = abscissa_data(static_cast<std::uint64_t>(state.range(0)), 1000, 1000);
  const validated_batch b(abscissa_batch(d, type));
  const std::uint64_t rows = batch_layout(b).total_samples();
  buffer_sink sink(rows, false, 1);  // a float a value, as a numpy caller takes them
  time_passes(state, e, b, {}, sink, rows, 4);
}

// The same series through evaluate_series, the Python classes' path (docs/MATH.md section 17):
// what depends on x alone once for all of them. Each pass validates the batch and evaluates it,
// as a caller's call does, into one float a value.
void run_abscissae_series(benchmark::State& state, evaluator& e, curve_type type) {
  const abscissa_series d = abscissa_data(static_cast<std::uint64_t>(state.range(0)), 1000, 1000);
  const batch b = abscissa_batch(d, type);
  const std::uint64_t rows = batch_layout(b).total_samples();
  std::vector<float> out(rows);
  e.evaluate_series(b, {}, out.data());  // warm
  double device_seconds = 0;
  for (auto _ : state) {
    e.evaluate_series(b, {}, out.data());
    device_seconds += e.last_stats().device_seconds;
    benchmark::DoNotOptimize(out.data());
  }
  set_rates(state, rows, 0, sizeof(float));
  if (device_seconds > 0) {
    state.counters["kernel_items_per_second"] =
        benchmark::Counter(static_cast<double>(state.iterations() * rows) / device_seconds);
  }
}

void run_abscissae_parallel(benchmark::State& state, cpu_parallel& e, curve_type type) {
  const abscissa_series d = abscissa_data(static_cast<std::uint64_t>(state.range(0)), 1000, 1000);
  const validated_batch b(abscissa_batch(d, type));
  const std::uint64_t rows = batch_layout(b).total_samples();
  std::vector<glm::vec4> position(rows);
  const cpu_parallel::plan plan = e.split(b);
  e.evaluate(plan, {}, position.data(), nullptr);  // warm
  for (auto _ : state) {
    e.evaluate(plan, {}, position.data(), nullptr);
    benchmark::DoNotOptimize(position.data());
  }
  set_rates(state, rows, 0);
  state.counters["threads"] = e.threads();
}

// --- Record mode: the kernels on buffers an application keeps in device memory ---

// What an application makes on the engine's device for record mode (docs/EMBEDDING.md), through
// the library's own buffer helpers: buffers in device-local memory where the device has it (or
// host-visible ones to upload and read back), a reusable command buffer with two timestamps
// around what it records, a fence. Throws on a failed call (vkinterp::vulkan_error).
class device_session {
 public:
  using buffer = detail::mapped_buffer;

  explicit device_session(context& ctx) : st_(detail::state_of(ctx)) {
    if (!st_.info.limits.timestamps) throw std::runtime_error("the device's compute queue has no timestamps");
    const detail::vk_dispatch& vk = st_.vk;
    VkCommandPoolCreateInfo pool{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pool.queueFamilyIndex = st_.queue_family;
    VkCommandPool p = VK_NULL_HANDLE;
    check(vk.vkCreateCommandPool(st_.device, &pool, nullptr, &p), "vkCreateCommandPool");
    pool_ = {vk, st_.device, p};
    VkQueryPoolCreateInfo query{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
    query.queryType = VK_QUERY_TYPE_TIMESTAMP;
    query.queryCount = 2;
    VkQueryPool q = VK_NULL_HANDLE;
    check(vk.vkCreateQueryPool(st_.device, &query, nullptr, &q), "vkCreateQueryPool");
    queries_ = {vk, st_.device, q};
    VkFenceCreateInfo fence{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
    VkFence f = VK_NULL_HANDLE;
    check(vk.vkCreateFence(st_.device, &fence, nullptr, &f), "vkCreateFence");
    fence_ = {vk, st_.device, f};
  }

  // For the device only (device-local where the device has it), or mapped (host-visible).
  buffer make_buffer(VkDeviceSize bytes, VkBufferUsageFlags usage, bool host_visible) {
    if (!host_visible) return detail::make_device_buffer(st_, bytes, usage);
    return detail::make_mapped_buffer(st_, bytes, usage,
                                      detail::choose_memory_type(st_, VK_MEMORY_PROPERTY_HOST_CACHED_BIT));
  }
  const detail::context_state& state() const noexcept { return st_; }

  // A command buffer that can be submitted again and again: `body` recorded between two
  // timestamps (the second after everything the body records has finished).
  VkCommandBuffer record(const std::function<void(VkCommandBuffer)>& body) {
    VkCommandBufferAllocateInfo info{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
    info.commandPool = pool_.get();
    info.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
    info.commandBufferCount = 1;
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    check(vkAllocateCommandBuffers(st_.device, &info, &cmd), "vkAllocateCommandBuffers");
    VkCommandBufferBeginInfo begin{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
    check(vkBeginCommandBuffer(cmd, &begin), "vkBeginCommandBuffer");
    vkCmdResetQueryPool(cmd, queries_.get(), 0, 2);
    vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_TOP_OF_PIPE_BIT, queries_.get(), 0);
    body(cmd);
    vkCmdWriteTimestamp(cmd, VK_PIPELINE_STAGE_BOTTOM_OF_PIPE_BIT, queries_.get(), 1);
    check(vkEndCommandBuffer(cmd), "vkEndCommandBuffer");
    return cmd;
  }

  // Submits `cmd`, waits for it, and returns the seconds between its timestamps.
  double run(VkCommandBuffer cmd) {
    VkSubmitInfo submit{VK_STRUCTURE_TYPE_SUBMIT_INFO};
    submit.commandBufferCount = 1;
    submit.pCommandBuffers = &cmd;
    const VkFence fence = fence_.get();
    check(detail::queue_submit(st_, 1, &submit, fence), "vkQueueSubmit");
    check(vkWaitForFences(st_.device, 1, &fence, VK_TRUE, UINT64_MAX), "vkWaitForFences");
    check(vkResetFences(st_.device, 1, &fence), "vkResetFences");
    std::uint64_t ticks[2] = {};
    check(vkGetQueryPoolResults(st_.device, queries_.get(), 0, 2, sizeof ticks, ticks, sizeof ticks[0],
                                VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT),
          "vkGetQueryPoolResults");
    return detail::timestamp_seconds(st_.info.limits, ticks[0], ticks[1]);
  }

  // A barrier from `src` writes to `dst` accesses, over all memory.
  static void barrier(VkCommandBuffer cmd, VkPipelineStageFlags src_stage, VkAccessFlags src,
                      VkPipelineStageFlags dst_stage, VkAccessFlags dst) {
    VkMemoryBarrier b{VK_STRUCTURE_TYPE_MEMORY_BARRIER};
    b.srcAccessMask = src;
    b.dstAccessMask = dst;
    vkCmdPipelineBarrier(cmd, src_stage, dst_stage, 0, 1, &b, 0, nullptr, 0, nullptr);
  }

 private:
  static void check(VkResult r, const char* call) { detail::check(r, call); }
  detail::context_state& st_;
  detail::unique_command_pool pool_;  // frees its command buffers
  detail::unique_query_pool queries_;
  detail::unique_fence fence_;
};

// The device's own copy bandwidth: vkCmdCopyBuffer between two device-local buffers of 256 MiB,
// bytes written per second of the device's timestamps (the figure the record-mode kernels are
// compared with).
void run_device_copy(benchmark::State& state, context& ctx) {
  const auto bytes = static_cast<VkDeviceSize>(state.range(0));
  try {
    device_session d(ctx);
    const auto from = d.make_buffer(bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT, false);
    const auto to = d.make_buffer(bytes, VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT, false);
    const VkCommandBuffer cmd = d.record([&](VkCommandBuffer c) {
      vkCmdFillBuffer(c, from.buffer.get(), 0, bytes, 0x3f800000u);
      device_session::barrier(c, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                              VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT);
    });
    d.run(cmd);
    const VkCommandBuffer copy = d.record([&](VkCommandBuffer c) {
      // Orders the previous iteration's writes before this one's.
      device_session::barrier(c, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                              VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT);
      const VkBufferCopy region{0, 0, bytes};
      vkCmdCopyBuffer(c, from.buffer.get(), to.buffer.get(), 1, &region);
    });
    d.run(copy);
    for (auto _ : state) state.SetIterationTime(d.run(copy));
    state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes));
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
  }
}

// Record mode (docs/EMBEDDING.md) as an application drawing the same thing every frame uses it:
// `job` (a recorded_job or a recorded_gradient) prepared once, its inputs uploaded once into a
// device-local buffer, its results written into another; each iteration submits the same command
// buffer again and waits. Time is the device's, from timestamps around the recorded dispatches.
// The results are read back once and given to `check`, which returns what is wrong with them
// (empty: nothing). Returns the iterations' wall time (submission and wait), or -1 after an error.
template <class Job, class Check>
double time_recorded(benchmark::State& state, context& ctx, Job& job, Check check) {
  device_session d(ctx);
  const auto upload = d.make_buffer(job.input_bytes(), VK_BUFFER_USAGE_TRANSFER_SRC_BIT, true);
  const auto in = d.make_buffer(job.input_bytes(), job.input_usage() | VK_BUFFER_USAGE_TRANSFER_DST_BIT, false);
  const auto out = d.make_buffer(job.output_bytes(), job.output_usage() | VK_BUFFER_USAGE_TRANSFER_SRC_BIT, false);
  const auto readback = d.make_buffer(job.output_bytes(), VK_BUFFER_USAGE_TRANSFER_DST_BIT, true);
  std::memcpy(upload.mapped, job.inputs(), job.input_bytes());
  detail::flush(d.state(), upload);
  d.run(d.record([&](VkCommandBuffer c) {
    const VkBufferCopy region{0, 0, job.input_bytes()};
    vkCmdCopyBuffer(c, upload.buffer.get(), in.buffer.get(), 1, &region);
    device_session::barrier(c, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT,
                            VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_READ_BIT);
  }));
  const VkCommandBuffer kernels = d.record([&](VkCommandBuffer c) {
    // Orders the previous iteration's writes (and the check's copy) before this one's.
    device_session::barrier(c, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_TRANSFER_BIT,
                            VK_ACCESS_SHADER_WRITE_BIT | VK_ACCESS_TRANSFER_READ_BIT,
                            VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT);
    job.record(c, {in.buffer.get(), 0, job.input_bytes()}, {out.buffer.get(), 0, job.output_bytes()});
  });
  d.run(kernels);
  d.run(d.record([&](VkCommandBuffer c) {
    device_session::barrier(c, VK_PIPELINE_STAGE_COMPUTE_SHADER_BIT, VK_ACCESS_SHADER_WRITE_BIT,
                            VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_READ_BIT);
    const VkBufferCopy region{0, 0, job.output_bytes()};
    vkCmdCopyBuffer(c, out.buffer.get(), readback.buffer.get(), 1, &region);
    device_session::barrier(c, VK_PIPELINE_STAGE_TRANSFER_BIT, VK_ACCESS_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_HOST_BIT,
                            VK_ACCESS_HOST_READ_BIT);
  }));
  detail::invalidate(d.state(), readback);
  if (const std::string wrong = check(readback.mapped); !wrong.empty()) {
    state.SkipWithError(wrong.c_str());
    return -1;
  }
  double wall = 0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    state.SetIterationTime(d.run(kernels));
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  return wall;
}

// Curves in record mode; the rows are checked against the engine's evaluate(), bit for bit.
void run_recorded(benchmark::State& state, context& ctx, gpu_evaluator& e, std::uint32_t S, workload w) {
  const auto wanted = static_cast<std::uint64_t>(state.range(0));
  const batch b = catmull_rom_3d(std::max<std::uint64_t>(1, wanted / S), S, w.type, w.exponent);
  try {
    recorded_job job = e.prepare_record(b);
    const double wall = time_recorded(state, ctx, job, [&](const void* bytes) {
      const samples got = job.unpack(bytes), want = e.evaluate(b);
      const bool same =
          got.position.size() == want.position.size() &&
          std::memcmp(got.position.data(), want.position.data(), want.position.size() * sizeof(glm::vec4)) == 0;
      return same ? std::string() : std::string("the recorded job's rows differ from evaluate()'s");
    });
    if (wall < 0) return;
    const std::uint64_t rows = batch_layout(b).total_samples();
    set_rates(state, rows, 0);
    state.counters["wall_items_per_second"] =
        benchmark::Counter(static_cast<double>(state.iterations() * rows) / std::max(wall, 1e-9));
  } catch (const std::exception& error) {
    state.SkipWithError(error.what());
  }
}

// --- Colour: 4K x 4K gradients and 4x upscales (docs/COLOUR.md) ---

// The five stops of docs/images/compare.png: a near-step at 0.3-0.35 and a dark-to-light run.
gradient_spec gradient_4k(std::uint32_t side) {
  gradient_spec g;
  g.stops = parse_stops("0:#1a2a6c,0.3:#b21f1f,0.35:#fdbb2d,0.7:#22c1c3,1:#fdfdfd");
  g.method = colour_method::artifact_free;
  g.space = colour_space::oklab;
  g.width = g.height = side;
  return g;
}

// A `side` x `side` picture with smooth regions, edges and noise, the mix an upscaler meets.
image test_picture(std::uint32_t side) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> noise(-24, 24);
  image im;
  im.width = im.height = side;
  im.rgba.resize(std::uint64_t{side} * side * 4);
  for (std::uint32_t y = 0; y < side; ++y) {
    for (std::uint32_t x = 0; x < side; ++x) {
      const bool block = ((x / 64) + (y / 64)) % 2 == 0;
      const int base[3] = {static_cast<int>(255 * x / side), block ? 200 : 40, static_cast<int>(255 * y / side)};
      std::uint16_t* p = &im.rgba[(std::uint64_t{y} * side + x) * 4];
      for (int c = 0; c < 3; ++c) p[c] = static_cast<std::uint16_t>(std::clamp(base[c] + noise(rng), 0, 255));
      p[3] = 255;
    }
  }
  return im;
}

void run_gradient(benchmark::State& state, image_engine& e) {
  const gradient_spec spec = gradient_4k(static_cast<std::uint32_t>(state.range(0)));
  image_result r;       // one result, reused like an application's frame
  e.gradient(spec, r);  // warm: pipelines, buffers, first touch of the result
  double device_seconds = 0;
  for (auto _ : state) {
    e.gradient(spec, r);
    device_seconds += std::max(0.0, r.device_seconds);
    benchmark::DoNotOptimize(r.pixels.rgba.data());
  }
  const auto pixels = static_cast<double>(spec.width) * spec.height;
  state.SetItemsProcessed(static_cast<std::int64_t>(static_cast<double>(state.iterations()) * pixels));
  state.SetBytesProcessed(static_cast<std::int64_t>(static_cast<double>(state.iterations()) * pixels * 4));
  if (device_seconds > 0) {
    state.counters["kernel_items_per_second"] =
        benchmark::Counter(static_cast<double>(state.iterations()) * pixels / device_seconds);
  }
}

// A recorded image job's rates: `pixels` of 4 bytes an iteration, by the device's clock, and by
// the wall clock around submission and wait (`wall`, all iterations).
void set_recorded_pixel_rates(benchmark::State& state, double pixels, double wall) {
  const auto iterations = static_cast<double>(state.iterations());
  state.SetItemsProcessed(static_cast<std::int64_t>(iterations * pixels));
  state.SetBytesProcessed(static_cast<std::int64_t>(iterations * pixels * 4));
  state.counters["wall_items_per_second"] = benchmark::Counter(iterations * pixels / std::max(wall, 1e-9));
}

// A gradient in record mode (an application's animated background, say), into device-local
// memory; the pixels are checked against the engine's gradient(), bit for bit.
void run_gradient_recorded(benchmark::State& state, context& ctx, gpu_image_engine& e) {
  const gradient_spec spec = gradient_4k(static_cast<std::uint32_t>(state.range(0)));
  try {
    recorded_gradient job = e.prepare_gradient(spec);
    const double wall = time_recorded(state, ctx, job, [&](const void* bytes) {
      return job.unpack(bytes).rgba == e.gradient(spec).pixels.rgba
                 ? std::string()
                 : std::string("the recorded gradient's pixels differ from gradient()'s");
    });
    if (wall < 0) return;
    set_recorded_pixel_rates(state, static_cast<double>(spec.width) * spec.height, wall);
  } catch (const std::exception& error) {
    state.SkipWithError(error.what());
  }
}

// The CPU reference on every core: the picture cut into one band of rows per thread, each
// rendered by its own engine with the axis moved up by the band's first row, then copied into
// the frame.
void run_gradient_parallel(benchmark::State& state) {
  const gradient_spec whole = gradient_4k(static_cast<std::uint32_t>(state.range(0)));
  const unsigned threads = std::max(1u, std::thread::hardware_concurrency());
  std::vector<std::unique_ptr<image_engine>> engines;
  std::vector<gradient_spec> bands;
  std::vector<std::uint32_t> first_row;
  const std::uint32_t rows = (whole.height + threads - 1) / threads;
  for (std::uint32_t y0 = 0; y0 < whole.height; y0 += rows) {
    gradient_spec band = whole;
    band.height = std::min(rows, whole.height - y0);
    const float middle = static_cast<float>(whole.height) / 2 - static_cast<float>(y0);
    band.from = glm::vec2(0, middle);
    band.to = glm::vec2(static_cast<float>(whole.width), middle);
    bands.push_back(band);
    first_row.push_back(y0);
    engines.push_back(make_cpu_image_engine());
  }
  std::vector<image_result> parts(bands.size());
  std::vector<std::uint16_t> frame(std::uint64_t{whole.width} * whole.height * 4);
  auto render = [&] {
    std::vector<std::thread> pool;
    for (std::size_t i = 0; i < bands.size(); ++i) {
      pool.emplace_back([&, i] {
        engines[i]->gradient(bands[i], parts[i]);
        std::copy(parts[i].pixels.rgba.begin(), parts[i].pixels.rgba.end(),
                  frame.begin() + static_cast<std::ptrdiff_t>(std::uint64_t{first_row[i]} * whole.width * 4));
      });
    }
    for (std::thread& t : pool) t.join();
  };
  render();  // warm
  for (auto _ : state) {
    render();
    benchmark::DoNotOptimize(frame.data());
  }
  const auto pixels = static_cast<double>(whole.width) * whole.height;
  state.SetItemsProcessed(static_cast<std::int64_t>(static_cast<double>(state.iterations()) * pixels));
  state.SetBytesProcessed(static_cast<std::int64_t>(static_cast<double>(state.iterations()) * pixels * 4));
  state.counters["threads"] = static_cast<double>(bands.size());
}

void run_upscale(benchmark::State& state, image_engine& e) {
  const image in = test_picture(static_cast<std::uint32_t>(state.range(0)));
  upscale_spec spec;
  spec.scale = 4;
  spec.method = upscale_method::artifact_free;
  image_result r;
  e.upscale(in, spec, r);  // warm
  double device_seconds = 0;
  for (auto _ : state) {
    e.upscale(in, spec, r);
    device_seconds += std::max(0.0, r.device_seconds);
    benchmark::DoNotOptimize(r.pixels.rgba.data());
  }
  const double pixels = 16.0 * in.width * in.height;  // output pixels
  state.SetItemsProcessed(static_cast<std::int64_t>(static_cast<double>(state.iterations()) * pixels));
  state.SetBytesProcessed(static_cast<std::int64_t>(static_cast<double>(state.iterations()) * pixels * 4));
  if (device_seconds > 0) {
    state.counters["kernel_items_per_second"] =
        benchmark::Counter(static_cast<double>(state.iterations()) * pixels / device_seconds);
  }
}

// An upscale in record mode (a renderer's low-resolution frame scaled up every frame): the 8-bit
// pixels uploaded once into a device-local buffer and decoded on the device, the output written
// into another; the pixels are checked against the engine's upscale(), bit for bit.
void run_upscale_recorded(benchmark::State& state, context& ctx, gpu_image_engine& e) {
  const image in = test_picture(static_cast<std::uint32_t>(state.range(0)));
  upscale_spec spec;
  spec.scale = 4;
  spec.method = upscale_method::artifact_free;
  try {
    recorded_upscale job = e.prepare_upscale(in.width, in.height, spec);
    // time_recorded uploads a job's inputs(): here the application's pixels.
    struct with_pixels {
      recorded_upscale& job;
      std::vector<std::uint8_t> bytes;
      VkDeviceSize input_bytes() const { return job.input_bytes(); }
      const void* inputs() const { return bytes.data(); }
      VkBufferUsageFlags input_usage() const { return job.input_usage(); }
      VkDeviceSize output_bytes() const { return job.output_bytes(); }
      VkBufferUsageFlags output_usage() const { return job.output_usage(); }
      void record(VkCommandBuffer c, const buffer_region& i, const buffer_region& o) { job.record(c, i, o); }
    } w{job, std::vector<std::uint8_t>(in.rgba.begin(), in.rgba.end())};
    const double wall = time_recorded(state, ctx, w, [&](const void* bytes) {
      return job.unpack(bytes).rgba == e.upscale(in, spec).pixels.rgba
                 ? std::string()
                 : std::string("the recorded upscale's pixels differ from upscale()'s");
    });
    if (wall < 0) return;
    set_recorded_pixel_rates(state, static_cast<double>(job.width()) * job.height(), wall);
  } catch (const std::exception& error) {
    state.SkipWithError(error.what());
  }
}

// Runs argv with stdout and stderr discarded; true when it exits with status 0.
bool run_quietly(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 1, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return false;
  int status = 0;
  if (waitpid(pid, &status, 0) != pid) return false;
  return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

// ImageMagick's own resize of the same picture with its Catmull-Rom filter, as a user would
// run it: `convert in.ppm -filter Catrom -resize 400% null:`. The input is an uncompressed PPM
// and the output is discarded, so PNG coding is left out on both sides; process start and
// reading the PPM stay in (the `read_only` run measures them alone). `threads` 0: ImageMagick's
// default (every core).
void run_imagemagick(benchmark::State& state, int threads, bool read_only) {
  const auto side = static_cast<std::uint32_t>(state.range(0));
  const image in = test_picture(side);
  char dir_template[] = "/tmp/vkinterp_bench_XXXXXX";
  if (!mkdtemp(dir_template)) {
    state.SkipWithError("cannot make a temporary folder");
    return;
  }
  const std::string dir = dir_template, ppm = dir + "/in.ppm";
  {
    std::string bytes = fmt::format("P6\n{} {}\n255\n", side, side);
    for (std::uint64_t i = 0; i < std::uint64_t{side} * side; ++i) {
      for (int c = 0; c < 3; ++c) bytes.push_back(static_cast<char>(in.rgba[i * 4 + c]));
    }
    std::FILE* f = std::fopen(ppm.c_str(), "wb");
    const bool ok = f && std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
    if (f) std::fclose(f);
    if (!ok) {
      state.SkipWithError("cannot write the input picture");
      return;
    }
  }
  std::vector<std::string> args = {"convert"};
  if (threads > 0) args.insert(args.end(), {"-limit", "thread", std::to_string(threads)});
  args.push_back(ppm);
  if (!read_only) args.insert(args.end(), {"-filter", "Catrom", "-resize", "400%"});
  args.push_back("null:");
  if (!run_quietly(args)) {
    state.SkipWithError("ImageMagick's convert is not installed or failed (apt-get install imagemagick)");
  } else {
    for (auto _ : state) {
      if (!run_quietly(args)) {
        state.SkipWithError("convert failed");
        break;
      }
    }
    state.SetItemsProcessed(static_cast<std::int64_t>(static_cast<double>(state.iterations()) * 16.0 * side * side));
  }
  std::remove(ppm.c_str());
  rmdir(dir.c_str());
}

void register_colour(const std::shared_ptr<context>& ctx) {
  auto cpu = std::shared_ptr<image_engine>(make_cpu_image_engine());
  std::shared_ptr<gpu_image_engine> gpu;
  if (ctx) gpu = std::shared_ptr<gpu_image_engine>(make_gpu_image_engine(ctx));
  const auto reg = [](const std::string& name, auto fn, std::int64_t arg) {
    benchmark::RegisterBenchmark(name.c_str(), fn)->Arg(arg)->Unit(benchmark::kMillisecond)->UseRealTime();
  };
  reg(
      "gradient_4k/cpu_reference", [cpu](benchmark::State& s) { run_gradient(s, *cpu); }, 4096);
  reg(
      "gradient_4k/cpu_parallel", [](benchmark::State& s) { run_gradient_parallel(s); }, 4096);
  if (gpu) {
    reg(
        "gradient_4k/gpu", [gpu](benchmark::State& s) { run_gradient(s, *gpu); }, 4096);
    benchmark::RegisterBenchmark("gradient_4k/gpu_recorded",
                                 [ctx, gpu](benchmark::State& s) { run_gradient_recorded(s, *ctx, *gpu); })
        ->Arg(4096)
        ->Unit(benchmark::kMillisecond)
        ->UseManualTime();
  }
  reg(
      "upscale_4x/cpu_reference", [cpu](benchmark::State& s) { run_upscale(s, *cpu); }, 1024);
  if (gpu) {
    reg(
        "upscale_4x/gpu", [gpu](benchmark::State& s) { run_upscale(s, *gpu); }, 1024);
    benchmark::RegisterBenchmark("upscale_4x/gpu_recorded",
                                 [ctx, gpu](benchmark::State& s) { run_upscale_recorded(s, *ctx, *gpu); })
        ->Arg(1024)
        ->Unit(benchmark::kMillisecond)
        ->UseManualTime();
  }
  reg(
      "upscale_4x/imagemagick", [](benchmark::State& s) { run_imagemagick(s, 0, false); }, 1024);
  reg(
      "upscale_4x/imagemagick_1thread", [](benchmark::State& s) { run_imagemagick(s, 1, false); }, 1024);
  reg(
      "upscale_4x/imagemagick_read_only", [](benchmark::State& s) { run_imagemagick(s, 0, true); }, 1024);
}

// A seeded terrain of side x side control points: the surface_bspline workload.
surface terrain(std::uint32_t side) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<float> d(-0.5f, 0.5f);
  surface s;
  s.type = surface_type::bspline;
  s.rows = side;
  s.cols = side;
  s.points.reserve(std::uint64_t{side} * side * 3);
  for (std::uint32_t r = 0; r < side; ++r) {
    for (std::uint32_t c = 0; c < side; ++c) {
      s.points.insert(s.points.end(),
                      {static_cast<float>(c), static_cast<float>(r),
                       std::sin(0.05f * static_cast<float>(c)) * std::cos(0.04f * static_cast<float>(r)) + d(rng)});
    }
  }
  s.samples_u = 8;
  s.samples_v = 8;
  return s;
}

// The surface with normals, into one result kept between passes (the engine's reuse): samples
// and bytes written (position and normal, vec4 each) per second, and the kernels' rate.
void run_surface(benchmark::State& state, surface_engine& e) {
  const std::vector<surface> surfaces{terrain(static_cast<std::uint32_t>(state.range(0)))};
  const surface_options options{.derivatives = 0, .normals = true};
  surface_samples out;
  e.evaluate(surfaces, options, out);  // warm: pipelines, buffers, the result's first touch
  double device_seconds = 0;
  for (auto _ : state) {
    e.evaluate(surfaces, options, out);
    device_seconds += out.device_seconds;
    benchmark::DoNotOptimize(out.position.data());
  }
  const std::uint64_t rows = out.first.back();
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * rows));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * rows * 32));
  if (device_seconds > 0) {
    state.counters["kernel_items_per_second"] =
        benchmark::Counter(static_cast<double>(state.iterations() * rows) / device_seconds);
  }
}

// The GPU and the CPU reference on the surface workload in turn, the order alternating, as
// run_paired does for curves: the median of the pairs' ratios (the reference's time over the
// GPU's) as paired_ratio.
void run_paired_surface(benchmark::State& state, surface_engine& gpu, surface_engine& cpu) {
  const std::vector<surface> surfaces{terrain(static_cast<std::uint32_t>(state.range(0)))};
  const surface_options options{.derivatives = 0, .normals = true};
  surface_samples a, b;
  gpu.evaluate(surfaces, options, a);
  cpu.evaluate(surfaces, options, b);
  const auto seconds = [&](surface_engine& e, surface_samples& out) {
    const auto start = std::chrono::steady_clock::now();
    e.evaluate(surfaces, options, out);
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  std::vector<double> ratios;
  for (auto _ : state) {
    const bool gpu_first = ratios.size() % 2 == 0;
    const double t0 = gpu_first ? seconds(gpu, a) : seconds(cpu, b);
    const double t1 = gpu_first ? seconds(cpu, b) : seconds(gpu, a);
    ratios.push_back(gpu_first ? t1 / t0 : t0 / t1);
  }
  std::sort(ratios.begin(), ratios.end());
  state.counters["paired_ratio"] = ratios.empty() ? 0.0 : ratios[ratios.size() / 2];
  state.counters["pairs"] = static_cast<double>(ratios.size());
}

void register_surfaces(const std::shared_ptr<context>& ctx) {
  const auto reg = [](const std::string& name, auto fn) {
    benchmark::RegisterBenchmark(name.c_str(), fn)->Arg(1000)->Unit(benchmark::kMillisecond)->UseRealTime();
  };
  auto cpu = std::shared_ptr<surface_engine>(make_cpu_surface_engine());
  auto parallel =
      std::shared_ptr<surface_engine>(make_cpu_surface_engine(std::max(1u, std::thread::hardware_concurrency())));
  reg("surface_bspline/cpu_reference", [cpu](benchmark::State& s) { run_surface(s, *cpu); });
  reg("surface_bspline/cpu_parallel", [parallel](benchmark::State& s) { run_surface(s, *parallel); });
  if (ctx) {
    auto gpu = std::shared_ptr<surface_engine>(make_gpu_surface_engine(ctx));
    reg("surface_bspline/gpu", [gpu](benchmark::State& s) { run_surface(s, *gpu); });
    benchmark::RegisterBenchmark("paired_surface_bspline/gpu_vs_cpu_reference",
                                 [gpu, cpu](benchmark::State& s) { run_paired_surface(s, *gpu, *cpu); })
        ->Arg(1000)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime()
        ->Iterations(5);
  }
}

// The frames workload: 200 random-walk cardinal curves of 1,001 points, 50 samples a segment
// (10,000,200 rows), rotation-minimizing frames with curvature and torsion, on `threads` host
// threads after the evaluator's rows.
void run_frames(benchmark::State& state, evaluator& e, unsigned threads) {
  std::mt19937 rng(23);
  std::uniform_real_distribution<float> d(-1.0f, 1.0f);
  batch b;
  for (int i = 0; i < 200; ++i) {
    curve c;
    c.samples_per_segment = 50;
    std::vector<float> p;
    float x = 0, y = 0, z = 0;
    for (int k = 0; k < 1001; ++k) {
      x += d(rng), y += d(rng), z += d(rng);
      p.insert(p.end(), {x, y, z});
    }
    c.points = std::move(p);
    b.curves.push_back(std::move(c));
  }
  const validated_batch vb(std::move(b));
  std::uint64_t rows = 0;
  for (auto _ : state) {
    const curve_frames f = compute_frames(e, vb, {.threads = threads});
    rows = f.tangent.size();
    benchmark::DoNotOptimize(f.normal.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * rows));
}

void register_frames(const std::shared_ptr<context>& ctx) {
  const auto reg = [](const std::string& name, auto fn) {
    benchmark::RegisterBenchmark(name.c_str(), fn)->Unit(benchmark::kMillisecond)->UseRealTime();
  };
  auto cpu = std::shared_ptr<evaluator>(make_cpu_evaluator());
  const unsigned all = std::max(1u, std::thread::hardware_concurrency());
  reg("frames_rmf/cpu_reference_1thread", [cpu](benchmark::State& s) { run_frames(s, *cpu, 1); });
  reg("frames_rmf/cpu_reference", [cpu, all](benchmark::State& s) { run_frames(s, *cpu, all); });
  if (ctx) {
    auto gpu = std::shared_ptr<evaluator>(make_gpu_evaluator(ctx));
    reg("frames_rmf/gpu", [gpu, all](benchmark::State& s) { run_frames(s, *gpu, all); });
  }
}

void register_all() {
  const auto reg = [](const std::string& name, auto fn, std::int64_t arg) {
    benchmark::RegisterBenchmark(name.c_str(), fn)->Arg(arg)->Unit(benchmark::kMillisecond)->UseRealTime();
  };
  constexpr std::int64_t million_x8 = 8'000'000;  // 1,000,000 segments x 8 samples
  const workload uniform{}, centripetal{curve_type::cardinal, 0.5f}, natural{curve_type::natural, 0.0f};
  auto cpu = std::shared_ptr<evaluator>(make_cpu_evaluator());
  auto parallel = std::make_shared<cpu_parallel>();
  std::shared_ptr<gpu_evaluator> gpu;
  // The engine measures its output path at creation; the other paths the device can run go too,
  // each as its own back end (gpu_texel_buffer, gpu_storage_buffer, gpu_storage_buffer_64), for
  // the curve workloads.
  std::vector<std::pair<std::string, std::shared_ptr<gpu_evaluator>>> others;
  if (auto ctx = gpu_context()) {
    gpu = std::shared_ptr<gpu_evaluator>(make_gpu_evaluator(ctx));
    benchmark::AddCustomContext("output_binding", fmt::format("{} (measured)", to_string(gpu->output())));
    for (const output_binding path :
         {output_binding::texel_buffer, output_binding::storage_buffer, output_binding::storage_buffer_64}) {
      if (path == gpu->output()) continue;
      gpu_options o;
      o.output_binding = path;
      try {
        others.emplace_back(std::string("gpu_") + to_string(path), make_gpu_evaluator(ctx, o));
      } catch (const input_error&) {
        // a path the device cannot run (64-bit words without shaderInt64)
      }
    }
  }

  reg(
      "memcpy/host", [](benchmark::State& s) { run_memcpy(s); }, 256 << 20);
  // Rows placed equally in arc length, against centripetal_3d's rows on the same curves: the cost
  // of the placement (tables from the kernels' derivatives, then a root per row on the host).
  const workload by_length{curve_type::cardinal, 0.5f, true};
  reg(
      "arc_length_3d/cpu_reference", [cpu, by_length](benchmark::State& s) { run(s, *cpu, 8, 0, by_length); },
      million_x8);
  if (gpu)
    reg(
        "arc_length_3d/gpu", [gpu, by_length](benchmark::State& s) { run(s, *gpu, 8, 0, by_length); }, million_x8);
  // The uniform workload again with rows of x, y, z packed in 12 bytes (row_format).
  workload packed = uniform;
  packed.row_components = 3;
  const std::pair<const char*, workload> curves[] = {{"catmull_rom_3d", uniform},
                                                     {"centripetal_3d", centripetal},
                                                     {"natural_3d", natural},
                                                     {"catmull_rom_3d_packed", packed}};
  for (const auto& [name, w] : curves) {
    const std::string n = name;
    reg(
        n + "/cpu_reference", [cpu, w = w](benchmark::State& s) { run(s, *cpu, 8, 0, w); }, million_x8);
    reg(
        n + "/cpu_parallel", [parallel, w = w](benchmark::State& s) { run_parallel(s, *parallel, 8, 0, w); },
        million_x8);
    if (gpu) {
      reg(
          n + "/gpu", [gpu, w = w](benchmark::State& s) { run(s, *gpu, 8, 0, w); }, million_x8);
      for (const auto& [other_name, other] : others) {
        reg(
            n + "/" + other_name, [other = other, w = w](benchmark::State& s) { run(s, *other, 8, 0, w); }, million_x8);
      }
    }
  }
  // 10,000 series of 1,000 values at uneven x, each at 1,000 uneven queries (bench/scipy_peer.py
  // runs SciPy on the same shapes and these two workloads, and prints the ratios).
  for (const auto& [name, type] :
       {std::pair{"natural_x_1d", curve_type::natural}, std::pair{"pchip_x_1d", curve_type::pchip}}) {
    const std::string n = name;
    constexpr std::int64_t series = 10'000;
    reg(
        n + "/cpu_reference", [cpu, type = type](benchmark::State& s) { run_abscissae(s, *cpu, type); }, series);
    reg(
        n + "/cpu_parallel",
        [parallel, type = type](benchmark::State& s) { run_abscissae_parallel(s, *parallel, type); }, series);
    reg(
        n + "/cpu_reference_series", [cpu, type = type](benchmark::State& s) { run_abscissae_series(s, *cpu, type); },
        series);
    if (gpu) {
      reg(
          n + "/gpu", [gpu, type = type](benchmark::State& s) { run_abscissae(s, *gpu, type); }, series);
      reg(
          n + "/gpu_series", [gpu, type = type](benchmark::State& s) { run_abscissae_series(s, *gpu, type); }, series);
    }
  }
  // One natural curve of 10 M points: a single tridiagonal system.
  reg(
      "natural_long_1d/cpu_reference", [cpu](benchmark::State& s) { run_natural_long(s, *cpu); }, 10'000'000);
  if (gpu)
    reg(
        "natural_long_1d/gpu", [gpu](benchmark::State& s) { run_natural_long(s, *gpu); }, 10'000'000);
  // Record mode into device-local buffers, timed by the device, against its own copy bandwidth.
  if (gpu) {
    const auto manual = [](const std::string& name, auto fn, std::int64_t arg) {
      benchmark::RegisterBenchmark(name.c_str(), fn)->Arg(arg)->Unit(benchmark::kMillisecond)->UseManualTime();
    };
    std::shared_ptr<context> ctx = gpu_context();
    manual(
        "memcpy/device", [ctx](benchmark::State& s) { run_device_copy(s, *ctx); }, 256 << 20);
    for (const auto& [name, w] : {std::pair{"catmull_rom_3d", uniform}, std::pair{"centripetal_3d", centripetal}}) {
      manual(
          std::string(name) + "/gpu_recorded",
          [ctx, gpu, w = w](benchmark::State& s) { run_recorded(s, *ctx, *gpu, 8, w); }, million_x8);
    }
  }
  reg(
      "catmull_rom_3d/boost_catmull_rom", [](benchmark::State& s) { run_boost(s, 8, 0.0f, 0); }, million_x8);
  reg(
      "catmull_rom_3d/glm_catmullRom", [](benchmark::State& s) { run_glm(s, 8); }, million_x8);
  reg(
      "centripetal_3d/boost_catmull_rom", [](benchmark::State& s) { run_boost(s, 8, 0.5f, 0); }, million_x8);
  // The targets' ratios again, from pairs of runs taken in turn (paired_ratio; the reporter
  // prints them at the end).
  if (gpu) {
    const auto reference = [cpu](const validated_batch& b) -> std::function<void()> {
      auto sink = std::make_shared<buffer_sink>(batch_layout(b).total_samples(), false);
      return [cpu, &b, sink] { cpu->evaluate(b, {}, *sink); };
    };
    const auto boost = [](float alpha) {
      return [alpha](const validated_batch& b) -> std::function<void()> {
        auto peer = std::make_shared<boost_curves>(b, 8, alpha, 0);
        return [peer] { peer->pass(); };
      };
    };
    const auto paired = [&](const std::string& name, auto other, workload w) {
      benchmark::RegisterBenchmark(name.c_str(),
                                   [gpu, other, w](benchmark::State& s) { run_paired(s, *gpu, other, 8, w); })
          ->Arg(million_x8)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime()
          ->MinTime(2.0);
    };
    paired("paired_catmull_rom_3d/gpu_vs_cpu_reference", reference, uniform);
    paired("paired_centripetal_3d/gpu_vs_cpu_reference", reference, centripetal);
    paired("paired_centripetal_3d/gpu_vs_boost_catmull_rom", boost(0.5f), centripetal);
  }
  reg(
      "catmull_rom_3d_d1/cpu_reference", [cpu](benchmark::State& s) { run(s, *cpu, 8, 1); }, million_x8);
  reg(
      "catmull_rom_3d_d1/cpu_parallel", [parallel](benchmark::State& s) { run_parallel(s, *parallel, 8, 1); },
      million_x8);
  if (gpu)
    reg(
        "catmull_rom_3d_d1/gpu", [gpu](benchmark::State& s) { run(s, *gpu, 8, 1); }, million_x8);

  // The size sweep: fixed cost per call, then throughput, up to 10^8 samples (1.6 GB of
  // positions, beyond the 256 MiB the engine streams through at most).
  for (std::int64_t n = 1'000; n <= 100'000'000; n *= 10) {
    reg(
        "sweep_catmull_rom_3d/cpu_reference", [cpu](benchmark::State& s) { run(s, *cpu, 8, 0); }, n);
    if (gpu)
      reg(
          "sweep_catmull_rom_3d/gpu", [gpu](benchmark::State& s) { run(s, *gpu, 8, 0); }, n);
  }
  // With d/du, 10^8 samples are 3.2 GB of results: more than lavapipe's whole 2 GiB heap.
  reg(
      "sweep_catmull_rom_3d_d1/cpu_reference", [cpu](benchmark::State& s) { run(s, *cpu, 8, 1); }, 100'000'000);
  if (gpu)
    reg(
        "sweep_catmull_rom_3d_d1/gpu", [gpu](benchmark::State& s) { run(s, *gpu, 8, 1); }, 100'000'000);
  if (gpu) {
    benchmark::RegisterBenchmark("submit_1000/gpu", [gpu](benchmark::State& s) { run_submit_latency(s, *gpu); })
        ->Unit(benchmark::kMicrosecond)
        ->UseRealTime();
  }
  register_colour(gpu_context());
  register_surfaces(gpu_context());
  register_frames(gpu_context());
}

// The console output plus, at the end, each GPU run's throughput over every other back end's for
// the same workload and size (the ratios the targets are stated in, measured in this run), and
// each run's bytes written per second as a fraction of memcpy's. With --benchmark_repetitions
// every figure is the median of the repetitions (with --benchmark_enable_random_interleaving
// they take turns, so that a shared machine's drifting speed spreads over all back ends alike).
class ratio_reporter final : public benchmark::ConsoleReporter {
 public:
  ratio_reporter() : ConsoleReporter(OO_None) {}
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    for (const Run& r : runs) {
      if (r.error_occurred) continue;
      // Repetitions report their own median too; it stands for them (alone where only
      // aggregates are reported).
      const bool median_of_repetitions = r.run_type == Run::RT_Aggregate && r.aggregate_name == "median";
      if (r.run_type != Run::RT_Iteration && !median_of_repetitions) continue;
      const std::string name = r.run_name.str();
      if (!runs_.count(name)) order_.push_back(name);
      figures& f = runs_[name];
      if (median_of_repetitions) f = {};
      f.repetitions = median_of_repetitions ? r.repetitions : f.repetitions + 1;
      f.aggregate = median_of_repetitions;
      const auto add = [&](const char* counter, std::vector<double>& to) {
        if (const auto it = r.counters.find(counter); it != r.counters.end()) to.push_back(it->second.value);
      };
      if (f.aggregate && !median_of_repetitions) continue;
      add("items_per_second", f.rate);
      add("bytes_per_second", f.bytes);
      add("kernel_items_per_second", f.kernel);
      add("paired_ratio", f.paired);
      add("pairs", f.pairs);
    }
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    std::int64_t repetitions = 1;
    for (const auto& [name, f] : runs_) repetitions = std::max(repetitions, f.repetitions);
    const std::string of_what = repetitions > 1 ? fmt::format("medians of {} repetitions", repetitions) : "this run";
    bool header = false;
    for (const std::string& name : order_) {
      const auto at = name.find("/gpu/");
      if (at == std::string::npos || runs_[name].rate.empty()) continue;
      const std::string prefix = name.substr(0, at + 1), suffix = name.substr(at + 4);
      for (const std::string& other : order_) {
        if (other == name || other.size() <= prefix.size() + suffix.size() || runs_[other].rate.empty()) continue;
        if (!other.starts_with(prefix) || !other.ends_with(suffix)) continue;
        const std::string peer = other.substr(prefix.size(), other.size() - prefix.size() - suffix.size());
        if (peer.ends_with("read_only")) continue;
        if (!header) fmt::print("\nthroughput ratios, end to end, {}:\n", of_what);
        header = true;
        fmt::print("  {:<44} gpu / {:<20} {:7.2f}x\n", prefix + "*" + suffix, peer,
                   median(runs_[name].rate) / median(runs_[other].rate));
      }
    }
    header = false;
    for (const std::string& name : order_) {
      const figures& f = runs_[name];
      if (f.paired.empty()) continue;
      if (!header) fmt::print("\npaired ratios, the median of back-to-back pairs ({}):\n", of_what);
      header = true;
      const auto slash = name.find('/'), vs = name.find("_vs_");
      fmt::print("  {:<44} gpu / {:<20} {:7.2f}x  ({:.0f} pairs)\n", name.substr(7, slash - 7),
                 name.substr(vs + 4, name.find('/', vs) - vs - 4), median(f.paired), median(f.pairs));
    }
    if (!sweep_svg_.empty()) write_sweep_svg();
    // Bytes written per second against the host's memcpy, and the record-mode kernels' (in
    // device memory, by the device's clock) against the device's own copy.
    const auto copy_rate = [&](const std::string& prefix) {
      for (const auto& [name, f] : runs_) {
        if (name.starts_with(prefix) && !f.bytes.empty()) return median(f.bytes);
      }
      return 0.0;
    };
    const double host = copy_rate("memcpy/host/"), device = copy_rate("memcpy/device/");
    if (host > 0) {
      fmt::print("\nbytes written per second, as a fraction of memcpy's {:.2f} GB/s ({}):\n", host * 1e-9, of_what);
      for (const std::string& name : order_) {
        if (name.starts_with("memcpy/") || name.find("/gpu_recorded/") != std::string::npos) continue;
        if (runs_[name].bytes.empty()) continue;
        fmt::print("  {:<60} {:6.1f}%\n", name, 100 * median(runs_[name].bytes) / host);
      }
    }
    if (device > 0) {
      fmt::print(
          "\nrecord mode, bytes written per second of the device's clock, as a fraction of its copy's {:.2f} GB/s "
          "({}):\n",
          device * 1e-9, of_what);
      for (const std::string& name : order_) {
        if (name.find("/gpu_recorded/") == std::string::npos || runs_[name].bytes.empty()) continue;
        fmt::print("  {:<60} {:6.1f}%\n", name, 100 * median(runs_[name].bytes) / device);
      }
    }
  }

  // Where the size sweep's plot goes (--sweep_svg=FILE); empty for none.
  void plot_sweep_to(std::string path) { sweep_svg_ = std::move(path); }

 private:
  // Samples per second against samples per call, both axes logarithmic, one line per back end.
  void write_sweep_svg() {
    // sweep_catmull_rom_3d/<backend>/<samples>/real_time: samples per second, and the kernels'.
    std::map<std::string, std::vector<std::pair<double, double>>> sweep;  // backend: (samples, samples/s)
    for (const std::string& name : order_) {
      if (!name.starts_with("sweep_catmull_rom_3d/") || runs_[name].rate.empty()) continue;
      const auto a = name.find('/'), b = name.find('/', a + 1), c = name.find('/', b + 1);
      const std::string backend = name.substr(a + 1, b - a - 1);
      const double n = std::stod(name.substr(b + 1, c - b - 1));
      sweep[backend].emplace_back(n, median(runs_[name].rate));
      if (!runs_[name].kernel.empty()) sweep[backend + " kernels"].emplace_back(n, median(runs_[name].kernel));
    }
    if (sweep.empty()) return;
    // The runs come in the order they were registered or repeated, not by size.
    for (auto& [backend, points] : sweep) std::sort(points.begin(), points.end());
    const double w = 720, h = 440, left = 70, right = 170, top = 50, bottom = 50;
    double x0 = 1e300, x1 = 0, y0 = 1e300, y1 = 0;
    for (const auto& [backend, points] : sweep) {
      for (const auto& [n, rate] : points) {
        x0 = std::min(x0, n), x1 = std::max(x1, n), y0 = std::min(y0, rate), y1 = std::max(y1, rate);
      }
    }
    const double lx0 = std::floor(std::log10(x0)), lx1 = std::ceil(std::log10(x1));
    const double ly0 = std::floor(std::log10(y0)), ly1 = std::ceil(std::log10(y1));
    const auto px = [&](double n) { return left + (std::log10(n) - lx0) / (lx1 - lx0) * (w - left - right); };
    const auto py = [&](double r) { return h - bottom - (std::log10(r) - ly0) / (ly1 - ly0) * (h - top - bottom); };
    std::string out = fmt::format(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{}\" height=\"{}\" font-family=\"sans-serif\" "
        "font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
        "<text x=\"{}\" y=\"24\" font-size=\"15\">Uniform Catmull-Rom, 3-D, 8 samples per segment: "
        "throughput by job size</text>\n",
        w, h, left);
    for (double e = lx0; e <= lx1; ++e) {
      out += fmt::format(
          "<line x1=\"{0:.1f}\" y1=\"{1}\" x2=\"{0:.1f}\" y2=\"{2}\" stroke=\"#ddd\"/>"
          "<text x=\"{0:.1f}\" y=\"{3}\" text-anchor=\"middle\">10^{4}</text>\n",
          px(std::pow(10, e)), top, h - bottom, h - bottom + 18, e);
    }
    for (double e = ly0; e <= ly1; ++e) {
      out += fmt::format(
          "<line x1=\"{0}\" y1=\"{1:.1f}\" x2=\"{2}\" y2=\"{1:.1f}\" stroke=\"#ddd\"/>"
          "<text x=\"{3}\" y=\"{4:.1f}\" text-anchor=\"end\">10^{5}</text>\n",
          left, py(std::pow(10, e)), w - right, left - 6, py(std::pow(10, e)) + 4, e);
    }
    out += fmt::format(
        "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">samples per call</text>\n"
        "<text x=\"16\" y=\"{}\" transform=\"rotate(-90 16 {})\" text-anchor=\"middle\">samples per "
        "second</text>\n",
        (left + w - right) / 2, h - 12, (top + h - bottom) / 2, (top + h - bottom) / 2);
    const char* colours[] = {"#1f77b4", "#d62728", "#ff7f0e", "#2ca02c", "#9467bd"};
    std::size_t i = 0;
    for (const auto& [backend, points] : sweep) {
      const char* colour = colours[i % 5];
      std::string line;
      for (const auto& [n, rate] : points) line += fmt::format("{:.1f},{:.1f} ", px(n), py(rate));
      const bool dashed = backend.ends_with(" kernels");
      out += fmt::format("<polyline points=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"2\"{}/>\n", line, colour,
                         dashed ? " stroke-dasharray=\"6 4\"" : "");
      for (const auto& [n, rate] : points) {
        out += fmt::format("<circle cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"3\" fill=\"{}\"/>\n", px(n), py(rate), colour);
      }
      const double ly = top + 10 + 20.0 * static_cast<double>(i);
      out += fmt::format(
          "<line x1=\"{0}\" y1=\"{1}\" x2=\"{2}\" y2=\"{1}\" stroke=\"{3}\" stroke-width=\"2\"{4}/>"
          "<text x=\"{5}\" y=\"{6}\">{7}</text>\n",
          w - right + 12, ly, w - right + 36, colour, dashed ? " stroke-dasharray=\"6 4\"" : "", w - right + 42, ly + 4,
          backend);
      ++i;
    }
    out += "</svg>\n";
    const std::string temp = sweep_svg_ + ".tmp";
    std::ofstream f(temp, std::ios::binary | std::ios::trunc);
    f << out;
    f.close();
    if (!f || std::rename(temp.c_str(), sweep_svg_.c_str()) != 0) {
      std::remove(temp.c_str());
      fmt::print(stderr, "vkinterp_bench: cannot write '{}'\n", sweep_svg_);
      return;
    }
    fmt::print("\nsize sweep plotted in {}\n", sweep_svg_);
  }

  struct figures {
    std::vector<double> rate, bytes, kernel;  // one per repetition, or the repetitions' median
    std::vector<double> paired, pairs;        // run_paired's
    std::int64_t repetitions = 0;
    bool aggregate = false;  // the figures are the median Google Benchmark reported
  };
  static double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : (v[v.size() / 2 - 1] + v[v.size() / 2]) / 2;
  }

  std::vector<std::string> order_;  // benchmark names, in the order they first ran
  std::map<std::string, figures> runs_;
  std::string sweep_svg_;
};

}  // namespace

int main(int argc, char** argv) {
  // --sweep_svg=FILE: plot the size sweep's throughput there (the program's own flag, taken out
  // before Google Benchmark reads the rest).
  std::string sweep_svg;
  int kept = 1;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.starts_with("--sweep_svg=")) {
      sweep_svg = arg.substr(12);
    } else {
      argv[kept++] = argv[i];
    }
  }
  argc = kept;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  register_all();
  ratio_reporter reporter;
  reporter.plot_sweep_to(sweep_svg);
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
