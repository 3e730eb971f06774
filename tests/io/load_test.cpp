// The scene loader: the example of the scenes issue, how each member maps onto a ChannelSpec,
// defaults, errors reported together, line and column of syntax errors, file handling, and
// the JSON Schema in docs/ listing exactly the members the loader accepts.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include <animcurve/io/scene.hpp>

namespace animcurve {
namespace {

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

// The example of issue 4, verbatim.
constexpr const char* kExample = R"({
  "animcurve": 1,
  "name": "walk cycle",
  "duration": 2.0,
  "fps": 30,
  "loop": true,
  "channels": [
    { "name": "hip.rotate_z", "curve": "catmull-rom", "points": [[0, 0], [0.5, 12], [1, 0], [1.5, -12]],
      "wrap": true, "tension": 0.5 },
    { "name": "ball.height", "curve": "bezier", "points": [[0, 0], [0.2, 3], [0.4, 3], [0.6, 0]],
      "pre": "hold", "post": "cycle", "regression": "keep-ratio" },
    { "name": "arm.swing", "curve": "hermite", "points": [[0, -20], [1, 20]], "slopes": [0, [10, 0]] }
  ],
  "extras": { "anything": "free-form, kept on save" }
})";

std::string scene_with(const std::string& channel, const std::string& top = "") {
  return R"({"animcurve": 1, "duration": 2, )" + top + R"("channels": [)" + channel + "]}";
}

ChannelSpec one_channel(const std::string& channel, const std::string& top = "") {
  const SceneLoad load = load_scene_text(scene_with(channel, top), "t.json");
  EXPECT_TRUE(load.ok()) << (load.errors.empty() ? "" : load.errors[0].format());
  if (!load.ok() || load.scene->channels.size() != 1) return {};
  return load.scene->channels[0];
}

std::vector<SceneError> errors_of(const std::string& text) {
  return load_scene_text(text, "t.json").errors;
}

TEST(LoadScene, TheIssueExampleLoadsWithEveryMemberInItsSpec) {
  const SceneLoad load = load_scene_text(kExample, "walk.json");
  ASSERT_TRUE(load.ok()) << load.errors.at(0).format();
  const Scene& s = *load.scene;
  EXPECT_EQ(s.version, 1);
  EXPECT_EQ(s.name, "walk cycle");
  EXPECT_EQ(s.duration, 2.0);
  EXPECT_EQ(s.fps, 30.0);
  EXPECT_TRUE(s.loop);
  EXPECT_EQ(s.extras, nlohmann::json({{"anything", "free-form, kept on save"}}));
  ASSERT_EQ(s.channels.size(), 3u);

  const ChannelSpec& hip = s.channels[0];
  EXPECT_EQ(hip.name, "hip.rotate_z");
  EXPECT_EQ(hip.curve, CurveType::catmull_rom);
  ASSERT_EQ(hip.points.size(), 4u);
  EXPECT_EQ(hip.points[1], glm::dvec2(0.5, 12));
  EXPECT_EQ(hip.points[3], glm::dvec2(1.5, -12));
  EXPECT_TRUE(hip.wrap);
  EXPECT_EQ(hip.tension, 0.5);

  // "pre"/"post" set: no wrap although the scene loops.
  const ChannelSpec& ball = s.channels[1];
  EXPECT_EQ(ball.curve, CurveType::bezier);
  EXPECT_FALSE(ball.wrap);
  EXPECT_EQ(ball.pre, Extrapolation::hold);
  EXPECT_EQ(ball.post, Extrapolation::cycle);
  EXPECT_EQ(ball.regression, RegressionMode::keep_ratio);

  // No "wrap": the scene's "loop" is the default.
  const ChannelSpec& arm = s.channels[2];
  EXPECT_EQ(arm.curve, CurveType::hermite);
  EXPECT_TRUE(arm.wrap);
  EXPECT_EQ(arm.slope_rule, SlopeRule::given);
  ASSERT_EQ(arm.slopes.size(), 2u);
  EXPECT_EQ(arm.slopes[0].in, 0.0);
  EXPECT_EQ(arm.slopes[0].out, 0.0);
  EXPECT_EQ(arm.slopes[1].in, 10.0);
  EXPECT_EQ(arm.slopes[1].out, 0.0);

  for (const ChannelSpec& c : s.channels) EXPECT_EQ(c.period, 2.0) << c.name;

  const SceneChannels built = build_channels(s, "walk.json");
  ASSERT_TRUE(built.ok()) << built.errors.at(0).format();
  ASSERT_EQ(built.channels.size(), 3u);
  // Interpolating curves pass through their keys; the wrapped hip repeats every 2 s.
  EXPECT_DOUBLE_EQ(built.channels[0].value(0.5), 12.0);
  EXPECT_NEAR(built.channels[0].value(0.5 + 2.0 * 7), 12.0, 1e-9);
  EXPECT_DOUBLE_EQ(built.channels[2].value(1.0), 20.0);
  EXPECT_DOUBLE_EQ(built.channels[1].value(0.0), 0.0);
}

