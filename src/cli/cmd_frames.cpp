// vkinterp frames: a frame per sample of a job's curves; vkinterp sweep: a profile swept along
// them with those frames, as a mesh.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <memory>
#include <numbers>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <glm/geometric.hpp>
#include <glm/vec2.hpp>

#include "cli/cli.hpp"
#include "cli/mesh.hpp"
#include "cli/raster.hpp"
#include "core/echo.hpp"
#include "core/numbers.hpp"
#include "core/replace_file.hpp"
#include "vkinterp/error.hpp"
#include "vkinterp/frames.hpp"
#include "vkinterp/npy.hpp"

namespace vkinterp::cli {

namespace {

using detail::replacement_file;

// A number as the tool reads every number (detail::parse_float_text: whole, within float32);
// nullopt otherwise.
std::optional<double> number(const std::string& text) {
  float v = 0;
  switch (detail::parse_float_text(text, v)) {
    case detail::number_text::ok:
    case detail::number_text::rounds_to_zero:  // its nearest float
      return v;
    case detail::number_text::malformed:
    case detail::number_text::beyond_float:
      break;
  }
  return std::nullopt;
}

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> out;
  std::size_t from = 0;
  while (true) {
    const std::size_t at = text.find(separator, from);
    out.push_back(text.substr(from, at == std::string::npos ? std::string::npos : at - from));
    if (at == std::string::npos) return out;
    from = at + 1;
  }
}

frame_options frame_options_of(const frame_args& a) {
  frame_options o;
  o.type = a.type == "frenet" ? frame_type::frenet : frame_type::rotation_minimizing;
  if (!a.up.empty()) {
    const std::vector<std::string> parts = split(a.up, ',');
    std::optional<double> v[3];
    for (std::size_t k = 0; k < 3 && parts.size() == 3; ++k) v[k] = number(parts[k]);
    if (parts.size() != 3 || !v[0] || !v[1] || !v[2] || (*v[0] == 0 && *v[1] == 0 && *v[2] == 0)) {
      throw input_error(
          fmt::format("--up '{}': give a direction X,Y,Z of three numbers, not all 0", detail::echo(a.up)));
    }
    o.up = glm::vec3(static_cast<float>(*v[0]), static_cast<float>(*v[1]), static_cast<float>(*v[2]));
  }
  o.twist = a.twist_degrees * std::numbers::pi / 180;
  o.close_loops = a.close_loops;
  o.cancel = &interrupted;
  return o;
}

std::string frame_summary(const frame_options& o) {
  return o.type == frame_type::frenet ? "Frenet frames" : "rotation-minimizing frames";
}

void write_npy(replacement_file& file, const std::vector<std::uint64_t>& shape, const std::vector<float>& values) {
  file.write(npy_header(shape));
  file.write(values.data(), values.size() * 4);
}

std::vector<float> flat(const std::vector<glm::vec3>& v) {
  std::vector<float> out;
  out.reserve(v.size() * 3);
  for (const glm::vec3& p : v) out.insert(out.end(), {p.x, p.y, p.z});
  return out;
}

// A closed or open polyline in the plane of a frame's normal (x) and binormal (y).
struct profile {
  std::vector<glm::dvec2> points;
  bool closed = true;
  bool smooth = true;  // one normal a point (circle, ellipse), else one a side (sharp corners)
};

profile parse_profile(const std::string& text) {
  const std::string shown = detail::echo(text);
  const std::size_t colon = text.find(':');
  const std::string kind = text.substr(0, colon), rest = colon == std::string::npos ? "" : text.substr(colon + 1);
  const auto bad = [&](const std::string& why) { return input_error(fmt::format("--profile '{}': {}", shown, why)); };
  const auto positive = [&](const std::string& part, const char* what) {
    const std::optional<double> v = number(part);
    if (!v || *v <= 0 || *v > 1e30)
      throw bad(fmt::format("the {} '{}' is not a positive number", what, detail::echo(part)));
    return *v;
  };
  profile p;
  if (kind == "circle" || kind == "ellipse") {
    const std::vector<std::string> parts = split(rest, ':');
    if (rest.empty() || parts.size() > 2) {
      throw bad(kind == "circle" ? "write circle:R or circle:R:SIDES" : "write ellipse:A,B or ellipse:A,B:SIDES");
    }
    double a = 0, b = 0;
    if (kind == "circle") {
      a = b = positive(parts[0], "radius");
    } else {
      const std::vector<std::string> ab = split(parts[0], ',');
      if (ab.size() != 2) throw bad("write ellipse:A,B (the semi-axes along the normal and the binormal)");
      a = positive(ab[0], "semi-axis");
      b = positive(ab[1], "semi-axis");
    }
    std::uint32_t sides = 32;
    if (parts.size() == 2) {
      const std::optional<double> n = number(parts[1]);
      if (!n || *n != std::floor(*n) || *n < 3 || *n > 4096) {
        throw bad(fmt::format("the side count '{}' is not a whole number from 3 to 4096", detail::echo(parts[1])));
      }
      sides = static_cast<std::uint32_t>(*n);
    }
    for (std::uint32_t i = 0; i < sides; ++i) {
      const double t = 2 * std::numbers::pi * i / sides;
      p.points.emplace_back(a * std::cos(t), b * std::sin(t));
    }
  } else if (kind == "rectangle") {
    const std::vector<std::string> wh = split(rest, ',');
    if (wh.size() != 2) throw bad("write rectangle:W,H (the sides along the normal and the binormal)");
    const double w = positive(wh[0], "width") / 2, h = positive(wh[1], "height") / 2;
    p.points = {{w, -h}, {w, h}, {-w, h}, {-w, -h}};
    p.smooth = false;
  } else if (kind == "line") {
    const double w = positive(rest, "width") / 2;
    p.points = {{-w, 0}, {w, 0}};
    p.closed = false;
    p.smooth = false;
  } else if (kind == "polygon") {
    const std::vector<std::string> corners = split(rest, ';');
    for (std::size_t i = 0; i < corners.size(); ++i) {
      const std::vector<std::string> xy = split(corners[i], ',');
      std::optional<double> x, y;
      if (xy.size() == 2) x = number(xy[0]), y = number(xy[1]);
      if (!x || !y || std::fabs(*x) > 1e30 || std::fabs(*y) > 1e30) {
        throw bad(fmt::format("corner {} '{}' is not X,Y", i, detail::echo(corners[i])));
      }
      p.points.emplace_back(*x, *y);
    }
    if (p.points.size() < 3) throw bad(fmt::format("a polygon needs 3 corners or more; it has {}", p.points.size()));
    double area = 0;
    for (std::size_t i = 0; i < p.points.size(); ++i) {
      const glm::dvec2 a = p.points[i], b = p.points[(i + 1) % p.points.size()];
      area += a.x * b.y - b.x * a.y;
    }
    if (area == 0) throw bad("the polygon encloses no area");
    // Counter-clockwise, so that the mesh's normals point out of the tube.
    if (area < 0) std::reverse(p.points.begin(), p.points.end());
    p.smooth = false;
  } else {
    throw bad(
        "the profiles are circle:R[:SIDES], ellipse:A,B[:SIDES], rectangle:W,H, line:W and "
        "polygon:X,Y;X,Y;X,Y...");
  }
  return p;
}

// Whether every corner sees the origin: a fan from it covers the profile.
bool star_shaped(const profile& p) {
  for (std::size_t i = 0; i < p.points.size(); ++i) {
    const glm::dvec2 a = p.points[i], b = p.points[(i + 1) % p.points.size()];
    if (a.x * b.y - b.x * a.y <= 0) return false;
  }
  return true;
}

// The profile swept along each curve's rows: a part a curve.
mesh sweep(const curve_frames& f, const profile& p, bool caps, const batch& b, bool glb) {
  const std::size_t m = p.points.size();
  // Columns of vertices along the curve: a point each, or, for sharp corners, a pair a side.
  std::vector<std::size_t> column_point;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> sides;
  const std::size_t side_count = p.closed ? m : m - 1;
  if (p.smooth) {
    for (std::size_t i = 0; i < m; ++i) column_point.push_back(i);
    for (std::size_t i = 0; i < side_count; ++i) {
      sides.emplace_back(static_cast<std::uint32_t>(i), static_cast<std::uint32_t>((i + 1) % m));
    }
  } else {
    for (std::size_t i = 0; i < side_count; ++i) {
      column_point.push_back(i);
      column_point.push_back((i + 1) % m);
      sides.emplace_back(static_cast<std::uint32_t>(2 * i), static_cast<std::uint32_t>(2 * i + 1));
    }
  }
  const std::size_t columns = column_point.size();
  std::uint64_t vertices = 0;
  for (std::size_t c = 0; c + 1 < f.first.size(); ++c) {
    const std::uint64_t rows = f.first[c + 1] - f.first[c];
    if (rows < 2) throw input_error(fmt::format("curve {}: a sweep needs 2 samples or more; it has {}", c, rows));
    vertices += rows * columns + (caps && !b.curves[c].closed ? 2 * (m + 1) : 0);
  }
  if (vertices > std::numeric_limits<std::uint32_t>::max()) {
    throw input_error(fmt::format("the sweep has {} vertices; a mesh's 32-bit indices reach {}", vertices,
                                  std::numeric_limits<std::uint32_t>::max()));
  }
  if (glb) {
    std::uint64_t indices = 0;
    for (std::size_t c = 0; c + 1 < f.first.size(); ++c) {
      indices += (f.first[c + 1] - f.first[c] - 1) * sides.size() * 6 + (caps && !b.curves[c].closed ? 6 * m : 0);
    }
    check_glb_size(vertices, indices);
  }
  mesh out;
  out.position.reserve(vertices);
  out.normal.reserve(vertices);
  for (std::size_t c = 0; c + 1 < f.first.size(); ++c) {
    mesh::part part;
    part.first = out.position.size();
    const std::uint64_t first = f.first[c], rows = f.first[c + 1] - first;
    for (std::uint64_t k = 0; k < rows; ++k) {
      const glm::dvec3 x(f.position[first + k]), n(f.normal[first + k]), bn(f.binormal[first + k]);
      for (const std::size_t i : column_point) {
        out.position.emplace_back(x + p.points[i].x * n + p.points[i].y * bn);
      }
    }
    std::vector<glm::dvec3> normals(rows * columns, glm::dvec3(0));
    const auto vertex = [&](std::uint64_t k, std::uint32_t column) {
      return static_cast<std::uint32_t>(k * columns + column);
    };
    const auto add = [&](std::uint32_t v0, std::uint32_t v1, std::uint32_t v2) {
      part.indices.insert(part.indices.end(), {v0, v1, v2});
      const glm::dvec3 a(out.position[part.first + v0]), e1 = glm::dvec3(out.position[part.first + v1]) - a,
                                                         e2 = glm::dvec3(out.position[part.first + v2]) - a;
      const glm::dvec3 face = glm::cross(e1, e2);  // its length is twice the area: area-weighted normals
      for (const std::uint32_t v : {v0, v1, v2}) normals[v] += face;
    };
    for (std::uint64_t k = 0; k + 1 < rows; ++k) {
      for (const auto& [ca, cb] : sides) {
        add(vertex(k, ca), vertex(k, cb), vertex(k + 1, cb));
        add(vertex(k, ca), vertex(k + 1, cb), vertex(k + 1, ca));
      }
    }
    // A closed curve's last ring lies on its first where its frames meet (close_loops, no twist
    // but whole turns): a vertex that does takes the normals of the faces on either side, so that
    // the seam does not show. Where they do not meet (a twist, Frenet frames across a jump of
    // r''), the tube has a seam there.
    if (b.curves[c].closed) {
      double scale = 0;
      for (std::uint64_t k = 0; k < rows; ++k) scale = std::max(scale, double{glm::length(f.position[first + k])});
      for (std::uint32_t column = 0; column < columns; ++column) {
        const glm::dvec3 a(out.position[part.first + vertex(0, column)]),
            z(out.position[part.first + vertex(rows - 1, column)]);
        if (glm::length(a - z) > 1e-5 * scale) continue;
        const glm::dvec3 both = normals[vertex(0, column)] + normals[vertex(rows - 1, column)];
        normals[vertex(0, column)] = normals[vertex(rows - 1, column)] = both;
      }
    }
    for (std::uint64_t v = 0; v < normals.size(); ++v) {
      const double len = glm::length(normals[v]);
      if (len > 0) {
        out.normal.emplace_back(normals[v] / len);
      } else {
        // A ring shrunk to a point: the profile's own direction.
        const std::uint64_t k = v / columns;
        const glm::dvec2 q = p.points[column_point[v % columns]];
        const glm::dvec3 dir = q.x * glm::dvec3(f.normal[first + k]) + q.y * glm::dvec3(f.binormal[first + k]);
        out.normal.emplace_back(glm::length(dir) > 0 ? glm::normalize(dir) : glm::dvec3(f.normal[first + k]));
      }
    }
    if (caps && !b.curves[c].closed) {
      // A fan from the curve's point at each end, facing away from the curve.
      for (const bool end : {false, true}) {
        const std::uint64_t k = end ? rows - 1 : 0;
        const glm::vec3 facing = end ? f.tangent[first + k] : -f.tangent[first + k];
        const auto centre = static_cast<std::uint32_t>(out.position.size() - part.first);
        out.position.push_back(f.position[first + k]);
        out.normal.push_back(facing);
        for (std::size_t i = 0; i < m; ++i) {
          const glm::dvec3 x(f.position[first + k]), n(f.normal[first + k]), bn(f.binormal[first + k]);
          out.position.emplace_back(x + p.points[i].x * n + p.points[i].y * bn);
          out.normal.push_back(facing);
        }
        for (std::size_t i = 0; i < m; ++i) {
          const auto a = static_cast<std::uint32_t>(centre + 1 + i),
                     z = static_cast<std::uint32_t>(centre + 1 + (i + 1) % m);
          if (end) {
            part.indices.insert(part.indices.end(), {centre, a, z});
          } else {
            part.indices.insert(part.indices.end(), {centre, z, a});
          }
        }
      }
    }
    part.count = out.position.size() - part.first;
    out.parts.push_back(std::move(part));
  }
  return out;
}

enum class mesh_format { glb, ply, png };

mesh_format mesh_format_of(const std::string& out) {
  const std::string ext = std::filesystem::path(out).extension().string();
  if (ext == ".glb") return mesh_format::glb;
  if (ext == ".ply") return mesh_format::ply;
  if (ext == ".png") return mesh_format::png;
  throw input_error(fmt::format("--out '{}': write FILE.glb (glTF 2.0), FILE.ply (a mesh) or FILE.png (a shaded view)",
                                detail::echo(out)));
}

}  // namespace

