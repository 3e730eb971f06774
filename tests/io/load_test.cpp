// The scene loader: the format's example scene, how each member maps onto a ChannelSpec,
// defaults, errors reported together, line and column of syntax errors, file handling, and
// the JSON Schema in docs/ listing exactly the members the loader accepts.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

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

// The scene format's example scene, every member used.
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
  EXPECT_EQ(nlohmann::json::parse(s.extras),
            nlohmann::json({{"anything", "free-form, kept on save"}}));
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
  EXPECT_TRUE(s.extras.empty());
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
  EXPECT_FALSE(
      one_channel(R"({"name": "a", "curve": "linear", "points": [[0, 0]], "wrap": false})", loop)
          .wrap);
  EXPECT_FALSE(
      one_channel(R"({"name": "a", "curve": "linear", "points": [[0, 0]], "pre": "linear"})", loop)
          .wrap);
  EXPECT_FALSE(
      one_channel(R"({"name": "a", "curve": "linear", "points": [[0, 0]], "post": "oscillate"})",
                  loop)
          .wrap);
  EXPECT_TRUE(
      one_channel(R"({"name": "a", "curve": "linear", "points": [[0, 0]], "wrap": true})").wrap);
  const ChannelSpec mixed = one_channel(
      R"({"name": "a", "curve": "linear", "points": [[0, 0]], "wrap": false, "pre": "cycle-offset", "post": "linear"})",
      loop);
  EXPECT_EQ(mixed.pre, Extrapolation::cycle_offset);
  EXPECT_EQ(mixed.post, Extrapolation::linear);
}

TEST(LoadScene, EveryKeywordOfEveryOptionIsAccepted) {
  for (std::size_t i = 0; i < std::size(kCurveNames); ++i) {
    const ChannelSpec c = one_channel(R"({"name": "a", "curve": ")" + std::string(kCurveNames[i]) +
                                      R"(", "points": [[0, 0]]})");
    EXPECT_EQ(static_cast<std::size_t>(c.curve), i) << kCurveNames[i];
  }
  for (std::size_t i = 0; i < std::size(kExtrapolationNames); ++i) {
    const std::string e(kExtrapolationNames[i]);
    const ChannelSpec c =
        one_channel(R"({"name": "a", "curve": "step", "points": [[0, 0]], "pre": ")" + e +
                    R"(", "post": ")" + e + R"("})");
    EXPECT_EQ(static_cast<std::size_t>(c.pre), i) << e;
    EXPECT_EQ(static_cast<std::size_t>(c.post), i) << e;
  }
  for (std::size_t i = 0; i < std::size(kRegressionNames); ++i) {
    const ChannelSpec c =
        one_channel(R"({"name": "a", "curve": "bezier", "points": [[0, 0]], "regression": ")" +
                    std::string(kRegressionNames[i]) + R"("})");
    EXPECT_EQ(static_cast<std::size_t>(c.regression), i) << kRegressionNames[i];
  }
  EXPECT_EQ(
      one_channel(R"({"name": "a", "curve": "hermite", "points": [[0, 0]], "slopes": "monotone"})")
          .slope_rule,
      SlopeRule::monotone);
  EXPECT_EQ(
      one_channel(R"({"name": "a", "curve": "hermite", "points": [[0, 0]], "slopes": "auto"})")
          .slope_rule,
      SlopeRule::automatic);
  EXPECT_EQ(
      one_channel(R"({"name": "a", "curve": "catmull-rom", "points": [[0, 0]], "tension": 0})")
          .tension,
      0.0);
  EXPECT_EQ(
      one_channel(R"({"name": "a", "curve": "catmull-rom", "points": [[0, 0]], "tension": 1})")
          .tension,
      1.0);
}

