// The loop seam's class (classify_seam) is the joint classifier's (classify_joint, engine/) for
// the curve (t, θ(t)) joined to itself: checked here against the rule written out — θ, θ', θ''
// each agreeing when |r − l| ≤ tol · max(1, |l|, |r|), an infinity only with itself — on a grid
// of sides with large, tiny, infinite and borderline differences.
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include <animcurve/channels/channel.hpp>

namespace animcurve {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

bool rule(double l, double r, double tol) {
  if (std::isinf(l) || std::isinf(r)) return l == r;
  return std::abs(r - l) <= tol * std::max({1.0, std::abs(l), std::abs(r)});
}

Continuity by_rule(const Evaluation& l, const Evaluation& r, double tol) {
  if (!rule(l.value, r.value, tol)) return Continuity::discontinuous;
  if (!rule(l.slope, r.slope, tol)) return Continuity::C0;
  if (!rule(l.curvature, r.curvature, tol)) return Continuity::C1;
  return Continuity::C2;
}

TEST(Seam, ClassIsTheJointRuleForEachDerivative) {
  // Left sides and what is added on the right (relative steps around the tolerance, and
  // absolute ones below 1).
  const std::vector<double> bases = {0.0, 0.3, -2.0, 1e3, -4e6, 1e300, kInf, -kInf};
  const std::vector<double> steps = {0.0, 0.5e-6, 0.99e-6, 1.01e-6, 2e-6, 1e-3, 1.0};
  const double tol = 1e-6;
  std::size_t c0 = 0, c1 = 0, c2 = 0, jumps = 0;
  for (double base : bases) {
    for (double step : steps) {
      for (int which = 0; which < 3; ++which) {
        Evaluation l{1.5, 3.0, -2.0};
        double* lside = which == 0 ? &l.value : which == 1 ? &l.slope : &l.curvature;
        // Values are finite (a channel saturates them); slopes and curvatures may be infinite.
        if (which == 0 && std::isinf(base)) continue;
        *lside = base;
        Evaluation r = l;
        double* rside = which == 0 ? &r.value : which == 1 ? &r.slope : &r.curvature;
        *rside = std::isinf(base) ? (step == 0.0 ? base : 7.0)
                                  : base + step * std::max(1.0, std::abs(base));
        const SeamReport s = classify_seam(l, r, tol);
        const Continuity expected = by_rule(l, r, tol);
        EXPECT_EQ(s.continuity, expected)
            << "base " << base << " step " << step << " derivative " << which;
        c0 += expected == Continuity::C0;
        c1 += expected == Continuity::C1;
        c2 += expected == Continuity::C2;
        jumps += expected == Continuity::discontinuous;
      }
    }
  }
  // Every class was met.
  EXPECT_GT(c0, 0u);
  EXPECT_GT(c1, 0u);
  EXPECT_GT(c2, 0u);
  EXPECT_GT(jumps, 0u);
}

// Where the joint classifier sees the same direction but not the same velocity — slopes 1e3
// and 1e3 + 0.5 are parallel within 1e-6 of |a|·|b| but differ by more than 1e-6 of 1e3 — a
// graph of θ(t) kinks: the seam reports C0, never G1.
TEST(Seam, ATurnWithinTheDirectionToleranceIsAKink) {
  const Evaluation l{0.0, 1e3, 0.0}, r{0.0, 1e3 + 0.5, 0.0};
  ASSERT_EQ(classify_joint({0.0, 0.0}, {1.0, l.slope}, {0.0, 0.0}, {0.0, 0.0}, {1.0, r.slope},
                           {0.0, 0.0}, 1e-6)
                .continuity,
            Continuity::G1);
  const SeamReport s = classify_seam(l, r);
  EXPECT_EQ(s.continuity, Continuity::C0);
  EXPECT_EQ(s.slope_jump, 0.5);
}

// A jump within the seam's tolerance is rounding, reported as 0; one past it is r − l exactly.
TEST(Seam, JumpsWithinTheToleranceAreZero) {
  const double tol = 1e-6;
  const Evaluation l{2.0, -1e3, 0.25};
  // Below: 0.5 tol relative to max(1, |l|, |r|); above: 2 tol.
  const Evaluation below{2.0 + 0.5 * tol * 2.0, -1e3 - 0.5 * tol * 1e3, 0.25 + 0.5 * tol};
  const Evaluation above{2.0 + 4.0 * tol * 2.0, -1e3 - 4.0 * tol * 1e3, 0.25 + 2.0 * tol};
  const SeamReport quiet = classify_seam(l, below, tol);
  EXPECT_EQ(quiet.continuity, Continuity::C2);
  EXPECT_EQ(quiet.value_jump, 0.0);
  EXPECT_EQ(quiet.slope_jump, 0.0);
  EXPECT_EQ(quiet.curvature_jump, 0.0);
  const SeamReport loud = classify_seam(l, above, tol);
  EXPECT_EQ(loud.continuity, Continuity::discontinuous);
  EXPECT_EQ(loud.value_jump, above.value - l.value);
  EXPECT_EQ(loud.slope_jump, above.slope - l.slope);
  EXPECT_EQ(loud.curvature_jump, above.curvature - l.curvature);
}

}  // namespace
}  // namespace animcurve
