// The runtime Sampler against the double-precision reference Channel::value: every curve type,
// open and wrapped, every pre/post extrapolation pair, in forward, backward, random and wrapping
// playback and at |t| up to 1e4; the cursor after jumps; subsets, frame batches, threads.
//
// The bound is the sampler's contract: |sample − θ(t)| ≤ 1e-5 · (1 + range), range being the
// spread of the channel's reference values over the times of the test (the keys' range for
// bounded extrapolation; linear and cycle-offset extrapolation grow with |t|, and so does the
// float they must fit in).
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <span>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include <animcurve/channels/channel.hpp>
#include <animcurve/channels/sampler.hpp>
#include <animcurve/runtime/parallel.hpp>

#include "channel_builders.hpp"

namespace animcurve {
namespace {

constexpr const auto& kCurves = kCurveTypes;
constexpr const auto& kModes = kExtrapolations;
constexpr double kLength = 4.0;  // the scene length L: the period of wrapped channels

// `n` points with jittered spacing over [t0, t0 + 0.85 L]; bezier handles wander in θ
// and in t (some regressive: the build repairs them).
ChannelSpec random_spec(CurveType curve, int n, std::mt19937& rng, double t0 = 0.3) {
  std::uniform_real_distribution<double> jitter(0.4, 1.6), value(-2.0, 3.0);
  ChannelSpec s;
  s.name = std::string(to_string(curve));
  s.curve = curve;
  s.period = kLength;
  std::vector<double> gaps(std::max(n - 1, 0));
  double total = 0.0;
  for (double& g : gaps) total += g = jitter(rng);
  const double step = 0.85 * kLength / std::max(n - 1, 1);
  double t = t0;
  for (int i = 0; i < n; ++i) {
    s.points.push_back({t, value(rng)});
    if (i + 1 < n) t += 0.85 * kLength * gaps[i] / total;
  }
  if (curve == CurveType::bezier) {
    // Handles (points not at multiples of three) get wilder times and values.
    // Only handles of full groups move (backward ones included: the build repairs them).
    std::uniform_real_distribution<double> wide(-0.8, 0.8);
    for (int i = 1; i < 3 * ((n - 1) / 3); ++i) {
      if (i % 3 != 0) s.points[i].x += wide(rng) * step;
    }
  }
  return s;
}

using test_support::build;

// Every curve type, wrapped and open with all 25 pre/post pairs.
std::vector<Channel> every_kind_of_channel(int points, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<Channel> out;
  for (CurveType c : kCurves) {
    ChannelSpec w = random_spec(c, points, rng);
    w.wrap = true;
    w.name += " wrapped";
    out.push_back(build(w));
    for (Extrapolation pre : kModes) {
      for (Extrapolation post : kModes) {
        ChannelSpec s = random_spec(c, points, rng);
        s.pre = pre;
        s.post = post;
        s.name += " " + std::string(to_string(pre)) + "/" + std::string(to_string(post));
        out.push_back(build(s));
      }
    }
  }
  return out;
}

// Plays `times` through one cursor and checks every channel at every time against the bound.
void expect_within_bound(const std::vector<Channel>& channels, const std::vector<double>& times,
                         const char* what) {
  const Sampler sampler = SamplerBuilder::build(channels);
  ASSERT_EQ(sampler.channel_count(), channels.size());
  const std::size_t n = channels.size();
  std::vector<double> ref(times.size() * n);
  std::vector<double> lo(n, INFINITY), hi(n, -INFINITY);
  for (std::size_t f = 0; f < times.size(); ++f) {
    for (std::size_t c = 0; c < n; ++c) {
      const double v = channels[c].value(times[f]);
      ref[f * n + c] = v;
      lo[c] = std::min(lo[c], v);
      hi[c] = std::max(hi[c], v);
    }
  }
  for (std::size_t c = 0; c < n; ++c) {
    for (const glm::dvec2& k : channels[c].keys()) {
      lo[c] = std::min(lo[c], k.y);
      hi[c] = std::max(hi[c], k.y);
    }
  }
  SamplerCursor cursor = sampler.make_cursor();
  std::vector<float> out(n);
  int failures = 0;
  for (std::size_t f = 0; f < times.size(); ++f) {
    sampler.sample(times[f], cursor, out);
    for (std::size_t c = 0; c < n; ++c) {
      const double bound = 1e-5 * (1.0 + (hi[c] - lo[c]));
      const double err = std::abs(static_cast<double>(out[c]) - ref[f * n + c]);
      if (!(err <= bound) && ++failures <= 10) {
        ADD_FAILURE() << what << ": " << channels[c].name() << " at t = " << times[f]
                      << ": sampled " << out[c] << ", reference " << ref[f * n + c] << ", error "
                      << err << " > " << bound;
      }
    }
  }
  EXPECT_EQ(failures, 0) << what;
}

std::vector<double> forward_times(double from, double to, double dt) {
  std::vector<double> t;
  for (double x = from; x <= to; x += dt) t.push_back(x);
  return t;
}

// Samples every channel at t in one full sample (the output NaN-poisoned first) and expects each
// value bit-equal to the channel sampled alone — through `one`, or a fresh cursor per channel
// where `one` is null — and within the bound of Channel::value.
void expect_each_as_alone(const Sampler& sampler, const std::vector<Channel>& channels, double t,
                          SamplerCursor& full, SamplerCursor* one) {
  std::vector<float> got(channels.size(), std::numeric_limits<float>::quiet_NaN());
  sampler.sample(t, full, got);
  for (std::uint32_t c = 0; c < channels.size(); ++c) {
    float alone = 0.0f;
    SamplerCursor fresh = one ? SamplerCursor() : sampler.make_cursor();
    sampler.sample(t, one ? *one : fresh, std::span<const std::uint32_t>(&c, 1),
                   std::span<float>(&alone, 1));
    ASSERT_EQ(std::bit_cast<std::uint32_t>(got[c]), std::bit_cast<std::uint32_t>(alone))
        << channels[c].name() << " at t = " << t << ": " << got[c] << " against " << alone;
    ASSERT_LE(
        std::abs(got[c] - channels[c].value(t)),
        SamplerBuilder::accuracy_bound(channels[c], sampler.tolerance()).at(channels[c].value(t)))
        << channels[c].name() << " at t = " << t;
  }
}

TEST(SamplerAccuracy, ForwardPlaybackEveryCurveOpenAndWrapped) {
  // From 2 lengths before to 3 after: every extrapolation mode on both sides, ~60 fps.
  expect_within_bound(every_kind_of_channel(11, 1),
                      forward_times(-2 * kLength, 3 * kLength, 1 / 60.0), "forward");
}

TEST(SamplerAccuracy, BackwardPlayback) {
  std::vector<double> t = forward_times(-2 * kLength, 3 * kLength, 1 / 47.0);
  std::reverse(t.begin(), t.end());
  expect_within_bound(every_kind_of_channel(9, 2), t, "backward");
}

TEST(SamplerAccuracy, RandomTimes) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> when(-3 * kLength, 4 * kLength);
  std::vector<double> t(3000);
  for (double& x : t) x = when(rng);
  expect_within_bound(every_kind_of_channel(16, 4), t, "random");
}

TEST(SamplerAccuracy, JumpsAmongOneKeyAndLongChannels) {
  // Random times refill most channels of a block at once (the batched search): one-key channels
  // (a single piece, or two with sloped ends) between channels of 2 to 60 keys, every curve type.
  // Each value must be the one the channel gives sampled alone, and within the bound.
  std::mt19937 rng(43);
  std::vector<Channel> channels;
  for (int j = 0; j < 210; ++j) {
    const CurveType curve = kCurves[static_cast<std::size_t>(j) % std::size(kCurves)];
    const int keys = j % 3 == 0 ? 1 : 2 + (j * 7) % 59;
    ChannelSpec s = random_spec(curve, keys, rng);
    s.wrap = keys > 1 && j % 4 == 1;
    s.pre = kModes[static_cast<std::size_t>(j / 7) % std::size(kModes)];
    s.post = kModes[static_cast<std::size_t>(j / 3) % std::size(kModes)];
    if (keys == 1 && j % 2 == 0) {
      // A key-form key whose tangents slope its linear ends: two pieces.
      Key k;
      k.t = s.points[0].x;
      k.v = s.points[0].y;
      k.in.rule = k.out.rule = TangentRule::given;
      k.in.slope = 0.5;
      k.out.slope = -2.0;
      s.points.clear();
      s.keys = {k};
      s.pre = s.post = Extrapolation::linear;
    }
    s.name += " " + std::to_string(j);
    channels.push_back(build(s));
  }
  const Sampler sampler = SamplerBuilder::build(channels);
  SamplerCursor full = sampler.make_cursor();
  std::uniform_real_distribution<double> when(-2 * kLength, 3 * kLength);
  for (int f = 0; f < 400 && !HasFatalFailure(); ++f) {
    expect_each_as_alone(sampler, channels, when(rng), full, nullptr);
  }
}

TEST(SamplerAccuracy, WrappingPlaybackLoopsThreeTimes) {
  // A game loop: t runs over [0, L) and jumps back to 0, three times, with a frame rate that
  // does not divide L so each loop samples different times.
  std::vector<double> t;
  for (int loop = 0; loop < 3; ++loop) {
    for (double x = loop * 0.0041; x < kLength; x += 1 / 59.0) t.push_back(x);
  }
  expect_within_bound(every_kind_of_channel(12, 5), t, "wrapping");
}

TEST(SamplerAccuracy, FarTimesUpTo1e4) {
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> when(-1e4, 1e4);
  std::vector<double> t(1500);
  for (double& x : t) x = when(rng);
  // Forward playback far away too: a minute at 60 fps around t = 9999.
  for (double x = 9970.0; x < 10000.0; x += 1 / 60.0) t.push_back(x);
  for (double x = -1e4; x < -9990.0; x += 1 / 60.0) t.push_back(x);
  expect_within_bound(every_kind_of_channel(10, 7), t, "far");
}

TEST(SamplerAccuracy, AtKeysAndJoints) {
  // Key times exactly (right limits at joints, the last key's own value for step), the same
  // times shifted by whole periods for the wrapped and repeating channels.
  const std::vector<Channel> channels = every_kind_of_channel(8, 8);
  std::vector<double> t;
  for (const Channel& ch : channels) {
    for (const Segment& s : ch.segments()) {
      for (double k : {-2.0, 0.0, 1.0, 3.0}) {
        t.push_back(s.t0() + k * kLength);
        t.push_back(s.t0() + k * (ch.end() - ch.start()));
      }
    }
    t.push_back(ch.end());
  }
  expect_within_bound(channels, t, "keys");
}

// Hard cases, each with why it is hard for a sampler made of cubics in t.
std::vector<Channel> museum() {
  std::vector<Channel> out;
  auto add = [&](ChannelSpec s) { out.push_back(build(s)); };
  ChannelSpec s;
  s.curve = CurveType::bezier;
  // A vertical tangent at the start: θ grows like √(t − t0), which no polynomial in t follows;
  // the pieces must shrink geometrically towards the key.
  s.name = "vertical start";
  s.points = {{0, 0}, {0, 1}, {0.6, 1}, {1, 1}};
  add(s);
  // The same in the middle of a wrapped channel, at both ends of a segment.
  s.name = "vertical both ends wrapped";
  s.points = {{0.5, 0}, {0.5, 2}, {1.5, -1}, {1.5, 1}, {2, 0}};
  s.wrap = true;
  s.period = 3;
  add(s);
  s.wrap = false;
  // Regressive S, repaired by keep-ratio onto the boundary (less 1e-5): t′(u) nearly touches 0
  // inside the segment, a near-cube-root kink.
  s.name = "regressive S";
  s.points = {{0, 0}, {1.5, 1}, {-0.5, -1}, {1, 0}};
  add(s);
  // Bold S: L1 > 1 but inside the monotonic region, so left alone; steep in the middle.
  s.name = "bold S";
  s.points = {{0, 0}, {1.1, 0}, {0.2, 1}, {1, 1}};
  add(s);
  // Keys 1e-9 apart: a piece far below float's resolution of the absolute time.
  s.name = "keys 1e-9 apart";
  s.curve = CurveType::linear;
  s.points = {{0, 0}, {1e-9, 1}, {1, 2}};
  add(s);
  // Times near 1e6: a float time would be 0.06 s off; local time must be taken in double.
  s.name = "times near 1e6";
  s.curve = CurveType::catmull_rom;
  s.points = {{1e6, 0}, {1e6 + 0.3, 1}, {1e6 + 0.5, -1}, {1e6 + 1.2, 0.5}};
  add(s);
  // Values near 1e30: coefficients near float's top; the bound scales with the range.
  s.name = "values near 1e30";
  s.curve = CurveType::c2_interpolating;
  s.points = {{0, 1e30}, {1, 3e30}, {2, -2e30}, {3, 1e30}};
  add(s);
  // One and two points of every type: a constant, and the shortest curve.
  for (CurveType c : kCurves) {
    ChannelSpec one;
    one.period = kLength;
    one.name = std::string(to_string(c)) + " one point";
    one.curve = c;
    one.points = {{0.5, 7.0}};
    add(one);
    one.wrap = true;
    one.name += " wrapped";
    add(one);
    ChannelSpec two;
    two.period = kLength;
    two.name = std::string(to_string(c)) + " two points";
    two.curve = c;
    two.points = {{0.5, 1.0}, {2.5, -3.0}};
    two.pre = Extrapolation::linear;
    two.post = Extrapolation::oscillate;
    add(two);
    two.wrap = true;
    two.name += " wrapped";
    add(two);
  }
  return out;
}

TEST(SamplerAccuracy, MuseumOfHardCases) {
  std::vector<double> t = forward_times(-4, 8, 1 / 240.0);
  for (double x = 1e6 - 1; x < 1e6 + 3; x += 1 / 240.0) t.push_back(x);
  // Dense near the vertical tangents and the 1e-9 keys.
  for (int k = 0; k < 200; ++k) {
    t.push_back(std::ldexp(1.0, -k / 4));
    t.push_back(0.5 + std::ldexp(1.0, -k / 4));
    t.push_back(1.5 - std::ldexp(1.0, -k / 4));
    t.push_back(1e-9 * k / 100.0);
  }
  expect_within_bound(museum(), t, "museum");
}

TEST(SamplerCompile, StraightStepAndHermiteSegmentsNeedOnePieceEach) {
  // Only parametric segments are subdivided: an open channel of n points of these types has
  // n − 1 pieces plus the two extrapolation pieces.
  std::mt19937 rng(9);
  for (CurveType c : {CurveType::linear, CurveType::step, CurveType::hermite}) {
    const Channel ch = build(random_spec(c, 20, rng));
    const Sampler sampler = SamplerBuilder::build(std::span<const Channel>(&ch, 1));
    EXPECT_EQ(sampler.segment_count(), ch.segments().size() + 2) << to_string(c);
    EXPECT_LE(sampler.fit_error(), SamplerBuilder::kFitTolerance) << to_string(c);
  }
}

TEST(SamplerCursor, NeverStaleAfterJumpsBackwardAndLoops) {
  // One cursor through an adversarial order; every answer equal to a fresh cursor's.
  const std::vector<Channel> channels = every_kind_of_channel(14, 10);
  const Sampler sampler = SamplerBuilder::build(channels);
  SamplerCursor cursor = sampler.make_cursor();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> jump(-3 * kLength, 4 * kLength);
  std::vector<float> a(channels.size()), b(channels.size());
  double t = 0.0;
  for (int i = 0; i < 2000; ++i) {
    switch (i % 5) {
      case 0: t = jump(rng); break;              // random jump
      case 1: t += 1 / 60.0; break;              // a frame forward
      case 2: t -= 0.37; break;                  // backward
      case 3: t = std::fmod(t, kLength); break;  // loop wrap
      default: t += 2.9; break;                  // skipping several pieces
    }
    sampler.sample(t, cursor, a);
    SamplerCursor fresh = sampler.make_cursor();
    sampler.sample(t, fresh, b);
    ASSERT_EQ(a, b) << "at t = " << t;
  }
}

TEST(SamplerCursor, SteadyPlaybackOfManyChannelsEqualsAFreshCursor) {
  // Steady playback fixes up the channels that leave their piece per group of blocks; enough
  // channels for several groups and a last block that is not full (8 × 182 = 1456 = 22 blocks and
  // 48 channels), played at 60 fps across the keys and the repetitions on both sides: every frame
  // the same bits as a fresh cursor's, and every channel within its bound of Channel::value.
  std::vector<Channel> channels;
  for (std::uint32_t seed = 0; seed < 8; ++seed) {
    std::vector<Channel> more = every_kind_of_channel(9, 300 + seed);
    channels.insert(channels.end(), more.begin(), more.end());
  }
  const std::size_t n = channels.size();
  ASSERT_EQ(n % 64, 48u);
  const Sampler sampler = SamplerBuilder::build(channels);
  SamplerCursor playing = sampler.make_cursor();
  std::vector<float> a(n), b(n);
  int frames = 0;
  for (int f = 0; f < 60 * 3 * static_cast<int>(kLength); ++f) {
    const double t = -kLength + f / 60.0;
    sampler.sample(t, playing, a);
    if (f % 5 != 0) continue;
    SamplerCursor fresh = sampler.make_cursor();
    sampler.sample(t, fresh, b);
    for (std::size_t c = 0; c < n; ++c) {
      ASSERT_EQ(std::bit_cast<std::uint32_t>(a[c]), std::bit_cast<std::uint32_t>(b[c]))
          << channels[c].name() << " (channel " << c << ") at t = " << t;
      if (f % 25 != 0) continue;
      const double exact = channels[c].value(t);
      ASSERT_LE(std::abs(a[c] - exact),
                SamplerBuilder::accuracy_bound(channels[c], sampler.tolerance()).at(exact))
          << channels[c].name() << " (channel " << c << ") at t = " << t;
    }
    ++frames;
  }
  EXPECT_GT(frames, 100);
}

TEST(SamplerCursor, PlayingThroughRepetitionsEqualsAFreshCursorAtTheirEdges) {
  // A cursor playing a channel's repetitions holds each piece on its window of t; a sample there
  // must be the one a fresh cursor gives (which maps t itself), at every repetition's start and
  // end, every key of it and one ulp either side, reached by playback at 60 fps forward and
  // backward. Every curve type with every pre/post pair, and wrapped (steps and dual-valued keys
  // jump at the keys; wrapped ones map their own time outside the keyed range), in repetitions
  // near and far.
  const std::vector<Channel> channels = every_kind_of_channel(8, 17);
  const Sampler sampler = SamplerBuilder::build(channels);
  const std::size_t n = channels.size();
  std::vector<double> edges;
  for (const Channel& c : channels) {
    const double period = c.wraps() ? c.period() : c.end() - c.start();
    for (const int k : {-2, -1, 1, 2, 41}) {
      for (const glm::dvec2& key : c.keys()) edges.push_back(key.x + k * period);
    }
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  ASSERT_GT(edges.size(), 500u);
  SamplerCursor playing = sampler.make_cursor();
  std::vector<float> a(n), b(n);
  int compared = 0;
  for (std::size_t e = 0; e < 2 * edges.size(); e += 3) {
    // Every third edge forward, then every third backward (the others).
    const bool forward = e < edges.size();
    const double edge = forward ? edges[e] : edges[2 * edges.size() - 1 - e];
    const double down = std::nextafter(edge, -INFINITY), up = std::nextafter(edge, INFINITY);
    const double dir = forward ? 1.0 : -1.0;
    for (const double t : {edge - dir * 3 / 60.0, edge - dir * 2 / 60.0, edge - dir / 60.0,
                           forward ? down : up, edge, forward ? up : down, edge + dir / 60.0}) {
      sampler.sample(t, playing, a);
      SamplerCursor fresh = sampler.make_cursor();
      sampler.sample(t, fresh, b);
      for (std::size_t c = 0; c < n; ++c) {
        ASSERT_EQ(std::bit_cast<std::uint32_t>(a[c]), std::bit_cast<std::uint32_t>(b[c]))
            << channels[c].name() << " at t = " << t << " (edge " << edge << "): playing " << a[c]
            << ", fresh " << b[c];
        const double exact = channels[c].value(t);
        ASSERT_LE(std::abs(a[c] - exact),
                  SamplerBuilder::accuracy_bound(channels[c], sampler.tolerance()).at(exact))
            << channels[c].name() << " at t = " << t;
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 100000);
}

TEST(SamplerCursor, DefaultAndForeignCursorsAreRebuiltOrIgnored) {
  const std::vector<Channel> channels = every_kind_of_channel(6, 12);
  const std::vector<Channel> others = every_kind_of_channel(30, 13);  // same count, more pieces
  const Sampler sampler = SamplerBuilder::build(channels);
  const Sampler other = SamplerBuilder::build(others);
  std::vector<float> expect(channels.size()), got(channels.size());
  SamplerCursor mine = sampler.make_cursor();
  sampler.sample(1.7, mine, expect);
  SamplerCursor empty;
  sampler.sample(1.7, empty, got);
  EXPECT_EQ(got, expect);
  SamplerCursor foreign = other.make_cursor();
  std::vector<float> scratch(others.size());
  other.sample(3.9, foreign, scratch);  // pieces far beyond this sampler's channels
  sampler.sample(1.7, foreign, got);
  EXPECT_EQ(got, expect);
  // A moved-from cursor is rebuilt too (its arrays went with the move), and the one moved into
  // plays on.
  SamplerCursor moved = std::move(mine);
  std::fill(got.begin(), got.end(), 0.0f);
  sampler.sample(1.7, mine, got);  // NOLINT(bugprone-use-after-move): the point of the test
  EXPECT_EQ(got, expect);
  std::fill(got.begin(), got.end(), 0.0f);
  sampler.sample(1.7, moved, got);
  EXPECT_EQ(got, expect);
  mine = std::move(moved);
  std::fill(got.begin(), got.end(), 0.0f);
  sampler.sample(1.7, moved, got);  // NOLINT(bugprone-use-after-move)
  EXPECT_EQ(got, expect);
}

TEST(SamplerApi, RunsOfChannelsSharingATimeMapGiveWhatEachGivesAlone) {
  // 150 wrapped channels, then 90 open ones with held ends, 70 cycling ones, 40 wrapped again:
  // runs longer than a block of the hot loop, each in the caller's order within its time map, and
  // blocks that straddle two runs. Every sample must be the channel's own, as a subset of one gives
  // it, wherever the full sample writes it from.
  std::mt19937 rng(41);
  std::vector<Channel> channels;
  auto add = [&](int count, bool wrap, Extrapolation ends) {
    for (int j = 0; j < count; ++j) {
      ChannelSpec s =
          random_spec(kCurves[static_cast<std::size_t>(j) % std::size(kCurves)], 8, rng);
      s.wrap = wrap;
      s.pre = s.post = ends;
      s.name += " " + std::to_string(channels.size());
      channels.push_back(build(s));
    }
  };
  add(150, true, Extrapolation::hold);
  add(90, false, Extrapolation::hold);
  add(70, false, Extrapolation::cycle);
  add(40, true, Extrapolation::hold);
  const Sampler sampler = SamplerBuilder::build(channels);
  SamplerCursor full = sampler.make_cursor(), one = sampler.make_cursor();
  for (double t : forward_times(-kLength, 2 * kLength, 1 / 30.0)) {
    expect_each_as_alone(sampler, channels, t, full, &one);
    if (HasFatalFailure()) return;
  }
}

TEST(SamplerApi, ManyPeriodsMixedInEveryBlockGiveWhatEachGivesAlone) {
  // 300 wrapped channels of 300 periods (more than the sampler shares t mod period for: the last
  // ones map their own time), every third channel among them open — cycling on one side or held —
  // so that every block of the hot loop mixes shared periods, own maps and plain t; sampled in
  // playback and at times so far out that each wrapped channel maps t itself.
  std::mt19937 rng(43);
  std::vector<Channel> channels;
  for (int j = 0; j < 450; ++j) {
    ChannelSpec s = random_spec(kCurves[static_cast<std::size_t>(j) % std::size(kCurves)], 6, rng);
    if (j % 3 == 2) {
      s.pre = j % 2 == 0 ? Extrapolation::oscillate : Extrapolation::hold;
      s.post = j % 2 == 0 ? Extrapolation::linear : Extrapolation::cycle_offset;
    } else {
      s.wrap = true;
      s.period = kLength * (1.0 + j / 1000.0);
    }
    s.name += " " + std::to_string(j);
    channels.push_back(build(s));
  }
  const Sampler sampler = SamplerBuilder::build(channels);
  SamplerCursor full = sampler.make_cursor(), one = sampler.make_cursor();
  std::vector<double> times = forward_times(-kLength, 2 * kLength, 1 / 24.0);
  for (double far : {4e9, -4e9, 1e12, -3.3e13, 5e15}) times.push_back(far);
  for (double t : times) {
    expect_each_as_alone(sampler, channels, t, full, &one);
    if (HasFatalFailure()) return;
  }
}

TEST(SamplerApi, SubsetEqualsTheChosenChannelsOfAFullSample) {
  const std::vector<Channel> channels = every_kind_of_channel(10, 14);
  const Sampler sampler = SamplerBuilder::build(channels);
  std::mt19937 rng(15);
  std::uniform_int_distribution<std::uint32_t> pick(
      0, static_cast<std::uint32_t>(channels.size() - 1));
  std::vector<std::uint32_t> subset(40);
  for (auto& s : subset) s = pick(rng);
  subset[1] = subset[0];  // a repeat is allowed
  SamplerCursor full_cursor = sampler.make_cursor(), subset_cursor = sampler.make_cursor();
  std::vector<float> full(channels.size()), part(subset.size());
  for (double t = -5; t < 12; t += 0.093) {
    sampler.sample(t, full_cursor, full);
    sampler.sample(t, subset_cursor, subset, part);
    for (std::size_t k = 0; k < subset.size(); ++k) {
      ASSERT_EQ(part[k], full[subset[k]]) << "channel " << subset[k] << " at t = " << t;
    }
  }
}

TEST(SamplerApi, FramesEqualPerTimeSampling) {
  const std::vector<Channel> channels = every_kind_of_channel(10, 16);
  const Sampler sampler = SamplerBuilder::build(channels);
  std::vector<double> times = forward_times(-1, 9, 1 / 30.0);
  times.push_back(-7.5);  // and a jump
  times.push_back(2.25);
  const std::size_t n = channels.size();
  std::vector<float> frames(times.size() * n), one(n);
  SamplerCursor a = sampler.make_cursor(), b = sampler.make_cursor();
  sampler.sample_frames(times, a, frames);
  for (std::size_t f = 0; f < times.size(); ++f) {
    sampler.sample(times[f], b, one);
    for (std::size_t c = 0; c < n; ++c) ASSERT_EQ(frames[f * n + c], one[c]);
  }
}

TEST(SamplerApi, ParallelEqualsSerial) {
  // Enough channels that TBB really splits them (the grain is a few thousand).
  std::vector<Channel> channels;
  for (std::uint32_t seed = 0; channels.size() < 12000; ++seed) {
    std::vector<Channel> more = every_kind_of_channel(8, 100 + seed);
    channels.insert(channels.end(), more.begin(), more.end());
  }
  const Sampler sampler = SamplerBuilder::build(channels);
  SamplerCursor a = sampler.make_cursor(), b = sampler.make_cursor();
  std::vector<float> serial(channels.size()), parallel(channels.size());
  for (double t = -3; t < 9; t += 0.71) {
    sampler.sample(t, a, serial);
    sample_parallel(sampler, t, b, parallel);
    ASSERT_EQ(serial, parallel) << "at t = " << t;
  }
}

// A span of the wrong size is a precondition failure: std::invalid_argument naming the sizes,
// thrown before anything is written.
TEST(SamplerApi, WrongSizesThrowAndWriteNothing) {
  const std::vector<Channel> channels = every_kind_of_channel(5, 17);
  const Sampler sampler = SamplerBuilder::build(channels);
  SamplerCursor cursor = sampler.make_cursor();
  auto expect_refused = [](auto call, std::span<const float> out, const std::string& message) {
    const std::vector<float> before(out.begin(), out.end());
    try {
      call();
      ADD_FAILURE() << "no exception; expected: " << message;
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()), message);
    }
    EXPECT_TRUE(std::equal(before.begin(), before.end(), out.begin())) << message;
  };
  const std::string n = std::to_string(channels.size());
  std::vector<float> short_out(3, 1.0f), long_out(channels.size() + 1, 2.0f);
  expect_refused([&] { sampler.sample(1.0, cursor, short_out); }, short_out,
                 "Sampler::sample: out has 3 floats, the sampler has " + n + " channels");
  expect_refused([&] { sampler.sample(1.0, cursor, long_out); }, long_out,
                 "Sampler::sample: out has " + std::to_string(long_out.size()) +
                     " floats, the sampler has " + n + " channels");
  expect_refused([&] { sample_parallel(sampler, 1.0, cursor, short_out); }, short_out,
                 "sample_parallel: out has 3 floats, the sampler has " + n + " channels");
  // Subsets: an index beyond the channels, out longer or shorter than the subset.
  const std::vector<std::uint32_t> bad_index = {0, 99999, 1};
  std::vector<float> part(3, 1.0f);
  expect_refused([&] { sampler.sample(1.0, cursor, bad_index, part); }, part,
                 "Sampler::sample: subset[1] is 99999, the sampler has " + n + " channels");
  const std::vector<std::uint32_t> subset = {0, 1};
  std::vector<float> longer(3, 1.0f), shorter(1, 1.0f);
  expect_refused([&] { sampler.sample(1.0, cursor, subset, longer); }, longer,
                 "Sampler::sample: out has 3 floats, the subset 2 indices");
  expect_refused([&] { sampler.sample(1.0, cursor, subset, shorter); }, shorter,
                 "Sampler::sample: out has 1 float, the subset 2 indices");
  std::vector<double> times = {0.0, 1.0};
  std::vector<float> frames(channels.size(), 1.0f);  // one row short
  expect_refused([&] { sampler.sample_frames(times, cursor, frames); }, frames,
                 "Sampler::sample_frames: out has " + n + " floats, 2 times × " + n +
                     " channels need " + std::to_string(2 * channels.size()));
  // The cursor still works after the refusals, and right sizes still sample.
  std::vector<float> out(channels.size());
  sampler.sample(1.0, cursor, out);
  for (std::size_t c = 0; c < channels.size(); ++c) {
    EXPECT_LE(std::abs(out[c] - channels[c].value(1.0)),
              SamplerBuilder::accuracy_bound(channels[c]).at(channels[c].value(1.0)));
  }
  std::vector<float> pair(2);
  sampler.sample(1.0, cursor, subset, pair);
  EXPECT_EQ(pair[0], out[0]);
  EXPECT_EQ(pair[1], out[1]);
  // An empty sampler samples nothing.
  const Sampler none;
  SamplerCursor c = none.make_cursor();
  std::vector<float> nothing;
  none.sample(0.0, c, nothing);
  EXPECT_EQ(none.channel_count(), 0u);
}

TEST(SamplerApi, FiniteTimesGiveFiniteValues) {
  // Far beyond float's range of local time: hold must stay the held value (never 0 · ∞).
  std::vector<Channel> channels = museum();
  const Sampler sampler = SamplerBuilder::build(channels);
  SamplerCursor cursor = sampler.make_cursor();
  std::vector<float> out(channels.size());
  for (double t : {-1e300, -1e40, 1e40, 1e300}) {
    sampler.sample(t, cursor, out);
    for (std::size_t c = 0; c < channels.size(); ++c) {
      const double ref = channels[c].value(t);
      if (std::abs(ref) < 1e38) {
        EXPECT_TRUE(std::isfinite(out[c])) << channels[c].name() << " at " << t;
      }
      EXPECT_FALSE(std::isnan(out[c])) << channels[c].name() << " at " << t;
    }
  }
}

// Concurrency (docs/robustness.md): one shared Sampler, eight threads, each with its own cursor and
// playback pattern, give exactly the single-threaded results. Run alone under ThreadSanitizer with
// --gtest_filter='SamplerThreads.*'.
TEST(SamplerThreads, EightThreadsShareOneSamplerExactly) {
  const std::vector<Channel> channels = every_kind_of_channel(12, 18);
  const Sampler sampler = SamplerBuilder::build(channels);
  const std::size_t n = channels.size();
  constexpr int kThreads = 8, kFrames = 400;
  auto pattern = [](int thread, int frame) {
    switch (thread % 4) {
      case 0: return frame / 60.0;                                                   // forward
      case 1: return 3 * kLength - frame / 50.0;                                     // backward
      case 2: return std::fmod(frame * 0.7316 + thread, 7 * kLength) - 2 * kLength;  // jumps
      default: return std::fmod(frame / 30.0, kLength);                              // looping
    }
  };
  auto play = [&](int thread, std::vector<float>& result) {
    SamplerCursor cursor = sampler.make_cursor();
    std::vector<float> row(n);
    result.resize(n * kFrames);
    for (int f = 0; f < kFrames; ++f) {
      const double t = pattern(thread, f) + 0.013 * thread;
      if (thread >= 4 && f % 7 == 0)
        sample_parallel(sampler, t, cursor, row);
      else
        sampler.sample(t, cursor, row);
      std::copy(row.begin(), row.end(), result.begin() + static_cast<std::ptrdiff_t>(f * n));
    }
  };
  std::vector<std::vector<float>> expected(kThreads), got(kThreads);
  for (int k = 0; k < kThreads; ++k) play(k, expected[k]);
  std::vector<std::thread> threads;
  for (int k = 0; k < kThreads; ++k) threads.emplace_back(play, k, std::ref(got[k]));
  for (std::thread& t : threads) t.join();
  for (int k = 0; k < kThreads; ++k) EXPECT_EQ(got[k], expected[k]) << "thread " << k;
}

}  // namespace
}  // namespace animcurve
