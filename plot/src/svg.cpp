// The graph-editor SVG: one panel per channel. Curves are tessellated by the engine's adaptive
// DisplayBezier after their control points are mapped to pixels (flatness is affine-dependent),
// so the polyline is as fine as the picture needs and no finer.
#include <animcurve/plot/svg.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string_view>
#include <vector>

#include <animcurve/engine/display.hpp>

namespace animcurve {

namespace {

// Layout, in pixels.
constexpr double kLeft = 74;          // room for the θ tick labels
constexpr double kRight = 22;
constexpr double kHeader = 62;        // title and legend
constexpr double kPanelTitle = 26;    // above each plot area
constexpr double kPanelAxis = 30;     // below each plot area: time tick labels
constexpr double kFooter = 24;        // "t (s)"
constexpr double kDefaultPlotHeight = 150;
constexpr double kMinPlotHeight = 40;

// Beyond this many repeated copies of the keyed range, extrapolation is drawn from values
// sampled per pixel instead (a far zoom-out of a short cycle).
constexpr double kMaxCopies = 400;

constexpr std::string_view kCurveColour = "#1f5fbf";
constexpr std::string_view kHandleColour = "#8a8f98";
constexpr std::string_view kWindowFill = "#eef3fb";
constexpr std::string_view kWindowEdge = "#8ea3c4";
constexpr std::string_view kGrid = "#e6e6e6";
constexpr std::string_view kFrame = "#b9bec6";
constexpr std::string_view kText = "#2b2f36";
constexpr std::string_view kMuted = "#6b717b";

std::string num(double x) {
  if (!std::isfinite(x)) x = 0;
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.2f", x);
  std::string s = buffer;
  // Trim "12.50" → "12.5" and "12.00" → "12" to keep the file small; never print "-0".
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  if (s == "-0" || s.empty()) s = "0";
  return s;
}

std::string xml_escape(std::string_view text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default:
        // XML 1.0 forbids most control characters even when escaped.
        if (static_cast<unsigned char>(c) < 0x20 && c != '\t' && c != '\n') {
          out += '?';
        } else {
          out += c;
        }
    }
  }
  return out;
}

// A "nice" 1-2-5 tick spacing giving about `target` intervals over `range`.
double nice_step(double range, double target) {
  const double raw = range / target;
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  const double norm = raw / magnitude;
  const double nice = norm < 1.5 ? 1 : norm < 3 ? 2 : norm < 7 ? 5 : 10;
  return nice * magnitude;
}

struct Ticks {
  std::vector<double> values;
  std::vector<std::string> labels;
};

Ticks make_ticks(double lo, double hi, double target) {
  Ticks ticks;
  const double range = hi - lo;
  if (!(range > 0) || !std::isfinite(range)) return ticks;
  const double step = nice_step(range, target);
  if (!(step > 0) || !std::isfinite(step)) return ticks;
  const double first = std::ceil(lo / step - 1e-9);
  const double last = std::floor(hi / step + 1e-9);
  if (!(last - first < 100)) return ticks;
  const int decimals = std::max(0, static_cast<int>(-std::floor(std::log10(step) + 1e-9)));
  for (double k = first; k <= last; ++k) {
    const double v = k * step;
    char buffer[64];
    if (k == 0) {
      std::snprintf(buffer, sizeof buffer, "0");
    } else if (std::abs(v) >= 1e6 || decimals > 6) {
      std::snprintf(buffer, sizeof buffer, "%.3g", v);
    } else {
      std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
    }
    ticks.values.push_back(v);
    ticks.labels.emplace_back(buffer);
  }
  return ticks;
}

