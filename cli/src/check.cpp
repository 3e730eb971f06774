// `animcurve check`: validates a scene and reports per channel what building it did (repairs,
// a dropped closing key) and, for a loop, how smooth the seam at t = L → 0 is.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>

#include <animcurve/channels/report.hpp>
#include <animcurve/engine/continuity.hpp>

#include "cli.hpp"

namespace animcurve::cli {

namespace {

// Six significant digits: the text report is read by people (the JSON form keeps every digit).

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
  if (!c.key_form()) return std::string(curve_label(c));
  const std::pair<SegmentKind, const char*> kinds[] = {{SegmentKind::bezier, "bezier"},
                                                       {SegmentKind::hermite, "hermite"},
                                                       {SegmentKind::linear, "linear"},
                                                       {SegmentKind::constant, "held"},
                                                       {SegmentKind::constant_next, "held-next"},
                                                       {SegmentKind::easing, "easing"},
                                                       {SegmentKind::slerp, "slerp"}};
  std::string used;
  for (const auto& [kind, name] : kinds) {
    for (const Segment& seg : c.segments()) {
      if (seg.kind != kind) continue;
      used += used.empty() ? "" : ", ";
      used += name;
      break;
    }
  }
  const std::string label(curve_label(c));
  return used.empty() ? label : label + " (" + used + ")";
}

// A channel's findings (report.hpp: its jumps less a quaternion track's sign flips, its seam)
// and its time resolution warning.
struct ChannelVerdict : ChannelFindings {
  std::string warning;  // time_resolution_warning
};

std::string point_text(glm::dvec2 p) {
  return "(" + format_readable(p.x) + ", " + format_readable(p.y) + ")";
}

void print_text(const LoadedScene& s, const std::vector<ChannelVerdict>& verdicts, bool looping,
                int status, bool strict) {
  std::cout << (s.scene.name.empty() ? std::string("scene") : '"' + s.scene.name + '"') << ": "
            << s.channels.size() << " channel" << (s.channels.size() == 1 ? "" : "s")
            << ", duration " << format_readable(s.scene.duration) << " s, "
            << format_readable(s.scene.fps) << " fps" << (looping ? ", played as a loop" : "")
            << '\n';
  std::size_t pops = 0, kinks = 0, repairs = 0;
  for (std::size_t i = 0; i < s.channels.size(); ++i) {
    const Channel& c = s.channels[i];
    const PointCount n = point_count(c);
    std::cout << "  " << c.name() << ": " << curve_text(c) << ", " << n.count
              << (n.control_points ? (n.count == 1 ? " control point" : " control points")
                                   : (n.count == 1 ? " key" : " keys"))
              << ", t in [" << format_readable(c.start()) << ", " << format_readable(c.end())
              << "]";
    if (c.wraps()) {
      std::cout << ", wraps with period " << format_readable(c.period());
    } else {
      std::cout << ", pre " << to_string(c.pre()) << ", post " << to_string(c.post());
    }
    std::cout << '\n';
    if (!verdicts[i].warning.empty()) std::cout << "    warning: " << verdicts[i].warning << '\n';
    if (const SeamReport* seam = verdicts[i].seam ? &*verdicts[i].seam : nullptr) {
      std::cout << "    seam: " << to_string(seam->continuity) << " (jumps: value "
                << format_readable(seam->value_jump) << ", slope "
                << format_readable(seam->slope_jump) << ", curvature "
                << format_readable(seam->curvature_jump) << ")";
      if (verdicts[i].pops()) std::cout << "  <- pops";
      if (verdicts[i].kinks()) std::cout << "  <- kinks";
      std::cout << '\n';
    }
    for (const Segment& seg : c.segments()) {
      if (seg.kind != SegmentKind::constant || !c.key_form()) continue;
      std::cout << "    held: t in [" << format_readable(seg.t0()) << ", "
                << format_readable(seg.t1()) << "] at " << format_readable(seg.bezier.v[0].y)
                << '\n';
    }
    for (const ValueJump& j : verdicts[i].jumps) {
      std::cout << "    jump " << (j.after ? "right after" : "at")
                << " t = " << format_readable(j.t) << ": value " << format_readable(j.from) << " → "
                << format_readable(j.to) << '\n';
    }
    for (const Repair& r : c.repairs()) {
      std::cout << "    repair: segment " << r.segment << ", " << repair_kind(r.kind) << ", "
                << to_string(r.mode) << ": widths (" << format_readable(r.old_l1) << ", "
                << format_readable(r.old_l2) << ") → (" << format_readable(r.new_l1) << ", "
                << format_readable(r.new_l2) << ")\n";
    }
    if (const auto& key = c.dropped_closing_key()) {
      std::cout << "    dropped closing key " << point_text(*key)
                << " (it repeats the first key one period later)\n";
    }
    pops += verdicts[i].pops();
    kinks += verdicts[i].kinks();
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
    if (strict && kinks)
      std::cout << (pops ? ";" : "") << ' ' << kinks
                << " channel(s) kink at the loop seam (--strict)";
    if (strict && repairs)
      std::cout << ((pops || kinks) ? ";" : "") << ' ' << repairs << " repair(s) made (--strict)";
    std::cout << '\n';
  }
}

// The JSON report of one scene (one animation of a glTF file), without a final newline.
std::string json_report(const LoadedScene& s, const std::vector<ChannelVerdict>& verdicts,
                        bool looping, int status) {
  std::string text = "{\"ok\": ";
  text += status == kExitOk ? "true" : "false";
  text += ", \"name\": " + json_string(s.scene.name) +
          ", \"duration\": " + format_number(s.scene.duration) +
          ", \"fps\": " + format_number(s.scene.fps) +
          ", \"loop\": " + (looping ? "true" : "false") + ",\n \"channels\": [";
  for (std::size_t i = 0; i < s.channels.size(); ++i) {
    const Channel& c = s.channels[i];
    text += i ? ",\n  " : "\n  ";
    text += "{\"name\": " + json_string(c.name()) + ", \"curve\": " + json_string(curve_label(c)) +
            (point_count(c).control_points ? ", \"control_points\": " : ", \"keys\": ") +
            std::to_string(point_count(c).count) + ", \"start\": " + format_number(c.start()) +
            ", \"end\": " + format_number(c.end()) +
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
      text += "{\"segment\": " + std::to_string(r.segment) +
              ", \"kind\": " + json_string(repair_kind(r.kind)) +
              ", \"mode\": " + json_string(to_string(r.mode)) + ", \"old\": [" +
              format_number(r.old_l1) + ", " + format_number(r.old_l2) + "], \"new\": [" +
              format_number(r.new_l1) + ", " + format_number(r.new_l2) + "]}";
    }
    text += "], \"jumps\": [";
    first = true;
    for (const ValueJump& j : verdicts[i].jumps) {
      text += first ? "" : ", ";
      first = false;
      text += "{\"t\": " + format_number(j.t) + ", \"from\": " + format_number(j.from) +
              ", \"to\": " + format_number(j.to) + ", \"after\": " + (j.after ? "true" : "false") +
              "}";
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
    text += "{\"channel\": " + json_string(s.channels[i].name()) +
            ", \"pointer\": " + json_string("/channels/" + std::to_string(i)) +
            ", \"message\": " + json_string(verdicts[i].warning) + "}";
  }
  text += "]}";
  return text;
}

// The report of an invalid scene: its errors, located where the loader could (line and column
// in the text, or a JSON pointer to the member; null and "" where not).
void print_json_errors(const std::vector<SceneError>& errors) {
  std::string text = "{\"ok\": false, \"valid\": false, \"errors\": [";
  for (std::size_t i = 0; i < errors.size(); ++i) {
    const SceneError& e = errors[i];
    text += i ? ",\n  " : "\n  ";
    text += "{\"file\": " + json_string(e.file) +
            ", \"line\": " + (e.line > 0 ? std::to_string(e.line) : std::string("null")) +
            ", \"column\": " + (e.line > 0 ? std::to_string(e.column) : std::string("null")) +
            ", \"pointer\": " + json_string(e.pointer) +
            ", \"message\": " + json_string(e.message) + "}";
  }
  text += "]}\n";
  std::cout << text;
}

// The verdicts of one loaded scene and its exit status.
struct Checked {
  LoadedScene scene;
  std::vector<ChannelVerdict> verdicts;
  bool looping = false;
  int status = kExitOk;
};

Checked check_scene(LoadedScene scene, const CheckOptions& o) {
  Checked out;
  out.scene = std::move(scene);
  const LoadedScene* loaded = &out.scene;
  const bool looping = o.loop || loaded->scene.loop;
  const std::span<const Channel> channels(loaded->channels);
  // A quaternion track's components all changing sign is the same rotation: no jump, and at the
  // seam the rotation is compared (report.hpp, channel_findings).
  SceneFindings findings =
      scene_findings(channels, loaded->scene.tracks,
                     looping ? std::optional<double>(loaded->scene.duration) : std::nullopt);
  std::vector<ChannelVerdict> verdicts(channels.size());
  for (std::size_t i = 0; i < channels.size(); ++i) {
    static_cast<ChannelFindings&>(verdicts[i]) = std::move(findings.channels[i]);
    verdicts[i].warning = time_resolution_warning(channels[i]);
  }
  const bool bad = !findings.ok(o.strict);
  out.verdicts = std::move(verdicts);
  out.looping = looping;
  out.status = bad ? kExitPop : kExitOk;
  return out;
}

}  // namespace

