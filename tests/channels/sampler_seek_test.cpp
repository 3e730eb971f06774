// The stateless seek, Sampler::sample(t, out): bit for bit what a fresh cursor gives at the same t,
// in every kernel, for every curve type and key-form kind, open (every extrapolation pair) and
// wrapped, at every key and segment joint, one ulp either side, whole periods away, at the start
// of every bucket of the seek's index and at random times; and the index itself against its
// definition (per time-map group and bucket, the first piece of each channel that ends after the
// bucket starts), the seek from many threads at once, span misuse, and a baked blob's seek.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include <animcurve/channels/channel.hpp>
#include <animcurve/channels/sampler.hpp>

#include "cpu_kernels.hpp"
#include "data.hpp"
#include "reference_curve.hpp"

namespace animcurve {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Every curve type open and wrapped, 2 to 9 points, random extrapolations (all 25 pairs occur),
// then key-form channels with every interpolation and tangent rule, dual-valued keys among them,
// open and wrapped; in one sampler, so its groups interleave in the caller's order.
std::vector<Channel> every_kind() {
  reference::SpecGenerator gen(29);
  std::vector<Channel> out;
  for (int rep = 0; rep < 3; ++rep) {
    for (CurveType curve : kCurveTypes) {
      for (int wrap = 0; wrap < 2; ++wrap) {
        for (std::size_t count = 2; count <= 9; ++count) {
          ChannelBuild b = Channel::build(gen.make(curve, count, wrap == 1));
          if (b.ok()) out.push_back(std::move(*b.channel));
        }
      }
    }
  }
  const Interp interps[] = {Interp::held,   Interp::held_next, Interp::linear,
                            Interp::bezier, Interp::hermite,   Interp::sine,
                            Interp::back,   Interp::bounce,    Interp::elastic};
  const TangentRule rules[] = {TangentRule::auto_clamped, TangentRule::automatic,
                               TangentRule::spline,       TangentRule::auto_ease,
                               TangentRule::flat,         TangentRule::monotone};
  const Extrapolation modes[] = {Extrapolation::hold, Extrapolation::linear, Extrapolation::cycle,
                                 Extrapolation::cycle_offset, Extrapolation::oscillate};
  for (int c = 0; c < 60; ++c) {
    ChannelSpec spec;
    spec.name = "key form " + std::to_string(c);
    spec.wrap = c % 3 == 2;
    spec.period = 9.0;
    spec.pre = modes[gen.pick(5)];
    spec.post = modes[gen.pick(5)];
    double t = gen.uniform(-1.0, 1.0);
    for (int k = 0; k < 6; ++k) {
      Key key;
      key.t = t;
      key.v = gen.uniform(-3.0, 3.0);
      key.interp = interps[gen.pick(std::size(interps))];
      key.in.rule = key.out.rule = rules[gen.pick(std::size(rules))];
      if (k % 4 == 3) key.v_in = key.v + 1.5;  // a dual-valued key: a jump
      spec.keys.push_back(key);
      t += gen.uniform(0.2, 2.0);
    }
    ChannelBuild b = Channel::build(spec);
    EXPECT_TRUE(b.ok()) << spec.name;
    if (b.ok()) out.push_back(std::move(*b.channel));
  }
  return out;
}

// The times to compare at: every segment joint and end of every channel, one ulp either side,
// those plus and minus whole periods of wrapped channels (and of the keyed range of open ones),
// every bucket start of the index and one ulp before it, far times, and random ones.
std::vector<double> times_for(const std::vector<Channel>& channels, const detail::SamplerData& d) {
  std::vector<double> t;
  auto near = [&](double x) {
    t.push_back(x);
    t.push_back(std::nextafter(x, -kInf));
    t.push_back(std::nextafter(x, kInf));
  };
  for (const Channel& c : channels) {
    const double length = c.wraps() ? c.period() : c.end() - c.start();
    for (const Segment& s : c.segments()) {
      for (int k = -2; k <= 2; ++k) near(s.t0() + k * length);
    }
    for (int k = -2; k <= 2; ++k) near(c.end() + k * length);
  }
  for (const detail::SeekGroup& g : d.seek_groups) {
    for (std::uint32_t b = 1; b < g.buckets(); ++b) near(detail::seek_bucket_start(g, b));
  }
  for (double far : {-1e9, -1e5, -333.3, 250.75, 1e4, 4e8, 1e9, 1e12}) near(far);
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> u(-25.0, 40.0);
  for (int k = 0; k < 400; ++k) t.push_back(u(rng));
  return t;
}

// Every channel's seek at every time against a fresh cursor's sample, compared as bits.
void expect_seek_equals_fresh_cursor(const Sampler& sampler, const std::vector<double>& times,
                                     const std::string& what) {
  const std::size_t n = sampler.channel_count();
  std::vector<float> seek(n), fresh(n);
  std::size_t differing = 0;
  for (const double t : times) {
    sampler.sample(t, seek);
    SamplerCursor cursor;  // fresh: rebuilt on its first use
    sampler.sample(t, cursor, fresh);
    for (std::size_t i = 0; i < n; ++i) {
      if (std::bit_cast<std::uint32_t>(seek[i]) != std::bit_cast<std::uint32_t>(fresh[i])) {
        if (++differing <= 10) {
          ADD_FAILURE() << what << " channel " << i << " at t = " << t << " (" << std::hexfloat << t
                        << std::defaultfloat << "): seek " << seek[i] << ", fresh cursor "
                        << fresh[i];
        }
      }
    }
  }
  EXPECT_EQ(differing, 0u) << what << ": samples where the seek differs from a fresh cursor";
}

class SamplerSeek : public testing_support::PerKernel {};

TEST_P(SamplerSeek, EqualsAFreshCursorBitForBit) {
  const std::vector<Channel> channels = every_kind();
  const Sampler sampler = SamplerBuilder::build(channels, {}, {.kernel = GetParam()});
  const detail::SamplerData& d = detail::SamplerAccess::data(sampler);
  expect_seek_equals_fresh_cursor(sampler, times_for(channels, d), to_string(GetParam()));
}

TEST_P(SamplerSeek, EqualsAFreshCursorAtEveryBucketStart) {
  // The first time of each bucket takes the entry's piece itself (the entry is the first piece
  // ending after it): an entry one piece too late gives another polynomial there, and the values
  // differ. Direct, wrapped and mapped channels of every curve type, each its own group's member.
  const std::vector<Channel> channels = every_kind();
  const Sampler sampler = SamplerBuilder::build(channels, {}, {.kernel = GetParam()});
  const detail::SamplerData& d = detail::SamplerAccess::data(sampler);
  std::vector<double> starts;
  for (const detail::SeekGroup& g : d.seek_groups) {
    for (std::uint32_t b = 1; b < g.buckets(); ++b)
      starts.push_back(detail::seek_bucket_start(g, b));
  }
  ASSERT_GT(starts.size(), 20u);
  expect_seek_equals_fresh_cursor(sampler, starts,
                                  std::string(to_string(GetParam())) + " bucket starts");
}

TEST_P(SamplerSeek, AfterCursorJumpsAndPlaybackTheCursorStillAgrees) {
  // The cursor's jumps use the seek's index: a cursor taken through random jumps and a stretch of
  // playback gives the seek's values at every step.
  const std::vector<Channel> channels = every_kind();
  const Sampler sampler = SamplerBuilder::build(channels, {}, {.kernel = GetParam()});
  SamplerCursor cursor = sampler.make_cursor();
  std::vector<float> seek(channels.size()), played(channels.size());
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-15.0, 30.0);
  std::size_t differing = 0;
  for (int k = 0; k < 300; ++k) {
    const double t = k % 3 == 0 ? u(rng) : -3.0 + k / 60.0;
    sampler.sample(t, seek);
    sampler.sample(t, cursor, played);
    for (std::size_t i = 0; i < channels.size(); ++i) {
      differing += std::bit_cast<std::uint32_t>(seek[i]) != std::bit_cast<std::uint32_t>(played[i]);
    }
  }
  EXPECT_EQ(differing, 0u);
}