TEST(LoadScene, ExtrasKeepAnyJson) {
  const SceneLoad load = load_scene_text(
      R"({"animcurve": 1, "duration": 1, "channels": [], "extras": [1, "x", {"y": [null, true]}, -2.5e-7]})",
      "t.json");
  ASSERT_TRUE(load.ok());
  EXPECT_EQ(nlohmann::json::parse(load.scene->extras),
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
  SceneError e = only(
      scene_with(R"({"name": "a", "curve": "catmull-rom", "points": [[0, 0]], "tension": 1.25})"));
  EXPECT_EQ(e.pointer, "/channels/0/tension");
  EXPECT_EQ(e.message, "\"tension\" must be a number from 0 to 1, got 1.25");
  EXPECT_EQ(e.format(),
            "t.json: /channels/0/tension: \"tension\" must be a number from 0 to 1, got 1.25");

  e = only(R"({"animcurve": 1, "duration": 0.0, "channels": []})");
  EXPECT_EQ(e.pointer, "/duration");
  EXPECT_NE(e.message.find("must be a number > 0"), std::string::npos);
  EXPECT_NE(e.message.find("got 0.0"), std::string::npos);

  e = only(scene_with(R"({"name": "a", "curve": "linear", "points": [[0, 0]], "tension": 0.5})"));
  EXPECT_EQ(e.message,
            "\"tension\" applies only to catmull-rom channels, not to linear; remove it");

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
  const SceneLoad load =
      load_scene_text(scene_with(R"({"name": "ok", "curve": "linear", "points": [[0, 0]]},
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

// JSON has no comments and no trailing commas; a file that has them is refused with a message
// naming them, at the place of the comment's first '/' or of the comma.
TEST(LoadScene, CommentsAndTrailingCommasAreNamedWhereTheyAre) {
  const std::string valid =
      "{\n  \"animcurve\": 1,\n  \"duration\": 2,\n  \"channels\": [\n"
      "    {\"name\": \"a\", \"curve\": \"linear\", \"points\": [[0, 0], "
      "[1, 1]]}\n  ]\n}\n";
  ASSERT_TRUE(load_scene_text(valid, "t.json").ok());
  // Each case inserts `what` into the valid text before the `n`-th occurrence of `before`;
  // the expected place is where `what` starts, counted independently from the text.
  struct Case {
    std::string what, before, message;
  };
  const std::vector<Case> cases = {
      {"// a walk\n", "{", "a comment: JSON has no comments (the scene format is JSON)"},
      {"/* a walk */ ", "\"duration\"",
       "a comment: JSON has no comments (the scene format is JSON)"},
      {"// end\n", "]\n}", "a comment: JSON has no comments (the scene format is JSON)"},
      {",", "\n  ]", "a trailing comma before ']': JSON allows none"},
      {", ", "\n}\n", "a trailing comma before '}': JSON allows none"},
      {",\n  ", "]}", "a trailing comma before ']': JSON allows none"},
  };
  for (const Case& c : cases) {
    std::string text = valid;
    const std::size_t at = c.before == "{" ? 0 : text.find(c.before);
    ASSERT_NE(at, std::string::npos) << c.before;
    text.insert(at, c.what);
    const std::size_t line = 1 + std::count(text.begin(), text.begin() + at, '\n');
    const std::size_t column = at - (at == 0 ? 0 : text.rfind('\n', at - 1) + 1) + 1;
    const auto errors = errors_of(text);
    ASSERT_EQ(errors.size(), 1u) << text;
    EXPECT_EQ(errors[0].kind, ErrorKind::syntax);
    EXPECT_EQ(errors[0].message, c.message) << text;
    EXPECT_EQ(errors[0].line, line) << text;
    EXPECT_EQ(errors[0].column, column) << text;
  }
  // A '/' that starts no comment keeps the parser's own message.
  const auto slash = errors_of("{\"animcurve\": 1/2}");
  ASSERT_EQ(slash.size(), 1u);
  EXPECT_EQ(slash[0].message.find("comment"), std::string::npos) << slash[0].message;
}

// Editors write a UTF-8 byte order mark: it is skipped, and places count from the character
// after it.
TEST(LoadScene, AUtf8ByteOrderMarkIsSkipped) {
  const std::string bom = "\xEF\xBB\xBF";
  const std::string path = std::string(ANIMCURVE_SOURCE_DIR) + "/tests/data/good/bom.json";
  const std::string text = read_file(path);
  ASSERT_EQ(text.rfind(bom, 0), 0u);
  const SceneLoad with = load_scene_file(path);
  ASSERT_TRUE(with.ok()) << (with.errors.empty() ? "" : with.errors[0].format());
  const SceneLoad without = load_scene_text(text.substr(bom.size()), "t.json");
  ASSERT_TRUE(without.ok());
  EXPECT_EQ(save_scene(*with.scene), save_scene(*without.scene));

  const auto errors = errors_of(bom + "{\"animcurve\": 1,, }");
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0].line, 1u);
  EXPECT_EQ(errors[0].column, 17u);  // the second ',' is the 17th character after the BOM
  // A UTF-16 byte order mark is still refused.
  const auto utf16 = errors_of("\xFF\xFE{\0}");
  ASSERT_EQ(utf16.size(), 1u);
  EXPECT_NE(utf16[0].message.find("UTF-16"), std::string::npos);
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

// ---- format version 2: key-form channels and "time" --------------------------------------

std::string scene2_with(const std::string& channel, const std::string& top = "") {
  return R"({"animcurve": 2, "duration": 2, )" + top + R"("channels": [)" + channel + "]}";
}

ChannelSpec one_channel2(const std::string& channel, const std::string& top = "") {
  const SceneLoad load = load_scene_text(scene2_with(channel, top), "t.json");
  EXPECT_TRUE(load.ok()) << (load.errors.empty() ? "" : load.errors[0].format());
  if (!load.ok() || load.scene->channels.size() != 1) return {};
  return load.scene->channels[0];
}

// The channel's only key (or its first).
Key first_key(const std::string& key, const std::string& top = "") {
  const ChannelSpec c = one_channel2(R"({"name": "a", "keys": [)" + key + "]}", top);
  return c.keys.empty() ? Key{} : c.keys[0];
}

TEST(LoadScene2, EveryKeyMemberIsParsed) {
  const ChannelSpec c = one_channel2(R"({"name": "arm", "keys": [
      {"t": 0.25, "v": -1.5, "interp": "elastic", "ease": "in-out", "amplitude": 1.25,
       "period": 0.3, "in": "spline", "out": {"slope": 4.5, "width": 0.125}},
      {"t": 1, "v": 2, "v_in": 3.5, "interp": "back", "back": 2.5, "in": {"slope": -2},
       "out": "vector"},
      {"t": 1.5, "v": 0, "interp": "held-next", "tangent": {"slope": 7, "width": 0.5}}],
      "smoothing": "continuous-acceleration", "regression": "contain", "pre": "linear",
      "post": "cycle-offset"})");
  ASSERT_EQ(c.keys.size(), 3u);
  EXPECT_TRUE(c.key_form());
  EXPECT_TRUE(c.points.empty());
  EXPECT_EQ(c.smoothing, Smoothing::continuous_acceleration);
  EXPECT_EQ(c.regression, RegressionMode::contain);
  EXPECT_EQ(c.pre, Extrapolation::linear);
  EXPECT_EQ(c.post, Extrapolation::cycle_offset);
  EXPECT_FALSE(c.wrap);

  const Key& a = c.keys[0];
  EXPECT_EQ(a.t, 0.25);
  EXPECT_EQ(a.v, -1.5);
  EXPECT_FALSE(a.v_in.has_value());
  EXPECT_EQ(a.interp, Interp::elastic);
  EXPECT_EQ(a.ease, Ease::in_out);
  EXPECT_EQ(a.amplitude, 1.25);
  ASSERT_TRUE(a.period.has_value());
  EXPECT_EQ(*a.period, 0.3);
  EXPECT_EQ(a.in.rule, TangentRule::spline);
  EXPECT_EQ(a.out.rule, TangentRule::given);
  EXPECT_EQ(a.out.slope, 4.5);
  ASSERT_TRUE(a.out.width.has_value());
  EXPECT_EQ(*a.out.width, 0.125);

  const Key& b = c.keys[1];
  EXPECT_EQ(b.t, 1.0);
  EXPECT_EQ(b.v, 2.0);
  ASSERT_TRUE(b.v_in.has_value());
  EXPECT_EQ(*b.v_in, 3.5);
  EXPECT_EQ(b.interp, Interp::back);
  EXPECT_EQ(b.ease, Ease::automatic);
  EXPECT_EQ(b.back, 2.5);
  EXPECT_EQ(b.in.rule, TangentRule::given);
  EXPECT_EQ(b.in.slope, -2.0);
  EXPECT_FALSE(b.in.width.has_value());        // a third of the interval, resolved when building
  EXPECT_EQ(b.out.rule, TangentRule::linear);  // "vector" is Blender's name for it

  // "tangent" sets both sides to the same tangent.
  const Key& d = c.keys[2];
  EXPECT_EQ(d.interp, Interp::held_next);
  for (const Tangent* side : {&d.in, &d.out}) {
    EXPECT_EQ(side->rule, TangentRule::given);
    EXPECT_EQ(side->slope, 7.0);
    ASSERT_TRUE(side->width.has_value());
    EXPECT_EQ(*side->width, 0.5);
  }
  const Key flat = first_key(R"({"t": 0, "v": 0, "tangent": "flat"})");
  EXPECT_EQ(flat.in.rule, TangentRule::flat);
  EXPECT_EQ(flat.out.rule, TangentRule::flat);
}

TEST(LoadScene2, DefaultsOfAKeyAndOfAKeyFormChannel) {
  const ChannelSpec c = one_channel2(R"({"name": "a", "keys": [{"t": 0, "v": 1}]})");
  ASSERT_EQ(c.keys.size(), 1u);
  const Key& k = c.keys[0];
  EXPECT_FALSE(k.v_in.has_value());
  EXPECT_EQ(k.interp, Interp::bezier);
  EXPECT_EQ(k.in.rule, TangentRule::auto_clamped);
  EXPECT_EQ(k.out.rule, TangentRule::auto_clamped);
  EXPECT_FALSE(k.in.width.has_value());
  EXPECT_FALSE(k.out.width.has_value());
  EXPECT_EQ(k.ease, Ease::automatic);
  EXPECT_EQ(k.back, 1.70158);
  EXPECT_EQ(k.amplitude, 0.8);
  EXPECT_FALSE(k.period.has_value());
  EXPECT_EQ(c.smoothing, Smoothing::none);
  EXPECT_EQ(c.regression, RegressionMode::keep_ratio);
  EXPECT_EQ(c.pre, Extrapolation::hold);
  EXPECT_EQ(c.post, Extrapolation::hold);
  EXPECT_FALSE(c.wrap);
  EXPECT_EQ(c.period, 2.0);

  // An easing key without its parameters takes the same defaults.
  const Key e = first_key(R"({"t": 0, "v": 1, "interp": "elastic"})");
  EXPECT_EQ(e.ease, Ease::automatic);
  EXPECT_EQ(e.amplitude, 0.8);
  EXPECT_FALSE(e.period.has_value());
  EXPECT_EQ(first_key(R"({"t": 0, "v": 1, "interp": "back"})").back, 1.70158);

  // "loop": true makes a key-form channel wrap like a curve channel.
  EXPECT_TRUE(
      one_channel2(R"({"name": "a", "keys": [{"t": 0, "v": 1}]})", R"("loop": true, )").wrap);
}

TEST(LoadScene2, FramesConvertTimesWidthsAndPeriodsExactlyButNotSlopes) {
  // 23, 31 and 46 are frame numbers where x · (1/30) and x / 30 differ in the last bit, and
  // 29.97 fps makes every conversion inexact: the loader divides.
  for (const double fps : {30.0, 29.97, 24.0}) {
    SCOPED_TRACE(fps);
    const std::string top = R"("time": "frames", "fps": )" + nlohmann::json(fps).dump() + ", ";
    const SceneLoad load = load_scene_text(scene2_with(R"({"name": "a", "keys": [
        {"t": 23, "v": 1, "out": {"slope": 2.5, "width": 31}, "in": {"slope": -3}},
        {"t": 46, "v": 2, "interp": "elastic", "period": 7, "tangent": {"slope": 0.1, "width": 0}},
        {"t": 77, "v": 0}]})",
                                                       top),
                                           "t.json");
    ASSERT_TRUE(load.ok()) << load.errors.at(0).format();
    const Scene& s = *load.scene;
    EXPECT_EQ(s.duration, 2.0);  // seconds, whatever "time" says
    const ChannelSpec& c = s.channels.at(0);
    EXPECT_EQ(c.fps, fps);
    EXPECT_EQ(c.period, 2.0);
    ASSERT_EQ(c.keys.size(), 3u);
    EXPECT_EQ(c.keys[0].t, 23.0 / fps);
    EXPECT_EQ(c.keys[1].t, 46.0 / fps);
    EXPECT_EQ(c.keys[2].t, 77.0 / fps);
    EXPECT_EQ(*c.keys[0].out.width, 31.0 / fps);
    EXPECT_EQ(*c.keys[1].period, 7.0 / fps);
    EXPECT_EQ(*c.keys[1].in.width, 0.0);
    // Slopes are per second in both units; values are values.
    EXPECT_EQ(c.keys[0].out.slope, 2.5);
    EXPECT_EQ(c.keys[0].in.slope, -3.0);
    EXPECT_EQ(c.keys[1].out.slope, 0.1);
    EXPECT_EQ(c.keys[1].v, 2.0);
  }
  EXPECT_EQ(first_key(R"({"t": 23, "v": 0})", R"("time": "frames", "fps": 30, )").t, 23.0 / 30.0);
  EXPECT_NE(23.0 * (1.0 / 30.0), 23.0 / 30.0);  // the premise of the test above
  // "seconds" (the default) keeps the numbers.
  const Key k = first_key(
      R"({"t": 23, "v": 0, "interp": "elastic", "period": 7, "out": {"slope": 1, "width": 31}})",
      R"("time": "seconds", "fps": 30, )");
  EXPECT_EQ(k.t, 23.0);
  EXPECT_EQ(*k.period, 7.0);
  EXPECT_EQ(*k.out.width, 31.0);
}

