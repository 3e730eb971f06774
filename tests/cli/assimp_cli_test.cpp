// Files read through assimp as scenes of every command: check's notes (the tick rate, the held
// DEFAULT states, FBX's resampling) and assimp's warnings, eval over every frame of a BVH file,
// --animation among a file's animations, import to a scene file, and exit 2 with the file's
// name for a file that cannot be read or has no animation.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <animcurve/engine/number.hpp>

#include "cli_run.hpp"

namespace animcurve::cli_test {
namespace {

const std::string kModels = "/usr/share/assimp/models/";
const std::string kBvh = kModels + "BVH/01_01.bvh";

std::size_t lines(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

// The frame count the BVH text gives ("Frames: N").
std::size_t bvh_frames(const std::string& path) {
  std::ifstream in(path);
  std::string word;
  while (in >> word && word != "Frames:") {
  }
  std::size_t n = 0;
  in >> n;
  return n;
}

TEST(CliAssimp, CheckNotesHowTheFileWasRead) {
  const CliRun bvh = run_cli({"check", kBvh, "--loop"});
  // Motion capture does not loop: the seam pops (exit 1), the report is complete.
  EXPECT_EQ(bvh.exit, 1) << bvh.err;
  EXPECT_EQ(bvh.out.rfind("\"Motion\": 310 channels, duration 22.9249 s", 0), 0u) << bvh.out;
  EXPECT_NE(bvh.out.find("  note: ticks per second: 120.00047"), std::string::npos) << bvh.out;
  EXPECT_NE(bvh.out.find("pre/post state DEFAULT"), std::string::npos);
  EXPECT_EQ(bvh.out.find("FBX"), std::string::npos);
  EXPECT_NE(bvh.out.find("\nnot ok: "), std::string::npos);
  EXPECT_EQ(bvh.err, "");

  const CliRun fbx = run_cli({"check", kModels + "FBX/huesitos.fbx"});
  EXPECT_EQ(fbx.exit, 0) << fbx.err;
  EXPECT_NE(fbx.out.find("note: FBX through assimp: each node's translation, rotation and scale "
                         "curves are resampled linearly at the union of their key times"),
            std::string::npos)
      << fbx.out;

  // 3DS gives no tick rate: the rule is said.
  const CliRun tds = run_cli({"check", kModels + "3DS/RotatingCube.3DS", "--format", "json"});
  EXPECT_EQ(tds.exit, 0) << tds.err;
  const nlohmann::json report = nlohmann::json::parse(tds.out);
  ASSERT_TRUE(report.contains("notes")) << tds.out;
  EXPECT_NE(report["notes"][0].get<std::string>().find(
                "gives 0 ticks per second: its ticks are read at 25 per second"),
            std::string::npos)
      << tds.out;
  EXPECT_EQ(report["fps"], 25);
}

TEST(CliAssimp, WarningsAreListedByCheckAndCountedElsewhere) {
  // 3DS: assimp skips a camera's field-of-view track (an error it recovers from) and TCB data.
  const std::string camera = kModels + "3DS/CameraRollAnim.3ds";
  const CliRun check = run_cli({"check", camera});
  EXPECT_EQ(check.exit, 0);
  EXPECT_NE(check.out.find("  assimp error, recovered from: 3DS: Skipping FOV animation track"),
            std::string::npos)
      << check.out;
  EXPECT_NE(check.out.find("  assimp warning: 3DS: Skipping TCB animation info"),
            std::string::npos);
  const CliRun eval = run_cli({"eval", camera, "--times", "0"});
  EXPECT_EQ(eval.exit, 0);
  EXPECT_NE(eval.err.find("animcurve: warning: " + camera +
                          ": assimp error, recovered from: 3DS: Skipping FOV"),
            std::string::npos)
      << eval.err;
  // Collada: a warning per box without a material, more than LoadLimits::max_errors.
  const std::string boxes = kModels + "Collada/anims_with_full_rotations_between_keys.DAE";
  const CliRun many = run_cli({"eval", boxes, "--times", "0"});
  EXPECT_EQ(many.exit, 0);
  EXPECT_EQ(many.err, "animcurve: warning: " + boxes +
                          ": assimp gave more than 50 warnings while reading it; 'animcurve "
                          "check " +
                          boxes + "' lists them\n");
  const CliRun listed = run_cli({"check", boxes, "--format", "json"});
  const nlohmann::json report = nlohmann::json::parse(listed.out);
  ASSERT_EQ(report["read_warnings"].size(), 51u);
  EXPECT_EQ(report["read_warnings"][50],
            "and 14 more messages from assimp (LoadLimits::max_errors)");
}

TEST(CliAssimp, EvalGivesEveryFrameOfABvhFile) {
  const CliRun csv = run_cli({"eval", kBvh, "--format", "csv"});
  ASSERT_EQ(csv.exit, 0) << csv.err;
  EXPECT_EQ(lines(csv.out), bvh_frames(kBvh) + 1);  // the header and one row a frame
  EXPECT_EQ(csv.out.rfind("time,Hips.translation.x,Hips.translation.y,Hips.translation.z,"
                          "Hips.rotation.x,Hips.rotation.y,Hips.rotation.z,Hips.rotation.w,"
                          "Hips.scale.x,",
                          0),
            0u);
  // The first frame's root position, as the file writes it (read as floats by assimp).
  const std::string first = csv.out.substr(csv.out.find('\n') + 1);
  EXPECT_EQ(first.rfind("0," + format_number(static_cast<double>(9.3722f)) + "," +
                            format_number(static_cast<double>(17.8693f)) + "," +
                            format_number(static_cast<double>(-17.3198f)) + ",",
                        0),
            0u)
      << first.substr(0, 200);
  // Tracks by name, in JSON as arrays.
  const CliRun json =
      run_cli({"eval", kBvh, "--channels", "Hips.rotation", "--times", "1", "--format", "json"});
  ASSERT_EQ(json.exit, 0) << json.err;
  EXPECT_NE(json.out.find("Hips.rotation"), std::string::npos);
}

TEST(CliAssimp, TheAnimationOptionChoosesAmongAFilesAnimations) {
  const std::string x = kModels + "X/Testwuson.X";  // Wuson_Run, Wuson_Walk, Wuson_Bind
  const CliRun check = run_cli({"check", x});
  EXPECT_EQ(check.exit, 0);
  EXPECT_NE(check.out.find("animation 1 of 3:\n\"Wuson_Walk\""), std::string::npos) << check.out;
  const CliRun walk = run_cli({"eval", x, "--animation", "Wuson_Walk", "--times", "0"});
  const CliRun one = run_cli({"eval", x, "--animation", "1", "--times", "0"});
  EXPECT_EQ(walk.exit, 0);
  EXPECT_EQ(walk.out, one.out);
  const CliRun none = run_cli({"eval", x, "--animation", "Wuson_Jump"});
  EXPECT_EQ(none.exit, 2);
  EXPECT_NE(none.err.find(x + ": /mAnimations: the file has no animation 'Wuson_Jump'; it has "
                              "'Wuson_Run' (0), 'Wuson_Walk' (1), 'Wuson_Bind' (2)"),
            std::string::npos)
      << none.err;
}

TEST(CliAssimp, ImportWritesTheScene) {
  TempDir dir;
  const CliRun import = run_cli({"import", kBvh, "-o", dir / "motion.json"});
  ASSERT_EQ(import.exit, 0) << import.err;
  const CliRun a = run_cli({"eval", kBvh, "--times", "0,0.5,1.37,20"});
  const CliRun b = run_cli({"eval", dir / "motion.json", "--times", "0,0.5,1.37,20"});
  EXPECT_EQ(b.exit, 0) << b.err;
  EXPECT_EQ(a.out, b.out);
}

TEST(CliAssimp, AFileThatCannotBeReadOrHasNoAnimationExitsTwo) {
  const std::string spider = kModels + "FBX/spider.fbx";
  for (const char* command : {"eval", "check", "export", "import"}) {
    TempDir dir;
    std::vector<std::string> args = {command, spider};
    if (std::string(command) == "export" || std::string(command) == "import") {
      args.push_back("-o");
      args.push_back(dir / (std::string(command) == "export" ? "out.glb" : "out.json"));
    }
    const CliRun run = run_cli(args);
    EXPECT_EQ(run.exit, 2) << command;
    EXPECT_NE(run.err.find(spider + ": the file has no animation"), std::string::npos)
        << command << ": " << run.err;
    EXPECT_EQ(run.out, "") << command;
    EXPECT_TRUE(std::filesystem::is_empty(dir.path())) << command << " wrote a file";
  }
  const std::string clips = kModels + "Collada/library_animation_clips.dae";
  const CliRun clip = run_cli({"check", clips});
  EXPECT_EQ(clip.exit, 2);
  EXPECT_NE(clip.err.find(clips + ": assimp cannot read the file: Cannot parse string"),
            std::string::npos)
      << clip.err;
  const CliRun missing = run_cli({"eval", "/nonexistent/motion.bvh"});
  EXPECT_EQ(missing.exit, 2);
  EXPECT_NE(missing.err.find("/nonexistent/motion.bvh: cannot open the file"), std::string::npos)
      << missing.err;
}

}  // namespace
}  // namespace animcurve::cli_test
