// Regression tests of the Sampler's accuracy bound where a value is reached by cancellation
// (docs/performance.md, "Accuracy"), from fuzz_channel: a hermite channel whose keys all sit
// at −1000 with slopes −1, extrapolated linearly, crosses zero near t = −1000; its float
// sample there was 0.09998 where θ = 0.1 — 2.4e-5 off, beyond 1e-5 · (1 + range) although
// every piece fitted, because the end piece adds −1000 (a float term with a rounding of 6e-5)
// to a slope term of +1000. The bound now includes float's resolution of the terms,
// 4 ε_f (|θ| + 2M), M the largest magnitude of the control values and keys; these channels
// stay within it everywhere, and SamplerBuilder::accuracy_bound states it.
#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include <animcurve/channels/sampler.hpp>

#include "../support/channel_builders.hpp"

namespace animcurve {
namespace {

using test_support::build;
using test_support::points_spec;

constexpr double kFloatEpsilon = 0x1p-23;

// Every sample of `c` at times lo, lo + step, … ≤ hi within the documented bound, through
// sample() with one cursor (forward).
void expect_within_documented_bound(const Channel& c, double lo, double hi, double step) {
  const Sampler sampler = SamplerBuilder::build(std::span(&c, 1));
  ASSERT_LE(sampler.fit_error(), Sampler::kDefaultTolerance);
  const SamplerBuilder::Bound bound = SamplerBuilder::accuracy_bound(c);
  SamplerCursor cursor = sampler.make_cursor();
  float out[1];
  int failures = 0;
  for (double t = lo; t <= hi && failures < 5; t += step) {
    sampler.sample(t, cursor, out);
    const double exact = c.value(t);
    if (!(std::abs(double(out[0]) - exact) <= bound.at(exact))) {
      ++failures;
      ADD_FAILURE() << c.name() << " at t = " << t << ": sample " << out[0] << ", exact " << exact
                    << ", bound " << bound.at(exact);
    }
  }
}

TEST(SamplerCancellation, BoundStatesRangeAndMagnitudeOfTheKeys) {
  const Channel c = build(points_spec(CurveType::linear, {{0, 1000.3}, {1, 1000.5}}));
  const SamplerBuilder::Bound bound = SamplerBuilder::accuracy_bound(c);
  EXPECT_NEAR(bound.range, 0.2, 1e-12);
  EXPECT_EQ(bound.magnitude, 1000.5);
  // 1e-5 · (1 + R) + 4 ε_f (|θ| + 2M), written out.
  EXPECT_DOUBLE_EQ(bound.at(0.0), 1e-5 * (1 + bound.range) + 4 * kFloatEpsilon * 2001.0);
  EXPECT_DOUBLE_EQ(bound.at(-3.0), 1e-5 * (1 + bound.range) + 4 * kFloatEpsilon * 2004.0);
  // A one-point channel: no range, its value's magnitude.
  const Channel flat = build(points_spec(CurveType::linear, {{2, -7.5}}));
  EXPECT_EQ(SamplerBuilder::accuracy_bound(flat).range, 0.0);
  EXPECT_EQ(SamplerBuilder::accuracy_bound(flat).magnitude, 7.5);
}

TEST(SamplerCancellation, HermiteFlatKeysExtrapolatedThroughZero) {
  ChannelSpec s = points_spec("h", CurveType::hermite, {{0, -1000}, {1, -1000}, {2, -1000}});
  s.slope_rule = SlopeRule::given;
  s.slopes = {{-1, -1}, {-1, -1}, {-1, -1}};
  s.pre = s.post = Extrapolation::linear;
  const Channel c = build(s);
  EXPECT_NEAR(c.value(-1000.1), 0.1, 1e-9);  // −1000 + (−1)(−1000.1 − 0)
  expect_within_documented_bound(c, -1001.0, -999.0, 1.0 / 64);
  expect_within_documented_bound(c, -1e4, 1e4, 0.37);
}

TEST(SamplerCancellation, LinearExtrapolationThroughZero) {
  ChannelSpec s = points_spec("ramp", CurveType::linear, {{0, 1000.3}, {1, 1000.5}});
  s.pre = s.post = Extrapolation::linear;
  const Channel c = build(s);
  EXPECT_NEAR(c.value(-5001.5), 0.0, 1e-9);
  expect_within_documented_bound(c, -5003.0, -5000.0, 1.0 / 128);
  expect_within_documented_bound(c, -1e4, 1e4, 0.61);
}

TEST(SamplerCancellation, CycleOffsetThroughZero) {
  // Each repetition rises by 0.2; 5000 repetitions before the keys the value is near zero.
  ChannelSpec s =
      points_spec("stairs", CurveType::catmull_rom, {{0, 1000.0}, {0.5, 1000.15}, {1, 1000.2}});
  s.pre = s.post = Extrapolation::cycle_offset;
  const Channel c = build(s);
  EXPECT_NEAR(c.value(-5000.0), 0.0, 1e-9);
  expect_within_documented_bound(c, -5002.0, -4998.0, 1.0 / 64);
  expect_within_documented_bound(c, -1e4, 1e4, 0.73);
}

}  // namespace
}  // namespace animcurve