INSTANTIATE_TEST_SUITE_P(Kernels, SamplerSeek, testing::ValuesIn(testing_support::kNamedKernels),
                         testing_support::kernel_name);

// The smallest double that seek_bucket puts in bucket b or later, found from the bucket's nominal
// start origin + (b − 1) / inv_width by unit steps (independently of the library's search).
double bucket_start_by_steps(const detail::SeekGroup& g, std::uint32_t b) {
  double s = g.origin + (b - 1) / g.inv_width;
  if (!std::isfinite(s)) s = g.origin;
  while (detail::seek_bucket(g, s) < b) s = std::nextafter(s, kInf);
  while (detail::seek_bucket(g, std::nextafter(s, -kInf)) >= b) s = std::nextafter(s, -kInf);
  return s;
}

TEST(SamplerSeekIndex, EveryEntryIsTheFirstPieceEndingAfterItsBucketStarts) {
  const std::vector<Channel> channels = every_kind();
  const Sampler sampler = SamplerBuilder::build(channels);
  const detail::SamplerData& d = detail::SamplerAccess::data(sampler);
  ASSERT_EQ(d.seek_groups.size(), d.slots.size() + 2);
  // Every channel in its group's rows once.
  std::vector<std::vector<bool>> taken(d.seek_groups.size());
  for (std::size_t g = 0; g < d.seek_groups.size(); ++g)
    taken[g].assign(d.seek_groups[g].count, false);
  std::size_t entries = 0, checked = 0;
  for (const detail::SeekGroup& g : d.seek_groups) entries += std::size_t{g.buckets()} * g.count;
  ASSERT_EQ(d.seek_index.size(), entries);
  for (std::uint32_t i = 0; i < channels.size(); ++i) {
    const std::uint32_t gi = detail::seek_group_of(d, i);
    const detail::SeekGroup& g = d.seek_groups[gi];
    ASSERT_LT(d.seek_rank[i], g.count);
    EXPECT_FALSE(taken[gi][d.seek_rank[i]]) << "channel " << i;
    taken[gi][d.seek_rank[i]] = true;
    const std::uint32_t first = d.first[i], last = d.first[i + 1] - 2;
    for (std::uint32_t b = 0; b < g.buckets(); ++b) {
      const double s = b == 0 ? -kInf : bucket_start_by_steps(g, b);
      // The pieces in order: piece p ends at the next one's start, the last one never.
      std::uint32_t expected = first;
      while (expected < last && !(d.start[expected + 1] > s)) ++expected;
      const std::uint16_t entry = d.seek_index[g.index + std::size_t{b} * g.count + d.seek_rank[i]];
      EXPECT_EQ(first + entry, expected) << "channel " << i << " bucket " << b << " from " << s;
      ++checked;
    }
  }
  EXPECT_EQ(checked, entries);
}

