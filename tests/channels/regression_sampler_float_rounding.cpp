// Regression tests found by fuzz_channel and fuzz_evaluate (a timeout in Sampler compilation):
// the piece fitter subdivides until a float cubic is within kFitTolerance × (1 + key range)
// of θ, but a float cannot hold a value like 851728.17 closer than ~0.03, so for large values
// with a small range (a flat channel, a hermite overshooting its keys) the error never drops
// and the fitter splits down to the time resolution: 2^depth pieces, a hang for any segment
// longer than a few ulps. Expected: the fitter stops at the float rounding of the values it
// represents, so such a channel compiles to a few pieces that sample to float(θ).
#include <vector>

#include <gtest/gtest.h>

#include <animcurve/channels/sampler.hpp>

namespace animcurve {
namespace {

Channel build(ChannelSpec spec) {
  spec.name = "float_rounding";
  ChannelBuild built = Channel::build(spec);
  EXPECT_TRUE(built.ok());
  return std::move(*built.channel);
}

// The fuzzer's case (a flat linear channel at θ = 851728.17 near t = 1e4), shortened to keys
// 1e-11 apart at t = 1 so that the fault shows as too many pieces instead of a hang.
TEST(RegressionSamplerFloatRounding, FlatLargeValueCompilesToFewPieces) {
  ChannelSpec spec;
  spec.curve = CurveType::linear;
  const double theta = 851728.16789771267;
  spec.points = {{1.0, theta}, {1.0 + 1e-11, theta}, {1.0 + 2e-11, theta}};
  const std::vector<Channel> channels{build(spec)};
  const Sampler sampler = SamplerBuilder::build(channels);
  EXPECT_LE(sampler.segment_count(), 16u);
  SamplerCursor cursor = sampler.make_cursor();
  float out[1];
  for (double t : {0.0, 1.0, 1.0 + 0.5e-11, 1.0 + 1.5e-11, 2.0}) {
    sampler.sample(t, cursor, out);
    EXPECT_EQ(out[0], static_cast<float>(theta)) << "t = " << t;
  }
}

}  // namespace
}  // namespace animcurve
