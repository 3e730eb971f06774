// Both hot loops of the Sampler — AVX2/FMA (chosen when the CPU has it) and portable x86-64
// (forced with ANIMCURVE_SAMPLER_PORTABLE=1) — against the double-precision Channel::value,
// so neither instruction set path goes untested on a machine that would pick the other.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <animcurve/channels/channel.hpp>
#include <animcurve/channels/sampler.hpp>

namespace animcurve {
namespace {

// Every curve type, open with a repeating and a linear end, and wrapped; jittered keys.
std::vector<Channel> channels_of_every_type() {
  std::mt19937 rng(41);
  std::uniform_real_distribution<double> gap(0.3, 1.7), value(-2.0, 2.0);
  std::vector<Channel> out;
  for (CurveType c : {CurveType::linear, CurveType::step, CurveType::bezier, CurveType::b_spline,
                      CurveType::catmull_rom, CurveType::c2_interpolating, CurveType::hermite}) {
    for (int variant = 0; variant < 3; ++variant) {
      ChannelSpec s;
      s.name = std::string(to_string(c)) + " " + std::to_string(variant);
      s.curve = c;
      s.period = 5.0;
      s.wrap = variant == 2;
      s.pre = variant == 0 ? Extrapolation::linear : Extrapolation::oscillate;
      s.post = variant == 0 ? Extrapolation::cycle_offset : Extrapolation::hold;
      double t = 0.2;
      for (int k = 0; k < 10; ++k, t += 0.45 * gap(rng)) s.points.push_back({t, value(rng)});
      ChannelBuild b = Channel::build(s);
      EXPECT_TRUE(b.ok()) << s.name;
      out.push_back(std::move(*b.channel));
    }
  }
  return out;
}

// The largest error of the sampler over forward playback, relative to 1 + the channel's range.
double worst_relative_error(const Sampler& sampler, const std::vector<Channel>& channels) {
  std::vector<double> lo(channels.size(), INFINITY), hi(channels.size(), -INFINITY),
      err(channels.size(), 0.0);
  SamplerCursor cursor = sampler.make_cursor();
  std::vector<float> out(channels.size());
  for (double t = -6.0; t < 12.0; t += 1 / 60.0) {
    sampler.sample(t, cursor, out);
    for (std::size_t c = 0; c < channels.size(); ++c) {
      const double ref = channels[c].value(t);
      lo[c] = std::min(lo[c], ref);
      hi[c] = std::max(hi[c], ref);
      err[c] = std::max(err[c], std::abs(static_cast<double>(out[c]) - ref));
    }
  }
  double worst = 0.0;
  for (std::size_t c = 0; c < channels.size(); ++c) {
    worst = std::max(worst, err[c] / (1.0 + hi[c] - lo[c]));
  }
  return worst;
}

TEST(SamplerKernel, PortableAndDispatchedLoopsBothMeetTheBound) {
  const std::vector<Channel> channels = channels_of_every_type();
  ASSERT_EQ(setenv("ANIMCURVE_SAMPLER_PORTABLE", "1", 1), 0);
  const Sampler portable(channels);
  ASSERT_EQ(unsetenv("ANIMCURVE_SAMPLER_PORTABLE"), 0);
  const Sampler dispatched(channels);
  EXPECT_STREQ(portable.kernel(), "portable");
#if defined(__x86_64__)
  __builtin_cpu_init();
  const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  EXPECT_STREQ(dispatched.kernel(), avx2 ? "avx2" : "portable");
#endif
  EXPECT_LE(worst_relative_error(portable, channels), 1e-5);
  EXPECT_LE(worst_relative_error(dispatched, channels), 1e-5);
}

}  // namespace
}  // namespace animcurve