// Maps (t, θ) to pixels for one panel.
struct Frame {
  double x0, x1, y0, y1;  // plot area: left, right, top, bottom
  double t0, t1;          // time range shown
  double lo, hi;          // θ range shown
  glm::dvec2 operator()(glm::dvec2 p) const {
    return {x0 + (p.x - t0) / (t1 - t0) * (x1 - x0), y1 - (p.y - lo) / (hi - lo) * (y1 - y0)};
  }
  double x(double t) const { return x0 + (t - t0) / (t1 - t0) * (x1 - x0); }
  double y(double v) const { return y1 - (v - lo) / (hi - lo) * (y1 - y0); }
};

// An affine copy of the keyed range: t ↦ shift + (mirrored ? −t : t), θ ↦ θ + offset.
struct Copy {
  double shift = 0;
  bool mirrored = false;
  double offset = 0;
  glm::dvec2 operator()(glm::dvec2 p) const {
    return {mirrored ? shift - p.x : shift + p.x, p.y + offset};
  }
};

// The piece of a pixel-space segment with x in [xa, xb]; x(u) is monotonic in u (channels
// guarantee monotonic t(u)), inverted as channels invert t(u). Empty when the segment misses
// the range.
std::optional<CubicBezier> clip_x(CubicBezier b, double xa, double xb) {
  if (b.v[0].x > b.v[3].x) b = CubicBezier{{b.v[3], b.v[2], b.v[1], b.v[0]}};
  if (b.v[3].x < xa || b.v[0].x > xb) return std::nullopt;
  const double u0 = b.v[0].x < xa ? solve_time(b, xa) : 0.0;
  const double u1 = b.v[3].x > xb ? solve_time(b, xb) : 1.0;
  if (u0 == 0.0 && u1 == 1.0) return b;
  if (!(u1 > u0)) return std::nullopt;
  return b.sub(u0, u1);
}

// A polyline in pixels, written as SVG path data; points closer than a fraction of a pixel to
// the previous one are dropped (they cannot be seen and only grow the file).
class PathData {
 public:
  void move(glm::dvec2 p) {
    flush_pending();
    text_ += "M" + num(p.x) + " " + num(p.y);
    last_ = p;
    started_ = true;
  }
  void line(glm::dvec2 p) {
    if (!started_) return move(p);
    if (std::abs(p.x - last_.x) < 0.25 && std::abs(p.y - last_.y) < 0.25) {
      pending_ = p;
      has_pending_ = true;
      return;
    }
    has_pending_ = false;
    text_ += "L" + num(p.x) + " " + num(p.y);
    last_ = p;
  }
  // Appends a polyline: joined to the current one when it starts where that ends.
  void polyline(const std::vector<glm::dvec2>& points, bool join) {
    if (points.empty()) return;
    if (started_ && join) {
      line(points.front());
    } else {
      move(points.front());
    }
    for (std::size_t i = 1; i < points.size(); ++i) line(points[i]);
  }
  std::string finish() {
    flush_pending();
    return text_;
  }
  bool empty() const { return text_.empty(); }

 private:
  void flush_pending() {
    if (has_pending_) text_ += "L" + num(pending_.x) + " " + num(pending_.y);
    has_pending_ = false;
  }
  std::string text_;
  glm::dvec2 last_{}, pending_{};
  bool started_ = false, has_pending_ = false;
};

// The drawable (t, θ) Bézier of a segment: a step segment is flat at its starting value.
// A held-next segment is flat at its ending value (it leaves its key at once).
CubicBezier drawable(const Segment& s) {
  if (s.kind != SegmentKind::constant && s.kind != SegmentKind::constant_next) return s.bezier;
  const double y = s.kind == SegmentKind::constant ? s.bezier.v[0].y : s.bezier.v[3].y;
  const glm::dvec2 a{s.bezier.v[0].x, y};
  const glm::dvec2 b{s.bezier.v[3].x, y};
  return CubicBezier{{a, a + (b - a) / 3.0, a + 2.0 * (b - a) / 3.0, b}};
}

