// Properties of random channels (fixed seeds) that need no reference: exact values at keys,
// monotonic t(u) on every segment after repair, periodicity of wrapped channels, the loop-seam
// continuity class, and extrapolation (hold, linear, cycle, cycle-offset, oscillate) in mixed
// pre/post combinations, checked against hand-computed values.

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
using reference::SpecGenerator;

std::optional<Channel> build_ok(const ChannelSpec& spec) {
  ChannelBuild b = Channel::build(spec);
  if (!b.ok())
    ADD_FAILURE() << "build failed: " << describe(spec) << "\n  first error: "
                  << (b.errors.empty() ? std::string("(none)")
                                       : b.errors[0].where + ": " + b.errors[0].message);
  return std::move(b.channel);
}

// The keys of a spec by the contract's definition (bezier: every third point and leftovers).
std::vector<glm::dvec2> contract_keys(const ChannelSpec& s) {
  if (s.curve != CurveType::bezier) return s.points;
  std::vector<glm::dvec2> keys;
  const std::size_t n = s.points.size() - 1;
  const bool closing_handles = s.wrap && s.points.size() % 3 == 0;
  for (std::size_t i = 0; i <= n; ++i) {
    const bool leftover = i > n - n % 3;
    if (i % 3 == 0 || (leftover && !closing_handles)) keys.push_back(s.points[i]);
  }
  return keys;
}

constexpr CurveType kInterpolating[] = {CurveType::linear,           CurveType::step,
                                        CurveType::bezier,           CurveType::catmull_rom,
                                        CurveType::c2_interpolating, CurveType::hermite};

TEST(ChannelProperties, KeysAreHitExactly) {
  SpecGenerator gen(11);
  for (CurveType curve : kInterpolating)
    for (int wrap = 0; wrap < 2; ++wrap)
      for (std::size_t count = 1; count <= 9; ++count)
        for (int rep = 0; rep < 3; ++rep) {
          ChannelSpec spec = gen.make(curve, count, wrap == 1);
          if (curve == CurveType::hermite && rep == 2)
            spec.slope_rule = SlopeRule::monotone, spec.slopes.clear();
          const std::optional<Channel> ch = build_ok(spec);
          if (!ch) continue;
          for (const glm::dvec2& k : contract_keys(spec))
            EXPECT_EQ(ch->value(k.x), k.y) << "key t = " << k.x << "\n  " << describe(spec);
        }
}

TEST(ChannelProperties, StepTakesTheKeyValueFromItsKeyOnAndThePreviousBefore) {
  SpecGenerator gen(12);
  for (int wrap = 0; wrap < 2; ++wrap) {
    const ChannelSpec spec = gen.make(CurveType::step, 6, wrap == 1);
    const std::optional<Channel> ch = build_ok(spec);
    ASSERT_TRUE(ch);
    for (std::size_t i = 0; i < spec.points.size(); ++i) {
      const glm::dvec2 k = spec.points[i];
      EXPECT_EQ(ch->value(k.x), k.y);
      if (i > 0) {
        EXPECT_EQ(ch->evaluate_left(k.x).value, spec.points[i - 1].y);
        const double mid = 0.5 * (spec.points[i - 1].x + k.x);
        EXPECT_EQ(ch->value(mid), spec.points[i - 1].y);
      }
    }
  }
}

TEST(ChannelProperties, BSplineHitsItsEndPointsExactly) {
  SpecGenerator gen(13);
  for (std::size_t count = 2; count <= 9; ++count) {
    const ChannelSpec spec = gen.make(CurveType::b_spline, count, false);
    const std::optional<Channel> ch = build_ok(spec);
    ASSERT_TRUE(ch);
    EXPECT_EQ(ch->value(spec.points.front().x), spec.points.front().y) << describe(spec);
    EXPECT_EQ(ch->value(spec.points.back().x), spec.points.back().y) << describe(spec);
    EXPECT_EQ(ch->start(), spec.points.front().x);
    EXPECT_EQ(ch->end(), spec.points.back().x);
  }
}

