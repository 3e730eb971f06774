// The tangent rules of key-form channels other than Blender's automatic handles (given, flat,
// linear, spline, auto-ease, monotone), resolved by detail::resolve_tangents. Expected values
// are hand formulas written out here, values printed by scripts/animx_reference.py (which
// re-derives Autodesk AnimX's auto tangent in Python), and OpenUSD Ts's published test case.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "../../channels/src/tangents.hpp"

namespace animcurve {
namespace {

using detail::ResolvedKey;
using detail::TangentInput;

constexpr double kTol = 1e-12;

Key key(double t, double v, TangentRule rule) {
  Key k;
  k.t = t;
  k.v = v;
  k.in.rule = rule;
  k.out.rule = rule;
  return k;
}

std::vector<Key> keys(const std::vector<std::pair<double, double>>& tv, TangentRule rule) {
  std::vector<Key> out;
  for (const auto& [t, v] : tv) out.push_back(key(t, v, rule));
  return out;
}

std::vector<ResolvedKey> resolve(const std::vector<Key>& ks) {
  TangentInput in;
  in.keys = ks;
  return detail::resolve_tangents(in);
}

std::vector<ResolvedKey> resolve_cyclic(const std::vector<Key>& ks, double period,
                                        double value_shift = 0.0) {
  TangentInput in;
  in.keys = ks;
  in.cyclic = true;
  in.period = period;
  in.value_shift = value_shift;
  return detail::resolve_tangents(in);
}

// θ on the segment from key a (value v) to key b (value v_in or v) at Bézier parameter u.
double bezier_value(const Key& a, const ResolvedKey& ra, const Key& b, const ResolvedKey& rb,
                    double u) {
  const double p0 = a.v, p3 = b.v_in.value_or(b.v);
  const double p1 = p0 + ra.out.slope * ra.out.width;
  const double p2 = p3 - rb.in.slope * rb.in.width;
  const double s = 1.0 - u;
  return s * s * s * p0 + 3.0 * s * s * u * p1 + 3.0 * s * u * u * p2 + u * u * u * p3;
}

// A small deterministic generator (no dependence on the standard library's distributions).
struct Lcg {
  std::uint64_t state;
  double next() {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return static_cast<double>(state >> 11) / 9007199254740992.0;  // [0, 1)
  }
};

// --- given ------------------------------------------------------------------------------------

TEST(TangentRules, GivenKeepsSlopeAndWidthAndDefaultsTheWidthToAThird) {
  std::vector<Key> ks = keys({{0.0, 0.0}, {1.5, 2.0}, {2.1, 1.0}}, TangentRule::given);
  ks[0].in.slope = -4.0;
  ks[0].out.slope = 2.5;
  ks[0].out.width = 0.25;
  ks[1].in.slope = 7.0;
  ks[1].out.slope = -1.0;
  ks[2].in.slope = 0.5;
  ks[2].in.width = 0.0;
  ks[2].out.slope = 3.0;
  const auto r = resolve(ks);
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r[0].in.slope, -4.0);
  EXPECT_NEAR(r[0].in.width, 1.5 / 3.0, kTol);  // open outer side: the other side's interval
  EXPECT_EQ(r[0].out.slope, 2.5);
  EXPECT_EQ(r[0].out.width, 0.25);
  EXPECT_EQ(r[1].in.slope, 7.0);
  EXPECT_NEAR(r[1].in.width, 1.5 / 3.0, kTol);
  EXPECT_EQ(r[1].out.slope, -1.0);
  EXPECT_NEAR(r[1].out.width, (2.1 - 1.5) / 3.0, kTol);
  EXPECT_EQ(r[2].in.slope, 0.5);
  EXPECT_EQ(r[2].in.width, 0.0);
  EXPECT_EQ(r[2].out.slope, 3.0);
  EXPECT_NEAR(r[2].out.width, (2.1 - 1.5) / 3.0, kTol);

