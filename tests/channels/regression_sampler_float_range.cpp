// Regression tests of the float runtime's domain (docs/performance.md, "What the Sampler
// refuses"), from fuzz_channel and from scenes sampled with `animcurve eval --runtime`:
//   - an open linear channel with keys 1e-10 apart and values ~6e28 sampled +inf where the
//     exact value is −5.89e28: its extrapolation slope (~1e39 per second) is beyond float;
//   - −inf or NaN before or at the keys of linear channels with keys 1e-11 apart and values
//     ~1e29 (the same slope, as a −inf coefficient times x = 0), and NaN for a Bézier at
//     t = −5.8e307;
//   - values ±1e38 sampled 2.13e37 at their key (coefficients clamped to a sixteenth of float's
//     range without a word), values of 1e300 likewise;
//   - keys 1e-300 apart sampled 0.0121 halfway, where 0.5 is exact (1/spacing beyond float).
// Expected: such channels are refused when the Sampler is built, with SamplerRangeError naming
// each one (index, name, reason); Channel still evaluates them exactly; inside the domain the
// Sampler agrees with Channel::value and never returns inf or NaN, at any finite time.
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <animcurve/channels/sampler.hpp>

namespace animcurve {
namespace {

Channel build(ChannelSpec spec) {
  if (spec.name.empty()) spec.name = "range";
  ChannelBuild built = Channel::build(spec);
  EXPECT_TRUE(built.ok()) << (built.errors.empty() ? "" : built.errors[0].message);
  return std::move(*built.channel);
}

ChannelSpec linear(std::vector<glm::dvec2> points, Extrapolation ends = Extrapolation::hold) {
  ChannelSpec s;
  s.curve = CurveType::linear;
  s.points = std::move(points);
  s.pre = s.post = ends;
  return s;
}

// The refusal of exactly these channels, each with its index and name and a reason that
// contains `why`.
void expect_refused(const std::vector<Channel>& channels, std::vector<std::size_t> indices,
                    const std::string& why) {
  try {
    const Sampler sampler = SamplerBuilder::build(channels);
    ADD_FAILURE() << "the Sampler compiled channels it cannot represent";
  } catch (const SamplerRangeError& e) {
    ASSERT_EQ(e.refused().size(), indices.size()) << e.what();
    for (std::size_t k = 0; k < indices.size(); ++k) {
      EXPECT_EQ(e.refused()[k].index, indices[k]);
      EXPECT_EQ(e.refused()[k].name, channels[indices[k]].name());
      EXPECT_NE(e.refused()[k].reason.find(why), std::string::npos) << e.refused()[k].reason;
      EXPECT_NE(std::string(e.what()).find("'" + channels[indices[k]].name() + "'"),
                std::string::npos);
    }
  }
  EXPECT_EQ(SamplerBuilder::refusals(channels).size(), indices.size());
}

float sample_one(const Sampler& s, double t) {
  SamplerCursor cursor = s.make_cursor();
  std::vector<float> out(s.channel_count());
  s.sample(t, cursor, out);
  return out[0];
}

TEST(RegressionSamplerFloatRange, ExtrapolationSlopeBeyondFloatIsRefused) {
  // Keys 1e-10 apart, values ±6e28: the slope −1.2e39 per second exceeds float.
  const double t0 = 0.37;
  const std::vector<Channel> channels{
      build(linear({{t0, 6e28}, {t0 + 1e-10, -5.9e28}}, Extrapolation::linear))};
  expect_refused(channels, {0}, "slope");
  // The exact path still evaluates it: the line through the keys, continued.
  const double slope = (-5.9e28 - 6e28) / ((t0 + 1e-10) - t0);
  const double t = t0 + 2e-10;
  EXPECT_NEAR(channels[0].value(t), -5.9e28 + slope * (t - (t0 + 1e-10)), 1e-9 * 1.2e29);
  EXPECT_TRUE(std::isfinite(channels[0].value(t0 - 1.0)));
}

TEST(RegressionSamplerFloatRange, SameChannelHeldAtItsEndsCompilesAndAgrees) {
  // Without linear ends the channel is inside the domain (values ≤ 1e32, keys 1e-10 apart).
  const double t0 = 0.37, t1 = t0 + 1e-10;
  const std::vector<Channel> channels{build(linear({{t0, 6e28}, {t1, -5.9e28}}))};
  const Sampler sampler = SamplerBuilder::build(channels);
  const double range = 6e28 + 5.9e28;
  for (double t : {t0 - 1.0, t0, t0 + 0.25 * (t1 - t0), t0 + 0.5 * (t1 - t0), t1, t1 + 1.0}) {
    const double exact = channels[0].value(t);
    EXPECT_NEAR(sample_one(sampler, t), exact, 1e-5 * (1 + range)) << t;
  }
}

TEST(RegressionSamplerFloatRange, SteepLinearChannelsNearTheirKeysAreRefusedNotNaN) {
  std::vector<Channel> channels;
  for (double v : {1e29, -3e29})
    channels.push_back(
        build(linear({{1.0, v}, {1.0 + 1e-11, -v}, {1.0 + 2e-11, v}}, Extrapolation::linear)));
  expect_refused(channels, {0, 1}, "slope");
}

TEST(RegressionSamplerFloatRange, ValuesBeyondFloatAreRefused) {
  std::vector<Channel> channels{build(linear({{0, 1e38}, {1, -1e38}})),
                                build(linear({{0, 0}, {1, 1}})),
                                build(linear({{0, 1e300}, {1, 0}}))};
  expect_refused(channels, {0, 2}, "values reach");
  // The exact values: the keys, and the middle of the straight line.
  EXPECT_EQ(channels[0].value(0.0), 1e38);
  EXPECT_EQ(channels[0].value(0.5), 0.0);
  EXPECT_EQ(channels[2].value(1.0), 0.0);
  // The one channel in range compiles alone.
  const Sampler sampler = SamplerBuilder::build(std::span(&channels[1], 1));
  EXPECT_EQ(sample_one(sampler, 0.5), 0.5f);
}

TEST(RegressionSamplerFloatRange, KeysTooCloseForFloatAreRefused) {
  const std::vector<Channel> channels{build(linear({{0, 0}, {1e-300, 1}}))};
  expect_refused(channels, {0}, "apart");
  EXPECT_DOUBLE_EQ(channels[0].value(5e-301), 0.5);
}

TEST(RegressionSamplerFloatRange, KeysJustInsideTheSpacingLimitSampleCorrectly) {
  for (double h : {SamplerBuilder::kMinSpacing, 1e-20, 1e-9}) {
    const std::vector<Channel> channels{build(linear({{0, 0}, {h, 1}}))};
    ASSERT_TRUE(SamplerBuilder::refusals(channels).empty()) << h;
    const Sampler sampler = SamplerBuilder::build(channels);
    EXPECT_NEAR(sample_one(sampler, 0.5 * h), 0.5, 1e-5 * 2) << h;
    EXPECT_NEAR(sample_one(sampler, 0.25 * h), 0.25, 1e-5 * 2) << h;
    EXPECT_EQ(sample_one(sampler, h), 1.0f) << h;
  }
}

TEST(RegressionSamplerFloatRange, SegmentsAndPeriodsLongerThanFloatResolvesAreRefused) {
  std::vector<Channel> channels{build(linear({{0, 0}, {1e31, 1}}))};
  ChannelSpec wrapped = linear({{0, 0}, {1, 1}});
  wrapped.wrap = true;
  wrapped.period = 1e31;
  channels.push_back(build(wrapped));
  expect_refused(channels, {0, 1}, "");
}

TEST(RegressionSamplerFloatRange, NeverInfOrNaNAtAnyFiniteTime) {
  // Inside the domain, at the largest values and slopes it allows, every curve type and end,
  // sampled out to ±DBL_MAX: finite, and ±FLT_MAX where the exact value is beyond float.
  std::vector<Channel> channels;
  for (CurveType curve : kCurveTypes)
    for (Extrapolation e : kExtrapolations) {
      ChannelSpec s;
      s.name = std::string(to_string(curve)) + "/" + std::string(to_string(e));
      s.curve = curve;
      s.points = {{0, 0}, {1e-2, 1e27}, {2e-2, -1e27}, {3e-2, 0}};
      s.pre = s.post = e;
      if (curve == CurveType::hermite) {
        s.slope_rule = SlopeRule::given;
        s.slopes.assign(4, {1e29, 1e29});
      }
      channels.push_back(build(s));
    }
  // A Bézier whose first handle is vertical (the case that sampled NaN at t = −5.8e307).
  ChannelSpec vertical;
  vertical.name = "vertical";
  vertical.curve = CurveType::bezier;
  vertical.points = {{1, 0}, {1, 1e20}, {2, 1e20}, {3, 1e20}};
  vertical.pre = vertical.post = Extrapolation::linear;
  channels.push_back(build(vertical));
  ASSERT_TRUE(SamplerBuilder::refusals(channels).empty())
      << SamplerBuilder::refusals(channels)[0].reason;
  const Sampler sampler = SamplerBuilder::build(channels);
  SamplerCursor cursor = sampler.make_cursor();
  std::vector<float> out(channels.size());
  const double max = std::numeric_limits<double>::max();
  for (double t : {-max, -5.8e307, -1e30, -1e9, -1.0, 0.0, 0.015, 1.0, 1e9, 1e30, 5.8e307, max}) {
    sampler.sample(t, cursor, out);
    for (std::size_t c = 0; c < channels.size(); ++c) {
      ASSERT_TRUE(std::isfinite(out[c])) << channels[c].name() << " at " << t;
      const double exact = channels[c].value(t);
      if (std::abs(exact) >= std::numeric_limits<float>::max()) {
        EXPECT_EQ(std::abs(out[c]), std::numeric_limits<float>::max()) << channels[c].name();
        EXPECT_EQ(std::signbit(out[c]), std::signbit(exact)) << channels[c].name() << " " << t;
      }
    }
  }
}

}  // namespace
}  // namespace animcurve

