// Basis matrices against the lecture's printed entries and the relations between them.
#include <animcurve/engine/lecture.hpp>

#include <gtest/gtest.h>

#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>
#include <glm/matrix.hpp>

namespace animcurve {
namespace {

using Rows = double[4][4];

// Every entry equal to the lecture's, written here literally as the lecture prints it.
void expect_rows(const glm::dmat4& m, const Rows& expected, double scale = 1.0) {
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      EXPECT_DOUBLE_EQ(row(m, r)[c], expected[r][c] * scale) << "row " << r << " column " << c;
    }
  }
}

void expect_identity(const glm::dmat4& m) {
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      EXPECT_NEAR(row(m, r)[c], r == c ? 1.0 : 0.0, 1e-14) << "row " << r << " column " << c;
    }
  }
}

TEST(Basis, RowsAreReadBackAsWritten) {
  const glm::dmat4 m =
      basis_from_rows({1, 2, 3, 4}, {5, 6, 7, 8}, {9, 10, 11, 12}, {13, 14, 15, 16});
  EXPECT_EQ(row(m, 0), glm::dvec4(1, 2, 3, 4));
  EXPECT_EQ(row(m, 3), glm::dvec4(13, 14, 15, 16));
  // Row 1 times column 2 in the lecture's sense: T · M picks columns.
  EXPECT_EQ((glm::dvec4(0, 1, 0, 0) * m), glm::dvec4(5, 6, 7, 8));
}

TEST(Basis, HermiteConstraintsAreTheLecturesMatrix) {
  const Rows lecture = {{0, 0, 0, 1}, {1, 1, 1, 1}, {0, 0, 1, 0}, {3, 2, 1, 0}};
  expect_rows(hermite_constraints(), lecture);
}

TEST(Basis, HermiteBasisIsTheLecturesMatrixAndInvertsTheConstraints) {
  const Rows lecture = {{2, -2, 1, 1}, {-3, 3, -2, -1}, {0, 0, 1, 0}, {1, 0, 0, 0}};
  expect_rows(hermite_basis(), lecture);
  expect_identity(hermite_basis() * hermite_constraints());
  expect_identity(hermite_constraints() * hermite_basis());
}

TEST(Basis, BezierToHermiteIsTheLecturesMatrix) {
  const Rows lecture = {{1, 0, 0, 0}, {0, 0, 0, 1}, {-3, 3, 0, 0}, {0, 0, -3, 3}};
  expect_rows(bezier_to_hermite(), lecture);
}

TEST(Basis, BezierBasisIsTheLecturesMatrixAndTheHermiteProduct) {
  const Rows lecture = {{-1, 3, -3, 1}, {3, -6, 3, 0}, {-3, 3, 0, 0}, {1, 0, 0, 0}};
  expect_rows(bezier_basis(), lecture);
  expect_rows(hermite_basis() * bezier_to_hermite(), lecture);
}

TEST(Basis, BSplineBasisIsTheLecturesMatrix) {
  const Rows lecture = {{-1, 3, -3, 1}, {3, -6, 3, 0}, {-3, 0, 3, 0}, {1, 4, 1, 0}};
  expect_rows(bspline_basis(), lecture, 1.0 / 6.0);
}

TEST(Basis, CatmullRomHalfTensionIsTheLecturesMatrix) {
  const Rows lecture = {{-1, 3, -3, 1}, {2, -5, 4, -1}, {-1, 0, 1, 0}, {0, 2, 0, 0}};
  expect_rows(catmull_rom_basis(0.5), lecture, 0.5);
  expect_rows(catmull_rom_basis(), lecture, 0.5);
}

TEST(Basis, CatmullRomInterpolatesWithTangentsTauTimesTheNeighbourChord) {
  const Geometry c = {glm::dvec2(0.0, 1.0), glm::dvec2(1.0, 3.0), glm::dvec2(2.5, -1.0),
                      glm::dvec2(4.0, 2.0)};
  for (double tau : {0.0, 0.25, 0.5, 0.8, 1.3}) {
    const glm::dmat4 m = catmull_rom_basis(tau);
    EXPECT_LE(glm::distance(evaluate(m, c, 0.0), c[1]), 1e-14);
    EXPECT_LE(glm::distance(evaluate(m, c, 1.0), c[2]), 1e-14);
    EXPECT_LE(glm::distance(evaluate_d1(m, c, 0.0), tau * (c[2] - c[0])), 1e-14) << "tau " << tau;
    EXPECT_LE(glm::distance(evaluate_d1(m, c, 1.0), tau * (c[3] - c[1])), 1e-14) << "tau " << tau;
  }
}

TEST(Basis, BezierAndBSplineBlendingFunctionsArePartitionsOfUnity) {
  for (const glm::dmat4& m : {bezier_basis(), bspline_basis()}) {
    for (int k = 0; k <= 100; ++k) {
      const double u = k / 100.0;
      const glm::dvec4 b = blending(m, u);
      EXPECT_NEAR(b[0] + b[1] + b[2] + b[3], 1.0, 1e-14) << "u " << u;
      for (int i = 0; i < 4; ++i) {
        EXPECT_GE(b[i], -1e-15) << "u " << u << " weight " << i;
      }
    }
  }
}

TEST(Basis, BezierBlendingFunctionsAreTheBernsteinPolynomials) {
  for (int k = 0; k <= 20; ++k) {
    const double u = k / 20.0, s = 1.0 - u;
    const glm::dvec4 b = blending(bezier_basis(), u);
    EXPECT_NEAR(b[0], s * s * s, 1e-14);
    EXPECT_NEAR(b[1], 3.0 * u * s * s, 1e-14);
    EXPECT_NEAR(b[2], 3.0 * u * u * s, 1e-14);
    EXPECT_NEAR(b[3], u * u * u, 1e-14);
  }
}

TEST(Basis, HermiteEvaluationMeetsItsConstraints) {
  const Geometry g = {glm::dvec2(1.0, 2.0), glm::dvec2(4.0, -1.0), glm::dvec2(3.0, 0.5),
                      glm::dvec2(-2.0, 6.0)};
  const glm::dmat4 m = hermite_basis();
  EXPECT_EQ(evaluate(m, g, 0.0), g[0]);
  EXPECT_EQ(evaluate(m, g, 1.0), g[1]);
  EXPECT_EQ(evaluate_d1(m, g, 0.0), g[2]);
  EXPECT_EQ(evaluate_d1(m, g, 1.0), g[3]);
}

TEST(Basis, DerivativesMatchCentralDifferences) {
  const Geometry g = {glm::dvec2(0.0, 0.0), glm::dvec2(1.0, 5.0), glm::dvec2(2.0, -3.0),
                      glm::dvec2(3.0, 1.0)};
  const glm::dmat4 m = bezier_basis();
  const double h = 1e-6;
  for (double u : {0.1, 0.5, 0.9}) {
    const glm::dvec2 fd1 = (evaluate(m, g, u + h) - evaluate(m, g, u - h)) / (2.0 * h);
    const glm::dvec2 fd2 = (evaluate_d1(m, g, u + h) - evaluate_d1(m, g, u - h)) / (2.0 * h);
    EXPECT_LE(glm::distance(evaluate_d1(m, g, u), fd1), 1e-6) << "u " << u;
    EXPECT_LE(glm::distance(evaluate_d2(m, g, u), fd2), 1e-6) << "u " << u;
  }
}

}  // namespace
}  // namespace animcurve
