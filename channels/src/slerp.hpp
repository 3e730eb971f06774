// One component of a quaternion slerp segment (docs/channels.md, "Tracks"), shared by the exact
// evaluation (channel.cpp) and the Sampler's fitter (sampler/compile.cpp).
#pragma once

#include <algorithm>
#include <cmath>

namespace animcurve::detail {

// sin(x)/x without dividing by ~0: the Taylor series where its first omitted term is below
// double's resolution.
inline double sinc(double x) {
  if (std::abs(x) < 1e-3) {
    const double x2 = x * x;
    return 1.0 - x2 / 6.0 * (1.0 - x2 / 20.0 * (1.0 - x2 / 42.0));
  }
  return std::sin(x) / x;
}

// sin(sΩ)/sin Ω for 0 ≤ s ≤ 1 and 0 ≤ Ω < π, written as s·sinc(sΩ)/sinc(Ω): s itself as
// Ω → 0 (the limit of slerp is the straight line), never a quotient of two vanishing sines.
inline double slerp_weight(double s, double arc) { return s * sinc(s * arc) / sinc(arc); }

struct SlerpValue {
  double value = 0.0;  // θ(s)
  double d1 = 0.0;     // dθ/ds
  double d2 = 0.0;     // d²θ/ds²
};

// θ(s) = (θ0 sin((1 − s)Ω) + θ1 sin(sΩ)) / sin Ω and its s-derivatives: exactly θ0 at s = 0 and
// θ1 at s = 1.
inline SlerpValue slerp_component(double theta0, double theta1, double arc, double s) {
  SlerpValue r;
  if (s <= 0.0)
    r.value = theta0;
  else if (s >= 1.0)
    r.value = theta1;
  else
    r.value = theta0 * slerp_weight(1.0 - s, arc) + theta1 * slerp_weight(s, arc);
  // dθ/ds = Ω (θ1 cos(sΩ) − θ0 cos((1 − s)Ω)) / sin Ω = (…) / sinc(Ω); d²θ/ds² = −Ω² θ.
  const double c = std::clamp(s, 0.0, 1.0);
  r.d1 = (theta1 * std::cos(c * arc) - theta0 * std::cos((1.0 - c) * arc)) / sinc(arc);
  r.d2 = -arc * arc * r.value;
  return r;
}

}  // namespace animcurve::detail
