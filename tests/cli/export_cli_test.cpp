// `animcurve export` and `animcurve import` as a user runs them: the report (key counts, the
// largest relative deviation within the tolerance), the warning for channels that map to no
// node property and --strict's refusal, the output file rules (-o never clobbers a read-only
// file without --force, a refusal leaves the file as it was), and a round trip through import.
#include <sys/stat.h>

#include <regex>

#include "cli_run.hpp"

namespace animcurve::cli_test {
namespace {

// "largest relative deviation X (tolerance T)" from the report.
double largest_deviation(const std::string& report) {
  static const std::regex line(R"(largest relative deviation ([0-9.eE+-]+) \(tolerance)");
  std::smatch m;
  if (!std::regex_search(report, m, line)) {
    ADD_FAILURE() << "no deviation line in:\n" << report;
    return 1.0;
  }
  return std::stod(m[1].str());
}

TEST(CliExport, TheWalkCycleExportsWithinTheToleranceAndSaysSo) {
  TempDir dir;
  for (const char* name : {"walk.glb", "walk.gltf"}) {
    const CliRun r = run_cli({"export", kSamples + "walk_cycle.json", "-o", dir / name});
    ASSERT_EQ(r.exit, 0) << r.err;
    EXPECT_LE(largest_deviation(r.out), 1e-5) << r.out;
    EXPECT_NE(r.out.find("12 nodes"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("hips.rotation (from hips.rotate_z, hips.rotate_y): CUBICSPLINE baked"),
              std::string::npos)
        << r.out;
    // The foot contacts map to no node property: skipped with a warning that names them.
    EXPECT_NE(r.err.find("warning"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("foot_l.contact, foot_r.contact"), std::string::npos) << r.err;
  }
  const std::string glb = read_text(dir / "walk.glb");
  ASSERT_GE(glb.size(), 20u);
  EXPECT_EQ(glb.substr(0, 4), "glTF");
  const nlohmann::json doc = nlohmann::json::parse(read_text(dir / "walk.gltf"));
  EXPECT_EQ(doc["asset"]["generator"].get<std::string>().rfind("animcurve ", 0), 0u);
  EXPECT_EQ(
      doc["buffers"][0]["uri"].get<std::string>().rfind("data:application/octet-stream;base64,", 0),
      0u);
  EXPECT_EQ(doc["animations"][0]["name"], "walk cycle");
}

TEST(CliExport, AToleranceTightensTheBake) {
  TempDir dir;
  const CliRun coarse =
      run_cli({"export", kSamples + "walk_cycle.json", "-o", dir / "a.glb", "--tolerance", "1e-3"});
  const CliRun fine =
      run_cli({"export", kSamples + "walk_cycle.json", "-o", dir / "b.glb", "--tolerance", "1e-6"});
  ASSERT_EQ(coarse.exit, 0) << coarse.err;
  ASSERT_EQ(fine.exit, 0) << fine.err;
  EXPECT_LE(largest_deviation(coarse.out), 1e-3);
  EXPECT_LE(largest_deviation(fine.out), 1e-6);
  EXPECT_GT(std::filesystem::file_size(dir / "b.glb"), std::filesystem::file_size(dir / "a.glb"));
  const CliRun bad =
      run_cli({"export", kSamples + "walk_cycle.json", "-o", dir / "c.glb", "--tolerance", "0"});
  EXPECT_EQ(bad.exit, 2);
  EXPECT_NE(bad.err.find("--tolerance"), std::string::npos) << bad.err;
  const CliRun order = run_cli(
      {"export", kSamples + "walk_cycle.json", "-o", dir / "c.glb", "--rotation-order", "xxz"});
  EXPECT_EQ(order.exit, 2);
  EXPECT_FALSE(std::filesystem::exists(dir / "c.glb"));
}

TEST(CliExport, StrictRefusesAChannelWithoutANodeProperty) {
  TempDir dir;
  const CliRun r =
      run_cli({"export", kSamples + "walk_cycle.json", "-o", dir / "w.glb", "--strict"});
  EXPECT_EQ(r.exit, 2);
  EXPECT_NE(r.err.find("--strict"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("foot_l.contact"), std::string::npos) << r.err;
  EXPECT_TRUE(dir.entries().empty());  // nothing written, no temporary file left
}

TEST(CliExport, AnExistingFileIsKeptByARefusalAndReadOnlyNeedsForce) {
  TempDir dir;
  const std::string out = dir / "keep.gltf";
  write_text(out, "keep me");
  // A refusal (--strict) leaves the file as it was.
  EXPECT_EQ(run_cli({"export", kSamples + "walk_cycle.json", "-o", out, "--strict"}).exit, 2);
  EXPECT_EQ(read_text(out), "keep me");
  // A read-only file is not replaced without --force, before any work.
  ASSERT_EQ(::chmod(out.c_str(), 0444), 0);
  const CliRun refused = run_cli({"export", kSamples + "walk_cycle.json", "-o", out});
  EXPECT_EQ(refused.exit, 2);
  EXPECT_NE(refused.err.find("read-only"), std::string::npos) << refused.err;
  EXPECT_EQ(read_text(out), "keep me");
  const CliRun forced = run_cli({"export", kSamples + "walk_cycle.json", "-o", out, "--force"});
  EXPECT_EQ(forced.exit, 0) << forced.err;
  EXPECT_EQ(nlohmann::json::parse(read_text(out))["asset"]["version"], "2.0");
  std::vector<std::string> names = dir.entries();
  EXPECT_EQ(names, std::vector<std::string>{"keep.gltf"});
}

TEST(CliExport, StandardOutputGetsTheJsonAndTheReportGoesToStderr) {
  const CliRun r = run_cli({"export", kSamples + "tracks.json", "-o", "-"});
  ASSERT_EQ(r.exit, 0) << r.err;
  const nlohmann::json doc = nlohmann::json::parse(r.out);
  EXPECT_EQ(doc["nodes"][0]["name"], "hips");
  EXPECT_NE(r.err.find("largest relative deviation"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("light.intensity"), std::string::npos) << r.err;
}

TEST(CliImport, AnExportedSceneImportsAsTracks) {
  TempDir dir;
  ASSERT_EQ(run_cli({"export", kSamples + "tracks.json", "-o", dir / "t.glb"}).exit, 0);
  const CliRun r = run_cli({"import", dir / "t.glb", "-o", dir / "t.json"});
  ASSERT_EQ(r.exit, 0) << r.err;
  const SceneLoad load = load_scene_file(dir / "t.json");
  ASSERT_TRUE(load.ok());
  EXPECT_EQ(load.scene->version, 2);
  std::vector<std::string> tracks;
  for (const Track& t : load.scene->tracks)
    tracks.push_back(t.name + ":" + std::string(to_string(t.type)));
  EXPECT_EQ(tracks, (std::vector<std::string>{"hips.translation:vec3", "hips.rotation:quat"}));
  // The linear translation came through exactly: the same values at its keys.
  const CliRun a = run_cli(
      {"eval", kSamples + "tracks.json", "--times", "0,0.5,1.5,2", "--channels", "hips.translate"});
  const CliRun b =
      run_cli({"eval", dir / "t.json", "--times", "0,0.5,1.5,2", "--channels", "hips.translation"});
  ASSERT_EQ(a.exit, 0) << a.err;
  ASSERT_EQ(b.exit, 0) << b.err;
  const auto rows_a = parse_csv(a.out), rows_b = parse_csv(b.out);
  ASSERT_EQ(rows_a.size(), rows_b.size());
  for (std::size_t i = 1; i < rows_a.size(); ++i) {
    for (std::size_t c = 1; c < rows_a[i].size(); ++c) {
      const double x = to_number(rows_a[i][c]);
      EXPECT_EQ(to_number(rows_b[i][c]), static_cast<double>(static_cast<float>(x)));
    }
  }
  // Standard output by default; a missing animation is named.
  const CliRun out = run_cli({"import", dir / "t.glb"});
  EXPECT_EQ(out.exit, 0) << out.err;
  EXPECT_EQ(out.out.rfind("{", 0), 0u);
  const CliRun missing = run_cli({"import", dir / "t.glb", "--animation", "nope"});
  EXPECT_EQ(missing.exit, 2);
  EXPECT_NE(missing.err.find("nope"), std::string::npos) << missing.err;
}

}  // namespace
}  // namespace animcurve::cli_test
