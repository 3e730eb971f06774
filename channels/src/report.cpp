// The facts of a channel that reports state: value jumps, defining points, time resolution.
#include <animcurve/channels/report.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

#include <animcurve/engine/number.hpp>

namespace animcurve {

std::vector<ValueJump> value_jumps(const Channel& c) {
  std::vector<ValueJump> out;
  const auto segs = c.segments();
  for (std::size_t i = 0; i < segs.size(); ++i) {
    const Segment& s = segs[i];
    if (s.kind == SegmentKind::constant_next && s.bezier.v[0].y != s.bezier.v[3].y) {
      out.push_back({s.t0(), s.bezier.v[0].y, s.bezier.v[3].y, true});
    }
    if (i == 0) continue;
    const double left = segs[i - 1].bezier.v[3].y;
    const double right = s.bezier.v[0].y;
    if (left != right) out.push_back({s.t0(), left, right, false});
  }
  std::stable_sort(out.begin(), out.end(), [](const ValueJump& a, const ValueJump& b) {
    return a.t < b.t || (a.t == b.t && !a.after && b.after);
  });
  return out;
}

PointCount point_count(const Channel& c) {
  if (!c.key_form() && c.curve() == CurveType::b_spline) return {c.points().size(), true};
  return {c.keys().size(), false};
}

std::string time_resolution_warning(const Channel& c) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double largest = std::max(std::abs(c.start()), std::abs(c.end()));
  double shortest = kInf;
  for (const Segment& s : c.segments()) shortest = std::min(shortest, s.t1() - s.t0());
  if (!(shortest < kInf)) return {};
  const double ulp = std::nextafter(largest, kInf) - largest;
  const double relative = ulp / shortest;
  if (!(relative > kTimeResolutionWarning)) return {};
  return "times up to " + format_readable(largest) + " s with segments as short as " +
         format_readable(shortest) + " s: double precision there resolves time to " +
         format_readable(ulp) + " s, " + format_readable(relative) +
         " of the shortest segment (more than 1e-9); keys nearer t = 0 or wider apart evaluate "
         "more precisely";
}

}  // namespace animcurve
