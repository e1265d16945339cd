// The job file (docs/JOB_FORMAT.md): JSON in, a validated batch out. Every error names the
// curve, the point and the field.
#include "vkinterp/job_file.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <span>
#include <sstream>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "core/echo.hpp"
#include "vkinterp/error.hpp"
#include "vkinterp/npy.hpp"

namespace vkinterp {

namespace {

using json = nlohmann::json;

constexpr char component_name[] = "xyzw";

const char* kind(const json& v) {
  switch (v.type()) {
    case json::value_t::null:
      return "null";
    case json::value_t::boolean:
      return "a boolean";
    case json::value_t::string:
      return "a string";
    case json::value_t::array:
      return "an array";
    case json::value_t::object:
      return "an object";
    default:
      return "a number";
  }
}

[[noreturn]] void fail(std::size_t curve, const std::string& what) {
  throw input_error(fmt::format("curve {}: {}", curve, what));
}

float to_float(const json& v, std::size_t curve, const std::string& where) {
  if (!v.is_number()) fail(curve, fmt::format("{}: expected a number, got {}", where, kind(v)));
  const double d = v.get<double>();
  if (!std::isfinite(d)) fail(curve, fmt::format("{}: {} is not finite", where, d));
  if (std::fabs(d) > std::numeric_limits<float>::max()) {
    fail(curve, fmt::format("{}: {} overflows float32", where, d));
  }
  return static_cast<float>(d);
}

// Reads "points" or "tangents": an array of points of 1 to 4 numbers, all of one size.
std::vector<float> read_point_array(const json& v, std::size_t curve, const char* field, const char* item,
                                    std::uint32_t& components) {
  if (!v.is_array()) fail(curve, fmt::format("\"{}\" must be an array of points, got {}", field, kind(v)));
  if (v.empty() && std::string_view(field) != "points") fail(curve, fmt::format("\"{}\" is empty", field));
  std::vector<float> out;
  out.reserve(v.size() * 3);
  for (std::size_t i = 0; i < v.size(); ++i) {
    const json& p = v[i];
    if (p.is_number()) {
      // A bare number is a 1-component point.
      if (components == 0) components = 1;
      if (components != 1) {
        fail(curve, fmt::format("{} {}: has 1 component, earlier ones have {}", item, i, components));
      }
      out.push_back(to_float(p, curve, fmt::format("{} {}", item, i)));
      continue;
    }
    if (!p.is_array()) fail(curve, fmt::format("{} {}: expected an array of numbers, got {}", item, i, kind(p)));
    if (p.empty() || p.size() > 4) {
      fail(curve, fmt::format("{} {}: has {} components; 1 to 4 are supported", item, i, p.size()));
    }
    const auto n = static_cast<std::uint32_t>(p.size());
    if (components == 0) components = n;
    if (n != components) {
      fail(curve,
           fmt::format("{} {}: has {} component{}, earlier ones have {}", item, i, n, n == 1 ? "" : "s", components));
    }
    for (std::uint32_t k = 0; k < n; ++k) {
      out.push_back(to_float(p[k], curve, fmt::format("{} {}, coordinate {}", item, i, component_name[k])));
    }
  }
  return out;
}

// Where a job's input files are: its folder, and whether they must stay inside it.
struct input_folder {
  std::filesystem::path base;
  bool confine = false;
};

// Whether `path` lies inside `folder`, both resolved as they are on disk (links followed).
bool inside(const std::filesystem::path& folder, const std::filesystem::path& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path base = fs::weakly_canonical(folder.empty() ? fs::path(".") : folder, ec);
  if (ec) return false;
  const fs::path resolved = fs::weakly_canonical(path, ec);
  if (ec) return false;
  return std::mismatch(base.begin(), base.end(), resolved.begin(), resolved.end()).first == base.end();
}

// The file a field names, in the job's folder (and confined to it where asked).
std::filesystem::path input_path(const json& v, std::size_t curve, const char* field, const input_folder& folder) {
  if (!v.is_string()) fail(curve, fmt::format("\"{}\" must be a file name, got {}", field, kind(v)));
  const std::string name = v.get<std::string>();
  const std::filesystem::path path = folder.base / name;
  if (folder.confine && !inside(folder.base, path)) {
    fail(curve, fmt::format("\"{}\": '{}' is outside the job's folder '{}' (inputs are confined to it)", field,
                            detail::echo(name), folder.base.empty() ? "." : folder.base.string()));
  }
  return path;
}

// A reader's result, its errors prefixed with the curve and the field.
template <typename Read>
auto read_field_file(std::size_t curve, const char* field, Read read) -> decltype(read()) {
  try {
    return read();
  } catch (const input_error& e) {
    fail(curve, fmt::format("\"{}\": {}", field, e.what()));
  }
}

// The points of one curve from a matrix (n, components) or a column (n,) read from `path`.
std::vector<float> matrix_points(npy_matrix m, std::size_t curve, const char* field, const std::string& path,
                                 std::uint32_t& components) {
  if (m.columns < 1 || m.columns > 4) {
    fail(curve, fmt::format("\"{}\": {} has {} columns; points need 1 to 4", field, path, m.columns));
  }
  if (components != 0 && m.columns != components) {
    fail(curve, fmt::format("\"{}\": {} has {} columns, the points have {}", field, path, m.columns, components));
  }
  components = static_cast<std::uint32_t>(m.columns);
  return std::move(m.values);
}

std::vector<float> read_point_npy(const json& v, std::size_t curve, const char* field, const input_folder& folder,
                                  std::uint32_t& components) {
  const std::filesystem::path path = input_path(v, curve, field, folder);
  return matrix_points(read_field_file(curve, field, [&] { return read_npy(path); }), curve, field, path.string(),
                       components);
}

// The points of one entry: one curve's, or those of a batch of curves that share the entry's
// other fields: "points_npy" of shape (curves, n, components), or of shape (points, components)
// or (points,) with "offsets_npy", each curve's first point and one past the last. A hermite
// batch's tangents come the same way, in the points' shape.
struct entry_points {
  std::uint32_t components = 0;
  bool batch = false;
  std::vector<values<float>> points, tangents;  // per curve; tangents empty where none
  std::vector<std::int64_t> offsets;            // a ragged batch's
};

// Splits array `a` of field `field` into the curves of a batch (`offsets` empty: a 3-D array).
// The curves borrow their slices of the one array read, which they keep alive.
std::vector<values<float>> split_batch(npy_array a, const std::vector<std::int64_t>& offsets, std::size_t curve,
                                       const char* field, const std::string& path, std::uint32_t& components) {
  std::vector<values<float>> out;
  std::uint64_t k = 0;
  const auto all = std::make_shared<const std::vector<float>>(std::move(a.values));
  const auto slice = [&](std::uint64_t first, std::uint64_t last) {
    out.push_back(values<float>::borrow(all->data() + first, last - first, all));
  };
  if (offsets.empty()) {
    k = a.shape[2];
    const std::uint64_t n = a.shape[1];
    if (a.shape[0] == 0 || n == 0) fail(curve, fmt::format("\"{}\": {} holds no points", field, path));
    for (std::uint64_t i = 0; i < a.shape[0]; ++i) slice(i * n * k, (i + 1) * n * k);
  } else {
    k = a.shape.size() == 2 ? a.shape[1] : 1;
    for (std::size_t i = 0; i + 1 < offsets.size(); ++i) {
      slice(static_cast<std::uint64_t>(offsets[i]) * k, static_cast<std::uint64_t>(offsets[i + 1]) * k);
    }
  }
  if (k < 1 || k > 4)
    fail(curve, fmt::format("\"{}\": {} has {} components a point; points need 1 to 4", field, path, k));
  if (components != 0 && k != components) {
    fail(curve, fmt::format("\"{}\": {} has {} components a point, the points have {}", field, path, k, components));
  }
  components = static_cast<std::uint32_t>(k);
  return out;
}

// Checks a batch's offsets against the number of points: from 0, rising, to the end.
void check_offsets(const std::vector<std::int64_t>& offsets, std::uint64_t points, std::size_t curve) {
  if (offsets.size() < 2) {
    fail(curve, fmt::format("\"offsets_npy\" has {} value{}; it needs one more than the curves (at least 2)",
                            offsets.size(), offsets.size() == 1 ? "" : "s"));
  }
  if (offsets[0] != 0) fail(curve, fmt::format("\"offsets_npy\" must start at 0, got {}", offsets[0]));
  for (std::size_t i = 1; i < offsets.size(); ++i) {
    if (offsets[i] <= offsets[i - 1]) {
      fail(curve, fmt::format("\"offsets_npy\"[{}] = {} is not above [{}] = {}: curve {} of the batch would have no "
                              "points",
                              i, offsets[i], i - 1, offsets[i - 1], i - 1));
    }
  }
  if (static_cast<std::uint64_t>(offsets.back()) != points) {
    fail(curve, fmt::format("\"offsets_npy\" ends at {}, but \"points_npy\" has {}", offsets.back(),
                            detail::counted(points, "point", "points")));
  }
}

// The points (and tangents) of entry `j`, whose first curve is number `index`.
entry_points read_entry_points(const json& j, std::size_t index, const input_folder& folder) {
  entry_points e;
  const bool has_points = j.contains("points"), has_points_npy = j.contains("points_npy");
  if (has_points && has_points_npy) fail(index, "give \"points\" or \"points_npy\", not both");
  if (!has_points && !has_points_npy) fail(index, "\"points\" is missing");
  const bool has_offsets = j.contains("offsets_npy");
  if (has_offsets && !has_points_npy) fail(index, "\"offsets_npy\" splits \"points_npy\", which is missing");
  const bool has_tangents = j.contains("tangents"), has_tangents_npy = j.contains("tangents_npy");
  if (has_tangents && has_tangents_npy) fail(index, "give \"tangents\" or \"tangents_npy\", not both");

  npy_array points;
  std::string points_path;
  if (has_points_npy) {
    const std::filesystem::path path = input_path(j["points_npy"], index, "points_npy", folder);
    points_path = path.string();
    points = read_field_file(index, "points_npy", [&] { return read_npy_array(path); });
    e.batch = has_offsets || points.shape.size() == 3;
    if (points.shape.size() > 3 || (has_offsets && points.shape.size() == 3)) {
      fail(index, fmt::format("\"points_npy\": {} has {} dimensions; points are (n, components), (curves, n, "
                              "components), or (points, components) with \"offsets_npy\"",
                              points_path, points.shape.size()));
    }
  }
  if (!e.batch) {
    if (has_points) {
      e.points.push_back(read_point_array(j["points"], index, "points", "point", e.components));
    } else {  // the array already read, of 1 or 2 dimensions
      npy_matrix m;
      m.rows = points.shape[0];
      m.columns = points.shape.size() == 2 ? points.shape[1] : 1;
      m.values = std::move(points.values);
      e.points.push_back(matrix_points(std::move(m), index, "points_npy", points_path, e.components));
    }
    if (has_tangents || has_tangents_npy) {
      std::uint32_t tc = 0;
      e.tangents.push_back(has_tangents ? read_point_array(j["tangents"], index, "tangents", "tangent", tc)
                                        : read_point_npy(j["tangents_npy"], index, "tangents_npy", folder, tc));
      const std::uint32_t point_components = e.components == 0 ? 1 : e.components;  // as the curve will have
      if (tc != point_components) {
        fail(index, fmt::format("tangents have {} components, points have {}", tc, point_components));
      }
    }
    return e;
  }
  std::vector<std::int64_t> offsets;
  if (has_offsets) {
    const std::filesystem::path path = input_path(j["offsets_npy"], index, "offsets_npy", folder);
    offsets = read_field_file(index, "offsets_npy", [&] { return read_npy_indices(path); });
    check_offsets(offsets, points.shape[0], index);
    e.offsets = offsets;
  }
  const std::vector<std::uint64_t> points_shape = points.shape;
  e.points = split_batch(std::move(points), offsets, index, "points_npy", points_path, e.components);
  if (has_tangents) {
    fail(index, "\"tangents\" cannot be shared by the curves of a batch; give \"tangents_npy\" in the points' shape");
  }
  if (has_tangents_npy) {
    const std::filesystem::path path = input_path(j["tangents_npy"], index, "tangents_npy", folder);
    npy_array t = read_field_file(index, "tangents_npy", [&] { return read_npy_array(path); });
    if (t.shape != points_shape) {
      fail(index,
           fmt::format("\"tangents_npy\": {} has another shape than the points' {}", path.string(), points_path));
    }
    std::uint32_t tc = e.components;
    e.tangents = split_batch(std::move(t), offsets, index, "tangents_npy", path.string(), tc);
  }
  return e;
}

// The families that take abscissae (docs/FAMILIES.md).
std::vector<curve_type> abscissa_families() {
  using t = curve_type;
  return {t::linear, t::cardinal, t::hermite, t::natural, t::monotone, t::pchip, t::akima, t::makima};
}

// "x" or "at_x" of an entry (inline, or FIELD_npy): one array shared by its `curves` curves, or
// one per curve: (curves, m), or for "x_npy" of a ragged batch (points,) indexed like the
// points. Empty where the entry gives neither. The curves borrow the one array read (a shared
// array once for all of them), which they keep alive.
std::vector<values<double>> read_abscissae(const json& j, std::size_t index, const input_folder& folder,
                                           const std::string& field, std::size_t curves,
                                           const std::vector<std::int64_t>& offsets) {
  const std::string npy_field = field + "_npy";
  const bool inline_given = j.contains(field), npy_given = j.contains(npy_field);
  if (inline_given && npy_given) fail(index, fmt::format("give \"{}\" or \"{}\", not both", field, npy_field));
  std::vector<values<double>> out;
  if (inline_given) {
    const json& v = j[field];
    if (!v.is_array() || v.empty()) fail(index, fmt::format("\"{}\" must be a non-empty array of numbers", field));
    std::vector<double> given;
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!v[i].is_number()) fail(index, fmt::format("\"{}\"[{}]: expected a number, got {}", field, i, kind(v[i])));
      given.push_back(v[i].get<double>());
    }
    out.emplace_back(std::move(given));
    return out;
  }
  if (!npy_given) return out;
  const std::filesystem::path path = input_path(j[npy_field], index, npy_field.c_str(), folder);
  npy_doubles a = read_field_file(index, npy_field.c_str(), [&] { return read_npy_double_array(path, 2); });
  if (a.values.empty()) fail(index, fmt::format("\"{}\": {} holds no values", npy_field, path.string()));
  const auto all = std::make_shared<const std::vector<double>>(std::move(a.values));
  const auto slice = [&](std::uint64_t first, std::uint64_t last) {
    out.push_back(values<double>::borrow(all->data() + first, last - first, all));
  };
  if (a.shape.size() == 1 && !offsets.empty() && field == "x") {
    if (a.shape[0] != static_cast<std::uint64_t>(offsets.back())) {
      fail(index, fmt::format("\"{}\": {} has {} values; a ragged batch's abscissae are one per point ({})", npy_field,
                              path.string(), a.shape[0], offsets.back()));
    }
    for (std::size_t i = 0; i + 1 < offsets.size(); ++i) {
      slice(static_cast<std::uint64_t>(offsets[i]), static_cast<std::uint64_t>(offsets[i + 1]));
    }
    return out;
  }
  if (a.shape.size() == 1) {
    slice(0, all->size());
    return out;
  }
  if (a.shape[0] != curves) {
    fail(index, fmt::format("\"{}\": {} has {} rows for {} curves (give (m,) to share one array, or one row a "
                            "curve)",
                            npy_field, path.string(), a.shape[0], curves));
  }
  const std::uint64_t m = a.shape[1];
  for (std::uint64_t i = 0; i < curves; ++i) slice(i * m, (i + 1) * m);
  return out;
}

