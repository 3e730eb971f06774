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

namespace animcurve {
namespace {

// Whether this CPU has what a kernel needs, asked here independently of the library.
bool cpu_has(SamplerKernel k) {
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  __builtin_cpu_init();
  const bool avx2 = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  switch (k) {
    case SamplerKernel::portable:
    case SamplerKernel::automatic: return true;
    case SamplerKernel::avx2: return avx2;
    case SamplerKernel::avx512:
      return avx2 && __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
             __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512dq");
  }
  return false;
#else
  return k == SamplerKernel::portable || k == SamplerKernel::automatic;
#endif
}

constexpr SamplerKernel kNamed[] = {SamplerKernel::avx512, SamplerKernel::avx2,
                                    SamplerKernel::portable};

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

TEST(SamplerKernel, EveryKernelMeetsTheBoundAndTheFmaKernelsAgreeBitForBit) {
  const std::vector<Channel> channels = channels_of_every_type();
  std::vector<SamplerBuilder::Bound> bounds;
  for (const Channel& c : channels) bounds.push_back(SamplerBuilder::accuracy_bound(c));
  std::vector<Samples> runs;
  std::vector<SamplerKernel> kinds;
  for (SamplerKernel k : kNamed) {
    if (!cpu_has(k)) continue;
    const Sampler s = SamplerBuilder::build(channels, {}, {.kernel = k});
    ASSERT_STREQ(s.kernel(), to_string(k));
    runs.push_back(sample_all(s, channels.size()));
    kinds.push_back(k);
  }
  ASSERT_FALSE(runs.empty());
  for (std::size_t r = 0; r < runs.size(); ++r) {
    ASSERT_EQ(runs[r].values.size(), runs[0].values.size());
    int failures = 0;
    for (std::size_t j = 0; j < runs[r].values.size() && failures < 10; ++j) {
      const std::uint32_t c = runs[r].which[j];
      const double t = runs[r].times[j];
      const double exact = channels[c].value(t);
      const double got = runs[r].values[j];
      if (!(std::abs(got - exact) <= bounds[c].at(exact))) {
        ++failures;
        ADD_FAILURE() << to_string(kinds[r]) << " " << channels[c].name() << " at t = " << t << ": "
                      << got << ", exact " << exact;
      }
      const float first = runs[0].values[j];
      const bool both_fma =
          kinds[r] != SamplerKernel::portable && kinds[0] != SamplerKernel::portable;
      if (both_fma ? std::bit_cast<std::uint32_t>(first) !=
                         std::bit_cast<std::uint32_t>(runs[r].values[j])
                   : !(std::abs(static_cast<double>(first) - got) <= bounds[c].at(exact))) {
        ++failures;
        ADD_FAILURE() << to_string(kinds[r]) << " against " << to_string(kinds[0]) << ", "
                      << channels[c].name() << " at t = " << t << ": " << got << " and " << first;
      }
    }
  }
}

TEST(SamplerKernel, EveryKernelIsExactAtTheKeys) {
  const std::vector<Channel> channels = channels_of_every_type();
  for (SamplerKernel k : kNamed) {
    if (!cpu_has(k)) continue;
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
