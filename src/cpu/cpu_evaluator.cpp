// The scalar CPU reference back end: the same chunking and packing as the GPU, then the CPU
// twins of the shaders, one thread.
#include <algorithm>
#include <span>
#include <vector>

#include "core/abscissae.hpp"
#include "core/chunking.hpp"
#include "core/evaluator_support.hpp"
#include "cpu/segment.hpp"
#include "vkinterp/error.hpp"
#include "vkinterp/evaluator.hpp"

namespace vkinterp {

namespace {

// Memory one CPU chunk uses by default: large enough to amortise the packing, small enough to
// stay near the caches.
constexpr std::uint64_t cpu_chunk_budget = 8ull << 20;

class cpu_evaluator final : public evaluator {
 public:
  std::string name() const override { return "cpu reference"; }

 protected:
  std::vector<std::vector<float>> solve_natural(const batch& b, const std::vector<std::size_t>& curves,
                                                const eval_options& options) override {
    std::vector<std::vector<float>> out;
    std::vector<glm::vec4> points, tangents, scratch;
    std::vector<float> x;
    for (std::size_t ci : curves) {
      detail::throw_if_cancelled(options);
      const curve& c = b.curves[ci];
      const std::uint64_t n = c.point_count();
      points.resize(n);
      tangents.resize(n);
      scratch.resize(n);
      detail::copy_points(c.points.data(), c.components, n, points.data());
      const detail::cpu::natural_ends e = detail::natural_ends_of(c);
      if (c.uses_abscissae()) {  // the slopes dy/dx, on x rounded as the kernels take it
        const values<double> xd = detail::abscissae(c);
        x.resize(xd.size());
        for (std::size_t i = 0; i < xd.size(); ++i) x[i] = static_cast<float>(xd[i]);
      }
      const float* xs = c.uses_abscissae() ? x.data() : nullptr;
      if (detail::solved_in_blocks(n)) {
        detail::cpu::natural_in_blocks(points.data(), xs, n, c.closed, e, tangents.data());
      } else if (xs) {
        detail::cpu::natural_slopes(points.data(), xs, static_cast<std::uint32_t>(n), c.closed, e, tangents.data(),
                                    scratch.data());
      } else {
        detail::cpu::natural_tangents(points.data(), static_cast<std::uint32_t>(n), c.closed,
                                      e.clamped[0] ? e.values : nullptr, tangents.data(), scratch.data());
      }
      std::vector<float> t(n * c.components);
      for (std::uint64_t i = 0; i < n; ++i) {
        for (std::uint32_t k = 0; k < c.components; ++k) t[i * c.components + k] = tangents[i][k];
      }
      out.push_back(std::move(t));
    }
    return out;
  }

  void run(const batch& b, const detail::prepared_inputs& prepared, const eval_options& options,
           sample_sink& sink) override {
    const batch_layout layout(b);
    detail::capacity_limits limits;
    limits.budget_bytes = options.memory_budget ? options.memory_budget : cpu_chunk_budget;
    limits.max_elements = std::uint64_t{1} << 31;
    limits.max_entries = std::uint64_t{1} << 31;
    limits.max_chunk_segments = options.max_chunk_segments;
    const int d = options.derivatives;
    const sample_destination dest = sink.destination(layout.total_samples());
    const bool direct = dest.position && (d < 1 || dest.derivative) && (d < 2 || dest.second);

    for (const detail::run& r : detail::split_runs(b)) {
      const detail::chunk_capacity cap = detail::compute_capacity(r, d, limits);
      table_.resize(cap.entries);
      at_.resize(r.explicit_samples() ? cap.entries : 0);
      curves_.resize(2 * cap.curves);
      points_.resize(cap.points);
      point_data_.resize(cap.points);
      abscissae_.resize(cap.points);
      params_.resize(4 * cap.curves);
      position_.resize(direct ? 0 : cap.samples);
      first_.resize(!direct && d >= 1 ? cap.samples : 0);
      second_.resize(!direct && d >= 2 ? cap.samples : 0);

      detail::chunk_planner planner(b, layout, r, cap);
      detail::chunk c;
      while (planner.next(c)) {
        detail::throw_if_cancelled(options);
        // Explicit rows carry their parameters; the table order is by kernel, so packing also
        // gives them in row order.
        if (r.explicit_samples()) row_parameters_.resize(c.samples);
        const detail::kernel_ranges ranges = detail::pack_chunk(
            b, prepared, r, c,
            {table_.data(), at_.data(), curves_.data(), points_.data(), point_data_.data(), params_.data(),
             abscissae_.data(), r.explicit_samples() ? row_parameters_.data() : nullptr});
        const detail::cpu::chunk_output out =
            direct ? detail::cpu::chunk_output{dest.position + c.first_row,
                                               d >= 1 ? dest.derivative + c.first_row : nullptr,
                                               d >= 2 ? dest.second + c.first_row : nullptr}
                   : detail::cpu::chunk_output{position_.data(), d >= 1 ? first_.data() : nullptr,
                                               d >= 2 ? second_.data() : nullptr};
        for (std::size_t k = 0; k < detail::kernel_count; ++k) {
          if (ranges.begin[k] == ranges.end[k]) continue;
          detail::cpu::chunk_view in;
          in.table = table_.data();
          in.at = at_.data();
          in.curves = curves_.data();
          in.points = points_.data();
          in.point_data = point_data_.data();
          in.params = params_.data();
          in.abscissae = abscissae_.data();
          in.table_begin = ranges.begin[k];
          in.table_count = ranges.end[k] - ranges.begin[k];
          in.samples_per_segment = r.samples_per_segment;
          in.derivatives = d;
          detail::cpu::kernels[k](in, out);
        }
        const sample_parameter* parameters = r.explicit_samples() ? row_parameters_.data() : nullptr;
        sink.consume(c.first_row, c.samples, {out.position, out.first, out.second, parameters});
        ++stats_.chunks;
      }
      stats_.buffer_bytes = std::max(stats_.buffer_bytes, detail::capacity_bytes(cap, r.explicit_samples(), d));
    }
  }

 private:
  std::vector<glm::uvec4> table_;
  std::vector<sample_parameter> at_, row_parameters_;
  std::vector<glm::uvec4> curves_;
  std::vector<glm::vec4> points_, point_data_, params_, position_, first_, second_;
  std::vector<float> abscissae_;
};

}  // namespace

std::unique_ptr<evaluator> make_cpu_evaluator() {
  return std::make_unique<cpu_evaluator>();
}

}  // namespace vkinterp
