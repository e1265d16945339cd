#pragma once
// Arc length and samples equally spaced along a curve. Every family is a cubic in u on each
// segment, so F' is a quadratic, recovered exactly from its values at u = 0, 1/2 and 1. Those
// derivatives come from the back end's own kernels; the integration of the speed |F'(u)|
// (adaptive Gauss-Legendre in double, which also copes with the kinks of |F'| at cusps and turning
// points) and the inversion are host code shared by both back ends.

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include <glm/vec4.hpp>

#include "vkinterp/curve.hpp"
#include "vkinterp/samples.hpp"

namespace vkinterp::detail {

inline constexpr int arc_nodes_per_segment = 3;

// Where the kernels must evaluate d/du for curve c: u = 0, 1/2, 1 of every segment.
std::vector<sample_parameter> arc_length_nodes(const curve& c);

struct arc_table {
  std::vector<std::array<double, 12>> derivative;  // per segment: F'(u) = a u^2 + b u + c, 4 components each
  std::vector<double> cumulative;                  // arc length at each segment's start, and the total
  std::uint32_t components = 1;
  double tolerance = 0;  // absolute, of each segment's quadrature
  double length = 0;
  double error_bound = 0;
};

// Curve c moved so that its first point is the origin, where that leaves its derivative as it is
// (every family but a matrix whose weights do not sum to 1): the kernels' float32 derivatives
// then carry rounding errors of the curve's own size, not of its distance from the origin.
curve moved_to_origin(curve c);

// The table of curve c (as moved_to_origin gives it) from the derivatives at its nodes (in
// arc_length_nodes order). Its error bound adds to the quadrature's estimate the rounding of
// the float32 derivatives: relative to each value, and per segment a few ULPs of the largest
// coordinate the segment reads.
arc_table build_arc_table(const curve& c, const glm::vec4* derivatives);

// The parameters of `count` samples equally spaced in arc length, first and last at the ends,
// placed a range of rows at a time: a curve may ask for a billion, and its rows are placed chunk
// by chunk as they are evaluated, never all held. Sample k lies at arc length L k / (count - 1);
// its segment is the last whose start is at most that (a zero-length segment is never chosen),
// and u solves the integral from the segment's start to u equals the rest. Each segment is cut
// into the intervals its adaptive quadrature accepted, where the speed is smooth, and those into
// steps of about a few samples each; within a step, a cubic guess of u(s) and Newton's method on
// a 5-point Gauss-Legendre integral from the step's start. The rows of a range do not depend on
// where the range starts.
// A point of a segment where samples are placed from: s is the arc length from the segment's
// start, speed |F'(u)|.
struct arc_node {
  double u, s, speed;
};

class arc_placer {
 public:
  arc_placer(const curve& c, const arc_table& table, std::uint32_t count);
  void place(std::uint64_t first, std::uint64_t end, sample_parameter* out) const;
  // The segment and u (in double) at arc length `target` from the curve's start, clamped to
  // the curve.
  std::pair<std::uint64_t, double> at_length(double target) const;

 private:
  static constexpr std::uint64_t no_segment = ~std::uint64_t{0};
  struct cursor {  // where the previous target was found: later ones are found from there
    std::uint64_t segment = no_segment;
    std::vector<arc_node> nodes;  // that segment's steps
    std::size_t step = 0;
  };
  std::pair<std::uint64_t, double> locate(double target, cursor& at) const;
  const arc_table* table_;
  std::uint64_t segments_;
  std::uint32_t count_;
};

}  // namespace vkinterp::detail
