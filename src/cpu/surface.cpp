// CPU twin of shaders/surface.comp: the same operations in the same order, compiled without FMA
// contraction, and the scalar CPU surface engine that runs it over every sample.
#include <algorithm>
#include <bit>
#include <cmath>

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

// One sample of the patch whose 16 vectors start at g.
sample_out evaluate_patch(const glm::vec4* g, float u, float v, int derivatives, bool normals) {
  // The orders the weights carry: normals need the first.
  const int orders = normals ? std::max(derivatives, 1) : derivatives;
  const bool first = orders >= 1, second = orders >= 2;
  const detail::cpu::weights bu = hermite_weights(u, orders), bv = hermite_weights(v, orders);
  glm::vec4 q[4], qd[4], qdd[4];
  for (int b = 0; b < 4; ++b) {
    const glm::vec4* r = g + 4 * b;
    q[b] = combine(bu.w, r[0], r[1], r[2], r[3]);
    if (first) qd[b] = combine(bu.dw, r[0], r[1], r[2], r[3]);
    if (second) qdd[b] = combine(bu.ddw, r[0], r[1], r[2], r[3]);
  }
  sample_out s{};
  s.position = combine(bv.w, q[0], q[1], q[2], q[3]);
  if (first) {
    s.su = combine(bv.w, qd[0], qd[1], qd[2], qd[3]);
    s.sv = combine(bv.dw, q[0], q[1], q[2], q[3]);
  }
  if (second) {
    s.suu = combine(bv.w, qdd[0], qdd[1], qdd[2], qdd[3]);
    s.suv = combine(bv.dw, qd[0], qd[1], qd[2], qd[3]);
    s.svv = combine(bv.ddw, q[0], q[1], q[2], q[3]);
  }
  if (normals) {
    if (!unit(cross3(s.su, s.sv), s.normal)) {
      // d/du + d/dv of Su x Sv: the limit direction at a pole or a cusp.
      glm::vec4 suu = s.suu, suv = s.suv, svv = s.svv;
      if (!second) {
        const glm::vec4 ddu = hermite_weights(u, 2).ddw, ddv = hermite_weights(v, 2).ddw;
        glm::vec4 e[4];
        for (int b = 0; b < 4; ++b) {
          const glm::vec4* r = g + 4 * b;
          e[b] = combine(ddu, r[0], r[1], r[2], r[3]);
        }
        suu = combine(bv.w, e[0], e[1], e[2], e[3]);
        suv = combine(bv.dw, qd[0], qd[1], qd[2], qd[3]);
        svv = combine(ddv, q[0], q[1], q[2], q[3]);
      }
      const glm::vec4 f = cross3(suu, s.sv) + cross3(s.su, suv) + cross3(suv, s.sv) + cross3(s.su, svv);
      if (!unit(f, s.normal)) s.normal = glm::vec4(0.0f, 0.0f, 1.0f, 0.0f);
    }
  }
  return s;
}

class cpu_surface_engine final : public surface_engine {
 public:
  std::string name() const override { return "cpu reference"; }

 protected:
  void run(const detail::surface_job& job, surface_samples& out) override {
    const int d = job.options.derivatives;
    const bool normals = job.options.normals;
    for (std::size_t index = 0; index < job.resolved.size(); ++index) {
      const detail::resolved_surface& r = job.resolved[index];
      std::uint64_t row = job.first[index];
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
        for (const glm::uvec4& p : r.pairs) {
          const glm::vec4* g = r.geometry.data() + (std::uint64_t{p.y} * r.pu + p.x) * detail::patch_vectors;
          store(evaluate_patch(g, std::bit_cast<float>(p.z), std::bit_cast<float>(p.w), d, normals));
        }
        continue;
      }
      for (std::uint64_t gr = 0; gr < r.rows; ++gr) {
        detail::throw_if_cancelled(job.options.cancel);
        const auto i = std::min(static_cast<std::uint32_t>(gr / r.sv), r.pv - 1);
        const float v = r.parameters[r.su + 1 + (gr - std::uint64_t{i} * r.sv)];
        for (std::uint64_t gc = 0; gc < r.cols; ++gc) {
          const auto j = std::min(static_cast<std::uint32_t>(gc / r.su), r.pu - 1);
          const float u = r.parameters[gc - std::uint64_t{j} * r.su];
          const glm::vec4* g = r.geometry.data() + (std::uint64_t{i} * r.pu + j) * detail::patch_vectors;
          store(evaluate_patch(g, u, v, d, normals));
        }
      }
    }
  }
};

}  // namespace

std::unique_ptr<surface_engine> make_cpu_surface_engine() {
  return std::make_unique<cpu_surface_engine>();
}

}  // namespace vkinterp
