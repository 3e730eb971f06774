// The curve pieces: every cubic follows θ(t) exactly (the Bernstein form written out here,
// against Channel::value), clipped ends land on θ(t0) and θ(t1), repetitions are the channel's
// own cubics moved, easing polylines stay within the tolerance, jumps join what they separate.
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <type_traits>

#include <gtest/gtest.h>

#include <animcurve/channels/track.hpp>
#include <animcurve/plot/pieces.hpp>

#include "channel_builders.hpp"

namespace animcurve {
namespace {

using test_support::build;

using test_support::points_spec;

// A few points for each curve type (bezier: key, handle, handle, key, …).
std::vector<glm::dvec2> points_for(CurveType c) {
  if (c == CurveType::bezier) {
    return {{0, 0}, {0.3, 2.5}, {0.6, 3}, {1, 2}, {1.4, 1}, {1.7, -1.5}, {2, -1}};
  }
  return {{0, 0}, {0.4, 2.5}, {1, 1.25}, {1.3, -2}, {2, 0.5}};
}

Key key(double t, double v, Interp interp) {
  Key k;
  k.t = t;
  k.v = v;
  k.interp = interp;
  return k;
}

// Σ P_i C(3,i) u^i (1−u)^(3−i), written out.
glm::dvec2 bernstein(const std::array<glm::dvec2, 4>& p, double u) {
  const double s = 1 - u;
  return s * s * s * p[0] + 3 * u * s * s * p[1] + 3 * u * u * s * p[2] + u * u * u * p[3];
}

double scale_of(const Channel& c, double t0, double t1) {
  double m = 1;
  for (int k = 0; k <= 200; ++k) m = std::max(m, std::abs(c.value(t0 + (t1 - t0) * k / 200)));
  return m;
}

// Each cubic (not a jump) follows θ(t) at 63 interior parameters; each piece starts where the
// previous one ends in t, the first at t0 and the last at t1.
void expect_follows(const Channel& c, const std::vector<CurvePiece>& pieces, double t0, double t1,
                    double tolerance_value) {
  ASSERT_FALSE(pieces.empty());
  const double scale = scale_of(c, t0, t1);
  EXPECT_EQ(piece_start(pieces.front()).x, t0);
  EXPECT_EQ(piece_end(pieces.back()).x, t1);
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    SCOPED_TRACE("piece " + std::to_string(i));
    const CurvePiece& p = pieces[i];
    if (i > 0) {
      EXPECT_NEAR(piece_start(p).x, piece_end(pieces[i - 1]).x, 1e-12 * std::max(1.0, t1 - t0));
      EXPECT_NEAR(piece_start(p).y, piece_end(pieces[i - 1]).y, 1e-9 * scale);
    }
    if (p.jump) {
      ASSERT_EQ(p.points.size(), 2u);
      EXPECT_EQ(p.points[0].x, p.points[1].x);
      continue;
    }
    if (p.kind == CurvePiece::Kind::cubic) {
      EXPECT_LE(p.cubic[0].x, p.cubic[1].x + 1e-12);
      for (int k = 1; k < 64; ++k) {
        const glm::dvec2 q = bernstein(p.cubic, k / 64.0);
        ASSERT_NEAR(q.y, c.value(q.x), 1e-9 * scale) << "t = " << q.x;
      }
    } else {
      for (std::size_t j = 1; j < p.points.size(); ++j) {
        const glm::dvec2 a = p.points[j - 1], b = p.points[j];
        ASSERT_GT(b.x, a.x);
        for (int k = 0; k <= 8; ++k) {
          const double t = a.x + (b.x - a.x) * k / 8;
          const double line = a.y + (b.y - a.y) * k / 8;
          // A polyline ends on the left limit (a dual-valued key after it is a jump piece).
          const double want = k == 8 ? c.evaluate_left(t).value : c.value(t);
          ASSERT_NEAR(line, want, tolerance_value) << "t = " << t;
        }
      }
    }
  }
}

TEST(CurvePieces, EverySegmentIsOneCubicWithTheChannelsOwnControlPoints) {
  for (CurveType curve : kCurveTypes) {
    SCOPED_TRACE(std::string(to_string(curve)));
    const Channel c = build(points_spec(curve, points_for(curve)));
    PieceOptions o;
    o.t0 = c.start() - 0.5;
    o.t1 = c.end() + 0.5;
    const std::vector<CurvePiece> pieces = curve_pieces(c, o);
    expect_follows(c, pieces, o.t0, o.t1, 0);
    std::vector<const CurvePiece*> inside;
    for (const CurvePiece& p : pieces) {
      if (p.jump) continue;
      EXPECT_EQ(p.kind, CurvePiece::Kind::cubic);
      if (p.region == CurvePiece::Region::inside) inside.push_back(&p);
      if (piece_end(p).x <= c.start()) {
        EXPECT_EQ(p.region, CurvePiece::Region::before);
      }
      if (piece_start(p).x >= c.end()) {
        EXPECT_EQ(p.region, CurvePiece::Region::after);
      }
    }
    ASSERT_EQ(inside.size(), c.segments().size());
    for (std::size_t i = 0; i < inside.size(); ++i) {
      const Segment& s = c.segments()[i];
      if (s.kind == SegmentKind::constant) {
        // A step is flat at its key's value over its interval.
        EXPECT_EQ(inside[i]->cubic[0], s.bezier.v[0]);
        EXPECT_EQ(inside[i]->cubic[3].x, s.bezier.v[3].x);
        EXPECT_EQ(inside[i]->cubic[3].y, s.bezier.v[0].y);
        continue;
      }
      for (int k = 0; k < 4; ++k) EXPECT_EQ(inside[i]->cubic[k], s.bezier.v[k]) << k;
    }
  }
}

TEST(CurvePieces, ClippedCubicsEndOnTheValuesAtTheRangeEdges) {
  for (CurveType curve : kCurveTypes) {
    SCOPED_TRACE(std::string(to_string(curve)));
    const Channel c = build(points_spec(curve, points_for(curve)));
    PieceOptions o;
    o.t0 = 0.237;
    o.t1 = 1.713;
    const std::vector<CurvePiece> pieces = curve_pieces(c, o);
    expect_follows(c, pieces, o.t0, o.t1, 0);
    const double scale = scale_of(c, o.t0, o.t1);
    EXPECT_NEAR(piece_start(pieces.front()).y, c.value(o.t0), 1e-9 * scale);
    EXPECT_NEAR(piece_end(pieces.back()).y, c.value(o.t1), 1e-9 * scale);
    // Clipping keeps the shape: the first piece is a cubic sub-curve of the first segment in
    // view, whose start handle points along the curve's tangent there.
    const CurvePiece& first = pieces.front();
    ASSERT_EQ(first.kind, CurvePiece::Kind::cubic);
    const Evaluation e = c.evaluate(o.t0);
    const glm::dvec2 d = first.cubic[1] - first.cubic[0];
    if (curve != CurveType::step && d.x > 0) {
      EXPECT_NEAR(d.y / d.x, e.slope, 1e-6 * std::max(1.0, std::abs(e.slope)));
    }
  }
}

TEST(CurvePieces, RepetitionsAreTheCubicsMovedAsMapTimeMapsThem) {
  for (Extrapolation mode :
       {Extrapolation::cycle, Extrapolation::cycle_offset, Extrapolation::oscillate}) {
    for (CurveType curve :
         {CurveType::bezier, CurveType::hermite, CurveType::step, CurveType::b_spline}) {
      SCOPED_TRACE(std::string(to_string(mode)) + " " + std::string(to_string(curve)));
      ChannelSpec spec = points_spec(curve, points_for(curve));
      spec.pre = spec.post = mode;
      const Channel c = build(spec);
      const double span = c.end() - c.start();
      PieceOptions o;
      o.t0 = c.start() - 2.3 * span;
      o.t1 = c.end() + 2.7 * span;
      const std::vector<CurvePiece> pieces = curve_pieces(c, o);
      expect_follows(c, pieces, o.t0, o.t1, 0);
      std::size_t before = 0, after = 0;
      for (const CurvePiece& p : pieces) {
        if (p.jump) continue;
        if (p.region == CurvePiece::Region::before) ++before;
        if (p.region == CurvePiece::Region::after) ++after;
        EXPECT_EQ(p.kind, CurvePiece::Kind::cubic);
        EXPECT_FALSE(p.phantom);
      }
      // Two whole repetitions and parts of a third on each side, each of every segment.
      EXPECT_GE(before, 2 * c.segments().size() + 1);
      EXPECT_GE(after, 2 * c.segments().size() + 1);
    }
  }
}

// One region enum (TimeRegion) for the time map and the pieces: under hold and linear
// extrapolation every piece lies in the region Channel::map_time gives its middle; under
// repetition map_time says inside (a repetition of the keyed range) where the piece says before
// or after (drawn dashed), on the side of the keyed range it lies.
TEST(CurvePieces, PiecesAndTheTimeMapShareOneRegion) {
  static_assert(std::is_same_v<CurvePiece::Region, Channel::TimeMap::Region>);
  static_assert(std::is_same_v<CurvePiece::Region, TimeRegion>);
  for (Extrapolation mode : kExtrapolations) {
    SCOPED_TRACE(std::string(to_string(mode)));
    ChannelSpec spec = points_spec(CurveType::hermite, points_for(CurveType::hermite));
    spec.pre = spec.post = mode;
    const Channel c = build(spec);
    PieceOptions o;
    o.t0 = c.start() - 3.1;
    o.t1 = c.end() + 2.9;
    std::size_t checked = 0;
    for (const CurvePiece& p : curve_pieces(c, o)) {
      if (p.jump) continue;
      const double middle = 0.5 * (piece_start(p).x + piece_end(p).x);
      const Channel::TimeMap m = c.map_time(middle);
      const TimeRegion side = middle < c.start() ? TimeRegion::before
                              : middle > c.end() ? TimeRegion::after
                                                 : TimeRegion::inside;
      EXPECT_EQ(p.region, side) << middle;
      EXPECT_EQ(m.region, mode == Extrapolation::hold || mode == Extrapolation::linear
                              ? side
                              : TimeRegion::inside)
          << middle;
      ++checked;
    }
    EXPECT_GE(checked, 3u);
  }
}

TEST(CurvePieces, AWrappedChannelRepeatsItsPeriodAsPhantoms) {
  ChannelSpec spec = points_spec(CurveType::c2_interpolating, {{0, 0}, {0.3, 1}, {0.7, -0.5}});
  spec.wrap = true;
  spec.period = 1;
  const Channel c = build(spec);
  PieceOptions o;
  o.t0 = -1.6;
  o.t1 = 2.35;
  const std::vector<CurvePiece> pieces = curve_pieces(c, o);
  expect_follows(c, pieces, o.t0, o.t1, 0);
  for (const CurvePiece& p : pieces) {
    const bool outside = piece_end(p).x <= c.start() || piece_start(p).x >= c.end();
    EXPECT_EQ(p.phantom, outside);
    if (outside) {
      EXPECT_NE(p.region, CurvePiece::Region::inside);
    }
  }
}

TEST(CurvePieces, LinearAndHoldExtrapolationAreStraight) {
  for (Extrapolation mode : {Extrapolation::hold, Extrapolation::linear}) {
    ChannelSpec spec = points_spec(CurveType::catmull_rom, points_for(CurveType::catmull_rom));
    spec.pre = spec.post = mode;
    const Channel c = build(spec);
    PieceOptions o;
    o.t0 = -3;
    o.t1 = 5;
    const std::vector<CurvePiece> pieces = curve_pieces(c, o);
    expect_follows(c, pieces, o.t0, o.t1, 0);
    EXPECT_EQ(pieces.front().region, CurvePiece::Region::before);
    EXPECT_EQ(pieces.back().region, CurvePiece::Region::after);
    // One straight piece on each side: its handles on the chord.
    for (const CurvePiece* p : {&pieces.front(), &pieces.back()}) {
      const glm::dvec2 a = p->cubic[0], b = p->cubic[3];
      for (int k : {1, 2}) {
        const glm::dvec2 on = a + (b - a) * (k / 3.0);
        EXPECT_NEAR(p->cubic[k].x, on.x, 1e-12 * 8);
        EXPECT_NEAR(p->cubic[k].y, on.y, 1e-12 * 8);
      }
    }
  }
}

TEST(CurvePieces, StepsAndDualValuedKeysAreJumps) {
  const Channel step = build(points_spec(CurveType::step, {{0, 1}, {1, 3}, {2, 2}}));
  PieceOptions o;
  o.t0 = -0.5;
  o.t1 = 2.5;
  const std::vector<CurvePiece> pieces = curve_pieces(step, o);
  expect_follows(step, pieces, o.t0, o.t1, 0);
  std::vector<std::array<double, 3>> jumps;  // t, from, to
  for (const CurvePiece& p : pieces) {
    if (p.jump) jumps.push_back({p.points[0].x, p.points[0].y, p.points[1].y});
  }
  const std::vector<std::array<double, 3>> expected = {{1, 1, 3}, {2, 3, 2}};
  EXPECT_EQ(jumps, expected);

  ChannelSpec keyed;
  keyed.name = "k";
  Key a = key(0, 0, Interp::linear), b = key(1, 2, Interp::linear), c = key(2, 0, Interp::linear);
  b.v_in = 5;  // approached from the left at 5, leaves at 2
  keyed.keys = {a, b, c};
  const Channel dual = build(keyed);
  const std::vector<CurvePiece> dual_pieces = curve_pieces(dual, o);
  expect_follows(dual, dual_pieces, o.t0, o.t1, 0);
  jumps.clear();
  for (const CurvePiece& p : dual_pieces) {
    if (p.jump) jumps.push_back({p.points[0].x, p.points[0].y, p.points[1].y});
  }
  EXPECT_EQ(jumps, (std::vector<std::array<double, 3>>{{1, 5, 2}}));
}

TEST(CurvePieces, EasingIsFlattenedWithinTheTolerance) {
  for (Interp interp :
       {Interp::sine, Interp::expo, Interp::back, Interp::bounce, Interp::elastic}) {
    SCOPED_TRACE(std::string(to_string(interp)));
    ChannelSpec spec;
    spec.name = "e";
    Key a = key(0, 0, interp), b = key(1, 10, interp), c = key(2.5, -4, interp);
    b.ease = Ease::in_out;
    spec.keys = {a, b, c};
    spec.pre = spec.post = Extrapolation::oscillate;
    const Channel ch = build(spec);
    for (double tolerance : {0.25, 1.0}) {
      PieceOptions o;
      o.t0 = -1.2;
      o.t1 = 4.1;
      o.t_per_px = (o.t1 - o.t0) / 800;
      o.v_per_px = 20.0 / 150;
      o.tolerance_px = tolerance;
      const std::vector<CurvePiece> pieces = curve_pieces(ch, o);
      expect_follows(ch, pieces, o.t0, o.t1, tolerance * o.v_per_px);
      std::size_t polylines = 0, points = 0;
      for (const CurvePiece& p : pieces) {
        if (p.kind == CurvePiece::Kind::polyline && !p.jump) {
          ++polylines;
          points += p.points.size();
        }
      }
      EXPECT_GE(polylines, 3u);   // inside and the mirrored copies on both sides
      EXPECT_LE(points, 20000u);  // adaptive, not thousands of points per pixel
    }
  }
}

// A quaternion track's slerp components are no cubic in (t, θ): drawn point by point, within
// the tolerance of the channel's own values (not as the chord of their control points).
TEST(CurvePieces, SlerpComponentsAreFlattenedWithinTheTolerance) {
  const double s45 = std::sin(3.14159265358979323846 / 4),
               c45 = std::cos(3.14159265358979323846 / 4);
  const std::array<std::array<double, 4>, 3> q = {
      {{0, 0, 0, 1}, {0, s45, 0, c45}, {s45, 0, 0, -c45}}};
  std::vector<ChannelSpec> specs(4);
  for (std::size_t c = 0; c < 4; ++c) {
    specs[c].name = component_name("r", c);
    for (std::size_t k = 0; k < 3; ++k)
      specs[c].keys.push_back(key(1.0 * k, q[k][c], Interp::linear));
  }
  const std::vector<Track> tracks{{"r", ValueType::quat, 0}};
  ASSERT_TRUE(prepare_tracks(specs, tracks).empty());
  ASSERT_EQ(specs[1].keys[0].interp, Interp::slerp);
  for (std::size_t c = 0; c < 4; ++c) {
    SCOPED_TRACE(specs[c].name);
    const Channel ch = build(specs[c]);
    PieceOptions o;
    o.t0 = -0.5;
    o.t1 = 2.5;
    o.t_per_px = (o.t1 - o.t0) / 600;
    o.v_per_px = 2.0 / 200;
    o.tolerance_px = 0.25;
    const std::vector<CurvePiece> pieces = curve_pieces(ch, o);
    expect_follows(ch, pieces, o.t0, o.t1, o.tolerance_px * o.v_per_px);
    std::size_t polylines = 0;
    for (const CurvePiece& p : pieces) polylines += p.kind == CurvePiece::Kind::polyline && !p.jump;
    EXPECT_EQ(polylines, 2u);  // the two slerp segments
  }
}

TEST(CurvePieces, AFarZoomOutOfACycleIsSampledAndBounded) {
  ChannelSpec spec = points_spec(CurveType::hermite, points_for(CurveType::hermite));
  spec.pre = spec.post = Extrapolation::cycle_offset;
  const Channel c = build(spec);
  PieceOptions o;
  o.t0 = -1e5;
  o.t1 = 1e5;
  o.t_per_px = 2e5 / 800;
  const std::vector<CurvePiece> pieces = curve_pieces(c, o);
  ASSERT_FALSE(pieces.empty());
  std::size_t total = 0;
  for (const CurvePiece& p : pieces) {
    total += p.kind == CurvePiece::Kind::cubic ? 4 : p.points.size();
    for (glm::dvec2 q : p.points) {
      ASSERT_TRUE(std::isfinite(q.x) && std::isfinite(q.y));
      if (!p.jump) {
        EXPECT_EQ(q.y, c.value(q.x));
      }
    }
  }
  EXPECT_LE(total, 20000u);
}

TEST(CurvePieces, BadRangesGiveNothingAndHugeOnesStayFinite) {
  const Channel c = build(points_spec(CurveType::linear, {{0, 0}, {1, 1}}));
  const double nan = std::nan(""), inf = std::numeric_limits<double>::infinity();
  for (auto [t0, t1] :
       {std::pair{1.0, 1.0}, std::pair{2.0, 1.0}, std::pair{nan, 1.0}, std::pair{0.0, inf}}) {
    PieceOptions o;
    o.t0 = t0;
    o.t1 = t1;
    EXPECT_TRUE(curve_pieces(c, o).empty());
  }
  ChannelSpec spec = points_spec(CurveType::linear, {{0, 0}, {1, 1}});
  spec.pre = spec.post = Extrapolation::linear;
  const Channel ramp = build(spec);
  ChannelSpec cyc = spec;
  cyc.pre = cyc.post = Extrapolation::cycle_offset;
  const Channel cycle = build(cyc);
  for (const Channel* ch : {&ramp, &cycle}) {
    PieceOptions o;
    o.t0 = -1e300;
    o.t1 = 1e300;
    o.t_per_px = 1e298;
    for (const CurvePiece& p : curve_pieces(*ch, o)) {
      for (glm::dvec2 q : p.cubic) EXPECT_TRUE(std::isfinite(q.x) && std::isfinite(q.y));
      for (glm::dvec2 q : p.points) EXPECT_TRUE(std::isfinite(q.x) && std::isfinite(q.y));
    }
  }
}

TEST(CurvePieces, AOneKeyChannelIsItsValueOnBothSides) {
  const Channel c = build(points_spec(CurveType::linear, {{1, 4}}));
  PieceOptions o;
  o.t0 = 0;
  o.t1 = 3;
  const std::vector<CurvePiece> pieces = curve_pieces(c, o);
  expect_follows(c, pieces, o.t0, o.t1, 0);
  ASSERT_EQ(pieces.size(), 2u);
  EXPECT_EQ(pieces[0].region, CurvePiece::Region::before);
  EXPECT_EQ(pieces[1].region, CurvePiece::Region::after);
}

}  // namespace
}  // namespace animcurve
