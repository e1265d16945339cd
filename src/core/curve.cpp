#include "vkinterp/curve.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <span>

#include <fmt/format.h>

#include "core/evaluator_support.hpp"
#include "vkinterp/error.hpp"

namespace vkinterp {

namespace {

constexpr char component_name[] = "xyzw";

constexpr std::string_view end_names[] = {"automatic", "reflect", "duplicate", "tangents", "natural", "not-a-knot"};
constexpr std::string_view extrapolation_names[] = {"automatic", "error", "clamp", "linear", "cubic", "periodic"};

const char* nan_or_inf(float v) {
  return std::isnan(v) ? "NaN" : "infinite";
}

// The largest |x| of `values` (exact), once every value is known to be finite; otherwise an
// input_error naming the first that is not. One pass of integer maxima over the bits with the
// sign cleared (detail::max_magnitude_bits): finite floats order like those bits, and NaN and
// the infinities lie at or above 0x7f800000. validate() reads every point of
// every job, and this is its one pass over them (a validated_batch is not read again).
double checked_max_abs(std::span<const float> values, std::uint32_t components, std::uint64_t index, const char* what) {
  const std::uint32_t largest = detail::max_magnitude_bits(values.data(), values.size());
  if (largest < 0x7f800000u) return std::bit_cast<float>(largest);
  for (std::size_t j = 0; j < values.size(); ++j) {
    if (!std::isfinite(values[j])) {
      throw input_error(fmt::format("curve {}, {} {}: coordinate {} is {}", index, what, j / components,
                                    component_name[j % components], nan_or_inf(values[j])));
    }
  }
  return 0;  // not reached: some value was not finite
}

[[noreturn]] void fail(std::uint64_t index, const std::string& what) {
  throw input_error(fmt::format("curve {}: {}", index, what));
}

std::string list(const std::vector<end_condition>& ends) {
  std::string out;
  for (std::size_t i = 0; i < ends.size(); ++i) {
    out += (i == 0 ? "" : i + 1 == ends.size() ? " or " : ", ") + std::string(to_string(ends[i]));
  }
  return out;
}

// Rejects finite inputs whose evaluation could still overflow float32: ghost points (up to
// 3 max|P|), tangents (up to a family's coefficients times 6 max|P|), and basis weights of up to
// 12 for second derivatives over four vectors.
// The largest |x| of the points (p), the tangents and the end tangents.
void check_magnitudes(const curve& c, std::uint64_t index, double p, double tangents, double end_tangents) {
  double coefficient = 1;  // tangents relative to the largest chord, 2 max|P| (3 with ghosts)
  switch (c.type) {
    case curve_type::cardinal:
      coefficient = 2 * std::fabs(double(c.tension));
      break;
    case curve_type::kochanek_bartels:
      for (std::size_t i = 0; i + 2 < c.tcb.size(); i += 3) {
        const double t = 1 - double(c.tcb[i]), cc = std::fabs(double(c.tcb[i + 1])),
                     b = std::fabs(double(c.tcb[i + 2]));
        coefficient = std::max(coefficient, std::fabs(t) * (1 + b) * (1 + cc));
      }
      break;
    case curve_type::matrix: {
      double sum = 0;
      for (float m : c.matrix) sum += std::fabs(double(m));
      coefficient = sum;
      break;
    }
    case curve_type::natural:
      coefficient = 3;
      break;
    default:
      break;
  }
  const double vectors = std::max({3 * p, coefficient * 6 * p, tangents, end_tangents});
  constexpr double limit = std::numeric_limits<float>::max() / 64;
  if (vectors > limit) {
    fail(index, fmt::format("its coordinates (up to {:.3g}) and {} parameters can overflow float32 while it is "
                            "evaluated (intermediate values up to {:.3g}, limit {:.3g})",
                            std::max(p, tangents), to_string(c.type), vectors, limit));
  }
}

// The rules of docs/JOB_FORMAT.md for "x", "period", "at_x" and "extrapolate"; the loops over x
// and at_x are skipped where `previous` passed them on the same arrays (a batch's series on one
// abscissa share them: 10,000 series would check the same 1,000 abscissae 10,000 times).
void validate_abscissae(const curve& c, std::uint64_t index, const curve* previous) {
  const auto same = [](const values<double>& a, const values<double>& b) {
    return a.size() == b.size() && a.data() == b.data();
  };
  const bool x_checked = previous && !c.x.empty() && same(c.x, previous->x) && previous->uses_abscissae() &&
                         previous->point_count() == c.point_count();
  const bool at_x_checked = x_checked && same(c.at_x, previous->at_x) && c.closed == previous->closed &&
                            c.period == previous->period &&
                            effective_extrapolation(c) == effective_extrapolation(*previous);
  if (c.end == end_condition::not_a_knot && c.closed) fail(index, "a closed curve has no ends for \"not-a-knot\"");
  if (!c.uses_abscissae()) {
    if (c.extrapolate != extrapolation::automatic) fail(index, "\"extrapolate\" applies to samples at \"at_x\"");
    if (c.period != 0) fail(index, "\"period\" applies to closed curves with \"x\"");
    return;
  }
  switch (c.type) {
    case curve_type::bspline:
    case curve_type::kochanek_bartels:
    case curve_type::matrix:
      fail(index, fmt::format("{} curves take no abscissae (\"x\", \"at_x\"); the families that do: linear, "
                              "hermite, natural, monotone, pchip, akima, makima and cardinal",
                              to_string(c.type)));
    default:
      break;
  }
  if (c.type == curve_type::cardinal && c.exponent != 0.0f) {
    fail(index, "\"x\" gives a cardinal curve its knots; drop \"exponent\" (or \"parameterization\")");
  }
  const std::uint64_t n = c.point_count();
  if (!c.x.empty() && !x_checked) {
    if (c.x.size() != n) fail(index, fmt::format("\"x\" has {} values for {} points", c.x.size(), n));
    for (std::size_t i = 0; i < c.x.size(); ++i) {
      if (!std::isfinite(c.x[i]))
        fail(index, fmt::format("\"x\"[{}] is {}", i, std::isnan(c.x[i]) ? "NaN" : "infinite"));
      if (i > 0 && !(c.x[i] > c.x[i - 1])) {
        fail(index, fmt::format("\"x\"[{}] = {} does not rise above \"x\"[{}] = {}: abscissae must be strictly "
                                "increasing",
                                i, c.x[i], i - 1, c.x[i - 1]));
      }
    }
    // float32 keeps every interval: the kernels divide by x[j+1] - x[j] in float32.
    for (std::size_t i = 1; i < c.x.size(); ++i) {
      if (!(static_cast<float>(c.x[i]) > static_cast<float>(c.x[i - 1]))) {
        fail(index, fmt::format("\"x\"[{}] = {} and \"x\"[{}] = {} are one float32 value; the kernels need every "
                                "interval above float32's resolution there",
                                i - 1, c.x[i - 1], i, c.x[i]));
      }
    }
  }
  if (c.closed) {
    if (c.x.empty()) {
      if (c.period != 0 && c.period != static_cast<double>(n)) {
        fail(index, "\"period\" needs \"x\" (without it the abscissae are 0..n-1 and the period n)");
      }
    } else if (!(std::isfinite(c.period) && c.x.front() + c.period > c.x.back() &&
                 static_cast<float>(c.x.front() + c.period) > static_cast<float>(c.x.back()))) {
      fail(index, fmt::format("closed curve with \"x\": \"period\" {} must take x[0] = {} past x[{}] = {} (or give "
                              "{} abscissae, the last closing the loop)",
                              c.period, c.x.front(), n - 1, c.x.back(), n + 1));
    }
  } else if (c.period != 0) {
    fail(index, "\"period\" applies to closed curves");
  }
  const double lo = c.x.empty() ? 0.0 : c.x.front();
  const double hi = c.closed ? lo + (c.x.empty() ? static_cast<double>(n) : c.period)
                             : (c.x.empty() ? static_cast<double>(n - 1) : c.x.back());
  const bool refuse = effective_extrapolation(c) == extrapolation::error;
  for (std::size_t i = 0; i < (at_x_checked ? 0 : c.at_x.size()); ++i) {
    const double v = c.at_x[i];
    if (!std::isfinite(v)) fail(index, fmt::format("\"at_x\"[{}] is {}", i, std::isnan(v) ? "NaN" : "infinite"));
    if (refuse && !(v >= lo && v <= hi)) {
      fail(index, fmt::format("\"at_x\"[{}] = {} is outside [{}, {}]; give \"extrapolate\": \"clamp\", "
                              "\"linear\", \"cubic\" or \"periodic\" to evaluate there",
                              i, v, lo, hi));
    }
    if (std::fabs(v) > 1e30) fail(index, fmt::format("\"at_x\"[{}] = {} does not fit float32's range", i, v));
  }
  if (!c.at_x.empty() && (!c.at.empty() || c.arc_length_samples > 0)) {
    fail(index, "give one of \"at\", \"at_x\" and \"arc_length_samples\"");
  }
}

}  // namespace

std::string_view to_string(extrapolation e) noexcept {
  return extrapolation_names[static_cast<int>(e)];
}

bool parse_extrapolation(std::string_view name, extrapolation& out) noexcept {
  for (std::size_t i = 0; i < std::size(extrapolation_names); ++i) {
    if (extrapolation_names[i] == name) {
      out = static_cast<extrapolation>(i);
      return true;
    }
  }
  return false;
}

extrapolation effective_extrapolation(const curve& c) noexcept {
  if (c.extrapolate != extrapolation::automatic) return c.extrapolate;
  return c.closed ? extrapolation::periodic : extrapolation::error;
}

std::vector<end_condition> end_conditions_for(curve_type t) {
  switch (t) {
    case curve_type::cardinal:
    case curve_type::kochanek_bartels:
    case curve_type::monotone:
      return {end_condition::reflect, end_condition::duplicate, end_condition::tangents};
    case curve_type::bspline:
    case curve_type::matrix:
      return {end_condition::reflect, end_condition::duplicate};
    case curve_type::natural:
      return {end_condition::natural, end_condition::tangents, end_condition::not_a_knot};
    case curve_type::linear:
    case curve_type::hermite:
    case curve_type::pchip:  // these three have end rules of their own
    case curve_type::akima:
    case curve_type::makima:
      break;
  }
  return {};  // these families read no neighbours
}

end_condition effective_end(curve_type t, end_condition e) {
  if (e != end_condition::automatic) return e;
  const auto ends = end_conditions_for(t);
  return ends.empty() ? end_condition::reflect : ends.front();
}

end_condition effective_last_end(const curve& c) {
  return c.end_last == end_condition::automatic ? effective_end(c.type, c.end) : c.end_last;
}

void validate(const curve& c, std::uint64_t index) {
  detail::validate(c, index, nullptr);
}

void detail::validate(const curve& c, std::uint64_t index, const curve* previous) {
  if (c.components < 1 || c.components > 4) {
    fail(index, fmt::format("points have {} components; 1 to 4 are supported", c.components));
  }
  if (c.points.size() % c.components != 0) {
    fail(index,
         fmt::format("{} point values are not a whole number of {}-component points", c.points.size(), c.components));
  }
  const std::uint64_t n = c.point_count();
  const std::uint64_t needed = c.closed ? 3 : 2;
  if (n < needed) {
    fail(index, fmt::format("has {} point{}; {} {} curve needs at least {}", n, n == 1 ? "" : "s",
                            c.closed ? "a closed" : "an open", to_string(c.type), needed));
  }
  const double point_max = checked_max_abs(c.points, c.components, index, "point");
  double tangent_max = 0, end_tangent_max = 0;

  const bool has_tangents = !c.tangents.empty();
  if (c.type == curve_type::hermite) {
    if (!has_tangents) fail(index, "hermite curve has no tangents");
    if (c.tangents.size() != c.points.size()) {
      fail(index, fmt::format("{} tangent{} for {} points", c.tangents.size() / c.components,
                              c.tangents.size() / c.components == 1 ? "" : "s", n));
    }
    tangent_max = checked_max_abs(c.tangents, c.components, index, "tangent");
  } else if (has_tangents) {
    fail(index, fmt::format("tangents are given but type is {}", to_string(c.type)));
  }
  if (!std::isfinite(c.tension)) fail(index, "tension is not finite");
  if (!(c.exponent >= 0.0f && c.exponent <= 1.0f)) {
    fail(index, fmt::format("exponent {} is outside [0, 1]", c.exponent));
  }
  if (c.type == curve_type::kochanek_bartels) {
    if (c.tcb.size() != 3 * n) fail(index, fmt::format("{} TCB values for {} points (3 per point)", c.tcb.size(), n));
    for (std::size_t i = 0; i < c.tcb.size(); ++i) {
      static const char* const names[] = {"tension", "continuity", "bias"};
      if (!std::isfinite(c.tcb[i]))
        fail(index, fmt::format("point {}: {} is {}", i / 3, names[i % 3], nan_or_inf(c.tcb[i])));
    }
  }
  if (c.type == curve_type::matrix) {
    for (std::size_t i = 0; i < 16; ++i) {
      if (!std::isfinite(c.matrix[i]))
        fail(index, fmt::format("matrix[{}][{}] is {}", i / 4, i % 4, nan_or_inf(c.matrix[i])));
    }
  }

  const auto ends = end_conditions_for(c.type);
  if (c.end != end_condition::automatic && ends.empty()) {
    fail(index, fmt::format("end \"{}\" does not apply to {} curves, which have no end condition", to_string(c.end),
                            to_string(c.type)));
  }
  if (c.end != end_condition::automatic && std::find(ends.begin(), ends.end(), c.end) == ends.end()) {
    fail(index, fmt::format("end \"{}\" does not apply to {} curves (use {})", to_string(c.end), to_string(c.type),
                            list(ends)));
  }
  if (c.end_last != end_condition::automatic || !c.end_second.empty()) {
    // Per-end conditions (SciPy's bc_type pairs), for natural splines.
    if (c.type != curve_type::natural) fail(index, "end_last and end_second are for natural splines");
    if (c.closed) fail(index, "a closed curve has no ends for end_last or end_second");
    if (c.end_last != end_condition::automatic && std::find(ends.begin(), ends.end(), c.end_last) == ends.end()) {
      fail(index,
           fmt::format("end_last \"{}\" does not apply to natural curves (use {})", to_string(c.end_last), list(ends)));
    }
    const end_condition first = effective_end(c.type, c.end), last = effective_last_end(c);
    if ((first == end_condition::not_a_knot) != (last == end_condition::not_a_knot) && c.point_count() < 3) {
      fail(index,
           fmt::format("a not-a-knot end with another kind at the other needs 3 points, not {}", c.point_count()));
    }
    if (!c.end_second.empty()) {
      if (first != end_condition::natural && last != end_condition::natural) {
        fail(index, "end_second is given but neither end is \"natural\"");
      }
      if (c.end_second.size() != 2 * c.components) {
        fail(index, fmt::format("end_second must be 2 second derivatives of {} component{}", c.components,
                                c.components == 1 ? "" : "s"));
      }
      end_tangent_max = std::max(end_tangent_max, checked_max_abs(c.end_second, c.components, index,
                                                                  "end second "
                                                                  "derivative"));
    }
  }
  const bool any_tangents = effective_end(c.type, c.end) == end_condition::tangents ||
                            (c.type == curve_type::natural && effective_last_end(c) == end_condition::tangents);
  if (any_tangents) {
    if (c.closed) fail(index, "a closed curve has no ends to give tangents for");
    if (c.end_tangents.size() != 2 * c.components) {
      fail(index, fmt::format("end_tangents must be 2 tangents of {} component{}", c.components,
                              c.components == 1 ? "" : "s"));
    }
    end_tangent_max = std::max(end_tangent_max, checked_max_abs(c.end_tangents, c.components, index, "end tangent"));
  } else if (!c.end_tangents.empty()) {
    fail(index, "end_tangents are given but end is not \"tangents\"");
  }

  check_magnitudes(c, index, point_max, tangent_max, end_tangent_max);

  if (!c.at.empty() && c.arc_length_samples > 0) fail(index, "give \"at\" or \"arc_length_samples\", not both");
  if (c.at.empty() && c.arc_length_samples == 0 &&
      (c.samples_per_segment < 1 || c.samples_per_segment > max_samples_per_segment)) {
    fail(index, fmt::format("samples_per_segment {} is outside 1..{}", c.samples_per_segment, max_samples_per_segment));
  }
  if (c.arc_length_samples == 1) fail(index, "arc_length_samples must be at least 2");
  const auto segments = static_cast<double>(c.segment_count());
  for (std::size_t i = 0; i < c.at.size(); ++i) {
    if (!(c.at[i] >= 0.0 && c.at[i] <= segments)) {
      fail(index, fmt::format("\"at\"[{}] = {} is outside [0, {}]", i, c.at[i], c.segment_count()));
    }
  }
  validate_abscissae(c, index, previous);
}

std::string_view to_string(curve_type t) noexcept {
  return traits(t).name;
}
std::string_view to_string(end_condition e) noexcept {
  return end_names[static_cast<int>(e)];
}

bool parse_curve_type(std::string_view name, curve_type& out) noexcept {
  for (const family_traits& f : families) {
    if (f.name == name) {
      out = f.type;
      return true;
    }
  }
  return false;
}

std::string curve_type_names(std::string_view last) {
  std::string out;
  for (std::size_t i = 0; i < curve_type_count; ++i) {
    if (i > 0) out += i + 1 == curve_type_count ? last : std::string_view(", ");
    out += families[i].name;
  }
  return out;
}

bool parse_end_condition(std::string_view name, end_condition& out) noexcept {
  for (std::size_t i = 0; i < std::size(end_names); ++i) {
    if (end_names[i] == name) {
      out = static_cast<end_condition>(i);
      return true;
    }
  }
  return false;
}

}  // namespace vkinterp
