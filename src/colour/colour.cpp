// Stops, names, and the CPU twin of shaders/common/colour.glsl.
#include "vkinterp/colour.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "colour/css_colour.hpp"
#include "core/echo.hpp"
#include "core/numbers.hpp"
#include "cpu/ieee_math.hpp"
#include "vkinterp/error.hpp"

namespace vkinterp {

namespace {

using detail::cpu::ieee_pow;

constexpr std::string_view method_names[colour_method_count] = {
    "linear", "cubic", "trigonometric", "smoothstep", "cosine", "artifact-free", "monotone", "artifact-free-direction"};
constexpr std::string_view space_names[] = {"srgb", "linear", "oklab"};

float srgb_decode(float c) {
  const float a = std::fabs(c);
  const float r = a <= 0.04045f ? a / 12.92f : ieee_pow((a + 0.055f) / 1.055f, 2.4f);
  return c < 0.0f ? -r : r;
}

float srgb_encode(float c) {
  const float a = std::fabs(c);
  const float r = a <= 0.0031308f ? 12.92f * a : 1.055f * ieee_pow(a, 0.416666667f) - 0.055f;
  return c < 0.0f ? -r : r;
}

float signed_cbrt(float x) {
  const float r = ieee_pow(std::fabs(x), 0.333333333f);
  return x < 0.0f ? -r : r;
}

glm::vec4 linear_to_oklab(glm::vec4 c) {
  const float l = 0.4122214708f * c.r + 0.5363325363f * c.g + 0.0514459929f * c.b;
  const float m = 0.2119034982f * c.r + 0.6806995451f * c.g + 0.1073969566f * c.b;
  const float s = 0.0883024619f * c.r + 0.2817188376f * c.g + 0.6299787005f * c.b;
  const float l_ = signed_cbrt(l), m_ = signed_cbrt(m), s_ = signed_cbrt(s);
  const float L = 0.2104542553f * l_ + 0.7936177850f * m_ - 0.0040720468f * s_;
  const float A = 1.9779984951f * l_ - 2.4285922050f * m_ + 0.4505937099f * s_;
  const float B = 0.0259040371f * l_ + 0.7827717662f * m_ - 0.8086757660f * s_;
  return {L, A, B, c.a};
}

glm::vec4 oklab_to_linear(glm::vec4 c) {
  const float l_ = c.x + 0.3963377774f * c.y + 0.2158037573f * c.z;
  const float m_ = c.x - 0.1055613458f * c.y - 0.0638541728f * c.z;
  const float s_ = c.x - 0.0894841775f * c.y - 1.2914855480f * c.z;
  const float l = l_ * l_ * l_, m = m_ * m_ * m_, s = s_ * s_ * s_;
  const float r = 4.0767416621f * l - 3.3077115913f * m + 0.2309699292f * s;
  const float g = -1.2684380046f * l + 2.6097574011f * m - 0.3413193965f * s;
  const float b = -0.0041960863f * l - 0.7034186147f * m + 1.7076147010f * s;
  return {r, g, b, c.a};
}

[[noreturn]] void fail(std::size_t stop, const std::string& what) {
  throw input_error(fmt::format("stop {}: {}", stop, what));
}

float parse_float(std::string_view text, std::size_t stop, const char* what) {
  float v = 0;
  switch (detail::parse_float_text(text, v)) {
    case detail::number_text::ok:
    case detail::number_text::rounds_to_zero:  // its nearest float
      return v;
    case detail::number_text::beyond_float:
      fail(stop, fmt::format("{} '{}' is beyond float32's range", what, detail::echo(text)));
    case detail::number_text::malformed:
      break;
  }
  fail(stop, fmt::format("{} '{}' is not a finite number", what, detail::echo(text)));
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && s.front() == ' ') s.remove_prefix(1);
  while (!s.empty() && s.back() == ' ') s.remove_suffix(1);
  return s;
}

glm::vec4 parse_colour(std::string_view text, std::size_t stop) {
  text = trim(text);
  if (!text.empty() && text.front() == '#') {
    const std::string_view hex = text.substr(1);
    // #rgb and #rgba are the CSS shorthands: each digit doubled (#f80 is #ff8800).
    const std::size_t digits = hex.size() == 3 || hex.size() == 4 ? 1 : 2;
    if (hex.size() != 3 && hex.size() != 4 && hex.size() != 6 && hex.size() != 8) {
      fail(stop, fmt::format("colour '{}' is not #rrggbb, #rrggbbaa, #rgb or #rgba", detail::echo(text)));
    }
    glm::vec4 c(0, 0, 0, 1);
    for (std::size_t i = 0; i < hex.size() / digits; ++i) {
      unsigned v = 0;
      const char* first = hex.data() + digits * i;
      const auto [end, ec] = std::from_chars(first, first + digits, v, 16);
      if (ec != std::errc() || end != first + digits)
        fail(stop, fmt::format("colour '{}' has a bad hex digit", detail::echo(text)));
      if (digits == 1) v *= 17;
      c[static_cast<int>(i)] = static_cast<float>(v) / 255.0f;
    }
    return c;
  }
  if (text.size() >= 2 && text.front() == '(' && text.back() == ')') {
    std::string_view inner = text.substr(1, text.size() - 2);
    glm::vec4 c(0, 0, 0, 1);
    int n = 0;
    while (true) {
      const std::size_t comma = inner.find(',');
      if (n == 4) fail(stop, fmt::format("colour '{}' has more than 4 channels", detail::echo(text)));
      c[n++] = parse_float(trim(inner.substr(0, comma)), stop, "channel");
      if (comma == std::string_view::npos) break;
      inner.remove_prefix(comma + 1);
    }
    if (n < 3) fail(stop, fmt::format("colour '{}' needs 3 or 4 channels", detail::echo(text)));
    // (255,0,0) is almost always meant as 0-255: in sRGB-encoded units it is a white beyond white.
    bool whole = true, above = false;
    for (int k = 0; k < 3; ++k) {
      whole &= c[k] >= 0.0f && c[k] <= 255.0f && c[k] == std::floor(c[k]);
      above |= c[k] > 1.0f;
    }
    if (whole && above) {
      fail(stop, fmt::format("colour '{}' looks like 0-255 channels, but (r,g,b) takes sRGB-encoded units in [0, 1]: "
                             "write rgb({} {} {}) or divide by 255",
                             detail::echo(text), c[0], c[1], c[2]));
    }
    if (c.a < 0.0f || c.a > 1.0f) fail(stop, fmt::format("alpha {} is outside [0, 1]", c.a));
    return c;
  }
  glm::dvec4 css;
  std::string why;
  if (!detail::parse_css_colour(text, css, why)) {
    fail(stop, fmt::format("colour '{}' is not a colour ({}); give a CSS colour (a name, #rrggbb, rgb(), hsl(), "
                           "hwb(), lab(), lch(), oklab(), oklch(), color()) or (r,g,b[,a])",
                           detail::echo(text), why));
  }
  return glm::vec4(css);
}

// A CSS stop's position: a percentage, or a fraction as in "pos:colour".
bool css_position(std::string_view text, float& out) {
  const bool percent = !text.empty() && text.back() == '%';
  if (percent) text.remove_suffix(1);
  float v = 0;
  if (text.empty() || detail::parse_float_text(text, v) != detail::number_text::ok) return false;
  out = percent ? v / 100.0f : v;
  return true;
}

// The words of a stop outside parentheses: "oklch(70% 0.1 200) 80%" is two.
std::vector<std::string_view> stop_words(std::string_view item) {
  std::vector<std::string_view> words;
  std::size_t i = 0;
  while (i < item.size()) {
    if (item[i] == ' ') {
      ++i;
      continue;
    }
    std::size_t end = i;
    int depth = 0;
    while (end < item.size() && (item[end] != ' ' || depth > 0)) {
      depth += item[end] == '(' ? 1 : item[end] == ')' ? -1 : 0;
      ++end;
    }
    words.push_back(item.substr(i, end - i));
    i = end;
  }
  return words;
}

}  // namespace

