// Surfaces: validation, and the patches of every family in bicubic Hermite form (docs/MATH.md
// section 15), shared by both back ends.
#include "vkinterp/surface.hpp"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>

#include <fmt/format.h>

#include "colour/image_jobs.hpp"
#include "surface/surface_job.hpp"
#include "vkinterp/error.hpp"

namespace vkinterp {

namespace {

constexpr std::string_view type_names[] = {"bspline", "cardinal", "bezier", "hermite", "natural"};
static_assert(std::size(type_names) == surface_type_count);

bool is_closed(const surface& s, int direction) {
  return direction == 0 ? s.closed_u : s.closed_v;
}
std::uint32_t points_along(const surface& s, int direction) {
  return direction == 0 ? s.cols : s.rows;
}
std::uint32_t patches_along(const surface& s, int direction) {
  const std::uint32_t n = points_along(s, direction);
  if (n < 2) return 0;
  if (s.type == surface_type::bezier) return (n - 1) / 3;
  return is_closed(s, direction) ? n : n - 1;
}

// The open end a direction takes, automatic resolved.
end_condition effective_end(const surface& s, int direction) {
  const end_condition e = direction == 0 ? s.end_u : s.end_v;
  if (e != end_condition::automatic) return e;
  return s.type == surface_type::natural ? end_condition::natural : end_condition::reflect;
}

const char* direction_name(int direction) {
  return direction == 0 ? "u" : "v";
}

// ---- the lines of a grid, in double precision ----

// A direction's rule: how a line of n control values becomes segments (y0, y1, m0, m1), the
// slopes per unit of the local parameter.
struct line_rule {
  surface_type type = surface_type::bspline;
  bool closed = false;
  end_condition end = end_condition::reflect;
  double tension = 0.5;
  std::vector<double> delta;  // cardinal: knot intervals, one a segment
};

// The rules below work on W lines at once: a line's value k is p[k * W + w] for line w, so that
// one pass over a grid reads and writes it in memory order.

// Solves the natural spline's slopes (uniform knots) of W lines of n values: T[k-1] + 4 T[k] +
// T[k+1] = 3 (P[k+1] - P[k-1]); open ends 2 T[0] + T[1] = 3 (P[1] - P[0]) and T[n-2] + 2 T[n-1] =
// 3 (P[n-1] - P[n-2]); closed, the indices wrap (Sherman-Morrison on the cyclic system).
void natural_slopes(const std::vector<double>& p, std::size_t n, std::size_t W, bool closed, std::vector<double>& t) {
  // Thomas algorithm on (1, b[k], 1) with right sides r (n x W), into x; the same matrix for every line.
  const auto thomas = [&](const std::vector<double>& b, std::vector<double> r, std::vector<double>& x) {
    std::vector<double> c(n);
    c[0] = 1.0 / b[0];
    for (std::size_t w = 0; w < W; ++w) r[w] /= b[0];
    for (std::size_t k = 1; k < n; ++k) {
      const double m = b[k] - c[k - 1];
      c[k] = 1.0 / m;
      for (std::size_t w = 0; w < W; ++w) r[k * W + w] = (r[k * W + w] - r[(k - 1) * W + w]) / m;
    }
    x.assign(n * W, 0.0);
    for (std::size_t w = 0; w < W; ++w) x[(n - 1) * W + w] = r[(n - 1) * W + w];
    for (std::size_t k = n - 1; k-- > 0;) {
      for (std::size_t w = 0; w < W; ++w) x[k * W + w] = r[k * W + w] - c[k] * x[(k + 1) * W + w];
    }
  };
  std::vector<double> b(n, 4.0), r(n * W);
  const auto at = [&](std::size_t k, std::size_t w) { return p[k * W + w]; };
  if (!closed) {
    b[0] = 2.0;
    b[n - 1] = 2.0;
    for (std::size_t w = 0; w < W; ++w) {
      r[w] = 3.0 * (at(1, w) - at(0, w));
      r[(n - 1) * W + w] = 3.0 * (at(n - 1, w) - at(n - 2, w));
      for (std::size_t k = 1; k + 1 < n; ++k) r[k * W + w] = 3.0 * (at(k + 1, w) - at(k - 1, w));
    }
    thomas(b, std::move(r), t);
    return;
  }
  for (std::size_t k = 0; k < n; ++k) {
    for (std::size_t w = 0; w < W; ++w) r[k * W + w] = 3.0 * (at((k + 1) % n, w) - at((k + n - 1) % n, w));
  }
  // A = T + u w^T with the corners A[0][n-1] = A[n-1][0] = 1: u = (g, 0.., 1), w = (1, 0.., 1/g).
  const double g = -4.0;
  b[0] -= g;
  b[n - 1] -= 1.0 / g;
  std::vector<double> y, z, e(n * W, 0.0);
  thomas(b, std::move(r), y);
  for (std::size_t w = 0; w < W; ++w) {
    e[w] = g;
    e[(n - 1) * W + w] = 1.0;
  }
  thomas(b, std::move(e), z);
  t.resize(n * W);
  for (std::size_t w = 0; w < W; ++w) {
    const double f = (y[w] + y[(n - 1) * W + w] / g) / (1.0 + z[w] + z[(n - 1) * W + w] / g);
    for (std::size_t k = 0; k < n; ++k) t[k * W + w] = y[k * W + w] - f * z[k * W + w];
  }
}

// Segments (y0, y1, m0, m1) of W lines of n values: out[(segment * 4 + q) * W + w].
void apply(const line_rule& rule, const std::vector<double>& p, std::size_t n, std::size_t W,
           std::vector<double>& out) {
  if (rule.type == surface_type::bezier) {
    const std::size_t segments = (n - 1) / 3;
    out.resize(4 * segments * W);
    for (std::size_t k = 0; k < segments; ++k) {
      for (std::size_t w = 0; w < W; ++w) {
        const auto at = [&](std::size_t m) { return p[m * W + w]; };
        out[(4 * k) * W + w] = at(3 * k);
        out[(4 * k + 1) * W + w] = at(3 * k + 3);
        out[(4 * k + 2) * W + w] = 3.0 * (at(3 * k + 1) - at(3 * k));
        out[(4 * k + 3) * W + w] = 3.0 * (at(3 * k + 3) - at(3 * k + 2));
      }
    }
    return;
  }
  const std::size_t segments = rule.closed ? n : n - 1;
  const bool duplicate = rule.end == end_condition::duplicate;
  // The point at index k of line w, with its ends' ghost points.
  const auto at = [&](std::ptrdiff_t k, std::size_t w) {
    const auto m = static_cast<std::ptrdiff_t>(n);
    const auto value = [&](std::size_t i) { return p[i * W + w]; };
    if (rule.closed) return value(static_cast<std::size_t>(((k % m) + m) % m));
    if (k < 0) return duplicate ? value(0) : 2.0 * value(0) - value(1);
    if (k >= m) return duplicate ? value(n - 1) : 2.0 * value(n - 1) - value(n - 2);
    return value(static_cast<std::size_t>(k));
  };
  // Node values Y and slopes T (per unit of the knots), n x W.
  std::vector<double> y, t;
  if (rule.type == surface_type::natural) {
    natural_slopes(p, n, W, rule.closed, t);
    y = p;
  } else if (rule.type == surface_type::bspline) {
    y.resize(n * W);
    t.resize(n * W);
    for (std::size_t k = 0; k < n; ++k) {
      const auto i = static_cast<std::ptrdiff_t>(k);
      for (std::size_t w = 0; w < W; ++w) {
        y[k * W + w] = (at(i - 1, w) + 4.0 * at(i, w) + at(i + 1, w)) / 6.0;
        t[k * W + w] = (at(i + 1, w) - at(i - 1, w)) / 2.0;
      }
    }
  } else {  // cardinal, on the direction's knots
    y = p;
    t.resize(n * W);
    const double two_a = 2.0 * rule.tension;
    const auto& dl = rule.delta;
    for (std::size_t k = 0; k < n; ++k) {
      const auto i = static_cast<std::ptrdiff_t>(k);
      for (std::size_t w = 0; w < W; ++w) {
        if (!rule.closed && (k == 0 || k == n - 1)) {
          const double d = k == 0 ? (at(1, w) - at(0, w)) / dl[0] : (at(i, w) - at(i - 1, w)) / dl[n - 2];
          t[k * W + w] = (duplicate ? rule.tension : two_a) * d;
          continue;
        }
        const double before = dl[k == 0 ? segments - 1 : k - 1], after = dl[k];
        t[k * W + w] = two_a * ((at(i, w) - at(i - 1, w)) / before - (at(i + 1, w) - at(i - 1, w)) / (before + after) +
                                (at(i + 1, w) - at(i, w)) / after);
      }
    }
  }
  out.resize(4 * segments * W);
  for (std::size_t k = 0; k < segments; ++k) {
    const std::size_t k1 = (k + 1) % n;
    const double h = rule.type == surface_type::cardinal ? rule.delta[k] : 1.0;
    for (std::size_t w = 0; w < W; ++w) {
      out[(4 * k) * W + w] = y[k * W + w];
      out[(4 * k + 1) * W + w] = y[k1 * W + w];
      out[(4 * k + 2) * W + w] = h * t[k * W + w];
      out[(4 * k + 3) * W + w] = h * t[k1 * W + w];
    }
  }
}

// The knot intervals of a cardinal direction: the mean over its lines of |P[k+1] - P[k]|^e.
std::vector<double> knot_intervals(const surface& s, int direction, std::uint64_t index) {
  const std::uint32_t n = points_along(s, direction), lines = direction == 0 ? s.rows : s.cols;
  const std::uint32_t segments = patches_along(s, direction);
  const double e = direction == 0 ? s.exponent_u : s.exponent_v;
  std::vector<double> delta(segments, 1.0);
  if (e == 0.0) return delta;
  const auto point = [&](std::uint32_t line, std::uint32_t k) {
    const std::uint64_t r = direction == 0 ? line : k, c = direction == 0 ? k : line;
    return s.points.data() + (r * s.cols + c) * s.components;
  };
  for (std::uint32_t k = 0; k < segments; ++k) {
    double sum = 0;
    for (std::uint32_t line = 0; line < lines; ++line) {
      const float* a = point(line, k);
      const float* b = point(line, (k + 1) % n);
      double d2 = 0;
      for (std::uint32_t m = 0; m < s.components; ++m) d2 += (double(b[m]) - a[m]) * (double(b[m]) - a[m]);
      sum += std::pow(d2, e / 2.0);
    }
    delta[k] = sum / lines;
    if (!(delta[k] > 0.0) || !std::isfinite(delta[k])) {
      throw input_error(
          fmt::format("surface {}: every {} from {} {} to {} {} is a repeated point, so the {} knots (exponent {}) "
                      "do not advance there; use exponent 0 or remove the repeated {}",
                      index, direction == 0 ? "row" : "column", direction == 0 ? "column" : "row", k,
                      direction == 0 ? "column" : "row", (k + 1) % n, direction_name(direction), e,
                      direction == 0 ? "column" : "row"));
    }
  }
  return delta;
}

line_rule rule_of(const surface& s, int direction, std::uint64_t index) {
  line_rule r;
  r.type = s.type;
  r.closed = is_closed(s, direction);
  r.end = effective_end(s, direction);
  r.tension = s.tension;
  if (s.type == surface_type::cardinal) r.delta = knot_intervals(s, direction, index);
  return r;
}

// Geometry of a linear family: the v rule on every column at once, kept; each patch row is then
// the u rule on the four lines of those results it spans (the tensor product of the two linear
// maps).
void linear_geometry(const surface& s, std::uint64_t index, detail::resolved_surface& out) {
  line_rule ru = rule_of(s, 0, index);
  const line_rule rv = rule_of(s, 1, index);
  const std::uint32_t pu = out.pu, K = s.components, cols = s.cols;
  // The v rule's results: a[((i * 4 + b) * cols + col) * K + k] for segment i along v.
  const std::vector<double> grid(s.points.begin(), s.points.end());
  auto a = std::make_shared<std::vector<double>>();
  apply(rv, grid, s.rows, std::size_t{cols} * K, *a);
  out.patch_rows = [a, ru = std::move(ru), pu, K, cols](std::uint32_t first, std::uint32_t count, glm::vec4* to) {
    const std::size_t width = std::size_t{cols} * K;
    std::vector<double> row, seg;
    for (std::uint32_t i = first; i < first + count; ++i) {
      for (int b = 0; b < 4; ++b) {
        const auto from =
            a->begin() + static_cast<std::ptrdiff_t>((std::size_t{i} * 4 + static_cast<std::size_t>(b)) * width);
        row.assign(from, from + static_cast<std::ptrdiff_t>(width));
        apply(ru, row, cols, K, seg);  // seg[(j * 4 + aa) * K + k]
        for (std::uint32_t j = 0; j < pu; ++j) {
          glm::vec4* g = to + (std::size_t{i - first} * pu + j) * detail::patch_vectors + 4 * b;
          for (int aa = 0; aa < 4; ++aa) {
            glm::vec4 v(0.0f);
            for (std::uint32_t k = 0; k < K; ++k) {
              v[static_cast<int>(k)] =
                  static_cast<float>(seg[(std::size_t{j} * 4 + static_cast<std::size_t>(aa)) * K + k]);
            }
            g[aa] = v;
          }
        }
      }
    }
  };
}

// Geometry of a hermite surface: the corners' points, partials and twists as given.
void hermite_geometry(const surface& s, detail::resolved_surface& out) {
  const std::uint32_t pu = out.pu;
  out.patch_rows = [&s, pu](std::uint32_t first, std::uint32_t count, glm::vec4* to) {
    const std::uint32_t K = s.components;
    const auto value = [&](const std::vector<float>& field, std::uint32_t r, std::uint32_t c, std::uint32_t k) {
      return field.empty() ? 0.0f : field[((std::size_t{r % s.rows}) * s.cols + c % s.cols) * K + k];
    };
    for (std::uint32_t i = first; i < first + count; ++i) {
      for (std::uint32_t j = 0; j < pu; ++j) {
        glm::vec4* g = to + (std::size_t{i - first} * pu + j) * detail::patch_vectors;
        for (int b = 0; b < 4; ++b) {
          const std::uint32_t r = i + static_cast<std::uint32_t>(b % 2);  // b: v0, v1, dv0, dv1
          for (int a = 0; a < 4; ++a) {
            const std::uint32_t c = j + static_cast<std::uint32_t>(a % 2);  // a: u0, u1, du0, du1
            const std::vector<float>& field = b < 2 ? (a < 2 ? s.points : s.du) : (a < 2 ? s.dv : s.duv);
            glm::vec4 v(0.0f);
            for (std::uint32_t k = 0; k < K; ++k) v[static_cast<int>(k)] = value(field, r, c, k);
            g[4 * b + a] = v;
          }
        }
      }
    }
  };
}

std::string at_point(std::uint64_t index, const surface& s, std::uint64_t flat) {
  const std::uint64_t p = flat / s.components;
  return fmt::format("surface {}: point (row {}, column {})", index, p / s.cols, p % s.cols);
}

void check_field(const surface& s, std::uint64_t index, const std::vector<float>& field, const char* name, bool needed,
                 bool may_be_empty) {
  const std::uint64_t expected = std::uint64_t{s.rows} * s.cols * s.components;
  if (!needed) {
    if (!field.empty()) throw input_error(fmt::format("surface {}: {} applies to hermite surfaces", index, name));
    return;
  }
  if (field.empty() && may_be_empty) return;
  if (field.size() != expected) {
    throw input_error(fmt::format("surface {}: {} holds {} floats; {} rows x {} columns x {} components need {}", index,
                                  name, field.size(), s.rows, s.cols, s.components, expected));
  }
  for (std::uint64_t i = 0; i < field.size(); ++i) {
    if (!std::isfinite(field[i])) {
      throw input_error(
          fmt::format("{}: its {} component {} is not finite", at_point(index, s, i), name, i % s.components));
    }
  }
}

}  // namespace

std::uint32_t surface::patches_u() const noexcept {
  return patches_along(*this, 0);
}
std::uint32_t surface::patches_v() const noexcept {
  return patches_along(*this, 1);
}
std::uint64_t surface::grid_rows() const noexcept {
  if (!at_uv.empty()) return at_uv.size() / 2;
  return std::uint64_t{patches_v()} * samples_v + 1;
}
std::uint64_t surface::grid_cols() const noexcept {
  if (!at_uv.empty()) return 1;
  return std::uint64_t{patches_u()} * samples_u + 1;
}

std::string_view to_string(surface_type t) noexcept {
  const auto i = static_cast<std::size_t>(t);
  return i < surface_type_count ? type_names[i] : "unknown";
}

bool parse_surface_type(std::string_view name, surface_type& out) noexcept {
  for (std::size_t i = 0; i < surface_type_count; ++i) {
    if (type_names[i] == name) {
      out = static_cast<surface_type>(i);
      return true;
    }
  }
  return false;
}

void validate(const surface& s, std::uint64_t index) {
  if (static_cast<std::size_t>(s.type) >= surface_type_count) {
    throw input_error(fmt::format("surface {}: unknown type", index));
  }
  if (s.components < 1 || s.components > 4) {
    throw input_error(fmt::format("surface {}: components {} is not 1 to 4", index, s.components));
  }
  const bool bezier = s.type == surface_type::bezier;
  for (int d = 0; d < 2; ++d) {
    const std::uint32_t n = points_along(s, d);
    const char* side = d == 0 ? "columns" : "rows";
    if (n > max_surface_side) {
      throw input_error(fmt::format("surface {}: {} {} are more than {}", index, n, side, max_surface_side));
    }
    if (bezier && is_closed(s, d)) {
      throw input_error(
          fmt::format("surface {}: a bezier surface cannot be closed (closed_{})", index, direction_name(d)));
    }
    const std::uint32_t least = bezier ? 4 : is_closed(s, d) ? 3 : 2;
    if (n < least || (bezier && (n - 1) % 3 != 0)) {
      throw input_error(fmt::format("surface {}: {} {}: {} {} surface needs {}", index, n, side,
                                    is_closed(s, d) ? "a closed" : "an open", to_string(s.type),
                                    bezier ? "3m + 1 of them (4, 7, 10, ...): 4 x 4 nets sharing their edges"
                                           : fmt::format("at least {}", least)));
    }
    const end_condition e = d == 0 ? s.end_u : s.end_v;
    if (e != end_condition::automatic) {
      const bool allowed =
          !is_closed(s, d) && (((s.type == surface_type::bspline || s.type == surface_type::cardinal) &&
                                (e == end_condition::reflect || e == end_condition::duplicate)) ||
                               (s.type == surface_type::natural && e == end_condition::natural));
      if (!allowed) {
        throw input_error(fmt::format(
            "surface {}: end_{} '{}' does not apply to {} {} direction (bspline and cardinal take reflect or "
            "duplicate, natural takes natural, on an open direction)",
            index, direction_name(d), to_string(e), is_closed(s, d) ? "a closed" : "an open", to_string(s.type)));
      }
    }
    const float exponent = d == 0 ? s.exponent_u : s.exponent_v;
    if (!(exponent >= 0.0f && exponent <= 1.0f)) {
      throw input_error(fmt::format("surface {}: exponent_{} {} is not in [0, 1]", index, direction_name(d), exponent));
    }
    if (exponent != 0.0f && s.type != surface_type::cardinal) {
      throw input_error(fmt::format("surface {}: exponent_{} applies to cardinal surfaces", index, direction_name(d)));
    }
    const std::uint32_t samples = d == 0 ? s.samples_u : s.samples_v;
    if (samples < 1 || samples > max_surface_samples) {
      throw input_error(fmt::format("surface {}: samples_{} {} is not 1 to {}", index, direction_name(d), samples,
                                    max_surface_samples));
    }
  }
  if (!std::isfinite(s.tension))
    throw input_error(fmt::format("surface {}: tension {} is not finite", index, s.tension));
  if (s.tension != 0.5f && s.type != surface_type::cardinal) {
    throw input_error(fmt::format("surface {}: tension applies to cardinal surfaces", index));
  }
  check_field(s, index, s.points, "points", true, false);
  const bool hermite = s.type == surface_type::hermite;
  check_field(s, index, s.du, "du", hermite, false);
  check_field(s, index, s.dv, "dv", hermite, false);
  check_field(s, index, s.duv, "duv", hermite, true);
  if (s.at_uv.size() % 2 != 0) {
    throw input_error(fmt::format("surface {}: at_uv holds {} values, not (u, v) pairs", index, s.at_uv.size()));
  }
  for (std::size_t p = 0; p < s.at_uv.size() / 2; ++p) {
    for (int d = 0; d < 2; ++d) {
      const double value = s.at_uv[2 * p + static_cast<std::size_t>(d)];
      const std::uint32_t top = patches_along(s, d);
      if (!(value >= 0.0 && value <= top)) {
        throw input_error(fmt::format("surface {}: at_uv pair {}: {} {} is outside [0, {}] (its {} patches along {})",
                                      index, p, direction_name(d), value, top, top, direction_name(d)));
      }
    }
  }
  if (s.grid_rows() * s.grid_cols() > std::numeric_limits<std::uint32_t>::max()) {
    throw input_error(fmt::format("surface {}: {} x {} samples are more than {} in one surface", index, s.grid_rows(),
                                  s.grid_cols(), std::numeric_limits<std::uint32_t>::max()));
  }
}

namespace detail {

surface_job make_surface_job(const std::vector<surface>& surfaces, const surface_options& options) {
  if (surfaces.empty()) throw input_error("the job has no surfaces");
  if (options.derivatives < 0 || options.derivatives > 2) {
    throw input_error(fmt::format("derivatives {} is not 0, 1 or 2", options.derivatives));
  }
  surface_job job;
  job.surfaces = &surfaces;
  job.options = options;
  job.first.push_back(0);
  for (std::size_t index = 0; index < surfaces.size(); ++index) {
    const surface& s = surfaces[index];
    validate(s, index);
    if (options.normals && s.components != 3) {
      throw input_error(fmt::format("surface {}: normals need 3 components; the surface has {}", index, s.components));
    }
    job.first.push_back(job.first.back() + s.sample_count());
  }
  job.resolved.resize(surfaces.size());
  for (std::size_t index = 0; index < surfaces.size(); ++index) {
    throw_if_cancelled(options.cancel);
    const surface& s = surfaces[index];
    resolved_surface& r = job.resolved[index];
    r.pu = s.patches_u();
    r.pv = s.patches_v();
    r.rows = s.grid_rows();
    r.cols = s.grid_cols();
    if (s.type == surface_type::hermite) {
      hermite_geometry(s, r);
    } else {
      linear_geometry(s, index, r);
    }
    if (s.at_uv.empty()) {
      r.su = s.samples_u;
      r.sv = s.samples_v;
      for (std::uint32_t k = 0; k <= r.su; ++k)
        r.parameters.push_back(static_cast<float>(k) / static_cast<float>(r.su));
      for (std::uint32_t k = 0; k <= r.sv; ++k)
        r.parameters.push_back(static_cast<float>(k) / static_cast<float>(r.sv));
    } else {
      r.geometry.resize(std::size_t{r.pu} * r.pv * patch_vectors);
      r.patch_rows(0, r.pv, r.geometry.data());
      r.pairs.resize(s.at_uv.size() / 2);
      for (std::size_t p = 0; p < r.pairs.size(); ++p) {
        const double gs = s.at_uv[2 * p], gt = s.at_uv[2 * p + 1];
        const auto j = std::min(static_cast<std::uint32_t>(gs), r.pu - 1);
        const auto i = std::min(static_cast<std::uint32_t>(gt), r.pv - 1);
        r.pairs[p] = glm::uvec4(j, i, std::bit_cast<std::uint32_t>(static_cast<float>(gs - j)),
                                std::bit_cast<std::uint32_t>(static_cast<float>(gt - i)));
      }
    }
  }
  return job;
}

void size_results(surface_samples& out, std::uint64_t rows, const surface_options& options) {
  const int d = options.derivatives;
  const auto size = [&](std::vector<glm::vec4>& v, bool wanted) { v.resize(wanted ? rows : 0); };
  size(out.position, true);
  size(out.su, d >= 1);
  size(out.sv, d >= 1);
  size(out.suu, d >= 2);
  size(out.suv, d >= 2);
  size(out.svv, d >= 2);
  size(out.normal, options.normals);
}

}  // namespace detail

void surface_engine::evaluate(const std::vector<surface>& surfaces, const surface_options& options,
                              surface_samples& out) {
  const auto start = std::chrono::steady_clock::now();
  const detail::surface_job job = detail::make_surface_job(surfaces, options);
  detail::size_results(out, job.first.back(), options);
  out.first = job.first;
  out.device_seconds = -1;
  run(job, out, nullptr);
  out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

surface_stats surface_engine::evaluate(const std::vector<surface>& surfaces, const surface_options& options,
                                       surface_sink& sink) {
  const auto start = std::chrono::steady_clock::now();
  const detail::surface_job job = detail::make_surface_job(surfaces, options);
  surface_samples scratch;
  run(job, scratch, &sink);
  surface_stats stats;
  stats.first = job.first;
  stats.device_seconds = scratch.device_seconds;
  stats.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return stats;
}

surface_samples surface_engine::evaluate(const std::vector<surface>& surfaces, const surface_options& options) {
  surface_samples out;
  evaluate(surfaces, options, out);
  return out;
}

}  // namespace vkinterp
