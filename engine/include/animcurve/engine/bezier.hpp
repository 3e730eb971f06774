// The cubic Bézier segment — the one curve representation every channel is reduced to —
// with de Casteljau and Bernstein evaluation, derivatives, subdivision, and the conversions
// to it from B-spline and Catmull-Rom windows; and, for a segment in the (t, θ) plane, the one
// coordinate evaluation, the one inversion of t(u) and the monotonic-time test that channels,
// the Sampler's fitter and the plot all use. The power basis and Hermite forms are the
// lecture's (engine/lecture.hpp).
#pragma once

#include <array>
#include <utility>

#include <glm/vec2.hpp>

namespace animcurve {

// The geometry vector G: four 2D points (or point/tangent rows for Hermite) in (t, θ).
using Geometry = std::array<glm::dvec2, 4>;

// (1 − u)·a + u·b, and exactly a when a == b: a flat stretch of control values stays bit-exact
// (even at 1e30), and u = 0, u = 1 give the ends bit for bit. Inline, with the coordinate
// functions below: the Sampler's fitter evaluates them millions of times.
inline double mix(double a, double b, double u) {
  const double m = (1.0 - u) * a + u * b;  // computed first: the choice is a select, not a branch
  return a == b ? a : m;
}

// Control points V0..V3; V0 and V3 are on the curve, V1 and V2 are the handles.
struct CubicBezier {
  std::array<glm::dvec2, 4> v{};

  // Repeated linear interpolation by `mix` (numerically the most robust form).
  glm::dvec2 de_casteljau(double u) const;
  // Σ V_i C(3,i) u^i (1−u)^(3−i).
  glm::dvec2 bernstein(double u) const;
  glm::dvec2 d1(double u) const;  // Q'(u)
  glm::dvec2 d2(double u) const;  // Q''(u)
  glm::dvec2 d3() const;          // Q'''(u), constant for a cubic
  // The two halves [0, u] and [u, 1], each reparameterised to [0, 1].
  std::pair<CubicBezier, CubicBezier> split(double u) const;
  // The piece [u0, u1] reparameterised to [0, 1].
  CubicBezier sub(double u0, double u1) const;
  // The Bézier geometry vector G_b.
  Geometry geometry() const { return v; }
};

// One coordinate of a cubic Bézier with control values p0..p3 at u, by de Casteljau with `mix`:
// equal control values give exactly that value, u = 0 gives p0 and u = 1 gives p3.
inline double bezier_coordinate(double p0, double p1, double p2, double p3, double u) {
  const double a = mix(p0, p1, u), b = mix(p1, p2, u), c = mix(p2, p3, u);
  return mix(mix(a, b, u), mix(b, c, u), u);
}
// Its derivative with respect to u.
inline double bezier_coordinate_d1(double p0, double p1, double p2, double p3, double u) {
  const double s = 1.0 - u;
  return 3.0 * (s * s * (p1 - p0) + 2.0 * s * u * (p2 - p1) + u * u * (p3 - p2));
}

// The u with t(u) = t, t(u) = V(u).x, for a segment whose t(u) is monotonic non-decreasing on
// [0, 1]: 0 at or before V0.x, 1 at or after V3.x, otherwise Newton's method started from the
// chord and kept inside a shrinking bracket, bisecting whenever Newton would leave it, to full
// double precision (of the two adjacent doubles around the root, the one with the smaller
// residual).
double solve_time(const CubicBezier& b, double t);
// The same search inside the bracket [lo, hi] ⊆ [0, 1], started from its midpoint, for
// t(lo) ≤ t ≤ t(hi); outside, the bracket collapses onto the nearer end and it returns that
// end or its neighbouring double (after a longer search).
double solve_time(const CubicBezier& b, double t, double lo, double hi);

// Normalised handle widths of a segment in the (t, θ) plane: L1 = (t1 − t0)/Δ,
// L2 = (t3 − t2)/Δ, Δ = t3 − t0.
struct HandleWidths {
  double l1 = 0.0, l2 = 0.0;
};
HandleWidths handle_widths(const CubicBezier& b);
// True when t(u) of a segment with these (non-negative) widths is not monotonic: outside
// {L1 ≤ 1 and L2 ≤ 1} ∪ {L1² + L2² + L1·L2 − 2L1 − 2L2 + 1 ≤ 0}.
bool is_regressive(HandleWidths w);

// The Bézier segment of a window of four uniform B-spline de Boor points (the A-frames).
CubicBezier from_bspline(const Geometry& de_boor);
// The Bézier segment from C1 to C2 of a Catmull-Rom window C0..C3 with tension τ.
CubicBezier from_catmull_rom(const Geometry& c, double tension = 0.5);

}  // namespace animcurve