// An easing segment is not a cubic: sampled at least every 2 pixels of its width.
void draw_easing(const Segment& s, const Copy& copy, const Frame& f, std::vector<glm::dvec2>& points) {
  const glm::dvec2 a = s.bezier.v[0], b = s.bezier.v[3];
  const double width = std::abs(f(copy(b)).x - f(copy(a)).x);
  const int n = static_cast<int>(std::clamp(width / 2.0, 16.0, 4000.0));
  points.clear();
  for (int k = 0; k <= n; ++k) {
    const double x = (b.x - a.x) * k / n;
    const double v = k == 0   ? a.y
                     : k == n ? b.y
                              : evaluate_easing(s.easing, x, a.y, b.y - a.y, b.x - a.x).value;
    points.push_back(f(copy({a.x + x, v})));
  }
}

// Tessellates the channel's segments, mapped by `copy` then to pixels, into `path`.
void draw_segments(const Channel& c, const Copy& copy, const Frame& f, PathData& path) {
  DisplayOptions display;
  display.max_depth = 10;
  const double xa = f.x0 - 2, xb = f.x1 + 2;
  std::vector<glm::dvec2> points;
  bool join = false;
  const auto segments = c.segments();
  // Visit in drawing (left to right) order so consecutive pieces join.
  for (std::size_t n = 0; n < segments.size(); ++n) {
    const std::size_t i = copy.mirrored ? segments.size() - 1 - n : n;
    if (segments[i].kind == SegmentKind::easing) {
      draw_easing(segments[i], copy, f, points);
      if (copy.mirrored) std::reverse(points.begin(), points.end());
      path.polyline(points, join);
      join = true;
      continue;
    }
    CubicBezier b = drawable(segments[i]);
    for (glm::dvec2& v : b.v) v = f(copy(v));
    std::optional<CubicBezier> piece = clip_x(b, xa, xb);
    if (!piece) {
      join = false;
      continue;
    }
    points.clear();
    const glm::dvec2 lo = glm::min(glm::min(piece->v[0], piece->v[1]),
                                   glm::min(piece->v[2], piece->v[3]));
    const glm::dvec2 hi = glm::max(glm::max(piece->v[0], piece->v[1]),
                                   glm::max(piece->v[2], piece->v[3]));
    if (hi.x - lo.x < 0.5 && hi.y - lo.y < 0.5) {
      points = {piece->v[0], piece->v[3]};
    } else {
      display_bezier(*piece, points, display);
    }
    // A step jumps at each key: the riser joins the previous flat piece to this one.
    path.polyline(points, join);
    join = true;
  }
}

// The values of the channel sampled per pixel over [ta, tb], as a polyline (for far
// zoom-outs of a repeating channel, where copying segments would be wasteful).
void draw_sampled(const Channel& c, double ta, double tb, const Frame& f, PathData& path) {
  if (!(tb > ta)) return;
  const double pixels = std::max(2.0, (f.x(tb) - f.x(ta)) * 2);
  const int n = static_cast<int>(std::min(pixels, 40000.0));
  std::vector<glm::dvec2> points;
  for (int k = 0; k <= n; ++k) {
    const double t = ta + (tb - ta) * k / n;
    points.push_back(f({t, c.value(t)}));
  }
  path.polyline(points, false);
}

// The repetitions k (≠ 0) of the keyed range [a, b] that fall inside [ta, tb].
struct Span {
  double first = 1, last = 0;
};
Span repetitions(double a, double s, double ta, double tb) {
  return {std::floor((ta - a) / s), std::floor((tb - a) / s)};
}

