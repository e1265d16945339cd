#include "vkinterp/npy.hpp"

#include <bit>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "core/echo.hpp"
#include "vkinterp/error.hpp"

namespace vkinterp {

namespace {

// The header dictionary, a Python literal such as
//   {'descr': '<f4', 'fortran_order': False, 'shape': (3, 2), }
// read as numpy reads it: every key once at most, a later one replacing an earlier (a Python
// dict), the three keys and no other, 'fortran_order' a bool, 'shape' a tuple of integers.
// Each value keeps its text for messages.
struct header_dict {
  std::string descr, descr_text, fortran_text, shape_text;
  bool fortran = false;
  std::vector<std::uint64_t> shape;
  bool has_descr = false, has_fortran = false, has_shape = false;
};

class header_parser {
 public:
  header_parser(const std::string& text, const std::function<input_error(const std::string&)>& fail)
      : text_(text), fail_(fail) {}

  header_dict parse() {
    header_dict d;
    skip_space();
    expect('{', "the header is not a dictionary");
    for (;;) {
      skip_space();
      if (peek() == '}') break;
      const std::string key = string_literal("a header key");
      skip_space();
      expect(':', fmt::format("header key '{}' has no value", key));
      skip_space();
      const std::size_t from = at_;
      if (key == "descr") {
        d.descr = string_literal("'descr'");
        d.descr_text = text_.substr(from, at_ - from);
        d.has_descr = true;
      } else if (key == "fortran_order") {
        const std::string word = value_text();
        if (word != "True" && word != "False")
          throw fail_(fmt::format("'fortran_order' must be True or False, got {}", word));
        d.fortran = word == "True";
        d.fortran_text = word;
        d.has_fortran = true;
      } else if (key == "shape") {
        d.shape = tuple(d.shape_text);
        d.has_shape = true;
      } else {
        throw fail_(fmt::format("unknown header key '{}' (a .npy header has 'descr', 'fortran_order' and 'shape')",
                                detail::echo(key)));
      }
      skip_space();
      if (peek() == ',') {
        ++at_;
        continue;
      }
      skip_space();
      if (peek() != '}') throw fail_("the header dictionary is malformed: expected ',' or '}'");
    }
    ++at_;
    while (at_ < text_.size() && (text_[at_] == ' ' || text_[at_] == '\n')) ++at_;
    if (at_ != text_.size()) throw fail_("the header has text after its dictionary");
    return d;
  }

