// The time map of a channel, in one place for the exact path (Channel::map_time) and the runtime
// Sampler (its per-channel replay for repeating and wrapped channels): which time inside the keyed
// range [start, end] a time t takes its value from.
//
// Open channels: inside [start, end] t is itself; before start the pre mode applies, after end the
// post mode. hold and linear are extrapolations (the caller's business: the time map only says on
// which side); cycle, cycle-offset and oscillate repeat the keyed range of length T = end − start:
// t − start = k·T + r, and t takes the value of start + r (oscillate on an odd k: end − r, running
// backwards), cycle-offset adding k times the rise θ(end) − θ(start). Wrapped channels repeat with
// their period on both sides: start + (t − start) mod period.
//
// Every operation is exact or rounds once, the same way for both users, so the Sampler lands on the
// same side of every key and seam as Channel. Plain inline functions over plain values: no Channel,
// no Sampler.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include <animcurve/runtime/extrapolation.hpp>

namespace animcurve::detail {

inline bool repeats(Extrapolation e) {
  return e == Extrapolation::cycle || e == Extrapolation::cycle_offset ||
         e == Extrapolation::oscillate;
}

// std::floor, bit for bit (the sign of a zero included), without the library call the portable
// (SSE2) build makes: a double of magnitude ≥ 2^52 is an integer already and the conversion
// truncates exactly below it.
inline double floor_exact(double q) {
  if (!(std::abs(q) < 0x1p52) || q == 0.0) return q;
  const double k = static_cast<double>(static_cast<std::int64_t>(q));
  return k > q ? k - 1.0 : k;
}

// std::fmod(std::abs(k), 2.0) == 1.0 for an integer-valued k: every double ≥ 2^53 is even.
inline bool is_odd(double k) {
  const double a = std::abs(k);
  return a < 0x1p53 && (static_cast<std::int64_t>(a) & 1) == 1;
}

// std::fmod(x, y) bit for bit (both are exact), without its slow loop: the quotient from the
// rounded reciprocal inv_y ≈ 1/y is at most one off for the |x / y| met here, and the fused
// multiply-add gives the exact remainder once the quotient is right (a wrong quotient gives a
// remainder of the wrong sign or too large, which rounding cannot hide); past 2^52 or after three
// corrections, std::fmod itself.
inline double exact_fmod(double x, double y, double inv_y) {
  const double estimate = x * inv_y;
  if (!(std::abs(estimate) < 0x1p52)) return std::fmod(x, y);
  double q = static_cast<double>(static_cast<std::int64_t>(estimate));
  for (int i = 0; i < 3; ++i) {
    const double r = std::fma(-q, y, x);
    if (x >= 0.0 ? r < 0.0 : r > 0.0)
      q += x >= 0.0 ? -1.0 : 1.0;
    else if (std::abs(r) >= y)
      q += x >= 0.0 ? 1.0 : -1.0;
    else
      return r == 0.0 ? std::copysign(0.0, x) : r;
  }
  return std::fmod(x, y);
}

// d mod period as a phase: in [0, period) with right limits (a time on a repetition boundary starts
// the next repetition), in (0, period] with left limits (it ends the one before). A d beyond the
// double range (t − start overflowed) is phase 0.
inline double wrap_phase(double d, double period, double inv_period, bool left = false) {
  double r = exact_fmod(d, period, inv_period);
  if (!std::isfinite(r)) r = 0.0;
  if (left) {
    if (r <= 0.0) r += period;
  } else {
    if (r < 0.0) r += period;
    if (!(r < period)) r = 0.0;
  }
  return r;
}

// One channel's time map: its keyed range, and how it repeats.
struct TimeSpan {
  double start = 0.0, end = 0.0;
  double period = 0.0;      // > 0: a wrapped channel (pre and post unused)
  double inv_period = 0.0;  // 1 / period, for exact_fmod
  Extrapolation pre = Extrapolation::hold, post = Extrapolation::hold;
};

struct MappedTime {
  // inside: local is the time whose value t takes (t itself, or a repetition's); before, after:
  // hold or linear before start or after end, local is t.
  using Region = TimeRegion;
  double local = 0.0;
  // The repetition k of a time outside the keyed range of a wrapped channel or on a side that
  // repeats (t − start = k·T + r), else 0; a cycle-offset repetition adds the rise k times.
  double cycles = 0.0;
  bool offset = false;    // a cycle-offset repetition: add cycles × rise
  bool mirrored = false;  // an odd oscillate repetition: local runs backwards
  Region region = Region::inside;
};

// The map of t for `s`; left: left limits at repetition boundaries (a time on one maps to the end
// of the repetition before it).
inline MappedTime map_time(const TimeSpan& s, double t, bool left = false) {
  MappedTime m;
  m.local = t;
  if (s.period > 0.0) {
    if (t >= s.start && t < s.end && (!left || t > s.start)) return m;  // keys stay exact
    const double d = t - s.start;
    const double r = wrap_phase(d, s.period, s.inv_period, left);
    m.local = std::clamp(s.start + r, s.start, s.end);
    const double k = std::nearbyint((d - r) * s.inv_period);
    m.cycles = std::isfinite(k) ? k : std::copysign(std::numeric_limits<double>::max(), d);
    return m;
  }
  const bool before = left ? t <= s.start : t < s.start;
  const bool after = t > s.end;
  if (!before && !after) return m;
  const Extrapolation mode = before ? s.pre : s.post;
  if (!repeats(mode)) {
    m.region = before ? MappedTime::Region::before : MappedTime::Region::after;
    return m;
  }
  // t − start = k·T + r with 0 ≤ r < T (right limits) or 0 < r ≤ T (left limits).
  const double T = s.end - s.start;
  const double d = t - s.start;
  const double q = d / T;
  double k, r;
  if (!std::isfinite(q)) {
    // Beyond the double range every phase is as good as another: the start of a repetition.
    k = std::copysign(std::numeric_limits<double>::max(), d);
    r = left ? T : 0.0;
  } else {
    k = left ? -floor_exact(-q) - 1.0 : floor_exact(q);
    r = d - k * T;
    if (left) {
      if (!(r > 0.0)) r = T;  // rounding: stay inside (0, T]
      if (r > T) r = T;
    } else {
      if (r < 0.0) r = 0.0;
      if (!(r < T)) {
        r = 0.0;
        k += 1.0;
      }
    }
  }
  m.local = std::min(s.start + r, s.end);
  m.cycles = k;
  if (mode == Extrapolation::cycle_offset) {
    m.offset = true;
  } else if (mode == Extrapolation::oscillate && is_odd(k)) {
    m.local = std::max(s.end - r, s.start);
    m.mirrored = true;
  }
  return m;
}

}  // namespace animcurve::detail