namespace animcurve {
namespace {

// fuzz_channel (seed 731): a step channel with values ~1e28 whose cycle-offset end rises by
// its last key, 5.3e27, a key no step segment holds. The Sampler adds the offset to the float
// piece value (rounded by ~6e20): within the bound 1e-5 × (1 + key range), as documented —
// the fuzz oracle had taken the range from the segments alone.
TEST(RegressionSamplerFloatRange, StepCycleOffsetIsWithinTheBoundOfItsKeyRange) {
  ChannelSpec s;
  s.name = "step";
  s.curve = CurveType::step;
  s.points = {
      {-0.20616069939047332, 9.9999999999999996e+27}, {0.79383930060952668, 9.9999999999999996e+27},
      {1.7938393006095268, 9.9999999999999996e+27},   {2.7938393006095268, 9.9999999999999996e+27},
      {3.7938393006095268, 9.9998967025534209e+27},   {4.7938393006095268, 5.3310376994601505e+27}};
  s.pre = Extrapolation::cycle;
  s.post = Extrapolation::cycle_offset;
  const std::vector<Channel> channels{build(s)};
  const Sampler sampler = SamplerBuilder::build(channels);
  const double range = 9.9999999999999996e+27 - 5.3310376994601505e+27;
  for (double t : {9.7938393006095268, 7.0, 12.5, -3.0}) {
    EXPECT_NEAR(sample_one(sampler, t), channels[0].value(t), 1e-5 * (1 + range)) << t;
  }
  // At t = 9.79…: two repetitions (of 5 s) on, at the first key: its value plus twice the
  // rise last − first.
  EXPECT_NEAR(channels[0].value(9.7938393006095268),
              9.9999999999999996e+27 + 2 * (5.3310376994601505e+27 - 9.9999999999999996e+27), 1e15);
}

}  // namespace
}  // namespace animcurve