TEST(SamplerSeekIndex, ChannelsOfOneGroupShareRowsContiguousAcrossThem) {
  // 30 direct, 30 wrapped of one period, 30 mapped channels, interleaved: three groups (and an
  // empty one for no slot beyond the first), each bucket's row one entry per member.
  std::vector<Channel> channels;
  reference::SpecGenerator gen(3);
  for (int c = 0; c < 90; ++c) {
    ChannelSpec s = gen.make(CurveType::hermite, 8, c % 3 == 1);
    s.period = 12.0;
    s.pre = c % 3 == 2 ? Extrapolation::cycle : Extrapolation::hold;
    s.post = Extrapolation::linear;
    ChannelBuild b = Channel::build(s);
    ASSERT_TRUE(b.ok());
    channels.push_back(std::move(*b.channel));
  }
  const Sampler sampler = SamplerBuilder::build(channels);
  const detail::SamplerData& d = detail::SamplerAccess::data(sampler);
  ASSERT_EQ(d.slots.size(), 1u);
  ASSERT_EQ(d.seek_groups.size(), 3u);
  std::size_t at = 0;
  for (const detail::SeekGroup& g : d.seek_groups) {
    EXPECT_EQ(g.count, 30u);
    EXPECT_EQ(g.index, at);
    at += std::size_t{g.buckets()} * g.count;
    // About one bucket per piece of the group's channels.
    EXPECT_GE(g.intervals, 5u);
  }
  for (std::uint32_t i = 0; i < 90; ++i) {
    EXPECT_EQ(detail::seek_group_of(d, i), i % 3 == 0 ? 0u : i % 3 == 1 ? 1u : 2u);
    EXPECT_EQ(d.seek_rank[i], i / 3);
  }
}

