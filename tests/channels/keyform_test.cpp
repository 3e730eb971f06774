// Key-form channels (docs/channels.md, section 8): each key's interpolation, explicit tangents,
// dual values, single keys and the linear-extrapolation rule, against formulas written out
// here and the independent Bézier evaluator of tests/support.

#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <animcurve/channels/channel.hpp>

#include "channel_builders.hpp"

#include "reference_curve.hpp"

namespace animcurve {
namespace {

Key key(double t, double v, Interp interp = Interp::bezier) {
  Key k;
  k.t = t;
  k.v = v;
  k.interp = interp;
  return k;
}

Tangent given(double slope, std::optional<double> width = std::nullopt) {
  Tangent g;
  g.rule = TangentRule::given;
  g.slope = slope;
  g.width = width;
  return g;
}

using test_support::build;

std::vector<SpecError> errors_of(const ChannelSpec& spec) {
  ChannelBuild b = Channel::build(spec);
  EXPECT_FALSE(b.ok());
  return b.errors;
}

ChannelSpec spec_of(std::vector<Key> keys) {
  ChannelSpec s;
  s.name = "k";
  s.keys = std::move(keys);
  return s;
}

// θ of an explicit Bézier segment from (t0, v0) with out (s0, w0) to (t1, v1) with in (s1, w1),
// by bisection on t(u) and de Casteljau (tests/support), never through the channel's code.
double bezier_reference(double t0, double v0, double s0, double w0, double t1, double v1, double s1,
                        double w1, double t) {
  const reference::Control c{
      {{t0, v0}, {t0 + w0, v0 + s0 * w0}, {t1 - w1, v1 - s1 * w1}, {t1, v1}}};
  return reference::de_casteljau(c, reference::solve_u(c, t)).y;
}

// Cubic Hermite in t on [t0, t1] with end slopes m0, m1 (per unit time).
double hermite_reference(double t0, double v0, double m0, double t1, double v1, double m1,
                         double t) {
  const double h = t1 - t0, s = (t - t0) / h;
  const double h00 = 2 * s * s * s - 3 * s * s + 1, h10 = s * s * s - 2 * s * s + s;
  const double h01 = -2 * s * s * s + 3 * s * s, h11 = s * s * s - s * s;
  return h00 * v0 + h10 * h * m0 + h01 * v1 + h11 * h * m1;
}

TEST(KeyForm, EveryInterpolationIsExactAtItsKeys) {
  const Interp kinds[] = {Interp::held,   Interp::held_next, Interp::linear,
                          Interp::bezier, Interp::hermite,   Interp::sine,
                          Interp::back,   Interp::bounce,    Interp::elastic};
  for (Interp interp : kinds) {
    std::vector<Key> keys;
    for (int i = 0; i < 5; ++i)
      keys.push_back(key(0.3 * i * i + 0.1 * i, std::sin(1.7 * i) * 3, interp));
    const Channel c = build(spec_of(keys));
    for (const Key& k : keys) EXPECT_EQ(c.value(k.t), k.v) << to_string(interp) << " t = " << k.t;
  }
}

TEST(KeyForm, HeldHoldsUntilTheNextKeyAndHeldNextJumpsRightAfterItsKey) {
  const Channel c = build(spec_of({key(0, 1, Interp::held), key(1, 4, Interp::held_next),
                                   key(2, -2, Interp::linear), key(3, 0)}));
  for (double t : {0.0, 0.25, 0.999999}) EXPECT_EQ(c.value(t), 1.0) << t;
  EXPECT_EQ(c.value(1.0), 4.0);
  EXPECT_EQ(c.evaluate_left(1.0).value, 1.0);  // the held value arrives at the key
  for (double t : {std::nextafter(1.0, 2.0), 1.5, 1.9999}) EXPECT_EQ(c.value(t), -2.0) << t;
  EXPECT_EQ(c.value(2.0), -2.0);
  EXPECT_DOUBLE_EQ(c.value(2.5), -1.0);  // linear from −2 to 0
}

TEST(KeyForm, ExplicitTangentsMatchTheBezierTheyDescribe) {
  // Differing in and out tangents at the middle key (a broken tangent), explicit widths and
  // one-third defaults.
  Key a = key(0, 0), b = key(1.5, 2), c = key(2, -1);
  a.out = given(3, 0.4);
  b.in = given(-1, 0.2);
  b.out = given(4);  // width: a third of [1.5, 2]
  c.in = given(0.5, 0.1);
  const Channel ch = build(spec_of({a, b, c}));
  EXPECT_TRUE(ch.repairs().empty());
  for (double t = 0; t <= 2.0; t += 1.0 / 64) {
    const double expected = t <= 1.5 ? bezier_reference(0, 0, 3, 0.4, 1.5, 2, -1, 0.2, t)
                                     : bezier_reference(1.5, 2, 4, 0.5 / 3, 2, -1, 0.5, 0.1, t);
    EXPECT_NEAR(ch.value(t), expected, 1e-12) << t;
  }
  // The slopes on either side of the broken key are the given ones.
  EXPECT_NEAR(ch.evaluate_left(1.5).slope, -1.0, 1e-9);
  EXPECT_NEAR(ch.evaluate(1.5).slope, 4.0, 1e-9);
}

TEST(KeyForm, HermiteUsesOnlyTheSlopes) {
  Key a = key(0, 1, Interp::hermite), b = key(2, 3, Interp::hermite);
  a.out = given(-2, 1.9);  // the width is ignored by hermite
  b.in = given(5, 0.01);
  const Channel c = build(spec_of({a, b}));
  for (double t = 0; t <= 2; t += 0.125) {
    EXPECT_NEAR(c.value(t), hermite_reference(0, 1, -2, 2, 3, 5, t), 1e-12) << t;
  }
}

TEST(KeyForm, DualValuedKeyArrivesAtVInAndIsV) {
  Key a = key(0, 0, Interp::linear), b = key(1, 5, Interp::linear), c = key(2, 7);
  b.v_in = 2;
  const Channel ch = build(spec_of({a, b, c}));
  EXPECT_EQ(ch.value(1.0), 5.0);
  EXPECT_EQ(ch.evaluate_left(1.0).value, 2.0);
  EXPECT_DOUBLE_EQ(ch.value(0.5), 1.0);  // the segment ends at v_in = 2
  EXPECT_DOUBLE_EQ(ch.value(1.5), 6.0);  // and the next starts at v = 5
}

TEST(KeyForm, VInOnTheFirstKeyOfAWrappedChannelIsTheSeam) {
  Key a = key(0, 1, Interp::linear), b = key(1, 3, Interp::linear);
  a.v_in = 0;
  ChannelSpec s = spec_of({a, b});
  s.wrap = true;
  s.period = 2;
  const Channel ch = build(s);
  EXPECT_EQ(ch.value(0.0), 1.0);
  EXPECT_EQ(ch.evaluate_left(2.0).value, 0.0);
  EXPECT_DOUBLE_EQ(ch.value(1.5), 1.5);  // from 3 at t = 1 to v_in 0 at t = 2
  EXPECT_EQ(analyze_loop_seam(ch, 2.0).continuity, Continuity::discontinuous);
}

TEST(KeyForm, WrappedChannelsArePeriodicAndDropTheirClosingKey) {
  ChannelSpec s =
      spec_of({key(0, 0), key(0.7, 2, Interp::hermite), key(1.4, -1, Interp::linear), key(2, 0)});
  s.wrap = true;
  s.period = 2;
  const Channel ch = build(s);
  ASSERT_TRUE(ch.dropped_closing_key().has_value());
  EXPECT_EQ(ch.keys().size(), 3u);
  for (double t = 0; t < 2; t += 0.0625) {
    EXPECT_NEAR(ch.value(t + 6), ch.value(t), 1e-12) << t;
    EXPECT_NEAR(ch.value(t - 4), ch.value(t), 1e-12) << t;
  }
}

TEST(KeyForm, LinearExtrapolationFollowsTheEndKeysInterpolation) {
  // After the last key: its out slope when bezier (a zero-width tangent's slope counts)...
  Key a = key(0, 1), b = key(1, 2);
  a.in = given(-3, 0);
  b.out = given(0.5, 0);
  ChannelSpec s = spec_of({a, b});
  s.pre = s.post = Extrapolation::linear;
  Channel c = build(s);
  EXPECT_DOUBLE_EQ(c.value(3), 2 + 0.5 * 2);
  EXPECT_DOUBLE_EQ(c.value(-2), 1 + (-3) * (-2));
  // ... the line through the two end keys when the end key is linear, whatever its tangent ...
  s.keys[0].interp = Interp::linear;
  s.keys[1].interp = Interp::linear;
  c = build(s);
  EXPECT_DOUBLE_EQ(c.value(3), 2 + 1 * 2);
  EXPECT_DOUBLE_EQ(c.value(-2), 1 - 2);
  // ... and flat when it is held.
  s.keys[0].interp = Interp::held;
  s.keys[1].interp = Interp::held;
  c = build(s);
  EXPECT_EQ(c.value(3), 2.0);
  EXPECT_EQ(c.value(-2), 1.0);
}

TEST(KeyForm, TheLastSegmentsKindDoesNotDecideTheSlopeAfterTheLastKey) {
  // The segment into the last key is bezier; the last key is linear: the chord slope applies.
  Key a = key(0, 0, Interp::bezier), b = key(2, 4, Interp::linear);
  a.out = given(10);
  b.in = given(-10);
  ChannelSpec s = spec_of({a, b});
  s.post = Extrapolation::linear;
  const Channel c = build(s);
  EXPECT_DOUBLE_EQ(c.value(3), 4 + 2);
}

TEST(KeyForm, ASingleKeyIsConstantInsideAndExtrapolatesAlongItsTangents) {
  Key k = key(1, 5);
  k.in = given(2);
  k.out = given(-1);
  ChannelSpec s = spec_of({k});
  EXPECT_EQ(build(s).value(4), 5.0);  // hold
  s.pre = s.post = Extrapolation::linear;
  const Channel c = build(s);
  EXPECT_EQ(c.value(1), 5.0);
  EXPECT_DOUBLE_EQ(c.value(3), 5 - 2);
  EXPECT_DOUBLE_EQ(c.value(0), 5 - 2);
}

TEST(KeyForm, CycleExtrapolationRepeatsTheKeyedRange) {
  ChannelSpec s = spec_of({key(0, 0, Interp::linear), key(1, 3, Interp::held), key(2, 1)});
  s.pre = s.post = Extrapolation::cycle;
  const Channel c = build(s);
  for (double t = 0; t < 2; t += 0.125) EXPECT_NEAR(c.value(t + 4), c.value(t), 1e-12) << t;
}

TEST(KeyForm, EasingIsExactAtBothKeysAndStaysOnItsCurve) {
  // Quadratic ease-in from 1 to 5 over [0, 2]: θ = 1 + 4 (t/2)².
  Key a = key(0, 1, Interp::quad), b = key(2, 5);
  a.ease = Ease::in;
  const Channel c = build(spec_of({a, b}));
  EXPECT_EQ(c.value(0), 1.0);
  EXPECT_EQ(c.value(2), 5.0);
  for (double t = 0.125; t < 2; t += 0.125)
    EXPECT_NEAR(c.value(t), 1 + 4 * (t / 2) * (t / 2), 1e-12);
}

TEST(KeyForm, ContainScalesBackEveryWideHandleWhetherOrNotTheSegmentRegresses) {
  // Widths (1.1, 0.3) of the interval: bold but still a function of time.
  Key a = key(0, 0), b = key(1, 1);
  a.out = given(1, 1.1);
  b.in = given(1, 0.3);
  ChannelSpec s = spec_of({a, b});
  s.regression = RegressionMode::keep_ratio;
  EXPECT_TRUE(build(s).repairs().empty());
  s.regression = RegressionMode::contain;
  const Channel c = build(s);
  ASSERT_EQ(c.repairs().size(), 1u);
  EXPECT_EQ(c.repairs()[0].kind, Repair::Kind::contained);
  const HandleWidths w = handle_widths(c.segments()[0].bezier);
  EXPECT_DOUBLE_EQ(w.l1, 1.0);
  EXPECT_DOUBLE_EQ(w.l2, 0.3);
  EXPECT_DOUBLE_EQ(c.segments()[0].bezier.v[1].y, 1.0);  // along its own direction: slope 1
}

TEST(KeyForm, BadKeysAreRefusedWithTheirPlace) {
  {
    Key a = key(0, 0), b = key(1, 1);
    a.out = given(1, -0.5);
    const auto e = errors_of(spec_of({a, b}));
    EXPECT_EQ(e.at(0).where, "/keys/0/out/width");
  }
  {
    Key a = key(0, 0), b = key(1, 1);
    a.v_in = 3;
    const auto e = errors_of(spec_of({a, b}));
    EXPECT_EQ(e.at(0).where, "/keys/0/v_in");
  }
  {
    Key a = key(0, 0), b = key(1, 1);
    b.in = given(std::numeric_limits<double>::infinity());
    const auto e = errors_of(spec_of({a, b}));
    EXPECT_EQ(e.at(0).where, "/keys/1/in/slope");
  }
  {
    const auto e = errors_of(spec_of({key(0, 0), key(0, 1)}));
    EXPECT_EQ(e.at(0).where, "/keys/1/t");
  }
  {
    ChannelSpec s = spec_of({key(0, 0), key(1, 1)});
    s.points = {{0, 0}};
    EXPECT_EQ(errors_of(s).at(0).where, "");
  }
  {
    Key a = key(0, 0, Interp::elastic), b = key(1, 1);
    a.period = 0.0;
    EXPECT_EQ(errors_of(spec_of({a, b})).at(0).where, "/keys/0/period");
  }
}

}  // namespace
}  // namespace animcurve
