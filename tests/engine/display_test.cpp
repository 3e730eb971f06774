// Adaptive display (DisplayBezier) against dense sampling, and its termination on degenerate
// input; fixed-density sampling.
#include <animcurve/engine/lecture.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <vector>

#include <glm/geometric.hpp>

namespace animcurve {
namespace {

const CubicBezier kNearlyFlat{
    {glm::dvec2(0.0, 0.0), glm::dvec2(1.0, 0.001), glm::dvec2(2.0, -0.001), glm::dvec2(3.0, 0.0)}};
const CubicBezier kCurly{
    {glm::dvec2(0.0, 0.0), glm::dvec2(5.0, 4.0), glm::dvec2(-2.0, 4.0), glm::dvec2(3.0, 0.0)}};
// V0 = V3: the chord is empty although the curve is not.
const CubicBezier kClosedLoop{
    {glm::dvec2(1.0, 1.0), glm::dvec2(3.0, 4.0), glm::dvec2(-1.0, 4.0), glm::dvec2(1.0, 1.0)}};

double distance_to_segment(glm::dvec2 p, glm::dvec2 a, glm::dvec2 b) {
  const glm::dvec2 ab = b - a;
  const double length2 = glm::dot(ab, ab);
  const double s = length2 > 0.0 ? std::clamp(glm::dot(p - a, ab) / length2, 0.0, 1.0) : 0.0;
  return glm::distance(p, a + s * ab);
}

double distance_to_polyline(glm::dvec2 p, const std::vector<glm::dvec2>& line) {
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < line.size(); ++i) {
    best = std::min(best, distance_to_segment(p, line[i], line[i + 1]));
  }
  return best;
}

// A piece accepted as flat with chord L has its control polygon, hence the curve, inside the
// ellipse with foci V0, V3 and string length (1 + ε) L, whose points are at most
// (L / 2) √((1 + ε)² − 1) from the chord.
double flatness_bound(const std::vector<glm::dvec2>& line, double epsilon) {
  double longest = 0.0;
  for (std::size_t i = 0; i + 1 < line.size(); ++i) {
    longest = std::max(longest, glm::distance(line[i], line[i + 1]));
  }
  return 0.5 * longest * std::sqrt((1.0 + epsilon) * (1.0 + epsilon) - 1.0);
}

void expect_close_to_dense_sampling(const CubicBezier& b, const DisplayOptions& options) {
  std::vector<glm::dvec2> line;
  display_bezier(b, line, options);
  ASSERT_GE(line.size(), 2u);
  EXPECT_EQ(line.front(), b.v[0]);
  EXPECT_EQ(line.back(), b.v[3]);
  const double bound = flatness_bound(line, options.epsilon);
  for (int k = 0; k <= 4000; ++k) {
    const glm::dvec2 p = b.bernstein(k / 4000.0);
    ASSERT_LE(distance_to_polyline(p, line), bound + 1e-12) << "u " << k / 4000.0;
  }
}

TEST(Display, PolylineStaysWithinTheFlatnessToleranceOfTheCurve) {
  for (double epsilon : {1e-2, 1e-3, 1e-5}) {
    DisplayOptions options;
    options.epsilon = epsilon;
    expect_close_to_dense_sampling(kCurly, options);
    expect_close_to_dense_sampling(kNearlyFlat, options);
    expect_close_to_dense_sampling(kClosedLoop, options);
  }
}

TEST(Display, NearlyFlatSegmentsNeedFarFewerPointsThanCurlyOnes) {
  std::vector<glm::dvec2> flat, curly;
  display_bezier(kNearlyFlat, flat);
  display_bezier(kCurly, curly);
  EXPECT_LE(flat.size(), 3u);
  EXPECT_GT(curly.size(), 10 * flat.size());
}

TEST(Display, FlatEnoughIsTheLecturesRatioTest) {
  DisplayOptions options;
  options.epsilon = 0.1;
  // Polygon 1 + 1 + 1 over chord 3: exactly flat.
  EXPECT_TRUE(flat_enough(
      CubicBezier{{glm::dvec2(0, 0), glm::dvec2(1, 0), glm::dvec2(2, 0), glm::dvec2(3, 0)}},
      options));
  // Polygon 2·√2 + 2 over chord 4 is 1.207…: not within 1.1.
  EXPECT_FALSE(flat_enough(
      CubicBezier{{glm::dvec2(0, 0), glm::dvec2(1, 1), glm::dvec2(3, 1), glm::dvec2(4, 0)}},
      options));
  options.epsilon = 0.25;
  EXPECT_TRUE(flat_enough(
      CubicBezier{{glm::dvec2(0, 0), glm::dvec2(1, 1), glm::dvec2(3, 1), glm::dvec2(4, 0)}},
      options));
  EXPECT_FALSE(flat_enough(kClosedLoop, options));
}

TEST(Display, DegenerateSegmentsTerminate) {
  // All four points equal: one chord of length zero.
  const glm::dvec2 p(2.0, -1.0);
  std::vector<glm::dvec2> point;
  display_bezier(CubicBezier{{p, p, p, p}}, point);
  ASSERT_FALSE(point.empty());
  EXPECT_LE(point.size(), 2u);
  for (const glm::dvec2& q : point) {
    EXPECT_EQ(q, p);
  }
  // V0 = V3 with handles apart, at the default tolerance and at a depth limit.
  DisplayOptions options;
  std::vector<glm::dvec2> loop;
  display_bezier(kClosedLoop, loop, options);
  EXPECT_GT(loop.size(), 10u);
  EXPECT_LE(loop.size(), (std::size_t{1} << options.max_depth) + 1);
  options.max_depth = 3;
  loop.clear();
  display_bezier(kClosedLoop, loop, options);
  EXPECT_EQ(loop.size(), 9u);  // 2³ chords, all at full depth: the loop is never flat that early
}

TEST(Display, TinySegmentsTerminate) {
  const double s = 1e-14;
  std::vector<glm::dvec2> tiny;
  display_bezier(CubicBezier{{glm::dvec2(0.0), glm::dvec2(5.0 * s, 4.0 * s),
                              glm::dvec2(-2.0 * s, 4.0 * s), glm::dvec2(3.0 * s, 0.0)}},
                 tiny);
  EXPECT_LE(tiny.size(), 2u);  // below the degenerate length: drawn as its chord
  // Small but above the degenerate length: subdivided like its large twin, scale-free.
  const double small = std::ldexp(1.0, -30);  // a power of two keeps every operation exact
  CubicBezier scaled = kCurly;
  for (auto& v : scaled.v) {
    v *= small;
  }
  std::vector<glm::dvec2> line, reference;
  display_bezier(scaled, line);
  display_bezier(kCurly, reference);
  EXPECT_EQ(line.size(), reference.size());
}

TEST(Display, NonFiniteInputTerminatesAtTheDepthLimit) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  DisplayOptions options;
  options.max_depth = 4;
  std::vector<glm::dvec2> line;
  display_bezier(CubicBezier{{glm::dvec2(0.0), glm::dvec2(nan), glm::dvec2(1.0), glm::dvec2(2.0)}},
                 line, options);
  EXPECT_LE(line.size(), 17u);
}