  // Cyclic: the outer sides take a third of the wrap interval t0 + L − t_last.
  const auto c = resolve_cyclic(ks, 3.0);
  EXPECT_NEAR(c[0].in.width, (0.0 + 3.0 - 2.1) / 3.0, kTol);
  EXPECT_NEAR(c[2].out.width, (0.0 + 3.0 - 2.1) / 3.0, kTol);
  EXPECT_EQ(c[0].out.width, 0.25);
}

// --- flat -------------------------------------------------------------------------------------

TEST(TangentRules, FlatIsZeroWithAThirdOfTheInterval) {
  const std::vector<Key> ks =
      keys({{0.0, 3.0}, {0.5, -1.0}, {2.0, 8.0}, {2.25, 8.5}}, TangentRule::flat);
  for (const auto& r : {resolve(ks), resolve_cyclic(ks, 4.0)}) {
    for (const ResolvedKey& k : r) {
      EXPECT_EQ(k.in.slope, 0.0);
      EXPECT_EQ(k.out.slope, 0.0);
    }
  }
  const auto r = resolve(ks);
  EXPECT_NEAR(r[0].in.width, 0.5 / 3.0, kTol);
  EXPECT_NEAR(r[1].in.width, 0.5 / 3.0, kTol);
  EXPECT_NEAR(r[1].out.width, 1.5 / 3.0, kTol);
  EXPECT_NEAR(r[3].out.width, 0.25 / 3.0, kTol);
}

// --- linear -----------------------------------------------------------------------------------

TEST(TangentRules, LinearIsTheChordTowardTheNeighbourOnThatSide) {
  const std::vector<Key> ks =
      keys({{0.0, 1.0}, {2.0, 5.0}, {3.0, 2.0}, {7.0, 2.0}}, TangentRule::linear);
  const auto r = resolve(ks);
  // Interior sides: (v_neighbour − v) / (t_neighbour − t) toward that side's neighbour.
  EXPECT_NEAR(r[1].in.slope, (5.0 - 1.0) / (2.0 - 0.0), kTol);
  EXPECT_NEAR(r[1].out.slope, (2.0 - 5.0) / (3.0 - 2.0), kTol);
  EXPECT_NEAR(r[2].in.slope, (2.0 - 5.0) / (3.0 - 2.0), kTol);
  EXPECT_NEAR(r[2].out.slope, (2.0 - 2.0) / (7.0 - 3.0), kTol);
  EXPECT_NEAR(r[1].out.width, 1.0 / 3.0, kTol);
  EXPECT_NEAR(r[2].out.width, 4.0 / 3.0, kTol);
  // Open ends: the chord on the other side.
  EXPECT_NEAR(r[0].in.slope, 2.0, kTol);
  EXPECT_NEAR(r[0].out.slope, 2.0, kTol);
  EXPECT_NEAR(r[3].out.slope, 0.0, kTol);
  // Cyclic ends: the chord across the wrap, to the first key one period on (L = 9).
  const auto c = resolve_cyclic(ks, 9.0);
  EXPECT_NEAR(c[3].out.slope, (1.0 - 2.0) / (0.0 + 9.0 - 7.0), kTol);
  EXPECT_NEAR(c[0].in.slope, (1.0 - 2.0) / (0.0 - (7.0 - 9.0)), kTol);
  EXPECT_NEAR(c[0].in.width, 2.0 / 3.0, kTol);
}

TEST(TangentRules, LinearChordsEndAtTheLeftValueOfADualValuedKey) {
  std::vector<Key> ks = keys({{0.0, 0.0}, {1.0, 4.0}, {3.0, 0.0}}, TangentRule::linear);
  ks[1].v_in = 1.0;  // the segment from key 0 ends at 1, the one to key 2 starts at 4
  const auto r = resolve(ks);
  EXPECT_NEAR(r[0].out.slope, (1.0 - 0.0) / 1.0, kTol);
  EXPECT_NEAR(r[1].in.slope, (1.0 - 0.0) / 1.0, kTol);
  EXPECT_NEAR(r[1].out.slope, (0.0 - 4.0) / 2.0, kTol);
  EXPECT_NEAR(r[2].in.slope, (0.0 - 4.0) / 2.0, kTol);
}

// --- spline -----------------------------------------------------------------------------------

// Maya's spline tangent: (v_next − v_prev) / (t_next − t_prev), AnimX's "default spline slope"
// (the unclamped target of its legacy Auto tangent); one-sided chords at open ends.
TEST(TangentRules, SplineIsTheChordBetweenTheNeighbours) {
  const std::vector<Key> ks =
      keys({{0.0, 0.0}, {1.0, 1.0}, {3.0, 2.0}, {6.0, 3.0}, {7.0, 0.0}}, TangentRule::spline);
  const auto r = resolve(ks);
  // scripts/animx_reference.py, case "open": 0.6666666666666666, 0.4, -0.5.
  const double expected[] = {(1.0 - 0.0) / (1.0 - 0.0), (2.0 - 0.0) / (3.0 - 0.0),
                             (3.0 - 1.0) / (6.0 - 1.0), (0.0 - 2.0) / (7.0 - 3.0),
                             (0.0 - 3.0) / (7.0 - 6.0)};
  EXPECT_NEAR(expected[1], 0.6666666666666666, kTol);
  EXPECT_NEAR(expected[2], 0.4, kTol);
  EXPECT_NEAR(expected[3], -0.5, kTol);
  for (std::size_t i = 0; i < ks.size(); ++i) {
    EXPECT_NEAR(r[i].in.slope, expected[i], kTol) << "key " << i;
    EXPECT_NEAR(r[i].out.slope, expected[i], kTol) << "key " << i;
  }
  // Unlike auto-ease, a spline tangent is not flattened at an extremum (key 3).
  EXPECT_LT(r[3].in.slope, 0.0);
  EXPECT_NEAR(r[2].in.width, 2.0 / 3.0, kTol);
  EXPECT_NEAR(r[2].out.width, 1.0, kTol);
}

TEST(TangentRules, SplineOnACyclicChannelUsesTheWrappedNeighbours) {
  const std::vector<Key> ks = keys({{0.0, 0.0}, {1.0, 2.0}, {2.5, 1.0}}, TangentRule::spline);
  const auto c = resolve_cyclic(ks, 3.5);
  // scripts/animx_reference.py, case "wrapped": 0.5, 0.4, -0.8.
  EXPECT_NEAR(c[0].out.slope, (2.0 - 1.0) / (1.0 - (2.5 - 3.5)), kTol);
  EXPECT_NEAR(c[0].out.slope, 0.5, kTol);
  EXPECT_NEAR(c[1].out.slope, 0.4, kTol);
  EXPECT_NEAR(c[2].in.slope, (0.0 - 2.0) / (0.0 + 3.5 - 1.0), kTol);
  EXPECT_NEAR(c[2].in.slope, -0.8, kTol);
  // Open, the ends are one-sided instead.
  const auto o = resolve(ks);
  EXPECT_NEAR(o[0].out.slope, 2.0, kTol);
  EXPECT_NEAR(o[2].in.slope, (1.0 - 2.0) / 1.5, kTol);
}

TEST(TangentRules, MovingAKeyChangesItsNeighboursSplineTangentsNotItsOwn) {
  std::vector<Key> ks =
      keys({{0.0, 0.0}, {1.0, 1.0}, {3.0, 2.0}, {6.0, 3.0}, {7.0, 0.0}}, TangentRule::spline);
  const auto before = resolve(ks);
  ks[2].v = 5.0;
  const auto after = resolve(ks);
  EXPECT_EQ(after[2].in.slope, before[2].in.slope);  // its own value is not in its chord
  EXPECT_NE(after[1].in.slope, before[1].in.slope);
  EXPECT_NE(after[3].in.slope, before[3].in.slope);
  EXPECT_NEAR(after[1].in.slope, (5.0 - 0.0) / 3.0, kTol);
  EXPECT_NEAR(after[3].in.slope, (0.0 - 5.0) / 4.0, kTol);
  EXPECT_EQ(after[0].out.slope, before[0].out.slope);  // not a neighbour of key 2
  EXPECT_EQ(after[4].in.slope, before[4].in.slope);
  // Moving key 2 in time changes its neighbours' widths and slopes too.
  ks[2].t = 4.0;
  const auto moved = resolve(ks);
  EXPECT_NEAR(moved[1].out.width, 3.0 / 3.0, kTol);
  EXPECT_NEAR(moved[3].in.width, 2.0 / 3.0, kTol);
  EXPECT_NEAR(moved[3].in.slope, (0.0 - 5.0) / (7.0 - 4.0), kTol);
}

// --- auto-ease --------------------------------------------------------------------------------

struct Expected {
  double in_slope, in_width, out_slope, out_width;
};

void expect_keys(const std::vector<ResolvedKey>& r, const std::vector<Expected>& e) {
  ASSERT_EQ(r.size(), e.size());
  for (std::size_t i = 0; i < e.size(); ++i) {
    EXPECT_NEAR(r[i].in.slope, e[i].in_slope, kTol) << "key " << i;
    EXPECT_NEAR(r[i].in.width, e[i].in_width, kTol) << "key " << i;
    EXPECT_NEAR(r[i].out.slope, e[i].out_slope, kTol) << "key " << i;
    EXPECT_NEAR(r[i].out.width, e[i].out_width, kTol) << "key " << i;
  }
}

// Values printed by scripts/animx_reference.py (AnimX's autoTangent / _autoTangent with
// TangentType::AutoEase, re-derived in Python), case "open".
TEST(TangentRules, AutoEaseMatchesAnimXOnAnOpenChannel) {
  const std::vector<Key> ks =
      keys({{0.0, 0.0}, {1.0, 1.0}, {3.0, 2.0}, {6.0, 3.0}, {7.0, 0.0}}, TangentRule::auto_ease);
  expect_keys(resolve(ks),
              {
                  {0.0, 0.3333333333333333, 0.0, 0.3333333333333333},
                  {0.8703703703703703, 0.3333333333333333, 0.8703703703703703, 0.6666666666666666},
                  {0.4413333333333333, 0.6666666666666666, 0.4413333333333333, 1.0},
                  {0.0, 1.0, 0.0, 0.3333333333333333},
                  {0.0, 0.3333333333333333, 0.0, 0.3333333333333333},
              });
  // The same key 1 by hand: chords 1 and 0.5, f = 1/3, u = f − 1/2,
  // g = 0.5 + u(1.5 − 2u²), slope (1 − g)·1 + g·0.5.
  const double u = 1.0 / 3.0 - 0.5, g = 0.5 + u * (1.5 - 2.0 * u * u);
  EXPECT_NEAR(resolve(ks)[1].out.slope, (1.0 - g) * 1.0 + g * 0.5, kTol);
}

// OpenUSD pxr/base/ts/testenv/testTsTangentAlgorithms.py, test_TsTangentAlgorithmAutoEase:
// knots (0, 0), (3, 2), (6, 3); the middle knot is halfway (f = 0.5, where AnimX's and Ts's
// easing agree) so its slope is the mean of 2/3 and 1/3 = 0.5 with widths 1.0, and the end
// knots' inner sides are flat with width 1.0.
TEST(TangentRules, AutoEaseMatchesOpenUSDsThreeKnotCase) {
  const std::vector<Key> ks = keys({{0.0, 0.0}, {3.0, 2.0}, {6.0, 3.0}}, TangentRule::auto_ease);
  const auto r = resolve(ks);
  EXPECT_NEAR(r[1].in.slope, 0.5, kTol);
  EXPECT_NEAR(r[1].out.slope, 0.5, kTol);
  EXPECT_NEAR(r[1].in.width, 1.0, kTol);
  EXPECT_NEAR(r[1].out.width, 1.0, kTol);
  EXPECT_EQ(r[0].out.slope, 0.0);
  EXPECT_NEAR(r[0].out.width, 1.0, kTol);
  EXPECT_EQ(r[2].in.slope, 0.0);
  EXPECT_NEAR(r[2].in.width, 1.0, kTol);
}

TEST(TangentRules, AutoEaseClampsToThreeTimesTheSmallerChord) {
  // scripts/animx_reference.py, case "clamped_to_three_chords".
  const std::vector<Key> ks =
      keys({{0.0, 0.0}, {1.0, 0.1}, {1.1, 5.0}, {2.0, 6.0}}, TangentRule::auto_ease);
  const auto r = resolve(ks);
  EXPECT_NEAR(r[1].out.slope, 0.30000000000000004, kTol);
  EXPECT_NEAR(r[1].out.slope, 3.0 * 0.1, kTol);
  EXPECT_NEAR(r[2].in.slope, 3.3333333333333335, 1e-11);
  EXPECT_NEAR(r[2].in.slope, 3.0 * (6.0 - 5.0) / (2.0 - 1.1), 1e-11);
  // A zero chord on either side flattens (case "zero_chord").
  const auto z = resolve(keys({{0.0, 1.0}, {1.0, 1.0}, {2.0, 3.0}}, TangentRule::auto_ease));
  EXPECT_EQ(z[1].in.slope, 0.0);
  EXPECT_EQ(z[1].out.slope, 0.0);
}

TEST(TangentRules, AutoEaseOnCyclicChannels) {
  // scripts/animx_reference.py, case "wrapped": only key 2 is between its neighbours' values.
  const std::vector<Key> w = keys({{0.0, 0.0}, {1.0, 2.0}, {2.5, 1.0}}, TangentRule::auto_ease);
  expect_keys(resolve_cyclic(w, 3.5),
              {
                  {0.0, 0.3333333333333333, 0.0, 0.3333333333333333},
                  {0.0, 0.3333333333333333, 0.0, 0.5},
                  {-0.8826666666666666, 0.5, -0.8826666666666666, 0.3333333333333333},
              });
  // Open, key 2 is an end key and flat.
  EXPECT_EQ(resolve(w)[2].in.slope, 0.0);

  // Case "cycle_offset_same_phase": a channel cycling with offset on both sides, period =
  // last t − first t; keys 0 and 3 are the same phase point and get the same tangents.
  const std::vector<Key> s =
      keys({{0.0, 0.0}, {1.0, 2.0}, {2.5, 3.0}, {4.0, 4.0}}, TangentRule::auto_ease);
  const auto r = resolve_cyclic(s, 4.0, 4.0);
  expect_keys(r, {
                     {1.5306666666666666, 0.5, 1.5306666666666666, 0.3333333333333333},
                     {1.5306666666666664, 0.3333333333333333, 1.5306666666666662, 0.5},
                     {0.6666666666666666, 0.5, 0.6666666666666666, 0.5},
                     {1.5306666666666666, 0.5, 1.5306666666666666, 0.3333333333333333},
                 });
}

TEST(TangentRules, AutoEaseIsFlatAtADualValuedKey) {
  // OpenUSD's Ts: a dual-valued knot is a discontinuity, its auto-ease slopes are 0.
  std::vector<Key> ks = keys({{0.0, 0.0}, {1.0, 1.0}, {2.0, 2.0}}, TangentRule::auto_ease);
  ks[1].v_in = 0.5;
  const auto r = resolve(ks);
  EXPECT_EQ(r[1].in.slope, 0.0);
  EXPECT_EQ(r[1].out.slope, 0.0);
}

TEST(TangentRules, MovingAKeyChangesItsNeighboursAutoEaseTangents) {
  std::vector<Key> ks =
      keys({{0.0, 0.0}, {1.0, 1.0}, {3.0, 2.0}, {6.0, 3.0}, {8.0, 5.0}}, TangentRule::auto_ease);
  const auto before = resolve(ks);
  ks[2].v = 2.5;
  const auto after = resolve(ks);
  EXPECT_NE(after[1].out.slope, before[1].out.slope);
  EXPECT_NE(after[2].out.slope, before[2].out.slope);
  EXPECT_NE(after[3].in.slope, before[3].in.slope);
  EXPECT_EQ(after[0].out.slope, 0.0);
  EXPECT_EQ(after[4].in.slope, 0.0);
}

// AnimX's clamp keeps the handles inside the value range of the neighbouring keys.
TEST(TangentRules, AutoEaseHandlesStayBetweenTheNeighbouringValues) {
  Lcg rng{12345};
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<Key> ks;
    double t = 0.0;
    for (int i = 0; i < 8; ++i) {
      t += 0.01 + 3.0 * rng.next();
      ks.push_back(key(t, 10.0 * rng.next() - 5.0, TangentRule::auto_ease));
    }
    const auto r = resolve(ks);
    for (std::size_t i = 0; i + 1 < ks.size(); ++i) {
      const double lo = std::min(ks[i].v, ks[i + 1].v), hi = std::max(ks[i].v, ks[i + 1].v);
      const double h1 = ks[i].v + r[i].out.slope * r[i].out.width;
      const double h2 = ks[i + 1].v - r[i + 1].in.slope * r[i + 1].in.width;
      EXPECT_GE(h1, lo - 1e-12);
      EXPECT_LE(h1, hi + 1e-12);
      EXPECT_GE(h2, lo - 1e-12);
      EXPECT_LE(h2, hi + 1e-12);
    }
  }
}

