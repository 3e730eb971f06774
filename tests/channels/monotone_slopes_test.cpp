// Fritsch–Carlson monotone slopes, one rule (channels/src/monotone.hpp) behind two ways of
// asking for them: a hermite curve with "slopes": "monotone" and a key-form channel whose keys
// take the `monotone` tangent rule. On the same keys both give the same slope at every key, on
// ordinary keys and near the double limit (values ~1e300, spacing ~1e-300, chords that
// overflow), where every slope stays finite and the curve monotone between its keys.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <animcurve/channels/channel.hpp>

#include "channel_builders.hpp"

namespace animcurve {
namespace {

using test_support::build;

ChannelSpec hermite_monotone(const std::vector<glm::dvec2>& keys) {
  ChannelSpec s = test_support::points_spec("hermite", CurveType::hermite, keys);
  s.slope_rule = SlopeRule::monotone;
  return s;
}

ChannelSpec keyform_monotone(const std::vector<glm::dvec2>& keys) {
  ChannelSpec s;
  s.name = "keys";
  for (glm::dvec2 p : keys) {
    Key k;
    k.t = p.x;
    k.v = p.y;
    k.interp = Interp::bezier;
    k.in.rule = k.out.rule = TangentRule::monotone;
    s.keys.push_back(k);
  }
  return s;
}

bool same(double a, double b) {
  return std::abs(a - b) <= 1e-12 * std::max(std::abs(a), std::abs(b));
}

void expect_same_slopes(const std::vector<glm::dvec2>& keys, const std::string& what) {
  SCOPED_TRACE(what);
  const Channel h = build(hermite_monotone(keys));
  const Channel k = build(keyform_monotone(keys));
  ASSERT_EQ(h.segments().size(), keys.size() - 1);
  ASSERT_EQ(k.segments().size(), keys.size() - 1);
  for (std::size_t i = 0; i < keys.size(); ++i) {
    const double t = keys[i].x;
    // Leaving the key (right limits) and, but for the first, arriving at it (left limits).
    const double hs = h.evaluate(t).slope, ks = k.evaluate(t).slope;
    EXPECT_TRUE(std::isfinite(hs)) << "key " << i << ": " << hs;
    EXPECT_TRUE(same(hs, ks)) << "key " << i << ": hermite " << hs << ", keys " << ks;
    if (i > 0) {
      const double hl = h.evaluate_left(t).slope, kl = k.evaluate_left(t).slope;
      EXPECT_TRUE(same(hl, kl)) << "key " << i << ": hermite " << hl << ", keys " << kl;
    }
  }
  // Monotone between the keys: no value outside the keys' range on either channel.
  for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
    const double lo = std::min(keys[i].y, keys[i + 1].y), hi = std::max(keys[i].y, keys[i + 1].y);
    for (int s = 1; s < 32; ++s) {
      const double t = keys[i].x + (keys[i + 1].x - keys[i].x) * (s / 32.0);
      for (const Channel* c : {&h, &k}) {
        const double v = c->value(t);
        EXPECT_GE(v, lo - 1e-9 * std::max(1.0, std::abs(lo))) << c->name() << " at " << t;
        EXPECT_LE(v, hi + 1e-9 * std::max(1.0, std::abs(hi))) << c->name() << " at " << t;
      }
    }
  }
}

TEST(MonotoneSlopes, HermiteAndKeyFormAgreeOnOrdinaryKeys) {
  // The worked case of TangentRules.MonotoneIsFritschCarlson: slopes τ·0.1, τ·1.5, τ·1.5,
  // τ·0.1 with τ = 3/√226.
  const std::vector<glm::dvec2> keys = {{0, 0}, {1, 0.1}, {2, 3}, {3, 3.1}};
  expect_same_slopes(keys, "worked case");
  const double tau = 3.0 / std::sqrt(226.0);
  const Channel h = build(hermite_monotone(keys));
  EXPECT_NEAR(h.evaluate(1.0).slope, tau * 1.5, 1e-12);
  EXPECT_NEAR(h.evaluate(0.0).slope, tau * 0.1, 1e-12);
  // A plateau, an extremum and uneven spacing.
  expect_same_slopes({{0, 0}, {0.5, 1}, {2, 1}, {2.25, 3}, {4, -2}, {4.1, -1.9}}, "plateau");
}

TEST(MonotoneSlopes, HermiteAndKeyFormAgreeNearTheDoubleLimit) {
  // Values ~1e300 (the largest a channel takes) with chords of opposite signs and a steep rise.
  expect_same_slopes({{0, 0}, {1, 1e300}, {2, -1e300}, {3, 1e300}}, "values 1e300");
  // Spacing ~1e-300: chords 1e300 and more.
  expect_same_slopes({{0, 0}, {1e-300, 1}, {3e-300, 5}, {1, 6}}, "spacing 1e-300");
  // Chords that overflow: 2e300 over 1e-300 is beyond the double range.
  expect_same_slopes({{0, -1e300}, {1e-300, 1e300}, {1, 1e300}, {2, 0}}, "overflowing chord");
  expect_same_slopes({{-1, -1e300}, {0, -1e300}, {1e-300, 1e300}, {2e-300, -1e300}},
                     "overflowing chords either side");
}

}  // namespace
}  // namespace animcurve
