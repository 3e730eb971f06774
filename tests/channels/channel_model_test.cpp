// The channel model (docs/channels.md, "The channel model"): every built channel's knots — the
// joints of its segments with their values, the interpolation each starts and the tangent
// handles where the authoring form edits them — and its extrapolation slopes, against the
// independent reference of tests/support/reference_curve.hpp for every curve type and against
// the keys' documented rules for every key-form kind.

#include <cmath>
#include <optional>
#include <string>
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

void expect_point(glm::dvec2 actual, glm::dvec2 expected, double tol, const std::string& what) {
  EXPECT_NEAR(actual.x, expected.x, tol) << what;
  EXPECT_NEAR(actual.y, expected.y, tol) << what;
}

// Which segments of a point-form curve have authored tangent handles, by the scene format's
// rules: a bezier curve's groups of three (every third point a key, the two between its
// handles; leftovers are keys joined by lines), every segment of a hermite curve, none of the
// curves whose inner control points are derived.
std::vector<bool> authored_handles(const ChannelSpec& spec, std::size_t points,
                                   std::size_t segments) {
  std::vector<bool> out(segments, false);
  if (spec.curve == CurveType::hermite) out.assign(segments, true);
  if (spec.curve == CurveType::bezier) {
    const bool closing = spec.wrap && points % 3 == 0;
    const std::size_t groups = closing ? points / 3 : (points - 1) / 3;
    for (std::size_t g = 0; g < groups && g < segments; ++g) out[g] = true;
  }
  return out;
}

class EveryCurveModel : public ::testing::TestWithParam<CurveType> {};

TEST_P(EveryCurveModel, KnotsAreTheReferenceSegmentsJoints) {
  SpecGenerator gen(7000 + static_cast<int>(GetParam()));
  for (int wrap = 0; wrap < 2; ++wrap)
    for (std::size_t count = 1; count <= 9; ++count)
      for (int rep = 0; rep < 3; ++rep) {
        const ChannelSpec spec = gen.make(GetParam(), count, wrap == 1);
        const ReferenceCurve ref = build_reference(spec);
        ChannelBuild b = Channel::build(spec);
        ASSERT_TRUE(b.ok()) << describe(spec);
        const Channel& ch = *b.channel;
        const auto knots = ch.knots();
        const double tol = 1e-9 * ref.value_scale();
        if (ref.constant) {
          ASSERT_EQ(knots.size(), 1u) << describe(spec);
          EXPECT_EQ(knots[0].value, ref.constant_value);
          EXPECT_FALSE(knots[0].next.has_value());
          EXPECT_EQ(ch.pre_slope(), 0.0);
          EXPECT_EQ(ch.post_slope(), 0.0);
          continue;
        }
        const std::size_t n = ref.segments.size();
        ASSERT_EQ(knots.size(), n + 1) << describe(spec);
        // The closing key of a wrapped spec is not one of its points.
        const std::size_t points = ch.points().size();
        const std::vector<bool> handles = authored_handles(spec, points, n);
        for (std::size_t i = 0; i <= n; ++i) {
          const std::string what = "knot " + std::to_string(i) + " of " + describe(spec);
          const reference::Control* leaving = i < n ? &ref.segments[i].v : nullptr;
          const reference::Control* arriving = i > 0 ? &ref.segments[i - 1].v : nullptr;
          const reference::Point at = leaving ? (*leaving)[0] : (*arriving)[3];
          EXPECT_NEAR(knots[i].t, at.x, tol) << what;
          if (leaving) {
            EXPECT_NEAR(knots[i].value, at.y, tol) << what;
          }
          EXPECT_EQ(knots[i].next.has_value(), i < n) << what;
          if (i < n && ref.segments[i].constant) {
            EXPECT_EQ(knots[i].next, SegmentKind::constant) << what;
          }
          if (arriving) {
            // θ arriving: a held (step) segment arrives with its own value.
            const double in = ref.segments[i - 1].constant ? (*arriving)[0].y : (*arriving)[3].y;
            EXPECT_NEAR(knots[i].value_in, in, tol) << what;
          } else {
            EXPECT_EQ(knots[i].value_in, knots[i].value) << what;
          }
          EXPECT_EQ(knots[i].out_handle.has_value(), i < n && handles[i]) << what;
          EXPECT_EQ(knots[i].in_handle.has_value(), i > 0 && handles[i - 1]) << what;
          if (knots[i].out_handle) expect_point(*knots[i].out_handle, (*leaving)[1], tol, what);
          if (knots[i].in_handle) expect_point(*knots[i].in_handle, (*arriving)[2], tol, what);
        }
        // Linear extrapolation follows the end tangents (flat for step, whose segments hold).
        const double scale = ref.value_scale();
        const reference::Control& first = ref.segments.front().v;
        const reference::Control& last = ref.segments.back().v;
        const reference::Point d0 = reference::derivative1(first, 0.0);
        const reference::Point d1 = reference::derivative1(last, 1.0);
        if (GetParam() == CurveType::step) {
          EXPECT_EQ(ch.pre_slope(), 0.0);
          EXPECT_EQ(ch.post_slope(), 0.0);
        } else {
          const double w0 = first[3].x - first[0].x, w1 = last[3].x - last[0].x;
          if (d0.x > 1e-6 * w0) {
            EXPECT_NEAR(ch.pre_slope(), d0.y / d0.x, 1e-7 * std::max(1.0, scale / w0))
                << describe(spec);
          }
          if (d1.x > 1e-6 * w1) {
            EXPECT_NEAR(ch.post_slope(), d1.y / d1.x, 1e-7 * std::max(1.0, scale / w1))
                << describe(spec);
          }
        }
        EXPECT_TRUE(std::isfinite(ch.pre_slope()));
        EXPECT_TRUE(std::isfinite(ch.post_slope()));
      }
}

