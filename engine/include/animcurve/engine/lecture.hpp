// The seed lecture's helpers, kept to show its derivations and tested in tests/engine, but
// called by nothing outside engine/: the basis matrices and blending functions of
// Q(u) = T · M · G (T = [u³ u² u 1], M a 4×4 basis matrix, G the geometry vector), the power
// basis and Hermite forms of a Bézier segment, and the adaptive display of a segment as a
// polyline. <animcurve/animcurve.hpp> does not include this header:
// a program includes it by name. Matrices are glm::dmat4 (column-major storage);
// `basis_from_rows` builds one from the rows as the lecture prints them, and `row(M, i)`
// reads one back.
#pragma once

#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec4.hpp>

#include <animcurve/engine/bezier.hpp>
#include <animcurve/engine/continuity.hpp>

namespace animcurve {

// --- Basis matrices and blending functions --------------------------------------------------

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

// --- The power basis and the Hermite form of a Bézier segment -------------------------------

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

// --- Display as a polyline: the lecture's DisplayBezier and fixed-density sampling -----------
// Flatness is affine-dependent: transform the control points to screen space first.

struct DisplayOptions {
  // FlatEnough: (|V0V1| + |V1V2| + |V2V3|) / |V0V3| < 1 + epsilon.
  double epsilon = 1e-3;
  // Subdivision stops at this depth whatever the flatness (at most 2^max_depth chords).
  int max_depth = 16;
  // A chord shorter than this (absolute) counts as degenerate (V0 = V3): the segment is then
  // flat when its whole control polygon is shorter than this too.
  double degenerate_length = 1e-12;
};

// True when the control polygon is flat enough to be drawn as its chord.
bool flat_enough(const CubicBezier& b, const DisplayOptions& options = {});

// Appends the polyline of b to out: V0 first unless out already ends at V0, then each chord end.
void display_bezier(const CubicBezier& b, std::vector<glm::dvec2>& out,
                    const DisplayOptions& options = {});

// count + 1 points at u = k / count, k = 0..count; a count below 1 is taken as 1.
std::vector<glm::dvec2> sample_uniform(const CubicBezier& b, int count);

}  // namespace animcurve