// --- monotone ---------------------------------------------------------------------------------

TEST(TangentRules, MonotoneIsFritschCarlson) {
  // Chords 0.1, 2.9, 0.1. Initial slopes: the end chords at the ends, the chord mean 1.5 inside.
  // Segment 0: α = 0.1/0.1 = 1, β = 1.5/0.1 = 15, α² + β² = 226 > 9, so both scale by
  // τ = 3/√226. Segment 1: α = (4.5/√226)/2.9, β = 1.5/2.9, inside the circle. Segment 2
  // mirrors segment 0.
  const std::vector<Key> ks =
      keys({{0.0, 0.0}, {1.0, 0.1}, {2.0, 3.0}, {3.0, 3.1}}, TangentRule::monotone);
  const auto r = resolve(ks);
  const double tau = 3.0 / std::sqrt(226.0);
  const double expected[] = {tau * 0.1, tau * 15.0 * 0.1, tau * 15.0 * 0.1, tau * 0.1};
  for (std::size_t i = 0; i < ks.size(); ++i) {
    EXPECT_NEAR(r[i].in.slope, expected[i], kTol) << "key " << i;
    EXPECT_NEAR(r[i].out.slope, expected[i], kTol) << "key " << i;
    EXPECT_NEAR(r[i].out.width, 1.0 / 3.0, kTol);
  }
  // A plateau and an extremum: 0 at both keys of the flat chord.
  const auto p =
      resolve(keys({{0.0, 0.0}, {1.0, 1.0}, {2.0, 1.0}, {3.0, 3.0}}, TangentRule::monotone));
  EXPECT_EQ(p[1].out.slope, 0.0);
  EXPECT_EQ(p[2].in.slope, 0.0);
  EXPECT_NEAR(p[0].out.slope, 1.0, kTol);
  EXPECT_NEAR(p[3].in.slope, 2.0, kTol);
}

