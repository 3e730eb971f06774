// Tracks in the scene format: a key-form channel with "type" vec2, vec3, vec4 or quat loads as
// consecutive component specs NAME.x … plus a Track entry; every mismatch is a located error;
// save_scene writes a track back as one channel object, so load → save → load is the identity;
// build_channels locates a track's errors at the track's channel object in the file.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <string>
#include <vector>

#include <animcurve/io/scene.hpp>

namespace animcurve {
namespace {

SceneLoad load(const std::string& text, const LoadLimits& limits = {}) {
  return load_scene_text(text, "t.json", limits);
}

// A version-2 scene around the given channel objects.
std::string scene_with(const std::string& channels, const std::string& head = "") {
  return R"({"animcurve": 2, "duration": 2, "fps": 24, )" + head + R"("channels": [)" + channels +
         "]}";
}

std::vector<std::string> formatted(const std::vector<SceneError>& errors) {
  std::vector<std::string> out;
  for (const SceneError& e : errors) out.push_back(e.format());
  return out;
}

// The one error of a scene that does not load, formatted.
std::string only_error(const std::string& text) {
  const SceneLoad l = load(text);
  EXPECT_FALSE(l.ok());
  EXPECT_EQ(l.errors.size(), 1u) << ::testing::PrintToString(formatted(l.errors));
  return l.errors.empty() ? std::string() : l.errors[0].format();
}

bool has_error(const std::vector<SceneError>& errors, const std::string& pointer,
               const std::string& part) {
  for (const SceneError& e : errors) {
    if (e.pointer == pointer && e.message.find(part) != std::string::npos) return true;
  }
  return false;
}

const std::string kVec3 = R"({"name": "hips.translate", "type": "vec3", "keys": [
    {"t": 0, "v": [0, 1, 2], "interp": "linear"},
    {"t": 1, "v": [10, -1, 4], "v_in": [9, -1, 3], "interp": "bezier",
     "in": {"slope": [1, 2, 3], "width": 0.25}, "out": "flat"},
    {"t": 2, "v": [5, 5, 5], "tangent": "auto"}]})";

// ---- loading ------------------------------------------------------------------------------

TEST(TrackScene, AVec3TrackLoadsAsThreeConsecutiveComponentSpecs) {
  const SceneLoad l =
      load(scene_with(R"({"name": "before", "keys": [{"t": 0, "v": 7}]}, )" + kVec3 +
                      R"(, {"name": "after", "keys": [{"t": 0, "v": 8}]})"));
  ASSERT_TRUE(l.ok()) << ::testing::PrintToString(formatted(l.errors));
  const Scene& s = *l.scene;
  ASSERT_EQ(s.channels.size(), 5u);
  EXPECT_EQ(s.channels[0].name, "before");
  EXPECT_EQ(s.channels[1].name, "hips.translate.x");
  EXPECT_EQ(s.channels[2].name, "hips.translate.y");
  EXPECT_EQ(s.channels[3].name, "hips.translate.z");
  EXPECT_EQ(s.channels[4].name, "after");
  ASSERT_EQ(s.tracks.size(), 1u);
  EXPECT_EQ(s.tracks[0].name, "hips.translate");
  EXPECT_EQ(s.tracks[0].type, ValueType::vec3);
  EXPECT_EQ(s.tracks[0].first, 1u);

  const double v[3][3] = {{0, 1, 2}, {10, -1, 4}, {5, 5, 5}};
  const double v_in[3] = {9, -1, 3};
  const double slope_in[3] = {1, 2, 3};
  for (std::size_t c = 0; c < 3; ++c) {
    const ChannelSpec& spec = s.channels[1 + c];
    SCOPED_TRACE(spec.name);
    ASSERT_EQ(spec.keys.size(), 3u);
    for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(spec.keys[k].v, v[k][c]) << k;
    EXPECT_FALSE(spec.keys[0].v_in.has_value());
    ASSERT_TRUE(spec.keys[1].v_in.has_value());
    EXPECT_EQ(*spec.keys[1].v_in, v_in[c]);
    EXPECT_EQ(spec.keys[0].interp, Interp::linear);
    EXPECT_EQ(spec.keys[1].interp, Interp::bezier);
    EXPECT_EQ(spec.keys[1].in.rule, TangentRule::given);
    EXPECT_EQ(spec.keys[1].in.slope, slope_in[c]);
    ASSERT_TRUE(spec.keys[1].in.width.has_value());
    EXPECT_EQ(*spec.keys[1].in.width, 0.25);  // width stays one number, for every component
    EXPECT_EQ(spec.keys[1].out.rule, TangentRule::flat);
    EXPECT_EQ(spec.keys[2].in.rule, TangentRule::automatic);  // a rule applies to each one
    EXPECT_EQ(spec.keys[2].out.rule, TangentRule::automatic);
    EXPECT_EQ(spec.period, 2.0);
    EXPECT_EQ(spec.fps, 24.0);
  }
}

