// The monotonic-time repair on constructed segments: each mode lands where the documented
// formulas say, keeps what it promises to keep (the ratio L1/L2, the start width, the handle
// directions), reports every change, and the region test agrees with a brute-force search for
// a negative t'(u).

#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <animcurve/channels/channel.hpp>

#include "reference_curve.hpp"

namespace animcurve {
namespace {

using reference::describe;

constexpr double kT0 = 1.0, kDelta = 2.0;

// One bezier segment from (1, 0) to (3, 1) with normalised handle widths l1, l2.
ChannelSpec one_segment(double l1, double l2, RegressionMode mode, double h1y = 0.8,
                        double h2y = -0.4) {
  ChannelSpec s;
  s.name = "seg";
  s.curve = CurveType::bezier;
  s.regression = mode;
  s.points = {
      {kT0, 0.0}, {kT0 + l1 * kDelta, h1y}, {kT0 + kDelta - l2 * kDelta, h2y}, {kT0 + kDelta, 1.0}};
  return s;
}

double cross(glm::dvec2 a, glm::dvec2 b) { return a.x * b.y - a.y * b.x; }
double dot(glm::dvec2 a, glm::dvec2 b) { return a.x * b.x + a.y * b.y; }

// Builds, expects exactly one regressive repair on segment 0 with these new widths, and checks
// the segment really has them with both handles scaled along their own direction.
void expect_repaired_to(const ChannelSpec& spec, double new_l1, double new_l2, double tol = 1e-12) {
  SCOPED_TRACE(describe(spec));
  const ChannelBuild b = Channel::build(spec);
  ASSERT_TRUE(b.ok()) << (b.errors.empty() ? "" : b.errors[0].message);
  const Channel& ch = *b.channel;
  ASSERT_EQ(ch.repairs().size(), 1u);
  const Repair& r = ch.repairs()[0];
  EXPECT_EQ(r.segment, 0u);
  EXPECT_EQ(r.kind, Repair::Kind::regressive);
  EXPECT_EQ(r.mode, spec.regression);
  const double old_l1 = (spec.points[1].x - kT0) / kDelta,
               old_l2 = (kT0 + kDelta - spec.points[2].x) / kDelta;
  EXPECT_NEAR(r.old_l1, old_l1, 1e-12);
  EXPECT_NEAR(r.old_l2, old_l2, 1e-12);
  EXPECT_NEAR(r.new_l1, new_l1, tol);
  EXPECT_NEAR(r.new_l2, new_l2, tol);
  ASSERT_EQ(ch.segments().size(), 1u);
  const auto& v = ch.segments()[0].bezier.v;
  const HandleWidths w = handle_widths(ch.segments()[0].bezier);
  EXPECT_NEAR(w.l1, new_l1, tol);
  EXPECT_NEAR(w.l2, new_l2, tol);
  EXPECT_NEAR(reference::width1(v), new_l1, tol);
  EXPECT_NEAR(reference::width2(v), new_l2, tol);
  EXPECT_EQ(v[0], spec.points[0]);
  EXPECT_EQ(v[3], spec.points[3]);
  // Along their own direction: parallel to the old handle, same sense, length scaled by the
  // width ratio.
  const glm::dvec2 old_h1 = spec.points[1] - spec.points[0],
                   old_h2 = spec.points[2] - spec.points[3];
  const glm::dvec2 h1 = v[1] - v[0], h2 = v[2] - v[3];
  EXPECT_NEAR(cross(old_h1, h1), 0.0, 1e-12);
  EXPECT_NEAR(cross(old_h2, h2), 0.0, 1e-12);
  EXPECT_GE(dot(old_h1, h1), 0.0);
  EXPECT_GE(dot(old_h2, h2), 0.0);
  if (old_l1 > 0) {
    EXPECT_NEAR(h1.y, old_h1.y * new_l1 / old_l1, 1e-12);
  }
  if (old_l2 > 0) {
    EXPECT_NEAR(h2.y, old_h2.y * new_l2 / old_l2, 1e-12);
  }
  EXPECT_GE(reference::min_relative_t_velocity(v), -1e-12);
}

double keep_ratio_l2(double l1, double l2) {
  const double r = l1 / l2;
  return (std::sqrt(r) + r + 1) / (r * r + r + 1) * (1 - 1e-5);
}

TEST(ChannelRepair, KeepRatioLandsOnTheBoundaryAndKeepsTheRatio) {
  for (auto [l1, l2] : {std::pair{1.5, 0.8}, std::pair{2.0, 2.0}, std::pair{0.3, 1.9},
                        std::pair{5.0, 0.4}, std::pair{1.2, 1.1}}) {
    const double n2 = keep_ratio_l2(l1, l2), n1 = l1 / l2 * n2;
    expect_repaired_to(one_segment(l1, l2, RegressionMode::keep_ratio), n1, n2);
    // Just inside the boundary: 1e-5 back from the double root.
    EXPECT_LT(reference::ellipse(n1, n2), 0.0);
    EXPECT_NEAR(n1 / n2, l1 / l2, 1e-12);
  }
}

TEST(ChannelRepair, KeepRatioIsTheDefault) {
  ChannelSpec s = one_segment(1.5, 0.8, RegressionMode::keep_ratio);
  EXPECT_EQ(ChannelSpec{}.regression, RegressionMode::keep_ratio);
  const double n2 = keep_ratio_l2(1.5, 0.8);
  expect_repaired_to(s, 1.5 / 0.8 * n2, n2);
}

TEST(ChannelRepair, ContainClampsEachWidthToOne) {
  expect_repaired_to(one_segment(1.5, 0.8, RegressionMode::contain), 1.0, 0.8);
  expect_repaired_to(one_segment(2.0, 3.0, RegressionMode::contain), 1.0, 1.0);
  expect_repaired_to(one_segment(0.2, 1.7, RegressionMode::contain), 0.2, 1.0);
}

TEST(ChannelRepair, KeepStartKeepsL1AndSolvesTheQuadratic) {
  auto roots = [](double l1) {
    const double d = std::sqrt(l1 * (4 - 3 * l1));
    return std::pair{(2 - l1 - d) / 2, (2 - l1 + d) / 2};
  };
  {  // L1 < 1, L2 beyond the upper root.
    const auto [lo, hi] = roots(0.5);
    (void)lo;
    expect_repaired_to(one_segment(0.5, 2.0, RegressionMode::keep_start), 0.5, hi * (1 - 1e-5));
  }
  {  // 1 < L1 < 4/3, L2 above the upper root.
    const auto [lo, hi] = roots(1.2);
    (void)lo;
    expect_repaired_to(one_segment(1.2, 0.9, RegressionMode::keep_start), 1.2, hi * (1 - 1e-5));
  }
  {  // 1 < L1 < 4/3, L2 below the lower root: the lower root is nearer, and inside is above it.
    const auto [lo, hi] = roots(1.2);
    (void)hi;
    expect_repaired_to(one_segment(1.2, 0.02, RegressionMode::keep_start), 1.2, lo * (1 + 1e-5));
  }
  // The new widths satisfy L2² + (L1 − 2)·L2 + (L1 − 1)² ≈ 0, slightly negative.
  const ChannelBuild b = Channel::build(one_segment(0.5, 2.0, RegressionMode::keep_start));
  ASSERT_TRUE(b.ok());
  ASSERT_FALSE(b.channel->repairs().empty());
  const Repair& r = b.channel->repairs()[0];
  const double q =
      r.new_l2 * r.new_l2 + (r.new_l1 - 2) * r.new_l2 + (r.new_l1 - 1) * (r.new_l1 - 1);
  EXPECT_LT(q, 0.0);
  EXPECT_GT(q, -1e-4);
}

TEST(ChannelRepair, KeepStartUsesTheCornerExactlyBeyondFourThirds) {
  for (auto [l1, l2] :
       {std::pair{1.5, 0.5}, std::pair{4.0 / 3.0 + 1e-3, 0.9}, std::pair{3.0, 3.0}}) {
    const ChannelSpec s = one_segment(l1, l2, RegressionMode::keep_start);
    const ChannelBuild b = Channel::build(s);
    ASSERT_TRUE(b.ok());
    ASSERT_EQ(b.channel->repairs().size(), 1u);
    EXPECT_DOUBLE_EQ(b.channel->repairs()[0].new_l1, 4.0 / 3.0);
    EXPECT_DOUBLE_EQ(b.channel->repairs()[0].new_l2, 1.0 / 3.0);
    expect_repaired_to(s, 4.0 / 3.0, 1.0 / 3.0);
  }
}

TEST(ChannelRepair, ErrorModeRefusesNamingTheSegment) {
  // Segment 1 of three is regressive.
  ChannelSpec s;
  s.name = "arm";
  s.curve = CurveType::bezier;
  s.regression = RegressionMode::error;
  s.points = {{0, 0},        {0.3, 1}, {0.7, 1}, {1, 0},   {1 + 1.6, 1},
              {2 - 1.6, -1}, {2, 0},   {2.3, 1}, {2.7, 1}, {3, 0}};
  ChannelBuild b;
  EXPECT_NO_THROW(b = Channel::build(s));
  EXPECT_FALSE(b.ok());
  ASSERT_FALSE(b.errors.empty());
  const std::string all = b.errors[0].where + " " + b.errors[0].message;
  EXPECT_NE(all.find("segment 1"), std::string::npos) << all;
  // The same channel in the other modes builds and reports segment 1.
  for (RegressionMode m :
       {RegressionMode::keep_ratio, RegressionMode::contain, RegressionMode::keep_start}) {
    s.regression = m;
    const ChannelBuild ok = Channel::build(s);
    ASSERT_TRUE(ok.ok());
    ASSERT_EQ(ok.channel->repairs().size(), 1u);
    EXPECT_EQ(ok.channel->repairs()[0].segment, 1u);
  }
}

TEST(ChannelRepair, ErrorModeRefusesABackwardHandle) {
  const ChannelBuild b = Channel::build(one_segment(-0.2, 0.5, RegressionMode::error));
  EXPECT_FALSE(b.ok());
  ASSERT_FALSE(b.errors.empty());
  const std::string all = b.errors[0].where + " " + b.errors[0].message;
  EXPECT_NE(all.find("segment 0"), std::string::npos) << all;
}

TEST(ChannelRepair, ErrorModeAcceptsSegmentsInsideTheRegion) {
  const ChannelBuild b = Channel::build(one_segment(1.1, 0.3, RegressionMode::error));  // bold S
  ASSERT_TRUE(b.ok());
  EXPECT_TRUE(b.channel->repairs().empty());
}

TEST(ChannelRepair, BackwardHandleIsCollapsedOntoItsKeyAndReported) {
  for (RegressionMode m :
       {RegressionMode::keep_ratio, RegressionMode::contain, RegressionMode::keep_start}) {
    const ChannelSpec s = one_segment(-0.3, 0.5, m);
    SCOPED_TRACE(describe(s));
    const ChannelBuild b = Channel::build(s);
    ASSERT_TRUE(b.ok());
    const auto& v = b.channel->segments()[0].bezier.v;
    EXPECT_EQ(v[1], v[0]);  // collapsed: no direction left
    EXPECT_NEAR(reference::width2(v), 0.5, 1e-12);
    ASSERT_EQ(b.channel->repairs().size(), 1u);
    const Repair& r = b.channel->repairs()[0];
    EXPECT_EQ(r.kind, Repair::Kind::backward_handle);
    EXPECT_EQ(r.segment, 0u);
    EXPECT_NEAR(r.old_l1, -0.3, 1e-12);
    EXPECT_EQ(r.new_l1, 0.0);
    EXPECT_NEAR(r.new_l2, 0.5, 1e-12);
  }
}

TEST(ChannelRepair, BothHandlesBackward) {
  const ChannelBuild b = Channel::build(one_segment(-0.3, -0.1, RegressionMode::keep_ratio));
  ASSERT_TRUE(b.ok());
  const auto& v = b.channel->segments()[0].bezier.v;
  EXPECT_EQ(v[1], v[0]);
  EXPECT_EQ(v[2], v[3]);
  EXPECT_FALSE(b.channel->repairs().empty());
  for (const Repair& r : b.channel->repairs()) EXPECT_EQ(r.segment, 0u);
  // A straight ease: θ still goes from 0 to 1 through the middle.
  EXPECT_NEAR(b.channel->value(2.0), 0.5, 1e-12);
}

TEST(ChannelRepair, ZeroLengthHandleClampsTheOtherWidthToOneInEveryMode) {
  for (RegressionMode m :
       {RegressionMode::keep_ratio, RegressionMode::contain, RegressionMode::keep_start}) {
    // Exactly on its key (zero length, no direction), the other handle far too long.
    ChannelSpec s = one_segment(0.0, 1.7, m, /*h1y=*/0.0);
    SCOPED_TRACE(describe(s));
    const ChannelBuild b = Channel::build(s);
    ASSERT_TRUE(b.ok());
    const auto& v = b.channel->segments()[0].bezier.v;
    EXPECT_NEAR(reference::width2(v), 1.0, 1e-12);
    EXPECT_LE(reference::width2(v), 1.0 + 1e-15);
    EXPECT_EQ(v[1], v[0]);
    ASSERT_EQ(b.channel->repairs().size(), 1u);
    EXPECT_NEAR(b.channel->repairs()[0].new_l2, 1.0, 1e-12);
    // Mirror image: the end handle has zero length.
    s = one_segment(2.5, 0.0, m, 0.8, /*h2y=*/1.0);
    const ChannelBuild c = Channel::build(s);
    ASSERT_TRUE(c.ok());
    EXPECT_NEAR(reference::width1(c.channel->segments()[0].bezier.v), 1.0, 1e-12);
  }
}

TEST(ChannelRepair, BackwardHandleThenTheOtherIsClampedToOne) {
  for (RegressionMode m :
       {RegressionMode::keep_ratio, RegressionMode::contain, RegressionMode::keep_start}) {
    const ChannelSpec s = one_segment(-0.3, 1.4, m);
    SCOPED_TRACE(describe(s));
    const ChannelBuild b = Channel::build(s);
    ASSERT_TRUE(b.ok());
    const auto& v = b.channel->segments()[0].bezier.v;
    EXPECT_EQ(v[1], v[0]);
    EXPECT_NEAR(reference::width2(v), 1.0, 1e-12);
    bool backward = false;
    for (const Repair& r : b.channel->repairs())
      backward |= r.kind == Repair::Kind::backward_handle;
    EXPECT_TRUE(backward);
  }
}

TEST(ChannelRepair, G1JointStaysG1) {
  // P2, P3, P4 collinear (a G1 joint at P3); segment 0 is regressive.
  for (RegressionMode m :
       {RegressionMode::keep_ratio, RegressionMode::contain, RegressionMode::keep_start}) {
    ChannelSpec s;
    s.curve = CurveType::bezier;
    s.regression = m;
    const glm::dvec2 p3{2, 1}, dir{2.0, 1.0};
    s.points = {{0, 0}, {2.4, 0.5}, p3 - 1.3 * dir, p3, p3 + 0.2 * dir, {3.5, -0.5}, {4, 0}};
    SCOPED_TRACE(describe(s));
    const ChannelBuild b = Channel::build(s);
    ASSERT_TRUE(b.ok());
    ASSERT_FALSE(b.channel->repairs().empty());
    const auto segs = b.channel->segments();
    ASSERT_EQ(segs.size(), 2u);
    const glm::dvec2 in = segs[0].bezier.v[2] - p3, out = segs[1].bezier.v[1] - p3;
    EXPECT_NEAR(cross(in, out) / (std::hypot(in.x, in.y) * std::hypot(out.x, out.y)), 0.0, 1e-12);
    EXPECT_LT(dot(in, out), 0.0);
    // The repaired handle is also what points() reports.
    EXPECT_EQ(b.channel->points()[2], segs[0].bezier.v[2]);
  }
}

TEST(ChannelRepair, BoldSInsideTheRegionIsContainedOnly) {
  // Contain scales every handle wider than its interval back to it, regressive or not.
  {
    const ChannelSpec s = one_segment(1.1, 0.3, RegressionMode::contain);
    const ChannelBuild b = Channel::build(s);
    ASSERT_TRUE(b.ok());
    ASSERT_EQ(b.channel->repairs().size(), 1u);
    EXPECT_EQ(b.channel->repairs()[0].kind, Repair::Kind::contained);
    EXPECT_NEAR(b.channel->repairs()[0].new_l1, 1.0, 1e-12);
    EXPECT_NEAR(b.channel->repairs()[0].new_l2, 0.3, 1e-12);
    const HandleWidths w = handle_widths(b.channel->segments()[0].bezier);
    EXPECT_NEAR(w.l1, 1.0, 1e-12);
    EXPECT_NEAR(w.l2, 0.3, 1e-12);
  }
  for (RegressionMode m :
       {RegressionMode::keep_ratio, RegressionMode::keep_start, RegressionMode::error}) {
    const ChannelSpec s = one_segment(1.1, 0.3, m);
    const ChannelBuild b = Channel::build(s);
    ASSERT_TRUE(b.ok());
    EXPECT_TRUE(b.channel->repairs().empty());
    for (int i = 0; i < 4; ++i) EXPECT_EQ(b.channel->segments()[0].bezier.v[i], s.points[i]);
  }
}

TEST(ChannelRepair, CatmullRomOnUnevenSpacingIsRepairedAndReported) {
  ChannelSpec s;
  s.curve = CurveType::catmull_rom;
  s.points = {{0, 0}, {0.01, 1}, {1, 0}};
  const ChannelBuild b = Channel::build(s);
  ASSERT_TRUE(b.ok());
  ASSERT_FALSE(b.channel->repairs().empty());
  EXPECT_EQ(b.channel->repairs()[0].segment, 0u);
  EXPECT_GT(b.channel->repairs()[0].old_l2, 1.0);
  for (const Segment& seg : b.channel->segments())
    EXPECT_GE(reference::min_relative_t_velocity(seg.bezier.v), -1e-12);
  // And matches the reference's own repair.
  const reference::ReferenceCurve ref = reference::build_reference(s);
  ASSERT_EQ(ref.repairs.size(), b.channel->repairs().size());
  for (double t = 0; t <= 1; t += 1.0 / 512)
    EXPECT_TRUE(reference::agrees(ref, t, b.channel->value(t), 1e-9)) << t;
}

TEST(ChannelRepair, EveryRepairOfRandomChannelsMatchesTheReferenceRecord) {
  reference::SpecGenerator gen(21);
  int regressive = 0, backward = 0;
  for (CurveType curve : {CurveType::bezier, CurveType::catmull_rom, CurveType::c2_interpolating})
    for (int rep = 0; rep < 60; ++rep) {
      ChannelSpec spec = gen.make(curve, 4 + gen.pick(6), gen.pick(2) == 1);
      if (curve != CurveType::bezier)  // uneven spacing makes the interpolating splines regress
        for (std::size_t i = 1; i < spec.points.size(); ++i)
          spec.points[i].x =
              spec.points[i - 1].x + (gen.pick(3) == 0 ? 0.02 : gen.uniform(0.5, 1.5));
      if (spec.wrap && curve != CurveType::bezier)
        spec.period = spec.points.back().x - spec.points.front().x + gen.uniform(0.3, 1.0);
      const reference::ReferenceCurve ref = reference::build_reference(spec);
      const ChannelBuild b = Channel::build(spec);
      ASSERT_TRUE(b.ok()) << describe(spec);
      // Regressive repairs one for one; backward collapses by segment (whether both handles of
      // a segment make one record or two is not fixed by the contract).
      std::vector<Repair> got;
      std::vector<std::size_t> got_backward, want_backward;
      for (const Repair& r : b.channel->repairs()) {
        EXPECT_EQ(r.mode, spec.regression);
        // Contain's records of wide handles inside the region change widths as regressive
        // repairs do (the reference records both the same way).
        if (r.kind != Repair::Kind::backward_handle)
          got.push_back(r);
        else if (got_backward.empty() || got_backward.back() != r.segment)
          got_backward.push_back(r.segment);
      }
      std::vector<reference::RefRepair> want;
      for (const reference::RefRepair& r : ref.repairs) {
        if (r.backward)
          want_backward.push_back(r.segment), ++backward;
        else
          want.push_back(r), ++regressive;
      }
      EXPECT_EQ(got_backward, want_backward) << describe(spec);
      ASSERT_EQ(got.size(), want.size()) << describe(spec);
      for (std::size_t i = 0; i < got.size(); ++i) {
        const reference::RefRepair& e = want[i];
        EXPECT_EQ(got[i].segment, e.segment) << describe(spec);
        EXPECT_NEAR(got[i].old_l1, e.old_l1, 1e-9 * std::max(1.0, std::abs(e.old_l1)))
            << describe(spec);
        EXPECT_NEAR(got[i].old_l2, e.old_l2, 1e-9 * std::max(1.0, std::abs(e.old_l2)))
            << describe(spec);
        EXPECT_NEAR(got[i].new_l1, e.new_l1, 1e-9) << describe(spec);
        EXPECT_NEAR(got[i].new_l2, e.new_l2, 1e-9) << describe(spec);
      }
    }
  // The sweep must actually have exercised both kinds.
  EXPECT_GT(regressive, 20);
  EXPECT_GT(backward, 5);
}

// --- the region test -------------------------------------------------------------------------

// min over a dense grid of t'(u)/3 for widths (l1, l2), from the Bernstein form of t'.
double grid_min_velocity(double l1, double l2) {
  double lo = std::numeric_limits<double>::infinity();
  for (int k = 0; k <= 4000; ++k) {
    const double u = k / 4000.0;
    lo = std::min(lo, (1 - u) * (1 - u) * l1 + 2 * u * (1 - u) * (1 - l1 - l2) + u * u * l2);
  }
  return lo;
}

TEST(ChannelRegion, IsRegressiveAgreesWithBruteForce) {
  reference::SpecGenerator gen(22);
  int yes = 0, no = 0;
  for (int i = 0; i < 20000; ++i) {
    const double l1 = gen.uniform(0, 2.2), l2 = gen.uniform(0, 2.2);
    const double m = grid_min_velocity(l1, l2);
    // Between the margins the grid cannot decide (its min is within ~1e-6 of the true one).
    if (m < -1e-6) {
      EXPECT_TRUE(is_regressive({l1, l2})) << l1 << ", " << l2;
      ++yes;
    } else if (m > 1e-6) {
      EXPECT_FALSE(is_regressive({l1, l2})) << l1 << ", " << l2;
      ++no;
    }
  }
  EXPECT_GT(yes, 1000);
  EXPECT_GT(no, 1000);
}

TEST(ChannelRegion, BoundaryPoints) {
  EXPECT_FALSE(is_regressive({1.0, 1.0}));
  EXPECT_FALSE(is_regressive({1.0, 0.0}));
  EXPECT_FALSE(is_regressive({0.0, 1.0}));
  EXPECT_FALSE(is_regressive({4.0 / 3.0 - 1e-9, 1.0 / 3.0}));
  EXPECT_FALSE(is_regressive({1.1, 0.3}));  // bold S
  EXPECT_TRUE(is_regressive({4.0 / 3.0 + 1e-6, 1.0 / 3.0}));
  EXPECT_TRUE(is_regressive({1.0 + 1e-6, 1.0}));
  EXPECT_TRUE(is_regressive({0.0, 1.0 + 1e-6}));
  EXPECT_TRUE(is_regressive({1.6, 1.6}));
}

TEST(ChannelRegion, HandleWidthsAreNormalised) {
  CubicBezier b;
  b.v = {glm::dvec2{1, 0}, glm::dvec2{1.5, 3}, glm::dvec2{2, -1}, glm::dvec2{5, 2}};
  const HandleWidths w = handle_widths(b);
  EXPECT_DOUBLE_EQ(w.l1, 0.5 / 4);
  EXPECT_DOUBLE_EQ(w.l2, 3.0 / 4);
}

}  // namespace
}  // namespace animcurve