// Which families a field applies to (an empty list: all of them).
struct field_rule {
  const char* name;
  std::vector<curve_type> types;
};

const std::vector<field_rule>& field_rules() {
  using t = curve_type;
  static const std::vector<field_rule> rules = {
      {"type", {}},
      {"points", {}},
      {"points_npy", {}},
      {"offsets_npy", {}},
      {"closed", {}},
      {"samples_per_segment", {}},
      {"at", {}},
      {"at_npy", {}},
      {"arc_length_samples", {}},
      {"x", abscissa_families()},
      {"x_npy", abscissa_families()},
      {"period", abscissa_families()},
      {"at_x", abscissa_families()},
      {"at_x_npy", abscissa_families()},
      {"extrapolate", abscissa_families()},
      {"end", {t::cardinal, t::bspline, t::natural, t::kochanek_bartels, t::monotone, t::matrix}},
      {"end_tangents", {t::cardinal, t::natural, t::kochanek_bartels, t::monotone}},
      {"end_last", {t::natural}},
      {"end_second", {t::natural}},
      {"tangents", {t::hermite}},
      {"tangents_npy", {t::hermite}},
      {"tension", {t::cardinal, t::kochanek_bartels}},
      {"parameterization", {t::cardinal}},
      {"exponent", {t::cardinal}},
      {"continuity", {t::kochanek_bartels}},
      {"bias", {t::kochanek_bartels}},
      {"matrix", {t::matrix}},
  };
  return rules;
}