TEST(Display, ConsecutiveSegmentsShareTheirJointPoint) {
  const auto [left, right] = kCurly.split(0.5);
  std::vector<glm::dvec2> joined, whole_left;
  display_bezier(left, joined);
  display_bezier(left, whole_left);
  display_bezier(right, joined);
  // The second call appended without repeating V0 of `right`.
  EXPECT_EQ(joined[whole_left.size() - 1], right.v[0]);
  EXPECT_NE(joined[whole_left.size()], right.v[0]);
  for (std::size_t i = 0; i + 1 < joined.size(); ++i) {
    EXPECT_NE(joined[i], joined[i + 1]) << "repeated point at " << i;
  }
}

TEST(Display, UniformSamplingHitsEvenlySpacedParameters) {
  const std::vector<glm::dvec2> points = sample_uniform(kCurly, 8);
  ASSERT_EQ(points.size(), 9u);
  EXPECT_EQ(points.front(), kCurly.v[0]);
  EXPECT_EQ(points.back(), kCurly.v[3]);
  for (int k = 0; k <= 8; ++k) {
    EXPECT_LE(glm::distance(points[static_cast<std::size_t>(k)], kCurly.bernstein(k / 8.0)), 1e-14);
  }
  EXPECT_EQ(sample_uniform(kCurly, 1).size(), 2u);
  EXPECT_EQ(sample_uniform(kCurly, 0).size(), 2u);  // count below 1 is taken as 1
}

}  // namespace
}  // namespace animcurve
