// Channel::build — validates a ChannelSpec and turns every curve type into cubic Bézier
// segments in the (t, θ) plane (docs/channels.md), closing wrapped curves with phantom keys and
// making every segment's t(u) monotonic.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <animcurve/channels/channel.hpp>
#include <animcurve/engine/number.hpp>
#include <animcurve/engine/tridiagonal.hpp>

#include "monotone.hpp"
#include "regression.hpp"
#include "saturate.hpp"
#include "slerp.hpp"
#include "tangents.hpp"

namespace animcurve {
namespace {

using glm::dvec2;

std::string number(double x) {
  // The shortest text that reads back to x, so messages show the value as written.
  return format_number(x);
}

std::string pointer(std::string_view member, std::size_t index) {
  // Appended piece by piece: GCC 12 at -O3 warns falsely (-Wrestrict) on "/" + std::string.
  std::string p(1, '/');
  p.append(member).append(1, '/').append(std::to_string(index));
  return p;
}

// The exact path's numeric domain (docs/channels.md, "Numeric domain"): every input time, value
// and period within ±kMaxInput, so that no sum of a few of them (phantom keys t ± L, handles,
// reflected Catmull-Rom ends, u-derivatives 3·(differences)) can overflow; and every built
// control coordinate within ±kMaxBuilt (slopes × key spacing, handles of given widths).
constexpr double kMaxInput = 1e300;
constexpr double kMaxBuilt = 1e302;
// The largest slerp arc Ω: sin Ω ≥ 1e-9, so the slerp weights stay below 1e9.
constexpr double kMaxArc = 3.141592652589793;

// "the keys cannot be told apart": keys closer than the resolution of double at their time.
std::string resolution_note(double t) {
  const double ulp = std::nextafter(std::abs(t), INFINITY) - std::abs(t);
  return " (keys closer than " + format_number(ulp) +
         ", the resolution of double precision at "
         "t = " +
         format_number(t) + ", cannot be resolved)";
}

// A wrapped channel closes with a segment from its last key to its first key one period later:
// that phantom key must land after the last key in double precision, or the closing segment
// would have no length (a period below the time resolution at the keys). "" when it does.
std::string closing_problem(double first, double last, double period) {
  const double phantom = first + period;
  if (phantom > last) return {};
  const double ulp = std::nextafter(std::abs(first), INFINITY) - std::abs(first);
  return "the period " + format_number(period) +
         " cannot be resolved in double precision at "
         "t = " +
         format_number(first) + " (resolution " + format_number(ulp) +
         "): the first "
         "key one period later, t = " +
         format_number(phantom) +
         ", is not after the last key "
         "at t = " +
         format_number(last);
}

// Straight segment from a to b: handles on the chord at thirds, so t(u) is linear.
CubicBezier straight(dvec2 a, dvec2 b) {
  const dvec2 d = (b - a) / 3.0;
  return {{a, a + d, b - d, b}};
}

// Cubic Hermite in t from (a, slope ma) to (b, slope mb): handles at one third of the interval.
CubicBezier hermite_in_t(dvec2 a, double ma, dvec2 b, double mb) {
  const double h = (b.x - a.x) / 3.0;
  return {{a, {a.x + h, a.y + ma * h}, {b.x - h, b.y - mb * h}, b}};
}

}  // namespace

class ChannelBuilder {
 public:
  explicit ChannelBuilder(const ChannelSpec& spec) : spec_(spec) {}

  ChannelBuild run() {
    ChannelBuild out;
    if (spec_.key_form()) return run_keys(out);
    validate_points();
    if (!errors_.empty()) return fail(out);
    pts_ = spec_.points;
    if (spec_.wrap && closing_key(authoring_keys())) drop_closing_point();
    if (!errors_.empty()) return fail(out);
    check_times(authoring_keys());
    if (!errors_.empty()) return fail(out);

    c_.name_ = spec_.name;
    c_.curve_ = spec_.curve;
    c_.wrap_ = spec_.wrap;
    c_.period_ = spec_.period;
    c_.pre_ = spec_.pre;
    c_.post_ = spec_.post;

    if (pts_.size() == 1) {
      c_.start_ = c_.end_ = pts_[0].x;
      c_.constant_value_ = pts_[0].y;
      c_.points_ = pts_;
      c_.keys_ = pts_;
      return finish(out);
    }
    switch (spec_.curve) {
      case CurveType::linear: build_linear(SegmentKind::linear); break;
      case CurveType::step: build_linear(SegmentKind::constant); break;
      case CurveType::bezier: build_bezier(); break;
      case CurveType::b_spline: build_bspline(); break;
      case CurveType::catmull_rom: build_catmull_rom(); break;
      case CurveType::c2_interpolating: build_c2(); break;
      case CurveType::hermite: build_hermite(); break;
    }
    repair();
    if (errors_.empty()) check_built_range();
    if (!errors_.empty()) return fail(out);
    seal();
    return finish(out);
  }