 private:
  char peek() const { return at_ < text_.size() ? text_[at_] : '\0'; }
  void skip_space() {
    while (at_ < text_.size() && (text_[at_] == ' ' || text_[at_] == '\n' || text_[at_] == '\t')) ++at_;
  }
  void expect(char c, const std::string& why) {
    if (peek() != c) throw fail_(why);
    ++at_;
  }
  // A Python string literal in ' or " quotes, without escapes (numpy writes none).
  std::string string_literal(const std::string& what) {
    const char quote = peek();
    if (quote != '\'' && quote != '"')
      throw fail_(fmt::format("{} must be a quoted string, got {}", what, value_text()));
    const std::size_t close = text_.find(quote, at_ + 1);
    if (close == std::string::npos) throw fail_(fmt::format("{} has no closing quote", what));
    std::string out = text_.substr(at_ + 1, close - at_ - 1);
    at_ = close + 1;
    return out;
  }
  // The text of a value up to the next ',' or '}' (for messages and bare words).
  std::string value_text() {
    const std::size_t from = at_;
    if (peek() == '\'' || peek() == '"') {  // a quoted string, commas and all
      const std::size_t close = text_.find(text_[at_], at_ + 1);
      at_ = close == std::string::npos ? text_.size() : close + 1;
      return text_.substr(from, at_ - from);
    }
    while (at_ < text_.size() && text_[at_] != ',' && text_[at_] != '}') ++at_;
    std::string v = text_.substr(from, at_ - from);
    while (!v.empty() && v.back() == ' ') v.pop_back();
    return v;
  }
  // "(a, b)", "(a,)" or "()": integers of 1 to 15 digits.
  std::vector<std::uint64_t> tuple(std::string& text) {
    const std::size_t from = at_;
    if (peek() != '(') throw fail_(fmt::format("'shape' must be a tuple of integers, got {}", value_text()));
    const std::size_t close = text_.find(')', at_);
    if (close == std::string::npos) throw fail_("'shape' has no closing parenthesis");
    text = text_.substr(from, close - from + 1);
    std::vector<std::uint64_t> dims;
    std::size_t pos = at_ + 1;
    bool need_comma = false;
    while (pos < close) {
      if (text_[pos] == ' ') {
        ++pos;
      } else if (text_[pos] == ',') {
        if (!need_comma) throw fail_(fmt::format("cannot read shape {}", text));
        need_comma = false;
        ++pos;
      } else {
        std::size_t used = 0;
        while (pos + used < close && std::isdigit(static_cast<unsigned char>(text_[pos + used]))) ++used;
        if (used == 0 || used > 15 || need_comma) throw fail_(fmt::format("cannot read shape {}", text));
        dims.push_back(std::stoull(text_.substr(pos, used)));
        pos += used;
        need_comma = true;
      }
    }
    if (dims.size() == 1 && need_comma)
      throw fail_(fmt::format("cannot read shape {}: a 1-tuple is written (n,)", text));
    at_ = close + 1;
    return dims;
  }

  const std::string& text_;
  const std::function<input_error(const std::string&)>& fail_;
  std::size_t at_ = 0;
};

}  // namespace

namespace {

enum class element { float32, float64, int32, int64 };

// An opened .npy file: its dictionary, and the stream at its first data byte with exactly the
// bytes the shape needs after it (checked). `fail` names the file.
struct opened_npy {
  header_dict dict;
  element type = element::float32;
  std::uint64_t count = 0;
  std::ifstream in;
};

// Opens `path`, parses its header and checks the shape (at most `max_rank` dimensions, 0: any)
// and the data's length; `integers` says whether the caller reads integers or floats.
opened_npy open_npy(const std::filesystem::path& path, bool integers, std::size_t max_rank,
                    const std::function<input_error(const std::string&)>& fail) {
  static_assert(std::endian::native == std::endian::little, "the .npy reader assumes a little-endian host");
  const std::string name = path.string();
  std::error_code ec;
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec)) {
    throw input_error(fmt::format("{}: not a regular file", name));
  }
  opened_npy f;
  f.in.open(path, std::ios::binary);
  if (!f.in) throw input_error(fmt::format("{}: cannot open: {}", name, std::strerror(errno)));
  std::ifstream& in = f.in;
  char magic[8];
  if (!in.read(magic, 8) || std::memcmp(magic, "\x93NUMPY", 6) != 0) throw fail("not a .npy file");
  std::uint32_t header_len = 0;
  if (magic[6] == 1) {
    unsigned char len[2];
    if (!in.read(reinterpret_cast<char*>(len), 2)) throw fail("truncated header");
    header_len = len[0] | (len[1] << 8);
  } else if (magic[6] == 2 || magic[6] == 3) {
    unsigned char len[4];
    if (!in.read(reinterpret_cast<char*>(len), 4)) throw fail("truncated header");
    header_len = len[0] | (len[1] << 8) | (len[2] << 16) | (std::uint32_t{len[3]} << 24);
  } else {
    throw fail(fmt::format("unsupported .npy version {}", int(magic[6])));
  }
  if (header_len > (1u << 20)) throw fail("header is implausibly large");
  std::string header(header_len, '\0');
  if (!in.read(header.data(), header_len)) throw fail("truncated header");