TEST(LoadScene, DefaultsOfOptionalMembers) {
  const SceneLoad load = load_scene_text(
      R"({"animcurve": 1, "duration": 3, "channels": [
           {"name": "a", "curve": "catmull-rom", "points": [[0, 1]]},
           {"name": "b", "curve": "hermite", "points": [[0, 1]]}]})",
      "t.json");
  ASSERT_TRUE(load.ok());
  const Scene& s = *load.scene;
  EXPECT_EQ(s.name, "");
  EXPECT_EQ(s.fps, 30.0);
  EXPECT_FALSE(s.loop);
  EXPECT_TRUE(s.extras.is_null());
  const ChannelSpec& a = s.channels[0];
  EXPECT_FALSE(a.wrap);
  EXPECT_EQ(a.pre, Extrapolation::hold);
  EXPECT_EQ(a.post, Extrapolation::hold);
  EXPECT_EQ(a.tension, 0.5);
  EXPECT_EQ(a.regression, RegressionMode::keep_ratio);
  EXPECT_EQ(a.period, 3.0);
  EXPECT_EQ(s.channels[1].slope_rule, SlopeRule::automatic);
}

TEST(LoadScene, WrapFollowsLoopUnlessTheChannelSaysOtherwise) {
  const std::string loop = R"("loop": true, )";
  EXPECT_TRUE(one_channel(R"({"name": "a", "curve": "linear", "points": [[0, 0]]})", loop).wrap);
  EXPECT_FALSE(one_channel(R"({"name": "a", "curve": "linear", "points": [[0, 0]], "wrap": false})",
                           loop).wrap);
  EXPECT_FALSE(one_channel(R"({"name": "a", "curve": "linear", "points": [[0, 0]], "pre": "linear"})",
                           loop).wrap);
  EXPECT_FALSE(one_channel(R"({"name": "a", "curve": "linear", "points": [[0, 0]], "post": "oscillate"})",
                           loop).wrap);
  EXPECT_TRUE(one_channel(R"({"name": "a", "curve": "linear", "points": [[0, 0]], "wrap": true})").wrap);
  const ChannelSpec mixed = one_channel(
      R"({"name": "a", "curve": "linear", "points": [[0, 0]], "wrap": false, "pre": "cycle-offset", "post": "linear"})",
      loop);
  EXPECT_EQ(mixed.pre, Extrapolation::cycle_offset);
  EXPECT_EQ(mixed.post, Extrapolation::linear);
}

