// Golden values from the real Blender (3.4.1): the F-curves of tests/data/blender/*.json were
// built and sampled in Blender by scripts/make-blender-fixtures; each file also holds the same
// curve as an animcurve scene. Loading that scene must give Blender's numbers: every sample
// (FCurve.evaluate, at and between the keys and beyond the ends) and every Bézier handle
// (Blender's automatic, vector and smoothed handles) of the segments that use them.
//
// Blender evaluates in single precision, so values agree to ~1e-6 of the channel's range; we
// allow 1e-5. Handle positions are compared in frames, to 2e-5 of the key time (at least
// 2e-5 frames), handle heights to 1e-5 of the channel's range.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <animcurve/channels/channel.hpp>
#include <animcurve/io/scene.hpp>

namespace animcurve {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

fs::path fixture_dir() { return fs::path(ANIMCURVE_SOURCE_DIR) / "tests" / "data" / "blender"; }

std::vector<std::string> fixture_names() {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(fixture_dir())) {
    if (entry.path().extension() == ".json") names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

json read_fixture(const std::string& name) {
  std::ifstream in(fixture_dir() / (name + ".json"));
  std::stringstream text;
  text << in.rdbuf();
  return json::parse(text.str());
}

struct Loaded {
  std::vector<Channel> channels;
  double fps = 24.0;
};

Loaded load(const json& fixture, const std::string& file) {
  Loaded out;
  const SceneLoad loaded = load_scene_text(fixture.at("scene").dump(), file);
  if (!loaded.ok()) {
    for (const SceneError& e : loaded.errors) ADD_FAILURE() << e.format();
    return out;
  }
  SceneChannels built = build_channels(*loaded.scene, file);
  for (const SceneError& e : built.errors) ADD_FAILURE() << e.format();
  out.channels = std::move(built.channels);
  out.fps = loaded.scene->fps;
  return out;
}

const Channel* find(const Loaded& l, const std::string& name) {
  for (const Channel& c : l.channels) {
    if (c.name() == name) return &c;
  }
  return nullptr;
}

double value_range(const json& samples) {
  double lo = samples.at(0).at(1).get<double>(), hi = lo;
  for (const json& s : samples) {
    lo = std::min(lo, s.at(1).get<double>());
    hi = std::max(hi, s.at(1).get<double>());
  }
  return std::max(1.0, hi - lo);
}

class BlenderFixture : public testing::TestWithParam<std::string> {};

TEST(BlenderFixtures, Present) {
  // auto_handles, easing, vector_handles, held, extrapolation, cyclic, cyclic_wrap,
  // explicit_handles
  EXPECT_GE(fixture_names().size(), 8u);
}

TEST_P(BlenderFixture, SamplesMatchBlender) {
  const json fixture = read_fixture(GetParam());
  ASSERT_EQ(fixture.at("blender").get<std::string>().rfind("3.4", 0), 0u);
  const Loaded loaded = load(fixture, GetParam() + ".json");
  ASSERT_EQ(loaded.channels.size(), fixture.at("samples").size());
  for (const auto& [name, samples] : fixture.at("samples").items()) {
    const Channel* c = find(loaded, name);
    ASSERT_NE(c, nullptr) << name;
    const double tol = 1e-5 * value_range(samples);
    double worst = 0.0, worst_frame = 0.0, want_there = 0.0, got_there = 0.0;
    for (const json& s : samples) {
      const double frame = s.at(0).get<double>(), want = s.at(1).get<double>();
      const double got = c->value(frame / loaded.fps);
      const double err = std::abs(got - want);
      if (!(err <= worst)) {
        worst = err, worst_frame = frame, want_there = want, got_there = got;
      }
    }
    EXPECT_LE(worst, tol) << GetParam() << " channel " << name << ": at frame " << worst_frame
                          << " Blender gives " << want_there << ", we give " << got_there << " ("
                          << samples.size() << " samples)";
  }
}

TEST_P(BlenderFixture, HandlesMatchBlender) {
  const json fixture = read_fixture(GetParam());
  const Loaded loaded = load(fixture, GetParam() + ".json");
  for (const auto& [name, handles] : fixture.at("handles").items()) {
    const Channel* c = find(loaded, name);
    ASSERT_NE(c, nullptr) << name;
    const double ytol = 1e-5 * value_range(fixture.at("samples").at(name));
    const std::size_t n = handles.size();
    const json* scene_keys = nullptr;
    for (const json& ch : fixture.at("scene").at("channels")) {
      if (ch.at("name") == name) scene_keys = &ch.at("keys");
    }
    ASSERT_NE(scene_keys, nullptr) << name;
    const json& keys = *scene_keys;
    ASSERT_EQ(keys.size(), n) << name;
    // A wrapped channel's last segment ends at the closing key, Blender's last key.
    std::size_t compared = 0;
    for (const Segment& s : c->segments()) {
      if (s.kind != SegmentKind::bezier) continue;
      const double t0 = s.t0() * loaded.fps;
      // the key this segment starts at: Blender's handles are listed per key
      std::size_t k = 0;
      while (k + 1 < keys.size() &&
             std::abs(keys.at(k).at("t").get<double>() - t0) >= 1e-6 * std::max(1.0, t0)) {
        ++k;
      }
      ASSERT_LT(k + 1, n) << name << ": no key at frame " << t0;
      const json& from = handles.at(k);
      const json& to = handles.at(k + 1);
      const glm::dvec2 v1 = s.bezier.v[1], v2 = s.bezier.v[2];
      const double want[4] = {from.at(2).get<double>(), from.at(3).get<double>(),
                              to.at(0).get<double>(), to.at(1).get<double>()};
      const double got[4] = {v1.x * loaded.fps, v1.y, v2.x * loaded.fps, v2.y};
      for (int i = 0; i < 4; i += 2) {
        const double xtol = 2e-5 * std::max(1.0, std::abs(want[i]));
        EXPECT_NEAR(got[i], want[i], xtol) << GetParam() << " " << name << " segment from key " << k
                                           << (i ? " in" : " out") << " handle frame";
        EXPECT_NEAR(got[i + 1], want[i + 1], ytol)
            << GetParam() << " " << name << " segment from key " << k << (i ? " in" : " out")
            << " handle value";
      }
      ++compared;
    }
    const bool any_bezier =
        std::any_of(c->segments().begin(), c->segments().end(),
                    [](const Segment& s) { return s.kind == SegmentKind::bezier; });
    EXPECT_EQ(compared > 0, any_bezier) << name;
  }
}

INSTANTIATE_TEST_SUITE_P(Blender, BlenderFixture, testing::ValuesIn(fixture_names()),
                         [](const testing::TestParamInfo<std::string>& info) {
                           return info.param;
                         });

}  // namespace
}  // namespace animcurve