glm::vec4 from_srgb(glm::vec4 c, colour_space space) {
  if (space == colour_space::srgb) return c;
  const glm::vec4 linear(srgb_decode(c.r), srgb_decode(c.g), srgb_decode(c.b), c.a);
  return space == colour_space::linear ? linear : linear_to_oklab(linear);
}

glm::vec4 to_srgb(glm::vec4 c, colour_space space) {
  if (space == colour_space::srgb) return c;
  const glm::vec4 linear = space == colour_space::linear ? c : oklab_to_linear(c);
  return {srgb_encode(linear.r), srgb_encode(linear.g), srgb_encode(linear.b), c.a};
}

std::vector<colour_stop> parse_stops(std::string_view spec) {
  std::vector<colour_stop> stops;
  std::vector<bool> placed;  // whether the stop gave its position (CSS stops may not)
  bool css = false;          // any stop in CSS's "colour [position [position]]" form
  std::size_t at = 0;
  while (at <= spec.size()) {
    // A stop ends at the next comma outside parentheses.
    std::size_t end = at;
    int depth = 0;
    while (end < spec.size() && (spec[end] != ',' || depth > 0)) {
      depth += spec[end] == '(' ? 1 : spec[end] == ')' ? -1 : 0;
      ++end;
    }
    const std::string_view item = trim(spec.substr(at, end - at));
    const std::size_t i = stops.size();
    const std::size_t colon = item.find(':'), paren = item.find('(');
    if (colon != std::string_view::npos && (paren == std::string_view::npos || colon < paren)) {
      colour_stop s;
      s.position = parse_float(trim(item.substr(0, colon)), i, "position");
      s.colour = parse_colour(item.substr(colon + 1), i);
      stops.push_back(s);
      placed.push_back(true);
    } else {
      // CSS: a colour and up to two positions (two: the colour from the first to the second).
      css = true;
      std::vector<std::string_view> words = stop_words(item);
      if (words.empty()) fail(i, "'' is not position:colour, or a colour and up to two positions");
      std::vector<float> positions;
      while (words.size() > 1 && positions.size() < 2) {
        float p = 0;
        if (!css_position(words.back(), p)) break;
        positions.insert(positions.begin(), p);
        words.pop_back();
      }
      if (words.size() != 1) {
        fail(i, fmt::format("'{}' is not a colour and at most two positions (30%, or a fraction 0.3)",
                            detail::echo(item)));
      }
      colour_stop s;
      s.colour = parse_colour(words[0], i);
      if (positions.empty()) {
        stops.push_back(s);
        placed.push_back(false);
      }
      for (float p : positions) {
        s.position = p;
        stops.push_back(s);
        placed.push_back(true);
      }
    }
    at = end + 1;
  }
  if (css && !stops.empty()) {
    // CSS's positions (CSS Images 3, "color stop fixup"): the first at 0 and the last at 1 when
    // not given, one before a greater one raised to it, the unplaced spread evenly between.
    if (!placed.front()) stops.front().position = 0, placed.front() = true;
    if (!placed.back()) stops.back().position = 1, placed.back() = true;
    float largest = stops.front().position;
    for (std::size_t k = 0; k < stops.size(); ++k) {
      if (!placed[k]) continue;
      stops[k].position = std::max(stops[k].position, largest);
      largest = stops[k].position;
    }
    for (std::size_t k = 1; k < stops.size(); ++k) {
      if (placed[k]) continue;
      std::size_t next = k;
      while (!placed[next]) ++next;
      const float from = stops[k - 1].position, to = stops[next].position;
      for (std::size_t j = k; j < next; ++j) {
        stops[j].position = from + (to - from) * static_cast<float>(j - k + 1) / static_cast<float>(next - k + 1);
      }
      k = next;
    }
  }
  validate(stops);
  return stops;
}

