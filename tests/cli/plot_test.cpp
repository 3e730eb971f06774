// `animcurve plot` end to end: well-formed SVG (parsed), one curve path per channel, the curve
// passing through the channel's keys, and no file left behind on failure.
#include <cmath>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "cli_run.hpp"

namespace animcurve::cli_test {
namespace {

std::vector<XmlElement> plot_elements(const std::vector<std::string>& args, std::string& svg) {
  TempDir dir;
  std::vector<std::string> all = {"plot"};
  all.insert(all.end(), args.begin(), args.end());
  all.insert(all.end(), {"-o", dir / "out.svg"});
  const CliRun r = run_cli(all);
  EXPECT_EQ(r.exit, 0) << r.err;
  svg = read_text(dir / "out.svg");
  std::string error;
  std::vector<XmlElement> elements = check_xml(svg, error);
  EXPECT_EQ(error, "");
  return elements;
}

std::vector<const XmlElement*> curves(const std::vector<XmlElement>& elements) {
  std::vector<const XmlElement*> out;
  for (const XmlElement& e : elements) {
    if (e.name == "path" && e.attribute("class") == "curve") out.push_back(&e);
  }
  return out;
}

TEST(CliPlot, EverySampleIsWellFormedSvgWithOneCurvePerChannel) {
  for (const char* name :
       {"walk_cycle", "bouncing_ball", "pendulum", "curve_gallery", "regression_demo"}) {
    SCOPED_TRACE(name);
    const Reference ref = load_reference(kSamples + name + ".json");
    std::string svg;
    const std::vector<XmlElement> elements = plot_elements({kSamples + name + ".json"}, svg);
    ASSERT_FALSE(elements.empty());
    EXPECT_EQ(elements.front().name, "svg");
    const auto paths = curves(elements);
    ASSERT_EQ(paths.size(), ref.channels.size());
    for (std::size_t i = 0; i < paths.size(); ++i) {
      EXPECT_EQ(paths[i]->attribute("data-channel"), ref.channels[i].name());
      EXPECT_FALSE(paths[i]->attribute("d").empty());
    }
    EXPECT_EQ(svg.find("nan"), std::string::npos);
    EXPECT_EQ(svg.find("inf"), std::string::npos);
  }
}

TEST(CliPlot, ChannelsSelectsThePanels) {
  std::string svg;
  const auto elements =
      plot_elements({kSamples + "curve_gallery.json", "--channels", "hermite,step"}, svg);
  const auto paths = curves(elements);
  ASSERT_EQ(paths.size(), 2u);
  EXPECT_EQ(paths[0]->attribute("data-channel"), "hermite");
  EXPECT_EQ(paths[1]->attribute("data-channel"), "step");
}

TEST(CliPlot, NamesAreEscaped) {
  std::string svg;
  const auto elements = plot_elements({kData + "odd_names.json"}, svg);
  const auto paths = curves(elements);
  ASSERT_EQ(paths.size(), 3u);
  EXPECT_EQ(paths[1]->attribute("data-channel"), "say &quot;hi&quot; &lt;&amp;&gt;");
}

// The path of a linear channel goes through its keys: with a time range of exactly [0, 1] and
// a given width, the key t = 0.5 sits at the middle of the plot area, so the path must pass
// through some x near the middle; checked on the end points of the path's own commands.
TEST(CliPlot, TheCurvePassesThroughTheKeysInPixelSpace) {
  TempDir dir;
  write_text(dir / "v.json", R"({"animcurve": 1, "duration": 1, "channels": [
    {"name": "v", "curve": "linear", "points": [[0, 0], [0.5, 1], [1, 0]]}]})");
  std::string svg;
  const auto elements =
      plot_elements({dir / "v.json", "--start", "0", "--end", "1", "--width", "600"}, svg);
  const auto paths = curves(elements);
  ASSERT_EQ(paths.size(), 1u);
  std::vector<std::pair<double, double>> vertices;
  const std::string d = paths[0]->attribute("d");
  // Each command's last coordinate pair is where it ends (M x y, L x y, C x1 y1 x2 y2 x y).
  const std::regex command(R"([MLC]((?:-?[0-9.]+[ ,]?)+))");
  for (auto it = std::sregex_iterator(d.begin(), d.end(), command); it != std::sregex_iterator();
       ++it) {
    std::istringstream numbers((*it)[1].str());
    std::vector<double> values;
    for (double v; numbers >> v;) values.push_back(v);
    ASSERT_GE(values.size(), 2u);
    vertices.emplace_back(values[values.size() - 2], values.back());
  }
  ASSERT_GE(vertices.size(), 3u);
  // The apex is the topmost vertex (smallest y), and it is halfway between the ends in x.
  auto apex = std::min_element(vertices.begin(), vertices.end(),
                               [](auto a, auto b) { return a.second < b.second; });
  const double left = vertices.front().first, right = vertices.back().first;
  EXPECT_NEAR(apex->first, 0.5 * (left + right), 0.6);
  // Both ends are at the same height: θ(0) = θ(1).
  EXPECT_NEAR(vertices.front().second, vertices.back().second, 0.6);
}

