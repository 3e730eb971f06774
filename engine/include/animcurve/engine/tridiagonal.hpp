// Tridiagonal systems, solved as in the lecture by forward elimination and back substitution,
// their cyclic (periodic) variant, and from them the derivatives D_i of C2 interpolating
// splines: natural (second derivative zero at both ends) and periodic (closed curves, loops).
#pragma once

#include <span>
#include <vector>

#include <glm/vec2.hpp>

namespace animcurve {

// Solves   sub[i]·x[i−1] + diag[i]·x[i] + sup[i]·x[i+1] = rhs[i]   for i = 0..n−1
// (sub[0] and sup[n−1] are ignored). Requires a non-singular, elimination-stable system
// (diagonally dominant, as all of ours are). n = rhs.size(); sub, diag and sup have n entries
// each. Returns an empty vector for n = 0 and when the lengths differ.
std::vector<glm::dvec2> solve_tridiagonal(std::span<const double> sub, std::span<const double> diag,
                                          std::span<const double> sup,
                                          std::span<const glm::dvec2> rhs);

// The cyclic variant: row 0 also has sub[0]·x[n−1] and row n−1 has sup[n−1]·x[0]
// (Sherman–Morrison on top of the plain solve). Works for every n ≥ 1: for n = 2 both couplings
// of a row act on the other unknown and add up, for n = 1 all three act on x0.
std::vector<glm::dvec2> solve_cyclic_tridiagonal(std::span<const double> sub,
                                                 std::span<const double> diag,
                                                 std::span<const double> sup,
                                                 std::span<const glm::dvec2> rhs);

// Natural C2 interpolating spline through C_0..C_m: the D_i of the lecture's system
//   [2 1; 1 4 1; …; 1 4 1; 1 2] D = [3(C1−C0); 3(C2−C0); …; 3(Cm−Cm−2); 3(Cm−Cm−1)].
// One point gives D_0 = 0.
std::vector<glm::dvec2> natural_c2_derivatives(std::span<const glm::dvec2> c);

// Periodic C2 spline through C_0..C_n, closed by the phantoms C_{n+1} = C_0 + shift and
// C_{−1} = C_n − shift (shift = 0 for a closed curve, (L, 0) for a loop of length L):
//   D_{i−1} + 4 D_i + D_{i+1} = 3 (C_{i+1} − C_{i−1}) for every i, indices cyclic.
std::vector<glm::dvec2> periodic_c2_derivatives(std::span<const glm::dvec2> c,
                                                glm::dvec2 shift = {0.0, 0.0});

}  // namespace animcurve
