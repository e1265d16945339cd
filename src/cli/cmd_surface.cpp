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

// Two triangles a cell of surface i's grid, wound so that their normal is Su x Sv; its first
// vertex is `base`.
std::vector<std::uint32_t> triangles(const std::vector<surface>& surfaces, std::size_t i, std::uint64_t base) {
  std::vector<std::uint32_t> out;
  const std::uint64_t rows = surfaces[i].grid_rows(), cols = surfaces[i].grid_cols();
  out.reserve((rows - 1) * (cols - 1) * 6);
  for (std::uint64_t y = 0; y + 1 < rows; ++y) {
    for (std::uint64_t x = 0; x + 1 < cols; ++x) {
      const auto v00 = static_cast<std::uint32_t>(base + y * cols + x), v01 = v00 + 1;
      const auto v10 = static_cast<std::uint32_t>(v00 + cols), v11 = v10 + 1;
      out.insert(out.end(), {v00, v01, v11, v00, v11, v10});
    }
  }
  return out;
}

void append(std::vector<char>& bytes, const void* data, std::size_t n) {
  const auto* p = static_cast<const char*>(data);
  bytes.insert(bytes.end(), p, p + n);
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

// glTF 2.0 binary: one mesh, one triangle primitive a surface, positions and normals.
void write_glb(replacement_file& file, const std::vector<surface>& surfaces, const surface_samples& r) {
  using json = nlohmann::json;
  std::vector<char> bin;
  const std::uint64_t vertices = r.first.back();
  const std::vector<float> positions = xyz(r.position, 0, vertices, 3), normals = xyz(r.normal, 0, vertices, 3);
  append(bin, positions.data(), positions.size() * 4);
  append(bin, normals.data(), normals.size() * 4);
  const std::size_t indices_at = bin.size();
  json accessors = json::array(), primitives = json::array();
  for (std::size_t i = 0; i < surfaces.size(); ++i) {
    const std::uint64_t first = r.first[i], count = r.first[i + 1] - first;
    std::array<float, 3> lo, hi;
    lo.fill(std::numeric_limits<float>::infinity());
    hi.fill(-std::numeric_limits<float>::infinity());
    for (std::uint64_t k = first; k < first + count; ++k) {
      for (int c = 0; c < 3; ++c) {
        lo[c] = std::min(lo[c], r.position[k][c]);
        hi[c] = std::max(hi[c], r.position[k][c]);
      }
    }
    const std::vector<std::uint32_t> tri = triangles(surfaces, i, 0);  // from the primitive's accessors
    const std::size_t index_offset = bin.size() - indices_at;
    append(bin, tri.data(), tri.size() * 4);
    const auto a = accessors.size();
    accessors.push_back({{"bufferView", 0},
                         {"byteOffset", first * 12},
                         {"componentType", 5126},
                         {"count", count},
                         {"type", "VEC3"},
                         {"min", {lo[0], lo[1], lo[2]}},
                         {"max", {hi[0], hi[1], hi[2]}}});
    accessors.push_back(
        {{"bufferView", 1}, {"byteOffset", first * 12}, {"componentType", 5126}, {"count", count}, {"type", "VEC3"}});
    accessors.push_back({{"bufferView", 2},
                         {"byteOffset", index_offset},
                         {"componentType", 5125},
                         {"count", tri.size()},
                         {"type", "SCALAR"}});
    primitives.push_back({{"attributes", {{"POSITION", a}, {"NORMAL", a + 1}}}, {"indices", a + 2}, {"mode", 4}});
  }
  const json doc = {
      {"asset", {{"version", "2.0"}, {"generator", fmt::format("vkinterp {}", version_string)}}},
      {"scene", 0},
      {"scenes", {{{"nodes", {0}}}}},
      {"nodes", {{{"mesh", 0}}}},
      {"meshes", {{{"primitives", primitives}}}},
      {"buffers", {{{"byteLength", bin.size()}}}},
      {"bufferViews",
       {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", positions.size() * 4}, {"byteStride", 12}, {"target", 34962}},
        {{"buffer", 0},
         {"byteOffset", positions.size() * 4},
         {"byteLength", normals.size() * 4},
         {"byteStride", 12},
         {"target", 34962}},
        {{"buffer", 0}, {"byteOffset", indices_at}, {"byteLength", bin.size() - indices_at}, {"target", 34963}}}},
      {"accessors", accessors}};
  std::string text = doc.dump();
  text.resize((text.size() + 3) / 4 * 4, ' ');
  bin.resize((bin.size() + 3) / 4 * 4, '\0');
  const auto word = [&](std::uint32_t w) { file.write(&w, 4); };
  word(0x46546C67u);  // "glTF"
  word(2);
  word(static_cast<std::uint32_t>(12 + 8 + text.size() + 8 + bin.size()));
  word(static_cast<std::uint32_t>(text.size()));
  word(0x4E4F534Au);  // "JSON"
  file.write(text);
  word(static_cast<std::uint32_t>(bin.size()));
  word(0x004E4942u);  // "BIN\0"
  file.write(bin.data(), bin.size());
}

// PLY, binary little-endian: vertices with normals, triangles.
void write_ply(replacement_file& file, const std::vector<surface>& surfaces, const surface_samples& r) {
  std::vector<std::vector<std::uint32_t>> faces;
  std::uint64_t face_count = 0;
  for (std::size_t i = 0; i < surfaces.size(); ++i) {
    faces.push_back(triangles(surfaces, i, r.first[i]));
    face_count += faces.back().size() / 3;
  }
  const std::uint64_t vertices = r.first.back();
  file.write(
      fmt::format("ply\nformat binary_little_endian 1.0\ncomment vkinterp {}\nelement vertex {}\n"
                  "property float x\nproperty float y\nproperty float z\n"
                  "property float nx\nproperty float ny\nproperty float nz\n"
                  "element face {}\nproperty list uchar uint vertex_indices\nend_header\n",
                  version_string, vertices, face_count));
  std::vector<char> bytes;
  for (std::uint64_t k = 0; k < vertices; ++k) {
    const float v[6] = {r.position[k].x, r.position[k].y, r.position[k].z, r.normal[k].x, r.normal[k].y, r.normal[k].z};
    append(bytes, v, sizeof(v));
    if (bytes.size() >= (1u << 20)) {
      file.write(bytes.data(), bytes.size());
      bytes.clear();
    }
  }
  for (const auto& tri : faces) {
    for (std::size_t t = 0; t < tri.size(); t += 3) {
      const std::uint8_t three = 3;
      append(bytes, &three, 1);
      append(bytes, &tri[t], 12);
    }
    file.write(bytes.data(), bytes.size());
    bytes.clear();
  }
  file.write(bytes.data(), bytes.size());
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

// A shaded view of the surfaces: an orthographic camera from azimuth 235 degrees and elevation 35
// degrees above the x-y plane, triangles filled with a depth buffer, their vertex normals
// interpolated and lit from the upper left, both sides alike, one colour a surface.
raster render_view(const std::vector<surface>& surfaces, const surface_samples& r, std::uint32_t width,
                   std::uint32_t height) {
  const double az = 235.0 * 3.14159265358979 / 180, el = 35.0 * 3.14159265358979 / 180;
  const std::array<double, 3> toward = {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
  const std::array<double, 3> right = {-std::sin(az), std::cos(az), 0.0};
  const std::array<double, 3> up = {toward[1] * right[2] - toward[2] * right[1],
                                    toward[2] * right[0] - toward[0] * right[2],
                                    toward[0] * right[1] - toward[1] * right[0]};
  const auto dot = [](const std::array<double, 3>& a, const glm::vec4& b) {
    return a[0] * b.x + a[1] * b.y + a[2] * b.z;
  };
  const std::uint64_t n = r.first.back();
  std::vector<double> sx(n), sy(n), depth(n);
  double lo_x = 1e300, hi_x = -1e300, lo_y = 1e300, hi_y = -1e300;
  for (std::uint64_t k = 0; k < n; ++k) {
    sx[k] = dot(right, r.position[k]);
    sy[k] = dot(up, r.position[k]);
    depth[k] = dot(toward, r.position[k]);
    lo_x = std::min(lo_x, sx[k]);
    hi_x = std::max(hi_x, sx[k]);
    lo_y = std::min(lo_y, sy[k]);
    hi_y = std::max(hi_y, sy[k]);
  }
  const double margin = 0.06;
  const double scale = std::min(width * (1 - 2 * margin) / std::max(hi_x - lo_x, 1e-30),
                                height * (1 - 2 * margin) / std::max(hi_y - lo_y, 1e-30));
  const double cx = (lo_x + hi_x) / 2, cy = (lo_y + hi_y) / 2;
  for (std::uint64_t k = 0; k < n; ++k) {
    sx[k] = width / 2.0 + (sx[k] - cx) * scale;
    sy[k] = height / 2.0 - (sy[k] - cy) * scale;
  }
  raster image{width, height, 8, std::vector<std::uint16_t>(std::uint64_t{width} * height * 4, 255)};
  std::vector<double> z(std::uint64_t{width} * height, -1e300);
  const std::array<std::array<double, 3>, 6> palette = {{{0.30, 0.55, 0.85},
                                                         {0.90, 0.55, 0.25},
                                                         {0.35, 0.70, 0.40},
                                                         {0.80, 0.35, 0.45},
                                                         {0.60, 0.50, 0.80},
                                                         {0.75, 0.70, 0.30}}};
  // The light: from the camera's upper left.
  std::array<double, 3> light{};
  for (int c = 0; c < 3; ++c) light[c] = 0.6 * toward[c] + 0.5 * up[c] - 0.45 * right[c];
  const double light_length = std::sqrt(light[0] * light[0] + light[1] * light[1] + light[2] * light[2]);
  for (double& c : light) c /= light_length;
  for (std::size_t i = 0; i < surfaces.size(); ++i) {
    const std::vector<std::uint32_t> tri = triangles(surfaces, i, r.first[i]);
    const auto& colour = palette[i % palette.size()];
    for (std::size_t t = 0; t < tri.size(); t += 3) {
      const std::uint32_t a = tri[t], b = tri[t + 1], c = tri[t + 2];
      const double area = (sx[b] - sx[a]) * (sy[c] - sy[a]) - (sx[c] - sx[a]) * (sy[b] - sy[a]);
      if (area == 0) continue;
      const auto x0 = static_cast<std::int64_t>(std::max(0.0, std::floor(std::min({sx[a], sx[b], sx[c]}))));
      const auto x1 = static_cast<std::int64_t>(std::min(width - 1.0, std::ceil(std::max({sx[a], sx[b], sx[c]}))));
      const auto y0 = static_cast<std::int64_t>(std::max(0.0, std::floor(std::min({sy[a], sy[b], sy[c]}))));
      const auto y1 = static_cast<std::int64_t>(std::min(height - 1.0, std::ceil(std::max({sy[a], sy[b], sy[c]}))));
      for (std::int64_t y = y0; y <= y1; ++y) {
        for (std::int64_t x = x0; x <= x1; ++x) {
          const double px = static_cast<double>(x) + 0.5, py = static_cast<double>(y) + 0.5;
          const double wa = ((sx[b] - px) * (sy[c] - py) - (sx[c] - px) * (sy[b] - py)) / area;
          const double wb = ((sx[c] - px) * (sy[a] - py) - (sx[a] - px) * (sy[c] - py)) / area;
          const double wc = 1 - wa - wb;
          if (wa < 0 || wb < 0 || wc < 0) continue;
          const double d = wa * depth[a] + wb * depth[b] + wc * depth[c];
          const std::uint64_t at = static_cast<std::uint64_t>(y) * width + static_cast<std::uint64_t>(x);
          if (d <= z[at]) continue;
          z[at] = d;
          double nl = 0;
          for (int k = 0; k < 3; ++k) {
            const double nk = wa * r.normal[a][k] + wb * r.normal[b][k] + wc * r.normal[c][k];
            nl += nk * light[static_cast<std::size_t>(k)];
          }
          const double shade = 0.25 + 0.75 * std::abs(nl);  // both sides lit alike
          for (int k = 0; k < 3; ++k) {
            image.rgba[at * 4 + static_cast<std::uint64_t>(k)] = static_cast<std::uint16_t>(
                std::lround(255 * std::min(1.0, colour[static_cast<std::size_t>(k)] * shade)));
          }
        }
      }
    }
  }
  return image;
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
    write_glb(file, surfaces, r);
  } else if (format == surface_format::ply) {
    write_ply(file, surfaces, r);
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
  write_png(file, render_view(surfaces, r, 960, 720));
  file.commit();
  if (!common.quiet) {
    fmt::print(stderr, "vkinterp: {} surface{} ({} samples) on {}, shaded -> {}\n", surfaces.size(),
               surfaces.size() == 1 ? "" : "s", r.first.back(), be.description, args.out);
  }
  return exit_ok;
}

}  // namespace vkinterp::cli
