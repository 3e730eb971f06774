// The Sampler at key times: every piece that starts at a key (or, for a B-spline, at a segment
// joint) starts at the exact value rounded once to float, so `sample` returns float(θ(t_i)); and
// every piece ends at its end value rounded once, so a time that rounds to just before a key (a
// wrapped channel's seam start + period, a key time plus a multiple of the period) returns it too.

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <animcurve/channels/channel.hpp>
#include <animcurve/channels/sampler.hpp>

#include "cpu_kernels.hpp"
#include "reference_curve.hpp"

namespace animcurve {
namespace {

// Every segment start of a channel (its keys, or a B-spline's joints), and the last key.
std::vector<double> joints(const Channel& c) {
  std::vector<double> t;
  for (const Segment& s : c.segments()) t.push_back(s.t0());
  if (!c.wraps() && !c.segments().empty()) t.push_back(c.end());
  return t;
}

void expect_keys_exact(const std::vector<Channel>& channels, SamplerKernel kernel,
                       const std::string& what) {
  const Sampler sampler = SamplerBuilder::build(channels, {}, {.kernel = kernel});
  SamplerCursor cursor = sampler.make_cursor();
  std::vector<float> out(channels.size());
  for (std::size_t i = 0; i < channels.size(); ++i) {
    for (double t : joints(channels[i])) {
      sampler.sample(t, cursor, out);
      EXPECT_EQ(out[i], static_cast<float>(channels[i].value(t)))
          << what << " " << to_string(kernel) << " channel " << i << " at t = " << t;
    }
  }
}

// Every test of this file runs once per kernel (the ones this CPU lacks are skipped).
class SamplerKeysExact : public testing_support::PerKernel {};

TEST_P(SamplerKeysExact, EveryCurveTypeOpenAndWrapped) {
  reference::SpecGenerator gen(2027);
  for (CurveType curve : kCurveTypes) {
    for (int wrap = 0; wrap < 2; ++wrap) {
      std::vector<Channel> channels;
      for (std::size_t count = 2; count <= 9; ++count) {
        for (int rep = 0; rep < 3; ++rep) {
          ChannelBuild b = Channel::build(gen.make(curve, count, wrap == 1));
          if (b.ok()) channels.push_back(std::move(*b.channel));
        }
      }
      expect_keys_exact(channels, GetParam(),
                        std::string(to_string(curve)) + (wrap ? " wrapped" : " open"));
    }
  }
}

TEST_P(SamplerKeysExact, KeyFormChannels) {
  reference::SpecGenerator gen(7);
  const Interp interps[] = {Interp::held,    Interp::held_next, Interp::linear, Interp::bezier,
                            Interp::hermite, Interp::sine,      Interp::back,   Interp::bounce};
  const TangentRule rules[] = {TangentRule::auto_clamped, TangentRule::automatic,
                               TangentRule::spline,       TangentRule::auto_ease,
                               TangentRule::flat,         TangentRule::monotone};
  std::vector<Channel> channels;
  for (int c = 0; c < 40; ++c) {
    ChannelSpec spec;
    spec.name = "k";
    spec.wrap = c % 2 == 1;
    spec.period = 20.0;
    double t = gen.uniform(-1.0, 1.0);
    for (int k = 0; k < 6; ++k) {
      Key key;
      key.t = t;
      key.v = gen.uniform(-3.0, 3.0);
      key.interp = interps[gen.pick(std::size(interps))];
      key.in.rule = key.out.rule = rules[gen.pick(std::size(rules))];
      spec.keys.push_back(key);
      t += gen.uniform(0.2, 2.0);
    }
    ChannelBuild b = Channel::build(spec);
    ASSERT_TRUE(b.ok());
    channels.push_back(std::move(*b.channel));
  }
  expect_keys_exact(channels, GetParam(), "key form");
}

// At t_i + k·period for every segment start t_i and k in [−3, 3] (k = 1 at the first key: the
// seam start + period), in double as a caller computes them, so that most round: the full sample
// and the subset both return float(Channel::value(t)) exactly, in every kernel.
void expect_repetitions_exact(const std::vector<Channel>& channels, SamplerKernel kernel,
                              const std::string& what) {
  {
    const Sampler sampler = SamplerBuilder::build(channels, {}, {.kernel = kernel});
    SamplerCursor cursor = sampler.make_cursor(), single = sampler.make_cursor();
    std::vector<float> out(channels.size());
    int failures = 0;
    for (std::uint32_t i = 0; i < channels.size() && failures < 20; ++i) {
      const Channel& c = channels[i];
      ASSERT_TRUE(c.wraps());
      for (double key : joints(c)) {
        for (int k = -3; k <= 3; ++k) {
          const double t = key + k * c.period();
          const float exact = static_cast<float>(c.value(t));
          sampler.sample(t, cursor, out);
          float one;
          sampler.sample(t, single, std::span<const std::uint32_t>(&i, 1),
                         std::span<float>(&one, 1));
          if (out[i] != exact || one != exact) {
            ++failures;
            ADD_FAILURE() << what << " " << to_string(kernel) << " channel " << i << " (start "
                          << c.start() << ", period " << c.period() << ") at key " << key << " + "
                          << k << " periods = " << t << ": " << out[i] << " and " << one
                          << ", exact " << exact;
          }
        }
      }
    }
  }
}

TEST_P(SamplerKeysExact, WrappedSeamsAndRepetitionsOfEveryCurveType) {
  reference::SpecGenerator gen(4049);
  for (CurveType curve : kCurveTypes) {
    std::vector<Channel> channels;
    for (std::size_t count = 2; count <= 9; ++count) {
      for (int rep = 0; rep < 6; ++rep) {
        ChannelBuild b = Channel::build(gen.make(curve, count, true));
        if (b.ok()) channels.push_back(std::move(*b.channel));
      }
    }
    ASSERT_GT(channels.size(), 20u) << to_string(curve);
    expect_repetitions_exact(channels, GetParam(), std::string(to_string(curve)));
  }
}

TEST_P(SamplerKeysExact, WrappedKeyFormSeams) {
  reference::SpecGenerator gen(11);
  const Interp interps[] = {Interp::held,    Interp::held_next, Interp::linear, Interp::bezier,
                            Interp::hermite, Interp::sine,      Interp::back,   Interp::bounce};
  std::vector<Channel> channels;
  for (int c = 0; c < 40; ++c) {
    ChannelSpec spec;
    spec.name = "k";
    spec.wrap = true;
    double t = gen.uniform(-3.0, 3.0);
    const double first = t;
    for (int k = 0; k < 5; ++k) {
      Key key;
      key.t = t;
      key.v = gen.uniform(-3.0, 3.0);
      key.interp = interps[gen.pick(std::size(interps))];
      spec.keys.push_back(key);
      t += gen.uniform(0.2, 2.0);
    }
    spec.period = t - first;  // jittered: start + period rounds
    ChannelBuild b = Channel::build(spec);
    ASSERT_TRUE(b.ok());
    channels.push_back(std::move(*b.channel));
  }
  expect_repetitions_exact(channels, GetParam(), "key form");
}

// A dual-valued key after a sloped segment: the segment ends at v_in, the next starts at v. The
// times just before the key (one double below it, where the piece's local time rounds to 1) give
// the left value float(v_in) exactly and the key time the right value float(v), open and
// wrapped, repeated, in every kernel: a piece's end value is not always the next piece's start.
TEST_P(SamplerKeysExact, DualValuedKeysEndTheirSegmentOnTheLeftValue) {
  std::vector<Channel> channels;
  for (const bool wrap : {false, true}) {
    for (const Interp interp : {Interp::linear, Interp::hermite, Interp::bezier, Interp::sine}) {
      ChannelSpec spec;
      spec.name = "dual";
      spec.wrap = wrap;
      spec.period = 3.3;
      Key a, b, c;
      a.t = 0.1;
      a.v = 0.0;
      a.interp = interp;
      b.t = 1.3;
      b.v = 5.0;
      b.v_in = 2.0;
      b.interp = interp;
      c.t = 2.45;
      c.v = -1.0;
      c.interp = interp;
      spec.keys = {a, b, c};
      ChannelBuild built = Channel::build(spec);
      ASSERT_TRUE(built.ok()) << to_string(interp);
      channels.push_back(std::move(*built.channel));
    }
  }
  {
    const SamplerKernel kernel = GetParam();
    const Sampler sampler = SamplerBuilder::build(channels, {}, {.kernel = kernel});
    SamplerCursor cursor = sampler.make_cursor();
    std::vector<float> out(channels.size());
    for (std::size_t i = 0; i < channels.size(); ++i) {
      const Channel& ch = channels[i];
      for (int k = 0; k <= (ch.wraps() ? 2 : 0); ++k) {
        const double key = 1.3 + k * ch.period();
        const double before = std::nextafter(key, -1.0);
        for (const auto& [t, want] : {std::pair{before, 2.0f}, std::pair{key, 5.0f}}) {
          SCOPED_TRACE(std::string(to_string(kernel)) + " channel " + std::to_string(i) +
                       " t = " + std::to_string(t));
          ASSERT_EQ(static_cast<float>(ch.value(t)), want);  // the exact path agrees
          sampler.sample(t, cursor, out);
          EXPECT_EQ(out[i], want);
        }
      }
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Kernels, SamplerKeysExact,
                         ::testing::ValuesIn(testing_support::kNamedKernels),
                         testing_support::kernel_name);

}  // namespace
}  // namespace animcurve
