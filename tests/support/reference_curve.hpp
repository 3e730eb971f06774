// An independent reference evaluator of θ(t) for a ChannelSpec, written from the documented
// contract (docs/channels.md) and the lecture, never from channels/src: it builds its own cubic
// Bézier segments per curve type (the lecture's basis matrices and a dense Gaussian elimination
// instead of the tridiagonal solver), applies the monotonic-time repair from the documented
// formulas, inverts t(u) by plain bisection on de Casteljau and wraps / extrapolates straight from
// the definitions. It is slow on purpose and knows nothing about the implementation's layout.
//
// Not covered (tests check these by properties instead): the "monotone" hermite slope rule
// (its exact Fritsch–Carlson variant is not part of the contract) and validation errors (the
// reference assumes a valid spec).
//
// Also here: the random-spec generators and the comparison helper the channel tests share.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <glm/vec2.hpp>

#include <animcurve/channels/channel.hpp>
#include <animcurve/channels/channel_spec.hpp>

namespace animcurve::reference {

using Point = glm::dvec2;
using Control = std::array<Point, 4>;

// ---------------------------------------------------------------------------------------------
// One cubic Bézier segment in the (t, θ) plane, by de Casteljau.

inline Point lerp(Point a, Point b, double u) { return a + (b - a) * u; }

inline Point de_casteljau(const Control& v, double u) {
  const Point a = lerp(v[0], v[1], u), b = lerp(v[1], v[2], u), c = lerp(v[2], v[3], u);
  const Point d = lerp(a, b, u), e = lerp(b, c, u);
  return lerp(d, e, u);
}
// The hodograph (a quadratic Bézier over 3ΔV), again by repeated interpolation.
inline Point derivative1(const Control& v, double u) {
  const Point a = 3.0 * (v[1] - v[0]), b = 3.0 * (v[2] - v[1]), c = 3.0 * (v[3] - v[2]);
  return lerp(lerp(a, b, u), lerp(b, c, u), u);
}
inline Point derivative2(const Control& v, double u) {
  return lerp(6.0 * (v[2] - 2.0 * v[1] + v[0]), 6.0 * (v[3] - 2.0 * v[2] + v[1]), u);
}
inline Point derivative3(const Control& v) { return 6.0 * (v[3] - 3.0 * v[2] + 3.0 * v[1] - v[0]); }

// u with t(u) = t, by bisection on the (monotonic) t(u) until the interval stops shrinking.
inline double solve_u(const Control& v, double t) {
  if (t <= v[0].x) return 0.0;
  if (t >= v[3].x) return 1.0;
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    if (mid <= lo || mid >= hi) break;
    if (de_casteljau(v, mid).x < t) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  return 0.5 * (lo + hi);
}

// ---------------------------------------------------------------------------------------------
// The lecture's matrices, written row by row as printed (T = [u³ u² u 1], Q = T · M · G).

using Rows = std::array<std::array<double, 4>, 4>;

inline const Rows& hermite_matrix() {  // M_h, G_h = [P1, P4, R1, R4]
  static const Rows m{{{2, -2, 1, 1}, {-3, 3, -2, -1}, {0, 0, 1, 0}, {1, 0, 0, 0}}};
  return m;
}
inline const Rows& bspline_matrix() {  // 1/6 [...], G = four de Boor points
  static const Rows m{{{-1 / 6.0, 3 / 6.0, -3 / 6.0, 1 / 6.0},
                       {3 / 6.0, -6 / 6.0, 3 / 6.0, 0},
                       {-3 / 6.0, 0, 3 / 6.0, 0},
                       {1 / 6.0, 4 / 6.0, 1 / 6.0, 0}}};
  return m;
}

// The power coefficients C = M · G (rows a, b, c, d).
inline Control times(const Rows& m, const Control& g) {
  Control c{};
  for (int r = 0; r < 4; ++r)
    for (int k = 0; k < 4; ++k) c[r] += m[r][k] * g[k];
  return c;
}
// Bézier control points of a u³ + b u² + c u + d: the inverse of M_b applied to C.
inline Control power_to_bezier(const Control& p) {
  const Point a = p[0], b = p[1], c = p[2], d = p[3];
  return {d, d + c / 3.0, d + (2.0 * c + b) / 3.0, a + b + c + d};
}
// A Hermite segment (P1, P4, R1, R4) through the lecture's M_h; the ends are pinned to the
// interpolated points so joints meet exactly.
inline Control hermite_to_bezier(Point p1, Point p4, Point r1, Point r4) {
  Control v = power_to_bezier(times(hermite_matrix(), {p1, p4, r1, r4}));
  v[0] = p1;
  v[3] = p4;
  return v;
}
inline Control bspline_window(Point d0, Point d1, Point d2, Point d3) {
  return power_to_bezier(times(bspline_matrix(), {d0, d1, d2, d3}));
}
inline Control straight(Point a, Point b) {
  return {a, lerp(a, b, 1 / 3.0), lerp(a, b, 2 / 3.0), b};
}

// Dense Gaussian elimination with partial pivoting (deliberately not the tridiagonal solver).
inline std::vector<Point> solve_dense(std::vector<std::vector<double>> a, std::vector<Point> b) {
  const std::size_t n = b.size();
  for (std::size_t col = 0; col < n; ++col) {
    std::size_t pivot = col;
    for (std::size_t r = col + 1; r < n; ++r)
      if (std::abs(a[r][col]) > std::abs(a[pivot][col])) pivot = r;
    std::swap(a[col], a[pivot]);
    std::swap(b[col], b[pivot]);
    for (std::size_t r = col + 1; r < n; ++r) {
      const double f = a[r][col] / a[col][col];
      for (std::size_t k = col; k < n; ++k) a[r][k] -= f * a[col][k];
      b[r] -= f * b[col];
    }
  }
  std::vector<Point> x(n);
  for (std::size_t i = n; i-- > 0;) {
    Point s = b[i];
    for (std::size_t k = i + 1; k < n; ++k) s -= a[i][k] * x[k];
    x[i] = s / a[i][i];
  }
  return x;
}

// ---------------------------------------------------------------------------------------------
// The monotonic-time region and the repair modes, from the documented formulas (docs/channels.md).

// Zero on the boundary ellipse where t'(u) has a double root, negative inside it.
inline double ellipse(double l1, double l2) {
  return l1 * l1 + l2 * l2 + l1 * l2 - 2 * l1 - 2 * l2 + 1;
}
inline bool in_region(double l1, double l2, double slack = 0.0) {
  return (l1 <= 1 + slack && l2 <= 1 + slack) || ellipse(l1, l2) <= slack;
}
// The boundary point on the ray L1 = r·L2 (keep-ratio).
inline double boundary_l2(double r) { return (std::sqrt(r) + r + 1) / (r * r + r + 1); }

struct RefRepair {
  std::size_t segment = 0;
  bool backward = false;  // a backward-handle collapse (else a regressive repair)
  double old_l1 = 0, old_l2 = 0, new_l1 = 0, new_l2 = 0;
};

inline double width1(const Control& v) { return (v[1].x - v[0].x) / (v[3].x - v[0].x); }
inline double width2(const Control& v) { return (v[3].x - v[2].x) / (v[3].x - v[0].x); }

// Repairs one segment in place; false when `mode` is error and the segment needed a repair.
inline bool repair_segment(Control& v, RegressionMode mode, std::size_t index,
                           std::vector<RefRepair>& out) {
  const double delta = v[3].x - v[0].x;
  Point h1 = v[1] - v[0], h2 = v[2] - v[3];
  double l1 = h1.x / delta, l2 = -h2.x / delta;
  if (l1 < 0 || l2 < 0) {
    if (mode == RegressionMode::error) return false;
    RefRepair r{index, true, l1, l2, l1, l2};
    if (l1 < 0) h1 = {0, 0}, l1 = 0, r.new_l1 = 0;
    if (l2 < 0) h2 = {0, 0}, l2 = 0, r.new_l2 = 0;
    out.push_back(r);
  }
  if (mode == RegressionMode::contain && (l1 > 1 || l2 > 1)) {
    // Contain scales back every handle wider than its interval, in the region or not.
    const double n1 = std::min(l1, 1.0), n2 = std::min(l2, 1.0);
    out.push_back({index, false, l1, l2, n1, n2});
    if (l1 > 0) h1 *= n1 / l1;
    if (l2 > 0) h2 *= n2 / l2;
  } else if (!in_region(l1, l2)) {
    if (mode == RegressionMode::error) return false;
    double n1 = l1, n2 = l2;
    const bool zero1 = h1.x == 0 && h1.y == 0, zero2 = h2.x == 0 && h2.y == 0;
    if (zero1 || zero2) {
      n1 = std::min(l1, 1.0);
      n2 = std::min(l2, 1.0);
    } else if (mode == RegressionMode::keep_ratio) {
      const double shrink = 1 - 1e-5;
      if (l2 == 0) {  // the ray along the L1 axis meets the boundary at (1, 0)
        n1 = shrink;
      } else {
        const double r = l1 / l2, b2 = boundary_l2(r);
        n1 = r * b2 * shrink;
        n2 = b2 * shrink;
      }
    } else if (mode == RegressionMode::contain) {
      n1 = std::min(l1, 1.0);
      n2 = std::min(l2, 1.0);
    } else {  // keep_start
      if (l1 >= 4.0 / 3.0) {
        n1 = 4.0 / 3.0;
        n2 = 1.0 / 3.0;
      } else {
        const double root = std::sqrt(l1 * (4 - 3 * l1));
        const double upper = (2 - l1 + root) / 2, lower = (2 - l1 - root) / 2;
        n2 = std::abs(l2 - upper) <= std::abs(l2 - lower) ? upper * (1 - 1e-5) : lower * (1 + 1e-5);
      }
    }
    out.push_back({index, false, l1, l2, n1, n2});
    if (l1 > 0) h1 *= n1 / l1;
    if (l2 > 0) h2 *= n2 / l2;
  }
  v[1] = v[0] + h1;
  v[2] = v[3] + h2;
  return true;
}

// ---------------------------------------------------------------------------------------------
// The reference curve.

struct RefEval {
  double value = 0, slope = 0, curvature = 0;
  bool curvature_known = true;  // false at a degenerate (zero-velocity) or vertical point
};

struct RefSegment {
  Control v{};
  bool constant = false;  // step: θ = v[0].y on [v[0].x, v[3].x)
};

class ReferenceCurve {
 public:
  std::vector<RefSegment> segments;
  std::vector<RefRepair> repairs;
  bool refused = false;  // regression mode "error" met a segment needing repair
  std::size_t refused_segment = 0;
  bool constant = false;
  double constant_value = 0;
  bool wrap = false;
  double period = 1;
  CurveType curve = CurveType::linear;
  Extrapolation pre = Extrapolation::hold, post = Extrapolation::hold;
  double start = 0, end = 0;
  double end_value = 0;  // θ at end() of an open channel (the last key's, for step too)
  std::vector<Point> keys;

