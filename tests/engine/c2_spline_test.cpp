// C2 interpolating splines: the derivatives satisfy the lecture's system, and the Bézier
// segments built from them join with C2 continuity (natural ends; periodic across the seam).
#include <animcurve/engine/lecture.hpp>
#include <animcurve/engine/tridiagonal.hpp>

#include <gtest/gtest.h>

#include <cstddef>
#include <vector>

#include <glm/geometric.hpp>

namespace animcurve {
namespace {

const std::vector<glm::dvec2> kKeys = {glm::dvec2(0.0, 0.0),  glm::dvec2(1.0, 2.0),
                                       glm::dvec2(1.5, -1.0), glm::dvec2(3.0, 0.5),
                                       glm::dvec2(4.0, 4.0),  glm::dvec2(6.0, 1.0)};

// The lecture's segment between C_i and C_{i+1}: V1 = C_i + D_i / 3, V2 = C_{i+1} − D_{i+1} / 3.
CubicBezier segment(glm::dvec2 c0, glm::dvec2 d0, glm::dvec2 c1, glm::dvec2 d1) {
  return CubicBezier{{c0, c0 + d0 / 3.0, c1 - d1 / 3.0, c1}};
}

// Checked both by the classifier and by comparing the one-sided derivatives directly.
void expect_c2_joint(const CubicBezier& a, const CubicBezier& b, const char* where) {
  EXPECT_EQ(classify_joint(a, b).continuity, Continuity::C2) << where;
  EXPECT_LE(glm::distance(a.de_casteljau(1.0), b.de_casteljau(0.0)), 1e-12) << where;
  EXPECT_LE(glm::distance(a.d1(1.0), b.d1(0.0)), 1e-12) << where;
  EXPECT_LE(glm::distance(a.d2(1.0), b.d2(0.0)), 1e-11) << where;
}

TEST(NaturalC2, SatisfiesEveryRowOfTheLecturesSystem) {
  const auto& c = kKeys;
  const std::vector<glm::dvec2> d = natural_c2_derivatives(c);
  const std::size_t m = c.size() - 1;
  ASSERT_EQ(d.size(), c.size());
  EXPECT_LE(glm::distance(2.0 * d[0] + d[1], 3.0 * (c[1] - c[0])), 1e-12);
  for (std::size_t i = 1; i < m; ++i) {
    EXPECT_LE(glm::distance(d[i - 1] + 4.0 * d[i] + d[i + 1], 3.0 * (c[i + 1] - c[i - 1])), 1e-12)
        << "row " << i;
  }
  EXPECT_LE(glm::distance(d[m - 1] + 2.0 * d[m], 3.0 * (c[m] - c[m - 1])), 1e-12);
}

TEST(NaturalC2, JoinedCurveIsC2InsideAndStraightAtBothEnds) {
  const auto& c = kKeys;
  const std::vector<glm::dvec2> d = natural_c2_derivatives(c);
  std::vector<CubicBezier> segments;
  for (std::size_t i = 0; i + 1 < c.size(); ++i) {
    segments.push_back(segment(c[i], d[i], c[i + 1], d[i + 1]));
  }
  EXPECT_LE(glm::length(segments.front().d2(0.0)), 1e-12);
  EXPECT_LE(glm::length(segments.back().d2(1.0)), 1e-12);
  for (std::size_t i = 0; i + 1 < segments.size(); ++i) {
    expect_c2_joint(segments[i], segments[i + 1], "interior key");
  }
}

TEST(NaturalC2, FewKeys) {
  EXPECT_TRUE(natural_c2_derivatives({}).empty());
  const std::vector<glm::dvec2> one = {glm::dvec2(2.0, 3.0)};
  EXPECT_EQ(natural_c2_derivatives(one), std::vector<glm::dvec2>{glm::dvec2(0.0)});
  // Two keys: the natural spline is the straight line, D = C1 − C0 at both ends.
  const std::vector<glm::dvec2> two = {glm::dvec2(1.0, 1.0), glm::dvec2(3.0, -2.0)};
  const std::vector<glm::dvec2> d = natural_c2_derivatives(two);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_LE(glm::distance(d[0], two[1] - two[0]), 1e-14);
  EXPECT_LE(glm::distance(d[1], two[1] - two[0]), 1e-14);
}

// Segments C_0 → C_1 → … → C_n → C_0 + shift, and the checks of the periodic system.
void expect_periodic_c2(const std::vector<glm::dvec2>& c, glm::dvec2 shift) {
  const std::vector<glm::dvec2> d = periodic_c2_derivatives(c, shift);
  const std::size_t n = c.size();
  ASSERT_EQ(d.size(), n);
  for (std::size_t i = 0; i < n; ++i) {
    const glm::dvec2 next = i + 1 < n ? c[i + 1] : c[0] + shift;
    const glm::dvec2 previous = i > 0 ? c[i - 1] : c[n - 1] - shift;
    const glm::dvec2 lhs = d[(i + n - 1) % n] + 4.0 * d[i] + d[(i + 1) % n];
    EXPECT_LE(glm::distance(lhs, 3.0 * (next - previous)), 1e-12) << "row " << i << " of " << n;
  }
  std::vector<CubicBezier> segments;
  for (std::size_t i = 0; i < n; ++i) {
    const glm::dvec2 next = i + 1 < n ? c[i + 1] : c[0] + shift;
    segments.push_back(segment(c[i], d[i], next, d[(i + 1) % n]));
  }
  for (std::size_t i = 0; i + 1 < n; ++i) {
    expect_c2_joint(segments[i], segments[i + 1], "interior key");
  }
  // The seam: the last segment, moved back by one period, runs into the first.
  CubicBezier last = segments.back();
  for (auto& v : last.v) {
    v -= shift;
  }
  expect_c2_joint(last, segments.front(), "seam");
}

TEST(PeriodicC2, ClosedCurveIsC2EverywhereIncludingTheSeam) {
  expect_periodic_c2(kKeys, glm::dvec2(0.0));
}

TEST(PeriodicC2, LoopWithTimeShiftIsC2AcrossTheSeam) {
  // Keys over t ∈ [0, 6], looping with period 7.5: the phantoms sit at t = −1.5 and 7.5.
  expect_periodic_c2(kKeys, glm::dvec2(7.5, 0.0));
}

TEST(PeriodicC2, FewKeys) {
  EXPECT_TRUE(periodic_c2_derivatives({}).empty());
  for (std::size_t n : {1u, 2u, 3u}) {
    const std::vector<glm::dvec2> c(kKeys.begin(), kKeys.begin() + static_cast<long>(n));
    expect_periodic_c2(c, glm::dvec2(0.0));
    expect_periodic_c2(c, glm::dvec2(2.0, 0.0));
  }
  // A single key looping with period L is the straight line of slope 0 in θ: D = (L, 0).
  const std::vector<glm::dvec2> one = {glm::dvec2(0.5, 3.0)};
  EXPECT_LE(glm::distance(periodic_c2_derivatives(one, {2.0, 0.0})[0], glm::dvec2(2.0, 0.0)),
            1e-14);
}

}  // namespace
}  // namespace animcurve
