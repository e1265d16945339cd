#pragma once
// The stops of a gradient as the colour kernels read them: in the interpolation space,
// premultiplied by alpha, with each method's tangents computed once per stop (host code shared
// by both back ends; the per-pixel work is the kernels'). Layout, texels of 4 floats:
//   [4i]      the colour of stop i (premultiplied, in the space)
//   [4i + 1]  its tangent, per unit of position (cubic, monotone, the artifact-free methods)
//   [4i + 2]  (position, 0, 0, 0)
//   [4i + 3]  the artifact-free methods: the tangent scale A of each channel
//   [4n + k]  trigonometric: the k-th cosine coefficient

#include <cstdint>
#include <vector>

#include <glm/vec4.hpp>

#include "vkinterp/colour.hpp"

namespace vkinterp::detail {

struct stop_table {
  std::vector<glm::vec4> texels;
  std::uint32_t stops = 0;
  std::uint32_t coefficients = 0;
};

// Trigonometric interpolation solves a dense system: at most this many stops.
inline constexpr std::size_t max_trigonometric_stops = 64;

// Throws input_error when the method cannot use the stops (trigonometric: equal positions or
// too many stops).
stop_table build_stop_table(const std::vector<colour_stop>& stops, colour_method method, colour_space space);

inline constexpr std::uint32_t stop_texels = 4;  // texels a stop

// Ogniewski's limited tangent scale for the chords d0, d1 on intervals of width h0, h1
// (docs/MATH.md section 7, generalised to uneven spacing in docs/COLOUR.md), per channel:
// min(1, s0 / sigma, s1 / sigma) with sigma the central slope, 0 where the channel turns or is
// flat on either side.
glm::vec4 limited_scales(glm::vec4 d0, float h0, glm::vec4 d1, float h1);

// The direction-preserving variant: one scale for every channel, the least of theirs (channels
// flat on both sides abstain; 0 where any channel turns).
float limited_scale(glm::vec4 d0, float h0, glm::vec4 d1, float h1);

}  // namespace vkinterp::detail