 private:
  ChannelBuild& fail(ChannelBuild& out) {
    out.errors = std::move(errors_);
    return out;
  }
  ChannelBuild& finish(ChannelBuild& out) {
    if (!spec_.key_form()) edge_extrapolation_slopes();
    derive_knots();
    out.channel = std::move(c_);
    return out;
  }

  // The slopes of linear extrapolation of a point-form curve: its tangent at the end keys, as
  // the end segments give it (flat for step, whose segments are constant; 0 where vertical).
  void edge_extrapolation_slopes() {
    const auto& segs = c_.segments_;
    if (segs.empty()) return;
    const auto finite = [](double slope) { return std::isfinite(slope) ? slope : 0.0; };
    c_.pre_slope_ = finite(evaluate_segment(segs.front(), c_.start_).slope);
    c_.post_slope_ = finite(evaluate_segment(segs.back(), c_.end_).slope);
  }

  // The model's knots, derived from the built segments once for both authoring forms
  // (docs/channels.md, "The channel model").
  void derive_knots() {
    const auto& segs = c_.segments_;
    if (segs.empty()) {
      c_.knots_.push_back({c_.start_, c_.constant_value_, c_.constant_value_, {}, {}, {}});
      return;
    }
    // Tangent handles are authored where the form edits them: key-form Bézier and Hermite
    // segments, bezier and hermite curves; other curves' inner control points are derived.
    const bool authored =
        spec_.key_form() || spec_.curve == CurveType::bezier || spec_.curve == CurveType::hermite;
    const auto handles = [&](const Segment& seg) {
      return authored && (seg.kind == SegmentKind::bezier || seg.kind == SegmentKind::hermite);
    };
    for (std::size_t i = 0; i <= segs.size(); ++i) {
      Knot k;
      if (i < segs.size()) {
        k.t = segs[i].t0();
        k.value = segs[i].bezier.v[0].y;
        k.next = segs[i].kind;
        if (handles(segs[i])) k.out_handle = segs[i].bezier.v[1];
      } else {
        k.t = c_.end_;
        k.value = c_.end_value_;
      }
      // θ arriving is the segment's V3.θ (a held segment's own value: Segment).
      k.value_in = i > 0 ? segs[i - 1].bezier.v[3].y : k.value;
      if (i > 0 && handles(segs[i - 1])) k.in_handle = segs[i - 1].bezier.v[2];
      c_.knots_.push_back(k);
    }
  }
  void error(ErrorKind kind, std::string where, std::string message) {
    errors_.push_back({kind, std::move(where), std::move(message)});
  }

  // --- key-form channels (docs/channels.md, "Keys") --------------------------------------

  ChannelBuild& run_keys(ChannelBuild& out) {
    validate_keys();
    if (!errors_.empty()) return fail(out);
    keys_ = spec_.keys;
    if (spec_.wrap && closing_key(authoring_keys())) drop_closing_key();
    if (!errors_.empty()) return fail(out);
    check_times(authoring_keys());
    if (!errors_.empty()) return fail(out);

    c_.name_ = spec_.name;
    c_.curve_ = CurveType::bezier;
    c_.key_form_ = true;
    c_.wrap_ = spec_.wrap;
    c_.period_ = spec_.period;
    c_.pre_ = spec_.pre;
    c_.post_ = spec_.post;
    for (const Key& k : keys_) c_.keys_.push_back({k.t, k.v});
    c_.points_ = c_.keys_;

    detail::TangentInput in;
    in.keys = keys_;
    in.pre = spec_.pre;
    in.post = spec_.post;
    in.smoothing = spec_.smoothing;
    const auto cycles = [](Extrapolation e) {
      return e == Extrapolation::cycle || e == Extrapolation::cycle_offset;
    };
    if (spec_.wrap) {
      in.cyclic = true;
      in.period = spec_.period;
    } else if (keys_.size() > 1 && cycles(spec_.pre) && cycles(spec_.post)) {
      in.cyclic = true;
      in.period = keys_.back().t - keys_.front().t;
      if (spec_.pre == Extrapolation::cycle_offset && spec_.post == Extrapolation::cycle_offset) {
        in.value_shift = keys_.back().v - keys_.front().v;
      }
    }
    tangents_ = detail::resolve_tangents(in);
    extrapolation_slopes();

    if (keys_.size() == 1) {
      c_.start_ = c_.end_ = keys_[0].t;
      c_.constant_value_ = keys_[0].v;
      return finish(out);
    }
    const std::size_t n = keys_.size();
    const std::size_t segments = spec_.wrap ? n : n - 1;
    for (std::size_t i = 0; i < segments; ++i) build_key_segment(i);
    if (spec_.wrap) {
      c_.phantoms_ = {c_.keys_.back() - shift(), c_.keys_.front() + shift()};
    }
    repair();
    if (errors_.empty()) check_built_range();
    if (!errors_.empty()) return fail(out);
    c_.start_ = c_.segments_.front().t0();
    c_.end_ = c_.segments_.back().t1();
    c_.end_value_ = spec_.wrap ? keys_.front().v : keys_.back().v;
    return finish(out);
  }

