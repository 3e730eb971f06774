// `animcurve check`: validates a scene and reports per channel what building it did (repairs,
// a dropped closing key) and, for a loop, how smooth the seam at t = L → 0 is.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>

#include <animcurve/engine/continuity.hpp>

#include "cli.hpp"

namespace animcurve::cli {

namespace {

// Six significant digits: the text report is read by people (the JSON form keeps every digit).
std::string readable(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.6g", x);
  return buffer;
}

std::string_view repair_kind(Repair::Kind k) {
  switch (k) {
    case Repair::Kind::backward_handle: return "backward-handle";
    case Repair::Kind::regressive: return "regressive";
    case Repair::Kind::contained: return "contained";
  }
  return "regressive";
}

// What a channel is made of, as the report names it: its curve type, or "keys" with the
// interpolations its segments use (a key-form channel).
std::string curve_text(const Channel& c) {
  if (!c.key_form()) return std::string(to_string(c.curve()));
  const std::pair<SegmentKind, const char*> kinds[] = {
      {SegmentKind::bezier, "bezier"},        {SegmentKind::hermite, "hermite"},
      {SegmentKind::linear, "linear"},        {SegmentKind::constant, "held"},
      {SegmentKind::constant_next, "held-next"}, {SegmentKind::easing, "easing"}};
  std::string used;
  for (const auto& [kind, name] : kinds) {
    for (const Segment& seg : c.segments()) {
      if (seg.kind != kind) continue;
      used += used.empty() ? "" : ", ";
      used += name;
      break;
    }
  }
  return used.empty() ? "keys" : "keys (" + used + ")";
}

// A value jump inside the keyed range: a dual-valued key, the end of a held segment whose
// next key has another value, or the step right after a held-next key.
struct Jump {
  double t = 0.0, from = 0.0, to = 0.0;
  bool after = false;  // the jump is just after t (held-next), not at t
};
std::vector<Jump> jumps(const Channel& c) {
  std::vector<Jump> out;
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
  std::stable_sort(out.begin(), out.end(), [](const Jump& a, const Jump& b) {
    return a.t < b.t || (a.t == b.t && !a.after && b.after);
  });
  return out;
}

// How many points a channel is made of, as the report names them: a b-spline's de Boor points
// are "control points" (its keys, the joints of its segments, are more: the ends are tripled),
// every other curve's count is of its keys.
struct PointCount {
  std::size_t count;
  bool control_points;
};
PointCount point_count(const Channel& c) {
  if (!c.key_form() && c.curve() == CurveType::b_spline) return {c.points().size(), true};
  return {c.keys().size(), false};
}

// Double precision at the channel's largest time resolves its shortest segment to worse than
// this fraction of its length: check warns (docs/channels.md, "Numeric domain").
constexpr double kResolutionWarning = 1e-9;

// The warning for a channel whose times are so large for its key spacing that double precision
// resolves its shortest segment coarsely: ulp(max |t|) / shortest segment > 1e-9. "" if none.
std::string resolution_warning(const Channel& c) {
  double largest = std::max(std::abs(c.start()), std::abs(c.end()));
  double shortest = INFINITY;
  for (const Segment& s : c.segments()) shortest = std::min(shortest, s.t1() - s.t0());
  if (!(shortest < INFINITY)) return {};
  const double ulp = std::nextafter(largest, INFINITY) - largest;
  const double relative = ulp / shortest;
  if (!(relative > kResolutionWarning)) return {};
  return "times up to " + readable(largest) + " s with segments as short as " +
         readable(shortest) + " s: double precision there resolves time to " +
         readable(ulp) + " s, " + readable(relative) +
         " of the shortest segment (more than 1e-9); keys nearer t = 0 or wider apart evaluate "
         "more precisely";
}

struct ChannelVerdict {
  std::string warning;  // resolution_warning
  std::optional<SeamReport> seam;
  bool pops = false;   // discontinuous seam
  bool kinks = false;  // C0 seam
};


std::string point_text(glm::dvec2 p) { return "(" + readable(p.x) + ", " + readable(p.y) + ")"; }

void print_text(const LoadedScene& s, const std::vector<ChannelVerdict>& verdicts, bool looping,
                int status, bool strict) {
  std::cout << (s.scene.name.empty() ? std::string("scene") : '"' + s.scene.name + '"') << ": "
            << s.channels.size() << " channel" << (s.channels.size() == 1 ? "" : "s")
            << ", duration " << readable(s.scene.duration) << " s, " << readable(s.scene.fps)
            << " fps" << (looping ? ", played as a loop" : "") << '\n';
  std::size_t pops = 0, kinks = 0, repairs = 0;
  for (std::size_t i = 0; i < s.channels.size(); ++i) {
    const Channel& c = s.channels[i];
    const PointCount n = point_count(c);
    std::cout << "  " << c.name() << ": " << curve_text(c) << ", " << n.count
              << (n.control_points ? (n.count == 1 ? " control point" : " control points")
                                   : (n.count == 1 ? " key" : " keys"))
              << ", t in [" << readable(c.start())
              << ", " << readable(c.end()) << "]";
    if (c.wraps()) {
      std::cout << ", wraps with period " << readable(c.period());
    } else {
      std::cout << ", pre " << to_string(c.pre()) << ", post " << to_string(c.post());
    }
    std::cout << '\n';
    if (!verdicts[i].warning.empty()) std::cout << "    warning: " << verdicts[i].warning << '\n';
    if (const SeamReport* seam = verdicts[i].seam ? &*verdicts[i].seam : nullptr) {
      std::cout << "    seam: " << to_string(seam->continuity) << " (jumps: value "
                << readable(seam->value_jump) << ", slope " << readable(seam->slope_jump)
                << ", curvature " << readable(seam->curvature_jump) << ")";
      if (verdicts[i].pops) std::cout << "  <- pops";
      if (verdicts[i].kinks) std::cout << "  <- kinks";
      std::cout << '\n';
    }
    for (const Segment& seg : c.segments()) {
      if (seg.kind != SegmentKind::constant || !c.key_form()) continue;
      std::cout << "    held: t in [" << readable(seg.t0()) << ", " << readable(seg.t1())
                << "] at " << readable(seg.bezier.v[0].y) << '\n';
    }
    for (const Jump& j : jumps(c)) {
      std::cout << "    jump " << (j.after ? "right after" : "at") << " t = " << readable(j.t)
                << ": value " << readable(j.from) << " → " << readable(j.to) << '\n';
    }
    for (const Repair& r : c.repairs()) {
      std::cout << "    repair: segment " << r.segment << ", " << repair_kind(r.kind) << ", "
                << to_string(r.mode) << ": widths (" << readable(r.old_l1) << ", "
                << readable(r.old_l2) << ") → (" << readable(r.new_l1) << ", "
                << readable(r.new_l2) << ")\n";
    }
    if (const auto& key = c.dropped_closing_key()) {
      std::cout << "    dropped closing key " << point_text(*key)
                << " (it repeats the first key one period later)\n";
    }
    pops += verdicts[i].pops;
    kinks += verdicts[i].kinks;
    repairs += c.repairs().size();
  }
  if (status == kExitOk) {
    std::cout << "ok";
    if (looping) std::cout << ": the loop has no pop";
    if (looping && kinks) std::cout << " (" << kinks << " channel(s) kink at the seam)";
    if (repairs) std::cout << "; " << repairs << " repair(s) made";
    std::cout << '\n';
  } else {
    std::cout << "not ok:";
    if (pops) std::cout << ' ' << pops << " channel(s) pop at the loop seam";
    if (strict && kinks) std::cout << (pops ? ";" : "") << ' ' << kinks
                                   << " channel(s) kink at the loop seam (--strict)";
    if (strict && repairs) std::cout << ((pops || kinks) ? ";" : "") << ' ' << repairs
                                     << " repair(s) made (--strict)";
    std::cout << '\n';
  }
}

void print_json(const LoadedScene& s, const std::vector<ChannelVerdict>& verdicts, bool looping,
                int status) {
  std::string text = "{\"ok\": ";
  text += status == kExitOk ? "true" : "false";
  text += ", \"name\": " + json_string(s.scene.name) +
          ", \"duration\": " + format_number(s.scene.duration) +
          ", \"fps\": " + format_number(s.scene.fps) + ", \"loop\": " + (looping ? "true" : "false") +
          ",\n \"channels\": [";
  for (std::size_t i = 0; i < s.channels.size(); ++i) {
    const Channel& c = s.channels[i];
    text += i ? ",\n  " : "\n  ";
    text += "{\"name\": " + json_string(c.name()) + ", \"curve\": " +
            json_string(c.key_form() ? "keys" : to_string(c.curve())) +
            (point_count(c).control_points ? ", \"control_points\": " : ", \"keys\": ") +
            std::to_string(point_count(c).count) +
            ", \"start\": " + format_number(c.start()) + ", \"end\": " + format_number(c.end()) +
            ", \"wraps\": " + (c.wraps() ? "true" : "false");
    if (!c.wraps()) {
      text += ", \"pre\": " + json_string(to_string(c.pre())) +
              ", \"post\": " + json_string(to_string(c.post()));
    }
    text += ", \"repairs\": [";
    bool first = true;
    for (const Repair& r : c.repairs()) {
      text += first ? "" : ", ";
      first = false;
      text += "{\"segment\": " + std::to_string(r.segment) + ", \"kind\": " +
              json_string(repair_kind(r.kind)) + ", \"mode\": " + json_string(to_string(r.mode)) +
              ", \"old\": [" + format_number(r.old_l1) + ", " + format_number(r.old_l2) + "], \"new\": [" +
              format_number(r.new_l1) + ", " + format_number(r.new_l2) + "]}";
    }
    text += "], \"jumps\": [";
    first = true;
    for (const Jump& j : jumps(c)) {
      text += first ? "" : ", ";
      first = false;
      text += "{\"t\": " + format_number(j.t) + ", \"from\": " + format_number(j.from) + ", \"to\": " +
              format_number(j.to) + ", \"after\": " + (j.after ? "true" : "false") + "}";
    }
    text += "], \"dropped_closing_key\": ";
    if (const auto& key = c.dropped_closing_key()) {
      text += "[" + format_number(key->x) + ", " + format_number(key->y) + "]";
    } else {
      text += "null";
    }
    if (const auto& seam = verdicts[i].seam) {
      text += ", \"seam\": {\"continuity\": " + json_string(to_string(seam->continuity)) +
              ", \"value_jump\": " + format_number(seam->value_jump) +
              ", \"slope_jump\": " + format_number(seam->slope_jump) +
              ", \"curvature_jump\": " + format_number(seam->curvature_jump) + "}";
    }
    text += "}";
  }
  text += "],\n \"warnings\": [";
  bool first_warning = true;
  for (std::size_t i = 0; i < s.channels.size(); ++i) {
    if (verdicts[i].warning.empty()) continue;
    text += first_warning ? "\n  " : ",\n  ";
    first_warning = false;
    text += "{\"channel\": " + json_string(s.channels[i].name()) + ", \"pointer\": " +
            json_string("/channels/" + std::to_string(i)) + ", \"message\": " +
            json_string(verdicts[i].warning) + "}";
  }
  text += "]}\n";
  std::cout << text;
}

// The report of an invalid scene: its errors, located where the loader could (line and column
// in the text, or a JSON pointer to the member; null and "" where not).
void print_json_errors(const std::vector<SceneError>& errors) {
  std::string text = "{\"ok\": false, \"valid\": false, \"errors\": [";
  for (std::size_t i = 0; i < errors.size(); ++i) {
    const SceneError& e = errors[i];
    text += i ? ",\n  " : "\n  ";
    text += "{\"file\": " + json_string(e.file) + ", \"line\": " +
            (e.line > 0 ? std::to_string(e.line) : std::string("null")) + ", \"column\": " +
            (e.line > 0 ? std::to_string(e.column) : std::string("null")) +
            ", \"pointer\": " + json_string(e.pointer) + ", \"message\": " +
            json_string(e.message) + "}";
  }
  text += "]}\n";
  std::cout << text;
}

}  // namespace

int run_check(const CheckOptions& o) {
  std::vector<SceneError> errors;
  std::optional<LoadedScene> loaded = load_and_build(o.scene, &errors);
  if (!loaded) {
    if (o.format == "json") print_json_errors(errors);
    std::cout.flush();
    return kExitInvalid;
  }
  const bool looping = o.loop || loaded->scene.loop;
  std::vector<ChannelVerdict> verdicts(loaded->channels.size());
  bool pops = false, kinks = false, repairs = false;
  for (std::size_t i = 0; i < loaded->channels.size(); ++i) {
    const Channel& c = loaded->channels[i];
    repairs = repairs || !c.repairs().empty();
    verdicts[i].warning = resolution_warning(c);
    if (!looping) continue;
    const SeamReport seam = analyze_loop_seam(c, loaded->scene.duration);
    verdicts[i].seam = seam;
    verdicts[i].pops = seam.continuity == Continuity::discontinuous;
    verdicts[i].kinks = seam.continuity == Continuity::C0;
    pops = pops || verdicts[i].pops;
    kinks = kinks || verdicts[i].kinks;
  }
  const bool bad = pops || (o.strict && (kinks || repairs));
  const int status = bad ? kExitPop : kExitOk;
  if (o.format == "json") {
    print_json(*loaded, verdicts, looping, status);
  } else {
    print_text(*loaded, verdicts, looping, status, o.strict);
  }
  std::cout.flush();
  return std::cout ? status : kExitInvalid;
}

}  // namespace animcurve::cli
