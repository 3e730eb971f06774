// A SamplerCursor's state (a detail header, not installed): per channel a copy of its current
// piece, read by the hot loops (kernels.hpp, Block) and kept by runtime.cpp. It lives behind the
// public cursor so that its layout can change without touching a caller's code.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace animcurve::detail {

struct CursorState {
  // Which sampler this cursor was made for (a serial number, never reused); any other cursor
  // is rebuilt on first use, so no cursor can make a sample wrong.
  std::uint64_t owner = 0;
  std::size_t count = 0;
  // The last time sampled, per call: forward playback predicts the next frame's time from it
  // and prefetches the pieces that frame will enter.
  double last_t = 0.0;
  double step = 0.0;
  // Per channel (internal order), a copy of its current piece, struct-of-arrays because the
  // hot loop streams every array in order and is vectorised across channels:
  // the piece answers for lo ≤ t < hi (±infinity at a channel's ends) …
  std::vector<double> lo, hi;
  // … with x = float(t − origin) · scale, origin = lo when scale > 0 and hi when scale < 0
  // (the piece before the keys runs backwards from the first key, so x stays ≥ 0) …
  std::vector<float> scale;
  // … and θ = c0 + c1·x + … + c7·x⁷ (kDegree = 7; unused ones zero): coefficient k of
  // channel i at c[k · count + i]; at the piece's end (x within two float ulps of 1) its
  // value there, end (NaN: the piece has no end).
  std::vector<float> c;
  std::vector<float> end;
  // Per channel: the index of that piece in the sampler's pieces (read on a miss only).
  std::vector<std::uint32_t> piece;
  // A channel repeating on a side holds, in a repetition, its piece on the window of times t that
  // map into it (lo, hi in t, the origin on the side x counts from), so that playback through a
  // repetition does not replay the time map every frame: per block of 64 channels, a bit per
  // channel in such a window, and a bit per channel whose repetition adds an offset to its
  // samples; per repeating channel, that offset.
  std::vector<std::uint64_t> windowed, offset_on;
  std::vector<double> offset;
  // Per channel (caller's order), scratch for normalising quaternion tracks in a subset.
  std::vector<float> norm;
};

}  // namespace animcurve::detail