TEST(ChannelProperties, EverySegmentHasMonotonicTimeAfterRepair) {
  SpecGenerator gen(14);
  for (CurveType curve : reference::kAllCurves)
    for (int wrap = 0; wrap < 2; ++wrap)
      for (std::size_t count = 2; count <= 9; ++count)
        for (int rep = 0; rep < 4; ++rep) {
          const ChannelSpec spec = gen.make(curve, count, wrap == 1);
          const std::optional<Channel> ch = build_ok(spec);
          if (!ch) continue;
          const auto segs = ch->segments();
          ASSERT_FALSE(segs.empty()) << describe(spec);
          for (std::size_t i = 0; i < segs.size(); ++i) {
            const reference::Control v = reference::control_of(segs[i]);
            ASSERT_GT(v[3].x, v[0].x) << "segment " << i << "\n  " << describe(spec);
            EXPECT_GE(reference::min_relative_t_velocity(v), -1e-12)
                << "segment " << i << "\n  " << describe(spec);
            const double l1 = reference::width1(v), l2 = reference::width2(v);
            EXPECT_GE(l1, -1e-12) << "segment " << i << "\n  " << describe(spec);
            EXPECT_GE(l2, -1e-12) << "segment " << i << "\n  " << describe(spec);
            EXPECT_TRUE(reference::in_region(l1, l2, 1e-9))
                << "segment " << i << " widths " << l1 << ", " << l2 << "\n  " << describe(spec);
            if (i + 1 < segs.size()) {
              EXPECT_EQ(segs[i].t1(), segs[i + 1].t0()) << i;
            }
          }
          EXPECT_EQ(ch->start(), segs.front().t0());
          EXPECT_EQ(ch->end(), segs.back().t1());
          if (spec.wrap) {
            EXPECT_NEAR(ch->end() - ch->start(), spec.period, 1e-12 * spec.period);
          }
        }
}

TEST(ChannelProperties, WrappedChannelsArePeriodic) {
  SpecGenerator gen(15);
  for (CurveType curve : reference::kAllCurves)
    for (std::size_t count = 1; count <= 8; ++count)
      for (int rep = 0; rep < 2; ++rep) {
        const ChannelSpec spec = gen.make(curve, count, true);
        const std::optional<Channel> ch = build_ok(spec);
        if (!ch) continue;
        const double L = spec.period;
        const double scale = reference::build_reference(spec).value_scale();
        for (int i = 0; i < 25; ++i) {
          const double t = gen.uniform(spec.points.front().x, spec.points.front().x + L);
          const Evaluation e = ch->evaluate(t);
          for (double k : {-3.0, -1.0, 1.0, 2.0, 1000.0}) {
            const double tk = t + k * L;
            // The shifted time itself is rounded: allow the slope times a few of its ulps.
            const double allowance = std::isfinite(e.slope)
                                         ? std::abs(e.slope) * 16 *
                                               std::numeric_limits<double>::epsilon() *
                                               std::max(std::abs(tk), L)
                                         : 0.0;
            if (!std::isfinite(e.slope)) continue;
            EXPECT_NEAR(ch->value(tk), e.value, 1e-9 * scale + allowance)
                << "t = " << t << " k = " << k << "\n  " << describe(spec);
          }
        }
      }
}

// A loop over [0, L) with a key on the seam: the seam is a key like any other.
ChannelSpec seam_spec(CurveType curve, std::vector<glm::dvec2> points, double period) {
  ChannelSpec s;
  s.name = "seam";
  s.curve = curve;
  s.points = std::move(points);
  s.wrap = true;
  s.period = period;
  return s;
}

