// Every hot loop of the Sampler (SamplerSettings::kernel: AVX-512, AVX2, portable x86-64) on the
// same channels, through every entry point: the two FMA kernels agree bit for bit, the portable
// one agrees with them within the accuracy bound, each is within the bound of the
// double-precision Channel::value and exact at the keys. A kernel this CPU lacks is refused. And
// the tolerance: a coarser one fits fewer pieces and still meets its own bound.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <animcurve/channels/channel.hpp>
#include <animcurve/channels/sampler.hpp>

#include "cpu_kernels.hpp"

namespace animcurve {
namespace {

using testing_support::cpu_has;
constexpr auto& kNamed = testing_support::kNamedKernels;

// Every curve type, open with a linear and a repeating end, open with a repeating and a hold end,
// and wrapped; jittered keys and Bézier handles.
std::vector<Channel> channels_of_every_type() {
  std::mt19937 rng(41);
  std::uniform_real_distribution<double> gap(0.3, 1.7), value(-2.0, 2.0), handle(-0.1, 0.1);
  std::vector<Channel> out;
  for (CurveType c : kCurveTypes) {
    for (int variant = 0; variant < 4; ++variant) {
      ChannelSpec s;
      s.name = std::string(to_string(c)) + " " + std::to_string(variant);
      s.curve = c;
      s.period = 5.0;
      s.wrap = variant == 3;
      s.pre = variant == 0   ? Extrapolation::linear
              : variant == 1 ? Extrapolation::oscillate
                             : Extrapolation::cycle;
      s.post = variant == 0   ? Extrapolation::cycle_offset
               : variant == 1 ? Extrapolation::hold
                              : Extrapolation::linear;
      double t = 0.2 + 0.01 * variant;
      for (int k = 0; k < 10; ++k, t += 0.45 * gap(rng)) {
        s.points.push_back(
            {t + (c == CurveType::bezier && k % 3 != 0 ? handle(rng) : 0.0), value(rng)});
      }
      if (c == CurveType::bezier) {
        // Bézier points are key, handle, handle, key, …: a whole number of segments.
        while (s.points.size() % 3 != 1) s.points.pop_back();
        std::sort(s.points.begin(), s.points.end(),
                  [](const glm::dvec2& a, const glm::dvec2& b) { return a.x < b.x; });
      }
      ChannelBuild b = Channel::build(s);
      EXPECT_TRUE(b.ok()) << s.name << ": " << (b.errors.empty() ? "" : b.errors[0].message);
      if (b.ok()) out.push_back(std::move(*b.channel));
    }
  }
  return out;
}

// Every value one kernel produces for the fixed sequence of calls below, one row per call.
struct Samples {
  std::vector<double> times;         // per row
  std::vector<std::uint32_t> which;  // per value: its channel
  std::vector<float> values;
};

Samples sample_all(const Sampler& sampler, std::size_t n) {
  Samples r;
  auto add = [&](double t, std::span<const float> out, std::span<const std::uint32_t> chans) {
    for (std::size_t j = 0; j < out.size(); ++j) {
      r.times.push_back(t);
      r.which.push_back(chans[j]);
      r.values.push_back(out[j]);
    }
  };
  std::vector<std::uint32_t> all(n);
  for (std::uint32_t c = 0; c < n; ++c) all[c] = c;
  std::vector<float> out(n);
  // Forward playback at 60 fps, far enough to cover both ends and several repetitions.
  SamplerCursor cursor = sampler.make_cursor();
  for (double t = -12.0; t < 20.0; t += 1 / 60.0) {
    sampler.sample(t, cursor, out);
    add(t, out, all);
  }
  // Random times.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> when(-40.0, 50.0);
  SamplerCursor random = sampler.make_cursor();
  for (int k = 0; k < 600; ++k) {
    const double t = when(rng);
    sampler.sample(t, random, out);
    add(t, out, all);
  }
  // A subset (every third channel, reversed) at random times.
  std::vector<std::uint32_t> subset;
  for (std::uint32_t c = 0; c < n; c += 3) subset.insert(subset.begin(), c);
  std::vector<float> part(subset.size());
  SamplerCursor sub = sampler.make_cursor();
  for (int k = 0; k < 600; ++k) {
    const double t = when(rng);
    sampler.sample(t, sub, subset, part);
    add(t, part, subset);
  }
  // A batch of frames, backwards.
  std::vector<double> times;
  for (int f = 0; f < 300; ++f) times.push_back(15.0 - f / 30.0);
  std::vector<float> frames(times.size() * n);
  SamplerCursor batch = sampler.make_cursor();
  sampler.sample_frames(times, batch, frames);
  for (std::size_t f = 0; f < times.size(); ++f) {
    add(times[f], std::span<const float>(frames).subspan(f * n, n), all);
  }
  return r;
}

TEST(SamplerKernel, AutomaticPicksTheWidestTheCpuHas) {
  const std::vector<Channel> channels = channels_of_every_type();
  const Sampler s = SamplerBuilder::build(channels);
  const char* best = cpu_has(SamplerKernel::avx512) ? "avx512"
                     : cpu_has(SamplerKernel::avx2) ? "avx2"
                                                    : "portable";
  EXPECT_STREQ(s.kernel(), best);
  EXPECT_EQ(s.tolerance(), Sampler::kDefaultTolerance);
  const Sampler automatic =
      SamplerBuilder::build(channels, {}, {.kernel = SamplerKernel::automatic});
  EXPECT_STREQ(automatic.kernel(), best);
}

TEST(SamplerKernel, AKernelTheCpuLacksIsRefusedByName) {
  const std::vector<Channel> channels = channels_of_every_type();
  for (SamplerKernel k : kNamed) {
    if (cpu_has(k)) {
      const Sampler s = SamplerBuilder::build(channels, {}, {.kernel = k});
      EXPECT_STREQ(s.kernel(), to_string(k));
      continue;
    }
    try {
      const Sampler s = SamplerBuilder::build(channels, {}, {.kernel = k});
      ADD_FAILURE() << to_string(k) << " was built on a CPU without it";
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(to_string(k)), std::string::npos) << what;
      EXPECT_NE(what.find("use SamplerKernel::automatic"), std::string::npos) << what;
    }
  }
}

// One instance per named kernel; the instances of kernels this CPU lacks are skipped (the
// refusal itself is tested above).
class SamplerEveryKernel : public testing_support::PerKernel {};

TEST_P(SamplerEveryKernel, MeetsTheBoundThroughEveryEntryPoint) {
  const SamplerKernel k = GetParam();
  const std::vector<Channel> channels = channels_of_every_type();
  const Sampler s = SamplerBuilder::build(channels, {}, {.kernel = k});
  ASSERT_STREQ(s.kernel(), to_string(k));
  const Samples run = sample_all(s, channels.size());
  int failures = 0;
  for (std::size_t j = 0; j < run.values.size() && failures < 10; ++j) {
    const std::uint32_t c = run.which[j];
    const double t = run.times[j];
    const double exact = channels[c].value(t);
    const double got = run.values[j];
    if (!(std::abs(got - exact) <= SamplerBuilder::accuracy_bound(channels[c]).at(exact))) {
      ++failures;
      ADD_FAILURE() << to_string(k) << " " << channels[c].name() << " at t = " << t << ": " << got
                    << ", exact " << exact;
    }
  }
}

TEST_P(SamplerEveryKernel, IsExactAtTheKeys) {
  const SamplerKernel k = GetParam();
  const std::vector<Channel> channels = channels_of_every_type();
  const Sampler s = SamplerBuilder::build(channels, {}, {.kernel = k});
  SamplerCursor cursor = s.make_cursor();
  std::vector<float> out(channels.size());
  for (std::uint32_t c = 0; c < channels.size(); ++c) {
    std::vector<double> keys;
    for (const Segment& seg : channels[c].segments()) keys.push_back(seg.t0());
    if (!channels[c].wraps()) keys.push_back(channels[c].end());
    for (double t : keys) {
      s.sample(t, cursor, out);
      EXPECT_EQ(out[c], static_cast<float>(channels[c].value(t)))
          << to_string(k) << " " << channels[c].name() << " at t = " << t;
      float one;
      s.sample(t, cursor, std::span<const std::uint32_t>(&c, 1), std::span<float>(&one, 1));
      EXPECT_EQ(one, static_cast<float>(channels[c].value(t)))
          << to_string(k) << " subset, " << channels[c].name() << " at t = " << t;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Kernels, SamplerEveryKernel, ::testing::ValuesIn(kNamed),
                         testing_support::kernel_name);

// The two FMA kernels give the same floats bit for bit.
TEST(SamplerKernel, TheFmaKernelsAgreeBitForBit) {
  if (!cpu_has(SamplerKernel::avx512) || !cpu_has(SamplerKernel::avx2)) {
    GTEST_SKIP() << "needs both FMA kernels (AVX-512 and AVX2) on this CPU";
  }
  const std::vector<Channel> channels = channels_of_every_type();
  const Samples avx512 =
      sample_all(SamplerBuilder::build(channels, {}, {.kernel = SamplerKernel::avx512}), channels.size());
  const Samples avx2 =
      sample_all(SamplerBuilder::build(channels, {}, {.kernel = SamplerKernel::avx2}), channels.size());
  ASSERT_EQ(avx2.values.size(), avx512.values.size());
  int failures = 0;
  for (std::size_t j = 0; j < avx512.values.size() && failures < 10; ++j) {
    if (std::bit_cast<std::uint32_t>(avx512.values[j]) !=
        std::bit_cast<std::uint32_t>(avx2.values[j])) {
      ++failures;
      ADD_FAILURE() << "avx2 against avx512, " << channels[avx512.which[j]].name()
                    << " at t = " << avx512.times[j] << ": " << avx2.values[j] << " and "
                    << avx512.values[j];
    }
  }
}

// The portable kernel rounds each multiply-add twice: it agrees with the FMA kernels within the
// accuracy bound.
TEST(SamplerKernel, ThePortableKernelAgreesWithTheFmaOnesWithinTheBound) {
  if (!cpu_has(SamplerKernel::avx2)) GTEST_SKIP() << "needs the AVX2 (FMA) kernel on this CPU";
  const std::vector<Channel> channels = channels_of_every_type();
  const Samples fma =
      sample_all(SamplerBuilder::build(channels, {}, {.kernel = SamplerKernel::avx2}), channels.size());
  const Samples portable =
      sample_all(SamplerBuilder::build(channels, {}, {.kernel = SamplerKernel::portable}), channels.size());
  ASSERT_EQ(portable.values.size(), fma.values.size());
  int failures = 0;
  for (std::size_t j = 0; j < fma.values.size() && failures < 10; ++j) {
    const std::uint32_t c = fma.which[j];
    const double exact = channels[c].value(fma.times[j]);
    if (!(std::abs(static_cast<double>(portable.values[j]) - fma.values[j]) <=
          SamplerBuilder::accuracy_bound(channels[c]).at(exact))) {
      ++failures;
      ADD_FAILURE() << "portable against avx2, " << channels[c].name() << " at t = " << fma.times[j]
                    << ": " << portable.values[j] << " and " << fma.values[j];
    }
  }
}

// Bézier channels with strongly curved handles: parametric pieces, whose count depends on the
// tolerance.
std::vector<Channel> curved_channels() {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> value(-5.0, 5.0), handle(0.05, 0.3);
  std::vector<Channel> out;
  for (int c = 0; c < 20; ++c) {
    ChannelSpec s;
    s.name = "curved " + std::to_string(c);
    s.curve = CurveType::bezier;
    s.wrap = c % 2 == 1;
    s.period = 8.0;
    double t = 0.0;
    for (int k = 0; k < 4; ++k) {
      s.points.push_back({t, value(rng)});
      s.points.push_back({t + handle(rng), value(rng)});
      s.points.push_back({t + 1.5 - handle(rng), value(rng)});
      t += 1.5;
    }
    s.points.push_back({t, value(rng)});
    ChannelBuild b = Channel::build(s);
    EXPECT_TRUE(b.ok()) << s.name;
    if (b.ok()) out.push_back(std::move(*b.channel));
  }
  return out;
}

TEST(SamplerTolerance, ACoarserToleranceFitsFewerPiecesAndMeetsItsOwnBound) {
  const std::vector<Channel> channels = curved_channels();
  const Sampler fine = SamplerBuilder::build(channels, {}, {.tolerance = 1e-7});
  const Sampler normal = SamplerBuilder::build(channels);
  const Sampler coarse = SamplerBuilder::build(channels, {}, {.tolerance = 1e-3});
  EXPECT_EQ(fine.tolerance(), 1e-7);
  EXPECT_EQ(coarse.tolerance(), 1e-3);
  EXPECT_GT(fine.segment_count(), normal.segment_count());
  EXPECT_LT(coarse.segment_count(), normal.segment_count());
  EXPECT_LE(coarse.fit_error(), 1e-3);
  EXPECT_LE(fine.fit_error(), 1e-7);
  for (const Sampler* s : {&fine, &coarse}) {
    SamplerCursor cursor = s->make_cursor();
    std::vector<float> out(channels.size());
    double worst = 0.0;  // relative to the bound
    for (double t = -3.0; t < 12.0; t += 1 / 240.0) {
      s->sample(t, cursor, out);
      for (std::size_t c = 0; c < channels.size(); ++c) {
        const double exact = channels[c].value(t);
        const SamplerBuilder::Bound b = SamplerBuilder::accuracy_bound(channels[c], s->tolerance());
        worst = std::max(worst, std::abs(out[c] - exact) / b.at(exact));
      }
    }
    EXPECT_LE(worst, 1.0) << "tolerance " << s->tolerance();
    // The coarse fit uses a good share of its bound: the pieces really are coarser.
    if (s == &coarse) {
      EXPECT_GT(worst, 0.01);
    }
  }
}

TEST(SamplerTolerance, AToleranceOutsideItsRangeIsRefused) {
  const std::vector<Channel> channels = curved_channels();
  for (double bad : {0.0, -1e-5, 1e-8, 0.05, 1.0, std::numeric_limits<double>::infinity(),
                     std::numeric_limits<double>::quiet_NaN()}) {
    try {
      const Sampler s = SamplerBuilder::build(channels, {}, {.tolerance = bad});
      ADD_FAILURE() << "tolerance " << bad << " was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("tolerance"), std::string::npos) << e.what();
    }
  }
  for (double good : {SamplerSettings::kMinTolerance, SamplerSettings::kMaxTolerance}) {
    EXPECT_NO_THROW(SamplerBuilder::build(channels, {}, {.tolerance = good})) << good;
  }
}

}  // namespace
}  // namespace animcurve
