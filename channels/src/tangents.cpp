// Tangent rules other than Blender's automatic handles (those are in tangents_blender.cpp):
// given, flat, linear, spline, auto-ease and monotone.
//
// Values a rule looks at. A key's segment on the left ends at its left value L = v_in (when
// set) and the segment on the right starts at its right value R = v. The chord of the segment
// from key a to key b therefore runs from (t_a, R_a) to (t_b, L_b): a key's "previous point" is
// its left neighbour's (t, R) and its "next point" its right neighbour's (t, L). A key with
// L ≠ R is a discontinuity: each of its sides is computed as the end side of the piece it
// belongs to (one-sided spline and monotone slopes, flat auto-ease as OpenUSD's Ts does for a
// dual-valued knot).
//
// Neighbours. An open channel's first key has no previous point and its last key no next one.
// A cyclic channel (TangentInput::cyclic) continues across the period: key 0's previous point
// is the last key shifted by −period (value by −value_shift), the last key's next point is key
// 0 shifted by +period. When the last key sits exactly one period after key 0 (a channel that
// cycles on both sides: the first and last keys are the same phase point), the two are one
// point of the cycle: the previous point of key 0 is then key n−2 shifted back, the next point
// of the last key is key 1 shifted forward, and the seam's left value is the last key's (less
// value_shift) while its right value is key 0's, for both keys.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>

#include "monotone.hpp"
#include "saturate.hpp"
#include "tangents.hpp"

namespace animcurve::detail {
namespace {

// Overflow saturates and an undefined quotient is flat (saturate.hpp), so no rule hands out
// inf or NaN.

struct Point {
  double t, v;
};

class Neighbourhood {
 public:
  explicit Neighbourhood(const TangentInput& in) : keys_(in.keys), n_(in.keys.size()) {
    if (!in.cyclic || n_ == 0 || !std::isfinite(in.period) || !(in.period > 0.0) ||
        !std::isfinite(in.value_shift)) {
      return;
    }
    const double first = keys_.front().t, last = keys_.back().t;
    if (last - in.period < first) {
      prev_of_first_ = n_ - 1;
      next_of_last_ = 0;
    } else if (n_ >= 2 && last - in.period == first) {
      seam_ = true;
      prev_of_first_ = n_ - 2;
      next_of_last_ = 1;
      // Another key inside the same phase point (keys closer than the period allows) would
      // leave no previous point before key 0; such a channel is treated as open.
      if (n_ >= 3 && !(keys_[n_ - 2].t - in.period < first)) seam_ = false;
      if (!seam_) return;
    } else {
      return;
    }
    cyclic_ = true;
    period_ = in.period;
    shift_ = in.value_shift;
  }

  std::size_t size() const { return n_; }
  double t(std::size_t i) const { return keys_[i].t; }

  double left(std::size_t i) const {
    if (seam_ && i == 0) return own_left(n_ - 1) - shift_;
    return own_left(i);
  }
  double right(std::size_t i) const {
    if (seam_ && i == n_ - 1) return keys_[0].v + shift_;
    return keys_[i].v;
  }
  bool discontinuous(std::size_t i) const { return left(i) != right(i); }

  std::optional<Point> prev(std::size_t i) const {
    if (i > 0) return Point{keys_[i - 1].t, right(i - 1)};
    if (!cyclic_) return std::nullopt;
    return Point{keys_[prev_of_first_].t - period_, right(prev_of_first_) - shift_};
  }
  std::optional<Point> next(std::size_t i) const {
    if (i + 1 < n_) return Point{keys_[i + 1].t, left(i + 1)};
    if (!cyclic_) return std::nullopt;
    return Point{keys_[next_of_last_].t + period_, left(next_of_last_) + shift_};
  }

  // The intervals on either side (seconds); nullopt where there is no neighbour.
  std::optional<double> h_prev(std::size_t i) const {
    const auto p = prev(i);
    return p ? std::optional<double>(saturate(keys_[i].t - p->t)) : std::nullopt;
  }
  std::optional<double> h_next(std::size_t i) const {
    const auto q = next(i);
    return q ? std::optional<double>(saturate(q->t - keys_[i].t)) : std::nullopt;
  }
  // A third of the interval on that side; an open channel's outer side uses the other side's
  // interval, and a single key of an open channel (no interval at all) a third of a second.
  double default_width(std::size_t i, bool in_side) const {
    const auto a = in_side ? h_prev(i) : h_next(i);
    const auto b = in_side ? h_next(i) : h_prev(i);
    return (a ? *a : b ? *b : 1.0) / 3.0;
  }

