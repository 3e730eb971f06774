// The check's verdict (report.hpp, scene_findings), which `animcurve check` and the Python check
// both give: a loop fails where a channel pops, a strict check also where one kinks at the seam
// or was repaired; without a loop there is no seam to fail.
#include <optional>
#include <vector>

#include <gtest/gtest.h>

#include <animcurve/channels/channel.hpp>
#include <animcurve/channels/report.hpp>

#include "channel_builders.hpp"

namespace animcurve {
namespace {

using test_support::build;
using test_support::points_spec;

std::vector<Channel> one(const ChannelSpec& spec) { return {build(spec)}; }

TEST(SceneFindings, ALoopThatJumpsPopsAndFailsEvenWithoutStrict) {
  // 0 → 1 over the loop: at the seam the value falls back from 1 to 0.
  const auto channels = one(points_spec(CurveType::linear, {{0, 0}, {1, 1}}));
  const SceneFindings f = scene_findings(channels, {}, 1.0);
  ASSERT_EQ(f.channels.size(), 1u);
  ASSERT_TRUE(f.channels[0].seam);
  EXPECT_EQ(f.channels[0].seam->value_jump, -1.0);
  EXPECT_TRUE(f.channels[0].pops());
  EXPECT_FALSE(f.channels[0].kinks());
  EXPECT_TRUE(f.pops);
  EXPECT_FALSE(f.ok(false));
  EXPECT_FALSE(f.ok(true));
}

TEST(SceneFindings, AKinkFailsOnlyAStrictCheck) {
  // Up and down again: the value meets at the seam, the slope turns from −2 to 2.
  const auto channels = one(points_spec(CurveType::linear, {{0, 0}, {0.5, 1}, {1, 0}}));
  const SceneFindings f = scene_findings(channels, {}, 1.0);
  ASSERT_TRUE(f.channels[0].seam);
  EXPECT_EQ(f.channels[0].seam->continuity, Continuity::C0);
  EXPECT_TRUE(f.channels[0].kinks());
  EXPECT_FALSE(f.channels[0].pops());
  EXPECT_TRUE(f.ok(false));
  EXPECT_FALSE(f.ok(true));
}

TEST(SceneFindings, WithoutALoopThereIsNoSeamToFail) {
  const auto channels = one(points_spec(CurveType::linear, {{0, 0}, {1, 1}}));
  const SceneFindings f = scene_findings(channels, {}, std::nullopt);
  EXPECT_FALSE(f.channels[0].seam);
  EXPECT_FALSE(f.pops || f.kinks);
  EXPECT_TRUE(f.ok(true));
}

TEST(SceneFindings, ARepairFailsOnlyAStrictCheck) {
  // The handles cross in time (t runs 0, 2, −1, 1): the build repairs them.
  const auto channels = one(points_spec(CurveType::bezier, {{0, 0}, {2, 1}, {-1, 1}, {1, 0}}));
  ASSERT_FALSE(channels[0].repairs().empty());
  const SceneFindings f = scene_findings(channels, {}, std::nullopt);
  EXPECT_TRUE(f.repairs);
  EXPECT_TRUE(f.ok(false));
  EXPECT_FALSE(f.ok(true));
}

TEST(SceneFindings, ASmoothLoopPassesAStrictCheck) {
  const auto channels = one(points_spec(CurveType::linear, {{0, 2}, {1, 2}}));
  const SceneFindings f = scene_findings(channels, {}, 1.0);
  ASSERT_TRUE(f.channels[0].seam);
  EXPECT_FALSE(f.channels[0].pops() || f.channels[0].kinks());
  EXPECT_TRUE(f.ok(true));
}

}  // namespace
}  // namespace animcurve
