// CPU twin of shaders/surface.comp: the same operations in the same order, compiled without FMA
// contraction, and the scalar CPU surface engine that runs it over every sample.
#include <algorithm>
#include <atomic>
#include <bit>
#include <cmath>
#include <exception>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

#include <fmt/format.h>

#include <glm/vec4.hpp>

#include "colour/image_jobs.hpp"
#include "cpu/segment.hpp"
#include "surface/surface_job.hpp"

namespace vkinterp {

namespace {

using detail::cpu::combine;
using detail::cpu::hermite_weights;

glm::vec4 cross3(const glm::vec4& a, const glm::vec4& b) {
  return glm::vec4(a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x, 0.0f);
}

// n / |n| scaled by its largest component first, so that no square underflows; false where n is 0.
bool unit(glm::vec4 n, glm::vec4& out) {
  const float m = std::max(std::max(std::abs(n.x), std::abs(n.y)), std::abs(n.z));
  if (!(m > 0.0f)) return false;
  const glm::vec4 s = n / m;
  const float len = std::sqrt(s.x * s.x + s.y * s.y + s.z * s.z);
  out = s / len;
  out.w = 0.0f;
  return true;
}

struct sample_out {
  glm::vec4 position, su, sv, suu, suv, svv, normal;
};

// One sample of the patch whose 16 vectors start at g: summed along v for each column a, then
// along u, as shaders/surface.comp does.
// A patch summed along v for each of its four columns a (u0, u1, du0, du1): with the basis at v
// (w), its derivative (d) and its second (e; also for a degenerate normal). A grid's samples
// along one row of one patch share it, as in the kernel.
struct along_v {
  glm::vec4 w[4], d[4], e[4];
};

along_v sum_along_v(const glm::vec4* g, float v, int derivatives, bool normals) {
  // The orders the weights carry: normals need the first.
  const int orders = normals ? std::max(derivatives, 1) : derivatives;
  const detail::cpu::weights bv = hermite_weights(v, orders);
  const glm::vec4 ev = derivatives >= 2 ? bv.ddw : normals ? hermite_weights(v, 2).ddw : glm::vec4(0.0f);
  along_v a;
  for (int col = 0; col < 4; ++col) {
    a.w[col] = combine(bv.w, g[col], g[4 + col], g[8 + col], g[12 + col]);
    a.d[col] = orders >= 1 ? combine(bv.dw, g[col], g[4 + col], g[8 + col], g[12 + col]) : glm::vec4(0.0f);
    a.e[col] = derivatives >= 2 || normals ? combine(ev, g[col], g[4 + col], g[8 + col], g[12 + col]) : glm::vec4(0.0f);
  }
  return a;
}

// One sample at u of a patch summed along v, as shaders/surface.comp's emit().
sample_out evaluate_at(const along_v& a, float u, int derivatives, bool normals) {
  const int orders = normals ? std::max(derivatives, 1) : derivatives;
  const detail::cpu::weights bu = hermite_weights(u, orders);
  const glm::vec4(&w)[4] = a.w;
  const glm::vec4(&d)[4] = a.d;
  const glm::vec4(&e)[4] = a.e;
  sample_out s{};
  s.position = combine(bu.w, w[0], w[1], w[2], w[3]);
  if (orders >= 1) {
    s.su = combine(bu.dw, w[0], w[1], w[2], w[3]);
    s.sv = combine(bu.w, d[0], d[1], d[2], d[3]);
  }
  if (derivatives >= 2) {
    s.suu = combine(bu.ddw, w[0], w[1], w[2], w[3]);
    s.suv = combine(bu.dw, d[0], d[1], d[2], d[3]);
    s.svv = combine(bu.w, e[0], e[1], e[2], e[3]);
  }
  if (normals && !unit(cross3(s.su, s.sv), s.normal)) {
    // d/du + d/dv of Su x Sv: the limit direction at a pole or a cusp.
    const glm::vec4 suu = combine(hermite_weights(u, 2).ddw, w[0], w[1], w[2], w[3]);
    const glm::vec4 suv = combine(bu.dw, d[0], d[1], d[2], d[3]);
    const glm::vec4 svv = combine(bu.w, e[0], e[1], e[2], e[3]);
    const glm::vec4 f = cross3(suu, s.sv) + cross3(s.su, suv) + cross3(suv, s.sv) + cross3(s.su, svv);
    if (!unit(f, s.normal)) s.normal = glm::vec4(0.0f, 0.0f, 1.0f, 0.0f);
  }
  return s;
}

// Rows of one surface's output, [first, first + count): its grid rows, or its pairs.
struct work_item {
  std::size_t surface;
  std::uint64_t first, count;  // grid rows (or pairs) of the surface
  std::uint64_t row;           // the item's first output row in the job
};

class cpu_surface_engine final : public surface_engine {
 public:
  explicit cpu_surface_engine(unsigned threads) : threads_(std::max(1u, threads)) {}
  std::string name() const override {
    return threads_ == 1 ? "cpu reference" : fmt::format("cpu reference ({} threads)", threads_);
  }

