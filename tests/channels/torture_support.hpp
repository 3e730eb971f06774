// The property checks the numeric torture tests (torture_*.cpp) run on every channel they
// build: finite values, exact keys, convex hull per segment, t'(u) ≥ 0, periodicity, and the
// Sampler against Channel::value within the documented accuracy bound (docs/performance.md).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <animcurve/channels/channel.hpp>
#include <animcurve/channels/sampler.hpp>

#include "reference_curve.hpp"

namespace animcurve::torture {

constexpr double kEps = std::numeric_limits<double>::epsilon();

inline Channel build_ok(const ChannelSpec& spec) {
  ChannelBuild built = Channel::build(spec);
  if (!built.ok()) {
    ADD_FAILURE() << "refused: " << (built.errors.empty() ? "" : built.errors[0].message) << "\n"
                  << reference::describe(spec);
    ChannelSpec constant;
    constant.points = {{0.0, 0.0}};
    return std::move(*Channel::build(constant).channel);
  }
  return std::move(*built.channel);
}

// max − min of every segment's control values: the curve lies inside (convex hull).
inline double value_range(const Channel& c) {
  if (c.segments().empty()) return 0.0;
  double lo = c.segments().front().bezier.v[0].y, hi = lo;
  for (const Segment& s : c.segments())
    for (const auto& p : s.bezier.v) lo = std::min(lo, p.y), hi = std::max(hi, p.y);
  return hi - lo;
}

// Whether v lies within θ's values over [t − dt, t + dt] (three samples and the joints inside)
// widened by tol: the
// comparison for a time that is only known to a few ulps.
inline bool near_values_around(const Channel& c, double t, double dt, double v, double tol) {
  double lo = std::min({c.value(t - dt), c.value(t), c.value(t + dt)});
  double hi = std::max({c.value(t - dt), c.value(t), c.value(t + dt)});
  // A joint inside the window may be the extremum (a linear V): include both its sides.
  const double shift = t - c.map_time(t).local_t;
  for (const Segment& s : c.segments()) {
    const double tj = s.t0() + shift;
    if (tj < t - dt || tj > t + dt) continue;
    for (double x : {c.value(tj), c.evaluate_left(tj).value})
      lo = std::min(lo, x), hi = std::max(hi, x);
  }
  return v >= lo - tol && v <= hi + tol;
}

// The times a channel is probed at: a grid over three repetitions either side, the joints.
inline std::vector<double> probe_times(const Channel& c, int grid = 16) {
  std::vector<double> times;
  const double span = c.wraps() ? c.period() : std::max(c.end() - c.start(), 1e-300);
  for (int k = -3 * grid; k <= 4 * grid; ++k) times.push_back(c.start() + span * k / grid);
  for (const Segment& s : c.segments()) times.push_back(s.t0());
  times.push_back(c.end());
  return times;
}

// No NaN or infinity in θ, no NaN in θ' or θ''.
inline void expect_finite(const Channel& c, std::span<const double> times,
                          const std::string& what) {
  for (double t : times) {
    const Evaluation e = c.evaluate(t);
    ASSERT_TRUE(std::isfinite(e.value)) << what << " t = " << t;
    ASSERT_FALSE(std::isnan(e.slope)) << what << " t = " << t;
    ASSERT_FALSE(std::isnan(e.curvature)) << what << " t = " << t;
  }
}

// θ at each key's time is the key's value, exactly (keys from the independent reference).
inline void expect_keys_exact(const Channel& c, const ChannelSpec& spec, const std::string& what) {
  if (spec.curve == CurveType::b_spline) return;
  for (const auto& k : reference::build_reference(spec).keys)
    ASSERT_EQ(c.value(k.x), k.y) << what << " key t = " << k.x;
}

// Every segment: contiguous with the next, t'(u) ≥ 0 on a grid, values inside the hull.
inline void expect_segments_sound(const Channel& c, const std::string& what, int grid = 32) {
  const auto segs = c.segments();
  for (std::size_t i = 0; i < segs.size(); ++i) {
    const CubicBezier& b = segs[i].bezier;
    if (i + 1 < segs.size()) {
      ASSERT_EQ(segs[i].t1(), segs[i + 1].t0()) << what << " joint " << i;
    }
    const double delta = segs[i].t1() - segs[i].t0();
    ASSERT_GT(delta, 0.0) << what << " segment " << i;
    double lo = b.v[0].y, hi = lo, mag = 0;
    for (const auto& p : b.v)
      lo = std::min(lo, p.y), hi = std::max(hi, p.y), mag = std::max(mag, std::abs(p.y));
    const double slack = 8 * kEps * mag;
    for (int k = 0; k <= grid; ++k) {
      const double u = double(k) / grid;
      if (segs[i].kind != SegmentKind::constant) {
        ASSERT_GE(b.d1(u).x, -1e-12 * delta) << what << " segment " << i << " u = " << u;
      }
      const double t = segs[i].t0() + u * delta;
      if (!(t > segs[i].t0() && t < segs[i].t1())) continue;  // joints belong to both sides
      const double v = c.value(t);
      ASSERT_GE(v, lo - slack) << what << " segment " << i << " t = " << t;
      ASSERT_LE(v, hi + slack) << what << " segment " << i << " t = " << t;
    }
  }
}

// θ(t + kL) = θ(t) for |k| up to 1e4, within what the rounding of t + kL allows.
inline void expect_periodic(const Channel& c, const std::string& what, int count = 8) {
  if (!c.wraps()) return;
  const double L = c.period(), range = value_range(c);
  for (int j = 0; j < count; ++j) {
    const double t = c.start() + L * (j + 0.37) / count;
    for (double k : {1.0, -1.0, 7.0, -10.0, 100.0, -1000.0, 1e4, -1e4}) {
      const double shifted = t + k * L;
      const double dt = 4 * kEps * std::max(std::abs(shifted), std::abs(k * L));
      const double v = c.value(shifted);
      ASSERT_TRUE(near_values_around(c, t, dt, v, 1e-12 * (1 + range) + 4 * kEps * std::abs(v)))
          << what << " t = " << t << " k = " << k << ": " << v << " vs " << c.value(t);
    }
  }
}

// The Sampler within 1e-5 × (1 + value range) of Channel::value — plus a few float roundings
// of the value itself (a float cubic rounds its coefficients, x and each step; extrapolated
// values can lie far outside the range) — for the times where the bound is promised (|t| ≤ 1e4), in
// forward, backward and shuffled order through one cursor.
inline void expect_sampler_agrees(std::span<const Channel> channels, std::span<const double> times,
                                  const std::string& what) {
  const Sampler sampler = SamplerBuilder::build(channels);
  ASSERT_EQ(sampler.channel_count(), channels.size());
  std::vector<double> ranges;
  for (const Channel& c : channels) ranges.push_back(value_range(c));
  std::vector<double> order(times.begin(), times.end());
  std::sort(order.begin(), order.end());
  const std::size_t n = order.size();
  for (std::size_t i = n; i-- > 0;) order.push_back(order[i]);
  for (std::size_t i = 0; i < n; ++i) order.push_back(order[(i * 7919) % n]);
  SamplerCursor cursor = sampler.make_cursor();
  std::vector<float> out(channels.size());
  for (double t : order) {
    if (std::abs(t) > 1e4) continue;
    sampler.sample(t, cursor, out);
    for (std::size_t i = 0; i < channels.size(); ++i) {
      const Channel& c = channels[i];
      const double expected = c.value(t);
      if (!(std::abs(expected) <= std::numeric_limits<float>::max())) continue;  // no float for it
      const double tol =
          1e-5 * (1 + ranges[i]) + 4 * std::abs(expected) * std::numeric_limits<float>::epsilon();
      const double dt = 8 * kEps * std::max({std::abs(t), std::abs(c.start()), std::abs(c.end())});
      ASSERT_TRUE(near_values_around(c, t, dt, out[i], tol))
          << what << " channel " << i << " (" << to_string(c.curve())
          << (c.wraps() ? ", wrapped" : "") << ") t = " << t << ": sampler " << out[i]
          << ", reference " << expected;
    }
  }
}

// All the single-channel properties at once; `density` scales the probes (the random tests
// trade density for thousands of channels).
inline void expect_sound(const ChannelSpec& spec, const std::string& what, int density = 4) {
  const Channel c = build_ok(spec);
  const std::vector<double> times = probe_times(c, 4 * density);
  expect_finite(c, times, what);
  expect_keys_exact(c, spec, what);
  expect_segments_sound(c, what, 8 * density);
  expect_periodic(c, what, 2 * density);
}

}  // namespace animcurve::torture
