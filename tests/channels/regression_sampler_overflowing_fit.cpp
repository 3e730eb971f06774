// Regression test found by fuzz_channel (seed 1414213, 600 s): a wrapped bezier channel near
// t = −1e6, one cubic 1.2e-7 s long between values of ±1e30. Its compiled sampler's baked blob
// was refused by Sampler::load ("tolerance or fit error not a finite positive number"): a
// piece whose Horner sum overflowed float had been verified as an infinite error, and the
// sampler's fit_error() was +inf. The runtime saturates such a sum to ±FLT_MAX, and the fitter
// now measures the piece as the runtime gives it: the fit error is finite (far above the
// tolerance, which is how the sampler says a piece could not meet it), the blob loads, and the
// loaded sampler gives the same floats.
#include <cmath>
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include <animcurve/channels/sampler.hpp>

namespace animcurve {
namespace {

Channel overflowing() {
  ChannelSpec spec;
  spec.name = "overflowing";
  spec.curve = CurveType::bezier;
  spec.wrap = true;
  spec.period = 1.1993342917417937e-07;
  spec.pre = Extrapolation::cycle_offset;
  spec.post = Extrapolation::hold;
  spec.tension = 0.70505068467513432;
  spec.regression = RegressionMode::keep_ratio;
  spec.points = {{-999999.82513120491, -9.9572342323828846e+29},
                 {-999999.8251311949, 1.4021664304709702e+29},
                 {-999999.82513118489, 1e+30}};
  ChannelBuild built = Channel::build(spec);
  EXPECT_TRUE(built.ok());
  return *built.channel;
}

TEST(RegressionSamplerOverflowingFit, TheFitErrorIsFiniteAndTheBlobLoadsWithTheSameSamples) {
  const std::vector<Channel> channels{overflowing()};
  const Sampler sampler = SamplerBuilder::build(channels);
  EXPECT_TRUE(std::isfinite(sampler.fit_error())) << sampler.fit_error();
  EXPECT_GT(sampler.fit_error(), sampler.tolerance()) << "a piece that overflows is a miss";

  const Sampler loaded = Sampler::load(sampler.save());
  EXPECT_EQ(loaded.fit_error(), sampler.fit_error());
  const Channel& c = channels[0];
  SamplerCursor a = sampler.make_cursor(), b = loaded.make_cursor();
  for (int k = -20; k <= 60; ++k) {
    const double t = c.start() + (c.end() - c.start()) * k / 40;
    float x = 0, y = 0;
    sampler.sample(t, a, std::span<float>(&x, 1));
    loaded.sample(t, b, std::span<float>(&y, 1));
    EXPECT_TRUE(std::isfinite(x)) << "t = " << t;
    EXPECT_EQ(std::memcmp(&x, &y, sizeof x), 0) << "t = " << t << ": " << x << " against " << y;
  }
}

}  // namespace
}  // namespace animcurve