  // A finite input number beyond the exact path's domain.
  void in_domain(const std::string& where, const char* what, double x) {
    if (std::isfinite(x) && !(std::abs(x) <= kMaxInput)) {
      error(ErrorKind::range, where,
            std::string(what) + " = " + number(x) + " is beyond ±" + number(kMaxInput) +
                ", the range evaluated in double precision without overflow (docs/"
                "channels.md, \"Numeric domain\")");
    }
  }
  void period_in_domain() {
    if (spec_.wrap && std::isfinite(spec_.period) && spec_.period > kMaxInput) {
      error(ErrorKind::range, "/wrap",
            "the period (the animation length) " + number(spec_.period) + " is beyond " +
                number(kMaxInput) +
                ", the range evaluated in double precision without overflow (docs/"
                "channels.md, \"Numeric domain\")");
    }
  }

  bool finite_number(const std::string& where, const char* what, double x) {
    if (std::isfinite(x)) return true;
    error(ErrorKind::range, where,
          std::string(what) + " = " + number(x) + " is not a finite number");
    return false;
  }
  // An input coordinate (a key's or point's t or value): finite and within the domain.
  void input(const std::string& where, const char* what, double x) {
    if (finite_number(where, what, x)) in_domain(where, what, x);
  }
  // Wrapping's period, for both authoring forms.
  void validate_wrap() {
    if (spec_.wrap && !(std::isfinite(spec_.period) && spec_.period > 0.0)) {
      error(
          ErrorKind::range, "/wrap",
          "wrapping needs a finite period (the animation length) > 0, got " + number(spec_.period));
    }
    period_in_domain();
  }

  // Every built control coordinate finite and within ±kMaxBuilt: given slopes or handle widths
  // that are too steep for the key spacing (slope × spacing) would overflow the evaluation.
  void check_built_range() {
    for (std::size_t s = 0; s < c_.segments_.size(); ++s) {
      const Segment& seg = c_.segments_[s];
      for (const dvec2& v : seg.bezier.v) {
        if (std::abs(v.x) <= kMaxBuilt && std::abs(v.y) <= kMaxBuilt) continue;
        const std::size_t at =
            source_[s] + (spec_.curve == CurveType::bezier && !spec_.key_form() ? 1 : 0);
        error(ErrorKind::range,
              spec_.key_form() ? pointer("keys", source_[s]) : pointer("points", at),
              "segment " + std::to_string(s) + " (t = " + number(seg.t0()) + " to " +
                  number(seg.t1()) + ") has a control point at (" + number(v.x) + ", " +
                  number(v.y) + "), beyond ±" + number(kMaxBuilt) +
                  ": its slopes or handles are too steep for the key spacing to be evaluated "
                  "in double precision (docs/channels.md, \"Numeric domain\")");
        break;
      }
    }
  }

  void validate_keys() {
    if (!spec_.points.empty()) {
      error(ErrorKind::conflict, "",
            "a channel has either points (with a curve type) or keys, not both");
    }
    if (!(std::isfinite(spec_.fps) && spec_.fps > 0.0)) {
      error(ErrorKind::range, "", "fps = " + number(spec_.fps) + " must be a finite number > 0");
    }
    validate_wrap();
    for (std::size_t i = 0; i < spec_.keys.size(); ++i) {
      const Key& k = spec_.keys[i];
      const std::string at = pointer("keys", i);
      auto finite = [&](const char* member, double x) {
        return finite_number(at + "/" + member, member, x);
      };
      input(at + "/t", "t", k.t);
      input(at + "/v", "v", k.v);
      if (k.v_in) {
        input(at + "/v_in", "v_in", *k.v_in);
        if (i == 0 && !spec_.wrap) {
          error(ErrorKind::conflict, at + "/v_in",
                "the first key of a channel that does not wrap has no segment "
                "arriving at it; v_in is allowed on its other keys, or on the "
                "first key when the channel wraps");
        }
      }
      const std::pair<const char*, const Tangent*> sides[] = {{"in", &k.in}, {"out", &k.out}};
      for (const auto& [side, tangent] : sides) {
        if (tangent->rule != TangentRule::given) continue;
        if (!std::isfinite(tangent->slope)) {
          error(ErrorKind::range, at + "/" + side + "/slope",
                "slope = " + number(tangent->slope) + " is not a finite number");
        }
        if (tangent->width && !(std::isfinite(*tangent->width) && *tangent->width >= 0.0)) {
          error(ErrorKind::range, at + "/" + side + "/width",
                "width = " + number(*tangent->width) + " must be a finite number ≥ 0 (seconds)");
        }
      }
      if (k.interp == Interp::slerp && !(k.arc >= 0.0 && k.arc <= kMaxArc)) {
        error(ErrorKind::range, at + "/arc",
              "arc = " + number(k.arc) + " must be an angle from 0 to " + number(kMaxArc) +
                  " radians (within 1e-9 of π the two ends of "
                  "a slerp are opposite and the arc between them has no "
                  "direction)");
      }
      if (is_easing(k.interp)) {
        if (k.interp == Interp::back) finite("back", k.back);
        if (k.interp == Interp::elastic) {
          if (finite("amplitude", k.amplitude) && k.amplitude < 0.0) {
            error(ErrorKind::range, at + "/amplitude",
                  "amplitude = " + number(k.amplitude) + " must be ≥ 0");
          }
          if (k.period && !(std::isfinite(*k.period) && *k.period > 0.0)) {
            error(ErrorKind::range, at + "/period",
                  "period = " + number(*k.period) + " must be a finite number > 0 (seconds)");
          }
        }
      }
    }
  }

