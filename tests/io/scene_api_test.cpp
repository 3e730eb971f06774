// The scene API around the loader: load_channels with name lookup, units from "extras", the
// file label, the scene's timing in each spec, and json_string's output read back by an
// independent JSON parser (nlohmann).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include <animcurve/engine/number.hpp>
#include <animcurve/io/scene.hpp>

namespace animcurve {
namespace {

const std::string kWalk = std::string(ANIMCURVE_SOURCE_DIR) + "/samples/walk_cycle.json";

Scene scene_with_extras(const std::string& extras) {
  const SceneLoad load = load_scene_text(
      R"({"animcurve": 1, "duration": 1, "channels": [], "extras": )" + extras + "}", "t.json");
  EXPECT_TRUE(load.ok());
  return load.ok() ? *load.scene : Scene{};
}

TEST(SceneApi, LoadChannelsLoadsBuildsAndFindsChannelsByName) {
  const LoadedChannels walk = load_channels(kWalk);
  ASSERT_TRUE(walk.ok());
  ASSERT_TRUE(walk.scene.has_value());
  EXPECT_EQ(walk.channels.size(), walk.scene->channels.size());
  const std::vector<std::string> names = walk.names();
  ASSERT_EQ(names.size(), walk.channels.size());
  for (std::size_t i = 0; i < names.size(); ++i) {
    EXPECT_EQ(names[i], walk.scene->channels[i].name);  // file order
    EXPECT_EQ(walk.index_of(names[i]), i);
  }
  EXPECT_FALSE(walk.index_of("no.such.channel").has_value());
  EXPECT_FALSE(walk.index_of("").has_value());
}

TEST(SceneApi, LoadChannelsCollectsLocatedErrors) {
  const auto dir = std::filesystem::temp_directory_path() / "animcurve_scene_api";
  std::filesystem::create_directories(dir);
  const std::string bad = (dir / "bad.json").string();
  // Loads, but the channel's keys go backwards: a build error, with the scene kept.
  std::ofstream(bad) << R"({"animcurve": 1, "duration": 1, "channels": [
    {"name": "a", "curve": "linear", "points": [[1, 0], [0, 1]]}]})";
  const LoadedChannels built = load_channels(bad);
  EXPECT_FALSE(built.ok());
  EXPECT_TRUE(built.scene.has_value());
  EXPECT_TRUE(built.channels.empty());
  ASSERT_FALSE(built.errors.empty());
  EXPECT_EQ(built.errors[0].file, bad);
  EXPECT_EQ(built.errors[0].pointer.rfind("/channels/0", 0), 0u) << built.errors[0].pointer;

  const LoadedChannels missing = load_channels((dir / "missing.json").string());
  EXPECT_FALSE(missing.ok());
  EXPECT_FALSE(missing.scene.has_value());
  ASSERT_EQ(missing.errors.size(), 1u);
  std::filesystem::remove_all(dir);
}

TEST(SceneApi, UnknownChannelMessageNamesTheClosestAndTheChannels) {
  const LoadedChannels walk = load_channels(kWalk);
  ASSERT_TRUE(walk.ok());
  const std::string m = unknown_channel_message(walk.channels, "thigh_l.rotate_y");
  EXPECT_NE(m.find("no channel 'thigh_l.rotate_y'"), std::string::npos) << m;
  EXPECT_NE(m.find("did you mean 'thigh_l.rotate_x'?"), std::string::npos) << m;
  EXPECT_NE(m.find("(it has: " + walk.channels[0].name()), std::string::npos) << m;
  const std::string far = unknown_channel_message(walk.channels, "zzzzzzzzzz");
  EXPECT_EQ(far.find("did you mean"), std::string::npos) << far;
  EXPECT_NE(unknown_channel_message({}, "x").find("no channels"), std::string::npos);
}

TEST(SceneApi, UnitsApplyByAttributePrefixTheLongestKeyWinning) {
  const Scene s = scene_with_extras(
      R"({"units": {"rotate": "degrees", "rotate_z": "turns", "translate": "m", "scale": 3}})");
  EXPECT_EQ(channel_unit(s, "hips.rotate_x"), "degrees");
  EXPECT_EQ(channel_unit(s, "hips.rotate_z"), "turns");  // the longer key
  EXPECT_EQ(channel_unit(s, "arm.l.translate_y"), "m");  // after the last '.'
  EXPECT_EQ(channel_unit(s, "rotate_x.lift"), "");       // the attribute is "lift"
  EXPECT_EQ(channel_unit(s, "translate"), "m");          // no '.': the whole name
  EXPECT_EQ(channel_unit(s, "hips.scale_x"), "");        // not a string
  EXPECT_EQ(channel_unit(scene_with_extras("[1, 2]"), "a.rotate"), "");
  EXPECT_EQ(channel_unit(scene_with_extras(R"({"units": "m"})"), "a.rotate"), "");
  EXPECT_EQ(channel_unit(Scene{}, "a.rotate"), "");
  const LoadedChannels walk = load_channels(kWalk);
  ASSERT_TRUE(walk.ok());
  EXPECT_EQ(channel_unit(*walk.scene, "thigh_l.rotate_x"), "degrees");
}

