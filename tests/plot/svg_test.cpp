// The SVG plot read back as a viewer would: curves are the channels' own segments as cubic
// commands (their control points mapped to pixels by the affine map the keys' markers give),
// easing within a quarter pixel, handles inside the plot area, crowded handles thinned with
// every key still drawn, units on the value axis, one panel with a legend for an overlay, a
// quaternion track's components as its normalised rotation.
#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <cctype>
#include <set>
#include <string>

#include <gtest/gtest.h>

#include <animcurve/io/scene.hpp>
#include <animcurve/plot/svg.hpp>

#include "channel_builders.hpp"

namespace animcurve {
namespace {

using test_support::build;

using test_support::points_spec;

Key key(double t, double v, Interp interp) {
  Key k;
  k.t = t;
  k.v = v;
  k.interp = interp;
  return k;
}

// One element of the SVG: its name, its attributes and the text right after its start tag.
struct Element {
  std::string name;
  std::map<std::string, std::string> attributes;
  std::string text;
  std::string at(const std::string& k) const {
    const auto it = attributes.find(k);
    return it == attributes.end() ? std::string() : it->second;
  }
  double number(const std::string& k) const { return std::stod(at(k)); }
};

// The start tags of the SVG, scanned by hand (std::regex recurses per character and overflows
// the stack on a long path).
std::vector<Element> elements(const std::string& svg) {
  std::vector<Element> out;
  auto is_name = [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == ':';
  };
  for (std::size_t i = svg.find('<'); i != std::string::npos; i = svg.find('<', i)) {
    ++i;
    if (i >= svg.size() || !std::isalpha(static_cast<unsigned char>(svg[i]))) continue;
    Element e;
    std::size_t k = i;
    while (k < svg.size() && is_name(svg[k])) ++k;
    e.name = svg.substr(i, k - i);
    for (;;) {
      while (k < svg.size() && std::isspace(static_cast<unsigned char>(svg[k]))) ++k;
      if (k >= svg.size() || svg[k] == '>' || svg[k] == '/') break;
      const std::size_t name_start = k;
      while (k < svg.size() && is_name(svg[k])) ++k;
      const std::string key = svg.substr(name_start, k - name_start);
      if (k + 1 >= svg.size() || svg[k] != '=' || svg[k + 1] != '"') break;
      const std::size_t end = svg.find('"', k + 2);
      if (end == std::string::npos) break;
      e.attributes[key] = svg.substr(k + 2, end - k - 2);
      k = end + 1;
    }
    const std::size_t close = svg.find('>', k);
    if (close == std::string::npos) break;
    const std::size_t next = svg.find('<', close);
    e.text = svg.substr(close + 1, (next == std::string::npos ? svg.size() : next) - close - 1);
    out.push_back(std::move(e));
    i = close;
  }
  return out;
}

std::vector<Element> with_class(const std::vector<Element>& all, const std::string& c) {
  std::vector<Element> out;
  std::copy_if(all.begin(), all.end(), std::back_inserter(out),
               [&](const Element& e) { return e.at("class") == c; });
  return out;
}

// A path's commands: the letter and its numbers.
struct Command {
  char letter;
  std::vector<double> numbers;
};
std::vector<Command> commands(const std::string& d) {
  std::vector<Command> out;
  for (std::size_t i = 0; i < d.size();) {
    const char c = d[i];
    if (c == 'M' || c == 'L' || c == 'C') {
      out.push_back({c, {}});
      ++i;
    } else if (c == ' ' || c == ',') {
      ++i;
    } else {
      std::size_t used = 0;
      const double v = std::stod(d.substr(i, 32), &used);
      if (!out.empty()) out.back().numbers.push_back(v);
      i += std::max<std::size_t>(used, 1);
    }
  }
  return out;
}

// The affine map (t, θ) → pixels, recovered from the key markers of a channel whose keys are
// known: x = x0 + sx·t and y = y0 + sy·θ fitted through the two keys furthest apart.
struct PixelMap {
  double x0, sx, y0, sy;
  glm::dvec2 operator()(glm::dvec2 p) const { return {x0 + sx * p.x, y0 + sy * p.y}; }
  double t(double x) const { return (x - x0) / sx; }
};
PixelMap map_from_keys(const std::vector<Element>& key_markers, std::span<const glm::dvec2> keys) {
  EXPECT_EQ(key_markers.size(), keys.size());
  std::size_t lo_t = 0, hi_t = 0, lo_v = 0, hi_v = 0;
  for (std::size_t i = 0; i < keys.size(); ++i) {
    if (keys[i].x < keys[lo_t].x) lo_t = i;
    if (keys[i].x > keys[hi_t].x) hi_t = i;
    if (keys[i].y < keys[lo_v].y) lo_v = i;
    if (keys[i].y > keys[hi_v].y) hi_v = i;
  }
  auto cx = [&](std::size_t i) { return key_markers[i].number("cx"); };
  auto cy = [&](std::size_t i) { return key_markers[i].number("cy"); };
  PixelMap m{};
  m.sx = (cx(hi_t) - cx(lo_t)) / (keys[hi_t].x - keys[lo_t].x);
  m.x0 = cx(lo_t) - m.sx * keys[lo_t].x;
  m.sy = (cy(hi_v) - cy(lo_v)) / (keys[hi_v].y - keys[lo_v].y);
  m.y0 = cy(lo_v) - m.sy * keys[lo_v].y;
  return m;
}

TEST(PlotSvg, CurvesAreTheSegmentsOwnCubicsInPixels) {
  ChannelSpec keyed;
  keyed.name = "keyed";
  Key a = key(0, 0, Interp::bezier), b = key(0.8, 3, Interp::hermite),
      c = key(2, -1, Interp::bezier);
  keyed.keys = {a, b, c};
  const std::vector<Channel> channels = {
      build(points_spec("bezier", CurveType::bezier,
                        {{0, 0}, {0.3, 2.5}, {0.6, 3}, {1, 2}, {1.4, 1}, {1.7, -1.5}, {2, -1}})),
      build(points_spec("c2", CurveType::c2_interpolating, {{0, 0}, {0.5, 2}, {1.2, -1}, {2, 1}})),
      build(points_spec("hermite", CurveType::hermite, {{0, 1}, {0.7, -2}, {2, 0.5}})),
      build(keyed)};
  for (const Channel& channel : channels) {
    SCOPED_TRACE(channel.name());
    PlotOptions o;
    o.start = -0.3;
    o.end = 2.4;
    o.width = 700;
    const std::vector<Element> all = elements(plot_svg({&channel, 1}, o));
    const std::vector<Element> curve = with_class(all, "curve");
    ASSERT_EQ(curve.size(), 1u);
    const PixelMap f = map_from_keys(with_class(all, "key"), channel.keys());
    const std::vector<Command> path = commands(curve[0].at("d"));
    ASSERT_FALSE(path.empty());
    EXPECT_EQ(path[0].letter, 'M');
    std::size_t cubics = 0;
    glm::dvec2 current{};
    for (const Command& cmd : path) {
      if (cmd.letter == 'C') {
        ASSERT_EQ(cmd.numbers.size(), 6u);
        ASSERT_LT(cubics, channel.segments().size());
        const CubicBezier& s = channel.segments()[cubics].bezier;
        const glm::dvec2 p[4] = {current,
                                 {cmd.numbers[0], cmd.numbers[1]},
                                 {cmd.numbers[2], cmd.numbers[3]},
                                 {cmd.numbers[4], cmd.numbers[5]}};
        for (int k = 0; k < 4; ++k) {
          EXPECT_NEAR(p[k].x, f(s.v[k]).x, 0.03) << "segment " << cubics << " point " << k;
          EXPECT_NEAR(p[k].y, f(s.v[k]).y, 0.03) << "segment " << cubics << " point " << k;
        }
        ++cubics;
        current = p[3];
      } else {
        EXPECT_NE(cmd.letter, 'L') << "a chord instead of a cubic";
        ASSERT_EQ(cmd.numbers.size(), 2u);
        current = {cmd.numbers[0], cmd.numbers[1]};
      }
    }
    EXPECT_EQ(cubics, channel.segments().size());
  }
}

TEST(PlotSvg, EasingIsFlattenedWithinAQuarterPixel) {
  ChannelSpec spec;
  spec.name = "eased";
  Key a = key(0, 0, Interp::elastic), b = key(1, 10, Interp::bounce), c = key(2, 2, Interp::linear);
  spec.keys = {a, b, c};
  const Channel channel = build(spec);
  PlotOptions o;
  o.start = -0.2;
  o.end = 2.2;
  o.width = 800;
  const std::vector<Element> all = elements(plot_svg({&channel, 1}, o));
  const PixelMap f = map_from_keys(with_class(all, "key"), channel.keys());
  const std::vector<Command> path = commands(with_class(all, "curve").at(0).at("d"));
  std::vector<glm::dvec2> vertices;
  for (const Command& cmd : path) {
    ASSERT_NE(cmd.letter, 'C');  // easing and a line: no cubic
    vertices.push_back({cmd.numbers.at(0), cmd.numbers.at(1)});
  }
  ASSERT_GE(vertices.size(), 50u);
  double worst = 0;
  for (std::size_t i = 1; i < vertices.size(); ++i) {
    for (int k = 0; k <= 4; ++k) {
      const glm::dvec2 on_line = vertices[i - 1] + (vertices[i] - vertices[i - 1]) * (k / 4.0);
      const double t = f.t(on_line.x);
      worst = std::max(worst, std::abs(on_line.y - f({t, channel.value(t)}).y));
    }
  }
  // A quarter pixel, and the 0.005 px of the printed coordinates.
  EXPECT_LE(worst, 0.25 + 0.03);
}

// Every handle marker and handle line inside its panel's plot area.
void expect_handles_inside(const std::vector<Element>& all) {
  const std::vector<Element> areas = with_class(all, "plot-area");
  ASSERT_EQ(areas.size(), 1u);
  const double x0 = areas[0].number("x"), y0 = areas[0].number("y");
  const double x1 = x0 + areas[0].number("width"), y1 = y0 + areas[0].number("height");
  auto inside = [&](double x, double y) {
    return x >= x0 - 0.01 && x <= x1 + 0.01 && y >= y0 - 0.01 && y <= y1 + 0.01;
  };
  for (const Element& h : with_class(all, "handle")) {
    const double cx = h.number("x") + h.number("width") / 2;
    const double cy = h.number("y") + h.number("height") / 2;
    EXPECT_TRUE(inside(cx, cy)) << cx << ", " << cy;
  }
  for (const Element& l : with_class(all, "handle-line")) {
    EXPECT_TRUE(inside(l.number("x1"), l.number("y1")));
    EXPECT_TRUE(inside(l.number("x2"), l.number("y2")));
  }
  for (const char* marker : {"key", "phantom"}) {
    for (const Element& k : with_class(all, marker)) {
      EXPECT_TRUE(inside(k.number("cx"), k.number("cy"))) << marker;
    }
  }
}

TEST(PlotSvg, HandlesAreNeverCutOff) {
  // Steep slopes at the ends put handle ends far above and below the curve.
  ChannelSpec steep = points_spec("steep", CurveType::hermite, {{0, 0}, {1, 1}, {2, 0}});
  steep.slope_rule = SlopeRule::given;
  steep.slopes = {{60, 60}, {0, 0}, {60, 60}};
  ChannelSpec wide =
      points_spec("wide", CurveType::bezier,
                  {{0, 0}, {0.2, 9}, {0.8, -9}, {1, 0}, {1.3, 0.1}, {1.7, 0}, {2, 0}});
  // A Catmull-Rom curve's reflected phantom keys lie beyond the curve's values.
  ChannelSpec reflected =
      points_spec("reflected", CurveType::catmull_rom, {{0, 0}, {0.3, 5}, {1.7, 5}, {2, 0}});
  for (const ChannelSpec& spec : {steep, wide, reflected}) {
    const Channel channel = build(spec);
    for (auto [start, end] :
         {std::pair{-0.5, 2.5}, std::pair{0.0, 2.0}, std::pair{0.1, 1.5}, std::pair{0.5, 0.9}}) {
      SCOPED_TRACE(spec.name + " " + std::to_string(start) + " " + std::to_string(end));
      PlotOptions o;
      o.start = start;
      o.end = end;
      const std::vector<Element> all = elements(plot_svg({&channel, 1}, o));
      expect_handles_inside(all);
      if (start < 0 && spec.curve != CurveType::catmull_rom) {
        // With the whole range in view every handle is drawn.
        EXPECT_EQ(with_class(all, "handle").size(), 2 * channel.segments().size());
      }
    }
  }
}

TEST(PlotSvg, CrowdedHandlesAreThinnedAndEveryKeyDrawn) {
  // 1500 hermite keys over 800 pixels: about two keys per pixel column.
  std::vector<glm::dvec2> points;
  for (int i = 0; i < 1500; ++i) points.push_back({i / 150.0, std::sin(i * 0.37)});
  const Channel dense = build(points_spec("dense", CurveType::hermite, points));
  PlotOptions o;
  o.start = -0.1;
  o.end = 10.1;
  o.width = 900;
  const std::vector<Element> all = elements(plot_svg({&dense, 1}, o));
  EXPECT_EQ(with_class(all, "key").size(), 1500u);
  const std::size_t handles = with_class(all, "handle").size();
  EXPECT_GT(handles, 0u);
  // At most the two handles of one key per 10 pixels of the plot's width.
  EXPECT_LE(handles, 2u * 900 / 10);
  EXPECT_EQ(with_class(all, "handle-line").size(), handles);
  expect_handles_inside(all);
}

TEST(PlotSvg, TheValueAxisNamesTheUnit) {
  const Channel hips = build(points_spec("hips.rotate_z", CurveType::linear, {{0, 4}, {1, -4}}));
  const Channel tx = build(points_spec("hips.translate_x", CurveType::linear, {{0, 0}, {1, 0.1}}));
  PlotOptions o;
  o.units = {"degrees", "m"};
  const std::vector<Channel> both = {hips, tx};
  std::vector<Element> labels = with_class(elements(plot_svg(both, o)), "y-label");
  ASSERT_EQ(labels.size(), 2u);
  EXPECT_EQ(labels[0].text, "degrees");
  EXPECT_EQ(labels[1].text, "m");

  // One panel for both: the label says the units differ and names them.
  o.overlay = true;
  labels = with_class(elements(plot_svg(both, o)), "y-label");
  ASSERT_EQ(labels.size(), 1u);
  EXPECT_NE(labels[0].text.find("mixed"), std::string::npos) << labels[0].text;
  EXPECT_NE(labels[0].text.find("degrees"), std::string::npos) << labels[0].text;
  EXPECT_NE(labels[0].text.find("m"), std::string::npos) << labels[0].text;
  o.units = {"degrees", "degrees"};
  labels = with_class(elements(plot_svg(both, o)), "y-label");
  ASSERT_EQ(labels.size(), 1u);
  EXPECT_EQ(labels[0].text, "degrees");

  // No unit, no label.
  o.units.clear();
  EXPECT_TRUE(with_class(elements(plot_svg(both, o)), "y-label").empty());
}

TEST(PlotSvg, AnOverlayIsOnePanelWithAColouredLegendEntryPerChannel) {
  std::vector<Channel> channels;
  for (int i = 0; i < 14; ++i) {
    channels.push_back(build(points_spec("channel_" + std::to_string(i), CurveType::catmull_rom,
                                         {{0, i}, {0.5, i + 2.0}, {1, i * 0.5}})));
  }
  PlotOptions o;
  o.overlay = true;
  const std::vector<Element> all = elements(plot_svg(channels, o));
  EXPECT_EQ(with_class(all, "panel").size(), 1u);
  EXPECT_EQ(with_class(all, "plot-area").size(), 1u);
  const std::vector<Element> curves = with_class(all, "curve");
  ASSERT_EQ(curves.size(), channels.size());
  std::set<std::string> colours;
  for (const Element& c : curves) colours.insert(c.at("stroke"));
  EXPECT_EQ(colours.size(), channels.size());
  // The legend names each channel once; its swatch is drawn in that channel's colour.
  const std::vector<Element> legend = with_class(all, "legend");
  for (std::size_t i = 0; i < channels.size(); ++i) {
    EXPECT_EQ(std::count_if(legend.begin(), legend.end(),
                            [&](const Element& e) { return e.text == channels[i].name(); }),
              1)
        << channels[i].name();
  }
  for (const Element& c : curves) {
    EXPECT_TRUE(std::any_of(all.begin(), all.end(), [&](const Element& e) {
      return e.name == "line" && e.at("stroke") == c.at("stroke");
    })) << c.at("stroke");
  }
  // Its keys share its colour.
  EXPECT_EQ(with_class(all, "key").size(), 3 * channels.size());
}

TEST(PlotSvg, BSplinePointsAreControlPointsNotKeys) {
  const Channel c = build(points_spec("b", CurveType::b_spline, {{0, 0}, {1, 2}, {2, -1}, {3, 1}}));
  PlotOptions o;
  o.start = -0.5;
  o.end = 3.5;
  const std::string svg = plot_svg({&c, 1}, o);
  const std::vector<Element> all = elements(svg);
  EXPECT_EQ(with_class(all, "control-point").size(), 4u);
  EXPECT_TRUE(with_class(all, "key").empty());
  std::vector<std::string> legend;
  for (const Element& e : with_class(all, "legend")) legend.push_back(e.text);
  EXPECT_NE(std::find(legend.begin(), legend.end(), "control point (de Boor)"), legend.end());
  EXPECT_EQ(std::find(legend.begin(), legend.end(), "key"), legend.end());
  EXPECT_NE(svg.find("4 control points"), std::string::npos);
}

TEST(PlotSvg, TheLeastHeightIsWhatIsDrawnWhenAskedFor) {
  std::vector<Channel> channels;
  for (int i = 0; i < 5; ++i) {
    channels.push_back(
        build(points_spec("c" + std::to_string(i), CurveType::linear, {{0, 0}, {1, 1}})));
  }
  for (bool overlay : {false, true}) {
    PlotOptions o;
    o.overlay = overlay;
    const double least = plot_least_height(channels, o);
    EXPECT_GT(least, 100);
    o.height = static_cast<int>(std::ceil(least));
    const std::vector<Element> all = elements(plot_svg(channels, o));
    EXPECT_EQ(all.at(0).name, "svg");
    EXPECT_NEAR(all.at(0).number("height"), o.height, 0.01);
    // Shorter, the picture would be taller than asked: the least height is a real bound.
    o.height -= 1;
    EXPECT_GT(std::stod(elements(plot_svg(channels, o)).at(0).at("height")), o.height);
  }
}

// A quaternion track's components plotted with the scene's tracks: polylines within a quarter
// pixel of the normalised quaternion computed here from the component channels, the sign of
// the whole quaternion chosen so that robot_arm's shoulder has no cliff at t = 2, where its
// keys change hemisphere.
TEST(PlotSvg, QuaternionComponentsAreTheNormalisedRotation) {
  const std::string path = std::string(ANIMCURVE_SOURCE_DIR) + "/samples/robot_arm.glb";
  SceneLoad load = load_scene_file(path);
  ASSERT_TRUE(load.ok());
  const SceneChannels built = build_channels(*load.scene, path);
  ASSERT_TRUE(built.ok());
  const std::vector<Channel>& channels = built.channels;
  for (const Track& track : load.scene->tracks) {
    if (track.type != ValueType::quat) continue;
    auto quaternion = [&](double t, bool left) {
      std::array<double, 4> q{};
      double n = 0;
      for (std::size_t k = 0; k < 4; ++k) {
        const Channel& ch = channels[track.first + k];
        q[k] = left ? ch.evaluate_left(t).value : ch.value(t);
        n += q[k] * q[k];
      }
      for (double& x : q) x /= std::sqrt(n);
      return q;
    };
    auto normalised = [&](double t, std::size_t c) { return quaternion(t, false)[c]; };
    // The documented rule: the first key as stored, each later stretch flipped where the
    // rotation arrives at its key on the other hemisphere (q(t⁻) · q(t⁺) < 0).
    const std::span<const glm::dvec2> key_points = channels[track.first].keys();
    std::vector<double> key_sign(key_points.size(), 1.0);
    for (std::size_t k = 1; k < key_points.size(); ++k) {
      const std::array<double, 4> l = quaternion(key_points[k].x, true);
      const std::array<double, 4> r = quaternion(key_points[k].x, false);
      const double dot = l[0] * r[0] + l[1] * r[1] + l[2] * r[2] + l[3] * r[3];
      key_sign[k] = key_sign[k - 1] * (dot < 0 ? -1.0 : 1.0);
    }
    for (std::size_t c = 0; c < 4; ++c) {
      const Channel& channel = channels[track.first + c];
      SCOPED_TRACE(channel.name());
      PlotOptions o;
      o.start = -0.2;
      o.end = 2.2;
      o.width = 800;
      o.tracks = load.scene->tracks;
      o.track_channels = channels;
      const std::vector<Element> all = elements(plot_svg({&channel, 1}, o));
      // The keys where the curve passes: the normalised rotation, with the drawing's sign.
      std::vector<glm::dvec2> keys(channel.keys().begin(), channel.keys().end());
      const std::vector<Element> markers = with_class(all, "key");
      ASSERT_EQ(markers.size(), keys.size());
      bool distinct = true;
      for (std::size_t k = 0; k < keys.size(); ++k) {
        keys[k].y = key_sign[k] * normalised(keys[k].x, c);
        distinct = distinct && (k == 0 || keys[k].y != keys[0].y);
      }
      if (!distinct) continue;  // a flat component gives no value scale
      const PixelMap f = map_from_keys(markers, keys);
      std::vector<glm::dvec2> vertices;
      for (const Command& cmd : commands(with_class(all, "curve").at(0).at("d"))) {
        ASSERT_NE(cmd.letter, 'C');  // a normalised cubic is no cubic
        vertices.push_back({cmd.numbers.at(0), cmd.numbers.at(1)});
      }
      double worst = 0;
      for (std::size_t i = 1; i < vertices.size(); ++i) {
        EXPECT_FALSE(vertices[i].x == vertices[i - 1].x &&
                     std::abs(vertices[i].y - vertices[i - 1].y) > 1)
            << "a riser at t = " << f.t(vertices[i].x);
        for (int k = 0; k <= 4; ++k) {
          const glm::dvec2 on = vertices[i - 1] + (vertices[i] - vertices[i - 1]) * (k / 4.0);
          const double t = f.t(on.x);
          // The drawing's sign: the one nearer (whole quaternions differ by far more).
          const double plus = std::abs(on.y - f({t, normalised(t, c)}).y);
          const double minus = std::abs(on.y - f({t, -normalised(t, c)}).y);
          worst = std::max(worst, std::min(plus, minus));
        }
      }
      EXPECT_LE(worst, 0.25 + 0.03);
    }
  }
}

}  // namespace
}  // namespace animcurve
