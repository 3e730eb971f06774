// A program using the runtime includes <animcurve/animcurve.hpp> and must not compile
// nlohmann-json through it: the scene format's JSON library is private to io's sources.
#include <animcurve/animcurve.hpp>

#if defined(NLOHMANN_JSON_VERSION_MAJOR) || defined(INCLUDE_NLOHMANN_JSON_HPP_)
#error "<animcurve/animcurve.hpp> pulls in nlohmann/json.hpp"
#endif

#include <gtest/gtest.h>

namespace animcurve {
namespace {

TEST(UmbrellaHeader, LoadsAndSamplesWithoutTheJsonLibrary) {
  const SceneLoad load = load_scene_text(
      R"({"animcurve": 1, "duration": 1, "channels": [
          {"name": "a", "curve": "linear", "points": [[0, 0], [1, 2]]}]})",
      "t.json");
  ASSERT_TRUE(load.ok());
  const SceneChannels built = build_channels(*load.scene, "t.json");
  ASSERT_TRUE(built.ok());
  EXPECT_EQ(built.channels[0].value(0.5), 1.0);
}

}  // namespace
}  // namespace animcurve