std::string family_list(const std::vector<curve_type>& types) {
  std::string out;
  for (std::size_t i = 0; i < types.size(); ++i) {
    out += (i == 0 ? "" : i + 1 == types.size() ? " and " : ", ") + std::string(to_string(types[i]));
  }
  return out;
}

std::uint64_t read_count(const json& v, std::size_t curve, const char* field, std::uint64_t lo, std::uint64_t hi) {
  if (v.is_number_float() && std::floor(v.get<double>()) == v.get<double>()) {
    fail(curve, fmt::format("\"{}\" {} is outside {}..{}", field, v.dump(), lo, hi));
  }
  if (!v.is_number_integer()) {
    fail(curve, fmt::format("\"{}\" must be an integer, got {}", field, v.is_number() ? v.dump() : kind(v)));
  }
  const bool in_range = v.is_number_unsigned() ? v.get<std::uint64_t>() >= lo && v.get<std::uint64_t>() <= hi
                                               : v.get<std::int64_t>() >= static_cast<std::int64_t>(lo) &&
                                                     v.get<std::int64_t>() <= static_cast<std::int64_t>(hi);
  if (!in_range) fail(curve, fmt::format("\"{}\" {} is outside {}..{}", field, v.dump(), lo, hi));
  return v.get<std::uint64_t>();
}

// A number for every point, or one number for all of them.
std::vector<float> read_per_point(const json& v, std::size_t curve, const char* field, std::uint64_t points) {
  if (v.is_array()) {
    if (v.size() != points) {
      fail(curve,
           fmt::format("\"{}\" has {} for {} points", field, detail::counted(v.size(), "value", "values"), points));
    }
    std::vector<float> out;
    for (std::size_t i = 0; i < v.size(); ++i)
      out.push_back(to_float(v[i], curve, fmt::format("\"{}\"[{}]", field, i)));
    return out;
  }
  return std::vector<float>(points, to_float(v, curve, fmt::format("\"{}\"", field)));
}

