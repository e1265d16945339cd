#pragma once
// User text quoted back in a message, cut to a length a message can carry: a 100 MB type name
// must not make a 100 MB error line.

#include <cstddef>
#include <string>
#include <string_view>

#include <fmt/format.h>

namespace vkinterp::detail {

// The bytes an echo keeps before it is cut.
inline constexpr std::size_t echo_limit = 80;

// `text` as it is when it is at most `limit` bytes; otherwise its first `limit` bytes (not
// splitting a UTF-8 character), "...", and how long it was: `abc... (104857600 bytes)`.
inline std::string echo(std::string_view text, std::size_t limit = echo_limit) {
  if (text.size() <= limit) return std::string(text);
  std::size_t keep = limit;
  while (keep > 0 && (static_cast<unsigned char>(text[keep]) & 0xc0) == 0x80) --keep;  // a continuation byte
  return fmt::format("{}... ({} bytes)", text.substr(0, keep), text.size());
}

}  // namespace vkinterp::detail
