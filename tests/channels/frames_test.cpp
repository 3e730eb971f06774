// The frame list (frames.hpp): frames k/fps from start to end, both included, with end counted
// as a frame when it misses one by rounding only (1e-9 of the span, at most 1e-3 frames).
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include <animcurve/channels/frames.hpp>

namespace animcurve {
namespace {

TEST(Frames, BothEndsIncludedWhenTheEndIsAFrame) {
  EXPECT_EQ(frame_count(0, 2, 30), 61);
  EXPECT_EQ(frame_count(3, 3, 30), 1);      // one frame
  EXPECT_EQ(frame_count(0, 1.05, 10), 11);  // 1.05 is no frame: the last is 1.0
  EXPECT_EQ(frame_times(-1, -0.5, 4), (std::vector<double>{-1, -0.75, -0.5}));
}

TEST(Frames, AnEndMissedByRoundingIsAFrame) {
  // (4.1 − 0) · 30 is 122.99999999999999: 4.1 is frame 123 all the same.
  ASSERT_LT((4.1 - 0.0) * 30.0, 123.0);
  EXPECT_EQ(frame_count(0, 4.1, 30), 124);
  const std::vector<double> t = frame_times(0, 4.1, 30);
  ASSERT_EQ(t.size(), 124u);
  EXPECT_EQ(t.back(), 123 / 30.0);
}

TEST(Frames, ALongRangeGainsNoFramePastItsEnd) {
  // 166666.66653 s at 30 fps is 0.0041 frames short of frame 5,000,000: within 1e-9 of the
  // span (0.005 frames) but beyond the cap of a thousandth of a frame.
  const double end = 166666.66653;
  ASSERT_GT(5e6 - end * 30, 1e-3);
  ASSERT_LT(5e6 - end * 30, 1e-9 * end * 30);
  EXPECT_EQ(frame_count(0, end, 30), 5e6);
  // A thousandth of a frame short is still the frame.
  EXPECT_EQ(frame_count(0, (5e6 - 0.9e-3) / 30, 30), 5e6 + 1);
}

TEST(Frames, CountsBeyondTheLimitAreCountedNotListed) {
  EXPECT_EQ(frame_count(0, 2, 1e9), 2e9 + 1);
  EXPECT_EQ(frame_count(0, 1e300, 1e300), std::floor(1e300 * 1e300) + 1);  // inf + 1
  // frame_times is for counts its caller accepted; past kMaxFrames it lists kMaxFrames.
  EXPECT_EQ(frame_times(0, 2, 1e9).size(), static_cast<std::size_t>(kMaxFrames));
}

}  // namespace
}  // namespace animcurve