TEST(TrackScene, FloatIsTheDefaultTypeAndHasNoTrackEntry) {
  const SceneLoad l =
      load(scene_with(R"({"name": "a", "type": "float", "keys": [{"t": 0, "v": 1}]})"));
  ASSERT_TRUE(l.ok());
  ASSERT_EQ(l.scene->channels.size(), 1u);
  EXPECT_EQ(l.scene->channels[0].name, "a");
  EXPECT_TRUE(l.scene->tracks.empty());
}

TEST(TrackScene, EveryTypeHasItsComponentNames) {
  const SceneLoad l = load(scene_with(
      R"({"name": "p", "type": "vec2", "keys": [{"t": 0, "v": [1, 2]}]},
         {"name": "c", "type": "vec4", "keys": [{"t": 0, "v": [1, 2, 3, 4]}]},
         {"name": "r", "type": "quat", "keys": [{"t": 0, "v": [0, 0, 0, 1]}]})"));
  ASSERT_TRUE(l.ok()) << ::testing::PrintToString(formatted(l.errors));
  std::vector<std::string> names;
  for (const ChannelSpec& c : l.scene->channels) names.push_back(c.name);
  EXPECT_EQ(names, (std::vector<std::string>{"p.x", "p.y", "c.x", "c.y", "c.z", "c.w", "r.x", "r.y",
                                             "r.z", "r.w"}));
  ASSERT_EQ(l.scene->tracks.size(), 3u);
  EXPECT_EQ(l.scene->tracks[1].first, 2u);
  EXPECT_EQ(l.scene->tracks[2].first, 6u);
  EXPECT_EQ(l.scene->tracks[2].type, ValueType::quat);
  EXPECT_EQ(l.scene->channels[9].keys[0].v, 1.0);  // w is the fourth number, glTF's order
}

TEST(TrackScene, TimesInFramesApplyToTracksToo) {
  const SceneLoad l = load(scene_with(
      R"({"name": "p", "type": "vec2", "keys": [{"t": 12, "v": [1, 2],
          "out": {"slope": [3, 4], "width": 6}}, {"t": 36, "v": [0, 0]}]})",
      R"("time": "frames", )"));
  ASSERT_TRUE(l.ok()) << ::testing::PrintToString(formatted(l.errors));
  for (std::size_t c = 0; c < 2; ++c) {
    const Key& k = l.scene->channels[c].keys[0];
    EXPECT_EQ(k.t, 12.0 / 24.0);
    EXPECT_EQ(*k.out.width, 6.0 / 24.0);
    EXPECT_EQ(k.out.slope, c == 0 ? 3.0 : 4.0);  // slopes stay per second
  }
}

// ---- errors -------------------------------------------------------------------------------

TEST(TrackSceneErrors, ATypoGetsDidYouMean) {
  const std::string e = only_error(
      scene_with(R"({"name": "r", "type": "quatt", "keys": [{"t": 0, "v": [0, 0, 0, 1]}]})"));
  EXPECT_NE(e.find("t.json: /channels/0/type: \"type\" must be one of float, vec2, vec3, vec4, "
                   "quat, got \"quatt\"; did you mean \"quat\"?"),
            std::string::npos)
      << e;
}

