// Tridiagonal solves, checked by substituting the solution back into every row.
#include <animcurve/engine/tridiagonal.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <random>
#include <vector>

#include <glm/geometric.hpp>

namespace animcurve {
namespace {

struct System {
  std::vector<double> sub, diag, sup;
  std::vector<glm::dvec2> rhs;
};

// Strictly diagonally dominant with random signs, so elimination needs no pivoting; the
// corner couplings of the cyclic variant count towards the dominance too.
System random_system(std::size_t n, std::mt19937& rng) {
  std::uniform_real_distribution<double> coupling(-1.0, 1.0), margin(0.1, 2.0), value(-10.0, 10.0);
  std::bernoulli_distribution negative(0.3);
  System s;
  for (std::size_t i = 0; i < n; ++i) {
    const double a = coupling(rng), c = coupling(rng);
    const double d = std::abs(a) + std::abs(c) + margin(rng);
    s.sub.push_back(a);
    s.sup.push_back(c);
    s.diag.push_back(negative(rng) ? -d : d);
    s.rhs.emplace_back(value(rng), value(rng));
  }
  return s;
}

// Row i evaluated at x; `cyclic` wraps the couplings of the first and last rows around.
glm::dvec2 row_value(const System& s, const std::vector<glm::dvec2>& x, std::size_t i,
                     bool cyclic) {
  const std::size_t n = x.size();
  glm::dvec2 sum = s.diag[i] * x[i];
  if (i > 0) {
    sum += s.sub[i] * x[i - 1];
  } else if (cyclic) {
    sum += s.sub[i] * x[n - 1];
  }
  if (i + 1 < n) {
    sum += s.sup[i] * x[i + 1];
  } else if (cyclic) {
    sum += s.sup[i] * x[0];
  }
  return sum;
}

void expect_solves(const System& s, const std::vector<glm::dvec2>& x, bool cyclic) {
  ASSERT_EQ(x.size(), s.rhs.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    EXPECT_LE(glm::distance(row_value(s, x, i, cyclic), s.rhs[i]), 1e-11)
        << "row " << i << " of " << x.size();
  }
}

// Five random systems of each size, solved and substituted back.
void expect_random_systems_solved(bool cyclic, unsigned seed) {
  std::mt19937 rng(seed);
  for (std::size_t n : {1u, 2u, 3u, 4u, 5u, 64u, 1000u}) {
    for (int trial = 0; trial < 5; ++trial) {
      const System s = random_system(n, rng);
      expect_solves(s,
                    cyclic ? solve_cyclic_tridiagonal(s.sub, s.diag, s.sup, s.rhs)
                           : solve_tridiagonal(s.sub, s.diag, s.sup, s.rhs),
                    cyclic);
    }
  }
}

TEST(Tridiagonal, RandomDiagonallyDominantSystemsAreSolved) {
  expect_random_systems_solved(false, 20240501);
}

TEST(Tridiagonal, RandomCyclicSystemsAreSolved) { expect_random_systems_solved(true, 7); }

TEST(Tridiagonal, IgnoresTheOutsideCouplingsOfThePlainSystem) {
  System s{{99.0, 1.0, 1.0},
           {4.0, 4.0, 4.0},
           {1.0, 1.0, -99.0},
           {glm::dvec2(1.0, 0.0), glm::dvec2(2.0, 1.0), glm::dvec2(3.0, -1.0)}};
  expect_solves(s, solve_tridiagonal(s.sub, s.diag, s.sup, s.rhs), false);
}

TEST(Tridiagonal, EmptyAndMismatchedInputGiveAnEmptySolution) {
  EXPECT_TRUE(solve_tridiagonal({}, {}, {}, {}).empty());
  EXPECT_TRUE(solve_cyclic_tridiagonal({}, {}, {}, {}).empty());
  const std::vector<double> two(2, 1.0), three(3, 4.0);
  const std::vector<glm::dvec2> rhs(3, glm::dvec2(1.0));
  EXPECT_TRUE(solve_tridiagonal(two, three, three, rhs).empty());
  EXPECT_TRUE(solve_cyclic_tridiagonal(three, three, two, rhs).empty());
}

}  // namespace
}  // namespace animcurve
