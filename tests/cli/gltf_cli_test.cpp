// glTF files as scenes of every command: recognised by their content, --animation choosing an
// animation by its exact name or else its index, and an animation that does not exist refused
// with exit 2 and the file's /animations pointer.
#include "cli_run.hpp"

namespace animcurve::cli_test {
namespace {

const std::string kGltfData = kSource + "/tests/data/gltf/";

// The CSV header: the first line of the output.
std::string header(const std::string& out) { return out.substr(0, out.find('\n')); }

TEST(CliGltf, AnimationByNameOrIndexAndTheFirstByDefault) {
  const std::string file = kGltfData + "names_weights.gltf";  // animations "other", "all"
  const CliRun first = run_cli({"eval", file, "--times", "0"});
  ASSERT_EQ(first.exit, 0) << first.err;
  EXPECT_EQ(header(first.out), "time,arm.translation.x,arm.translation.y,arm.translation.z");
  const CliRun by_index = run_cli({"eval", file, "--times", "0", "--animation", "0"});
  EXPECT_EQ(by_index.out, first.out);
  const CliRun by_name = run_cli({"eval", file, "--times", "0", "--animation", "all"});
  ASSERT_EQ(by_name.exit, 0) << by_name.err;
  EXPECT_NE(header(by_name.out).find("face.weights.1"), std::string::npos) << by_name.out;
  EXPECT_EQ(run_cli({"eval", file, "--times", "0", "--animation", "1"}).out, by_name.out);
}

TEST(CliGltf, EveryCommandTakesTheAnimationOption) {
  TempDir dir;
  const std::string file = kGltfData + "names_weights.gltf";
  const CliRun check = run_cli({"check", file, "--animation", "all", "--format", "json"});
  EXPECT_EQ(check.exit, 0) << check.err;
  EXPECT_NE(check.out.find("face.weights.0"), std::string::npos) << check.out;
  EXPECT_EQ(run_cli({"plot", file, "--animation", "all", "-o", dir / "p.svg"}).exit, 0);
  EXPECT_EQ(run_cli({"view", file, "--animation", "all", "-o", dir / "v.html"}).exit, 0);
  EXPECT_NE(read_text(dir / "p.svg").find("arm#2.translation.x"), std::string::npos);
}

TEST(CliGltf, AnAnimationThatDoesNotExistIsRefusedWithItsPointer) {
  TempDir dir;
  for (const std::string command : {"eval", "check", "plot"}) {
    SCOPED_TRACE(command);
    std::vector<std::string> args = {command, kSamples + "robot_arm.glb", "--animation", "7"};
    if (command == "plot") args.insert(args.end(), {"-o", dir / "p.svg"});
    const CliRun r = run_cli(args);
    EXPECT_EQ(r.exit, 2);
    EXPECT_NE(r.err.find("robot_arm.glb: /animations: "), std::string::npos) << r.err;
    EXPECT_EQ(r.out, "");
  }
  EXPECT_TRUE(dir.entries().empty());
}

TEST(CliGltf, ABinaryGltfIsRecognisedByItsContentWhateverItsName) {
  const CliRun json_named = run_cli({"eval", kGltfData + "robot_arm_glb.json", "--times", "0.5"});
  const CliRun glb = run_cli({"eval", kSamples + "robot_arm.glb", "--times", "0.5"});
  ASSERT_EQ(glb.exit, 0) << glb.err;
  EXPECT_EQ(json_named.out, glb.out);
}

}  // namespace
}  // namespace animcurve::cli_test
