// Maya .anim through the command: every file of tests/data/bad-anim/ makes each subcommand exit
// 2 with its located message and write nothing; export -o FILE.anim and import FILE.anim; check
// prints the tangent types it only approximates.
#include <sstream>

#include "cli_run.hpp"

namespace animcurve::cli_test {
namespace {

const std::string kBadAnim = kSource + "/tests/data/bad-anim/";

bool has_line(const std::string& text, const std::string& prefix, const std::string& message) {
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind(prefix, 0) == 0 && line.find(message, prefix.size()) != std::string::npos) {
      return true;
    }
  }
  return false;
}

TEST(CliMayaAnim, EverySubcommandRefusesEveryBadAnimFileWithItsLocatedMessage) {
  const nlohmann::json manifest = nlohmann::json::parse(read_text(kBadAnim + "expected.json"));
  ASSERT_GE(manifest.size(), 20u);
  TempDir dir;
  for (const auto& [name, entry] : manifest.items()) {
    const std::string file = kBadAnim + name;
    const std::string prefix = file + ":" + entry.at("where").get<std::string>() + ": ";
    const std::string message = entry.at("message").get<std::string>();
    const std::vector<std::vector<std::string>> commands = {
        {"eval", file},
        {"check", file},
        {"plot", file, "-o", dir / "out.svg"},
        {"export", file, "-o", dir / "out.gltf"},
        {"import", file, "-o", dir / "out.json"},
    };
    for (const auto& args : commands) {
      SCOPED_TRACE(name + ": " + ::testing::PrintToString(args));
      const CliRun r = run_cli(args);
      EXPECT_EQ(r.exit, entry.at("exit").get<int>()) << r.err;
      EXPECT_TRUE(has_line(r.err, prefix, message)) << "expected " << prefix << message << "\n"
                                                    << r.err;
    }
    EXPECT_TRUE(dir.entries().empty()) << name << ": something was written";
  }
}

TEST(CliMayaAnim, ExportThenImportGivesAVersionTwoSceneOfTheSameCurves) {
  TempDir dir;
  const CliRun exported =
      run_cli({"export", kSamples + "walk_cycle.json", "-o", dir / "walk.anim"});
  ASSERT_EQ(exported.exit, 0) << exported.err;
  EXPECT_NE(exported.out.find("Maya .anim 1.1, 17 curves"), std::string::npos) << exported.out;
  EXPECT_EQ(read_text(dir / "walk.anim").rfind("animVersion 1.1;\n", 0), 0u);
  const CliRun imported = run_cli({"import", dir / "walk.anim", "-o", dir / "walk.json"});
  ASSERT_EQ(imported.exit, 0) << imported.err;
  const nlohmann::json scene = nlohmann::json::parse(read_text(dir / "walk.json"));
  EXPECT_EQ(scene.at("animcurve"), 2);
  EXPECT_EQ(scene.at("channels").size(), 17u);
  // The two scenes evaluate alike at the frames of the loop.
  const CliRun a = run_cli({"eval", kSamples + "walk_cycle.json", "--format", "csv"});
  const CliRun b = run_cli({"eval", dir / "walk.json", "--format", "csv"});
  ASSERT_EQ(a.exit, 0);
  ASSERT_EQ(b.exit, 0) << b.err;
  std::istringstream la(a.out), lb(b.out);
  std::string ra, rb;
  std::getline(la, ra);
  std::getline(lb, rb);  // the headers name the channels as they are
  std::size_t rows = 0;
  while (std::getline(la, ra) && std::getline(lb, rb)) {
    std::istringstream fa(ra), fb(rb);
    for (std::string x, y; std::getline(fa, x, ',') && std::getline(fb, y, ',');) {
      const double u = std::stod(x), v = std::stod(y);
      EXPECT_NEAR(u, v, 1e-9 * (1 + std::abs(u))) << ra << "\n" << rb;
    }
    ++rows;
  }
  EXPECT_GT(rows, 10u);
}

TEST(CliMayaAnim, CheckPrintsTheApproximatedTangents) {
  TempDir dir;
  write_text(dir / "c.anim",
             "animVersion 1.1;\ntimeUnit film;\nanim translate.translateX translateX box 0 0 0;\n"
             "animData {\n  keys {\n    0 0 clamped clamped 1 1 0;\n    12 3 plateau plateau 1 "
             "1 0;\n  }\n}\n");
  const CliRun r = run_cli({"check", dir / "c.anim"});
  EXPECT_EQ(r.exit, 0) << r.err;
  EXPECT_TRUE(has_line(r.out, "  note: " + (dir / "c.anim") + ":6:9: ",
                       "box.translateX: 2 'clamped' tangents read as the rule 'spline'"))
      << r.out;
  EXPECT_TRUE(has_line(r.out, "  note: " + (dir / "c.anim") + ":7:10: ",
                       "'plateau' tangents read as the rule 'auto-ease'"))
      << r.out;
}

TEST(CliMayaAnim, ExportToStandardOutputNeedsTheFormatNamed) {
  const CliRun r =
      run_cli({"export", kSamples + "bouncing_ball.json", "-o", "-", "--format", "anim"});
  EXPECT_EQ(r.exit, 0) << r.err;
  EXPECT_EQ(r.out.rfind("animVersion 1.1;\n", 0), 0u);
}

}  // namespace
}  // namespace animcurve::cli_test
