// The Python extension _vkinterp: batches of 1-D series on a shared abscissa evaluated by the
// library's engines, numpy in and out. The SciPy-shaped classes are in python/vkinterp/.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "vkinterp/vkinterp.hpp"

namespace py = pybind11;

namespace {

using namespace vkinterp;

// One engine per device string, shared by the whole process; one evaluation at a time each.
struct engine {
  std::shared_ptr<context> ctx;
  std::unique_ptr<evaluator> eval;
  std::unique_ptr<image_engine> images;
  std::unique_ptr<surface_engine> surfaces;
  std::string description;
  std::mutex busy;
};

std::mutex engines_lock;
std::map<std::string, std::shared_ptr<engine>> engines;

// "auto" takes VKINTERP_DEVICE where it is set (one worker process per GPU: VKINTERP_DEVICE=gpu:N).
std::shared_ptr<engine> engine_for(const std::string& asked) {
  std::lock_guard<std::mutex> guard(engines_lock);
  const char* env = std::getenv("VKINTERP_DEVICE");
  const std::string device = asked == "auto" && env && *env ? std::string(env) : asked;
  if (auto it = engines.find(device); it != engines.end()) {
    if (!it->second->ctx || !it->second->ctx->lost()) return it->second;
    engines.erase(it);  // a lost device: a new engine on a new context
  }
  auto e = std::make_shared<engine>();
  if (device == "cpu") {
    e->images = make_cpu_image_engine();
    e->surfaces = make_cpu_surface_engine();
    e->eval = make_cpu_evaluator();
    e->description = "cpu reference (one thread)";
  } else {
    context_options options;
    // VKINTERP_VALIDATION=1: the Khronos validation layer, its messages in validation_messages().
    const char* validation = std::getenv("VKINTERP_VALIDATION");
    options.validation = validation && std::string(validation) == "1";
    if (device != "auto") {
      try {
        options.device = parse_device_choice(device, "device");
      } catch (const input_error&) {
        throw input_error((device == asked ? "device '" : "VKINTERP_DEVICE '") + device +
                          "' is not one of auto, cpu, gpu, gpu:N");
      }
    }
    std::string why;
    e->ctx = context::create(options, &why);
    if (e->ctx) {
      // The command line's pipeline cache: the engine's output-path timing and its pipelines are
      // kept between processes (each Dask worker makes its own engine). Failures are silent.
      gpu_options engine_options;
      engine_options.pipeline_cache = default_pipeline_cache();
      e->eval = make_gpu_evaluator(e->ctx, engine_options);
      e->images = make_gpu_image_engine(e->ctx);
      e->surfaces = make_gpu_surface_engine(e->ctx);
      e->description = e->ctx->device().name;
    } else if (device == "auto") {
      e->images = make_cpu_image_engine();
      e->surfaces = make_cpu_surface_engine();
      e->eval = make_cpu_evaluator();
      e->description = "cpu reference (one thread; no Vulkan device: " + why + ")";
    } else {
      throw input_error("no Vulkan device: " + why);
    }
  }
  engines[device] = e;
  return e;
}

template <typename T>
using array = py::array_t<T, py::array::c_style | py::array::forcecast>;

// Runs `work(cancel)` on a worker thread while this one, without the GIL, watches for signals
// (Ctrl-C): then it cancels, and KeyboardInterrupt follows. One evaluation an engine at a time.
template <typename F>
void run_cancellable(engine& e, F&& work) {
  std::atomic<bool> cancel{false};
  std::exception_ptr failure;
  {
    py::gil_scoped_release release;
    std::lock_guard<std::mutex> use(e.busy);
    std::mutex m;
    std::condition_variable finished;
    bool done = false;
    std::thread worker([&] {
      try {
        work(cancel);
      } catch (...) {
        failure = std::current_exception();
      }
      std::lock_guard<std::mutex> g(m);
      done = true;
      finished.notify_one();
    });
    while (true) {
      {
        std::unique_lock<std::mutex> g(m);
        if (finished.wait_for(g, std::chrono::milliseconds(20), [&] { return done; })) break;
      }
      py::gil_scoped_acquire acquire;
      if (PyErr_CheckSignals() != 0) {
        cancel = true;
        worker.join();
        throw py::error_already_set();
      }
    }
    worker.join();
  }
  if (failure) std::rethrow_exception(failure);
}

// Evaluates `b` on the device's engine, its nu-th column's first k components into `out`.
void evaluate_into(const batch& b, float* out, int nu, std::uint32_t k, const std::string& device, std::uint64_t rows) {
  std::uint64_t total = 0;
  for (const curve& c : b.curves) total += c.sample_count();
  if (total != rows) throw std::logic_error("vkinterp: the output holds a different number of rows");
  const std::shared_ptr<engine> e = engine_for(device);
  run_cancellable(*e, [&](const std::atomic<bool>& cancel) {
    eval_options options;
    options.derivatives = nu;
    options.cancel = &cancel;
    column_sink sink(out, nu, k);
    e->eval->evaluate(b, options, sink);
  });
}

// A batch of parametric curves, one per points[i] (n, k); the arrays are borrowed.
batch curves_of(const std::string& family, const array<float>& points, bool closed, float tension, float exponent,
                const std::optional<array<float>>& tcb, const std::string& end, const std::optional<array<double>>& at,
                std::uint32_t samples_per_segment, std::uint32_t arc_length_samples,
                const std::optional<array<float>>& end_tangents = std::nullopt) {
  if (points.ndim() != 3 || points.shape(2) < 1 || points.shape(2) > 4) {
    throw input_error("points must be (curves, points, components) with 1 to 4 components");
  }
  curve_type type;
  if (!parse_curve_type(family, type)) throw input_error("family '" + family + "' is not one of vkinterp's");
  const auto count = static_cast<std::uint64_t>(points.shape(0)), n = static_cast<std::uint64_t>(points.shape(1));
  const auto k = static_cast<std::uint32_t>(points.shape(2));
  if (tcb && (tcb->ndim() != 3 || static_cast<std::uint64_t>(tcb->shape(0)) != count ||
              static_cast<std::uint64_t>(tcb->shape(1)) != n || tcb->shape(2) != 3)) {
    throw input_error("tension, continuity and bias must be one each per point");
  }
  auto keep = std::make_shared<array<float>>(points);
  auto keep_at = at ? std::make_shared<array<double>>(*at) : nullptr;
  batch b;
  b.curves.resize(count);
  for (std::uint64_t i = 0; i < count; ++i) {
    curve& c = b.curves[i];
    c.type = type;
    c.components = k;
    c.points = values<float>::borrow(keep->data() + i * n * k, n * k, keep);
    c.closed = closed;
    c.tension = tension;
    c.exponent = exponent;
    if (tcb) c.tcb.assign(tcb->data() + i * n * 3, tcb->data() + (i + 1) * n * 3);
    if (!end.empty() && !parse_end_condition(end, c.end)) throw input_error("end '" + end + "' is not known");
    if (end_tangents) {
      if (end_tangents->size() != static_cast<py::ssize_t>(count * 2 * k)) {
        throw input_error("end tangents must be (curves, 2, components)");
      }
      c.end_tangents.assign(end_tangents->data() + i * 2 * k, end_tangents->data() + (i + 1) * 2 * k);
    }
    c.samples_per_segment = samples_per_segment;
    c.arc_length_samples = arc_length_samples;
    if (keep_at) c.at = values<double>::borrow(keep_at->data(), static_cast<std::size_t>(keep_at->size()), keep_at);
  }
  return b;
}

// A gradient or an upscale on the device's image engine, to a numpy array.
template <typename F>
py::array image_call(const std::string& device, F&& render, bool raw) {
  const std::shared_ptr<engine> e = engine_for(device);
  image_result r;
  run_cancellable(*e, [&](const std::atomic<bool>& cancel) { render(*e->images, r, &cancel); });
  const auto h = static_cast<py::ssize_t>(r.pixels.height), w = static_cast<py::ssize_t>(r.pixels.width);
  if (raw) {
    py::array_t<float> out({h, w, static_cast<py::ssize_t>(4)});
    std::memcpy(out.mutable_data(), r.raw.data(), r.raw.size() * sizeof(glm::vec4));
    return std::move(out);
  }
  if (r.pixels.bits == 16) {
    py::array_t<std::uint16_t> out({h, w, static_cast<py::ssize_t>(4)});
    std::copy(r.pixels.rgba.begin(), r.pixels.rgba.end(), out.mutable_data());
    return std::move(out);
  }
  py::array_t<std::uint8_t> out({h, w, static_cast<py::ssize_t>(4)});
  std::transform(r.pixels.rgba.begin(), r.pixels.rgba.end(), out.mutable_data(),
                 [](std::uint16_t v) { return static_cast<std::uint8_t>(v); });
  return std::move(out);
}

// The batch of series of evaluate() and prepare(): one curve per row of y, sharing x and the
// queries xq (none for prepare()); the arrays are borrowed.
//   family: natural, pchip, akima, makima or hermite; x (n,) float64 strictly increasing; y
//   (batch, n) float32 (C-contiguous: borrowed, not copied); xq (m,) float64;
//   bc: natural, not-a-knot, clamped (end_slopes (batch, 2): dy/dx at the ends) or periodic
//   (y's n points, x's n + 1 abscissae: the last the period's end); dydx (batch, n) for hermite;
//   extrapolate: cubic, clamp, linear or periodic.
batch series_batch(const std::string& family, const array<double>& x, const array<float>& y,
                   const std::optional<array<double>>& xq, const std::string& bc, const std::string& bc_last,
                   const std::optional<array<float>>& end_slopes, const std::optional<array<float>>& end_second,
                   const std::optional<array<float>>& dydx, const std::string& extrapolate) {
  if (y.ndim() != 2) throw input_error("y must be 2-D (series, points)");
  if (x.ndim() != 1 || (xq && xq->ndim() != 1)) throw input_error("x and the query points must be 1-D");
  const auto series = static_cast<std::uint64_t>(y.shape(0)), n = static_cast<std::uint64_t>(y.shape(1));
  const auto m = xq ? static_cast<std::uint64_t>(xq->shape(0)) : 0;
  const bool periodic = bc == "periodic";
  if (static_cast<std::uint64_t>(x.shape(0)) != n + (periodic ? 1 : 0)) {
    throw input_error("x has " + std::to_string(x.shape(0)) + " abscissae for " + std::to_string(n) + " points");
  }
  curve_type type;
  if (!parse_curve_type(family, type)) throw input_error("family '" + family + "' is not one of vkinterp's");
  extrapolation ex;
  if (!parse_extrapolation(extrapolate, ex)) throw input_error("extrapolate '" + extrapolate + "' is not known");
  // The arrays stay alive as long as the batch borrows them.
  auto keep_x = std::make_shared<array<double>>(x);
  auto keep_q = xq ? std::make_shared<array<double>>(*xq) : nullptr;
  auto keep_y = std::make_shared<array<float>>(y);
  std::shared_ptr<array<float>> keep_t = dydx ? std::make_shared<array<float>>(*dydx) : nullptr;
  if (keep_t && (keep_t->ndim() != 2 || static_cast<std::uint64_t>(keep_t->shape(0)) != series ||
                 static_cast<std::uint64_t>(keep_t->shape(1)) != n)) {
    throw input_error("dydx must have y's shape");
  }
  for (const auto* e : {&end_slopes, &end_second}) {
    if (*e && ((*e)->ndim() != 2 || static_cast<std::uint64_t>((*e)->shape(0)) != series || (*e)->shape(1) != 2)) {
      throw input_error("the end values must be (series, 2)");
    }
  }
  const values<double> xs = values<double>::borrow(keep_x->data(), n, keep_x);
  const values<double> qs = keep_q ? values<double>::borrow(keep_q->data(), m, keep_q) : values<double>{};
  batch b;
  b.curves.resize(series);
  for (std::uint64_t i = 0; i < series; ++i) {
    curve& c = b.curves[i];
    c.type = type;
    c.components = 1;
    c.points = values<float>::borrow(keep_y->data() + i * n, n, keep_y);
    if (keep_t) c.tangents = values<float>::borrow(keep_t->data() + i * n, n, keep_t);
    c.x = xs;
    c.at_x = qs;
    c.extrapolate = ex;
    if (periodic) {
      c.closed = true;
      c.period = keep_x->data()[n] - keep_x->data()[0];
    } else {
      if (!bc.empty() && !parse_end_condition(bc == "clamped" ? "tangents" : bc, c.end)) {
        throw input_error("bc_type '" + bc + "' is not known");
      }
      if (!bc_last.empty() && bc_last != bc &&
          !parse_end_condition(bc_last == "clamped" ? "tangents" : bc_last, c.end_last)) {
        throw input_error("bc_type '" + bc_last + "' is not known");
      }
    }
    if (bc == "clamped" || bc_last == "clamped") {
      const float* s = end_slopes ? end_slopes->data() + 2 * i : nullptr;
      c.end_tangents = s ? std::vector<float>{s[0], s[1]} : std::vector<float>{0.0f, 0.0f};
    }
    if (end_second) c.end_second = {end_second->data()[2 * i], end_second->data()[2 * i + 1]};
  }
  return b;
}

void check_nu(int nu) {
  if (nu < 0 || nu > 2) throw input_error("nu " + std::to_string(nu) + ": vkinterp gives derivatives 0, 1 and 2");
}

// evaluate(family, x, y, xq, nu, bc, bc_last, end_slopes, end_second, dydx, extrapolate, device)
// -> (batch, m), series_batch()'s series at xq.
py::array_t<float> evaluate(const std::string& family, array<double> x, array<float> y, array<double> xq, int nu,
                            const std::string& bc, const std::string& bc_last, std::optional<array<float>> end_slopes,
                            std::optional<array<float>> end_second, std::optional<array<float>> dydx,
                            const std::string& extrapolate, const std::string& device) {
  check_nu(nu);
  const batch b = series_batch(family, x, y, xq, bc, bc_last, end_slopes, end_second, dydx, extrapolate);
  const auto series = static_cast<py::ssize_t>(y.shape(0)), m = static_cast<py::ssize_t>(xq.shape(0));
  py::array_t<float> out({series, m});
  if (m == 0 || series == 0) return out;  // (no queries would mean the default sampling)
  // Series on one abscissa: what depends on x alone is computed once for all of them.
  const std::shared_ptr<engine> e = engine_for(device);
  float* to = out.mutable_data();
  run_cancellable(*e, [&](const std::atomic<bool>& cancel) {
    eval_options options;
    options.derivatives = nu;
    options.cancel = &cancel;
    e->eval->evaluate_series(b, options, to);
  });
  return out;
}

// prepare(family, x, y, bc, ...) -> a Prepared, or None where the series are not the kind
// prepare_series takes (a periodic spline; a natural one long enough to be solved in blocks):
// series_batch()'s series, their values copied and their slopes (a natural spline's solved) made
// once; None also for series of fewer than 4 points.
std::optional<prepared_series> prepare(const std::string& family, array<double> x, array<float> y,
                                       const std::string& bc, const std::string& bc_last,
                                       std::optional<array<float>> end_slopes, std::optional<array<float>> end_second,
                                       std::optional<array<float>> dydx, const std::string& device) {
  const batch b = series_batch(family, x, y, std::nullopt, bc, bc_last, end_slopes, end_second, dydx, "automatic");
  if (b.curves.empty()) return std::nullopt;
  std::optional<prepared_series> p;
  const std::shared_ptr<engine> e = engine_for(device);
  run_cancellable(*e, [&](const std::atomic<bool>& cancel) { p = prepare_series(b, &cancel); });
  return p;
}

// evaluate_prepared(prepared, xq, nu, extrapolate, device) -> (series, m): as evaluate().
py::array_t<float> evaluate_prepared(const prepared_series& p, array<double> xq, int nu, const std::string& extrapolate,
                                     const std::string& device) {
  if (xq.ndim() != 1) throw input_error("the query points must be 1-D");
  check_nu(nu);
  extrapolation ex;
  if (!parse_extrapolation(extrapolate, ex)) throw input_error("extrapolate '" + extrapolate + "' is not known");
  const auto m = static_cast<py::ssize_t>(xq.shape(0));
  py::array_t<float> out({static_cast<py::ssize_t>(p.series()), m});
  if (m == 0) return out;
  const std::shared_ptr<engine> e = engine_for(device);
  float* to = out.mutable_data();
  const std::span<const double> queries(xq.data(), static_cast<std::size_t>(m));
  run_cancellable(*e, [&](const std::atomic<bool>& cancel) {
    eval_options options;
    options.derivatives = nu;
    options.cancel = &cancel;
    e->eval->evaluate_series(p, queries, ex, options, to);
  });
  return out;
}

// evaluate_curves(family, points (batch, n, k), ...) -> (batch, rows, k): curves in the
// parameter s = segment + u, sampled S per segment, at given s, or equally along the arc.
py::array_t<float> evaluate_curves(const std::string& family, array<float> points, bool closed, float tension,
                                   float exponent, std::optional<array<float>> tcb, const std::string& end,
                                   std::optional<array<double>> at, std::uint32_t samples_per_segment,
                                   std::uint32_t arc_length_samples, int nu, std::optional<array<float>> end_tangents,
                                   const std::string& device) {
  const batch b = curves_of(family, points, closed, tension, exponent, tcb, end, at, samples_per_segment,
                            arc_length_samples, end_tangents);
  if (nu < 0 || nu > 2) throw input_error("nu " + std::to_string(nu) + ": vkinterp gives derivatives 0, 1 and 2");
  const auto k = static_cast<std::uint32_t>(points.shape(2));
  if (at && at->size() == 0) throw input_error("no parameters to evaluate at");
  if (!at && arc_length_samples == 0 && samples_per_segment == 0) throw input_error("0 samples a segment");
  const std::uint64_t rows = b.curves.empty() ? 0 : b.curves[0].sample_count();
  py::array_t<float> out(
      {static_cast<py::ssize_t>(b.curves.size()), static_cast<py::ssize_t>(rows), static_cast<py::ssize_t>(k)});
  evaluate_into(b, out.mutable_data(), nu, k, device, b.curves.size() * rows);
  return out;
}

// arc_lengths(...) -> (lengths, error bounds), one each per curve.
std::pair<std::vector<double>, std::vector<double>> arc_lengths(const std::string& family, array<float> points,
                                                                bool closed, float tension, float exponent,
                                                                std::optional<array<float>> tcb, const std::string& end,
                                                                std::optional<array<float>> end_tangents,
                                                                const std::string& device) {
  const batch b = curves_of(family, points, closed, tension, exponent, tcb, end, std::nullopt, 1, 0, end_tangents);
  const std::shared_ptr<engine> e = engine_for(device);
  std::vector<arc_length> r;
  run_cancellable(*e, [&](const std::atomic<bool>&) { r = e->eval->arc_lengths(b); });
  std::pair<std::vector<double>, std::vector<double>> out;
  for (const arc_length& a : r) {
    out.first.push_back(a.length);
    out.second.push_back(a.error_bound);
  }
  return out;
}

// frames(family, points (batch, n, k), ..., type, up, close_loops, twist) -> {"position": (batch,
// rows, 3), "tangent", "normal", "binormal", "quaternion": (batch, rows, 4), "curvature": (batch,
// rows), "torsion"}: a frame per row (vkinterp/frames.hpp), sampled as evaluate_curves samples.
py::dict frames_of_curves(const std::string& family, array<float> points, bool closed, float tension, float exponent,
                          std::optional<array<float>> tcb, const std::string& end, std::optional<array<double>> at,
                          std::uint32_t samples_per_segment, std::uint32_t arc_length_samples,
                          std::optional<array<float>> end_tangents, const std::string& type,
                          std::optional<std::vector<float>> up, bool close_loops, double twist,
                          const std::string& device) {
  const batch b = curves_of(family, points, closed, tension, exponent, tcb, end, at, samples_per_segment,
                            arc_length_samples, end_tangents);
  frame_options o;
  if (type == "frenet") {
    o.type = frame_type::frenet;
  } else if (type != "rmf") {
    throw input_error("type '" + type + "': frames are 'rmf' (rotation-minimizing) or 'frenet'");
  }
  if (up) {
    if (up->size() != 3) throw input_error("up must be 3 numbers (x, y, z)");
    o.up = glm::vec3((*up)[0], (*up)[1], (*up)[2]);
  }
  o.close_loops = close_loops;
  o.twist = twist;
  if (at && at->size() == 0) throw input_error("no parameters to evaluate at");
  if (!at && arc_length_samples == 0 && samples_per_segment == 0) throw input_error("0 samples a segment");
  const std::shared_ptr<engine> e = engine_for(device);
  curve_frames f;
  run_cancellable(*e, [&](const std::atomic<bool>& cancel) {
    o.cancel = &cancel;
    f = compute_frames(*e->eval, b, o);
  });
  const auto curves = static_cast<py::ssize_t>(b.curves.size());
  const auto rows = static_cast<py::ssize_t>(b.curves.empty() ? 0 : b.curves[0].sample_count());
  const auto vectors = [&](const std::vector<glm::vec3>& v) {
    py::array_t<float> a({curves, rows, static_cast<py::ssize_t>(3)});
    std::memcpy(a.mutable_data(), v.data(), v.size() * sizeof(glm::vec3));
    return a;
  };
  const auto scalars = [&](const std::vector<float>& v) {
    py::array_t<float> a({curves, rows});
    std::memcpy(a.mutable_data(), v.data(), v.size() * sizeof(float));
    return a;
  };
  const std::vector<glm::vec4> q = frame_quaternions(f);
  py::array_t<float> quaternion({curves, rows, static_cast<py::ssize_t>(4)});
  std::memcpy(quaternion.mutable_data(), q.data(), q.size() * sizeof(glm::vec4));
  py::dict out;
  out["position"] = vectors(f.position);
  out["tangent"] = vectors(f.tangent);
  out["normal"] = vectors(f.normal);
  out["binormal"] = vectors(f.binormal);
  out["quaternion"] = quaternion;
  out["curvature"] = scalars(f.curvature);
  out["torsion"] = scalars(f.torsion);
  return out;
}

// replan(curve, at, new points, ratio) -> (points (n2, k), end tangents (2, k)): the curve that
// leaves the old one at s = at, C1, through the new points (the same family, open, its end
// tangents given).
std::pair<py::array_t<float>, py::array_t<float>> replan_curve(const std::string& family, array<float> points,
                                                               bool closed, float tension, float exponent,
                                                               std::optional<array<float>> tcb, const std::string& end,
                                                               std::optional<array<float>> end_tangents, double at,
                                                               array<float> new_points, double duration_ratio,
                                                               const std::string& device) {
  const batch b = curves_of(family, points, closed, tension, exponent, tcb, end, std::nullopt, 1, 0, end_tangents);
  if (b.curves.size() != 1) throw input_error("replan takes one curve");
  const auto k = static_cast<std::uint32_t>(points.shape(2));
  if (new_points.ndim() != 2 || new_points.shape(1) != static_cast<py::ssize_t>(k)) {
    throw input_error("the new points must be (m, " + std::to_string(k) + ")");
  }
  replan_request request;
  request.at = at;
  request.points.assign(new_points.data(), new_points.data() + new_points.size());
  request.duration_ratio = duration_ratio;
  const std::shared_ptr<engine> e = engine_for(device);
  curve next;
  run_cancellable(*e, [&](const std::atomic<bool>&) { next = replan(*e->eval, b.curves[0], request); });
  const auto n = static_cast<py::ssize_t>(next.point_count());
  py::array_t<float> p({n, static_cast<py::ssize_t>(k)}), t({static_cast<py::ssize_t>(2), static_cast<py::ssize_t>(k)});
  std::copy(next.points.begin(), next.points.end(), p.mutable_data());
  std::copy(next.end_tangents.begin(), next.end_tangents.end(), t.mutable_data());
  return {p, t};
}

// surface(grid (rows, cols, k) float32, type, ...) -> {"position": (R, C, k), "su": ..., "normal":
// (R, C, 3)}: the sample grid of one surface (or (pairs, k) at at_uv), each array as asked.
py::dict evaluate_surface(array<float> grid, const std::string& type, std::uint32_t samples_u, std::uint32_t samples_v,
                          bool closed_u, bool closed_v, const std::string& end_u, const std::string& end_v,
                          float tension, float exponent_u, float exponent_v, std::optional<array<float>> du,
                          std::optional<array<float>> dv, std::optional<array<float>> duv,
                          std::optional<array<double>> at_uv, int derivatives, bool normals,
                          const std::string& device) {
  if (grid.ndim() != 3) throw input_error("the grid must be (rows, cols, components)");
  surface s;
  if (!parse_surface_type(type, s.type)) {
    throw input_error("type '" + type + "' is not one of bspline, cardinal, bezier, hermite or natural");
  }
  s.rows = static_cast<std::uint32_t>(grid.shape(0));
  s.cols = static_cast<std::uint32_t>(grid.shape(1));
  s.components = static_cast<std::uint32_t>(grid.shape(2));
  s.points.assign(grid.data(), grid.data() + grid.size());
  const auto field = [&](const std::optional<array<float>>& a, const char* name) {
    if (!a) return std::vector<float>{};
    if (a->ndim() != 3 || a->shape(0) != grid.shape(0) || a->shape(1) != grid.shape(1) ||
        a->shape(2) != grid.shape(2)) {
      throw input_error(std::string(name) + " must have the grid's shape (rows, cols, components)");
    }
    return std::vector<float>(a->data(), a->data() + a->size());
  };
  s.du = field(du, "du");
  s.dv = field(dv, "dv");
  s.duv = field(duv, "duv");
  s.samples_u = samples_u;
  s.samples_v = samples_v;
  s.closed_u = closed_u;
  s.closed_v = closed_v;
  for (const auto& [text, out] : {std::pair{&end_u, &s.end_u}, std::pair{&end_v, &s.end_v}}) {
    if (!text->empty() && !parse_end_condition(*text, *out)) throw input_error("end '" + *text + "' is not an end");
  }
  s.tension = tension;
  s.exponent_u = exponent_u;
  s.exponent_v = exponent_v;
  if (at_uv) {
    if (at_uv->ndim() != 2 || at_uv->shape(1) != 2) throw input_error("at_uv must be (pairs, 2)");
    s.at_uv.assign(at_uv->data(), at_uv->data() + at_uv->size());
  }
  const std::shared_ptr<engine> e = engine_for(device);
  surface_samples r;
  const std::vector<surface> one{s};
  run_cancellable(*e, [&](const std::atomic<bool>& cancel) {
    e->surfaces->evaluate(one, {.derivatives = derivatives, .normals = normals, .cancel = &cancel}, r);
  });
  const std::vector<py::ssize_t> shape =
      s.at_uv.empty()
          ? std::vector<py::ssize_t>{static_cast<py::ssize_t>(s.grid_rows()), static_cast<py::ssize_t>(s.grid_cols())}
          : std::vector<py::ssize_t>{static_cast<py::ssize_t>(s.grid_rows())};
  const auto to_array = [&](const std::vector<glm::vec4>& v, std::uint32_t k) {
    std::vector<py::ssize_t> dims = shape;
    dims.push_back(static_cast<py::ssize_t>(k));
    py::array_t<float> out(dims);
    float* to = out.mutable_data();
    for (std::size_t i = 0; i < v.size(); ++i) {
      for (std::uint32_t c = 0; c < k; ++c) to[i * k + c] = v[i][static_cast<int>(c)];
    }
    return out;
  };
  py::dict out;
  out["position"] = to_array(r.position, s.components);
  const std::pair<const char*, const std::vector<glm::vec4>*> partials[] = {
      {"su", &r.su}, {"sv", &r.sv}, {"suu", &r.suu}, {"suv", &r.suv}, {"svv", &r.svv}};
  for (const auto& [name, values] : partials) {
    if (!values->empty()) out[name] = to_array(*values, s.components);
  }
  if (normals) out["normal"] = to_array(r.normal, 3);
  return out;
}

// gradient(stops or css, width, height, ...) -> (height, width, 4) uint8 / uint16, or float32 raw.
py::array gradient(const std::string& stops, const std::string& css, std::uint32_t width, std::uint32_t height,
                   const std::string& method, const std::string& space, const std::string& hue,
                   const std::string& gamut, int bits, bool raw, const std::string& device) {
  gradient_spec spec;
  if (!css.empty()) {
    spec = css_gradient(css, width, height);
  } else {
    spec.stops = parse_stops(stops);
    spec.width = width;
    spec.height = height;
    if (!parse_colour_space(space, spec.space))
      throw input_error("space '" + space + "' is not one of " + std::string(colour_space_names()));
    if (!parse_hue_interpolation(hue, spec.hue))
      throw input_error("hue '" + hue +
                        "' is not shorter, longer, "
                        "increasing or decreasing");
  }
  if (!method.empty() && !parse_colour_method(method, spec.method)) {
    throw input_error("method '" + method + "' is not a colour method");
  }
  if (!parse_gamut_mapping(gamut, spec.gamut)) throw input_error("gamut '" + gamut + "' is not clip or css");
  spec.bits = bits;
  spec.raw = raw;
  return image_call(
      device,
      [&](image_engine& images, image_result& r, const std::atomic<bool>* cancel) {
        spec.cancel = cancel;
        images.gradient(spec, r);
      },
      raw);
}

// upscale(pixels (h, w, 4) uint8 or uint16, scale, ...) -> (H, W, 4) of the same type, or float32 raw.
py::array upscale(py::array pixels, float scale, float scale_y, const std::string& method, const std::string& space,
                  const std::string& gamut, bool raw, const std::string& device) {
  if (pixels.ndim() != 3 || pixels.shape(2) != 4)
    throw input_error("the image must be (height, width, 3 or 4): RGB or RGBA");
  const bool sixteen = py::isinstance<py::array_t<std::uint16_t>>(pixels);
  if (!sixteen && !py::isinstance<py::array_t<std::uint8_t>>(pixels)) {
    throw input_error("the image must be uint8 or uint16");
  }
  image in;
  in.height = static_cast<std::uint32_t>(pixels.shape(0));
  in.width = static_cast<std::uint32_t>(pixels.shape(1));
  in.bits = sixteen ? 16 : 8;
  if (sixteen) {
    const auto a = py::array_t<std::uint16_t, py::array::c_style | py::array::forcecast>::ensure(pixels);
    in.rgba.assign(a.data(), a.data() + a.size());
  } else {
    const auto a = py::array_t<std::uint8_t, py::array::c_style | py::array::forcecast>::ensure(pixels);
    in.rgba.assign(a.data(), a.data() + a.size());
  }
  upscale_spec spec;
  spec.scale = scale;
  spec.scale_y = scale_y;
  if (!parse_upscale_method(method, spec.method)) {
    throw input_error("method '" + method + "' is not one of nearest, linear, cubic, artifact-free");
  }
  if (!parse_colour_space(space, spec.space))
    throw input_error("space '" + space + "' is not one of " + std::string(colour_space_names()));
  if (!parse_gamut_mapping(gamut, spec.gamut)) throw input_error("gamut '" + gamut + "' is not clip or css");
  spec.raw = raw;
  return image_call(
      device,
      [&](image_engine& images, image_result& r, const std::atomic<bool>* cancel) {
        spec.cancel = cancel;
        images.upscale(in, spec, r);
      },
      raw);
}

}  // namespace

