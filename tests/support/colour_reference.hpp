#pragma once
// Independent double-precision colour gradients, written from docs/COLOUR.md alone (not from
// the library's code): the sRGB transfer functions with std::pow, Ottosson's published OKLab
// matrices with std::cbrt, premultiplied alpha, every interpolation method of the table in
// "Methods" (the cosine series solved by Gaussian elimination in long double, Ogniewski's
// artifact-free scheme in the uneven-position generalisation COLOUR.md states, Steffen's slopes
// and one-sided end formula from his 1990 paper), and the pixel pipeline of a one-row linear
// gradient up to the raw, unclipped output.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <stdexcept>
#include <utility>
#include <vector>

#include "vkinterp/colour.hpp"

namespace vkinterp::test {

using dcolour = std::array<double, 4>;

// sRGB-encoded to linear light and back (COLOUR.md "Stops and spaces"), odd-extended: f(-c) = -f(c).
inline double decode_srgb(double c) {
  if (c < 0) return -decode_srgb(-c);
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}
inline double encode_srgb(double c) {
  if (c < 0) return -encode_srgb(-c);
  return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1 / 2.4) - 0.055;
}

// Ottosson, "A perceptual color space for image processing" (2020): linear sRGB to LMS (M1),
// cube roots, LMS' to Lab (M2), and his published inverses of both.
inline constexpr double oklab_m1[3][3] = {{0.4122214708, 0.5363325363, 0.0514459929},
                                          {0.2119034982, 0.6806995451, 0.1073969566},
                                          {0.0883024619, 0.2817188376, 0.6299787005}};
inline constexpr double oklab_m2[3][3] = {{0.2104542553, 0.7936177850, -0.0040720468},
                                          {1.9779984951, -2.4285922050, 0.4505937099},
                                          {0.0259040371, 0.7827717662, -0.8086757660}};
inline constexpr double oklab_m2_inverse[3][3] = {
    {1, 0.3963377774, 0.2158037573}, {1, -0.1055613458, -0.0638541728}, {1, -0.0894841775, -1.2914855480}};
inline constexpr double oklab_m1_inverse[3][3] = {{4.0767416621, -3.3077115913, 0.2309699292},
                                                  {-1.2684380046, 2.6097574011, -0.3413193965},
                                                  {-0.0041960863, -0.7034186147, 1.7076147010}};

inline std::array<double, 3> oklab_times(const double (&m)[3][3], const std::array<double, 3>& v) {
  std::array<double, 3> out{};
  for (int r = 0; r < 3; ++r) out[r] = m[r][0] * v[0] + m[r][1] * v[1] + m[r][2] * v[2];
  return out;
}

inline dcolour linear_to_oklab(const dcolour& c) {
  std::array<double, 3> lms = oklab_times(oklab_m1, {c[0], c[1], c[2]});
  for (double& v : lms) v = std::cbrt(v);
  const std::array<double, 3> lab = oklab_times(oklab_m2, lms);
  return {lab[0], lab[1], lab[2], c[3]};
}
inline dcolour oklab_to_linear(const dcolour& c) {
  std::array<double, 3> lms = oklab_times(oklab_m2_inverse, {c[0], c[1], c[2]});
  for (double& v : lms) v = v * v * v;
  const std::array<double, 3> rgb = oklab_times(oklab_m1_inverse, lms);
  return {rgb[0], rgb[1], rgb[2], c[3]};
}

// An sRGB-encoded colour into `space` and back; alpha untouched.
inline dcolour reference_from_srgb(const dcolour& srgb, colour_space space) {
  if (space == colour_space::srgb) return srgb;
  const dcolour lin{decode_srgb(srgb[0]), decode_srgb(srgb[1]), decode_srgb(srgb[2]), srgb[3]};
  return space == colour_space::linear ? lin : linear_to_oklab(lin);
}
inline dcolour reference_to_srgb(const dcolour& v, colour_space space) {
  if (space == colour_space::srgb) return v;
  const dcolour lin = space == colour_space::linear ? v : oklab_to_linear(v);
  return {encode_srgb(lin[0]), encode_srgb(lin[1]), encode_srgb(lin[2]), lin[3]};
}