TEST(ChannelLoopSeam, ClassMatchesTheCurveType) {
  const std::vector<glm::dvec2> keys = {{0, 0}, {0.9, 1.5}, {2.0, -0.5}, {2.6, 0.7}, {3.5, 0.2}};
  const double L = 4.0;
  struct Expect {
    CurveType curve;
    Continuity seam;
  };
  for (const Expect& x : {Expect{CurveType::b_spline, Continuity::C2},
                          Expect{CurveType::c2_interpolating, Continuity::C2},
                          Expect{CurveType::catmull_rom, Continuity::C1},
                          Expect{CurveType::linear, Continuity::C0}}) {
    const std::optional<Channel> ch = build_ok(seam_spec(x.curve, keys, L));
    ASSERT_TRUE(ch);
    ASSERT_TRUE(ch->repairs().empty())
        << to_string(x.curve) << ": the keys are chosen to need no repair";
    const SeamReport r = analyze_loop_seam(*ch, L);
    EXPECT_EQ(r.continuity, x.seam)
        << to_string(x.curve) << " value jump " << r.value_jump << " slope jump " << r.slope_jump
        << " curvature jump " << r.curvature_jump;
    EXPECT_NEAR(r.value_jump, 0.0, 1e-9) << to_string(x.curve);
    if (x.seam >= Continuity::C1) {
      EXPECT_NEAR(r.slope_jump, 0.0, 1e-6) << to_string(x.curve);
    }
    if (x.seam == Continuity::C1) {
      EXPECT_GT(std::abs(r.curvature_jump), 1e-3) << to_string(x.curve);
    }
  }
}

TEST(ChannelLoopSeam, CatmullRomStaysC1AcrossTheSeamOnRandomLoops) {
  SpecGenerator gen(16);
  for (int rep = 0; rep < 10; ++rep) {
    std::vector<glm::dvec2> keys{{0, gen.uniform(-1, 1)}};
    double t = 0;
    for (int i = 0; i < 5; ++i) keys.push_back({t += gen.uniform(0.5, 1.0), gen.uniform(-1, 1)});
    const double L = t + gen.uniform(0.5, 1.0);
    ChannelSpec s = seam_spec(CurveType::catmull_rom, keys, L);
    s.tension = gen.uniform(0.1, 0.9);
    const std::optional<Channel> ch = build_ok(s);
    ASSERT_TRUE(ch);
    EXPECT_GE(analyze_loop_seam(*ch, L).continuity, Continuity::C1) << describe(s);
  }
}

TEST(ChannelLoopSeam, OpenHoldChannelWithDifferentEndsIsDiscontinuous) {
  ChannelSpec s;
  s.curve = CurveType::linear;
  s.points = {{0, 0}, {2, 1}, {4, 3}};
  const std::optional<Channel> ch = build_ok(s);
  ASSERT_TRUE(ch);
  const SeamReport r = analyze_loop_seam(*ch, 4.0);
  EXPECT_EQ(r.continuity, Continuity::discontinuous);
  EXPECT_NEAR(std::abs(r.value_jump), 3.0, 1e-12);
}

TEST(ChannelLoopSeam, StepWrapJumpsAtTheSeam) {
  const std::optional<Channel> ch =
      build_ok(seam_spec(CurveType::step, {{0, 1}, {1, 2}, {2, 4}}, 3.0));
  ASSERT_TRUE(ch);
  const SeamReport r = analyze_loop_seam(*ch, 3.0);
  EXPECT_EQ(r.continuity, Continuity::discontinuous);
  EXPECT_NEAR(std::abs(r.value_jump), 3.0, 1e-12);
}

// --- extrapolation -------------------------------------------------------------------------

// Keys (0,0), (1,2), (2,1): D = 2, θ_last − θ_first = 1, start slope 2, end slope −1; on the
// first piece θ = 2t, on the second θ = 3 − t.
ChannelSpec tent(Extrapolation pre, Extrapolation post) {
  ChannelSpec s;
  s.name = "tent";
  s.curve = CurveType::linear;
  s.points = {{0, 0}, {1, 2}, {2, 1}};
  s.pre = pre;
  s.post = post;
  return s;
}
double tent_inside(double t) { return t <= 1 ? 2 * t : 3 - t; }

