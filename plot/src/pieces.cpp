// The drawable pieces of a channel (animcurve/plot/pieces.hpp).
#include <animcurve/plot/pieces.hpp>

#include <algorithm>
#include <cmath>
#include <functional>

#include <animcurve/engine/bezier.hpp>
#include <animcurve/plot/rotation.hpp>

namespace animcurve {

namespace {

// Beyond this many repetitions of the keyed range in view, or this many repeated cubics, the
// repetitions are drawn from values sampled per pixel instead (a far zoom-out of a short cycle,
// where each repetition is a pixel or less wide).
constexpr double kMaxCopies = 400;
constexpr double kMaxCubics = 40000;
// The most points one flattened piece may have (an easing, a slerp or a sampled zoom-out).
constexpr double kMaxSamples = 40000;

using Region = CurvePiece::Region;

// An affine copy of the keyed range: t ↦ shift + t (or shift − t when mirrored), θ ↦ θ + offset.
struct Copy {
  double shift = 0;
  bool mirrored = false;
  double offset = 0;
  glm::dvec2 operator()(glm::dvec2 p) const {
    return {mirrored ? shift - p.x : shift + p.x, p.y + offset};
  }
  double local(double t) const { return mirrored ? shift - t : t - shift; }
};

// (2a + b) / 3 without forming b − a, which overflows for ends near the double limit.
glm::dvec2 third(glm::dvec2 a, glm::dvec2 b) { return a * (2.0 / 3.0) + b * (1.0 / 3.0); }

CubicBezier straight_cubic(glm::dvec2 a, glm::dvec2 b) {
  return CubicBezier{{a, third(a, b), third(b, a), b}};
}

// The cubic a segment draws: its own control points, except that a step segment is flat at
// its starting value and a held-next segment flat at its ending value (it leaves its key at
// once; the riser is a jump).
CubicBezier drawable(const Segment& s) {
  if (s.kind != SegmentKind::constant && s.kind != SegmentKind::constant_next) return s.bezier;
  const double y = s.kind == SegmentKind::constant ? s.bezier.v[0].y : s.bezier.v[3].y;
  return straight_cubic({s.bezier.v[0].x, y}, {s.bezier.v[3].x, y});
}

// θ of a segment that is no cubic in (t, θ) — easing, slerp — at local time t, as the channel
// evaluates it: the key values exactly at its ends.
double function_value(const Segment& s, double t) {
  if (t <= s.t0()) return s.bezier.v[0].y;
  if (t >= s.t1()) return s.bezier.v[3].y;
  return evaluate_segment(s, t).value;
}

// The segments drawn point by point rather than as their Bézier control points.
bool drawn_by_points(const Segment& s) {
  return s.kind == SegmentKind::easing || s.kind == SegmentKind::slerp;
}

// True when two values differ by more than rounding (a jump worth its own piece).
bool differ(double a, double b) {
  return std::abs(a - b) > 1e-12 * std::max({1.0, std::abs(a), std::abs(b)});
}

// The picture's scale and how far a flattened piece may stray from θ(t).
struct Flattening {
  double t_per_px = 1e-3, v_per_px = 1e-3, tolerance = 0.25;
};

// Appends to `out` the points after `a` up to `b` that keep the polyline within the tolerance
// of at(t) in pixels (checked at the quarter points of each interval against half the
// tolerance, so that between them it stays within the whole).
template <class At>
void refine_chord(glm::dvec2 a, glm::dvec2 b, const At& at, std::vector<glm::dvec2>& out, int depth,
                  const Flattening& f) {
  const bool narrow = (b.x - a.x) / f.t_per_px < 1.0 / 16.0;
  if (depth < 14 && !narrow && out.size() < kMaxSamples) {
    const glm::dvec2 mid = at(0.5 * (a.x + b.x));
    double worst = 0;
    for (double u : {0.25, 0.5, 0.75}) {
      const glm::dvec2 q = u == 0.5 ? mid : at(mix(a.x, b.x, u));
      const double chord = mix(a.y, b.y, (q.x - a.x) / (b.x - a.x));
      worst = std::max(worst, std::abs(q.y - chord) / f.v_per_px);
    }
    if (!(worst <= 0.5 * f.tolerance)) {
      refine_chord(a, mid, at, out, depth + 1, f);
      refine_chord(mid, b, at, out, depth + 1, f);
      return;
    }
  }
  out.push_back(b);
}

// The pieces with a jump wherever one ends at a value the next does not start at (inside the
// keyed range [start, end] of the channel, else in the region of the piece after it).
std::vector<CurvePiece> with_jumps(std::vector<CurvePiece>& pieces, double start, double end) {
  std::vector<CurvePiece> out;
  out.reserve(pieces.size());
  for (CurvePiece& p : pieces) {
    if (!out.empty() && !p.jump) {
      const glm::dvec2 e = piece_end(out.back()), s = piece_start(p);
      if (!differ(e.x, s.x) && differ(e.y, s.y)) {
        const bool inside = s.x >= start && s.x <= end;
        CurvePiece j;
        j.kind = CurvePiece::Kind::polyline;
        j.region = inside ? Region::inside : p.region;
        j.phantom = !inside && (p.phantom || out.back().phantom);
        j.jump = true;
        j.points = {{s.x, e.y}, {s.x, s.y}};
        out.push_back(std::move(j));
      }
    }
    out.push_back(std::move(p));
  }
  return out;
}

class Builder {
 public:
  Builder(const Channel& c, const PieceOptions& o) : c_(c), o_(o) {
    t_per_px_ = std::isfinite(o.t_per_px) && o.t_per_px > 0 ? o.t_per_px : 1e-3;
    v_per_px_ = std::isfinite(o.v_per_px) && o.v_per_px > 0 ? o.v_per_px : 1e-3;
    tolerance_ = std::isfinite(o.tolerance_px) && o.tolerance_px > 0 ? o.tolerance_px : 0.25;
  }

