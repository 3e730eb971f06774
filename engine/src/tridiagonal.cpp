#include <animcurve/engine/tridiagonal.hpp>

#include <cstddef>

namespace animcurve {

namespace {

// The lecture's forward elimination and back substitution, for scalar or vector unknowns
// (the Sherman–Morrison correction needs a scalar solve with the same matrix).
template <class Value>
std::vector<Value> eliminate_and_substitute(std::span<const double> sub, std::vector<double> diag,
                                            std::span<const double> sup, std::vector<Value> rhs) {
  const std::size_t n = rhs.size();
  for (std::size_t i = 1; i < n; ++i) {
    // Zero out sub[i] with row i − 1 (2 1 / 1 4 1 → 2 1 / 0 7/2 1 in the lecture).
    const double factor = sub[i] / diag[i - 1];
    diag[i] -= factor * sup[i - 1];
    rhs[i] -= factor * rhs[i - 1];
  }
  std::vector<Value> x(n);
  if (n == 0) {
    return x;
  }
  x[n - 1] = rhs[n - 1] / diag[n - 1];
  for (std::size_t i = n - 1; i-- > 0;) {
    x[i] = (rhs[i] - sup[i] * x[i + 1]) / diag[i];
  }
  return x;
}

bool lengths_match(std::span<const double> sub, std::span<const double> diag,
                   std::span<const double> sup, std::size_t n) {
  return sub.size() == n && diag.size() == n && sup.size() == n;
}

}  // namespace

std::vector<glm::dvec2> solve_tridiagonal(std::span<const double> sub, std::span<const double> diag,
                                          std::span<const double> sup,
                                          std::span<const glm::dvec2> rhs) {
  if (!lengths_match(sub, diag, sup, rhs.size())) {
    return {};
  }
  return eliminate_and_substitute(sub, std::vector<double>(diag.begin(), diag.end()), sup,
                                  std::vector<glm::dvec2>(rhs.begin(), rhs.end()));
}

std::vector<glm::dvec2> solve_cyclic_tridiagonal(std::span<const double> sub,
                                                 std::span<const double> diag,
                                                 std::span<const double> sup,
                                                 std::span<const glm::dvec2> rhs) {
  const std::size_t n = rhs.size();
  if (!lengths_match(sub, diag, sup, n) || n == 0) {
    return {};
  }
  if (n == 1) {
    // All three couplings of the single row act on x0.
    return {rhs[0] / (sub[0] + diag[0] + sup[0])};
  }
  if (n == 2) {
    // Both off-diagonal couplings of a row hit the other unknown and add up: a 2×2 system.
    const double a = diag[0], b = sub[0] + sup[0];
    const double c = sub[1] + sup[1], d = diag[1];
    const double det = a * d - b * c;
    return {(d * rhs[0] - b * rhs[1]) / det, (a * rhs[1] - c * rhs[0]) / det};
  }
  // A = T + u·vᵀ with u = (γ, 0, …, 0, sup[n−1]) and v = (1, 0, …, 0, sub[0]/γ); T is A with
  // its corners removed and the first and last diagonal entries adjusted. γ = −diag[0] keeps T
  // diagonally dominant when A is.
  const double gamma = -diag[0];
  const double corner_top = sub[0];         // A[0][n−1]
  const double corner_bottom = sup[n - 1];  // A[n−1][0]
  std::vector<double> t_diag(diag.begin(), diag.end());
  t_diag[0] -= gamma;
  t_diag[n - 1] -= corner_bottom * corner_top / gamma;

  const std::vector<glm::dvec2> y =
      eliminate_and_substitute(sub, t_diag, sup, std::vector<glm::dvec2>(rhs.begin(), rhs.end()));
  std::vector<double> u(n, 0.0);
  u[0] = gamma;
  u[n - 1] = corner_bottom;
  const std::vector<double> z = eliminate_and_substitute(sub, t_diag, sup, u);

  const double v_last = corner_top / gamma;
  const glm::dvec2 v_dot_y = y[0] + v_last * y[n - 1];
  const double v_dot_z = z[0] + v_last * z[n - 1];
  const glm::dvec2 scale = v_dot_y / (1.0 + v_dot_z);
  std::vector<glm::dvec2> x(n);
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = y[i] - z[i] * scale;
  }
  return x;
}

std::vector<glm::dvec2> natural_c2_derivatives(std::span<const glm::dvec2> c) {
  const std::size_t count = c.size();
  if (count == 0) {
    return {};
  }
  if (count == 1) {
    return {glm::dvec2(0.0)};
  }
  const std::size_t m = count - 1;
  std::vector<double> sub(count, 1.0), diag(count, 4.0), sup(count, 1.0);
  // The natural end rows 2 D0 + D1 = 3 (C1 − C0) and D_{m−1} + 2 D_m = 3 (C_m − C_{m−1}) come
  // from 6 (V0 − 2 V1 + V2) = 0 at both ends.
  diag[0] = 2.0;
  diag[m] = 2.0;
  std::vector<glm::dvec2> rhs(count);
  rhs[0] = 3.0 * (c[1] - c[0]);
  for (std::size_t i = 1; i < m; ++i) {
    rhs[i] = 3.0 * (c[i + 1] - c[i - 1]);
  }
  rhs[m] = 3.0 * (c[m] - c[m - 1]);
  return solve_tridiagonal(sub, diag, sup, rhs);
}

std::vector<glm::dvec2> periodic_c2_derivatives(std::span<const glm::dvec2> c, glm::dvec2 shift) {
  const std::size_t count = c.size();
  if (count == 0) {
    return {};
  }
  const std::size_t last = count - 1;
  std::vector<double> ones(count, 1.0), fours(count, 4.0);
  std::vector<glm::dvec2> rhs(count);
  for (std::size_t i = 0; i < count; ++i) {
    const glm::dvec2 next = i == last ? c[0] + shift : c[i + 1];
    const glm::dvec2 previous = i == 0 ? c[last] - shift : c[i - 1];
    rhs[i] = 3.0 * (next - previous);
  }
  return solve_cyclic_tridiagonal(ones, fours, ones, rhs);
}

}  // namespace animcurve
