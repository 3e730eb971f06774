// Round trips: save_scene → load_scene_text gives back the same specs, bit for bit, and the
// channels built from both agree at many times — for random scenes of every curve type and
// option, for awkward doubles, and for every scene in samples/ and the bad-input suite's
// loadable files.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <random>
#include <set>
#include <sstream>
#include <string>

#include <animcurve/io/scene.hpp>

namespace animcurve {
namespace {

bool same_bits(double a, double b) { return a == b && std::signbit(a) == std::signbit(b); }

void expect_same_optional(const std::optional<double>& a, const std::optional<double>& b,
                          const char* what) {
  ASSERT_EQ(a.has_value(), b.has_value()) << what;
  if (a) {
    EXPECT_TRUE(same_bits(*a, *b)) << what << ": " << *a << " vs " << *b;
  }
}

void expect_same_tangent(const Tangent& a, const Tangent& b, const char* side) {
  EXPECT_EQ(a.rule, b.rule) << side;
  if (a.rule == TangentRule::given) {
    EXPECT_TRUE(same_bits(a.slope, b.slope)) << side << " slope " << a.slope << " vs " << b.slope;
    expect_same_optional(a.width, b.width, side);
  }
}

// The keys of two key-form specs: every member, bit for bit, the easing parameters on the
// interpolations they apply to.
void expect_same_keys(const ChannelSpec& x, const ChannelSpec& y) {
  ASSERT_EQ(x.keys.size(), y.keys.size());
  for (std::size_t k = 0; k < x.keys.size(); ++k) {
    SCOPED_TRACE("key " + std::to_string(k));
    const Key& a = x.keys[k];
    const Key& b = y.keys[k];
    EXPECT_TRUE(same_bits(a.t, b.t)) << a.t << " vs " << b.t;
    EXPECT_TRUE(same_bits(a.v, b.v)) << a.v << " vs " << b.v;
    expect_same_optional(a.v_in, b.v_in, "v_in");
    EXPECT_EQ(a.interp, b.interp);
    expect_same_tangent(a.in, b.in, "in");
    expect_same_tangent(a.out, b.out, "out");
    if (is_easing(a.interp)) {
      EXPECT_EQ(a.ease, b.ease);
    }
    if (a.interp == Interp::back) {
      EXPECT_TRUE(same_bits(a.back, b.back));
    }
    if (a.interp == Interp::elastic) {
      EXPECT_TRUE(same_bits(a.amplitude, b.amplitude));
      expect_same_optional(a.period, b.period, "period");
    }
  }
}

// The version a saved scene declares: 2 exactly when a channel has keys.
int version_by_content(const Scene& s) {
  for (const ChannelSpec& c : s.channels) {
    if (c.key_form()) return 2;
  }
  return 1;
}

void expect_same_specs(const Scene& a, const Scene& b) {
  EXPECT_EQ(version_by_content(a), b.version);
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.duration, b.duration);
  EXPECT_EQ(a.fps, b.fps);
  EXPECT_EQ(a.loop, b.loop);
  EXPECT_EQ(a.extras, b.extras);
  ASSERT_EQ(a.channels.size(), b.channels.size());
  for (std::size_t i = 0; i < a.channels.size(); ++i) {
    const ChannelSpec& x = a.channels[i];
    const ChannelSpec& y = b.channels[i];
    SCOPED_TRACE(x.name);
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.key_form(), y.key_form());
    if (!x.key_form()) {
      EXPECT_EQ(x.curve, y.curve);
    }
    ASSERT_EQ(x.points.size(), y.points.size());
    for (std::size_t k = 0; k < x.points.size(); ++k) {
      // Bit equality, so -0.0 stays -0.0.
      EXPECT_EQ(std::signbit(x.points[k].x), std::signbit(y.points[k].x));
      EXPECT_EQ(x.points[k], y.points[k]) << k;
    }
    expect_same_keys(x, y);
    if (x.key_form()) {
      EXPECT_EQ(x.smoothing, y.smoothing);
    }
    EXPECT_EQ(x.fps, y.fps);
    EXPECT_EQ(x.wrap, y.wrap);
    EXPECT_EQ(x.period, y.period);
    if (!x.wrap) {
      EXPECT_EQ(x.pre, y.pre);
      EXPECT_EQ(x.post, y.post);
    }
    if (!x.key_form() && x.curve == CurveType::catmull_rom) {
      EXPECT_EQ(x.tension, y.tension);
    }
    if (!x.key_form() && x.curve == CurveType::hermite) {
      EXPECT_EQ(x.slope_rule, y.slope_rule);
      ASSERT_EQ(x.slopes.size(), y.slopes.size());
      for (std::size_t k = 0; k < x.slopes.size(); ++k) {
        EXPECT_EQ(x.slopes[k].in, y.slopes[k].in);
        EXPECT_EQ(x.slopes[k].out, y.slopes[k].out);
      }
    }
    EXPECT_EQ(x.regression, y.regression);
  }
}

