// The cubic Bézier segment — the one curve representation every channel is reduced to —
// with de Casteljau and Bernstein evaluation, derivatives, subdivision, and the conversions
// between it and the power basis, the Hermite form, B-spline and Catmull-Rom windows.
#pragma once

#include <array>
#include <utility>

#include <glm/vec2.hpp>

#include <animcurve/engine/basis.hpp>

namespace animcurve {

// Control points V0..V3; V0 and V3 are on the curve, V1 and V2 are the handles.
struct CubicBezier {
  std::array<glm::dvec2, 4> v{};

  // Repeated linear interpolation (numerically the most robust form).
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

// Power basis Q(u) = a u³ + b u² + c u + d (the rows of C = M · G).
struct PowerCubic {
  glm::dvec2 a{}, b{}, c{}, d{};
  glm::dvec2 operator()(double u) const { return ((a * u + b) * u + c) * u + d; }
};

// Hermite form: endpoints P1, P4 and endpoint tangents R1, R4 (derivatives with respect to u).
struct HermiteForm {
  glm::dvec2 p1{}, p4{}, r1{}, r4{};
};

PowerCubic to_power(const CubicBezier& b);
CubicBezier from_power(const PowerCubic& p);
HermiteForm to_hermite(const CubicBezier& b);
CubicBezier from_hermite(const HermiteForm& h);

// The Bézier segment of a window of four uniform B-spline de Boor points (the A-frames).
CubicBezier from_bspline(const Geometry& de_boor);
// The Bézier segment from C1 to C2 of a Catmull-Rom window C0..C3 with tension τ.
CubicBezier from_catmull_rom(const Geometry& c, double tension = 0.5);

}  // namespace animcurve
