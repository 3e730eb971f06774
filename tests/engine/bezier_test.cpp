// The cubic Bézier segment: its evaluation forms agree, the lecture's endpoint identities hold,
// subdivision reproduces the curve and the conversions round-trip.
#include <animcurve/engine/bezier.hpp>

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

namespace animcurve {
namespace {

const CubicBezier kCurve{{glm::dvec2(0.0, 1.0), glm::dvec2(0.7, 4.0), glm::dvec2(2.2, -2.0),
                          glm::dvec2(3.0, 0.5)}};
const CubicBezier kLoop{{glm::dvec2(0.0, 0.0), glm::dvec2(4.0, 3.0), glm::dvec2(-1.0, 3.0),
                         glm::dvec2(3.0, 0.0)}};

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

}  // namespace
}  // namespace animcurve