  // The keys as the order and closing-key rules see them, whatever the authoring form: a
  // key-form channel's keys, a point-form channel's points that are keys (key_indices), each
  // with where its t and value are in the spec.
  struct AuthoringKey {
    double t, v;
    std::string at_t, at_v;
  };
  std::vector<AuthoringKey> authoring_keys() const {
    std::vector<AuthoringKey> keys;
    if (spec_.key_form()) {
      for (std::size_t i = 0; i < keys_.size(); ++i) {
        const std::string at = pointer("keys", i);
        keys.push_back({keys_[i].t, keys_[i].v, at + "/t", at + "/v"});
      }
    } else {
      for (std::size_t i : key_indices()) {
        keys.push_back({pts_[i].x, pts_[i].y, pointer("points", i), pointer("points", i)});
      }
    }
    return keys;
  }
  const char* value_symbol() const { return spec_.key_form() ? "v" : "θ"; }

  // A wrapped channel's last key at exactly t0 + L is the closing key (docs/channels.md,
  // "Wrapping"): true when it repeats the first value and is to be dropped, an error when it
  // does not.
  bool closing_key(const std::vector<AuthoringKey>& keys) {
    if (keys.size() < 2) return false;
    const double L = spec_.period;
    const AuthoringKey& first = keys.front();
    const AuthoringKey& last = keys.back();
    const double scale = std::max({1.0, std::abs(first.t), std::abs(L)});
    if (std::abs(last.t - (first.t + L)) > 1e-12 * scale) return false;
    const double vscale = std::max({1.0, std::abs(first.v), std::abs(last.v)});
    if (std::abs(last.v - first.v) > 1e-12 * vscale) {
      const std::string v = value_symbol();
      error(ErrorKind::mismatch, last.at_v,
            "the closing key at t = " + number(last.t) + " (first t + duration) has " + v + " = " +
                number(last.v) + " but the first key has " + v + " = " + number(first.v) +
                "; a wrapped channel's closing key must repeat the first value");
      return false;
    }
    c_.dropped_closing_key_ = dvec2{last.t, last.v};
    return true;
  }

  // The closing key's in side is the first key's in side of the next period.
  void drop_closing_key() {
    const Key closing = keys_.back();
    keys_.pop_back();
    if (closing.v_in) keys_.front().v_in = closing.v_in;
    keys_.front().in = closing.in;
  }

  // Keys in strictly increasing time; a wrapped channel's within one period of its first.
  void check_times(const std::vector<AuthoringKey>& keys) {
    for (std::size_t k = 1; k < keys.size(); ++k) {
      const double prev = keys[k - 1].t, t = keys[k].t;
      if (!(t > prev)) {
        error(ErrorKind::order, keys[k].at_t,
              "t = " + number(t) + " is not after the previous key's t = " + number(prev) +
                  "; keys must have strictly increasing t" + (t == prev ? resolution_note(t) : ""));
      }
    }
    // Wrapping applies where there are segments: more than one point (a lone key with its
    // closing handles has one) or key.
    const std::size_t authored = spec_.key_form() ? keys_.size() : pts_.size();
    if (spec_.wrap && errors_.empty() && authored > 1) {
      // A Bézier closing segment's handles may lie anywhere; the keys must fit in one period.
      const double t0 = keys.front().t, L = spec_.period;
      const AuthoringKey& last = keys.back();
      if (!(last.t - t0 < L)) {
        error(ErrorKind::order, last.at_t,
              "t = " + number(last.t) + " is not within one period of the first key (t0 = " +
                  number(t0) + ", duration = " + number(L) +
                  "); a wrapped channel needs t_last − t_first < duration");
      } else if (std::string why = closing_problem(t0, last.t, L); !why.empty()) {
        error(ErrorKind::range, "/wrap", why);
      }
    }
  }