TEST(SamplerThreads, ManyThreadsSeekOneSamplerAtOnce) {
  const std::vector<Channel> channels = every_kind();
  const Sampler sampler = SamplerBuilder::build(channels);
  std::vector<double> times;
  for (int k = 0; k < 200; ++k) times.push_back(-7.0 + 0.173 * k);
  std::vector<float> expected(times.size() * channels.size());
  for (std::size_t f = 0; f < times.size(); ++f) {
    sampler.sample(times[f],
                   std::span<float>(expected).subspan(f * channels.size(), channels.size()));
  }
  // Four threads, two of them through the times backwards, each into its own frames.
  const std::size_t n = channels.size();
  std::vector<std::vector<float>> got(4, std::vector<float>(expected.size()));
  std::vector<std::thread> threads;
  for (std::size_t w = 0; w < got.size(); ++w) {
    threads.emplace_back([&, w] {
      for (std::size_t k = 0; k < times.size(); ++k) {
        const std::size_t f = w % 2 == 0 ? k : times.size() - 1 - k;
        sampler.sample(times[f], std::span<float>(got[w]).subspan(f * n, n));
      }
    });
  }
  for (std::thread& t : threads) t.join();
  for (std::size_t w = 0; w < got.size(); ++w) {
    for (std::size_t k = 0; k < expected.size(); ++k) {
      ASSERT_EQ(std::bit_cast<std::uint32_t>(got[w][k]), std::bit_cast<std::uint32_t>(expected[k]))
          << "thread " << w << " value " << k;
    }
  }
}

TEST(SamplerSeek, SpanMisuseIsReportedBeforeAnythingIsWritten) {
  const std::vector<Channel> channels = every_kind();
  const Sampler sampler = SamplerBuilder::build(channels);
  std::vector<float> out(channels.size() + 1, 7.0f);
  try {
    sampler.sample(0.5, std::span<float>(out));
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()), "Sampler::sample: out has " + std::to_string(out.size()) +
                                         " floats, the sampler has " +
                                         std::to_string(channels.size()) + " channels");
  }
  EXPECT_TRUE(std::all_of(out.begin(), out.end(), [](float v) { return v == 7.0f; }));
  // The empty sampler seeks nothing.
  const Sampler empty;
  EXPECT_NO_THROW(empty.sample(1.0, std::span<float>()));
}

TEST(SamplerSeek, ABakedBlobSeeksLikeTheCompiledSampler) {
  // The index is rebuilt at load from the intervals the blob stores: the same entries, the same
  // seek.
  const std::vector<Channel> channels = every_kind();
  const Sampler sampler = SamplerBuilder::build(channels);
  const Sampler loaded = Sampler::load(sampler.save());
  const detail::SamplerData& a = detail::SamplerAccess::data(sampler);
  const detail::SamplerData& b = detail::SamplerAccess::data(loaded);
  EXPECT_EQ(a.seek_index, b.seek_index);
  EXPECT_EQ(a.seek_rank, b.seek_rank);
  EXPECT_EQ(sampler.memory_bytes(), loaded.memory_bytes());
  std::vector<float> x(channels.size()), y(channels.size());
  for (double t = -12.0; t < 30.0; t += 0.0371) {
    sampler.sample(t, x);
    loaded.sample(t, y);
    for (std::size_t i = 0; i < x.size(); ++i) {
      ASSERT_EQ(std::bit_cast<std::uint32_t>(x[i]), std::bit_cast<std::uint32_t>(y[i]))
          << "channel " << i << " at " << t;
    }
  }
}

}  // namespace
}  // namespace animcurve