INSTANTIATE_TEST_SUITE_P(Channel, EveryCurveModel, ::testing::ValuesIn(reference::kAllCurves),
                         [](const ::testing::TestParamInfo<CurveType>& info) {
                           std::string name(to_string(info.param));
                           for (char& c : name)
                             if (c == '-') c = '_';
                           return name;
                         });

// --- key form ---------------------------------------------------------------------------------

Tangent given(double slope, double width) {
  Tangent g;
  g.rule = TangentRule::given;
  g.slope = slope;
  g.width = width;
  return g;
}

Key key(double t, double v, Interp interp, double slope = 0.0, double width = 0.25) {
  Key k;
  k.t = t;
  k.v = v;
  k.interp = interp;
  k.in = k.out = given(slope, width);
  return k;
}

TEST(KeyFormModel, EveryKindKeepsItsKeysInterpolationsAndHandles) {
  ChannelSpec s;
  s.name = "keys";
  s.pre = s.post = Extrapolation::linear;
  // One segment of each kind; the bezier key's handles are narrower than their intervals (no
  // repair), the dual-valued key ends a linear segment.
  s.keys = {key(0, 1, Interp::bezier, 0.5, 0.25), key(1, 3, Interp::hermite, -2.0, 0.25),
            key(2, 0, Interp::linear, 1.0),       key(3, 2, Interp::held),
            key(4, 5, Interp::held_next),         key(5, 1, Interp::sine),
            key(6, -1, Interp::bezier, 1.5, 0.3), key(7, 4, Interp::bezier, -0.75, 0.2)};
  s.keys[3].v_in = 2.5;
  ChannelBuild b = Channel::build(s);
  ASSERT_TRUE(b.ok()) << b.errors[0].message;
  const auto knots = b.channel->knots();
  ASSERT_EQ(knots.size(), s.keys.size());
  const std::optional<SegmentKind> kinds[] = {
      SegmentKind::bezier,        SegmentKind::hermite, SegmentKind::linear, SegmentKind::constant,
      SegmentKind::constant_next, SegmentKind::easing,  SegmentKind::bezier, std::nullopt};
  for (std::size_t i = 0; i < knots.size(); ++i) {
    const Key& k = s.keys[i];
    const std::string what = "key " + std::to_string(i);
    EXPECT_EQ(knots[i].t, k.t) << what;
    EXPECT_EQ(knots[i].value, k.v) << what;
    EXPECT_EQ(knots[i].next, kinds[i]) << what;
    // Arriving: the dual value where given, the held value after a held key, else the value.
    const double in = k.v_in                                            ? *k.v_in
                      : (i > 0 && s.keys[i - 1].interp == Interp::held) ? s.keys[i - 1].v
                                                                        : k.v;
    EXPECT_EQ(knots[i].value_in, in) << what;
    // Handles where the segment leaving / arriving is bezier or hermite: a bezier's at the
    // given width, a hermite's at a third of its interval (docs/channels.md, "Keys").
    const bool out = k.interp == Interp::bezier || k.interp == Interp::hermite;
    const bool has_out = out && i + 1 < knots.size();
    const bool has_in = i > 0 && (s.keys[i - 1].interp == Interp::bezier ||
                                  s.keys[i - 1].interp == Interp::hermite);
    ASSERT_EQ(knots[i].out_handle.has_value(), has_out) << what;
    ASSERT_EQ(knots[i].in_handle.has_value(), has_in) << what;
    if (has_out) {
      const double w = k.interp == Interp::hermite ? (s.keys[i + 1].t - k.t) / 3 : *k.out.width;
      expect_point(*knots[i].out_handle, {k.t + w, k.v + k.out.slope * w}, 1e-12, what);
    }
    if (has_in) {
      const double w =
          s.keys[i - 1].interp == Interp::hermite ? (k.t - s.keys[i - 1].t) / 3 : *k.in.width;
      expect_point(*knots[i].in_handle, {k.t - w, in - k.in.slope * w}, 1e-12, what);
    }
  }
  // Linear extrapolation along the end keys' tangents.
  EXPECT_DOUBLE_EQ(b.channel->pre_slope(), 0.5);
  EXPECT_DOUBLE_EQ(b.channel->post_slope(), -0.75);
  EXPECT_DOUBLE_EQ(b.channel->value(-2.0), 1.0 - 2 * 0.5);
  EXPECT_DOUBLE_EQ(b.channel->value(9.0), 4.0 - 2 * 0.75);
}

TEST(KeyFormModel, OneKeyIsOneKnotExtrapolatingAlongItsTangent) {
  ChannelSpec s;
  s.pre = s.post = Extrapolation::linear;
  s.keys = {key(2, 1, Interp::bezier, 0.5)};
  ChannelBuild b = Channel::build(s);
  ASSERT_TRUE(b.ok());
  ASSERT_EQ(b.channel->knots().size(), 1u);
  EXPECT_EQ(b.channel->knots()[0].position(), glm::dvec2(2, 1));
  EXPECT_FALSE(b.channel->knots()[0].in_handle || b.channel->knots()[0].out_handle);
  EXPECT_DOUBLE_EQ(b.channel->value(0.0), 1.0 - 2 * 0.5);
  EXPECT_DOUBLE_EQ(b.channel->value(4.0), 1.0 + 2 * 0.5);
}

}  // namespace
}  // namespace animcurve