void draw_extrapolation(const Channel& c, const Frame& f, PathData& path) {
  const double a = c.start(), b = c.end();
  if (c.segments().empty()) {
    // A constant: one value everywhere.
    const double v = c.value(a);
    path.move(f({f.t0, v}));
    path.line(f({f.t1, v}));
    return;
  }
  const double span = c.wraps() ? c.period() : b - a;
  if (!(span > 0)) return;
  auto copies = [&](double ta, double tb) {
    const Span r = repetitions(a, span, ta, tb);
    if (r.last - r.first > kMaxCopies) {
      draw_sampled(c, ta, tb, f, path);
      return;
    }
    for (double k = r.first; k <= r.last; ++k) {
      if (k == 0) continue;
      const double lo = std::max(ta, a + k * span), hi = std::min(tb, a + (k + 1) * span);
      if (!(hi > lo)) continue;
      Copy copy;
      if (c.wraps()) {
        copy.shift = k * span;
      } else {
        const Channel::TimeMap m = c.map_time(a + (k + 0.5) * span);
        copy.mirrored = m.mirrored;
        copy.offset = m.value_offset;
        copy.shift = m.mirrored ? a + k * span + b : k * span;
      }
      draw_segments(c, copy, f, path);
    }
  };
  auto straight = [&](double from, double to) {
    path.move(f({from, c.value(from)}));
    path.line(f({to, c.value(to)}));
  };
  if (c.wraps()) {
    copies(f.t0, f.t1);
    return;
  }
  const bool pre_repeats = c.pre() != Extrapolation::hold && c.pre() != Extrapolation::linear;
  const bool post_repeats = c.post() != Extrapolation::hold && c.post() != Extrapolation::linear;
  if (f.t0 < a) {
    if (pre_repeats) {
      copies(f.t0, std::min(a, f.t1));
    } else {
      straight(a, f.t0);
    }
  }
  if (f.t1 > b) {
    if (post_repeats) {
      copies(std::max(b, f.t0), f.t1);
    } else {
      straight(b, f.t1);
    }
  }
}

// The θ range a panel shows: the curve over the time range (sampled) and the keys inside it,
// widened to the handles when that does not squash the curve.
std::pair<double, double> value_range(const Channel& c, double t0, double t1, int samples) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  auto take = [&](double v) {
    if (std::isfinite(v)) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  };
  for (int k = 0; k <= samples; ++k) take(c.value(t0 + (t1 - t0) * k / samples));
  for (glm::dvec2 p : c.keys()) {
    if (p.x >= t0 && p.x <= t1) take(p.y);
  }
  if (!(hi >= lo)) lo = hi = 0;
  const double room = std::max(hi - lo, 1e-12 * std::max(std::abs(lo), std::abs(hi)));
  for (glm::dvec2 p : c.points()) {
    if (p.x >= t0 && p.x <= t1 && p.y >= lo - 1.5 * room && p.y <= hi + 1.5 * room) take(p.y);
  }
  double range = hi - lo;
  const double magnitude = std::max(std::abs(lo), std::abs(hi));
  if (!(range > 1e-9 * magnitude) || !(range > 0)) {
    // A flat curve: centre it in a band that still gives readable ticks.
    const double half = magnitude > 0 ? 0.1 * magnitude : 1.0;
    lo -= half;
    hi += half;
    range = hi - lo;
  }
  return {lo - 0.08 * range, hi + 0.08 * range};
}

std::string panel_caption(const Channel& c) {
  // A channel named after its curve type (a gallery) need not say the type twice.
  const std::string_view curve = c.key_form() ? std::string_view("keys") : to_string(c.curve());
  std::string s = c.name() == curve ? std::string() : std::string(curve) + " · ";
  s += std::to_string(c.keys().size()) + (c.keys().size() == 1 ? " key" : " keys");
  if (c.wraps()) {
    s += " · wraps";
  } else {
    s += " · pre " + std::string(to_string(c.pre())) + ", post " +
         std::string(to_string(c.post()));
  }
  if (!c.repairs().empty()) {
    s += " · " + std::to_string(c.repairs().size()) +
         (c.repairs().size() == 1 ? " repair" : " repairs");
  }
  return s;
}