TEST(LoadScene2, FramesTimesEvaluateAtTheirSeconds) {
  const SceneLoad load = load_scene_text(
      R"({"animcurve": 2, "duration": 2, "fps": 24, "time": "frames", "channels": [
           {"name": "a", "keys": [{"t": 12, "v": 1, "interp": "linear"}, {"t": 36, "v": 5}]}]})",
      "t.json");
  ASSERT_TRUE(load.ok()) << load.errors.at(0).format();
  const SceneChannels built = build_channels(*load.scene, "t.json");
  ASSERT_TRUE(built.ok()) << built.errors.at(0).format();
  const Channel& a = built.channels.at(0);
  EXPECT_EQ(a.start(), 0.5);
  EXPECT_EQ(a.end(), 1.5);
  EXPECT_DOUBLE_EQ(a.value(0.5), 1.0);
  EXPECT_NEAR(a.value(1.0), 3.0, 1e-12);  // halfway along the line from 1 to 5
  EXPECT_DOUBLE_EQ(a.value(1.5), 5.0);
}

TEST(LoadScene2, FpsIsEveryChannelSpecsFps) {
  const SceneLoad load = load_scene_text(
      R"({"animcurve": 2, "duration": 2, "fps": 24, "channels": [
           {"name": "k", "keys": [{"t": 0, "v": 0}]},
           {"name": "c", "curve": "linear", "points": [[0, 0]]}]})",
      "t.json");
  ASSERT_TRUE(load.ok()) << load.errors.at(0).format();
  for (const ChannelSpec& c : load.scene->channels) EXPECT_EQ(c.fps, 24.0) << c.name;
  EXPECT_EQ(one_channel2(R"({"name": "k", "keys": [{"t": 0, "v": 0}]})").fps, 30.0);
}