  // The slopes of linear extrapolation: flat after a held key, the line through the two end
  // keys after a linear one, otherwise the end key's own tangent (Blender's rule).
  void extrapolation_slopes() {
    const std::size_t n = keys_.size();
    const Key& first = keys_.front();
    const Key& last = keys_.back();
    auto chord = [&](std::size_t a, std::size_t b) {
      return (keys_[b].v - keys_[a].v) / (keys_[b].t - keys_[a].t);
    };
    if (first.interp == Interp::held || first.interp == Interp::held_next)
      c_.pre_slope_ = 0.0;
    else if (first.interp == Interp::linear && n > 1)
      c_.pre_slope_ = chord(0, 1);
    else
      c_.pre_slope_ = tangents_.front().in.slope;
    if (last.interp == Interp::held || last.interp == Interp::held_next)
      c_.post_slope_ = 0.0;
    else if (last.interp == Interp::linear && n > 1)
      c_.post_slope_ = chord(n - 2, n - 1);
    else
      c_.post_slope_ = tangents_.back().out.slope;
    // A slerp end: the slope of its sinusoid at the key, (θ1 − θ0 cos Ω)·Ω/sin Ω per interval.
    if (n > 1 && first.interp == Interp::slerp) {
      const Key& next = keys_[1];
      const double h = next.t - first.t;
      const double v1 = next.v_in.value_or(next.v);
      c_.pre_slope_ = (v1 - first.v * std::cos(first.arc)) / detail::sinc(first.arc) / h;
    }
    if (n > 1 && keys_[n - 2].interp == Interp::slerp &&
        (last.interp == Interp::slerp || last.interp == Interp::linear)) {
      const Key& before = keys_[n - 2];
      const double h = last.t - before.t;
      const double v1 = last.v_in.value_or(last.v);
      c_.post_slope_ = (v1 * std::cos(before.arc) - before.v) / detail::sinc(before.arc) / h;
    }
    if (!std::isfinite(c_.pre_slope_)) c_.pre_slope_ = 0.0;
    if (!std::isfinite(c_.post_slope_)) c_.post_slope_ = 0.0;
  }

  static EasingFunction easing_function(Interp i) {
    return static_cast<EasingFunction>(static_cast<int>(i) - static_cast<int>(Interp::sine));
  }

  void build_key_segment(std::size_t i) {
    const std::size_t n = keys_.size();
    const Key& k = keys_[i];
    const bool wraps_around = i + 1 == n;  // the closing segment of a wrapped channel
    const Key& next = wraps_around ? keys_.front() : keys_[i + 1];
    const dvec2 a{k.t, k.v};
    const dvec2 b{wraps_around ? next.t + spec_.period : next.t, next.v_in.value_or(next.v)};
    const detail::ResolvedTangent out = tangents_[i].out;
    const detail::ResolvedTangent in = tangents_[wraps_around ? 0 : i + 1].in;
    switch (k.interp) {
      case Interp::held: add(SegmentKind::constant, straight(a, {b.x, a.y}), i); break;
      case Interp::held_next: add(SegmentKind::constant_next, straight(a, b), i); break;
      case Interp::linear: add(SegmentKind::linear, straight(a, b), i); break;
      case Interp::slerp:
        add(SegmentKind::slerp, straight(a, b), i);
        c_.segments_.back().arc = k.arc;
        break;
      case Interp::hermite:
        add(SegmentKind::hermite, hermite_in_t(a, out.slope, b, in.slope), i);
        break;
      case Interp::bezier:
        add(SegmentKind::bezier,
            {{a,
              {a.x + out.width, a.y + out.slope * out.width},
              {b.x - in.width, b.y - in.slope * in.width},
              b}},
            i);
        break;
      default: {
        Easing e;
        e.function = easing_function(k.interp);
        switch (k.ease) {
          case Ease::automatic:
            e.side = (k.interp == Interp::back || k.interp == Interp::bounce ||
                      k.interp == Interp::elastic)
                         ? EasingSide::out
                         : EasingSide::in;
            break;
          case Ease::in: e.side = EasingSide::in; break;
          case Ease::out: e.side = EasingSide::out; break;
          case Ease::in_out: e.side = EasingSide::in_out; break;
        }
        e.back = k.back;
        e.amplitude = k.amplitude;
        e.period = k.period.value_or(4.1 / spec_.fps);
        add(SegmentKind::easing, straight(a, b), i);
        c_.segments_.back().easing = e;
        break;
      }
    }
  }

  // --- validation --------------------------------------------------------------------------

  void validate_points() {
    if (spec_.points.empty())
      error(ErrorKind::missing, "/points", "needs at least one point [t, θ]");
    validate_wrap();
    for (std::size_t i = 0; i < spec_.points.size(); ++i) {
      for (int k = 0; k < 2; ++k) {
        input(pointer("points", i) + "/" + std::to_string(k), k == 0 ? "t" : "θ",
              spec_.points[i][k]);
      }
    }
    if (spec_.curve == CurveType::catmull_rom && !(spec_.tension >= 0.0 && spec_.tension <= 1.0)) {
      error(ErrorKind::range, "/tension",
            "tension = " + number(spec_.tension) + " is outside 0..1");
    }
    if (spec_.curve == CurveType::hermite && spec_.slope_rule == SlopeRule::given) {
      if (spec_.slopes.size() != spec_.points.size()) {
        error(ErrorKind::mismatch, "/slopes",
              "has " + std::to_string(spec_.slopes.size()) +
                  " entries; hermite needs one slope per point (" +
                  std::to_string(spec_.points.size()) + ")");
      }
      for (std::size_t i = 0; i < spec_.slopes.size(); ++i) {
        const KeySlope& s = spec_.slopes[i];
        if (!std::isfinite(s.in) || !std::isfinite(s.out)) {
          error(ErrorKind::range, pointer("slopes", i),
                "slope is not a finite number (in = " + number(s.in) + ", out = " + number(s.out) +
                    ")");
        }
      }
    }
  }

