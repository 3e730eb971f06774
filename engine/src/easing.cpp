// Robert Penner's easing equations in the form Blender's F-curves evaluate them (BLI_easing),
// with analytic first and second derivatives.
//
// Every family but elastic is written as an "in" curve g on the unit interval (g(0) = 0,
// g(1) = 1) with g′ and g″; the sides follow from it as Blender's equations do:
//   out(u)    = 1 − g(1 − u)
//   in-out(u) = g(2u)/2 for u < ½, 1 − g(2 − 2u)/2 after
// (bounce is defined the other way round: Blender's primary curve is bounce-out, and
// bounce-in(u) = 1 − out(1 − u)). Back's in-out uses the overshoot × 1.525, expo subtracts
// 2^−10 and rescales so that it reaches both ends, as Blender does.
//
// Elastic follows Blender's rules for its parameters: a period ≤ 0 means 0.3·duration
// (0.45·duration for in-out); when the amplitude is 0 or smaller than |change| the curve
// swings with amplitude |change| (phase shift period/4) and its swing is scaled by
// amplitude/|change|, blended back to full swing within period/4 of the point where the
// curve settles; otherwise the phase shift is period/(2π)·asin(change/amplitude).
#include <animcurve/engine/easing.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace animcurve {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kLn2 = std::numbers::ln2;

// g, g′, g″ of an "in" curve at u.
struct Unit {
  double g = 0.0, g1 = 0.0, g2 = 0.0;
};

Unit power_in(double u, int n) {
  // u^n, n ≥ 2
  const double p2 = std::pow(u, n - 2);
  return {p2 * u * u, n * p2 * u, n * (n - 1) * p2};
}

Unit sine_in(double u) {
  const double a = u * kPi / 2.0;
  return {1.0 - std::cos(a), std::sin(a) * kPi / 2.0, std::cos(a) * kPi * kPi / 4.0};
}

Unit circ_in(double u) {
  // 1 − √(1 − u²); the slope grows without bound at u = 1: the root is floored so the
  // derivatives stay finite there.
  const double r2 = std::max(1.0 - u * u, 1e-24);
  const double r = std::sqrt(r2);
  return {1.0 - std::sqrt(std::max(1.0 - u * u, 0.0)), u / r, 1.0 / (r2 * r)};
}

Unit back_in(double u, double s) {
  // u²((s + 1)u − s)
  return {u * u * ((s + 1.0) * u - s), 3.0 * (s + 1.0) * u * u - 2.0 * s * u,
          6.0 * (s + 1.0) * u - 2.0 * s};
}

constexpr double kExpoMin = 0.0009765625;  // 2^−10
constexpr double kExpoScale = 1.0 / (1.0 - kExpoMin);

Unit expo_in(double u) {
  // (2^(10(u − 1)) − 2^−10) / (1 − 2^−10)
  const double e = std::exp2(10.0 * (u - 1.0));
  const double k = 10.0 * kLn2;
  return {(e - kExpoMin) * kExpoScale, e * k * kExpoScale, e * k * k * kExpoScale};
}

Unit bounce_out(double u) {
  constexpr double k = 7.5625;
  double w = u, c = 0.0;
  if (u < 1.0 / 2.75) {
    w = u;
  } else if (u < 2.0 / 2.75) {
    w = u - 1.5 / 2.75;
    c = 0.75;
  } else if (u < 2.5 / 2.75) {
    w = u - 2.25 / 2.75;
    c = 0.9375;
  } else {
    w = u - 2.625 / 2.75;
    c = 0.984375;
  }
  return {k * w * w + c, 2.0 * k * w, 2.0 * k};
}

Unit bounce_in(double u) {
  const Unit o = bounce_out(1.0 - u);
  return {1.0 - o.g, o.g1, -o.g2};
}

Unit unit_in(EasingFunction f, double u, double back) {
  switch (f) {
    case EasingFunction::sine: return sine_in(u);
    case EasingFunction::quad: return power_in(u, 2);
    case EasingFunction::cubic: return power_in(u, 3);
    case EasingFunction::quart: return power_in(u, 4);
    case EasingFunction::quint: return power_in(u, 5);
    case EasingFunction::expo: return expo_in(u);
    case EasingFunction::circ: return circ_in(u);
    case EasingFunction::back: return back_in(u, back);
    case EasingFunction::bounce: return bounce_in(u);
    case EasingFunction::elastic: break;  // not a unit curve, see elastic()
  }
  return power_in(u, 2);
}