TEST(LoadScene, EveryKeywordOfEveryOptionIsAccepted) {
  for (std::size_t i = 0; i < std::size(kCurveNames); ++i) {
    const ChannelSpec c = one_channel(R"({"name": "a", "curve": ")" +
                                      std::string(kCurveNames[i]) + R"(", "points": [[0, 0]]})");
    EXPECT_EQ(static_cast<std::size_t>(c.curve), i) << kCurveNames[i];
  }
  for (std::size_t i = 0; i < std::size(kExtrapolationNames); ++i) {
    const std::string e(kExtrapolationNames[i]);
    const ChannelSpec c = one_channel(R"({"name": "a", "curve": "step", "points": [[0, 0]], "pre": ")" +
                                      e + R"(", "post": ")" + e + R"("})");
    EXPECT_EQ(static_cast<std::size_t>(c.pre), i) << e;
    EXPECT_EQ(static_cast<std::size_t>(c.post), i) << e;
  }
  for (std::size_t i = 0; i < std::size(kRegressionNames); ++i) {
    const ChannelSpec c = one_channel(R"({"name": "a", "curve": "bezier", "points": [[0, 0]], "regression": ")" +
                                      std::string(kRegressionNames[i]) + R"("})");
    EXPECT_EQ(static_cast<std::size_t>(c.regression), i) << kRegressionNames[i];
  }
  EXPECT_EQ(one_channel(R"({"name": "a", "curve": "hermite", "points": [[0, 0]], "slopes": "monotone"})")
                .slope_rule,
            SlopeRule::monotone);
  EXPECT_EQ(one_channel(R"({"name": "a", "curve": "hermite", "points": [[0, 0]], "slopes": "auto"})")
                .slope_rule,
            SlopeRule::automatic);
  EXPECT_EQ(one_channel(R"({"name": "a", "curve": "catmull-rom", "points": [[0, 0]], "tension": 0})")
                .tension,
            0.0);
  EXPECT_EQ(one_channel(R"({"name": "a", "curve": "catmull-rom", "points": [[0, 0]], "tension": 1})")
                .tension,
            1.0);
}

TEST(LoadScene, ExtrasKeepAnyJson) {
  const SceneLoad load = load_scene_text(
      R"({"animcurve": 1, "duration": 1, "channels": [], "extras": [1, "x", {"y": [null, true]}, -2.5e-7]})",
      "t.json");
  ASSERT_TRUE(load.ok());
  EXPECT_EQ(load.scene->extras,
            nlohmann::json::parse(R"([1, "x", {"y": [null, true]}, -2.5e-7])"));
}

TEST(LoadScene, AllErrorsOfAFileAreReportedAtOnce) {
  const auto errors = errors_of(R"({"animcurve": 1, "duration": -1, "fps": "x", "channels": [
      {"name": "a", "curve": "linear", "points": [[0, 0], [1, "one"]], "tension": 0.5},
      {"name": "b", "curve": "bezir", "points": [[0, 0]], "pre": "hold", "wrap": true}]})");
  std::set<std::string> pointers;
  for (const SceneError& e : errors) pointers.insert(e.pointer);
  EXPECT_EQ(pointers, (std::set<std::string>{"/duration", "/fps", "/channels/0/points/1/1",
                                             "/channels/0/tension", "/channels/1/curve",
                                             "/channels/1/wrap"}));
}

TEST(LoadScene, ErrorMessagesQuoteTheValueAndWhatWasExpected) {
  auto only = [](const std::string& text) {
    const auto errors = errors_of(text);
    EXPECT_EQ(errors.size(), 1u);
    return errors.empty() ? SceneError{} : errors[0];
  };
  SceneError e = only(scene_with(R"({"name": "a", "curve": "catmull-rom", "points": [[0, 0]], "tension": 1.25})"));
  EXPECT_EQ(e.pointer, "/channels/0/tension");
  EXPECT_EQ(e.message, "\"tension\" must be a number from 0 to 1, got 1.25");
  EXPECT_EQ(e.format(), "t.json: /channels/0/tension: \"tension\" must be a number from 0 to 1, got 1.25");

  e = only(R"({"animcurve": 1, "duration": 0.0, "channels": []})");
  EXPECT_EQ(e.pointer, "/duration");
  EXPECT_NE(e.message.find("must be a number > 0"), std::string::npos);
  EXPECT_NE(e.message.find("got 0.0"), std::string::npos);

  e = only(scene_with(R"({"name": "a", "curve": "linear", "points": [[0, 0]], "tension": 0.5})"));
  EXPECT_EQ(e.message, "\"tension\" applies only to catmull-rom channels, not to linear; remove it");

  e = only(scene_with(R"({"name": "a", "curve": "linear", "points": [[0, 0]], "Curve": "step"})"));
  EXPECT_EQ(e.pointer, "/channels/0/Curve");
  EXPECT_NE(e.message.find("did you mean \"curve\"?"), std::string::npos);

  // Keys with '/' and '~' are escaped in pointers (RFC 6901).
  e = only(R"({"animcurve": 1, "duration": 1, "channels": [], "a/b~c": 0})");
  EXPECT_EQ(e.pointer, "/a~1b~0c");

  e = only("[1, 2]");
  EXPECT_EQ(e.pointer, "");
  EXPECT_EQ(e.format().rfind("t.json: a scene must be a JSON object", 0), 0u);
}