TEST(SceneApi, ExtrasComeBackAsTheSameJsonValue) {
  const std::string extras = R"({"units": {"rotate": "degrees"}, "n": [1, 2.5, null, "é"]})";
  const Scene s = scene_with_extras(extras);
  EXPECT_EQ(nlohmann::json::parse(s.extras), nlohmann::json::parse(extras));
  const SceneLoad again = load_scene_text(save_scene(s), "saved.json");
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(nlohmann::json::parse(again.scene->extras), nlohmann::json::parse(extras));
}

TEST(SceneApi, AMisspelledCurveTypeGetsTheNearestName) {
  const SceneLoad load = load_scene_text(R"({"animcurve": 1, "duration": 1, "channels": [
      {"name": "a", "curve": "catmul-rom", "points": [[0, 0], [1, 1]]}]})",
                                         "t.json");
  ASSERT_EQ(load.errors.size(), 1u);
  EXPECT_EQ(load.errors[0].pointer, "/channels/0/curve");
  EXPECT_NE(load.errors[0].message.find("did you mean \"catmull-rom\"?"), std::string::npos)
      << load.errors[0].message;
}

TEST(SceneApi, FileLabelNamesStandardInput) {
  EXPECT_EQ(file_label("-"), "<stdin>");
  EXPECT_EQ(file_label("a/b.json"), "a/b.json");
  const SceneLoad load = load_scene_file("/nonexistent/x.json");
  ASSERT_FALSE(load.errors.empty());
  EXPECT_EQ(load.errors[0].file, "/nonexistent/x.json");
}

TEST(SceneApi, TheScenesTimingIsEachSpecsAndFollowsAnEditedScene) {
  SceneLoad load = load_scene_text(R"({"animcurve": 1, "duration": 3, "fps": 24, "channels": [
      {"name": "a", "curve": "linear", "points": [[0, 0], [1, 1]], "wrap": true}]})",
                                   "t.json");
  ASSERT_TRUE(load.ok());
  EXPECT_EQ(load.scene->channels[0].period, 3.0);
  EXPECT_EQ(load.scene->channels[0].fps, 24.0);
  ChannelSpec spec;
  load.scene->duration = 5.0;
  load.scene->fps = 60.0;
  apply_scene_timing(*load.scene, spec);
  EXPECT_EQ(spec.period, 5.0);
  EXPECT_EQ(spec.fps, 60.0);
  const SceneChannels built = build_channels(*load.scene, "t.json");
  ASSERT_TRUE(built.ok());
  EXPECT_EQ(built.channels[0].period(), 5.0);
}

TEST(JsonString, AnIndependentParserReadsBackTheSameText) {
  const std::string cases[] = {"",
                               "plain",
                               "quote \" and \\ backslash",
                               "tab\tnew\nline\r",
                               std::string("nul\0byte", 8),
                               "\x01\x1f\x7f",
                               "é θ 漢 😀",
                               "/slash"};
  for (const std::string& text : cases) {
    const std::string quoted = json_string(text);
    EXPECT_EQ(nlohmann::json::parse(quoted).get<std::string>(), text) << quoted;
  }
  EXPECT_EQ(json_string("a\"b"), R"("a\"b")");
  EXPECT_EQ(json_string(std::string("\0", 1)), R"("\u0000")");
}

TEST(JsonString, InvalidUtf8BecomesReplacementCharactersAndStaysValidJson) {
  // Overlong forms, surrogates, code points above U+10FFFF, stray continuation bytes and
  // truncated sequences: each bad byte becomes U+FFFD, good text around it is kept.
  const std::pair<std::string, std::string> cases[] = {
      {"a\xC0\xAF"
       "b",
       "a\uFFFD\uFFFD"
       "b"},
      {"\xED\xA0\x80", "\uFFFD\uFFFD\uFFFD"},
      {"\xF4\x90\x80\x80", "\uFFFD\uFFFD\uFFFD\uFFFD"},
      {"\x80x", "\uFFFDx"},
      {"\xE2\x82", "\uFFFD\uFFFD"},
      {"\xE2\x82\xAC", "\u20AC"},
  };
  for (const auto& [in, want] : cases) {
    EXPECT_EQ(nlohmann::json::parse(json_string(in)).get<std::string>(), want);
  }
  std::mt19937 rng(7);
  for (int trial = 0; trial < 2000; ++trial) {
    std::string bytes(rng() % 12, '\0');
    for (char& c : bytes) c = static_cast<char>(rng() & 0xFF);
    EXPECT_TRUE(nlohmann::json::accept(json_string(bytes))) << json_string(bytes);
  }
}

}  // namespace
}  // namespace animcurve