  RefEval eval(double t) const { return eval_any(t, false); }
  double value(double t) const { return eval(t).value; }
  // Left limits (inside the keyed range or on a wrapped channel only).
  RefEval eval_left(double t) const { return eval_any(t, true); }

  bool linear_extrapolated(double t) const {
    return !constant && !wrap &&
           ((t < start && pre == Extrapolation::linear) ||
            (t > end && post == Extrapolation::linear));
  }

  // The largest |θ| spread over all control points: the scale of tolerances.
  double value_scale() const {
    if (constant) return std::max(1e-300, std::abs(constant_value));
    double lo = segments.front().v[0].y, hi = lo, mag = 0;
    for (const auto& s : segments)
      for (const auto& p : s.v)
        lo = std::min(lo, p.y), hi = std::max(hi, p.y), mag = std::max(mag, std::abs(p.y));
    return std::max({hi - lo, 1e-12 * mag, 1e-300});
  }

 private:
  RefEval eval_any(double t, bool left) const {
    if (constant) return {constant_value, 0, 0, true};
    const double d = end - start;
    if (wrap) {
      double local = start + (t - start - period * std::floor((t - start) / period));
      if (local >= end) local = start;
      if (local < start) local = start;
      if (left && local == start) local = end;
      return inside(local, left);
    }
    if (t >= start && t <= end) return inside(t, left);
    const bool before = t < start;
    const Extrapolation mode = before ? pre : post;
    const double k = std::floor((t - start) / d);
    const double f = (t - start) - k * d;
    switch (mode) {
      case Extrapolation::hold:
        return {before ? inside(start, false).value : end_value, 0, 0, true};
      case Extrapolation::linear: {
        const RefEval e = before ? inside(start, false) : inside(end, true);
        const double base = before ? e.value : end_value;
        if (!std::isfinite(e.slope)) return {base, 0, 0, true};
        return {base + e.slope * (t - (before ? start : end)), e.slope, 0, true};
      }
      case Extrapolation::cycle: return inside(start + f, false);
      case Extrapolation::cycle_offset: {
        RefEval e = inside(start + f, false);
        e.value += k * (end_value - inside(start, false).value);
        return e;
      }
      case Extrapolation::oscillate: {
        const bool odd = std::fmod(std::abs(k), 2.0) == 1.0;
        if (!odd) return inside(start + f, false);
        RefEval e = inside(end - f, false);
        e.slope = -e.slope;
        return e;
      }
    }
    return {};
  }

