// Building validates the spec: every problem comes back as a SpecError whose `where` is the
// JSON pointer of the offending member (relative to the channel), never as an exception, a
// crash or a half-built channel. And the one accepted irregularity, the closing key of a loop,
// is dropped and reported.

#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <animcurve/channels/channel.hpp>

namespace animcurve {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

ChannelSpec spec_of(CurveType curve, std::vector<glm::dvec2> points) {
  ChannelSpec s;
  s.name = "v";
  s.curve = curve;
  s.points = std::move(points);
  return s;
}

ChannelBuild build(const ChannelSpec& s) {
  ChannelBuild b;
  EXPECT_NO_THROW(b = Channel::build(s));
  return b;
}

std::string wheres(const ChannelBuild& b) {
  std::string out;
  for (const SpecError& e : b.errors) {
    out += "[" + std::string(to_string(e.kind)) + " " + e.where + ": " + e.message + "] ";
  }
  return out;
}

// Refused, with an error at exactly `where` that says something (and is of `kind`, when
// given).
void expect_error_at(const ChannelSpec& s, const std::string& where,
                     std::optional<ErrorKind> kind = std::nullopt) {
  const ChannelBuild b = build(s);
  EXPECT_FALSE(b.ok()) << "expected an error at " << where;
  EXPECT_FALSE(b.channel.has_value());
  bool found = false;
  for (const SpecError& e : b.errors) {
    found |= e.where == where && !e.message.empty() && (!kind || e.kind == *kind);
  }
  EXPECT_TRUE(found) << "expected " << (kind ? to_string(*kind) : "an error") << " at " << where
                     << ", got " << wheres(b);
}

// Refused, with an error whose pointer starts with `prefix`.
void expect_error_under(const ChannelSpec& s, const std::string& prefix) {
  const ChannelBuild b = build(s);
  EXPECT_FALSE(b.ok()) << "expected an error under " << prefix;
  bool found = false;
  for (const SpecError& e : b.errors) found |= e.where.rfind(prefix, 0) == 0 && !e.message.empty();
  EXPECT_TRUE(found) << "expected " << prefix << "…, got " << wheres(b);
}

TEST(ChannelValidation, UnsortedAndDuplicateKeyTimesPointAtTheKey) {
  for (CurveType c : {CurveType::linear, CurveType::step, CurveType::b_spline,
                      CurveType::catmull_rom, CurveType::c2_interpolating, CurveType::hermite}) {
    SCOPED_TRACE(std::string(to_string(c)));
    expect_error_at(spec_of(c, {{0, 0}, {2, 1}, {1, 0}, {3, 1}}), "/points/2", ErrorKind::order);
    expect_error_at(spec_of(c, {{0, 0}, {1, 1}, {1, 0}}), "/points/2", ErrorKind::order);
    expect_error_at(spec_of(c, {{0, 0}, {1, 1}, {2, 0}, {3, 1}, {3, 2}}), "/points/4",
                    ErrorKind::order);
  }
}

TEST(ChannelValidation, BezierOrdersOnlyItsKeys) {
  // Key P6 before key P3.
  expect_error_at(
      spec_of(CurveType::bezier, {{0, 0}, {1, 1}, {2, 1}, {3, 0}, {3.5, 1}, {3.6, 1}, {2.5, 0}}),
      "/points/6");
  // A leftover point after the last group must come after it.
  expect_error_at(spec_of(CurveType::bezier, {{0, 0}, {1, 1}, {2, 1}, {3, 0}, {3, 1}}),
                  "/points/4");
  // Handles may lie anywhere: these are repaired, not refused.
  const ChannelBuild b = build(spec_of(CurveType::bezier, {{0, 0}, {5, 1}, {-2, 1}, {3, 0}}));
  EXPECT_TRUE(b.ok()) << wheres(b);
}

TEST(ChannelValidation, WrapPointsMustLieWithinOnePeriod) {
  ChannelSpec s = spec_of(CurveType::linear, {{0, 0}, {1, 1}, {2.5, 0}});
  s.wrap = true;
  s.period = 2.0;
  const ChannelBuild b = build(s);
  EXPECT_FALSE(b.ok());
  bool located = false;
  // The period is the scene's duration, not a channel member: the span is charged to the point
  // or to "wrap".
  for (const SpecError& e : b.errors)
    located |= e.where == "/points/2" || e.where == "/wrap" || e.where == "/period";
  EXPECT_TRUE(located) << wheres(b);
  // The same points are fine without wrap.
  s.wrap = false;
  EXPECT_TRUE(build(s).ok());
}

TEST(ChannelValidation, WrapPeriodMustBeFiniteAndPositive) {
  // The period is the scene's duration (no channel member of its own), so the error belongs to
  // "wrap", the member that needs it.
  for (double p : {0.0, -1.0, kNaN, kInf}) {
    ChannelSpec s = spec_of(CurveType::catmull_rom, {{0, 0}, {1, 1}});
    s.wrap = true;
    s.period = p;
    SCOPED_TRACE(p);
    expect_error_at(s, "/wrap", ErrorKind::range);
  }
}

TEST(ChannelValidation, ClosingKeyWithADifferentValueIsAnError) {
  ChannelSpec s = spec_of(CurveType::catmull_rom, {{0, 0}, {1, 1}, {2, 0.5}, {3, 0.25}});
  s.wrap = true;
  s.period = 3.0;
  expect_error_at(s, "/points/3", ErrorKind::mismatch);
}

TEST(ChannelValidation, EachProblemOfASpecReportsWhatFailedAsItsKind) {
  expect_error_at(spec_of(CurveType::linear, {}), "/points", ErrorKind::missing);
  ChannelSpec tension = spec_of(CurveType::catmull_rom, {{0, 0}, {1, 1}});
  tension.tension = 1.5;
  expect_error_at(tension, "/tension", ErrorKind::range);
  expect_error_at(spec_of(CurveType::linear, {{0, 0}, {1, kInf}}), "/points/1/1", ErrorKind::range);
  ChannelSpec both = spec_of(CurveType::linear, {{0, 0}, {1, 1}});
  both.keys.resize(2);
  both.keys[1].t = 1.0;
  expect_error_at(both, "", ErrorKind::conflict);
  ChannelSpec slopes = spec_of(CurveType::hermite, {{0, 0}, {1, 1}});
  slopes.slope_rule = SlopeRule::given;
  slopes.slopes = {{1.0, 1.0}};
  expect_error_at(slopes, "/slopes", ErrorKind::mismatch);
  // A handle behind its key in time: θ(t) would be multi-valued.
  ChannelSpec regression = spec_of(CurveType::bezier, {{0, 0}, {2, 1}, {-1, 1}, {1, 0}});
  regression.regression = RegressionMode::error;
  expect_error_at(regression, "/points/1", ErrorKind::regression);
}

TEST(ChannelValidation, ClosingKeyWithTheSameValueIsDroppedAndReported) {
  for (CurveType c : {CurveType::linear, CurveType::step, CurveType::catmull_rom,
                      CurveType::c2_interpolating, CurveType::b_spline, CurveType::hermite}) {
    SCOPED_TRACE(std::string(to_string(c)));
    ChannelSpec s = spec_of(c, {{0, 0.5}, {1, 1}, {2, -0.5}, {3, 0.5}});
    s.wrap = true;
    s.period = 3.0;
    const ChannelBuild b = build(s);
    ASSERT_TRUE(b.ok()) << wheres(b);
    const Channel& ch = *b.channel;
    ASSERT_TRUE(ch.dropped_closing_key().has_value());
    EXPECT_EQ(*ch.dropped_closing_key(), glm::dvec2(3, 0.5));
    EXPECT_EQ(ch.points().size(), 3u);
    // The loop is the same as without the closing key.
    ChannelSpec without = s;
    without.points.pop_back();
    const ChannelBuild w = build(without);
    ASSERT_TRUE(w.ok());
    EXPECT_FALSE(w.channel->dropped_closing_key().has_value());
    for (double t = -1; t <= 4; t += 0.0625) EXPECT_EQ(ch.value(t), w.channel->value(t)) << t;
    EXPECT_NEAR(ch.value(3.0), ch.value(0.0), 1e-12);
  }
}

TEST(ChannelValidation, ClosingKeyOfABezierLoopLeavesTheClosingHandles) {
  // Seven points, the last the closing key: six remain, so P4 and P5 become the handles of the
  // closing segment P3 → P0 + (L, 0) — the same curve as drawn.
  ChannelSpec s =
      spec_of(CurveType::bezier, {{0, 0}, {0.5, 1}, {1, 1}, {1.5, 0}, {2, -1}, {2.5, -1}, {3, 0}});
  s.wrap = true;
  s.period = 3.0;
  const ChannelBuild b = build(s);
  ASSERT_TRUE(b.ok()) << wheres(b);
  ASSERT_TRUE(b.channel->dropped_closing_key().has_value());
  ASSERT_EQ(b.channel->segments().size(), 2u);
  const auto& v = b.channel->segments()[1].bezier.v;
  EXPECT_EQ(v[1], glm::dvec2(2, -1));
  EXPECT_EQ(v[2], glm::dvec2(2.5, -1));
  EXPECT_EQ(v[3], glm::dvec2(3, 0));
}

TEST(ChannelValidation, AClosingHandleAtOnePeriodIsAHandleNotAClosingKey) {
  // Six points of a wrapped Bézier: P3 → P0 + (L, 0) has the closing handles P4 and P5. P5 at
  // exactly t0 + L with the first value is still a handle (the closing-key rule is for keys):
  // nothing is dropped and the closing segment ends on the phantom key.
  ChannelSpec s = spec_of(CurveType::bezier, {{0, 0}, {0.5, 1}, {1, 1}, {1.5, 0}, {2, -1}, {3, 0}});
  s.wrap = true;
  s.period = 3.0;
  const ChannelBuild b = build(s);
  ASSERT_TRUE(b.ok()) << wheres(b);
  EXPECT_FALSE(b.channel->dropped_closing_key().has_value());
  ASSERT_EQ(b.channel->segments().size(), 2u);
  const auto& v = b.channel->segments()[1].bezier.v;
  EXPECT_EQ(v[2], glm::dvec2(3, 0));
  EXPECT_EQ(v[3], glm::dvec2(3, 0));
  // A closing handle of another value is not a closing key of the wrong value either.
  s.points.back() = {3, 0.25};
  EXPECT_TRUE(build(s).ok()) << wheres(build(s));
}

TEST(ChannelValidation, HermiteSlopeCountMustMatchThePoints) {
  ChannelSpec s = spec_of(CurveType::hermite, {{0, 0}, {1, 1}, {2, 0}});
  s.slope_rule = SlopeRule::given;
  s.slopes = {{0, 0}, {1, 1}};
  expect_error_at(s, "/slopes");
  s.slopes.clear();
  expect_error_at(s, "/slopes");
  s.slopes = {{0, 0}, {1, 1}, {0, 0}, {2, 2}};
  expect_error_at(s, "/slopes");
  s.slopes = {{0, 0}, {1, 1}, {0, 0}};
  EXPECT_TRUE(build(s).ok());
}

TEST(ChannelValidation, TensionMustLieInZeroToOne) {
  for (double tau : {-0.1, 1.5, kNaN, kInf}) {
    ChannelSpec s = spec_of(CurveType::catmull_rom, {{0, 0}, {1, 1}, {2, 0}});
    s.tension = tau;
    SCOPED_TRACE(tau);
    expect_error_at(s, "/tension");
  }
  for (double tau : {0.0, 1.0}) {
    ChannelSpec s = spec_of(CurveType::catmull_rom, {{0, 0}, {1, 1}, {2, 0}});
    s.tension = tau;
    EXPECT_TRUE(build(s).ok()) << tau;
  }
}

TEST(ChannelValidation, NonFiniteNumbersAreLocated) {
  for (CurveType c :
       {CurveType::linear, CurveType::bezier, CurveType::b_spline, CurveType::c2_interpolating}) {
    SCOPED_TRACE(std::string(to_string(c)));
    expect_error_under(spec_of(c, {{0, 0}, {1, kNaN}, {2, 0}, {3, 1}}), "/points/1");
    expect_error_under(spec_of(c, {{0, 0}, {1, 1}, {kInf, 0}, {3, 1}}), "/points/2");
    expect_error_under(spec_of(c, {{0, 0}, {1, 1}, {2, -kInf}, {3, 1}}), "/points/2");
    expect_error_under(spec_of(c, {{kNaN, 0}}), "/points/0");
  }
  ChannelSpec h = spec_of(CurveType::hermite, {{0, 0}, {1, 1}, {2, 0}});
  h.slope_rule = SlopeRule::given;
  h.slopes = {{0, 0}, {kNaN, 1}, {0, 0}};
  expect_error_under(h, "/slopes/1");
  h.slopes = {{0, 0}, {1, 1}, {0, kInf}};
  expect_error_under(h, "/slopes/2");
}

TEST(ChannelValidation, NoPointsIsAnError) {
  expect_error_at(spec_of(CurveType::linear, {}), "/points");
}

TEST(ChannelValidation, FloodOfBadInputNeverThrows) {
  // Every combination of the above at once still returns errors, not exceptions.
  ChannelSpec s = spec_of(CurveType::hermite, {{kNaN, kInf}, {1, 1}, {0.5, kNaN}});
  s.wrap = true;
  s.period = -kInf;
  s.tension = kNaN;
  s.slope_rule = SlopeRule::given;
  s.slopes = {{kNaN, kNaN}};
  const ChannelBuild b = build(s);
  EXPECT_FALSE(b.ok());
  EXPECT_GE(b.errors.size(), 2u) << wheres(b);
}

}  // namespace
}  // namespace animcurve
