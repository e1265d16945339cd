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
void check_meshable(const std::vector<surface>& surfaces, bool glb) {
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
  if (glb) {
    std::uint64_t indices = 0;
    for (const surface& s : surfaces) indices += 6 * (s.grid_rows() - 1) * (s.grid_cols() - 1);
    check_glb_size(vertices, indices);
  }
}

// Two triangles a cell of surface i's grid, wound so that their normal is Su x Sv, indexing the
// surface's own vertices.
// Rows [y0, y1) of cells.
std::vector<std::uint32_t> triangles(const std::vector<surface>& surfaces, std::size_t i, std::uint64_t y0,
                                     std::uint64_t y1) {
  std::vector<std::uint32_t> out;
  const std::uint64_t cols = surfaces[i].grid_cols();
  out.reserve((y1 - y0) * (cols - 1) * 6);
  for (std::uint64_t y = y0; y < y1; ++y) {
    for (std::uint64_t x = 0; x + 1 < cols; ++x) {
      const auto v00 = static_cast<std::uint32_t>(y * cols + x), v01 = v00 + 1;
      const auto v10 = static_cast<std::uint32_t>(v00 + cols), v11 = v10 + 1;
      out.insert(out.end(), {v00, v01, v11, v00, v11, v10});
    }
  }
  return out;
}
std::vector<std::uint32_t> triangles(const std::vector<surface>& surfaces, std::size_t i) {
  return triangles(surfaces, i, 0, surfaces[i].grid_rows() - 1);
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

// The shape of an array in .npy: (rows, cols, components) for one surface on a grid, else
// (samples, components).
std::vector<std::uint64_t> npy_shape(const std::vector<surface>& surfaces, std::uint64_t total,
                                     std::uint32_t components) {
  if (surfaces.size() == 1 && surfaces[0].at_uv.empty()) {
    return {surfaces[0].grid_rows(), surfaces[0].grid_cols(), components};
  }
  return {total, components};
}

// The rows as they stream in, into the .npy files (one a result array) or the PLY's vertices.
class file_sink final : public surface_sink {
 public:
  struct target {
    replacement_file* file;
    int column;  // 0 position, 1 su, 2 sv, 3 suu, 4 suv, 5 svv, 6 normal
    std::uint32_t components;
  };
  // ply: each row's position and normal, 6 floats.
  file_sink(std::vector<target> targets, replacement_file* ply) : targets_(std::move(targets)), ply_(ply) {}
  void consume(std::uint64_t, std::uint64_t count, const surface_columns& c) override {
    const glm::vec4* columns[] = {c.position, c.su, c.sv, c.suu, c.suv, c.svv, c.normal};
    if (ply_) {
      floats_.resize(count * 6);
      for (std::uint64_t k = 0; k < count; ++k) {
        for (int m = 0; m < 3; ++m) {
          floats_[k * 6 + static_cast<std::uint64_t>(m)] = c.position[k][m];
          floats_[k * 6 + 3 + static_cast<std::uint64_t>(m)] = c.normal[k][m];
        }
      }
      ply_->write(floats_.data(), floats_.size() * 4);
    }
    for (const target& t : targets_) {
      const glm::vec4* rows = columns[t.column];
      floats_.resize(count * t.components);
      for (std::uint64_t k = 0; k < count; ++k) {
        for (std::uint32_t m = 0; m < t.components; ++m) floats_[k * t.components + m] = rows[k][static_cast<int>(m)];
      }
      t.file->write(floats_.data(), floats_.size() * 4);
    }
  }

 private:
  std::vector<target> targets_;
  replacement_file* ply_;
  std::vector<float> floats_;
};

}  // namespace

int run_surface(const common_options& common, const surface_args& args) {
  const std::vector<surface> surfaces = read_surfaces(args.job, common);
  const surface_format format = format_of(args.out);
  surface_options options;
  options.derivatives = args.derivatives;
  options.normals = args.normals || format != surface_format::npy;
  options.cancel = &interrupted;
  if (format != surface_format::npy) {
    check_meshable(surfaces, format == surface_format::glb);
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
  // The arrays beside FILE.npy.
  std::vector<std::unique_ptr<replacement_file>> extra;
  std::vector<file_sink::target> targets;
  std::uint64_t total = 0;
  for (const surface& s : surfaces) total += s.sample_count();
  if (format == surface_format::npy) {
    targets.push_back({&file, 0, components});
    const std::tuple<const char*, int, bool> fields[] = {
        {"su", 1, args.derivatives >= 1},  {"sv", 2, args.derivatives >= 1},  {"suu", 3, args.derivatives >= 2},
        {"suv", 4, args.derivatives >= 2}, {"svv", 5, args.derivatives >= 2}, {"normal", 6, options.normals}};
    for (const auto& [suffix, column, wanted] : fields) {
      if (!wanted) continue;
      extra.push_back(std::make_unique<replacement_file>(
          std::filesystem::path(args.out).replace_extension(fmt::format(".{}.npy", suffix))));
      targets.push_back({extra.back().get(), column, column == 6 ? 3u : components});
    }
    for (const file_sink::target& t : targets) t.file->write(npy_header(npy_shape(surfaces, total, t.components)));
  }
  backend be = open_backend(common);
  const std::unique_ptr<surface_engine> engine = be.ctx ? make_gpu_surface_engine(be.ctx) : make_cpu_surface_engine();
  // .npy and .ply stream through bounded memory; a .glb's header needs every position's bounds
  // first, so its mesh is held whole.
  surface_samples r;
  surface_stats stats;
  if (format == surface_format::glb) {
    engine->evaluate(surfaces, options, r);
    stats.first = r.first;
    stats.wall_seconds = r.wall_seconds;
    stats.device_seconds = r.device_seconds;
  } else {
    if (format == surface_format::ply) {
      std::uint64_t faces = 0;
      for (const surface& s : surfaces) faces += 2 * (s.grid_rows() - 1) * (s.grid_cols() - 1);
      file.write(ply_header(total, faces));
    }
    file_sink sink(targets, format == surface_format::ply ? &file : nullptr);
    stats = engine->evaluate(surfaces, options, sink);
  }
  if (report_validation(be)) return exit_validation;
  if (format == surface_format::glb) {
    write_glb(file, mesh_of(surfaces, r));
  } else if (format == surface_format::ply) {
    // A few rows of cells at a time: the faces are never held whole either.
    for (std::size_t i = 0; i < surfaces.size(); ++i) {
      const std::uint64_t cells = surfaces[i].grid_rows() - 1;
      const std::uint64_t step = std::max<std::uint64_t>(1, (1u << 18) / surfaces[i].grid_cols());
      for (std::uint64_t y = 0; y < cells; y += step) {
        write_ply_faces(file, stats.first[i], triangles(surfaces, i, y, std::min(cells, y + step)));
      }
    }
  }
  file.finish();
  for (auto& e : extra) e->finish();
  file.commit();
  for (auto& e : extra) e->commit();
  if (!common.quiet) {
    const std::string kernels =
        stats.device_seconds >= 0 ? fmt::format(" (kernels {:.3f} s)", stats.device_seconds) : "";
    fmt::print(stderr, "vkinterp: {} samples of {} surface{} on {} in {:.3f} s{} -> {}\n", stats.first.back(),
               surfaces.size(), surfaces.size() == 1 ? "" : "s", be.description, stats.wall_seconds, kernels, args.out);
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
  check_meshable(surfaces, false);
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
