#pragma once
// Moving frames along curves: the unit tangent, a Frenet or a rotation-minimizing frame (double
// reflection, Wang, Juettler, Zheng and Liu, "Computation of Rotation Minimizing Frames", 2008),
// curvature and torsion, at every sample row of a batch (docs/FRAMES.md, docs/MATH.md section 16).

#include <atomic>
#include <cstdint>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "vkinterp/batch.hpp"

namespace vkinterp {

class evaluator;

enum class frame_type : std::uint8_t {
  // Rotation-minimizing: each frame is the one before it carried along the curve without turning
  // about the tangent (double reflection: exact for rotation-free motion between samples up to
  // O(h^4) per step).
  rotation_minimizing,
  // Frenet: normal toward the centre of curvature, binormal T x N. Undefined where the curve is
  // straight (the part of r'' across the tangent is below 1e-5 of the curve's largest |r''|); such rows take the frame
  // of the row before them turned onto
  // their tangent, or, before the first defined row, the first defined frame (docs/FRAMES.md).
  frenet,
};

struct frame_options {
  frame_type type = frame_type::rotation_minimizing;
  // The reference a curve's first normal is taken from: its part perpendicular to the first
  // tangent. (0, 0, 0): +z. Where the reference lies within 0.06 degrees of the first tangent,
  // the coordinate axis least aligned with the tangent is taken instead. Rotation-minimizing
  // frames only (Frenet frames follow the curvature).
  glm::vec3 up{0, 0, 0};
  // Closed curves: spread the angle by which the carried frame misses the first one after a lap
  // over the lap, in proportion to the distance along it, so that the last frame meets the first.
  bool close_loops = false;
  // A turn about the tangent added along each curve, in radians, in proportion to the distance
  // along its rows (the whole turn at its last row; with close_loops on a closed curve, along
  // the whole loop, back to its first row).
  double twist = 0;
  const std::atomic<bool>* cancel = nullptr;
  // Host threads carrying the frames, a curve each at a time; 0: one per hardware thread.
  unsigned threads = 0;
};

// One row per sample row of the batch, in the rows' order (batch_layout). The frame is the
// rotation whose columns are (tangent, normal, binormal): it takes the local axes x, y and z to
// the tangent, the normal and the binormal, so that a profile in the local y-z plane (a
// sweep's: its (p, q) at p N + q B) lies across the curve. A 2-component curve lies in z = 0.
// Rotation-minimizing frames, distances, twist and the closing of loops follow the rows' order:
// for samples at parameters out of order ("at", "at_x" unsorted) only the Frenet frames,
// curvature and torsion mean anything.
struct curve_frames {
  std::vector<glm::vec3> position;
  std::vector<glm::vec3> tangent, normal, binormal;
  // Curvature |r' x r''| / |r'|^3 and torsion (r' x r'') . r''' / |r' x r''|^2, per unit
  // length (of the curve's abscissa parameter where it has abscissae: the same values, as
  // both are intrinsic). Torsion is 0 where the Frenet frame is undefined, and on a 2-component curve.
  std::vector<float> curvature, torsion;
  // Row k of curve c is first[c] + k; first.back() is the row count.
  std::vector<std::uint64_t> first;
  double wall_seconds = 0;
};

// The frames of every row of `b`, from the positions and the first and second derivatives `e`
// evaluates (two evaluations: the rows, and two rows a segment for the third derivative, which
// is constant on every segment of every family). Throws input_error naming the curve when one
// has other than 2 or 3 components, as evaluate() does for an invalid batch.
curve_frames compute_frames(evaluator& e, const batch& b, const frame_options& options = {});

// The frame of row `row` as a 3 x 3 matrix (columns tangent, normal, binormal) and as a unit
// quaternion (x, y, z, w), the sign chosen so that consecutive rows of a curve lie in the same
// hemisphere (w >= 0 at each curve's first row): slerp between neighbours takes the short way.
glm::mat3 frame_matrix(const curve_frames& f, std::uint64_t row);
std::vector<glm::vec4> frame_quaternions(const curve_frames& f);

}  // namespace vkinterp
