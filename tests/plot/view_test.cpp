// The HTML view: one self-contained page whose embedded data name every channel in order and
// hold the evaluator's own doubles (keys as format_number prints them, samples equal to
// Channel::value at their times), with no external URL and nothing that could end its script.
#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <animcurve/engine/number.hpp>
#include <animcurve/io/scene.hpp>
#include <animcurve/plot/view.hpp>

#include "channel_builders.hpp"

namespace animcurve {
namespace {

using test_support::build;

using test_support::points_spec;

ViewOptions options(std::string title, double duration, bool loop = false) {
  ViewOptions o;
  o.title = std::move(title);
  o.duration = duration;
  o.loop = loop;
  return o;
}

std::vector<Channel> load(const std::string& name, Scene* scene_out = nullptr) {
  const std::string path = std::string(ANIMCURVE_SOURCE_DIR) + "/samples/" + name;
  SceneLoad load = load_scene_file(path);
  EXPECT_TRUE(load.ok()) << path;
  if (!load.ok()) return {};
  SceneChannels built = build_channels(*load.scene, path);
  EXPECT_TRUE(built.ok()) << path;
  if (scene_out) *scene_out = *load.scene;
  return std::move(built.channels);
}

// The page's data: the JSON inside <script type="application/json" id="animcurve-data">.
nlohmann::json page_data(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"animcurve-data\">";
  const std::size_t begin = html.find(open);
  EXPECT_NE(begin, std::string::npos);
  if (begin == std::string::npos) return {};
  const std::size_t start = begin + open.size();
  const std::size_t end = html.find("</script>", start);
  EXPECT_NE(end, std::string::npos);
  return nlohmann::json::parse(html.substr(start, end - start));
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

TEST(View, OneEntryPerChannelInOrder) {
  const std::vector<Channel> channels = load("walk_cycle.json");
  ASSERT_EQ(channels.size(), 17u);
  const std::string html = view_html(channels, options("walk", 1, true));
  const nlohmann::json data = page_data(html);
  ASSERT_EQ(data["channels"].size(), channels.size());
  for (std::size_t i = 0; i < channels.size(); ++i) {
    EXPECT_EQ(data["channels"][i]["name"], channels[i].name());
  }
  EXPECT_EQ(data["title"], "walk");
  EXPECT_EQ(data["duration"], 1.0);
  EXPECT_EQ(data["loop"], true);
}

TEST(View, SelfContainedWithoutAnyUrl) {
  const std::vector<Channel> channels = load("walk_cycle.json");
  const std::string html = view_html(channels, options("walk", 1));
  EXPECT_LT(html.size(), 2u << 20);
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  for (const char* url : {"http:", "https:", "//cdn", "ftp:", "ws:", "src=", "href=", "@import",
                          "url(", "fetch(", "XMLHttpRequest", "WebSocket"}) {
    EXPECT_EQ(html.find(url), std::string::npos) << url;
  }
  // One inline style and two scripts (the data and the program), nothing loaded.
  EXPECT_EQ(count(html, "<script"), 2u);
  EXPECT_EQ(count(html, "</script>"), 2u);
  EXPECT_EQ(count(html, "<style>"), 1u);
  // The page files are ASCII; with ASCII names so is the whole page.
  EXPECT_TRUE(std::all_of(html.begin(), html.end(),
                          [](char c) { return static_cast<unsigned char>(c) < 0x80; }));
}

TEST(View, KeyValuesAsFormatNumberPrintsThem) {
  // Values whose shortest text is long, and a dual-valued step.
  const double a = 0.1 + 0.2, b = 1.0 / 3.0, c = -2.5e-7;
  const std::vector<Channel> channels = {
      build(points_spec("linear", CurveType::linear, {{0, a}, {0.5, b}, {1, c}})),
      build(points_spec("step", CurveType::step, {{0, 1}, {0.25, -7.125}, {0.75, 3}}))};
  const std::string html = view_html(channels, options("t", 1));
  for (const char* text : {"0.30000000000000004", "0.3333333333333333", "-2.5e-07", "-7.125"}) {
    EXPECT_NE(html.find(text), std::string::npos) << text;
  }
  EXPECT_EQ(format_number(a), "0.30000000000000004");
  const nlohmann::json data = page_data(html);
  for (std::size_t i = 0; i < channels.size(); ++i) {
    const nlohmann::json& keys = data["channels"][i]["keys"];
    ASSERT_EQ(keys.size(), 2 * channels[i].keys().size());
    for (std::size_t k = 0; k < channels[i].keys().size(); ++k) {
      EXPECT_EQ(keys[2 * k].get<double>(), channels[i].keys()[k].x);
      EXPECT_EQ(keys[2 * k + 1].get<double>(), channels[i].keys()[k].y);
    }
  }
}

// Every sample the page reads out is the evaluator's double at the sample's time: the grid
// times (k · num) / den and the special times, which hold every key time; at a jump the left
// limit comes with it.
TEST(View, SamplesAreTheEvaluatorsValuesAtEveryKeyTime) {
  std::vector<Channel> channels = load("walk_cycle.json");
  channels.push_back(
      build(points_spec("step", CurveType::step, {{0, 1}, {0.25, -7.125}, {0.75, 3}})));
  const std::string html = view_html(channels, options("walk", 1, true));
  const nlohmann::json data = page_data(html);
  const nlohmann::json& grid = data["grid"];
  ASSERT_TRUE(grid.is_object());
  const double k0 = grid["k0"], k1 = grid["k1"], num = grid["num"], den = grid["den"];
  ASSERT_GT(k1 - k0, 100);
  const std::vector<double> shared = data["specials"].get<std::vector<double>>();
  ASSERT_TRUE(std::is_sorted(shared.begin(), shared.end()));
  std::vector<double> specials;
  for (std::size_t i = 0; i < channels.size(); ++i) {
    SCOPED_TRACE(channels[i].name());
    const nlohmann::json& c = data["channels"][i];
    // A channel with few keys carries its own special times.
    specials = c.contains("st") ? c["st"].get<std::vector<double>>() : shared;
    ASSERT_TRUE(std::is_sorted(specials.begin(), specials.end()));
    ASSERT_EQ(c["values"].size(), static_cast<std::size_t>(k1 - k0 + 1));
    for (double k = k0; k <= k1; ++k) {
      const double t = (k * num) / den;
      ASSERT_EQ(c["values"][static_cast<std::size_t>(k - k0)].get<double>(), channels[i].value(t))
          << t;
    }
    for (glm::dvec2 key : channels[i].keys()) {
      const auto at = std::find(specials.begin(), specials.end(), key.x);
      ASSERT_NE(at, specials.end()) << key.x;
      const std::size_t j = static_cast<std::size_t>(at - specials.begin());
      EXPECT_EQ(c["sv"][j].get<double>(), channels[i].value(key.x));
    }
  }
  // The step's jump at 0.25: the value there is the new key's, the left limit the old one's.
  const nlohmann::json& step = data["channels"].back();
  if (step.contains("st")) specials = step["st"].get<std::vector<double>>();
  const std::size_t j = static_cast<std::size_t>(std::find(specials.begin(), specials.end(), 0.25) -
                                                 specials.begin());
  ASSERT_LT(j, specials.size());
  EXPECT_EQ(step["sv"][j].get<double>(), -7.125);
  bool found = false;
  for (const nlohmann::json& left : step["left"]) {
    if (left[0].get<std::size_t>() == j) {
      EXPECT_EQ(left[1].get<double>(), 1.0);
      found = true;
    }
  }
  EXPECT_TRUE(found);
}

// The page marks every key's image in the repetitions of a cycling, oscillating or wrapped
// channel (Channel::repetition): copy k of the keyed range [a, b] (length L) holds key x at
// x + k·L, or, running backwards on an odd oscillate copy, at a + k·L + (b − x).
TEST(View, KeyImagesInEveryRepetitionAreSpecialTimes) {
  struct Case {
    Extrapolation mode;
    bool wrap;
  };
  for (const Case& m : {Case{Extrapolation::cycle, false}, Case{Extrapolation::cycle_offset, false},
                        Case{Extrapolation::oscillate, false}, Case{Extrapolation::hold, true}}) {
    SCOPED_TRACE(std::string(to_string(m.mode)) + (m.wrap ? " wrap" : ""));
    ChannelSpec spec = points_spec(CurveType::catmull_rom, {{0.2, 0}, {0.5, 2}, {0.9, 1}});
    spec.pre = spec.post = m.mode;
    spec.wrap = m.wrap;
    spec.period = 1.0;
    const Channel c = build(spec);
    ViewOptions o = options("r", 1);
    o.start = -2.0;
    o.end = 3.0;
    const nlohmann::json data = page_data(view_html(std::vector<Channel>{c}, o));
    const std::vector<double> specials = data["specials"].get<std::vector<double>>();
    const double r0 = data["range"][0], r1 = data["range"][1];
    const double a = c.start(), b = c.end(), length = m.wrap ? 1.0 : b - a;
    std::size_t images = 0;
    for (double k = -10; k <= 10; ++k) {
      if (k == 0) continue;
      for (glm::dvec2 key : c.keys()) {
        const bool backwards = m.mode == Extrapolation::oscillate && std::fmod(k, 2.0) != 0.0;
        const double t = backwards ? a + k * length + (b - key.x) : key.x + k * length;
        if (t < r0 + 1e-9 || t > r1 - 1e-9) continue;
        ++images;
        const auto near = std::find_if(specials.begin(), specials.end(),
                                       [&](double s) { return std::abs(s - t) <= 1e-12; });
        EXPECT_NE(near, specials.end()) << "key " << key.x << " copy " << k << " at " << t;
      }
    }
    EXPECT_GE(images, 20u);
  }
}

// The readout's samples carry the derivatives of the side they interpolate towards: after the
// last key of a held channel the slope is 0 (hold), before it the curve's own slope.
TEST(View, OneSidedSlopesAtTheLastKey) {
  ChannelSpec spec = points_spec("c2", CurveType::c2_interpolating, {{0, 0}, {1, 1}, {2, 0.25}});
  spec.pre = spec.post = Extrapolation::hold;
  const Channel c = build(spec);
  const nlohmann::json data = page_data(view_html(std::vector<Channel>{c}, options("c", 2)));
  const nlohmann::json& ch = data["channels"][0];
  const std::vector<double> specials =
      (ch.contains("st") ? ch["st"] : data["specials"]).get<std::vector<double>>();
  const std::size_t j =
      static_cast<std::size_t>(std::find(specials.begin(), specials.end(), 2.0) - specials.begin());
  ASSERT_LT(j, specials.size());
  EXPECT_EQ(ch["sv"][j].get<double>(), 0.25);
  EXPECT_EQ(ch["ss"][j].get<double>(), 0.0);
  EXPECT_EQ(ch["sc"][j].get<double>(), 0.0);
  // The left limit: the curve's slope from a finite difference of its values.
  const double h = 1e-6, slope = (c.value(2.0) - c.value(2.0 - h)) / h;
  ASSERT_GT(std::abs(slope), 0.1);
  bool found = false;
  for (const nlohmann::json& left : ch["left"]) {
    if (left[0].get<std::size_t>() != j) continue;
    found = true;
    EXPECT_EQ(left[1].get<double>(), 0.25);
    EXPECT_NEAR(left[2].get<double>(), slope, 1e-4 * std::abs(slope));
  }
  EXPECT_TRUE(found);
}

// The samples inside a divided interval are the evaluator's values at the times the page
// computes for them: interval i of the table (grid and special times merged, a left limit
// before its time's value) divided into n even parts at a + ((b − a) · m) / n.
TEST(View, DividedIntervalsHoldTheEvaluatorsValues) {
  const std::vector<Channel> channels = load("walk_cycle.json");
  const nlohmann::json data = page_data(view_html(channels, options("walk", 1, true)));
  const nlohmann::json& grid = data["grid"];
  const double k0 = grid["k0"], k1 = grid["k1"], num = grid["num"], den = grid["den"];
  std::size_t divided = 0;
  for (std::size_t i = 0; i < channels.size(); ++i) {
    SCOPED_TRACE(channels[i].name());
    const nlohmann::json& c = data["channels"][i];
    if (!c.contains("xn")) continue;
    const std::vector<double> specials =
        (c.contains("st") ? c["st"] : data["specials"]).get<std::vector<double>>();
    std::vector<bool> sided(specials.size(), false);
    for (const nlohmann::json& left : c["left"]) sided[left[0].get<std::size_t>()] = true;
    std::vector<double> times;
    double k = k0;
    std::size_t j = 0;
    while (k <= k1 || j < specials.size()) {
      const double tg = k <= k1 ? (k * num) / den : INFINITY;
      const double ts = j < specials.size() ? specials[j] : INFINITY;
      if (ts <= tg) {
        if (sided[j]) times.push_back(ts);
        times.push_back(ts);
        if (ts == tg) ++k;
        ++j;
      } else {
        times.push_back(tg);
        ++k;
      }
    }
    const std::vector<double> xn = c["xn"].get<std::vector<double>>();
    const nlohmann::json& xv = c["xv"];
    std::size_t x = 0;
    for (std::size_t q = 0; q + 1 < xn.size(); q += 2) {
      const auto interval = static_cast<std::size_t>(xn[q]);
      ASSERT_LT(interval + 1, times.size());
      const double a = times[interval], b = times[interval + 1], n = xn[q + 1];
      ASSERT_GE(n, 2.0);
      for (double m = 1; m < n; ++m, ++x) {
        const double t = a + ((b - a) * m) / n, want = channels[i].value(t);
        ASSERT_LT(x, xv.size());
        EXPECT_NEAR(xv[x].get<double>(), want, 1e-12 * std::max(1.0, std::abs(want))) << t;
      }
      ++divided;
    }
    EXPECT_EQ(x, xv.size());
  }
  EXPECT_GT(divided, 0u);
}

// Where a channel repeats its keyed range by whole periods (wrap, cycle, cycle-offset) the
// page draws the repetitions itself from the keyed range's pieces: the data give the range
// [a, a + L] and the value offset of the first repetition on each side; oscillate, hold and
// linear come as pieces over the exported range.
TEST(View, RepetitionsByWholePeriods) {
  struct Case {
    Extrapolation pre, post;
    bool wrap;
  };
  for (const Case& m : {Case{Extrapolation::hold, Extrapolation::hold, true},
                        Case{Extrapolation::hold, Extrapolation::cycle_offset, false},
                        Case{Extrapolation::cycle, Extrapolation::linear, false},
                        Case{Extrapolation::oscillate, Extrapolation::oscillate, false}}) {
    SCOPED_TRACE(std::string(to_string(m.pre)) + " " + std::string(to_string(m.post)) +
                 (m.wrap ? " wrap" : ""));
    ChannelSpec spec = points_spec(CurveType::catmull_rom, {{0.2, 0}, {0.5, 2}, {0.9, 1.5}});
    spec.pre = m.pre;
    spec.post = m.post;
    spec.wrap = m.wrap;
    spec.period = 1.0;
    const Channel c = build(spec);
    const nlohmann::json ch =
        page_data(view_html(std::vector<Channel>{c}, options("r", 1)))["channels"][0];
    const auto by_shift = [&](Extrapolation e) {
      return m.wrap || e == Extrapolation::cycle || e == Extrapolation::cycle_offset;
    };
    if (!by_shift(m.pre) && !by_shift(m.post)) {
      EXPECT_TRUE(ch["rep"].is_null());
      continue;
    }
    const nlohmann::json& rep = ch["rep"];
    EXPECT_EQ(rep["a"].get<double>(), 0.2);
    EXPECT_DOUBLE_EQ(rep["L"].get<double>(), m.wrap ? 1.0 : 0.7);
    // cycle-offset: each repetition rises by θ(end) − θ(start) = 1.5.
    const auto offset = [](Extrapolation e) {
      return e == Extrapolation::cycle_offset ? 1.5 : 0.0;
    };
    for (const char* side : {"pre", "post"}) {
      const Extrapolation e = std::string(side) == "pre" ? m.pre : m.post;
      if (!by_shift(e)) {
        EXPECT_TRUE(rep[side].is_null()) << side;
      } else {
        EXPECT_DOUBLE_EQ(rep[side].get<double>(), (std::string(side) == "pre" ? -1 : 1) * offset(e))
            << side;
      }
    }
    // The pieces on a side that repeats are those of the keyed range alone.
    const double lo = by_shift(m.pre) ? c.start() : -INFINITY;
    const double hi = by_shift(m.post) ? c.end() : INFINITY;
    for (const nlohmann::json& p : ch["pieces"]) {
      const std::vector<double> xy = (p.contains("c") ? p["c"] : p["p"]).get<std::vector<double>>();
      for (std::size_t k = 0; k < xy.size(); k += 2) {
        EXPECT_GE(xy[k], lo - 1e-12);
        EXPECT_LE(xy[k], hi + 1e-12);
      }
    }
  }
}

TEST(View, BezierPiecesCarryTheChannelsOwnControlPoints) {
  const std::vector<glm::dvec2> points = {{0, 0}, {0.3, 2.5}, {0.6, 3}, {1, 2}};
  const std::vector<Channel> channels = {build(points_spec("b", CurveType::bezier, points))};
  const nlohmann::json data = page_data(view_html(channels, options("b", 1)));
  bool found = false;
  for (const nlohmann::json& p : data["channels"][0]["pieces"]) {
    if (!p.contains("c") || p["r"] != "i") continue;
    std::vector<double> c = p["c"].get<std::vector<double>>();
    ASSERT_EQ(c.size(), 8u);
    found = found || c == std::vector<double>{0, 0, 0.3, 2.5, 0.6, 3, 1, 2};
  }
  EXPECT_TRUE(found);
  // The handles drawn are the same control points.
  EXPECT_EQ(data["channels"][0]["handles"].get<std::vector<double>>(),
            (std::vector<double>{0, 0, 0.3, 2.5, 0.6, 3, 1, 2}));
}

TEST(View, ABSplinesDeBoorPointsAreItsControlPointsOffTheCurve) {
  // The file's points of a B-spline: the curve passes through none of the inner ones.
  const std::vector<glm::dvec2> points = {{0, 0}, {0.25, 4}, {0.5, -3}, {0.75, 2}, {1, 0}};
  const std::vector<Channel> channels = {build(points_spec("s", CurveType::b_spline, points))};
  const nlohmann::json data = page_data(view_html(channels, options("s", 1)));
  std::vector<double> flat;
  for (glm::dvec2 p : points) {
    flat.push_back(p.x);
    flat.push_back(p.y);
  }
  EXPECT_EQ(data["channels"][0]["points"].get<std::vector<double>>(), flat);
  EXPECT_TRUE(data["channels"][0].value("control", false));  // drawn with their polygon
  // An interpolating curve's points are its keys: no control polygon.
  const std::vector<Channel> through = {build(points_spec("c", CurveType::catmull_rom, points))};
  EXPECT_FALSE(page_data(view_html(through, options("c", 1)))["channels"][0].contains("control"));
  // Off the curve: θ at the de Boor point's time is not its value (the uniform cubic B-spline
  // averages its neighbours: (4 + 4·(-3) + 2)/6 at the middle).
  EXPECT_NE(channels[0].value(0.5), -3.0);
}

TEST(View, LoopSeamClassified) {
  // A wrapped catmull-rom closes smoothly; the bouncing ball pops as a loop.
  Scene scene;
  std::vector<Channel> channels = load("bouncing_ball.json", &scene);
  ASSERT_FALSE(channels.empty());
  const nlohmann::json data = page_data(view_html(channels, options("ball", scene.duration, true)));
  bool pops = false;
  for (std::size_t i = 0; i < channels.size(); ++i) {
    const SeamReport seam = analyze_loop_seam(channels[i], scene.duration);
    EXPECT_EQ(data["channels"][i]["seam"]["continuity"], to_string(seam.continuity));
    pops = pops || data["channels"][i]["seam"]["continuity"] == "discontinuous";
  }
  EXPECT_TRUE(pops);
  // Not a loop: no seam.
  const nlohmann::json open = page_data(view_html(channels, options("ball", 1)));
  EXPECT_TRUE(open["channels"][0]["seam"].is_null());
}

TEST(View, NamesCannotBreakThePage) {
  // A name that would end the script, bytes that are not UTF-8, quotes and a control character.
  std::vector<Channel> channels = {
      build(
          points_spec("x</script><script>alert(1)</script>", CurveType::linear, {{0, 0}, {1, 1}})),
      build(points_spec(std::string("bad \xff\xfe utf-8 \"q\" \x01 <!--"), CurveType::linear,
                        {{0, 1}, {1, 0}}))};
  ViewOptions o = options("</script>", 1);
  o.units = {"</style>", "\xc3"};
  const std::string html = view_html(channels, o);
  EXPECT_EQ(count(html, "</script>"), 2u);
  EXPECT_EQ(count(html, "</style>"), 1u);
  EXPECT_EQ(html.find("<!--"), std::string::npos);
  const nlohmann::json data = page_data(html);
  EXPECT_EQ(data["channels"][0]["name"], "x</script><script>alert(1)</script>");
  EXPECT_EQ(data["title"], "</script>");
  EXPECT_EQ(data["channels"][0]["unit"], "</style>");
  // Invalid UTF-8 comes out as U+FFFD, so the JSON parses.
  EXPECT_NE(data["channels"][1]["name"].get<std::string>().find("\xef\xbf\xbd"), std::string::npos);
}

TEST(View, InitialFrameAndTheDataAroundIt) {
  const std::vector<Channel> channels = {
      build(points_spec("a", CurveType::linear, {{0.5, 0}, {1.5, 2}}))};
  // By default [0, L] and every key, with a tenth of that on each side.
  const nlohmann::json data = page_data(view_html(channels, options("a", 1)));
  EXPECT_DOUBLE_EQ(data["frame"][0].get<double>(), -0.15);
  EXPECT_DOUBLE_EQ(data["frame"][1].get<double>(), 1.65);
  // Given: that range, and the data reach half its width beyond it on each side.
  ViewOptions o = options("a", 1);
  o.start = -2;
  o.end = 6;
  const nlohmann::json given = page_data(view_html(channels, o));
  EXPECT_EQ(given["frame"][0].get<double>(), -2.0);
  EXPECT_EQ(given["frame"][1].get<double>(), 6.0);
  EXPECT_EQ(given["range"][0].get<double>(), -6.0);
  EXPECT_EQ(given["range"][1].get<double>(), 10.0);
  // A reversed range is not a frame: the default is used.
  o.start = 3;
  o.end = 1;
  EXPECT_DOUBLE_EQ(page_data(view_html(channels, o))["frame"][0].get<double>(), -0.15);
}

TEST(View, DegenerateInputGivesAValidPage) {
  // No channels; a constant; a bad duration: a page all the same, never NaN or infinity.
  for (const std::vector<Channel>& channels :
       {std::vector<Channel>{},
        std::vector<Channel>{build(points_spec("k", CurveType::linear, {{2, 5}}))}}) {
    for (double duration :
         {1.0, 0.0, -3.0, std::nan(""), std::numeric_limits<double>::infinity()}) {
      const std::string html = view_html(channels, options("", duration, true));
      const nlohmann::json data = page_data(html);
      EXPECT_EQ(data["channels"].size(), channels.size());
      EXPECT_GT(data["duration"].get<double>(), 0.0);
      EXPECT_EQ(html.find("nan"), std::string::npos);
      EXPECT_EQ(html.find("inf,"), std::string::npos);
    }
  }
}

}  // namespace
}  // namespace animcurve
