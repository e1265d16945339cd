#pragma once
// User text quoted back in a message, cut to a length a message can carry: a 100 MB type name
// must not make a 100 MB error line.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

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

// "1 point", "2 points": a count with its noun, singular for one.
inline std::string counted(std::uint64_t n, std::string_view one, std::string_view many) {
  return fmt::format("{} {}", n, n == 1 ? one : many);
}

}  // namespace vkinterp::detail

namespace vkinterp::detail {

// The candidate nearest to `word` by edit distance (insertions, deletions, substitutions and
// swaps of neighbours), when it is close enough to be what was meant: at most 2 edits, and fewer
// than half the word's length. Empty otherwise.
template <class Names>
std::string did_you_mean(std::string_view word, const Names& candidates) {
  if (word.size() > 64) return {};
  std::string best;
  std::size_t best_distance = 3;
  for (const auto& candidate : candidates) {
    const std::string_view c = candidate;
    // Optimal string alignment distance, rows of the table kept three at a time.
    std::vector<std::size_t> before(c.size() + 1), above(c.size() + 1), row(c.size() + 1);
    for (std::size_t j = 0; j <= c.size(); ++j) above[j] = j;
    for (std::size_t i = 1; i <= word.size(); ++i) {
      row[0] = i;
      for (std::size_t j = 1; j <= c.size(); ++j) {
        const std::size_t cost = word[i - 1] == c[j - 1] ? 0 : 1;
        row[j] = std::min({above[j] + 1, row[j - 1] + 1, above[j - 1] + cost});
        if (i > 1 && j > 1 && word[i - 1] == c[j - 2] && word[i - 2] == c[j - 1]) {
          row[j] = std::min(row[j], before[j - 2] + 1);
        }
      }
      before.swap(above);
      above.swap(row);
    }
    const std::size_t d = above[c.size()];
    if (d < best_distance && 2 * d < word.size()) {
      best_distance = d;
      best = std::string(c);
    }
  }
  return best;
}

}  // namespace vkinterp::detail