TEST(LoadScene, TheBuilderReportsCurveSemanticsUnderTheChannelsPointer) {
  const SceneLoad load = load_scene_text(
      scene_with(R"({"name": "ok", "curve": "linear", "points": [[0, 0]]},
                    {"name": "bad", "curve": "step", "points": [[0, 0], [1, 1], [0.5, 1]]})"),
      "t.json");
  ASSERT_TRUE(load.ok());
  const SceneChannels built = build_channels(*load.scene, "t.json");
  ASSERT_FALSE(built.ok());
  EXPECT_TRUE(built.channels.empty());
  ASSERT_EQ(built.errors.size(), 1u);
  EXPECT_EQ(built.errors[0].pointer, "/channels/1/points/2");
  EXPECT_NE(built.errors[0].message.find("strictly increasing"), std::string::npos);
  EXPECT_EQ(built.errors[0].file, "t.json");
}

TEST(LoadScene, BuildChannelsUsesTheDurationAsEveryPeriod) {
  SceneLoad load = load_scene_text(
      scene_with(R"({"name": "a", "curve": "linear", "points": [[0, 0], [1, 4]], "wrap": true})"),
      "t.json");
  ASSERT_TRUE(load.ok());
  load.scene->duration = 4.0;  // a program may change it after loading
  const SceneChannels built = build_channels(*load.scene, "t.json");
  ASSERT_TRUE(built.ok());
  EXPECT_EQ(built.channels[0].period(), 4.0);
  // Linear from (1, 4) back to the phantom (4, 0): θ(2.5) = 2.
  EXPECT_NEAR(built.channels[0].value(2.5), 2.0, 1e-12);
}

TEST(LoadScene, SyntaxErrorsGiveLineAndColumnCountingCodePoints) {
  // "é" and "θ" are two bytes each but one column.
  const std::string text = "{\n  \"name\": \"é\",\n  \"θ\": 1,, \"x\": 2\n}";
  const auto errors = errors_of(text);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].line, 3u);
  EXPECT_EQ(errors[0].column, 10u);  // the second ','
  EXPECT_EQ(errors[0].pointer, "");
  EXPECT_EQ(errors[0].format().rfind("t.json:3:10: syntax error", 0), 0u) << errors[0].format();

  const auto eof = errors_of("{\"animcurve\": 1,\n");
  ASSERT_EQ(eof.size(), 1u);
  EXPECT_EQ(eof[0].line, 2u);
  EXPECT_EQ(eof[0].column, 1u);
  EXPECT_NE(eof[0].message.find("unexpected end of input"), std::string::npos);

  const auto overflow = errors_of("{\"duration\":\n   -1E+400}");
  ASSERT_EQ(overflow.size(), 1u);
  EXPECT_EQ(overflow[0].line, 2u);
  EXPECT_EQ(overflow[0].column, 4u);
  EXPECT_NE(overflow[0].message.find("-1E+400 overflows to infinity"), std::string::npos);
}

TEST(LoadScene, HugeButFiniteAndTinyNumbersAreAccepted) {
  const ChannelSpec c = one_channel(
      R"({"name": "a", "curve": "linear", "points": [[0, 1.7976931348623157e308], [1, 4.9e-324], [2, 1e-400]]})");
  ASSERT_EQ(c.points.size(), 3u);
  EXPECT_EQ(c.points[0].y, 1.7976931348623157e308);
  EXPECT_GT(c.points[1].y, 0.0);
  EXPECT_EQ(c.points[2].y, 0.0);  // underflows to zero, which is finite
}

TEST(LoadSceneFile, MissingFilesAndDirectoriesAreNamedErrors) {
  const SceneLoad missing = load_scene_file("/nonexistent/dir/scene.json");
  ASSERT_EQ(missing.errors.size(), 1u);
  EXPECT_EQ(missing.errors[0].file, "/nonexistent/dir/scene.json");
  EXPECT_NE(missing.errors[0].message.find("cannot open"), std::string::npos);

  const SceneLoad dir = load_scene_file(ANIMCURVE_SOURCE_DIR);
  ASSERT_EQ(dir.errors.size(), 1u);
  EXPECT_NE(dir.errors[0].message.find("directory"), std::string::npos);
}