// The text of the <text> elements of a class, in document order.
std::vector<std::string> texts_of_class(const std::string& svg, const std::string& cls) {
  std::vector<std::string> out;
  const std::string marker = "class=\"" + cls + "\"";
  for (std::size_t i = svg.find(marker); i != std::string::npos; i = svg.find(marker, i + 1)) {
    const std::size_t begin = svg.find('>', i) + 1;
    out.push_back(svg.substr(begin, svg.find('<', begin) - begin));
  }
  return out;
}

std::size_t count_class(const std::vector<XmlElement>& elements, const std::string& cls) {
  return static_cast<std::size_t>(
      std::count_if(elements.begin(), elements.end(),
                    [&](const XmlElement& e) { return e.attribute("class") == cls; }));
}

// The scene's extras.units label the value axes: "rotate" applies to hips.rotate_z (the
// attribute after the last '.' starts with it), "translate" to hips.translate_y.
TEST(CliPlot, TheScenesUnitsLabelTheValueAxes) {
  TempDir dir;
  write_text(dir / "walk.json", R"({"animcurve": 1, "duration": 1, "loop": true, "channels": [
    {"name": "hips.rotate_z", "curve": "c2-interpolating", "points": [[0, 4], [0.5, -4]]},
    {"name": "hips.translate_y", "curve": "linear", "points": [[0, 0], [0.5, 0.03]]},
    {"name": "foot.contact", "curve": "step", "points": [[0, 1], [0.6, 0]]}],
    "extras": {"units": {"translate": "m", "rotate": "degrees", "rot": "turns"}}})");
  std::string svg;
  plot_elements({dir / "walk.json"}, svg);
  EXPECT_EQ(texts_of_class(svg, "y-label"), (std::vector<std::string>{"degrees", "m"}));
  // Overlaid, the mixed units are named rather than one of them claimed for all.
  plot_elements({dir / "walk.json", "--overlay"}, svg);
  const std::vector<std::string> label = texts_of_class(svg, "y-label");
  ASSERT_EQ(label.size(), 1u);
  EXPECT_NE(label[0].find("mixed units"), std::string::npos) << label[0];
  EXPECT_NE(label[0].find("degrees"), std::string::npos) << label[0];
  EXPECT_NE(label[0].find("m"), std::string::npos) << label[0];
  plot_elements({dir / "walk.json", "--overlay", "--channels", "hips.rotate_z"}, svg);
  EXPECT_EQ(texts_of_class(svg, "y-label"), std::vector<std::string>{"degrees"});
}

