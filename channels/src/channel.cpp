// Evaluation of θ(t): time mapping (wrapping, extrapolation; the map itself is time_map.hpp,
// shared with the Sampler), the segment search, the exact inversion of t(u) and the time
// derivatives dθ/dt, d²θ/dt².
#include <algorithm>
#include <cmath>
#include <limits>

#include <animcurve/channels/channel.hpp>

#include "saturate.hpp"
#include "slerp.hpp"
#include "time_map.hpp"

namespace animcurve {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// dθ/dt and d²θ/dt² from the u-derivatives; ±infinity (never NaN) where t'(u) = 0.
void time_derivatives(glm::dvec2 d1, glm::dvec2 d2, glm::dvec2 d3, Evaluation& e) {
  if (d1.x > 0.0) {
    e.slope = d1.y / d1.x;
    e.curvature = (d2.y * d1.x - d1.y * d2.x) / (d1.x * d1.x * d1.x);
    if (!std::isfinite(e.slope)) e.slope = std::copysign(kInf, d1.y);
    if (std::isnan(e.curvature)) e.curvature = 0.0;
    return;
  }
  // t'(u) = 0: a vertical tangent when θ'(u) ≠ 0, otherwise a zero-length handle (cusp-like
  // stationary point) whose tangent direction comes from the next non-vanishing derivative.
  if (d1.y != 0.0) {
    e.slope = std::copysign(kInf, d1.y);
    e.curvature = std::copysign(kInf, d2.x != 0.0 ? -d1.y * d2.x : d1.y);
    return;
  }
  if (d2.x != 0.0) {
    // Near u0: t − t0 ∝ δ², θ − θ0 = s (t − t0) + c δ³: the slope is s and the curvature is
    // infinite unless the cubic term vanishes. (t''(u0) < 0 at the end of a segment: the curve
    // arrives at its key with zero velocity from below.)
    e.slope = d2.y / d2.x;
    const double c = d3.y - e.slope * d3.x;
    e.curvature = c == 0.0 ? 0.0 : std::copysign(kInf, c);
    return;
  }
  if (d3.x != 0.0) {
    e.slope = d3.y / d3.x;
    e.curvature = 0.0;
    return;
  }
  e.slope = d2.y != 0.0 ? std::copysign(kInf, d2.y) : 0.0;
  e.curvature = 0.0;
}

// Values beyond the double range (cycle-offset or linear ramps at huge times) saturate at the
// largest finite double of their sign: never infinity, never NaN.
using detail::saturate;

}  // namespace

Evaluation Channel::evaluate_segment(std::size_t index, double t) const {
  return animcurve::evaluate_segment(segments_[index], t);
}

Evaluation evaluate_segment(const Segment& s, double t) {
  const CubicBezier& b = s.bezier;
  Evaluation e;
  if (s.kind == SegmentKind::constant) {
    e.value = b.v[0].y;
    return e;
  }
  if (s.kind == SegmentKind::constant_next) {
    e.value = t <= b.v[0].x ? b.v[0].y : b.v[3].y;
    return e;
  }
  if (s.kind == SegmentKind::easing) {
    const double duration = b.v[3].x - b.v[0].x;
    const double x = std::clamp(t - b.v[0].x, 0.0, duration);
    const EasingValue v = evaluate_easing(s.easing, x, b.v[0].y, b.v[3].y - b.v[0].y, duration);
    e.value = x <= 0.0 ? b.v[0].y : (x >= duration ? b.v[3].y : v.value);
    e.slope = v.d1;
    e.curvature = v.d2;
    return e;
  }
  if (s.kind == SegmentKind::slerp) {
    const double h = b.v[3].x - b.v[0].x;
    double u = std::clamp((t - b.v[0].x) / h, 0.0, 1.0);
    if (t <= b.v[0].x) u = 0.0;
    if (t >= b.v[3].x) u = 1.0;
    const detail::SlerpValue v = detail::slerp_component(b.v[0].y, b.v[3].y, s.arc, u);
    e.value = v.value;
    e.slope = v.d1 / h;
    e.curvature = v.d2 / (h * h);
    return e;
  }
  double u;
  if (s.kind == SegmentKind::bezier) {
    u = solve_time(b, t);
  } else {
    u = std::clamp((t - b.v[0].x) / (b.v[3].x - b.v[0].x), 0.0, 1.0);
    if (t <= b.v[0].x) u = 0.0;
    if (t >= b.v[3].x) u = 1.0;
  }
  if (u == 0.0)
    e.value = b.v[0].y;
  else if (u == 1.0)
    e.value = b.v[3].y;
  else
    e.value = bezier_coordinate(b.v[0].y, b.v[1].y, b.v[2].y, b.v[3].y, u);
  time_derivatives(b.d1(u), b.d2(u), b.d3(), e);
  return e;
}

std::string_view to_string(Repair::Kind kind) {
  switch (kind) {
    case Repair::Kind::backward_handle: return "backward-handle";
    case Repair::Kind::regressive: return "regressive";
    case Repair::Kind::contained: return "contained";
  }
  return "regressive";
}

std::string_view interpolation_name(SegmentKind kind) {
  switch (kind) {
    case SegmentKind::constant: return "held";
    case SegmentKind::linear: return "linear";
    case SegmentKind::hermite: return "hermite";
    case SegmentKind::bezier: return "bezier";
    case SegmentKind::constant_next: return "held-next";
    case SegmentKind::easing: return "easing";
    case SegmentKind::slerp: return "slerp";
  }
  return "bezier";
}

std::string_view curve_label(const Channel& channel) {
  return channel.key_form() ? std::string_view("keys") : to_string(channel.curve());
}