  std::vector<CurvePiece> run() {
    const double t0 = o_.t0, t1 = o_.t1;
    if (!std::isfinite(t0) || !std::isfinite(t1) || !(t1 > t0)) return {};
    const double a = c_.start(), b = c_.end();
    if (c_.segments().empty()) {
      // One key: its value (or its tangent line) on either side.
      if (t0 < a) straight(t0, std::min(a, t1), Region::before);
      if (t1 > a) straight(std::max(a, t0), t1, Region::after);
      return finish();
    }
    const bool wraps = c_.wraps();
    const bool pre_repeats = c_.pre() != Extrapolation::hold && c_.pre() != Extrapolation::linear;
    const bool post_repeats =
        c_.post() != Extrapolation::hold && c_.post() != Extrapolation::linear;
    if (t0 < a) {
      if (wraps || pre_repeats) {
        repetitions(t0, std::min(a, t1), Region::before);
      } else {
        straight(t0, std::min(a, t1), Region::before);
      }
    }
    if (t1 > a && t0 < b) {
      segments(Copy{}, std::max(a, t0), std::min(b, t1), Region::inside, false);
      // A step's last key (or a held key's value) is reached by a riser at the end.
      const double last = drawable(c_.segments().back()).v[3].y;
      if (!wraps && t1 >= b && differ(last, c_.value(b))) {
        jump(b, last, c_.value(b), Region::inside, false);
      }
    }
    if (t1 > b) {
      if (wraps || post_repeats) {
        repetitions(std::max(b, t0), t1, Region::after);
      } else {
        straight(std::max(b, t0), t1, Region::after);
      }
    }
    return finish();
  }

 private:
  void push(CurvePiece piece) { pieces_.push_back(std::move(piece)); }

  void jump(double t, double from, double to, Region region, bool phantom) {
    CurvePiece p;
    p.kind = CurvePiece::Kind::polyline;
    p.region = region;
    p.phantom = phantom;
    p.jump = true;
    p.points = {{t, from}, {t, to}};
    push(std::move(p));
  }

  // Hold or linear extrapolation (or a one-key channel) over [ta, tb]: θ(t) is linear there.
  void straight(double ta, double tb, Region region) {
    if (!(tb > ta)) return;
    CurvePiece p;
    p.region = region;
    p.cubic = straight_cubic({ta, c_.value(ta)}, {tb, c_.value(tb)}).v;
    push(std::move(p));
  }