TEST(CliPlot, OverlayDrawsTheChannelsInOnePanelWithALegend) {
  const Reference ref = load_reference(kSamples + "walk_cycle.json");
  std::string svg;
  const auto elements = plot_elements({kSamples + "walk_cycle.json", "--overlay"}, svg);
  EXPECT_EQ(count_class(elements, "panel"), 1u);
  const auto paths = curves(elements);
  ASSERT_EQ(paths.size(), ref.channels.size());
  std::vector<std::string> colours;
  for (const XmlElement* p : paths) colours.push_back(p->attribute("stroke"));
  std::sort(colours.begin(), colours.end());
  EXPECT_EQ(std::unique(colours.begin(), colours.end()), colours.end()) << "a colour twice";
  const std::vector<std::string> legend = texts_of_class(svg, "legend");
  for (const Channel& c : ref.channels) {
    EXPECT_TRUE(std::any_of(legend.begin(), legend.end(), [&](const std::string& text) {
      return text.rfind(c.name(), 0) == 0;
    })) << c.name();
  }

  // Chosen channels only, and a title of one's own.
  const auto two = plot_elements({kSamples + "walk_cycle.json", "--overlay", "--channels",
                                  "knee_l.rotate_x,knee_r.rotate_x", "--title", "knees"},
                                 svg);
  EXPECT_EQ(curves(two).size(), 2u);
  EXPECT_EQ(texts_of_class(svg, "title"), std::vector<std::string>{"knees"});
}

// A request the picture cannot honour is refused with the reason, and nothing is written.
TEST(CliPlot, SizesThatCannotBeHonouredAreRefused) {
  TempDir dir;
  const std::string scene = kSamples + "walk_cycle.json";
  const CliRun small =
      run_cli({"plot", scene, "--overlay", "--height", "120", "-o", dir / "s.svg"});
  EXPECT_EQ(small.exit, 2);
  EXPECT_EQ(small.err.rfind("animcurve: error: --height 120 is too small for the overlay of 17 "
                            "channels: it needs at least ",
                            0),
            0u)
      << small.err;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(small.err, m, std::regex(R"(at least (\d+) pixels)"))) << small.err;
  const CliRun fits = run_cli({"plot", scene, "--overlay", "--height", m[1], "-o", dir / "f.svg"});
  EXPECT_EQ(fits.exit, 0) << fits.err;

  for (const std::vector<std::string>& args : {std::vector<std::string>{"--width", "100"},
                                               {"--width", "1000000"},
                                               {"--height", "10000000"},
                                               {"--start", "-1e308", "--end", "1e308"}}) {
    std::vector<std::string> all = {"plot", scene, "-o", dir / "x.svg"};
    all.insert(all.end(), args.begin(), args.end());
    const CliRun r = run_cli(all);
    EXPECT_EQ(r.exit, 2) << args[0];
    EXPECT_EQ(r.err.rfind("animcurve: error: ", 0), 0u) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "x.svg"));
  }
}

// The pictures of the docs each say what they show: no two share a title, and each curve
// type's picture names its type.
TEST(CliPlot, TheDocImagesHaveTitlesOfTheirOwn) {
  // The pictures scripts/make-doc-images draws with `animcurve plot`.
  std::vector<std::string> files = {"curve_gallery", "dcc_curves", "walk_cycle_overlay"};
  files.insert(files.end(), std::begin(kCurveNames), std::end(kCurveNames));
  std::map<std::string, std::string> titles;  // file → title
  for (const std::string& file : files) {
    const std::string svg = read_text(kSource + "/docs/images/" + file + ".svg");
    const std::vector<std::string> title = texts_of_class(svg, "title");
    ASSERT_EQ(title.size(), 1u) << file;
    titles[file] = title[0];
  }
  std::set<std::string> distinct;
  for (const auto& [file, title] : titles) {
    EXPECT_TRUE(distinct.insert(title).second) << file << ": " << title;
  }
  for (std::string_view curve : kCurveNames) {
    const auto it = titles.find(std::string(curve));
    ASSERT_NE(it, titles.end()) << curve;
    EXPECT_NE(it->second.find(curve), std::string::npos) << it->second;
  }
}

