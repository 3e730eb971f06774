// Every curve type, open and wrapped, against the independent reference of
// tests/support/reference_curve.hpp: random times, key times, seams, far periods and
// out-of-range times, and dθ/dt, d²θ/dt² against finite differences of the reference.
// The first tests pin the reference itself to closed forms, so a shared misreading of the
// contract by the reference and the implementation has fewer places to hide.

#include <cmath>
#include <optional>
#include <vector>

#include <gtest/gtest.h>

#include <animcurve/channels/channel.hpp>

#include "reference_curve.hpp"

namespace animcurve {
namespace {

using reference::build_reference;
using reference::describe;
using reference::ReferenceCurve;
using reference::SpecGenerator;

std::optional<Channel> build_ok(const ChannelSpec& spec) {
  ChannelBuild b = Channel::build(spec);
  if (!b.ok()) {
    ADD_FAILURE() << "build failed: " << describe(spec) << "\n  first error: "
                  << (b.errors.empty() ? std::string("(none)")
                                       : b.errors[0].where + ": " + b.errors[0].message);
  }
  return std::move(b.channel);
}

// --- the reference against closed forms -------------------------------------------------------

TEST(ReferenceCurve, LinearIsThePolyline) {
  ChannelSpec s;
  s.curve = CurveType::linear;
  s.points = {{0, 1}, {2, 5}, {3, -1}};
  const ReferenceCurve ref = build_reference(s);
  EXPECT_NEAR(ref.value(0.5), 2.0, 1e-14);
  EXPECT_NEAR(ref.value(2.25), 3.5, 1e-14);
  EXPECT_NEAR(ref.eval(2.5).slope, -6.0, 1e-12);
}

TEST(ReferenceCurve, HermiteIsTheCubicHermiteInTime) {
  ChannelSpec s;
  s.curve = CurveType::hermite;
  s.slope_rule = SlopeRule::given;
  s.points = {{1, 0.5}, {3, -1}};
  s.slopes = {{0, 2}, {-0.5, 0}};
  const ReferenceCurve ref = build_reference(s);
  for (double t = 1; t <= 3; t += 0.125) {
    const double h = 2, x = (t - 1) / h;
    const double h00 = 2 * x * x * x - 3 * x * x + 1, h10 = x * x * x - 2 * x * x + x;
    const double h01 = -2 * x * x * x + 3 * x * x, h11 = x * x * x - x * x;
    const double expected = h00 * 0.5 + h10 * h * 2 + h01 * -1 + h11 * h * -0.5;
    EXPECT_NEAR(ref.value(t), expected, 1e-12) << t;
  }
}

TEST(ReferenceCurve, BSplineMatchesTheBlendingFunctionsAndEndsOnTheTripledPoints) {
  ChannelSpec s;
  s.curve = CurveType::b_spline;
  s.points = {{0, 0}, {1, 2}, {2, -1}, {3, 1}, {4, 0}};
  const ReferenceCurve ref = build_reference(s);
  EXPECT_NEAR(ref.value(0), 0, 1e-14);
  EXPECT_NEAR(ref.value(4), 0, 1e-14);
  // Interior window (P0..P3) at u = ½ by the uniform B-spline blending functions:
  // ((1−u)³, 3u³ − 6u² + 4, −3u³ + 3u² + 3u + 1, u³) / 6; points equally spaced so t is affine.
  const double u = 0.5;
  const double b0 = (1 - u) * (1 - u) * (1 - u) / 6, b1 = (3 * u * u * u - 6 * u * u + 4) / 6;
  const double b2 = (-3 * u * u * u + 3 * u * u + 3 * u + 1) / 6, b3 = u * u * u / 6;
  const double t = b0 * 0 + b1 * 1 + b2 * 2 + b3 * 3;
  const double theta = b0 * 0 + b1 * 2 + b2 * -1 + b3 * 1;
  EXPECT_NEAR(ref.value(t), theta, 1e-12);
}

TEST(ReferenceCurve, NaturalC2HasZeroSecondDerivativeAtTheEndsAndC2Joints) {
  ChannelSpec s;
  s.curve = CurveType::c2_interpolating;
  s.points = {{0, 0}, {1, 1}, {2.5, -1}, {3, 2}};
  const ReferenceCurve ref = build_reference(s);
  const auto& seg = ref.segments;
  ASSERT_EQ(seg.size(), 3u);
  const auto d2s = reference::derivative2(seg.front().v, 0),
             d2e = reference::derivative2(seg.back().v, 1);
  EXPECT_NEAR(d2s.x, 0, 1e-12);
  EXPECT_NEAR(d2s.y, 0, 1e-12);
  EXPECT_NEAR(d2e.x, 0, 1e-12);
  EXPECT_NEAR(d2e.y, 0, 1e-12);
  for (std::size_t i = 0; i + 1 < seg.size(); ++i) {
    const auto a = reference::derivative2(seg[i].v, 1), b = reference::derivative2(seg[i + 1].v, 0);
    EXPECT_NEAR(a.x, b.x, 1e-12);
    EXPECT_NEAR(a.y, b.y, 1e-12);
  }
}

TEST(ReferenceCurve, CatmullRomTangentsAreTauTimesTheNeighbourChord) {
  ChannelSpec s;
  s.curve = CurveType::catmull_rom;
  s.tension = 0.3;
  s.points = {{0, 0}, {1, 1}, {2, 3}, {4, 2}};
  const ReferenceCurve ref = build_reference(s);
  const auto d = reference::derivative1(ref.segments[1].v, 0);  // at C_1
  EXPECT_NEAR(d.x, 0.3 * 2, 1e-12);
  EXPECT_NEAR(d.y, 0.3 * 3, 1e-12);
  const auto d0 = reference::derivative1(ref.segments[0].v, 0);  // reflected phantom: 2τ(C1 − C0)
  EXPECT_NEAR(d0.x, 0.6, 1e-12);
  EXPECT_NEAR(d0.y, 0.6, 1e-12);
}

// --- the implementation against the reference -----------------------------------------------

// The times every channel is probed at: random inside, keys, joints, seams, far periods and
// outside the keyed range.
std::vector<double> probe_times(const ReferenceCurve& ref, SpecGenerator& gen) {
  std::vector<double> times;
  const double d = ref.constant ? 1.0 : ref.end - ref.start;
  for (int i = 0; i < 40; ++i) times.push_back(gen.uniform(ref.start, ref.end));
  for (const auto& k : ref.keys) times.push_back(k.x);
  for (const auto& s : ref.segments) times.push_back(s.v[0].x), times.push_back(s.v[3].x);
  times.push_back(ref.start);
  times.push_back(ref.end);
  times.push_back(std::nextafter(ref.end, -1e300));
  times.push_back(std::nextafter(ref.start, 1e300));
  const double far = ref.wrap ? ref.period : d;
  for (int i = 0; i < 10; ++i) {
    const double t = gen.uniform(ref.start, ref.end);
    times.push_back(t + 1000 * far);
    times.push_back(t - 1000 * far);
    times.push_back(ref.start - gen.uniform(0.01, 0.99) * d - double(gen.pick(4)) * d);
    times.push_back(ref.end + gen.uniform(0.01, 0.99) * d + double(gen.pick(4)) * d);
  }
  return times;
}

void expect_matches_reference(const ChannelSpec& spec, SpecGenerator& gen) {
  const ReferenceCurve ref = build_reference(spec);
  const std::optional<Channel> ch = build_ok(spec);
  if (!ch) return;
  const double tol = 1e-9 * ref.value_scale();
  for (double t : probe_times(ref, gen)) {
    const Evaluation e = ch->evaluate(t);
    EXPECT_TRUE(reference::agrees(ref, t, e.value, tol))
        << "t = " << t << " value " << e.value << " reference " << ref.value(t) << "\n  "
        << describe(spec);
    EXPECT_TRUE(std::isfinite(e.value)) << t;
    EXPECT_FALSE(std::isnan(e.slope)) << t;
    EXPECT_FALSE(std::isnan(e.curvature)) << t;
  }
}

class EveryCurve : public ::testing::TestWithParam<CurveType> {};

TEST_P(EveryCurve, OpenMatchesReference) {
  SpecGenerator gen(1000 + static_cast<int>(GetParam()));
  for (std::size_t count = 1; count <= 9; ++count)
    for (int rep = 0; rep < 4; ++rep)
      expect_matches_reference(gen.make(GetParam(), count, false), gen);
}

TEST_P(EveryCurve, WrappedMatchesReference) {
  SpecGenerator gen(2000 + static_cast<int>(GetParam()));
  for (std::size_t count = 1; count <= 9; ++count)
    for (int rep = 0; rep < 4; ++rep)
      expect_matches_reference(gen.make(GetParam(), count, true), gen);
}

TEST_P(EveryCurve, SlopeAndCurvatureMatchFiniteDifferencesOfTheReference) {
  SpecGenerator gen(3000 + static_cast<int>(GetParam()));
  for (int wrap = 0; wrap < 2; ++wrap)
    for (std::size_t count = 2; count <= 7; ++count)
      for (int rep = 0; rep < 3; ++rep) {
        const ChannelSpec spec = gen.make(GetParam(), count, wrap == 1);
        const ReferenceCurve ref = build_reference(spec);
        const std::optional<Channel> ch = build_ok(spec);
        if (!ch) continue;
        const double scale = ref.value_scale();
        for (std::size_t si = 0; si < ref.segments.size(); ++si) {
          const auto& seg = ref.segments[si];
          const double t0 = seg.v[0].x, t1 = seg.v[3].x, w = t1 - t0;
          // Where t'(u) nearly vanishes (the 4/3–1/3 corner of keep-start) θ(t) is nearly a cube
          // root: finite differences there measure their own truncation, not the channel.
          const bool steep_segment =
              !seg.constant && reference::min_relative_t_velocity(seg.v) < 0.2;
          for (int k = 0; k < 5; ++k) {
            const double t = gen.uniform(t0 + 0.05 * w, t1 - 0.05 * w);
            const reference::RefEval r = ref.eval(t);
            // Steep places (a vertical tangent inside a keep-start corner) make finite
            // differences meaningless; they are checked in the museum instead.
            if (!std::isfinite(r.slope) || std::abs(r.slope) > 1e3 * scale / w) continue;
            const Evaluation e = ch->evaluate(t);
            // And the analytic derivatives of the reference, tighter.
            EXPECT_NEAR(e.slope, r.slope, 1e-9 * std::max(std::abs(r.slope), scale / w)) << t;
            if (r.curvature_known) {
              EXPECT_NEAR(e.curvature, r.curvature,
                          1e-7 * std::max(std::abs(r.curvature), scale / (w * w)))
                  << t;
            }
            if (steep_segment) continue;
            // Central differences with one Richardson step (error O(h⁴)).
            auto d1 = [&](double h) { return (ref.value(t + h) - ref.value(t - h)) / (2 * h); };
            auto d2 = [&](double h) {
              return (ref.value(t + h) - 2 * ref.value(t) + ref.value(t - h)) / (h * h);
            };
            const double h1 = 1e-4 * w, h2 = 2e-3 * w;
            const double fd1 = (4 * d1(h1 / 2) - d1(h1)) / 3;
            const double fd2 = (4 * d2(h2 / 2) - d2(h2)) / 3;
            EXPECT_NEAR(e.slope, fd1, 1e-6 * std::max(std::abs(fd1), scale / w))
                << "t = " << t << "\n  " << describe(spec);
            EXPECT_NEAR(e.curvature, fd2, 1e-4 * std::max(std::abs(fd2), scale / (w * w)))
                << "t = " << t << "\n  " << describe(spec);
          }
        }
      }
}

INSTANTIATE_TEST_SUITE_P(Channel, EveryCurve, ::testing::ValuesIn(reference::kAllCurves),
                         [](const ::testing::TestParamInfo<CurveType>& info) {
                           std::string name(to_string(info.param));
                           for (char& c : name)
                             if (c == '-') c = '_';
                           return name;
                         });

TEST(ChannelDerivatives, VerticalTangentIsInfiniteNeverNaN) {
  ChannelSpec s;
  s.curve = CurveType::bezier;
  s.points = {{0, 0}, {0, 1}, {2.0 / 3.0, 1}, {1, 1}};  // first handle straight up
  const std::optional<Channel> ch = build_ok(s);
  ASSERT_TRUE(ch);
  const Evaluation e = ch->evaluate(0.0);
  EXPECT_EQ(e.value, 0.0);
  EXPECT_EQ(e.slope, std::numeric_limits<double>::infinity());
  EXPECT_FALSE(std::isnan(e.curvature));
  EXPECT_TRUE(std::isinf(e.curvature));
  // Falling the other way.
  s.points = {{0, 0}, {0, -1}, {2.0 / 3.0, -1}, {1, -1}};
  const std::optional<Channel> down = build_ok(s);
  ASSERT_TRUE(down);
  EXPECT_EQ(down->evaluate(0.0).slope, -std::numeric_limits<double>::infinity());
}

TEST(ChannelDerivatives, ZeroVelocityEndsGiveTheLimitSlope) {
  // The tripled end points of an open B-spline stop the curve (Q'(u) = 0 there), and a
  // catmull-rom with tension 0 stops at every key: dθ/dt is still the limit along the curve.
  ChannelSpec s;
  s.curve = CurveType::b_spline;
  s.points = {{0, 0}, {1, 2}, {2, 2}, {3, 5}};
  std::optional<Channel> ch = build_ok(s);
  ASSERT_TRUE(ch);
  EXPECT_NEAR(ch->evaluate(0.0).slope, 2.0, 1e-9);
  EXPECT_NEAR(ch->evaluate_left(3.0).slope, 3.0, 1e-9);
  EXPECT_FALSE(std::isnan(ch->evaluate(0.0).curvature));
  EXPECT_FALSE(std::isnan(ch->evaluate_left(3.0).curvature));

  s.curve = CurveType::catmull_rom;
  s.tension = 0.0;
  ch = build_ok(s);
  ASSERT_TRUE(ch);
  EXPECT_NEAR(ch->evaluate(1.0).slope, 0.0, 1e-9);       // segment (1,2) → (2,2)
  EXPECT_NEAR(ch->evaluate_left(1.0).slope, 2.0, 1e-9);  // segment (0,0) → (1,2)
  EXPECT_NEAR(ch->evaluate(2.0).slope, 3.0, 1e-9);
  EXPECT_FALSE(std::isnan(ch->evaluate(2.0).curvature));
}

}  // namespace
}  // namespace animcurve
