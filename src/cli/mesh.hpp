#pragma once
// Triangle meshes the tool writes: glTF 2.0 binary, binary PLY, and a shaded view in a PNG.

#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "cli/raster.hpp"
#include "core/replace_file.hpp"

namespace vkinterp::cli {

// Vertices with unit normals, in parts (a surface, a swept curve): part p's triangles index its
// own `count` vertices from `first` on, wound counter-clockwise seen from where the normals point.
struct mesh {
  struct part {
    std::uint64_t first = 0, count = 0;
    std::vector<std::uint32_t> indices;
  };
  std::vector<glm::vec3> position, normal;
  std::vector<part> parts;
};

// glTF 2.0 binary: one mesh, one triangle primitive a part, positions and normals.
void write_glb(detail::replacement_file& file, const mesh& m);
// Throws input_error when a .glb of this many vertices and indices would pass its format's 32-bit
// lengths (4 GiB), naming the size and the way out (.ply).
void check_glb_size(std::uint64_t vertices, std::uint64_t indices);
// PLY, binary little-endian: vertices with normals, triangles.
void write_ply(detail::replacement_file& file, const mesh& m);
// The same in pieces, for vertices that stream in: the header, then every vertex (x, y, z, nx,
// ny, nz as float32), then each part's triangles (indices from `first`).
std::string ply_header(std::uint64_t vertices, std::uint64_t faces);
void write_ply_faces(detail::replacement_file& file, std::uint64_t first, const std::vector<std::uint32_t>& indices);
// A shaded view: an orthographic camera from azimuth 235 degrees and elevation 35 degrees above
// the x-y plane, triangles filled with a depth buffer, their vertex normals interpolated and lit
// from the upper left, both sides alike, one colour a part.
raster render_view(const mesh& m, std::uint32_t width, std::uint32_t height);

}  // namespace vkinterp::cli
