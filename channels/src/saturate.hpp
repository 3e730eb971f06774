// Arithmetic that stays finite, for the exact channel and the tangent rules: a result beyond
// the double range saturates at the largest finite double of its sign, and an undefined one
// (NaN: inf − inf, 0 · inf) is 0, so that no value, slope or time derivative built from finite
// input is infinite or NaN. Internal to channels/ (the Sampler's float saturation is its own,
// to float's range).
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>

namespace animcurve::detail {

inline double saturate(double x) {
  constexpr double kMax = std::numeric_limits<double>::max();
  return std::isnan(x) ? 0.0 : std::clamp(x, -kMax, kMax);
}

// The slope dv / dt of a chord, saturated; flat for an empty interval (dt ≤ 0).
inline double chord(double dv, double dt) { return dt > 0.0 ? saturate(dv / dt) : 0.0; }

}  // namespace animcurve::detail