  f.dict = header_parser(header, fail).parse();
  const header_dict& d = f.dict;
  const std::string descr = d.has_descr ? d.descr : "";
  const auto is = [&](const char* type) {
    return descr == std::string("<") + type || descr == std::string("=") + type;
  };
  std::size_t item = 0;
  if (!integers && is("f4")) {
    f.type = element::float32, item = 4;
  } else if (!integers && is("f8")) {
    f.type = element::float64, item = 8;
  } else if (integers && is("i8")) {
    f.type = element::int64, item = 8;
  } else if (integers && is("i4")) {
    f.type = element::int32, item = 4;
  } else if (integers) {
    throw fail(fmt::format("dtype {} is not supported; use little-endian int64 (numpy: a.astype(np.int64))",
                           d.has_descr ? d.descr_text : "(missing)"));
  } else {
    throw fail(
        fmt::format("dtype {} is not supported; use little-endian float32 or float64 (numpy: "
                    "a.astype(np.float32))",
                    d.has_descr ? d.descr_text : "(missing)"));
  }
  if (!d.has_fortran) throw fail("the header has no fortran_order");
  if (d.fortran) throw fail("Fortran-order arrays are not supported; write C order (numpy: np.ascontiguousarray(a))");
  if (!d.has_shape) throw fail("shape is missing");
  if (d.shape.empty()) throw fail(fmt::format("shape {} is a scalar; an array is needed", d.shape_text));
  if (max_rank != 0 && d.shape.size() > max_rank) {
    throw fail(fmt::format("shape {} has {} dimensions; {} supported", d.shape_text, d.shape.size(),
                           max_rank == 1   ? "1 is"
                           : max_rank == 2 ? "1 or 2 are"
                                           : fmt::format("1 to {} are", max_rank)));
  }
  f.count = 1;
  for (const std::uint64_t n : d.shape) {
    if (n != 0 && f.count > (std::uint64_t{1} << 40) / n) throw fail("shape is too large");
    f.count *= n;
  }
  const auto data_start = in.tellg();
  in.seekg(0, std::ios::end);
  const std::uint64_t available = static_cast<std::uint64_t>(in.tellg() - data_start);
  in.seekg(data_start);
  const std::uint64_t needed = f.count * item;
  if (available < needed) {
    throw fail(
        fmt::format("truncated: shape {} needs {} bytes of data, the file has {}", d.shape_text, needed, available));
  }
  if (available > needed) {
    throw fail(fmt::format("shape {} needs {} bytes of data, the file has {} more after them", d.shape_text, needed,
                           available - needed));
  }
  return f;
}

std::string index_text(std::uint64_t i, const std::vector<std::uint64_t>& shape) {
  std::vector<std::uint64_t> at(shape.size());
  for (std::size_t k = shape.size(); k-- > 0;) {
    at[k] = shape[k] ? i % shape[k] : 0;
    i = shape[k] ? i / shape[k] : 0;
  }
  std::string out = "[";
  for (std::size_t k = 0; k < at.size(); ++k) out += fmt::format("{}{}", k ? ", " : "", at[k]);
  return out + "]";
}

}  // namespace

namespace {

npy_array read_floats(const std::filesystem::path& path, std::size_t max_rank) {
  const std::string name = path.string();
  const std::function<input_error(const std::string&)> fail = [&](const std::string& why) {
    return input_error(fmt::format("{}: {}", name, why));
  };
  opened_npy f = open_npy(path, false, max_rank, fail);
  npy_array a;
  a.shape = f.dict.shape;
  a.values.resize(f.count);
  if (f.type == element::float32) {
    f.in.read(reinterpret_cast<char*>(a.values.data()), static_cast<std::streamsize>(f.count * 4));
  } else {
    std::vector<double> wide(f.count);
    f.in.read(reinterpret_cast<char*>(wide.data()), static_cast<std::streamsize>(f.count * 8));
    for (std::uint64_t i = 0; i < f.count; ++i) {
      const double v = wide[i];
      if (std::isfinite(v) && std::fabs(v) > std::numeric_limits<float>::max()) {
        const std::uint64_t columns = a.shape.size() == 2 ? a.shape[1] : 1;
        throw fail(fmt::format("{}: {} overflows float32",
                               a.shape.size() <= 2 ? fmt::format("row {}, column {}", i / columns, i % columns)
                                                   : "element " + index_text(i, a.shape),
                               v));
      }
      a.values[i] = static_cast<float>(v);
    }
  }
  if (!f.in) throw fail("read error");
  return a;
}

}  // namespace

