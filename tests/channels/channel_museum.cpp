// The museum: named hard cases, each with a sentence on why it is hard. Every exhibit runs in
// every regression mode, open and (where it fits in one period) wrapped, against the
// reference, and must never produce NaN or infinity in θ, nor NaN in its derivatives.

#include <cmath>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <animcurve/channels/channel.hpp>

#include "reference_curve.hpp"

namespace animcurve {
namespace {

using reference::describe;

struct Exhibit {
  std::string name;
  std::string why;
  ChannelSpec spec;
};

ChannelSpec make(CurveType curve, std::vector<glm::dvec2> points, double period = 0.0) {
  ChannelSpec s;
  s.curve = curve;
  s.points = std::move(points);
  if (period > 0) {
    s.wrap = true;
    s.period = period;
  }
  return s;
}

std::vector<Exhibit> museum() {
  std::vector<Exhibit> m;
  auto add = [&](std::string name, std::string why, ChannelSpec s) {
    s.name = name;
    m.push_back({std::move(name), std::move(why), std::move(s)});
  };
  using C = CurveType;
  add("RegressiveS",
      "both handles reach past the other key, so t(u) runs backwards in the middle and θ(t) "
      "would have three values there",
      make(C::bezier, {{0, 0}, {1.6, 1}, {-0.6, 0}, {1, 1}}));
  add("BoldS", "L1 > 1 yet inside the ellipse: t' stays positive, so a repair here would be a bug",
      make(C::bezier, {{0, 0}, {1.1, 1}, {0.7, -0.5}, {1, 1}}));
  add("CornerJustInside",
      "on the 4/3–1/3 tip of the region t' has a near-double root: the inversion works "
      "with a t' that all but vanishes mid-segment",
      make(C::bezier, {{0, 0}, {4.0 / 3.0 - 1e-9, 1}, {2.0 / 3.0, 0}, {1, 1}}));
  add("CornerBeyond",
      "L1 > 4/3 cannot be reached keeping L1, so keep-start must jump to exactly (4/3, 1/3), "
      "where t' touches zero",
      make(C::bezier, {{0, 0}, {1.6, 1.2}, {0.4, 0.5}, {1, 1}}));
  add("NearVertical",
      "t'(0) = 3e-12: the slope at the key is ~1e12 and the inversion must not lose θ near it",
      make(C::bezier, {{0, 0}, {1e-12, 1}, {0.7, 1}, {1, 0.5}}));
  add("Vertical", "t'(0) = 0 with θ' ≠ 0: the slope is +∞ exactly, never NaN",
      make(C::bezier, {{0, 0}, {0, 1}, {0.7, 1}, {1, 0.5}, {1.3, 0}, {2, 0.2}, {2, 1}}));
  add("BackwardHandle",
      "a handle pointing back in time folds t(u) over; it must be collapsed and reported",
      make(C::bezier, {{0, 0}, {-0.5, 1}, {0.6, 1}, {1, 0}, {1.4, -1}, {2.3, 0}, {2, 0.5}}));
  add("KeysNanoApartLinear",
      "a segment 1e-9 wide: the slope is huge and Δ is at the edge of the time's "
      "precision",
      make(C::linear, {{0, 0}, {1e-9, 1}, {1, 0}}));
  add("KeysNanoApartCatmullRom",
      "tangents from the wide neighbour make the tiny segment's widths ~1e8: "
      "the repair must bring them back without NaN",
      make(C::catmull_rom, {{0, 0}, {1e-9, 1}, {1, 0}, {2, 1}}));
  add("KeysNanoApartC2",
      "the natural spline's tangents across a 1e-9 gap are wildly uneven and can point "
      "backwards in time",
      make(C::c2_interpolating, {{0, 0}, {1e-9, 1}, {1, 0}, {2, 1}}));
  add("KeysNanoApartHermite", "finite-difference slopes across a 1e-9 gap are ~1e9",
      make(C::hermite, {{0, 0}, {1e-9, 1}, {1, 0}, {2, 1}}));
  add("TimesNearMillion",
      "at t ≈ 1e6 a double resolves ~1e-10, so only ~9 digits of the position inside "
      "a 0.25-wide segment survive",
      make(C::catmull_rom,
           {{1e6, 0}, {1e6 + 0.25, 1}, {1e6 + 0.5, -1}, {1e6 + 0.75, 0.5}, {1e6 + 1, 0}}));
  add("TimesNearMillionBezier",
      "inverting t(u) at 1e6 with handles: bisection and Newton both stall at "
      "the time's ulp",
      make(C::bezier, {{1e6, 0}, {1e6 + 0.2, 1}, {1e6 + 0.3, 1}, {1e6 + 0.5, 0}}));
  add("ValuesNear1e30",
      "θ ≈ 1e30: tolerances must be relative, and squared or cubed intermediates must not "
      "overflow",
      make(C::c2_interpolating, {{0, 1e30}, {1, -2e30}, {2, 3e30}, {3, 1e30}}));
  add("ValuesNear1e30Hermite", "auto slopes of 1e30 per second times the interval must stay finite",
      make(C::hermite, {{0, 1e30}, {1, -2e30}, {2, 3e30}}));
  add("CatmullRomTensionZero",
      "zero tangents stop the curve at every key, so dθ/dt there is 0/0 and must "
      "come from the limit",
      [] {
        ChannelSpec s = make(C::catmull_rom, {{0, 0}, {1, 2}, {2, 2}, {3, 5}});
        s.tension = 0;
        return s;
      }());
  add("CatmullRomTensionOne", "τ = 1 doubles the tangents: even even spacing gives widths of 2/3",
      [] {
        ChannelSpec s = make(C::catmull_rom, {{0, 0}, {0.2, 2}, {2, 2}, {2.1, 5}});
        s.tension = 1;
        return s;
      }());
  add("BSplineUnevenDeBoor",
      "very uneven de Boor points never regress, and the tripled ends stop the curve",
      make(C::b_spline, {{0, 0}, {0.001, 3}, {5, -1}, {5.002, 1}}));
  add("HermiteSteepGivenSlopes", "slopes of ±1e6 make θ swing far beyond the keys between them",
      [] {
        ChannelSpec s = make(C::hermite, {{0, 0}, {1, 1}, {2, 0}});
        s.slope_rule = SlopeRule::given;
        s.slopes = {{1e6, 1e6}, {-1e6, 1e6}, {0, -1e6}};
        return s;
      }());
  add("StepWrapped",
      "the step's closing segment runs to the phantom key at t0 + L and the left limit at "
      "the seam is the last key's value",
      make(C::step, {{0, 1}, {1, 2}, {2, 3}}, 3.5));
  add("BezierClosingHandles",
      "a multiple-of-three point count turns the last two points into the handles "
      "of the closing segment, which here also regress",
      make(C::bezier, {{0, 0}, {0.5, 1}, {1, 1}, {1.5, 0}, {4.5, -1}, {0.5, -1}}, 3.0));
  // The smallest channels of every type, open and wrapped.
  for (CurveType c : reference::kAllCurves) {
    const std::string n(to_string(c));
    add("TwoPoint_" + n,
        "no interior keys and no real neighbours: every phantom / reflection rule is used "
        "at once",
        make(c, {{0.5, -1}, {2, 3}}));
    add("TwoPointWrapped_" + n, "two keys and their phantoms are the whole loop",
        make(c, {{0.5, -1}, {2, 3}}, 2.25));
    add("OnePoint_" + n, "a constant: no segment at all, every time maps to the one value",
        make(c, {{0.5, -1}}));
    add("OnePointWrapped_" + n, "a constant loop: the phantoms coincide with the key shifted by L",
        make(c, {{0.5, -1}}, 2.0));
  }
  return m;
}

// Test names print the exhibit's name rather than its bytes.
void PrintTo(const Exhibit& x, std::ostream* os) { *os << x.name; }

constexpr RegressionMode kModes[] = {RegressionMode::keep_ratio, RegressionMode::contain,
                                     RegressionMode::keep_start, RegressionMode::error};

class Museum : public ::testing::TestWithParam<Exhibit> {};

TEST_P(Museum, MatchesReferenceInEveryModeWithoutNaN) {
  for (RegressionMode mode : kModes)
    for (Extrapolation ex :
         {Extrapolation::hold, Extrapolation::linear, Extrapolation::oscillate}) {
      ChannelSpec spec = GetParam().spec;
      spec.regression = mode;
      spec.pre = ex;
      spec.post = ex == Extrapolation::oscillate ? Extrapolation::cycle_offset : ex;
      SCOPED_TRACE(GetParam().name + " (" + GetParam().why + ")\n  " + describe(spec));
      const reference::ReferenceCurve ref = reference::build_reference(spec);
      ChannelBuild b;
      ASSERT_NO_THROW(b = Channel::build(spec));
      if (ref.refused) {
        EXPECT_FALSE(b.ok()) << "error mode must refuse segment " << ref.refused_segment;
        EXPECT_FALSE(b.errors.empty());
        continue;
      }
      ASSERT_TRUE(b.ok()) << (b.errors.empty() ? ""
                                               : b.errors[0].where + ": " + b.errors[0].message);
      const Channel& ch = *b.channel;
      const double tol = 1e-9 * ref.value_scale();
      const double d = ref.constant ? 1.0 : ref.end - ref.start;
      std::vector<double> times;
      for (int k = -400; k <= 1400; ++k) times.push_back(ref.start + d * k / 1000.0);
      for (const auto& key : ref.keys) {
        times.push_back(key.x);
        times.push_back(std::nextafter(key.x, -1e300));
        times.push_back(std::nextafter(key.x, 1e300));
      }
      for (double t : times) {
        const Evaluation e = ch.evaluate(t);
        ASSERT_TRUE(std::isfinite(e.value)) << "t = " << t;
        ASSERT_FALSE(std::isnan(e.slope)) << "t = " << t;
        ASSERT_FALSE(std::isnan(e.curvature)) << "t = " << t;
        const Evaluation l = ch.evaluate_left(t);
        ASSERT_TRUE(std::isfinite(l.value)) << "t = " << t;
        ASSERT_FALSE(std::isnan(l.slope)) << "t = " << t;
        ASSERT_FALSE(std::isnan(l.curvature)) << "t = " << t;
        EXPECT_TRUE(reference::agrees(ref, t, e.value, tol))
            << "t = " << t << " value " << e.value << " reference " << ref.value(t);
      }
      for (const Segment& seg : ch.segments())
        EXPECT_GE(reference::min_relative_t_velocity(seg.bezier.v), -1e-12);
      EXPECT_EQ(ch.repairs().empty(), ref.repairs.empty());
    }
}

TEST(MuseumNotes, BoldSIsRepairedOnlyByContain) {
  // Inside the region, so no mode that repairs regression touches it; contain scales back
  // every handle wider than its interval (docs/channels.md, section 3).
  for (const Exhibit& x : museum())
    if (x.name == "BoldS")
      for (RegressionMode mode : kModes) {
        ChannelSpec s = x.spec;
        s.regression = mode;
        const ChannelBuild b = Channel::build(s);
        ASSERT_TRUE(b.ok());
        if (mode != RegressionMode::contain) {
          EXPECT_TRUE(b.channel->repairs().empty()) << to_string(mode);
          continue;
        }
        ASSERT_FALSE(b.channel->repairs().empty());
        for (const Repair& r : b.channel->repairs()) {
          EXPECT_EQ(r.kind, Repair::Kind::contained);
          EXPECT_LE(r.new_l1, 1.0);
          EXPECT_LE(r.new_l2, 1.0);
        }
      }
}

TEST(MuseumNotes, RegressiveSIsRepairedInEveryModeButError) {
  for (const Exhibit& x : museum())
    if (x.name == "RegressiveS")
      for (RegressionMode mode : kModes) {
        ChannelSpec s = x.spec;
        s.regression = mode;
        const ChannelBuild b = Channel::build(s);
        EXPECT_EQ(b.ok(), mode != RegressionMode::error) << to_string(mode);
        if (b.ok()) {
          EXPECT_EQ(b.channel->repairs().size(), 1u) << to_string(mode);
        }
      }
}

TEST(MuseumNotes, VerticalSlopeIsInfinite) {
  for (const Exhibit& x : museum())
    if (x.name == "Vertical") {
      const ChannelBuild b = Channel::build(x.spec);
      ASSERT_TRUE(b.ok());
      EXPECT_EQ(b.channel->evaluate(0).slope, std::numeric_limits<double>::infinity());
      // The second segment's end handle is vertical too: θ rises into that key straight up.
      EXPECT_EQ(b.channel->evaluate_left(2).slope, std::numeric_limits<double>::infinity());
      EXPECT_GT(b.channel->evaluate(1e-15).slope, 1e6);
    }
}

INSTANTIATE_TEST_SUITE_P(Exhibits, Museum, ::testing::ValuesIn(museum()),
                         [](const ::testing::TestParamInfo<Exhibit>& info) {
                           std::string name = info.param.name;
                           for (char& c : name)
                             if (c == '-') c = '_';
                           return name;
                         });

}  // namespace
}  // namespace animcurve