TEST(LoadScene2, EveryNameOfEveryKeyOptionIsAccepted) {
  for (std::size_t i = 0; i < std::size(kInterpNames); ++i) {
    const Key k =
        first_key(R"({"t": 0, "v": 0, "interp": ")" + std::string(kInterpNames[i]) + R"("})");
    EXPECT_EQ(static_cast<std::size_t>(k.interp), i) << kInterpNames[i];
  }
  for (std::size_t i = 0; i < std::size(kEaseNames); ++i) {
    const Key k = first_key(R"({"t": 0, "v": 0, "interp": "sine", "ease": ")" +
                            std::string(kEaseNames[i]) + R"("})");
    EXPECT_EQ(static_cast<std::size_t>(k.ease), i) << kEaseNames[i];
  }
  // Every rule but "given" (an explicit tangent is an object), on either side and on both.
  for (std::size_t i = 0; i < std::size(kTangentRuleNames); ++i) {
    const std::string rule(kTangentRuleNames[i]);
    if (rule == "given") continue;
    const Key k =
        first_key(R"({"t": 0, "v": 0, "in": ")" + rule + R"(", "out": ")" + rule + R"("})");
    EXPECT_EQ(static_cast<std::size_t>(k.in.rule), i) << rule;
    EXPECT_EQ(static_cast<std::size_t>(k.out.rule), i) << rule;
    const Key both = first_key(R"({"t": 0, "v": 0, "tangent": ")" + rule + R"("})");
    EXPECT_EQ(static_cast<std::size_t>(both.in.rule), i) << rule;
    EXPECT_EQ(static_cast<std::size_t>(both.out.rule), i) << rule;
  }
  EXPECT_EQ(first_key(R"({"t": 0, "v": 0, "in": "vector"})").in.rule, TangentRule::linear);
  for (std::size_t i = 0; i < std::size(kSmoothingNames); ++i) {
    const ChannelSpec c =
        one_channel2(R"({"name": "a", "keys": [{"t": 0, "v": 0}], "smoothing": ")" +
                     std::string(kSmoothingNames[i]) + R"("})");
    EXPECT_EQ(static_cast<std::size_t>(c.smoothing), i) << kSmoothingNames[i];
  }
  for (const char* unit : {"seconds", "frames"}) {
    EXPECT_TRUE(
        load_scene_text(scene2_with("", R"("time": ")" + std::string(unit) + R"(", )"), "t.json")
            .ok())
        << unit;
  }
}

