// Meshes into glTF 2.0 binary, binary PLY and a shaded PNG view (cli/mesh.hpp).
#include "cli/mesh.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "vkinterp/error.hpp"
#include "vkinterp/version.hpp"

namespace vkinterp::cli {

namespace {

void append(std::vector<char>& bytes, const void* data, std::size_t n) {
  const auto* p = static_cast<const char*>(data);
  bytes.insert(bytes.end(), p, p + n);
}

}  // namespace

void check_glb_size(std::uint64_t vertices, std::uint64_t indices) {
  // Positions and normals, indices, and room for the JSON chunk and the headers.
  const std::uint64_t bytes = vertices * 24 + indices * 4;
  if (bytes > std::numeric_limits<std::uint32_t>::max() - (std::uint64_t{1} << 24)) {
    throw input_error(
        fmt::format("the mesh's glTF binary would hold {} bytes; a .glb holds at most 4 GiB "
                    "(write .ply)",
                    bytes));
  }
}

void write_glb(detail::replacement_file& file, const mesh& m) {
  using json = nlohmann::json;
  std::uint64_t indices = 0;
  for (const mesh::part& p : m.parts) indices += p.indices.size();
  check_glb_size(m.position.size(), indices);
  std::vector<char> bin;
  append(bin, m.position.data(), m.position.size() * 12);
  append(bin, m.normal.data(), m.normal.size() * 12);
  const std::size_t indices_at = bin.size();
  json accessors = json::array(), primitives = json::array();
  for (const mesh::part& p : m.parts) {
    std::array<float, 3> lo, hi;
    lo.fill(std::numeric_limits<float>::infinity());
    hi.fill(-std::numeric_limits<float>::infinity());
    for (std::uint64_t k = p.first; k < p.first + p.count; ++k) {
      for (int c = 0; c < 3; ++c) {
        lo[static_cast<std::size_t>(c)] = std::min(lo[static_cast<std::size_t>(c)], m.position[k][c]);
        hi[static_cast<std::size_t>(c)] = std::max(hi[static_cast<std::size_t>(c)], m.position[k][c]);
      }
    }
    const std::size_t index_offset = bin.size() - indices_at;
    append(bin, p.indices.data(), p.indices.size() * 4);
    const auto a = accessors.size();
    accessors.push_back({{"bufferView", 0},
                         {"byteOffset", p.first * 12},
                         {"componentType", 5126},
                         {"count", p.count},
                         {"type", "VEC3"},
                         {"min", {lo[0], lo[1], lo[2]}},
                         {"max", {hi[0], hi[1], hi[2]}}});
    accessors.push_back({{"bufferView", 1},
                         {"byteOffset", p.first * 12},
                         {"componentType", 5126},
                         {"count", p.count},
                         {"type", "VEC3"}});
    accessors.push_back({{"bufferView", 2},
                         {"byteOffset", index_offset},
                         {"componentType", 5125},
                         {"count", p.indices.size()},
                         {"type", "SCALAR"}});
    primitives.push_back({{"attributes", {{"POSITION", a}, {"NORMAL", a + 1}}}, {"indices", a + 2}, {"mode", 4}});
  }
  const std::size_t vertex_bytes = m.position.size() * 12;
  const json doc = {
      {"asset", {{"version", "2.0"}, {"generator", fmt::format("vkinterp {}", version_string)}}},
      {"scene", 0},
      {"scenes", {{{"nodes", {0}}}}},
      {"nodes", {{{"mesh", 0}}}},
      {"meshes", {{{"primitives", primitives}}}},
      {"buffers", {{{"byteLength", bin.size()}}}},
      {"bufferViews",
       {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", vertex_bytes}, {"byteStride", 12}, {"target", 34962}},
        {{"buffer", 0},
         {"byteOffset", vertex_bytes},
         {"byteLength", vertex_bytes},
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

std::string ply_header(std::uint64_t vertices, std::uint64_t faces) {
  return fmt::format(
      "ply\nformat binary_little_endian 1.0\ncomment vkinterp {}\nelement vertex {}\n"
      "property float x\nproperty float y\nproperty float z\n"
      "property float nx\nproperty float ny\nproperty float nz\n"
      "element face {}\nproperty list uchar uint vertex_indices\nend_header\n",
      version_string, vertices, faces);
}

void write_ply_faces(detail::replacement_file& file, std::uint64_t first, const std::vector<std::uint32_t>& indices) {
  std::vector<char> bytes;
  for (std::size_t t = 0; t < indices.size(); t += 3) {
    const std::uint8_t three = 3;
    append(bytes, &three, 1);
    for (std::size_t k = 0; k < 3; ++k) {
      const auto index = static_cast<std::uint32_t>(first + indices[t + k]);
      append(bytes, &index, 4);
    }
    if (bytes.size() >= (1u << 20)) {
      file.write(bytes.data(), bytes.size());
      bytes.clear();
    }
  }
  file.write(bytes.data(), bytes.size());
}

void write_ply(detail::replacement_file& file, const mesh& m) {
  std::uint64_t face_count = 0;
  for (const mesh::part& p : m.parts) face_count += p.indices.size() / 3;
  const std::uint64_t vertices = m.position.size();
  file.write(ply_header(vertices, face_count));
  std::vector<char> bytes;
  for (std::uint64_t k = 0; k < vertices; ++k) {
    const float v[6] = {m.position[k].x, m.position[k].y, m.position[k].z, m.normal[k].x, m.normal[k].y, m.normal[k].z};
    append(bytes, v, sizeof(v));
    if (bytes.size() >= (1u << 20)) {
      file.write(bytes.data(), bytes.size());
      bytes.clear();
    }
  }
  file.write(bytes.data(), bytes.size());
  for (const mesh::part& p : m.parts) write_ply_faces(file, p.first, p.indices);
}

raster render_view(const mesh& m, std::uint32_t width, std::uint32_t height) {
  const double az = 235.0 * 3.14159265358979 / 180, el = 35.0 * 3.14159265358979 / 180;
  const std::array<double, 3> toward = {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
  const std::array<double, 3> right = {-std::sin(az), std::cos(az), 0.0};
  const std::array<double, 3> up = {toward[1] * right[2] - toward[2] * right[1],
                                    toward[2] * right[0] - toward[0] * right[2],
                                    toward[0] * right[1] - toward[1] * right[0]};
  const auto dot = [](const std::array<double, 3>& a, const glm::vec3& b) {
    return a[0] * b.x + a[1] * b.y + a[2] * b.z;
  };
  const std::uint64_t n = m.position.size();
  std::vector<double> sx(n), sy(n), depth(n);
  double lo_x = 1e300, hi_x = -1e300, lo_y = 1e300, hi_y = -1e300;
  for (std::uint64_t k = 0; k < n; ++k) {
    sx[k] = dot(right, m.position[k]);
    sy[k] = dot(up, m.position[k]);
    depth[k] = dot(toward, m.position[k]);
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
  for (std::size_t c = 0; c < 3; ++c) light[c] = 0.6 * toward[c] + 0.5 * up[c] - 0.45 * right[c];
  const double light_length = std::sqrt(light[0] * light[0] + light[1] * light[1] + light[2] * light[2]);
  for (double& c : light) c /= light_length;
  for (std::size_t i = 0; i < m.parts.size(); ++i) {
    const mesh::part& part = m.parts[i];
    const auto& colour = palette[i % palette.size()];
    for (std::size_t t = 0; t < part.indices.size(); t += 3) {
      const std::uint64_t a = part.first + part.indices[t], b = part.first + part.indices[t + 1],
                          c = part.first + part.indices[t + 2];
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
            const double nk = wa * m.normal[a][k] + wb * m.normal[b][k] + wc * m.normal[c][k];
            nl += nk * light[static_cast<std::size_t>(k)];
          }
          const double shade = 0.25 + 0.75 * std::abs(nl);  // both sides lit alike
          for (std::size_t k = 0; k < 3; ++k) {
            image.rgba[at * 4 + k] = static_cast<std::uint16_t>(std::lround(255 * std::min(1.0, colour[k] * shade)));
          }
        }
      }
    }
  }
  return image;
}

}  // namespace vkinterp::cli
