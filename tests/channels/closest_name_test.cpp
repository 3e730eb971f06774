// closest_name, the "did you mean" of every name the scene format and the command take: one edit
// (an insertion, a deletion, a substitution, or two neighbouring letters swapped) for names of up
// to five letters, two from six letters on; case-insensitive; nothing when nothing is that near.
#include <string_view>
#include <vector>

#include <gtest/gtest.h>

#include <animcurve/channels/channel_spec.hpp>

namespace animcurve {
namespace {

TEST(ClosestName, OneEditOrOneSwapOfNeighboursIsNear) {
  const std::vector<std::string_view> names = {"--fps", "--start", "--end", "--times"};
  EXPECT_EQ(closest_name("--fsp", names), "--fps");   // swapped neighbours
  EXPECT_EQ(closest_name("--fp", names), "--fps");    // a letter missing
  EXPECT_EQ(closest_name("--fpss", names), "--fps");  // a letter too many
  EXPECT_EQ(closest_name("--fqs", names), "--fps");   // a letter replaced
  EXPECT_EQ(closest_name("--FPS", names), "--fps");   // case
  EXPECT_EQ(closest_name("--strat", names), "--start");
  EXPECT_EQ(closest_name("--tmies", names), "--times");
}

TEST(ClosestName, FarNamesGetNoGuess) {
  const std::vector<std::string_view> names = {"linear", "step", "bezier"};
  EXPECT_EQ(closest_name("spline", names), "");
  EXPECT_EQ(closest_name("", names), "");
  EXPECT_EQ(closest_name("xyzzy", names), "");
  // Two edits in a short name are too many ("stpe" is one swap from "step", "stqq" two edits).
  EXPECT_EQ(closest_name("stpe", names), "step");
  EXPECT_EQ(closest_name("stqq", names), "");
  // Two swaps in a long name are two edits: near enough from six letters on.
  EXPECT_EQ(closest_name("ebizer", names), "bezier");
}

}  // namespace
}  // namespace animcurve