// The contract's value of the tent for any t, written out per mode.
double tent_expected(Extrapolation pre, Extrapolation post, double t) {
  if (t >= 0 && t <= 2) return tent_inside(t);
  const bool before = t < 0;
  const Extrapolation m = before ? pre : post;
  const double k = std::floor(t / 2), f = t - 2 * k;
  switch (m) {
    case Extrapolation::hold: return before ? 0.0 : 1.0;
    case Extrapolation::linear: return before ? 2 * t : 1 - (t - 2);
    case Extrapolation::cycle: return tent_inside(f);
    case Extrapolation::cycle_offset: return tent_inside(f) + k * 1.0;
    case Extrapolation::oscillate:
      return std::fmod(std::abs(k), 2.0) == 1.0 ? tent_inside(2 - f) : tent_inside(f);
  }
  return NAN;
}

TEST(ChannelExtrapolation, HandComputedValues) {
  using E = Extrapolation;
  const std::optional<Channel> a = build_ok(tent(E::hold, E::cycle_offset));
  ASSERT_TRUE(a);
  EXPECT_NEAR(a->value(-5), 0.0, 1e-12);
  EXPECT_NEAR(a->value(6.5), 4.0, 1e-12);  // k = 3: θ(0.5) + 3
  EXPECT_NEAR(a->value(3.5), 2.5, 1e-12);  // k = 1: θ(1.5) + 1
  const std::optional<Channel> b = build_ok(tent(E::oscillate, E::linear));
  ASSERT_TRUE(b);
  EXPECT_NEAR(b->value(-0.5), 1.0, 1e-12);  // mirrored: θ(0.5)
  EXPECT_NEAR(b->evaluate(-0.5).slope, -2.0, 1e-12);
  EXPECT_NEAR(b->value(-2.5), 1.5, 1e-12);  // k = −2, not mirrored: θ(1.5)
  EXPECT_NEAR(b->value(5), -2.0, 1e-12);
  EXPECT_NEAR(b->evaluate(5).slope, -1.0, 1e-12);
  const std::optional<Channel> c = build_ok(tent(E::cycle, E::hold));
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->value(-3.5), 1.0, 1e-12);
  EXPECT_NEAR(c->value(9), 1.0, 1e-12);
  EXPECT_EQ(c->evaluate(9).slope, 0.0);
  const std::optional<Channel> d = build_ok(tent(E::linear, E::oscillate));
  ASSERT_TRUE(d);
  EXPECT_NEAR(d->value(-3), -6.0, 1e-12);
  EXPECT_NEAR(d->value(2.5), 1.5, 1e-12);  // k = 1 mirrored: θ(2 − 0.5)
  EXPECT_NEAR(d->value(4.5), 1.0, 1e-12);  // k = 2: θ(0.5)
  const std::optional<Channel> e = build_ok(tent(E::cycle_offset, E::cycle));
  ASSERT_TRUE(e);
  EXPECT_NEAR(e->value(-3.5), -1.0, 1e-12);  // k = −2: θ(0.5) − 2
  EXPECT_NEAR(e->value(-0.5), 0.5, 1e-12);   // k = −1: θ(1.5) − 1
  EXPECT_NEAR(e->value(7.25), tent_inside(1.25), 1e-12);
}

TEST(ChannelExtrapolation, EveryPrePostPairAtPlusMinusThreePeriods) {
  for (Extrapolation pre : reference::kAllExtrapolations)
    for (Extrapolation post : reference::kAllExtrapolations) {
      const std::optional<Channel> ch = build_ok(tent(pre, post));
      ASSERT_TRUE(ch);
      for (int k = -3; k <= 3; ++k)
        for (double f : {0.1, 0.5, 0.9, 1.3, 1.75}) {
          const double t = 2 * k + f;
          EXPECT_NEAR(ch->value(t), tent_expected(pre, post, t), 1e-12)
              << "pre " << to_string(pre) << " post " << to_string(post) << " t = " << t;
        }
    }
}