// The channels of both scenes give identical values, slopes and curvatures inside, at the
// ends and far outside the keyed range.
void expect_same_channels(const Scene& a, const Scene& b) {
  const SceneChannels ca = build_channels(a, "a");
  const SceneChannels cb = build_channels(b, "b");
  ASSERT_TRUE(ca.ok()) << ca.errors.at(0).format();
  ASSERT_TRUE(cb.ok()) << cb.errors.at(0).format();
  ASSERT_EQ(ca.channels.size(), cb.channels.size());
  for (std::size_t i = 0; i < ca.channels.size(); ++i) {
    const Channel& x = ca.channels[i];
    const Channel& y = cb.channels[i];
    const double span = std::max(1e-3, x.end() - x.start());
    for (int k = -300; k <= 1300; ++k) {
      const double t = x.start() + span * k / 1000.0;
      const Evaluation ex = x.evaluate(t);
      const Evaluation ey = y.evaluate(t);
      ASSERT_EQ(ex.value, ey.value) << x.name() << " at t = " << t;
      ASSERT_EQ(ex.slope, ey.slope) << x.name() << " at t = " << t;
      ASSERT_EQ(ex.curvature, ey.curvature) << x.name() << " at t = " << t;
    }
  }
}

std::set<std::string> keys_of_object(const nlohmann::json& object) {
  std::set<std::string> keys;
  for (const auto& item : object.items()) keys.insert(item.key());
  return keys;
}

Scene round_tripped(const Scene& scene) {
  const std::string text = save_scene(scene);
  const SceneLoad load = load_scene_text(text, "saved.json");
  EXPECT_TRUE(load.ok()) << (load.errors.empty() ? "" : load.errors[0].format()) << "\n" << text;
  return load.ok() ? *load.scene : Scene{};
}

