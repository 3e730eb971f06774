// Regression tests found by fuzz_channel: extrapolation at times near the end of the double
// range. The repetition count (t − start)/d of cycle and cycle-offset overflows to infinity
// and the offset or phase computed from it becomes infinite or NaN (infinity × 0, inf − inf);
// linear extrapolation multiplies a slope by an overflowing time. The contract: "a channel
// never produces NaN or infinity from finite input" — huge times give finite values (an
// overflowing cycle-offset or linear ramp saturates at the largest finite double).
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include <animcurve/channels/channel.hpp>

namespace animcurve {
namespace {

constexpr double kMax = std::numeric_limits<double>::max();

Channel build_open(CurveType curve, std::vector<glm::dvec2> points, Extrapolation pre,
                   Extrapolation post) {
  ChannelSpec spec;
  spec.name = "huge_time";
  spec.curve = curve;
  spec.points = std::move(points);
  spec.pre = pre;
  spec.post = post;
  ChannelBuild built = Channel::build(spec);
  EXPECT_TRUE(built.ok());
  return std::move(*built.channel);
}

// Found as NaN at t = 2.7e307 on a flat linear channel with keys 1e-6 apart.
TEST(RegressionHugeTime, CycleOffsetOfAFlatChannelStaysItsValue) {
  const Channel c = build_open(CurveType::linear, {{0.0, 1.0}, {0.5, 1.0}},
                               Extrapolation::cycle_offset, Extrapolation::cycle_offset);
  for (double t : {1e300, 2.7e307, kMax, -1e300, -kMax}) {
    const Evaluation e = c.evaluate(t);
    EXPECT_EQ(e.value, 1.0) << "t = " << t;
    EXPECT_FALSE(std::isnan(e.slope)) << "t = " << t;
  }
}

// Found as ±infinity for every curve type at |t| ≈ 1e307..1e308 with cycle-offset.
TEST(RegressionHugeTime, CycleOffsetSaturatesInsteadOfOverflowing) {
  const Channel c = build_open(CurveType::catmull_rom, {{0.0, 0.0}, {0.25, 3.0}, {0.5, 1e24}},
                               Extrapolation::cycle_offset, Extrapolation::cycle_offset);
  const double up = c.value(1.4e308);
  EXPECT_TRUE(std::isfinite(up));
  EXPECT_GE(up, 1e300);  // each repetition adds 1e24: far beyond every key
  const double down = c.value(-1.4e308);
  EXPECT_TRUE(std::isfinite(down));
  EXPECT_LE(down, -1e300);
}

// cycle repeats the keyed range: at any time the value is one the keyed range takes.
TEST(RegressionHugeTime, CycleStaysInsideTheKeyedValues) {
  const Channel c = build_open(CurveType::linear, {{0.0, -2.0}, {1e-6, 5.0}}, Extrapolation::cycle,
                               Extrapolation::cycle);
  for (double t : {1e300, 7.5e307, kMax, -1e300, -kMax}) {
    const double v = c.value(t);
    EXPECT_GE(v, -2.0) << "t = " << t;
    EXPECT_LE(v, 5.0) << "t = " << t;
  }
}

// linear: slope × (t − end) overflows; the ramp saturates with the slope's sign, and a flat
// end stays exactly flat even where t − end itself overflows (0 × infinity).
TEST(RegressionHugeTime, LinearExtrapolationSaturates) {
  const Channel ramp = build_open(CurveType::linear, {{0.0, 0.0}, {1.0, 1e30}},
                                  Extrapolation::linear, Extrapolation::linear);
  EXPECT_TRUE(std::isfinite(ramp.value(kMax)));
  EXPECT_GE(ramp.value(kMax), 1e300);
  EXPECT_TRUE(std::isfinite(ramp.value(-kMax)));
  EXPECT_LE(ramp.value(-kMax), -1e300);

  const Channel flat = build_open(CurveType::linear, {{1.0, 4.0}, {2.0, 4.0}},
                                  Extrapolation::linear, Extrapolation::linear);
  EXPECT_EQ(flat.value(kMax), 4.0);
  EXPECT_EQ(flat.value(-kMax), 4.0);
}

}  // namespace
}  // namespace animcurve
