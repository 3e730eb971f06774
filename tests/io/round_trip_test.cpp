// Round trips: save_scene → load_scene_text gives back the same specs, bit for bit, and the
// channels built from both agree at many times — for random scenes of every curve type and
// option, for awkward doubles, and for every scene in samples/ and the bad-input suite's
// loadable files.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>

#include <animcurve/io/scene.hpp>

namespace animcurve {
namespace {

void expect_same_specs(const Scene& a, const Scene& b) {
  EXPECT_EQ(a.version, b.version);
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
    EXPECT_EQ(x.curve, y.curve);
    ASSERT_EQ(x.points.size(), y.points.size());
    for (std::size_t k = 0; k < x.points.size(); ++k) {
      // Bit equality, so -0.0 stays -0.0.
      EXPECT_EQ(std::signbit(x.points[k].x), std::signbit(y.points[k].x));
      EXPECT_EQ(x.points[k], y.points[k]) << k;
    }
    EXPECT_EQ(x.wrap, y.wrap);
    EXPECT_EQ(x.period, y.period);
    if (!x.wrap) {
      EXPECT_EQ(x.pre, y.pre);
      EXPECT_EQ(x.post, y.post);
    }
    if (x.curve == CurveType::catmull_rom) {
      EXPECT_EQ(x.tension, y.tension);
    }
    if (x.curve == CurveType::hermite) {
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

Scene round_tripped(const Scene& scene) {
  const std::string text = save_scene(scene);
  const SceneLoad load = load_scene_text(text, "saved.json");
  EXPECT_TRUE(load.ok()) << (load.errors.empty() ? "" : load.errors[0].format()) << "\n"
                         << text;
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
  s.extras = {{"seed", rng() % 100}, {"tags", {"a", unit(rng)}}};
  for (std::size_t c = 0; c < std::size(kCurveNames) * 3; ++c) {
    ChannelSpec spec;
    spec.name = "ch" + std::to_string(c) + (c % 4 == 0 ? ".θ \"quoted\"" : "");
    spec.curve = static_cast<CurveType>(c % std::size(kCurveNames));
    spec.wrap = rng() % 2 == 0;
    spec.period = s.duration;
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
  c.points = {{-0.0, std::numeric_limits<double>::denorm_min()},
              {1e-300, std::numeric_limits<double>::max()},
              {1.0 / 3.0, -std::numeric_limits<double>::max()},
              {std::nextafter(1.0, 2.0), 123456789.123456789}};
  s.channels.push_back(c);
  expect_same_specs(s, round_tripped(s));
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
