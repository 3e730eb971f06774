// Basis matrices, geometry vectors and blending functions of the lecture:
//   Q(u) = T · M · G   with T = [u³ u² u 1], M a 4×4 basis matrix and G the geometry vector.
// Matrices are glm::dmat4 (column-major storage); `basis_from_rows` builds one from the rows
// as the lecture prints them, and `row(M, i)` reads one back.
#pragma once

#include <array>

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

namespace animcurve {

// The geometry vector G: four 2D points (or point/tangent rows for Hermite) in (t, θ).
using Geometry = std::array<glm::dvec2, 4>;

// Builds a matrix from its four rows, top to bottom, as written in the lecture.
glm::dmat4 basis_from_rows(const glm::dvec4& r0, const glm::dvec4& r1, const glm::dvec4& r2,
                           const glm::dvec4& r3);
// Row i (0-based) of a matrix, as written in the lecture.
glm::dvec4 row(const glm::dmat4& m, int i);

// The Hermite constraint matrix: rows are Q(0), Q(1), Q'(0), Q'(1) expressed in T.
// M_h is its inverse.
glm::dmat4 hermite_constraints();
// M_h: geometry vector G_h = [P1, P4, R1, R4].
glm::dmat4 hermite_basis();
// M_hb: G_h = M_hb · G_b, from R1 = 3(P2 − P1) and R4 = 3(P4 − P3).
glm::dmat4 bezier_to_hermite();
// M_b = M_h · M_hb: geometry vector G_b = [P1, P2, P3, P4].
glm::dmat4 bezier_basis();
// Uniform cubic B-spline, 1/6 [...]: geometry vector = four consecutive de Boor points.
glm::dmat4 bspline_basis();
// Catmull-Rom with tension τ (D_i = τ (C_{i+1} − C_{i−1})); τ = 0.5 is the lecture's 1/2 [...].
// Geometry vector = C_{i−1}, C_i, C_{i+1}, C_{i+2}; the segment runs from C_i to C_{i+1}.
glm::dmat4 catmull_rom_basis(double tension = 0.5);

// T = [u³ u² u 1] and its derivatives [3u² 2u 1 0], [6u 2 0 0].
glm::dvec4 power_row(double u);
glm::dvec4 power_row_d1(double u);
glm::dvec4 power_row_d2(double u);

// The blending functions B(u) = T · M: the weight of each geometry-vector entry at u.
glm::dvec4 blending(const glm::dmat4& basis, double u);

// Q(u) = T · M · G and its first two derivatives with respect to u.
glm::dvec2 evaluate(const glm::dmat4& basis, const Geometry& g, double u);
glm::dvec2 evaluate_d1(const glm::dmat4& basis, const Geometry& g, double u);
glm::dvec2 evaluate_d2(const glm::dmat4& basis, const Geometry& g, double u);

}  // namespace animcurve
