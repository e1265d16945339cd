#include "cli/output.hpp"

#include "cli/cli.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <iterator>

#include <fmt/format.h>

#include "core/abscissae.hpp"
#include "vkinterp/error.hpp"
#include "vkinterp/npy.hpp"

namespace vkinterp::cli {

namespace fs = std::filesystem;

table_format format_for(const fs::path& out) {
  const std::string ext = out.extension().string();
  if (ext == ".csv") return table_format::csv;
  if (ext == ".npy") return table_format::npy;
  throw input_error(fmt::format("--out '{}': unknown extension '{}' (use .csv or .npy)", out.string(), ext));
}

void check_extension(const char* option, const std::string& path, const char* extension, const char* what) {
  if (std::filesystem::path(path).extension() != extension) {
    throw input_error(fmt::format("{} '{}': {} must be a {} file", option, path, what, extension));
  }
}

void check_png_path(const std::string& path) {
  check_extension("--out", path, ".png", "the picture");
}

void check_raw_path(const std::string& raw) {
  if (raw.empty()) return;
  if (std::filesystem::path(raw).extension() != ".npy")
    throw input_error(fmt::format("--raw '{}': the floats go to a .npy file", raw));
}

void check_writable(const batch& b, table_format format) {
  if (format != table_format::npy) return;
  constexpr std::uint64_t exact = std::uint64_t{1} << 24;  // float32 holds integers up to 2^24
  for (std::size_t i = 0; i < b.curves.size(); ++i) {
    if (b.curves[i].components != b.curves[0].components) {
      throw input_error(
          fmt::format("curve {} has {} component{}, curve 0 has {}: a .npy output needs one "
                      "component count for the whole job (write .csv instead)",
                      i, b.curves[i].components, b.curves[i].components == 1 ? "" : "s", b.curves[0].components));
    }
    if (b.curves[i].segment_count() > exact) {
      throw input_error(
          fmt::format("curve {}: {} segments cannot be indexed exactly in a float32 .npy "
                      "(write .csv instead)",
                      i, b.curves[i].segment_count()));
    }
  }
  if (b.curves.size() > exact) {
    throw input_error(
        fmt::format("{} curves cannot be indexed exactly in a float32 .npy (write .csv instead)", b.curves.size()));
  }
}

namespace {

constexpr char component_name[] = "xyzw";

// Whether the rows of `b` carry x in place of (segment, u): when any curve uses abscissae.
bool abscissa_rows(const batch& b) {
  return std::any_of(b.curves.begin(), b.curves.end(), [](const curve& c) { return c.uses_abscissae(); });
}

// Walks the rows of a batch in order, knowing which curve, segment and u each one has, and its
// x: the query of an at_x row, x[j] + u (x[j+1] - x[j]) on a curve with abscissae (in double),
// and s = segment + u on a curve without.
class row_cursor {
 public:
  explicit row_cursor(const batch& b) : batch_(b) {}
  struct row {
    std::size_t curve;
    std::uint64_t segment;
    float u;
    std::uint32_t components;
    double x;
  };
  // `given` is the row's explicit parameter, or null for rows sampled S per segment.
  row next(const sample_parameter* given) {
    const curve* c = &batch_.curves[curve_];
    if (row_ == c->sample_count()) {
      ++curve_;
      row_ = 0;
      c = &batch_.curves[curve_];
    }
    if (row_ == 0) x_ = c->uses_abscissae() ? detail::abscissae(*c) : values<double>{};
    ++row_;
    if (!c->at_x.empty()) return {curve_, 0, 0.0f, c->components, c->at_x[row_ - 1]};
    row r{curve_, 0, 0.0f, c->components, 0.0};
    if (given) {
      r.segment = given->segment, r.u = given->u;
    } else {
      const sample_position p = locate_sample(row_ - 1, c->samples_per_segment, c->segment_count());
      r.segment = p.segment, r.u = sample_u(p.k, c->samples_per_segment);
    }
    const double u = r.u;
    r.x = x_.empty() ? static_cast<double>(r.segment) + u
                     : (u == 1.0 ? x_[r.segment + 1] : x_[r.segment] + u * (x_[r.segment + 1] - x_[r.segment]));
    return r;
  }