void validate(const std::vector<colour_stop>& stops) {
  if (stops.size() < 2)
    throw input_error(fmt::format("{} stop{}: at least 2 are needed", stops.size(), stops.size() == 1 ? "" : "s"));
  if (stops.size() > 1024) throw input_error(fmt::format("{} stops: at most 1024 are supported", stops.size()));
  for (std::size_t i = 0; i < stops.size(); ++i) {
    const float p = stops[i].position;
    if (!(p >= 0.0f && p <= 1.0f)) fail(i, fmt::format("position {} is outside [0, 1]", p));
    if (i > 0 && p < stops[i - 1].position) {
      fail(i, fmt::format("position {} comes before the previous stop's {}", p, stops[i - 1].position));
    }
    // Closer than this, an interval's slopes overflow float: equal (a hard stop) or apart.
    constexpr float min_gap = 1.0f / (1 << 20);
    if (i > 0 && p > stops[i - 1].position && p - stops[i - 1].position < min_gap) {
      fail(i, fmt::format("position {} is within 2^-20 of the previous stop's {}: make them equal (a hard stop) or "
                          "further apart",
                          p, stops[i - 1].position));
    }
    for (int k = 0; k < 4; ++k) {
      if (!std::isfinite(stops[i].colour[k]) || std::fabs(stops[i].colour[k]) > 1e6f) {
        fail(i, fmt::format("channel {} is {}; channels are finite and within +-1e6", "rgba"[k], stops[i].colour[k]));
      }
    }
    if (stops[i].colour.a < 0.0f || stops[i].colour.a > 1.0f)
      fail(i, fmt::format("alpha {} is outside [0, 1]", stops[i].colour.a));
  }
  if (stops.front().position == stops.back().position) {
    throw input_error("the stops span no distance: the first and the last position are equal");
  }
}

std::string_view to_string(colour_space s) noexcept {
  const auto i = static_cast<std::size_t>(s);
  return i < std::size(space_names) ? space_names[i] : "unknown";
}
std::string_view to_string(colour_method m) noexcept {
  const auto i = static_cast<std::size_t>(m);
  return i < std::size(method_names) ? method_names[i] : "unknown";
}

bool parse_colour_space(std::string_view name, colour_space& out) noexcept {
  for (std::size_t i = 0; i < std::size(space_names); ++i) {
    if (space_names[i] == name) {
      out = static_cast<colour_space>(i);
      return true;
    }
  }
  return false;
}

bool parse_colour_method(std::string_view name, colour_method& out) noexcept {
  for (std::size_t i = 0; i < colour_method_count; ++i) {
    if (method_names[i] == name) {
      out = static_cast<colour_method>(i);
      return true;
    }
  }
  return false;
}

bool is_bounded(colour_method m) noexcept {
  return m != colour_method::cubic && m != colour_method::trigonometric;
}

}  // namespace vkinterp