// The curves of entry `j` (one, or a batch), the first numbered `index`, each validated.
std::vector<curve> read_curves(const json& j, std::size_t index, const input_folder& base_dir) {
  if (!j.is_object()) fail(index, fmt::format("expected an object, got {}", kind(j)));
  curve c;
  if (auto it = j.find("type"); it != j.end()) {
    if (!it->is_string()) fail(index, fmt::format("\"type\" must be a string, got {}", kind(*it)));
    if (!parse_curve_type(it->get_ref<const std::string&>(), c.type)) {
      std::vector<std::string_view> names;
      for (const family_traits& f : families) names.push_back(f.name);
      const std::string near = detail::did_you_mean(it->get_ref<const std::string&>(), names);
      fail(index, fmt::format("unknown type \"{}\" ({}expected {})", detail::echo(it->get_ref<const std::string&>()),
                              near.empty() ? "" : fmt::format("did you mean \"{}\"? ", near), curve_type_names()));
    }
  }
  for (const auto& item : j.items()) {
    const std::string& key = item.key();  // a plain reference: lambdas cannot capture bindings in clang 14
    const auto& rules = field_rules();
    const auto rule = std::find_if(rules.begin(), rules.end(), [&](const field_rule& r) { return key == r.name; });
    if (rule == rules.end()) {
      std::vector<std::string_view> names;
      for (const field_rule& r : rules) names.push_back(r.name);
      const std::string near = detail::did_you_mean(key, names);
      fail(index, fmt::format("unknown field \"{}\"{}", detail::echo(key),
                              near.empty() ? "" : fmt::format("; did you mean \"{}\"?", near)));
    }
    if (!rule->types.empty() && std::find(rule->types.begin(), rule->types.end(), c.type) == rule->types.end()) {
      fail(index, fmt::format("\"{}\" applies only to {} curves", key, family_list(rule->types)));
    }
  }

  entry_points given = read_entry_points(j, index, base_dir);
  c.points = std::move(given.points[0]);
  c.components = given.components == 0 ? 1 : given.components;
  const std::uint64_t n = c.point_count();

  if (auto it = j.find("closed"); it != j.end()) {
    if (!it->is_boolean()) fail(index, fmt::format("\"closed\" must be true or false, got {}", kind(*it)));
    c.closed = it->get<bool>();
  }
  if (c.type == curve_type::hermite && given.tangents.empty()) {
    fail(index, "hermite curve needs \"tangents\" (or \"tangents_npy\"), one per point");
  }
  if (!given.tangents.empty()) c.tangents = std::move(given.tangents[0]);

  if (c.type == curve_type::kochanek_bartels) {
    if (given.batch) {
      for (const char* field : {"tension", "continuity", "bias"}) {
        if (auto it = j.find(field); it != j.end() && it->is_array()) {
          fail(index, fmt::format("\"{}\": give one number for all the points of a batch", field));
        }
      }
    }
    std::vector<float> t(n, 0.0f), cont(n, 0.0f), bias(n, 0.0f);
    if (auto it = j.find("tension"); it != j.end()) t = read_per_point(*it, index, "tension", n);
    if (auto it = j.find("continuity"); it != j.end()) cont = read_per_point(*it, index, "continuity", n);
    if (auto it = j.find("bias"); it != j.end()) bias = read_per_point(*it, index, "bias", n);
    c.tcb.resize(3 * n);
    for (std::uint64_t i = 0; i < n; ++i) {
      c.tcb[3 * i] = t[i];
      c.tcb[3 * i + 1] = cont[i];
      c.tcb[3 * i + 2] = bias[i];
    }
  } else if (auto it = j.find("tension"); it != j.end()) {
    c.tension = to_float(*it, index, "\"tension\"");
  }

  if (auto it = j.find("parameterization"); it != j.end()) {
    if (j.contains("exponent")) fail(index, "give \"parameterization\" or \"exponent\", not both");
    const std::string p = it->is_string() ? it->get<std::string>() : std::string();
    if (p == "uniform") {
      c.exponent = 0.0f;
    } else if (p == "centripetal") {
      c.exponent = 0.5f;
    } else if (p == "chordal") {
      c.exponent = 1.0f;
    } else {
      fail(index,
           fmt::format("\"parameterization\" {} is not uniform, centripetal or chordal", detail::echo(it->dump())));
    }
  }
  if (auto it = j.find("exponent"); it != j.end()) {
    c.exponent = to_float(*it, index, "\"exponent\"");
    if (!(c.exponent >= 0.0f && c.exponent <= 1.0f)) {
      fail(index, fmt::format("\"exponent\" {} is outside [0, 1]", it->dump()));
    }
  }

  if (c.type == curve_type::matrix) {
    const auto it = j.find("matrix");
    if (it == j.end()) fail(index, "matrix curve needs \"matrix\": 4 rows of 4 numbers (rows u^3, u^2, u, 1)");
    if (!it->is_array() || it->size() != 4) fail(index, "\"matrix\" must be 4 rows of 4 numbers");
    for (std::size_t r = 0; r < 4; ++r) {
      const json& row = (*it)[r];
      if (!row.is_array() || row.size() != 4) fail(index, fmt::format("\"matrix\" row {} must be 4 numbers", r));
      for (std::size_t k = 0; k < 4; ++k)
        c.matrix[4 * r + k] = to_float(row[k], index, fmt::format("\"matrix\"[{}][{}]", r, k));
    }
  }

  if (auto it = j.find("end"); it != j.end()) {
    if (!it->is_string()) fail(index, fmt::format("\"end\" must be a string, got {}", kind(*it)));
    const auto& e = it->get_ref<const std::string&>();
    if (e == "clamped") {
      c.end = end_condition::tangents;  // SciPy's name
    } else if (!parse_end_condition(e, c.end) || c.end == end_condition::automatic) {
      fail(index, fmt::format("unknown end \"{}\" (expected reflect, duplicate, tangents (or clamped), natural or "
                              "not-a-knot)",
                              detail::echo(e)));
    }
  }
  if (auto it = j.find("end_last"); it != j.end()) {
    if (!it->is_string()) fail(index, fmt::format("\"end_last\" must be a string, got {}", kind(*it)));
    const auto& e = it->get_ref<const std::string&>();
    if (e == "clamped") {
      c.end_last = end_condition::tangents;
    } else if (!parse_end_condition(e, c.end_last) || c.end_last == end_condition::automatic) {
      fail(index, fmt::format("unknown end_last \"{}\" (expected tangents (or clamped), natural or not-a-knot)",
                              detail::echo(e)));
    }
  }
  if (auto it = j.find("end_second"); it != j.end()) {
    std::uint32_t sc = 0;
    c.end_second = read_point_array(*it, index, "end_second", "end second derivative", sc);
    if (c.end_second.size() != 2 * c.components || sc != c.components) {
      fail(index, fmt::format("\"end_second\" must be 2 second derivatives of {} component{}", c.components,
                              c.components == 1 ? "" : "s"));
    }
  }
  if (auto it = j.find("end_tangents"); it != j.end()) {
    std::uint32_t tc = 0;
    c.end_tangents = read_point_array(*it, index, "end_tangents", "end tangent", tc);
    if (c.end_tangents.size() != 2 * c.components || tc != c.components) {
      fail(index, fmt::format("\"end_tangents\" must be 2 tangents of {} component{}", c.components,
                              c.components == 1 ? "" : "s"));
    }
    if (!j.contains("end")) c.end = end_condition::tangents;
  }

  const int sampling = j.contains("samples_per_segment") + j.contains("at") + j.contains("at_npy") +
                       j.contains("at_x") + j.contains("at_x_npy") + j.contains("arc_length_samples");
  if (sampling > 1) {
    fail(index,
         "give one of \"samples_per_segment\", \"at\" (or \"at_npy\"), \"at_x\" (or \"at_x_npy\") and "
         "\"arc_length_samples\"");
  }
  if (auto it = j.find("extrapolate"); it != j.end()) {
    const std::string e = it->is_string() ? it->get<std::string>() : it->dump();
    if (!parse_extrapolation(e, c.extrapolate) || c.extrapolate == extrapolation::automatic) {
      fail(index, fmt::format("unknown extrapolate {} (expected error, clamp, linear, cubic or periodic)",
                              detail::echo(it->dump())));
    }
    if (!j.contains("at_x") && !j.contains("at_x_npy")) fail(index, "\"extrapolate\" applies to \"at_x\" samples");
  }
  double period = 0;
  if (auto it = j.find("period"); it != j.end()) {
    if (!it->is_number()) fail(index, fmt::format("\"period\" must be a number, got {}", kind(*it)));
    period = it->get<double>();
    if (!c.closed) fail(index, "\"period\" applies to closed curves (\"closed\": true)");
  }
  const std::vector<values<double>> xs = read_abscissae(j, index, base_dir, "x", given.points.size(), given.offsets);
  const std::vector<values<double>> queries =
      read_abscissae(j, index, base_dir, "at_x", given.points.size(), given.offsets);
  // Curve k of the entry takes its row of x and at_x (or the shared one); a closed curve's
  // n + 1 abscissae give its period.
  const auto take_abscissae = [&](curve& cv, std::size_t k) {
    if (!xs.empty()) {
      cv.x = xs.size() == 1 ? xs[0] : xs[k];
      if (cv.closed && cv.x.size() == cv.point_count() + 1) {
        if (period != 0) fail(index + k, "give \"period\" or n + 1 abscissae, not both");
        cv.period = cv.x.back() - cv.x.front();
        cv.x.keep_first(cv.x.size() - 1);
      } else {
        cv.period = period;
      }
    } else if (period != 0) {
      fail(index + k, "\"period\" needs \"x\"");
    }
    if (!queries.empty()) cv.at_x = queries.size() == 1 ? queries[0] : queries[k];
  };
  take_abscissae(c, 0);
  if (auto it = j.find("samples_per_segment"); it != j.end()) {
    c.samples_per_segment =
        static_cast<std::uint32_t>(read_count(*it, index, "samples_per_segment", 1, max_samples_per_segment));
  }
  if (auto it = j.find("arc_length_samples"); it != j.end()) {
    c.arc_length_samples = static_cast<std::uint32_t>(read_count(*it, index, "arc_length_samples", 2, 1u << 30));
  }
  if (auto it = j.find("at_npy"); it != j.end()) {
    const std::filesystem::path path = input_path(*it, index, "at_npy", base_dir);
    const auto at = std::make_shared<const std::vector<double>>(
        read_field_file(index, "at_npy", [&] { return read_npy_doubles(path); }));
    c.at = values<double>::borrow(at->data(), at->size(), at);  // one array for a batch's curves
    if (c.at.empty()) fail(index, "\"at_npy\" holds no parameters");
  }
  if (auto it = j.find("at"); it != j.end()) {
    if (!it->is_array() || it->empty()) fail(index, "\"at\" must be a non-empty array of parameters");
    for (std::size_t i = 0; i < it->size(); ++i) {
      const json& v = (*it)[i];
      if (!v.is_number()) fail(index, fmt::format("\"at\"[{}]: expected a number, got {}", i, kind(v)));
      c.at.push_back(v.get<double>());
    }
  }
  validate(c, index);
  std::vector<curve> out;
  out.reserve(given.points.size());
  out.push_back(std::move(c));
  for (std::size_t k = 1; k < given.points.size(); ++k) {
    curve next = out.front();  // the shared fields; its points and tangents replaced
    next.points = std::move(given.points[k]);
    take_abscissae(next, k);
    if (!given.tangents.empty()) next.tangents = std::move(given.tangents[k]);
    if (next.type == curve_type::kochanek_bartels) {  // one (tension, continuity, bias) for all points
      const std::array<float, 3> tcb = {next.tcb[0], next.tcb[1], next.tcb[2]};
      next.tcb.resize(3 * next.point_count());
      for (std::size_t i = 0; i < next.tcb.size(); ++i) next.tcb[i] = tcb[i % 3];
    }
    validate(next, index + k);
    out.push_back(std::move(next));
  }
  return out;
}