TEST(TangentRules, MonotoneNeverOvershoots) {
  Lcg rng{777};
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<Key> ks;
    double t = 0.0, v = 0.0;
    for (int i = 0; i < 10; ++i) {
      t += 0.05 + 2.0 * rng.next();
      const double r = rng.next();
      v += r < 0.25 ? 0.0 : (r < 0.5 ? 20.0 * rng.next() - 10.0 : 0.2 * rng.next() - 0.1);
      ks.push_back(key(t, v, TangentRule::monotone));
    }
    const bool cyclic = trial % 2 == 1;
    const double period = t - ks.front().t + 1.0;
    const auto r = cyclic ? resolve_cyclic(ks, period) : resolve(ks);
    for (std::size_t i = 0; i + 1 < ks.size(); ++i) {
      const double a = ks[i].v, b = ks[i + 1].v;
      const double lo = std::min(a, b), hi = std::max(a, b);
      double previous = a;
      for (int s = 1; s <= 64; ++s) {
        const double x = bezier_value(ks[i], r[i], ks[i + 1], r[i + 1], s / 64.0);
        EXPECT_GE(x, lo - 1e-9) << "trial " << trial << " segment " << i;
        EXPECT_LE(x, hi + 1e-9) << "trial " << trial << " segment " << i;
        if (b >= a) {
          EXPECT_GE(x, previous - 1e-9);
        } else {
          EXPECT_LE(x, previous + 1e-9);
        }
        previous = x;
      }
    }
  }
}

