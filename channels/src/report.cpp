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

namespace {

// The four values' dot product divided by their norms (0 when one is zero).
double normalised_dot(const std::array<double, 4>& a, const std::array<double, 4>& b) {
  double dot = 0, na = 0, nb = 0;
  for (std::size_t c = 0; c < 4; ++c) {
    dot += a[c] * b[c];
    na += a[c] * a[c];
    nb += b[c] * b[c];
  }
  if (!(na > 0) || !(nb > 0)) return 0.0;
  return dot / (std::sqrt(na) * std::sqrt(nb));
}

}  // namespace

bool is_sign_flip(std::span<const Channel> rotation, const ValueJump& j) {
  if (rotation.size() != 4) return false;
  std::array<double, 4> from{}, to{};
  const double after = std::nextafter(j.t, std::numeric_limits<double>::infinity());
  for (std::size_t c = 0; c < 4; ++c) {
    from[c] = j.after ? rotation[c].value(j.t) : rotation[c].evaluate_left(j.t).value;
    to[c] = rotation[c].value(j.after ? after : j.t);
  }
  return std::abs(normalised_dot(from, to)) >= 1.0 - 1e-9;
}

std::vector<SignFlip> sign_flips(std::span<const Channel> channels, std::span<const Track> tracks) {
  std::vector<SignFlip> out;
  for (const Track& track : tracks) {
    if (track.type != ValueType::quat || track.first >= channels.size() ||
        channels.size() - track.first < 4)
      continue;
    const std::span<const Channel> q = channels.subspan(track.first, 4);
    // The keys, not a wrapped channel's closing phantom (its seam is analyze_rotation_seam's).
    std::size_t keys = q[0].keys().size();
    for (const Channel& c : q) keys = std::min({keys, c.keys().size(), c.knots().size()});
    for (std::size_t k = 1; k < keys; ++k) {
      std::array<double, 4> a{}, b{};
      for (std::size_t c = 0; c < 4; ++c) {
        a[c] = q[c].knots()[k - 1].value;
        b[c] = q[c].knots()[k].value;
      }
      if (normalised_dot(a, b) < 0) out.push_back({track.name, k, q[0].knots()[k].t});
    }
  }
  return out;
}

std::array<SeamReport, 4> analyze_rotation_seam(std::span<const Channel> rotation, double length,
                                                double tol) {
  std::array<SeamReport, 4> out{};
  if (rotation.size() != 4) return out;
  std::array<Evaluation, 4> l{}, r{};
  std::array<double, 4> lv{}, rv{};
  for (std::size_t c = 0; c < 4; ++c) {
    l[c] = rotation[c].evaluate_left(length);
    r[c] = rotation[c].evaluate(0.0);
    lv[c] = l[c].value;
    rv[c] = r[c].value;
  }
  const double sign = normalised_dot(lv, rv) < 0 ? -1.0 : 1.0;
  for (std::size_t c = 0; c < 4; ++c) {
    const Evaluation a{sign * l[c].value, sign * l[c].slope, sign * l[c].curvature};
    out[c] = classify_seam(a, r[c], tol);
  }
  return out;
}

PointCount point_count(const Channel& c) {
  if (c.control_points()) return {c.points().size(), true};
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

std::vector<SegmentKind> key_interpolations(const Channel& channel) {
  std::vector<SegmentKind> used;
  if (!channel.key_form()) return used;
  constexpr SegmentKind order[] = {
      SegmentKind::bezier,        SegmentKind::hermite, SegmentKind::linear, SegmentKind::constant,
      SegmentKind::constant_next, SegmentKind::easing,  SegmentKind::slerp};
  const std::span<const Knot> knots = channel.knots();
  for (SegmentKind kind : order) {
    if (std::any_of(knots.begin(), knots.end(), [&](const Knot& k) { return k.next == kind; }))
      used.push_back(kind);
  }
  return used;
}

std::vector<HeldStretch> held_stretches(const Channel& channel) {
  std::vector<HeldStretch> held;
  if (!channel.key_form()) return held;
  const std::span<const Knot> knots = channel.knots();
  for (std::size_t i = 0; i + 1 < knots.size(); ++i) {
    if (knots[i].next == SegmentKind::constant)
      held.push_back({knots[i].t, knots[i + 1].t, knots[i].value});
  }
  return held;
}

ChannelFindings channel_findings(std::span<const Channel> channels, std::span<const Track> tracks,
                                 std::size_t index, std::optional<double> loop_length) {
  ChannelFindings out;
  out.interpolations = key_interpolations(channels[index]);
  out.held = held_stretches(channels[index]);
  std::span<const Channel> rotation;
  std::size_t component = 0;
  for (const Track& t : tracks) {
    if (t.type == ValueType::quat && index >= t.first && index - t.first < 4 &&
        t.first + 4 <= channels.size()) {
      rotation = channels.subspan(t.first, 4);
      component = index - t.first;
    }
  }
  for (const ValueJump& j : value_jumps(channels[index])) {
    if (rotation.empty() || !is_sign_flip(rotation, j)) out.jumps.push_back(j);
  }
  if (loop_length) {
    out.seam = rotation.empty() ? analyze_loop_seam(channels[index], *loop_length)
                                : analyze_rotation_seam(rotation, *loop_length)[component];
  }
  return out;
}

SceneFindings scene_findings(std::span<const Channel> channels, std::span<const Track> tracks,
                             std::optional<double> loop_length) {
  SceneFindings out;
  out.channels.reserve(channels.size());
  for (std::size_t i = 0; i < channels.size(); ++i) {
    out.channels.push_back(channel_findings(channels, tracks, i, loop_length));
    out.pops = out.pops || out.channels.back().pops();
    out.kinks = out.kinks || out.channels.back().kinks();
    out.repairs = out.repairs || !channels[i].repairs().empty();
  }
  return out;
}

}  // namespace animcurve
