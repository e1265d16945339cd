#pragma once
// CSS Color 4 colours (the CSS Color Module Level 4 specification): named colours, hex forms,
// rgb() / rgba(), hsl() / hsla(), hwb(), lab(), lch(), oklab(), oklch() and color() in srgb,
// srgb-linear, display-p3, a98-rgb, prophoto-rgb, rec2020, xyz, xyz-d50 and xyz-d65, converted
// in double precision to sRGB-encoded channels with straight alpha, unclipped (a colour outside
// sRGB's gamut has channels outside [0, 1]; `none` components are 0). docs/COLOUR.md.

#include <string>
#include <string_view>

#include <glm/vec4.hpp>

namespace vkinterp::detail {

// The colour `text` names, or an empty string and `why` (a sentence that names the component or
// the function) when it is not a CSS colour. Names and function names are ASCII case-insensitive.
bool parse_css_colour(std::string_view text, glm::dvec4& srgb, std::string& why);

}  // namespace vkinterp::detail
