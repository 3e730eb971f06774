// The interactive HTML view (animcurve/plot/view.hpp): the page files of plot/src/view/,
// compiled in by plot/src/view/embed.cmake, with the scene's data as JSON.
#include <animcurve/plot/view.hpp>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <limits>
#include <string_view>

#include <animcurve/channels/report.hpp>
#include <animcurve/engine/number.hpp>
#include <animcurve/plot/palette.hpp>
#include <animcurve/plot/pieces.hpp>
#include <animcurve/plot/rotation.hpp>

#include "view/page.hpp"

namespace animcurve {

namespace {

// Exact samples per channel on the shared grid: at most this many per channel and in all
// (between the samples the page interpolates by quintic Hermite, refined where needed).
constexpr double kMaxGridPerChannel = 1200;
constexpr double kMinGridPerChannel = 200;
constexpr double kGridBudget = 30000;
// The key times repeated by wrapping or cycling, per channel and side.
constexpr double kMaxRepetitions = 200;
// The page's initial graph is about this many pixels across and high; the flattened pieces
// are made fine enough for a zoom of kDeepZoom times that.
constexpr double kFramePixelsT = 1000;
constexpr double kFramePixelsV = 600;
constexpr double kDeepZoom = 16;

// A number for the page: the shortest round-trip text, null when not finite (JSON has no
// infinities; the page reads null as "no value").
void number(std::string& out, double x) {
  if (std::isfinite(x)) {
    out += format_number(x);
  } else {
    out += "null";
  }
}

// A finite x to `digits` significant digits, as printf's %.*g writes it (std::to_chars: many
// times faster than printf, which an edit's response of thousands of numbers feels).
struct Digits {
  char text[32];
  std::size_t size;
  Digits(double x, int digits) {
    const auto r = std::to_chars(text, text + sizeof text, x, std::chars_format::general, digits);
    size = static_cast<std::size_t>(r.ptr - text);
  }
  std::string_view view() const { return {text, size}; }
  // The number the page reads back from the text.
  double read() const {
    double v = 0;
    std::from_chars(text, text + size, v);
    return v;
  }
};

// A slope or curvature for the page's interpolation between exact samples: 9 significant
// digits are plenty, and keep the file small.
void slope(std::string& out, double x) {
  if (!std::isfinite(x)) {
    out += "null";
    return;
  }
  out += Digits(x, 9).view();
}

// The value of a sample inside a divided interval, which only the interpolation reads: 13
// significant digits keep it well within the readout's bound.
void inner_value(std::string& out, double x) {
  if (!std::isfinite(x)) {
    out += "null";
    return;
  }
  out += Digits(x, 13).view();
}

// Such a value as the page reads it back.
double written_inner(double x) {
  if (!std::isfinite(x)) return x;
  return Digits(x, 13).read();
}

void points(std::string& out, std::span<const glm::dvec2> ps) {
  out += '[';
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (i) out += ',';
    number(out, ps[i].x);
    out += ',';
    number(out, ps[i].y);
  }
  out += ']';
}

// The shared grid of sample times t_k = (k · num) / den for k0 ≤ k ≤ k1: one correctly rounded
// multiplication and division, which the page repeats in its own doubles to get the same t.
struct Grid {
  double k0 = 0, k1 = -1, num = 1, den = 1;
  double time(double k) const { return (k * num) / den; }
  bool empty() const { return k1 < k0; }
};

// The finest 1-2-5 step giving at most `count` samples over [r0, r1].
Grid make_grid(double r0, double r1, double count) {
  Grid g;
  const double raw = (r1 - r0) / count;
  if (!(raw > 0) || !std::isfinite(raw)) return g;
  const int e = static_cast<int>(std::floor(std::log10(raw)));
  const double magnitude = std::pow(10.0, std::abs(e));
  double mantissa = 10;
  for (double m : {1.0, 2.0, 5.0}) {
    const double step = e >= 0 ? m * magnitude : m / magnitude;
    if (step >= raw) {
      mantissa = m;
      break;
    }
  }
  g.num = e >= 0 ? mantissa * magnitude : mantissa;
  g.den = e >= 0 ? 1.0 : magnitude;
  if (!std::isfinite(g.num) || !std::isfinite(g.den) || !(g.num > 0) || !(g.den > 0)) return {};
  const double step = g.num / g.den;
  g.k0 = std::ceil(r0 / step);
  g.k1 = std::floor(r1 / step);
  // Integers exactly representable, and no runaway count from rounding.
  if (!(std::abs(g.k0) < 0x1p52 && std::abs(g.k1) < 0x1p52 && g.k1 - g.k0 <= 4 * count)) return {};
  while (g.k0 <= g.k1 && g.time(g.k0) < r0) ++g.k0;
  while (g.k1 >= g.k0 && g.time(g.k1) > r1) --g.k1;
  return g;
}

// The times in [r0, r1] where the channel takes a key's place: its keys and phantom keys, and
// their images in the repetitions of a wrapped or cycling channel (Channel::repetition).
void key_times(const Channel& c, double r0, double r1, std::vector<double>& out) {
  auto take = [&](double t) {
    if (t >= r0 && t <= r1 && std::isfinite(t)) out.push_back(t);
  };
  for (glm::dvec2 k : c.keys()) take(k.x);
  for (glm::dvec2 k : c.phantoms()) take(k.x);
  if (c.segments().empty()) return;
  const double a = c.start();
  const double span = c.repetition_length();
  if (!(span > 0) || !std::isfinite(span)) return;
  const double first = std::floor((r0 - a) / span), last = std::floor((r1 - a) / span);
  if (!(last - first <= 2 * kMaxRepetitions)) return;
  for (double k = first; k <= last; ++k) {
    if (k == 0) continue;
    const Channel::Repetition repetition = c.repetition(k);
    if (!repetition.repeats) continue;
    for (glm::dvec2 key : c.keys()) take(repetition.time(key.x));
  }
}

// What the page shows of a channel: its own θ(t), or its component of a quaternion track's
// drawn rotation.
// An Euler angle of a quaternion track (in degrees) instead, over the layout of its component
// channel c (its times and extrapolation).
struct Shown {
  const Channel& c;
  const DrawnRotation* rotation = nullptr;
  std::size_t component = 0;
  const EulerCurves* euler = nullptr;  // with component the axis 0, 1, 2
  Evaluation at(double t, bool left = false) const {
    const auto k = static_cast<glm::length_t>(component);
    // No curvature for a drawn rotation or an Euler angle (NaN: the page interpolates them by
    // cubic Hermite, and the readout's refinement makes that fine enough).
    const double none = std::numeric_limits<double>::quiet_NaN();
    if (euler) return {euler->value(t, left)[k], euler->slope(t, left)[k], none};
    if (!rotation) return left ? c.evaluate_left(t) : c.evaluate(t);
    const TrackEvaluation e = rotation->evaluate(t, left);
    return {e.value[k], e.slope[k], none};
  }
  std::string name() const {
    if (!euler) return c.name();
    return euler->rotation().track().name + ".euler_" + std::string(to_string(euler->order())) +
           "." + std::string(kComponentNames[component]);
  }
  // Values to nine significant digits (an Euler angle in degrees), else every digit; slopes
  // to nine digits, an Euler angle's (a one-sided difference) to six.
  void value(std::string& out, double x) const {
    if (euler) {
      slope(out, x);
    } else {
      number(out, x);
    }
  }
  void rate(std::string& out, double x) const {
    if (!euler || !std::isfinite(x)) {
      slope(out, x);
      return;
    }
    out += Digits(x, 6).view();
  }
};

// The value range of a channel over its keyed range, from samples: the scale of its pieces.
double value_scale(const Shown& shown) {
  const Channel& c = shown.c;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  const double a = c.start(), b = c.end();
  for (int k = 0; k <= 64; ++k) {
    const double v = shown.at(a + (b - a) * k / 64).value;
    if (std::isfinite(v)) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  if (!(hi >= lo)) return 1.0;
  const double range = hi - lo;
  const double magnitude = std::max(std::abs(lo), std::abs(hi));
  return range > 1e-9 * magnitude && range > 0 ? range : std::max(magnitude, 1.0) * 0.2;
}

const char* region_code(CurvePiece::Region r) {
  switch (r) {
    case CurvePiece::Region::before: return "b";
    case CurvePiece::Region::after: return "a";
    case CurvePiece::Region::inside: break;
  }
  return "i";
}

Grid frame_grid(const ViewFrame& f) {
  Grid g;
  g.k0 = f.grid_k0;
  g.k1 = f.grid_k1;
  g.num = f.grid_num;
  g.den = f.grid_den;
  return g;
}

// The readout's bound: between its samples the page's quintic Hermite interpolation (values,
// slopes and curvatures at both ends) is within this fraction of max(|θ|, the channel's value
// scale) of the exact value, checked at the quarter points of every interval, which is divided
// evenly where it is not (refine), up to kMaxRefineSamples per channel.
constexpr double kReadoutTolerance = 4e-10;
constexpr std::size_t kMaxRefineSamples = 4000;

// A slope or curvature as the page reads it back: the text slope() writes.
double written_slope(double x) {
  if (!std::isfinite(x)) return std::numeric_limits<double>::quiet_NaN();
  return Digits(x, 9).read();
}

// One exact sample of the page's table: θ at t with the slope and curvature on the side the
// interpolation uses (a time where the two sides differ has two samples, the left limit first).
struct Sample {
  double t = 0, value = 0, slope = 0, curvature = 0;
};
Sample sample(double t, const Evaluation& e) {
  return {t, e.value, written_slope(e.slope), written_slope(e.curvature)};
}

// The exact value at a special time with the derivatives on either side: the engine's just
// before and just after t (at the last key evaluate reports the last segment's, while hold or
// linear extrapolation follows it), and whether the left side differs (a jump in θ, its slope
// or its curvature) so that the page needs the left limit as a sample of its own.
struct Special {
  Evaluation left, right;
  bool sided = false;
};
Special special(const Shown& c, double t) {
  Special s;
  s.right = c.at(t);
  s.left = c.at(t, true);
  const double inf = std::numeric_limits<double>::infinity();
  const Evaluation after = c.at(std::nextafter(t, inf));
  const Evaluation before = c.at(std::nextafter(t, -inf));
  s.right.slope = after.slope;
  s.right.curvature = after.curvature;
  s.left.slope = before.slope;
  s.left.curvature = before.curvature;
  const auto same = [](double a, double b, double relative) {
    if (a == b || (!std::isfinite(a) && !std::isfinite(b))) return true;
    return std::abs(a - b) <= relative * std::max(std::abs(a), std::abs(b));
  };
  s.sided = !same(s.left.value, s.right.value, 0.0) || !same(s.left.slope, s.right.slope, 1e-12) ||
            !same(s.left.curvature, s.right.curvature, 1e-9);
  if (!s.sided) {
    const Evaluation at = c.at(t);
    s.right.slope = at.slope;
    s.right.curvature = at.curvature;
  }
  return s;
}

// The page's table before refinement: the grid and the special times merged in time order, as
// the page's buildTable merges them.
std::vector<Sample> sample_table(const Shown& c, const Grid& g,
                                 const std::vector<double>& specials) {
  std::vector<Sample> out;
  double k = g.k0;
  std::size_t j = 0;
  while (k <= g.k1 || j < specials.size()) {
    const double tg = k <= g.k1 ? g.time(k) : std::numeric_limits<double>::infinity();
    const double ts = j < specials.size() ? specials[j] : std::numeric_limits<double>::infinity();
    if (ts <= tg) {
      const Special s = special(c, ts);
      if (s.sided) out.push_back(sample(ts, s.left));
      out.push_back(sample(ts, s.right));
      if (ts == tg) ++k;
      ++j;
    } else {
      out.push_back(sample(tg, c.at(tg)));
      ++k;
    }
  }
  return out;
}

// The page's interpolation between two samples (tableValue in page.js, the same operations):
// quintic Hermite, cubic where a curvature is missing, linear where a slope is.
double interpolate(const Sample& a, const Sample& b, double t) {
  const double h = b.t - a.t, s = (t - a.t) / h;
  if (!std::isfinite(a.slope) || !std::isfinite(b.slope)) return a.value + (b.value - a.value) * s;
  const double s2 = s * s, s3 = s2 * s;
  if (!std::isfinite(a.curvature) || !std::isfinite(b.curvature)) {
    return (2 * s3 - 3 * s2 + 1) * a.value + (s3 - 2 * s2 + s) * h * a.slope +
           (-2 * s3 + 3 * s2) * b.value + (s3 - s2) * h * b.slope;
  }
  const double s4 = s3 * s, s5 = s4 * s, hh = h * h;
  return (1 - 10 * s3 + 15 * s4 - 6 * s5) * a.value + (s - 6 * s3 + 8 * s4 - 3 * s5) * h * a.slope +
         (s2 - 3 * s3 + 3 * s4 - s5) * 0.5 * hh * a.curvature +
         (10 * s3 - 15 * s4 + 6 * s5) * b.value + (-4 * s3 + 7 * s4 - 3 * s5) * h * b.slope +
         (s3 - 2 * s4 + s5) * 0.5 * hh * b.curvature;
}

// Whether the interpolation between a and b is within the bound at the quarter points.
bool within_bound(const Shown& c, double scale, const Sample& a, const Sample& b) {
  for (double q : {0.25, 0.5, 0.75}) {
    const double t = a.t + (b.t - a.t) * q;
    const double exact = c.at(t).value;
    if (!(std::abs(interpolate(a, b, t) - exact) <=
          kReadoutTolerance * std::max(scale, std::abs(exact)))) {
      return false;
    }
  }
  return true;
}

// The time of sample m of n in the interval [a, b] divided evenly: the page computes the same
// double with the same operations.
double division_time(double a, double b, double m, double n) { return a + ((b - a) * m) / n; }

// The table's intervals that need dividing: for each, its index in the table, the number of
// even divisions n, and the n − 1 samples inside it. n is the first of 1, 2, 3, 4, 6, 8, 12, …
// with which every part is within the bound, at most kMaxDivisions.
struct Division {
  std::size_t interval = 0;
  int parts = 1;
  std::vector<Sample> inside;
};
constexpr int kMaxDivisions = 1024;

std::vector<Division> refine(const Shown& c, const std::vector<Sample>& table) {
  std::vector<Division> out;
  const double scale = value_scale(c);
  std::size_t total = 0;
  for (std::size_t i = 0; i + 1 < table.size() && total < kMaxRefineSamples; ++i) {
    const Sample& a = table[i];
    const Sample& b = table[i + 1];
    if (!(b.t > a.t) || !std::isfinite(a.value) || !std::isfinite(b.value)) continue;
    if (within_bound(c, scale, a, b)) continue;
    Division d;
    d.interval = i;
    for (int n = 2; n <= kMaxDivisions; n = n % 3 == 0 ? n / 3 * 4 : n / 2 * 3) {
      d.parts = n;
      d.inside.clear();
      bool good = true;
      Sample previous = a;
      for (int m = 1; m <= n; ++m) {
        Sample next = b;
        if (m < n) {
          const double t = division_time(a.t, b.t, m, n);
          next = sample(t, c.at(t));
          next.value = written_inner(next.value);
        }
        if (m < n) d.inside.push_back(next);
        if (good && !within_bound(c, scale, previous, next)) good = false;
        previous = next;
      }
      if (good) break;
    }
    total += d.inside.size();
    out.push_back(std::move(d));
  }
  return out;
}

// The sides on which a channel repeats its keyed range moved by whole repetition lengths
// (Channel::repetition: shift k·L, value offset k times the first's): wrapped channels on
// both sides, cycle and cycle-offset on theirs. There the page draws the repetitions from the
// pieces of the keyed range, for as many as it shows; oscillate (mirrored), hold and linear
// come as pieces over the exported range.
struct Shifted {
  bool pre = false, post = false;
};
Shifted shifted_repetitions(const Channel& c) {
  Shifted s;
  const double length = c.repetition_length();
  if (c.segments().empty() || !(length > 0) || !std::isfinite(length)) return s;
  const auto by_shift = [](Extrapolation e) {
    return e == Extrapolation::cycle || e == Extrapolation::cycle_offset;
  };
  s.pre = c.wraps() || by_shift(c.pre());
  s.post = c.wraps() || by_shift(c.post());
  return s;
}

void channel_json(std::string& out, const Shown& shown, std::string_view unit, const ViewOptions& o,
                  const ViewFrame& frame, bool own_specials, bool with_points,
                  std::string_view colour) {
  const Channel& c = shown.c;
  // A drawn rotation or an Euler angle: its values are the track's, not the channel's own.
  const bool derived = shown.rotation || shown.euler;
  const double r0 = frame.r0, r1 = frame.r1, frame_width = frame.f1 - frame.f0;
  const Grid grid = frame_grid(frame);
  std::vector<double> own;
  if (own_specials) {
    own = {0.0, std::isfinite(o.duration) && o.duration > 0 ? o.duration : 1.0};
    key_times(c, r0, r1, own);
    std::sort(own.begin(), own.end());
    own.erase(std::unique(own.begin(), own.end()), own.end());
  }
  const std::vector<double>& specials = own_specials ? own : frame.specials;
  out += "{\"name\":" + json_string(shown.name());
  out += ",\"unit\":" + json_string(shown.euler ? std::string_view("deg") : unit);
  if (!colour.empty()) out += ",\"colour\":" + json_string(colour);
  out += ",\"curve\":" + json_string(shown.euler
                                         ? "euler " + std::string(to_string(shown.euler->order())) +
                                               " of " + std::string(curve_label(c))
                                         : std::string(curve_label(c)));
  out += c.wraps() ? ",\"wraps\":true" : ",\"wraps\":false";
  out += ",\"pre\":" + json_string(to_string(c.pre()));
  out += ",\"post\":" + json_string(to_string(c.post()));
  out += ",\"span\":[";
  number(out, c.start());
  out += ',';
  number(out, c.end());
  out += ']';
  if (shown.euler) {
    // The angle about axis `axis` of the track in rotation order `order`: the page shows a
    // track's quaternion components or, in an order chosen, these.
    out += ",\"euler\":{\"track\":" + json_string(shown.euler->rotation().track().name) +
           ",\"order\":" + json_string(to_string(shown.euler->order())) +
           ",\"axis\":" + std::to_string(shown.component) + '}';
  } else if (shown.rotation) {
    // The track and the component: the page says that the drawn quaternion may be −q of what
    // `animcurve eval` prints.
    out += ",\"rotation\":{\"track\":" + json_string(shown.rotation->track().name) +
           ",\"component\":" + std::to_string(shown.component) + '}';
  }
  // The keys where the curve passes: a quaternion component's as drawn.
  auto drawn = [&](std::span<const glm::dvec2> ps) {
    std::vector<glm::dvec2> out_points(ps.begin(), ps.end());
    if (derived) {
      for (glm::dvec2& p : out_points) p.y = shown.at(p.x).value;
    }
    return out_points;
  };
  out += ",\"rep\":";
  // A drawn rotation's repetitions may flip its sign, an Euler angle's its turns: they come as
  // pieces over the exported range instead.
  const Shifted shifted = derived ? Shifted{} : shifted_repetitions(c);
  if (shifted.pre || shifted.post) {
    out += "{\"a\":";
    number(out, c.start());
    out += ",\"L\":";
    number(out, c.repetition_length());
    out += ",\"pre\":";
    if (shifted.pre) {
      number(out, c.repetition(-1).value_offset);
    } else {
      out += "null";
    }
    out += ",\"post\":";
    if (shifted.post) {
      number(out, c.repetition(1).value_offset);
    } else {
      out += "null";
    }
    out += '}';
  } else {
    out += "null";
  }
  out += ",\"keys\":";
  points(out, drawn(c.keys()));
  out += ",\"phantoms\":";
  points(out, drawn(c.phantoms()));
  // The channel's own control points, drawn as squares (as plot draws them): the points as
  // used, which for a B-spline are its de Boor points off the curve. The editor's entries
  // carry the document's points instead (index for index the ones it edits).
  if (with_points) {
    // "control": the points are off the curve (Channel::control_points), drawn with their
    // control polygon.
    if (c.control_points()) out += ",\"control\":true";
    out += ",\"points\":";
    points(out, drawn(c.points()));
  }

  // Handles: the control points of the segments whose inner control points are tangent
  // handles (Channel::has_handles); none for a quaternion component, whose handles shape the
  // stored components, not the normalised rotation drawn.
  out += ",\"handles\":[";
  bool first = true;
  for (std::size_t i = 0; i < c.segments().size(); ++i) {
    if (!c.has_handles(i) || derived) continue;
    const Segment& s = c.segments()[i];
    for (glm::dvec2 p : s.bezier.v) {
      if (!first) out += ',';
      first = false;
      number(out, p.x);
      out += ',';
      number(out, p.y);
    }
  }
  out += ']';

  out += ",\"seam\":";
  // An Euler angle's seam is its quaternion's (whole turns apart are the same rotation).
  if (o.loop && std::isfinite(o.duration) && o.duration > 0 && !shown.euler) {
    const SeamReport seam =
        shown.rotation
            ? analyze_rotation_seam({&shown.rotation->component(0), 4}, o.duration)[shown.component]
            : analyze_loop_seam(c, o.duration);
    out += "{\"continuity\":" + json_string(to_string(seam.continuity)) + ",\"value_jump\":";
    number(out, seam.value_jump);
    out += ",\"slope_jump\":";
    number(out, seam.slope_jump);
    out += ",\"curvature_jump\":";
    number(out, seam.curvature_jump);
    out += '}';
  } else {
    out += "null";
  }

  // The drawn pieces over the exported range, polylines flattened for a deep zoom of the
  // initial frame (kDeepZoom times), so that zooming in keeps them within the tolerance.
  PieceOptions po;
  po.t0 = shifted.pre ? c.start() : r0;
  po.t1 = shifted.post ? c.end() : r1;
  po.t_per_px = frame_width / kFramePixelsT / kDeepZoom;
  po.v_per_px = value_scale(shown) / kFramePixelsV / kDeepZoom;
  po.tolerance_px = 0.25;
  out += ",\"pieces\":[";
  first = true;
  std::vector<CurvePiece> pieces;
  if (shown.euler) {
    pieces = function_pieces(
        c, [&](double t, bool left) { return shown.at(t, left).value; }, po);
  } else if (shown.rotation) {
    pieces = rotation_pieces(*shown.rotation, shown.component, po);
  } else {
    pieces = curve_pieces(c, po);
  }
  for (const CurvePiece& p : pieces) {
    if (!first) out += ',';
    first = false;
    out += "{\"r\":\"";
    out += region_code(p.region);
    out += '"';
    if (p.phantom) out += ",\"f\":1";
    if (p.jump) out += ",\"j\":1";
    if (p.kind == CurvePiece::Kind::cubic) {
      out += ",\"c\":";
      points(out, p.cubic);
    } else {
      out += ",\"p\":";
      if (shown.euler) {
        // An Euler angle's polyline to nine significant digits, far finer than the tolerance
        // it was flattened to, at less than two thirds of the size.
        out += '[';
        for (std::size_t k = 0; k < p.points.size(); ++k) {
          if (k) out += ',';
          slope(out, p.points[k].x);
          out += ',';
          slope(out, p.points[k].y);
        }
        out += ']';
      } else {
        points(out, p.points);
      }
    }
    out += '}';
  }
  out += ']';

  // Exact values, slopes and curvatures (for interpolating between them) on the grid and at
  // the special times; at a special time whose left limit differs, that limit too.
  std::string values = ",\"values\":[", slopes = ",\"slopes\":[", curvatures = ",\"curvatures\":[";
  for (double k = grid.k0; k <= grid.k1; ++k) {
    if (k != grid.k0) {
      values += ',';
      slopes += ',';
      curvatures += ',';
    }
    const Evaluation e = shown.at(grid.time(k));
    shown.value(values, e.value);
    shown.rate(slopes, e.slope);
    slope(curvatures, e.curvature);
  }
  out += values + ']' + slopes + ']' + curvatures + ']';
  std::string sv = ",\"sv\":[", ss = ",\"ss\":[", sc = ",\"sc\":[", left = ",\"left\":[";
  bool any_left = false;
  for (std::size_t j = 0; j < specials.size(); ++j) {
    if (j) {
      sv += ',';
      ss += ',';
      sc += ',';
    }
    const Special s = special(shown, specials[j]);
    shown.value(sv, s.right.value);
    shown.rate(ss, s.right.slope);
    slope(sc, s.right.curvature);
    if (s.sided) {
      if (any_left) left += ',';
      any_left = true;
      left += '[' + std::to_string(j) + ',';
      shown.value(left, s.left.value);
      left += ',';
      shown.rate(left, s.left.slope);
      left += ',';
      slope(left, s.left.curvature);
      left += ']';
    }
  }
  out += sv + ']' + ss + ']' + sc + ']' + left + ']';

  // The samples that refine the table where the interpolation between its samples is not
  // within the readout's bound: per divided interval its index and number of parts, then the
  // samples inside the intervals in time order.
  // An Euler angle is written to nine digits and not refined.
  const std::vector<Division> divisions = shown.euler || !o.refine_readout
                                             ? std::vector<Division>{}
                                             : refine(shown, sample_table(shown, grid, specials));
  if (!divisions.empty()) {
    std::string xn = ",\"xn\":[", xv = ",\"xv\":[", xs = ",\"xs\":[", xc = ",\"xc\":[";
    bool first_sample = true;
    for (std::size_t j = 0; j < divisions.size(); ++j) {
      if (j) xn += ',';
      xn += std::to_string(divisions[j].interval) + ',' + std::to_string(divisions[j].parts);
      for (const Sample& x : divisions[j].inside) {
        if (!first_sample) {
          xv += ',';
          xs += ',';
          xc += ',';
        }
        first_sample = false;
        inner_value(xv, x.value);
        slope(xs, x.slope);
        slope(xc, x.curvature);
      }
    }
    out += xn + ']' + xv + ']' + xs + ']' + xc + ']';
  }
  if (own_specials) {
    out += ",\"st\":[";
    for (std::size_t j = 0; j < specials.size(); ++j) {
      if (j) out += ',';
      number(out, specials[j]);
    }
    out += ']';
  }
  out += '}';
}

// JSON inside <script>: '<' only occurs inside strings, where \u003c means the same and
// cannot end the element ("</script>") or open a comment.
std::string script_safe(std::string json) {
  std::string out;
  out.reserve(json.size());
  for (char ch : json) {
    if (ch == '<') {
      out += "\\u003c";
    } else {
      out += ch;
    }
  }
  return out;
}

}  // namespace

ViewFrame view_frame(std::span<const Channel> channels, const ViewOptions& o) {
  const double duration = std::isfinite(o.duration) && o.duration > 0 ? o.duration : 1.0;
  // The initial frame: the animation [0, L] and every key, with a margin showing how each
  // channel continues; the data cover one more half frame on each side for panning.
  double lo = 0.0, hi = duration;
  for (const Channel& c : channels) {
    if (std::isfinite(c.start())) lo = std::min(lo, c.start());
    if (std::isfinite(c.end())) hi = std::max(hi, c.end());
  }
  double margin = 0.1 * (hi - lo);
  if (!(margin > 0) || !std::isfinite(margin)) margin = 0.1;
  double f0 = lo - margin, f1 = hi + margin;
  if (o.start && std::isfinite(*o.start)) f0 = *o.start;
  if (o.end && std::isfinite(*o.end)) f1 = *o.end;
  if (!(f1 > f0) || !std::isfinite(f1 - f0)) {
    f0 = lo - margin;
    f1 = hi + margin;
  }
  double r0 = f0 - (f1 - f0) / 2, r1 = f1 + (f1 - f0) / 2;
  if (!std::isfinite(r0) || !std::isfinite(r1)) {
    r0 = f0;
    r1 = f1;
  }
  const double per_channel = channels.empty()
                                 ? kMaxGridPerChannel
                                 : std::clamp(kGridBudget / static_cast<double>(channels.size()),
                                              kMinGridPerChannel, kMaxGridPerChannel);
  const Grid grid = make_grid(r0, r1, per_channel);
  ViewFrame frame;
  frame.f0 = f0;
  frame.f1 = f1;
  frame.r0 = r0;
  frame.r1 = r1;
  frame.grid_k0 = grid.k0;
  frame.grid_k1 = grid.k1;
  frame.grid_num = grid.num;
  frame.grid_den = grid.den;
  frame.specials = {0.0, duration};
  for (const Channel& c : channels) key_times(c, r0, r1, frame.specials);
  std::sort(frame.specials.begin(), frame.specials.end());
  frame.specials.erase(std::unique(frame.specials.begin(), frame.specials.end()),
                       frame.specials.end());
  return frame;
}

std::string view_channel_json(const Channel& channel, std::string_view unit,
                              const ViewOptions& options, const ViewFrame& frame, bool own_specials,
                              const DrawnRotation* rotation, std::size_t component,
                              std::string_view colour) {
  std::string out;
  channel_json(out, Shown{channel, rotation, component}, unit, options, frame, own_specials,
               !own_specials, colour);
  return out;
}

std::string view_data_json(std::span<const Channel> channels, const ViewOptions& o,
                           const ViewFrame& frame) {
  const double duration = std::isfinite(o.duration) && o.duration > 0 ? o.duration : 1.0;
  const Grid grid = frame_grid(frame);
  const ShownRotations rotations(channels, o.track_channels.empty() ? channels : o.track_channels,
                                 o.tracks);
  const std::vector<std::string> colours = channel_colours(channels);
  std::string data = "{\"title\":" + json_string(o.title) + ",\"duration\":";
  number(data, duration);
  data += o.loop ? ",\"loop\":true" : ",\"loop\":false";
  data += ",\"fps\":";
  number(data, std::isfinite(o.fps) && o.fps > 0 ? o.fps : 30.0);
  data += ",\"frame\":[";
  number(data, frame.f0);
  data += ',';
  number(data, frame.f1);
  data += "],\"range\":[";
  number(data, frame.r0);
  data += ',';
  number(data, frame.r1);
  data += "],\"grid\":";
  if (grid.empty()) {
    data += "null";
  } else {
    data += "{\"k0\":";
    number(data, grid.k0);
    data += ",\"k1\":";
    number(data, grid.k1);
    data += ",\"num\":";
    number(data, grid.num);
    data += ",\"den\":";
    number(data, grid.den);
    data += '}';
  }
  data += ",\"specials\":[";
  for (std::size_t j = 0; j < frame.specials.size(); ++j) {
    if (j) data += ',';
    number(data, frame.specials[j]);
  }
  data += "],\"channels\":[";
  for (std::size_t i = 0; i < channels.size(); ++i) {
    if (i) data += ",\n";
    const std::string_view unit = i < o.units.size() ? std::string_view(o.units[i]) : "";
    // A channel whose own key times are few against the scene's carries its own special
    // times, so that a big scene does not write every channel's value at every channel's keys.
    std::vector<double> own;
    key_times(channels[i], frame.r0, frame.r1, own);
    const bool own_specials = 4 * (own.size() + 2) < frame.specials.size();
    channel_json(data, Shown{channels[i], rotations.rotation(i), rotations.component(i)}, unit, o,
                 frame, own_specials, true, colours[i]);
  }
  // Each quaternion track shown, as Euler angles in every rotation order: three entries a
  // track and order, after the channels, in the colours of its x, y and z (else of the first
  // component shown). The page shows either the quaternions or the angles of one order.
  std::vector<const DrawnRotation*> tracks;
  std::vector<std::array<std::string, 3>> track_colours;
  for (std::size_t i = 0; i < channels.size(); ++i) {
    const DrawnRotation* r = rotations.rotation(i);
    if (!r) continue;
    const auto at = std::find(tracks.begin(), tracks.end(), r);
    const std::size_t k = static_cast<std::size_t>(at - tracks.begin());
    if (at == tracks.end()) {
      tracks.push_back(r);
      track_colours.push_back({colours[i], colours[i], colours[i]});
    }
    if (rotations.component(i) < 3) track_colours[k][rotations.component(i)] = colours[i];
  }
  std::vector<double> samples = frame.specials;
  for (double k = grid.k0; k <= grid.k1; ++k) samples.push_back(grid.time(k));
  for (std::size_t n = 0; n < tracks.size(); ++n) {
    std::vector<double> times = samples;
    for (const Knot& k : tracks[n]->component(0).knots()) {
      if (k.t >= frame.r0 && k.t <= frame.r1) times.push_back(k.t);
    }
    std::sort(times.begin(), times.end());
    times.erase(std::unique(times.begin(), times.end()), times.end());
    for (std::size_t order = 0; order < std::size(kRotationOrderNames); ++order) {
      const EulerCurves euler(*tracks[n], static_cast<RotationOrder>(order), times, frame.specials);
      for (std::size_t axis = 0; axis < 3; ++axis) {
        data += ",\n";
        channel_json(data, Shown{tracks[n]->component(0), tracks[n], axis, &euler}, "deg", o, frame,
                     false, true, track_colours[n][axis]);
      }
    }
  }
  data += "]}";
  return data;
}

std::string view_html(std::span<const Channel> channels, const ViewOptions& o) {
  return view_page_html(view_data_json(channels, o, view_frame(channels, o)), PageMode::view);
}

std::string view_page_html(std::string_view data_json, PageMode mode) {
  // The page: the template with its style, script and data in place of the markers.
  std::string page = view_page::file("page.html");
  const std::string style = view_page::file("page.css");
  std::string script = view_page::file("page.js");
  if (mode == PageMode::editor) script += view_page::file("edit.js");
  const std::string safe = script_safe(std::string(data_json));
  std::string out;
  out.reserve(page.size() + style.size() + script.size() + safe.size());
  const std::string_view markers[] = {"@STYLE@", "@DATA@", "@SCRIPT@"};
  const std::string_view contents[] = {style, safe, script};
  std::size_t at = 0;
  for (;;) {
    std::size_t best = std::string::npos, which = 0;
    for (std::size_t m = 0; m < 3; ++m) {
      const std::size_t found = page.find(markers[m], at);
      if (found < best) {
        best = found;
        which = m;
      }
    }
    if (best == std::string::npos) break;
    out.append(page, at, best - at);
    out += contents[which];
    at = best + markers[which].size();
  }
  out.append(page, at, std::string::npos);
  return out;
}

}  // namespace animcurve
