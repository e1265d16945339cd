// vkinterp plot (the curves of a job with their control points) and vkinterp plot-basis (the
// blending polynomials of a family and their derivatives, like the slides of Ogniewski's lecture
// on interpolation splines).
#include <fmt/format.h>

#include "cli/cli.hpp"
#include "cli/output.hpp"
#include "cli/svg.hpp"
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

// x-y for curves of 2 or more components; (s, x) for 1-component curves.
glm::dvec2 plane(const glm::vec4& p, std::uint32_t components, double s) {
  return components >= 2 ? glm::dvec2(p.x, p.y) : glm::dvec2(s, p.x);
}

}  // namespace

int run_plot(const common_options& common, const plot_args& args) {
  check_extension("--out", args.out, ".svg", "the picture");
  batch b = read_job(args.job, common).get();  // a copy: --samples may change it
  if (args.samples) {
    for (curve& c : b.curves) {
      if (!c.explicit_samples()) c.samples_per_segment = args.samples;
    }
  }
  replacement_file file(args.out);
  backend be = open_backend(common);
  const samples s = be.eval->evaluate(b);
  const batch_layout layout(b);

  svg_plot plot(960, 720,
                fmt::format("{}: {} curve{} and their control points", args.job, b.curves.size(),
                            b.curves.size() == 1 ? "" : "s"));
  for (std::size_t i = 0; i < b.curves.size(); ++i) {
    const curve& c = b.curves[i];
    std::vector<glm::dvec2> line, dots;
    for (std::uint64_t r = layout.first_sample(i); r < layout.first_sample(i + 1); ++r) {
      const std::uint64_t row = r - layout.first_sample(i);
      const double param = c.explicit_samples() ? static_cast<double>(row) / static_cast<double>(c.sample_count() - 1) *
                                                      static_cast<double>(c.segment_count())
                                                : static_cast<double>(row) / c.samples_per_segment;
      line.push_back(plane(s.position[r], c.components, param));
    }
    for (std::uint64_t p = 0; p < c.point_count(); ++p) {
      glm::vec4 v(0.0f);
      for (std::uint32_t k = 0; k < c.components; ++k) v[k] = c.points[p * c.components + k];
      dots.push_back(plane(v, c.components, static_cast<double>(p)));
    }
    if (c.explicit_samples()) {
      plot.markers(std::move(line), palette(i), 1.8);
    } else {
      plot.polyline(std::move(line), palette(i), 2.0);
    }
    plot.markers(std::move(dots), "#222", 3.0);
    plot.legend(fmt::format("curve {}: {}", i, describe_curve(c)), palette(i));
  }
  file.write(plot.render());
  if (report_validation(be)) return exit_validation;
  file.commit();
  if (!common.quiet) fmt::print(stderr, "vkinterp: {} curves -> {}\n", b.curves.size(), args.out);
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
