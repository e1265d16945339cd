// vkinterp: the command-line tool (docs/CLI.md).
#include <cctype>
#include <charconv>
#include <csignal>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "cli/cli.hpp"
#include "core/echo.hpp"
#include "core/numbers.hpp"
#include "vkinterp/curve.hpp"
#include "vkinterp/devices.hpp"
#include "vkinterp/error.hpp"
#include "vkinterp/gpu_evaluator.hpp"
#include "vkinterp/job_file.hpp"
#include "vkinterp/version.hpp"

namespace vkinterp::cli {

std::atomic<bool> interrupted{false};

namespace {

extern "C" void on_signal(int) {
  interrupted.store(true);
}

void install_signal_handlers() {
  struct sigaction action {};
  action.sa_handler = &on_signal;
  sigemptyset(&action.sa_mask);
  // Every signal whose default action ends the process and that a user or the system sends to
  // stop a job: a closed terminal (HUP), a reader gone (PIPE), a timer (ALRM), USR1/USR2. The
  // job stops between chunks, its temporaries removed, as for Ctrl-C.
  for (const int signal : {SIGINT, SIGTERM, SIGHUP, SIGPIPE, SIGALRM, SIGUSR1, SIGUSR2})
    sigaction(signal, &action, nullptr);
  // Past a file-size limit (ulimit -f) a write then fails with EFBIG, which the output writers
  // report and clean up after, instead of the signal ending the process with a half-written
  // temporary left behind.
  struct sigaction ignore {};
  ignore.sa_handler = SIG_IGN;
  sigemptyset(&ignore.sa_mask);
  sigaction(SIGXFSZ, &ignore, nullptr);
}

// A message on one line of valid UTF-8, whatever the user's text in it: control characters
// (a newline in --stops) and bytes that are not UTF-8 are written as \n, \t or \xNN.
std::string one_line(std::string_view text) {
  std::string out;
  for (std::size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    std::size_t length = c < 0x80 ? 1 : (c >> 5) == 0x6 ? 2 : (c >> 4) == 0xe ? 3 : (c >> 3) == 0x1e ? 4 : 0;
    bool valid = length > 0 && i + length <= text.size();
    for (std::size_t k = 1; valid && k < length; ++k) valid = (static_cast<unsigned char>(text[i + k]) >> 6) == 0x2;
    if (valid && length > 1) {
      out.append(text.substr(i, length));
      i += length;
      continue;
    }
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\t') {
      out += "\\t";
    } else if (c < 0x20 || c == 0x7f || c >= 0x80) {
      out += fmt::format("\\x{:02x}", c);
    } else {
      out += static_cast<char>(c);
    }
    ++i;
  }
  return out;
}

// Why float32 cannot hold the number `text`, or "" where it can or where `text` is no number
// (CLI11's own conversion, or the caller, names that): CLI11 would read 1e300 as infinity and
// 1e-300 as 0, and the later message would name those.
std::string float32_problem(const std::string& text, bool* malformed = nullptr) {
  float v = 0;
  const detail::number_text kind = detail::parse_float_text(text, v);
  if (malformed) *malformed = kind == detail::number_text::malformed;
  if (kind == detail::number_text::beyond_float) return fmt::format("'{}' is beyond float32's range", text);
  if (kind == detail::number_text::rounds_to_zero) {
    return fmt::format("'{}' is too small for float32 (it would be 0)", text);
  }
  return {};
}

// A number for a float32 option, refused in its own words when float32 cannot hold it.
const CLI::Validator float32_number([](std::string& text) { return float32_problem(text); }, "FLOAT");

// An upscale factor, or one per axis ("2x3"), each refused as float32_number refuses a number;
// nan and inf pass to the library, which names them.
const CLI::Validator scale_text(
    [](std::string& text) {
      if (text.empty()) return std::string("the value is empty");
      const std::size_t x = text.find('x');
      for (const std::string& part : {text.substr(0, x), x == std::string::npos ? "1" : text.substr(x + 1)}) {
        bool malformed = false;
        if (std::string problem = float32_problem(part, &malformed); !problem.empty()) return problem;
        if (malformed && !cli::parse_scale_part(part)) return fmt::format("'{}' is not a factor or SXxSY", text);
      }
      return std::string();
    },
    "S|SXxSY");

// A whole number from 0 to `most`, digits only (strtoull would take "-1" and saturate a longer
// number). With `units`, a byte count may end in a unit of powers of 1024, in either case: K, M,
// G or T, alone or with B or iB after it (64M, 2GiB); the value is rewritten as the count.
CLI::Validator whole_number(std::uint64_t most, bool units = false) {
  return CLI::Validator(
      [most, units](std::string& text) {
        std::size_t digits = 0;
        while (digits < text.size() && text[digits] >= '0' && text[digits] <= '9') ++digits;
        std::string unit = text.substr(digits);
        for (char& c : unit) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
        int shift = -1;
        if (unit.empty() || unit == "b") shift = 0;
        const std::string_view prefixes = "kmgt";
        if (units && !unit.empty() && prefixes.find(unit[0]) != std::string_view::npos &&
            (unit.size() == 1 || unit.substr(1) == "b" || unit.substr(1) == "ib")) {
          shift = 10 * (1 + static_cast<int>(prefixes.find(unit[0])));
        }
        if (!units && !unit.empty()) shift = -1;
        std::uint64_t value = 0;
        const auto [end, ec] = std::from_chars(text.data(), text.data() + digits, value);
        const bool ok =
            digits > 0 && shift >= 0 && ec == std::errc() && end == text.data() + digits && value <= (most >> shift);
        if (!ok) {
          return units ? fmt::format(
                             "'{}' is not a byte count from 0 to {} (a whole number, or one with a unit of "
                             "1024s: 64M, 2G)",
                             text, most)
                       : fmt::format("'{}' is not a whole number from 0 to {}", text, most);
        }
        text = std::to_string(value << shift);
        return std::string();
      },
      units ? "BYTES" : "UINT");
}

}  // namespace