TEST(LoadScene2, AVersion1FileMayNotUseFormat2Members) {
  const auto errors = errors_of(R"({"animcurve": 1, "duration": 2, "time": "seconds", "channels": [
      {"name": "a", "keys": [{"t": 0, "v": 0}]},
      {"name": "b", "curve": "linear", "points": [[0, 0]], "smoothing": "none"}]})");
  std::set<std::string> pointers;
  for (const SceneError& e : errors) pointers.insert(e.pointer);
  EXPECT_EQ(pointers,
            (std::set<std::string>{"/time", "/channels/0/keys", "/channels/1/smoothing"}));
  for (const SceneError& e : errors) {
    if (e.pointer != "/channels/1/smoothing") {
      EXPECT_NE(e.message.find("needs format version 2: declare \"animcurve\": 2"),
                std::string::npos)
          << e.message;
    }
  }
}

TEST(LoadScene2, AFileWithoutFormat2MembersMayDeclareEitherVersion) {
  std::string v2 = kExample;
  v2.replace(v2.find("\"animcurve\": 1"), 14, "\"animcurve\": 2");
  const SceneLoad one = load_scene_text(kExample, "t.json");
  const SceneLoad two = load_scene_text(v2, "t.json");
  ASSERT_TRUE(one.ok());
  ASSERT_TRUE(two.ok()) << two.errors.at(0).format();
  EXPECT_EQ(one.scene->version, 1);
  EXPECT_EQ(two.scene->version, 2);
  // The same specs: saving writes the same text (version 1, chosen by content).
  EXPECT_EQ(save_scene(*one.scene), save_scene(*two.scene));
  EXPECT_TRUE(build_channels(*two.scene, "t.json").ok());
}

