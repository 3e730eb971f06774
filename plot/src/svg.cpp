// The graph-editor SVG: one panel per channel, or one panel for all (overlay). Curves are the
// channels' own cubic segments written as SVG cubic commands (C) after their control points
// are mapped to pixels (an affine map keeps a cubic a cubic); only what is not a cubic (easing)
// is flattened, to within a quarter pixel (animcurve/plot/pieces.hpp).
#include <animcurve/plot/svg.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include <glm/common.hpp>

#include <animcurve/engine/bezier.hpp>
#include <animcurve/plot/palette.hpp>
#include <animcurve/plot/pieces.hpp>
#include <animcurve/plot/rotation.hpp>

namespace animcurve {

namespace {

// Layout, in pixels.
constexpr double kLeft = 80;  // room for the θ tick labels and the unit
constexpr double kRight = 22;
constexpr double kHeaderOneRow = 62;  // title and one row of legend
constexpr double kLegendRow = 18;     // each further row of legend
constexpr double kPanelTitle = 26;    // above each plot area
constexpr double kPanelAxis = 30;     // below each plot area: time tick labels
constexpr double kFooter = 24;        // "t (s)"
constexpr double kDefaultPlotHeight = 150;
constexpr double kDefaultOverlayHeight = 360;
constexpr double kMinPlotHeight = 40;
constexpr double kMinOverlayHeight = 80;

// Handles are drawn only for keys at least this far (in pixels) right of the last key whose
// handles were drawn: where keys crowd (many hermite keys per pixel column) a readable subset
// keeps its handles. Keys are always drawn.
constexpr double kHandleSpacing = 12;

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
  glm::dvec2 operator()(glm::dvec2 p) const { return {x(p.x), y(p.y)}; }
  double x(double t) const { return x0 + (t - t0) / (t1 - t0) * (x1 - x0); }
  double y(double v) const { return y1 - (v - lo) / (hi - lo) * (y1 - y0); }
};

// A path in pixels, written as SVG path data: cubic pieces as C commands, polylines as L with
// points closer than a fraction of a pixel to the previous one dropped (they cannot be seen
// and only grow the file). A piece that starts where the path is continues it.
class PathData {
 public:
  void start_at(glm::dvec2 p) {
    if (started_ && std::abs(p.x - end_.x) < 0.05 && std::abs(p.y - end_.y) < 0.05) return;
    flush_pending();
    text_ += "M" + num(p.x) + " " + num(p.y);
    end_ = written_ = p;
    started_ = true;
  }
  void line(glm::dvec2 p) {
    if (!started_) return start_at(p);
    end_ = p;
    if (std::abs(p.x - written_.x) < 0.25 && std::abs(p.y - written_.y) < 0.25) {
      has_pending_ = true;
      return;
    }
    has_pending_ = false;
    text_ += "L" + num(p.x) + " " + num(p.y);
    written_ = p;
  }
  void cubic(const std::array<glm::dvec2, 4>& v) {
    start_at(v[0]);
    flush_pending();
    const glm::dvec2 lo = glm::min(glm::min(v[0], v[1]), glm::min(v[2], v[3]));
    const glm::dvec2 hi = glm::max(glm::max(v[0], v[1]), glm::max(v[2], v[3]));
    if (hi.x - lo.x < 0.5 && hi.y - lo.y < 0.5) {
      // Smaller than a pixel: a cubic cannot be told from its chord.
      line(v[3]);
      return;
    }
    text_ += "C" + num(v[1].x) + " " + num(v[1].y) + " " + num(v[2].x) + " " + num(v[2].y) + " " +
             num(v[3].x) + " " + num(v[3].y);
    end_ = written_ = v[3];
  }
  std::string finish() {
    flush_pending();
    return text_;
  }
  bool empty() const { return text_.empty(); }