int run_frames(const common_options& common, const frames_args& args) {
  const std::string ext = std::filesystem::path(args.out).extension().string();
  if (ext != ".npy" && ext != ".csv") {
    throw input_error(fmt::format("--out '{}': write FILE.npy (arrays) or FILE.csv (a table)", detail::echo(args.out)));
  }
  const frame_options options = frame_options_of(args.frame);
  const validated_batch b = read_job(args.job, common);
  replacement_file file(args.out);
  std::vector<std::pair<std::unique_ptr<replacement_file>, std::string>> extra;
  if (ext == ".npy") {
    for (const char* suffix : {"position", "tangent", "curvature", "torsion"}) {
      extra.emplace_back(std::make_unique<replacement_file>(
                             std::filesystem::path(args.out).replace_extension(fmt::format(".{}.npy", suffix))),
                         suffix);
    }
  }
  backend be = open_backend(common);
  const curve_frames f = compute_frames(*be.eval, b, options);
  if (report_validation(be)) return exit_validation;
  const std::uint64_t rows = f.tangent.size();
  const std::vector<glm::vec4> q = frame_quaternions(f);
  if (ext == ".csv") {
    file.write("curve,row,x,y,z,tx,ty,tz,nx,ny,nz,bx,by,bz,qx,qy,qz,qw,curvature,torsion\n");
    std::string text;
    std::size_t curve = 0;
    for (std::uint64_t r = 0; r < rows; ++r) {
      while (r >= f.first[curve + 1]) ++curve;
      const glm::vec3 &x = f.position[r], &t = f.tangent[r], &n = f.normal[r], &bn = f.binormal[r];
      fmt::format_to(std::back_inserter(text), "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", curve,
                     r - f.first[curve], x.x, x.y, x.z, t.x, t.y, t.z, n.x, n.y, n.z, bn.x, bn.y, bn.z, q[r].x, q[r].y,
                     q[r].z, q[r].w, f.curvature[r], f.torsion[r]);
      if (text.size() > (1u << 20)) {
        file.write(text);
        text.clear();
      }
    }
    file.write(text);
  } else if (args.as == "matrix") {
    // (rows, 3, 3): element [r, i, j] is component i of column j (tangent, normal, binormal).
    std::vector<float> m;
    m.reserve(rows * 9);
    for (std::uint64_t r = 0; r < rows; ++r) {
      const glm::vec3 cols[3] = {f.tangent[r], f.normal[r], f.binormal[r]};
      for (int i = 0; i < 3; ++i) {
        for (const glm::vec3& c : cols) m.push_back(c[i]);
      }
    }
    write_npy(file, {rows, 3, 3}, m);
  } else {
    std::vector<float> v;
    v.reserve(rows * 4);
    for (const glm::vec4& e : q) v.insert(v.end(), {e.x, e.y, e.z, e.w});
    write_npy(file, {rows, 4}, v);
  }
  for (auto& [out, what] : extra) {
    if (what == "position") write_npy(*out, {rows, 3}, flat(f.position));
    if (what == "tangent") write_npy(*out, {rows, 3}, flat(f.tangent));
    if (what == "curvature") write_npy(*out, {rows}, f.curvature);
    if (what == "torsion") write_npy(*out, {rows}, f.torsion);
  }
  file.finish();
  for (auto& e : extra) e.first->finish();
  file.commit();
  for (auto& e : extra) e.first->commit();
  if (!common.quiet) {
    fmt::print(stderr, "vkinterp: {} of {} samples of {} curve{} on {} in {:.3f} s -> {}\n", frame_summary(options),
               rows, b->curves.size(), b->curves.size() == 1 ? "" : "s", be.description, f.wall_seconds, args.out);
  }
  return exit_ok;
}

