#include <animcurve/engine/lecture.hpp>

namespace animcurve {

glm::dmat4 basis_from_rows(const glm::dvec4& r0, const glm::dvec4& r1, const glm::dvec4& r2,
                           const glm::dvec4& r3) {
  // GLM stores columns, the lecture prints rows: transpose of the column-built matrix.
  glm::dmat4 m(0.0);
  const glm::dvec4 rows[4] = {r0, r1, r2, r3};
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) {
      m[c][r] = rows[r][c];
    }
  }
  return m;
}

glm::dvec4 row(const glm::dmat4& m, int i) { return {m[0][i], m[1][i], m[2][i], m[3][i]}; }

glm::dmat4 hermite_constraints() {
  // Q(0), Q(1), Q'(0), Q'(1) are T(0), T(1), T'(0), T'(1) applied to C = M_h · G_h.
  return basis_from_rows(power_row(0.0), power_row(1.0), power_row_d1(0.0), power_row_d1(1.0));
}

glm::dmat4 hermite_basis() {
  return basis_from_rows({2, -2, 1, 1}, {-3, 3, -2, -1}, {0, 0, 1, 0}, {1, 0, 0, 0});
}

glm::dmat4 bezier_to_hermite() {
  return basis_from_rows({1, 0, 0, 0}, {0, 0, 0, 1}, {-3, 3, 0, 0}, {0, 0, -3, 3});
}

glm::dmat4 bezier_basis() {
  return basis_from_rows({-1, 3, -3, 1}, {3, -6, 3, 0}, {-3, 3, 0, 0}, {1, 0, 0, 0});
}

glm::dmat4 bspline_basis() {
  return basis_from_rows({-1, 3, -3, 1}, {3, -6, 3, 0}, {-3, 0, 3, 0}, {1, 4, 1, 0}) / 6.0;
}

glm::dmat4 catmull_rom_basis(double tension) {
  // M_h times the map C_{i−1..i+2} → [C_i, C_{i+1}, τ(C_{i+1} − C_{i−1}), τ(C_{i+2} − C_i)],
  // multiplied out so that τ = 0.5 gives the lecture's entries exactly.
  const double t = tension;
  return basis_from_rows({-t, 2.0 - t, t - 2.0, t}, {2.0 * t, t - 3.0, 3.0 - 2.0 * t, -t},
                         {-t, 0.0, t, 0.0}, {0.0, 1.0, 0.0, 0.0});
}

glm::dvec4 power_row(double u) { return {u * u * u, u * u, u, 1.0}; }
glm::dvec4 power_row_d1(double u) { return {3.0 * u * u, 2.0 * u, 1.0, 0.0}; }
glm::dvec4 power_row_d2(double u) { return {6.0 * u, 2.0, 0.0, 0.0}; }

// GLM's row-vector product v * M is exactly the lecture's T · M.
glm::dvec4 blending(const glm::dmat4& basis, double u) { return power_row(u) * basis; }

namespace {

glm::dvec2 weighted_sum(const glm::dvec4& w, const Geometry& g) {
  return w[0] * g[0] + w[1] * g[1] + w[2] * g[2] + w[3] * g[3];
}

}  // namespace

glm::dvec2 evaluate(const glm::dmat4& basis, const Geometry& g, double u) {
  return weighted_sum(power_row(u) * basis, g);
}

glm::dvec2 evaluate_d1(const glm::dmat4& basis, const Geometry& g, double u) {
  return weighted_sum(power_row_d1(u) * basis, g);
}

glm::dvec2 evaluate_d2(const glm::dmat4& basis, const Geometry& g, double u) {
  return weighted_sum(power_row_d2(u) * basis, g);
}

}  // namespace animcurve