Channel::TimeMap Channel::map_time(double t) const { return map_time_sided(t, false); }

Channel::TimeMap Channel::map_time_sided(double t, bool left) const {
  TimeMap m;
  m.local_t = t;
  if (segments_.empty()) {
    m.local_t = start_;
    return m;
  }
  // The one time map (time_map.hpp), shared with the Sampler's replay.
  detail::TimeSpan span{start_, end_, 0.0, 0.0, pre_, post_};
  if (wrap_) {
    span.period = period_;
    span.inv_period = 1.0 / period_;
  }
  const detail::MappedTime mapped = detail::map_time(span, t, left);
  m.local_t = mapped.local;
  m.mirrored = mapped.mirrored;
  m.region = mapped.region;
  if (mapped.offset) {
    const double rise = end_value_ - segments_.front().bezier.v[0].y;
    m.value_offset = rise == 0.0 ? 0.0 : saturate(mapped.cycles * rise);
  }
  return m;
}

Channel::Repetition Channel::repetition(double k) const {
  Repetition r;
  const double length = repetition_length();
  if (segments_.empty() || !(length > 0)) return r;
  // The map of the repetition's middle, away from its ends where rounding could land a time in
  // the repetition next to it.
  const double middle = start_ + (k + 0.5) * length;
  const TimeMap m = map_time(middle);
  r.repeats = m.region == TimeMap::Region::inside;
  r.mirrored = m.mirrored;
  r.value_offset = m.value_offset;
  r.shift = m.mirrored ? middle + m.local_t : middle - m.local_t;
  return r;
}

Evaluation Channel::evaluate(double t) const { return evaluate_sided(t, false); }
Evaluation Channel::evaluate_left(double t) const { return evaluate_sided(t, true); }

Evaluation Channel::evaluate_sided(double t, bool left) const {
  Evaluation e;
  // Outside the keyed range with linear extrapolation: the line along the model's slope.
  const auto extrapolate = [&](bool before, double edge_value) {
    e.value = edge_value;
    const double slope = before ? pre_slope_ : post_slope_;
    if ((before ? pre_ : post_) == Extrapolation::linear && slope != 0.0) {
      e.slope = slope;
      e.value = saturate(edge_value + slope * (t - (before ? start_ : end_)));
    }
    return e;
  };
  if (segments_.empty()) {
    const bool before = left ? t <= start_ : t < start_;
    if (before || t > end_) return extrapolate(before, constant_value_);
    e.value = constant_value_;
    return e;
  }
  const TimeMap m = map_time_sided(t, left);
  if (m.region != TimeMap::Region::inside) {
    const bool before = m.region == TimeMap::Region::before;
    return extrapolate(before, before ? segments_.front().bezier.v[0].y : end_value_);
  }
  const bool side_left = left != m.mirrored;
  const double lt = m.local_t;
  if (!wrap_ && !side_left && lt >= end_) {
    // The last key: its own value (for step, θ_n rather than the last segment's θ_{n−1}).
    e = evaluate_segment(segments_.size() - 1, end_);
    e.value = end_value_;
  } else {
    // Right limits: the segment starting at or before lt; left limits: the one ending at lt.
    const auto first_after =
        side_left ? std::partition_point(segments_.begin(), segments_.end(),
                                         [lt](const Segment& s) { return s.t0() < lt; })
                  : std::partition_point(segments_.begin(), segments_.end(),
                                         [lt](const Segment& s) { return s.t0() <= lt; });
    const std::size_t index = first_after == segments_.begin()
                                  ? 0
                                  : static_cast<std::size_t>(first_after - segments_.begin()) - 1;
    e = evaluate_segment(index, lt);
  }
  e.value = saturate(e.value + m.value_offset);
  if (m.mirrored) e.slope = -e.slope;
  // Control values near the double limit overflow the u-derivatives (inf − inf): the time
  // derivatives are then indeterminate, reported as 0 rather than NaN.
  if (std::isnan(e.slope)) e.slope = 0.0;
  if (std::isnan(e.curvature)) e.curvature = 0.0;
  return e;
}

namespace {

// right − left, or 0 where the two agree within the seam's tolerance (the rule that classifies
// the seam): a C2 seam then reports no jump instead of rounding noise such as -9.09495e-13.
double jump(double left, double right, double tol) {
  if (left == right || nearly_equal(left, right, tol)) return 0.0;
  const double d = right - left;
  return std::isnan(d) ? 0.0 : d;
}

}  // namespace

SeamReport analyze_loop_seam(const Channel& channel, double length, double tol) {
  return classify_seam(channel.evaluate_left(length), channel.evaluate(0.0), tol);
}

SeamReport classify_seam(const Evaluation& l, const Evaluation& r, double tol) {
  SeamReport s;
  s.value_jump = jump(l.value, r.value, tol);
  s.slope_jump = jump(l.slope, r.slope, tol);
  s.curvature_jump = jump(l.curvature, r.curvature, tol);
  // The seam is a joint of the curve (t, θ(t)) with itself, each side in its own local time:
  // position (0, θ), velocity (1, θ'), acceleration (0, θ''). The joint's rule then compares
  // θ, θ' and θ'' each relative to max(1, |l|, |r|). A graph of θ(t) that turns the same way on
  // both sides has the same slope, so the joint's G1 — a slope difference within the rule for
  // directions but not for velocities — is a kink here: C0.
  const JointReport joint = classify_joint({0.0, l.value}, {1.0, l.slope}, {0.0, l.curvature},
                                           {0.0, r.value}, {1.0, r.slope}, {0.0, r.curvature}, tol);
  s.continuity = joint.continuity == Continuity::G1 ? Continuity::C0 : joint.continuity;
  return s;
}

}  // namespace animcurve