class Svg {
 public:
  void raw(std::string_view s) { out_ += s; }
  void line(glm::dvec2 a, glm::dvec2 b, std::string_view style) {
    out_ += "<line x1=\"" + num(a.x) + "\" y1=\"" + num(a.y) + "\" x2=\"" + num(b.x) +
            "\" y2=\"" + num(b.y) + "\" " + std::string(style) + "/>\n";
  }
  void text(double x, double y, std::string_view content, std::string_view style) {
    out_ += "<text x=\"" + num(x) + "\" y=\"" + num(y) + "\" " + std::string(style) + ">" +
            xml_escape(content) + "</text>\n";
  }
  void circle(glm::dvec2 p, double r, std::string_view style) {
    out_ += "<circle cx=\"" + num(p.x) + "\" cy=\"" + num(p.y) + "\" r=\"" + num(r) + "\" " +
            std::string(style) + "/>\n";
  }
  void square(glm::dvec2 p, double half, std::string_view style) {
    out_ += "<rect x=\"" + num(p.x - half) + "\" y=\"" + num(p.y - half) + "\" width=\"" +
            num(2 * half) + "\" height=\"" + num(2 * half) + "\" " + std::string(style) +
            "/>\n";
  }
  void rect(double x, double y, double w, double h, std::string_view style) {
    out_ += "<rect x=\"" + num(x) + "\" y=\"" + num(y) + "\" width=\"" + num(w) +
            "\" height=\"" + num(h) + "\" " + std::string(style) + "/>\n";
  }
  std::string& str() { return out_; }

 private:
  std::string out_;
};

// Which points of a bezier channel are handles, and the key each belongs to ("every third
// point is a key, the two between are its handles; leftovers are keys joined by lines").
struct HandleLink {
  std::size_t handle;
  glm::dvec2 key;
};
std::vector<HandleLink> bezier_handles(const Channel& c) {
  std::vector<HandleLink> links;
  const auto p = c.points();
  const std::size_t n = p.size();
  if (n < 3) return links;
  // A wrapped curve whose point count is a multiple of three closes with a Bézier segment whose
  // end key is the phantom of the first key.
  const bool closing = c.wraps() && n % 3 == 0;
  const std::size_t groups = closing ? n / 3 : (n - 1) / 3;
  const glm::dvec2 phantom_first = p[0] + glm::dvec2(c.period(), 0.0);
  for (std::size_t g = 0; g < groups; ++g) {
    const std::size_t k = 3 * g;
    links.push_back({k + 1, p[k]});
    links.push_back({k + 2, k + 3 < n ? p[k + 3] : phantom_first});
  }
  return links;
}

