#include <animcurve/engine/lecture.hpp>

#include <algorithm>

#include <glm/geometric.hpp>

namespace animcurve {

bool flat_enough(const CubicBezier& b, const DisplayOptions& options) {
  const auto& v = b.v;
  const double polygon =
      glm::distance(v[0], v[1]) + glm::distance(v[1], v[2]) + glm::distance(v[2], v[3]);
  const double chord = glm::distance(v[0], v[3]);
  if (chord < options.degenerate_length) {
    // The ratio is meaningless for V0 = V3 (a loop or a point): only a polygon that has shrunk
    // to nothing may be drawn as its (empty) chord.
    return polygon < options.degenerate_length;
  }
  return polygon < (1.0 + options.epsilon) * chord;
}

namespace {

void subdivide(const CubicBezier& b, std::vector<glm::dvec2>& out, const DisplayOptions& options,
               int depth) {
  if (depth >= options.max_depth || flat_enough(b, options)) {
    out.push_back(b.v[3]);
    return;
  }
  const auto [left, right] = b.split(0.5);
  subdivide(left, out, options, depth + 1);
  subdivide(right, out, options, depth + 1);
}

}  // namespace

void display_bezier(const CubicBezier& b, std::vector<glm::dvec2>& out,
                    const DisplayOptions& options) {
  // Starting the polyline only when it does not already end at V0 lets consecutive segments
  // of a spline share their joint point.
  if (out.empty() || out.back() != b.v[0]) {
    out.push_back(b.v[0]);
  }
  subdivide(b, out, options, 0);
}

std::vector<glm::dvec2> sample_uniform(const CubicBezier& b, int count) {
  count = std::max(count, 1);
  std::vector<glm::dvec2> points;
  points.reserve(static_cast<std::size_t>(count) + 1);
  for (int k = 0; k <= count; ++k) {
    points.push_back(b.de_casteljau(static_cast<double>(k) / count));
  }
  return points;
}

}  // namespace animcurve