  // The part of a cubic (in the picture's t, t(u) non-decreasing) inside [ta, tb], by de
  // Casteljau subdivision at the u of each edge.
  void cubic(const CubicBezier& g, double ta, double tb, Region region, bool phantom) {
    if (!(g.v[3].x > g.v[0].x) || g.v[3].x <= ta || g.v[0].x >= tb) return;
    const double u0 = g.v[0].x < ta ? solve_time(g, ta) : 0.0;
    const double u1 = g.v[3].x > tb ? solve_time(g, tb) : 1.0;
    if (!(u1 > u0)) return;
    CubicBezier piece = u0 == 0.0 && u1 == 1.0 ? g : g.sub(u0, u1);
    if (u0 > 0.0) piece.v[0].x = ta;
    if (u1 < 1.0) piece.v[3].x = tb;
    CurvePiece p;
    p.region = region;
    p.phantom = phantom;
    p.cubic = piece.v;
    push(std::move(p));
  }

  // An easing or slerp segment of a copy over the part of [ta, tb] it covers, flattened so
  // that the polyline is within the tolerance of θ(t) in pixels (checked at the quarter
  // points of each interval against half the tolerance, so that between them it stays within
  // the whole).
  void by_points(const Segment& s, const Copy& copy, double ta, double tb, Region region,
                 bool phantom) {
    const double ga0 = copy.mirrored ? copy.shift - s.t1() : copy.shift + s.t0();
    const double ga1 = copy.mirrored ? copy.shift - s.t0() : copy.shift + s.t1();
    const double from = std::max(ta, ga0), to = std::min(tb, ga1);
    if (!(to > from)) return;
    auto at = [&](double t) {
      double local = copy.local(t);
      if (t == ga0) local = copy.mirrored ? s.t1() : s.t0();
      if (t == ga1) local = copy.mirrored ? s.t0() : s.t1();
      return glm::dvec2{t, function_value(s, local) + copy.offset};
    };
    CurvePiece p;
    p.kind = CurvePiece::Kind::polyline;
    p.region = region;
    p.phantom = phantom;
    const double width_px = (to - from) / t_per_px_;
    const int n = static_cast<int>(std::clamp(std::ceil(width_px / 4.0), 8.0, 2048.0));
    glm::dvec2 left = at(from);
    p.points.push_back(left);
    for (int k = 1; k <= n; ++k) {
      const glm::dvec2 right = k == n ? at(to) : at(mix(from, to, static_cast<double>(k) / n));
      refine(left, right, at, p.points, 0);
      left = right;
    }
    push(std::move(p));
  }

  template <class At>
  void refine(glm::dvec2 a, glm::dvec2 b, const At& at, std::vector<glm::dvec2>& out, int depth) {
    refine_chord(a, b, at, out, depth, {t_per_px_, v_per_px_, tolerance_});
  }

  // The segments of one copy of the keyed range, over the part of [ta, tb] they cover.
  void segments(const Copy& copy, double ta, double tb, Region region, bool phantom) {
    const auto segs = c_.segments();
    for (std::size_t n = 0; n < segs.size(); ++n) {
      // In the picture's time order: a mirrored copy runs backwards through the segments.
      const Segment& s = segs[copy.mirrored ? segs.size() - 1 - n : n];
      if (drawn_by_points(s)) {
        by_points(s, copy, ta, tb, region, phantom);
        continue;
      }
      CubicBezier g = drawable(s);
      for (glm::dvec2& v : g.v) v = copy(v);
      if (copy.mirrored) g = CubicBezier{{g.v[3], g.v[2], g.v[1], g.v[0]}};
      cubic(g, ta, tb, region, phantom);
    }
  }

  // The repetitions of the keyed range (or of a wrapped channel's period) over [ta, tb], each
  // the segments moved as Channel::repetition places them.
  void repetitions(double ta, double tb, Region region) {
    if (!(tb > ta)) return;
    const bool phantom = c_.wraps();
    const double a = c_.start();
    const double span = c_.repetition_length();
    if (!(span > 0)) return;
    const double first = std::floor((ta - a) / span);
    const double last = std::ceil((tb - a) / span) - 1.0;
    const double copies = last - first + 1.0;
    if (!(copies <= kMaxCopies) ||
        !(copies * static_cast<double>(c_.segments().size()) <= kMaxCubics)) {
      sampled(ta, tb, region, phantom);
      return;
    }
    for (double k = first; k <= last; ++k) {
      const double lo = std::max(ta, a + k * span), hi = std::min(tb, a + (k + 1) * span);
      if (!(hi > lo)) continue;
      const Channel::Repetition r = c_.repetition(k);
      Copy copy;
      copy.mirrored = r.mirrored;
      copy.offset = r.value_offset;
      copy.shift = r.shift;
      segments(copy, lo, hi, region, phantom);
    }
  }

