// The one time map (channels/src/time_map.hpp) seen from both sides: Channel::map_time and
// Channel::value on the exact path, Sampler::sample on the float runtime, at the edges where
// a second implementation would drift — exact multiples of the period, t = +0 and −0, start and
// end exactly and one ulp either side, huge times (±1e15, ±1e300) — for cycle, cycle-offset,
// oscillate, hold and linear ends and wrapped channels, with a step curve for a jump at the
// seam.
//
// The Sampler is within its documented bound (SamplerBuilder::accuracy_bound) of float(θ)
// everywhere, and equal to it where t maps onto a key time (the piece starting at a key starts at
// its value rounded once to float). Channel::map_time's wrapping and repetition are checked against
// std::fmod and std::floor written out here.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <animcurve/channels/channel.hpp>
#include <animcurve/channels/sampler.hpp>

#include "channel_builders.hpp"

namespace animcurve {
namespace {

using test_support::build;
using test_support::points_spec;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kFloatMax = std::numeric_limits<float>::max();

// The float the Sampler should approach: θ rounded once, within float's finite range.
float as_float(double v) { return static_cast<float>(std::clamp(v, -kFloatMax, kFloatMax)); }

std::string mode_name(Extrapolation e) { return std::string(to_string(e)); }

// Open channels: keys at 0.5, 1.25, 2 (T = 1.5), every pre/post pair, linear and step curves;
// one starting at t = 0 exactly (so ±0 is its start); wrapped linear and step channels.
std::vector<Channel> edge_channels() {
  std::vector<Channel> out;
  const std::vector<glm::dvec2> keys = {{0.5, 1.0}, {1.25, 3.0}, {2.0, 2.0}};
  const std::vector<glm::dvec2> from_zero = {{0.0, -1.0}, {0.75, 0.5}, {2.0, 1.5}};
  for (const CurveType curve : {CurveType::linear, CurveType::step}) {
    for (const Extrapolation pre : kExtrapolations) {
      for (const Extrapolation post : kExtrapolations) {
        for (const auto* points : {&keys, &from_zero}) {
          ChannelSpec s = points_spec(std::string(to_string(curve)) + " " + mode_name(pre) + "/" +
                                          mode_name(post) + (points == &keys ? "" : " from 0"),
                                      curve, *points);
          s.pre = pre;
          s.post = post;
          out.push_back(build(s));
        }
      }
    }
    // Wrapped: period 2.5 from 0.5 (the seam at 3 and its repetitions), and period 2 from 0.
    ChannelSpec w = points_spec(std::string(to_string(curve)) + " wrapped", curve, keys);
    w.wrap = true;
    w.period = 2.5;
    out.push_back(build(w));
    ChannelSpec z = points_spec(std::string(to_string(curve)) + " wrapped from 0", curve,
                                {{0.0, -1.0}, {0.75, 0.5}, {1.5, 1.5}});
    z.wrap = true;
    z.period = 2.0;
    out.push_back(build(z));
  }
  return out;
}

// The times at the edges of a channel's map.
std::vector<double> edge_times(const Channel& ch) {
  std::vector<double> t = {0.0, -0.0, 1e15, -1e15, 1e300, -1e300};
  const double start = ch.start(), end = ch.end();
  const double T = ch.wraps() ? ch.period() : end - start;
  auto around = [&](double x) {
    t.push_back(x);
    t.push_back(std::nextafter(x, -kInf));
    t.push_back(std::nextafter(x, kInf));
  };
  around(start);
  around(end);
  for (const double k : {-1e6, -7.0, -3.0, -2.0, -1.0, 1.0, 2.0, 3.0, 7.0, 1e6}) {
    around(start + k * T);  // repetition boundaries on either side
    around(k * T);          // exact multiples of the period
  }
  for (const glm::dvec2& key : ch.keys()) {
    around(key.x);
    for (const double k : {-3.0, -2.0, -1.0, 1.0, 2.0, 3.0}) around(key.x + k * T);
  }
  return t;
}

// Whether t maps onto a key time with no value offset (the Sampler is exact there).
bool maps_onto_key(const Channel& ch, double t) {
  const Channel::TimeMap m = ch.map_time(t);
  if (m.value_offset != 0.0) return false;
  if (m.region != Channel::TimeMap::Region::inside) return t == ch.start() || t == ch.end();
  for (const glm::dvec2& key : ch.keys()) {
    if (m.local_t == key.x) return !m.mirrored || ch.curve() != CurveType::step;
  }
  return false;
}

TEST(TimeMap, SamplerAgreesWithChannelAtTheEdges) {
  const std::vector<Channel> channels = edge_channels();
  const Sampler sampler = SamplerBuilder::build(channels);
  SamplerCursor cursor = sampler.make_cursor();
  std::vector<float> out(channels.size());
  std::size_t exact_checked = 0;
  for (std::size_t c = 0; c < channels.size(); ++c) {
    const Channel& ch = channels[c];
    const SamplerBuilder::Bound bound = SamplerBuilder::accuracy_bound(ch);
    const std::uint32_t index[1] = {static_cast<std::uint32_t>(c)};
    for (const double t : edge_times(ch)) {
      const double exact = ch.value(t);
      const float expected = as_float(exact);
      // All channels at once (the cursor coming from anywhere), and this one alone with a
      // fresh cursor: the same value.
      sampler.sample(t, cursor, out);
      float alone[1];
      SamplerCursor fresh = sampler.make_cursor();
      sampler.sample(t, fresh, index, alone);
      EXPECT_EQ(out[c], alone[0]) << ch.name() << " at t = " << t;
      EXPECT_LE(std::abs(static_cast<double>(out[c]) - static_cast<double>(expected)),
                bound.at(exact))
          << ch.name() << " at t = " << t << ": " << out[c] << " against " << exact;
      if (maps_onto_key(ch, t)) {
        ++exact_checked;
        EXPECT_EQ(out[c], expected) << ch.name() << " at t = " << t << " (a key time)";
      }
    }
  }
  EXPECT_GT(exact_checked, channels.size() * 10);
}

TEST(TimeMap, PlusAndMinusZeroAreTheSameTime) {
  const std::vector<Channel> channels = edge_channels();
  const Sampler sampler = SamplerBuilder::build(channels);
  SamplerCursor a = sampler.make_cursor(), b = sampler.make_cursor();
  std::vector<float> plus(channels.size()), minus(channels.size());
  sampler.sample(0.0, a, plus);
  sampler.sample(-0.0, b, minus);
  for (std::size_t c = 0; c < channels.size(); ++c) {
    const Channel& ch = channels[c];
    EXPECT_EQ(ch.value(0.0), ch.value(-0.0)) << ch.name();
    EXPECT_EQ(ch.map_time(0.0).local_t, ch.map_time(-0.0).local_t) << ch.name();
    EXPECT_EQ(plus[c], minus[c]) << ch.name();
  }
}

TEST(TimeMap, StepSeamTakesTheNextRepetitionsFirstValue) {
  // A step channel repeating with cycle: at start + k·T exactly θ is the first key's value (the
  // repetition starts), one ulp before it the value held from the second key on (the one before
  // ends), on both paths.
  ChannelSpec s = points_spec("step", CurveType::step, {{0.5, 1.0}, {1.25, 3.0}, {2.0, 2.0}});
  s.pre = s.post = Extrapolation::cycle;
  const Channel ch = build(s);
  const Sampler sampler = SamplerBuilder::build(std::span(&ch, 1));
  SamplerCursor cursor = sampler.make_cursor();
  float out[1];
  // (k = 1 is the end itself, the last key of the closed keyed range: its own value, 2.)
  EXPECT_EQ(ch.value(2.0), 2.0);
  sampler.sample(2.0, cursor, out);
  EXPECT_EQ(out[0], 2.0f);
  for (const double k : {-3.0, -1.0, 2.0, 5.0}) {
    const double seam = 0.5 + k * 1.5;
    EXPECT_EQ(ch.value(seam), 1.0) << "k = " << k;
    sampler.sample(seam, cursor, out);
    EXPECT_EQ(out[0], 1.0f) << "k = " << k;
    const double before = std::nextafter(seam, -kInf);
    EXPECT_EQ(ch.value(before), 3.0) << "k = " << k;
    sampler.sample(before, cursor, out);
    EXPECT_EQ(out[0], 3.0f) << "k = " << k;
  }
}

// Channel::map_time against std::fmod and std::floor written out: a wrapped channel's local
// time is start + (t − start) mod period, wrapped into [0, period); an open cycle's is
// start + r with t − start = k·T + r, k = ⌊(t − start)/T⌋ (r rounded into [0, T)).
TEST(TimeMap, WrappingIsStdFmodAndRepetitionIsStdFloor) {
  std::mt19937_64 rng(20261216);
  std::uniform_real_distribution<double> exponent(-3.0, 15.0), unit(0.0, 1.0);
  for (const double period : {2.5, 0.1, 1.0 / 3.0, 7.0, 1e-3}) {
    ChannelSpec w = points_spec("w", CurveType::linear, {{0.5, 1.0}, {0.5 + period / 2.0, 3.0}});
    w.wrap = true;
    w.period = period;
    const Channel wrapped = build(w);
    ChannelSpec o = points_spec("o", CurveType::linear, {{0.5, 1.0}, {0.5 + period, 3.0}});
    o.pre = o.post = Extrapolation::cycle;
    const Channel open = build(o);
    for (int i = 0; i < 20000; ++i) {
      const double magnitude = std::pow(10.0, exponent(rng));
      const double t = (unit(rng) < 0.5 ? -1.0 : 1.0) * magnitude * unit(rng);
      {
        const double start = wrapped.start();
        double r = std::fmod(t - start, period);
        if (r < 0.0) r += period;
        if (!(r < period)) r = 0.0;
        const double expected =
            t >= start && t < wrapped.end() ? t : std::clamp(start + r, start, wrapped.end());
        ASSERT_EQ(wrapped.map_time(t).local_t, expected) << "period " << period << " t " << t;
      }
      {
        const double start = open.start(), T = open.end() - start;
        if (t >= start && t <= open.end()) continue;
        const double d = t - start;
        double k = std::floor(d / T), r = d - k * T;
        if (r < 0.0) r = 0.0;
        if (!(r < T)) r = 0.0;
        ASSERT_EQ(open.map_time(t).local_t, std::min(start + r, open.end()))
            << "T " << T << " t " << t;
      }
    }
  }
}

}  // namespace
}  // namespace animcurve