PYBIND11_MODULE(_vkinterp, m) {
  m.doc() = "vkinterp's engines for numpy: see the vkinterp package";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const vkinterp::cancelled_error&) {
      PyErr_SetNone(PyExc_KeyboardInterrupt);
    } catch (const vkinterp::input_error& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
  m.def("evaluate", &evaluate, py::arg("family"), py::arg("x"), py::arg("y"), py::arg("xq"), py::arg("nu") = 0,
        py::arg("bc") = "", py::arg("bc_last") = "", py::arg("end_slopes") = py::none(),
        py::arg("end_second") = py::none(), py::arg("dydx") = py::none(), py::arg("extrapolate") = "cubic",
        py::arg("device") = "auto",
        "Evaluates each row of y (series, points), float32, on the abscissae x at the points xq: (series, m) "
        "float32.");
  py::class_<prepared_series>(m, "Prepared", "Series on one abscissa prepared once (prepare())")
      .def_property_readonly("series", &prepared_series::series)
      .def_property_readonly("points", &prepared_series::points);
  m.def("prepare", &prepare, py::arg("family"), py::arg("x"), py::arg("y"), py::arg("bc") = "", py::arg("bc_last") = "",
        py::arg("end_slopes") = py::none(), py::arg("end_second") = py::none(), py::arg("dydx") = py::none(),
        py::arg("device") = "auto",
        "Prepares each row of y (series, points), float32, on the abscissae x for evaluate_prepared: their values "
        "copied, their slopes (a natural spline's solved) made once; None where they are not series "
        "that can be prepared (periodic; long natural splines; fewer than 4 points).");
  m.def("evaluate_prepared", &evaluate_prepared, py::arg("prepared"), py::arg("xq"), py::arg("nu") = 0,
        py::arg("extrapolate") = "cubic", py::arg("device") = "auto",
        "Evaluates prepared series at the points xq: (series, m) float32.");
  m.def("evaluate_curves", &evaluate_curves, py::arg("family"), py::arg("points"), py::arg("closed") = false,
        py::arg("tension") = 0.5f, py::arg("exponent") = 0.0f, py::arg("tcb") = py::none(), py::arg("end") = "",
        py::arg("at") = py::none(), py::arg("samples_per_segment") = 16, py::arg("arc_length_samples") = 0,
        py::arg("nu") = 0, py::arg("end_tangents") = py::none(), py::arg("device") = "auto",
        "Evaluates each curve of points (curves, n, k), float32: (curves, rows, k) float32.");
  m.def("arc_lengths", &arc_lengths, py::arg("family"), py::arg("points"), py::arg("closed") = false,
        py::arg("tension") = 0.5f, py::arg("exponent") = 0.0f, py::arg("tcb") = py::none(), py::arg("end") = "",
        py::arg("end_tangents") = py::none(), py::arg("device") = "auto",
        "Each curve's arc length and a bound on its error.");
  m.def("frames", &frames_of_curves, py::arg("family"), py::arg("points"), py::arg("closed") = false,
        py::arg("tension") = 0.5f, py::arg("exponent") = 0.0f, py::arg("tcb") = py::none(), py::arg("end") = "",
        py::arg("at") = py::none(), py::arg("samples_per_segment") = 16, py::arg("arc_length_samples") = 0,
        py::arg("end_tangents") = py::none(), py::arg("type") = "rmf", py::arg("up") = py::none(),
        py::arg("close_loops") = false, py::arg("twist") = 0.0, py::arg("device") = "auto",
        "A frame per row of each curve of points (curves, n, k), k 2 or 3: a dict of float32 arrays.");
  m.def("replan", &replan_curve, py::arg("family"), py::arg("points"), py::arg("closed") = false,
        py::arg("tension") = 0.5f, py::arg("exponent") = 0.0f, py::arg("tcb") = py::none(), py::arg("end") = "",
        py::arg("end_tangents") = py::none(), py::arg("at") = 0.0, py::arg("new_points") = py::none(),
        py::arg("duration_ratio") = 1.0, py::arg("device") = "auto",
        "The curve that leaves one curve at s = at, C1, through new points: (points, end tangents).");
  m.def("surface", &evaluate_surface, py::arg("grid"), py::arg("type") = "bspline", py::arg("samples_u") = 8,
        py::arg("samples_v") = 8, py::arg("closed_u") = false, py::arg("closed_v") = false, py::arg("end_u") = "",
        py::arg("end_v") = "", py::arg("tension") = 0.5f, py::arg("exponent_u") = 0.0f, py::arg("exponent_v") = 0.0f,
        py::arg("du") = std::nullopt, py::arg("dv") = std::nullopt, py::arg("duv") = std::nullopt,
        py::arg("at_uv") = std::nullopt, py::arg("derivatives") = 0, py::arg("normals") = false,
        py::arg("device") = "auto");
  m.def("gradient", &gradient, py::arg("stops") = "", py::arg("css") = "", py::arg("width") = 256,
        py::arg("height") = 1, py::arg("method") = "", py::arg("space") = "oklab", py::arg("hue") = "shorter",
        py::arg("gamut") = "clip", py::arg("bits") = 8, py::arg("raw") = false, py::arg("device") = "auto");
  m.def("upscale", &upscale, py::arg("pixels"), py::arg("scale") = 2.0f, py::arg("scale_y") = 0.0f,
        py::arg("method") = "artifact-free", py::arg("space") = "srgb-linear", py::arg("gamut") = "clip",
        py::arg("raw") = false, py::arg("device") = "auto");
  m.def(
      "engines",
      [] {
        std::lock_guard<std::mutex> guard(engines_lock);
        std::vector<std::string> out;
        for (const auto& [device, e] : engines) out.push_back(device + ": " + e->description);
        return out;
      },
      "The engines this process has created: \"device: name\" each.");
  m.def(
      "validation_messages",
      [](const std::string& device) {
        const std::shared_ptr<engine> e = engine_for(device);
        return e->ctx && e->ctx->validation_enabled() ? e->ctx->validation_messages() : std::vector<std::string>{};
      },
      py::arg("device") = "auto", "What the validation layer said (with VKINTERP_VALIDATION=1).");
  m.def(
      "device_name", [](const std::string& device) { return engine_for(device)->description; },
      py::arg("device") = "auto", "The engine a device string selects.");
}
