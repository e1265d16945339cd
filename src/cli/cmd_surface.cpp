// vkinterp surface: the surfaces of a job file into .npy arrays, or a mesh (.glb, .ply).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <memory>
#include <optional>
#include <tuple>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "cli/cli.hpp"
#include "cli/mesh.hpp"
#include "cli/raster.hpp"
#include "core/replace_file.hpp"
#include "vkinterp/error.hpp"
#include "vkinterp/job_file.hpp"
#include "vkinterp/npy.hpp"
#include "vkinterp/surface.hpp"
#include "vkinterp/version.hpp"

namespace vkinterp::cli {

namespace {

using detail::replacement_file;

enum class surface_format { npy, glb, ply };

surface_format format_of(const std::string& out) {
  const std::string ext = std::filesystem::path(out).extension().string();
  if (ext == ".npy") return surface_format::npy;
  if (ext == ".glb") return surface_format::glb;
  if (ext == ".ply") return surface_format::ply;
  throw input_error(fmt::format("--out '{}': write FILE.npy (arrays), FILE.glb (glTF 2.0) or FILE.ply (a mesh)", out));
}

// Meshes are grids of 3-component points.
void check_meshable(const std::vector<surface>& surfaces) {
  std::uint64_t vertices = 0;
  for (std::size_t i = 0; i < surfaces.size(); ++i) {
    const surface& s = surfaces[i];
    if (s.components != 3) {
      throw input_error(
          fmt::format("surface {}: a mesh needs 3 components; the surface has {} (write .npy)", i, s.components));
    }
    if (!s.at_uv.empty()) {
      throw input_error(fmt::format("surface {}: samples at at_uv pairs make no mesh (write .npy)", i));
    }
    vertices += s.sample_count();
  }
  if (vertices > std::numeric_limits<std::uint32_t>::max()) {
    throw input_error(fmt::format("the surfaces have {} samples; a mesh's 32-bit indices reach {}", vertices,
                                  std::numeric_limits<std::uint32_t>::max()));
  }
}

// Two triangles a cell of surface i's grid, wound so that their normal is Su x Sv, indexing the
// surface's own vertices.
std::vector<std::uint32_t> triangles(const std::vector<surface>& surfaces, std::size_t i) {
  std::vector<std::uint32_t> out;
  const std::uint64_t rows = surfaces[i].grid_rows(), cols = surfaces[i].grid_cols();
  out.reserve((rows - 1) * (cols - 1) * 6);
  for (std::uint64_t y = 0; y + 1 < rows; ++y) {
    for (std::uint64_t x = 0; x + 1 < cols; ++x) {
      const auto v00 = static_cast<std::uint32_t>(y * cols + x), v01 = v00 + 1;
      const auto v10 = static_cast<std::uint32_t>(v00 + cols), v11 = v10 + 1;
      out.insert(out.end(), {v00, v01, v11, v00, v11, v10});
    }
  }
  return out;
}

// The surfaces' samples as a mesh, one part a surface.
mesh mesh_of(const std::vector<surface>& surfaces, const surface_samples& r) {
  mesh m;
  const std::uint64_t vertices = r.first.back();
  m.position.reserve(vertices);
  m.normal.reserve(vertices);
  for (std::uint64_t k = 0; k < vertices; ++k) {
    m.position.emplace_back(r.position[k]);
    m.normal.emplace_back(r.normal[k]);
  }
  for (std::size_t i = 0; i < surfaces.size(); ++i) {
    m.parts.push_back({r.first[i], r.first[i + 1] - r.first[i], triangles(surfaces, i)});
  }
  return m;
}

std::vector<float> xyz(const std::vector<glm::vec4>& v, std::uint64_t first, std::uint64_t count,
                       std::uint32_t components) {
  std::vector<float> out;
  out.reserve(count * components);
  for (std::uint64_t k = first; k < first + count; ++k) {
    for (std::uint32_t c = 0; c < components; ++c) out.push_back(v[k][static_cast<int>(c)]);
  }
  return out;
}

// An array in .npy: (rows, cols, components) for one surface on a grid, else (samples, components).
void write_npy(replacement_file& file, const std::vector<surface>& surfaces, const std::vector<glm::vec4>& v,
               std::uint32_t components) {
  const std::uint64_t total = v.size();
  const std::vector<std::uint64_t> shape =
      surfaces.size() == 1 && surfaces[0].at_uv.empty()
          ? std::vector<std::uint64_t>{surfaces[0].grid_rows(), surfaces[0].grid_cols(), components}
          : std::vector<std::uint64_t>{total, components};
  file.write(npy_header(shape));
  const std::uint64_t step = 1 << 16;
  for (std::uint64_t first = 0; first < total; first += step) {
    const std::vector<float> part = xyz(v, first, std::min(step, total - first), components);
    file.write(part.data(), part.size() * 4);
  }
}

}  // namespace

int run_surface(const common_options& common, const surface_args& args) {
  const std::vector<surface> surfaces = read_surfaces(args.job, common);
  const surface_format format = format_of(args.out);
  surface_options options;
  options.derivatives = args.derivatives;
  options.normals = args.normals || format != surface_format::npy;
  options.cancel = &interrupted;
  if (format != surface_format::npy) {
    check_meshable(surfaces);
    if (args.derivatives > 0) throw input_error("--derivatives: a mesh holds positions and normals; write .npy");
  }
  std::uint32_t components = 0;
  for (const surface& s : surfaces) {
    if (components != 0 && s.components != components && format == surface_format::npy) {
      throw input_error(
          fmt::format("the surfaces have {} and {} components; one .npy array holds one count "
                      "(write them in separate jobs)",
                      components, s.components));
    }
    components = s.components;
  }
  // Every output is created before any work, so that an unwritable one fails first.
  replacement_file file(args.out);
  // The arrays beside FILE.npy, each with the result it takes once evaluated.
  surface_samples r;
  std::vector<std::pair<std::unique_ptr<replacement_file>, const std::vector<glm::vec4>*>> extra;
  if (format == surface_format::npy) {
    const std::tuple<const char*, const std::vector<glm::vec4>*, bool> fields[] = {
        {"su", &r.su, args.derivatives >= 1},   {"sv", &r.sv, args.derivatives >= 1},
        {"suu", &r.suu, args.derivatives >= 2}, {"suv", &r.suv, args.derivatives >= 2},
        {"svv", &r.svv, args.derivatives >= 2}, {"normal", &r.normal, options.normals}};
    for (const auto& [suffix, values, wanted] : fields) {
      if (!wanted) continue;
      extra.emplace_back(std::make_unique<replacement_file>(
                             std::filesystem::path(args.out).replace_extension(fmt::format(".{}.npy", suffix))),
                         values);
    }
  }
  backend be = open_backend(common);
  const std::unique_ptr<surface_engine> engine = be.ctx ? make_gpu_surface_engine(be.ctx) : make_cpu_surface_engine();
  engine->evaluate(surfaces, options, r);
  if (report_validation(be)) return exit_validation;
  if (format == surface_format::glb) {
    write_glb(file, mesh_of(surfaces, r));
  } else if (format == surface_format::ply) {
    write_ply(file, mesh_of(surfaces, r));
  } else {
    write_npy(file, surfaces, r.position, components);
    for (auto& [f, values] : extra) write_npy(*f, surfaces, *values, values == &r.normal ? 3 : components);
  }
  file.finish();
  for (auto& e : extra) e.first->finish();
  file.commit();
  for (auto& e : extra) e.first->commit();
  if (!common.quiet) {
    const std::string kernels = r.device_seconds >= 0 ? fmt::format(" (kernels {:.3f} s)", r.device_seconds) : "";
    fmt::print(stderr, "vkinterp: {} samples of {} surface{} on {} in {:.3f} s{} -> {}\n", r.first.back(),
               surfaces.size(), surfaces.size() == 1 ? "" : "s", be.description, r.wall_seconds, kernels, args.out);
  }
  return exit_ok;
}

int run_plot_surfaces(const common_options& common, const plot_args& args) {
  std::vector<surface> surfaces;
  try {
    surfaces = read_surfaces(args.job, common);
  } catch (const input_error& e) {
    if (std::string_view(e.what()).find("\"surfaces\" is missing") == std::string_view::npos) throw;
    throw input_error(
        fmt::format("--out '{}': a PNG is a shaded view of a job's surfaces, and '{}' has none "
                    "(its curves are drawn into FILE.svg)",
                    args.out, args.job));
  }
  check_meshable(surfaces);
  replacement_file file(args.out);
  backend be = open_backend(common);
  const std::unique_ptr<surface_engine> engine = be.ctx ? make_gpu_surface_engine(be.ctx) : make_cpu_surface_engine();
  surface_samples r;
  engine->evaluate(surfaces, {.derivatives = 0, .normals = true, .cancel = &interrupted}, r);
  if (report_validation(be)) return exit_validation;
  write_png(file, render_view(mesh_of(surfaces, r), 960, 720));
  file.commit();
  if (!common.quiet) {
    fmt::print(stderr, "vkinterp: {} surface{} ({} samples) on {}, shaded -> {}\n", surfaces.size(),
               surfaces.size() == 1 ? "" : "s", r.first.back(), be.description, args.out);
  }
  return exit_ok;
}

}  // namespace vkinterp::cli