TEST(ChannelExtrapolation, MixedPairsOnEveryCurveTypeMatchTheReference) {
  // The same definitions on curved channels, through the reference.
  SpecGenerator gen(17);
  using E = Extrapolation;
  const std::pair<E, E> pairs[] = {{E::hold, E::cycle_offset},  {E::oscillate, E::linear},
                                   {E::cycle, E::hold},         {E::linear, E::oscillate},
                                   {E::cycle_offset, E::cycle}, {E::oscillate, E::cycle_offset}};
  for (CurveType curve : reference::kAllCurves)
    for (const auto& [pre, post] : pairs) {
      ChannelSpec spec = gen.make(curve, 5, false);
      spec.pre = pre;
      spec.post = post;
      const reference::ReferenceCurve ref = reference::build_reference(spec);
      const std::optional<Channel> ch = build_ok(spec);
      if (!ch) continue;
      const double d = ref.end - ref.start, tol = 1e-9 * ref.value_scale();
      for (int k = -3; k <= 3; ++k) {
        if (k == 0) continue;
        for (double f : {0.05, 0.3, 0.62, 0.95}) {
          const double t = (k > 0 ? ref.end + (k - 1) * d : ref.start + k * d) + f * d;
          EXPECT_TRUE(reference::agrees(ref, t, ch->value(t), tol))
              << "t = " << t << " value " << ch->value(t) << " reference " << ref.value(t) << "\n  "
              << describe(spec);
        }
      }
    }
}

TEST(ChannelExtrapolation, LinearHoldsAtAVerticalEndTangent) {
  ChannelSpec s;
  s.curve = CurveType::bezier;
  s.points = {{0, 0}, {0, 1}, {0.6, 1}, {1, 1}};
  s.pre = Extrapolation::linear;
  const std::optional<Channel> ch = build_ok(s);
  ASSERT_TRUE(ch);
  EXPECT_EQ(ch->value(-1), 0.0);
  EXPECT_EQ(ch->evaluate(-1).slope, 0.0);
}

TEST(ChannelExtrapolation, MapTime) {
  using E = Extrapolation;
  const std::optional<Channel> a = build_ok(tent(E::oscillate, E::cycle_offset));
  ASSERT_TRUE(a);
  const Channel::TimeMap m = a->map_time(6.5);
  EXPECT_NEAR(m.local_t, 0.5, 1e-12);
  EXPECT_NEAR(m.value_offset, 3.0, 1e-12);
  EXPECT_FALSE(m.mirrored);
  const Channel::TimeMap o = a->map_time(-0.5);
  EXPECT_NEAR(o.local_t, 0.5, 1e-12);
  EXPECT_TRUE(o.mirrored);
  EXPECT_EQ(o.value_offset, 0.0);
  const std::optional<Channel> h = build_ok(tent(E::hold, E::linear));
  ASSERT_TRUE(h);
  EXPECT_EQ(h->map_time(-5).region, Channel::TimeMap::Region::before);
  EXPECT_EQ(h->map_time(5).region, Channel::TimeMap::Region::after);
  EXPECT_EQ(h->map_time(1.5).region, Channel::TimeMap::Region::inside);
  EXPECT_EQ(h->map_time(1.5).local_t, 1.5);
}

// --- hermite slope rules -----------------------------------------------------------------------

