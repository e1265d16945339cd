#pragma once
// The subcommands of the vkinterp tool and what they share.

#include <atomic>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "vkinterp/batch.hpp"
#include "vkinterp/context.hpp"
#include "vkinterp/evaluator.hpp"
#include "vkinterp/surface.hpp"

namespace vkinterp::cli {

// Exit statuses (docs/CLI.md).
enum exit_status : int {
  exit_ok = 0,
  exit_error = 1,       // bad input, a failed Vulkan call, an unwritable output
  exit_usage = 2,       // unknown option, missing argument
  exit_validation = 3,  // --validation and the layer reported messages
  exit_interrupted = 130,
};

struct common_options {
  bool quiet = false;
  bool validation = false;
  std::string device;           // auto | cpu | gpu | gpu:N; empty = VKINTERP_DEVICE or auto
  std::string pipeline_cache;   // file of compiled pipelines kept between runs; empty = none
  bool confine_inputs = false;  // a job's .npy inputs must lie in its folder
};

// The job file at `path` ("-": standard input, its inputs relative to the current folder), as
// load_job reads it, with --confine-inputs.
validated_batch read_job(const std::string& path, const common_options& common);
// The same for the job's surfaces (load_surfaces).
std::vector<surface> read_surfaces(const std::string& path, const common_options& common);

// Set by SIGINT / SIGTERM; evaluations stop between chunks when it is.
extern std::atomic<bool> interrupted;

// An evaluator for --device: the CPU reference, or the Vulkan engine on a context.
struct backend {
  std::shared_ptr<context> ctx;  // null for the CPU reference
  std::unique_ptr<evaluator> eval;
  std::string description;
};

// "auto" falls back to the CPU reference (with a note) where there is no Vulkan device; "gpu"
// and "gpu:N" fail instead. Throws input_error for an unknown choice.
backend open_backend(const common_options& common, bool allow_cpu = true);

// Prints the validation layer's messages; true when there were any.
bool report_validation(const backend& b);

// "llvmpipe (LLVM 15.0.6, 256 bits) [cpu, llvmpipe, Mesa 22.3.6]".
std::string describe(const device_info& d);

struct eval_args {
  std::string job, out;
  std::string format;  // csv | npy; empty: from the extension of --out
  int derivatives = 0;
  bool dense = false;             // a (curves, rows, components) .npy, derivatives in FILE.d1.npy and FILE.d2.npy
  std::string dtype = "float32";  // of the dense arrays: float32 or float16
  std::uint64_t max_chunk_segments = 0;
  std::uint64_t memory_budget = 0;
};
int run_eval(const common_options& common, const eval_args& args);

struct surface_args {
  std::string job, out;  // out: FILE.npy, FILE.glb or FILE.ply
  int derivatives = 0;
  bool normals = false;
};
int run_surface(const common_options& common, const surface_args& args);

// The frame options frames and sweep share.
struct frame_args {
  std::string type = "rmf";  // rmf (rotation-minimizing) or frenet
  std::string up;            // "X,Y,Z"; empty: +z
  double twist_degrees = 0;
  bool close_loops = false;
};

struct frames_args {
  std::string job, out;           // out: FILE.npy (FILE.position.npy ... beside it) or FILE.csv
  std::string as = "quaternion";  // quaternion (rows, 4) or matrix (rows, 3, 3)
  frame_args frame;
};
int run_frames(const common_options& common, const frames_args& args);

struct sweep_args {
  std::string job, out, profile;  // out: FILE.glb, FILE.ply or FILE.png
  bool caps = false;
  frame_args frame;
};
int run_sweep(const common_options& common, const sweep_args& args);

int run_devices(const common_options& common, bool json);

struct demo_args {
  std::uint64_t segments = 2'000'000;
  std::uint32_t samples = 8;
  std::string out = "vkinterp-demo.svg";
  std::uint64_t seed = 1;
};
int run_demo(const common_options& common, const demo_args& args);

struct plot_args {
  std::string job, out;
  std::string curves;         // "0,3,5-9"; empty: all
  std::uint32_t samples = 0;  // 0: the job's own sampling
};
int run_plot(const common_options& common, const plot_args& args);
// plot --out FILE.png: a shaded view of the job's surfaces.
int run_plot_surfaces(const common_options& common, const plot_args& args);

struct basis_args {
  std::string type = "cardinal", out, matrix;
  float tension = 0.5f;
  std::vector<float> tcb = {0, 0, 0};
};
int run_plot_basis(const common_options& common, const basis_args& args);

struct replan_args {
  std::string job, points, points_npy, out, plot;
  std::size_t curve = 0;
  std::optional<double> at, at_length;  // one of them
  double duration_ratio = 1;
};
int run_replan(const common_options& common, const replan_args& args);

int run_length(const common_options& common, const std::string& job, bool json);

struct gradient_args {
  std::string stops, method = "artifact-free", space = "oklab", hue = "shorter", gamut = "clip", size, shape = "linear",
                     from, to, center, spread = "pad", out, raw, css;
  std::optional<float> radius, radius_y;
  std::vector<std::string> given;  // the options on the command line (--css takes some of their places)
  int bits = 8;
};
int run_gradient(const common_options& common, const gradient_args& args);

struct upscale_args {
  std::string in, method = "artifact-free", space = "linear", gamut = "clip", out, raw;
  std::string scale, size;  // one of them: "S" or "SXxSY", and "WxH"
  int bits = 0;
};
int run_upscale(const common_options& common, const upscale_args& args);
// One factor of --scale: a number strtof reads whole (nan and inf included, for the library to
// refuse in its words), or nothing.
std::optional<float> parse_scale_part(const std::string& text);

struct compare_args {
  std::string stops, in, space, hue = "shorter", gamut = "clip", out;  // space: oklab for stops, linear for an upscale
  std::uint32_t width = 768;
  float scale = 8;
};
int run_compare(const common_options& common, const compare_args& args);

struct analyze_args {
  std::string stops, in, method = "all", space, hue = "shorter";  // space: oklab for stops, linear for an upscale
  float scale = 4;
  std::uint32_t samples = 4096;
  bool json = false;
};
int run_analyze(const common_options& common, const analyze_args& args);

// Throws input_error naming `option` unless `path` ends in `extension` (".svg"); `what` says
// what the file holds ("the picture").
void check_extension(const char* option, const std::string& path, const char* extension, const char* what);
// Throws input_error unless `path` ends in .png.
void check_png_path(const std::string& path);
// --raw: empty, or a .npy file (so never the .png --out).
void check_raw_path(const std::string& raw);

}  // namespace vkinterp::cli