// One scene, or every animation of a glTF file unless --animation names one (each reported in
// turn; in JSON {"ok", "animations": [report, …]}); the exit status is the worst of them.
int run_check(const CheckOptions& o) {
  std::vector<SceneError> errors;
  std::optional<LoadedScene> loaded = load_and_build(o.scene, o.gltf, &errors);
  if (!loaded) {
    if (o.format == "json") print_json_errors(errors);
    std::cout.flush();
    return kExitInvalid;
  }
  const std::size_t animations = loaded->animations.size();
  const bool every = o.gltf.animation.empty() && animations > 1 && o.scene != "-";
  if (o.gltf.animation.empty() && animations > 1 && o.scene == "-") {
    print_warning("standard input holds " + std::to_string(animations) +
                  " animations; checking the first (name the file to check every one, or "
                  "choose one with --animation)");
  }
  std::vector<Checked> checked;
  checked.push_back(check_scene(std::move(*loaded), o));
  for (std::size_t k = 1; every && k < animations; ++k) {
    CheckOptions one = o;
    one.gltf.animation = std::to_string(k);
    std::optional<LoadedScene> next = load_and_build(o.scene, one.gltf, &errors);
    if (!next) {
      if (o.format == "json") print_json_errors(errors);
      std::cout.flush();
      return kExitInvalid;
    }
    checked.push_back(check_scene(std::move(*next), o));
  }
  int status = kExitOk;
  for (const Checked& c : checked) status = std::max(status, c.status);
  if (o.format == "json") {
    if (!every) {
      std::cout << json_report(checked[0].scene, checked[0].verdicts, checked[0].looping,
                               checked[0].status)
                << '\n';
    } else {
      std::string text =
          std::string("{\"ok\": ") + (status == kExitOk ? "true" : "false") + ", \"animations\": [";
      for (std::size_t k = 0; k < checked.size(); ++k) {
        text += (k ? ",\n" : "\n") + json_report(checked[k].scene, checked[k].verdicts,
                                                 checked[k].looping, checked[k].status);
      }
      std::cout << text << "]}\n";
    }
  } else {
    for (std::size_t k = 0; k < checked.size(); ++k) {
      if (every) {
        std::cout << (k ? "\n" : "") << "animation " << k << " of " << animations << ":\n";
      }
      print_text(checked[k].scene, checked[k].verdicts, checked[k].looping, checked[k].status,
                 o.strict);
    }
  }
  std::cout.flush();
  return std::cout ? status : kExitInvalid;
}

}  // namespace animcurve::cli
