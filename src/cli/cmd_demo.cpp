// vkinterp demo: the main job. A few million segments of random 3-D curves on the default
// device, checked against the CPU reference, with a picture of some of them.
#include <chrono>
#include <random>

#include <fmt/format.h>
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include "cli/cli.hpp"
#include "cli/output.hpp"
#include "cli/svg.hpp"
#include "vkinterp/agreement.hpp"

namespace vkinterp::cli {

namespace {

// Smooth random walks in 3-D, ragged lengths, the families in turn: uniform, centripetal and
// chordal Catmull-Rom with varied tension and ends, Hermite with tangents near the central
// differences, B-spline, natural, Kochanek-Bartels with varied TCB, monotone, linear; every
// tenth curve closed.
batch random_batch(std::uint64_t segments, std::uint32_t S, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> length(64, 320);
  std::uniform_real_distribution<float> start(-100.0f, 100.0f), tension(0.25f, 0.75f), jitter(0.5f, 1.5f),
      tcb(-0.5f, 0.5f);
  std::normal_distribution<float> step(0.0f, 0.6f);
  constexpr curve_type order[] = {curve_type::cardinal, curve_type::cardinal, curve_type::hermite,
                                  curve_type::bspline,  curve_type::natural,  curve_type::kochanek_bartels,
                                  curve_type::cardinal, curve_type::monotone, curve_type::linear};
  batch b;
  std::uint64_t total = 0;
  while (total < segments) {
    curve c;
    const std::size_t index = b.curves.size();
    c.closed = index % 10 == 9;
    const std::uint64_t n = std::min<std::uint64_t>(length(rng), segments - total + (c.closed ? 0 : 1));
    if (n < 3) break;
    c.components = 3;
    c.samples_per_segment = S;
    c.type = order[index % std::size(order)];
    glm::vec3 p(start(rng), start(rng), start(rng)), v(step(rng), step(rng), step(rng));
    for (std::uint64_t i = 0; i < n; ++i) {
      v = 0.9f * v + glm::vec3(step(rng), step(rng), step(rng));
      p += v;
      c.points.insert(c.points.end(), {p.x, p.y, p.z});
    }
    switch (c.type) {
      case curve_type::hermite:
        c.tangents.resize(c.points.size());
        for (std::uint64_t i = 0; i < n; ++i) {
          const std::uint64_t lo = i == 0 ? 0 : i - 1, hi = i + 1 == n ? n - 1 : i + 1;
          const float f = jitter(rng) * 0.5f;
          for (int k = 0; k < 3; ++k) c.tangents.own()[i * 3 + k] = f * (c.points[hi * 3 + k] - c.points[lo * 3 + k]);
        }
        break;
      case curve_type::cardinal:
        c.tension = tension(rng);
        c.exponent = index % 9 == 1 ? 0.5f : index % 9 == 6 ? 1.0f : 0.0f;
        if (!c.closed) c.end = index % 2 ? end_condition::duplicate : end_condition::reflect;
        break;
      case curve_type::kochanek_bartels:
        for (std::uint64_t i = 0; i < 3 * n; ++i) c.tcb.push_back(tcb(rng));
        break;
      default:
        break;
    }
    total += c.segment_count();
    b.curves.push_back(std::move(c));
  }
  return b;
}

// The first points of a few curves, one panel each, so that the interpolation through the
// control points can be seen.
void write_picture(const std::string& path, const batch& b, const samples& s, std::size_t panels) {
  constexpr std::uint64_t shown_points = 16;
  const batch_layout layout(b);
  std::vector<svg_plot> plots;
  for (std::size_t c = 0; c < panels && c < b.curves.size(); ++c) {
    const curve& cv = b.curves[c];
    const std::uint64_t points = std::min<std::uint64_t>(shown_points, cv.point_count());
    const char* knots = cv.exponent == 0.5f ? "centripetal" : cv.exponent == 1.0f ? "chordal" : "uniform";
    const std::string what = cv.type == curve_type::cardinal ? fmt::format("{} a={:.2f}", knots, cv.tension)
                                                             : std::string(to_string(cv.type));
    svg_plot plot(320, 300, fmt::format("curve {}: {}, {}/{} points", c, what, points, cv.point_count()));
    std::vector<glm::dvec2> line, dots;
    const std::uint64_t first = layout.first_sample(c);
    for (std::uint64_t r = first; r <= first + (points - 1) * cv.samples_per_segment; ++r) {
      line.emplace_back(s.position[r].x, s.position[r].y);
    }
    for (std::uint64_t i = 0; i < points; ++i) dots.emplace_back(cv.points[i * 3], cv.points[i * 3 + 1]);
    plot.polyline(std::move(line), palette(c));
    plot.markers(std::move(dots), "#222", 2.5);
    plots.push_back(std::move(plot));
  }
  replacement_file file(path);
  file.write(render_grid(plots, 3,
                         fmt::format("vkinterp demo: GPU samples (x-y) of {} of {} curves; dots are control points",
                                     plots.size(), b.curves.size())));
  file.commit();
}

}  // namespace

int run_demo(const common_options& common, const demo_args& args) {
  if (!args.out.empty()) check_extension("--out", args.out, ".svg", "the picture");
  backend gpu = open_backend(common, /*allow_cpu=*/false);
  auto say = [&]<typename... T>(fmt::format_string<T...> format, T&&... a) {
    if (!common.quiet) fmt::print(format, std::forward<T>(a)...);
  };
  const batch b = random_batch(args.segments, args.samples, args.seed);
  const batch_layout layout(b);
  say("vkinterp demo: {} segments in {} ragged 3-D curves of every family, {} samples per segment: {} samples "
      "with d/du\n",
      layout.total_segments(), b.curves.size(), args.samples, layout.total_samples());
  say("device:        {}\n", gpu.description);

  eval_options options;
  options.derivatives = 1;
  options.cancel = &interrupted;

  // Results land in buffers allocated once; a first GPU pass compiles the pipelines and
  // touches the chunk buffers, so that the timed passes measure steady throughput.
  samples reference, result;
  samples_sink reference_sink(reference, layout.total_samples(), 1);
  samples_sink result_sink(result, layout.total_samples(), 1);
  gpu.eval->evaluate(b, options, result_sink);
  auto cpu = make_cpu_evaluator();
  cpu->evaluate(b, options, reference_sink);
  const double cpu_seconds = cpu->last_stats().wall_seconds;
  gpu.eval->evaluate(b, options, result_sink);
  const eval_stats& gs = gpu.eval->last_stats();

  const double n = static_cast<double>(layout.total_samples());
  say("cpu reference: {:7.3f} s  {:7.1f} M samples/s (one thread)\n", cpu_seconds, n / cpu_seconds * 1e-6);
  say("gpu:           {:7.3f} s  {:7.1f} M samples/s end to end, {:.2f}x the CPU reference", gs.wall_seconds,
      n / gs.wall_seconds * 1e-6, cpu_seconds / gs.wall_seconds);
  // Two vec4 rows a sample (the position and d/du).
  if (gs.device_seconds > 0) {
    say("; kernels {:.3f} s by timestamps, {:.2f} GB/s written", gs.device_seconds,
        n * 2 * sizeof(glm::vec4) / gs.device_seconds * 1e-9);
  }
  say(" ({} chunks)\n", gs.chunks);

  const agreement a = compare(b, reference, result);
  const bool ok = a.max_ulps <= gpu_ulp_budget;
  say("agreement:     max {:.2f} ULP of curve scale (budget {}), {:.4f}% of {} values bit-identical: {}\n", a.max_ulps,
      gpu_ulp_budget, 100.0 * a.bit_identical_fraction(), a.values, ok ? "ok" : "OUT OF BUDGET");

  if (!args.out.empty()) {
    write_picture(args.out, b, result, 9);
    say("picture:       {}\n", args.out);
  }
  if (report_validation(gpu)) return exit_validation;
  return ok ? exit_ok : exit_error;
}

}  // namespace vkinterp::cli
