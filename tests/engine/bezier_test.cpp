// The cubic Bézier segment: its evaluation forms agree, the lecture's endpoint identities hold,
// subdivision reproduces the curve and the conversions round-trip; one coordinate is exact on
// flat stretches, the inversion of a monotonic t(u) agrees with a plain bisection written out
// here, and the regression test agrees with t'(u) sampled densely.
#include <animcurve/engine/bezier.hpp>
#include <animcurve/engine/lecture.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

namespace animcurve {
namespace {

const CubicBezier kCurve{
    {glm::dvec2(0.0, 1.0), glm::dvec2(0.7, 4.0), glm::dvec2(2.2, -2.0), glm::dvec2(3.0, 0.5)}};
const CubicBezier kLoop{
    {glm::dvec2(0.0, 0.0), glm::dvec2(4.0, 3.0), glm::dvec2(-1.0, 3.0), glm::dvec2(3.0, 0.0)}};

// The power-basis coefficients written out by hand from the Bernstein expansion, independent of
// the library's matrices.
glm::dvec2 power_form(const CubicBezier& b, double u) {
  const auto& v = b.v;
  const glm::dvec2 a = v[3] - 3.0 * v[2] + 3.0 * v[1] - v[0];
  const glm::dvec2 bb = 3.0 * v[2] - 6.0 * v[1] + 3.0 * v[0];
  const glm::dvec2 c = 3.0 * v[1] - 3.0 * v[0];
  return a * u * u * u + bb * u * u + c * u + v[0];
}

TEST(Bezier, DeCasteljauBernsteinPowerBasisAndMatrixFormAgree) {
  for (const CubicBezier& b : {kCurve, kLoop}) {
    for (int k = 0; k <= 50; ++k) {
      const double u = k / 50.0;
      const glm::dvec2 reference = b.de_casteljau(u);
      EXPECT_LE(glm::distance(b.bernstein(u), reference), 1e-13) << "u " << u;
      EXPECT_LE(glm::distance(power_form(b, u), reference), 1e-13) << "u " << u;
      EXPECT_LE(glm::distance(evaluate(bezier_basis(), b.geometry(), u), reference), 1e-13);
      EXPECT_LE(glm::distance(to_power(b)(u), reference), 1e-13) << "u " << u;
    }
  }
}

TEST(Bezier, EndpointsAreInterpolatedExactly) {
  EXPECT_EQ(kCurve.de_casteljau(0.0), kCurve.v[0]);
  EXPECT_EQ(kCurve.de_casteljau(1.0), kCurve.v[3]);
}

TEST(Bezier, LectureEndpointDerivativeIdentities) {
  for (const CubicBezier& b : {kCurve, kLoop}) {
    const auto& v = b.v;
    EXPECT_LE(glm::distance(b.d1(0.0), 3.0 * (v[1] - v[0])), 1e-14);
    EXPECT_LE(glm::distance(b.d1(1.0), 3.0 * (v[3] - v[2])), 1e-14);
    EXPECT_LE(glm::distance(b.d2(0.0), 6.0 * (v[0] - 2.0 * v[1] + v[2])), 1e-13);
    EXPECT_LE(glm::distance(b.d2(1.0), 6.0 * (v[1] - 2.0 * v[2] + v[3])), 1e-13);
  }
}

TEST(Bezier, DerivativesMatchTheMatrixFormAndCentralDifferences) {
  const double h = 1e-5;
  for (int k = 1; k < 10; ++k) {
    const double u = k / 10.0;
    const Geometry g = kCurve.geometry();
    EXPECT_LE(glm::distance(kCurve.d1(u), evaluate_d1(bezier_basis(), g, u)), 1e-13);
    EXPECT_LE(glm::distance(kCurve.d2(u), evaluate_d2(bezier_basis(), g, u)), 1e-12);
    const glm::dvec2 fd3 = (kCurve.d2(u + h) - kCurve.d2(u - h)) / (2.0 * h);
    EXPECT_LE(glm::distance(kCurve.d3(), fd3), 1e-8);
  }
}

TEST(Bezier, SplitHalvesReproduceTheCurve) {
  for (double at : {0.5, 0.2, 0.85}) {
    const auto [left, right] = kLoop.split(at);
    EXPECT_EQ(left.v[0], kLoop.v[0]);
    EXPECT_EQ(right.v[3], kLoop.v[3]);
    EXPECT_EQ(left.v[3], right.v[0]);
    for (int k = 0; k <= 20; ++k) {
      const double s = k / 20.0;
      EXPECT_LE(glm::distance(left.de_casteljau(s), kLoop.de_casteljau(s * at)), 1e-13);
      EXPECT_LE(glm::distance(right.de_casteljau(s), kLoop.de_casteljau(at + s * (1.0 - at))),
                1e-13);
    }
  }
}

TEST(Bezier, SubPieceReproducesTheCurveAndScalesItsDerivative) {
  const double u0 = 0.3, u1 = 0.7;
  const CubicBezier piece = kCurve.sub(u0, u1);
  for (int k = 0; k <= 20; ++k) {
    const double s = k / 20.0, u = u0 + s * (u1 - u0);
    EXPECT_LE(glm::distance(piece.de_casteljau(s), kCurve.de_casteljau(u)), 1e-13);
    EXPECT_LE(glm::distance(piece.d1(s), (u1 - u0) * kCurve.d1(u)), 1e-12);
  }
}

TEST(Bezier, PowerBasisRoundTrips) {
  const PowerCubic p = to_power(kLoop);
  const CubicBezier back = from_power(p);
  for (int i = 0; i < 4; ++i) {
    EXPECT_LE(glm::distance(back.v[i], kLoop.v[i]), 1e-14) << "V" << i;
  }
  const PowerCubic q{glm::dvec2(1.0, -2.0), glm::dvec2(0.5, 3.0), glm::dvec2(-1.0, 1.0),
                     glm::dvec2(2.0, 2.0)};
  const CubicBezier b = from_power(q);
  for (int k = 0; k <= 10; ++k) {
    EXPECT_LE(glm::distance(b.de_casteljau(k / 10.0), q(k / 10.0)), 1e-13);
  }
}

TEST(Bezier, HermiteFormRoundTripsAndMatchesTheHermiteBasis) {
  const HermiteForm h = to_hermite(kCurve);
  EXPECT_EQ(h.p1, kCurve.v[0]);
  EXPECT_EQ(h.p4, kCurve.v[3]);
  EXPECT_LE(glm::distance(h.r1, kCurve.d1(0.0)), 1e-14);
  EXPECT_LE(glm::distance(h.r4, kCurve.d1(1.0)), 1e-14);
  const CubicBezier back = from_hermite(h);
  for (int i = 0; i < 4; ++i) {
    EXPECT_LE(glm::distance(back.v[i], kCurve.v[i]), 1e-14) << "V" << i;
  }
  const Geometry gh = {h.p1, h.p4, h.r1, h.r4};
  for (int k = 0; k <= 10; ++k) {
    const double u = k / 10.0;
    EXPECT_LE(glm::distance(evaluate(hermite_basis(), gh, u), kCurve.de_casteljau(u)), 1e-13);
  }
}

TEST(Bezier, FromBSplineMatchesTheBSplineBasisOnTheWindow) {
  const Geometry de_boor = {glm::dvec2(0.0, 0.0), glm::dvec2(1.0, 3.0), glm::dvec2(2.0, -1.0),
                            glm::dvec2(3.5, 2.0)};
  const CubicBezier b = from_bspline(de_boor);
  for (int k = 0; k <= 20; ++k) {
    const double u = k / 20.0;
    EXPECT_LE(glm::distance(b.de_casteljau(u), evaluate(bspline_basis(), de_boor, u)), 1e-13);
    EXPECT_LE(glm::distance(b.d1(u), evaluate_d1(bspline_basis(), de_boor, u)), 1e-13);
  }
}

TEST(Bezier, FromCatmullRomMatchesTheCatmullRomBasis) {
  const Geometry c = {glm::dvec2(-1.0, 2.0), glm::dvec2(0.0, 0.0), glm::dvec2(1.5, 3.0),
                      glm::dvec2(3.0, 1.0)};
  for (double tau : {0.5, 0.2, 1.0}) {
    const CubicBezier b = from_catmull_rom(c, tau);
    for (int k = 0; k <= 20; ++k) {
      const double u = k / 20.0;
      EXPECT_LE(glm::distance(b.de_casteljau(u), evaluate(catmull_rom_basis(tau), c, u)), 1e-13)
          << "tau " << tau << " u " << u;
    }
  }
  // The default is the lecture's τ = 1/2.
  EXPECT_LE(glm::distance(from_catmull_rom(c).v[1], c[1] + (c[2] - c[0]) / 6.0), 1e-15);
}

// ---- One coordinate, and the inversion of a monotonic t(u) ------------------------------------

// t(u) in the Bernstein form, written out independently of the library's de Casteljau.
double bernstein_x(const CubicBezier& b, double u) {
  const double s = 1.0 - u;
  return s * s * s * b.v[0].x + 3.0 * s * s * u * b.v[1].x + 3.0 * s * u * u * b.v[2].x +
         u * u * u * b.v[3].x;
}

// The reference inversion: plain bisection on the Bernstein t(u) until the bracket is two
// adjacent doubles, then the end with the smaller residual.
double bisect_time(const CubicBezier& b, double t) {
  double lo = 0.0, hi = 1.0;
  while (true) {
    const double mid = 0.5 * (lo + hi);
    if (!(mid > lo && mid < hi)) break;
    (bernstein_x(b, mid) < t ? lo : hi) = mid;
  }
  return std::abs(bernstein_x(b, lo) - t) <= std::abs(bernstein_x(b, hi) - t) ? lo : hi;
}

// A segment in the (t, θ) plane from its key times and normalised handle widths.
CubicBezier timed(double t0, double t3, double l1, double l2, double y0 = 0.0, double y3 = 1.0) {
  const double d = t3 - t0;
  return CubicBezier{{glm::dvec2(t0, y0), glm::dvec2(t0 + l1 * d, y0 + 0.5),
                      glm::dvec2(t3 - l2 * d, y3 - 0.5), glm::dvec2(t3, y3)}};
}

struct NamedSegment {
  std::string name;
  CubicBezier b;
};

// Monotonic segments that are hard to invert, each with why.
std::vector<NamedSegment> inversion_cases() {
  // Just inside the boundary of the monotonic region on the ray L1 = 2·L2 (where keep-ratio
  // repairs to): t'(u) nearly touches zero inside, a near cube-root kink of u(t). On the ray
  // L1 = r·L2 the boundary is at L2 = (√r + r + 1)/(r² + r + 1).
  const double l2 = (std::sqrt(2.0) + 3.0) / 7.0 * (1.0 - 1e-5);
  return {
      {"thirds (t linear in u)", timed(0.0, 1.0, 1.0 / 3.0, 1.0 / 3.0)},
      {"ordinary", timed(0.2, 1.7, 0.1, 0.6)},
      {"zero-width handles: t'(0) = t'(1) = 0", timed(0.0, 2.0, 0.0, 0.0)},
      {"full-width handles: t'(1/2) = 0", timed(-1.0, 1.0, 1.0, 1.0)},
      {"bold S: L1 > 1 inside the region", timed(0.0, 1.0, 1.1, 0.3)},
      {"keep-ratio boundary: t' nearly 0 inside", timed(0.0, 1.0, 2.0 * l2, l2)},
      {"keep-start corner", timed(0.0, 1.0, 4.0 / 3.0 * (1.0 - 1e-9), 1.0 / 3.0)},
      {"times near 1e6", timed(1e6, 1e6 + 0.7, 0.25, 0.5)},
      {"a segment 1e-9 long", timed(3.0, 3.0 + 1e-9, 0.3, 0.3)},
  };
}

TEST(BezierInversion, RoundTripsAgainstADenseBisection) {
  for (const NamedSegment& c : inversion_cases()) {
    const CubicBezier& b = c.b;
    const double t0 = b.v[0].x, t3 = b.v[3].x;
    const double ulp = std::abs(t3) * std::numeric_limits<double>::epsilon();
    double previous = 0.0;
    for (int k = 1; k < 2000; ++k) {
      const double t = t0 + (t3 - t0) * k / 2000.0;
      const double u = solve_time(b, t);
      const double reference = bisect_time(b, t);
      ASSERT_GE(u, 0.0) << c.name;
      ASSERT_LE(u, 1.0) << c.name;
      // As close to t as the best double the bisection found, to rounding of t(u).
      const double residual = std::abs(bernstein_x(b, u) - t);
      EXPECT_LE(residual, std::abs(bernstein_x(b, reference) - t) + 4.0 * ulp)
          << c.name << " t " << t;
      // And the same u where u(t) is well conditioned (t'(u) not near zero).
      const double dt = 3.0 * std::abs(t3 - t0);
      if (std::abs(bezier_coordinate_d1(b.v[0].x, b.v[1].x, b.v[2].x, b.v[3].x, reference)) >
          1e-3 * dt) {
        EXPECT_NEAR(u, reference, 1e-12 + 1e3 * ulp / (t3 - t0)) << c.name << " t " << t;
      }
      // u(t) is monotonic.
      EXPECT_GE(u, previous) << c.name << " t " << t;
      previous = u;
    }
  }
}

TEST(BezierInversion, EndsAreExact) {
  for (const NamedSegment& c : inversion_cases()) {
    const CubicBezier& b = c.b;
    const double t0 = b.v[0].x, t3 = b.v[3].x;
    EXPECT_EQ(solve_time(b, t0), 0.0) << c.name;
    EXPECT_EQ(solve_time(b, t3), 1.0) << c.name;
    EXPECT_EQ(solve_time(b, t0 - 1.0), 0.0) << c.name;
    EXPECT_EQ(solve_time(b, t3 + 1.0), 1.0) << c.name;
    EXPECT_EQ(solve_time(b, -std::numeric_limits<double>::infinity()), 0.0) << c.name;
    EXPECT_EQ(solve_time(b, std::numeric_limits<double>::infinity()), 1.0) << c.name;
    // One double inside either end: t(u) within rounding of it (u may round to the end
    // itself where t′ vanishes there or the end is the nearest), and on the right side.
    const double ulp = std::abs(t3) * std::numeric_limits<double>::epsilon();
    const double after_start = solve_time(b, std::nextafter(t0, t3));
    const double before_end = solve_time(b, std::nextafter(t3, t0));
    EXPECT_LE(std::abs(bernstein_x(b, after_start) - std::nextafter(t0, t3)), 4.0 * ulp) << c.name;
    EXPECT_LE(std::abs(bernstein_x(b, before_end) - std::nextafter(t3, t0)), 4.0 * ulp) << c.name;
    EXPECT_LT(after_start, 0.5) << c.name;
    EXPECT_GT(before_end, 0.5) << c.name;
  }
}

TEST(BezierInversion, BracketedSearchStaysInsideItsBracket) {
  for (const NamedSegment& c : inversion_cases()) {
    const CubicBezier& b = c.b;
    const double t0 = b.v[0].x, t3 = b.v[3].x;
    const double ulp = std::abs(t3) * std::numeric_limits<double>::epsilon();
    for (double lo : {0.0, 0.25, 0.5}) {
      for (double hi : {0.6, 0.75, 1.0}) {
        const double ta = bernstein_x(b, lo), tb = bernstein_x(b, hi);
        for (int k = 0; k <= 64; ++k) {
          const double t = ta + (tb - ta) * k / 64.0;
          const double u = solve_time(b, t, lo, hi);
          ASSERT_GE(u, lo) << c.name;
          ASSERT_LE(u, hi) << c.name;
          EXPECT_LE(std::abs(bernstein_x(b, u) - t),
                    std::abs(bernstein_x(b, bisect_time(b, t)) - t) + 4.0 * ulp)
              << c.name << " [" << lo << ", " << hi << "] t " << t;
        }
        // Times outside the bracket's: its nearer end, to the last double (t(u) may round
        // non-monotonically there); at its ends' times, a u whose time is exactly that.
        EXPECT_NEAR(solve_time(b, t0 - 1.0, lo, hi), lo, 1e-15) << c.name;
        EXPECT_NEAR(solve_time(b, t3 + 1.0, lo, hi), hi, 1e-15) << c.name;
        const auto& v = b.v;
        for (double end : {lo, hi}) {
          const double t_end = bezier_coordinate(v[0].x, v[1].x, v[2].x, v[3].x, end);
          const double u = solve_time(b, t_end, lo, hi);
          EXPECT_EQ(bezier_coordinate(v[0].x, v[1].x, v[2].x, v[3].x, u), t_end) << c.name;
        }
      }
    }
  }
}

TEST(BezierCoordinate, FlatStretchesAreBitExact) {
  // Values whose (1 − u)·a + u·a rounds away from a for some u: the flat stretch must not.
  for (double a : {0.1, 1.0 / 3.0, -851728.17, 1e30, -2.5e-300, 7.0}) {
    EXPECT_EQ(mix(a, a, 0.0), a);
    EXPECT_EQ(mix(a, a, 1.0), a);
    for (int k = 0; k <= 1000; ++k) {
      const double u = k / 1000.0;
      ASSERT_EQ(mix(a, a, u), a) << a << " u " << u;
      ASSERT_EQ(bezier_coordinate(a, a, a, a, u), a) << a << " u " << u;
      ASSERT_EQ(bezier_coordinate_d1(a, a, a, a, u), 0.0) << a << " u " << u;
      // The same through the vector forms and subdivision.
      const CubicBezier flat{
          {glm::dvec2(0.0, a), glm::dvec2(0.3, a), glm::dvec2(0.8, a), glm::dvec2(1.0, a)}};
      ASSERT_EQ(flat.de_casteljau(u).y, a) << a << " u " << u;
      const CubicBezier piece = flat.sub(0.5 * u, u);
      for (const glm::dvec2& v : piece.v) ASSERT_EQ(v.y, a) << a << " u " << u;
    }
  }
}

TEST(BezierCoordinate, EndsAreTheEndValuesBitForBit) {
  for (const CubicBezier& b : {kCurve, kLoop, timed(1e6, 1e6 + 0.1, 0.2, 0.4, 0.1, 1e30)}) {
    for (int axis = 0; axis < 2; ++axis) {
      const double p0 = b.v[0][axis], p1 = b.v[1][axis], p2 = b.v[2][axis], p3 = b.v[3][axis];
      EXPECT_EQ(bezier_coordinate(p0, p1, p2, p3, 0.0), p0);
      EXPECT_EQ(bezier_coordinate(p0, p1, p2, p3, 1.0), p3);
    }
  }
}

TEST(BezierCoordinate, AgreesWithTheCurveAndItsDerivative) {
  for (const CubicBezier& b : {kCurve, kLoop}) {
    for (int k = 0; k <= 50; ++k) {
      const double u = k / 50.0;
      for (int axis = 0; axis < 2; ++axis) {
        const double p0 = b.v[0][axis], p1 = b.v[1][axis], p2 = b.v[2][axis], p3 = b.v[3][axis];
        EXPECT_NEAR(bezier_coordinate(p0, p1, p2, p3, u), power_form(b, u)[axis], 1e-13);
        // Q'(u) of the Bernstein form differentiated by hand.
        const double s = 1.0 - u;
        const double d = -3.0 * s * s * p0 + (3.0 * s * s - 6.0 * s * u) * p1 +
                         (6.0 * s * u - 3.0 * u * u) * p2 + 3.0 * u * u * p3;
        EXPECT_NEAR(bezier_coordinate_d1(p0, p1, p2, p3, u), d, 1e-12);
      }
    }
  }
}

// ---- The monotonic-time region --------------------------------------------------------------

TEST(BezierRegression, HandleWidthsAreNormalisedByTheSegment) {
  const CubicBezier b{
      {glm::dvec2(2.0, 0.0), glm::dvec2(2.5, 9.0), glm::dvec2(5.0, -9.0), glm::dvec2(6.0, 1.0)}};
  const HandleWidths w = handle_widths(b);
  EXPECT_DOUBLE_EQ(w.l1, 0.5 / 4.0);
  EXPECT_DOUBLE_EQ(w.l2, 1.0 / 4.0);
}

TEST(BezierRegression, AgreesWithTheSignOfTPrimeSampledDensely) {
  // t'(u)/3 of the normalised segment is the quadratic Bernstein polynomial with coefficients
  // L1, 1 − L1 − L2, L2; regressive exactly where it dips below zero on [0, 1]. Points within a
  // whisker of the boundary are left out (the grid of u cannot decide them).
  int checked = 0;
  for (int i = 0; i <= 60; ++i) {
    for (int j = 0; j <= 60; ++j) {
      const double l1 = i / 30.0, l2 = j / 30.0;
      double lowest = std::numeric_limits<double>::infinity();
      for (int k = 0; k <= 4000; ++k) {
        const double u = k / 4000.0, s = 1.0 - u;
        lowest = std::min(lowest, s * s * l1 + 2.0 * u * s * (1.0 - l1 - l2) + u * u * l2);
      }
      if (std::abs(lowest) < 1e-6) continue;
      EXPECT_EQ(is_regressive({l1, l2}), lowest < 0.0) << l1 << ", " << l2;
      ++checked;
    }
  }
  EXPECT_GT(checked, 3000);
}

}  // namespace
}  // namespace animcurve