// The job document: JSON with no duplicated key and no NUL, an object.
json parse_document(std::string_view json_text) {
  json doc;
  // nlohmann keeps the last of duplicated keys; a job file with two "points" is a mistake.
  std::vector<std::vector<std::string>> keys;
  std::string duplicated;
  // A \u0000 escape puts a NUL inside a string, which a path or a message would be cut at
  // ("real.npy\u0000../x" read as "real.npy"): the first one is refused, echoed as \x00.
  std::string with_nul;
  const auto escaped = [](const std::string& text) {
    std::string out;
    for (const char c : text) out += c == '\0' ? std::string("\\x00") : std::string(1, c);
    return out;
  };
  const json::parser_callback_t check_keys = [&](int, json::parse_event_t event, json& parsed) {
    if (event == json::parse_event_t::object_start) keys.emplace_back();
    if (event == json::parse_event_t::object_end && !keys.empty()) keys.pop_back();
    if (event == json::parse_event_t::key && !keys.empty()) {
      const std::string& key = parsed.get_ref<const std::string&>();
      if (key.find('\0') != std::string::npos && with_nul.empty()) {
        with_nul = fmt::format("a field name holds a NUL character (\\u0000): \"{}\"", detail::echo(escaped(key)));
      }
      if (std::find(keys.back().begin(), keys.back().end(), key) != keys.back().end() && duplicated.empty()) {
        duplicated = key;
      }
      keys.back().push_back(key);
    }
    if (event == json::parse_event_t::value && parsed.is_string() && with_nul.empty()) {
      const std::string& text = parsed.get_ref<const std::string&>();
      if (text.find('\0') != std::string::npos) {
        const std::string field = keys.empty() || keys.back().empty() ? std::string() : keys.back().back();
        with_nul = fmt::format("{}a string holds a NUL character (\\u0000): \"{}\"",
                               field.empty() ? "" : fmt::format("field \"{}\": ", detail::echo(escaped(field))),
                               detail::echo(escaped(text)));
      }
    }
    return true;
  };
  // The parser takes a NUL byte for the end of the text; JSON has none, so what follows one would
  // be dropped unseen.
  if (const auto nul = json_text.find('\0'); nul != std::string_view::npos) {
    throw input_error(fmt::format("malformed JSON: a NUL byte at offset {}", nul));
  }
  try {
    doc = json::parse(json_text.begin(), json_text.end(), check_keys);
  } catch (const json::exception& e) {
    std::string what = e.what();
    // "[json.exception.parse_error.101] parse error at line 3, column 7: ..." -> keep the rest.
    if (const auto at = what.find("] "); at != std::string::npos) what = what.substr(at + 2);
    throw input_error(fmt::format("malformed JSON: {}", what));
  }
  if (!with_nul.empty()) throw input_error(with_nul);
  if (!duplicated.empty())
    throw input_error(fmt::format("field \"{}\" appears twice in one object", detail::echo(duplicated)));
  if (!doc.is_object()) throw input_error(fmt::format("the job must be a JSON object, got {}", kind(doc)));
  return doc;
}

}  // namespace