// A random valid scene: every curve type, wrapped and open channels, every option.
Scene random_scene(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_real_distribution<double> value(-100.0, 100.0);
  Scene s;
  s.name = "random " + std::to_string(rng() % 1000);
  s.duration = 0.5 + 4.0 * unit(rng);
  s.fps = 12.0 + 108.0 * unit(rng);
  s.loop = rng() % 2 == 0;
  s.extras = nlohmann::json({{"seed", rng() % 100}, {"tags", {"a", unit(rng)}}}).dump();
  for (std::size_t c = 0; c < std::size(kCurveNames) * 3; ++c) {
    ChannelSpec spec;
    spec.name = "ch" + std::to_string(c) + (c % 4 == 0 ? ".θ \"quoted\"" : "");
    spec.curve = static_cast<CurveType>(c % std::size(kCurveNames));
    spec.wrap = rng() % 2 == 0;
    spec.period = s.duration;
    spec.fps = s.fps;
    const std::size_t n = 1 + rng() % 9;
    // Strictly increasing t within one period, every point a key or a handle.
    double t = -0.3 + 0.6 * unit(rng);
    const double step = 0.95 * s.duration / static_cast<double>(n);
    for (std::size_t k = 0; k < n; ++k) {
      spec.points.emplace_back(t, value(rng));
      t += step * (0.2 + 0.8 * unit(rng));
    }
    if (!spec.wrap) {
      spec.pre = static_cast<Extrapolation>(rng() % std::size(kExtrapolationNames));
      spec.post = static_cast<Extrapolation>(rng() % std::size(kExtrapolationNames));
    }
    spec.regression = static_cast<RegressionMode>(rng() % 3);  // not "error": random handles
    if (spec.curve == CurveType::catmull_rom) spec.tension = unit(rng);
    if (spec.curve == CurveType::hermite) {
      spec.slope_rule = static_cast<SlopeRule>(rng() % 3);
      if (spec.slope_rule == SlopeRule::given) {
        for (std::size_t k = 0; k < n; ++k) {
          const double in = value(rng);
          spec.slopes.push_back({in, rng() % 2 == 0 ? in : value(rng)});
        }
      }
    }
    s.channels.push_back(std::move(spec));
  }
  return s;
}

TEST(RoundTrip, RandomScenesOfEveryCurveTypeAndOption) {
  std::mt19937_64 rng(20240611);
  for (int i = 0; i < 25; ++i) {
    SCOPED_TRACE("scene " + std::to_string(i));
    const Scene scene = random_scene(rng);
    const Scene back = round_tripped(scene);
    expect_same_specs(scene, back);
    expect_same_channels(scene, back);
    // Saving is a fixed point.
    EXPECT_EQ(save_scene(back), save_scene(scene));
  }
}

TEST(RoundTrip, AwkwardDoublesComeBackBitForBit) {
  Scene s;
  s.duration = 0.1 + 0.2;  // 0.30000000000000004
  s.fps = 29.97;
  ChannelSpec c;
  c.name = "awkward";
  c.curve = CurveType::linear;
  c.period = s.duration;
  c.fps = s.fps;
  c.points = {{-0.0, std::numeric_limits<double>::denorm_min()},
              {1e-300, std::numeric_limits<double>::max()},
              {1.0 / 3.0, -std::numeric_limits<double>::max()},
              {std::nextafter(1.0, 2.0), 123456789.123456789}};
  s.channels.push_back(c);
  expect_same_specs(s, round_tripped(s));
}

// A random tangent: every rule, or an explicit one with and without a width.
Tangent random_tangent(std::mt19937_64& rng, double interval) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  Tangent t;
  const std::size_t choice = rng() % (std::size(kTangentRuleNames) + 1);
  if (choice < std::size(kTangentRuleNames)) {
    t.rule = static_cast<TangentRule>(choice);
  } else {
    t.rule = TangentRule::given;  // twice as often: with and without a width
  }
  if (t.rule == TangentRule::given) {
    t.slope = -50.0 + 100.0 * unit(rng);
    if (rng() % 2 == 0) t.width = interval * 0.6 * unit(rng);
  }
  return t;
}