  // Slopes of the chords to the previous and next points, seen from the left and right values.
  std::optional<double> chord_prev(std::size_t i) const {
    const auto p = prev(i);
    return p ? std::optional<double>(chord(left(i) - p->v, keys_[i].t - p->t)) : std::nullopt;
  }
  std::optional<double> chord_next(std::size_t i) const {
    const auto q = next(i);
    return q ? std::optional<double>(chord(q->v - right(i), q->t - keys_[i].t)) : std::nullopt;
  }

  // The seam of a channel that cycles on both sides makes key 0 and the last key one point.
  bool seam() const { return seam_; }

 private:
  double own_left(std::size_t i) const { return keys_[i].v_in.value_or(keys_[i].v); }

  std::span<const Key> keys_;
  std::size_t n_;
  bool cyclic_ = false;
  bool seam_ = false;
  double period_ = 0.0, shift_ = 0.0;
  std::size_t prev_of_first_ = 0, next_of_last_ = 0;
};

// Toward the neighbouring key on that side (Blender's vector handle, Maya's linear tangent);
// at an open end, the chord on the other side.
double linear_slope(const Neighbourhood& nb, std::size_t i, bool in_side) {
  const auto a = in_side ? nb.chord_prev(i) : nb.chord_next(i);
  const auto b = in_side ? nb.chord_next(i) : nb.chord_prev(i);
  return a ? *a : b ? *b : 0.0;
}

// Maya's spline tangent: the slope of the chord between the two neighbouring keys,
// (v_next − v_prev) / (t_next − t_prev). This is AnimX's "default spline slope" (the target of
// its legacy Auto tangent in animx.cpp, _autoTangent) and Maya's smooth tangent as runtimes that
// evaluate Maya curves compute it (CMayaSplineKnot::CalculateTangents in the Metroid Prime
// decompilation); equal to the interval-weighted mean of the two adjacent chord slopes. With one
// neighbour (an open end) it is the chord to that neighbour; at a discontinuity each side takes
// the chord on its own side.
double spline_slope(const Neighbourhood& nb, std::size_t i, bool in_side) {
  const auto p = nb.prev(i);
  const auto q = nb.next(i);
  if (p && q && !nb.discontinuous(i)) return chord(q->v - p->v, q->t - p->t);
  return linear_slope(nb, i, in_side);
}

// Maya's Auto Ease tangent as Autodesk's AnimX computes it (animx.cpp, _autoTangent with
// TangentType::AutoEase). With prevSlope and nextSlope the chords to the neighbours and
// f = (t − t_prev) / (t_next − t_prev) the key's place between them, the slope is
//   g = 0.5 + (f − 0.5)·(1 − c + 4c·(f − 0.5)²),  c = −0.5 (kEaseCoefficient),
//   s = (1 − g)·prevSlope + g·nextSlope,
// then clamped: 0 unless prevSlope and nextSlope have the same sign (AnimX's _SIGN counts 0 as
// positive, and a zero chord ends up at 0 through the clamp), otherwise limited to three times
// the smaller chord so the handles stay within the neighbours' value range. A key without two
// neighbours is flat (AnimX's flatTangent for end keys), as is a discontinuity (OpenUSD's Ts
// treats a dual-valued knot so). OpenUSD's Ts (knotData.cpp, _UpdateTangentAutoEase) states the
// same algorithm but uses c = +0.5; this follows AnimX, whose c gives the closer neighbour's
// chord the stronger weight.
double auto_ease_slope(const Neighbourhood& nb, std::size_t i) {
  const auto p = nb.prev(i);
  const auto q = nb.next(i);
  if (!p || !q || nb.discontinuous(i)) return 0.0;
  const double x = nb.t(i);
  const double prev_slope = *nb.chord_prev(i);
  const double next_slope = *nb.chord_next(i);
  const double prev3 = saturate(3.0 * prev_slope);
  const double next3 = saturate(3.0 * next_slope);
  double f = (x - p->t) / (q->t - p->t);
  if (!std::isfinite(f)) f = 0.5;
  f = std::clamp(f, 0.0, 1.0);
  constexpr double c = -0.5;
  const double u = f - 0.5;
  const double g = 0.5 + u * (1.0 - c + 4.0 * c * u * u);
  double slope = saturate((1.0 - g) * prev_slope + g * next_slope);
  const auto sign = [](double s) { return s < 0.0 ? -1 : 1; };
  if (sign(prev3) != sign(next3) || sign(slope) != sign(next3)) {
    slope = 0.0;
  } else if (next3 >= 0.0) {
    slope = std::min({slope, next3, prev3});
  } else {
    slope = std::max({slope, next3, prev3});
  }
  return slope;
}

// Fritsch–Carlson monotone slopes for every side, as the v1 hermite curve type computes them:
// the mean of the adjacent chord slopes, 0 at a local extremum, the one chord at an end (and on
// each side of a discontinuity); then per segment, with α and β the end slopes over the chord
// slope, both are set to 0 on a flat chord and scaled by 3/√(α² + β²) where α² + β² > 9.
// Scaling only shrinks slopes toward 0, so a later segment never undoes an earlier one.
struct MonotoneSlopes {
  std::vector<double> in, out;
};
MonotoneSlopes monotone_slopes(const Neighbourhood& nb) {
  const std::size_t n = nb.size();
  MonotoneSlopes m{std::vector<double>(n, 0.0), std::vector<double>(n, 0.0)};
  for (std::size_t i = 0; i < n; ++i) {
    const auto a = nb.chord_prev(i), b = nb.chord_next(i);
    if (!nb.discontinuous(i)) {
      m.in[i] = m.out[i] = monotone_start(a, b);
    } else {
      // Each side of a discontinuity is an end of its own run of keys.
      m.in[i] = monotone_start(a, a ? std::nullopt : b);
      m.out[i] = monotone_start(b ? std::nullopt : a, b);
    }
  }
  // The seam of a channel that cycles on both sides: key 0 and the last key are one point.
  const bool seam = nb.seam();
  const auto set_in = [&](std::size_t i, double s) {
    m.in[i] = s;
    if (!nb.discontinuous(i)) m.out[i] = s;
    if (seam && (i == 0 || i == n - 1)) {
      const std::size_t j = n - 1 - i;
      m.in[j] = s;
      if (!nb.discontinuous(j)) m.out[j] = s;
    }
  };
  const auto set_out = [&](std::size_t i, double s) {
    m.out[i] = s;
    if (!nb.discontinuous(i)) m.in[i] = s;
    if (seam && (i == 0 || i == n - 1)) {
      const std::size_t j = n - 1 - i;
      m.out[j] = s;
      if (!nb.discontinuous(j)) m.in[j] = s;
    }
  };
  // Segment k runs from key k to the next point of key k: key k+1, or key 0 one period on for
  // the wrap segment of a cyclic channel (at a seam the wrap segment is segment 0 again).
  const bool wrap_segment = n > 0 && nb.next(n - 1).has_value() && !seam;
  const std::size_t segments = n == 0 ? 0 : (wrap_segment ? n : n - 1);
  for (std::size_t k = 0; k < segments; ++k) {
    const std::size_t k1 = (k + 1) % n;
    if (const auto limited = monotone_limit(*nb.chord_next(k), m.out[k], m.in[k1])) {
      set_out(k, limited->out);
      set_in(k1, limited->in);
    }
  }
  return m;
}

ResolvedTangent resolve_side(const Neighbourhood& nb, const Tangent& tan, std::size_t i,
                             bool in_side, const MonotoneSlopes* mono) {
  const double third = saturate(nb.default_width(i, in_side));
  switch (tan.rule) {
    case TangentRule::given: {
      const double w =
          tan.width && std::isfinite(*tan.width) && *tan.width >= 0.0 ? *tan.width : third;
      return {saturate(tan.slope), w};
    }
    case TangentRule::flat: return {0.0, third};
    case TangentRule::linear: return {linear_slope(nb, i, in_side), third};
    case TangentRule::spline: return {spline_slope(nb, i, in_side), third};
    case TangentRule::auto_ease: return {auto_ease_slope(nb, i), third};
    case TangentRule::monotone: return {in_side ? mono->in[i] : mono->out[i], third};
    case TangentRule::automatic:
    case TangentRule::auto_clamped:
      // Resolved by blender_auto_handles; flat until then.
      return {0.0, third};
  }
  return {0.0, third};
}

}  // namespace

std::vector<ResolvedKey> resolve_tangents(const TangentInput& in) {
  const Neighbourhood nb(in);
  const std::size_t n = nb.size();
  const bool any_monotone = std::any_of(in.keys.begin(), in.keys.end(), [](const Key& k) {
    return k.in.rule == TangentRule::monotone || k.out.rule == TangentRule::monotone;
  });
  const std::optional<MonotoneSlopes> mono =
      any_monotone ? std::optional<MonotoneSlopes>(monotone_slopes(nb)) : std::nullopt;
  std::vector<ResolvedKey> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Key& k = in.keys[i];
    out[i].in = resolve_side(nb, k.in, i, true, mono ? &*mono : nullptr);
    out[i].out = resolve_side(nb, k.out, i, false, mono ? &*mono : nullptr);
  }
  blender_auto_handles(in, out);
  return out;
}

}  // namespace animcurve::detail
