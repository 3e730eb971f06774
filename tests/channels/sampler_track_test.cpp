// The runtime Sampler with tracks (docs/channels.md, "Tracks"; docs/performance.md): random
// quaternion tracks (slerp with flipped, nearly opposite and nearly equal keys, hermite, held,
// wrapped and repeating) against the double path evaluate_track within the documented bound,
// every full-sample entry point normalising each quaternion, the subset rule, and a vec3 track
// the same as without tracks.
#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <animcurve/channels/channel.hpp>
#include <animcurve/channels/sampler.hpp>
#include <animcurve/runtime/parallel.hpp>
#include <animcurve/channels/track.hpp>

#include "channel_builders.hpp"

namespace animcurve {
namespace {

using Quat = std::array<double, 4>;

double dot(const Quat& a, const Quat& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
}
Quat normalised(Quat q) {
  const double n = std::sqrt(dot(q, q));
  for (double& c : q) c /= n;
  return q;
}
Quat random_unit(std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  return normalised({g(rng), g(rng), g(rng), g(rng)});
}
// A unit quaternion at 4D angle `angle` from q.
Quat at_angle(const Quat& q, double angle, std::mt19937& rng) {
  Quat r = random_unit(rng);
  const double d = dot(r, q);
  for (int c = 0; c < 4; ++c) r[c] -= d * q[c];
  r = normalised(r);
  Quat out{};
  for (int c = 0; c < 4; ++c) out[c] = std::cos(angle) * q[c] + std::sin(angle) * r[c];
  return out;
}

struct Scene {
  std::vector<ChannelSpec> specs;
  std::vector<Track> tracks;
  std::vector<Channel> channels;