std::string describe(const device_info& d) {
  std::string extra = to_string(d.type);
  if (!d.driver_name.empty()) extra += ", " + d.driver_name;
  if (!d.driver_info.empty()) extra += ", " + d.driver_info;
  return fmt::format("{} [{}]", d.name, extra);
}

namespace {

// The job's text from standard input, and its parse with errors prefixed "standard input: ".
template <class Parse>
auto parse_standard_input(Parse parse) -> decltype(parse(std::string())) {
  std::ostringstream text;
  text << std::cin.rdbuf();
  if (std::cin.bad())
    throw input_error(fmt::format("cannot read the job from standard input: {}", std::strerror(errno)));
  try {
    return parse(text.str());
  } catch (const input_error& e) {
    throw input_error(fmt::format("standard input: {}", e.what()));
  }
}

}  // namespace

validated_batch read_job(const std::string& path, const common_options& common) {
  const job_read_options options{.confine_inputs = common.confine_inputs};
  if (path != "-") return load_job(path, options);
  return parse_standard_input([&](const std::string& text) { return parse_job(text, ".", options); });
}

std::vector<surface> read_surfaces(const std::string& path, const common_options& common) {
  const job_read_options options{.confine_inputs = common.confine_inputs};
  if (path != "-") return load_surfaces(path, options);
  return parse_standard_input([&](const std::string& text) { return parse_surfaces(text, ".", options); });
}

backend open_backend(const common_options& common, bool allow_cpu) {
  std::string spec = common.device;
  const char* source = "--device";
  if (spec.empty()) {
    const char* env = std::getenv("VKINTERP_DEVICE");
    spec = env && *env ? env : "auto";
    source = env && *env ? "VKINTERP_DEVICE" : "--device";
  }
  backend b;
  if (spec == "cpu") {
    if (!allow_cpu) throw input_error(fmt::format("{} cpu: this command needs a Vulkan device", source));
    b.eval = make_cpu_evaluator();
    b.description = "cpu reference (one thread)";
    return b;
  }
  context_options options;
  options.validation = common.validation;
  try {
    const device_choice choice = parse_device_choice(spec, source);
    // A choice from the environment is left for the context to read, so that its messages name
    // VKINTERP_DEVICE ("VKINTERP_DEVICE=gpu:7: device 7 does not exist").
    if (common.device.empty()) {
      options.device = std::nullopt;
    } else {
      options.device = choice;
    }
  } catch (const input_error&) {
    throw input_error(fmt::format("{} '{}' is not one of auto, {}gpu, gpu:N", source, spec, allow_cpu ? "cpu, " : ""));
  }
  std::string why;
  b.ctx = context::create(options, &why);
  if (!b.ctx) {
    if (spec != "auto" || !allow_cpu) throw input_error(fmt::format("no Vulkan device: {}", why));
    if (!common.quiet) fmt::print(stderr, "vkinterp: no Vulkan device ({}); using the CPU reference\n", why);
    b.eval = make_cpu_evaluator();
    b.description = "cpu reference (one thread)";
    return b;
  }
  gpu_options engine;
  // The pipeline cache: --pipeline-cache ("none": no file), else default_pipeline_cache()
  // ($VKINTERP_PIPELINE_CACHE, else the user's cache folder, whose failures, a read-only home,
  // are not worth a warning on every run).
  const bool chosen = !common.pipeline_cache.empty() || std::getenv("VKINTERP_PIPELINE_CACHE");
  engine.pipeline_cache = common.pipeline_cache.empty() ? vkinterp::default_pipeline_cache() : common.pipeline_cache;
  if (engine.pipeline_cache == "none") engine.pipeline_cache.clear();
  const bool quiet = common.quiet;
  engine.warning = [quiet, chosen](const std::string& w) {
    if (!quiet && chosen) fmt::print(stderr, "vkinterp: warning: {}\n", w);
  };
  b.eval = make_gpu_evaluator(b.ctx, engine);
  b.description = describe(b.ctx->device());
  return b;
}

