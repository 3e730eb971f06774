// Fritsch–Carlson monotone slopes (F. N. Fritsch and R. E. Carlson, "Monotone Piecewise Cubic
// Interpolation", SIAM J. Numer. Anal. 17(2), 1980), the one rule behind the hermite curve's
// "slopes": "monotone" (build.cpp) and the key-form tangent rule `monotone` (tangents.cpp).
// Each caller walks its own keys (open, wrapped, with dual-valued keys and seams); the two
// steps of the rule are here. Internal to channels/.
#pragma once

#include <algorithm>
#include <cmath>
#include <optional>

#include "saturate.hpp"

namespace animcurve::detail {

// The starting slope of a key from the chord slopes on either side: their mean, 0 at a local
// extremum (chords of opposite signs or one flat), the one chord at an end. The mean is taken
// as a/2 + b/2, which cannot overflow.
inline double monotone_start(std::optional<double> prev_chord, std::optional<double> next_chord) {
  if (prev_chord && next_chord) {
    return *prev_chord * *next_chord <= 0.0 ? 0.0 : saturate(*prev_chord / 2.0 + *next_chord / 2.0);
  }
  return prev_chord ? *prev_chord : next_chord ? *next_chord : 0.0;
}

// The limiter on one segment of chord slope `delta`, whose start key leaves with slope `out`
// and end key arrives with slope `in`: both 0 on a flat chord; with α = out/δ, β = in/δ, both
// scaled by 3/√(α² + β²) where α² + β² > 9 (the region of monotone cubics); where α or β is
// beyond the double range, each is clamped to ±3 chords. Only ever shrinks the slopes toward
// 0, so limiting a later segment never undoes an earlier one. The new {out, in}, or nullopt
// where the segment is monotone already and keeps its slopes.
struct MonotoneEnds {
  double out, in;
};
inline std::optional<MonotoneEnds> monotone_limit(double delta, double out, double in) {
  if (delta == 0.0) return MonotoneEnds{0.0, 0.0};
  const double alpha = out / delta, beta = in / delta;
  const double norm = alpha * alpha + beta * beta;
  if (norm > 9.0 && std::isfinite(norm)) {
    const double tau = 3.0 / std::sqrt(norm);
    return MonotoneEnds{saturate(tau * alpha * delta), saturate(tau * beta * delta)};
  }
  if (!std::isfinite(norm)) {
    return MonotoneEnds{saturate(std::clamp(alpha, -3.0, 3.0) * delta),
                        saturate(std::clamp(beta, -3.0, 3.0) * delta)};
  }
  return std::nullopt;
}

}  // namespace animcurve::detail
