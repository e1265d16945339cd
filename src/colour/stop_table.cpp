#include "colour/stop_table.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "vkinterp/error.hpp"

namespace vkinterp::detail {

namespace {

glm::vec4 premultiplied(glm::vec4 c) {
  return {c.r * c.a, c.g * c.a, c.b * c.a, c.a};
}

// Steffen (1990) slope at a stop between chords s0 (width h0) and s1 (width h1), per channel.
glm::vec4 steffen(glm::vec4 d0, float h0, glm::vec4 d1, float h1) {
  glm::vec4 m(0.0f);
  for (int k = 0; k < 4; ++k) {
    const float s0 = d0[k] / h0, s1 = d1[k] / h1;
    const float p = (s0 * h1 + s1 * h0) / (h0 + h1);
    const float sign = (s0 > 0 ? 1.0f : s0 < 0 ? -1.0f : 0.0f) + (s1 > 0 ? 1.0f : s1 < 0 ? -1.0f : 0.0f);
    m[k] = sign * std::min({std::fabs(s0), std::fabs(s1), 0.5f * std::fabs(p)});
  }
  return m;
}

// Steffen's one-sided slope at an end stop: the chord s1 (width h1) next to it and s2 (width h2)
// beyond, or just s1 when there is no second interval.
glm::vec4 steffen_end(glm::vec4 d1, float h1, const glm::vec4* d2, float h2) {
  glm::vec4 m(0.0f);
  for (int k = 0; k < 4; ++k) {
    const float s1 = d1[k] / h1;
    if (!d2) {
      m[k] = s1;
      continue;
    }
    const float s2 = (*d2)[k] / h2;
    const float p = s1 * (1 + h1 / (h1 + h2)) - s2 * h1 / (h1 + h2);
    m[k] = p * s1 <= 0 ? 0.0f : std::fabs(p) > 2 * std::fabs(s1) ? 2 * s1 : p;
  }
  return m;
}

}  // namespace

glm::vec4 limited_scales(glm::vec4 d0, float h0, glm::vec4 d1, float h1) {
  glm::vec4 a(0.0f);
  for (int k = 0; k < 4; ++k) {
    if (!((d0[k] > 0 && d1[k] > 0) || (d0[k] < 0 && d1[k] < 0))) continue;  // turns, or flat on a side
    const float s0 = std::fabs(d0[k] / h0), s1 = std::fabs(d1[k] / h1);
    const float central = std::fabs((d0[k] + d1[k]) / (h0 + h1));
    a[k] = std::min({1.0f, s0 / central, s1 / central});
  }
  return a;
}

float limited_scale(glm::vec4 d0, float h0, glm::vec4 d1, float h1) {
  float scale = 1.0f;
  bool voted = false;
  for (int k = 0; k < 4; ++k) {
    if (d0[k] == 0.0f && d1[k] == 0.0f) continue;  // a flat channel does not vote
    voted = true;
    if (!((d0[k] > 0 && d1[k] > 0) || (d0[k] < 0 && d1[k] < 0))) return 0.0f;
    // The slopes on either side and the central slope, per unit of position.
    const float s0 = std::fabs(d0[k] / h0), s1 = std::fabs(d1[k] / h1);
    const float central = std::fabs((d0[k] + d1[k]) / (h0 + h1));
    scale = std::min({scale, s0 / central, s1 / central});
  }
  return voted ? scale : 0.0f;
}

stop_table build_stop_table(const std::vector<colour_stop>& stops, colour_method method, colour_space space) {
  validate(stops);
  const std::size_t n = stops.size();
  stop_table t;
  t.stops = static_cast<std::uint32_t>(n);
  std::vector<glm::vec4> c(n);
  std::vector<float> p(n);
  for (std::size_t i = 0; i < n; ++i) {
    c[i] = premultiplied(from_srgb(stops[i].colour, space));
    p[i] = stops[i].position;
  }
  // A stop is interior when both neighbouring intervals have a width; hard stops (equal
  // positions) and the two ends are borders.
  auto interior = [&](std::size_t i) { return i > 0 && i + 1 < n && p[i] > p[i - 1] && p[i + 1] > p[i]; };
  std::vector<glm::vec4> m(n, glm::vec4(0.0f)), scale(n, glm::vec4(0.0f));
  for (std::size_t i = 0; i < n; ++i) {
    const bool left = i > 0 && p[i] > p[i - 1], right = i + 1 < n && p[i + 1] > p[i];
    const glm::vec4 d0 = left ? c[i] - c[i - 1] : glm::vec4(0.0f), d1 = right ? c[i + 1] - c[i] : glm::vec4(0.0f);
    const float h0 = left ? p[i] - p[i - 1] : 0.0f, h1 = right ? p[i + 1] - p[i] : 0.0f;
    switch (method) {
      case colour_method::cubic:
        // Catmull-Rom on uneven positions: the central difference; one-sided at borders.
        if (interior(i)) {
          m[i] = (c[i + 1] - c[i - 1]) / (p[i + 1] - p[i - 1]);
        } else if (right) {
          m[i] = d1 / h1;
        } else if (left) {
          m[i] = d0 / h0;
        }
        break;
      case colour_method::artifact_free:
      case colour_method::artifact_free_direction:
        // At a border the tangent is the one interval's chord (A = 1): a ramp stays exact to the
        // ends, and the interval stays bounded (its tangent is its own chord slope).
        if (interior(i)) {
          scale[i] = method == colour_method::artifact_free ? limited_scales(d0, h0, d1, h1)
                                                            : glm::vec4(limited_scale(d0, h0, d1, h1));
          m[i] = scale[i] * ((c[i + 1] - c[i - 1]) / (p[i + 1] - p[i - 1]));
        } else if (right) {
          scale[i] = glm::vec4(1.0f);
          m[i] = d1 / h1;
        } else if (left) {
          scale[i] = glm::vec4(1.0f);
          m[i] = d0 / h0;
        }
        break;
      case colour_method::monotone:
        if (interior(i)) {
          m[i] = steffen(d0, h0, d1, h1);
        } else if (right) {
          const bool more = i + 2 < n && p[i + 2] > p[i + 1];
          const glm::vec4 d2 = more ? c[i + 2] - c[i + 1] : glm::vec4(0.0f);
          m[i] = steffen_end(d1, h1, more ? &d2 : nullptr, more ? p[i + 2] - p[i + 1] : 0.0f);
        } else if (left) {
          const bool more = i >= 2 && p[i - 1] > p[i - 2];
          const glm::vec4 d2 = more ? c[i - 2] - c[i - 1] : glm::vec4(0.0f);
          m[i] = -steffen_end(-d0, h0, more ? &d2 : nullptr, more ? p[i - 1] - p[i - 2] : 0.0f);
        }
        break;
      default:
        break;
    }
  }
  t.texels.reserve(stop_texels * n);
  for (std::size_t i = 0; i < n; ++i) {
    t.texels.push_back(c[i]);
    t.texels.push_back(m[i]);
    t.texels.push_back(glm::vec4(p[i], 0.0f, 0.0f, 0.0f));
    t.texels.push_back(scale[i]);
  }
  if (method == colour_method::trigonometric) {
    // f(t) = sum_k a_k cos(k pi t) through every stop: a dense solve, in double.
    if (n > max_trigonometric_stops) {
      throw input_error(
          fmt::format("{} stops: trigonometric interpolation takes at most {}", n, max_trigonometric_stops));
    }
    for (std::size_t i = 1; i < n; ++i) {
      if (p[i] == p[i - 1]) {
        throw input_error(
            fmt::format("stop {}: trigonometric interpolation needs distinct positions (a hard stop "
                        "has no smooth interpolant)",
                        i));
      }
    }
    std::vector<std::vector<double>> A(n, std::vector<double>(n + 4));
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t k = 0; k < n; ++k) A[i][k] = std::cos(static_cast<double>(k) * M_PI * p[i]);
      for (int q = 0; q < 4; ++q) A[i][n + q] = c[i][q];
    }
    for (std::size_t col = 0; col < n; ++col) {
      std::size_t pivot = col;
      for (std::size_t r = col + 1; r < n; ++r) {
        if (std::fabs(A[r][col]) > std::fabs(A[pivot][col])) pivot = r;
      }
      std::swap(A[col], A[pivot]);
      for (std::size_t r = 0; r < n; ++r) {
        if (r == col) continue;
        const double f = A[r][col] / A[col][col];
        for (std::size_t k = col; k < n + 4; ++k) A[r][k] -= f * A[col][k];
      }
    }
    t.coefficients = static_cast<std::uint32_t>(n);
    for (std::size_t k = 0; k < n; ++k) {
      glm::vec4 a;
      for (int q = 0; q < 4; ++q) a[q] = static_cast<float>(A[k][n + q] / A[k][k]);
      t.texels.push_back(a);
    }
  }
  return t;
}

}  // namespace vkinterp::detail
