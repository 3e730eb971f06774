// Continuity at the joint of two segments: C0 (points coincide), G1 (velocities have the same
// direction), C1 (velocities coincide), C2 (second derivatives coincide too), with the jumps; the
// one near-equality rule of joints and seams (a channel's loop seam is a joint of the channel
// with itself).
#pragma once

#include <string_view>

#include <glm/vec2.hpp>

#include <animcurve/engine/bezier.hpp>

namespace animcurve {

// Ordered: each class implies the ones before it.
enum class Continuity { discontinuous, C0, G1, C1, C2 };

std::string_view to_string(Continuity c);

struct JointReport {
  Continuity continuity = Continuity::discontinuous;
  double position_jump = 0.0;  // |B(0) − A(1)|
  double d1_jump = 0.0;        // |B'(0) − A'(1)|
  double d2_jump = 0.0;        // |B''(0) − A''(1)|
};

// The one near-equality rule of joints and seams: x and y agree when |x − y| ≤ tol ·
// max(1, |x|, |y|) (relative, absolute below 1). An infinity (a vertical tangent) agrees only
// with itself, NaN with nothing.
bool nearly_equal(double x, double y, double tol);

// Classifies the joint where segment a ends and segment b starts. Vectors agree by the same
// rule in the largest-component norm: their largest component difference is within tol · max(1,
// largest component magnitude of either side), infinite components agreeing only when equal.
// G1: the velocities differ, neither agrees with zero, |a × b| ≤ tol · |a| · |b| and a · b > 0.
JointReport classify_joint(const CubicBezier& a, const CubicBezier& b, double tol = 1e-9);

// The same from the one-sided values: position, first and second derivative left and right.
JointReport classify_joint(glm::dvec2 p_left, glm::dvec2 d1_left, glm::dvec2 d2_left,
                           glm::dvec2 p_right, glm::dvec2 d1_right, glm::dvec2 d2_right,
                           double tol = 1e-9);

}  // namespace animcurve