// A random key-form scene: every interpolation, tangent rule and easing option, explicit
// tangents, dual values, wrapped and extrapolated channels, both smoothings, with or without a
// closing key.
Scene random_key_scene(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_real_distribution<double> value(-100.0, 100.0);
  Scene s;
  s.name = "keys " + std::to_string(rng() % 1000);
  s.duration = 0.5 + 4.0 * unit(rng);
  s.fps = 12.0 + 108.0 * unit(rng);
  s.loop = rng() % 2 == 0;
  if (rng() % 3 == 0) s.extras = R"({"tool":"test"})";
  for (std::size_t c = 0; c < std::size(kInterpNames) * 2; ++c) {
    ChannelSpec spec;
    spec.name = "keys" + std::to_string(c);
    spec.wrap = rng() % 2 == 0;
    spec.period = s.duration;
    spec.fps = s.fps;
    spec.smoothing = static_cast<Smoothing>(rng() % std::size(kSmoothingNames));
    spec.regression = static_cast<RegressionMode>(rng() % 3);
    if (!spec.wrap) {
      spec.pre = static_cast<Extrapolation>(rng() % std::size(kExtrapolationNames));
      spec.post = static_cast<Extrapolation>(rng() % std::size(kExtrapolationNames));
    }
    const std::size_t n = 1 + rng() % 7;
    double t = -0.3 + 0.6 * unit(rng);
    const double step = 0.95 * s.duration / static_cast<double>(n);
    for (std::size_t k = 0; k < n; ++k) {
      Key key;
      key.t = t;
      key.v = value(rng);
      // Every interpolation on every channel's first key in turn, random ones after it.
      key.interp = static_cast<Interp>(k == 0 ? c % std::size(kInterpNames)
                                              : rng() % std::size(kInterpNames));
      if ((k > 0 || spec.wrap) && rng() % 4 == 0) key.v_in = value(rng);
      key.in = random_tangent(rng, step);
      key.out = random_tangent(rng, step);
      if (is_easing(key.interp)) key.ease = static_cast<Ease>(rng() % std::size(kEaseNames));
      if (key.interp == Interp::back) key.back = 3.0 * unit(rng);
      if (key.interp == Interp::elastic) {
        key.amplitude = 2.0 * unit(rng);
        if (rng() % 2 == 0) key.period = 0.05 + unit(rng);
      }
      spec.keys.push_back(key);
      t += step * (0.2 + 0.8 * unit(rng));
    }
    // Sometimes a closing key: at exactly t_first + duration with the first value.
    if (spec.wrap && n > 1 && rng() % 3 == 0) {
      Key closing = spec.keys.front();
      closing.t = spec.keys.front().t + s.duration;
      closing.in = random_tangent(rng, step);
      spec.keys.push_back(closing);
    }
    s.channels.push_back(std::move(spec));
  }
  return s;
}

TEST(RoundTrip, RandomKeyFormScenesOfEveryInterpolationRuleAndOption) {
  std::mt19937_64 rng(20261216);
  for (int i = 0; i < 25; ++i) {
    SCOPED_TRACE("scene " + std::to_string(i));
    const Scene scene = random_key_scene(rng);
    const std::string text = save_scene(scene);
    EXPECT_EQ(nlohmann::json::parse(text).at("animcurve"), 2);
    const Scene back = round_tripped(scene);
    expect_same_specs(scene, back);
    expect_same_channels(scene, back);
    EXPECT_EQ(save_scene(back), text);
  }
}

TEST(RoundTrip, ScenesMixingCurveAndKeyFormChannels) {
  std::mt19937_64 rng(7);
  Scene curves = random_scene(rng);
  const Scene keys = random_key_scene(rng);
  Scene mixed = curves;
  mixed.channels.insert(mixed.channels.end(), keys.channels.begin(), keys.channels.end());
  for (ChannelSpec& c : mixed.channels) {
    c.period = mixed.duration;
    c.fps = mixed.fps;
    if (c.wrap && c.key_form()) {
      // Keys made for the other scene's duration may not fit in this one's period: open.
      c.wrap = false;
      c.keys.front().v_in.reset();
    }
  }
  const Scene back = round_tripped(mixed);
  expect_same_specs(mixed, back);
  expect_same_channels(mixed, back);
}

