// Regression tests of the exact path's numeric domain (docs/channels.md, "Numeric domain"):
//   - a wrapped hermite channel with period 1.377e308 evaluated to 0 everywhere, even at a key
//     (its phantom keys t ± L overflowed; the NaN became 0), while `check` said ok;
//   - fuzz_channel found t′(u) < 0 after the repair of a Catmull-Rom segment at t ≈ 1e306
//     (3·(differences) of control times near DBL_MAX overflow).
// Expected: times, values and periods beyond ±1e300, and built control points beyond ±1e302
// (slopes too steep for their key spacing), are refused by Channel::build with a located
// SpecError; inside, keys are exact, θ(t + kL) = θ(t) and every repaired segment keeps
// t′(u) ≥ 0, up to the largest magnitudes allowed.
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <animcurve/channels/channel.hpp>

namespace animcurve {
namespace {

ChannelSpec spec(CurveType curve, std::vector<glm::dvec2> points) {
  ChannelSpec s;
  s.name = "domain";
  s.curve = curve;
  s.points = std::move(points);
  return s;
}

// The build fails with an error at `where` whose message contains `text`.
void expect_refused(const ChannelSpec& s, const std::string& where, const std::string& text) {
  const ChannelBuild b = Channel::build(s);
  ASSERT_FALSE(b.ok()) << where;
  ASSERT_FALSE(b.errors.empty());
  bool found = false;
  for (const SpecError& e : b.errors) {
    if (e.where == where && e.message.find(text) != std::string::npos) found = true;
  }
  EXPECT_TRUE(found) << "first error: " << b.errors[0].where << ": " << b.errors[0].message;
}

Channel build_ok(const ChannelSpec& s) {
  ChannelBuild b = Channel::build(s);
  EXPECT_TRUE(b.ok()) << (b.errors.empty() ? "" : b.errors[0].where + ": " + b.errors[0].message);
  return b.ok() ? std::move(*b.channel) : Channel{};
}

// t′(u) ≥ 0 on a fine grid of every segment: exactly, the control times' own rounding aside
// (a few ulps of the largest of them).
void expect_monotonic_time(const Channel& c, const std::string& what) {
  for (std::size_t i = 0; i < c.segments().size(); ++i) {
    const CubicBezier& b = c.segments()[i].bezier;
    double mag = 0;
    for (const auto& v : b.v) mag = std::max(mag, std::abs(v.x));
    const double slack = 24 * std::numeric_limits<double>::epsilon() * mag;
    for (int k = 0; k <= 256; ++k) {
      const double u = k / 256.0;
      const double d = b.d1(u).x;
      ASSERT_TRUE(std::isfinite(d)) << what << " segment " << i << " u " << u;
      EXPECT_GE(d, -slack) << what << " segment " << i << " u " << u;
    }
  }
}

TEST(RegressionExactNumericDomain, WrappedHermiteWithPeriodNearDblMaxIsRefusedAtWrap) {
  ChannelSpec s = spec(CurveType::hermite, {{-7.92e16, -7.92e16}, {1e17, 3}, {5e17, 1e16}});
  s.wrap = true;
  s.period = 1.377e308;
  expect_refused(s, "/wrap", "1.377e+308");
}

TEST(RegressionExactNumericDomain, WrappedHermiteAtTheLargestPeriodIsExactAtKeysAndPeriodic) {
  for (double period : {1e20, 1e300}) {
    ChannelSpec s = spec(CurveType::hermite, {{-7.92e16, -7.92e16}, {1e17, 3}, {5e17, 1e16}});
    s.wrap = true;
    s.period = period;
    const Channel c = build_ok(s);
    for (const glm::dvec2& k : s.points) {
      EXPECT_EQ(c.value(k.x), k.y) << period;
      // One period on, where t + L is representable: the same key.
      if ((k.x + period) - period == k.x) {
        EXPECT_EQ(c.value(k.x + period), k.y) << period;
      }
    }
    for (double t : {-1e300, -1e17, 0.0, 3e17, 1e300}) EXPECT_TRUE(std::isfinite(c.value(t)));
  }
}

TEST(RegressionExactNumericDomain, TimesAndValuesBeyond1e300AreRefusedWhereTheyAre) {
  expect_refused(spec(CurveType::linear, {{0, 0}, {1e306, 1}}), "/points/1/0", "1e+306");
  expect_refused(spec(CurveType::catmull_rom, {{0, 0}, {1, -1e301}, {2, 0}}), "/points/1/1",
                 "beyond");
  ChannelSpec keys;
  keys.name = "keys";
  keys.keys = {Key{}, Key{}};
  keys.keys[1].t = 1;
  keys.keys[1].v = 1e305;
  expect_refused(keys, "/keys/1/v", "1e+305");
}

TEST(RegressionExactNumericDomain, SlopesTooSteepForTheirSpacingAreRefusedAtTheirKey) {
  // Automatic hermite slopes: Δθ / Δt = 1e300 / 1e-300 overflows; the handle would be ∞.
  expect_refused(spec(CurveType::hermite, {{0, 0}, {1e-300, 1e300}, {1, 0}}), "/points/0",
                 "too steep");
  // Given slopes whose handle θ ± slope·Δt/3 is beyond ±1e302.
  ChannelSpec given = spec(CurveType::hermite, {{0, 0}, {10, 1}});
  given.slope_rule = SlopeRule::given;
  given.slopes = {{1e305, 1e305}, {0, 0}};
  expect_refused(given, "/points/0", "too steep");
}

TEST(RegressionExactNumericDomain, KeysThatRoundToTheSameDoubleSayWhy) {
  // 5 + 1e-300 is 5: the error names the resolution of double at t = 5.
  expect_refused(spec(CurveType::linear, {{5, 0}, {5 + 1e-300, 1}}), "/points/1",
                 "cannot be resolved");
}

TEST(RegressionExactNumericDomain, RepairKeepsTimeMonotonicAtTheLargestMagnitudes) {
  // Uneven Catmull-Rom spacing makes regressive segments; every repair mode, at times up to
  // 1e300, with spacing from 1e-3 of the magnitude up to the magnitude itself.
  for (double scale : {1.0, 1e150, 1e299, 1e300})
    for (double spacing : {1e-3, 0.1, 1.0})
      for (RegressionMode mode :
           {RegressionMode::keep_ratio, RegressionMode::contain, RegressionMode::keep_start}) {
        // Keys from o to 0.5·scale, handles within ±0.8·scale.
        const double w = 0.999 * scale * spacing / 7.0;
        const double o = 0.5 * scale - 3.5 * w;
        ChannelSpec s =
            spec(CurveType::catmull_rom,
                 {{o, 0}, {o + w * 0.01, 1}, {o + w * 2, -1}, {o + w * 2.02, 2}, {o + w * 3.5, 0}});
        s.regression = mode;
        s.tension = 1.0;
        const std::string what =
            "scale " + std::to_string(scale) + " spacing " + std::to_string(spacing);
        const Channel c = build_ok(s);
        expect_monotonic_time(c, what);
        for (const glm::dvec2& k : s.points) EXPECT_EQ(c.value(k.x), k.y) << what;
        // A bezier with wide, regressive handles at the same scale.
        ChannelSpec b =
            spec(CurveType::bezier, {{o, 0}, {o + w * 5.6, 1}, {o - w * 2.1, 0}, {o + w * 3.5, 1}});
        b.regression = mode;
        expect_monotonic_time(build_ok(b), "bezier " + what);
      }
}

TEST(RegressionExactNumericDomain, KeysSpanningTheWholeDomain) {
  // Keys from −1e300 to 1e300: spacing near the largest, every curve type builds, keeps t′ ≥ 0
  // and evaluates finitely everywhere, out to ±DBL_MAX.
  const double max = std::numeric_limits<double>::max();
  for (CurveType curve : kCurveTypes) {
    ChannelSpec s = spec(curve, {{-1e300, 1e300}, {-0.9e300, -1e300}, {1e299, 0}, {1e300, 1e300}});
    s.pre = Extrapolation::linear;
    s.post = Extrapolation::cycle_offset;
    const Channel c = build_ok(s);
    expect_monotonic_time(c, std::string(to_string(curve)));
    for (double t : {-max, -1e300, -0.95e300, 0.0, 5e299, 1e300, max}) {
      const Evaluation e = c.evaluate(t);
      EXPECT_TRUE(std::isfinite(e.value)) << to_string(curve) << " " << t;
      EXPECT_FALSE(std::isnan(e.slope)) << to_string(curve) << " " << t;
    }
  }
}

}  // namespace
}  // namespace animcurve