TEST(LoadScene2, KeyFormErrorsAreReportedTogetherWithTheirPlaces) {
  const auto errors = errors_of(R"({"animcurve": 2, "duration": 2, "time": "ticks", "channels": [
      {"name": "a", "keys": [{"t": 0, "v": 0, "interp": "linaer", "in": "smooth"},
                             {"t": 1, "v": "x", "tangent": "flat", "out": "flat"},
                             {"t": 2, "v": 1, "interp": "bezier", "ease": "in", "out": {"slope": 1, "width": -1}}],
       "smoothing": "on", "tension": 0.5}]})");
  std::set<std::string> pointers;
  for (const SceneError& e : errors) pointers.insert(e.pointer);
  EXPECT_EQ(pointers,
            (std::set<std::string>{"/time", "/channels/0/keys/0/interp", "/channels/0/keys/0/in",
                                   "/channels/0/keys/1/v", "/channels/0/keys/1/tangent",
                                   "/channels/0/keys/2/ease", "/channels/0/keys/2/out/width",
                                   "/channels/0/smoothing", "/channels/0/tension"}));
  for (const SceneError& e : errors) {
    if (e.pointer == "/channels/0/keys/0/interp") {
      EXPECT_NE(e.message.find("did you mean \"linear\"?"), std::string::npos) << e.message;
    }
  }
}

TEST(LoadScene2, TheBuilderReportsKeySemanticsUnderTheChannelsPointer) {
  const SceneLoad load = load_scene_text(scene2_with(R"({"name": "ok", "keys": [{"t": 0, "v": 0}]},
                     {"name": "bad", "keys": [{"t": 0, "v": 0, "v_in": 1}, {"t": 1, "v": 1},
                                              {"t": 0.5, "v": 1}]})"),
                                         "t.json");
  ASSERT_TRUE(load.ok()) << load.errors.at(0).format();
  const SceneChannels built = build_channels(*load.scene, "t.json");
  ASSERT_FALSE(built.ok());
  std::set<std::string> pointers;
  for (const SceneError& e : built.errors) pointers.insert(e.pointer);
  // v_in is found first; key order is checked once the keys themselves are valid.
  EXPECT_TRUE(pointers.count("/channels/1/keys/0/v_in")) << built.errors.at(0).format();
  for (const SceneError& e : built.errors) EXPECT_EQ(e.pointer.rfind("/channels/1/", 0), 0u);
}

TEST(LoadScene2, LinearExtrapolationOfKeyFormChannels) {
  // After the last key: flat after a held key, the line through the last two keys after a
  // linear one, otherwise the last key's out slope; before the first key likewise.
  const SceneLoad load = load_scene_text(scene2_with(R"(
      {"name": "held", "keys": [{"t": 0, "v": 1, "interp": "held"}, {"t": 1, "v": 3, "interp": "held"}],
       "pre": "linear", "post": "linear"},
      {"name": "linear", "keys": [{"t": 0, "v": 1, "interp": "linear"}, {"t": 1, "v": 3, "interp": "linear"}],
       "pre": "linear", "post": "linear"},
      {"name": "tangents", "keys": [{"t": 0, "v": 1, "in": {"slope": -4}, "out": {"slope": 0}},
                                    {"t": 1, "v": 3, "in": {"slope": 0}, "out": {"slope": 5}}],
       "pre": "linear", "post": "linear"})"),
                                         "t.json");
  ASSERT_TRUE(load.ok()) << load.errors.at(0).format();
  const SceneChannels built = build_channels(*load.scene, "t.json");
  ASSERT_TRUE(built.ok()) << built.errors.at(0).format();
  const Channel& held = built.channels.at(0);
  EXPECT_DOUBLE_EQ(held.value(-2.0), 1.0);
  EXPECT_DOUBLE_EQ(held.value(3.0), 3.0);
  const Channel& linear = built.channels.at(1);
  EXPECT_NEAR(linear.value(-2.0), 1.0 - 2.0 * 2.0, 1e-12);
  EXPECT_NEAR(linear.value(3.0), 3.0 + 2.0 * 2.0, 1e-12);
  const Channel& tangents = built.channels.at(2);
  EXPECT_NEAR(tangents.value(-2.0), 1.0 + (-4.0) * (-2.0), 1e-12);
  EXPECT_NEAR(tangents.value(3.0), 3.0 + 5.0 * 2.0, 1e-12);
}