namespace animcurve {
namespace {

// Channel::repetition, which places the plot's copies of the keyed range: copy k holds the
// key x at x + k·L, or at start + k·L + (end − x) running backwards on an odd oscillate copy
// (L the keyed range, or the period when wrapped), where θ is the key's value plus k times the
// rise for cycle-offset; hold and linear sides hold no copy.
TEST(TimeMap, RepetitionsPlaceTheKeysAsTheMapDoes) {
  for (const Channel& c : edge_channels()) {
    SCOPED_TRACE(c.name());
    const double a = c.start(), b = c.end(), length = c.wraps() ? c.period() : b - a;
    EXPECT_EQ(c.repetition_length(), length);
    const double rise = c.value(b) - c.value(a);
    for (double k = -3; k <= 3; ++k) {
      if (k == 0) continue;
      const Extrapolation mode = k < 0 ? c.pre() : c.post();
      const Channel::Repetition r = c.repetition(k);
      const bool repeats = c.wraps() || mode == Extrapolation::cycle ||
                           mode == Extrapolation::cycle_offset || mode == Extrapolation::oscillate;
      ASSERT_EQ(r.repeats, repeats) << k;
      if (!repeats) continue;
      const bool backwards = !c.wraps() && mode == Extrapolation::oscillate && std::fmod(k, 2) != 0;
      EXPECT_EQ(r.mirrored, backwards);
      const double offset = !c.wraps() && mode == Extrapolation::cycle_offset ? k * rise : 0.0;
      EXPECT_NEAR(r.value_offset, offset, 1e-12);
      for (glm::dvec2 key : c.keys()) {
        const double expected = backwards ? a + k * length + (b - key.x) : key.x + k * length;
        EXPECT_NEAR(r.time(key.x), expected, 1e-12) << k << " " << key.x;
        // The channel takes an inner key's value there (the end keys are also the ends of the
        // copies next to them, and a step's key is the side of its jump).
        if (c.curve() != CurveType::step && key.x > a && key.x < b) {
          EXPECT_NEAR(c.value(r.time(key.x)), c.value(key.x) + offset, 1e-9) << k << " " << key.x;
        }
      }
    }
  }
}

}  // namespace
}  // namespace animcurve
