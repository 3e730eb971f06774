// The format a subcommand writes follows -o's extension where the subcommand writes that format;
// an extension it cannot write is refused before any work (exit 2, nothing written) with the
// formats it can, unless --format names one.
#include <string>
#include <vector>

#include "cli_run.hpp"

namespace animcurve::cli_test {
namespace {

const std::string kWalk = kSamples + "walk_cycle.json";
const std::string kPendulum = kSamples + "pendulum.json";

void expect_refused(const std::vector<std::string>& args, const std::string& file,
                    const std::string& message) {
  const CliRun r = run_cli(args);
  EXPECT_EQ(r.exit, 2) << ::testing::PrintToString(args);
  EXPECT_EQ(r.err, "animcurve: error: -o " + file + ": " + message + "\n");
  EXPECT_EQ(r.out, "");
  EXPECT_FALSE(std::filesystem::exists(file)) << file;
}

TEST(CliOutputFormat, AnExtensionTheSubcommandCannotWriteIsRefusedWithWhatItCan) {
  TempDir dir;
  expect_refused({"export", kWalk, "-o", dir / "walk.fbx"}, dir / "walk.fbx",
                 "export writes glTF JSON (.gltf), binary glTF (.glb) or Maya animation curves "
                 "(.anim), not '.fbx'; name the file so, or choose the format with --format "
                 "gltf|glb|anim");
  expect_refused({"view", kWalk, "-o", dir / "walk.svg"}, dir / "walk.svg",
                 "view writes HTML (.html, .htm), not '.svg'; name the file so, or choose the "
                 "format with --format html");
  expect_refused({"plot", kWalk, "-o", dir / "walk.html"}, dir / "walk.html",
                 "plot writes SVG (.svg), not '.html'; name the file so, or choose the format "
                 "with --format svg");
  expect_refused({"eval", kWalk, "-o", dir / "walk.txt"}, dir / "walk.txt",
                 "eval writes CSV (.csv) or JSON (.json), not '.txt'; name the file so, or choose "
                 "the format with --format csv|json");
  expect_refused({"import", kSamples + "robot_arm.glb", "-o", dir / "arm.gltf"}, dir / "arm.gltf",
                 "import writes an animcurve scene (.json), not '.gltf'; name the file so, or "
                 "choose the format with --format json");
}

TEST(CliOutputFormat, TheExtensionChoosesTheFormatInAnyCase) {
  TempDir dir;
  const CliRun json = run_cli({"eval", kPendulum, "--end", "0.1", "-o", dir / "v.JSON"});
  ASSERT_EQ(json.exit, 0) << json.err;
  const CliRun want = run_cli({"eval", kPendulum, "--end", "0.1", "--format", "json"});
  EXPECT_EQ(read_text(dir / "v.JSON"), want.out);
  const CliRun glb = run_cli({"export", kSamples + "tracks.json", "-o", dir / "t.GLB"});
  ASSERT_EQ(glb.exit, 0) << glb.err;
  EXPECT_EQ(read_text(dir / "t.GLB").substr(0, 4), "glTF");  // the binary container's magic
  const CliRun gltf = run_cli({"export", kSamples + "tracks.json", "-o", dir / "t.gltf"});
  ASSERT_EQ(gltf.exit, 0) << gltf.err;
  EXPECT_EQ(read_text(dir / "t.gltf").substr(0, 1), "{");
}

TEST(CliOutputFormat, FormatWritesThatFormatWhateverTheName) {
  TempDir dir;
  const CliRun csv =
      run_cli({"eval", kPendulum, "--end", "0.1", "--format", "csv", "-o", dir / "v.txt"});
  ASSERT_EQ(csv.exit, 0) << csv.err;
  EXPECT_EQ(read_text(dir / "v.txt"), run_cli({"eval", kPendulum, "--end", "0.1"}).out);
  // --format beats the extension it contradicts.
  const CliRun csv_json =
      run_cli({"eval", kPendulum, "--end", "0.1", "--format", "csv", "-o", dir / "v.json"});
  ASSERT_EQ(csv_json.exit, 0) << csv_json.err;
  EXPECT_EQ(read_text(dir / "v.json").substr(0, 5), "time,");
  const CliRun glb =
      run_cli({"export", kSamples + "tracks.json", "--format", "glb", "-o", dir / "t.bin"});
  ASSERT_EQ(glb.exit, 0) << glb.err;
  EXPECT_EQ(read_text(dir / "t.bin").substr(0, 4), "glTF");
  const CliRun svg = run_cli({"plot", kPendulum, "--format", "svg", "-o", dir / "p.image"});
  ASSERT_EQ(svg.exit, 0) << svg.err;
  EXPECT_NE(read_text(dir / "p.image").find("<svg"), std::string::npos);
  const CliRun html = run_cli({"view", kPendulum, "--format", "html", "-o", dir / "p.page"});
  ASSERT_EQ(html.exit, 0) << html.err;
  EXPECT_NE(read_text(dir / "p.page").find("<html"), std::string::npos);
}

TEST(CliOutputFormat, StandardOutputAndNamesWithoutAnExtensionTakeTheFirstFormat) {
  TempDir dir;
  const CliRun eval = run_cli({"eval", kPendulum, "--end", "0.1", "-o", dir / "values"});
  ASSERT_EQ(eval.exit, 0) << eval.err;
  EXPECT_EQ(read_text(dir / "values").substr(0, 5), "time,");
  const CliRun out = run_cli({"export", kSamples + "tracks.json", "-o", "-"});
  ASSERT_EQ(out.exit, 0) << out.err;
  EXPECT_EQ(out.out.substr(0, 1), "{");  // glTF JSON
}

}  // namespace
}  // namespace animcurve::cli_test