void draw_controls(const Channel& c, const Frame& f, Svg& svg) {
  const std::string handle_line =
      "stroke=\"" + std::string(kHandleColour) + "\" stroke-width=\"1\"";
  const std::string handle_dot = "fill=\"#ffffff\" stroke=\"" + std::string(kHandleColour) +
                                 "\" stroke-width=\"1.2\"";
  if (c.key_form()) {
    // The tangent handles of the Bézier and Hermite segments, as a graph editor shows them.
    for (const Segment& s : c.segments()) {
      if (s.kind != SegmentKind::bezier && s.kind != SegmentKind::hermite) continue;
      const CubicBezier& b = s.bezier;
      svg.line(f(b.v[0]), f(b.v[1]), handle_line);
      svg.line(f(b.v[3]), f(b.v[2]), handle_line);
      svg.square(f(b.v[1]), 2.4, handle_dot);
      svg.square(f(b.v[2]), 2.4, handle_dot);
    }
    return;
  }
  switch (c.curve()) {
    case CurveType::bezier: {
      for (const HandleLink& h : bezier_handles(c)) {
        svg.line(f(h.key), f(c.points()[h.handle]), handle_line);
        svg.square(f(c.points()[h.handle]), 2.6, handle_dot);
      }
      break;
    }
    case CurveType::hermite: {
      // The slopes as handles at a third of each interval, as a graph editor shows tangents.
      for (const Segment& s : c.segments()) {
        const CubicBezier& b = s.bezier;
        svg.line(f(b.v[0]), f(b.v[1]), handle_line);
        svg.line(f(b.v[3]), f(b.v[2]), handle_line);
        svg.square(f(b.v[1]), 2.2, handle_dot);
        svg.square(f(b.v[2]), 2.2, handle_dot);
      }
      break;
    }
    case CurveType::b_spline: {
      // De Boor points are not on the curve: show their control polygon (closed when wrapped).
      std::string points;
      for (glm::dvec2 p : c.points()) points += num(f(p).x) + "," + num(f(p).y) + " ";
      if (c.wraps() && !c.phantoms().empty()) {
        for (glm::dvec2 p : c.phantoms()) {
          if (p.x > c.points().back().x) {
            points += num(f(p).x) + "," + num(f(p).y) + " ";
            break;
          }
        }
      }
      svg.raw("<polyline class=\"control-polygon\" points=\"" + points +
              "\" fill=\"none\" stroke=\"" + std::string(kHandleColour) +
              "\" stroke-width=\"1\" stroke-dasharray=\"3 3\"/>\n");
      for (glm::dvec2 p : c.points()) svg.square(f(p), 3, handle_dot);
      break;
    }
    default:
      break;
  }
}

}  // namespace