 protected:
  void run(const detail::surface_job& job, surface_samples& out, surface_sink* sink) override {
    // Bands of about 64k samples, taken in turn by the threads.
    std::vector<work_item> items;
    for (std::size_t index = 0; index < job.resolved.size(); ++index) {
      const detail::resolved_surface& r = job.resolved[index];
      const std::uint64_t units = r.pairs.empty() ? r.rows : r.pairs.size();
      const std::uint64_t per_unit = r.pairs.empty() ? r.cols : 1;
      const std::uint64_t band = std::max<std::uint64_t>(1, (std::uint64_t{1} << 16) / per_unit);
      for (std::uint64_t first = 0; first < units; first += band)
        items.push_back({index, first, std::min(band, units - first), 0});
    }
    for (work_item& item : items) {
      const detail::resolved_surface& r = job.resolved[item.surface];
      item.row = job.first[item.surface] + item.first * (r.pairs.empty() ? r.cols : 1);
    }
    if (!sink) {
      run_items(job, items, 0, items.size(), out, 0);
      return;
    }
    // Streamed: a few bands a thread at a time into `out`, handed over in order.
    const std::size_t group = std::size_t{threads_} * 4;
    for (std::size_t begin = 0; begin < items.size(); begin += group) {
      const std::size_t end = std::min(items.size(), begin + group);
      const std::uint64_t first_row = items[begin].row;
      const std::uint64_t rows = (end < items.size() ? items[end].row : job.first.back()) - first_row;
      detail::size_results(out, rows, job.options);
      run_items(job, items, begin, end, out, first_row);
      const auto at = [](const std::vector<glm::vec4>& v) { return v.empty() ? nullptr : v.data(); };
      sink->consume(first_row, rows,
                    {at(out.position), at(out.su), at(out.sv), at(out.suu), at(out.suv), at(out.svv), at(out.normal)});
    }
  }

 private:
  // Items [begin, end) on the threads, row r of the job into row r - offset of `out`.
  void run_items(const detail::surface_job& job, const std::vector<work_item>& items, std::size_t begin,
                 std::size_t end, surface_samples& out, std::uint64_t offset) const {
    if (threads_ == 1 || end - begin == 1) {
      for (std::size_t k = begin; k < end; ++k) evaluate_item(job, items[k], out, offset);
      return;
    }
    std::atomic<std::size_t> next{begin};
    std::exception_ptr failure;
    std::mutex failure_mutex;
    const auto work = [&] {
      try {
        for (std::size_t k = next++; k < end; k = next++) evaluate_item(job, items[k], out, offset);
      } catch (...) {
        const std::lock_guard lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        next = end;
      }
    };
    // This thread works too, so that the items are done however few threads can be started.
    std::vector<std::thread> pool;
    for (unsigned t = 1; t < std::min<std::size_t>(threads_, end - begin); ++t) {
      try {
        pool.emplace_back(work);
      } catch (const std::system_error&) {
        break;
      }
    }
    work();
    for (std::thread& t : pool) t.join();
    if (failure) std::rethrow_exception(failure);
  }

  static void evaluate_item(const detail::surface_job& job, const work_item& item, surface_samples& out,
                            std::uint64_t offset) {
    detail::throw_if_cancelled(job.options.cancel);
    const int d = job.options.derivatives;
    const bool normals = job.options.normals;
    const detail::resolved_surface& r = job.resolved[item.surface];
    std::uint64_t row = item.row - offset;
    const auto store = [&](const sample_out& s) {
      out.position[row] = s.position;
      if (d >= 1) {
        out.su[row] = s.su;
        out.sv[row] = s.sv;
      }
      if (d >= 2) {
        out.suu[row] = s.suu;
        out.suv[row] = s.suv;
        out.svv[row] = s.svv;
      }
      if (normals) out.normal[row] = s.normal;
      ++row;
    };
    if (!r.pairs.empty()) {
      for (std::uint64_t k = item.first; k < item.first + item.count; ++k) {
        const glm::uvec4& p = r.pairs[k];
        const glm::vec4* g = r.geometry.data() + (std::uint64_t{p.y} * r.pu + p.x) * detail::patch_vectors;
        store(
            evaluate_at(sum_along_v(g, std::bit_cast<float>(p.w), d, normals), std::bit_cast<float>(p.z), d, normals));
      }
      return;
    }
    // The patch rows the band's grid rows lie in, made for it.
    const auto patch_row = [&](std::uint64_t gr) { return std::min(static_cast<std::uint32_t>(gr / r.sv), r.pv - 1); };
    const std::uint32_t i0 = patch_row(item.first), i1 = patch_row(item.first + item.count - 1);
    std::vector<glm::vec4> geometry(std::uint64_t{i1 - i0 + 1} * r.pu * detail::patch_vectors);
    r.patch_rows(i0, i1 - i0 + 1, geometry.data());
    for (std::uint64_t gr = item.first; gr < item.first + item.count; ++gr) {
      const std::uint32_t i = patch_row(gr);
      const float v = r.parameters[r.su + 1 + (gr - std::uint64_t{i} * r.sv)];
      for (std::uint32_t j = 0; j < r.pu; ++j) {
        const along_v a =
            sum_along_v(geometry.data() + (std::uint64_t{i - i0} * r.pu + j) * detail::patch_vectors, v, d, normals);
        // The patch's samples along the row; the last patch's include u = 1.
        const std::uint32_t count = j == r.pu - 1 ? r.su + 1 : r.su;
        for (std::uint32_t k = 0; k < count; ++k) store(evaluate_at(a, r.parameters[k], d, normals));
      }
    }
  }

  unsigned threads_;
};

}  // namespace

std::unique_ptr<surface_engine> make_cpu_surface_engine(unsigned threads) {
  return std::make_unique<cpu_surface_engine>(threads);
}

}  // namespace vkinterp