TEST(TangentRules, MonotoneOnACyclicChannelUsesTheWrapChord) {
  // Wrap chord from (2, 2) to (0 + 4, 0): −1. Key 0: chords −1 and 1 → extremum → 0.
  // Key 2: chords 0.5 and −1 → 0. Key 1: chords 1 and 0.5 → 0.75. Open, key 0 takes its
  // one chord 1 and key 2 its chord 0.5.
  const std::vector<Key> ks = keys({{0.0, 0.0}, {1.0, 1.0}, {2.0, 1.5}}, TangentRule::monotone);
  const auto c = resolve_cyclic(ks, 3.5);
  EXPECT_EQ(c[0].out.slope, 0.0);
  EXPECT_EQ(c[2].in.slope, 0.0);
  EXPECT_NEAR(c[1].in.slope, 0.75, kTol);
  const auto o = resolve(ks);
  EXPECT_NEAR(o[0].out.slope, 1.0, kTol);
  EXPECT_NEAR(o[2].in.slope, 0.5, kTol);
}

// --- mixed rules, edge cases ------------------------------------------------------------------

TEST(TangentRules, EachSideFollowsItsOwnRule) {
  std::vector<Key> ks = keys({{0.0, 0.0}, {1.0, 1.0}, {3.0, 2.0}}, TangentRule::flat);
  ks[1].in.rule = TangentRule::linear;
  ks[1].out.rule = TangentRule::spline;
  const auto r = resolve(ks);
  EXPECT_NEAR(r[1].in.slope, 1.0, kTol);
  EXPECT_NEAR(r[1].out.slope, 2.0 / 3.0, kTol);
  EXPECT_EQ(r[0].out.slope, 0.0);
  EXPECT_EQ(r[2].in.slope, 0.0);
}