// The normalised curve v(u) on [0, 1] of the given side, with dv/du and d²v/du².
Unit unit_side(EasingFunction f, EasingSide side, double u, double back) {
  switch (side) {
    case EasingSide::in: return unit_in(f, u, back);
    case EasingSide::out: {
      const Unit a = unit_in(f, 1.0 - u, back);
      return {1.0 - a.g, a.g1, -a.g2};
    }
    case EasingSide::in_out: {
      const double s = f == EasingFunction::back ? back * 1.525 : back;
      if (u < 0.5) {
        const Unit a = unit_in(f, 2.0 * u, s);
        return {a.g / 2.0, a.g1, 2.0 * a.g2};
      }
      const Unit a = unit_in(f, 2.0 - 2.0 * u, s);
      return {1.0 - a.g / 2.0, a.g1, -2.0 * a.g2};
    }
  }
  return unit_in(f, u, back);
}

// Elastic: value = offset + K·f(t)·A·2^(10w)·sin(ω(w·d − s)), w linear in t with dw/dt = α.
EasingValue elastic(const Easing& e, double x, double begin, double change, double d) {
  const bool in_out = e.side == EasingSide::in_out;
  double period = e.period;
  if (!(period > 0.0) || !std::isfinite(period)) period = d * (in_out ? 0.45 : 0.3);
  double amplitude = std::isfinite(e.amplitude) ? e.amplitude : 0.8;

  double s = 0.0;
  bool blend = false;
  double blend_floor = 1.0;  // f where the blend zone ends
  if (amplitude == 0.0 || amplitude < std::abs(change)) {
    s = period / 4.0;
    if (change != 0.0) {
      blend = true;
      blend_floor = amplitude != 0.0 ? amplitude / std::abs(change) : 0.0;
    }
    amplitude = change;
  } else {
    s = period / (2.0 * kPi) * std::asin(std::clamp(change / amplitude, -1.0, 1.0));
  }

  const double u = x / d;
  double w = 0.0, alpha = 0.0, k = 1.0, offset = begin;
  switch (e.side) {
    case EasingSide::in: w = u - 1.0, alpha = 1.0 / d, k = -1.0, offset = begin; break;
    case EasingSide::out: w = -u, alpha = -1.0 / d, k = 1.0, offset = begin + change; break;
    case EasingSide::in_out:
      w = 2.0 * u - 1.0;
      if (w < 0.0) {
        alpha = 2.0 / d, k = -0.5, offset = begin;
      } else {
        w = -w, alpha = -2.0 / d, k = 0.5, offset = begin + change;
      }
      break;
  }

  // f and df/dt: the swing scale, linear in |w·d| inside the blend zone.
  double f = 1.0, f1 = 0.0;
  if (blend) {
    f = blend_floor;
    const double zone = std::abs(s);
    const double wd = w * d;
    if (std::abs(wd) < zone) {
      const double l = std::abs(wd) / zone;
      f = blend_floor * l + (1.0 - l);
      const double dl = (wd < 0.0 ? -1.0 : 1.0) * d * alpha / zone;
      f1 = (blend_floor - 1.0) * dl;
    }
  }

  const double omega = 2.0 * kPi / period;
  const double theta = omega * (w * d - s);
  const double ex = std::exp2(10.0 * w);
  const double sn = std::sin(theta), cs = std::cos(theta);
  const double beta = 10.0 * kLn2 * alpha;  // d(ln E)/dt
  const double gamma = omega * d * alpha;   // dθ/dt
  const double phi = ex * sn;
  const double phi1 = ex * (beta * sn + gamma * cs);
  const double phi2 = ex * ((beta * beta - gamma * gamma) * sn + 2.0 * beta * gamma * cs);

  const double ka = k * amplitude;
  return {offset + ka * f * phi, ka * (f1 * phi + f * phi1), ka * (2.0 * f1 * phi1 + f * phi2)};
}

}  // namespace

EasingValue evaluate_easing(const Easing& e, double x, double begin, double change,
                            double duration) {
  if (!(duration > 0.0) || !std::isfinite(duration)) {
    return {x > 0.0 ? begin + change : begin, 0.0, 0.0};
  }
  // The derivatives at and beyond the ends are the one-sided ones at the ends.
  const double xc = std::clamp(std::isnan(x) ? 0.0 : x, 0.0, duration);

  EasingValue r;
  if (e.function == EasingFunction::elastic) {
    r = elastic(e, xc, begin, change, duration);
  } else {
    const double back = std::isfinite(e.back) ? e.back : 1.70158;
    const Unit v = unit_side(e.function, e.side, xc / duration, back);
    r = {begin + change * v.g, change * v.g1 / duration, change * v.g2 / (duration * duration)};
  }
  if (!(x > 0.0)) r.value = begin;
  if (x >= duration) r.value = begin + change;
  return r;
}

}  // namespace animcurve
