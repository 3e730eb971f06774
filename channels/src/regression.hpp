// Monotonic-time repair of one Bézier segment in the (t, θ) plane (internal to channels/).
#pragma once

#include <optional>
#include <vector>

#include <animcurve/channels/channel.hpp>

namespace animcurve::detail {

// Makes t(u) of `b` monotonic as `mode` says, moving the handles along their own directions.
// Appends what it did to `repairs` (segment index left 0: the caller sets it). Returns false
// when mode is `error` and the segment needed a repair (b is then left unchanged).
bool make_monotonic(CubicBezier& b, RegressionMode mode, std::vector<Repair>& repairs);

}  // namespace animcurve::detail