TEST(RoundTrip, SaveWritesVersion2ExactlyWhenAChannelHasKeys) {
  Scene s;
  s.duration = 2.0;
  s.version = 2;  // what was declared does not matter, the content does
  ChannelSpec curve;
  curve.name = "curve";
  curve.points = {{0, 0}, {1, 1}};
  curve.period = s.duration;
  s.channels.push_back(curve);
  nlohmann::json saved = nlohmann::json::parse(save_scene(s));
  EXPECT_EQ(saved.at("animcurve"), 1);
  EXPECT_FALSE(saved.contains("time"));

  Scene empty;
  empty.version = 2;
  EXPECT_EQ(nlohmann::json::parse(save_scene(empty)).at("animcurve"), 1);

  ChannelSpec keys;
  keys.name = "keys";
  keys.keys = {Key{}, Key{}};
  keys.keys[1].t = 1.0;
  keys.period = s.duration;
  s.channels.push_back(keys);
  s.version = 1;
  saved = nlohmann::json::parse(save_scene(s));
  EXPECT_EQ(saved.at("animcurve"), 2);
  EXPECT_FALSE(saved.contains("time"));  // key times are written in seconds
  // The curve channel is written as in version 1, the key-form one with every member.
  const nlohmann::json& c = saved.at("channels").at(0);
  EXPECT_EQ(keys_of_object(c), (std::set<std::string>{"name", "curve", "points", "wrap", "pre",
                                                      "post", "regression"}));
  const nlohmann::json& k = saved.at("channels").at(1);
  EXPECT_EQ(keys_of_object(k), (std::set<std::string>{"name", "keys", "wrap", "pre", "post",
                                                      "smoothing", "regression"}));
  EXPECT_EQ(keys_of_object(k.at("keys").at(0)),
            (std::set<std::string>{"t", "v", "interp", "in", "out"}));
  EXPECT_EQ(k.at("keys").at(0).at("interp"), "bezier");
  EXPECT_EQ(k.at("keys").at(0).at("in"), "auto-clamped");
}

TEST(RoundTrip, SavedKeysWriteTheMembersThatApply) {
  Scene s;
  s.duration = 2.0;
  ChannelSpec c;
  c.name = "a";
  c.period = s.duration;
  Key elastic;
  elastic.interp = Interp::elastic;
  elastic.ease = Ease::in_out;
  elastic.amplitude = 1.5;
  elastic.period = 0.25;
  elastic.out = {TangentRule::given, 2.0, 0.125};
  elastic.in = {TangentRule::given, -1.0, std::nullopt};
  Key back;
  back.t = 1.0;
  back.v_in = 4.0;
  back.interp = Interp::back;
  back.back = 2.0;
  back.in.rule = TangentRule::auto_ease;
  Key last;
  last.t = 1.5;
  last.interp = Interp::sine;
  c.keys = {elastic, back, last};
  s.channels.push_back(c);
  const nlohmann::json keys = nlohmann::json::parse(save_scene(s)).at("channels").at(0).at("keys");
  EXPECT_EQ(keys.at(0),
            nlohmann::json::parse(
                R"({"t": 0, "v": 0, "interp": "elastic", "ease": "in-out", "amplitude": 1.5,
                                "period": 0.25, "in": {"slope": -1}, "out": {"slope": 2, "width": 0.125}})"));
  EXPECT_EQ(keys.at(1),
            nlohmann::json::parse(
                R"({"t": 1, "v": 0, "v_in": 4, "interp": "back", "ease": "auto", "back": 2,
                                "in": "auto-ease", "out": "auto-clamped"})"));
  // An elastic key without a period keeps it unset (4.1 frames at the scene's fps).
  EXPECT_EQ(keys.at(2),
            nlohmann::json::parse(
                R"({"t": 1.5, "v": 0, "interp": "sine", "ease": "auto", "in": "auto-clamped",
                                "out": "auto-clamped"})"));
  expect_same_specs(s, round_tripped(s));
}