  // A given hermite slope list drops the closing key's entry with it; its in-slope is the first
  // key's in-slope of the next period.
  void drop_closing_point() {
    pts_.pop_back();
    if (spec_.curve == CurveType::hermite && spec_.slope_rule == SlopeRule::given &&
        slopes_.empty()) {
      slopes_.assign(spec_.slopes.begin(), spec_.slopes.end() - 1);
      slopes_.front().in = spec_.slopes.back().in;
    }
  }

  // Indices of the points that are keys (on the curve, strictly increasing t).
  std::vector<std::size_t> key_indices() const {
    std::vector<std::size_t> keys;
    const std::size_t count = pts_.size();
    if (spec_.curve != CurveType::bezier) {
      for (std::size_t i = 0; i < count; ++i) keys.push_back(i);
      return keys;
    }
    for (std::size_t i = 0; i < count; i += 3) keys.push_back(i);
    const bool closing_handles = spec_.wrap && count % 3 == 0;
    const std::size_t last_group_end = keys.back();
    if (!closing_handles) {
      for (std::size_t i = last_group_end + 1; i < count; ++i) keys.push_back(i);
    }
    return keys;
  }

  // --- segments per curve type ------------------------------------------------------------

  dvec2 shift() const { return {spec_.period, 0.0}; }

  void add(SegmentKind kind, const CubicBezier& b, std::size_t source_point) {
    c_.segments_.push_back({kind, b});
    source_.push_back(source_point);
  }

  void build_linear(SegmentKind kind) {
    const std::size_t n = pts_.size();
    auto segment = [&](dvec2 a, dvec2 b) {
      return kind == SegmentKind::constant ? straight(a, {b.x, a.y}) : straight(a, b);
    };
    for (std::size_t i = 0; i + 1 < n; ++i) add(kind, segment(pts_[i], pts_[i + 1]), i);
    if (spec_.wrap) {
      const dvec2 phantom = pts_.front() + shift();
      add(kind, segment(pts_.back(), phantom), n - 1);
      c_.phantoms_ = {pts_.back() - shift(), phantom};
    }
    c_.points_ = pts_;
    c_.keys_ = pts_;
  }

  void build_bezier() {
    const std::size_t count = pts_.size();
    const bool closing_handles = spec_.wrap && count % 3 == 0;
    const std::size_t groups = closing_handles ? count / 3 - 1 : (count - 1) / 3;
    for (std::size_t g = 0; g < groups; ++g) {
      const std::size_t i = 3 * g;
      add(SegmentKind::bezier, {{pts_[i], pts_[i + 1], pts_[i + 2], pts_[i + 3]}}, i);
    }
    std::size_t last = 3 * groups;
    if (!closing_handles) {
      for (; last + 1 < count; ++last)
        add(SegmentKind::linear, straight(pts_[last], pts_[last + 1]), last);
    }
    if (spec_.wrap) {
      const dvec2 phantom = pts_.front() + shift();
      if (closing_handles) {
        add(SegmentKind::bezier, {{pts_[last], pts_[last + 1], pts_[last + 2], phantom}}, last);
      } else {
        add(SegmentKind::linear, straight(pts_[last], phantom), last);
      }
      c_.phantoms_ = {pts_.back() - shift(), phantom};
    }
    for (std::size_t i : key_indices()) c_.keys_.push_back(pts_[i]);
  }

  void build_bspline() {
    const std::size_t n = pts_.size();
    std::vector<dvec2> deboor;
    if (spec_.wrap) {
      // Closed cyclic B-spline: one segment per de Boor point, phantoms shifted by ±L.
      deboor.push_back(pts_.back() - shift());
      deboor.insert(deboor.end(), pts_.begin(), pts_.end());
      deboor.push_back(pts_[0] + shift());
      deboor.push_back(pts_[1] + shift());
      c_.phantoms_ = {deboor.front(), deboor[n + 1], deboor[n + 2]};
    } else {
      // Open: the first and last de Boor points tripled so the curve ends on them.
      deboor.assign(2, pts_.front());
      deboor.insert(deboor.end(), pts_.begin(), pts_.end());
      deboor.insert(deboor.end(), 2, pts_.back());
    }
    for (std::size_t k = 0; k + 3 < deboor.size(); ++k) {
      const Geometry window{deboor[k], deboor[k + 1], deboor[k + 2], deboor[k + 3]};
      const std::size_t source = spec_.wrap ? k : (k >= 2 ? std::min(k - 2, n - 1) : 0);
      add(SegmentKind::bezier, from_bspline(window), source);
    }
    if (!spec_.wrap) {
      // The tripled ends: V0 = V1 = V2 = P0 and V1 = V2 = V3 = Pn exactly, not up to rounding.
      CubicBezier& first = c_.segments_.front().bezier;
      first.v[0] = first.v[1] = first.v[2] = pts_.front();
      CubicBezier& last = c_.segments_.back().bezier;
      last.v[1] = last.v[2] = last.v[3] = pts_.back();
    }
    c_.points_ = pts_;
  }