 private:
  void flush_pending() {
    if (has_pending_) {
      text_ += "L" + num(end_.x) + " " + num(end_.y);
      written_ = end_;
    }
    has_pending_ = false;
  }
  std::string text_;
  glm::dvec2 end_{}, written_{};
  bool started_ = false, has_pending_ = false;
};

// The pieces of one region class (inside, or extrapolated: before and after) as path data.
std::string path_of(const std::vector<CurvePiece>& pieces, bool inside, const Frame& f) {
  PathData path;
  for (const CurvePiece& p : pieces) {
    if ((p.region == CurvePiece::Region::inside) != inside) continue;
    if (p.kind == CurvePiece::Kind::cubic) {
      std::array<glm::dvec2, 4> v = p.cubic;
      for (glm::dvec2& q : v) q = f(q);
      path.cubic(v);
    } else if (!p.points.empty()) {
      path.start_at(f(p.points.front()));
      for (std::size_t i = 1; i < p.points.size(); ++i) path.line(f(p.points[i]));
    }
  }
  return path.finish();
}

// What a panel draws of a channel: its θ(t), or its component of a quaternion track's drawn
// rotation (animcurve/plot/rotation.hpp).
struct Drawn {
  const Channel* c = nullptr;
  const DrawnRotation* rotation = nullptr;
  std::size_t component = 0;
  double value(double t) const {
    if (!rotation) return c->value(t);
    return rotation->evaluate(t).value[static_cast<glm::length_t>(component)];
  }
  // Points of the channel (keys, phantoms) where the drawn curve passes.
  std::vector<glm::dvec2> on_curve(std::span<const glm::dvec2> ps) const {
    std::vector<glm::dvec2> out(ps.begin(), ps.end());
    if (rotation) {
      for (glm::dvec2& p : out) p.y = value(p.x);
    }
    return out;
  }
};

// θ range of the curve over the time range, sampled: the curve's part of a panel's range.
void take_curve(const Drawn& c, double t0, double t1, int samples, double& lo, double& hi) {
  for (int k = 0; k <= samples; ++k) {
    const double v = c.value(mix(t0, t1, static_cast<double>(k) / samples));
    if (std::isfinite(v)) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
}

// A key's handle: the segment of the picture from the key to the handle's end.
struct Handle {
  glm::dvec2 key, end;
};

// The tangent handles a graph editor shows: each knot's in and out handle, as the model holds
// them (only where the authoring form edits tangents by handles).
std::vector<Handle> channel_handles(const Channel& c) {
  std::vector<Handle> out;
  for (const Knot& k : c.knots()) {
    if (k.in_handle) out.push_back({{k.t, k.value_in}, *k.in_handle});
    if (k.out_handle) out.push_back({k.position(), *k.out_handle});
  }
  // A handle collapsed onto its key (a repaired backward handle) shows nothing.
  std::erase_if(out, [](const Handle& h) { return h.key == h.end; });
  std::stable_sort(out.begin(), out.end(),
                   [](const Handle& a, const Handle& b) { return a.key.x < b.key.x; });
  return out;
}

// The handles drawn over [t0, t1]: whole or not at all (a handle cut at the edge of the time
// range would be misread), and only for keys at least kHandleSpacing pixels right of the last
// key whose handles were drawn. `thinned` says whether any handle was left out for crowding.
std::vector<Handle> drawn_handles(const Channel& c, double t0, double t1, double px_per_t,
                                  bool& thinned) {
  std::vector<Handle> all = channel_handles(c);
  std::vector<Handle> out;
  bool have_last = false;
  double last_px = 0;
  for (std::size_t i = 0; i < all.size();) {
    std::size_t j = i;
    while (j < all.size() && all[j].key.x == all[i].key.x) ++j;
    const double key_t = all[i].key.x;
    std::vector<Handle> group;
    for (std::size_t k = i; k < j; ++k) {
      const Handle& h = all[k];
      const bool inside = key_t >= t0 && key_t <= t1 && h.end.x >= t0 && h.end.x <= t1 &&
                          std::isfinite(h.end.y) && std::isfinite(h.key.y);
      if (inside) group.push_back(h);
    }
    if (!group.empty()) {
      const double px = (key_t - t0) * px_per_t;
      if (!have_last || px - last_px >= kHandleSpacing) {
        out.insert(out.end(), group.begin(), group.end());
        last_px = px;
        have_last = true;
      } else {
        thinned = true;
      }
    }
    i = j;
  }
  return out;
}

bool is_bspline(const Channel& c) { return c.control_points(); }

// The points a channel draws as keys: a B-spline's are its de Boor control points instead.
std::span<const glm::dvec2> drawn_keys(const Channel& c) {
  return is_bspline(c) ? std::span<const glm::dvec2>() : c.keys();
}

std::string panel_caption(const Channel& c) {
  // A channel named after its curve type (a gallery) need not say the type twice.
  const std::string_view curve = curve_label(c);
  std::string s = c.name() == curve ? std::string() : std::string(curve) + " · ";
  if (is_bspline(c)) {
    const std::size_t n = c.points().size();
    s += std::to_string(n) + (n == 1 ? " control point" : " control points");
  } else {
    s += std::to_string(c.keys().size()) + (c.keys().size() == 1 ? " key" : " keys");
  }
  if (c.wraps()) {
    s += " · wraps";
  } else {
    s += " · pre " + std::string(to_string(c.pre())) + ", post " + std::string(to_string(c.post()));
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
    out_ += "<line x1=\"" + num(a.x) + "\" y1=\"" + num(a.y) + "\" x2=\"" + num(b.x) + "\" y2=\"" +
            num(b.y) + "\" " + std::string(style) + "/>\n";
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
            num(2 * half) + "\" height=\"" + num(2 * half) + "\" " + std::string(style) + "/>\n";
  }
  void diamond(glm::dvec2 p, double r, std::string_view style) {
    out_ += "<polygon points=\"" + num(p.x) + "," + num(p.y - r) + " " + num(p.x + r) + "," +
            num(p.y) + " " + num(p.x) + "," + num(p.y + r) + " " + num(p.x - r) + "," + num(p.y) +
            "\" " + std::string(style) + "/>\n";
  }
  void rect(double x, double y, double w, double h, std::string_view style) {
    out_ += "<rect x=\"" + num(x) + "\" y=\"" + num(y) + "\" width=\"" + num(w) + "\" height=\"" +
            num(h) + "\" " + std::string(style) + "/>\n";
  }
  std::string& str() { return out_; }

 private:
  std::string out_;
};

// --- The legend ------------------------------------------------------------------------------

enum class Marker : std::uint8_t {
  line,
  dashed,
  key,
  phantom_key,
  handle,
  control_point,
  phantom_control_point,
  window
};
struct LegendItem {
  Marker marker;
  std::string label;
  std::string colour;
};
// Approximate width of a legend item: its marker and its text at 11 px (DejaVu Sans averages
// about 0.5 em a character; a little more for wide names).
double item_width(const LegendItem& item) {
  const double marker =
      item.marker == Marker::line || item.marker == Marker::dashed || item.marker == Marker::window
          ? 28
          : 12;
  return marker + 5.8 * static_cast<double>(item.label.size()) + 16;
}

// The unit text of the value axis: the unit, or for an overlay of channels with different
// units all of them ("mixed units: degrees, m"). Empty when no channel has one.
std::string unit_label(std::span<const std::string> units) {
  std::vector<std::string> distinct;
  for (const std::string& u : units) {
    if (std::find(distinct.begin(), distinct.end(), u) == distinct.end()) distinct.push_back(u);
  }
  if (distinct.empty() || (distinct.size() == 1 && distinct[0].empty())) return {};
  if (distinct.size() == 1) return distinct[0];
  std::string s = "mixed units: ";
  for (std::size_t i = 0; i < distinct.size(); ++i) {
    s += (i ? ", " : "") + (distinct[i].empty() ? std::string("no unit") : distinct[i]);
  }
  return s;
}

struct Setup {
  double width = 900, height = 0;
  double t0 = 0, t1 = 1;
  double loop_length = 0;
  std::size_t panels = 1;
  double header = kHeaderOneRow;
  double plot_height = kDefaultPlotHeight;
  double panel_height = 0;
  double least_height = 0;
  std::vector<LegendItem> legend;
  std::vector<std::size_t> legend_row;  // the row of each legend item
  std::vector<std::string> units;       // per channel
  std::vector<std::string> colours;     // per channel
  std::vector<bool> thinned;            // per channel: handles left out for crowding
  std::optional<ShownRotations> rotations;
  Drawn drawn(std::span<const Channel> channels, std::size_t i) const {
    return {&channels[i], rotations->rotation(i), rotations->component(i)};
  }
};

Setup setup(std::span<const Channel> channels, const PlotOptions& options) {
  Setup s;
  s.width = std::max(200, options.width);
  s.t0 = options.start;
  s.t1 = options.end;
  if (!std::isfinite(s.t0) || !std::isfinite(s.t1) || !(s.t1 > s.t0)) {
    s.t0 = 0;
    s.t1 = 1;
  }
  s.loop_length =
      std::isfinite(options.loop_length) && options.loop_length > 0 ? options.loop_length : 0;
  const bool overlay = options.overlay && !channels.empty();
  s.rotations.emplace(channels, options.track_channels.empty() ? channels : options.track_channels,
                      options.tracks);
  s.panels = overlay ? 1 : std::max<std::size_t>(1, channels.size());
  // An overlay's channels in the palette's colours (animcurve/plot/palette.hpp).
  const std::vector<std::string> palette =
      overlay ? channel_colours(channels) : std::vector<std::string>();
  for (std::size_t i = 0; i < channels.size(); ++i) {
    s.units.push_back(i < options.units.size() ? options.units[i] : std::string());
    s.colours.push_back(overlay ? palette[i] : std::string(kCurveColour));
  }
  const double px_per_t = (s.width - kLeft - kRight) / (s.t1 - s.t0);

  // What the picture shows, for the legend.
  bool extrapolated = false, keys = false, phantom_keys = false, handles = false,
       control_points = false, phantom_controls = false, any_thinned = false;
  for (std::size_t i = 0; i < channels.size(); ++i) {
    const Channel& c = channels[i];
    extrapolated = extrapolated || s.t0 < c.start() || s.t1 > c.end();
    for (glm::dvec2 k : drawn_keys(c)) keys = keys || (k.x >= s.t0 && k.x <= s.t1);
    for (glm::dvec2 p : c.phantoms()) {
      if (p.x < s.t0 || p.x > s.t1) continue;
      (is_bspline(c) ? phantom_controls : phantom_keys) = true;
    }
    if (is_bspline(c)) control_points = true;
    bool thinned = false;
    // A quaternion component's handles shape the stored components, not the rotation drawn.
    if (!s.rotations->rotation(i)) {
      handles = !drawn_handles(c, s.t0, s.t1, px_per_t, thinned).empty() || handles;
    }
    s.thinned.push_back(thinned);
    any_thinned = any_thinned || thinned;
  }
  const bool mixed = unit_label(s.units).rfind("mixed units", 0) == 0;
  if (overlay) {
    for (std::size_t i = 0; i < channels.size(); ++i) {
      std::string label = channels[i].name();
      if (mixed) label += " (" + (s.units[i].empty() ? std::string("no unit") : s.units[i]) + ")";
      s.legend.push_back({Marker::line, label, s.colours[i]});
    }
  } else {
    s.legend.push_back({Marker::line, "curve", std::string(kCurveColour)});
  }
  const std::string marker_colour = overlay ? std::string(kMuted) : std::string(kCurveColour);
  if (extrapolated) s.legend.push_back({Marker::dashed, "extrapolated", marker_colour});
  if (keys) s.legend.push_back({Marker::key, "key", marker_colour});
  if (phantom_keys) s.legend.push_back({Marker::phantom_key, "phantom key", marker_colour});
  if (handles) {
    s.legend.push_back({Marker::handle,
                        any_thinned ? "handle (not every key's where keys crowd)" : "handle",
                        std::string(kHandleColour)});
  }
  if (control_points) {
    s.legend.push_back(
        {Marker::control_point, "control point (de Boor)", std::string(kHandleColour)});
  }
  if (phantom_controls) {
    s.legend.push_back(
        {Marker::phantom_control_point, "phantom control point", std::string(kHandleColour)});
  }
  if (s.loop_length > 0) {
    s.legend.push_back({Marker::window, options.loop ? "loop window [0, L]" : "animation [0, L]",
                        std::string(kWindowEdge)});
  }
  double x = kLeft;
  std::size_t row = 0;
  for (const LegendItem& item : s.legend) {
    const double w = item_width(item);
    if (x > kLeft && x + w > s.width - kRight + 16) {
      ++row;
      x = kLeft;
    }
    s.legend_row.push_back(row);
    x += w;
  }
  s.header = kHeaderOneRow + kLegendRow * static_cast<double>(row);

  const double least_plot = overlay ? kMinOverlayHeight : kMinPlotHeight;
  const double panels = static_cast<double>(s.panels);
  s.least_height = s.header + kFooter + (kPanelTitle + least_plot + kPanelAxis) * panels;
  s.plot_height = overlay ? kDefaultOverlayHeight : kDefaultPlotHeight;
  if (options.height > 0) {
    const double available = options.height - s.header - kFooter;
    s.plot_height = std::max(least_plot, available / panels - kPanelTitle - kPanelAxis);
  }
  s.panel_height = kPanelTitle + s.plot_height + kPanelAxis;
  const double drawn = s.header + kFooter + s.panel_height * panels;
  s.height = options.height > 0 ? std::max<double>(options.height, drawn) : drawn;
  return s;
}

void draw_legend(const Setup& s, Svg& svg) {
  double x = kLeft;
  std::size_t row = 0;
  const std::string text_style = "font-size=\"11\" fill=\"" + std::string(kMuted) + "\"";
  for (std::size_t i = 0; i < s.legend.size(); ++i) {
    const LegendItem& item = s.legend[i];
    if (s.legend_row[i] != row) {
      row = s.legend_row[i];
      x = kLeft;
    }
    const double y = 48 + kLegendRow * static_cast<double>(row);
    const std::string fill = "fill=\"" + item.colour + "\"";
    const std::string hollow =
        "fill=\"#ffffff\" stroke=\"" + item.colour + "\" stroke-width=\"1.2\"";
    double advance = 12;
    switch (item.marker) {
      case Marker::line:
        svg.line({x, y}, {x + 22, y}, "stroke=\"" + item.colour + "\" stroke-width=\"2.5\"");
        advance = 28;
        break;
      case Marker::dashed:
        svg.line({x, y}, {x + 22, y},
                 "stroke=\"" + item.colour + "\" stroke-width=\"1.5\" stroke-dasharray=\"5 3\"");
        advance = 28;
        break;
      case Marker::key: svg.circle({x + 4, y}, 3.5, fill); break;
      case Marker::phantom_key: svg.circle({x + 4, y}, 3.5, fill + " opacity=\"0.3\""); break;
      case Marker::handle: svg.square({x + 4, y}, 2.6, hollow); break;
      case Marker::control_point: svg.diamond({x + 4, y}, 3.8, hollow); break;
      case Marker::phantom_control_point:
        svg.diamond({x + 4, y}, 3.8, hollow + " opacity=\"0.45\"");
        break;
      case Marker::window:
        svg.rect(x, y - 6, 22, 12,
                 "fill=\"" + std::string(kWindowFill) + "\" stroke=\"" + item.colour +
                     "\" stroke-dasharray=\"3 2\"");
        advance = 28;
        break;
    }
    svg.text(x + advance, y + 4, item.label,
             "class=\"legend\" " + (item.marker == Marker::line && item.label != "curve"
                                        ? "font-size=\"11\" fill=\"" + std::string(kText) + "\""
                                        : text_style));
    x += item_width(item);
  }
}

// --- One channel in one panel ----------------------------------------------------------------

struct Styles {
  std::string colour;
  bool overlay = false;
};

// The drawn handles, under the curve.
void draw_handles(const std::vector<Handle>& handles, const Frame& f, const Styles& st, Svg& svg) {
  const std::string handle_colour = st.overlay ? st.colour : std::string(kHandleColour);
  const std::string opacity = st.overlay ? " opacity=\"0.6\"" : "";
  const std::string handle_line =
      "class=\"handle-line\" stroke=\"" + handle_colour + "\" stroke-width=\"1\"" + opacity;
  const std::string handle_dot = "class=\"handle\" fill=\"#ffffff\" stroke=\"" + handle_colour +
                                 "\" stroke-width=\"1.2\"" + opacity;
  for (const Handle& h : handles) svg.line(f(h.key), f(h.end), handle_line);
  for (const Handle& h : handles) svg.square(f(h.end), 2.4, handle_dot);
}

// A B-spline's de Boor points are not on the curve: their control polygon (closed through the
// phantom of the first point when wrapped), under the curve.
void draw_control_polygon(const Channel& c, const Frame& f, const Styles& st, Svg& svg) {
  if (!is_bspline(c)) return;
  const std::string colour = st.overlay ? st.colour : std::string(kHandleColour);
  std::string points;
  for (glm::dvec2 p : c.points()) points += num(f(p).x) + "," + num(f(p).y) + " ";
  if (c.wraps() && !c.points().empty()) {
    for (glm::dvec2 p : c.phantoms()) {
      if (p.x > c.points().back().x) {
        points += num(f(p).x) + "," + num(f(p).y) + " ";
        break;
      }
    }
  }
  svg.raw("<polyline class=\"control-polygon\" points=\"" + points + "\" fill=\"none\" stroke=\"" +
          colour + "\" stroke-width=\"1\" stroke-dasharray=\"3 3\"" +
          (st.overlay ? " opacity=\"0.6\"" : "") + "/>\n");
}

// The de Boor points themselves (phantoms faded), over the curve.
void draw_control_points(const Channel& c, const Frame& f, const Styles& st, Svg& svg) {
  if (!is_bspline(c)) return;
  const std::string colour = st.overlay ? st.colour : std::string(kHandleColour);
  const std::string control_style =
      "class=\"control-point\" fill=\"#ffffff\" stroke=\"" + colour + "\" stroke-width=\"1.3\"";
  for (glm::dvec2 p : c.points()) {
    if (p.x >= f.t0 && p.x <= f.t1) svg.diamond(f(p), 4, control_style);
  }
  const std::string phantom_style = "class=\"phantom-control-point\" fill=\"#ffffff\" stroke=\"" +
                                    colour + "\" stroke-width=\"1.2\" opacity=\"0.45\"";
  for (glm::dvec2 p : c.phantoms()) {
    if (p.x >= f.t0 && p.x <= f.t1) svg.diamond(f(p), 3.6, phantom_style);
  }
}

// The value range a panel shows: the curves over the time range (sampled), their keys, phantom
// keys, B-spline control points and drawn handles inside it, so that nothing drawn is cut off.
std::pair<double, double> value_range(std::span<const Drawn> channels,
                                      std::span<const std::vector<Handle>* const> handles,
                                      double t0, double t1, int samples) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  auto take = [&](glm::dvec2 p) {
    if (p.x >= t0 && p.x <= t1 && std::isfinite(p.y)) {
      lo = std::min(lo, p.y);
      hi = std::max(hi, p.y);
    }
  };
  for (std::size_t i = 0; i < channels.size(); ++i) {
    const Channel& c = *channels[i].c;
    take_curve(channels[i], t0, t1, samples, lo, hi);
    for (glm::dvec2 p : channels[i].on_curve(drawn_keys(c))) take(p);
    for (glm::dvec2 p : channels[i].on_curve(c.phantoms())) take(p);
    if (is_bspline(c)) {
      for (glm::dvec2 p : c.points()) take(p);
    }
    for (const Handle& h : *handles[i]) {
      take(h.key);
      take(h.end);
    }
  }
  if (!(hi >= lo)) lo = hi = 0;
  double range = hi - lo;
  const double magnitude = std::max(std::abs(lo), std::abs(hi));
  if (!(range > 1e-9 * magnitude) || !(range > 0)) {
    // A flat curve: centre it in a band that still gives readable ticks.
    const double half = magnitude > 0 ? 0.1 * magnitude : 1.0;
    lo -= half;
    hi += half;
    range = hi - lo;
  }
  // A margin of 8 % each side (for the markers' radius), without overflowing at the limit.
  const double margin = 0.08 * range;
  const double top = std::numeric_limits<double>::max();
  return {std::max(-top, lo - margin), std::min(top, hi + margin)};
}

}  // namespace