 private:
  const batch& batch_;
  std::size_t curve_ = 0;
  std::uint64_t row_ = 0;
  values<double> x_;  // the current curve's abscissae, where it has them
};

class csv_writer final : public sample_sink {
 public:
  csv_writer(const batch& b, int derivatives, byte_writer out)
      : cursor_(b), write_(std::move(out)), x_(abscissa_rows(b)) {
    for (const curve& c : b.curves) width_ = std::max(width_, c.components);
    std::string header = x_ ? "curve,x" : "curve,segment,u";
    for (const char* prefix : {"", "d", "dd"}) {
      if ((prefix[0] == 'd' && derivatives < 1) || (prefix[0] == 'd' && prefix[1] == 'd' && derivatives < 2)) break;
      for (std::uint32_t k = 0; k < width_; ++k) {
        // Functions of x have values y (y0, y1, ... with several components).
        if (x_) {
          header += width_ == 1 ? fmt::format(",{}y", prefix) : fmt::format(",{}y{}", prefix, k);
        } else {
          header += fmt::format(",{}{}", prefix, component_name[k]);
        }
      }
    }
    header += '\n';
    write_(header.data(), header.size());
  }

  void consume(std::uint64_t, std::uint64_t count, const sample_columns& c) override {
    auto out = std::back_inserter(buffer_);
    for (std::uint64_t i = 0; i < count; ++i) {
      const auto r = cursor_.next(c.parameters ? c.parameters + i : nullptr);
      if (x_) {
        fmt::format_to(out, "{},{}", r.curve, r.x);
      } else {
        fmt::format_to(out, "{},{},{}", r.curve, r.segment, r.u);
      }
      write_values(out, c.position[i], r.components);
      if (c.derivative) write_values(out, c.derivative[i], r.components);
      if (c.second) write_values(out, c.second[i], r.components);
      buffer_.push_back('\n');
      if (buffer_.size() > (1u << 20)) flush();
    }
    flush();
  }

 private:
  template <typename Out>
  void write_values(Out out, const glm::vec4& v, std::uint32_t n) {
    for (std::uint32_t k = 0; k < n; ++k) fmt::format_to(out, ",{}", v[k]);
    for (std::uint32_t k = n; k < width_; ++k) buffer_.push_back(',');
  }
  void flush() {
    write_(buffer_.data(), buffer_.size());
    buffer_.clear();
  }

  row_cursor cursor_;
  byte_writer write_;
  bool x_;
  std::uint32_t width_ = 1;
  std::string buffer_;
};

class npy_writer final : public sample_sink {
 public:
  npy_writer(const batch& b, int derivatives, byte_writer out)
      : cursor_(b), components_(b.curves[0].components), write_(std::move(out)), x_(abscissa_rows(b)) {
    const std::string header =
        npy_header(batch_layout(b).total_samples(), (x_ ? 2 : 3) + components_ * (1 + derivatives));
    write_(header.data(), header.size());
  }

  void consume(std::uint64_t, std::uint64_t count, const sample_columns& c) override {
    for (std::uint64_t i = 0; i < count; ++i) {
      const auto r = cursor_.next(c.parameters ? c.parameters + i : nullptr);
      buffer_.push_back(static_cast<float>(r.curve));
      if (x_) {
        buffer_.push_back(static_cast<float>(r.x));
      } else {
        buffer_.push_back(static_cast<float>(r.segment));
        buffer_.push_back(r.u);
      }
      for (const glm::vec4* column : {c.position, c.derivative, c.second}) {
        if (!column) continue;
        for (std::uint32_t k = 0; k < components_; ++k) buffer_.push_back(column[i][k]);
      }
      if (buffer_.size() > (1u << 18)) flush();
    }
    flush();
  }

 private:
  void flush() {
    write_(buffer_.data(), buffer_.size() * sizeof(float));
    buffer_.clear();
  }

  row_cursor cursor_;
  std::uint32_t components_;
  byte_writer write_;
  bool x_;
  std::vector<float> buffer_;
};

class dense_writer final : public sample_sink {
 public:
  dense_writer(const batch& b, std::vector<byte_writer> out, bool half)
      : components_(b.curves[0].components), rows_(dense_rows(b)), half_(half), write_(std::move(out)) {
    const std::string header = npy_header({b.curves.size(), rows_, components_}, half ? "<f2" : "<f4");
    for (const byte_writer& w : write_) w(header.data(), header.size());
  }

  // The rows come packed (format()): float32 rows go out as they are.
  row_format format() const override { return {components_}; }

  void consume(std::uint64_t first_row, std::uint64_t count, const sample_columns& c) override {
    for (std::size_t k = 0; k < write_.size(); ++k) {
      const float* values = c.packed[k];
      const std::uint64_t n = count * components_;
      if (!half_) {
        write_[k](values, n * sizeof(float));
        continue;
      }
      constexpr std::uint64_t piece = 1u << 18;
      for (std::uint64_t i = 0; i < n; i += piece) {
        const std::uint64_t m = std::min(piece, n - i);
        halves_.resize(m);
        for (std::uint64_t j = 0; j < m; ++j) {
          if (!to_half(values[i + j], halves_[j])) {
            const std::uint64_t row = first_row + (i + j) / components_;
            throw input_error(fmt::format("--dtype float16: curve {}, row {}{}: {} is beyond float16's range (65504)",
                                          row / rows_, row % rows_,
                                          k == 0   ? ""
                                          : k == 1 ? ", d/du"
                                                   : ", d2/du2",
                                          values[i + j]));
          }
        }
        write_[k](halves_.data(), m * sizeof(std::uint16_t));
      }
    }
  }

