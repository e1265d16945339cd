#pragma once
// Colour interpolation: stops, colour spaces and the methods of the sequence in Ogniewski's
// lecture on interpolation splines, from linear to artifact-free (docs/MATH.md sections 6, 7 and
// 12; docs/COLOUR.md).

#include <cstdint>
#include <string_view>
#include <vector>

#include <glm/vec4.hpp>

namespace vkinterp {

// The space the interpolation runs in. Stops are given, and results come out, sRGB-encoded.
enum class colour_space : std::uint8_t {
  srgb,    // gamma-encoded sRGB, as stored in images
  linear,  // linear-light sRGB
  oklab,   // OKLab (Ottosson 2020), perceptually uniform
};

enum class colour_method : std::uint8_t {
  linear,                   // straight lines between stops: C0, slope jumps at every stop
  cubic,                    // Catmull-Rom through the stops: C1, overshoots
  trigonometric,            // the cosine series through every stop: smooth, rings
  smoothstep,               // 3u^2 - 2u^3 in each interval: C1, flat at every stop
  cosine,                   // (1 - cos(pi u)) / 2 in each interval: C1, flat at every stop
  artifact_free,            // Ogniewski's two-piece cubic, tangents limited per channel: C1, bounded, exact on
                            // ramps, flat only where a channel turns
  monotone,                 // Steffen per channel: C1, bounded
  artifact_free_direction,  // the same with one limit for all channels: the tangent keeps its
                            // direction, and every channel is flat where any one turns
};
inline constexpr std::size_t colour_method_count = 8;

// A stop: a position in [0, 1] and an sRGB-encoded colour with straight (not premultiplied)
// alpha. Channels may lie outside [0, 1].
struct colour_stop {
  float position = 0;
  glm::vec4 colour{0, 0, 0, 1};
};

// Parses "pos:colour,pos:colour,...": colours #rrggbb, #rrggbbaa, #rgb, #rgba, or (r,g,b) / (r,g,b,a) in
// sRGB-encoded units. Throws input_error naming the stop for a bad position or colour, fewer
// than 2 stops, or positions out of order or outside [0, 1]. Equal positions make a hard stop.
std::vector<colour_stop> parse_stops(std::string_view spec);

// Throws input_error naming the stop when `stops` are not a valid sequence (as parse_stops).
void validate(const std::vector<colour_stop>& stops);

std::string_view to_string(colour_space s) noexcept;
std::string_view to_string(colour_method m) noexcept;
bool parse_colour_space(std::string_view name, colour_space& out) noexcept;
bool parse_colour_method(std::string_view name, colour_method& out) noexcept;

// Whether the method keeps every channel within the range of the two stops around it.
bool is_bounded(colour_method m) noexcept;

// A colour from sRGB-encoded to `space` and back (alpha untouched): the CPU twin of
// shaders/common/colour.glsl.
glm::vec4 from_srgb(glm::vec4 srgb, colour_space space);
glm::vec4 to_srgb(glm::vec4 value, colour_space space);

}  // namespace vkinterp
