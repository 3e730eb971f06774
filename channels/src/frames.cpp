// The frame list (frames.hpp).
#include <algorithm>
#include <cmath>
#include <cstddef>

#include <animcurve/channels/frames.hpp>

namespace animcurve {

double frame_count(double start, double end, double fps) {
  const double span = (end - start) * fps;
  // The relative part absorbs the rounding of decimal inputs (end 1.1 at 10 fps is a span of
  // 10.999999999999998 frames, and 1.1 is a frame). It alone would grow with the span until an
  // end visibly short of a frame gains it: at 30 fps, end 166666.66653 s is 0.004 frames before
  // frame 5,000,000, inside 1e-9 of its span, yet no frame may lie past the end. The cap of a
  // thousandth of a frame keeps every listed frame within that of [start, end].
  const double tolerance = std::min(1e-9 * std::max(1.0, std::abs(span)), 1e-3);
  return std::floor(span + tolerance) + 1;
}

std::vector<double> frame_times(double start, double end, double fps) {
  // At most kMaxFrames, and none for input outside the contract (a NaN count).
  const double count = frame_count(start, end, fps);
  const std::size_t n = count >= 1 ? static_cast<std::size_t>(std::min(count, kMaxFrames)) : 0;
  std::vector<double> times;
  times.reserve(n);
  for (std::size_t k = 0; k < n; ++k) times.push_back(start + static_cast<double>(k) / fps);
  return times;
}

}  // namespace animcurve
