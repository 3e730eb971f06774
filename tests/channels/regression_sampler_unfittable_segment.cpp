// Regression test found by fuzz_channel (a libFuzzer timeout): a wrapped bezier channel near
// t = −1e6 whose θ changes by ~1e25 within 1e-5 s. θ then changes by more than the accuracy
// bound within one rounding step of time, so no piece can meet the fit tolerance, and the
// fitter used to split each failed piece down to 2^-40 of the rest: a compile that never ended.
// The contract: compiling any valid channel ends, with a bounded number of pieces, and samples
// stay finite.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include <animcurve/channels/sampler.hpp>

namespace animcurve {
namespace {

TEST(RegressionSamplerUnfittableSegment, CompileEndsWithBoundedPiecesAndFiniteSamples) {
  ChannelSpec spec;
  spec.name = "unfittable";
  spec.curve = CurveType::bezier;
  spec.wrap = true;
  spec.period = 0.0092830670015564797;
  spec.regression = RegressionMode::keep_start;
  spec.points = {{-1000000.358132209, 4.0667297105285942e+24},
                 {-1000000.3581217944, -9.8766247662706688e+24},
                 {-1000000.3569641138, -4.0614784583610724e+24}};
  ChannelBuild built = Channel::build(spec);
  ASSERT_TRUE(built.ok());
  const std::vector<Channel> channels{*built.channel};
  const Sampler sampler = SamplerBuilder::build(channels);
  EXPECT_LE(sampler.segment_count(), 1024u * built.channel->segments().size() + 2u);
  SamplerCursor cursor = sampler.make_cursor();
  float out = 0.0f;
  for (int k = 0; k <= 100; ++k) {
    const double t = -1000000.36 + 0.0001 * k;
    sampler.sample(t, cursor, std::span<float>(&out, 1));
    EXPECT_TRUE(std::isfinite(out)) << "t = " << t;
  }
}

}  // namespace
}  // namespace animcurve
