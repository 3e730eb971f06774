// `animcurve bake SCENE -o FILE` and `animcurve eval --runtime FILE`: the baked file samples to
// exactly what `eval --runtime SCENE` prints (the same text, so the same floats), its columns named
// and its frames timed from the blob; a baked file anywhere a scene is expected is refused saying
// it holds only runtime data, as is a damaged one; -o follows the rules of every command.
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "cli_run.hpp"

namespace animcurve::cli_test {
namespace {

const std::string kWalk = kSamples + "walk_cycle.json";

TEST(CliBake, BakedFileEvaluatesAsTheScenesRuntime) {
  TempDir dir;
  for (const std::string scene : {"walk_cycle.json", "tracks.json", "robot_arm.glb"}) {
    SCOPED_TRACE(scene);
    const std::string acb = dir / (scene + ".acb");
    const CliRun bake = run_cli({"bake", kSamples + scene, "-o", acb});
    ASSERT_EQ(bake.exit, 0) << bake.err;
    EXPECT_TRUE(bake.out.empty());
    // Frames from the scene's duration and fps, and given times, in CSV.
    for (const std::vector<std::string>& extra :
         {std::vector<std::string>{}, std::vector<std::string>{"--times", "-3,0,0.37,1,2.5,1e6"},
          std::vector<std::string>{"--fps", "7", "--start", "-1", "--end", "3"}}) {
      std::vector<std::string> from_scene = {"eval", kSamples + scene, "--runtime"};
      std::vector<std::string> from_blob = {"eval", acb, "--runtime"};
      from_scene.insert(from_scene.end(), extra.begin(), extra.end());
      from_blob.insert(from_blob.end(), extra.begin(), extra.end());
      const CliRun a = run_cli(from_scene), b = run_cli(from_blob);
      ASSERT_EQ(a.exit, 0) << a.err;
      ASSERT_EQ(b.exit, 0) << b.err;
      EXPECT_EQ(a.out, b.out);
    }
  }
}

TEST(CliBake, ChannelsAndJsonComeFromTheBlob) {
  TempDir dir;
  const std::string acb = dir / "walk.acb";
  ASSERT_EQ(run_cli({"bake", kWalk, "-o", acb}).exit, 0);
  const std::vector<std::string> pick = {"--channels", "hips.rotate_z,hips.translate_y", "--times",
                                         "0,0.5"};
  std::vector<std::string> a = {"eval", kWalk, "--runtime"}, b = {"eval", acb, "--runtime"};
  a.insert(a.end(), pick.begin(), pick.end());
  b.insert(b.end(), pick.begin(), pick.end());
  const CliRun ra = run_cli(a), rb = run_cli(b);
  ASSERT_EQ(rb.exit, 0) << rb.err;
  EXPECT_EQ(ra.out, rb.out);
  const auto rows = parse_csv(rb.out);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"time", "hips.rotate_z", "hips.translate_y"}));
  a.insert(a.end(), {"--format", "json"});
  b.insert(b.end(), {"--format", "json"});
  const CliRun ja = run_cli(a), jb = run_cli(b);
  ASSERT_EQ(jb.exit, 0) << jb.err;
  EXPECT_EQ(nlohmann::json::parse(ja.out), nlohmann::json::parse(jb.out));
  const CliRun unknown = run_cli({"eval", acb, "--runtime", "--channels", "hips.rotate_q"});
  EXPECT_EQ(unknown.exit, 2);
  EXPECT_NE(unknown.err.find("no channel 'hips.rotate_q'"), std::string::npos) << unknown.err;
}

TEST(CliBake, BakedFileIsRefusedWhereAScenesIsNeeded) {
  TempDir dir;
  const std::string acb = dir / "walk.acb";
  ASSERT_EQ(run_cli({"bake", kWalk, "-o", acb}).exit, 0);
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"eval", acb}, std::vector<std::string>{"check", acb},
        std::vector<std::string>{"plot", acb, "-o", dir / "p.svg"},
        std::vector<std::string>{"bake", acb, "-o", dir / "again.acb"}}) {
    const CliRun r = run_cli(args);
    EXPECT_EQ(r.exit, 2) << args[0];
    EXPECT_NE(r.err.find("holds only runtime data"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("eval --runtime"), std::string::npos) << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists(dir / "p.svg"));
  EXPECT_FALSE(std::filesystem::exists(dir / "again.acb"));
}

TEST(CliBake, DamagedBlobIsRefusedWithItsReason) {
  TempDir dir;
  const std::string acb = dir / "walk.acb";
  ASSERT_EQ(run_cli({"bake", kWalk, "-o", acb}).exit, 0);
  std::string bytes = read_text(acb);
  bytes[bytes.size() / 2] = static_cast<char>(bytes[bytes.size() / 2] ^ 0x10);
  write_text(dir / "bad.acb", bytes);
  const CliRun r = run_cli({"eval", dir / "bad.acb", "--runtime"});
  EXPECT_EQ(r.exit, 2);
  EXPECT_NE(r.err.find("checksum mismatch"), std::string::npos) << r.err;
  write_text(dir / "short.acb", bytes.substr(0, 40));
  const CliRun s = run_cli({"eval", dir / "short.acb", "--runtime"});
  EXPECT_EQ(s.exit, 2);
  EXPECT_NE(s.err.find("truncated"), std::string::npos) << s.err;
}

TEST(CliBake, OutputRulesAndOptions) {
  TempDir dir;
  // -o is required; a directory is refused before any work.
  EXPECT_EQ(run_cli({"bake", kWalk}).exit, 2);
  const CliRun into_dir = run_cli({"bake", kWalk, "-o", dir.path().string()});
  EXPECT_EQ(into_dir.exit, 2);
  EXPECT_TRUE(dir.entries().empty());
  // A tolerance out of range is named; a finer one bakes a larger file.
  const CliRun bad = run_cli({"bake", kWalk, "-o", dir / "x.acb", "--tolerance", "0.5"});
  EXPECT_EQ(bad.exit, 2);
  EXPECT_NE(bad.err.find("--tolerance"), std::string::npos) << bad.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "x.acb"));
  ASSERT_EQ(run_cli({"bake", kWalk, "-o", dir / "fine.acb", "--tolerance", "1e-7"}).exit, 0);
  ASSERT_EQ(run_cli({"bake", kWalk, "-o", dir / "coarse.acb", "--tolerance", "1e-2"}).exit, 0);
  EXPECT_GT(std::filesystem::file_size(dir / "fine.acb"),
            std::filesystem::file_size(dir / "coarse.acb"));
  // An invalid scene writes nothing.
  write_text(dir / "bad.json", "{\"animcurve\": 1, \"channels\": [}");
  EXPECT_EQ(run_cli({"bake", dir / "bad.json", "-o", dir / "y.acb"}).exit, 2);
  EXPECT_FALSE(std::filesystem::exists(dir / "y.acb"));
  const CliRun help = run_cli({"bake", "--help"});
  EXPECT_EQ(help.exit, 0);
  EXPECT_NE(help.out.find("--tolerance"), std::string::npos);
}

}  // namespace
}  // namespace animcurve::cli_test