npy_array read_npy_array(const std::filesystem::path& path) {
  return read_floats(path, 0);
}

std::vector<double> read_npy_doubles(const std::filesystem::path& path) {
  return read_npy_double_array(path, 1).values;
}

npy_doubles read_npy_double_array(const std::filesystem::path& path, std::size_t max_rank) {
  const std::string name = path.string();
  const std::function<input_error(const std::string&)> fail = [&](const std::string& why) {
    return input_error(fmt::format("{}: {}", name, why));
  };
  opened_npy f = open_npy(path, false, max_rank, fail);
  npy_doubles result;
  result.shape = f.dict.shape;
  std::vector<double>& out = result.values;
  out.resize(f.count);
  if (f.type == element::float64) {
    f.in.read(reinterpret_cast<char*>(out.data()), static_cast<std::streamsize>(f.count * 8));
  } else {
    std::vector<float> narrow(f.count);
    f.in.read(reinterpret_cast<char*>(narrow.data()), static_cast<std::streamsize>(f.count * 4));
    std::copy(narrow.begin(), narrow.end(), out.begin());
  }
  if (!f.in) throw fail("read error");
  return result;
}

std::vector<std::int64_t> read_npy_indices(const std::filesystem::path& path) {
  const std::string name = path.string();
  const std::function<input_error(const std::string&)> fail = [&](const std::string& why) {
    return input_error(fmt::format("{}: {}", name, why));
  };
  opened_npy f = open_npy(path, true, 1, fail);
  std::vector<std::int64_t> out(f.count);
  if (f.type == element::int64) {
    f.in.read(reinterpret_cast<char*>(out.data()), static_cast<std::streamsize>(f.count * 8));
  } else {
    std::vector<std::int32_t> narrow(f.count);
    f.in.read(reinterpret_cast<char*>(narrow.data()), static_cast<std::streamsize>(f.count * 4));
    std::copy(narrow.begin(), narrow.end(), out.begin());
  }
  if (!f.in) throw fail("read error");
  return out;
}

npy_matrix read_npy(const std::filesystem::path& path) {
  npy_array a = read_floats(path, 2);
  npy_matrix m;
  m.rows = a.shape[0];
  m.columns = a.shape.size() == 2 ? a.shape[1] : 1;
  m.values = std::move(a.values);
  return m;
}

std::string npy_header(std::uint64_t rows, std::uint64_t columns) {
  return npy_header({rows, columns});
}

std::string npy_header(const std::vector<std::uint64_t>& shape, const char* descr) {
  std::string dims;
  for (std::size_t i = 0; i < shape.size(); ++i) dims += fmt::format("{}{}", i ? ", " : "", shape[i]);
  if (shape.size() == 1) dims += ",";
  std::string dict = fmt::format("{{'descr': '{}', 'fortran_order': False, 'shape': ({}), }}", descr, dims);
  // Magic (6) + version (2) + length (2) + dict + padding + '\n' is a multiple of 64.
  const std::size_t unpadded = 10 + dict.size() + 1;
  dict.append((64 - unpadded % 64) % 64, ' ');
  dict.push_back('\n');
  std::string out("\x93NUMPY\x01\x00", 8);
  out.push_back(static_cast<char>(dict.size() & 0xff));
  out.push_back(static_cast<char>(dict.size() >> 8));
  return out + dict;
}

}  // namespace vkinterp
