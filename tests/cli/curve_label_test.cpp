// What a channel is made of, as every output names it: `check` (text and JSON), `plot` (the
// panel caption) and `view` (the page's data) all say the curve type the scene file gives, or
// "keys" for a key-form channel, for a scene holding every curve type (curve_label).
#include <map>
#include <set>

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

}  // namespace
}  // namespace animcurve::cli_test