// Every complete scene shown in docs/scene-format.md loads and builds.
TEST(SceneFormatDoc, EveryExampleSceneLoadsAndBuilds) {
  const std::string doc = read_file(std::string(ANIMCURVE_SOURCE_DIR) + "/docs/scene-format.md");
  ASSERT_FALSE(doc.empty());
  std::size_t examples = 0;
  for (std::size_t at = doc.find("```json\n"); at != std::string::npos;
       at = doc.find("```json\n", at + 1)) {
    const std::size_t begin = at + 8;
    const std::size_t end = doc.find("```", begin);
    ASSERT_NE(end, std::string::npos);
    const std::string block = doc.substr(begin, end - begin);
    if (!nlohmann::json::accept(block)) continue;  // fragments
    const nlohmann::json j = nlohmann::json::parse(block);
    if (!j.is_object() || !j.contains("animcurve")) continue;
    ++examples;
    const std::size_t line =
        static_cast<std::size_t>(
            std::count(doc.begin(), doc.begin() + static_cast<std::ptrdiff_t>(at), '\n')) +
        1;
    SCOPED_TRACE("the example at docs/scene-format.md:" + std::to_string(line));
    const SceneLoad load = load_scene_text(block, "doc.json");
    ASSERT_TRUE(load.ok()) << load.errors.at(0).format();
    const SceneChannels built = build_channels(*load.scene, "doc.json");
    EXPECT_TRUE(built.ok()) << (built.ok() ? "" : built.errors.at(0).format());
  }
  EXPECT_GE(examples, 3u);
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

std::set<std::string> enum_of(const nlohmann::json& j) {
  std::set<std::string> out;
  for (const auto& v : j.at("enum")) out.insert(v.get<std::string>());
  return out;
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
  nlohmann::json versions = nlohmann::json::array();
  for (const int v : kSceneVersions) versions.push_back(v);
  EXPECT_EQ(schema.at("properties").at("animcurve").at("enum"), versions);
  EXPECT_EQ(enum_of(schema.at("properties").at("time")),
            (std::set<std::string>{"seconds", "frames"}));

  // A channel: the members of both forms, then exactly one of curve + points or keys.
  const nlohmann::json& defs = schema.at("$defs");
  const nlohmann::json& channel = defs.at("channel");
  EXPECT_EQ(channel.at("additionalProperties"), false);
  EXPECT_EQ(keys_of(channel.at("properties")), names(kChannelMembers));
  EXPECT_EQ(channel.at("required"), nlohmann::json({"name"}));
  ASSERT_EQ(channel.at("oneOf").size(), 2u);
  EXPECT_EQ(channel.at("oneOf")[0].at("required"), nlohmann::json({"curve", "points"}));
  EXPECT_EQ(channel.at("oneOf")[1].at("required"), nlohmann::json({"keys"}));
  EXPECT_EQ(channel.at("properties").at("keys").at("items").at("$ref"), "#/$defs/key");

  const nlohmann::json& key = defs.at("key");
  EXPECT_EQ(key.at("additionalProperties"), false);
  EXPECT_EQ(keys_of(key.at("properties")), names(kKeyMembers));
  EXPECT_EQ(key.at("required"), nlohmann::json({"t", "v"}));
  for (const char* side : {"tangent", "in", "out"}) {
    EXPECT_EQ(key.at("properties").at(side).at("$ref"), "#/$defs/tangent") << side;
  }
  const nlohmann::json& explicit_tangent = defs.at("explicit_tangent");
  EXPECT_EQ(explicit_tangent.at("additionalProperties"), false);
  EXPECT_EQ(keys_of(explicit_tangent.at("properties")), names(kTangentMembers));
  EXPECT_EQ(explicit_tangent.at("required"), nlohmann::json({"slope"}));

  EXPECT_EQ(enum_of(channel.at("properties").at("curve")), names(kCurveNames));
  EXPECT_EQ(enum_of(defs.at("extrapolation")), names(kExtrapolationNames));
  EXPECT_EQ(enum_of(channel.at("properties").at("regression")), names(kRegressionNames));
  EXPECT_EQ(enum_of(channel.at("properties").at("smoothing")), names(kSmoothingNames));
  EXPECT_EQ(enum_of(key.at("properties").at("interp")), names(kInterpNames));
  EXPECT_EQ(enum_of(key.at("properties").at("ease")), names(kEaseNames));
  // The rule names a file may use: every rule but "given" (an explicit tangent is an object),
  // and Blender's "vector" for linear.
  std::set<std::string> rules = names(kTangentRuleNames);
  rules.erase("given");
  rules.insert("vector");
  const nlohmann::json& tangent = defs.at("tangent");
  ASSERT_EQ(tangent.at("oneOf").size(), 2u);
  EXPECT_EQ(enum_of(tangent.at("oneOf")[0]), rules);
  EXPECT_EQ(tangent.at("oneOf")[1].at("$ref"), "#/$defs/explicit_tangent");
  // The easing-only members name exactly the easing interpolations.
  std::set<std::string> easing;
  for (std::size_t i = 0; i < std::size(kInterpNames); ++i) {
    if (is_easing(static_cast<Interp>(i))) easing.insert(std::string(kInterpNames[i]));
  }
  bool found = false;
  for (const auto& rule : key.at("allOf")) {
    if (rule.at("if").contains("properties") &&
        rule.at("if").at("properties").at("interp").contains("enum")) {
      EXPECT_EQ(enum_of(rule.at("if").at("properties").at("interp")), easing);
      found = true;
    }
  }
  EXPECT_TRUE(found);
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
  used.insert("time");
  EXPECT_EQ(used, names(kSceneMembers));
  used = keys_of(j["channels"][0]);
  used.insert("slopes");
  used.insert("keys");
  used.insert("smoothing");
  used.insert("type");  // key-form channels only: format 2 below
  EXPECT_EQ(used, names(kChannelMembers));
  const SceneLoad load = load_scene_text(all, "t.json");
  EXPECT_TRUE(load.ok()) << load.errors.at(0).format();

  // Format 2: every scene, channel, key and tangent member.
  const std::string all2 = R"({"animcurve": 2, "name": "n", "duration": 1, "fps": 24, "loop": false,
    "time": "frames", "extras": null, "channels": [
      {"name": "k", "type": "float", "keys": [
         {"t": 0, "v": 0, "interp": "elastic", "ease": "out", "amplitude": 1, "period": 3,
          "in": "flat", "out": {"slope": 1, "width": 2}},
         {"t": 12, "v": 1, "v_in": 2, "interp": "back", "back": 1, "tangent": "auto"},
         {"t": 20, "v": 0}],
       "wrap": false, "pre": "linear", "post": "hold", "smoothing": "none", "regression": "error"}]})";
  const nlohmann::json j2 = nlohmann::json::parse(all2);
  EXPECT_EQ(keys_of(j2), names(kSceneMembers));
  std::set<std::string> key_members;
  for (const auto& k : j2["channels"][0]["keys"]) {
    const std::set<std::string> m = keys_of(k);
    key_members.insert(m.begin(), m.end());
  }
  EXPECT_EQ(key_members, names(kKeyMembers));
  EXPECT_EQ(keys_of(j2["channels"][0]["keys"][0]["out"]), names(kTangentMembers));
  const SceneLoad load2 = load_scene_text(all2, "t.json");
  ASSERT_TRUE(load2.ok()) << load2.errors.at(0).format();
  EXPECT_TRUE(build_channels(*load2.scene, "t.json").ok());

  for (const std::string extra : {"Duration", "channel", "version", "x"}) {
    const auto errors =
        errors_of(R"({"animcurve": 1, "duration": 1, "channels": [], ")" + extra + R"(": 1})");
    ASSERT_EQ(errors.size(), 1u) << extra;
    EXPECT_EQ(errors[0].pointer, "/" + extra);
  }
  // Unknown members of a key and of a tangent.
  for (const std::string extra : {"value", "time", "slope", "Interp"}) {
    const auto errors = errors_of(
        scene2_with(R"({"name": "a", "keys": [{"t": 0, "v": 0, ")" + extra + R"(": 1}]})"));
    ASSERT_EQ(errors.size(), 1u) << extra;
    EXPECT_EQ(errors[0].pointer, "/channels/0/keys/0/" + extra);
  }
  for (const std::string extra : {"Slope", "t", "v", "rule"}) {
    const auto errors =
        errors_of(scene2_with(R"({"name": "a", "keys": [{"t": 0, "v": 0, "out": {"slope": 0, ")" +
                              extra + R"(": 1}}]})"));
    ASSERT_EQ(errors.size(), 1u) << extra;
    EXPECT_EQ(errors[0].pointer, "/channels/0/keys/0/out/" + extra);
  }
}

}  // namespace
}  // namespace animcurve