validated_batch parse_job(std::string_view json_text, const std::filesystem::path& base_dir,
                          const job_read_options& options) {
  const json doc = parse_document(json_text);
  for (const auto& item : doc.items()) {
    const std::string& key = item.key();  // a plain reference: lambdas cannot capture bindings in clang 14
    if (key == "curves" || key == "surfaces") continue;
    std::string hint;
    if (std::find_if(field_rules().begin(), field_rules().end(), [&](const field_rule& r) { return key == r.name; }) !=
        field_rules().end()) {
      hint = fmt::format(": \"{}\" belongs to a curve, inside \"curves\": {{\"curves\": [{{\"{}\": ...}}]}}", key, key);
    } else if (const std::string near = detail::did_you_mean(key, std::vector<std::string_view>{"curves", "surfaces"});
               !near.empty()) {
      hint = fmt::format("; did you mean \"{}\"?", near);
    }
    throw input_error(fmt::format("unknown top-level field \"{}\"{}", detail::echo(key), hint));
  }
  const auto it = doc.find("curves");
  if (it == doc.end()) {
    if (doc.contains("surfaces")) {
      throw input_error("\"curves\" is missing: the job has \"surfaces\" only, which `vkinterp surface` evaluates");
    }
    throw input_error("\"curves\" is missing");
  }
  if (!it->is_array()) throw input_error(fmt::format("\"curves\" must be an array, got {}", kind(*it)));
  if (it->empty()) throw input_error("\"curves\" is empty");
  batch b;
  b.curves.reserve(it->size());
  const input_folder folder{base_dir, options.confine_inputs};
  for (std::size_t i = 0; i < it->size(); ++i) {
    std::vector<curve> curves = read_curves((*it)[i], b.curves.size(), folder);
    b.curves.insert(b.curves.end(), std::make_move_iterator(curves.begin()), std::make_move_iterator(curves.end()));
  }
  return detail::adopt_validated(std::move(b));  // read_curves validated each curve
}

namespace {

// A float in its shortest exact decimal form that reads back as the same float: -0 is written
// "-0.0", since JSON readers take "-0" for the integer 0.
template <class Float>
std::string number(Float v) {
  std::string text = fmt::format("{}", v);
  if (text == "-0") text = "-0.0";
  return text;
}

void append_floats(std::string& out, std::span<const float> v, std::uint32_t components) {
  out += '[';
  for (std::size_t i = 0; i < v.size(); i += components) {
    out += i ? ", [" : "[";
    for (std::uint32_t k = 0; k < components; ++k) out += fmt::format("{}{}", k ? ", " : "", number(v[i + k]));
    out += ']';
  }
  out += ']';
}

}  // namespace

std::string job_to_json(const batch& b) {
  std::string out = "{\"curves\": [\n";
  for (std::size_t i = 0; i < b.curves.size(); ++i) {
    const curve& c = b.curves[i];
    out += fmt::format("  {{\"type\": \"{}\"", to_string(c.type));
    if (c.closed) out += ", \"closed\": true";
    if (c.type == curve_type::cardinal)
      out += fmt::format(", \"tension\": {}, \"exponent\": {}", number(c.tension), number(c.exponent));
    if (c.end != end_condition::automatic) out += fmt::format(", \"end\": \"{}\"", to_string(c.end));
    if (!c.at.empty()) {
      out += ", \"at\": [";
      for (std::size_t k = 0; k < c.at.size(); ++k) out += fmt::format("{}{}", k ? ", " : "", number(c.at[k]));
      out += "]";
    } else if (c.arc_length_samples) {
      out += fmt::format(", \"arc_length_samples\": {}", c.arc_length_samples);
    } else {
      out += fmt::format(", \"samples_per_segment\": {}", c.samples_per_segment);
    }
    if (c.type == curve_type::kochanek_bartels) {
      for (int q = 0; q < 3; ++q) {
        static const char* const names[] = {"tension", "continuity", "bias"};
        out += fmt::format(", \"{}\": [", names[q]);
        for (std::size_t k = q; k < c.tcb.size(); k += 3) {
          out += fmt::format("{}{}", k >= 3 ? ", " : "", number(c.tcb[k]));
        }
        out += "]";
      }
    }
    if (c.type == curve_type::matrix) {
      out += ", \"matrix\": ";
      append_floats(out, std::vector<float>(c.matrix.begin(), c.matrix.end()), 4);
    }
    if (!c.end_tangents.empty()) {
      out += ", \"end_tangents\": ";
      append_floats(out, c.end_tangents, c.components);
    }
    if (c.end_last != end_condition::automatic) out += fmt::format(", \"end_last\": \"{}\"", to_string(c.end_last));
    if (!c.end_second.empty()) {
      out += ", \"end_second\": ";
      append_floats(out, c.end_second, c.components);
    }
    out += ",\n   \"points\": ";
    append_floats(out, c.points, c.components);
    if (!c.tangents.empty()) {
      out += ",\n   \"tangents\": ";
      append_floats(out, c.tangents, c.components);
    }
    out += i + 1 < b.curves.size() ? "},\n" : "}\n";
  }
  out += "]}\n";
  return out;
}