namespace animcurve {
namespace {

// fuzz_channel (seed 731): a wrapped Bézier whose one key is at t ≈ −5.09e16 with period 1,
// below the time resolution there (8): the closing segment to the key one period later had
// no length, and its repair left t′(u) < 0. Expected: refused at /wrap, saying why.
TEST(RegressionExactNumericDomain, WrapPeriodBelowTheTimeResolutionIsRefusedAtWrap) {
  ChannelSpec s = spec(CurveType::bezier, {{-50875284356659720.0, -7.7398582830203966e+99},
                                           {4.9985500256247769e+154, 8.1939778592998168e+99},
                                           {5.9985500256247774e+154, -2.3215328121804468e+99}});
  s.wrap = true;
  s.period = 1;
  expect_refused(s, "/wrap", "cannot be resolved in double precision at t = -50875284356659720");
  // (A last key the phantom would land on is within the closing-key tolerance: refused at
  // that key as a closing key of another value, or dropped as one of the same value.)
  ChannelSpec linear = spec(CurveType::linear, {{1e17, 0}, {1e17 + 16, 1}});
  linear.wrap = true;
  // A period the resolution holds builds, and is exact at its keys.
  linear.period = 1e6;
  const Channel c = build_ok(linear);
  EXPECT_EQ(c.value(1e17 + 16), 1.0);
  EXPECT_EQ(c.value(1e17 + 1e6), 0.0);
}

}  // namespace
}  // namespace animcurve