TEST(TangentRules, SingleKeyAndNoKeys) {
  const std::vector<Key> none;
  EXPECT_TRUE(resolve(none).empty());
  for (TangentRule rule : {TangentRule::flat, TangentRule::linear, TangentRule::spline,
                           TangentRule::auto_ease, TangentRule::monotone}) {
    const std::vector<Key> one = {key(2.0, 5.0, rule)};
    const auto r = resolve(one);
    ASSERT_EQ(r.size(), 1u);
    EXPECT_EQ(r[0].in.slope, 0.0);
    EXPECT_EQ(r[0].out.slope, 0.0);
    EXPECT_GT(r[0].in.width, 0.0);
    // Cyclic with a value shift: the neighbours are the key itself one period away.
    const auto c = resolve_cyclic(one, 2.0, 1.0);
    EXPECT_NEAR(c[0].in.width, 2.0 / 3.0, kTol);
    if (rule == TangentRule::linear || rule == TangentRule::spline ||
        rule == TangentRule::monotone) {
      EXPECT_NEAR(c[0].out.slope, 0.5, kTol);
    }
  }
}

TEST(TangentRules, ExtremeInputGivesFiniteTangents) {
  for (TangentRule rule : {TangentRule::given, TangentRule::flat, TangentRule::linear,
                           TangentRule::spline, TangentRule::auto_ease, TangentRule::monotone}) {
    const std::vector<Key> ks = keys({{-1e308, -1.7e308},
                                      {0.0, 1.7e308},
                                      {1e-300, -1.7e308},
                                      {2e-300, 1.7e308},
                                      {1e308, 1.7e308}},
                                     rule);
    for (const auto& r :
         {resolve(ks), resolve_cyclic(ks, 1.7e308), resolve_cyclic(ks, std::nan(""))}) {
      for (const ResolvedKey& k : r) {
        EXPECT_TRUE(std::isfinite(k.in.slope) && std::isfinite(k.out.slope));
        EXPECT_TRUE(std::isfinite(k.in.width) && std::isfinite(k.out.width));
        EXPECT_GE(k.in.width, 0.0);
        EXPECT_GE(k.out.width, 0.0);
      }
    }
  }
}

}  // namespace
}  // namespace animcurve