  RefEval inside(double t, bool left) const {
    if (curve == CurveType::step && !wrap && !left && t >= end) return {end_value, 0, 0, true};
    std::size_t i = 0;
    if (left) {
      while (i + 1 < segments.size() && segments[i].v[3].x < t) ++i;
    } else {
      while (i + 1 < segments.size() && segments[i + 1].v[0].x <= t) ++i;
    }
    const RefSegment& s = segments[i];
    if (s.constant) return {s.v[0].y, 0, 0, true};
    const double u = solve_u(s.v, t);
    RefEval e;
    e.value = de_casteljau(s.v, u).y;
    const Point d1 = derivative1(s.v, u), d2 = derivative2(s.v, u);
    // Below these the velocity is rounding noise of a degenerate (repeated) control point.
    const double tx = 1e-10 * (s.v[3].x - s.v[0].x);
    double ty = 1e-300;
    for (const Point& q : s.v) ty = std::max(ty, 1e-10 * std::abs(q.y - s.v[0].y));
    const bool degenerate = std::abs(d1.x) <= tx && std::abs(d1.y) <= ty;
    if (!degenerate && d1.x > 0) {
      e.slope = d1.y / d1.x;
      e.curvature = (d2.y * d1.x - d1.y * d2.x) / (d1.x * d1.x * d1.x);
    } else if (!degenerate) {
      e.slope = d1.y > 0 ? std::numeric_limits<double>::infinity()
                         : -std::numeric_limits<double>::infinity();
      e.curvature_known = false;
    } else {  // zero velocity: the direction of the first non-zero derivative (L'Hôpital)
      const Point d3 = derivative3(s.v);
      const Point dir = std::abs(d2.x) > 6 * tx ? d2 : d3;
      e.slope = dir.y / dir.x;
      e.curvature_known = false;
    }
    return e;
  }
};

// Builds the reference for a valid spec.
inline ReferenceCurve build_reference(const ChannelSpec& spec) {
  ReferenceCurve ref;
  ref.curve = spec.curve;
  ref.wrap = spec.wrap;
  ref.period = spec.period;
  ref.pre = spec.pre;
  ref.post = spec.post;
  std::vector<Point> p = spec.points;
  const double L = spec.period;
  const Point shift{L, 0};
  if (spec.wrap && p.size() >= 2 && p.back().x == p.front().x + L && p.back().y == p.front().y)
    p.pop_back();  // the closing key
  if (p.size() == 1) {
    ref.constant = true;
    ref.constant_value = p[0].y;
    ref.start = ref.end = p[0].x;
    ref.keys = p;
    return ref;
  }
  const std::size_t n = p.size() - 1;
  const bool wrap = spec.wrap;
  auto add = [&](const Control& v, bool constant = false) {
    ref.segments.push_back({v, constant});
  };
  // C_i with phantoms: shifted by ±L when wrapping, reflected at open ends.
  auto c_at = [&](long i) -> Point {
    const long m = static_cast<long>(n) + 1;
    if (wrap) {
      long k = 0;
      while (i < 0) i += m, --k;
      while (i >= m) i -= m, ++k;
      return p[static_cast<std::size_t>(i)] + static_cast<double>(k) * shift;
    }
    if (i < 0) return 2.0 * p[0] - p[1];
    if (i > static_cast<long>(n)) return 2.0 * p[n] - p[n - 1];
    return p[static_cast<std::size_t>(i)];
  };
  const std::size_t last_key_segment = wrap ? n + 1 : n;  // segments between keys
  switch (spec.curve) {
    case CurveType::linear:
      for (std::size_t i = 0; i < last_key_segment; ++i)
        add(straight(c_at(long(i)), c_at(long(i) + 1)));
      break;
    case CurveType::step:
      for (std::size_t i = 0; i < last_key_segment; ++i) {
        const Point a = c_at(long(i)), b = c_at(long(i) + 1);
        add(straight(a, {b.x, a.y}), true);
      }
      break;
    case CurveType::bezier: {
      std::size_t i = 0;
      for (; i + 3 <= n; i += 3) add({p[i], p[i + 1], p[i + 2], p[i + 3]});
      if (wrap && p.size() % 3 == 0) {
        add({p[i], p[i + 1], p[i + 2], p[0] + shift});
      } else {
        for (; i < n; ++i) add(straight(p[i], p[i + 1]));
        if (wrap) add(straight(p[n], p[0] + shift));
      }
      break;
    }
    case CurveType::b_spline:
      if (wrap) {
        for (long i = 0; i <= long(n); ++i)
          add(bspline_window(c_at(i - 1), c_at(i), c_at(i + 1), c_at(i + 2)));
      } else {
        std::vector<Point> d{p[0], p[0]};
        d.insert(d.end(), p.begin(), p.end());
        d.push_back(p[n]);
        d.push_back(p[n]);
        for (std::size_t i = 0; i + 3 < d.size(); ++i)
          add(bspline_window(d[i], d[i + 1], d[i + 2], d[i + 3]));
      }
      break;
    case CurveType::catmull_rom: {
      const double tau = spec.tension;
      auto tangent = [&](long i) { return tau * (c_at(i + 1) - c_at(i - 1)); };
      for (long i = 0; i < long(last_key_segment); ++i)
        add(hermite_to_bezier(c_at(i), c_at(i + 1), tangent(i), tangent(i + 1)));
      break;
    }
    case CurveType::c2_interpolating: {
      const std::size_t m = n + 1;
      std::vector<std::vector<double>> a(m, std::vector<double>(m, 0.0));
      std::vector<Point> rhs(m);
      if (wrap) {  // D_{i-1} + 4 D_i + D_{i+1} = 3 (C_{i+1} − C_{i−1}), indices cyclic
        for (std::size_t i = 0; i < m; ++i) {
          a[i][(i + m - 1) % m] += 1;
          a[i][i] += 4;
          a[i][(i + 1) % m] += 1;
          rhs[i] = 3.0 * (c_at(long(i) + 1) - c_at(long(i) - 1));
        }
      } else {  // the lecture's natural system [2 1; 1 4 1; …; 1 2]
        for (std::size_t i = 0; i < m; ++i) {
          if (i == 0) {
            a[0][0] = 2, a[0][1] = 1, rhs[0] = 3.0 * (p[1] - p[0]);
          } else if (i == n) {
            a[n][n - 1] = 1, a[n][n] = 2, rhs[n] = 3.0 * (p[n] - p[n - 1]);
          } else {
            a[i][i - 1] = 1, a[i][i] = 4, a[i][i + 1] = 1, rhs[i] = 3.0 * (p[i + 1] - p[i - 1]);
          }
        }
      }
      const std::vector<Point> dv = solve_dense(a, rhs);
      for (std::size_t i = 0; i < last_key_segment; ++i) {
        const Point c0 = c_at(long(i)), c1 = c_at(long(i) + 1);
        add({c0, c0 + dv[i] / 3.0, c1 - dv[(i + 1) % m] / 3.0, c1});
      }
      break;
    }
    case CurveType::hermite: {
      std::vector<KeySlope> s(n + 1);
      if (spec.slope_rule == SlopeRule::given) {
        s = spec.slopes;
      } else {  // "auto": central differences, one-sided at open ends
        for (long i = 0; i <= long(n); ++i) {
          Point a = c_at(i - 1), b = c_at(i + 1);
          if (!wrap && i == 0) a = p[0];
          if (!wrap && i == long(n)) b = p[n];
          const double d = (b.y - a.y) / (b.x - a.x);
          s[std::size_t(i)] = {d, d};
        }
      }
      for (std::size_t i = 0; i < last_key_segment; ++i) {
        const Point c0 = c_at(long(i)), c1 = c_at(long(i) + 1);
        const double h = c1.x - c0.x;
        const double out = s[i].out, in = s[(i + 1) % (n + 1)].in;
        add({c0, c0 + Point{h / 3, out * h / 3}, c1 - Point{h / 3, in * h / 3}, c1});
      }
      break;
    }
  }
  for (std::size_t i = 0; i < ref.segments.size(); ++i) {
    if (ref.segments[i].constant) continue;
    if (!repair_segment(ref.segments[i].v, spec.regression, i, ref.repairs) && !ref.refused) {
      ref.refused = true;
      ref.refused_segment = i;
    }
  }
  if (spec.curve == CurveType::b_spline) {
    // The lecture's matrix leaves rounding noise at the joints; the curve itself is contiguous
    // and (open) starts at P_0 and ends at P_n exactly.
    for (std::size_t i = 1; i < ref.segments.size(); ++i)
      ref.segments[i].v[0] = ref.segments[i - 1].v[3];
    if (wrap) {
      ref.segments.back().v[3] = ref.segments.front().v[0] + shift;
    } else {
      ref.segments.front().v[0] = p[0];
      ref.segments.back().v[3] = p[n];
    }
  }
  ref.start = ref.segments.front().v[0].x;
  ref.end = ref.segments.back().v[3].x;
  ref.end_value = wrap ? ref.segments.front().v[0].y : p[n].y;
  if (spec.curve == CurveType::bezier) {
    for (std::size_t i = 0; i < p.size(); ++i)
      if (i % 3 == 0 || i > n - n % 3) ref.keys.push_back(p[i]);
    if (wrap && p.size() % 3 == 0) ref.keys.resize(ref.keys.size() - 2);
  } else {
    ref.keys = p;
  }
  return ref;
}

// ---------------------------------------------------------------------------------------------
// Shared test helpers: random specs (fixed seeds) and the tolerance rule.

inline constexpr CurveType kAllCurves[] = {CurveType::linear,      CurveType::step,
                                           CurveType::bezier,      CurveType::b_spline,
                                           CurveType::catmull_rom, CurveType::c2_interpolating,
                                           CurveType::hermite};
inline constexpr Extrapolation kAllExtrapolations[] = {
    Extrapolation::hold, Extrapolation::linear, Extrapolation::cycle, Extrapolation::cycle_offset,
    Extrapolation::oscillate};

class SpecGenerator {
 public:
  explicit SpecGenerator(std::uint64_t seed) : rng_(seed) {}
  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng_);
  }
  std::size_t pick(std::size_t count) {
    return std::uniform_int_distribution<std::size_t>(0, count - 1)(rng_);
  }

  // A valid random spec with `count` points. Bézier handles range from backward to bold, so
  // every repair path is exercised; `regression` is never error unless asked for.
  ChannelSpec make(CurveType curve, std::size_t count, bool wrap, bool allow_error_mode = false) {
    ChannelSpec s;
    s.name = "random";
    s.curve = curve;
    s.wrap = wrap;
    s.pre = kAllExtrapolations[pick(5)];
    s.post = kAllExtrapolations[pick(5)];
    s.tension = uniform(0.0, 1.0);
    const RegressionMode modes[] = {RegressionMode::keep_ratio, RegressionMode::contain,
                                    RegressionMode::keep_start, RegressionMode::error};
    s.regression = modes[pick(allow_error_mode ? 4 : 3)];
    double t = uniform(-2.0, 2.0);
    std::vector<Point> keys;
    const bool bez = curve == CurveType::bezier;
    // For a bezier, only every third point plus the leftovers are keys.
    for (std::size_t i = 0; i < count; ++i) {
      s.points.push_back({t, uniform(-2.0, 2.0)});
      t += uniform(0.3, 1.5);
    }
    if (bez) {
      const std::size_t n = count - 1;
      const bool closing_handles = wrap && count % 3 == 0;
      const std::size_t groups = n / 3;
      // Re-time: keys k·3 keep increasing times, handles get widths in [-0.2, 1.5].
      double kt = s.points[0].x;
      std::vector<double> key_t;
      for (std::size_t g = 0; g <= groups; ++g) key_t.push_back(kt), kt += uniform(0.5, 1.5);
      for (std::size_t g = 0; g <= groups; ++g) s.points[3 * g].x = key_t[g];
      for (std::size_t g = 0; g < groups; ++g) {
        const double t0 = key_t[g], t3 = key_t[g + 1], d = t3 - t0;
        s.points[3 * g + 1].x = t0 + handle_width() * d;
        s.points[3 * g + 2].x = t3 - handle_width() * d;
      }
      double lt = key_t.back();
      for (std::size_t i = 3 * groups + 1; i <= n; ++i) s.points[i].x = (lt += uniform(0.3, 1.0));
      s.period = lt - s.points[0].x + uniform(0.3, 1.5);
      if (closing_handles) {
        const double t0 = s.points[3 * groups].x, t3 = s.points[0].x + s.period, d = t3 - t0;
        s.points[n - 1].x = t0 + handle_width() * d;
        s.points[n].x = t3 - uniform(0.05, 1.5) * d;  // t_n − t_0 < L
        // The handles may now lie beyond t0 + L; the period must still exceed the key span,
        // which it does since the last key is 3·groups.
      }
    } else {
      s.period = s.points.back().x - s.points.front().x + uniform(0.3, 1.5);
    }
    if (curve == CurveType::hermite) {
      const SlopeRule rules[] = {SlopeRule::given, SlopeRule::automatic};
      s.slope_rule = rules[pick(2)];
      if (s.slope_rule == SlopeRule::given)
        for (std::size_t i = 0; i < count; ++i) {
          const double in = uniform(-3, 3);
          s.slopes.push_back({in, pick(2) == 0 ? in : uniform(-3, 3)});
        }
    }
    return s;
  }

 private:
  double handle_width() {
    switch (pick(4)) {
      case 0: return uniform(-0.2, 0.0);  // backward
      case 1: return uniform(1.0, 1.6);   // bold or regressive
      default: return uniform(0.0, 1.0);
    }
  }
  std::mt19937_64 rng_;
};

