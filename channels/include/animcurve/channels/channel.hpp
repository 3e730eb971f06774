// A channel: one animated value θ(t), built from a ChannelSpec into cubic Bézier segments in
// the (t, θ) plane with monotonic t(u), evaluated analytically in double precision. This is the
// authoring / reference side; the runtime Sampler is compiled from it.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <glm/vec2.hpp>

#include <animcurve/channels/channel_spec.hpp>
#include <animcurve/engine/bezier.hpp>
#include <animcurve/engine/continuity.hpp>
#include <animcurve/engine/easing.hpp>

namespace animcurve {

// How a segment's θ depends on t — the runtime reduces each kind to the fewest coefficients.
enum class SegmentKind : std::uint8_t {
  constant,       // θ = V0.θ on [t0, t1) (step)
  linear,         // straight: handles on the chord at thirds, t(u) linear
  hermite,        // cubic in t: handles at one third of the interval, t(u) linear, no inversion
  bezier,         // general parametric segment: t(u) must be inverted
  constant_next,  // θ = V0.θ at t0 and V3.θ after it (held-next): handles on the chord
  easing,         // θ = evaluate_easing(easing, t − t0, V0.θ, V3.θ − V0.θ, t1 − t0)
  // θ = (θ0 sin((1 − s)Ω) + θ1 sin(sΩ)) / sin Ω, s = (t − t0)/(t1 − t0), Ω = Segment::arc: one
  // component of a quaternion slerp (docs/channels.md, "Tracks"); handles on the chord
  slerp,
};

// The name of a segment kind as the scene format names the interpolation that builds it:
// "held" (constant), "linear", "hermite", "bezier", "held-next", "easing", "slerp".
std::string_view interpolation_name(SegmentKind kind);

struct Segment {
  SegmentKind kind = SegmentKind::bezier;
  // V0 = (t0, θ0), V3 = (t1, θ1); t(u) monotonic non-decreasing. θ1 may differ from the next
  // segment's θ0 (a dual-valued key); for constant, V3.θ = θ0.
  CubicBezier bezier;
  Easing easing{};   // SegmentKind::easing only
  double arc = 0.0;  // SegmentKind::slerp only: Ω in radians, 0 ≤ Ω ≤ π
  double t0() const { return bezier.v[0].x; }
  double t1() const { return bezier.v[3].x; }
};

// A monotonic-time repair made while building (reported, never silent).
struct Repair {
  enum class Kind : std::uint8_t {
    backward_handle,  // a handle pointing backwards in time, collapsed onto its key
    regressive,       // the segment left the monotonic region; widths changed by `mode`
    contained,        // contain mode: a handle wider than its interval, not regressive
  };
  std::size_t segment = 0;  // index into Channel::segments()
  Kind kind = Kind::regressive;
  RegressionMode mode = RegressionMode::keep_ratio;
  double old_l1 = 0, old_l2 = 0;  // normalised handle widths before
  double new_l1 = 0, new_l2 = 0;  // and after
};
// "backward-handle", "regressive", "contained": the kind as reports name it.
std::string_view to_string(Repair::Kind kind);

// θ and its first two time derivatives at one time.
struct Evaluation {
  double value = 0.0;
  double slope = 0.0;      // dθ/dt (±infinity at a vertical tangent, never NaN)
  double curvature = 0.0;  // d²θ/dt² (±infinity at a vertical tangent, never NaN)
};

// One knot of the built channel model: a key with the interpolation of the segment it starts
// and its tangent handles, whatever form the channel was authored in (docs/channels.md, "The
// channel model"). The knots are the segments' joints: knot i starts segments()[i], the last
// knot ends the last segment (for a wrapped channel it is the closing phantom of the first key,
// one period later); a one-point channel has a single knot and no segment.
struct Knot {
  double t = 0.0;
  double value = 0.0;     // θ at the knot and leaving it
  double value_in = 0.0;  // θ arriving from the segment before: ≠ value for a dual-valued key
  // The kind of the segment this knot starts; empty for the last knot.
  std::optional<SegmentKind> next;
  // The ends of the knot's tangent handles (the inner Bézier control points of the segments
  // arriving and leaving, as built, after repairs), where the authoring form edits tangents
  // by handles: the Bézier and Hermite segments of key-form channels and of bezier and hermite
  // curves. Empty elsewhere: a catmull-rom's or B-spline's inner control points are derived.
  std::optional<glm::dvec2> in_handle, out_handle;
  glm::dvec2 position() const { return {t, value}; }
};

// θ, dθ/dt, d²θ/dt² of one segment at a time t in [t0(), t1()] (clamped), as Channel evaluates
// it inside its keyed range: for drawing the segments that are no cubic in (t, θ) — easing,
// slerp — point by point.
Evaluation evaluate_segment(const Segment& segment, double t);

struct ChannelBuild;

class Channel {
 public:
  // Validates the spec and builds the segments. Never throws for bad input.
  static ChannelBuild build(const ChannelSpec& spec);