  // θ(t) sampled twice per pixel over [ta, tb].
  void sampled(double ta, double tb, Region region, bool phantom) {
    CurvePiece p;
    p.kind = CurvePiece::Kind::polyline;
    p.region = region;
    p.phantom = phantom;
    const double pixels = (tb - ta) / t_per_px_;
    const int n = static_cast<int>(std::clamp(std::ceil(2.0 * pixels), 2.0, kMaxSamples));
    for (int k = 0; k <= n; ++k) {
      const double t = k == n ? tb : mix(ta, tb, static_cast<double>(k) / n);
      p.points.push_back({t, c_.value(t)});
    }
    push(std::move(p));
  }

  std::vector<CurvePiece> finish() { return with_jumps(pieces_, c_.start(), c_.end()); }

  const Channel& c_;
  const PieceOptions& o_;
  double t_per_px_ = 1e-3, v_per_px_ = 1e-3, tolerance_ = 0.25;
  std::vector<CurvePiece> pieces_;
};

}  // namespace

glm::dvec2 piece_start(const CurvePiece& piece) {
  if (piece.kind == CurvePiece::Kind::cubic) return piece.cubic[0];
  return piece.points.empty() ? glm::dvec2{} : piece.points.front();
}

glm::dvec2 piece_end(const CurvePiece& piece) {
  if (piece.kind == CurvePiece::Kind::cubic) return piece.cubic[3];
  return piece.points.empty() ? glm::dvec2{} : piece.points.back();
}

std::vector<CurvePiece> curve_pieces(const Channel& channel, const PieceOptions& options) {
  return Builder(channel, options).run();
}

std::vector<CurvePiece> function_pieces(const Channel& layout,
                                        const std::function<double(double, bool)>& value,
                                        const PieceOptions& options) {
  Flattening f;
  f.t_per_px = std::isfinite(options.t_per_px) && options.t_per_px > 0 ? options.t_per_px : 1e-3;
  f.v_per_px = std::isfinite(options.v_per_px) && options.v_per_px > 0 ? options.v_per_px : 1e-3;
  f.tolerance =
      std::isfinite(options.tolerance_px) && options.tolerance_px > 0 ? options.tolerance_px : 0.25;
  std::vector<CurvePiece> drawn;
  // The layout's own pieces give the regions, the repetitions and where the curve is cut; each
  // is redrawn from the function, its ends the values arriving and leaving there.
  for (const CurvePiece& p : curve_pieces(layout, options)) {
    if (p.jump) continue;  // where the function jumps, with_jumps puts its own riser
    const double ta = piece_start(p).x, tb = piece_end(p).x;
    if (!(tb > ta)) continue;
    auto at = [&](double t) { return glm::dvec2{t, value(t, false)}; };
    CurvePiece q;
    q.kind = CurvePiece::Kind::polyline;
    q.region = p.region;
    q.phantom = p.phantom;
    // Smooth between keys: a start every 256 pixels, then refined as needed.
    const double width_px = (tb - ta) / f.t_per_px;
    const int n = static_cast<int>(std::clamp(std::ceil(width_px / 256.0), 4.0, 64.0));
    glm::dvec2 left = at(ta);
    q.points.push_back(left);
    for (int k = 1; k <= n; ++k) {
      const glm::dvec2 right =
          k == n ? glm::dvec2{tb, value(tb, true)} : at(mix(ta, tb, static_cast<double>(k) / n));
      refine_chord(left, right, at, q.points, 0, f);
      left = right;
    }
    drawn.push_back(std::move(q));
  }
  return with_jumps(drawn, layout.start(), layout.end());
}

std::vector<CurvePiece> rotation_pieces(const DrawnRotation& rotation, std::size_t component,
                                        const PieceOptions& options) {
  if (!rotation.valid() || component >= 4) return {};
  const auto c = static_cast<glm::length_t>(component);
  return function_pieces(
      rotation.component(component),
      [&](double t, bool left) { return rotation.evaluate(t, left).value[c]; }, options);
}

}  // namespace animcurve
