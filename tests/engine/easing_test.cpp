// The easing equations against Robert Penner's closed forms in (t, b, c, d) form, written out
// here as his ActionScript gives them (with Blender's two changes: expo rescaled to reach both
// ends, elastic's swing scaled and blended when the amplitude is below |change|); derivatives
// against finite differences, exact ends, point symmetry of in-out.
#include <animcurve/engine/easing.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <initializer_list>
#include <numbers>
#include <string>
#include <vector>

namespace animcurve {
namespace {

constexpr double kPi = std::numbers::pi;

using F = EasingFunction;
using S = EasingSide;

constexpr F kFunctions[] = {F::sine, F::quad, F::cubic, F::quart,  F::quint,
                            F::expo, F::circ, F::back,  F::bounce, F::elastic};
constexpr S kSides[] = {S::in, S::out, S::in_out};

std::string name(F f, S s) {
  static const char* const fn[] = {"sine", "quad", "cubic", "quart",  "quint",
                                   "expo", "circ", "back",  "bounce", "elastic"};
  static const char* const sn[] = {"in", "out", "in-out"};
  return std::string(fn[static_cast<int>(f)]) + "-" + sn[static_cast<int>(s)];
}

// --- Penner's equations, t in [0, d] ---

double bounce_out(double t, double b, double c, double d) {
  t /= d;
  if (t < 1 / 2.75) return c * (7.5625 * t * t) + b;
  if (t < 2 / 2.75) {
    t -= 1.5 / 2.75;
    return c * (7.5625 * t * t + .75) + b;
  }
  if (t < 2.5 / 2.75) {
    t -= 2.25 / 2.75;
    return c * (7.5625 * t * t + .9375) + b;
  }
  t -= 2.625 / 2.75;
  return c * (7.5625 * t * t + .984375) + b;
}
double bounce_in(double t, double b, double c, double d) {
  return c - bounce_out(d - t, 0, c, d) + b;
}

// Expo as Penner wrote it, then shifted by 2^−10 and rescaled (Blender), so it starts at b.
double expo_in(double t, double b, double c, double d) {
  const double m = std::pow(2.0, -10.0);
  return c * (std::pow(2, 10 * (t / d - 1)) - m) / (1 - m) + b;
}
double expo_out(double t, double b, double c, double d) {
  const double m = std::pow(2.0, -10.0);
  return c * (1 - (std::pow(2, -10 * t / d) - m) / (1 - m)) + b;
}

// Penner's elastic with Blender's two changes. For amplitude < |change| the swing of
// amplitude |c| is scaled by amplitude/|c|, and within p/4 of the settling end blended
// linearly back to 1. In the settling half (out, second half of in-out) Blender negates the
// time before the sine, sin((−t·d − s)·2π/p) where Penner has sin((t·d − s)·2π/p): out is then
// the point mirror of in. The two agree when the phase shift s is p/4.
double elastic_scale(double dist, double a, double c, double p) {
  if (!(a == 0 || a < std::abs(c)) || c == 0) return 1.0;
  const double floor = a / std::abs(c);
  const double zone = p / 4;
  if (dist >= zone) return floor;
  const double l = dist / zone;
  return floor * l + 1 - l;
}
double elastic_shift(double& a, double c, double p) {
  if (a == 0 || a < std::abs(c)) {
    a = c;
    return p / 4;
  }
  return p / (2 * kPi) * std::asin(c / a);
}
double elastic_in(double t, double b, double c, double d, double a, double p) {
  if (t == 0) return b;
  if ((t /= d) == 1) return b + c;
  const double f = elastic_scale(std::abs((t - 1) * d), a, c, p);
  const double s = elastic_shift(a, c, p);
  t -= 1;
  return -f * (a * std::pow(2, 10 * t) * std::sin((t * d - s) * (2 * kPi) / p)) + b;
}
double elastic_out(double t, double b, double c, double d, double a, double p) {
  if (t == 0) return b;
  if ((t /= d) == 1) return b + c;
  const double f = elastic_scale(t * d, a, c, p);
  const double s = elastic_shift(a, c, p);
  return f * a * std::pow(2, -10 * t) * std::sin((-t * d - s) * (2 * kPi) / p) + c + b;
}
double elastic_in_out(double t, double b, double c, double d, double a, double p) {
  if (t == 0) return b;
  if ((t /= d / 2) == 2) return b + c;
  const double f = elastic_scale(std::abs((t - 1) * d), a, c, p);
  const double s = elastic_shift(a, c, p);
  if (t < 1) {
    t -= 1;
    return -.5 * f * (a * std::pow(2, 10 * t) * std::sin((t * d - s) * (2 * kPi) / p)) + b;
  }
  t -= 1;
  return .5 * f * a * std::pow(2, -10 * t) * std::sin((-t * d - s) * (2 * kPi) / p) + c + b;
}

double penner(const Easing& e, double t, double b, double c, double d) {
  const double s = e.back;
  const double u = t / d;      // t/d
  const double w = u - 1;      // t/d − 1
  const double h = 2 * t / d;  // t/(d/2)
  const double g = h - 2;
  switch (e.function) {
    case F::quad:
      if (e.side == S::in) return c * u * u + b;
      if (e.side == S::out) return -c * u * (u - 2) + b;
      if (h < 1) return c / 2 * h * h + b;
      return -c / 2 * ((h - 1) * (h - 1 - 2) - 1) + b;
    case F::cubic:
      if (e.side == S::in) return c * u * u * u + b;
      if (e.side == S::out) return c * (w * w * w + 1) + b;
      if (h < 1) return c / 2 * h * h * h + b;
      return c / 2 * (g * g * g + 2) + b;
    case F::quart:
      if (e.side == S::in) return c * u * u * u * u + b;
      if (e.side == S::out) return -c * (w * w * w * w - 1) + b;
      if (h < 1) return c / 2 * h * h * h * h + b;
      return -c / 2 * (g * g * g * g - 2) + b;
    case F::quint:
      if (e.side == S::in) return c * u * u * u * u * u + b;
      if (e.side == S::out) return c * (w * w * w * w * w + 1) + b;
      if (h < 1) return c / 2 * h * h * h * h * h + b;
      return c / 2 * (g * g * g * g * g + 2) + b;
    case F::sine:
      if (e.side == S::in) return -c * std::cos(u * (kPi / 2)) + c + b;
      if (e.side == S::out) return c * std::sin(u * (kPi / 2)) + b;
      return -c / 2 * (std::cos(kPi * u) - 1) + b;
    case F::expo:
      if (e.side == S::in) return expo_in(t, b, c, d);
      if (e.side == S::out) return expo_out(t, b, c, d);
      if (t <= d / 2) return expo_in(t, b, c / 2, d / 2);
      return expo_out(t - d / 2, b + c / 2, c / 2, d / 2);
    case F::circ:
      if (e.side == S::in) return -c * (std::sqrt(1 - u * u) - 1) + b;
      if (e.side == S::out) return c * std::sqrt(1 - w * w) + b;
      if (h < 1) return -c / 2 * (std::sqrt(1 - h * h) - 1) + b;
      return c / 2 * (std::sqrt(1 - g * g) + 1) + b;
    case F::back: {
      if (e.side == S::in) return c * u * u * ((s + 1) * u - s) + b;
      if (e.side == S::out) return c * (w * w * ((s + 1) * w + s) + 1) + b;
      const double s2 = s * 1.525;
      if (h < 1) return c / 2 * (h * h * ((s2 + 1) * h - s2)) + b;
      return c / 2 * (g * g * ((s2 + 1) * g + s2) + 2) + b;
    }
    case F::bounce:
      if (e.side == S::in) return bounce_in(t, b, c, d);
      if (e.side == S::out) return bounce_out(t, b, c, d);
      if (t < d / 2) return bounce_in(t * 2, 0, c, d) * .5 + b;
      return bounce_out(t * 2 - d, 0, c, d) * .5 + c * .5 + b;
    case F::elastic: {
      const double p = e.period > 0 ? e.period : d * (e.side == S::in_out ? 0.45 : 0.3);
      if (e.side == S::in) return elastic_in(t, b, c, d, e.amplitude, p);
      if (e.side == S::out) return elastic_out(t, b, c, d, e.amplitude, p);
      return elastic_in_out(t, b, c, d, e.amplitude, p);
    }
  }
  return 0;
}

// Points (as fractions of the duration) where a curve has a kink or a jump in θ″: finite
// differences across them say nothing.
std::vector<double> kinks(const Easing& e, double d) {
  std::vector<double> k = {0.5};
  if (e.function == F::bounce) {
    const double out[] = {1 / 2.75, 2 / 2.75, 2.5 / 2.75};
    for (double u : out) {
      if (e.side == S::out) k.push_back(u);
      if (e.side == S::in) k.push_back(1 - u);
      if (e.side == S::in_out) k.push_back((1 - u) / 2), k.push_back(0.5 + u / 2);
    }
  }
  if (e.function == F::elastic) {
    const double p = e.period > 0 ? e.period : d * (e.side == S::in_out ? 0.45 : 0.3);
    const double z = p / 4 / d;
    k.push_back(1 - z), k.push_back(z), k.push_back(0.5 - z / 2), k.push_back(0.5 + z / 2);
  }
  return k;
}

std::vector<Easing> cases() {
  std::vector<Easing> out;
  for (F f : kFunctions) {
    for (S s : kSides) {
      Easing e{f, s};
      if (f == F::back) e.back = 2.4;
      if (f == F::elastic) e.period = 0.9;
      out.push_back(e);
      if (f == F::elastic) {
        e.amplitude = 5.0;  // above |change|: Penner's own phase shift
        out.push_back(e);
        e.amplitude = 0.0;
        out.push_back(e);
        e.amplitude = 0.8, e.period = 0.0;  // Blender's default period
        out.push_back(e);
      }
      if (f == F::back) {
        e.back = 1.70158;
        out.push_back(e);
      }
    }
  }
  return out;
}

constexpr double kBegin = -1.25, kChange = 3.5, kDuration = 2.5;

TEST(Easing, ValuesArePennersEquations) {
  for (const Easing& e : cases()) {
    for (double c : {kChange, -kChange, 0.5}) {
      for (int i = 0; i <= 200; ++i) {
        const double x = kDuration * i / 200.0;
        const double want = penner(e, x, kBegin, c, kDuration);
        const EasingValue got = evaluate_easing(e, x, kBegin, c, kDuration);
        EXPECT_NEAR(got.value, want, 1e-12 * (1 + std::abs(want)))
            << name(e.function, e.side) << " amplitude " << e.amplitude << " change " << c << " x "
            << x;
      }
    }
  }
}

TEST(Easing, ExactEnds) {
  for (const Easing& e : cases()) {
    for (double c : {kChange, -kChange, 0.0, 1e-3}) {
      EXPECT_EQ(evaluate_easing(e, 0.0, kBegin, c, kDuration).value, kBegin);
      EXPECT_EQ(evaluate_easing(e, kDuration, kBegin, c, kDuration).value, kBegin + c)
          << name(e.function, e.side);
      EXPECT_EQ(evaluate_easing(e, -1.0, kBegin, c, kDuration).value, kBegin);
      EXPECT_EQ(evaluate_easing(e, kDuration + 1.0, kBegin, c, kDuration).value, kBegin + c);
    }
  }
}

TEST(Easing, DerivativesAreFiniteDifferences) {
  const double h = 1e-5 * kDuration;
  for (const Easing& e : cases()) {
    const std::vector<double> ks = kinks(e, kDuration);
    for (int i = 1; i < 100; ++i) {
      const double u = (i + 0.37) / 101.0;
      bool near_kink = false;
      for (double k : ks) near_kink = near_kink || std::abs(u - k) < 1e-3;
      // circ is vertical at its middle (in-out) and at its steep end: no finite difference
      // converges right next to it
      if (e.function == F::circ) {
        const double vertical = e.side == S::in ? 1.0 : (e.side == S::out ? 0.0 : 0.5);
        near_kink = near_kink || std::abs(u - vertical) < 0.02;
      }
      if (near_kink) continue;
      const double x = u * kDuration;
      const EasingValue v = evaluate_easing(e, x, kBegin, kChange, kDuration);
      const EasingValue lo = evaluate_easing(e, x - h, kBegin, kChange, kDuration);
      const EasingValue hi = evaluate_easing(e, x + h, kBegin, kChange, kDuration);
      const double d1 = (hi.value - lo.value) / (2 * h);
      const double d2 = (hi.d1 - lo.d1) / (2 * h);
      // circ's slope grows without bound at its vertical end: scale the tolerance with it.
      const double scale1 = kChange / kDuration + std::abs(v.d1);
      const double scale2 = kChange / (kDuration * kDuration) + std::abs(v.d2);
      EXPECT_NEAR(v.d1, d1, 1e-6 * scale1) << name(e.function, e.side) << " u " << u;
      EXPECT_NEAR(v.d2, d2, 1e-5 * scale2) << name(e.function, e.side) << " u " << u;
    }
  }
}

TEST(Easing, InOutIsPointSymmetric) {
  for (const Easing& base : cases()) {
    if (base.side != S::in_out) continue;
    for (int i = 1; i < 50; ++i) {
      const double x = kDuration * i / 50.0;
      const EasingValue a = evaluate_easing(base, x, kBegin, kChange, kDuration);
      const EasingValue b = evaluate_easing(base, kDuration - x, kBegin, kChange, kDuration);
      EXPECT_NEAR(a.value - kBegin, kBegin + kChange - b.value, 1e-12 * kChange)
          << name(base.function, base.side);
      EXPECT_NEAR(a.d1, b.d1, 1e-9 * (1 + std::abs(a.d1))) << name(base.function, base.side);
    }
  }
}

TEST(Easing, OutMirrorsIn) {
  for (const Easing& base : cases()) {
    if (base.side != S::in) continue;
    Easing out = base;
    out.side = S::out;
    for (int i = 1; i < 50; ++i) {
      const double x = kDuration * i / 50.0;
      const double in = evaluate_easing(base, kDuration - x, kBegin, kChange, kDuration).value;
      const double o = evaluate_easing(out, x, kBegin, kChange, kDuration).value;
      EXPECT_NEAR(o - kBegin, kChange - (in - kBegin), 1e-12 * kChange)
          << name(base.function, base.side);
    }
  }
}

TEST(Easing, DegenerateInputStaysFinite) {
  for (const Easing& e : cases()) {
    for (double x : {0.0, 0.5, 1.0, 2.0, std::nan("")}) {
      for (double d : {0.0, -1.0, 1e-6, 1.0}) {
        const EasingValue v = evaluate_easing(e, x, 1.0, 2.0, d);
        EXPECT_TRUE(std::isfinite(v.value) && std::isfinite(v.d1) && std::isfinite(v.d2))
            << name(e.function, e.side) << " x " << x << " d " << d;
      }
    }
  }
  // circ's vertical end keeps finite derivatives
  const EasingValue v = evaluate_easing({F::circ, S::in}, 1.0, 0.0, 1.0, 1.0);
  EXPECT_TRUE(std::isfinite(v.d1) && std::isfinite(v.d2));
}

}  // namespace
}  // namespace animcurve
