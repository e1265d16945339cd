// vkinterp replan: change an ongoing interpolation (the obstacle example of Ogniewski's lecture
// on interpolation splines), and vkinterp length: each curve's arc length with its error bound.
#include <cmath>

#include <fmt/format.h>

#include "cli/cli.hpp"
#include "cli/output.hpp"
#include "cli/svg.hpp"
#include "vkinterp/error.hpp"
#include "vkinterp/job_file.hpp"
#include "vkinterp/npy.hpp"
#include "vkinterp/replan.hpp"

namespace vkinterp::cli {

namespace {

std::vector<glm::dvec2> path(const samples& s) {
  std::vector<glm::dvec2> out;
  for (const glm::vec4& p : s.position) out.emplace_back(p.x, p.y);
  return out;
}

std::vector<glm::dvec2> control_points(const curve& c) {
  std::vector<glm::dvec2> out;
  for (std::uint64_t i = 0; i < c.point_count(); ++i) {
    out.emplace_back(c.points[i * c.components], c.components > 1 ? c.points[i * c.components + 1] : 0.0f);
  }
  return out;
}

}  // namespace

int run_replan(const common_options& common, const replan_args& args) {
  check_extension("--out", args.out, ".json", "the new path (a job file)");
  if (!args.plot.empty()) check_extension("--plot", args.plot, ".svg", "the picture");
  const char* at_option = args.at ? "--at" : "--at-length";
  const double at_value = args.at ? *args.at : *args.at_length;
  if (!std::isfinite(at_value)) throw input_error(fmt::format("{} {} is not a finite number", at_option, at_value));
  const validated_batch b = read_job(args.job, common);
  if (args.curve >= b->curves.size()) {
    throw input_error(fmt::format("--curve {}: the job has {} curve{}", args.curve, b->curves.size(),
                                  b->curves.size() == 1 ? "" : "s"));
  }
  const curve& old = b->curves[args.curve];
  replan_request request;
  request.duration_ratio = args.duration_ratio;
  if (!args.points_npy.empty()) {
    const npy_matrix m = read_npy(args.points_npy);
    if (m.rows == 0) throw input_error(fmt::format("--points-npy {}: no points", args.points_npy));
    if (m.columns != old.components) {
      throw input_error(fmt::format("--points-npy {}: points have {} component{}, the curve has {}", args.points_npy,
                                    m.columns, m.columns == 1 ? "" : "s", old.components));
    }
    request.points = m.values;
  } else {
    request.points = parse_points(args.points, old.components, "--points");
  }
  if (args.at && !(*args.at >= 0 && *args.at <= static_cast<double>(old.segment_count()))) {
    throw input_error(fmt::format("--at {} is beyond curve {}, whose parameter runs over [0, {}]", *args.at, args.curve,
                                  old.segment_count()));
  }
  replacement_file file(args.out);
  std::unique_ptr<replacement_file> picture =
      args.plot.empty() ? nullptr : std::make_unique<replacement_file>(args.plot);
  backend be = open_backend(common);
  if (args.at) {
    request.at = *args.at;
  } else {
    try {
      request.at = be.eval->parameters_at_lengths(old, {*args.at_length}).at(0);
    } catch (const input_error& e) {
      throw input_error(fmt::format("--at-length: curve {}: {}", args.curve, e.what()));
    }
  }
  const curve next = replan(*be.eval, old, request);
  file.write(job_to_json(batch{{next}}));

  if (picture) {
    if (old.components < 2) throw input_error("--plot draws x-y paths: the curve needs 2 or more components");
    curve before = old;
    before.at.clear();
    before.arc_length_samples = 0;
    before.samples_per_segment = 32;
    const samples old_path = be.eval->evaluate(batch{{before}});
    curve after = next;
    after.samples_per_segment = 32;
    const samples new_path = be.eval->evaluate(batch{{after}});
    svg_plot plot(960, 720,
                  fmt::format("replan of curve {} at s = {:.6g}: old path, new path and the switch point", args.curve,
                              request.at));
    plot.axes("x", "y");
    if (old.components > 2) plot.note("Curves of 3 or more components are drawn as their x-y projection.");
    plot.polyline(path(old_path), "#999999", 2.0);
    plot.polyline(path(new_path), "#1f77b4", 2.5);
    plot.markers(control_points(old), "#999999", 4.0);
    plot.markers(control_points(next), "#1f77b4", 4.0);
    plot.markers({glm::dvec2(next.points[0], next.points[1])}, "#d62728", 7.0);
    plot.legend("old path and its control points", "#999999");
    plot.legend("new path through the new points", "#1f77b4");
    plot.legend("switch point: same position and velocity", "#d62728");
    picture->write(plot.render());
  }
  if (report_validation(be)) return exit_validation;
  // Both files are complete before either appears.
  file.finish();
  if (picture) picture->finish();
  file.commit();
  if (picture) picture->commit();
  if (!common.quiet) {
    fmt::print(stderr, "vkinterp: curve {} replanned at s = {:.9g} through {} new point{} -> {}\n", args.curve,
               request.at, next.point_count() - 1, next.point_count() == 2 ? "" : "s", args.out);
  }
  return exit_ok;
}

int run_length(const common_options& common, const std::string& job, bool json) {
  const validated_batch b = read_job(job, common);
  backend be = open_backend(common);
  const auto lengths = be.eval->arc_lengths(b);
  if (json) {
    fmt::print("[");
    for (std::size_t i = 0; i < lengths.size(); ++i) {
      fmt::print("{}{{\"curve\": {}, \"length\": {}, \"error_bound\": {}}}", i ? ", " : "", i, lengths[i].length,
                 lengths[i].error_bound);
    }
    fmt::print("]\n");
  } else {
    for (std::size_t i = 0; i < lengths.size(); ++i) {
      fmt::print("curve {}: length {:.9g} (error below {:.2g})\n", i, lengths[i].length, lengths[i].error_bound);
    }
  }
  return report_validation(be) ? exit_validation : exit_ok;
}

}  // namespace vkinterp::cli