inline dcolour premultiply(const dcolour& c) {
  return {c[0] * c[3], c[1] * c[3], c[2] * c[3], c[3]};
}
// Divides by alpha; 0 where alpha is 0.
inline dcolour unpremultiply(const dcolour& c) {
  if (c[3] == 0) return {0, 0, 0, 0};
  return {c[0] / c[3], c[1] / c[3], c[2] / c[3], c[3]};
}

// How far the output stage (unpremultiply, then back to sRGB-encoded) moves per unit of error
// in the interpolated, premultiplied in-space colour c: per output channel k, the sum over j of
// |d out_k / d c_j|, by central differences. Budgets scale with it, since a float error in the
// interpolation is amplified by 1/alpha and by the steep parts of the conversions.
inline dcolour output_sensitivity(const dcolour& c, colour_space space) {
  dcolour out{};
  for (int j = 0; j < 4; ++j) {
    const double step = 1e-6 * std::max(1.0, std::fabs(c[j]));
    dcolour up = c, down = c;
    up[j] += step;
    down[j] -= step;
    const dcolour a = reference_to_srgb(unpremultiply(up), space), b = reference_to_srgb(unpremultiply(down), space);
    for (int k = 0; k < 4; ++k) out[k] += std::fabs(a[k] - b[k]) / (2 * step);
  }
  return out;
}

inline double sign_of(double x) {
  return x > 0 ? 1.0 : x < 0 ? -1.0 : 0.0;
}

// The gradient through the stops, in the space, premultiplied (COLOUR.md "Methods").
class colour_reference {
 public:
  // Throws std::invalid_argument for the trigonometric method on repeated positions.
  colour_reference(const std::vector<colour_stop>& stops, colour_method method, colour_space space)
      : method_(method), space_(space) {
    for (const colour_stop& s : stops) {
      p_.push_back(double(s.position));
      const dcolour srgb{double(s.colour.r), double(s.colour.g), double(s.colour.b), double(s.colour.a)};
      c_.push_back(premultiply(reference_from_srgb(srgb, space)));
    }
    const std::size_t n = p_.size();
    if (method_ == colour_method::trigonometric) solve_cosine_series();
    // Artifact-free's limited scale A_i of each channel and central slope sigma_i at interior stops
    // (borders are handled in at()): each channel of the premultiplied colour, alpha included, its
    // own (0 where it turns or is flat on a side); artifact-free-direction: the least of the
    // channels' for all of them, channels flat on both sides abstaining. The Hermite methods'
    // tangents come from tangent().
    A_.assign(n, dcolour{});
    sigma_.assign(n, dcolour{});
    for (std::size_t i = 1; i + 1 < n; ++i) {
      if (!interior(i)) continue;
      for (int k = 0; k < 4; ++k) sigma_[i][k] = (c_[i + 1][k] - c_[i - 1][k]) / (p_[i + 1] - p_[i - 1]);
      double least = 1;
      bool voted = false;
      for (int k = 0; k < 4; ++k) {
        const double sm = chord(i - 1, k), sp = chord(i, k);
        const double ak =
            (sm > 0 && sp > 0) || (sm < 0 && sp < 0)
                ? std::min({1.0, std::fabs(sm) / std::fabs(sigma_[i][k]), std::fabs(sp) / std::fabs(sigma_[i][k])})
                : 0.0;
        A_[i][k] = ak;
        if (sm == 0 && sp == 0) continue;  // does not vote
        voted = true;
        least = std::min(least, ak);
      }
      if (method_ == colour_method::artifact_free_direction)
        A_[i] = voted ? dcolour{least, least, least, least} : dcolour{};
    }
  }