  const std::string& name() const { return name_; }
  // The authoring form, kept for what is about authoring only (labels, which points a plot
  // draws as control points): everything evaluated or drawn as the curve reads the model —
  // knots(), segments(), the extrapolation slopes and the time map.
  // The curve type (bezier for a key-form channel, whose segments each have their own kind).
  CurveType curve() const { return curve_; }
  // Built from keys (ChannelSpec::keys) rather than curve + points.
  bool key_form() const { return key_form_; }
  // The authoring points are de Boor control points the curve does not pass through (a
  // B-spline): plots draw, and reports count, them instead of the keys.
  bool control_points() const { return !key_form_ && curve_ == CurveType::b_spline; }
  bool wraps() const { return wrap_; }
  double period() const { return period_; }
  Extrapolation pre() const { return pre_; }
  Extrapolation post() const { return post_; }

  // The segments in time order, contiguous: segments()[i].t1() == segments()[i+1].t0().
  // Empty for a one-point (constant) channel. For a wrapped channel they cover exactly one
  // period [start(), start() + period()].
  std::span<const Segment> segments() const { return segments_; }
  // The model's knots: the segments' joints with their values, kinds and handles (see Knot).
  std::span<const Knot> knots() const { return knots_; }
  // Whether segments()[i]'s inner control points are tangent handles (Knot::out_handle).
  bool has_handles(std::size_t segment) const { return knots_[segment].out_handle.has_value(); }
  // The slopes of linear extrapolation before start() and after end(), computed at build for
  // every channel (the tangent at the first / last key, 0 where it is vertical or θ holds); used
  // where pre() / post() is linear.
  double pre_slope() const { return pre_slope_; }
  double post_slope() const { return post_slope_; }
  // The time range the segments cover (start() == end() for a constant channel).
  double start() const { return start_; }
  double end() const { return end_; }

  // The control points as used: the spec's points less a dropped closing key, with repaired
  // bezier handles. For interpolating curves these are the keys.
  std::span<const glm::dvec2> points() const { return points_; }
  // The keys: the points the curve passes through, in time order.
  std::span<const glm::dvec2> keys() const { return keys_; }
  // Phantom keys used to close a wrapped curve (drawn faded in plots). Empty when open.
  std::span<const glm::dvec2> phantoms() const { return phantoms_; }
  // Repairs made while building.
  std::span<const Repair> repairs() const { return repairs_; }
  // The closing key dropped from a wrapped channel's points (last point at t0 + L).
  const std::optional<glm::dvec2>& dropped_closing_key() const { return dropped_closing_key_; }

  // θ(t) for any finite t: exact at keys of interpolating curves, never NaN from finite input.
  double value(double t) const { return evaluate(t).value; }
  // θ, dθ/dt, d²θ/dt² at t; at a joint the segment starting at t is used (right limits).
  Evaluation evaluate(double t) const;
  // The same with left limits at joints (the segment ending at t). Used for seam analysis.
  Evaluation evaluate_left(double t) const;

  // Maps any time to the time inside [start(), end()] whose value it takes, and the θ offset to
  // add (cycle-offset); `inside` is false when extrapolation (hold/linear) applies instead.
  struct TimeMap {
    double local_t = 0.0;
    double value_offset = 0.0;
    bool mirrored = false;  // oscillate: slope changes sign
    // inside, or before / after where hold or linear extrapolation applies
    using Region = TimeRegion;
    Region region = Region::inside;
  };
  TimeMap map_time(double t) const;

