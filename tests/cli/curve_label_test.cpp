// What a channel is made of, as every output names it: `check` (text and JSON), `plot` (the
// panel caption) and `view` (the page's data) all say the curve type the scene file gives, or
// "keys" for a key-form channel, for a scene holding every curve type (curve_label).
#include <algorithm>
#include <map>
#include <set>
#include <sstream>
#include <vector>

#include <animcurve/channels/channel_spec.hpp>

#include "cli_run.hpp"

namespace animcurve::cli_test {
namespace {

const std::string kScene = kData + "curve_labels.json";

// The label each channel should have, read from the scene file itself: its "curve" member, or
// "keys" when it is given by keys.
std::map<std::string, std::string> labels_in_file() {
  const nlohmann::json scene = nlohmann::json::parse(read_text(kScene));
  std::map<std::string, std::string> out;
  for (const nlohmann::json& c : scene.at("channels")) {
    out[c.at("name").get<std::string>()] =
        c.contains("keys") ? "keys" : c.at("curve").get<std::string>();
  }
  return out;
}

TEST(CurveLabel, TheSceneHoldsEveryCurveTypeAndKeyFormChannels) {
  std::set<std::string> labels;
  for (const auto& [name, label] : labels_in_file()) labels.insert(label);
  for (std::string_view curve : kCurveNames) EXPECT_TRUE(labels.count(std::string(curve))) << curve;
  EXPECT_TRUE(labels.count("keys"));
}

TEST(CurveLabel, CheckJsonNamesTheCurveOfTheFile) {
  const CliRun r = run_cli({"check", kScene, "--format", "json"});
  ASSERT_EQ(r.exit, 0) << r.err;
  const std::map<std::string, std::string> expected = labels_in_file();
  const nlohmann::json report = nlohmann::json::parse(r.out);
  ASSERT_EQ(report.at("channels").size(), expected.size());
  for (const nlohmann::json& c : report.at("channels")) {
    EXPECT_EQ(c.at("curve").get<std::string>(), expected.at(c.at("name").get<std::string>()))
        << c.dump();
  }
}

TEST(CurveLabel, CheckTextNamesTheCurveOfTheFile) {
  const CliRun r = run_cli({"check", kScene});
  ASSERT_EQ(r.exit, 0) << r.err;
  for (const auto& [name, label] : labels_in_file()) {
    // "  NAME: LABEL, …" or, for a key-form channel, "  NAME: keys (its interpolations), …".
    const std::string head = "\n  " + name + ": " + label;
    const std::size_t at = r.out.find(head);
    ASSERT_NE(at, std::string::npos) << head << "\n" << r.out;
    const char next = r.out[at + head.size()];
    EXPECT_TRUE(next == ',' || (label == "keys" && next == ' ')) << r.out.substr(at, 60);
  }
}

TEST(CurveLabel, PlotCaptionsNameTheCurveOfTheFile) {
  TempDir dir;
  const CliRun r = run_cli({"plot", kScene, "-o", dir / "p.svg"});
  ASSERT_EQ(r.exit, 0) << r.err;
  const std::string svg = read_text(dir / "p.svg");
  for (const auto& [name, label] : labels_in_file()) {
    // The panel title: the name in bold, then the caption "   LABEL · …".
    const std::string title = "<tspan font-weight=\"bold\">" + name + "</tspan>";
    const std::size_t at = svg.find(title);
    ASSERT_NE(at, std::string::npos) << name;
    const std::size_t caption = svg.find('>', at + title.size()) + 1;
    EXPECT_EQ(svg.substr(caption, label.size() + 6), "   " + label + " \xC2\xB7")
        << svg.substr(caption, 60);
  }
}

TEST(CurveLabel, ViewDataNamesTheCurveOfTheFile) {
  const CliRun r = run_cli({"view", kScene, "-o", "-"});
  ASSERT_EQ(r.exit, 0) << r.err;
  const std::string open = "<script type=\"application/json\" id=\"animcurve-data\">";
  const std::size_t begin = r.out.find(open);
  ASSERT_NE(begin, std::string::npos);
  const std::size_t start = begin + open.size();
  const nlohmann::json data =
      nlohmann::json::parse(r.out.substr(start, r.out.find("</script>", start) - start));
  const std::map<std::string, std::string> expected = labels_in_file();
  ASSERT_EQ(data.at("channels").size(), expected.size());
  for (const nlohmann::json& c : data.at("channels")) {
    EXPECT_EQ(c.at("curve").get<std::string>(), expected.at(c.at("name").get<std::string>()));
  }
}

// The interpolations a key-form channel's keys choose and the stretches they hold, read from
// the file: each key that starts a segment (all but the last of a channel that does not wrap)
// names its `interp` (bezier by default; every easing is "easing").
struct KeyChoices {
  std::vector<std::string> interpolations;  // in check's fixed order, each once
  nlohmann::json held = nlohmann::json::array();
};
std::map<std::string, KeyChoices> key_choices_in(const std::string& path) {
  const nlohmann::json scene = nlohmann::json::parse(read_text(path));
  const std::vector<std::string> order = {"bezier",    "hermite", "linear", "held",
                                          "held-next", "easing",  "slerp"};
  std::map<std::string, KeyChoices> out;
  for (const nlohmann::json& c : scene.at("channels")) {
    if (!c.contains("keys") || c.value("wrap", false)) continue;
    const nlohmann::json& keys = c.at("keys");
    std::set<std::string> used;
    KeyChoices& choices = out[c.at("name").get<std::string>()];
    for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
      std::string interp = keys[i].value("interp", "bezier");
      if (std::find(order.begin(), order.end(), interp) == order.end()) interp = "easing";
      used.insert(interp);
      if (interp == "held") {
        choices.held.push_back(
            {{"t0", keys[i].at("t")}, {"t1", keys[i + 1].at("t")}, {"value", keys[i].at("v")}});
      }
    }
    for (const std::string& name : order)
      if (used.count(name)) choices.interpolations.push_back(name);
  }
  return out;
}

TEST(CurveLabel, CheckListsTheInterpolationsAndHeldStretchesTheKeysChoose) {
  std::size_t compared = 0, curves = 0;
  // Key-form channels of every interpolation; a scene of every curve type besides.
  for (const std::string& scene : {kSamples + "dcc_curves.json", kScene}) {
    SCOPED_TRACE(scene);
    const std::map<std::string, KeyChoices> expected = key_choices_in(scene);
    const CliRun json = run_cli({"check", scene, "--format", "json"});
    ASSERT_EQ(json.exit, 0) << json.err;
    const CliRun text = run_cli({"check", scene});
    ASSERT_EQ(text.exit, 0) << text.err;
    const nlohmann::json report = nlohmann::json::parse(json.out);
    for (const nlohmann::json& c : report.at("channels")) {
      const std::string name = c.at("name").get<std::string>();
      const auto it = expected.find(name);
      if (c.at("curve") != "keys") {
        EXPECT_TRUE(c.at("interpolations").empty()) << name;
        EXPECT_TRUE(c.at("held").empty()) << name;
        ++curves;
        continue;
      }
      if (it == expected.end()) continue;  // wrapped: its closing segment is the last key's
      ++compared;
      EXPECT_EQ(c.at("interpolations").get<std::vector<std::string>>(), it->second.interpolations)
          << name;
      EXPECT_EQ(c.at("held"), it->second.held) << name;
      // The text report: "NAME: keys (bezier, held, …)" and one "held:" line per stretch.
      std::string head = "\n  " + name + ": keys (";
      for (std::size_t k = 0; k < it->second.interpolations.size(); ++k)
        head += (k ? ", " : "") + it->second.interpolations[k];
      EXPECT_NE(text.out.find(head + "),"), std::string::npos) << head << "\n" << text.out;
      // The channel's own lines follow its head, indented by four spaces.
      std::istringstream lines_of(text.out);
      std::string line;
      bool in_channel = false;
      std::size_t lines = 0;
      while (std::getline(lines_of, line)) {
        if (line.rfind("  " + name + ": ", 0) == 0) {
          in_channel = true;
        } else if (in_channel && line.rfind("    ", 0) == 0) {
          if (line.rfind("    held: ", 0) == 0) ++lines;
        } else {
          in_channel = false;
        }
      }
      EXPECT_EQ(lines, it->second.held.size()) << name;
    }
  }
  EXPECT_GE(compared, 5u);
  EXPECT_GE(curves, 7u);
}

}  // namespace
}  // namespace animcurve::cli_test
