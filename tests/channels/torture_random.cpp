// Numeric torture, random channels: per curve type, a thousand channels from
// the shared generator (fixed seed; handles backward, bold and regressive; open and wrapped;
// every extrapolation; 1 to 12 points), some moved to far times or scaled to huge values.
// Each must have finite values, exact keys (interpolating types), segments inside the convex
// hull of their control values with t'(u) ≥ 0, θ(t + kL) = θ(t) for |k| ≤ 1e4 when wrapped;
// and one Sampler compiled from forty of the unscaled ones per type must agree with the
// reference. (The scaled ones are left out of the Sampler until its compile terminates on
// them: keys 1e-9 apart and values near 1e30 currently make the piece fitter subdivide for
// minutes; see regression_sampler_float_rounding.cpp and the hardening report.)
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "torture_support.hpp"

namespace animcurve {
namespace {

using reference::kAllCurves;

constexpr int kChannelsPerType = 1000;
constexpr std::size_t kSampledPerType = 40;

// Moves a valid spec in time and scales its values; scaling by positive factors keeps keys
// increasing and the wrap span valid.
ChannelSpec transformed(ChannelSpec s, double origin, double time_scale, double value_scale) {
  for (auto& p : s.points) p = {origin + time_scale * p.x, value_scale * p.y};
  for (auto& k : s.slopes) k = {k.in * value_scale / time_scale, k.out * value_scale / time_scale};
  s.period *= time_scale;
  return s;
}

class TortureRandom : public ::testing::TestWithParam<CurveType> {};

TEST_P(TortureRandom, PropertiesHoldOnThousandsOfChannels) {
  const CurveType curve = GetParam();
  reference::SpecGenerator gen(0x70A7u + static_cast<unsigned>(curve));
  std::vector<Channel> sampled;
  std::vector<double> times;
  for (int i = 0; i < kChannelsPerType; ++i) {
    const std::size_t count = 1 + gen.pick(12);
    ChannelSpec spec = gen.make(curve, count, gen.pick(2) == 0);
    const std::size_t variant = gen.pick(8);
    switch (variant) {
      case 0: spec = transformed(spec, 1e6, 1.0, 1.0); break;   // far times
      case 1: spec = transformed(spec, 1.0, 1e-9, 1.0); break;  // keys ~1e-9 apart
      case 2: spec = transformed(spec, 0.0, 1.0, 1e30); break;  // huge values
      default: break;
    }
    const std::string what = "#" + std::to_string(i) + " " + reference::describe(spec);
    torture::expect_sound(spec, what, 1);
    if (::testing::Test::HasFatalFailure() || ::testing::Test::HasFailure()) return;
    if (sampled.size() < kSampledPerType && variant >= 3) {
      sampled.push_back(torture::build_ok(spec));
      const Channel& c = sampled.back();
      const double span = c.wraps() ? c.period() : std::max(c.end() - c.start(), 1e-3);
      for (int k = 0; k < 4; ++k) times.push_back(c.start() + span * gen.uniform(-2.0, 3.0));
    }
  }
  for (int k = -40; k <= 80; ++k) times.push_back(k * 0.1);
  torture::expect_sampler_agrees(sampled, times, std::string(to_string(curve)));
}

INSTANTIATE_TEST_SUITE_P(EveryCurve, TortureRandom, ::testing::ValuesIn(kAllCurves),
                         [](const auto& info) {
                           std::string n(to_string(info.param));
                           std::erase(n, '-');
                           return n;
                         });

}  // namespace
}  // namespace animcurve