  // The length the channel repeats with: period() when it wraps, end() − start() otherwise.
  double repetition_length() const { return wrap_ ? period_ : end_ - start_; }
  // Repetition k (k ≠ 0, negative before start()) of the keyed range, the times from start() +
  // k·L to start() + (k + 1)·L (L = repetition_length()), as map_time maps them: a time x of the
  // keyed range (a key, a control point) appears there at time(x), with the value θ(x) +
  // value_offset. `repeats` is false where hold or linear extrapolation applies instead, and for
  // a constant channel.
  struct Repetition {
    double shift = 0.0;
    double value_offset = 0.0;
    bool mirrored = false;  // oscillate: the repetition runs backwards
    bool repeats = false;
    double time(double x) const { return mirrored ? shift - x : shift + x; }
  };
  Repetition repetition(double k) const;

 private:
  Evaluation evaluate_sided(double t, bool left) const;
  // map_time with left limits: a time on a repetition boundary maps to the end of the
  // repetition before it.
  TimeMap map_time_sided(double t, bool left) const;
  Evaluation evaluate_segment(std::size_t index, double t) const;

  std::string name_;
  CurveType curve_ = CurveType::linear;
  bool wrap_ = false;
  double period_ = 1.0;
  Extrapolation pre_ = Extrapolation::hold;
  Extrapolation post_ = Extrapolation::hold;
  double start_ = 0.0, end_ = 0.0;
  double constant_value_ = 0.0;  // the value of a one-point channel
  double end_value_ = 0.0;       // θ at end(): the last key's (for step, not the segment's)
  bool key_form_ = false;
  double pre_slope_ = 0.0, post_slope_ = 0.0;
  std::vector<Segment> segments_;
  std::vector<Knot> knots_;
  std::vector<glm::dvec2> points_;
  std::vector<glm::dvec2> keys_;
  std::vector<glm::dvec2> phantoms_;
  std::vector<Repair> repairs_;
  std::optional<glm::dvec2> dropped_closing_key_;

  friend class ChannelBuilder;
};

// What a channel is made of, as every report, plot and binding names it: its curve type
// (to_string(CurveType)), or "keys" for a key-form channel, whose segments each have their own
// kind (curve() says bezier there, which would misname a linear or held key).
std::string_view curve_label(const Channel& channel);

// The outcome of building: a channel, or the located errors that prevented it.
struct ChannelBuild {
  std::optional<Channel> channel;
  std::vector<SpecError> errors;
  bool ok() const { return channel.has_value(); }
};

// The loop seam of a scene played as a loop over [0, L): the left limits of θ, θ', θ'' as
// t → L versus the values at t = 0.
struct SeamReport {
  Continuity continuity = Continuity::C2;  // discontinuous, C0, C1 or C2 (never G1)
  double value_jump = 0.0;
  double slope_jump = 0.0;
  double curvature_jump = 0.0;
};
SeamReport analyze_loop_seam(const Channel& channel, double length, double tol = 1e-6);
// The seam between a left side `l` (θ, θ', θ'' arriving) and a right side `r` (leaving): the
// jumps r − l (0 where the two agree within `tol`, so rounding noise is no jump) and the
// continuity class, which is classify_joint's (engine/continuity.hpp) for
// the curve (t, θ(t)) joined to itself — θ, θ' and θ'' each agreeing by nearly_equal within
// `tol` — with its G1 reported as C0 (a graph cannot turn without a slope jump).
// analyze_loop_seam is this at t = length (left) and t = 0 (right).
SeamReport classify_seam(const Evaluation& l, const Evaluation& r, double tol = 1e-6);

// The index of the first channel named `name`, if any.
std::optional<std::size_t> find_channel(std::span<const Channel> channels, std::string_view name);
// The message for a name find_channel did not find: "the scene has no channel 'NAME'; did you
// mean 'X'? (it has: A, B, ...)", with the closest name when one is close and up to 20 names.
std::string unknown_channel_message(std::span<const Channel> channels, std::string_view name);

// The monotonic-time test of a segment (HandleWidths, handle_widths, is_regressive) is
// engine's, declared in <animcurve/engine/bezier.hpp>.

}  // namespace animcurve