std::vector<float> parse_points(std::string_view text, std::uint32_t components, const char* what) {
  json doc;
  try {
    doc = json::parse(text.begin(), text.end());
  } catch (const json::exception& e) {
    std::string message = e.what();
    if (const auto at = message.find("] "); at != std::string::npos) message = message.substr(at + 2);
    throw input_error(fmt::format("{}: malformed JSON: {}", what, message));
  }
  if (doc.is_array() && doc.empty()) throw input_error(fmt::format("{}: no points", what));
  std::uint32_t found = 0;
  std::vector<float> points;
  try {
    points = read_point_array(doc, 0, what, "point", found);
  } catch (const input_error& e) {
    // read_point_array names a curve; here there is none.
    std::string message = e.what();
    if (message.rfind("curve 0: ", 0) == 0) message = message.substr(9);
    throw input_error(fmt::format("{}: {}", what, message));
  }
  if (points.empty()) throw input_error(fmt::format("{}: no points", what));
  if (found != components) {
    throw input_error(fmt::format("{}: points have {} component{}, the curve has {}", what, found,
                                  found == 1 ? "" : "s", components));
  }
  return points;
}

namespace {

// The text of the job file at `path`.
std::string read_job_text(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec)) {
    throw input_error(fmt::format("cannot read job file '{}': it is not a regular file", path.string()));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw input_error(fmt::format("cannot read job file '{}': {}", path.string(), std::strerror(errno)));
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// ---- surfaces ----

[[noreturn]] void fail_surface(std::size_t surface, const std::string& what) {
  throw input_error(fmt::format("surface {}: {}", surface, what));
}

constexpr std::string_view surface_fields[] = {
    "type",     "grid",       "grid_npy",   "du",       "dv",        "duv",       "du_npy",
    "dv_npy",   "duv_npy",    "closed_u",   "closed_v", "end_u",     "end_v",     "tension",
    "exponent", "exponent_u", "exponent_v", "samples",  "samples_u", "samples_v", "at_uv"};

// A grid field: inline rows of points ([[[x, y, z], ...], ...]), or "<field>_npy" of shape
// (rows, cols, components). Sets rows, cols and components the first time; later grids must
// match them.
std::vector<float> read_grid(const json& j, std::size_t index, const char* field, const input_folder& folder,
                             surface& s) {
  const std::string npy_field = std::string(field) + "_npy";
  const bool inline_grid = j.contains(field), npy = j.contains(npy_field);
  if (inline_grid && npy) fail_surface(index, fmt::format("give \"{}\" or \"{}\", not both", field, npy_field));
  std::uint32_t rows = 0, cols = 0, components = 0;
  std::vector<float> values;
  if (npy) {
    const json& v = j[npy_field];
    if (!v.is_string()) fail_surface(index, fmt::format("\"{}\" must be a file name, got {}", npy_field, kind(v)));
    const std::string name = v.get<std::string>();
    const std::filesystem::path path = folder.base / name;
    if (folder.confine && !inside(folder.base, path)) {
      fail_surface(index, fmt::format("\"{}\": '{}' is outside the job's folder '{}' (inputs are confined to it)",
                                      npy_field, detail::echo(name), folder.base.empty() ? "." : folder.base.string()));
    }
    npy_array a;
    try {
      a = read_npy_array(path);
    } catch (const input_error& e) {
      fail_surface(index, fmt::format("\"{}\": {}", npy_field, e.what()));
    }
    if (a.shape.size() != 3 || a.shape[2] < 1 || a.shape[2] > 4 || a.shape[0] > max_surface_side ||
        a.shape[1] > max_surface_side) {
      std::string shape;
      for (std::size_t k = 0; k < a.shape.size(); ++k) shape += fmt::format("{}{}", k ? ", " : "", a.shape[k]);
      fail_surface(index, fmt::format("\"{}\": {} has shape ({}); a grid is (rows, columns, components) with 1 to "
                                      "4 components and at most {} rows and columns",
                                      npy_field, path.string(), shape, max_surface_side));
    }
    rows = static_cast<std::uint32_t>(a.shape[0]);
    cols = static_cast<std::uint32_t>(a.shape[1]);
    components = static_cast<std::uint32_t>(a.shape[2]);
    values = std::move(a.values);
  } else if (inline_grid) {
    const json& g = j[field];
    if (!g.is_array() || g.empty()) {
      fail_surface(index, fmt::format("\"{}\" must be a non-empty array of rows of points, got {}", field,
                                      g.is_array() ? "an empty array" : kind(g)));
    }
    for (std::size_t r = 0; r < g.size(); ++r) {
      const json& row = g[r];
      if (!row.is_array())
        fail_surface(index, fmt::format("\"{}\" row {}: expected an array of points, got {}", field, r, kind(row)));
      if (r == 0) cols = static_cast<std::uint32_t>(std::min<std::size_t>(row.size(), max_surface_side + 1));
      if (row.size() != cols) {
        fail_surface(index, fmt::format("\"{}\" row {}: has {} points, row 0 has {} (a grid's rows are all alike)",
                                        field, r, row.size(), cols));
      }
      for (std::size_t c = 0; c < row.size(); ++c) {
        const json& p = row[c];
        const std::size_t n = p.is_array() ? p.size() : p.is_number() ? 1 : 0;
        if (n < 1 || n > 4) {
          fail_surface(index, fmt::format("\"{}\" row {}, column {}: expected a point of 1 to 4 numbers, got {}", field,
                                          r, c, p.is_array() ? fmt::format("{} numbers", n) : kind(p)));
        }
        if (components == 0) components = static_cast<std::uint32_t>(n);
        if (n != components) {
          fail_surface(index, fmt::format("\"{}\" row {}, column {}: has {} components, earlier points have {}", field,
                                          r, c, n, components));
        }
        for (std::size_t k = 0; k < n; ++k) {
          const json& x = p.is_array() ? p[k] : p;
          const std::string where =
              fmt::format("\"{}\" row {}, column {}, coordinate {}", field, r, c, component_name[k]);
          if (!x.is_number()) fail_surface(index, fmt::format("{}: expected a number, got {}", where, kind(x)));
          const double d = x.get<double>();
          if (!std::isfinite(d) || std::fabs(d) > std::numeric_limits<float>::max()) {
            fail_surface(index, fmt::format("{}: {} is not a finite float32", where, d));
          }
          values.push_back(static_cast<float>(d));
        }
      }
    }
    rows = static_cast<std::uint32_t>(std::min<std::size_t>(g.size(), max_surface_side + 1));
  } else {
    return {};
  }
  if (s.components == 0) {
    s.rows = rows;
    s.cols = cols;
    s.components = components;
  } else if (rows != s.rows || cols != s.cols || components != s.components) {
    fail_surface(index, fmt::format("\"{}\" is {} x {} x {}; the grid is {} x {} x {}", inline_grid ? field : npy_field,
                                    rows, cols, components, s.rows, s.cols, s.components));
  }
  return values;
}

surface read_surface(const json& j, std::size_t index, const input_folder& folder) {
  if (!j.is_object()) fail_surface(index, fmt::format("expected an object, got {}", kind(j)));
  for (const auto& item : j.items()) {
    const std::string& key = item.key();
    if (std::find(std::begin(surface_fields), std::end(surface_fields), key) != std::end(surface_fields)) continue;
    const std::string near = detail::did_you_mean(key, surface_fields);
    fail_surface(index, fmt::format("unknown field \"{}\"{}", detail::echo(key),
                                    near.empty() ? "" : fmt::format("; did you mean \"{}\"?", near)));
  }
  surface s;
  s.components = 0;
  if (!j.contains("type")) fail_surface(index, "\"type\" is missing");
  if (!j["type"].is_string() || !parse_surface_type(j["type"].get<std::string>(), s.type)) {
    fail_surface(index, fmt::format("\"type\" must be one of bspline, cardinal, bezier, hermite or natural, got {}",
                                    j["type"].is_string() ? "\"" + detail::echo(j["type"].get<std::string>()) + "\""
                                                          : std::string(kind(j["type"]))));
  }
  if (!j.contains("grid") && !j.contains("grid_npy")) fail_surface(index, "\"grid\" (or \"grid_npy\") is missing");
  s.points = read_grid(j, index, "grid", folder, s);
  s.du = read_grid(j, index, "du", folder, s);
  s.dv = read_grid(j, index, "dv", folder, s);
  s.duv = read_grid(j, index, "duv", folder, s);
  const auto flag = [&](const char* name, bool& out) {
    if (!j.contains(name)) return;
    if (!j[name].is_boolean())
      fail_surface(index, fmt::format("\"{}\" must be true or false, got {}", name, kind(j[name])));
    out = j[name].get<bool>();
  };
  flag("closed_u", s.closed_u);
  flag("closed_v", s.closed_v);
  const auto end = [&](const char* name, end_condition& out) {
    if (!j.contains(name)) return;
    if (!j[name].is_string() || !parse_end_condition(j[name].get<std::string>(), out)) {
      fail_surface(index, fmt::format("\"{}\" must be reflect, duplicate or natural, got {}", name,
                                      j[name].is_string() ? "\"" + detail::echo(j[name].get<std::string>()) + "\""
                                                          : std::string(kind(j[name]))));
    }
  };
  end("end_u", s.end_u);
  end("end_v", s.end_v);
  const auto real = [&](const char* name, float& out) {
    if (!j.contains(name)) return;
    if (!j[name].is_number()) fail_surface(index, fmt::format("\"{}\" must be a number, got {}", name, kind(j[name])));
    out = static_cast<float>(j[name].get<double>());
  };
  real("tension", s.tension);
  if (j.contains("exponent") && (j.contains("exponent_u") || j.contains("exponent_v"))) {
    fail_surface(index, "give \"exponent\" (both directions) or \"exponent_u\" and \"exponent_v\", not both");
  }
  real("exponent", s.exponent_u);
  real("exponent", s.exponent_v);
  real("exponent_u", s.exponent_u);
  real("exponent_v", s.exponent_v);
  const auto count = [&](const char* name, std::uint32_t& out) {
    if (!j.contains(name)) return;
    const json& v = j[name];
    if (!v.is_number_integer() || v.get<std::int64_t>() < 1 || v.get<std::int64_t>() > max_surface_samples) {
      fail_surface(index, fmt::format("\"{}\" must be a whole number from 1 to {}, got {}", name, max_surface_samples,
                                      v.is_number() ? v.dump() : std::string(kind(v))));
    }
    out = static_cast<std::uint32_t>(v.get<std::int64_t>());
  };
  if (j.contains("samples") && (j.contains("samples_u") || j.contains("samples_v"))) {
    fail_surface(index, "give \"samples\" (both directions) or \"samples_u\" and \"samples_v\", not both");
  }
  count("samples", s.samples_u);
  count("samples", s.samples_v);
  count("samples_u", s.samples_u);
  count("samples_v", s.samples_v);
  if (j.contains("at_uv")) {
    const json& a = j["at_uv"];
    if (!a.is_array() || a.empty()) fail_surface(index, "\"at_uv\" must be a non-empty array of [u, v] pairs");
    for (std::size_t p = 0; p < a.size(); ++p) {
      if (!a[p].is_array() || a[p].size() != 2 || !a[p][0].is_number() || !a[p][1].is_number()) {
        fail_surface(index, fmt::format("\"at_uv\" pair {}: expected [u, v], two numbers", p));
      }
      s.at_uv.push_back(a[p][0].get<double>());
      s.at_uv.push_back(a[p][1].get<double>());
    }
  }
  validate(s, index);
  return s;
}

}  // namespace