 private:
  // IEEE 754 binary16 of v, rounded to nearest (ties to even); false beyond its largest finite
  // value (65504, and what rounds to it).
  static bool to_half(float v, std::uint16_t& out) {
    const auto bits = std::bit_cast<std::uint32_t>(v);
    const auto sign = static_cast<std::uint16_t>((bits >> 16) & 0x8000u);
    const std::uint32_t magnitude = bits & 0x7fffffffu;
    if (magnitude >= 0x477ff000u) return false;  // 65520 and up round to infinity; NaN too
    if (magnitude < 0x38800000u) {               // below 2^-14: a subnormal half, steps of 2^-24
      out = static_cast<std::uint16_t>(sign | static_cast<std::uint16_t>(std::nearbyint(std::fabs(v) * 16777216.0f)));
      return true;
    }
    std::uint32_t h = ((magnitude >> 23) - 112) << 10 | ((magnitude >> 13) & 0x3ffu);
    const std::uint32_t rest = magnitude & 0x1fffu;
    if (rest > 0x1000u || (rest == 0x1000u && (h & 1u))) ++h;  // a carry moves into the exponent
    out = static_cast<std::uint16_t>(sign | h);
    return true;
  }

  std::uint32_t components_;
  std::uint64_t rows_;
  bool half_;
  std::vector<byte_writer> write_;
  std::vector<std::uint16_t> halves_;
};

}  // namespace

std::uint64_t dense_rows(const batch& b) {
  const std::uint64_t rows = b.curves[0].sample_count();
  for (std::size_t i = 1; i < b.curves.size(); ++i) {
    const curve& c = b.curves[i];
    if (c.sample_count() != rows) {
      throw input_error(
          fmt::format("--dense: curve {} has {} rows, curve 0 has {}: a dense array needs one row count "
                      "(write the table instead)",
                      i, c.sample_count(), rows));
    }
    if (c.components != b.curves[0].components) {
      throw input_error(
          fmt::format("--dense: curve {} has {} component{}, curve 0 has {}: a dense array needs one "
                      "component count",
                      i, c.components, c.components == 1 ? "" : "s", b.curves[0].components));
    }
  }
  return rows;
}

std::unique_ptr<sample_sink> make_dense_writer(const batch& b, int derivatives, std::vector<byte_writer> out,
                                               bool float16) {
  if (out.size() != static_cast<std::size_t>(derivatives) + 1) {
    throw error("internal error: a dense output needs one writer per array");
  }
  return std::make_unique<dense_writer>(b, std::move(out), float16);
}

std::unique_ptr<sample_sink> make_table_writer(const batch& b, table_format format, int derivatives, byte_writer out) {
  if (format == table_format::csv) return std::make_unique<csv_writer>(b, derivatives, std::move(out));
  return std::make_unique<npy_writer>(b, derivatives, std::move(out));
}

progress_sink::progress_sink(sample_sink& inner, std::uint64_t total, const char* label, std::FILE* out)
    : inner_(inner), total_(total), label_(label), out_(out), start_(std::chrono::steady_clock::now()), last_(start_) {}

progress_sink::~progress_sink() {
  if (shown_) std::fputs("\r\033[K", out_);
}

void progress_sink::consume(std::uint64_t first_row, std::uint64_t count, const sample_columns& columns) {
  inner_.consume(first_row, count, columns);
  done_ = first_row + count;
  if (!out_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ < std::chrono::milliseconds(200)) return;
  last_ = now;
  show(done_, false);
}

void progress_sink::finish() {
  if (shown_) show(done_, true);  // a job done before the first line needs no last one
  shown_ = false;
}

void progress_sink::show(std::uint64_t done, bool final) {
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = seconds > 0 ? static_cast<double>(done) / seconds : 0;
  std::string tail;
  if (final) {
    tail = fmt::format(", {:.3g} M samples/s, {:.1f} s", rate / 1e6, seconds);
  } else if (rate > 0) {
    tail = fmt::format(", {:.3g} M samples/s, {:.0f} s left", rate / 1e6,
                       std::ceil(static_cast<double>(total_ - std::min(done, total_)) / rate));
  }
  fmt::print(out_, "\r\033[K{}: {:5.1f}% ({} of {} samples{}){}", label_,
             total_ ? 100.0 * static_cast<double>(done) / static_cast<double>(total_) : 100.0, done, total_, tail,
             final ? "\n" : "");
  std::fflush(out_);
  shown_ = true;
}

}  // namespace vkinterp::cli