TEST(LoadSceneFile, ReadsTheSameAsLoadSceneText) {
  const std::string path = std::string(ANIMCURVE_SOURCE_DIR) + "/tests/data/bad/wrap_span.json";
  const SceneLoad from_file = load_scene_file(path);
  const SceneLoad from_text = load_scene_text(read_file(path), path);
  ASSERT_TRUE(from_file.ok());
  ASSERT_TRUE(from_text.ok());
  EXPECT_EQ(save_scene(*from_file.scene), save_scene(*from_text.scene));
}

// ---- the JSON Schema ---------------------------------------------------------------------

std::set<std::string> keys_of(const nlohmann::json& object) {
  std::set<std::string> keys;
  for (const auto& item : object.items()) keys.insert(item.key());
  return keys;
}

template <std::size_t N>
std::set<std::string> names(const std::string_view (&list)[N]) {
  return {std::begin(list), std::end(list)};
}

TEST(SceneSchema, IsValidJsonListingExactlyTheMembersTheLoaderAccepts) {
  const std::string text = read_file(std::string(ANIMCURVE_SOURCE_DIR) + "/docs/scene.schema.json");
  ASSERT_TRUE(nlohmann::json::accept(text));
  const nlohmann::json schema = nlohmann::json::parse(text);
  EXPECT_EQ(schema.at("$schema"), "https://json-schema.org/draft/2020-12/schema");
  EXPECT_EQ(schema.at("type"), "object");
  EXPECT_EQ(schema.at("additionalProperties"), false);
  EXPECT_EQ(keys_of(schema.at("properties")), names(kSceneMembers));
  EXPECT_EQ(schema.at("required"), nlohmann::json({"animcurve", "duration", "channels"}));

  const nlohmann::json& channel = schema.at("$defs").at("channel");
  EXPECT_EQ(channel.at("additionalProperties"), false);
  EXPECT_EQ(keys_of(channel.at("properties")), names(kChannelMembers));
  EXPECT_EQ(channel.at("required"), nlohmann::json({"name", "curve", "points"}));

  const auto enum_of = [&](const nlohmann::json& j) {
    std::set<std::string> out;
    for (const auto& v : j.at("enum")) out.insert(v.get<std::string>());
    return out;
  };
  EXPECT_EQ(enum_of(channel.at("properties").at("curve")), names(kCurveNames));
  EXPECT_EQ(enum_of(schema.at("$defs").at("extrapolation")), names(kExtrapolationNames));
  EXPECT_EQ(enum_of(channel.at("properties").at("regression")), names(kRegressionNames));
}

TEST(SceneSchema, TheLoaderAcceptsEveryListedMemberAndNoOther) {
  // Each member with a valid value, on a curve it applies to.
  const std::string all = R"({"animcurve": 1, "name": "n", "duration": 1, "fps": 24, "loop": false,
    "extras": null, "channels": [
      {"name": "a", "curve": "catmull-rom", "points": [[0, 0]], "wrap": false, "pre": "hold",
       "post": "hold", "tension": 0.5, "regression": "error"},
      {"name": "b", "curve": "hermite", "points": [[0, 0]], "slopes": [1]}]})";
  const nlohmann::json j = nlohmann::json::parse(all);
  std::set<std::string> used = keys_of(j);
  EXPECT_EQ(used, names(kSceneMembers));
  used = keys_of(j["channels"][0]);
  used.insert("slopes");
  EXPECT_EQ(used, names(kChannelMembers));
  const SceneLoad load = load_scene_text(all, "t.json");
  EXPECT_TRUE(load.ok()) << load.errors.at(0).format();

  for (const std::string extra : {"Duration", "channel", "version", "x"}) {
    const auto errors = errors_of(R"({"animcurve": 1, "duration": 1, "channels": [], ")" + extra +
                                  R"(": 1})");
    ASSERT_EQ(errors.size(), 1u) << extra;
    EXPECT_EQ(errors[0].pointer, "/" + extra);
  }
}

}  // namespace
}  // namespace animcurve