TEST(TrackSceneErrors, AWrongNumberOfComponentsIsLocatedAtTheValue) {
  const std::string text = scene_with(
      R"({"name": "a", "keys": [{"t": 0, "v": 0}]}, {"name": "b", "keys": [{"t": 0, "v": 0}]},
         {"name": "p", "type": "vec3", "keys": [{"t": 0, "v": [0, 0, 0]}, {"t": 1, "v": [0, 0, 0]},
          {"t": 2, "v": [0, 0, 0]}, {"t": 3, "v": [1, 2]}]})");
  EXPECT_EQ(only_error(text), "t.json: /channels/2/keys/3/v: a vec3 key needs 3 numbers, got 2");
}

TEST(TrackSceneErrors, EveryMismatchOfATrackKeyIsLocated) {
  const SceneLoad l = load(scene_with(
      R"({"name": "p", "type": "vec2", "keys": [
           {"t": 0, "v": 5},
           {"t": 1, "v": [1, "x"], "v_in": [1, 2, 3]},
           {"t": 2, "v": [1, 2], "in": {"slope": 1}, "out": {"slope": [1, 2, 3]}},
           {"t": 3, "v": [1, 2], "tangent": {"slope": [1, 2], "width": -1}},
           {"t": 4}]},
         {"name": "q", "keys": [{"t": 0, "v": [1, 2]}]})"));
  ASSERT_FALSE(l.ok());
  const auto& e = l.errors;
  EXPECT_TRUE(
      has_error(e, "/channels/0/keys/0/v", "a vec2 key needs an array of 2 numbers, got 5"));
  EXPECT_TRUE(has_error(e, "/channels/0/keys/1/v/1", "must be a number, got \"x\""));
  EXPECT_TRUE(has_error(e, "/channels/0/keys/1/v_in", "a vec2 key needs 2 numbers, got 3"));
  EXPECT_TRUE(has_error(e, "/channels/0/keys/2/in/slope", "needs an array of 2 numbers, got 1"));
  EXPECT_TRUE(has_error(e, "/channels/0/keys/2/out/slope", "needs 2 numbers, got 3"));
  EXPECT_TRUE(has_error(e, "/channels/0/keys/3/tangent/width", "must be a number ≥ 0"));
  EXPECT_TRUE(has_error(e, "/channels/0/keys/4/v", "missing required member \"v\""));
  // A float channel's value is one number, as before.
  EXPECT_TRUE(has_error(e, "/channels/1/keys/0/v", "\"v\" must be a number"));
  EXPECT_EQ(e.size(), 8u) << ::testing::PrintToString(formatted(e));
}

TEST(TrackSceneErrors, TypeOnACurveChannelIsRefused) {
  EXPECT_EQ(only_error(scene_with(
                R"({"name": "a", "type": "vec2", "curve": "linear", "points": [[0, 0]]})")),
            "t.json: /channels/0/type: \"type\" applies only to key-form channels (\"keys\"); a "
            "curve channel is a float; remove it");
}

TEST(TrackSceneErrors, AQuaternionTrackHasNoLinearOrOffsetExtrapolation) {
  const SceneLoad l = load(scene_with(
      R"({"name": "r", "type": "quat", "keys": [{"t": 0, "v": [0, 0, 0, 1]}],
          "pre": "linear", "post": "cycle-offset"},
         {"name": "s", "type": "quat", "keys": [{"t": 0, "v": [0, 0, 0, 1]}],
          "pre": "cycle", "post": "oscillate"},
         {"name": "v", "type": "vec3", "keys": [{"t": 0, "v": [0, 0, 1]}], "pre": "linear"})"));
  ASSERT_FALSE(l.ok());
  EXPECT_TRUE(has_error(l.errors, "/channels/0/pre",
                        "of a quat track must be hold, cycle or oscillate, got \"linear\""));
  EXPECT_TRUE(has_error(l.errors, "/channels/0/post", "got \"cycle-offset\""));
  EXPECT_EQ(l.errors.size(), 2u) << ::testing::PrintToString(formatted(l.errors));
}

