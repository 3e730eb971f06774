#include <animcurve/engine/continuity.hpp>
#include <animcurve/engine/lecture.hpp>

#include <algorithm>
#include <cmath>

#include <glm/geometric.hpp>

namespace animcurve {

std::string_view to_string(Continuity c) {
  switch (c) {
    case Continuity::discontinuous: return "discontinuous";
    case Continuity::C0: return "C0";
    case Continuity::G1: return "G1";
    case Continuity::C1: return "C1";
    case Continuity::C2: return "C2";
  }
  return "unknown";
}

bool nearly_equal(double x, double y, double tol) {
  // |∞ − ∞| is NaN and |∞ − x| ≤ tol · ∞ holds: infinities are compared for themselves.
  if (std::isinf(x) || std::isinf(y)) return x == y;
  return std::abs(x - y) <= tol * std::max({1.0, std::abs(x), std::abs(y)});
}

namespace {

double max_abs(glm::dvec2 a) { return std::max(std::abs(a.x), std::abs(a.y)); }

// The vector form of nearly_equal: one scale for both components, so a tiny θ next to a large
// t is judged against the size of the whole vector.
bool nearly_equal(glm::dvec2 a, glm::dvec2 b, double tol) {
  if (std::isinf(max_abs(a)) || std::isinf(max_abs(b))) return a == b;
  return max_abs(a - b) <= tol * std::max({1.0, max_abs(a), max_abs(b)});
}

bool same_direction(glm::dvec2 a, glm::dvec2 b, double tol) {
  const glm::dvec2 zero(0.0);
  if (nearly_equal(a, zero, tol) || nearly_equal(b, zero, tol)) {
    return false;  // a vanishing velocity has no direction
  }
  const double cross = a.x * b.y - a.y * b.x;
  return std::abs(cross) <= tol * glm::length(a) * glm::length(b) && glm::dot(a, b) > 0.0;
}

}  // namespace

JointReport classify_joint(glm::dvec2 p_left, glm::dvec2 d1_left, glm::dvec2 d2_left,
                           glm::dvec2 p_right, glm::dvec2 d1_right, glm::dvec2 d2_right,
                           double tol) {
  JointReport report;
  report.position_jump = glm::distance(p_left, p_right);
  report.d1_jump = glm::distance(d1_left, d1_right);
  report.d2_jump = glm::distance(d2_left, d2_right);
  if (!nearly_equal(p_left, p_right, tol)) {
    report.continuity = Continuity::discontinuous;
  } else if (nearly_equal(d1_left, d1_right, tol)) {
    report.continuity = nearly_equal(d2_left, d2_right, tol) ? Continuity::C2 : Continuity::C1;
  } else if (same_direction(d1_left, d1_right, tol)) {
    report.continuity = Continuity::G1;
  } else {
    report.continuity = Continuity::C0;
  }
  return report;
}

JointReport classify_joint(const CubicBezier& a, const CubicBezier& b, double tol) {
  return classify_joint(a.v[3], a.d1(1.0), a.d2(1.0), b.v[0], b.d1(0.0), b.d2(0.0), tol);
}

}  // namespace animcurve
