// The frame list of a playback range: the times start + k/fps from start to end, both included,
// as `animcurve eval` prints them and Python's Scene.frames returns them.
#pragma once

#include <vector>

namespace animcurve {

// The most frames a caller lists at once: more is a mistyped fps or range, refused with an
// error (minutes of output, gigabytes of memory) rather than listed.
inline constexpr double kMaxFrames = 1e7;

// How many frames k/fps (k = 0, 1, …) lie in [start, end]: floor((end − start)·fps) + 1, with end
// counting as a frame when (end − start)·fps falls short of a whole number only by rounding —
// 1e-9 of the span, but never more than a thousandth of a frame. A double: a range may hold more
// frames than any integer. For finite start ≤ end and fps > 0.
double frame_count(double start, double end, double fps);

// The frames start + k/fps for k < frame_count(start, end, fps). The caller refuses a count above
// kMaxFrames first.
std::vector<double> frame_times(double start, double end, double fps);

}  // namespace animcurve
