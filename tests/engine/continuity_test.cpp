// The joint classifier on constructed joints of each class, with the reported jumps.
#include <animcurve/engine/lecture.hpp>

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

namespace animcurve {
namespace {

const CubicBezier kLeft{
    {glm::dvec2(0.0, 0.0), glm::dvec2(1.0, 2.0), glm::dvec2(2.0, 3.0), glm::dvec2(3.0, 3.0)}};

// A right-hand segment starting at `start` whose first two derivatives at u = 0 are d1 and d2:
// from Q'(0) = 3(W1 − W0) and Q''(0) = 6(W0 − 2W1 + W2).
CubicBezier right_with(glm::dvec2 start, glm::dvec2 d1, glm::dvec2 d2) {
  const glm::dvec2 w1 = start + d1 / 3.0;
  const glm::dvec2 w2 = d2 / 6.0 - start + 2.0 * w1;
  return CubicBezier{{start, w1, w2, glm::dvec2(6.0, 1.0)}};
}

TEST(Continuity, HalvesOfOneCurveSplitInTheMiddleAreC2) {
  const auto [a, b] = kLeft.split(0.5);
  const JointReport r = classify_joint(a, b);
  EXPECT_EQ(r.continuity, Continuity::C2);
  EXPECT_LE(r.position_jump, 1e-12);
  EXPECT_LE(r.d1_jump, 1e-12);
  EXPECT_LE(r.d2_jump, 1e-12);
}

TEST(Continuity, UnevenSplitIsOnlyG1) {
  // Each half is reparameterised to [0, 1], so its velocities scale with its length: 0.4 Q'
  // on the left against 0.6 Q' on the right.
  const auto [a, b] = kLeft.split(0.4);
  const JointReport r = classify_joint(a, b);
  EXPECT_EQ(r.continuity, Continuity::G1);
  EXPECT_NEAR(r.d1_jump, 0.2 * glm::length(kLeft.d1(0.4)), 1e-12);
}

TEST(Continuity, ConstructedJointsOfEachClass) {
  const glm::dvec2 end = kLeft.v[3], v = kLeft.d1(1.0), acc = kLeft.d2(1.0);
  EXPECT_EQ(classify_joint(kLeft, right_with(end, v, acc)).continuity, Continuity::C2);
  EXPECT_EQ(classify_joint(kLeft, right_with(end, v, acc + glm::dvec2(0.0, 1.0))).continuity,
            Continuity::C1);
  EXPECT_EQ(classify_joint(kLeft, right_with(end, 2.5 * v, acc)).continuity, Continuity::G1);
  EXPECT_EQ(classify_joint(kLeft, right_with(end, glm::dvec2(v.y, -v.x), acc)).continuity,
            Continuity::C0);
  // A cusp: parallel but opposite velocities are not G1.
  EXPECT_EQ(classify_joint(kLeft, right_with(end, -v, acc)).continuity, Continuity::C0);
  // A vanishing velocity on one side has no direction to share.
  EXPECT_EQ(classify_joint(kLeft, right_with(end, glm::dvec2(0.0), acc)).continuity,
            Continuity::C0);
  EXPECT_EQ(classify_joint(kLeft, right_with(end + glm::dvec2(0.0, 0.5), v, acc)).continuity,
            Continuity::discontinuous);
}

TEST(Continuity, ReportsTheJumps) {
  const glm::dvec2 end = kLeft.v[3], v = kLeft.d1(1.0), acc = kLeft.d2(1.0);
  const glm::dvec2 dp(0.3, -0.4), dv(1.0, 2.0), da(-2.0, 0.5);
  const JointReport r = classify_joint(kLeft, right_with(end + dp, v + dv, acc + da));
  EXPECT_EQ(r.continuity, Continuity::discontinuous);
  EXPECT_NEAR(r.position_jump, glm::length(dp), 1e-12);
  EXPECT_NEAR(r.d1_jump, glm::length(dv), 1e-12);
  EXPECT_NEAR(r.d2_jump, glm::length(da), 1e-12);
  const JointReport g1 = classify_joint(kLeft, right_with(end, 3.0 * v, acc));
  EXPECT_EQ(g1.continuity, Continuity::G1);
  EXPECT_EQ(g1.position_jump, 0.0);
  EXPECT_NEAR(g1.d1_jump, 2.0 * glm::length(v), 1e-12);
}

TEST(Continuity, OneSidedValuesAreClassifiedTheSameWay) {
  const glm::dvec2 p(1.0, 2.0), d1(3.0, -1.0), d2(0.5, 0.5);
  EXPECT_EQ(classify_joint(p, d1, d2, p, d1, d2).continuity, Continuity::C2);
  EXPECT_EQ(classify_joint(p, d1, d2, p, d1, -d2).continuity, Continuity::C1);
  EXPECT_EQ(classify_joint(p, d1, d2, p, 0.5 * d1, d2).continuity, Continuity::G1);
  EXPECT_EQ(classify_joint(p, d1, d2, p, d1 + glm::dvec2(0.0, 1.0), d2).continuity, Continuity::C0);
}

TEST(Continuity, ToleranceIsRelativeToTheMagnitudes) {
  EXPECT_TRUE(nearly_equal(1e6, 1e6 + 1e-4, 1e-9));
  EXPECT_FALSE(nearly_equal(1.0, 1.0 + 1e-8, 1e-9));
  EXPECT_TRUE(nearly_equal(0.0, 1e-10, 1e-9));  // below 1 the tolerance is absolute
  EXPECT_FALSE(nearly_equal(0.0, 1e-8, 1e-9));
  // Large coordinates: a difference far below their precision still counts as a joint.
  const glm::dvec2 p(1e7, -3e6), d1(4e3, 1e3), d2(2.0, 1.0);
  const glm::dvec2 nudge(1e-4, 0.0);
  EXPECT_EQ(classify_joint(p, d1, d2, p + nudge, d1, d2).continuity, Continuity::C2);
  EXPECT_EQ(classify_joint(p, d1, d2, p + nudge, d1, d2, 1e-13).continuity,
            Continuity::discontinuous);
  // A velocity turned by an angle below the tolerance is still the same direction.
  EXPECT_EQ(classify_joint(p, d1, d2, p, 2.0 * d1 + glm::dvec2(0.0, 1e-8), d2).continuity,
            Continuity::G1);
}

// |∞ − ∞| is NaN and |∞ − x| ≤ tol · ∞: without its own case an infinity would agree with every
// finite number and not with itself. A vertical tangent (an infinite slope) is one.
TEST(Continuity, AnInfinityAgreesOnlyWithItself) {
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(nearly_equal(inf, inf, 1e-9));
  EXPECT_TRUE(nearly_equal(-inf, -inf, 1e-9));
  EXPECT_FALSE(nearly_equal(inf, -inf, 1e-9));
  EXPECT_FALSE(nearly_equal(inf, 1e300, 1e-9));
  EXPECT_FALSE(nearly_equal(5.0, inf, 1e-9));
  EXPECT_FALSE(nearly_equal(std::nan(""), std::nan(""), 1e-9));
  EXPECT_FALSE(nearly_equal(0.0, std::nan(""), 1e-9));
  // The vector form in classify_joint: the same rule for an infinite component.
  const glm::dvec2 p(0.0, 1.0), d2(0.0, 2.0);
  EXPECT_EQ(classify_joint(p, {1.0, inf}, d2, p, {1.0, inf}, d2).continuity, Continuity::C2);
  const Continuity vertical_to_finite =
      classify_joint(p, {1.0, inf}, d2, p, {1.0, 5.0}, d2).continuity;
  EXPECT_TRUE(vertical_to_finite != Continuity::C1 && vertical_to_finite != Continuity::C2)
      << to_string(vertical_to_finite);
  EXPECT_EQ(classify_joint(p, d2, d2, {0.0, inf}, d2, d2).continuity, Continuity::discontinuous);
}

TEST(Continuity, NamesOfTheClasses) {
  EXPECT_EQ(to_string(Continuity::discontinuous), "discontinuous");
  EXPECT_EQ(to_string(Continuity::C0), "C0");
  EXPECT_EQ(to_string(Continuity::G1), "G1");
  EXPECT_EQ(to_string(Continuity::C1), "C1");
  EXPECT_EQ(to_string(Continuity::C2), "C2");
}

}  // namespace
}  // namespace animcurve