TEST(RoundTrip, AFramesSceneIsSavedInSecondsAndLoadsBackTheSame) {
  const SceneLoad load = load_scene_text(
      R"({"animcurve": 2, "duration": 4, "fps": 29.97, "time": "frames", "channels": [
           {"name": "a", "keys": [
              {"t": 3, "v": 1, "interp": "elastic", "period": 5, "out": {"slope": 2, "width": 7}},
              {"t": 23, "v": 0, "tangent": {"slope": 1, "width": 11}},
              {"t": 46, "v": 2}], "pre": "linear", "post": "cycle"}]})",
      "t.json");
  ASSERT_TRUE(load.ok()) << load.errors.at(0).format();
  const std::string text = save_scene(*load.scene);
  const nlohmann::json saved = nlohmann::json::parse(text);
  EXPECT_FALSE(saved.contains("time"));
  EXPECT_EQ(saved.at("channels").at(0).at("keys").at(1).at("t").get<double>(), 23.0 / 29.97);
  const Scene back = round_tripped(*load.scene);
  expect_same_specs(*load.scene, back);
  expect_same_channels(*load.scene, back);
}

TEST(RoundTrip, Version1ScenesAreSavedAsVersion1WithVersion1MembersOnly) {
  std::mt19937_64 rng(99);
  for (int i = 0; i < 5; ++i) {
    const Scene scene = random_scene(rng);
    const nlohmann::json saved = nlohmann::json::parse(save_scene(scene));
    EXPECT_EQ(saved.at("animcurve"), 1);
    EXPECT_FALSE(saved.contains("time"));
    for (const auto& c : saved.at("channels")) {
      EXPECT_FALSE(c.contains("keys"));
      EXPECT_FALSE(c.contains("smoothing"));
    }
    // A version-1 reader's view: the saved text loads with "animcurve": 1.
    const SceneLoad load = load_scene_text(save_scene(scene), "v1.json");
    ASSERT_TRUE(load.ok()) << load.errors.at(0).format();
    EXPECT_EQ(load.scene->version, 1);
  }
}

TEST(RoundTrip, TheLoaderResolvesDefaultsSoSavedScenesAreExplicit) {
  // "loop": true resolves the channel's "wrap"; the saved text states it.
  const SceneLoad load = load_scene_text(
      R"({"animcurve": 1, "duration": 2, "loop": true, "channels": [
           {"name": "a", "curve": "hermite", "points": [[0, 0], [1, 1]]}]})",
      "t.json");
  ASSERT_TRUE(load.ok());
  const std::string text = save_scene(*load.scene);
  const nlohmann::json saved = nlohmann::json::parse(text);
  const nlohmann::json& a = saved.at("channels").at(0);
  EXPECT_EQ(a.at("wrap"), true);
  EXPECT_FALSE(a.contains("pre"));  // "wrap": true with "pre" would be an error
  EXPECT_EQ(a.at("slopes"), "auto");
  EXPECT_EQ(a.at("regression"), "keep-ratio");
  EXPECT_FALSE(a.contains("tension"));  // not a catmull-rom channel
  EXPECT_EQ(saved.at("fps"), 30.0);
  EXPECT_FALSE(saved.contains("extras"));
}

// Every scene that loads — the samples and the bad-input suite's files whose problem is
// found only when building — round-trips.
TEST(RoundTrip, EveryLoadableSceneInTheRepository) {
  namespace fs = std::filesystem;
  std::size_t loaded = 0;
  for (const char* folder : {"/samples", "/tests/data/bad"}) {
    const fs::path dir = fs::path(ANIMCURVE_SOURCE_DIR + std::string(folder));
    if (!fs::exists(dir)) continue;
    for (const auto& entry : fs::directory_iterator(dir)) {
      if (entry.path().extension() != ".json" || entry.path().filename() == "expected.json") {
        continue;
      }
      const SceneLoad load = load_scene_file(entry.path().string());
      if (!load.ok()) continue;
      SCOPED_TRACE(entry.path().string());
      ++loaded;
      const Scene back = round_tripped(*load.scene);
      expect_same_specs(*load.scene, back);
      if (build_channels(*load.scene, "x").ok()) expect_same_channels(*load.scene, back);
    }
  }
  EXPECT_GE(loaded, 7u);  // at least the builder-checked bad files
}

}  // namespace
}  // namespace animcurve