  void build_catmull_rom() {
    const std::size_t n = pts_.size();
    std::vector<dvec2> c;
    if (spec_.wrap) {
      c.push_back(pts_.back() - shift());
      c.insert(c.end(), pts_.begin(), pts_.end());
      c.push_back(pts_[0] + shift());
      c.push_back(pts_[1] + shift());
    } else {
      // Reflected phantoms: D_0 = 2τ (C_1 − C_0) and likewise at the end.
      c.push_back(2.0 * pts_[0] - pts_[1]);
      c.insert(c.end(), pts_.begin(), pts_.end());
      c.push_back(2.0 * pts_[n - 1] - pts_[n - 2]);
    }
    const std::size_t segments = spec_.wrap ? n : n - 1;
    for (std::size_t i = 0; i < segments; ++i) {
      const Geometry window{c[i], c[i + 1], c[i + 2], c[i + 3]};
      CubicBezier b = from_catmull_rom(window, spec_.tension);
      b.v[0] = c[i + 1];  // the keys exactly, whatever rounding the basis product does
      b.v[3] = c[i + 2];
      add(SegmentKind::bezier, b, i);
    }
    c_.phantoms_ = spec_.wrap ? std::vector<dvec2>{c.front(), c[n + 1], c[n + 2]}
                              : std::vector<dvec2>{c.front(), c.back()};
    c_.points_ = pts_;
    c_.keys_ = pts_;
  }

  void build_c2() {
    const std::size_t n = pts_.size();
    const std::vector<dvec2> d =
        spec_.wrap ? periodic_c2_derivatives(pts_, shift()) : natural_c2_derivatives(pts_);
    for (std::size_t i = 0; i + 1 < n; ++i) {
      add(SegmentKind::bezier,
          {{pts_[i], pts_[i] + d[i] / 3.0, pts_[i + 1] - d[i + 1] / 3.0, pts_[i + 1]}}, i);
    }
    if (spec_.wrap) {
      const dvec2 phantom = pts_.front() + shift();
      add(SegmentKind::bezier,
          {{pts_[n - 1], pts_[n - 1] + d[n - 1] / 3.0, phantom - d[0] / 3.0, phantom}}, n - 1);
      c_.phantoms_ = {pts_.back() - shift(), phantom};
    }
    c_.points_ = pts_;
    c_.keys_ = pts_;
  }

  // Slopes dθ/dt per key: given, finite differences, or Fritsch–Carlson monotone.
  std::vector<KeySlope> hermite_slopes() const {
    const std::size_t n = pts_.size();
    if (spec_.slope_rule == SlopeRule::given) {
      return slopes_.empty() ? spec_.slopes : slopes_;
    }
    const bool wrap = spec_.wrap;
    // Secant k joins key k to key k+1 (the last one, when wrapped, joins to the phantom).
    const std::size_t secants = wrap ? n : n - 1;
    std::vector<double> h(secants), delta(secants);
    for (std::size_t k = 0; k < secants; ++k) {
      const dvec2 a = pts_[k];
      const dvec2 b = k + 1 < n ? pts_[k + 1] : pts_[0] + shift();
      h[k] = b.x - a.x;
      // Monotone slopes take the chords saturated, as the key-form rule does (an overflowing
      // chord bounds the slopes, which the limiter then scales); automatic slopes that
      // overflow are refused as too steep.
      delta[k] = spec_.slope_rule == SlopeRule::monotone ? detail::chord(b.y - a.y, h[k])
                                                         : (b.y - a.y) / h[k];
    }
    std::vector<double> m(n);
    for (std::size_t i = 0; i < n; ++i) {
      const bool has_prev = wrap || i > 0, has_next = wrap || i + 1 < n;
      const std::size_t prev = (i + secants - 1) % secants, next = i % secants;
      if (spec_.slope_rule == SlopeRule::automatic) {
        if (has_prev && has_next) {
          m[i] = (delta[prev] * h[prev] + delta[next] * h[next]) / (h[prev] + h[next]);
        } else {
          m[i] = has_next ? delta[next] : delta[prev];
        }
      } else {
        // Fritsch–Carlson (monotone.hpp), as the key-form `monotone` tangent rule.
        m[i] = detail::monotone_start(has_prev ? std::optional<double>(delta[prev]) : std::nullopt,
                                      has_next ? std::optional<double>(delta[next]) : std::nullopt);
      }
    }
    if (spec_.slope_rule == SlopeRule::monotone) {
      for (std::size_t k = 0; k < secants; ++k) {
        const std::size_t k1 = (k + 1) % n;
        if (const auto limited = detail::monotone_limit(delta[k], m[k], m[k1])) {
          m[k] = limited->out;
          m[k1] = limited->in;
        }
      }
    }
    std::vector<KeySlope> out(n);
    for (std::size_t i = 0; i < n; ++i) out[i] = {m[i], m[i]};
    return out;
  }

