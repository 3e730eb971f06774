// Fuzz target, structured: the bytes drive a ChannelSpec directly — curve type, point count,
// the time origin and key spacing (1e-9 .. 1e6; sometimes anything from 1e-320 to 1e308, at
// times up to ±1.7e308), value magnitude (up to 1e30, sometimes 1e308), Bézier handles
// anywhere (backward, bold, regressive, vertical), wrap, extrapolation, tension, slopes,
// regression mode — and the times to evaluate at. Reaching deep evaluation states through
// JSON text is slow; here almost every input is a valid, hard channel. Sometimes the spec is
// deliberately invalid (unsorted keys, out-of-range options, non-finite numbers) to exercise
// validation. Asserted on top of fuzz::check_channels: Channel::build never throws and says
// why it refuses; keys are exact for interpolating curves; every segment is contiguous, has
// t'(u) ≥ 0 and stays inside the convex hull of its control values; θ(t + kL) = θ(t).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <limits>
#include <vector>

#include <fuzzer/FuzzedDataProvider.h>

#include <animcurve/channels/channel.hpp>

#include "fuzz_checks.hpp"

namespace {

using namespace animcurve;

constexpr double kInf = std::numeric_limits<double>::infinity();

double unit(FuzzedDataProvider& in) { return in.ConsumeProbability<double>(); }

// A number that is usually well-formed and sometimes anything at all.
double wild(FuzzedDataProvider& in, double usual) {
  switch (in.ConsumeIntegralInRange(0, 15)) {
    case 0: return in.ConsumeFloatingPoint<double>();
    case 1: return kInf;
    case 2: return std::numeric_limits<double>::quiet_NaN();
    default: return usual;
  }
}

ChannelSpec make_spec(FuzzedDataProvider& in) {
  ChannelSpec s;
  s.name = "fuzz";
  s.curve = static_cast<CurveType>(in.ConsumeIntegralInRange(0, 6));
  const std::size_t count = in.ConsumeIntegralInRange<std::size_t>(1, 13);
  const bool invalid = in.ConsumeIntegralInRange(0, 15) == 0;

  // One spec in eight goes to the edges of double: times up to ±1.7e308, spacings from 1e-320
  // to 1e308, values up to 1e308 — inside the exact path's domain (docs/channels.md, "Numeric
  // domain") or refused with a located error, and inside the Sampler's or refused by it.
  const bool extreme = in.ConsumeIntegralInRange(0, 7) == 0;
  const double origins[] = {0.0, 1.0, -1.0, 1e6, -1e6, 1e4};
  const double far[] = {1e15, -7.92e16, 1e20, 1e30, -1e299, 1e300, 1e306, -1.7e308};
  const double origin = extreme ? far[in.ConsumeIntegralInRange(0, 7)] * (0.5 + unit(in))
                                : origins[in.ConsumeIntegralInRange(0, 5)] + (unit(in) - 0.5);
  const double spacing = std::pow(
      10.0, extreme ? in.ConsumeIntegralInRange(-320, 308) : in.ConsumeIntegralInRange(-9, 6));
  const double magnitude = std::pow(10.0, in.ConsumeIntegralInRange(0, extreme ? 308 : 30));
  const bool all_equal = in.ConsumeIntegralInRange(0, 7) == 0;
  const double level = magnitude * (2 * unit(in) - 1);

  // Keys with strictly increasing t; for bezier, every third point (and the leftovers).
  double t = origin;
  for (std::size_t i = 0; i < count; ++i) {
    const double theta = all_equal ? level : magnitude * (2 * unit(in) - 1);
    s.points.push_back({invalid ? wild(in, t) : t, invalid ? wild(in, theta) : theta});
    double step = spacing * (in.ConsumeBool() ? 1.0 : 1e-3 + 10 * unit(in));
    if (invalid && in.ConsumeIntegralInRange(0, 3) == 0) step = -step * unit(in);
    t += step;
  }
  if (s.curve == CurveType::bezier) {
    // Handles between the keys of each group at widths in [-1, 2] of the segment (backward,
    // on the key, regular, bold, regressive), sometimes exactly vertical or on the chord.
    for (std::size_t g = 0; g + 3 < count; g += 3) {
      const double t0 = s.points[g].x, t3 = s.points[g + 3].x, d = t3 - t0;
      for (std::size_t h : {g + 1, g + 2}) {
        const double width = in.ConsumeBool() ? 3 * unit(in) - 1 : unit(in);
        s.points[h].x = h == g + 1 ? t0 + width * d : t3 - width * d;
        if (in.ConsumeIntegralInRange(0, 7) == 0)
          s.points[h].x = s.points[h == g + 1 ? g : g + 3].x;
      }
    }
  }

  const double span = s.points.back().x - s.points.front().x;
  s.wrap = in.ConsumeBool();
  switch (in.ConsumeIntegralInRange(0, 7)) {
    case 0: s.period = span; break;  // the closing key (or a span violation)
    case 1: s.period = wild(in, span * unit(in)); break;
    default: s.period = span + spacing * (1e-3 + 10 * unit(in)); break;
  }
  if (s.wrap && s.period == span && count > 1 && in.ConsumeBool())
    s.points.back().y = s.points.front().y;  // an authored closing key
  if (!(s.period > 0)) s.period = invalid ? s.period : 1.0;

  s.pre = static_cast<Extrapolation>(in.ConsumeIntegralInRange(0, 4));
  s.post = static_cast<Extrapolation>(in.ConsumeIntegralInRange(0, 4));
  s.tension = invalid ? wild(in, 1.5 * unit(in) - 0.25) : unit(in);
  s.regression = static_cast<RegressionMode>(in.ConsumeIntegralInRange(0, 3));
  s.slope_rule = static_cast<SlopeRule>(in.ConsumeIntegralInRange(0, 2));
  if (s.slope_rule == SlopeRule::given) {
    const double slope_scale = std::pow(10.0, in.ConsumeIntegralInRange(-3, extreme ? 308 : 12));
    const std::size_t slopes =
        invalid ? in.ConsumeIntegralInRange<std::size_t>(0, count + 1) : count;
    for (std::size_t i = 0; i < slopes; ++i) {
      const double a = slope_scale * (2 * unit(in) - 1);
      const double b = in.ConsumeBool() ? a : slope_scale * (2 * unit(in) - 1);
      s.slopes.push_back({invalid ? wild(in, a) : a, b});
    }
  }
  return s;
}

// The spec as C++ (for turning a reproducer into a regression test): ANIMCURVE_FUZZ_VERBOSE=1.
void print_spec(const ChannelSpec& s) {
  std::fprintf(stderr, "spec.curve = CurveType::%s; spec.wrap = %s; spec.period = %.17g;\n",
               to_string(s.curve).data(), s.wrap ? "true" : "false", s.period);
  std::fprintf(stderr, "pre = %s, post = %s, tension = %.17g, regression = %s, slopes %s:\n",
               to_string(s.pre).data(), to_string(s.post).data(), s.tension,
               to_string(s.regression).data(), to_string(s.slope_rule).data());
  for (const auto& p : s.points) std::fprintf(stderr, "  {%.17g, %.17g},\n", p.x, p.y);
  for (const auto& k : s.slopes) std::fprintf(stderr, "  slope {%.17g, %.17g},\n", k.in, k.out);
}

void check_segments(const Channel& c) {
  const auto segs = c.segments();
  for (std::size_t i = 0; i < segs.size(); ++i) {
    const CubicBezier& b = segs[i].bezier;
    if (i + 1 < segs.size() && !(segs[i].t1() == segs[i + 1].t0()))
      fuzz::fail("segments are not contiguous", c, segs[i].t1(), segs[i + 1].t0(), segs[i].t1());
    if (!(segs[i].t0() <= segs[i].t1()))
      fuzz::fail("a segment runs backwards in time", c, segs[i].t0(), segs[i].t1(), segs[i].t0());
    double lo = b.v[0].y, hi = lo, mag = 0;
    for (const auto& p : b.v)
      lo = std::min(lo, p.y), hi = std::max(hi, p.y), mag = std::max(mag, std::abs(p.y));
    const double slack = 8 * std::numeric_limits<double>::epsilon() * mag;
    const double delta = segs[i].t1() - segs[i].t0();
    // The control points' t are doubles: near t = 1e6 a segment 1e-7 long holds only ~900 of
    // them, and t'(u) = 3·(differences of those t) inherits their rounding. Allow that much.
    const double t_rounding =
        24 * std::numeric_limits<double>::epsilon() *
        std::max({std::abs(b.v[0].x), std::abs(b.v[1].x), std::abs(b.v[2].x), std::abs(b.v[3].x)});
    for (int k = 0; k <= 32; ++k) {
      const double u = k / 32.0;
      if (segs[i].kind != SegmentKind::constant && b.d1(u).x < -1e-9 * delta - t_rounding)
        fuzz::fail("t'(u) < 0 after repair", c, b.de_casteljau(u).x, b.d1(u).x, 0.0);
      const double t = segs[i].t0() + u * delta;
      // The joints belong to either neighbour (and with keys an ulp apart, so may t).
      if (!(t > segs[i].t0() && t < segs[i].t1())) continue;
      const double v = c.value(t);
      if (v < lo - slack || v > hi + slack)
        fuzz::fail("a value outside its segment's convex hull", c, t, v, v < lo ? lo : hi);
    }
  }
}

void check_keys(const Channel& c) {
  if (c.curve() == CurveType::b_spline) return;  // approximating: no key is on the curve
  for (const auto& k : c.keys()) {
    const double v = c.value(k.x);
    if (!(v == k.y)) fuzz::fail("the value at a key's time is not the key's value", c, k.x, v, k.y);
  }
}

void check_period(const Channel& c, FuzzedDataProvider& in) {
  if (!c.wraps()) return;
  const double range = fuzz::value_range(c);
  const double L = c.period();
  for (int i = 0; i < 4; ++i) {
    const double t = c.start() + L * unit(in);
    const double k = std::round(2e4 * unit(in) - 1e4);
    const double shifted = t + k * L;
    // t + kL is rounded; compare with θ over the times that round-off could have meant.
    const double dt = 4 * std::numeric_limits<double>::epsilon() *
                      std::max({std::abs(shifted), std::abs(t), std::abs(k * L)});
    const double got = c.value(shifted);
    const double a = c.value(t - dt), b = c.value(t), d = c.value(t + dt);
    const double tol =
        1e-9 * (1 + range) + 4 * std::numeric_limits<double>::epsilon() * std::abs(b);
    // θ over the whole window, not only at its ends and middle: the convex hull of every
    // segment it touches (a steep curve may peak between the three times), the window taken
    // modulo the period at either end.
    double lo = std::min({a, b, d}), hi = std::max({a, b, d});
    for (const Segment& s : c.segments()) {
      const bool touches = (s.t1() >= t - dt && s.t0() <= t + dt) ||
                           (s.t1() >= t - dt + L && s.t0() <= t + dt + L) ||
                           (s.t1() >= t - dt - L && s.t0() <= t + dt - L);
      if (!touches) continue;
      for (const auto& p : s.bezier.v) lo = std::min(lo, p.y), hi = std::max(hi, p.y);
    }
    if (got < lo - tol || got > hi + tol)
      fuzz::fail("theta(t + kL) differs from theta(t)", c, shifted, got, b);
  }
}

void run(FuzzedDataProvider& in) {
  const ChannelSpec spec = make_spec(in);
  if (std::getenv("ANIMCURVE_FUZZ_VERBOSE") != nullptr) print_spec(spec);
  const ChannelBuild built = Channel::build(spec);
  if (!built.ok()) {
    if (built.errors.empty()) {
      std::fprintf(stderr, "fuzz violation: Channel::build refused without an error\n");
      std::abort();
    }
    for (const SpecError& e : built.errors) {
      if (e.message.empty()) {
        std::fprintf(stderr, "fuzz violation: a SpecError without a message at %s\n",
                     e.where.c_str());
        std::abort();
      }
    }
    return;
  }
  const Channel& c = *built.channel;
  check_segments(c);
  check_keys(c);
  check_period(c, in);
  std::vector<double> times;
  const double span = c.wraps() ? c.period() : std::max(c.end() - c.start(), 1.0);
  while (in.remaining_bytes() >= 2 && times.size() < 16)
    times.push_back(in.ConsumeBool() ? in.ConsumeFloatingPoint<double>()
                                     : c.start() + span * (8 * unit(in) - 4));
  fuzz::check_channels(std::span(&c, 1), times);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  FuzzedDataProvider in(data, size);
  try {
    run(in);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz violation: an exception escaped the public API: %s\n", e.what());
    std::abort();
  } catch (...) {
    std::fprintf(stderr, "fuzz violation: a non-standard exception escaped the public API\n");
    std::abort();
  }
  return 0;
}