bool report_validation(const backend& b) {
  if (!b.ctx || !b.ctx->validation_enabled()) return false;
  const auto messages = b.ctx->validation_messages();
  for (const std::string& m : messages) fmt::print(stderr, "vkinterp: {}\n", m);
  if (!messages.empty()) fmt::print(stderr, "vkinterp: the validation layer reported {} message(s)\n", messages.size());
  return !messages.empty();
}

}  // namespace vkinterp::cli

int main(int argc, char** argv) {
  using namespace vkinterp::cli;
  CLI::App app{"vkinterp: batch spline evaluation in Vulkan compute shaders, checked against a CPU reference"};
  // The version, the Vulkan loader's and the default device's driver: what a bug report needs.
  app.set_version_flag("--version", [] {
    const auto api = [](std::uint32_t v) {
      return fmt::format("{}.{}.{}", VK_API_VERSION_MAJOR(v), VK_API_VERSION_MINOR(v), VK_API_VERSION_PATCH(v));
    };
    std::string text = fmt::format("vkinterp {}", vkinterp::version_string);
    const std::uint32_t loader = vkinterp::vulkan_loader_version();
    text += loader ? fmt::format("\nVulkan loader: {}", api(loader)) : "\nVulkan loader: 1.0 or none";
    std::string why;
    try {
      for (const vkinterp::device_info& d : vkinterp::list_devices(&why)) {
        if (d.is_default) {
          text += fmt::format("\ndefault device: {} (Vulkan {}{}{})", d.name, api(d.api_version),
                              d.driver_info.empty() ? "" : ", ", d.driver_info);
        }
      }
    } catch (const std::exception& e) {
      why = e.what();
    }
    if (!why.empty()) text += fmt::format("\ndefault device: none ({})", why);
    return text;
  });
  app.require_subcommand(1);
  app.fallthrough();

  common_options common;
  app.add_flag("-q,--quiet", common.quiet, "Print nothing but errors");
  app.add_flag("--confine-inputs", common.confine_inputs,
               "Refuse a job's points_npy or tangents_npy outside the job's folder (links followed)");
  app.add_flag("--validation", common.validation,
               "Run under the Vulkan validation layer; any message makes the exit status 3");
  app.add_option("--device", common.device, "auto | cpu | gpu | gpu:N (default: $VKINTERP_DEVICE or auto)");
  app.add_option("--pipeline-cache", common.pipeline_cache,
                 "Keep the compiled pipelines in FILE between runs, 'none' for no file (default: "
                 "$VKINTERP_PIPELINE_CACHE, else $XDG_CACHE_HOME/vkinterp/pipeline-cache.bin)");

  bool devices_json = false;
  CLI::App* devices = app.add_subcommand("devices", "List the Vulkan devices, their limits and the default");
  devices->add_flag("--json", devices_json, "Print JSON instead of a table");

  eval_args eval;
  CLI::App* eval_cmd = app.add_subcommand("eval", "Evaluate a job file into a CSV or .npy table");
  eval_cmd->add_option("--job", eval.job, "Job file (JSON, see docs/JOB_FORMAT.md), or - for standard input")
      ->required();
  eval_cmd
      ->add_option("--out", eval.out, "Output table: FILE.csv or FILE.npy, or - for standard output (with --format)")
      ->required();
  eval_cmd->add_option("--format", eval.format, "csv or npy: the table's format (default: from --out's extension)")
      ->check(CLI::IsMember({"csv", "npy"}));
  eval_cmd->add_option("--derivatives", eval.derivatives, "0: positions; 1: also d/du; 2: also d2/du2")
      ->check(CLI::Range(0, 2));
  eval_cmd->add_flag("--dense", eval.dense,
                     "A .npy of shape (curves, rows, components), derivatives in FILE.d1.npy and FILE.d2.npy "
                     "(curves of one row count)");
  eval_cmd->add_option("--dtype", eval.dtype, "With --dense: float32 (default) or float16, half the bytes")
      ->check(CLI::IsMember({"float32", "float16"}));
  eval_cmd
      ->add_option("--max-chunk-segments", eval.max_chunk_segments,
                   "Cap on segments per chunk (0: device limits and memory budget decide)")
      ->transform(whole_number(1ull << 30));
  eval_cmd
      ->add_option("--memory-budget", eval.memory_budget,
                   "Bytes of buffer memory for the chunks in flight (0: automatic), at most 2^40; a unit of "
                   "1024s may follow (64M, 2G)")
      ->transform(whole_number(1ull << 40, true));

  surface_args surf;
  CLI::App* surface_cmd =
      app.add_subcommand("surface", "Evaluate a job's surfaces into .npy arrays or a mesh (.glb, .ply)");
  surface_cmd
      ->add_option("--job", surf.job,
                   "Job file with \"surfaces\" (JSON, see docs/JOB_FORMAT.md), or - for standard input")
      ->required();
  surface_cmd
      ->add_option("--out", surf.out,
                   "FILE.npy (positions; FILE.su.npy ... beside it), FILE.glb (glTF 2.0) or FILE.ply (mesh with "
                   "normals)")
      ->required();
  surface_cmd->add_option("--derivatives", surf.derivatives, "0: positions; 1: also Su, Sv; 2: also Suu, Suv, Svv")
      ->check(CLI::Range(0, 2));
  surface_cmd->add_flag("--normals", surf.normals, "Also the unit normals (FILE.normal.npy; meshes always have them)");

  // The frame options of frames and sweep.
  const auto add_frame_options = [&](CLI::App* cmd, frame_args& f) {
    cmd->add_option("--frame", f.type, "rmf: rotation-minimizing (default); frenet: toward the centre of curvature")
        ->check(CLI::IsMember({"rmf", "frenet"}));
    cmd->add_option("--up", f.up,
                    "X,Y,Z: where each curve's first normal points (its part across the tangent; "
                    "default 0,0,1)");
    cmd->add_option("--twist", f.twist_degrees, "Degrees turned about the tangent along each curve (default 0)")
        ->check(float32_number);
  };
  frames_args frames;
  CLI::App* frames_cmd = app.add_subcommand(
      "frames", "A frame per sample of a job's curves (quaternions or 3x3), with curvature and torsion");
  frames_cmd->add_option("--job", frames.job, "Job file with 2- or 3-component curves, or - for standard input")
      ->required();
  frames_cmd
      ->add_option("--out", frames.out,
                   "FILE.npy (frames; FILE.position.npy, FILE.tangent.npy, FILE.curvature.npy, FILE.torsion.npy "
                   "beside it) or FILE.csv (one table)")
      ->required();
  frames_cmd
      ->add_option("--as", frames.as,
                   "In FILE.npy: quaternion (rows, 4: x, y, z, w; default) or matrix "
                   "(rows, 3, 3: columns tangent, normal, binormal)")
      ->check(CLI::IsMember({"quaternion", "matrix"}));
  add_frame_options(frames_cmd, frames.frame);
  frames_cmd->add_flag("--close-loops", frames.frame.close_loops,
                       "Closed curves: turn the frames so that the last meets the first");

  sweep_args sweep;
  CLI::App* sweep_cmd = app.add_subcommand("sweep",
                                           "Sweep a profile along a job's curves into a mesh (.glb, .ply) "
                                           "or a shaded view (.png)");
  sweep_cmd->add_option("--job", sweep.job, "Job file with 2- or 3-component curves, or - for standard input")
      ->required();
  sweep_cmd
      ->add_option("--profile", sweep.profile,
                   "circle:R[:SIDES], ellipse:A,B[:SIDES], rectangle:W,H, line:W (a ribbon) or polygon:X,Y;X,Y;X,Y...")
      ->required();
  sweep_cmd->add_option("--out", sweep.out, "FILE.glb (glTF 2.0), FILE.ply or FILE.png (960 x 720)")->required();
  sweep_cmd->add_flag("--caps", sweep.caps, "Close the ends of open curves' tubes");
  add_frame_options(sweep_cmd, sweep.frame);

  demo_args demo;
  CLI::App* demo_cmd =
      app.add_subcommand("demo",
                         "Evaluate millions of segments on the default device, check them against the CPU reference, "
                         "draw some");
  demo_cmd->add_option("--segments", demo.segments, "Segments in the batch")
      ->check(CLI::Range(1000ull, 200'000'000ull));
  demo_cmd->add_option("--samples", demo.samples, "Samples per segment")->check(CLI::Range(1u, 256u));
  demo_cmd->add_option("--out", demo.out, "Picture of some of the curves (SVG)");
  demo_cmd->add_option("--seed", demo.seed, "Seed of the random batch")->transform(whole_number(UINT64_MAX));

  plot_args plot;
  CLI::App* plot_cmd = app.add_subcommand(
      "plot", "Draw the curves of a job with their control points (SVG), or its surfaces shaded (PNG)");
  plot_cmd->add_option("--job", plot.job, "Job file, or - for standard input")->required();
  plot_cmd->add_option("--out", plot.out, "Picture: FILE.svg (curves) or FILE.png (surfaces, 960 x 720)")->required();
  plot_cmd->add_option("--samples", plot.samples, "Samples per segment for every curve (default: the job's)")
      ->check(CLI::Range(1u, vkinterp::max_samples_per_segment));
  plot_cmd->add_option("--curves", plot.curves, "Which curves to draw, e.g. 0,3,5-9 (default: all)");

  basis_args basis;
  CLI::App* basis_cmd = app.add_subcommand("plot-basis", "Draw a family's blending polynomials and derivatives");
  basis_cmd->add_option("--type", basis.type, "linear, cardinal, hermite, bspline, kochanek-bartels or matrix");
  basis_cmd->add_option("--tension", basis.tension, "cardinal: the tension a (0.5: Catmull-Rom)")
      ->check(float32_number);
  basis_cmd->add_option("--tcb", basis.tcb, "kochanek-bartels: tension continuity bias")
      ->expected(3)
      ->check(float32_number);
  basis_cmd->add_option("--matrix", basis.matrix,
                        "matrix: JSON, 4 rows of 4 numbers \"[[...], [...], [...], [...]]\", rows u^3, u^2, u, 1");
  basis_cmd->add_option("--out", basis.out, "Picture: FILE.svg")->required();

  replan_args replan;
  CLI::App* replan_cmd = app.add_subcommand(
      "replan", "Change an ongoing interpolation: new points from where the motion is, keeping it C1");
  replan_cmd->add_option("--job", replan.job, "Job file with the current path, or - for standard input")->required();
  replan_cmd->add_option("--curve", replan.curve, "Which curve of the job (from 0)")
      ->check(CLI::Range(std::int64_t{0}, std::int64_t{1} << 40));
  CLI::Option* replan_at =
      replan_cmd->add_option("--at", replan.at, "Where the motion is: global parameter s = segment + u");
  CLI::Option* replan_at_length =
      replan_cmd->add_option("--at-length", replan.at_length, "Or the arc length from the curve's start");
  replan_at->excludes(replan_at_length);
  CLI::Option* replan_points =
      replan_cmd->add_option("--points", replan.points, "The new upcoming points, JSON: \"[[x, y], ...]\"");
  CLI::Option* replan_points_npy =
      replan_cmd->add_option("--points-npy", replan.points_npy, "Or a .npy of them, shape (n, components)");
  replan_points->excludes(replan_points_npy);
  replan_cmd->add_option("--duration-ratio", replan.duration_ratio,
                         "The new segments' duration over the old one's (default 1)");
  replan_cmd->add_option("--out", replan.out, "The new path: a job file with one curve")->required();
  replan_cmd->add_option("--plot", replan.plot, "Also draw old path, new path and switch point (SVG)");

  std::string length_job;
  bool length_json = false;
  CLI::App* length_cmd = app.add_subcommand("length", "Each curve's arc length with its error bound");
  length_cmd->add_option("--job", length_job, "Job file, or - for standard input")->required();
  length_cmd->add_flag("--json", length_json, "Print JSON");

  gradient_args gradient;
  CLI::App* gradient_cmd = app.add_subcommand("gradient", "Render a colour gradient to PNG");
  CLI::Option* gradient_stops = gradient_cmd->add_option(
      "--stops", gradient.stops,
      "pos:colour,... or CSS stops (\"red, #00f 30%, oklch(70% 0.1 200), white\"); colours #rrggbb, CSS colours or "
      "(r,g,b[,a])");
  CLI::Option* gradient_css = gradient_cmd->add_option(
      "--css", gradient.css,
      "Or a whole CSS gradient: linear-gradient(...), radial-gradient(...) or their repeating- forms, e.g. "
      "\"linear-gradient(to right in oklch longer hue, red, blue)\" (method linear unless --method)");
  gradient_stops->excludes(gradient_css);
  gradient_cmd->add_option("--method", gradient.method,
                           "linear, cubic, trigonometric, smoothstep, cosine, artifact-free (default), monotone, "
                           "artifact-free-direction");
  gradient_cmd->add_option("--space", gradient.space,
                           "The interpolation space, by its CSS name: oklab (default), srgb, srgb-linear (or linear), "
                           "oklch, lab, lch, hsl, hwb, display-p3, a98-rgb, prophoto-rgb, rec2020, xyz-d65 (or xyz), "
                           "xyz-d50");
  gradient_cmd->add_option("--hue", gradient.hue,
                           "Polar spaces (oklch, lch, hsl, hwb): shorter (default), longer, increasing or decreasing");
  gradient_cmd->add_option("--gamut", gradient.gamut,
                           "Colours beyond sRGB: clip (default) or css (CSS Color 4's gamut mapping)");
  gradient_cmd->add_option("--size", gradient.size, "WIDTHxHEIGHT")->required();
  gradient_cmd->add_option("--shape", gradient.shape, "linear (default) or radial");
  gradient_cmd->add_option("--from", gradient.from, "linear: x,y of position 0 (default: left edge, middle)");
  gradient_cmd->add_option("--to", gradient.to, "linear: x,y of position 1 (default: right edge, middle)");
  gradient_cmd->add_option("--center", gradient.center, "radial: x,y of position 0 (default: the image's centre)");
  gradient_cmd->add_option("--radius", gradient.radius, "radial: distance of position 1 (default: to the far corner)")
      ->check(float32_number);
  gradient_cmd->add_option("--radius-y", gradient.radius_y, "radial: an ellipse, --radius across and this down")
      ->check(float32_number);
  gradient_cmd->add_option("--spread", gradient.spread, "pad (default), repeat or reflect beyond [0, 1]");
  gradient_cmd->add_option("--bits", gradient.bits, "8 (default) or 16 bits per channel")
      ->check(CLI::IsMember({8, 16}));
  gradient_cmd->add_option("--out", gradient.out, "Picture: FILE.png")->required();
  gradient_cmd->add_option("--raw", gradient.raw, "Also the float colours before clipping: FILE.npy (H, W, 4)");

  upscale_args upscale;
  CLI::App* upscale_cmd = app.add_subcommand("upscale", "Upscale a PNG on the device");
  upscale_cmd->add_option("--in", upscale.in, "Input picture (PNG)")->required();
  CLI::Option* upscale_scale =
      upscale_cmd->add_option("--scale", upscale.scale, "Factor, e.g. 4, or one per axis: 2x3 (at least 1)")
          ->check(scale_text)
          ->type_name("F|FXxFY");
  CLI::Option* upscale_size =
      upscale_cmd->add_option("--size", upscale.size, "Or the output's size: WIDTHxHEIGHT (at least the input's)")
          ->type_name("WxH");
  upscale_scale->excludes(upscale_size);
  upscale_cmd->add_option("--method", upscale.method, "artifact-free (default), cubic, linear or nearest");
  upscale_cmd->add_option("--space", upscale.space,
                          "A rectangular space: srgb-linear (or linear, default), srgb, oklab, lab, display-p3, "
                          "a98-rgb, prophoto-rgb, rec2020, xyz-d65 (or xyz), xyz-d50");
  upscale_cmd->add_option("--gamut", upscale.gamut, "clip (default) or css");
  upscale_cmd->add_option("--bits", upscale.bits, "8 or 16 (default: the input's)")->check(CLI::IsMember({0, 8, 16}));
  upscale_cmd->add_option("--out", upscale.out, "Picture: FILE.png")->required();
  upscale_cmd->add_option("--raw", upscale.raw, "Also the float colours before clipping: FILE.npy (H, W, 4)");

  compare_args compare;
  CLI::App* compare_cmd = app.add_subcommand(
      "compare", "One labelled row per colour method for the same stops, or one panel per upscale method (PNG)");
  compare_cmd->add_option("--stops", compare.stops, "pos:colour,...");
  compare_cmd->add_option("--in", compare.in, "Or a picture to upscale with every method (PNG)");
  compare_cmd->add_option("--scale", compare.scale, "With --in: the upscale factor (default 8)")->check(float32_number);
  compare_cmd->add_option("--space", compare.space, "As gradient's and upscale's (default: oklab, linear with --in)");
  compare_cmd->add_option("--hue", compare.hue, "Polar spaces: shorter (default), longer, increasing or decreasing");
  compare_cmd->add_option("--gamut", compare.gamut, "clip (default) or css");
  compare_cmd->add_option("--width", compare.width, "Width of each row in pixels")->check(CLI::Range(16u, 8192u));
  compare_cmd->add_option("--out", compare.out, "Picture: FILE.png")->required();

  analyze_args analyze;
  CLI::App* analyze_cmd =
      app.add_subcommand("analyze", "Measure overshoot, clipping, slope jumps, flat spots, hue shift");
  analyze_cmd->add_option("--stops", analyze.stops, "A gradient's stops");
  analyze_cmd->add_option("--in", analyze.in, "Or an input picture to upscale (PNG)");
  analyze_cmd->add_option("--scale", analyze.scale, "The upscale factor (default 4)")->check(float32_number);
  analyze_cmd->add_option("--method", analyze.method, "A method, or all (default)");
  analyze_cmd->add_option("--space", analyze.space,
                          "As gradient's and upscale's (default: oklab for --stops, linear for --in, as upscale)");
  analyze_cmd->add_option("--hue", analyze.hue, "Polar spaces: shorter (default), longer, increasing or decreasing");
  analyze_cmd->add_option("--samples", analyze.samples, "Gradient samples (default 4096)")
      ->check(CLI::Range(16u, 1u << 20));
  analyze_cmd->add_flag("--json", analyze.json, "Print JSON");

  // --help: a short example under each command, and plain labels for the values (N, X, TEXT)
  // instead of CLI11's validator text ("UINT:(NONNEGATIVE) AND (UINT in [0 - 1073741824])"); the
  // limits are checked all the same, and refused in their own words.
  const std::pair<CLI::App*, const char*> examples[] = {
      {devices, "vkinterp devices --json"},
      {eval_cmd, "vkinterp eval --job examples/jobs/parameterization.json --out rows.npy --derivatives 1"},
      {demo_cmd, "vkinterp demo --segments 200000 --out demo.svg"},
      {surface_cmd, "vkinterp surface --job examples/jobs/surfaces.json --out surfaces.glb"},
      {frames_cmd, "vkinterp frames --job examples/jobs/tubes.json --out frames.npy --frame rmf"},
      {sweep_cmd, "vkinterp sweep --job examples/jobs/tubes.json --profile circle:0.15 --out tubes.glb"},
      {plot_cmd, "vkinterp plot --job examples/jobs/parameterization.json --out curves.svg"},
      {basis_cmd, "vkinterp plot-basis --type cardinal --tension 0.5 --out basis.svg"},
      {replan_cmd,
       "vkinterp replan --job examples/jobs/obstacle.json --curve 0 --at 1.3 --points \"[[4.2, 2.6], "
       "[6, 0.5], [8, 0]]\" --out new.json --plot obstacle.svg"},
      {length_cmd, "vkinterp length --job examples/jobs/parameterization.json --json"},
      {gradient_cmd,
       "vkinterp gradient --stops \"0:#1a2a6c,0.5:#fdbb2d,1:#22c1c3\" --method artifact-free --size "
       "1024x64 --out gradient.png"},
      {upscale_cmd, "vkinterp upscale --in examples/images/small.png --scale 4 --method artifact-free --out big.png"},
      {compare_cmd, "vkinterp compare --stops \"0:#1a2a6c,0.5:#fdbb2d,1:#22c1c3\" --out compare.png"},
      {analyze_cmd, "vkinterp analyze --stops \"0:#1a2a6c,0.5:#fdbb2d,1:#22c1c3\" --method all"},
  };
  for (const auto& [cmd, example] : examples) cmd->footer(fmt::format("Example:\n  {}", example));
  std::vector<CLI::App*> every = {&app};
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) every.push_back(sub);
  for (CLI::App* a : every) {
    for (CLI::Option* opt : a->get_options()) {
      if (opt->get_type_size() == 0) continue;  // a flag
      const std::string type = opt->get_type_name();
      const std::string base = type.substr(0, type.find(':'));
      const std::string label = base == "UINT" || base == "INT" ? "N" : base == "FLOAT" ? "X" : base;
      opt->option_text(opt->get_required() ? label + " REQUIRED" : label);
    }
  }

  // "vkinterp help CMD" is "vkinterp CMD --help"; "vkinterp help", "vkinterp --help".
  std::vector<std::string> rewritten;
  if (argc >= 2 && std::string_view(argv[1]) == "help") {
    rewritten.push_back(argv[0]);
    for (int i = 2; i < argc; ++i) rewritten.push_back(argv[i]);
    rewritten.push_back("--help");
  }
  std::vector<char*> rewritten_argv;
  for (std::string& a : rewritten) rewritten_argv.push_back(a.data());
  if (!rewritten.empty()) {
    argc = static_cast<int>(rewritten_argv.size());
    argv = rewritten_argv.data();
  }

  // CLI11 would only say that a subcommand is required.
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--device" || arg == "--pipeline-cache") {  // the global options that take a value
      ++i;
      continue;
    }
    if (arg.empty() || arg[0] == '-') continue;
    std::string known;
    bool found = false;
    for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
      known += (known.empty() ? "" : ", ") + sub->get_name();
      found |= sub->get_name() == arg;
    }
    if (!found) {
      fmt::print(stderr, "vkinterp: unknown command '{}' (expected one of {})\n", arg, known);
      return exit_usage;
    }
    break;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    fmt::print(stderr, "vkinterp: error: {}\nRun with --help for more information.\n", one_line(e.what()));
    return exit_usage;
  }
  // A --device that names no device at all is a usage error, as a bad --derivatives is; one that
  // names a device the machine lacks (gpu:7) is found when the context is made (status 1).
  if (app.get_option("--device")->count() > 0) {
    bool valid = !common.device.empty();
    if (valid && common.device != "cpu") {
      try {
        vkinterp::parse_device_choice(common.device, "--device");
      } catch (const vkinterp::input_error&) {
        valid = false;
      }
    }
    if (!valid) {
      fmt::print(stderr,
                 "vkinterp: error: --device '{}' is not one of auto, cpu, gpu, gpu:N\nRun with --help for more "
                 "information.\n",
                 one_line(vkinterp::detail::echo(common.device)));
      return exit_usage;
    }
  }
  if (replan_cmd->parsed() && replan_points->count() == 0 && replan_points_npy->count() == 0) {
    fmt::print(stderr,
               "vkinterp: error: --points or --points-npy is required\nRun with --help for more information.\n");
    return exit_usage;
  }
  if (gradient_cmd->parsed() && gradient_stops->count() == 0 && gradient_css->count() == 0) {
    fmt::print(stderr, "vkinterp: error: --stops or --css is required\nRun with --help for more information.\n");
    return exit_usage;
  }
  if (upscale_cmd->parsed() && upscale_scale->count() == 0 && upscale_size->count() == 0) {
    fmt::print(stderr, "vkinterp: error: --scale or --size is required\nRun with --help for more information.\n");
    return exit_usage;
  }
  if (replan_cmd->parsed() && replan_at->count() == 0 && replan_at_length->count() == 0) {
    fmt::print(stderr, "vkinterp: error: --at or --at-length is required\nRun with --help for more information.\n");
    return exit_usage;
  }
  // Standard output has no extension to tell the format by; a file's extension and --format agree.
  if (eval_cmd->parsed()) {
    std::string problem;
    if (eval.out == "-" && eval.format.empty()) problem = "--out -: give --format csv or npy for standard output";
    const std::string ext = std::filesystem::path(eval.out).extension().string();
    if (eval.out != "-" && !eval.format.empty() && (ext == ".csv" || ext == ".npy") && ext != "." + eval.format) {
      problem = fmt::format("--format {} does not match --out '{}'", eval.format, vkinterp::detail::echo(eval.out));
    }
    if (!problem.empty()) {
      fmt::print(stderr, "vkinterp: error: {}\nRun with --help for more information.\n", one_line(problem));
      return exit_usage;
    }
  }
  // An empty value ("--raw ''", "--scale ''") is a mistake, not a default: a number or an optional
  // output says so rather than reading it as 0 or as "not given" (the other text options refuse
  // an empty value in their own words).
  std::vector<const CLI::App*> apps = {&app};
  for (const CLI::App* sub : app.get_subcommands([](CLI::App* a) { return a->parsed(); })) apps.push_back(sub);
  for (const CLI::App* a : apps) {
    for (const CLI::Option* opt : a->get_options()) {
      const std::string name = opt->get_name();
      const bool optional_output = name == "--raw" || name == "--plot" || (a == demo_cmd && name == "--out");
      if (opt->get_type_size() == 0 || opt->count() == 0 || (opt->get_type_name() == "TEXT" && !optional_output)) {
        continue;
      }
      for (const std::string& value : opt->results()) {
        if (value.empty()) {
          fmt::print(stderr, "vkinterp: error: {}: the value is empty\nRun with --help for more information.\n", name);
          return exit_usage;
        }
      }
    }
  }

  install_signal_handlers();
  try {
    if (devices->parsed()) return run_devices(common, devices_json);
    if (eval_cmd->parsed()) return run_eval(common, eval);
    if (surface_cmd->parsed()) return run_surface(common, surf);
    if (frames_cmd->parsed()) return run_frames(common, frames);
    if (sweep_cmd->parsed()) return run_sweep(common, sweep);
    if (demo_cmd->parsed()) return run_demo(common, demo);
    if (plot_cmd->parsed()) return run_plot(common, plot);
    if (basis_cmd->parsed()) return run_plot_basis(common, basis);
    if (replan_cmd->parsed()) return run_replan(common, replan);
    if (length_cmd->parsed()) return run_length(common, length_job, length_json);
    if (gradient_cmd->parsed()) {
      for (const CLI::Option* o : gradient_cmd->get_options()) {
        if (o->count() > 0) gradient.given.push_back(o->get_name());
      }
      return run_gradient(common, gradient);
    }
    if (upscale_cmd->parsed()) return run_upscale(common, upscale);
    if (compare_cmd->parsed()) return run_compare(common, compare);
    if (analyze_cmd->parsed()) return run_analyze(common, analyze);
  } catch (const vkinterp::cancelled_error&) {
    fmt::print(stderr, "vkinterp: interrupted; no output written\n");
    return exit_interrupted;
  } catch (const std::exception& e) {
    fmt::print(stderr, "vkinterp: error: {}\n", one_line(vkinterp::detail::echo(e.what(), 4096)));
    return exit_error;
  }
  return exit_usage;
}
