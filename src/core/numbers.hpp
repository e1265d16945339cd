#pragma once
// Decimal text to float32 as the user means it: a value too small for float32 is its nearest
// float (0 or a subnormal), not an error; one too large is reported as such, not as infinity.

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>
#include <string_view>
#include <system_error>

namespace vkinterp::detail {

// ok, or ok but a number other than 0 that float32 rounds to 0 (`out` is then 0), or not a number,
// or larger than float32 holds.
enum class number_text { ok, rounds_to_zero, malformed, beyond_float };

// `text` must be a whole decimal number (std::from_chars syntax: no leading '+', no spaces).
inline number_text parse_float_text(std::string_view text, float& out) {
  double v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (text.empty() || end != text.data() + text.size()) return number_text::malformed;
  if (ec == std::errc::result_out_of_range) {
    // Beyond double one way or the other: strtod (the same syntax here) says which.
    const std::string copy(text);
    errno = 0;
    v = std::strtod(copy.c_str(), nullptr);
    if (std::fabs(v) > 1) return number_text::beyond_float;
    out = 0.0f;  // below double, so below float32
    return number_text::rounds_to_zero;
  } else if (ec != std::errc()) {
    return number_text::malformed;
  }
  if (!std::isfinite(v)) return number_text::malformed;  // "inf", "nan"
  if (std::fabs(v) > std::numeric_limits<float>::max()) return number_text::beyond_float;
  out = static_cast<float>(v);
  return v != 0.0 && out == 0.0f ? number_text::rounds_to_zero : number_text::ok;
}

}  // namespace vkinterp::detail