TEST(TrackSceneErrors, AScalarChannelNamedLikeAComponentCollides) {
  // The scalar after the track.
  const std::string after = scene_with(
      R"({"name": "m0", "keys": [{"t": 0, "v": 0}]}, {"name": "m1", "keys": [{"t": 0, "v": 0}]},
         {"name": "a", "type": "vec3", "keys": [{"t": 0, "v": [0, 0, 0]}]},
         {"name": "m3", "keys": [{"t": 0, "v": 0}]}, {"name": "m4", "keys": [{"t": 0, "v": 0}]},
         {"name": "a.x", "keys": [{"t": 0, "v": 0}]})");
  EXPECT_EQ(only_error(after),
            "t.json: /channels/5/name: \"a.x\" is also a component of the vec3 track \"a\" "
            "(/channels/2)");
  // The scalar before the track.
  const std::string before = scene_with(
      R"({"name": "a.y", "keys": [{"t": 0, "v": 0}]},
         {"name": "a", "type": "vec2", "keys": [{"t": 0, "v": [0, 0]}]})");
  EXPECT_EQ(only_error(before),
            "t.json: /channels/1/name: \"a.y\", a component of the vec2 track \"a\", is also the "
            "name of /channels/0");
  // A track and a scalar of the same name, and two tracks of one name.
  EXPECT_NE(only_error(scene_with(R"({"name": "a", "keys": [{"t": 0, "v": 0}]},
                                     {"name": "a", "type": "vec2", "keys": [{"t": 0, "v": [0, 0]}]})"))
                .find("/channels/1/name: duplicate channel name \"a\": /channels/0 has it already"),
            std::string::npos);
  // A track named like another track's component.
  EXPECT_EQ(only_error(scene_with(R"({"name": "a", "type": "vec2", "keys": [{"t": 0, "v": [0, 0]}]},
                                     {"name": "a.x", "type": "vec2", "keys": [{"t": 0, "v": [0, 0]}]})")),
            "t.json: /channels/1/name: \"a.x\" is also a component of the vec2 track \"a\" "
            "(/channels/0)");
  // Names that only look alike are fine.
  EXPECT_TRUE(load(scene_with(R"({"name": "a.xx", "keys": [{"t": 0, "v": 0}]},
                                 {"name": "a", "type": "vec2", "keys": [{"t": 0, "v": [0, 0]}]})"))
                  .ok());
}

TEST(TrackSceneErrors, TheChannelLimitCountsComponents) {
  LoadLimits limits;
  limits.max_channels = 4;
  const std::string track = R"({"name": "a", "type": "vec3", "keys": [{"t": 0, "v": [0, 0, 0]}]})";
  EXPECT_TRUE(
      load(scene_with(track + R"(, {"name": "b", "keys": [{"t": 0, "v": 0}]})"), limits).ok());
  const SceneLoad l = load(
      scene_with(track + R"(, {"name": "b", "type": "vec2", "keys": [{"t": 0, "v": [0, 0]}]})"),
      limits);
  ASSERT_FALSE(l.ok());
  ASSERT_EQ(l.errors.size(), 1u);
  EXPECT_EQ(l.errors[0].pointer, "/channels");
  EXPECT_NE(l.errors[0].message.find("exceed the limit of 4 (LoadLimits::max_channels; a track "
                                     "counts each component)"),
            std::string::npos);
}

// ---- building -----------------------------------------------------------------------------

TEST(TrackSceneBuild, ComponentsInterpolateAsTheirKeysSay) {
  const SceneLoad l = load(scene_with(R"({"name": "p", "type": "vec3", "keys": [
      {"t": 0, "v": [0, 1, 2], "interp": "linear"}, {"t": 2, "v": [4, -3, 2]}]})"));
  ASSERT_TRUE(l.ok());
  const SceneChannels built = build_channels(*l.scene, "t.json");
  ASSERT_TRUE(built.ok()) << ::testing::PrintToString(formatted(built.errors));
  ASSERT_EQ(built.channels.size(), 3u);
  const double a[3] = {0, 1, 2}, b[3] = {4, -3, 2};
  for (double t : {0.0, 0.25, 1.0, 1.5, 2.0}) {
    const glm::dvec4 v = evaluate_track(built.channels, l.scene->tracks[0], t);
    for (std::size_t c = 0; c < 3; ++c) {
      const double lerp = a[c] + (b[c] - a[c]) * t / 2.0;
      EXPECT_NEAR(built.channels[c].value(t), lerp, 1e-12) << c << " at " << t;
      EXPECT_NEAR(v[static_cast<glm::length_t>(c)], lerp, 1e-12) << c << " at " << t;
    }
  }
}

TEST(TrackSceneBuild, ATracksBuildErrorIsLocatedAtItsChannelObjectOnce) {
  // The track is channel object 1 (its components are specs 1..3); the scalar after it is
  // object 2 (spec 4).
  const SceneLoad l = load(scene_with(
      R"({"name": "a", "keys": [{"t": 0, "v": 0}]},
         {"name": "p", "type": "vec3", "keys": [{"t": 1, "v": [0, 0, 0]}, {"t": 0.5, "v": [1, 1, 1]}]},
         {"name": "b", "keys": [{"t": 1, "v": 0}, {"t": 0.5, "v": 1}]})"));
  ASSERT_TRUE(l.ok());
  const SceneChannels built = build_channels(*l.scene, "t.json");
  ASSERT_FALSE(built.ok());
  std::size_t at_track = 0, at_scalar = 0;
  for (const SceneError& e : built.errors) {
    at_track += e.pointer.rfind("/channels/1/keys/1", 0) == 0;
    at_scalar += e.pointer.rfind("/channels/2/keys/1", 0) == 0;
    EXPECT_EQ(e.pointer.rfind("/channels/3", 0), std::string::npos) << e.format();
    EXPECT_EQ(e.pointer.rfind("/channels/4", 0), std::string::npos) << e.format();
  }
  EXPECT_EQ(at_track, 1u) << ::testing::PrintToString(formatted(built.errors));
  EXPECT_EQ(at_scalar, 1u) << ::testing::PrintToString(formatted(built.errors));
}

TEST(TrackSceneBuild, AZeroLengthQuaternionIsLocatedAtItsChannelObject) {
  const SceneLoad l = load(scene_with(
      R"({"name": "a", "type": "vec2", "keys": [{"t": 0, "v": [0, 0]}]},
         {"name": "r", "type": "quat", "keys": [{"t": 0, "v": [0, 0, 0, 1], "interp": "linear"},
                                               {"t": 1, "v": [0, 0, 0, 0]}]})"));
  ASSERT_TRUE(l.ok());
  const SceneChannels built = build_channels(*l.scene, "t.json");
  ASSERT_FALSE(built.ok());
  EXPECT_EQ(built.errors[0].pointer.rfind("/channels/1/keys/1", 0), 0u)
      << ::testing::PrintToString(formatted(built.errors));
}

TEST(TrackSceneBuild, LoadChannelsCarriesTheTracks) {
  const std::string path = ::testing::TempDir() + "/track_scene_test.json";
  {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    ASSERT_NE(f, nullptr);
    const std::string text = scene_with(kVec3);
    std::fwrite(text.data(), 1, text.size(), f);
    std::fclose(f);
  }
  const LoadedChannels loaded = load_channels(path);
  ASSERT_TRUE(loaded.ok()) << ::testing::PrintToString(formatted(loaded.errors));
  ASSERT_EQ(loaded.tracks.size(), 1u);
  EXPECT_EQ(loaded.tracks[0].name, "hips.translate");
  EXPECT_EQ(loaded.channels.size(), 3u);
  EXPECT_EQ(loaded.index_of("hips.translate.z"), 2u);
  std::remove(path.c_str());
}

// ---- round trips --------------------------------------------------------------------------

bool same_bits(double a, double b) { return a == b && std::signbit(a) == std::signbit(b); }

void expect_same_tangent(const Tangent& a, const Tangent& b) {
  EXPECT_EQ(a.rule, b.rule);
  EXPECT_TRUE(same_bits(a.slope, b.slope)) << a.slope << " vs " << b.slope;
  EXPECT_EQ(a.width, b.width);
}

void expect_same_scene(const Scene& a, const Scene& b) {
  ASSERT_EQ(a.tracks.size(), b.tracks.size());
  for (std::size_t i = 0; i < a.tracks.size(); ++i) {
    EXPECT_EQ(a.tracks[i].name, b.tracks[i].name);
    EXPECT_EQ(a.tracks[i].type, b.tracks[i].type);
    EXPECT_EQ(a.tracks[i].first, b.tracks[i].first);
  }
  ASSERT_EQ(a.channels.size(), b.channels.size());
  for (std::size_t i = 0; i < a.channels.size(); ++i) {
    const ChannelSpec& x = a.channels[i];
    const ChannelSpec& y = b.channels[i];
    SCOPED_TRACE(x.name);
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.wrap, y.wrap);
    EXPECT_EQ(x.pre, y.pre);
    EXPECT_EQ(x.post, y.post);
    EXPECT_EQ(x.smoothing, y.smoothing);
    EXPECT_EQ(x.regression, y.regression);
    EXPECT_EQ(x.period, y.period);
    EXPECT_EQ(x.fps, y.fps);
    ASSERT_EQ(x.keys.size(), y.keys.size());
    for (std::size_t k = 0; k < x.keys.size(); ++k) {
      SCOPED_TRACE("key " + std::to_string(k));
      const Key& p = x.keys[k];
      const Key& q = y.keys[k];
      EXPECT_TRUE(same_bits(p.t, q.t));
      EXPECT_TRUE(same_bits(p.v, q.v)) << p.v << " vs " << q.v;
      EXPECT_EQ(p.v_in, q.v_in);
      EXPECT_EQ(p.interp, q.interp);
      EXPECT_EQ(p.ease, q.ease);
      EXPECT_EQ(p.back, q.back);
      EXPECT_EQ(p.amplitude, q.amplitude);
      EXPECT_EQ(p.period, q.period);
      expect_same_tangent(p.in, q.in);
      expect_same_tangent(p.out, q.out);
    }
  }
}

TEST(TrackSceneRoundTrip, EveryTypeWithEveryKindOfKeyComesBack) {
  const std::string text = scene_with(
      R"({"name": "s", "keys": [{"t": 0, "v": 1}, {"t": 1, "v": 2}]},
         {"name": "uv", "type": "vec2", "keys": [
           {"t": 0, "v": [0.1, -0.0], "interp": "held"},
           {"t": 0.5, "v": [1, 2], "v_in": [0.5, 2], "interp": "linear"},
           {"t": 1, "v": [3, 4], "interp": "hermite", "in": {"slope": [1, -1]}, "out": "spline"},
           {"t": 2, "v": [0, 0]}], "pre": "linear", "post": "cycle-offset"},
         {"name": "pos", "type": "vec3", "keys": [
           {"t": 0, "v": [1e-300, 1.2345678901234567e299, 0.30000000000000004],
            "interp": "back", "ease": "in-out", "back": 2.5, "tangent": "auto-ease"},
           {"t": 1, "v": [1, 2, 3], "interp": "elastic", "amplitude": 2, "period": 0.4,
            "in": {"slope": [1, 2, 3], "width": 0.1}, "out": {"slope": [0, 0.5, -7]}},
           {"t": 1.5, "v": [0, 0, 0], "interp": "bounce"},
           {"t": 1.75, "v": [2, 2, 2]}], "smoothing": "continuous-acceleration"},
         {"name": "col", "type": "vec4", "keys": [
           {"t": 0, "v": [0, 0.25, 0.5, 1], "interp": "sine", "ease": "out"},
           {"t": 1, "v": [1, 0.75, 0.5, 0], "v_in": [1, 0.75, 0.5, 0.25], "tangent": "monotone"}],
          "wrap": true},
         {"name": "rot", "type": "quat", "keys": [
           {"t": 0, "v": [0, 0, 0, 1], "interp": "linear"},
           {"t": 0.5, "v": [0, 0.7071067811865476, 0, 0.7071067811865476], "interp": "bezier",
            "out": {"slope": [0, 1, 0, -1], "width": 0.1}},
           {"t": 1, "v": [0, -1, 0, 0], "interp": "held"},
           {"t": 1.5, "v": [0, 0, 0.6, 0.8], "interp": "quad"},
           {"t": 2, "v": [0, 0, 0, 2]}], "pre": "cycle", "post": "oscillate",
          "regression": "contain"})");
  const SceneLoad first = load(text);
  ASSERT_TRUE(first.ok()) << ::testing::PrintToString(formatted(first.errors));
  ASSERT_EQ(first.scene->tracks.size(), 4u);
  const std::string saved = save_scene(*first.scene);
  const SceneLoad second = load_scene_text(saved, "saved.json");
  ASSERT_TRUE(second.ok()) << ::testing::PrintToString(formatted(second.errors)) << "\n" << saved;
  expect_same_scene(*first.scene, *second.scene);
  EXPECT_EQ(save_scene(*second.scene), saved);  // saving is a fixed point

  // One channel object per track, with its type and arrays.
  const nlohmann::json j = nlohmann::json::parse(saved);
  ASSERT_EQ(j.at("channels").size(), 5u);
  EXPECT_FALSE(j["channels"][0].contains("type"));
  EXPECT_EQ(j["channels"][1]["name"], "uv");
  EXPECT_EQ(j["channels"][1]["type"], "vec2");
  EXPECT_EQ(j["channels"][1]["keys"][1]["v_in"], nlohmann::json({0.5, 2}));
  EXPECT_EQ(j["channels"][2]["keys"][1]["in"]["slope"], nlohmann::json({1, 2, 3}));
  EXPECT_EQ(j["channels"][2]["keys"][1]["in"]["width"], 0.1);
  EXPECT_EQ(j["channels"][2]["keys"][1]["out"]["slope"], nlohmann::json({0, 0.5, -7}));
  EXPECT_EQ(j["channels"][4]["type"], "quat");
  EXPECT_EQ(j["channels"][4]["keys"][4]["v"], nlohmann::json({0, 0, 0, 2}));  // as stored
  EXPECT_EQ(j["channels"][4]["keys"][0]["interp"], "linear");

  // The built channels agree too.
  const SceneChannels a = build_channels(*first.scene, "a");
  const SceneChannels b = build_channels(*second.scene, "b");
  ASSERT_TRUE(a.ok()) << ::testing::PrintToString(formatted(a.errors));
  ASSERT_TRUE(b.ok());
  for (std::size_t i = 0; i < a.channels.size(); ++i) {
    for (double t = -1; t <= 3; t += 0.0625) {
      EXPECT_TRUE(same_bits(a.channels[i].value(t), b.channels[i].value(t)))
          << a.channels[i].name() << " at " << t;
    }
  }
}

TEST(TrackSceneRoundTrip, ASceneBuiltInCodeSavesItsTracks) {
  Scene s;
  s.version = 2;
  for (std::size_t c = 0; c < 3; ++c) {
    ChannelSpec spec;
    spec.name = component_name("arm", c);
    Key k0, k1;
    k0.t = 0;
    k0.v = static_cast<double>(c);
    k0.interp = Interp::linear;
    k1.t = 1;
    k1.v = 10.0 + static_cast<double>(c);
    spec.keys = {k0, k1};
    s.channels.push_back(spec);
  }
  s.tracks.push_back({"arm", ValueType::vec3, 0});
  const SceneLoad back = load_scene_text(save_scene(s), "saved.json");
  ASSERT_TRUE(back.ok()) << ::testing::PrintToString(formatted(back.errors));
  expect_same_scene(s, *back.scene);
}

}  // namespace
}  // namespace animcurve
