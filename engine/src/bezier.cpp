#include <animcurve/engine/bezier.hpp>

namespace animcurve {

namespace {

// (1 − u)·a + u·b rather than a + u·(b − a): exact at both ends, so u = 0 and u = 1 return
// the endpoints bit for bit.
glm::dvec2 lerp(const glm::dvec2& a, const glm::dvec2& b, double u) {
  return (1.0 - u) * a + u * b;
}

// The blossom (polar form) of the cubic: de Casteljau with a different parameter per level.
// blossom(u, u, u) is the curve point; blossom(u0, u0, u1) etc. are the control points of the
// piece [u0, u1], which makes `sub` and `split` one construction.
glm::dvec2 blossom(const std::array<glm::dvec2, 4>& v, double u1, double u2, double u3) {
  const glm::dvec2 a = lerp(v[0], v[1], u1);
  const glm::dvec2 b = lerp(v[1], v[2], u1);
  const glm::dvec2 c = lerp(v[2], v[3], u1);
  const glm::dvec2 d = lerp(a, b, u2);
  const glm::dvec2 e = lerp(b, c, u2);
  return lerp(d, e, u3);
}

}  // namespace

glm::dvec2 CubicBezier::de_casteljau(double u) const { return blossom(v, u, u, u); }

glm::dvec2 CubicBezier::bernstein(double u) const {
  const double s = 1.0 - u;
  return s * s * s * v[0] + 3.0 * u * s * s * v[1] + 3.0 * u * u * s * v[2] + u * u * u * v[3];
}

glm::dvec2 CubicBezier::d1(double u) const {
  // The derivative is the quadratic Bézier of the scaled control-polygon edges.
  const double s = 1.0 - u;
  return 3.0 * (s * s * (v[1] - v[0]) + 2.0 * u * s * (v[2] - v[1]) + u * u * (v[3] - v[2]));
}

glm::dvec2 CubicBezier::d2(double u) const {
  return 6.0 * ((1.0 - u) * (v[0] - 2.0 * v[1] + v[2]) + u * (v[1] - 2.0 * v[2] + v[3]));
}

glm::dvec2 CubicBezier::d3() const { return 6.0 * (v[3] - 3.0 * v[2] + 3.0 * v[1] - v[0]); }

std::pair<CubicBezier, CubicBezier> CubicBezier::split(double u) const {
  return {sub(0.0, u), sub(u, 1.0)};
}

CubicBezier CubicBezier::sub(double u0, double u1) const {
  return CubicBezier{{blossom(v, u0, u0, u0), blossom(v, u0, u0, u1), blossom(v, u0, u1, u1),
                      blossom(v, u1, u1, u1)}};
}

PowerCubic to_power(const CubicBezier& b) {
  // C = M_b · G_b, row by row.
  const auto& v = b.v;
  return PowerCubic{-v[0] + 3.0 * v[1] - 3.0 * v[2] + v[3], 3.0 * v[0] - 6.0 * v[1] + 3.0 * v[2],
                    -3.0 * v[0] + 3.0 * v[1], v[0]};
}

CubicBezier from_power(const PowerCubic& p) {
  // G_b = M_b⁻¹ · C.
  return CubicBezier{{p.d, p.d + p.c / 3.0, p.d + (2.0 * p.c + p.b) / 3.0, p.a + p.b + p.c + p.d}};
}

HermiteForm to_hermite(const CubicBezier& b) {
  // G_h = M_hb · G_b: R1 = 3(P2 − P1), R4 = 3(P4 − P3).
  return HermiteForm{b.v[0], b.v[3], 3.0 * (b.v[1] - b.v[0]), 3.0 * (b.v[3] - b.v[2])};
}

CubicBezier from_hermite(const HermiteForm& h) {
  return CubicBezier{{h.p1, h.p1 + h.r1 / 3.0, h.p4 - h.r4 / 3.0, h.p4}};
}

CubicBezier from_bspline(const Geometry& p) {
  // The A-frames: the inner handles divide the de Boor leg P1P2 in thirds, and the endpoints
  // sit on the midpoints between neighbouring thirds — V0 = (P0 + 4P1 + P2)/6,
  // V3 = (P1 + 4P2 + P3)/6. Written as a point plus differences so that equal de Boor points
  // give exactly that point (a flat stretch stays bit-exact) and neighbouring windows compute
  // their shared joint with the same expression.
  const glm::dvec2 v0 = p[1] + ((p[0] - p[1]) + (p[2] - p[1])) / 6.0;
  const glm::dvec2 v1 = p[1] + (p[2] - p[1]) / 3.0;
  const glm::dvec2 v2 = p[2] + (p[1] - p[2]) / 3.0;
  const glm::dvec2 v3 = p[2] + ((p[1] - p[2]) + (p[3] - p[2])) / 6.0;
  return CubicBezier{{v0, v1, v2, v3}};
}

CubicBezier from_catmull_rom(const Geometry& c, double tension) {
  return from_hermite(
      HermiteForm{c[1], c[2], tension * (c[2] - c[0]), tension * (c[3] - c[1])});
}

}  // namespace animcurve