  // A track of `values` at `times`, every key with `interp`; `options` sets the spec options.
  template <class Options>
  void add(const std::string& name, ValueType type, const std::vector<double>& times,
           const std::vector<Quat>& values, Interp interp, Options options) {
    tracks.push_back({name, type, specs.size()});
    for (std::size_t c = 0; c < component_count(type); ++c) {
      ChannelSpec s;
      s.name = component_name(name, c);
      for (std::size_t k = 0; k < times.size(); ++k) {
        Key key;
        key.t = times[k];
        key.v = values[k][c];
        key.interp = interp;
        s.keys.push_back(key);
      }
      options(s);
      specs.push_back(s);
    }
  }
  void add(const std::string& name, ValueType type, const std::vector<double>& times,
           const std::vector<Quat>& values, Interp interp) {
    add(name, type, times, values, interp, [](ChannelSpec&) {});
  }
  void build() {
    const std::vector<SpecError> errors = prepare_tracks(specs, tracks);
    ASSERT_TRUE(errors.empty()) << errors[0].where << " " << errors[0].message;
    for (const ChannelSpec& s : specs) channels.push_back(test_support::build(s));
  }
};

std::vector<double> key_times(int n, std::mt19937& rng, double from = 0.2, double span = 3.4) {
  std::uniform_real_distribution<double> gap(0.5, 1.5);
  std::vector<double> g(static_cast<std::size_t>(n - 1));
  double total = 0;
  for (double& x : g) total += x = gap(rng);
  std::vector<double> t{from};
  for (const double x : g) t.push_back(t.back() + span * x / total);
  return t;
}

Scene random_scene(std::uint32_t seed) {
  std::mt19937 rng(seed);
  Scene s;
  // Slerp between random keys: about half the pairs on opposite sides (flipped arcs).
  {
    std::vector<Quat> q;
    for (int k = 0; k < 8; ++k) q.push_back(random_unit(rng));
    s.add("random", ValueType::quat, key_times(8, rng), q, Interp::linear);
  }
  // Nearly opposite (q · q' ≈ −1 + 1e-12), nearly equal (≈ 1 − 1e-15) and equal pairs.
  {
    std::vector<Quat> q{random_unit(rng)};
    for (int k = 0; k < 7; ++k) {
      Quat next;
      switch (k % 4) {
        case 0: next = at_angle(q.back(), std::acos(-1.0 + 1e-12), rng); break;
        case 1: next = at_angle(q.back(), std::sqrt(2e-15), rng); break;
        case 2: next = q.back(); break;
        default: next = at_angle(q.back(), 2.0, rng); break;
      }
      q.push_back(next);
    }
    s.add("near", ValueType::quat, key_times(8, rng), q, Interp::linear);
  }
  // Hermite (automatic tangents) between keys in one hemisphere, and held.
  {
    std::vector<Quat> q{random_unit(rng)};
    for (int k = 0; k < 5; ++k) q.push_back(at_angle(q.back(), 0.6, rng));
    s.add("hermite", ValueType::quat, key_times(6, rng), q, Interp::hermite);
    std::vector<Quat> h;
    for (int k = 0; k < 4; ++k) h.push_back(random_unit(rng));
    s.add("held", ValueType::quat, key_times(4, rng), h, Interp::held);
  }
  // Wrapped slerp (the closing segment included) and repeating ends.
  {
    std::vector<Quat> q;
    for (int k = 0; k < 5; ++k) q.push_back(random_unit(rng));
    s.add("wrapped", ValueType::quat, key_times(5, rng, 0.3, 3.0), q, Interp::linear,
          [](ChannelSpec& c) {
            c.wrap = true;
            c.period = 4.0;
          });
    s.add("cycle", ValueType::quat, key_times(5, rng), q, Interp::linear, [](ChannelSpec& c) {
      c.pre = Extrapolation::cycle;
      c.post = Extrapolation::oscillate;
    });
  }
  // A vec3 track and a scalar channel beside them.
  {
    std::uniform_real_distribution<double> v(-3, 3);
    std::vector<Quat> p;
    for (int k = 0; k < 6; ++k) p.push_back({v(rng), v(rng), v(rng), 0});
    s.add("position", ValueType::vec3, key_times(6, rng), p, Interp::bezier);
    ChannelSpec scalar;
    scalar.name = "scalar";
    for (int k = 0; k < 4; ++k) {
      Key key;
      key.t = k;
      key.v = v(rng);
      scalar.keys.push_back(key);
    }
    s.specs.push_back(scalar);
  }
  s.build();
  return s;
}

std::vector<double> playback_times(std::mt19937& rng) {
  std::vector<double> t;
  for (double x = -1.5; x <= 6.5; x += 1.0 / 120.0) t.push_back(x);
  std::uniform_real_distribution<double> any(-8.0, 12.0);
  for (int k = 0; k < 400; ++k) t.push_back(any(rng));
  return t;
}

double float_norm(const float* q) {
  double n = 0;
  for (int c = 0; c < 4; ++c) n += static_cast<double>(q[c]) * q[c];
  return std::sqrt(n);
}

TEST(SamplerTrack, WithinTheBoundAndNormalised) {
  for (const std::uint32_t seed : {1u, 2u, 3u, 4u}) {
    const Scene s = random_scene(seed);
    ASSERT_FALSE(s.channels.empty());
    const Sampler sampler = SamplerBuilder::build(s.channels, s.tracks);
    const Sampler plain = SamplerBuilder::build(s.channels);
    EXPECT_LE(sampler.fit_error(), SamplerBuilder::kFitTolerance) << "seed " << seed;
    std::mt19937 rng(seed);
    const std::vector<double> times = playback_times(rng);
    std::vector<SamplerBuilder::Bound> bounds;
    for (const Channel& c : s.channels) bounds.push_back(SamplerBuilder::accuracy_bound(c));
    SamplerCursor cursor = sampler.make_cursor(), plain_cursor = plain.make_cursor();
    const std::size_t n = s.channels.size();
    std::vector<float> out(n), raw(n);
    int failures = 0;
    for (const double t : times) {
      sampler.sample(t, cursor, out);
      plain.sample(t, plain_cursor, raw);
      for (const Track& track : s.tracks) {
        const glm::dvec4 want = evaluate_track(s.channels, track, t);
        for (std::size_t c = 0; c < component_count(track.type); ++c) {
          const std::size_t i = track.first + c;
          const double err = std::abs(static_cast<double>(out[i]) - want[static_cast<int>(c)]);
          const double bound = bounds[i].at(want[static_cast<int>(c)]);
          if (!(err <= bound) && ++failures <= 10) {
            ADD_FAILURE() << "seed " << seed << " " << s.channels[i].name() << " at t = " << t
                          << ": sampled " << out[i] << ", reference " << want[static_cast<int>(c)]
                          << ", error " << err << " > " << bound;
          }
          if (track.type != ValueType::quat) {
            EXPECT_EQ(out[i], raw[i]) << "t = " << t;
          }
        }
        if (track.type == ValueType::quat) {
          EXPECT_NEAR(float_norm(&out[track.first]), 1.0, 4 * FLT_EPSILON)
              << "seed " << seed << " " << track.name << " at t = " << t;
        }
      }
      EXPECT_EQ(out[n - 1], raw[n - 1]);  // the scalar channel
    }
    EXPECT_EQ(failures, 0) << "seed " << seed;
  }
}

TEST(SamplerTrack, EveryFullEntryPointNormalises) {
  const Scene s = random_scene(9);
  const Sampler sampler = SamplerBuilder::build(s.channels, s.tracks);
  const std::size_t n = s.channels.size();
  std::mt19937 rng(9);
  std::vector<double> times = playback_times(rng);
  times.resize(200);
  std::vector<float> frames(times.size() * n);
  SamplerCursor batch = sampler.make_cursor();
  sampler.sample_frames(times, batch, frames);
  SamplerCursor one = sampler.make_cursor(), parallel = sampler.make_cursor();
  std::vector<float> out(n), par(n);
  for (std::size_t f = 0; f < times.size(); ++f) {
    sampler.sample(times[f], one, out);
    sample_parallel(sampler, times[f], parallel, par);
    for (std::size_t i = 0; i < n; ++i) {
      EXPECT_EQ(frames[f * n + i], out[i]) << "frame " << f << " channel " << i;
      EXPECT_EQ(par[i], out[i]) << "frame " << f << " channel " << i;
    }
    for (const Track& track : s.tracks) {
      if (track.type != ValueType::quat) continue;
      EXPECT_NEAR(float_norm(&frames[f * n + track.first]), 1.0, 4 * FLT_EPSILON);
      EXPECT_NEAR(float_norm(&par[track.first]), 1.0, 4 * FLT_EPSILON);
    }
  }
}

// A subset normalises a quaternion track when all four components are requested (any order,
// duplicates allowed); with fewer it returns the component channels' own samples.
TEST(SamplerTrack, SubsetNormalisesCompleteQuaternionsOnly) {
  const Scene s = random_scene(12);
  const Sampler sampler = SamplerBuilder::build(s.channels, s.tracks);
  const Sampler plain = SamplerBuilder::build(s.channels);
  const Track& q = s.tracks[0];
  ASSERT_EQ(q.type, ValueType::quat);
  const auto f = static_cast<std::uint32_t>(q.first);
  const std::uint32_t scalar = static_cast<std::uint32_t>(s.channels.size() - 1);
  const std::vector<std::uint32_t> complete{scalar, f + 2, f, f + 3, f + 2, f + 1};
  const std::vector<std::uint32_t> partial{f + 1, scalar, f, f + 3};
  SamplerCursor full_cursor = sampler.make_cursor(), cursor = sampler.make_cursor();
  SamplerCursor plain_cursor = plain.make_cursor();
  std::vector<float> full(s.channels.size()), raw(s.channels.size());
  std::vector<float> out_complete(complete.size()), out_partial(partial.size());
  for (double t = -0.5; t < 5.0; t += 0.037) {
    sampler.sample(t, full_cursor, full);
    plain.sample(t, plain_cursor, raw);
    sampler.sample(t, cursor, complete, out_complete);
    for (std::size_t j = 0; j < complete.size(); ++j) {
      EXPECT_EQ(out_complete[j], full[complete[j]]) << "t = " << t << " j = " << j;
    }
    sampler.sample(t, cursor, partial, out_partial);
    for (std::size_t j = 0; j < partial.size(); ++j) {
      EXPECT_EQ(out_partial[j], raw[partial[j]]) << "t = " << t << " j = " << j;
    }
  }
}

// Components interpolated through 0 (hermite from q to −q, flat tangents: 0 at the middle in
// double): the double path gives 0 and the Sampler never NaN; bad track tables are refused.
TEST(SamplerTrack, ZeroQuaternionNeverNaNAndBadTables) {
  Scene s;
  const Quat q = normalised({0.2, -0.4, 0.5, 0.7});
  const Quat m = {-q[0], -q[1], -q[2], -q[3]};
  s.add("q", ValueType::quat, {0.0, 2.0}, {q, m}, Interp::hermite, [](ChannelSpec& c) {
    for (Key& k : c.keys) k.in.rule = k.out.rule = TangentRule::flat;
  });
  s.build();
  const glm::dvec4 mid = evaluate_track(s.channels, s.tracks[0], 1.0);
  for (int c = 0; c < 4; ++c) EXPECT_EQ(mid[c], 0.0);
  const Sampler sampler = SamplerBuilder::build(s.channels, s.tracks);
  SamplerCursor cursor = sampler.make_cursor();
  std::vector<float> out(4);
  for (double t = 0.9; t < 1.1; t += 1e-4) {
    sampler.sample(t, cursor, out);
    for (const float v : out) EXPECT_FALSE(std::isnan(v)) << "t = " << t;
  }
  const std::vector<Track> beyond{{"q", ValueType::quat, 1}};
  EXPECT_THROW(SamplerBuilder::build(s.channels, beyond), std::invalid_argument);
  const std::vector<Track> twice{{"a", ValueType::quat, 0}, {"b", ValueType::quat, 0}};
  EXPECT_THROW(SamplerBuilder::build(s.channels, twice), std::invalid_argument);
}

}  // namespace
}  // namespace animcurve