int run_sweep(const common_options& common, const sweep_args& args) {
  const mesh_format format = mesh_format_of(args.out);
  const profile p = parse_profile(args.profile);
  if (args.caps && !p.closed) throw input_error("--caps: an open profile (line) encloses nothing to cap");
  if (args.caps && !star_shaped(p)) {
    throw input_error(
        fmt::format("--caps: the profile '{}' does not surround the curve's point from every corner "
                    "(a cap is a fan from it)",
                    detail::echo(args.profile)));
  }
  frame_options options = frame_options_of(args.frame);
  options.close_loops = true;  // a closed curve's tube meets itself
  const validated_batch b = read_job(args.job, common);
  replacement_file file(args.out);
  backend be = open_backend(common);
  const curve_frames f = compute_frames(*be.eval, b, options);
  if (report_validation(be)) return exit_validation;
  const mesh m = sweep(f, p, args.caps, b, format == mesh_format::glb);
  if (format == mesh_format::glb) {
    write_glb(file, m);
  } else if (format == mesh_format::ply) {
    write_ply(file, m);
  } else {
    write_png(file, render_view(m, 960, 720));
  }
  file.commit();
  if (!common.quiet) {
    std::uint64_t triangles = 0;
    for (const mesh::part& part : m.parts) triangles += part.indices.size() / 3;
    fmt::print(stderr,
               "vkinterp: '{}' swept along {} curve{} ({} samples, {}) on {}: {} vertices, {} triangles -> {}\n",
               detail::echo(args.profile), b->curves.size(), b->curves.size() == 1 ? "" : "s", f.tangent.size(),
               frame_summary(options), be.description, m.position.size(), triangles, args.out);
  }
  return exit_ok;
}

}  // namespace vkinterp::cli