std::string plot_svg(std::span<const Channel> channels, const PlotOptions& options) {
  const double width = std::max(200, options.width);
  const std::size_t panels = std::max<std::size_t>(1, channels.size());
  double plot_height = kDefaultPlotHeight;
  if (options.height > 0) {
    const double available = options.height - kHeader - kFooter;
    plot_height = std::max(kMinPlotHeight,
                           available / static_cast<double>(panels) - kPanelTitle - kPanelAxis);
  }
  const double panel_height = kPanelTitle + plot_height + kPanelAxis;
  const double height = options.height > 0
                            ? std::max<double>(options.height,
                                               kHeader + kFooter + panel_height * panels)
                            : kHeader + kFooter + panel_height * static_cast<double>(panels);
  double t0 = options.start, t1 = options.end;
  if (!std::isfinite(t0) || !std::isfinite(t1) || !(t1 > t0)) {
    t0 = 0;
    t1 = 1;
  }
  const double loop_length =
      std::isfinite(options.loop_length) && options.loop_length > 0 ? options.loop_length : 0;

  Svg svg;
  svg.raw("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
  svg.raw("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + num(width) + "\" height=\"" +
          num(height) + "\" viewBox=\"0 0 " + num(width) + " " + num(height) +
          "\" font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\">\n");
  svg.rect(0, 0, width, height, "fill=\"#ffffff\"");

  // Title and legend.
  const std::string title = options.title.empty() ? std::string("animcurve plot") : options.title;
  svg.text(kLeft, 26, title, "font-size=\"17\" font-weight=\"bold\" fill=\"" +
                                 std::string(kText) + "\"");
  {
    double x = kLeft;
    const double y = 48;
    const std::string legend = "font-size=\"11\" fill=\"" + std::string(kMuted) + "\"";
    auto item = [&](std::string_view label, double advance) {
      svg.text(x, y + 4, label, legend);
      x += advance;
    };
    svg.line({x, y}, {x + 22, y}, "stroke=\"" + std::string(kCurveColour) + "\" stroke-width=\"2\"");
    x += 28;
    item("curve", 46);
    svg.line({x, y}, {x + 22, y}, "stroke=\"" + std::string(kCurveColour) +
                                      "\" stroke-width=\"1.5\" stroke-dasharray=\"5 3\"" +
                                      " opacity=\"0.75\"");
    x += 28;
    item("extrapolated", 84);
    svg.circle({x + 4, y}, 3.5, "fill=\"" + std::string(kCurveColour) + "\"");
    x += 12;
    item("key", 34);
    svg.circle({x + 4, y}, 3.5, "fill=\"" + std::string(kCurveColour) + "\" opacity=\"0.3\"");
    x += 12;
    item("phantom key", 82);
    svg.square({x + 4, y}, 2.6, "fill=\"#ffffff\" stroke=\"" + std::string(kHandleColour) + "\"");
    x += 12;
    item("handle / de Boor point", 144);
    if (loop_length > 0) {
      svg.rect(x, y - 6, 22, 12, "fill=\"" + std::string(kWindowFill) + "\" stroke=\"" +
                                     std::string(kWindowEdge) + "\" stroke-dasharray=\"3 2\"");
      x += 28;
      item(options.loop ? "loop window [0, L]" : "animation [0, L]", 0);
    }
  }

  const double x0 = kLeft, x1 = width - kRight;
  const int samples = static_cast<int>(std::clamp((x1 - x0) * 2, 100.0, 4000.0));
  const Ticks time_ticks = make_ticks(t0, t1, std::max(2.0, (x1 - x0) / 90));
  const std::string curve_style = "fill=\"none\" stroke=\"" + std::string(kCurveColour) +
                                  "\" stroke-width=\"2\" stroke-linejoin=\"round\"";
  const std::string extrapolated_style =
      "fill=\"none\" stroke=\"" + std::string(kCurveColour) +
      "\" stroke-width=\"1.5\" stroke-dasharray=\"6 4\" opacity=\"0.75\"";
  const std::string key_style =
      "fill=\"" + std::string(kCurveColour) + "\" stroke=\"#ffffff\" stroke-width=\"1\"";
  const std::string phantom_style = "fill=\"" + std::string(kCurveColour) +
                                    "\" opacity=\"0.3\" stroke=\"#ffffff\" stroke-width=\"1\"";
  const std::string tick_label_style =
      "font-size=\"10.5\" fill=\"" + std::string(kMuted) + "\"";

  for (std::size_t i = 0; i < channels.size(); ++i) {
    const Channel& c = channels[i];
    const double top = kHeader + panel_height * static_cast<double>(i);
    const auto [lo, hi] = value_range(c, t0, t1, samples);
    const Frame f{x0, x1, top + kPanelTitle, top + kPanelTitle + plot_height, t0, t1, lo, hi};
    const std::string clip = "clip" + std::to_string(i);

    svg.raw("<g class=\"panel\">\n");
    svg.raw("<defs><clipPath id=\"" + clip + "\"><rect x=\"" + num(f.x0) + "\" y=\"" +
            num(f.y0) + "\" width=\"" + num(f.x1 - f.x0) + "\" height=\"" + num(f.y1 - f.y0) +
            "\"/></clipPath></defs>\n");
    svg.raw("<text x=\"" + num(f.x0) + "\" y=\"" + num(top + 17) +
            "\" font-size=\"13\" fill=\"" + std::string(kText) + "\"><tspan font-weight=\"bold\">" +
            xml_escape(c.name()) + "</tspan><tspan fill=\"" + std::string(kMuted) +
            "\" font-size=\"11.5\">   " + xml_escape(panel_caption(c)) + "</tspan></text>\n");

    // Background, [0, L] window, grid.
    svg.raw("<g clip-path=\"url(#" + clip + ")\">\n");
    if (loop_length > 0 && loop_length > t0 && 0 < t1) {
      const double wx0 = std::max(f.x0, f.x(0)), wx1 = std::min(f.x1, f.x(loop_length));
      svg.rect(wx0, f.y0, wx1 - wx0, f.y1 - f.y0, "fill=\"" + std::string(kWindowFill) + "\"");
    }
    const Ticks value_ticks = make_ticks(lo, hi, std::max(2.0, plot_height / 38));
    for (double v : value_ticks.values) {
      svg.line({f.x0, f.y(v)}, {f.x1, f.y(v)}, "stroke=\"" + std::string(kGrid) + "\"");
    }
    for (double t : time_ticks.values) {
      svg.line({f.x(t), f.y0}, {f.x(t), f.y1}, "stroke=\"" + std::string(kGrid) + "\"");
    }
    if (lo < 0 && hi > 0) {
      svg.line({f.x0, f.y(0)}, {f.x1, f.y(0)}, "stroke=\"#c8ccd2\"");
    }
    if (loop_length > 0) {
      for (double t : {0.0, loop_length}) {
        if (t >= t0 && t <= t1) {
          svg.line({f.x(t), f.y0}, {f.x(t), f.y1},
                   "stroke=\"" + std::string(kWindowEdge) + "\" stroke-dasharray=\"4 3\"");
        }
      }
    }

    // Handles and control polygons under the curve, the curve, then keys on top.
    draw_controls(c, f, svg);
    PathData extrapolated;
    draw_extrapolation(c, f, extrapolated);
    if (!extrapolated.empty()) {
      svg.raw("<path class=\"extrapolated\" d=\"" + extrapolated.finish() + "\" " +
              extrapolated_style + "/>\n");
    }
    PathData curve;
    draw_segments(c, Copy{}, f, curve);
    if (!c.segments().empty() && !c.wraps() &&
        drawable(c.segments().back()).v[3].y != c.value(c.end())) {
      // The last key's value starts at the end of the last flat piece (a step, a held key).
      curve.line(f({c.end(), c.value(c.end())}));
    }
    if (c.segments().empty()) {
      const glm::dvec2 k = f({c.start(), c.value(c.start())});
      curve.move(k);
      curve.line(k);
    }
    svg.raw("<path class=\"curve\" data-channel=\"" + xml_escape(c.name()) + "\" d=\"" +
            curve.finish() + "\" " + curve_style + "/>\n");
    for (glm::dvec2 p : c.phantoms()) {
      if (p.x >= t0 && p.x <= t1) svg.circle(f(p), 3.6, phantom_style);
    }
    for (glm::dvec2 p : c.keys()) {
      if (p.x >= t0 - (t1 - t0) && p.x <= t1 + (t1 - t0)) svg.circle(f(p), 3.6, key_style);
    }
    svg.raw("</g>\n");

    // Frame and tick labels.
    svg.rect(f.x0, f.y0, f.x1 - f.x0, f.y1 - f.y0,
             "fill=\"none\" stroke=\"" + std::string(kFrame) + "\"");
    for (std::size_t k = 0; k < value_ticks.values.size(); ++k) {
      const double y = f.y(value_ticks.values[k]);
      svg.line({f.x0 - 4, y}, {f.x0, y}, "stroke=\"" + std::string(kFrame) + "\"");
      svg.text(f.x0 - 7, y + 3.5, value_ticks.labels[k], tick_label_style + " text-anchor=\"end\"");
    }
    for (std::size_t k = 0; k < time_ticks.values.size(); ++k) {
      const double x = f.x(time_ticks.values[k]);
      svg.line({x, f.y1}, {x, f.y1 + 4}, "stroke=\"" + std::string(kFrame) + "\"");
      svg.text(x, f.y1 + 16, time_ticks.labels[k], tick_label_style + " text-anchor=\"middle\"");
    }
    if (loop_length > 0 && loop_length >= t0 && loop_length <= t1) {
      svg.text(f.x(loop_length) + 3, f.y0 + 11, "L", "font-size=\"10\" font-style=\"italic\" fill=\"" +
                                                  std::string(kWindowEdge) + "\"");
    }
    svg.raw("</g>\n");
  }
  svg.text(x1, height - 8, "t (s)", tick_label_style + " text-anchor=\"end\"");
  svg.raw("</svg>\n");
  return std::move(svg.str());
}

}  // namespace animcurve
