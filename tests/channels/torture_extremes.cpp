// Numeric torture, named cases: far times, tiny key spacing, huge values, vertical
// and near-vertical tangents, one- and two-point channels of every type, all-equal values, the
// bold S and a cusp — each through every property of torture_support.hpp, open and wrapped,
// and through the Sampler where its accuracy is promised.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "torture_support.hpp"

namespace animcurve {
namespace {

using reference::kAllCurves;
using torture::build_ok;
using torture::expect_sound;

// Keys at origin + spacing · (0, 1, 2.5, 3, 4.75, 6) with values `values` (cycled).
ChannelSpec spaced(CurveType curve, double origin, double spacing, std::vector<double> values,
                   bool wrap) {
  ChannelSpec s;
  s.name = "torture";
  s.curve = curve;
  const double offsets[] = {0.0, 1.0, 2.5, 3.0, 4.75, 6.0};
  for (std::size_t i = 0; i < 6; ++i)
    s.points.push_back({origin + spacing * offsets[i], values[i % values.size()]});
  if (curve == CurveType::hermite) {
    s.slope_rule = SlopeRule::given;
    for (std::size_t i = 0; i < 6; ++i) s.slopes.push_back({i * 0.5 / spacing, -1.0 / spacing});
  }
  s.wrap = wrap;
  s.period = spacing * 7.0;
  s.pre = Extrapolation::cycle_offset;
  s.post = Extrapolation::oscillate;
  return s;
}

std::string name_of(const ChannelSpec& s) {
  return std::string(to_string(s.curve)) + (s.wrap ? " wrapped" : " open");
}

void expect_sound_with_sampler(const ChannelSpec& spec) {
  expect_sound(spec, name_of(spec));
  const std::vector<Channel> channels{build_ok(spec)};
  torture::expect_sampler_agrees(channels, torture::probe_times(channels[0]), name_of(spec));
}

TEST(TortureExtremes, TimesNear1e6WithSpacing1eMinus6OfThat) {
  for (CurveType curve : kAllCurves)
    for (bool wrap : {false, true}) {
      expect_sound(spaced(curve, 1e6, 1.0, {0, 3, -1, 2}, wrap),
                   name_of(spaced(curve, 1e6, 1.0, {0}, wrap)));
      // Relative spacing 1e-9 at 1e6: about 8 ulps of the time between keys.
      expect_sound(spaced(curve, 1e6, 1e-3, {0, 3, -1, 2}, wrap),
                   "1e-3 at 1e6 " + name_of(spaced(curve, 0, 1, {0}, wrap)));
    }
}

TEST(TortureExtremes, KeySpacing1eMinus9NearOne) {
  for (CurveType curve : kAllCurves)
    for (bool wrap : {false, true})
      expect_sound_with_sampler(spaced(curve, 1.0, 1e-9, {0, 1, -1, 0.5}, wrap));
}

TEST(TortureExtremes, ValuesUpTo1e30) {
  for (CurveType curve : kAllCurves)
    for (bool wrap : {false, true})
      expect_sound_with_sampler(spaced(curve, 0.0, 0.25, {1e30, -1e30, 3e29, 0}, wrap));
}

TEST(TortureExtremes, AllEqualValues) {
  for (CurveType curve : kAllCurves)
    for (bool wrap : {false, true})
      for (double level : {0.0, 1.0, -1e30, 851728.16789771267}) {
        ChannelSpec s = spaced(curve, -3.0, 0.5, {level}, wrap);
        s.slopes.assign(s.slopes.size(), {0.0, 0.0});
        const Channel c = build_ok(s);
        for (double t : torture::probe_times(c))
          ASSERT_EQ(c.value(t), level) << name_of(s) << " t = " << t;
        expect_sound(s, name_of(s));
      }
}

TEST(TortureExtremes, OneAndTwoPointsOfEveryType) {
  for (CurveType curve : kAllCurves)
    for (bool wrap : {false, true}) {
      ChannelSpec one;
      one.name = "one";
      one.curve = curve;
      one.points = {{0.25, 7.0}};
      one.wrap = wrap;
      one.slope_rule = SlopeRule::automatic;
      const Channel c = build_ok(one);
      for (double t : {-1e4, -1.0, 0.25, 0.3, 1e4}) ASSERT_EQ(c.value(t), 7.0) << name_of(one);
      expect_sound_with_sampler(one);

      ChannelSpec two = one;
      two.points = {{0.25, 7.0}, {0.75, -2.0}};
      expect_sound_with_sampler(two);
    }
}

ChannelSpec bezier(std::vector<glm::dvec2> points, bool wrap = false, double period = 1.0) {
  ChannelSpec s;
  s.name = "bezier";
  s.curve = CurveType::bezier;
  s.points = std::move(points);
  s.wrap = wrap;
  s.period = period;
  s.pre = Extrapolation::linear;
  s.post = Extrapolation::linear;
  return s;
}

TEST(TortureExtremes, ExactlyVerticalTangentsGiveInfiniteSlopeNeverNaN) {
  // Handles straight above their keys: t'(0) = t'(1) = 0 while θ' ≠ 0.
  for (RegressionMode mode :
       {RegressionMode::keep_ratio, RegressionMode::contain, RegressionMode::keep_start}) {
    ChannelSpec s = bezier({{0, 0}, {0, 1}, {1, 1}, {1, 0}, {1.5, 2}, {2, -2}, {2, 0}}, true, 3.0);
    s.regression = mode;
    expect_sound_with_sampler(s);
    const Channel c = build_ok(s);
    EXPECT_EQ(c.evaluate(0.0).slope, std::numeric_limits<double>::infinity());
    EXPECT_TRUE(std::isfinite(c.value(1e-300)));
  }
}

TEST(TortureExtremes, NearVerticalTangents) {
  for (double w : {1e-6, 1e-9, 1e-12, 1e-15, 1e-300}) {
    ChannelSpec s = bezier({{0, 0}, {w, 1}, {1 - w, -1}, {1, 0}});
    if (1.0 / w <= SamplerBuilder::kMaxSlope) {
      expect_sound_with_sampler(s);
    } else {
      // Linear extrapolation with slope 1/w: beyond float, so the Sampler refuses the channel.
      expect_sound(s, name_of(s));
      const std::vector<Channel> channels{build_ok(s)};
      EXPECT_THROW(SamplerBuilder::build(channels), SamplerRangeError);
    }
    s.wrap = true;
    s.period = 1.5;
    expect_sound_with_sampler(s);
  }
}

TEST(TortureExtremes, BoldSIsLeftAlone) {
  // L1 = 1.1, L2 = 0.2: outside the box, inside the ellipse, so t' > 0 and no repair.
  const ChannelSpec s = bezier({{0, 0}, {1.1, 1}, {0.8, -1}, {1, 0}});
  const Channel c = build_ok(s);
  EXPECT_TRUE(c.repairs().empty());
  EXPECT_EQ(c.segments()[0].bezier.v[1], glm::dvec2(1.1, 1));
  EXPECT_EQ(c.segments()[0].bezier.v[2], glm::dvec2(0.8, -1));
  expect_sound_with_sampler(s);
}

TEST(TortureExtremes, CuspWhereTheVelocityVanishes) {
  // Handles crossed onto the opposite keys' times (L1 = L2 = 1, on the region's boundary):
  // t'(½) = θ'(½) = 0, a cusp of Q(u) in the middle of the segment.
  const ChannelSpec s = bezier({{0, 0}, {1, 1}, {0, 1}, {1, 0}});
  const Channel c = build_ok(s);
  const Evaluation mid = c.evaluate(0.5);
  EXPECT_TRUE(std::isfinite(mid.value));
  EXPECT_FALSE(std::isnan(mid.slope));
  EXPECT_NEAR(mid.value, 0.75, 1e-6);  // θ(½) = 3·½·½ of the control values 1, 1
  expect_sound_with_sampler(s);
}

TEST(TortureExtremes, RegressiveHandlesAtEveryScale) {
  // The same regressive S from 1e-9 s to 1e6 s long: the repair is scale-free.
  for (double scale : {1e-9, 1e-3, 1.0, 1e3, 1e6})
    for (RegressionMode mode :
         {RegressionMode::keep_ratio, RegressionMode::contain, RegressionMode::keep_start}) {
      ChannelSpec s = bezier({{0, 0}, {1.6 * scale, 1}, {-0.6 * scale, 0}, {scale, 1}});
      s.regression = mode;
      expect_sound(s, "scale " + std::to_string(scale));
      EXPECT_FALSE(build_ok(s).repairs().empty());
    }
}

}  // namespace
}  // namespace animcurve