// Whether an implementation value at time t agrees with the reference: within tol of the
// reference at t, or within the reference's range over t ± a few ulps of the time scale (a
// steep curve cannot be pinned better than its time is rounded).
// Linear extrapolation far out multiplies the end slope's rounding by the distance: there the
// tolerance also grows with the value.
inline bool agrees(const ReferenceCurve& ref, double t, double actual, double tol) {
  const double expected = ref.value(t);
  if (ref.linear_extrapolated(t)) tol += 1e-10 * std::abs(expected);
  if (std::abs(actual - expected) <= tol) return true;
  const double scale = std::max({std::abs(t), std::abs(ref.start), std::abs(ref.end), ref.period});
  const double dt = 8 * std::numeric_limits<double>::epsilon() * scale;
  const double a = ref.value(t - dt), b = ref.value(t + dt);
  return actual >= std::min({a, b, expected}) - tol && actual <= std::max({a, b, expected}) + tol;
}

// The smallest t'(u) of a segment over a fine grid, relative to its duration (computed from the
// control points here, not through the engine).
inline double min_relative_t_velocity(const Control& v, int grid = 2000) {
  const double delta = v[3].x - v[0].x;
  double lo = std::numeric_limits<double>::infinity();
  for (int k = 0; k <= grid; ++k) lo = std::min(lo, derivative1(v, double(k) / grid).x / delta);
  return lo;
}
inline Control control_of(const Segment& s) { return s.bezier.v; }

inline std::string describe(const ChannelSpec& s) {
  std::string out =
      std::string(to_string(s.curve)) + (s.wrap ? " wrap L=" + std::to_string(s.period) : " open");
  out += " pre=" + std::string(to_string(s.pre)) + " post=" + std::string(to_string(s.post));
  out += " regression=" + std::string(to_string(s.regression)) +
         " tension=" + std::to_string(s.tension);
  out += " points:";
  char buf[64];
  for (const auto& p : s.points) {
    std::snprintf(buf, sizeof buf, " (%.17g, %.17g)", p.x, p.y);
    out += buf;
  }
  return out;
}

}  // namespace animcurve::reference