TEST(CliPlot, NeedsAnOutputAndLeavesNothingBehindOnFailure) {
  TempDir dir;
  const CliRun no_output = run_cli({"plot", kSamples + "walk_cycle.json"});
  EXPECT_EQ(no_output.exit, 2);

  write_text(dir / "bad.json", "{\"animcurve\": 1, \"duration\": -1, \"channels\": []}");
  const CliRun bad = run_cli({"plot", dir / "bad.json", "-o", dir / "out.svg"});
  EXPECT_EQ(bad.exit, 2);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"bad.json"});

  // A failed run does not touch an existing file.
  write_text(dir / "keep.svg", "old");
  const CliRun again = run_cli({"plot", dir / "bad.json", "-o", dir / "keep.svg"});
  EXPECT_EQ(again.exit, 2);
  EXPECT_EQ(read_text(dir / "keep.svg"), "old");

  const CliRun unknown =
      run_cli({"plot", kSamples + "walk_cycle.json", "--channels", "nope", "-o", dir / "n.svg"});
  EXPECT_EQ(unknown.exit, 2);
  EXPECT_FALSE(std::filesystem::exists(dir / "n.svg"));

  const CliRun no_dir =
      run_cli({"plot", kSamples + "walk_cycle.json", "-o", dir / "missing/dir/x.svg"});
  EXPECT_EQ(no_dir.exit, 2);
  EXPECT_NE(no_dir.err.find("missing/dir/x.svg"), std::string::npos) << no_dir.err;

  const CliRun bad_range = run_cli(
      {"plot", kSamples + "walk_cycle.json", "--start", "2", "--end", "1", "-o", dir / "r.svg"});
  EXPECT_EQ(bad_range.exit, 2);
  EXPECT_FALSE(std::filesystem::exists(dir / "r.svg"));
}

// --height is honoured or refused, never overridden: a height too small for the panels is an
// error naming the least height that fits them, and that height is then drawn exactly.
TEST(CliPlot, HeightIsHonouredOrRefusedWithTheLeastHeightThatFits) {
  TempDir dir;
  const std::string scene = kSamples + "curve_gallery.json";  // 7 channels
  auto svg_height = [](const std::string& svg) {
    std::string error;
    const std::vector<XmlElement> elements = check_xml(svg, error);
    EXPECT_EQ(error, "");
    return elements.empty() ? std::string() : elements.front().attribute("height");
  };

  const CliRun small = run_cli({"plot", scene, "-o", dir / "small.svg", "--height", "100"});
  EXPECT_EQ(small.exit, 2);
  EXPECT_EQ(small.err.rfind("animcurve: error: --height 100 is too small for 7 panels", 0), 0u)
      << small.err;
  EXPECT_TRUE(dir.entries().empty());
  std::smatch m;
  ASSERT_TRUE(std::regex_search(small.err, m, std::regex(R"(at least (\d+) pixels)"))) << small.err;
  const int least = std::stoi(m[1]);
  EXPECT_GT(least, 100);

  const CliRun fits =
      run_cli({"plot", scene, "-o", dir / "fits.svg", "--height", std::to_string(least)});
  ASSERT_EQ(fits.exit, 0) << fits.err;
  EXPECT_EQ(fits.err, "");
  EXPECT_EQ(svg_height(read_text(dir / "fits.svg")), std::to_string(least));
  const CliRun one_less =
      run_cli({"plot", scene, "-o", dir / "less.svg", "--height", std::to_string(least - 1)});
  EXPECT_EQ(one_less.exit, 2);
  EXPECT_FALSE(std::filesystem::exists(dir / "less.svg"));

  // Taller than the default is honoured too; fewer panels fit in less.
  const CliRun tall = run_cli({"plot", scene, "-o", dir / "tall.svg", "--height", "3000"});
  ASSERT_EQ(tall.exit, 0) << tall.err;
  EXPECT_EQ(svg_height(read_text(dir / "tall.svg")), "3000");
  const CliRun one = run_cli({"plot", scene, "-o", dir / "one.svg", "--channels", "linear",
                              "--height", std::to_string(least - 1)});
  ASSERT_EQ(one.exit, 0) << one.err;
  EXPECT_EQ(svg_height(read_text(dir / "one.svg")), std::to_string(least - 1));

  EXPECT_NE(run_cli({"plot", "--help"}).out.find("too small"), std::string::npos);
}

TEST(CliPlot, ADirectoryAsOutputIsAnErrorAndLeavesNoTemporary) {
  TempDir dir;
  std::filesystem::create_directory(dir.path() / "sub");
  const CliRun r = run_cli({"plot", kSamples + "pendulum.json", "-o", dir / "sub"});
  EXPECT_EQ(r.exit, 2);
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"sub"});
  EXPECT_TRUE(std::filesystem::is_empty(dir.path() / "sub"));
}

}  // namespace
}  // namespace animcurve::cli_test
