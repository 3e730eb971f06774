// The properties every fuzz target asserts about built channels and their Sampler, shared by
// fuzz_evaluate (scene text) and fuzz_channel (a ChannelSpec straight from the bytes). A
// violation prints what broke and abort()s, which libFuzzer reports as a crash with the input.
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <cstdlib>
#include <limits>
#include <span>
#include <vector>

#include <animcurve/channels/channel.hpp>
#include <animcurve/channels/sampler.hpp>
#include <animcurve/runtime/parallel.hpp>

namespace animcurve::fuzz {

[[noreturn]] inline void fail(const char* what, const Channel& c, double t, double got,
                              double expected) {
  std::fprintf(stderr,
               "fuzz violation: %s\n  channel \"%s\" (%s, %s) at t = %.17g: got %.17g, "
               "expected %.17g\n",
               what, c.name().c_str(), to_string(c.curve()).data(), c.wraps() ? "wrapped" : "open",
               t, got, expected);
  std::abort();
}

// The range the fuzz targets report alongside a violation: the one in the Sampler's documented
// bound (SamplerBuilder::accuracy_bound).
inline double value_range(const Channel& c) { return SamplerBuilder::accuracy_bound(c).range; }

// Times worth evaluating a channel at: its joints and their neighbouring doubles, the middle
// of each segment, the ends shifted by whole periods, and the caller's extra times, capped so
// one input stays fast however many segments it has.
inline std::vector<double> probe_times(const Channel& c, std::span<const double> extra) {
  std::vector<double> times(extra.begin(), extra.end());
  const auto segs = c.segments();
  const std::size_t stride = std::max<std::size_t>(1, segs.size() / 32);
  for (std::size_t i = 0; i < segs.size(); i += stride) {
    const double t0 = segs[i].t0(), t1 = segs[i].t1();
    times.insert(times.end(), {t0, std::nextafter(t0, -INFINITY), std::nextafter(t0, INFINITY),
                               t0 + 0.5 * (t1 - t0), t1});
  }
  const double span = c.wraps() ? c.period() : c.end() - c.start();
  for (double k : {-1000.0, -3.0, -1.0, 1.0, 2.5, 3.0, 1000.0}) {
    times.push_back(c.start() + k * span);
    times.push_back(c.end() + k * span);
  }
  times.push_back(0.0);
  std::erase_if(times, [](double t) { return !std::isfinite(t); });
  return times;
}

// Channel::evaluate, evaluate_left and value at one time: a finite value, derivatives that
// may be infinite (a vertical tangent) but never NaN, and value() == evaluate().value.
inline double check_reference(const Channel& c, double t) {
  const Evaluation e = c.evaluate(t);
  if (!std::isfinite(e.value)) fail("Channel::evaluate value is not finite", c, t, e.value, 0);
  if (std::isnan(e.slope)) fail("Channel::evaluate slope is NaN", c, t, e.slope, 0);
  if (std::isnan(e.curvature)) fail("Channel::evaluate curvature is NaN", c, t, e.curvature, 0);
  const Evaluation l = c.evaluate_left(t);
  if (!std::isfinite(l.value)) fail("Channel::evaluate_left value is not finite", c, t, l.value, 0);
  if (std::isnan(l.slope) || std::isnan(l.curvature))
    fail("Channel::evaluate_left derivative is NaN", c, t, l.slope, l.curvature);
  const double v = c.value(t);
  if (!(v == e.value)) fail("Channel::value differs from evaluate().value", c, t, v, e.value);
  return e.value;
}

// Whether a float sample agrees with the double reference within the documented bound
// (SamplerBuilder::Bound: the relative bound plus float's resolution of the value and of the keys),
// or with the reference's own spread over t ± a few ulps of the time scale (a steep curve is
// only as exact as its time).
inline bool sample_agrees(const Channel& c, const SamplerBuilder::Bound& bound, double t,
                          float sample) {
  const double expected = c.value(t);
  const double tol = bound.at(expected);
  if (std::abs(double(sample) - expected) <= tol) return true;
  const double scale =
      std::max({std::abs(t), std::abs(c.start()), std::abs(c.end()), c.wraps() ? c.period() : 0.0});
  const double dt = 8 * std::numeric_limits<double>::epsilon() * scale;
  double lo = std::min({c.value(t - dt), c.value(t + dt), expected});
  double hi = std::max({c.value(t - dt), c.value(t + dt), expected});
  // A joint inside the window may be the extremum (a linear V): include both its sides.
  const double shift = t - c.map_time(t).local_t;
  for (const Segment& s : c.segments()) {
    const double tj = s.t0() + shift;
    if (tj < t - dt || tj > t + dt) continue;
    for (double v : {c.value(tj), c.evaluate_left(tj).value})
      lo = std::min(lo, v), hi = std::max(hi, v);
  }
  return double(sample) >= lo - tol && double(sample) <= hi + tol;
}

// The documented Sampler accuracy holds for |t| up to 1e4 s; beyond, only finiteness and
// the absence of crashes are asserted. Values beyond float's range cannot be samples at all.
inline bool sampler_bound_applies(const Channel& c, double t, double range) {
  const double limit = 1e4;
  return std::abs(t) <= limit && std::abs(c.start()) <= limit && std::abs(c.end()) <= limit &&
         range < 1e30 && std::abs(c.value(t)) < 1e30;
}

// The Sampler of the channels in its domain, in forward, backward and given order through one
// cursor, the subset, batch and parallel entry points, all against the reference; then saved
// and loaded back (Sampler::load accepts it and gives the same floats).
inline void check_sampler(std::span<const Channel> channels, std::vector<double> times);

// Everything about a set of built channels: the reference at every probe time; the Sampler
// refuses exactly the channels SamplerBuilder::refusals names (with SamplerRangeError, each with
// its index and name), and compiles the others, which are then checked against the reference.
inline void check_channels(std::span<const Channel> channels, std::span<const double> extra) {
  std::vector<double> times;
  for (const Channel& c : channels) {
    for (double t : probe_times(c, extra)) {
      check_reference(c, t);
      times.push_back(t);
    }
  }
  // Exploring the reference path alone is a local debugging aid; scripts/fuzz never sets it.
  if (std::getenv("ANIMCURVE_FUZZ_SKIP_SAMPLER") != nullptr) return;
  const std::vector<SamplerRefusal> refused = SamplerBuilder::refusals(channels);
  if (refused.empty()) {
    check_sampler(channels, std::move(times));
    return;
  }
  try {
    const Sampler sampler = SamplerBuilder::build(channels);
    std::fprintf(stderr, "fuzz violation: the Sampler compiled %zu channel(s) it refuses\n",
                 refused.size());
    std::abort();
  } catch (const SamplerRangeError& e) {
    if (e.refused().size() != refused.size()) {
      std::fprintf(stderr, "fuzz violation: SamplerRangeError names %zu channels, refusals %zu\n",
                   e.refused().size(), refused.size());
      std::abort();
    }
  }
  std::vector<Channel> kept;
  std::size_t next = 0;
  for (std::size_t i = 0; i < channels.size(); ++i) {
    if (next < refused.size() && refused[next].index == i) {
      if (refused[next].reason.empty() || refused[next].name != channels[i].name()) {
        std::fprintf(stderr, "fuzz violation: a refusal without reason or name\n");
        std::abort();
      }
      ++next;
      continue;
    }
    kept.push_back(channels[i]);
  }
  if (next != refused.size()) {
    std::fprintf(stderr, "fuzz violation: refusals out of order or out of range\n");
    std::abort();
  }
  check_sampler(kept, std::move(times));
}

inline void check_sampler(std::span<const Channel> channels, std::vector<double> times) {
  std::vector<SamplerBuilder::Bound> bounds;
  for (const Channel& c : channels) bounds.push_back(SamplerBuilder::accuracy_bound(c));
  // Across channels the probes are shared, so cap them for inputs with many channels.
  if (times.size() > 256) {
    const std::size_t stride = times.size() / 256 + 1;
    std::vector<double> kept;
    for (std::size_t i = 0; i < times.size(); i += stride) kept.push_back(times[i]);
    times.swap(kept);
  }

  const Sampler sampler = SamplerBuilder::build(channels);
  if (sampler.channel_count() != channels.size()) {
    std::fprintf(stderr, "fuzz violation: Sampler has %zu channels, built from %zu\n",
                 sampler.channel_count(), channels.size());
    std::abort();
  }
  std::vector<float> out(channels.size());
  // A Sampler that could not fit some piece within the bound says so (fit_error(): θ changing
  // by more than the bound within a time rounding step, or float evaluation of a steep piece
  // no better than the bound). Then only soundness is asserted, not agreement — a documented
  // limit (docs/performance.md), not a silent one.
  const bool fitted_within_bound = sampler.fit_error() <= Sampler::kDefaultTolerance;
  auto compare = [&](double t, std::size_t c, float got) {
    const Channel& ch = channels[c];
    if (std::isnan(got)) fail("Sampler value is NaN", ch, t, got, ch.value(t));
    if (!std::isfinite(got)) fail("Sampler value is not finite", ch, t, got, ch.value(t));
    if (!sampler_bound_applies(ch, t, bounds[c].range)) return;
    if (fitted_within_bound && !sample_agrees(ch, bounds[c], t, got))
      fail("Sampler disagrees with Channel::value beyond its documented bound", ch, t, got,
           ch.value(t));
  };

  std::vector<double> sorted = times;
  std::sort(sorted.begin(), sorted.end());
  std::vector<double> order = sorted;                         // forward playback
  order.insert(order.end(), sorted.rbegin(), sorted.rend());  // backward
  order.insert(order.end(), times.begin(), times.end());      // jumps, in probe order
  SamplerCursor cursor = sampler.make_cursor();
  std::vector<float> seek(channels.size());
  for (double t : order) {
    sampler.sample(t, cursor, out);
    for (std::size_t c = 0; c < channels.size(); ++c) compare(t, c, out[c]);
    // The stateless seek: the cursor's floats, bit for bit (a sample never depends on a cursor's
    // past).
    sampler.sample(t, seek);
    for (std::size_t c = 0; c < channels.size(); ++c) {
      if (std::bit_cast<std::uint32_t>(seek[c]) != std::bit_cast<std::uint32_t>(out[c])) {
        fail("the seek and a cursor disagree", channels[c], t, seek[c], out[c]);
      }
    }
  }
  if (channels.empty() || times.empty()) return;

  // Every other channel, backwards, through the subset entry point with a fresh cursor.
  std::vector<std::uint32_t> subset;
  for (std::size_t c = channels.size(); c-- > 0;)
    if (c % 2 == 0) subset.push_back(static_cast<std::uint32_t>(c));
  std::vector<float> sub(subset.size());
  SamplerCursor sub_cursor = sampler.make_cursor();
  for (std::size_t i = 0; i < std::min<std::size_t>(times.size(), 16); ++i) {
    sampler.sample(times[i], sub_cursor, subset, sub);
    for (std::size_t k = 0; k < subset.size(); ++k) compare(times[i], subset[k], sub[k]);
  }

  // A batch of up to 16 frames, and one parallel sample.
  const std::size_t frames = std::min<std::size_t>(sorted.size(), 16);
  std::vector<float> batch(frames * channels.size());
  SamplerCursor batch_cursor = sampler.make_cursor();
  sampler.sample_frames(std::span(sorted).first(frames), batch_cursor, batch);
  for (std::size_t f = 0; f < frames; ++f)
    for (std::size_t c = 0; c < channels.size(); ++c)
      compare(sorted[f], c, batch[f * channels.size() + c]);
  SamplerCursor parallel_cursor = sampler.make_cursor();
  sample_parallel(sampler, times.front(), parallel_cursor, out);
  for (std::size_t c = 0; c < channels.size(); ++c) compare(times.front(), c, out[c]);

  // Baked and loaded back, every compiled sampler passes load's checks and samples the same
  // floats: the checks refuse nothing the compiler builds, at any edge of its domain.
  Sampler loaded;
  try {
    loaded = Sampler::load(sampler.save());
  } catch (const SamplerBlobError& e) {
    std::fprintf(stderr, "fuzz violation: load refuses a compiled sampler's blob: %s\n", e.what());
    std::abort();
  }
  std::vector<float> again(channels.size());
  SamplerCursor loaded_cursor = loaded.make_cursor();
  SamplerCursor compiled_cursor = sampler.make_cursor();
  for (const double t : order) {
    sampler.sample(t, compiled_cursor, out);
    loaded.sample(t, loaded_cursor, again);
    if (std::memcmp(out.data(), again.data(), out.size() * sizeof(float)) != 0) {
      std::fprintf(stderr,
                   "fuzz violation: a loaded sampler differs from the compiled one at "
                   "t = %.17g\n",
                   t);
      std::abort();
    }
  }
}

}  // namespace animcurve::fuzz
