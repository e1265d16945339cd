// vkinterp plot (the curves of a job with their control points) and vkinterp plot-basis (the
// blending polynomials of a family and their derivatives, like the slides of Ogniewski's lecture
// on interpolation splines).
#include <algorithm>
#include <charconv>
#include <filesystem>
#include <string_view>

#include <fmt/format.h>

#include "cli/cli.hpp"
#include "cli/output.hpp"
#include "cli/svg.hpp"
#include "core/echo.hpp"
#include "vkinterp/error.hpp"
#include "vkinterp/job_file.hpp"

namespace vkinterp::cli {

namespace {

std::string describe_curve(const curve& c) {
  std::string s(to_string(c.type));
  if (c.type == curve_type::cardinal) {
    const char* knots = c.exponent == 0.0f   ? "uniform"
                        : c.exponent == 0.5f ? "centripetal"
                        : c.exponent == 1.0f ? "chordal"
                                             : nullptr;
    s += knots ? fmt::format(" {}", knots) : fmt::format(" e={}", c.exponent);
    s += fmt::format(" a={}", c.tension);
  }
  if (c.closed) s += " closed";
  return s;
}

// Curve indices from "0,3,5-9", in order, each once; errors name the option and the job's size.
std::vector<std::size_t> parse_selection(const std::string& text, std::size_t curves) {
  std::vector<std::size_t> out;
  std::size_t at = 0;
  auto number = [&](std::string_view s) {
    std::uint64_t v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (s.empty() || ec != std::errc() || end != s.data() + s.size()) {
      throw input_error(fmt::format("--curves '{}': '{}' is not a curve number or a range like 5-9", detail::echo(text),
                                    detail::echo(std::string(s))));
    }
    if (v >= curves) {
      throw input_error(fmt::format("--curves '{}': curve {} is beyond the job's {} curve{}", detail::echo(text), v,
                                    curves, curves == 1 ? "" : "s"));
    }
    return static_cast<std::size_t>(v);
  };
  while (at <= text.size()) {
    const std::size_t comma = std::min(text.find(',', at), text.size());
    const std::string_view item = std::string_view(text).substr(at, comma - at);
    const std::size_t dash = item.find('-');
    const std::size_t first = number(item.substr(0, dash));
    const std::size_t last = dash == std::string_view::npos ? first : number(item.substr(dash + 1));
    if (last < first) {
      throw input_error(fmt::format("--curves '{}': the range {}-{} runs backwards", detail::echo(text), first, last));
    }
    for (std::size_t i = first; i <= last; ++i) out.push_back(i);
    at = comma + 1;
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

// Every row's position and, for explicit samples, its (segment, u).
class plot_sink final : public sample_sink {
 public:
  void consume(std::uint64_t, std::uint64_t count, const sample_columns& c) override {
    position.insert(position.end(), c.position, c.position + count);
    if (c.parameters) parameters.insert(parameters.end(), c.parameters, c.parameters + count);
  }
  std::vector<glm::vec4> position;
  std::vector<sample_parameter> parameters;
};

// Beyond these a picture gets slow to open: the command warns and names --curves.
constexpr std::size_t many_curves = 200;
constexpr std::uint64_t many_vertices = 1'000'000;
// Legend entries drawn; the rest are counted in one line.
constexpr std::size_t legend_entries = 12;

}  // namespace

int run_plot(const common_options& common, const plot_args& args) {
  if (std::filesystem::path(args.out).extension() == ".png") {
    if (!args.curves.empty() || args.samples) throw input_error("--curves and --samples draw curves, into FILE.svg");
    return run_plot_surfaces(common, args);
  }
  check_extension("--out", args.out, ".svg", "the picture");
  const validated_batch job = read_job(args.job, common);
  std::vector<std::size_t> chosen;
  if (args.curves.empty()) {
    chosen.resize(job->curves.size());
    for (std::size_t i = 0; i < chosen.size(); ++i) chosen[i] = i;
  } else {
    chosen = parse_selection(args.curves, job->curves.size());
  }
  batch b;  // the chosen curves; --samples may change their sampling
  for (std::size_t i : chosen) {
    b.curves.push_back(job->curves[i]);
    if (args.samples && !b.curves.back().explicit_samples()) b.curves.back().samples_per_segment = args.samples;
  }
  const batch_layout layout(b);
  std::uint64_t vertices = layout.total_samples();
  for (const curve& c : b.curves) vertices += c.point_count();
  if (!common.quiet && (b.curves.size() > many_curves || vertices > many_vertices)) {
    fmt::print(stderr,
               "vkinterp: warning: drawing {} curve{} with {} vertices makes a large SVG, slow to open; "
               "--curves draws some (e.g. --curves 0-9), --samples fewer rows\n",
               b.curves.size(), b.curves.size() == 1 ? "" : "s", vertices);
  }
  replacement_file file(args.out);
  backend be = open_backend(common);
  plot_sink s;
  be.eval->evaluate(b, {}, s);

  // Curves of 2 or more components in the x-y plane, keeping their shape; 1-component curves as
  // graphs of x over the parameter s = segment + u, filling their own panel.
  const auto count_of = [&](bool one) {
    return static_cast<std::size_t>(
        std::count_if(b.curves.begin(), b.curves.end(), [&](const curve& c) { return (c.components == 1) == one; }));
  };
  const std::size_t planar = count_of(false), graphs = count_of(true);
  const bool both = planar > 0 && graphs > 0;
  const std::string what = args.curves.empty() ? "" : fmt::format(" (--curves {})", detail::echo(args.curves));
  auto title = [&](std::size_t n, bool one) {
    if (both)
      return fmt::format("{} {}", n,
                         one ? (n == 1 ? "1-component curve" : "1-component curves")
                             : (n == 1 ? "curve in the x-y plane" : "curves in the x-y plane"));
    return fmt::format("{}: {} curve{}{}", args.job, n, n == 1 ? "" : "s", what);
  };
  svg_plot xy(960, 720, title(planar, false)), sx(960, 720, title(graphs, true), true);
  xy.axes("x", "y");
  sx.axes("s = segment + u", "x");
  std::size_t legend[2] = {0, 0};
  bool projected = false;
  std::uint64_t row = 0, explicit_row = 0;
  for (std::size_t i = 0; i < b.curves.size(); ++i) {
    const curve& c = b.curves[i];
    const bool one = c.components == 1;
    svg_plot& plot = one ? sx : xy;
    projected |= c.components > 2;
    std::vector<glm::dvec2> line, dots;
    for (std::uint64_t k = 0; k < c.sample_count(); ++k, ++row) {
      const glm::vec4& p = s.position[row];
      double param = static_cast<double>(k) / c.samples_per_segment;
      if (c.explicit_samples()) {
        const sample_parameter& q = s.parameters[explicit_row++];
        param = q.segment + static_cast<double>(q.u);
      }
      line.push_back(one ? glm::dvec2(param, p.x) : glm::dvec2(p.x, p.y));
    }
    for (std::uint64_t p = 0; p < c.point_count(); ++p) {
      const float* v = c.points.data() + p * c.components;
      dots.push_back(one ? glm::dvec2(static_cast<double>(p), v[0]) : glm::dvec2(v[0], v[1]));
    }
    const std::string colour = palette(chosen[i]);
    if (c.explicit_samples()) {
      plot.markers(std::move(line), colour, 1.8);
    } else {
      plot.polyline(std::move(line), colour, 2.0);
    }
    plot.markers(std::move(dots), "#222", 3.0);
    std::size_t& shown = legend[one ? 1 : 0];
    const std::size_t of_kind = one ? graphs : planar;
    if (shown < legend_entries || of_kind == legend_entries + 1) {
      plot.legend(fmt::format("curve {}: {}", chosen[i], describe_curve(c)), colour);
    } else if (shown == legend_entries) {
      plot.legend(fmt::format("... and {} more", of_kind - legend_entries), "#fff");
    }
    ++shown;
  }
  if (projected) xy.note("Curves of 3 or more components are drawn as their x-y projection.");
  if (graphs > 0) sx.note("1-component curves: x over the parameter s; control point i at s = i.");
  std::string svg;
  if (both) {
    svg = render_grid(
        {xy, sx}, 2, fmt::format("{}: {} curve{}{}", args.job, b.curves.size(), b.curves.size() == 1 ? "" : "s", what));
  } else {
    svg = (graphs > 0 ? sx : xy).render();
  }
  file.write(svg);
  if (report_validation(be)) return exit_validation;
  file.commit();
  if (!common.quiet) {
    fmt::print(stderr, "vkinterp: {} curve{} -> {}\n", b.curves.size(), b.curves.size() == 1 ? "" : "s", args.out);
  }
  return exit_ok;
}

int run_plot_basis(const common_options& common, const basis_args& args) {
  check_extension("--out", args.out, ".svg", "the picture");
  curve c;
  if (!parse_curve_type(args.type, c.type)) {
    throw input_error(fmt::format("--type '{}' is not a family ({})", args.type, curve_type_names(", ")));
  }
  if (c.type == curve_type::natural || c.type == curve_type::monotone) {
    throw input_error(fmt::format(
        "--type {}: its curve is not a fixed blend of four points ({})", args.type,
        c.type == curve_type::natural ? "every point moves every segment" : "the tangents depend on the data"));
  }
  // One-hot inputs: component q of the segment is the weight of input q.
  std::vector<const char*> names;
  std::uint64_t segment = 0;
  c.components = 4;
  c.samples_per_segment = 128;
  c.tension = args.tension;
  if (c.type == curve_type::linear) {
    c.components = 2;
    c.points = {1, 0, 0, 1};
    names = {"P0", "P1"};
  } else if (c.type == curve_type::hermite) {
    c.points = {1, 0, 0, 0, 0, 0, 1, 0};
    c.tangents = {0, 1, 0, 0, 0, 0, 0, 1};
    names = {"P0", "m0 (tangent at u = 0)", "P1", "m1 (tangent at u = 1)"};
  } else {
    c.points = {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1};
    names = {"P-1", "P0", "P1", "P2"};
    segment = 1;
    if (c.type == curve_type::kochanek_bartels) {
      c.tcb.clear();
      for (int i = 0; i < 4; ++i) c.tcb.insert(c.tcb.end(), {args.tcb[0], args.tcb[1], args.tcb[2]});
    }
    if (c.type == curve_type::matrix) {
      if (args.matrix.empty()) throw input_error("--type matrix needs --matrix \"[[...], [...], [...], [...]]\"");
      const std::vector<float> m = parse_points(args.matrix, 4, "--matrix");
      if (m.size() != 16) throw input_error("--matrix must be 4 rows of 4 numbers");
      std::copy(m.begin(), m.end(), c.matrix.begin());
    }
  }
  validate(c, 0);
  replacement_file file(args.out);
  backend be = open_backend(common);
  eval_options options;
  options.derivatives = 1;
  const samples s = be.eval->evaluate(batch{{c}}, options);

  // The lecture's colours: red, green, blue, cyan.
  static const char* const colours[] = {"#d62728", "#2ca02c", "#1f77b4", "#17becf"};
  std::string title =
      std::string(args.type) + (c.type == curve_type::cardinal ? fmt::format(", a = {}", args.tension) : "");
  svg_plot values(480, 420, "blending polynomials of " + title, true), slopes(480, 420, "their derivatives d/du", true);
  const std::uint64_t first = segment * c.samples_per_segment;
  for (std::size_t q = 0; q < names.size(); ++q) {
    std::vector<glm::dvec2> w, dw;
    for (std::uint32_t k = 0; k <= c.samples_per_segment; ++k) {
      const double u = static_cast<double>(k) / c.samples_per_segment;
      w.emplace_back(u, s.position[first + k][q]);
      dw.emplace_back(u, s.derivative[first + k][q]);
    }
    values.polyline(std::move(w), colours[q], 2.0);
    slopes.polyline(std::move(dw), colours[q], 2.0);
    values.legend(names[q], colours[q]);
    slopes.legend(std::string("d/du of ") + names[q], colours[q]);
  }
  file.write(render_grid({values, slopes}, 2, "vkinterp plot-basis: " + title + "; u from 0 to 1"));
  if (report_validation(be)) return exit_validation;
  file.commit();
  if (!common.quiet) fmt::print(stderr, "vkinterp: basis of {} -> {}\n", title, args.out);
  return exit_ok;
}

}  // namespace vkinterp::cli
