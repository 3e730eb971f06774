// A program using the library includes <animcurve/animcurve.hpp>: it gives what a program calls
// (loading, building, evaluating, sampling, exporting, the errors) and nothing more. It must
// not compile nlohmann-json (the scene format's JSON library is private to io's sources), nor
// the seed lecture's helpers, which only engine/ uses (<animcurve/engine/lecture.hpp>).
#include <animcurve/animcurve.hpp>

#if defined(NLOHMANN_JSON_VERSION_MAJOR) || defined(INCLUDE_NLOHMANN_JSON_HPP_)
#error "<animcurve/animcurve.hpp> pulls in nlohmann/json.hpp"
#endif

#include <gtest/gtest.h>

#include <string_view>

// The lecture's names are free here: each of these definitions would clash with a declaration
// of the same name that came through the umbrella header, and this file would not compile.
namespace animcurve {
struct PowerCubic {
  int not_from_the_umbrella = 0;
};
struct HermiteForm {
  int not_from_the_umbrella = 0;
};
struct DisplayOptions {
  int not_from_the_umbrella = 0;
};
constexpr std::string_view bezier_basis = "lecture.hpp";
constexpr std::string_view blending = "lecture.hpp";
constexpr std::string_view to_power = "lecture.hpp";
constexpr std::string_view display_bezier = "lecture.hpp";
}  // namespace animcurve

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
  const Sampler sampler = SamplerBuilder::build(built.channels);
  EXPECT_EQ(sampler.channel_count(), 1u);
}

TEST(UmbrellaHeader, GivesTheErrorsKindsAndTheCurveMathsAProgramCalls) {
  const SceneLoad bad = load_scene_text("{", "t.json");
  ASSERT_EQ(bad.errors.size(), 1u);
  EXPECT_EQ(to_string(bad.errors[0].kind), "syntax");
  // The segment every channel is reduced to, and its one inversion of t(u).
  const CubicBezier b{{glm::dvec2(0, 0), glm::dvec2(1, 1), glm::dvec2(2, 1), glm::dvec2(3, 0)}};
  EXPECT_EQ(solve_time(b, 1.5), 0.5);
  EXPECT_EQ(to_string(Continuity::C1), "C1");
  // The lecture's names defined above are this file's own.
  for (const std::string_view name : {bezier_basis, blending, to_power, display_bezier}) {
    EXPECT_EQ(name, "lecture.hpp");
  }
  EXPECT_EQ(DisplayOptions{}.not_from_the_umbrella, 0);
}

}  // namespace
}  // namespace animcurve
