// glTF files as scenes of every command: recognised by their content, --animation choosing an
// animation by its exact name or else its index, and an animation that does not exist refused
// with exit 2 and the file's /animations pointer.
#include <algorithm>
#include <cmath>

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

// A scene file has no animations to choose from: --animation on one is refused, not ignored.
TEST(CliGltf, AnAnimationAskedOfASceneFileIsRefused) {
  TempDir dir;
  for (const std::string command : {"eval", "check", "plot", "export", "import"}) {
    SCOPED_TRACE(command);
    std::vector<std::string> args = {command, kSamples + "walk_cycle.json", "--animation", "0"};
    if (command == "plot") args.insert(args.end(), {"-o", dir / "p.svg"});
    if (command == "export") args.insert(args.end(), {"-o", dir / "w.glb"});
    if (command == "import") args.insert(args.end(), {"-o", dir / "w.json"});
    const CliRun r = run_cli(args);
    EXPECT_EQ(r.exit, 2);
    EXPECT_NE(r.err.find("walk_cycle.json: is an animcurve scene, not a glTF file: it has no "
                         "animation '0' to choose"),
              std::string::npos)
        << r.err;
    EXPECT_EQ(r.out, "");
  }
  EXPECT_TRUE(dir.entries().empty());
}

TEST(CliGltf, ImportRefusesASceneFileAndWritesNothing) {
  TempDir dir;
  const std::string out = dir / "w.json";
  const CliRun r = run_cli({"import", kSamples + "walk_cycle.json", "-o", out});
  EXPECT_EQ(r.exit, 2);
  EXPECT_NE(r.err.find("walk_cycle.json: is an animcurve scene, not a glTF file: import reads "
                       ".gltf, .glb and .anim files"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.out, "");
  EXPECT_TRUE(dir.entries().empty());
  // Standard input too: a scene piped in is refused the same way.
  const CliRun piped = run_cli_input({"import", "-"}, read_text(kSamples + "walk_cycle.json"));
  EXPECT_EQ(piped.exit, 2);
  EXPECT_NE(piped.err.find("<stdin>: is an animcurve scene, not a glTF file"), std::string::npos)
      << piped.err;
  EXPECT_EQ(piped.out, "");
}

TEST(CliGltf, ABinaryGltfIsRecognisedByItsContentWhateverItsName) {
  const CliRun json_named = run_cli({"eval", kGltfData + "robot_arm_glb.json", "--times", "0.5"});
  const CliRun glb = run_cli({"eval", kSamples + "robot_arm.glb", "--times", "0.5"});
  ASSERT_EQ(glb.exit, 0) << glb.err;
  EXPECT_EQ(json_named.out, glb.out);
}

TEST(CliGltf, CheckReportsEveryAnimationUnlessOneIsChosen) {
  const std::string file = kGltfData + "names_weights.gltf";  // animations "other", "all"
  const CliRun text = run_cli({"check", file});
  ASSERT_EQ(text.exit, 0) << text.err;
  const std::size_t first = text.out.find("animation 0 of 2:\n\"other\": 3 channels");
  const std::size_t second = text.out.find("animation 1 of 2:\n\"all\": 11 channels");
  EXPECT_NE(first, std::string::npos) << text.out;
  EXPECT_NE(second, std::string::npos) << text.out;
  EXPECT_LT(first, second);
  const nlohmann::json json =
      nlohmann::json::parse(run_cli({"check", file, "--format", "json"}).out);
  EXPECT_EQ(json["ok"], true);
  ASSERT_EQ(json["animations"].size(), 2u);
  EXPECT_EQ(json["animations"][0]["name"], "other");
  EXPECT_EQ(json["animations"][1]["name"], "all");
  EXPECT_EQ(json["animations"][1]["channels"].size(), 11u);
  // One chosen: its report alone, as for a scene file.
  const nlohmann::json one =
      nlohmann::json::parse(run_cli({"check", file, "--format", "json", "--animation", "all"}).out);
  EXPECT_EQ(one["name"], "all");
  EXPECT_FALSE(one.contains("animations"));
  // Standard input is read once: the first animation, with a warning that says so.
  const std::string bytes = read_text(file);
  const CliRun piped = run_cli_input({"check", "-"}, bytes);
  EXPECT_EQ(piped.exit, 0);
  EXPECT_EQ(piped.out.rfind("\"other\": 3 channels", 0), 0u) << piped.out;
  EXPECT_NE(piped.err.find("warning: standard input holds 2 animations"), std::string::npos);
}

// import, then export of the scene it wrote, gives the glTF file's keys back exactly: times,
// values (normalised shorts and sparse accessors read as floats stay those floats),
// interpolations and CUBICSPLINE tangents, except that a LINEAR rotation key is written as its
// unit quaternion (glTF's rule): the wrist's normalised shorts, 3.7e-6 off unit length, come
// back normalised.
TEST(CliGltf, ImportThenExportGivesTheKeysBackExactly) {
  TempDir dir;
  const std::string original = kSamples + "robot_arm.gltf";
  ASSERT_EQ(run_cli({"import", original, "-o", dir / "arm.json"}).exit, 0);
  const CliRun exported = run_cli({"export", dir / "arm.json", "-o", dir / "arm.glb"});
  ASSERT_EQ(exported.exit, 0) << exported.err;
  const SceneLoad a = load_scene_file(original);
  const SceneLoad b = load_scene_file(dir / "arm.glb");
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_EQ(a.scene->channels.size(), b.scene->channels.size());
  for (const Track& track : a.scene->tracks) {
    const std::size_t n = component_count(track.type);
    for (std::size_t c = 0; c < n; ++c) {
      const ChannelSpec& want = a.scene->channels[track.first + c];
      SCOPED_TRACE(want.name);
      const auto got = std::find_if(b.scene->channels.begin(), b.scene->channels.end(),
                                    [&](const ChannelSpec& s) { return s.name == want.name; });
      ASSERT_NE(got, b.scene->channels.end());
      ASSERT_EQ(got->keys.size(), want.keys.size());
      for (std::size_t k = 0; k < want.keys.size(); ++k) {
        const Key &x = want.keys[k], &y = got->keys[k];
        EXPECT_EQ(y.t, x.t) << k;
        EXPECT_EQ(y.interp, x.interp) << k;
        EXPECT_EQ(y.in.slope, x.in.slope) << k;
        EXPECT_EQ(y.out.slope, x.out.slope) << k;
        // Float components read back as themselves; the wrist's shorts as c / 32767 rounded
        // once to float (the exported accessor is float); a LINEAR rotation key as its unit
        // quaternion, within a float rounding.
        if (track.type == ValueType::quat && x.interp == Interp::linear) {
          double length2 = 0.0;
          for (std::size_t j = 0; j < 4; ++j) {
            const double v = a.scene->channels[track.first + j].keys[k].v;
            length2 += v * v;
          }
          const double unit = x.v / std::sqrt(length2);
          EXPECT_NEAR(y.v, unit, 6e-8 * std::abs(unit) + 1e-12) << k;
        } else {
          EXPECT_EQ(y.v, static_cast<double>(static_cast<float>(x.v))) << k;
        }
      }
    }
  }
}

}  // namespace
}  // namespace animcurve::cli_test