TEST(ChannelHermite, GivenInOutSlopesAreTheOneSidedDerivatives) {
  ChannelSpec s;
  s.curve = CurveType::hermite;
  s.slope_rule = SlopeRule::given;
  s.points = {{0, 0}, {1, 1}, {3, 0}};
  s.slopes = {{0.5, 0.5}, {2.0, -1.0}, {0.25, 0.25}};
  const std::optional<Channel> ch = build_ok(s);
  ASSERT_TRUE(ch);
  EXPECT_NEAR(ch->evaluate(0).slope, 0.5, 1e-12);
  EXPECT_NEAR(ch->evaluate_left(1).slope, 2.0, 1e-12);
  EXPECT_NEAR(ch->evaluate(1).slope, -1.0, 1e-12);
  EXPECT_NEAR(ch->evaluate_left(3).slope, 0.25, 1e-12);
  for (const Segment& seg : ch->segments()) EXPECT_EQ(seg.kind, SegmentKind::hermite);
}

TEST(ChannelHermite, AutoSlopesAreFiniteDifferencesOneSidedAtOpenEnds) {
  ChannelSpec s;
  s.curve = CurveType::hermite;
  s.points = {{0, 0}, {1, 3}, {3, 1}, {4, 2}};
  const std::optional<Channel> ch = build_ok(s);
  ASSERT_TRUE(ch);
  EXPECT_NEAR(ch->evaluate(0).slope, 3.0, 1e-12);
  EXPECT_NEAR(ch->evaluate(1).slope, (1.0 - 0.0) / 3.0, 1e-12);
  EXPECT_NEAR(ch->evaluate(3).slope, (2.0 - 3.0) / 3.0, 1e-12);
  EXPECT_NEAR(ch->evaluate_left(4).slope, 1.0, 1e-12);
  // Wrapped: the phantoms C_{-1} = C_3 − (L, 0) and C_4 = C_0 + (L, 0) give the ends' slopes.
  s.wrap = true;
  s.period = 5;
  const std::optional<Channel> w = build_ok(s);
  ASSERT_TRUE(w);
  EXPECT_NEAR(w->evaluate(0).slope, (3.0 - 2.0) / (1.0 - (4.0 - 5.0)), 1e-12);
  EXPECT_NEAR(w->evaluate(4).slope, (0.0 - 1.0) / (5.0 - 3.0), 1e-12);
}

TEST(ChannelHermite, MonotoneSlopesNeverOvershootBetweenKeys) {
  SpecGenerator gen(18);
  for (int rep = 0; rep < 20; ++rep) {
    ChannelSpec s;
    s.curve = CurveType::hermite;
    s.slope_rule = SlopeRule::monotone;
    double t = 0, v = 0;
    for (int i = 0; i < 7; ++i) {
      s.points.push_back({t, v});
      t += gen.uniform(0.1, 2.0);
      // Rising data with flat stretches and jumps: the cases where auto slopes overshoot.
      v += gen.pick(3) == 0 ? 0.0 : gen.uniform(0.0, 3.0);
    }
    if (rep % 2 == 1)
      for (auto& p : s.points) p.y = -p.y;  // and falling data
    const std::optional<Channel> ch = build_ok(s);
    ASSERT_TRUE(ch);
    for (std::size_t i = 0; i + 1 < s.points.size(); ++i) {
      const glm::dvec2 a = s.points[i], b = s.points[i + 1];
      const double lo = std::min(a.y, b.y), hi = std::max(a.y, b.y);
      double prev = a.y;
      for (int k = 1; k <= 200; ++k) {
        const double x = a.x + (b.x - a.x) * k / 200.0;
        const double y = ch->value(x);
        EXPECT_GE(y, lo - 1e-12) << describe(s);
        EXPECT_LE(y, hi + 1e-12) << describe(s);
        if (rep % 2 == 0) {
          EXPECT_GE(y, prev - 1e-12) << describe(s);
        } else {
          EXPECT_LE(y, prev + 1e-12) << describe(s);
        }
        prev = y;
      }
    }
  }
}

}  // namespace
}  // namespace animcurve