  void build_hermite() {
    const std::size_t n = pts_.size();
    const std::vector<KeySlope> m = hermite_slopes();
    for (std::size_t i = 0; i + 1 < n; ++i) {
      add(SegmentKind::hermite, hermite_in_t(pts_[i], m[i].out, pts_[i + 1], m[i + 1].in), i);
    }
    if (spec_.wrap) {
      const dvec2 phantom = pts_.front() + shift();
      add(SegmentKind::hermite, hermite_in_t(pts_[n - 1], m[n - 1].out, phantom, m[0].in), n - 1);
      c_.phantoms_ = {pts_.back() - shift(), phantom};
    }
    c_.points_ = pts_;
    c_.keys_ = pts_;
  }

  // --- repair and sealing -----------------------------------------------------------------

  void repair() {
    for (std::size_t s = 0; s < c_.segments_.size(); ++s) {
      Segment& seg = c_.segments_[s];
      if (seg.kind != SegmentKind::bezier) continue;
      const std::size_t before = c_.repairs_.size();
      if (!detail::make_monotonic(seg.bezier, spec_.regression, c_.repairs_)) {
        const HandleWidths w = handle_widths(seg.bezier);
        const bool backward = w.l1 < 0.0 || w.l2 < 0.0;
        const std::size_t at = source_[s] + (spec_.curve == CurveType::bezier ? 1 : 0);
        error(
            ErrorKind::regression,
            spec_.key_form() ? pointer("keys", source_[s]) + "/out" : pointer("points", at),
            "segment " + std::to_string(s) + " (t = " + number(seg.t0()) + " to " +
                number(seg.t1()) + ") " +
                (backward ? "has a handle pointing backwards in time" : "makes θ(t) multi-valued") +
                " (handle widths L1 = " + number(w.l1) + ", L2 = " + number(w.l2) +
                "); regression mode \"error\" refuses it — use keep-ratio, contain or "
                "keep-start to repair");
        continue;
      }
      for (std::size_t r = before; r < c_.repairs_.size(); ++r) c_.repairs_[r].segment = s;
    }
    if (spec_.curve == CurveType::bezier && !spec_.key_form()) {
      // The repaired handles are the channel's control points from now on.
      c_.points_ = pts_;
      for (std::size_t s = 0; s < c_.segments_.size(); ++s) {
        const Segment& seg = c_.segments_[s];
        if (seg.kind != SegmentKind::bezier) continue;
        const std::size_t i = source_[s];
        c_.points_[i + 1] = seg.bezier.v[1];
        c_.points_[i + 2] = seg.bezier.v[2];
      }
    }
  }

  // Makes the joints exact (each segment starts where the previous ends) and records the range.
  void seal() {
    auto& segs = c_.segments_;
    for (std::size_t s = 1; s < segs.size(); ++s) {
      if (segs[s - 1].kind != SegmentKind::constant)
        segs[s].bezier.v[0] = segs[s - 1].bezier.v[3];
      else
        segs[s].bezier.v[0].x = segs[s - 1].bezier.v[3].x;
    }
    c_.start_ = segs.front().t0();
    if (spec_.wrap) {
      // Exactly one period, the last segment ending on the first one's start shifted by L.
      Segment& last = segs.back();
      last.bezier.v[3].x = c_.start_ + spec_.period;
      if (last.kind != SegmentKind::constant) last.bezier.v[3].y = segs.front().bezier.v[0].y;
    }
    c_.end_ = segs.back().t1();
    if (spec_.curve == CurveType::b_spline) {
      c_.keys_.clear();
      for (const Segment& s : segs) c_.keys_.push_back(s.bezier.v[0]);
      if (!spec_.wrap) c_.keys_.push_back(segs.back().bezier.v[3]);
    }
    c_.end_value_ = spec_.curve == CurveType::step ? pts_.back().y : segs.back().bezier.v[3].y;
    if (spec_.wrap) c_.end_value_ = segs.front().bezier.v[0].y;
  }

  const ChannelSpec& spec_;
  std::vector<dvec2> pts_;
  std::vector<KeySlope> slopes_;     // given slopes less a dropped closing key's
  std::vector<std::size_t> source_;  // per segment: index of its first point in pts_ (or key)
  std::vector<Key> keys_;            // key form: the keys less a dropped closing key
  std::vector<detail::ResolvedKey> tangents_;  // key form: every key's resolved tangents
  std::vector<SpecError> errors_;
  Channel c_;
};

ChannelBuild Channel::build(const ChannelSpec& spec) { return ChannelBuilder(spec).run(); }

}  // namespace animcurve