  // The colour at position t, in the space, premultiplied.
  dcolour at(double t) const {
    const std::size_t n = p_.size();
    if (t <= p_[0]) return c_[0];
    if (t >= p_[n - 1]) return c_[n - 1];
    if (method_ == colour_method::trigonometric) return cosine_series(t);
    std::size_t i = 0;  // the last stop at or before t, below n - 1
    while (i + 2 < n && p_[i + 1] <= t) ++i;
    const double h = p_[i + 1] - p_[i], u = (t - p_[i]) / h;
    dcolour out{};
    for (int k = 0; k < 4; ++k) {
      const double c0 = c_[i][k], c1 = c_[i + 1][k], D = c1 - c0;
      switch (method_) {
        case colour_method::linear:
          out[k] = c0 + D * u;
          break;
        case colour_method::smoothstep:
          out[k] = c0 + D * (3 * u * u - 2 * u * u * u);
          break;
        case colour_method::cosine:
          out[k] = c0 + D * (1 - std::cos(std::numbers::pi * u)) / 2;
          break;
        case colour_method::cubic:
        case colour_method::monotone: {
          const double m0 = tangent(i, i, k), m1 = tangent(i + 1, i, k);
          const double u2 = u * u, u3 = u2 * u;
          out[k] =
              (2 * u3 - 3 * u2 + 1) * c0 + (-2 * u3 + 3 * u2) * c1 + (u3 - 2 * u2 + u) * h * m0 + (u3 - u2) * h * m1;
          break;
        }
        case colour_method::artifact_free:
        case colour_method::artifact_free_direction: {
          // A border stop takes this interval's chord as its tangent, with A = 1.
          const bool bi = interior(i), bj = interior(i + 1);
          const double Ai = bi ? A_[i][k] : 1.0, Aj = bj ? A_[i + 1][k] : 1.0;
          const double Mi = bi ? h * Ai * sigma_[i][k] : D, Mj = bj ? h * Aj * sigma_[i + 1][k] : D;
          if (u <= 0.5) {
            out[k] = artifact_free_half(c0, D, Mi, 1 + Ai - Aj, u);
          } else {
            out[k] = artifact_free_half(c1, -D, -Mj, 1 + Aj - Ai, 1 - u);
          }
          break;
        }
        case colour_method::trigonometric:
          break;
      }
    }
    return out;
  }

  // The straight, sRGB-encoded colour at t, before clipping.
  dcolour srgb_at(double t) const { return reference_to_srgb(unpremultiply(at(t)), space_); }
  // output_sensitivity at t.
  dcolour sensitivity_at(double t) const { return output_sensitivity(at(t), space_); }

 private:
  bool interior(std::size_t i) const { return i > 0 && i + 1 < p_.size() && p_[i] > p_[i - 1] && p_[i + 1] > p_[i]; }
  double chord(std::size_t j, int k) const { return (c_[j + 1][k] - c_[j][k]) / (p_[j + 1] - p_[j]); }
  bool has_width(std::size_t j) const { return j + 1 < p_.size() && p_[j + 1] > p_[j]; }

  // f(b) = c + M b + (D - M) b^2 + (K D - M) q(b), q(b) = 3b^2 - 4b^3 (COLOUR.md, artifact-free 2).
  static double artifact_free_half(double c, double D, double M, double K, double b) {
    return c + M * b + (D - M) * b * b + (K * D - M) * (3 * b * b - 4 * b * b * b);
  }

