#include <animcurve/engine/bezier.hpp>
#include <animcurve/engine/lecture.hpp>

#include <cmath>

namespace animcurve {

namespace {

// (1 − u)·a + u·b per coordinate rather than a + u·(b − a): exact at both ends, so u = 0 and
// u = 1 return the endpoints bit for bit, and exact where the two agree.
glm::dvec2 mix(const glm::dvec2& a, const glm::dvec2& b, double u) {
  return {animcurve::mix(a.x, b.x, u), animcurve::mix(a.y, b.y, u)};
}

// The blossom (polar form) of the cubic: de Casteljau with a different parameter per level.
// blossom(u, u, u) is the curve point; blossom(u0, u0, u1) etc. are the control points of the
// piece [u0, u1], which makes `sub` and `split` one construction.
glm::dvec2 blossom(const std::array<glm::dvec2, 4>& v, double u1, double u2, double u3) {
  const glm::dvec2 a = mix(v[0], v[1], u1);
  const glm::dvec2 b = mix(v[1], v[2], u1);
  const glm::dvec2 c = mix(v[2], v[3], u1);
  const glm::dvec2 d = mix(a, b, u2);
  const glm::dvec2 e = mix(b, c, u2);
  return mix(d, e, u3);
}

// Newton's method on t(u) − t from u inside the bracket [lo, hi], which shrinks with every
// step (t(u) is non-decreasing): a Newton step that would leave it, or a zero derivative, is
// replaced by bisection. Ends when the residual is zero or the bracket is down to adjacent
// doubles; after 200 steps (a t outside the bracket when lo = 0) the best of lo, hi and u.
double newton_bracketed(const CubicBezier& b, double t, double lo, double hi, double u) {
  const double t0 = b.v[0].x, t1 = b.v[1].x, t2 = b.v[2].x, t3 = b.v[3].x;
  const double bottom = lo, top = hi;
  const auto residual = [&](double x) {
    return std::abs(bezier_coordinate(t0, t1, t2, t3, x) - t);
  };
  for (int iter = 0; iter < 200; ++iter) {
    const double f = bezier_coordinate(t0, t1, t2, t3, u) - t;
    if (f == 0.0) return u;
    if (f < 0.0)
      lo = u;
    else
      hi = u;
    const double d = bezier_coordinate_d1(t0, t1, t2, t3, u);
    double next = d > 0.0 ? u - f / d : lo - 1.0;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (next == u || next <= lo || next >= hi) {
      // The bracket is down to adjacent doubles: the end with the smaller residual (on a tie
      // the lower, unless only the upper is still the bracket's own end: t beyond t(hi)).
      const double flo = residual(lo), fhi = residual(hi);
      if (flo == fhi) return hi == top && lo != bottom ? hi : lo;
      return flo < fhi ? lo : hi;
    }
    u = next;
  }
  const double flo = residual(lo), fhi = residual(hi), fu = residual(u);
  if (flo <= fhi && flo <= fu) return lo;
  return fhi <= fu ? hi : u;
}

}  // namespace

double solve_time(const CubicBezier& b, double t) {
  const double t0 = b.v[0].x, t3 = b.v[3].x;
  if (t <= t0) return 0.0;
  if (t >= t3) return 1.0;
  return newton_bracketed(b, t, 0.0, 1.0, (t - t0) / (t3 - t0));
}

double solve_time(const CubicBezier& b, double t, double lo, double hi) {
  // No test of the ends first (two more evaluations for every call of the Sampler's fitter,
  // whose times are inside): a t outside makes the bracket collapse onto the nearer end.
  return newton_bracketed(b, t, lo, hi, 0.5 * (lo + hi));
}

HandleWidths handle_widths(const CubicBezier& b) {
  const double delta = b.v[3].x - b.v[0].x;
  return {(b.v[1].x - b.v[0].x) / delta, (b.v[3].x - b.v[2].x) / delta};
}

// With the segment normalised to t0 = 0, t3 = 1, the time derivative is
//   t'(u) / 3 = (1−u)² L1 + 2u(1−u)(1 − L1 − L2) + u² L2,
// non-negative on [0, 1] exactly inside {L1 ≤ 1, L2 ≤ 1} ∪ {L1² + L2² + L1 L2 − 2L1 − 2L2 + 1 ≤ 0}
// (docs/channels.md).
bool is_regressive(HandleWidths w) {
  if (w.l1 <= 1.0 && w.l2 <= 1.0) return false;
  const double q = w.l1 * w.l1 + w.l2 * w.l2 + w.l1 * w.l2 - 2.0 * w.l1 - 2.0 * w.l2 + 1.0;
  return q > 0.0;
}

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
  return from_hermite(HermiteForm{c[1], c[2], tension * (c[2] - c[0]), tension * (c[3] - c[1])});
}

}  // namespace animcurve
