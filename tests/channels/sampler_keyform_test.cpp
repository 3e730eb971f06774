// The runtime Sampler on key-form channels: every interpolation (held, held-next, linear,
// bezier, hermite, each easing on each side), dual-valued keys, a single key with tangents,
// open with every extrapolation pair and wrapped, against the reference Channel::value at dense
// times, at the keys, and one time step before and after every key and jump.
//
// The bound is the sampler's contract, |sample − θ(t)| ≤ 1e-5 · (1 + range) (range: the spread
// of the reference values over the test's times and of the keys' values). Where a piece starts
// at a key of an exactly represented kind (held, held-next, linear, hermite, easing) the sample
// at the key is θ(t_key) rounded to float.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <animcurve/channels/channel.hpp>
#include <animcurve/channels/sampler.hpp>

#include "channel_builders.hpp"

namespace animcurve {
namespace {

constexpr double kLength = 4.0;  // the period of wrapped channels
constexpr double kInf = std::numeric_limits<double>::infinity();

constexpr Interp kEasings[] = {Interp::sine,   Interp::quad,   Interp::cubic, Interp::quart,
                               Interp::quint,  Interp::expo,   Interp::circ,  Interp::back,
                               Interp::bounce, Interp::elastic};
constexpr Ease kEases[] = {Ease::automatic, Ease::in, Ease::out, Ease::in_out};

Key key(double t, double v, Interp interp = Interp::bezier) {
  Key k;
  k.t = t;
  k.v = v;
  k.interp = interp;
  return k;
}

using test_support::build;

// Keys at jittered times over [t0, t0 + 0.85 L], values in [−2, 3], every key with `interp`.
std::vector<Key> random_keys(Interp interp, int n, std::mt19937& rng, double t0 = 0.3) {
  std::uniform_real_distribution<double> gap(0.4, 1.6), value(-2.0, 3.0);
  std::vector<double> gaps(static_cast<std::size_t>(n - 1));
  double total = 0.0;
  for (double& g : gaps) total += g = gap(rng);
  std::vector<Key> keys;
  double t = t0;
  for (int i = 0; i < n; ++i) {
    keys.push_back(key(t, value(rng), interp));
    if (i + 1 < n) t += 0.85 * kLength * gaps[static_cast<std::size_t>(i)] / total;
  }
  return keys;
}

ChannelSpec spec_of(std::string name, std::vector<Key> keys) {
  ChannelSpec s;
  s.name = std::move(name);
  s.keys = std::move(keys);
  s.period = kLength;
  return s;
}

// One spec, open with the given ends and wrapped.
void add_open_and_wrapped(std::vector<Channel>& out, ChannelSpec s, Extrapolation pre,
                          Extrapolation post) {
  s.pre = pre;
  s.post = post;
  const std::string name = s.name;
  s.name = name + " " + std::string(to_string(pre)) + "/" + std::string(to_string(post));
  out.push_back(build(s));
  s.wrap = true;
  s.pre = s.post = Extrapolation::hold;
  s.name = name + " wrapped";
  out.push_back(build(s));
}

// Every interpolation, each easing on each side; a mixed channel with dual-valued keys (v_in),
// also on the first key (the seam of the wrapped copy); explicit tangents; a single key with
// tangents. The extrapolation pairs rotate through all 25 across the channels.
std::vector<Channel> key_form_channels(std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<Channel> out;
  int pair = 0;
  auto next_pair = [&](Extrapolation& pre, Extrapolation& post) {
    pre = kExtrapolations[pair % 5];
    post = kExtrapolations[(pair / 5) % 5];
    ++pair;
  };
  Extrapolation pre, post;
  for (Interp interp :
       {Interp::held, Interp::held_next, Interp::linear, Interp::bezier, Interp::hermite}) {
    for (int copy = 0; copy < 3; ++copy) {
      next_pair(pre, post);
      add_open_and_wrapped(
          out, spec_of(std::string(to_string(interp)), random_keys(interp, 6, rng)), pre, post);
    }
  }
  for (Interp interp : kEasings) {
    for (Ease ease : kEases) {
      std::vector<Key> keys = random_keys(interp, 4, rng);
      for (Key& k : keys) k.ease = ease;
      if (interp == Interp::elastic) {
        keys[0].amplitude = 0.3;  // below |change| mostly: Blender's scaled swing
        keys[1].amplitude = 6.0;  // above it: the phase-shifted swing
        keys[1].period = 0.25;
      }
      if (interp == Interp::back) keys[1].back = 3.0;
      next_pair(pre, post);
      add_open_and_wrapped(
          out, spec_of(std::string(to_string(interp)) + " " + std::string(to_string(ease)), keys),
          pre, post);
    }
  }
  // Mixed interpolations with dual-valued keys.
  const Interp mixed[] = {Interp::linear,  Interp::bezier,    Interp::held,   Interp::quad,
                          Interp::hermite, Interp::held_next, Interp::bounce, Interp::bezier};
  for (int copy = 0; copy < 5; ++copy) {
    std::vector<Key> keys = random_keys(Interp::bezier, 9, rng);
    std::uniform_real_distribution<double> value(-2.0, 3.0);
    for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
      keys[i].interp = mixed[(i + static_cast<std::size_t>(copy)) % std::size(mixed)];
      if (i % 2 == static_cast<std::size_t>(copy % 2)) keys[i].v_in = value(rng);
    }
    keys.back().v_in = value(rng);
    next_pair(pre, post);
    // v_in on the first key only when wrapped: it is the value arriving across the seam.
    const std::optional<double> first_in = keys[0].v_in;
    keys[0].v_in.reset();
    ChannelSpec s = spec_of("mixed dual-valued " + std::to_string(copy), keys);
    s.pre = pre;
    s.post = post;
    s.name += " " + std::string(to_string(pre)) + "/" + std::string(to_string(post));
    out.push_back(build(s));
    s.keys[0].v_in = first_in;
    s.wrap = true;
    s.pre = s.post = Extrapolation::hold;
    s.name = "mixed dual-valued wrapped " + std::to_string(copy);
    out.push_back(build(s));
  }
  // Explicit tangents, broken at the middle key, one of zero width.
  {
    std::vector<Key> keys = {key(0.2, 0.0), key(1.1, 2.0), key(2.3, -1.0), key(3.5, 0.5)};
    keys[0].out = {TangentRule::given, 3.0, 0.4};
    keys[1].in = {TangentRule::given, -1.0, 0.2};
    keys[1].out = {TangentRule::given, 4.0, std::nullopt};
    keys[2].in = {TangentRule::given, 0.5, 0.0};
    keys[3].in = {TangentRule::given, -2.0, 0.5};
    keys[0].in = {TangentRule::given, 1.5, 0.3};
    keys[3].out = {TangentRule::given, -0.75, 0.3};
    add_open_and_wrapped(out, spec_of("explicit tangents", keys), Extrapolation::linear,
                         Extrapolation::linear);
  }
  // A single key with tangents: a line on either side under linear extrapolation.
  {
    Key k = key(1.0, 5.0);
    k.in = {TangentRule::given, 2.0, std::nullopt};
    k.out = {TangentRule::given, -1.0, std::nullopt};
    for (Extrapolation e : kExtrapolations) {
      ChannelSpec s = spec_of("single key " + std::string(to_string(e)), {k});
      s.pre = s.post = e;
      out.push_back(build(s));
    }
    ChannelSpec s = spec_of("single key linear/hold", {k});
    s.pre = Extrapolation::linear;
    out.push_back(build(s));
    s = spec_of("single key hold/linear", {k});
    s.post = Extrapolation::linear;
    out.push_back(build(s));
  }
  return out;
}

// The times where a key-form channel is hard: its keys (and the joints of its segments), one
// double and 1e-9 s before and after each, the same shifted by whole repetitions.
std::vector<double> key_times(const std::vector<Channel>& channels) {
  std::vector<double> t;
  for (const Channel& ch : channels) {
    std::vector<double> joints;
    for (const Segment& s : ch.segments()) joints.push_back(s.t0());
    joints.push_back(ch.end());
    const double span = ch.end() - ch.start();
    for (double j : joints) {
      for (double shift : {0.0, -2.0 * kLength, kLength, 3.0 * span, -span}) {
        const double x = j + shift;
        for (double y :
             {x, std::nextafter(x, -kInf), std::nextafter(x, kInf), x - 1e-9, x + 1e-9}) {
          t.push_back(y);
        }
      }
    }
  }
  return t;
}

// Samples `times` through one cursor and checks every channel against the bound.
void expect_within_bound(const std::vector<Channel>& channels, const std::vector<double>& times,
                         const char* what) {
  const Sampler sampler = SamplerBuilder::build(channels);
  ASSERT_EQ(sampler.channel_count(), channels.size());
  EXPECT_LE(sampler.fit_error(), 1e-5) << what;
  const std::size_t n = channels.size();
  std::vector<double> ref(times.size() * n);
  std::vector<double> lo(n, kInf), hi(n, -kInf);
  for (std::size_t f = 0; f < times.size(); ++f) {
    for (std::size_t c = 0; c < n; ++c) {
      const double v = channels[c].value(times[f]);
      ref[f * n + c] = v;
      lo[c] = std::min(lo[c], v);
      hi[c] = std::max(hi[c], v);
    }
  }
  for (std::size_t c = 0; c < n; ++c) {
    for (const Segment& s : channels[c].segments()) {
      for (double v : {s.bezier.v[0].y, s.bezier.v[3].y}) {
        lo[c] = std::min(lo[c], v);
        hi[c] = std::max(hi[c], v);
      }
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

TEST(SamplerKeyForm, ForwardPlaybackEveryInterpolationOpenAndWrapped) {
  expect_within_bound(key_form_channels(1), forward_times(-2 * kLength, 3 * kLength, 1 / 240.0),
                      "forward");
}

TEST(SamplerKeyForm, BackwardAndRandomPlayback) {
  std::vector<double> t = forward_times(-2 * kLength, 3 * kLength, 1 / 47.0);
  std::reverse(t.begin(), t.end());
  expect_within_bound(key_form_channels(2), t, "backward");
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> when(-3 * kLength, 4 * kLength);
  std::vector<double> r(3000);
  for (double& x : r) x = when(rng);
  expect_within_bound(key_form_channels(4), r, "random");
}

TEST(SamplerKeyForm, AtKeysAndOneStepEitherSide) {
  const std::vector<Channel> channels = key_form_channels(5);
  expect_within_bound(channels, key_times(channels), "keys");
}

TEST(SamplerKeyForm, KeysOfExactKindsAreTheirValueRoundedToFloat) {
  // Each channel alone (subset sampling takes the same path), at the start of each segment
  // whose piece is exact there: the reference value rounded to float, bit for bit.
  const std::vector<Channel> channels = key_form_channels(6);
  const Sampler sampler = SamplerBuilder::build(channels);
  SamplerCursor cursor = sampler.make_cursor();
  std::vector<float> out(channels.size());
  int checked = 0;
  for (std::size_t c = 0; c < channels.size(); ++c) {
    const Channel& ch = channels[c];
    for (const Segment& s : ch.segments()) {
      if (s.kind == SegmentKind::bezier) continue;
      if (ch.wraps() && !(s.t0() >= 0.0 && s.t0() < kLength)) continue;
      sampler.sample(s.t0(), cursor, out);
      EXPECT_EQ(out[c], static_cast<float>(ch.value(s.t0())))
          << ch.name() << " at the key t = " << s.t0();
      ++checked;
    }
    if (!ch.wraps() && !ch.segments().empty()) {
      sampler.sample(ch.end(), cursor, out);
      EXPECT_EQ(out[c], static_cast<float>(ch.value(ch.end()))) << ch.name() << " last key";
    }
  }
  EXPECT_GT(checked, 300);
}

TEST(SamplerKeyForm, DualValuedKeysAreTheirValueAndArriveAtVIn) {
  // v_in from the left, v at the key and after it, for every kind of segment arriving.
  const Interp arriving[] = {Interp::linear,    Interp::bezier, Interp::hermite, Interp::held,
                             Interp::held_next, Interp::sine,   Interp::back,    Interp::elastic};
  for (Interp interp : arriving) {
    for (bool wrap : {false, true}) {
      std::vector<Key> keys = {key(0.5, 1.0, interp), key(1.5, 4.0, Interp::linear),
                               key(2.5, -1.0)};
      keys[1].v_in = -3.0;
      ChannelSpec s = spec_of(std::string(to_string(interp)) + (wrap ? " wrapped" : ""), keys);
      s.wrap = wrap;
      const Channel ch = build(s);
      const Sampler sampler = SamplerBuilder::build(std::span<const Channel>(&ch, 1));
      SamplerCursor cursor = sampler.make_cursor();
      float v = 0.0f;
      auto at = [&](double t) {
        sampler.sample(t, cursor, std::span<float>(&v, 1));
        return static_cast<double>(v);
      };
      // The bound of the contract, the range being that of the keys' values and v_in.
      const double bound = 1e-5 * (1.0 + 7.0);
      EXPECT_EQ(at(1.5), 4.0f) << s.name;
      EXPECT_NEAR(at(std::nextafter(1.5, kInf)), 4.0, bound) << s.name;
      // The segments that move arrive at v_in; held and held-next arrive at what they hold.
      // (Elastic keeps a 2^−10 residue of its swing up to the key, as in Blender: the value
      // one step before the key is its own.)
      const double left = ch.evaluate_left(1.5).value;
      if (interp != Interp::held && interp != Interp::held_next) {
        EXPECT_NEAR(left, -3.0, 1e-12) << s.name;
      }
      EXPECT_NEAR(at(std::nextafter(1.5, -kInf)), ch.value(std::nextafter(1.5, -kInf)), bound)
          << s.name;
      EXPECT_NEAR(at(1.5 - 1e-9), ch.value(1.5 - 1e-9), bound) << s.name;
      if (interp != Interp::elastic) {
        EXPECT_NEAR(at(std::nextafter(1.5, -kInf)), left, bound) << s.name;
        EXPECT_NEAR(at(1.5 - 1e-9), left, bound) << s.name;
      }
    }
  }
}

TEST(SamplerKeyForm, HeldNextJumpsRightAfterItsKey) {
  for (bool wrap : {false, true}) {
    for (double t0 : {0.0, 0.5, 1e3 + 0.1}) {
      ChannelSpec s =
          spec_of("held-next", {key(t0, 2.0, Interp::held_next),
                                key(t0 + 1.0, -5.0, Interp::linear), key(t0 + 2.0, 1.0)});
      s.wrap = wrap;
      if (wrap) s.period = t0 + 3.0;
      const Channel ch = build(s);
      const Sampler sampler = SamplerBuilder::build(std::span<const Channel>(&ch, 1));
      SamplerCursor cursor = sampler.make_cursor();
      float v = 0.0f;
      auto at = [&](double t) {
        sampler.sample(t, cursor, std::span<float>(&v, 1));
        return v;
      };
      EXPECT_EQ(at(t0), 2.0f) << t0 << (wrap ? " wrapped" : "");
      EXPECT_EQ(at(std::nextafter(t0, kInf)), -5.0f) << t0;
      EXPECT_EQ(at(t0 + 0.5), -5.0f) << t0;
      EXPECT_EQ(at(std::nextafter(t0 + 1.0, -kInf)), -5.0f) << t0;
      EXPECT_EQ(at(t0 + 1.0), -5.0f) << t0;
      // Forward playback through the key at 240 fps, and backwards: the held values exactly,
      // the segment before the key (hold, or the wrapped channel's last) within the bound.
      auto expect_at = [&](double t) {
        if (t >= t0) {
          EXPECT_EQ(at(t), static_cast<float>(ch.value(t))) << t;
        } else {
          EXPECT_NEAR(at(t), ch.value(t), 1e-5 * (1.0 + 7.0)) << t;
        }
      };
      for (double t = t0 - 0.5; t < t0 + 0.5; t += 1 / 240.0) expect_at(t);
      for (double t = t0 + 0.5; t > t0 - 0.5; t -= 1 / 240.0) expect_at(t);
    }
  }
}

TEST(SamplerKeyForm, OscillateMirrorsThroughJumpsWithLeftLimits) {
  // A mirrored repetition runs backwards: at a joint it takes the value arriving from the left
  // of the keyed range, which the held-next key and the dual-valued key make different.
  std::vector<Key> keys = {key(0.0, 1.0, Interp::held_next), key(1.0, 3.0, Interp::linear),
                           key(2.0, 0.0, Interp::sine), key(3.0, 2.0)};
  keys[2].v_in = -1.0;
  ChannelSpec s = spec_of("oscillate", keys);
  s.pre = s.post = Extrapolation::oscillate;
  const std::vector<Channel> channels = {build(s)};
  std::vector<double> t = forward_times(-9.0, 12.0, 1 / 120.0);
  for (double k = -3; k <= 3; ++k) {
    for (double j : {0.0, 1.0, 2.0, 3.0}) {
      const double x = j + 3.0 * k;
      for (double y : {x, std::nextafter(x, -kInf), std::nextafter(x, kInf)}) t.push_back(y);
    }
  }
  expect_within_bound(channels, t, "oscillate");
}

TEST(SamplerKeyForm, EasingPiecesAreFewAndExactAtTheirEnds) {
  // One segment of each easing: a handful of pieces (cut at the bounces and the in-out
  // joint), never the thousand-piece fallback.
  for (Interp interp : kEasings) {
    for (Ease ease : kEases) {
      Key a = key(0.0, 0.0, interp);
      a.ease = ease;
      const Channel ch = build(spec_of("easing", {a, key(1.0, 1.0)}));
      const Sampler sampler = SamplerBuilder::build(std::span<const Channel>(&ch, 1));
      // Two pieces for the open ends.
      EXPECT_LE(sampler.segment_count(), 2u + 40u) << to_string(interp) << " " << to_string(ease);
      EXPECT_LE(sampler.fit_error(), SamplerBuilder::kFitTolerance) << to_string(interp);
      SamplerCursor cursor = sampler.make_cursor();
      float v = 0.0f;
      sampler.sample(0.0, cursor, std::span<float>(&v, 1));
      EXPECT_EQ(v, 0.0f) << to_string(interp) << " " << to_string(ease);
      sampler.sample(1.0, cursor, std::span<float>(&v, 1));
      EXPECT_EQ(v, 1.0f) << to_string(interp) << " " << to_string(ease);
    }
  }
}

}  // namespace
}  // namespace animcurve