  // The tangent at stop s (i or i + 1) for evaluating interval i, per unit of position.
  double tangent(std::size_t s, std::size_t i, int k) const {
    const double S = chord(i, k);
    if (interior(s)) {
      if (method_ == colour_method::cubic) return (c_[s + 1][k] - c_[s - 1][k]) / (p_[s + 1] - p_[s - 1]);
      // Steffen (1990), eq. 11 with the parabola slope p of eq. 7.
      const double sm = chord(s - 1, k), sp = chord(s, k);
      const double hm = p_[s] - p_[s - 1], hp = p_[s + 1] - p_[s];
      const double p = (sm * hp + sp * hm) / (hm + hp);
      return (sign_of(sm) + sign_of(sp)) * std::min({std::fabs(sm), std::fabs(sp), std::fabs(p) / 2});
    }
    // A border: the cubic takes the one-sided chord, which is this interval's.
    if (method_ == colour_method::cubic) return S;
    // Steffen's one-sided formula, with the interval next to this one on the far side of the border.
    const double h1 = p_[i + 1] - p_[i];
    std::size_t next = 0;
    bool two = false;
    if (s == i) {  // left end of interval i: the next interval is i + 1
      two = has_width(i + 1);
      next = i + 1;
    } else {  // right end: the previous interval is i - 1
      two = i > 0 && has_width(i - 1);
      next = i - 1;
    }
    if (!two) return S;
    const double S1 = S, S2 = chord(next, k), h2 = p_[next + 1] - p_[next];
    const double p = S1 * (1 + h1 / (h1 + h2)) - S2 * h1 / (h1 + h2);
    if (p * S1 <= 0) return 0;
    if (std::fabs(p) > 2 * std::fabs(S1)) return 2 * S1;
    return p;
  }

  // sum_k a_k cos(k pi p_i) = c_i: an n x n dense solve with partial pivoting, per channel.
  void solve_cosine_series() {
    const std::size_t n = p_.size();
    for (std::size_t i = 1; i < n; ++i) {
      if (p_[i] == p_[i - 1]) throw std::invalid_argument("repeated position: no cosine series");
    }
    const long double pi = 3.141592653589793238462643383279502884L;
    std::vector<std::vector<long double>> a(n, std::vector<long double>(n + 4));
    for (std::size_t i = 0; i < n; ++i) {
      for (std::size_t k = 0; k < n; ++k) a[i][k] = std::cos(static_cast<long double>(k) * pi * p_[i]);
      for (int ch = 0; ch < 4; ++ch) a[i][n + ch] = c_[i][ch];
    }
    for (std::size_t col = 0; col < n; ++col) {
      std::size_t pivot = col;
      for (std::size_t r = col + 1; r < n; ++r) {
        if (std::fabs(a[r][col]) > std::fabs(a[pivot][col])) pivot = r;
      }
      std::swap(a[col], a[pivot]);
      for (std::size_t r = 0; r < n; ++r) {
        if (r == col) continue;
        const long double f = a[r][col] / a[col][col];
        for (std::size_t q = col; q < n + 4; ++q) a[r][q] -= f * a[col][q];
      }
    }
    coefficients_.assign(n, std::array<long double, 4>{});
    for (std::size_t k = 0; k < n; ++k) {
      for (int ch = 0; ch < 4; ++ch) coefficients_[k][ch] = a[k][n + ch] / a[k][k];
    }
  }
  dcolour cosine_series(double t) const {
    const long double pi = 3.141592653589793238462643383279502884L;
    std::array<long double, 4> sum{};
    for (std::size_t k = 0; k < coefficients_.size(); ++k) {
      const long double c = std::cos(static_cast<long double>(k) * pi * t);
      for (int ch = 0; ch < 4; ++ch) sum[ch] += coefficients_[k][ch] * c;
    }
    return {static_cast<double>(sum[0]), static_cast<double>(sum[1]), static_cast<double>(sum[2]),
            static_cast<double>(sum[3])};
  }

  colour_method method_;
  colour_space space_;
  std::vector<double> p_;
  std::vector<dcolour> c_;
  std::vector<dcolour> A_;                                // artifact-free's limited scales per interior stop
  std::vector<dcolour> sigma_;                            // central slopes at interior stops
  std::vector<std::array<long double, 4>> coefficients_;  // the cosine series
};

// A one-row linear gradient from the left edge to the right edge, `width` pixels: pixel x has
// t = (x + 0.5) / width. Returns the straight sRGB-encoded colours before clipping.
inline std::vector<dcolour> reference_gradient_row(const std::vector<colour_stop>& stops, colour_method method,
                                                   colour_space space, std::uint32_t width) {
  const colour_reference ref(stops, method, space);
  std::vector<dcolour> row(width);
  for (std::uint32_t x = 0; x < width; ++x) row[x] = ref.srgb_at((x + 0.5) / width);
  return row;
}

}  // namespace vkinterp::test