PlotRange default_plot_range(std::span<const Channel> channels, double duration) {
  double lo = 0.0, hi = duration;
  auto take = [&](double t) {
    if (std::isfinite(t)) {
      lo = std::min(lo, t);
      hi = std::max(hi, t);
    }
  };
  for (const Channel& c : channels) {
    take(c.start());
    take(c.end());
    for (glm::dvec2 p : c.points()) take(p.x);
    for (const Segment& s : c.segments()) {
      take(s.bezier.v[1].x);
      take(s.bezier.v[2].x);
    }
  }
  const double margin = 0.1 * (hi - lo);
  return {lo - margin, hi + margin};
}

double plot_least_height(std::span<const Channel> channels, const PlotOptions& options) {
  return setup(channels, options).least_height;
}

std::string plot_svg(std::span<const Channel> channels, const PlotOptions& options) {
  const Setup s = setup(channels, options);
  const bool overlay = options.overlay && !channels.empty();
  const double width = s.width, height = s.height, t0 = s.t0, t1 = s.t1;
  const double loop_length = s.loop_length;

  Svg svg;
  svg.raw("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
  svg.raw("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + num(width) + "\" height=\"" +
          num(height) + "\" viewBox=\"0 0 " + num(width) + " " + num(height) +
          "\" font-family=\"DejaVu Sans, Helvetica, Arial, sans-serif\">\n");
  const std::string title = options.title.empty() ? std::string("animcurve plot") : options.title;
  svg.raw("<title>" + xml_escape(title) + "</title>\n");
  svg.rect(0, 0, width, height, "fill=\"#ffffff\"");
  svg.text(
      kLeft, 26, title,
      "class=\"title\" font-size=\"17\" font-weight=\"bold\" fill=\"" + std::string(kText) + "\"");
  draw_legend(s, svg);

  const double x0 = kLeft, x1 = width - kRight;
  const double px_per_t = (x1 - x0) / (t1 - t0);
  const int samples = static_cast<int>(std::clamp((x1 - x0) * 2, 100.0, 4000.0));
  const Ticks time_ticks = make_ticks(t0, t1, std::max(2.0, (x1 - x0) / 90));
  const std::string tick_label_style = "font-size=\"10.5\" fill=\"" + std::string(kMuted) + "\"";

  std::vector<std::vector<Handle>> handles;
  handles.reserve(channels.size());
  for (std::size_t i = 0; i < channels.size(); ++i) {
    bool thinned = false;
    handles.push_back(s.rotations->rotation(i)
                          ? std::vector<Handle>()
                          : drawn_handles(channels[i], t0, t1, px_per_t, thinned));
  }

  for (std::size_t panel = 0; panel < s.panels; ++panel) {
    // The channels of this panel: all of them in an overlay, else one.
    std::vector<std::size_t> members;
    if (overlay) {
      for (std::size_t i = 0; i < channels.size(); ++i) members.push_back(i);
    } else if (panel < channels.size()) {
      members.push_back(panel);
    }
    std::vector<const Channel*> shown;
    std::vector<Drawn> drawn;
    std::vector<const std::vector<Handle>*> shown_handles;
    std::vector<std::string> shown_units;
    for (std::size_t i : members) {
      shown.push_back(&channels[i]);
      drawn.push_back(s.drawn(channels, i));
      shown_handles.push_back(&handles[i]);
      shown_units.push_back(s.units[i]);
    }
    const double top = s.header + s.panel_height * static_cast<double>(panel);
    const auto [lo, hi] = value_range(drawn, shown_handles, t0, t1, samples);
    const Frame f{x0, x1, top + kPanelTitle, top + kPanelTitle + s.plot_height, t0, t1, lo, hi};
    const std::string clip = "clip" + std::to_string(panel);

    svg.raw("<g class=\"panel\">\n");
    svg.raw("<defs><clipPath id=\"" + clip + "\"><rect x=\"" + num(f.x0) + "\" y=\"" + num(f.y0) +
            "\" width=\"" + num(f.x1 - f.x0) + "\" height=\"" + num(f.y1 - f.y0) +
            "\"/></clipPath><clipPath id=\"" + clip + "m\"><rect x=\"" + num(f.x0 - 5) + "\" y=\"" +
            num(f.y0 - 5) + "\" width=\"" + num(f.x1 - f.x0 + 10) + "\" height=\"" +
            num(f.y1 - f.y0 + 10) + "\"/></clipPath></defs>\n");
    std::string name, caption;
    if (overlay) {
      name = std::to_string(channels.size()) + (channels.size() == 1 ? " channel" : " channels");
      caption = "overlaid, each in its colour";
    } else if (!shown.empty()) {
      name = shown[0]->name();
      caption = panel_caption(*shown[0]);
    }
    svg.raw("<text x=\"" + num(f.x0) + "\" y=\"" + num(top + 17) + "\" font-size=\"13\" fill=\"" +
            std::string(kText) + "\"><tspan font-weight=\"bold\">" + xml_escape(name) +
            "</tspan><tspan fill=\"" + std::string(kMuted) + "\" font-size=\"11.5\">   " +
            xml_escape(caption) + "</tspan></text>\n");

    // Background, [0, L] window, grid.
    const Ticks value_ticks = make_ticks(lo, hi, std::max(2.0, s.plot_height / 38));
    if (loop_length > 0 && loop_length > t0 && 0 < t1) {
      const double wx0 = std::max(f.x0, f.x(0)), wx1 = std::min(f.x1, f.x(loop_length));
      svg.rect(wx0, f.y0, wx1 - wx0, f.y1 - f.y0, "fill=\"" + std::string(kWindowFill) + "\"");
    }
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
    svg.rect(f.x0, f.y0, f.x1 - f.x0, f.y1 - f.y0,
             "class=\"plot-area\" fill=\"none\" stroke=\"" + std::string(kFrame) + "\"");

    PieceOptions po;
    po.t0 = t0;
    po.t1 = t1;
    po.t_per_px = (t1 - t0) / (f.x1 - f.x0);
    po.v_per_px = (hi - lo) / (f.y1 - f.y0);
    po.tolerance_px = 0.25;
    std::vector<std::vector<CurvePiece>> pieces;
    for (const Drawn& d : drawn) {
      pieces.push_back(d.rotation ? rotation_pieces(*d.rotation, d.component, po)
                                  : curve_pieces(*d.c, po));
    }
    auto style = [&](std::size_t k) { return Styles{s.colours[members[k]], overlay}; };
    // Layers, each for every channel of the panel: handles (inside the plot area by the value
    // range and the whole-or-not-at-all rule), then cut at the plot area the control polygons,
    // extrapolation and curves, then the markers (cut a few pixels outside it, so that a key on
    // its edge stays whole).
    for (std::size_t k = 0; k < shown.size(); ++k)
      draw_handles(*shown_handles[k], f, style(k), svg);
    svg.raw("<g clip-path=\"url(#" + clip + ")\">\n");
    for (std::size_t k = 0; k < shown.size(); ++k)
      draw_control_polygon(*shown[k], f, style(k), svg);
    for (std::size_t k = 0; k < shown.size(); ++k) {
      const std::string d = path_of(pieces[k], false, f);
      if (d.empty()) continue;
      svg.raw("<path class=\"extrapolated\" data-channel=\"" + xml_escape(shown[k]->name()) +
              "\" d=\"" + d + "\" fill=\"none\" stroke=\"" + s.colours[members[k]] +
              "\" stroke-width=\"1.5\" stroke-dasharray=\"6 4\" opacity=\"0.75\"/>\n");
    }
    for (std::size_t k = 0; k < shown.size(); ++k) {
      const Channel& c = *shown[k];
      std::string d = path_of(pieces[k], true, f);
      if (d.empty() && c.segments().empty() && c.start() >= t0 && c.start() <= t1) {
        // A one-key channel: a dot at its key (the line either side is its extrapolation).
        const glm::dvec2 p = f({c.start(), drawn[k].value(c.start())});
        d = "M" + num(p.x) + " " + num(p.y) + "L" + num(p.x) + " " + num(p.y);
      }
      svg.raw("<path class=\"curve\" data-channel=\"" + xml_escape(c.name()) + "\" d=\"" + d +
              "\" fill=\"none\" stroke=\"" + s.colours[members[k]] +
              "\" stroke-width=\"2\" stroke-linejoin=\"round\" stroke-linecap=\"round\"/>\n");
    }
    svg.raw("</g>\n<g clip-path=\"url(#" + clip + "m)\">\n");
    for (std::size_t k = 0; k < shown.size(); ++k) {
      const Channel& c = *shown[k];
      const std::string& colour = s.colours[members[k]];
      draw_control_points(c, f, style(k), svg);
      if (!is_bspline(c)) {
        for (glm::dvec2 p : drawn[k].on_curve(c.phantoms())) {
          if (p.x >= t0 && p.x <= t1) {
            svg.circle(f(p), 3.6,
                       "class=\"phantom\" fill=\"" + colour +
                           "\" opacity=\"0.3\" stroke=\"#ffffff\" stroke-width=\"1\"");
          }
        }
      }
      for (glm::dvec2 p : drawn[k].on_curve(drawn_keys(c))) {
        if (p.x >= t0 && p.x <= t1) {
          svg.circle(f(p), 3.6,
                     "class=\"key\" fill=\"" + colour + "\" stroke=\"#ffffff\" stroke-width=\"1\"");
        }
      }
    }
    svg.raw("</g>\n");

    // Tick labels and the unit of the value axis.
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
    if (const std::string unit = unit_label(shown_units); !unit.empty()) {
      const double cy = 0.5 * (f.y0 + f.y1);
      svg.raw("<text class=\"y-label\" transform=\"translate(18 " + num(cy) +
              ") rotate(-90)\" text-anchor=\"middle\" font-size=\"11\" fill=\"" +
              std::string(kMuted) + "\">" + xml_escape(unit) + "</text>\n");
    }
    if (loop_length > 0 && loop_length >= t0 && loop_length <= t1) {
      svg.text(f.x(loop_length) + 3, f.y0 + 11, "L",
               "font-size=\"10\" font-style=\"italic\" fill=\"" + std::string(kWindowEdge) + "\"");
    }
    svg.raw("</g>\n");
  }
  svg.text(x1, height - 8, "t (s)", tick_label_style + " text-anchor=\"end\"");
  svg.raw("</svg>\n");
  return std::move(svg.str());
}

}  // namespace animcurve