std::vector<surface> parse_surfaces(std::string_view json_text, const std::filesystem::path& base_dir,
                                    const job_read_options& options) {
  const json doc = parse_document(json_text);
  for (const auto& item : doc.items()) {
    const std::string& key = item.key();
    if (key == "curves" || key == "surfaces") continue;
    const std::string near = detail::did_you_mean(key, std::vector<std::string_view>{"curves", "surfaces"});
    throw input_error(fmt::format("unknown top-level field \"{}\"{}", detail::echo(key),
                                  near.empty() ? "" : fmt::format("; did you mean \"{}\"?", near)));
  }
  const auto it = doc.find("surfaces");
  if (it == doc.end()) {
    throw input_error(doc.contains("curves")
                          ? "\"surfaces\" is missing: the job has \"curves\" only, which `vkinterp eval` evaluates"
                          : "\"surfaces\" is missing");
  }
  if (!it->is_array()) throw input_error(fmt::format("\"surfaces\" must be an array, got {}", kind(*it)));
  if (it->empty()) throw input_error("\"surfaces\" is empty");
  const input_folder folder{base_dir, options.confine_inputs};
  std::vector<surface> out;
  out.reserve(it->size());
  for (std::size_t i = 0; i < it->size(); ++i) out.push_back(read_surface((*it)[i], i, folder));
  return out;
}

std::vector<surface> load_surfaces(const std::filesystem::path& path, const job_read_options& options) {
  const std::string text = read_job_text(path);
  try {
    return parse_surfaces(text, path.parent_path(), options);
  } catch (const input_error& e) {
    throw input_error(fmt::format("{}: {}", path.string(), e.what()));
  }
}

validated_batch load_job(const std::filesystem::path& path, const job_read_options& options) {
  const std::string text = read_job_text(path);
  try {
    return parse_job(text, path.parent_path(), options);
  } catch (const input_error& e) {
    throw input_error(fmt::format("{}: {}", path.string(), e.what()));
  }
}

}  // namespace vkinterp
